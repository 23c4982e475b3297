//! Each link's mass properties as a simulator will use them: the declared `<inertial>`
//! when it is valid, otherwise computed from the collision geometry at a density.

use super::mass::MassProperties;
use crate::model::Asset;
use crate::model::urdf::{Geometry, GeometryRole, Inertial};
use glam::{DAffine3, DMat3, DVec3};
use serde::Serialize;

/// kg/m³: water, MuJoCo's default density, and in the range of wood and plastics.
pub const DEFAULT_DENSITY: f64 = 1000.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// The URDF's `<inertial>`, used as written.
    Declared,
    /// From the collision geometry (or the visual geometry when there is none).
    Computed,
    /// Neither a usable `<inertial>` nor any geometry: the link has no mass.
    None,
}

/// How a computed value was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    Declared,
    /// Closed-form solids (URDF box/cylinder/sphere/capsule) and closed meshes: exact.
    Exact,
    /// At least one open or inconsistently oriented mesh, replaced by its convex hull.
    ConvexHull,
    NoGeometry,
}

/// What the geometry alone gives, at the density: kept for declared links too, so
/// that the declared values can be checked against it.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GeometryMass {
    pub volume: f64,
    pub mass: f64,
    /// Open shells replaced by their hulls: the volume is an upper bound.
    pub approximate: bool,
    #[serde(skip)]
    pub props: MassProperties,
    /// Bounds of the geometry in the link frame; any centre of mass of matter inside
    /// the geometry lies within them.
    #[serde(skip)]
    pub aabb: (DVec3, DVec3),
}

#[derive(Clone, Debug, Serialize)]
pub struct LinkMass {
    pub link: String,
    pub mass: f64,
    /// In the link frame.
    pub com: [f64; 3],
    /// About the centre of mass, in the link frame (the inertial `rpy` applied).
    pub inertia: [[f64; 3]; 3],
    pub source: Source,
    pub approximate: bool,
    pub method: Method,
    /// Collision meshes replaced by their convex hull (open shells).
    pub hulled_meshes: usize,
    pub geometry: Option<GeometryMass>,
    #[serde(skip)]
    pub props: MassProperties,
}

/// The mass properties of every link, in link order.
pub fn link_masses(asset: &Asset, density: f64) -> Vec<LinkMass> {
    let Some(robot) = &asset.robot else {
        return Vec::new();
    };
    robot
        .links
        .iter()
        .enumerate()
        .map(|(li, link)| {
            let (geometry, hulled) = geometry_mass(asset, li, density);
            let declared = link.inertial.as_ref().and_then(declared_props);
            let (props, source, method, approximate) = match (declared, &geometry) {
                (Some(p), _) => (p, Source::Declared, Method::Declared, false),
                (None, Some(g)) => {
                    let method = if g.approximate {
                        Method::ConvexHull
                    } else {
                        Method::Exact
                    };
                    (g.props, Source::Computed, method, g.approximate)
                }
                (None, None) => (
                    MassProperties::ZERO,
                    Source::None,
                    Method::NoGeometry,
                    false,
                ),
            };
            LinkMass {
                link: link.name.clone(),
                mass: props.mass,
                com: props.com.to_array(),
                inertia: rows(props.inertia),
                source,
                approximate,
                method,
                hulled_meshes: hulled,
                geometry,
                props,
            }
        })
        .collect()
}

fn rows(m: DMat3) -> [[f64; 3]; 3] {
    let t = m.transpose();
    [
        t.x_axis.to_array(),
        t.y_axis.to_array(),
        t.z_axis.to_array(),
    ]
}

/// The declared inertial in the link frame, when a simulator can use it as is: a
/// finite positive mass and a positive-definite tensor.
pub fn declared_props(inertial: &Inertial) -> Option<MassProperties> {
    let mass = inertial.mass.filter(|m| m.is_finite() && *m > 0.0)?;
    let values = inertial
        .inertia
        .filter(|v| v.iter().all(|x| x.is_finite()))?;
    let tensor = crate::checks::inertial::tensor(&values);
    if crate::checks::inertial::principal_moments(&tensor)[0] <= 0.0 {
        return None;
    }
    let local = MassProperties {
        mass,
        com: DVec3::ZERO,
        inertia: tensor,
    };
    Some(local.transformed(&inertial.origin.to_affine()))
}

/// Mass properties of a link's collision geometry (visual when it has none) at
/// `density`, and how many meshes had to be replaced by their hull.
fn geometry_mass(asset: &Asset, link: usize, density: f64) -> (Option<GeometryMass>, usize) {
    let robot = asset.robot.as_ref().expect("checked by the caller");
    let l = &robot.links[link];
    let role = if l.collisions.is_empty() {
        GeometryRole::Visual
    } else {
        GeometryRole::Collision
    };
    let elements = match role {
        GeometryRole::Collision => &l.collisions,
        GeometryRole::Visual => &l.visuals,
    };
    let mut parts = Vec::new();
    let mut approximate = false;
    let mut hulled = 0;
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for g in asset.link_geometry(link, role) {
        let Some(mesh) = &g.mesh else { continue };
        if let Some((a, b)) = mesh.aabb() {
            lo = lo.min(a.as_dvec3());
            hi = hi.max(b.as_dvec3());
        }
        let element = &elements[g.element];
        let solid = element
            .geometry
            .as_ref()
            .and_then(|geom| primitive(geom, &element.origin.to_affine()));
        let (props, hull) = match solid {
            Some(p) => (Some(p), false),
            None => mesh_solid(mesh),
        };
        if let Some(p) = props {
            approximate |= hull;
            hulled += usize::from(hull);
            parts.push(p);
        }
    }
    if parts.is_empty() {
        return (None, 0);
    }
    let unit = MassProperties::combine(&parts);
    let props = MassProperties {
        mass: unit.mass * density,
        com: unit.com,
        inertia: unit.inertia * density,
    };
    let g = GeometryMass {
        volume: unit.mass,
        mass: props.mass,
        approximate,
        props,
        aabb: (lo, hi),
    };
    (Some(g), hulled)
}

/// Closed-form solids at unit density, in the link frame.
fn primitive(geometry: &Geometry, origin: &DAffine3) -> Option<MassProperties> {
    let p = match geometry {
        Geometry::Box { size } => MassProperties::solid_box(*size, 1.0),
        Geometry::Cylinder { radius, length } => {
            MassProperties::solid_cylinder(*radius, *length, 1.0)
        }
        Geometry::Sphere { radius } => MassProperties::solid_sphere(*radius, 1.0),
        Geometry::Capsule { radius, length } => {
            MassProperties::solid_capsule(*radius, *length, 1.0)
        }
        Geometry::Mesh { .. } => return None,
    };
    let finite = p.mass.is_finite() && p.mass > 0.0;
    finite.then(|| p.transformed(origin))
}

/// A mesh (already in the link frame) as a solid at unit density: exact when it is
/// closed and consistently oriented, else its convex hull (`true`).
fn mesh_solid(mesh: &crate::mesh::TriMesh) -> (Option<MassProperties>, bool) {
    let welded = crate::mesh::weld_vertices(mesh);
    let n = welded.vertices.len() as u32;
    let usable = |t: &[u32; 3]| {
        t.iter()
            .all(|&i| i < n && welded.vertices[i as usize].is_finite())
    };
    let triangles: Vec<[u32; 3]> = welded.triangles.iter().copied().filter(usable).collect();
    let complete = triangles.len() == welded.triangles.len();
    if complete && crate::sweep::topology::is_closed(&triangles) {
        let v: Vec<DVec3> = welded.vertices.iter().map(|p| p.as_dvec3()).collect();
        if let Some(p) = MassProperties::of_closed_surface(&v, &triangles, 1.0) {
            return (Some(p), false);
        }
    }
    let points: Vec<glam::Vec3> = triangles
        .iter()
        .flatten()
        .map(|&i| welded.vertices[i as usize])
        .collect();
    let hull = rapier3d::parry::transformation::try_convex_hull(&points).ok();
    let props = hull.and_then(|(hv, ht)| {
        let v: Vec<DVec3> = hv.iter().map(|p| p.as_dvec3()).collect();
        MassProperties::of_closed_surface(&v, &ht, 1.0)
    });
    (props, true)
}

/// Implied density outside this range (kg/m³) is implausible: lighter than rigid
/// foam, or denser than osmium.
pub const PLAUSIBLE_DENSITY: (f64, f64) = (5.0, 25_000.0);

/// A declared mass no sane density explains. Hull volumes only over-estimate, so for
/// them only the upper bound is tested.
pub fn implausible_density(m: &LinkMass) -> Option<f64> {
    let g = m.geometry.as_ref()?;
    if m.source != Source::Declared || g.volume <= 0.0 {
        return None;
    }
    let rho = m.mass / g.volume;
    let low = !g.approximate && rho < PLAUSIBLE_DENSITY.0;
    (low || rho > PLAUSIBLE_DENSITY.1).then_some(rho)
}

/// A declared centre of mass outside the bounds of the link's own geometry, by more
/// than 1 % of their diagonal: no distribution of matter inside the geometry has it.
pub fn com_outside_geometry(m: &LinkMass) -> Option<f64> {
    let g = m.geometry.as_ref()?;
    if m.source != Source::Declared {
        return None;
    }
    let (lo, hi) = g.aabb;
    let c = m.props.com;
    let outside = (lo - c).max(c - hi).max(DVec3::ZERO).length();
    (outside > 0.01 * (hi - lo).length()).then_some(outside)
}

/// An `<inertial>` written by [`write_computed`].
#[derive(Clone, Debug)]
pub struct InertialEdit {
    pub link: String,
    /// An unusable `<inertial>` was replaced (else one was inserted).
    pub replaced: bool,
    pub mass: f64,
}

/// `text` (the URDF `asset` was loaded from) with a computed `<inertial>` for every
/// link whose own is missing or unusable and that has geometry to compute one from,
/// at `density`. A missing one is inserted as the link's first child; an unusable one
/// (zero or non-finite mass, a tensor that is not positive definite) is replaced.
/// Every other byte is kept. The tensor is about the centre of mass in link-frame
/// axes, so the origin's `rpy` is 0; values carry twelve decimals.
pub fn write_computed(
    asset: &Asset,
    text: &str,
    density: f64,
) -> Result<(String, Vec<InertialEdit>), crate::model::edit::PatchError> {
    use crate::model::edit::{self, Splices, format_precise};
    let doc = edit::parse(text)?;
    let mut splices = Splices::default();
    let mut edits = Vec::new();
    for m in link_masses(asset, density) {
        if m.source != Source::Computed || !(m.mass.is_finite() && m.mass > 0.0) {
            continue;
        }
        let Some(node) = edit::find_link(&doc, &m.link) else {
            continue;
        };
        let c = m.props.com;
        let i = m.props.inertia;
        let element = format!(
            "<inertial><origin xyz=\"{}\" rpy=\"0 0 0\"/><mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
            edit::format_vec3(c),
            format_precise(m.mass),
            format_precise(i.x_axis.x),
            format_precise(i.y_axis.x),
            format_precise(i.z_axis.x),
            format_precise(i.y_axis.y),
            format_precise(i.z_axis.y),
            format_precise(i.z_axis.z),
        );
        let replaced = match edit::child(node, "inertial") {
            Some(old) => {
                splices.replace_node(old, &element);
                true
            }
            None => {
                splices.insert_first_child(text, node, &element)?;
                false
            }
        };
        edits.push(InertialEdit {
            link: m.link.clone(),
            replaced,
            mass: m.mass,
        });
    }
    Ok((splices.apply(text), edits))
}
