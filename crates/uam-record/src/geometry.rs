//! Shapes of the scene as Rerun archetypes: URDF link visuals, the ground, stands and the
//! payload; and the conversion of model transforms to Rerun transforms.
//!
//! Rerun's cylinders are centred on their origin along local +z, like URDF cylinders; Rerun's
//! capsules run from the origin to `+z * length`, so a URDF capsule (centred) is shifted by
//! `-length / 2`. Spheres become ellipsoids. Meshes (STL, OBJ, Collada) are logged as `Mesh3D`
//! from the triangles the model read at load (`RobotModel::meshes`, the URDF's scale applied),
//! with per-vertex normals; a mesh the model holds no triangles for (a model built from texts)
//! is skipped and reported.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rerun::components::FillMode;
use rerun::{
    AsComponents, Boxes3D, Capsules3D, Color, Cylinders3D, Ellipsoids3D, Mesh3D, Quaternion,
    Transform3D,
};
use uam_model::math::Transform;
use uam_model::record::{BoxItem, SceneLayout};
use uam_model::robot::{Geometry, MeshSet, Shape, TriangleMesh};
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
    /// A triangle mesh.
    Mesh(Mesh3D),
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
    /// Pose of the shape in the link frame.
    pub(crate) origin: Transform3D,
    /// The shape.
    pub(crate) shape: Shape3D,
}

/// Converts a URDF visual; a mesh's triangles come from `meshes` (the robot's, read at load).
/// The error says why a visual cannot be shown (a mesh whose triangles were not read).
pub(crate) fn visual(geometry: &Geometry, meshes: &MeshSet) -> Result<Visual, String> {
    let c = color(geometry.color.unwrap_or(DEFAULT_COLOR));
    let origin = rigid(&geometry.origin);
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
        Shape::Mesh { filename, .. } => {
            let mesh = meshes.of(geometry).ok_or_else(|| {
                format!("mesh `{filename}`: its triangles were not read (robot built from texts)")
            })?;
            Shape3D::Mesh(mesh3d(mesh).with_albedo_factor(c.0))
        }
    };
    Ok(Visual { origin, shape })
}

/// A triangle mesh as Rerun's `Mesh3D`: its vertices (m, geometry frame), triangles, and each
/// vertex's normal (the area-weighted mean of its triangles' normals).
pub(crate) fn mesh3d(mesh: &TriangleMesh) -> Mesh3D {
    let mut normals = vec![Vector3::zeros(); mesh.vertices.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        // Twice the triangle's area along its normal.
        let n = (b - a).cross(&(c - a));
        for &i in t {
            normals[i as usize] += n;
        }
    }
    let unit = |n: &Vector3<f64>| vec3(&n.try_normalize(0.0).unwrap_or_else(Vector3::z));
    Mesh3D::new(mesh.vertices.iter().map(vec3))
        .with_triangle_indices(mesh.triangles.iter().copied())
        .with_vertex_normals(normals.iter().map(unit))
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
    fn a_mesh_without_triangles_is_reported_not_logged() {
        let mesh = Geometry {
            name: None,
            origin: Transform::identity(),
            shape: Shape::Mesh {
                filename: "arm.dae".into(),
                scale: [1.0; 3],
            },
            color: None,
        };
        let err = visual(&mesh, &MeshSet::default())
            .err()
            .expect("no triangles");
        assert!(err.contains("arm.dae") && err.contains("not read"), "{err}");
    }
}
