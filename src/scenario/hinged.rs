//! Hinged parts whose true axis and pivot are known, with seeded perturbations
//! (`articheck gen hinged`): the test bed of `snap` and of the continuous/limited
//! classifier.
//!
//! Each asset is a static `body` and one moving part. The truth is the hinge as
//! built: a door's edge on the cabinet front, a lid's and a laptop screen's back
//! edge, a flap's fold, a drawer's slide, the axes of a wheel, a two-fold knob, a
//! three-blade fan and a faucet lever. The perturbed copy tilts the declared axis by
//! 1–10° and moves the joint origin 2–20 mm off the hinge line, both in random
//! directions perpendicular to the true axis (SplitMix64, fixed seed); the part's
//! meshes are written in the perturbed joint frame, so the geometry is where it was
//! and only the joint is wrong, as in a predicted articulation.

use super::Rng;
use super::builder::{AssetSpec, Cuboid, JointSpec};
use crate::mesh::{TriMesh, primitive};
use glam::{DQuat, DVec3, Vec3};
use serde_json::{Value, json};

/// One hinged part as built: the body, the part (asset frame) and its true joint.
pub struct Hinged {
    pub name: &'static str,
    /// `continuous`, `limited` or `translation`: what the classifier must say.
    pub class: &'static str,
    pub kind: &'static str,
    pub body: Vec<Cuboid>,
    pub body_meshes: Vec<TriMesh>,
    pub part: Vec<Cuboid>,
    pub part_meshes: Vec<TriMesh>,
    pub axis: DVec3,
    pub pivot: DVec3,
    pub limits: Option<(f64, f64)>,
    /// Whether it belongs to the perturbation family (the faucet lever is a
    /// classifier case only).
    pub perturbed_family: bool,
}

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn cube(min: DVec3, max: DVec3) -> Cuboid {
    Cuboid::new(min, max)
}

/// A closed cylinder of `radius` and `length` along `axis` centred at `centre`.
fn cylinder(radius: f64, length: f64, axis: DVec3, centre: DVec3) -> TriMesh {
    let r = DQuat::from_rotation_arc(DVec3::Z, axis.normalize());
    primitive::cylinder(radius as f32, length as f32).mapped(|p| centre + r * p)
}

/// A box of `size` turned by `angle` about `axis` through the origin, centred at
/// `centre` before turning.
fn turned_box(size: DVec3, centre: DVec3, axis: DVec3, angle: f64) -> TriMesh {
    let r = DQuat::from_axis_angle(axis, angle);
    primitive::cuboid(Vec3::new(size.x as f32, size.y as f32, size.z as f32))
        .mapped(|p| r * (p + centre))
}

pub fn all() -> Vec<Hinged> {
    let mut out = vec![
        Hinged {
            name: "door",
            class: "limited",
            kind: "revolute",
            body: vec![cube(v(0.0, 0.0, 0.0), v(0.6, 0.5, 0.8))],
            body_meshes: vec![],
            part: vec![cube(v(0.0, -0.02, 0.0), v(0.6, 0.0, 0.8))],
            part_meshes: vec![],
            axis: -DVec3::Z,
            pivot: v(0.0, 0.0, 0.4),
            limits: Some((0.0, 1.5)),
            perturbed_family: true,
        },
        Hinged {
            name: "lid",
            class: "limited",
            kind: "revolute",
            body: vec![cube(v(0.0, 0.0, 0.0), v(0.5, 0.4, 0.3))],
            body_meshes: vec![],
            part: vec![cube(v(0.0, 0.0, 0.3), v(0.5, 0.4, 0.32))],
            part_meshes: vec![],
            axis: -DVec3::X,
            pivot: v(0.25, 0.4, 0.3),
            limits: Some((0.0, 1.8)),
            perturbed_family: true,
        },
        Hinged {
            name: "laptop",
            class: "limited",
            kind: "revolute",
            body: vec![cube(v(0.0, 0.0, 0.0), v(0.32, 0.22, 0.015))],
            body_meshes: vec![],
            part: vec![cube(v(0.0, 0.0, 0.015), v(0.32, 0.22, 0.021))],
            part_meshes: vec![],
            axis: -DVec3::X,
            pivot: v(0.16, 0.22, 0.015),
            limits: Some((0.0, 2.2)),
            perturbed_family: true,
        },
        Hinged {
            name: "flap",
            class: "limited",
            kind: "revolute",
            body: vec![cube(v(0.0, 0.0, 0.0), v(0.4, 0.4, 0.3))],
            body_meshes: vec![],
            part: vec![cube(v(0.0, 0.0, 0.3), v(0.2, 0.4, 0.305))],
            part_meshes: vec![],
            axis: DVec3::Y,
            pivot: v(0.0, 0.2, 0.3),
            limits: Some((0.0, 3.0)),
            perturbed_family: true,
        },
        Hinged {
            name: "drawer",
            class: "translation",
            kind: "prismatic",
            body: vec![
                cube(v(0.0, 0.0, 0.0), v(0.6, 0.45, 0.02)),
                cube(v(0.0, 0.0, 0.28), v(0.6, 0.45, 0.3)),
                cube(v(0.0, 0.0, 0.02), v(0.02, 0.45, 0.28)),
                cube(v(0.58, 0.0, 0.02), v(0.6, 0.45, 0.28)),
                cube(v(0.0, 0.43, 0.02), v(0.6, 0.45, 0.28)),
            ],
            body_meshes: vec![],
            part: vec![
                cube(v(0.02, -0.02, 0.02), v(0.58, 0.0, 0.28)),
                cube(v(0.04, 0.0, 0.03), v(0.56, 0.4, 0.04)),
                cube(v(0.04, 0.0, 0.04), v(0.05, 0.4, 0.2)),
                cube(v(0.55, 0.0, 0.04), v(0.56, 0.4, 0.2)),
                cube(v(0.05, 0.39, 0.04), v(0.55, 0.4, 0.2)),
            ],
            part_meshes: vec![],
            axis: -DVec3::Y,
            pivot: v(0.3, 0.0, 0.15),
            limits: Some((0.0, 0.35)),
            perturbed_family: true,
        },
        Hinged {
            name: "wheel",
            class: "continuous",
            kind: "continuous",
            body: vec![cube(v(-0.3, -0.15, 0.1), v(0.3, 0.15, 0.25))],
            body_meshes: vec![],
            part: vec![],
            part_meshes: vec![cylinder(0.1, 0.04, DVec3::Y, v(0.2, -0.2, 0.1))],
            axis: DVec3::Y,
            pivot: v(0.2, -0.2, 0.1),
            limits: None,
            perturbed_family: true,
        },
        Hinged {
            name: "knob",
            class: "continuous",
            kind: "continuous",
            body: vec![cube(v(-0.1, 0.015, -0.05), v(0.1, 0.05, 0.05))],
            body_meshes: vec![],
            part: vec![cube(v(-0.018, -0.012, -0.004), v(0.018, 0.0, 0.004))],
            part_meshes: vec![cylinder(0.02, 0.015, DVec3::Y, v(0.0, 0.0075, 0.0))],
            axis: DVec3::Y,
            pivot: v(0.0, 0.0075, 0.0),
            limits: None,
            perturbed_family: true,
        },
        Hinged {
            name: "fan",
            class: "continuous",
            kind: "continuous",
            body: vec![cube(v(-0.02, 0.02, -0.4), v(0.02, 0.06, 0.02))],
            body_meshes: vec![],
            part: vec![],
            part_meshes: {
                let mut m = vec![cylinder(0.03, 0.03, DVec3::Y, DVec3::ZERO)];
                for k in 0..3 {
                    let blade = turned_box(
                        v(0.15, 0.004, 0.05),
                        v(0.1, 0.0, 0.0),
                        DVec3::Y,
                        k as f64 * std::f64::consts::TAU / 3.0,
                    );
                    m.push(blade);
                }
                m
            },
            axis: DVec3::Y,
            pivot: DVec3::ZERO,
            limits: None,
            perturbed_family: true,
        },
        Hinged {
            name: "faucet_handle",
            class: "limited",
            kind: "revolute",
            body: vec![],
            body_meshes: vec![cylinder(0.02, 0.1, DVec3::Z, v(0.0, 0.0, 0.05))],
            part: vec![cube(v(-0.02, -0.01, 0.1), v(0.12, 0.01, 0.115))],
            part_meshes: vec![],
            axis: DVec3::Y,
            pivot: v(-0.02, 0.0, 0.1),
            limits: Some((-0.6, 0.0)),
            perturbed_family: false,
        },
    ];
    out.sort_by_key(|h| h.name);
    out
}

/// A unit vector perpendicular to `axis`, uniform in angle.
fn perpendicular(rng: &mut Rng, axis: DVec3) -> DVec3 {
    let a = axis.any_orthonormal_vector();
    let b = axis.cross(a);
    let t = rng.next_f64() * std::f64::consts::TAU;
    a * t.cos() + b * t.sin()
}

/// The asset of `h`, exact when `seed` is `None`, else perturbed with that seed,
/// and its truth.
pub fn asset(h: &Hinged, seed: Option<u64>) -> (AssetSpec, Value) {
    let (axis, origin, tilt_deg, offset) = match seed {
        None => (h.axis, h.pivot, 0.0, 0.0),
        Some(s) => {
            // One stream per scenario, so adding a scenario leaves the others' draws.
            let mut rng = Rng::new(s ^ fxhash(h.name));
            let tilt_deg = 1.0 + 9.0 * rng.next_f64();
            let about = perpendicular(&mut rng, h.axis);
            let axis = DQuat::from_axis_angle(about, tilt_deg.to_radians()) * h.axis;
            let offset = 0.002 + 0.018 * rng.next_f64();
            let origin = h.pivot + perpendicular(&mut rng, h.axis) * offset;
            (axis, origin, tilt_deg, offset)
        }
    };
    let mut spec = AssetSpec {
        name: h.name.to_string(),
        ..Default::default()
    };
    spec.link("body", h.body.clone());
    for m in &h.body_meshes {
        spec.with_mesh("body", m.clone());
    }
    let local: Vec<Cuboid> = h
        .part
        .iter()
        .map(|c| Cuboid::new(c.min - origin, c.max - origin))
        .collect();
    spec.link("part", local);
    for m in &h.part_meshes {
        spec.with_mesh("part", m.mapped(|p| p - origin));
    }
    let mut joint = JointSpec::new("hinge", h.kind, "body", "part")
        .at(origin)
        .axis(axis);
    if let Some((lo, hi)) = h.limits {
        joint = joint.limits(lo, hi);
    }
    spec.joint(joint);
    let truth = json!({
        "schema": "articheck.truth/1",
        "kind": format!("hinged/{}", h.name),
        "hinged": {
            "joint": "hinge",
            "class": h.class,
            "axis": h.axis.to_array(),
            "pivot": h.pivot.to_array(),
            "declared_axis": axis.to_array(),
            "declared_origin": origin.to_array(),
            "axis_tilt_deg": tilt_deg,
            "pivot_offset": offset,
            "seed": seed,
        },
        "joints": {},
    });
    (spec, truth)
}

/// A stable hash of a name (FNV-1a), to derive one random stream per scenario.
fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Writes `OUT/hinged/NAME` (perturbed with `seed`) and `OUT/hinged_exact/NAME`.
pub fn write_all(out: &std::path::Path, seed: u64) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut written = Vec::new();
    for h in all() {
        let (spec, truth) = asset(&h, None);
        written.push(spec.write(&out.join("hinged_exact").join(h.name), &truth)?);
        if h.perturbed_family {
            let (spec, truth) = asset(&h, Some(seed));
            written.push(spec.write(&out.join("hinged").join(h.name), &truth)?);
        }
    }
    Ok(written)
}
