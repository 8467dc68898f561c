//! URDF meshes: the check that every `<mesh filename=...>` exists (where it lies is
//! [`super::package_path`]'s).

use std::path::Path;

use super::package_path::{PackagePath, resolve_mesh};
use super::{Link, Shape};
use crate::error::ModelError;

/// The largest mesh file a robot may name (bytes): a mesh is read whole by the recorder, and
/// a detailed robot's meshes are a few MB each.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Every mesh of every link must lie in a package that `packages` (or the URDF's folder
/// `source_dir`) holds ([`resolve_mesh`]), exist, be a regular file (a link to one counts) and hold at
/// most [`MAX_MESH_BYTES`]; visual meshes that do are returned as warnings (the video renderer
/// draws only boxes, cylinders, capsules and spheres).
pub(crate) fn check_meshes(
    links: &[Link],
    source_dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<Vec<String>, ModelError> {
    let mut warnings = Vec::new();
    for link in links {
        for (element, geometries) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for g in geometries {
                let Shape::Mesh { filename, .. } = &g.shape else {
                    continue;
                };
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
                if element == "visual" {
                    warnings.push(format!(
                        "link `{}`: visual mesh `{filename}` is not drawn by the video renderer \
                         (it draws box, cylinder, capsule and sphere only)",
                        link.name
                    ));
                }
            }
        }
    }
    Ok(warnings)
}
