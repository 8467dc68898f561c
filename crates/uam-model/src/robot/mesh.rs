//! The one reader of URDF mesh files: STL (ASCII and binary), OBJ and Collada (`.dae`) through
//! the `mesh-loader` crate, into one triangle list with the URDF's `scale` applied.
//!
//! Every mesh a robot names is read once, at load ([`super::check_meshes`]), and kept in the
//! model ([`MeshSet`]): the engine builds its convex-hull colliders from it, the recorder and
//! the renderer draw it, and none of them reads the file again. A mesh that does not parse,
//! holds no triangle, has a non-finite vertex or an index past its vertices, or holds more than
//! [`MAX_MESH_TRIANGLES`] triangles is refused with a [`MeshProblem`]; the file's size is
//! bounded by [`super::MAX_MESH_BYTES`] before it is read. An OBJ's material library is not
//! read (the URDF's `<material>` colours the mesh).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;

use super::{Geometry, Shape};

/// The most triangles one mesh file may hold (a detailed robot link has 10^4 to 10^5; a hull
/// of millions of points would take seconds to build).
pub const MAX_MESH_TRIANGLES: usize = 2_000_000;

/// A mesh's triangles in the frame of its `<visual>` or `<collision>` origin (m), the URDF's
/// `scale` applied.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m, geometry frame), every one finite.
    pub vertices: Vec<Vector3<f64>>,
    /// Three indices into `vertices` per triangle, in the file's winding; at least one.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// The corners of the axis-aligned box around the vertices (m, geometry frame): (lowest,
    /// highest) coordinate on each axis.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        (lo, hi)
    }
}

/// What is wrong with a mesh file's content.
#[derive(Debug, thiserror::Error)]
pub enum MeshProblem {
    /// The file is not a regular file, cannot be read, or is too large ([`crate::input`]).
    #[error("{0}")]
    Input(crate::input::InputProblem),
    /// The file does not parse as STL, OBJ or Collada (what `mesh-loader` reported).
    #[error("does not parse as a mesh: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// The file parsed but holds no triangle.
    #[error("holds no triangle")]
    Empty,
    /// A vertex (after scaling) is not finite.
    #[error("has a non-finite vertex {index} ({x}, {y}, {z})")]
    NonFinite {
        /// Its index in the merged vertex list.
        index: usize,
        /// Its coordinates (m).
        x: f64,
        /// See `x`.
        y: f64,
        /// See `x`.
        z: f64,
    },
    /// A triangle names a vertex that does not exist.
    #[error("has a triangle with vertex index {index}, but only {count} vertices")]
    BadIndex {
        /// The index.
        index: u32,
        /// The number of vertices.
        count: usize,
    },
    /// More triangles than [`MAX_MESH_TRIANGLES`].
    #[error("holds {count} triangles, more than the limit of {limit}")]
    TooManyTriangles {
        /// How many it holds.
        count: usize,
        /// [`MAX_MESH_TRIANGLES`].
        limit: usize,
    },
}

/// A mesh file that could not be read into triangles.
#[derive(Debug, thiserror::Error)]
#[error("mesh {}: {problem}", path.display())]
pub struct MeshError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub problem: MeshProblem,
}

/// Reads the mesh file `path` (STL, OBJ or Collada, by its extension, else by its first bytes)
/// into one triangle list, every vertex multiplied by `scale` per axis; at most
/// [`super::MAX_MESH_BYTES`] bytes and [`MAX_MESH_TRIANGLES`] triangles.
pub fn read_mesh(path: &Path, scale: [f64; 3]) -> Result<TriangleMesh, MeshError> {
    let error = |problem| MeshError {
        path: path.to_path_buf(),
        problem,
    };
    let bytes = crate::input::read_bytes_at_most(path, super::MAX_MESH_BYTES)
        .map_err(|p| error(MeshProblem::Input(p)))?;
    parse_mesh(&bytes, path, scale).map_err(error)
}

/// [`read_mesh`] on the file's bytes; `path` names the format (its extension).
pub fn parse_mesh(bytes: &[u8], path: &Path, scale: [f64; 3]) -> Result<TriangleMesh, MeshProblem> {
    // No other file is read: an OBJ's `mtllib` gets an error, which mesh-loader ignores.
    let no_other_file = |_: &Path| -> std::io::Result<Vec<u8>> {
        Err(std::io::Error::other("uam reads no material library"))
    };
    let scene = mesh_loader::Loader::default()
        .load_from_slice_with_reader(bytes, path, no_other_file)
        .map_err(|e| MeshProblem::Parse {
            message: e.to_string(),
        })?;
    let count: usize = scene.meshes.iter().map(|m| m.faces.len()).sum();
    if count > MAX_MESH_TRIANGLES {
        return Err(MeshProblem::TooManyTriangles {
            count,
            limit: MAX_MESH_TRIANGLES,
        });
    }
    let mut vertices = Vec::new();
    let mut triangles = Vec::with_capacity(count);
    for m in &scene.meshes {
        let base = vertices.len();
        for f in &m.faces {
            let mut t = [0u32; 3];
            for (k, &i) in f.iter().enumerate() {
                if i as usize >= m.vertices.len() {
                    return Err(MeshProblem::BadIndex {
                        index: i,
                        count: m.vertices.len(),
                    });
                }
                t[k] = u32::try_from(base + i as usize).map_err(|_| {
                    MeshProblem::TooManyTriangles {
                        count,
                        limit: MAX_MESH_TRIANGLES,
                    }
                })?;
            }
            triangles.push(t);
        }
        vertices.extend(m.vertices.iter().map(|v| {
            Vector3::new(
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            )
        }));
    }
    if triangles.is_empty() {
        return Err(MeshProblem::Empty);
    }
    if let Some((index, v)) = vertices
        .iter()
        .enumerate()
        .find(|(_, v)| !v.iter().all(|c| c.is_finite()))
    {
        return Err(MeshProblem::NonFinite {
            index,
            x: v.x,
            y: v.y,
            z: v.z,
        });
    }
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}

/// The meshes a robot's links name, each read once per file name and scale at load.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshSet {
    meshes: Vec<(String, [f64; 3], Arc<TriangleMesh>)>,
}

impl MeshSet {
    /// The triangles of `geometry` if it is a mesh this set holds (`None` for a primitive, or
    /// for a model built from texts, whose meshes were not read).
    pub fn of(&self, geometry: &Geometry) -> Option<&Arc<TriangleMesh>> {
        let Shape::Mesh { filename, scale } = &geometry.shape else {
            return None;
        };
        self.get(filename, *scale)
    }

    /// The triangles of the mesh `filename` (as the URDF writes it) at `scale`.
    pub fn get(&self, filename: &str, scale: [f64; 3]) -> Option<&Arc<TriangleMesh>> {
        self.meshes
            .iter()
            .find(|(f, s, _)| f == filename && *s == scale)
            .map(|(_, _, m)| m)
    }

    /// Whether it holds no mesh.
    pub fn is_empty(&self) -> bool {
        self.meshes.is_empty()
    }

    /// How many distinct meshes (file name and scale) it holds.
    pub fn len(&self) -> usize {
        self.meshes.len()
    }

    /// Adds the triangles of `filename` at `scale` (read by [`read_mesh`]).
    pub(crate) fn insert(&mut self, filename: &str, scale: [f64; 3], mesh: TriangleMesh) {
        self.meshes
            .push((filename.to_owned(), scale, Arc::new(mesh)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CUBE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
        f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n\
        f 4 1 5\nf 4 5 8\n";

    #[test]
    fn an_obj_cube_is_read_with_its_scale() {
        let m = parse_mesh(CUBE_OBJ.as_bytes(), Path::new("c.obj"), [2.0, 3.0, 0.5]).unwrap();
        assert_eq!(m.triangles.len(), 12);
        let (lo, hi) = m.bounds();
        assert_eq!(lo, Vector3::zeros());
        assert_eq!(hi, Vector3::new(2.0, 3.0, 0.5));
    }

    #[test]
    fn empty_garbled_and_non_finite_meshes_are_refused() {
        let e = parse_mesh(b"solid e\nendsolid e\n", Path::new("e.stl"), [1.0; 3]).unwrap_err();
        assert!(matches!(e, MeshProblem::Empty), "{e}");
        let e = parse_mesh(b"<COLLADA><oops", Path::new("g.dae"), [1.0; 3]).unwrap_err();
        assert!(matches!(e, MeshProblem::Parse { .. }), "{e}");
        let e = parse_mesh(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            Path::new("t.obj"),
            [f64::INFINITY, 1.0, 1.0],
        )
        .unwrap_err();
        // Vertex 0 is 0 * inf = NaN.
        assert!(matches!(e, MeshProblem::NonFinite { index: 0, .. }), "{e}");
    }
}
