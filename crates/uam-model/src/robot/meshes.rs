//! URDF meshes: where a `<mesh filename=...>` lies, and the check that every one exists.

use std::path::{Path, PathBuf};

use super::{Link, Shape};
use crate::error::ModelError;

/// Where a URDF mesh `filename` lies: `file://` stripped, `package://NAME/` read as the URDF's
/// folder `source_dir`, relative paths against `source_dir` (the working directory if `None`).
pub fn resolve_mesh(filename: &str, source_dir: Option<&Path>) -> PathBuf {
    let base = source_dir.unwrap_or_else(|| Path::new("."));
    if let Some(rest) = filename.strip_prefix("file://") {
        return base.join(rest);
    }
    if let Some(rest) = filename.strip_prefix("package://") {
        let inside = rest.split_once('/').map_or(rest, |(_, p)| p);
        return base.join(inside);
    }
    base.join(filename)
}

/// Every mesh of every link must exist; visual meshes that do are returned as warnings (the
/// video renderer draws only boxes, cylinders, capsules and spheres).
pub(super) fn check_meshes(
    links: &[Link],
    source_dir: Option<&Path>,
) -> Result<Vec<String>, ModelError> {
    let mut warnings = Vec::new();
    for link in links {
        for (element, geometries) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for g in geometries {
                let Shape::Mesh { filename, .. } = &g.shape else {
                    continue;
                };
                let path = resolve_mesh(filename, source_dir);
                if !path.is_file() {
                    return Err(ModelError::MissingMesh {
                        link: link.name.clone(),
                        element,
                        filename: filename.clone(),
                        path,
                    });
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
