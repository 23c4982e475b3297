//! Procedural scenario assets whose truth is known in closed form (`articheck gen`).

pub mod arm;
pub mod broken;
pub mod builder;
pub mod cabinet;
pub mod contact;
pub mod dynamics;
pub mod hinged;
pub mod mechanisms;
pub mod open_shells;
pub mod scale;

use std::path::{Path, PathBuf};

pub struct Kind {
    pub name: &'static str,
    pub summary: &'static str,
}

pub static KINDS: &[Kind] = &[
    Kind {
        name: "cabinet_door",
        summary: "cabinet whose hinged door hits a side wall at a known angle",
    },
    Kind {
        name: "cabinet_drawer",
        summary: "cabinet whose drawer hits the back panel at a known travel",
    },
    Kind {
        name: "hinged",
        summary: "doors, lids, a laptop, a flap, a drawer, a wheel, a knob and a fan with known hinges, perturbed (seeded) and exact",
    },
    Kind {
        name: "broken",
        summary: "one deliberately broken URDF per diagnostic code, plus hostile inputs",
    },
    Kind {
        name: "dynamics",
        summary: "pendulum, incline, two-link arm, mass-property solids, open shell, overlapping pair (simulate)",
    },
    Kind {
        name: "open_shells",
        summary: "single-sheet doors, a door resting on its frame, offset hinges and bucket handles with closed-form depths (truth under --depth)",
    },
    Kind {
        name: "all",
        summary: "every kind above, at the default scale",
    },
    Kind {
        name: "arm",
        summary: "a folded 7-link arm of 15k-triangle COLLADA capsules overlapping at every continuous joint (large-mesh cost; every direction free)",
    },
    Kind {
        name: "chain",
        summary: "one chain of --links N box links (scale test: every stage near-linear in links)",
    },
    Kind {
        name: "star",
        summary: "one base link with --links N - 1 children (scale test, wide)",
    },
];

/// Writes scenario `kind` under `out`; returns the URDFs written.
pub fn generate(kind: &str, out: &Path, seed: u64) -> Result<Vec<PathBuf>, String> {
    generate_sized(kind, out, seed, 1000)
}

/// [`generate`], with the number of links of the `chain` and `star` kinds.
pub fn generate_sized(
    kind: &str,
    out: &Path,
    seed: u64,
    scale_links: usize,
) -> Result<Vec<PathBuf>, String> {
    let io = |e: std::io::Error| format!("cannot write under {}: {e}", out.display());
    let one = |(spec, truth): (builder::AssetSpec, serde_json::Value),
               dir: &str|
     -> Result<Vec<PathBuf>, String> {
        spec.write(&out.join(dir), &truth)
            .map(|p| vec![p])
            .map_err(io)
    };
    match kind {
        "cabinet_door" => one(
            mechanisms::door_at_scale(1.0, "cabinet_door"),
            "cabinet_door",
        ),
        "cabinet_drawer" => one(
            cabinet::drawer(1.0, seed, "cabinet_drawer"),
            "cabinet_drawer",
        ),
        "sweep" => {
            let mut v = Vec::new();
            for (dir, scenario) in mechanisms::all() {
                v.extend(one(scenario, dir)?);
            }
            Ok(v)
        }
        "open_shells" => {
            let mut v = Vec::new();
            for (dir, scenario) in open_shells::all() {
                v.extend(one(scenario, dir)?);
            }
            Ok(v)
        }
        "broken" => broken::write_all(&out.join("broken")).map_err(io),
        "arm" => arm::Arm::STAND_IN.write(out).map(|p| vec![p]).map_err(io),
        "chain" | "star" => scale::write(kind, scale_links, out).map(|p| vec![p]),
        "hinged" => hinged::write_all(out, seed).map_err(io),
        "dynamics" => dynamics::write_all(out).map_err(io),
        "defaults" | "all" => {
            let mut v = Vec::new();
            let kinds: &[&str] = if kind == "all" {
                &[
                    "cabinet_door",
                    "cabinet_drawer",
                    "sweep",
                    "open_shells",
                    "broken",
                    "hinged",
                ]
            } else {
                &["cabinet_door", "cabinet_drawer", "sweep"]
            };
            for k in kinds {
                v.extend(generate_sized(k, out, seed, scale_links)?);
            }
            Ok(v)
        }
        other => Err(format!(
            "unknown scenario kind `{other}`\n  hint: one of {}",
            KINDS.iter().map(|k| k.name).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// SplitMix64: tiny, seedable, identical on every platform.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
