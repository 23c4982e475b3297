//! Resolving mesh references: relative paths, `file://` and `package://NAME/...`.
//!
//! urdf-rs's `expand_package_path` shells out to rospack and panics without ROS, so
//! packages are found here, in this order: an explicit `--package NAME=DIR`, an
//! ancestor folder of the URDF named NAME or holding a `package.xml` whose `<name>`
//! is NAME (or containing such a folder), then `ROS_PACKAGE_PATH`.

use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};

#[derive(Clone, Debug, Default)]
pub struct PackageMap {
    explicit: HashMap<String, PathBuf>,
    ros_package_path: Vec<PathBuf>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ResolveError {
    /// `package://NAME` where no folder for NAME was found.
    UnknownPackage {
        package: String,
    },
    /// A URI scheme we do not read (http://, model://, ...).
    UnsupportedScheme {
        scheme: String,
    },
    Empty,
}

impl std::fmt::Display for ResolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ResolveError::UnknownPackage { package } => write!(
                f,
                "package `{package}` not found beside or above the URDF, in --package, or in ROS_PACKAGE_PATH"
            ),
            ResolveError::UnsupportedScheme { scheme } => {
                write!(f, "`{scheme}://` references cannot be read from disk")
            }
            ResolveError::Empty => write!(f, "empty filename"),
        }
    }
}

impl PackageMap {
    /// `explicit` are `--package NAME=DIR` pairs; `ros_package_path` is the
    /// `ROS_PACKAGE_PATH` value if set (colon-separated roots searched recursively
    /// a few levels deep for a matching folder or package.xml).
    pub fn new(explicit: Vec<(String, PathBuf)>, ros_package_path: Option<&str>) -> PackageMap {
        PackageMap {
            explicit: explicit.into_iter().collect(),
            ros_package_path: ros_package_path
                .map(|v| {
                    std::env::split_paths(v)
                        .filter(|p| !p.as_os_str().is_empty())
                        .collect()
                })
                .unwrap_or_default(),
        }
    }

    pub fn from_env(explicit: Vec<(String, PathBuf)>) -> PackageMap {
        PackageMap::new(explicit, std::env::var("ROS_PACKAGE_PATH").ok().as_deref())
    }

    /// Folders the user named (`--package` and `ROS_PACKAGE_PATH` roots): meshes
    /// there are trusted even outside the asset folder. Packages found by searching
    /// upward from the URDF are not: that search can reach any ancestor (`/etc`).
    pub fn trusted_roots(&self) -> impl Iterator<Item = &Path> {
        self.explicit
            .values()
            .chain(self.ros_package_path.iter())
            .map(PathBuf::as_path)
    }

    /// Turns a `<mesh filename>` into a path on disk. The file may still be missing.
    pub fn resolve(&self, filename: &str, urdf_dir: &Path) -> Result<PathBuf, ResolveError> {
        let filename = filename.trim();
        if filename.is_empty() {
            return Err(ResolveError::Empty);
        }
        if let Some(rest) = filename.strip_prefix("package://") {
            let (package, tail) = rest.split_once('/').unwrap_or((rest, ""));
            let root = self.package_root(package, urdf_dir).ok_or_else(|| {
                ResolveError::UnknownPackage {
                    package: package.to_string(),
                }
            })?;
            return Ok(root.join(tail));
        }
        if let Some(rest) = filename.strip_prefix("file://") {
            let p = PathBuf::from(rest);
            return Ok(if p.is_absolute() { p } else { urdf_dir.join(p) });
        }
        if let Some((scheme, _)) = filename.split_once("://") {
            return Err(ResolveError::UnsupportedScheme {
                scheme: scheme.to_string(),
            });
        }
        let p = PathBuf::from(filename);
        Ok(if p.is_absolute() { p } else { urdf_dir.join(p) })
    }

    fn package_root(&self, package: &str, urdf_dir: &Path) -> Option<PathBuf> {
        if let Some(p) = self.explicit.get(package) {
            return Some(p.clone());
        }
        for dir in urdf_dir.ancestors() {
            if dir.file_name().is_some_and(|n| n == package) || declares_package(dir, package) {
                return Some(dir.to_path_buf());
            }
            let candidate = dir.join(package);
            if candidate.is_dir() {
                return Some(candidate);
            }
        }
        self.ros_package_path
            .iter()
            .find_map(|root| find_package_below(root, package, 3))
    }
}

fn declares_package(dir: &Path, package: &str) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("package.xml")) else {
        return false;
    };
    let Ok(doc) = roxmltree::Document::parse(&text) else {
        return false;
    };
    doc.root_element()
        .children()
        .find(|c| c.has_tag_name("name"))
        .and_then(|n| n.text())
        .is_some_and(|n| n.trim() == package)
}

fn find_package_below(root: &Path, package: &str, depth: usize) -> Option<PathBuf> {
    if root.file_name().is_some_and(|n| n == package) || declares_package(root, package) {
        return Some(root.to_path_buf());
    }
    if depth == 0 {
        return None;
    }
    let mut entries: Vec<_> = std::fs::read_dir(root)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    entries
        .into_iter()
        .filter(|p| p.is_dir())
        .find_map(|p| find_package_below(&p, package, depth - 1))
}

/// Lexically normalises `a/b/../c` to `a/c` (no filesystem access, so it also works
/// for files that do not exist).
pub fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// Whether `path` lies inside `root` once `..` are resolved (symlinks are not followed).
pub fn is_inside(path: &Path, root: &Path) -> bool {
    normalize(path).starts_with(normalize(root))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_relative_file_and_package_paths() {
        let dir = tempfile::tempdir().unwrap();
        let pkg = dir.path().join("my_robot");
        std::fs::create_dir_all(pkg.join("urdf")).unwrap();
        let urdf_dir = pkg.join("urdf");
        let map = PackageMap::new(vec![], None);
        assert_eq!(
            map.resolve("m.stl", &urdf_dir).unwrap(),
            urdf_dir.join("m.stl")
        );
        assert_eq!(
            map.resolve("file:///x/m.stl", &urdf_dir).unwrap(),
            PathBuf::from("/x/m.stl")
        );
        assert_eq!(
            map.resolve("package://my_robot/meshes/a.dae", &urdf_dir)
                .unwrap(),
            pkg.join("meshes/a.dae")
        );
        assert_eq!(
            map.resolve("package://nope/a.dae", &urdf_dir),
            Err(ResolveError::UnknownPackage {
                package: "nope".into()
            })
        );
        let explicit = PackageMap::new(vec![("nope".into(), PathBuf::from("/opt/nope"))], None);
        assert_eq!(
            explicit.resolve("package://nope/a.dae", &urdf_dir).unwrap(),
            PathBuf::from("/opt/nope/a.dae")
        );
        assert!(matches!(
            map.resolve("http://x/a.stl", &urdf_dir),
            Err(ResolveError::UnsupportedScheme { .. })
        ));
    }

    #[test]
    fn finds_packages_by_package_xml_and_ros_package_path() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("src/whatever");
        std::fs::create_dir_all(root.join("urdf")).unwrap();
        std::fs::write(
            root.join("package.xml"),
            "<package><name>fancy</name></package>",
        )
        .unwrap();
        let map = PackageMap::new(vec![], None);
        assert_eq!(
            map.resolve("package://fancy/m.stl", &root.join("urdf"))
                .unwrap(),
            root.join("m.stl")
        );
        let elsewhere = tempfile::tempdir().unwrap();
        let ros = PackageMap::new(vec![], Some(dir.path().to_str().unwrap()));
        assert_eq!(
            ros.resolve("package://fancy/m.stl", elsewhere.path())
                .unwrap(),
            root.join("m.stl")
        );
    }

    #[test]
    fn detects_escapes_lexically() {
        assert!(is_inside(Path::new("/a/b/c/../d.stl"), Path::new("/a/b")));
        assert!(!is_inside(
            Path::new("/a/b/../../../etc/passwd"),
            Path::new("/a/b")
        ));
    }
}
