//! What is drawn: the static meshes of a robot and a scene layout, and their per-frame poses.
//!
//! Everything comes from the URDF ([`RobotModel`]) and the plain records
//! ([`SceneLayout`], [`Frame`]); link poses follow from a frame's `q` and gripper opening by
//! [`uam_model::kinematics::link_poses`].

use nalgebra::{Matrix4, Rotation3, Vector3};
use uam_model::kinematics::{base_transform, link_poses};
use uam_model::record::{Frame, SceneLayout};
use uam_model::robot::Shape;
use uam_model::{RobotModel, Transform};

use crate::config::ArrowScale;
use crate::mesh::{self, Mesh};

/// Colour of the thrust arrows (sRGB).
const THRUST_COLOR: [f32; 4] = [1.0, 0.80, 0.10, 1.0];
/// Colour of the wind arrow (sRGB).
const WIND_COLOR: [f32; 4] = [0.10, 0.80, 0.95, 1.0];
/// Fallback link colours (sRGB) where the URDF gives no material: hull, arm, finger.
const HULL_COLOR: [f32; 4] = [0.25, 0.27, 0.30, 1.0];
const ARM_COLOR: [f32; 4] = [0.95, 0.55, 0.10, 1.0];
const FINGER_COLOR: [f32; 4] = [0.20, 0.70, 0.35, 1.0];
/// Ground checker colours (sRGB).
pub(crate) const GROUND_COLORS: [[f32; 4]; 2] = [[0.78, 0.80, 0.76, 1.0], [0.62, 0.66, 0.60, 1.0]];
/// Ground half side (m): the far plane is 200 m, so the ground reaches the horizon.
const GROUND_HALF: f64 = 150.0;
/// Side of a checker tile (m).
pub(crate) const GROUND_TILE: f64 = 0.5;
/// Blob shadow under the drone: radius (m), darkest alpha, height where it fades out (m).
const SHADOW_RADIUS: f64 = 0.28;
const SHADOW_ALPHA: f32 = 0.35;
const SHADOW_FADE: f64 = 8.0;
/// Arrow shapes (m): shaft radius, head radius, head length, for thrust and wind.
const THRUST_ARROW: [f64; 3] = [0.006, 0.014, 0.035];
const WIND_ARROW: [f64; 3] = [0.010, 0.024, 0.060];
/// Forces below this (N) draw no arrow.
const MIN_FORCE: f64 = 1e-3;

/// Where an object's pose comes from each frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Anchor {
    /// The ground plane (drawn with its own checker shader).
    Ground,
    /// Fixed in the world (stands).
    World,
    /// Rigidly attached to URDF link `i`.
    Link(usize),
    /// The payload box.
    Payload,
    /// Shaft or head of rotor `j`'s thrust arrow.
    Thrust { rotor: usize, head: bool },
    /// Shaft or head of the wind-force arrow.
    Wind { head: bool },
    /// The blob shadow under the drone.
    Shadow,
}

/// Which pipeline draws an object, in drawing order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Pass {
    /// Opaque lit meshes.
    Opaque,
    /// The ground, with a per-pixel, filtered checker pattern; depth-tested against the
    /// opaque objects but not written (so the translucent objects after it are not hidden by
    /// the ground, which nothing should be below anyway).
    Ground,
    /// Translucent meshes (alpha < 1), blended, without depth writes.
    Blended,
}

/// A drawable: a range of the shared index buffer and where its pose comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Object {
    pub(crate) first_index: u32,
    pub(crate) index_count: u32,
    pub(crate) anchor: Anchor,
    pub(crate) pass: Pass,
}

/// Per-object data the vertex shader reads.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Instance {
    /// Model matrix, column-major (mesh frame -> world).
    pub(crate) model: [[f32; 4]; 4],
    /// Linear RGBA multiplier of the vertex colours.
    pub(crate) tint: [f32; 4],
}

/// The static geometry of a robot in a scene.
#[derive(Debug, Clone)]
pub(crate) struct SceneModel {
    /// All meshes, concatenated.
    pub(crate) mesh: Mesh,
    /// The drawables, opaque first.
    pub(crate) objects: Vec<Object>,
    /// Points the fixed camera frames (stand and payload corners, m, world).
    pub(crate) bounds: Vec<Vector3<f64>>,
    /// What could not be drawn (URDF meshes whose triangles the model does not hold).
    pub(crate) warnings: Vec<String>,
    rotor_positions: [Vector3<f64>; 4],
    layout: SceneLayout,
    arrows: ArrowScale,
}

impl SceneModel {
    /// Builds the meshes of `robot` (its URDF visuals) and `layout` (ground, stands, payload).
    pub(crate) fn new(robot: &RobotModel, layout: &SceneLayout, arrows: ArrowScale) -> Self {
        let mut b = Builder::default();
        let mut warnings = Vec::new();
        let mut bounds = Vec::new();

        let ground = mesh::ground(0.0, 0.0, layout.ground_z, GROUND_HALF, [1.0; 4]);
        b.add(&ground, Anchor::Ground, Pass::Ground);
        // The stands, in one mesh.
        let mut world = Mesh::default();
        for stand in &layout.stands {
            let color = to_linear(stand.color);
            world.append(&mesh::cuboid(stand.size, color).transformed(&stand.pose));
            bounds.extend(box_corners(&stand.pose, stand.size));
        }
        b.add(&world, Anchor::World, Pass::Opaque);

        for (i, link) in robot.links.iter().enumerate() {
            let mut opaque = Mesh::default();
            let mut blended = Mesh::default();
            for (k, visual) in link.visuals.iter().enumerate() {
                let color = to_linear(visual.color.unwrap_or_else(|| fallback_color(&link.name)));
                let shape = match &visual.shape {
                    Shape::Box { size } => mesh::cuboid(*size, color),
                    Shape::Cylinder { radius, length } => mesh::cylinder(*radius, *length, color),
                    Shape::Capsule { radius, length } => mesh::capsule(*radius, *length, color),
                    Shape::Sphere { radius } => mesh::sphere(*radius, color),
                    Shape::Mesh { filename, .. } => match robot.meshes.of(visual) {
                        Some(triangles) => mesh::triangles(triangles, color),
                        None => {
                            let name = visual.name.clone().unwrap_or_else(|| k.to_string());
                            let w = format!(
                                "link `{}` visual `{name}`: mesh `{filename}` is not drawn \
                                 (its triangles were not read: the robot was built from texts)",
                                link.name
                            );
                            log::warn!("{w}");
                            warnings.push(w);
                            continue;
                        }
                    },
                };
                let shape = shape.transformed(&visual.origin);
                if color[3] < 1.0 {
                    blended.append(&shape);
                } else {
                    opaque.append(&shape);
                }
            }
            b.add(&opaque, Anchor::Link(i), Pass::Opaque);
            b.add(&blended, Anchor::Link(i), Pass::Blended);
        }

        if let Some(payload) = &layout.payload {
            let color = to_linear(payload.color);
            let pass = if color[3] < 1.0 {
                Pass::Blended
            } else {
                Pass::Opaque
            };
            b.add(&mesh::cuboid(payload.size, color), Anchor::Payload, pass);
            bounds.extend(box_corners(&payload.pose, payload.size));
        }

        let white = [1.0; 4];
        for rotor in 0..4 {
            let [r, rh, lh] = THRUST_ARROW;
            let shaft = Anchor::Thrust { rotor, head: false };
            b.add(&mesh::cylinder(r, 1.0, white), shaft, Pass::Opaque);
            let head = Anchor::Thrust { rotor, head: true };
            b.add(&mesh::cone(rh, lh, white), head, Pass::Opaque);
        }
        let [r, rh, lh] = WIND_ARROW;
        let shaft = Anchor::Wind { head: false };
        b.add(&mesh::cylinder(r, 1.0, white), shaft, Pass::Opaque);
        b.add(
            &mesh::cone(rh, lh, white),
            Anchor::Wind { head: true },
            Pass::Opaque,
        );
        let shadow = mesh::disc(SHADOW_RADIUS, [0.0, 0.0, 0.0, 1.0]);
        b.add(&shadow, Anchor::Shadow, Pass::Blended);

        b.objects.sort_by_key(|o| o.pass);
        SceneModel {
            mesh: b.mesh,
            objects: b.objects,
            bounds,
            warnings,
            rotor_positions: robot.rotors.rotors.each_ref().map(|r| r.position),
            layout: layout.clone(),
            arrows,
        }
    }

    /// The pose and tint of every object at `frame` (indexed like `objects`); `None` hides it.
    pub(crate) fn instances(
        &self,
        robot: &RobotModel,
        frame: &Frame,
        out: &mut Vec<Option<Instance>>,
    ) {
        out.clear();
        let links = link_poses(robot, &frame.q, frame.gripper);
        let base = base_transform(&frame.q);
        let white = [1.0; 4];
        for o in &self.objects {
            let inst = match o.anchor {
                Anchor::Ground | Anchor::World => Some(instance(&Matrix4::identity(), white)),
                Anchor::Link(i) => links.get(i).map(|t| instance(&rigid(t), white)),
                Anchor::Payload => {
                    let pose = frame
                        .payload
                        .or_else(|| self.layout.payload.as_ref().map(|p| p.pose));
                    pose.map(|t| instance(&rigid(&t), white))
                }
                Anchor::Thrust { rotor, head } => {
                    let start = base.apply(&self.rotor_positions[rotor]);
                    let force = base.r * Vector3::z() * frame.u[rotor];
                    arrow(start, force, self.arrows.thrust, THRUST_ARROW[2], head)
                        .map(|m| instance(&m, to_linear(THRUST_COLOR)))
                }
                Anchor::Wind { head } => {
                    let force = frame.wind_force;
                    // Drawn so that it points at the drone's centre (where the wind acts).
                    let len = force.norm() * self.arrows.wind;
                    let start = base.p - force.normalize() * len;
                    arrow(start, force, self.arrows.wind, WIND_ARROW[2], head)
                        .map(|m| instance(&m, to_linear(WIND_COLOR)))
                }
                Anchor::Shadow => {
                    let h = base.p.z - self.layout.ground_z;
                    let alpha = SHADOW_ALPHA * (1.0 - (h / SHADOW_FADE).clamp(0.0, 1.0)) as f32;
                    (h > 0.0 && alpha > 0.0).then(|| {
                        let m = Matrix4::new_translation(&Vector3::new(
                            base.p.x,
                            base.p.y,
                            self.layout.ground_z + 0.003,
                        ));
                        instance(&m, [1.0, 1.0, 1.0, alpha])
                    })
                }
            };
            out.push(inst.filter(|i| i.model.iter().flatten().all(|v| v.is_finite())));
        }
    }
}

#[derive(Default)]
struct Builder {
    mesh: Mesh,
    objects: Vec<Object>,
}

impl Builder {
    fn add(&mut self, m: &Mesh, anchor: Anchor, pass: Pass) {
        if m.is_empty() {
            return;
        }
        let first_index = self.mesh.indices.len() as u32;
        self.mesh.append(m);
        self.objects.push(Object {
            first_index,
            index_count: m.indices.len() as u32,
            anchor,
            pass,
        });
    }
}

/// The model matrix of an arrow part for `force` (N) drawn from `start` (m) at `scale` (m/N):
/// the shaft is a unit cylinder scaled along z, the head a cone of length `head_len` (scaled
/// down for short arrows). `None` for a negligible force.
fn arrow(
    start: Vector3<f64>,
    force: Vector3<f64>,
    scale: f64,
    head_len: f64,
    head: bool,
) -> Option<Matrix4<f64>> {
    let f = force.norm();
    let len = f * scale;
    if !(f > MIN_FORCE && len > 1e-4) {
        return None;
    }
    let dir = force / f;
    let rot = Rotation3::rotation_between(&Vector3::z(), &dir)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        .to_homogeneous();
    let head_len_drawn = head_len.min(0.5 * len);
    let shaft = len - head_len_drawn;
    if head {
        let s = head_len_drawn / head_len;
        Some(
            Matrix4::new_translation(&(start + dir * shaft))
                * rot
                * Matrix4::new_nonuniform_scaling(&Vector3::new(s, s, s)),
        )
    } else {
        // The unit cylinder spans z in [-0.5, 0.5]: shift it to [0, 1] first.
        Some(
            Matrix4::new_translation(&start)
                * rot
                * Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 1.0, shaft))
                * Matrix4::new_translation(&Vector3::new(0.0, 0.0, 0.5)),
        )
    }
}

fn rigid(t: &Transform) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&t.r);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&t.p);
    m
}

fn instance(m: &Matrix4<f64>, tint: [f32; 4]) -> Instance {
    let mut model = [[0.0f32; 4]; 4];
    for c in 0..4 {
        for r in 0..4 {
            model[c][r] = m[(r, c)] as f32;
        }
    }
    Instance { model, tint }
}

/// The eight corners of a box of full sides `size` at `pose` (m, world).
fn box_corners(pose: &Transform, size: [f64; 3]) -> [Vector3<f64>; 8] {
    uam_model::record::box_corners(pose, size)
}

fn fallback_color(link: &str) -> [f32; 4] {
    if link.contains("finger") {
        FINGER_COLOR
    } else if link == uam_model::robot::BASE_LINK {
        HULL_COLOR
    } else {
        ARM_COLOR
    }
}

/// sRGB colour (as written in URDF materials and scene files) to linear light, alpha kept.
///
/// Gamma 2 approximates the sRGB curve: the shader encodes with `sqrt`, which a CPU rasterizer
/// does much faster than an sRGB render target, and a fully lit surface shows its colour
/// exactly.
pub(crate) fn to_linear(c: [f32; 4]) -> [f32; 4] {
    let f = |v: f32| v.clamp(0.0, 1.0) * v.clamp(0.0, 1.0);
    [f(c[0]), f(c[1]), f(c[2]), c[3].clamp(0.0, 1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrows_have_the_scaled_length_and_direction() {
        let start = Vector3::new(1.0, 2.0, 3.0);
        let force = Vector3::new(0.0, 2.0, 0.0);
        let shaft = arrow(start, force, 0.1, 0.03, false).unwrap();
        let head = arrow(start, force, 0.1, 0.03, true).unwrap();
        // Shaft top (unit cylinder z = 0.5) at start + 0.17 y; head apex (cone z = 0.03) at 0.2.
        let top = shaft * nalgebra::Vector4::new(0.0, 0.0, 0.5, 1.0);
        assert!((top.xyz() - (start + Vector3::new(0.0, 0.17, 0.0))).norm() < 1e-12);
        let apex = head * nalgebra::Vector4::new(0.0, 0.0, 0.03, 1.0);
        assert!((apex.xyz() - (start + Vector3::new(0.0, 0.2, 0.0))).norm() < 1e-12);
        assert!(arrow(start, Vector3::zeros(), 0.1, 0.03, true).is_none());
        // Pointing straight down works too (rotation_between is degenerate there).
        let down = arrow(start, Vector3::new(0.0, 0.0, -1.0), 0.1, 0.03, true).unwrap();
        let apex = down * nalgebra::Vector4::new(0.0, 0.0, 0.03, 1.0);
        assert!((apex.xyz() - (start - Vector3::new(0.0, 0.0, 0.1))).norm() < 1e-12);
    }

    /// The distinct positions drawn for the base link (its opaque object), sorted, as bit
    /// patterns, with the number of indices drawn.
    fn base_positions(robot: &RobotModel) -> (Vec<[u32; 3]>, usize, Vec<String>) {
        let s = SceneModel::new(robot, &SceneLayout::default(), ArrowScale::default());
        let base = s
            .objects
            .iter()
            .find(|o| o.anchor == Anchor::Link(robot.base_link) && o.pass == Pass::Opaque)
            .expect("the base is drawn");
        let range = base.first_index as usize..(base.first_index + base.index_count) as usize;
        let mut p: Vec<[u32; 3]> = s.mesh.indices[range]
            .iter()
            .map(|&i| {
                s.mesh.vertices[i as usize]
                    .position
                    .map(|c| (c + 0.0).to_bits())
            })
            .collect();
        let drawn = p.len();
        p.sort_unstable();
        p.dedup();
        (p, drawn, s.warnings)
    }

    /// A copy of the bundled robot whose hull visual box is the unit-cube STL fixture scaled
    /// to the box draws the base link's triangles at the same points as the box (12 triangles
    /// for its 12), and warns of nothing.
    #[test]
    fn a_mesh_visual_is_drawn_where_the_box_it_replaces_is() {
        let dir = std::env::temp_dir().join(format!("uam-render-mesh-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        let bundled = uam_model::bundled_robot_path();
        let urdf = std::fs::read_to_string(&bundled).unwrap();
        let hull = r#"<geometry><box size="0.14 0.14 0.05"/></geometry>"#;
        let mesh =
            r#"<geometry><mesh filename="meshes/cube.stl" scale="0.14 0.14 0.05"/></geometry>"#;
        std::fs::write(dir.join("robot.urdf"), urdf.replacen(hull, mesh, 1)).unwrap();
        std::fs::copy(bundled.with_extension("toml"), dir.join("robot.toml")).unwrap();
        std::fs::copy(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../uam-model/tests/fixtures/meshes/cube.stl"),
            dir.join("meshes/cube.stl"),
        )
        .unwrap();
        let with_mesh = RobotModel::load(dir.join("robot.urdf")).unwrap();
        assert!(!with_mesh.meshes.is_empty());
        let (got, got_count, warnings) = base_positions(&with_mesh);
        assert!(warnings.is_empty(), "{warnings:?}");
        let (want, want_count, _) = base_positions(&RobotModel::load(&bundled).unwrap());
        assert_eq!(got, want);
        assert_eq!(got_count, want_count);
    }

    #[test]
    fn linear_colours_are_close_to_the_srgb_curve() {
        assert_eq!(to_linear([1.0, 0.0, 1.0, 0.5]), [1.0, 0.0, 1.0, 0.5]);
        // sRGB 0.5 is 0.214 linear; gamma 2 gives 0.25.
        assert!((to_linear([0.5, 0.5, 0.5, 1.0])[0] - 0.214).abs() < 0.04);
    }
}
