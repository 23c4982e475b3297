//! An asset: the URDF, its parsed model, the kinematic tree and every referenced mesh.

use super::kinematics::Kinematics;
use super::package::{PackageMap, ResolveError, is_inside};
use super::source::{Location, Source, Span};
use super::urdf::{self, Geometry, GeometryElement, GeometryRole, ParseIssue, Robot};
use crate::mesh::{self, LoadedMesh, MeshError, MeshErrorKind, TriMesh, primitive};
use glam::{Affine3A, DVec3, Vec3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    pub packages: PackageMap,
    /// Refuse to read mesh files outside the asset root.
    pub sandbox: bool,
    /// Mesh paths resolving outside this folder are reported; defaults to the parent
    /// of the URDF's folder, which admits the ROS `urdf/` + `meshes/` layout.
    pub asset_root: Option<PathBuf>,
    pub limits: Limits,
}

/// What one asset may cost (`--max-links`, `--max-triangles`): an untrusted upload
/// over them is refused (M012) before its meshes are read, or as soon as the
/// triangles read pass the limit, so memory stays bounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    pub max_links: usize,
    /// Triangles over every `<visual>` and `<collision>` reference (a mesh used
    /// twice counts twice: each reference holds its own posed copy).
    pub max_triangles: usize,
}

impl Default for Limits {
    /// Generous: PR2, the largest shared robot, has 82 links and 33,000 triangles;
    /// 20 M triangles take about 1.6 GB (81 bytes a triangle, measured on a 10 M
    /// triangle STL, whose 500 MB file is read whole besides).
    fn default() -> Self {
        Limits {
            max_links: 100_000,
            max_triangles: 20_000_000,
        }
    }
}

/// Which limit an asset went over.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OverLimit {
    /// `links` or `triangles`.
    pub what: &'static str,
    /// The count found; for triangles, the count when reading stopped.
    pub count: usize,
    pub max: usize,
    pub flag: &'static str,
    /// For triangles, the element whose geometry passed the limit.
    pub stopped_at: Option<StoppedAt>,
}

/// The `<visual>` or `<collision>` element being read when the triangles passed the limit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StoppedAt {
    pub link: usize,
    pub role: GeometryRole,
    /// The `<mesh>` element's span, or the geometry element's for a primitive.
    pub span: Span,
    /// The mesh's `filename` as the URDF gives it; `None` for a primitive.
    pub filename: Option<String>,
}

/// One `<visual>` or `<collision>` element's geometry, resolved and loaded.
#[derive(Clone, Debug)]
pub struct LinkGeometry {
    pub link: usize,
    pub role: GeometryRole,
    /// Index among the link's visuals or collisions.
    pub element: usize,
    pub span: Span,
    pub source: GeometrySource,
    /// Triangles in the link frame (origin and scale applied); `None` when the
    /// geometry could not be obtained.
    pub mesh: Option<Arc<TriMesh>>,
}

#[derive(Clone, Debug)]
pub enum GeometrySource {
    Primitive,
    Mesh {
        filename: String,
        span: Span,
        scale: DVec3,
        resolved: Result<PathBuf, ResolveError>,
        /// The file lies outside the asset root.
        escapes: bool,
        /// `None` when not attempted (unresolved, or refused by the sandbox).
        loaded: Option<Result<Arc<LoadedMesh>, MeshError>>,
    },
}

#[derive(Clone, Debug)]
pub struct Asset {
    pub path: PathBuf,
    pub asset_root: PathBuf,
    pub sandbox: bool,
    pub source: Source,
    pub robot: Option<Robot>,
    pub issues: Vec<ParseIssue>,
    pub kinematics: Option<Kinematics>,
    /// In link order (then visual before collision, then document order).
    pub geometry: Vec<LinkGeometry>,
    /// Set when the asset is over a [`Limits`]; its geometry is then left empty.
    pub over_limit: Option<OverLimit>,
}

/// The URDF itself could not be read (missing, a directory, permission denied).
#[derive(Debug)]
pub struct LoadError {
    pub path: PathBuf,
    pub reason: String,
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.reason)
    }
}

impl std::error::Error for LoadError {}

impl Asset {
    pub fn load(path: &Path, options: &LoadOptions) -> Result<Asset, LoadError> {
        let bytes = std::fs::read(path).map_err(|e| LoadError {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Ok(Asset::from_vec(path, bytes, options))
    }

    pub fn from_bytes(path: &Path, bytes: &[u8], options: &LoadOptions) -> Asset {
        Asset::from_vec(path, bytes.to_vec(), options)
    }

    fn from_vec(path: &Path, bytes: Vec<u8>, options: &LoadOptions) -> Asset {
        let (text, not_text) = decode(bytes);
        let (robot, mut issues) = match &not_text {
            Some(reason) => (
                None,
                vec![ParseIssue {
                    kind: urdf::IssueKind::NotText(reason.clone()),
                    span: Span::default(),
                    subject: super::Subject::Robot,
                }],
            ),
            None => urdf::parse(&text),
        };
        issues.sort_by_key(|i| i.span.start);
        // Absolute (lexically, no filesystem access), so that `m.urdf` given relative
        // to the working directory still has a parent folder to confine meshes to.
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let urdf_dir = abs(path)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let asset_root = options.asset_root.as_deref().map(abs).unwrap_or_else(|| {
            urdf_dir
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(&urdf_dir)
                .to_path_buf()
        });
        let kinematics = robot.as_ref().map(Kinematics::build);
        let mut asset = Asset {
            path: path.to_path_buf(),
            asset_root,
            sandbox: options.sandbox,
            source: Source::new(path, text),
            robot,
            issues,
            kinematics,
            geometry: Vec::new(),
            over_limit: None,
        };
        let links = asset.robot.as_ref().map_or(0, |r| r.links.len());
        if links > options.limits.max_links {
            asset.over_limit = Some(OverLimit {
                what: "links",
                count: links,
                max: options.limits.max_links,
                flag: "--max-links",
                stopped_at: None,
            });
            return asset;
        }
        match asset.load_geometry(&urdf_dir, options) {
            Ok(geometry) => asset.geometry = geometry,
            Err(over) => asset.over_limit = Some(over),
        }
        asset
    }

    pub fn location(&self, span: Span) -> Location {
        self.source.span_location(span)
    }

    /// Every element's geometry, or the limit it went over (then what was read is
    /// dropped at once).
    fn load_geometry(
        &self,
        urdf_dir: &Path,
        options: &LoadOptions,
    ) -> Result<Vec<LinkGeometry>, OverLimit> {
        let Some(robot) = &self.robot else {
            return Ok(Vec::new());
        };
        let max = options.limits.max_triangles;
        let mut triangles = 0usize;
        let mut cache: HashMap<PathBuf, Result<Arc<LoadedMesh>, MeshError>> = HashMap::new();
        let mut out = Vec::new();
        for (li, link) in robot.links.iter().enumerate() {
            let roles = [
                (GeometryRole::Visual, &link.visuals),
                (GeometryRole::Collision, &link.collisions),
            ];
            for (role, elements) in roles {
                for (ei, el) in elements.iter().enumerate() {
                    // The decoders stop once a mesh passes what is left of the limit.
                    let left = max - triangles;
                    let Some(g) = self
                        .element_geometry(li, role, ei, el, urdf_dir, options, left, &mut cache)
                    else {
                        continue;
                    };
                    let read = match mesh_error(&g) {
                        Some(MeshErrorKind::OverBudget { read, .. }) => Some(*read),
                        _ => g.mesh.as_ref().map(|m| m.triangle_count()),
                    };
                    triangles = triangles.saturating_add(read.unwrap_or(0));
                    if triangles > max {
                        let filename = match &g.source {
                            GeometrySource::Mesh { filename, span, .. } => {
                                Some((filename.clone(), *span))
                            }
                            GeometrySource::Primitive => None,
                        };
                        return Err(OverLimit {
                            what: "triangles",
                            count: triangles,
                            max,
                            flag: "--max-triangles",
                            stopped_at: Some(StoppedAt {
                                link: li,
                                role,
                                span: filename.as_ref().map_or(g.span, |(_, s)| *s),
                                filename: filename.map(|(f, _)| f),
                            }),
                        });
                    }
                    out.push(g);
                }
            }
        }
        Ok(out)
    }

    #[allow(clippy::too_many_arguments)]
    fn element_geometry(
        &self,
        link: usize,
        role: GeometryRole,
        element: usize,
        el: &GeometryElement,
        urdf_dir: &Path,
        options: &LoadOptions,
        max_triangles: usize,
        cache: &mut HashMap<PathBuf, Result<Arc<LoadedMesh>, MeshError>>,
    ) -> Option<LinkGeometry> {
        let geometry = el.geometry.as_ref()?;
        let origin = el.origin.to_affine();
        let (source, local, scale) = match geometry {
            Geometry::Mesh {
                filename,
                scale,
                span,
            } => {
                let resolved = options.packages.resolve(filename, urdf_dir);
                let is_package = filename.trim_start().starts_with("package://");
                let escapes = resolved.as_ref().is_ok_and(|p| {
                    let trusted =
                        is_package && options.packages.trusted_roots().any(|r| is_inside(p, r));
                    !trusted && !is_inside(p, &self.asset_root)
                });
                let loaded = match &resolved {
                    Ok(p) if !(escapes && options.sandbox) => Some(
                        cache
                            .entry(p.clone())
                            .or_insert_with(|| mesh::load_within(p, max_triangles).map(Arc::new))
                            .clone(),
                    ),
                    _ => None,
                };
                let local = loaded
                    .as_ref()
                    .and_then(|l| l.as_ref().ok())
                    .map(|l| l.mesh.clone());
                let source = GeometrySource::Mesh {
                    filename: filename.clone(),
                    span: *span,
                    scale: *scale,
                    resolved,
                    escapes,
                    loaded,
                };
                (source, local, *scale)
            }
            Geometry::Box { size } => (
                GeometrySource::Primitive,
                Some(primitive::cuboid(size.as_vec3())),
                DVec3::ONE,
            ),
            Geometry::Cylinder { radius, length } => (
                GeometrySource::Primitive,
                Some(primitive::cylinder(*radius as f32, *length as f32)),
                DVec3::ONE,
            ),
            Geometry::Sphere { radius } => (
                GeometrySource::Primitive,
                Some(primitive::sphere(*radius as f32)),
                DVec3::ONE,
            ),
            Geometry::Capsule { radius, length } => (
                GeometrySource::Primitive,
                Some(primitive::capsule(*radius as f32, *length as f32)),
                DVec3::ONE,
            ),
        };
        let mesh = local.map(|m| {
            let t = origin * glam::DAffine3::from_scale(scale);
            Arc::new(m.transformed(&to_f32(&t)))
        });
        Some(LinkGeometry {
            link,
            role,
            element,
            span: el.span,
            source,
            mesh,
        })
    }

    /// The box around every element's mesh with each link at `poses` (the corners
    /// of each mesh's own box, posed); `None` when nothing is placed.
    pub fn posed_bounds(&self, poses: &[Option<glam::DAffine3>]) -> Option<(DVec3, DVec3)> {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = -lo;
        for g in &self.geometry {
            let (Some(m), Some(Some(pose))) = (&g.mesh, poses.get(g.link)) else {
                continue;
            };
            let Some((a, b)) = m.aabb() else { continue };
            for c in 0..8 {
                let corner = DVec3::new(
                    if c & 1 == 0 { a.x } else { b.x } as f64,
                    if c & 2 == 0 { a.y } else { b.y } as f64,
                    if c & 4 == 0 { a.z } else { b.z } as f64,
                );
                let w = pose.transform_point3(corner);
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
        lo.is_finite().then_some((lo, hi))
    }

    /// Geometry of `link` in `role`, in the link frame.
    pub fn link_geometry(
        &self,
        link: usize,
        role: GeometryRole,
    ) -> impl Iterator<Item = &LinkGeometry> {
        // Sorted by link (see `geometry`), so a link's elements are found by bisection:
        // a per-link scan of every element was quadratic on scene-scale trees.
        let start = self.geometry.partition_point(|g| g.link < link);
        let end = start + self.geometry[start..].partition_point(|g| g.link == link);
        crate::work::steps(end - start + 1);
        self.geometry[start..end]
            .iter()
            .filter(move |g| g.role == role)
    }

    /// The link's collision geometry, or its visual geometry when it has no
    /// collision elements (`true` in the second field then).
    pub fn collision_mesh(&self, link: usize) -> (TriMesh, bool) {
        let has_collision = self
            .link_geometry(link, GeometryRole::Collision)
            .next()
            .is_some();
        let role = if has_collision {
            GeometryRole::Collision
        } else {
            GeometryRole::Visual
        };
        let mut m = TriMesh::default();
        for g in self.link_geometry(link, role) {
            if let Some(mesh) = &g.mesh {
                m.append(mesh);
            }
        }
        let from_visual = !has_collision && !m.is_empty();
        (m, from_visual)
    }

    pub fn link_mesh(&self, link: usize, role: GeometryRole) -> TriMesh {
        let mut m = TriMesh::default();
        for g in self.link_geometry(link, role) {
            if let Some(mesh) = &g.mesh {
                m.append(mesh);
            }
        }
        m
    }
}

/// The error a mesh element's file gave, if any.
fn mesh_error(g: &LinkGeometry) -> Option<&MeshErrorKind> {
    match &g.source {
        GeometrySource::Mesh {
            loaded: Some(Err(e)),
            ..
        } => Some(&e.kind),
        _ => None,
    }
}

pub fn to_f32(t: &glam::DAffine3) -> Affine3A {
    Affine3A::from_mat3_translation(t.matrix3.as_mat3(), t.translation.as_vec3())
}

/// Applies `t` to a point in double precision (for poses built in f64).
pub fn transform_point(t: &glam::DAffine3, p: Vec3) -> Vec3 {
    t.transform_point3(p.as_dvec3()).as_vec3()
}

/// The text, and why it is not usable text if it is not. Takes the bytes so that
/// valid UTF-8 becomes the text without a copy (42 MB for a 100,000-link chain).
fn decode(mut bytes: Vec<u8>) -> (String, Option<String>) {
    if let Some(pos) = bytes.iter().position(|&b| b == 0) {
        return (
            String::new(),
            Some(format!(
                "binary data (a NUL byte at offset {pos}); this is not an XML text file"
            )),
        );
    }
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    match String::from_utf8(bytes) {
        Ok(s) => (s, None),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            (
                String::from_utf8_lossy(e.as_bytes()).into_owned(),
                Some(format!(
                    "not valid UTF-8 (invalid byte at offset {valid}); URDF files must be UTF-8 text"
                )),
            )
        }
    }
}
