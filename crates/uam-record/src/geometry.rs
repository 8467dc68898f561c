//! Shapes of the scene as Rerun archetypes: URDF link visuals, the ground, stands and the
//! payload; and the conversion of model transforms to Rerun transforms.
//!
//! Rerun's cylinders are centred on their origin along local +z, like URDF cylinders; Rerun's
//! capsules run from the origin to `+z * length`, so a URDF capsule (centred) is shifted by
//! `-length / 2`. Spheres become ellipsoids. Meshes are logged as `Asset3D` from the file (glTF,
//! GLB, OBJ or STL); one that cannot be read is skipped and reported.

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rerun::components::FillMode;
use rerun::{
    AsComponents, Asset3D, Boxes3D, Capsules3D, Color, Cylinders3D, Ellipsoids3D, Quaternion,
    Transform3D,
};
use uam_model::math::Transform;
use uam_model::record::{BoxItem, SceneLayout};
use uam_model::robot::{Geometry, PackagePath, Shape, resolve_mesh};

/// Mesh file extensions Rerun's `Asset3D` can show.
const MESH_FORMATS: [&str; 4] = ["glb", "gltf", "obj", "stl"];
/// Colour of a visual without a material (RGBA, 0-1).
const DEFAULT_COLOR: [f32; 4] = [0.6, 0.6, 0.6, 1.0];
/// Colour of the ground (RGBA, 0-1).
const GROUND_COLOR: [f32; 4] = [0.55, 0.6, 0.5, 1.0];
/// Margin of the ground patch around the stands and the world origin (m): the viewer frames
/// its default eye on the scene's bounds, so the patch stays close to where the robot works.
pub(crate) const GROUND_MARGIN: f64 = 1.5;
/// Thickness of the ground box below the ground plane (m).
const GROUND_THICKNESS: f64 = 0.01;

/// A position (m) as Rerun's single-precision vector.
pub(crate) fn vec3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// A rotation matrix as a unit quaternion.
pub(crate) fn quaternion(r: &Matrix3<f64>) -> Quaternion {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let c = q.coords; // [i, j, k, w]
    Quaternion::from_xyzw([c.x as f32, c.y as f32, c.z as f32, c.w as f32])
}

/// A full rigid transform (clears any other transform field); for static poses.
pub(crate) fn rigid(t: &Transform) -> Transform3D {
    Transform3D::from_translation_rotation(vec3(&t.p), quaternion(&t.r))
}

/// Only translation and rotation, for poses logged at every tick (smaller rows).
pub(crate) fn pose_update(t: &Transform) -> Transform3D {
    Transform3D::update_fields()
        .with_translation(vec3(&t.p))
        .with_quaternion(quaternion(&t.r))
}

/// An RGBA colour (0-1) as Rerun's 8-bit colour.
pub(crate) fn color(rgba: [f32; 4]) -> Color {
    let b = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    Color::from_unmultiplied_rgba(b(rgba[0]), b(rgba[1]), b(rgba[2]), b(rgba[3]))
}

/// One URDF shape as a Rerun archetype, in the shape's own frame.
pub(crate) enum Shape3D {
    /// A box.
    Box(Boxes3D),
    /// A cylinder.
    Cylinder(Cylinders3D),
    /// A capsule.
    Capsule(Capsules3D),
    /// A sphere.
    Sphere(Ellipsoids3D),
    /// A mesh file.
    Mesh(Asset3D),
}

impl Shape3D {
    /// The archetype, for logging.
    pub(crate) fn as_components(&self) -> &dyn AsComponents {
        match self {
            Shape3D::Box(a) => a,
            Shape3D::Cylinder(a) => a,
            Shape3D::Capsule(a) => a,
            Shape3D::Sphere(a) => a,
            Shape3D::Mesh(a) => a,
        }
    }
}

/// A link visual ready to be logged: its pose in the link frame and its shape.
pub(crate) struct Visual {
    /// Pose of the shape in the link frame (with the mesh scale, if any).
    pub(crate) origin: Transform3D,
    /// The shape.
    pub(crate) shape: Shape3D,
}

/// Converts a URDF visual. `source_dir` is the URDF's folder and `packages` the robot's package
/// search path (for meshes, [`resolve_mesh`]). The error says why a visual cannot be shown (an
/// unreadable mesh).
pub(crate) fn visual(
    geometry: &Geometry,
    source_dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<Visual, String> {
    let c = color(geometry.color.unwrap_or(DEFAULT_COLOR));
    let mut origin = rigid(&geometry.origin);
    let shape = match &geometry.shape {
        Shape::Box { size } => Shape3D::Box(
            Boxes3D::from_sizes([[size[0] as f32, size[1] as f32, size[2] as f32]])
                .with_colors([c])
                .with_fill_mode(FillMode::Solid),
        ),
        Shape::Cylinder { radius, length } => Shape3D::Cylinder(
            Cylinders3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_colors([c])
                .with_fill_mode(FillMode::Solid),
        ),
        Shape::Capsule { radius, length } => Shape3D::Capsule(
            Capsules3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_translations([[0.0, 0.0, -(*length as f32) / 2.0]])
                .with_colors([c])
                .with_fill_mode(FillMode::Solid),
        ),
        Shape::Sphere { radius } => Shape3D::Sphere(
            Ellipsoids3D::from_radii([*radius as f32])
                .with_colors([c])
                .with_fill_mode(FillMode::Solid),
        ),
        Shape::Mesh { filename, scale } => {
            let path = resolve_mesh(filename, source_dir, packages).map_err(|e| e.to_string())?;
            let ext = path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            if !ext.as_deref().is_some_and(|e| MESH_FORMATS.contains(&e)) {
                return Err(format!(
                    "mesh {}: format not supported by Rerun (use glb, gltf, obj or stl)",
                    path.display()
                ));
            }
            let asset = Asset3D::from_file_path(&path)
                .map_err(|e| format!("mesh {}: {e}", path.display()))?;
            origin = Transform3D::from_translation_rotation_scale(
                vec3(&geometry.origin.p),
                quaternion(&geometry.origin.r),
                [scale[0] as f32, scale[1] as f32, scale[2] as f32],
            );
            Shape3D::Mesh(asset.with_albedo_factor(c.0))
        }
    };
    Ok(Visual { origin, shape })
}

/// A scene box (stand) posed in the world: solid, in its own colour.
pub(crate) fn scene_box(item: &BoxItem) -> Boxes3D {
    Boxes3D::from_centers_and_sizes(
        [vec3(&item.pose.p)],
        [[
            item.size[0] as f32,
            item.size[1] as f32,
            item.size[2] as f32,
        ]],
    )
    .with_quaternions([quaternion(&item.pose.r)])
    .with_colors([color(item.color)])
    .with_fill_mode(FillMode::Solid)
}

/// The payload's shape centred on its own frame (its pose is logged per tick).
pub(crate) fn payload_box(item: &BoxItem) -> Boxes3D {
    Boxes3D::from_sizes([[
        item.size[0] as f32,
        item.size[1] as f32,
        item.size[2] as f32,
    ]])
    .with_colors([color(item.color)])
    .with_fill_mode(FillMode::Solid)
}

/// The ground: a thin box whose top face lies at `layout.ground_z` (m), covering the world
/// origin and every stand with [`GROUND_MARGIN`] around them.
pub(crate) fn ground(layout: &SceneLayout) -> Boxes3D {
    let h = GROUND_THICKNESS;
    let (mut lo, mut hi) = ([0.0f64; 2], [0.0f64; 2]);
    // Every corner of every stand, turned by its rotation (a panel's box is tilted).
    for c in layout.stands.iter().flat_map(BoxItem::corners) {
        for k in 0..2 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let size = [
        hi[0] - lo[0] + 2.0 * GROUND_MARGIN,
        hi[1] - lo[1] + 2.0 * GROUND_MARGIN,
    ];
    Boxes3D::from_centers_and_sizes(
        [[
            centre[0] as f32,
            centre[1] as f32,
            (layout.ground_z - h / 2.0) as f32,
        ]],
        [[size[0] as f32, size[1] as f32, h as f32]],
    )
    .with_colors([color(GROUND_COLOR)])
    .with_fill_mode(FillMode::Solid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use uam_model::math::rotation_zyx;

    #[test]
    fn quaternion_matches_the_rotation() {
        let r = rotation_zyx(0.3, -0.4, 1.2);
        let q = quaternion(&r).xyzw();
        let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[3] as f64,
            q[0] as f64,
            q[1] as f64,
            q[2] as f64,
        ));
        assert!((uq.to_rotation_matrix().matrix() - r).norm() < 1e-6);
    }

    #[test]
    fn unreadable_or_unsupported_meshes_are_reported_not_logged() {
        let mesh = |filename: &str| Geometry {
            name: None,
            origin: Transform::identity(),
            shape: Shape::Mesh {
                filename: filename.into(),
                scale: [1.0; 3],
            },
            color: None,
        };
        let dir = Path::new("/nonexistent-uam-meshes");
        let err = visual(&mesh("arm.dae"), Some(dir), &PackagePath::default())
            .err()
            .expect("dae refused");
        assert!(err.contains("not supported"), "{err}");
        let err = visual(&mesh("arm.stl"), Some(dir), &PackagePath::default())
            .err()
            .expect("missing file");
        assert!(err.contains("arm.stl"), "{err}");
    }
}
