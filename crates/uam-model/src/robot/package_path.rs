//! ROS package paths: where a URDF's mesh URI (`package://NAME/rest`, `file://PATH` or a plain
//! path) lies. The one resolver of every place that reads a mesh's file (the loaders' mesh
//! check, the recorder; docs/robot.md, "Meshes and package paths").
//!
//! `package://NAME/rest` is searched in the folders of a [`PackagePath`], in order: the
//! command line's `--package-path`, then `ROS_PACKAGE_PATH` (colon-separated, as ROS 1), then
//! the robot data file's `package_paths` (relative to the data file's folder). In a folder
//! `DIR` the package is `DIR/NAME` where that is a folder, or `DIR` itself where `DIR` is the
//! package: its `package.xml` has `<name>NAME</name>`, or its own name is `NAME`. Last comes
//! the URDF's own folder, read as the package (what uam did before package paths, and what the
//! bundled robot and a robot whose meshes sit beside its URDF rely on): it holds the package
//! where `URDF_DIR/rest` exists or where it is the package by the rule above. A package found
//! nowhere is [`ModelError::PackageNotFound`], naming the package, the URI and every folder
//! searched.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use crate::error::ModelError;

/// The environment variable of ROS 1's package search path (folders separated by `:`).
pub const ROS_PACKAGE_PATH: &str = "ROS_PACKAGE_PATH";

/// The folders where `package://NAME/...` is searched, in order (the URDF's own folder, the
/// fallback, is not one of them: [`resolve_mesh`] adds it last).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PackagePath {
    dirs: Vec<PathBuf>,
}

impl PackagePath {
    /// Exactly these folders, in this order.
    pub fn new(dirs: Vec<PathBuf>) -> Self {
        Self { dirs }
    }

    /// The command line's folders `cli`, then those of `ROS_PACKAGE_PATH` in this process's
    /// environment ([`Self::from_parts`]).
    pub fn from_env(cli: &[PathBuf]) -> Self {
        Self::from_parts(cli, std::env::var_os(ROS_PACKAGE_PATH).as_deref())
    }

    /// `cli`, then the folders of `ros_package_path` (a `ROS_PACKAGE_PATH` value: folders
    /// separated by `:`, empty entries skipped).
    pub fn from_parts(cli: &[PathBuf], ros_package_path: Option<&OsStr>) -> Self {
        let mut dirs = cli.to_vec();
        if let Some(v) = ros_package_path {
            dirs.extend(std::env::split_paths(v).filter(|p| !p.as_os_str().is_empty()));
        }
        Self { dirs }
    }

    /// These folders, then a robot data file's `package_paths`, each relative to the folder
    /// of `data_path` (an absolute one as it is).
    pub fn then_data_file(&self, data_path: &Path, package_paths: &[PathBuf]) -> Self {
        let base = data_path.parent().unwrap_or_else(|| Path::new(""));
        let mut dirs = self.dirs.clone();
        dirs.extend(package_paths.iter().map(|p| base.join(p)));
        Self { dirs }
    }

    /// The folders, in search order.
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The folder of package `name`: in the first folder of the search path that has it
    /// (`DIR/name`, or `DIR` where it is the package).
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        self.dirs.iter().find_map(|dir| {
            let inside = dir.join(name);
            if inside.is_dir() {
                Some(inside)
            } else if dir.is_dir() && is_package(dir, name) {
                Some(dir.clone())
            } else {
                None
            }
        })
    }
}

/// Whether the folder `dir` is package `name`: its `package.xml` names it, or the folder has
/// that name.
fn is_package(dir: &Path, name: &str) -> bool {
    if dir.file_name() == Some(OsStr::new(name)) {
        return true;
    }
    crate::input::read_text(&dir.join("package.xml"))
        .ok()
        .is_some_and(|xml| package_xml_name(&xml) == Some(name))
}

/// The `<name>` of a ROS `package.xml` (its first `<name>` element, trimmed).
fn package_xml_name(xml: &str) -> Option<&str> {
    let start = xml.find("<name>")? + "<name>".len();
    let len = xml[start..].find("</name>")?;
    Some(xml[start..start + len].trim())
}

/// Where the URDF mesh `filename` lies: `file://PATH` and plain paths against `source_dir`
/// (the URDF's folder; the working directory where `None`; an absolute path as it is),
/// `package://NAME/rest` in package `NAME` found by `packages`, else in `source_dir` as the
/// module says. Only whether the package's folder exists is checked here, not the file.
pub fn resolve_mesh(
    filename: &str,
    source_dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<PathBuf, ModelError> {
    let base = source_dir.unwrap_or_else(|| Path::new("."));
    if let Some(rest) = filename.strip_prefix("file://") {
        return Ok(base.join(rest));
    }
    let Some(uri) = filename.strip_prefix("package://") else {
        return Ok(base.join(filename));
    };
    let (name, rest) = uri.split_once('/').unwrap_or((uri, ""));
    if let Some(dir) = packages.find(name) {
        return Ok(dir.join(rest));
    }
    let fallback = base.join(rest);
    if fallback.exists() || is_package(base, name) {
        return Ok(fallback);
    }
    let mut searched = packages.dirs.clone();
    searched.push(base.to_path_buf());
    Err(ModelError::PackageNotFound {
        package: name.to_owned(),
        uri: filename.to_owned(),
        searched,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty folder under the system's temporary folder.
    fn tmp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "uam-package-path-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn touch(path: &Path) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, "solid m\nendsolid m\n").unwrap();
    }

    const URI: &str = "package://example-robot-data/robots/x/meshes/a.dae";

    #[test]
    fn a_package_is_the_folder_of_its_name_inside_a_search_folder() {
        let root = tmp("inside");
        let (urdf_dir, share) = (root.join("urdf"), root.join("share"));
        std::fs::create_dir_all(&urdf_dir).unwrap();
        touch(&share.join("example-robot-data/robots/x/meshes/a.dae"));
        let p = PackagePath::new(vec![share.clone()]);
        assert_eq!(
            resolve_mesh(URI, Some(&urdf_dir), &p).unwrap(),
            share.join("example-robot-data/robots/x/meshes/a.dae")
        );
    }

    #[test]
    fn a_search_folder_is_the_package_by_its_package_xml_or_its_own_name() {
        let root = tmp("itself");
        let urdf_dir = root.join("urdf");
        std::fs::create_dir_all(&urdf_dir).unwrap();
        // package.xml names it (the folder's own name is another).
        let by_xml = root.join("erd_checkout");
        std::fs::create_dir_all(&by_xml).unwrap();
        std::fs::write(
            by_xml.join("package.xml"),
            "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> example-robot-data </name>\n</package>\n",
        )
        .unwrap();
        assert_eq!(
            resolve_mesh(
                URI,
                Some(&urdf_dir),
                &PackagePath::new(vec![by_xml.clone()])
            )
            .unwrap(),
            by_xml.join("robots/x/meshes/a.dae")
        );
        // A package.xml naming another package does not make it this one.
        let other = root.join("other");
        std::fs::create_dir_all(&other).unwrap();
        std::fs::write(
            other.join("package.xml"),
            "<package><name>example_robot_data</name></package>",
        )
        .unwrap();
        assert!(resolve_mesh(URI, Some(&urdf_dir), &PackagePath::new(vec![other])).is_err());
        // The folder's own name.
        let named = root.join("example-robot-data");
        std::fs::create_dir_all(&named).unwrap();
        assert_eq!(
            resolve_mesh(URI, Some(&urdf_dir), &PackagePath::new(vec![named.clone()])).unwrap(),
            named.join("robots/x/meshes/a.dae")
        );
    }

    #[test]
    fn the_command_line_comes_before_ros_package_path_before_the_data_file() {
        let root = tmp("order");
        let [cli, env_a, env_b, data] =
            ["cli", "env_a", "env_b", "data"].map(|d| root.join(d).join("example-robot-data"));
        for d in [&cli, &env_a, &env_b, &data] {
            std::fs::create_dir_all(d).unwrap();
        }
        let parent = |d: &PathBuf| d.parent().unwrap().to_path_buf();
        let env = std::env::join_paths([parent(&env_a), PathBuf::new(), parent(&env_b)]).unwrap();
        let data_file = root.join("robot.toml");
        let full = PackagePath::from_parts(&[parent(&cli)], Some(&env))
            .then_data_file(&data_file, &[PathBuf::from("data")]);
        assert_eq!(
            full.dirs(),
            [parent(&cli), parent(&env_a), parent(&env_b), parent(&data)],
            "the empty entry of ROS_PACKAGE_PATH is skipped"
        );
        let dir = Some(root.as_path());
        assert_eq!(
            resolve_mesh(URI, dir, &full).unwrap(),
            cli.join("robots/x/meshes/a.dae")
        );
        let no_cli = PackagePath::from_parts(&[], Some(&env))
            .then_data_file(&data_file, &[PathBuf::from("data")]);
        assert_eq!(
            resolve_mesh(URI, dir, &no_cli).unwrap(),
            env_a.join("robots/x/meshes/a.dae")
        );
        // A folder without the package is passed over for the next.
        let skip = PackagePath::new(vec![root.join("nowhere"), parent(&env_b)]);
        assert_eq!(
            resolve_mesh(URI, dir, &skip).unwrap(),
            env_b.join("robots/x/meshes/a.dae")
        );
    }

    #[test]
    fn the_data_files_package_paths_are_relative_to_its_folder() {
        let root = tmp("data");
        let data_dir = root.join("robots/mine");
        touch(&data_dir.join("../../vendor/example-robot-data/robots/x/meshes/a.dae"));
        let p = PackagePath::default().then_data_file(
            &data_dir.join("mine.toml"),
            &[PathBuf::from("../../vendor"), root.join("absolute")],
        );
        assert_eq!(p.dirs()[0], data_dir.join("../../vendor"));
        assert_eq!(
            p.dirs()[1],
            root.join("absolute"),
            "an absolute folder stays as it is"
        );
        let found = resolve_mesh(URI, Some(&root.join("elsewhere")), &p).unwrap();
        assert!(found.is_file(), "{}", found.display());
        assert_eq!(
            found,
            data_dir.join("../../vendor/example-robot-data/robots/x/meshes/a.dae")
        );
    }

    #[test]
    fn the_urdfs_folder_is_the_last_resort_as_before() {
        let root = tmp("fallback");
        touch(&root.join("meshes/a.stl"));
        // Found nowhere on the path, the file beside the URDF is the one (the old reading).
        let p = PackagePath::new(vec![root.join("nowhere")]);
        assert_eq!(
            resolve_mesh("package://anything/meshes/a.stl", Some(&root), &p).unwrap(),
            root.join("meshes/a.stl")
        );
        // A package found on the path wins over the file beside the URDF.
        let share = root.join("share");
        std::fs::create_dir_all(share.join("anything")).unwrap();
        assert_eq!(
            resolve_mesh(
                "package://anything/meshes/a.stl",
                Some(&root),
                &PackagePath::new(vec![share.clone()])
            )
            .unwrap(),
            share.join("anything/meshes/a.stl")
        );
        // Plain and file:// paths are the URDF folder's, whatever the path.
        assert_eq!(
            resolve_mesh("meshes/b.stl", Some(&root), &p).unwrap(),
            root.join("meshes/b.stl")
        );
        assert_eq!(
            resolve_mesh("file:///abs/b.stl", Some(&root), &p).unwrap(),
            Path::new("/abs/b.stl")
        );
    }

    #[test]
    fn a_package_found_nowhere_names_the_package_the_uri_and_every_folder() {
        let root = tmp("missing");
        let (a, b) = (root.join("a"), root.join("b"));
        std::fs::create_dir_all(&a).unwrap();
        let e = resolve_mesh(
            URI,
            Some(&root),
            &PackagePath::new(vec![a.clone(), b.clone()]),
        )
        .unwrap_err();
        match &e {
            ModelError::PackageNotFound {
                package,
                uri,
                searched,
            } => {
                assert_eq!(package, "example-robot-data");
                assert_eq!(uri, URI);
                assert_eq!(searched, &[a.clone(), b.clone(), root.clone()]);
            }
            other => panic!("expected PackageNotFound, got {other}"),
        }
        assert_eq!(
            e.to_string(),
            format!(
                "package `example-robot-data` (in {URI}) not found in: {}, {}, {} (set --package-path or ROS_PACKAGE_PATH)",
                a.display(),
                b.display(),
                root.display()
            )
        );
    }
}
