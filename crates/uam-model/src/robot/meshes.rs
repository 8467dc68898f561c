//! URDF meshes: the check that every `<mesh filename=...>` exists and parses (where it lies
//! is [`super::package_path`]'s, how it is read [`super::mesh`]'s).

use std::path::Path;

use super::mesh::{MeshSet, read_mesh};
use super::package_path::{PackagePath, resolve_mesh};
use super::{Link, Shape};
use crate::error::ModelError;

/// The largest mesh file a robot may name (bytes): a mesh is read whole at load, and a
/// detailed robot's meshes are a few MB each.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Every mesh of every link must lie in a package that `packages` (or the URDF's folder
/// `source_dir`) holds ([`resolve_mesh`]), exist, be a regular file (a link to one counts),
/// hold at most [`MAX_MESH_BYTES`], and parse into triangles ([`read_mesh`], else
/// [`ModelError::InvalidMesh`]); the triangles are returned, read once per file name and
/// scale. A robot without meshes reads nothing.
pub(crate) fn check_meshes(
    links: &[Link],
    source_dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<MeshSet, ModelError> {
    let mut meshes = MeshSet::default();
    for link in links {
        for (element, geometries) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for g in geometries {
                let Shape::Mesh { filename, scale } = &g.shape else {
                    continue;
                };
                if meshes.get(filename, *scale).is_some() {
                    continue;
                }
                let path = resolve_mesh(filename, source_dir, packages)?;
                let bad = |problem: String| ModelError::BadMesh {
                    link: link.name.clone(),
                    element,
                    filename: filename.clone(),
                    path: path.clone(),
                    problem,
                };
                let meta = match std::fs::metadata(&path) {
                    Ok(m) => m,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                        return Err(ModelError::MissingMesh {
                            link: link.name.clone(),
                            element,
                            filename: filename.clone(),
                            path,
                        });
                    }
                    Err(e) => return Err(bad(format!("cannot be read: {e}"))),
                };
                if !meta.is_file() {
                    let what = if meta.is_dir() {
                        "a folder"
                    } else {
                        "not a regular file (a FIFO, a socket or a device)"
                    };
                    return Err(bad(format!("is {what}, not a mesh file")));
                }
                if meta.len() > MAX_MESH_BYTES {
                    return Err(bad(format!(
                        "holds {} bytes, more than the limit of {MAX_MESH_BYTES} ({} MiB)",
                        meta.len(),
                        MAX_MESH_BYTES >> 20
                    )));
                }
                let mesh = read_mesh(&path, *scale).map_err(|e| ModelError::InvalidMesh {
                    link: link.name.clone(),
                    element,
                    filename: filename.clone(),
                    path: path.clone(),
                    problem: Box::new(e.problem),
                })?;
                meshes.insert(filename, *scale, mesh);
            }
        }
    }
    Ok(meshes)
}
