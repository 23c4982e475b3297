//! Cabinets with a hinged door or a drawer whose first contacts are known in closed form.
//!
//! Frame: the carcass fills x ∈ [0, W], y ∈ [0, D], z ∈ [0, H] and is open at the
//! front (y = 0). Panels are `p` thick.

use super::builder::{AssetSpec, Cuboid, JointSpec};
use glam::DVec3;
use serde_json::{Value, json};

pub struct Dims {
    pub w: f64,
    pub d: f64,
    pub h: f64,
    pub p: f64,
}

impl Dims {
    /// A 0.6 × 0.5 × 0.8 m cabinet times `scale`, jittered by up to ±10 % by `seed`.
    pub fn new(scale: f64, seed: u64) -> Dims {
        let mut r = super::Rng::new(seed);
        let j = |r: &mut super::Rng| {
            if seed == 0 {
                1.0
            } else {
                0.9 + 0.2 * r.next_f64()
            }
        };
        Dims {
            w: 0.6 * scale * j(&mut r),
            d: 0.5 * scale * j(&mut r),
            h: 0.8 * scale * j(&mut r),
            p: 0.018 * scale,
        }
    }

    pub fn diagonal(&self) -> f64 {
        DVec3::new(self.w, self.d, self.h).length()
    }

    /// Left, right, top, bottom panels and (optionally) the back.
    pub fn carcass(&self, back: bool) -> Vec<Cuboid> {
        let Dims { w, d, h, p } = *self;
        let mut v = vec![
            Cuboid::new(DVec3::new(0.0, 0.0, 0.0), DVec3::new(p, d, h)),
            Cuboid::new(DVec3::new(w - p, 0.0, 0.0), DVec3::new(w, d, h)),
            Cuboid::new(DVec3::new(p, 0.0, 0.0), DVec3::new(w - p, d, p)),
            Cuboid::new(DVec3::new(p, 0.0, h - p), DVec3::new(w - p, d, h)),
        ];
        if back {
            v.push(Cuboid::new(
                DVec3::new(p, d - p, p),
                DVec3::new(w - p, d, h - p),
            ));
        }
        v
    }
}

/// A drawer with clearance `g` all round, sliding along −y (positive pulls it
/// out). Pushed in, its back hits the carcass back panel after travel `gb`.
pub fn drawer(scale: f64, seed: u64, name: &str) -> (AssetSpec, Value) {
    let dims = Dims::new(scale, seed);
    let Dims { w, d, h, p } = dims;
    let g = 0.005 * scale;
    let gb = 0.03 * scale;
    let (x0, x1) = (p + g, w - p - g);
    let (z0, z1) = (p + g, h - p - g);
    let depth = d - p - gb;
    let tray = vec![
        Cuboid::new(DVec3::new(x0, 0.0, z0), DVec3::new(x1, p, z1)),
        Cuboid::new(
            DVec3::new(x0, depth - p, z0),
            DVec3::new(x1, depth, z0 + 0.3 * (z1 - z0)),
        ),
        Cuboid::new(
            DVec3::new(x0, p, z0),
            DVec3::new(x0 + p, depth - p, z0 + 0.3 * (z1 - z0)),
        ),
        Cuboid::new(
            DVec3::new(x1 - p, p, z0),
            DVec3::new(x1, depth - p, z0 + 0.3 * (z1 - z0)),
        ),
        Cuboid::new(
            DVec3::new(x0 + p, p, z0),
            DVec3::new(x1 - p, depth - p, z0 + p),
        ),
    ];
    let lower = -0.1 * scale;
    let upper = 0.8 * depth;
    let mut spec = AssetSpec {
        name: name.into(),
        ..Default::default()
    };
    spec.link("base", dims.carcass(true))
        .link("drawer", tray)
        .joint(
            JointSpec::new("drawer_slide", "prismatic", "base", "drawer")
                .axis(DVec3::NEG_Y)
                .limits(lower, upper),
        );
    let truth = json!({
        "schema": "articheck.truth/1",
        "kind": "cabinet_drawer",
        "seed": seed,
        "scale": scale,
        "diagonal": dims.diagonal(),
        "expect_codes": [],
        "joints": {
            "drawer_slide": {
                "first_contact": {"upper": null, "lower": -gb},
                "contact_links": ["drawer", "base"],
                "status": {"upper": "free-past-limit", "lower": "limit-past-contact"},
                "why": "pushed in, the drawer back (y = D - p - gb) meets the back panel (y = D - p) after travel gb"
            }
        },
        "rest_contacts": [],
    });
    (spec, truth)
}
