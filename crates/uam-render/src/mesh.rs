//! Triangle meshes of the URDF visuals (primitives, and mesh files from the model's triangles),
//! the ground and the force arrows.
//!
//! Every mesh is built once, in its own frame (m), with outward normals and counter-clockwise
//! front faces; colours are per vertex, linear RGBA.

use bytemuck::{Pod, Zeroable};
use nalgebra::Vector3;
use uam_model::Transform;
use uam_model::robot::TriangleMesh;

/// Segments around a cylinder, capsule, cone or sphere.
const SEGMENTS: usize = 32;
/// Latitude rings of a sphere or a capsule cap (per hemisphere).
const RINGS: usize = 8;

/// One vertex as the vertex shader reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position (m, mesh frame).
    pub position: [f32; 3],
    /// Unit outward normal (mesh frame).
    pub normal: [f32; 3],
    /// Linear RGBA colour.
    pub color: [f32; 4],
}

/// An indexed triangle list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Whether the mesh has no triangles.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Appends `other`'s triangles.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// The mesh moved by the rigid transform `t` (positions and normals).
    pub fn transformed(mut self, t: &Transform) -> Mesh {
        for v in &mut self.vertices {
            let p = t.apply(&Vector3::from(v.position.map(f64::from)));
            let n = t.r * Vector3::from(v.normal.map(f64::from));
            v.position = [p.x as f32, p.y as f32, p.z as f32];
            v.normal = [n.x as f32, n.y as f32, n.z as f32];
        }
        self
    }

    fn push(&mut self, position: Vector3<f64>, normal: Vector3<f64>, color: [f32; 4]) -> u32 {
        let i = self.vertices.len() as u32;
        self.vertices.push(Vertex {
            position: [position.x as f32, position.y as f32, position.z as f32],
            normal: [normal.x as f32, normal.y as f32, normal.z as f32],
            color,
        });
        i
    }

    /// A quad `a b c d` (counter-clockwise seen from where `normal` points).
    fn quad(&mut self, corners: [Vector3<f64>; 4], normal: Vector3<f64>, color: [f32; 4]) {
        let i: Vec<u32> = corners
            .iter()
            .map(|c| self.push(*c, normal, color))
            .collect();
        self.indices
            .extend_from_slice(&[i[0], i[1], i[2], i[0], i[2], i[3]]);
    }
}

/// A box with full side lengths `size` (m), centred on the origin.
pub fn cuboid(size: [f64; 3], color: [f32; 4]) -> Mesh {
    let h = Vector3::from(size) * 0.5;
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let mut n = Vector3::zeros();
            n[axis] = sign;
            // Two tangents u, v with u x v = n.
            let u_axis = (axis + 1) % 3;
            let v_axis = (axis + 2) % 3;
            let mut u = Vector3::zeros();
            u[u_axis] = h[u_axis];
            let mut v = Vector3::zeros();
            v[v_axis] = h[v_axis] * sign;
            let c = n.component_mul(&h);
            m.quad([c - u - v, c + u - v, c + u + v, c - u + v], n, color);
        }
    }
    m
}

/// A cylinder of `radius` and `length` (m) along the local z axis, centred on the origin,
/// with both caps.
pub fn cylinder(radius: f64, length: f64, color: [f32; 4]) -> Mesh {
    frustum(radius, radius, -0.5 * length, 0.5 * length, true, color)
}

/// A cone of base `radius` (m) at `z = 0` and apex at `z = height`, with its base cap.
pub fn cone(radius: f64, height: f64, color: [f32; 4]) -> Mesh {
    frustum(radius, 0.0, 0.0, height, true, color)
}

/// A truncated cone along z from radius `r0` at `z0` to `r1` at `z1`.
fn frustum(r0: f64, r1: f64, z0: f64, z1: f64, caps: bool, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    let slope = (r0 - r1) / (z1 - z0);
    for k in 0..SEGMENTS {
        let a0 = angle(k);
        let a1 = angle(k + 1);
        let n0 = Vector3::new(a0.cos(), a0.sin(), slope).normalize();
        let n1 = Vector3::new(a1.cos(), a1.sin(), slope).normalize();
        let p = |a: f64, r: f64, z: f64| Vector3::new(r * a.cos(), r * a.sin(), z);
        let i0 = m.push(p(a0, r0, z0), n0, color);
        let i1 = m.push(p(a1, r0, z0), n1, color);
        let i2 = m.push(p(a1, r1, z1), n1, color);
        let i3 = m.push(p(a0, r1, z1), n0, color);
        m.indices.extend_from_slice(&[i0, i1, i2, i0, i2, i3]);
    }
    if caps {
        for (r, z, sign) in [(r0, z0, -1.0), (r1, z1, 1.0)] {
            if r > 0.0 {
                disc_into(&mut m, r, z, sign, color);
            }
        }
    }
    m
}

/// A flat disc of `radius` at height `z`, facing `+z` (`sign = 1`) or `-z` (`sign = -1`).
fn disc_into(m: &mut Mesh, radius: f64, z: f64, sign: f64, color: [f32; 4]) {
    let n = Vector3::new(0.0, 0.0, sign);
    let centre = m.push(Vector3::new(0.0, 0.0, z), n, color);
    let first = m.vertices.len() as u32;
    for k in 0..SEGMENTS {
        let a = angle(k);
        m.push(
            Vector3::new(radius * a.cos(), radius * a.sin(), z),
            n,
            color,
        );
    }
    for k in 0..SEGMENTS as u32 {
        let a = first + k;
        let b = first + (k + 1) % SEGMENTS as u32;
        if sign > 0.0 {
            m.indices.extend_from_slice(&[centre, a, b]);
        } else {
            m.indices.extend_from_slice(&[centre, b, a]);
        }
    }
}

/// A URDF mesh's triangles (m, geometry frame, its scale applied), flat-shaded: three
/// vertices per triangle, each with the triangle's normal by its winding (counter-clockwise
/// seen from where it points), so the edges of a CAD mesh stay sharp.
pub fn triangles(mesh: &TriangleMesh, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    m.vertices.reserve(3 * mesh.triangles.len());
    m.indices.reserve(3 * mesh.triangles.len());
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let n = (b - a)
            .cross(&(c - a))
            .try_normalize(0.0)
            .unwrap_or_else(Vector3::z);
        for p in [a, b, c] {
            let i = m.push(p, n, color);
            m.indices.push(i);
        }
    }
    m
}

/// A flat disc of `radius` (m) in the xy plane facing `+z`.
pub fn disc(radius: f64, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    disc_into(&mut m, radius, 0.0, 1.0, color);
    m
}

/// A sphere of `radius` (m) centred on the origin.
pub fn sphere(radius: f64, color: [f32; 4]) -> Mesh {
    capsule(radius, 0.0, color)
}

/// A capsule along the local z axis: a cylinder of `radius` and `length` (m, the cylindrical
/// part) closed by two hemispheres, centred on the origin. `length = 0` is a sphere.
pub fn capsule(radius: f64, length: f64, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    // Latitudes from the north pole to the south pole, the equator twice: once on the upper
    // hemisphere (shifted up by length/2), once on the lower (shifted down). The band between
    // the two equator rings is the cylinder.
    let mut rings: Vec<(f64, f64)> = Vec::new();
    for i in 0..=RINGS {
        rings.push((
            std::f64::consts::FRAC_PI_2 * (1.0 - i as f64 / RINGS as f64),
            0.5 * length,
        ));
    }
    for i in 0..=RINGS {
        rings.push((
            -std::f64::consts::FRAC_PI_2 * i as f64 / RINGS as f64,
            -0.5 * length,
        ));
    }
    let stride = SEGMENTS as u32 + 1;
    for &(lat, shift) in &rings {
        for k in 0..=SEGMENTS {
            let a = angle(k);
            let n = Vector3::new(lat.cos() * a.cos(), lat.cos() * a.sin(), lat.sin());
            m.push(n * radius + Vector3::new(0.0, 0.0, shift), n, color);
        }
    }
    for r in 0..rings.len() as u32 - 1 {
        for k in 0..SEGMENTS as u32 {
            let a = r * stride + k;
            let b = a + stride;
            // Ring r is above ring r + 1: (a, b, b+1) and (a, b+1, a+1) face outward.
            m.indices.extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
        }
    }
    m
}

/// A ground square of side `2 * half_extent` (m) centred on `(cx, cy)` at height `z`,
/// facing `+z`: two triangles (the renderer draws its checker pattern per pixel).
pub fn ground(cx: f64, cy: f64, z: f64, half_extent: f64, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    let (xa, xb) = (cx - half_extent, cx + half_extent);
    let (ya, yb) = (cy - half_extent, cy + half_extent);
    m.quad(
        [
            Vector3::new(xa, ya, z),
            Vector3::new(xb, ya, z),
            Vector3::new(xb, yb, z),
            Vector3::new(xa, yb, z),
        ],
        Vector3::z(),
        color,
    );
    m
}

fn angle(k: usize) -> f64 {
    2.0 * std::f64::consts::PI * (k % SEGMENTS) as f64 / SEGMENTS as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    const WHITE: [f32; 4] = [1.0; 4];

    /// Signed volume by the divergence theorem: positive iff faces wind counter-clockwise
    /// seen from outside; it also checks the size.
    fn volume(m: &Mesh) -> f64 {
        m.indices
            .chunks(3)
            .map(|t| {
                let p = |i: u32| Vector3::from(m.vertices[i as usize].position.map(f64::from));
                p(t[0]).dot(&p(t[1]).cross(&p(t[2]))) / 6.0
            })
            .sum()
    }

    /// A stand is drawn as `cuboid(size).transformed(pose)` (`scene.rs`): for a turned panel
    /// every vertex is one of the box's corners (`BoxItem::corners`, which the engine's
    /// collider shares) and every corner is drawn.
    #[test]
    fn a_turned_box_is_drawn_at_its_corners() {
        let pose = Transform::new(
            uam_model::math::rotation_zyx(0.4, -0.7, 1.1),
            Vector3::new(0.3, -0.2, 0.9),
        );
        let size = [0.5, 0.3, 0.02];
        let corners = uam_model::record::box_corners(&pose, size);
        let m = cuboid(size, WHITE).transformed(&pose);
        let near = |p: &Vector3<f64>, c: &Vector3<f64>| (p - c).norm() < 1e-6;
        for v in &m.vertices {
            let p = Vector3::from(v.position.map(f64::from));
            assert!(
                corners.iter().any(|c| near(&p, c)),
                "vertex {p:?} is no corner"
            );
        }
        for c in &corners {
            let drawn = m
                .vertices
                .iter()
                .any(|v| near(&Vector3::from(v.position.map(f64::from)), c));
            assert!(drawn, "corner {c:?} is not drawn");
        }
    }

    #[test]
    fn closed_primitives_enclose_their_volume_with_outward_faces() {
        let b = volume(&cuboid([0.2, 0.3, 0.4], WHITE));
        assert!((b - 0.024).abs() < 1e-6, "box {b}");
        let c = volume(&cylinder(0.1, 0.5, WHITE));
        let exact = std::f64::consts::PI * 0.01 * 0.5;
        assert!(c > 0.0 && (c - exact).abs() / exact < 0.01, "cylinder {c}");
        let s = volume(&sphere(0.1, WHITE));
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1e-3;
        assert!(s > 0.0 && (s - exact).abs() / exact < 0.05, "sphere {s}");
        let k = volume(&capsule(0.1, 0.2, WHITE));
        let exact = exact + std::f64::consts::PI * 0.01 * 0.2;
        assert!(k > 0.0 && (k - exact).abs() / exact < 0.05, "capsule {k}");
        let n = volume(&cone(0.1, 0.3, WHITE));
        let exact = std::f64::consts::PI * 0.01 * 0.3 / 3.0;
        assert!(n > 0.0 && (n - exact).abs() / exact < 0.01, "cone {n}");
    }

    /// The OBJ cube fixture (a unit cube wound counter-clockwise from outside), drawn: its
    /// volume is 1 and every normal is unit and points out of the face it shades.
    #[test]
    fn a_mesh_file_is_drawn_as_its_triangles_with_outward_normals() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../uam-model/tests/fixtures/meshes/cube.obj");
        let cube = uam_model::robot::read_mesh(&path, [0.2, 0.3, 0.4]).unwrap();
        let m = triangles(&cube, WHITE);
        assert_eq!(m.indices.len(), 36);
        assert!((volume(&m) - 0.024).abs() < 1e-6, "{}", volume(&m));
        for v in &m.vertices {
            let n = Vector3::from(v.normal.map(f64::from));
            let p = Vector3::from(v.position.map(f64::from));
            assert!((n.norm() - 1.0).abs() < 1e-6);
            assert!(n.dot(&p) > 0.0, "normal {n} at {p}");
        }
    }

    #[test]
    fn normals_are_unit_and_point_outward() {
        for m in [
            cuboid([0.2, 0.3, 0.4], WHITE),
            cylinder(0.1, 0.5, WHITE),
            capsule(0.1, 0.2, WHITE),
        ] {
            for v in &m.vertices {
                let n = Vector3::from(v.normal.map(f64::from));
                let p = Vector3::from(v.position.map(f64::from));
                assert!((n.norm() - 1.0).abs() < 1e-5);
                assert!(n.dot(&p) > 0.0);
            }
        }
    }
}
