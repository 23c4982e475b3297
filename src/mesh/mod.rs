//! Triangle meshes and the loaders that read them from disk.
//!
//! Every loader returns geometry in the file's own length unit converted to
//! metres where the format says how (COLLADA `<unit meter>`), and in the URDF
//! convention of Z up (COLLADA `<up_axis>`, glTF's Y-up). Nothing is dropped at
//! load time: degenerate and non-finite triangles are kept so the checks can
//! report them; consumers that cannot use them filter them out themselves.

mod collada;
mod gltf;
mod obj;
pub mod primitive;
mod stl;
mod weld;

use glam::{Affine3A, Vec3, Vec3A};
use std::fmt;
use std::path::{Path, PathBuf};

pub use weld::weld_vertices;

/// An indexed triangle mesh in single precision (parry's and obvhs's precision).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Appends `other`, re-basing its indices.
    pub fn append(&mut self, other: &TriMesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }

    /// A copy with every vertex mapped through `transform`.
    pub fn transformed(&self, transform: &Affine3A) -> TriMesh {
        TriMesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| transform.transform_point3(*v))
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// A copy with every vertex mapped through `f` in double precision (similarity
    /// and rigid transforms built in f64).
    pub fn mapped(&self, f: impl Fn(glam::DVec3) -> glam::DVec3) -> TriMesh {
        TriMesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| f(v.as_dvec3()).as_vec3())
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Axis-aligned bounds of the finite vertices that triangles use, or `None` if there are none.
    pub fn aabb(&self) -> Option<(Vec3, Vec3)> {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut any = false;
        for t in &self.triangles {
            for &i in t {
                if let Some(v) = self.vertices.get(i as usize).filter(|v| v.is_finite()) {
                    lo = lo.min(*v);
                    hi = hi.max(*v);
                    any = true;
                }
            }
        }
        any.then_some((lo, hi))
    }

    /// The three corners of triangle `i`, or `None` when an index is out of range.
    pub fn corners(&self, i: usize) -> Option<[Vec3; 3]> {
        let t = self.triangles.get(i)?;
        Some([
            *self.vertices.get(t[0] as usize)?,
            *self.vertices.get(t[1] as usize)?,
            *self.vertices.get(t[2] as usize)?,
        ])
    }

    /// Total surface area (finite, in-range triangles only).
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .filter_map(|i| self.corners(i))
            .filter(|c| c.iter().all(|v| v.is_finite()))
            .map(|[a, b, c]| 0.5 * (b - a).cross(c - a).length() as f64)
            .sum()
    }
}

/// File formats the loaders understand, chosen by extension (case-insensitive).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    Obj,
    Stl,
    Collada,
    Gltf,
    Glb,
}

impl MeshFormat {
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "obj" => MeshFormat::Obj,
            "stl" => MeshFormat::Stl,
            "dae" => MeshFormat::Collada,
            "gltf" => MeshFormat::Gltf,
            "glb" => MeshFormat::Glb,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            MeshFormat::Obj => "OBJ",
            MeshFormat::Stl => "STL",
            MeshFormat::Collada => "COLLADA",
            MeshFormat::Gltf => "glTF",
            MeshFormat::Glb => "GLB",
        }
    }
}

/// What a loader read from one file.
#[derive(Clone, Debug, Default)]
pub struct LoadedMesh {
    pub mesh: TriMesh,
    /// Things worth telling the user that did not stop loading (missing .mtl, skipped
    /// non-triangle primitives, ...).
    pub notes: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum MeshErrorKind {
    NotFound,
    Unreadable(String),
    Unsupported(String),
    /// The file is there but malformed; `line` is 1-based when the format is line-oriented.
    Malformed {
        line: Option<usize>,
        reason: String,
    },
    /// Decoding stopped once the file's triangles passed `max` (what `--max-triangles`
    /// left for it); `read` is the count at that point, over `max`.
    OverBudget {
        read: usize,
        max: usize,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct MeshError {
    pub path: PathBuf,
    pub kind: MeshErrorKind,
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.path.display();
        match &self.kind {
            MeshErrorKind::NotFound => write!(f, "{p}: file not found"),
            MeshErrorKind::Unreadable(e) => write!(f, "{p}: cannot read: {e}"),
            MeshErrorKind::Unsupported(e) => write!(f, "{p}: unsupported mesh format: {e}"),
            MeshErrorKind::Malformed {
                line: Some(l),
                reason,
            } => write!(f, "{p}:{l}: {reason}"),
            MeshErrorKind::Malformed { line: None, reason } => write!(f, "{p}: {reason}"),
            MeshErrorKind::OverBudget { max, .. } => {
                write!(f, "{p}: more than {max} triangles; reading stopped there")
            }
        }
    }
}

impl std::error::Error for MeshError {}

impl MeshError {
    pub fn malformed(path: &Path, line: Option<usize>, reason: impl Into<String>) -> MeshError {
        MeshError {
            path: path.to_path_buf(),
            kind: MeshErrorKind::Malformed {
                line,
                reason: reason.into(),
            },
        }
    }
}

/// The rotation from a Y-up frame (glTF, COLLADA `Y_UP`) to URDF's Z up:
/// +90° about X, so +Y goes to +Z and +Z to -Y.
/// Built from exact axis columns rather than sin/cos of π/2, which leave 4e-8 residues.
pub fn y_up_to_z_up() -> Affine3A {
    Affine3A::from_cols(Vec3A::X, Vec3A::Z, -Vec3A::Y, Vec3A::ZERO)
}

/// The rotation from COLLADA's `X_UP` to Z up: -90° about Y, so +X goes to +Z and +Z to -X.
pub fn x_up_to_z_up() -> Affine3A {
    Affine3A::from_cols(Vec3A::Z, Vec3A::Y, -Vec3A::X, Vec3A::ZERO)
}

/// Node placements one scene may make (glTF nodes, COLLADA nodes and instances).
/// A node listed twice as a child at each of 64 levels is 2^64 placements of
/// nothing: no triangle budget stops that, this does. Real scenes place hundreds.
pub(crate) const MAX_PLACEMENTS: usize = 1 << 18;

/// How many triangles one decoder may produce. Checked before the triangles are
/// stored, so a file that passes it costs about the budget, whatever it claims.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget<'p> {
    path: &'p Path,
    max: usize,
}

impl<'p> Budget<'p> {
    /// No limit (unit tests of the decoders).
    #[cfg(test)]
    pub(crate) fn unlimited(path: &'p Path) -> Budget<'p> {
        Budget {
            path,
            max: usize::MAX,
        }
    }

    /// `Err(OverBudget)` when a mesh of `count` triangles would pass the budget.
    pub(crate) fn admit(&self, count: usize) -> Result<(), MeshError> {
        if count <= self.max {
            return Ok(());
        }
        Err(MeshError {
            path: self.path.to_path_buf(),
            kind: MeshErrorKind::OverBudget {
                read: count,
                max: self.max,
            },
        })
    }
}

/// Reads and decodes a mesh file. Never panics on malformed input.
pub fn load(path: &Path) -> Result<LoadedMesh, MeshError> {
    load_within(path, usize::MAX)
}

/// [`load`], stopping with [`MeshErrorKind::OverBudget`] as soon as the mesh
/// passes `max_triangles`; a binary STL over it is refused from its header,
/// before the file is read.
pub fn load_within(path: &Path, max_triangles: usize) -> Result<LoadedMesh, MeshError> {
    let format = MeshFormat::from_path(path).ok_or_else(|| MeshError {
        path: path.to_path_buf(),
        kind: MeshErrorKind::Unsupported(format!(
            "extension {:?} is not one of obj, stl, dae, gltf, glb",
            path.extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default()
        )),
    })?;
    let unreadable = |e: std::io::Error| MeshError {
        path: path.to_path_buf(),
        kind: if e.kind() == std::io::ErrorKind::NotFound {
            MeshErrorKind::NotFound
        } else {
            MeshErrorKind::Unreadable(e.to_string())
        },
    };
    let budget = Budget {
        path,
        max: max_triangles,
    };
    if format == MeshFormat::Stl {
        stl::admit_from_header(path, budget).map_err(unreadable)??;
    }
    let bytes = std::fs::read(path).map_err(unreadable)?;
    load_bytes_within(&bytes, format, path, max_triangles)
}

/// Other files the geometry of the mesh at `path` is read from: a `.gltf`'s
/// external buffers. An OBJ's `.mtl` is not one: materials change no result.
pub fn geometry_side_files(bytes: &[u8], format: MeshFormat, path: &Path) -> Vec<PathBuf> {
    match format {
        MeshFormat::Gltf | MeshFormat::Glb => gltf::external_buffers(bytes, path),
        MeshFormat::Obj | MeshFormat::Stl | MeshFormat::Collada => Vec::new(),
    }
}

/// Decodes mesh bytes; `path` names the file in errors and locates side files
/// (.mtl, external glTF buffers).
pub fn load_bytes(bytes: &[u8], format: MeshFormat, path: &Path) -> Result<LoadedMesh, MeshError> {
    load_bytes_within(bytes, format, path, usize::MAX)
}

/// [`load_bytes`] under a triangle budget (see [`load_within`]).
pub fn load_bytes_within(
    bytes: &[u8],
    format: MeshFormat,
    path: &Path,
    max_triangles: usize,
) -> Result<LoadedMesh, MeshError> {
    let budget = Budget {
        path,
        max: max_triangles,
    };
    match format {
        MeshFormat::Obj => obj::load(bytes, path, budget),
        MeshFormat::Stl => stl::load(bytes, path, budget),
        MeshFormat::Collada => collada::load(bytes, path, budget),
        MeshFormat::Gltf | MeshFormat::Glb => gltf::load(bytes, path, budget),
    }
}
