//! The `dynamics` section as text: mass properties, hold, settle.

use crate::sim::Dynamics;
use crate::sim::inertial::Source;
use std::fmt::Write as _;

pub fn table(d: &Dynamics) -> String {
    let mut s = String::new();
    let computed = d
        .mass_properties
        .iter()
        .filter(|m| m.source == Source::Computed)
        .count();
    let _ = writeln!(
        s,
        "  dynamics: density {} kg/m³, {} link(s) with computed inertia, root {}",
        d.density,
        computed,
        if d.floating { "floating" } else { "fixed" }
    );
    let _ = writeln!(s, "    mass properties (link frame, about the COM):");
    for m in &d.mass_properties {
        let source = match (m.source, m.approximate) {
            (Source::Declared, _) => "declared",
            (Source::Computed, false) => "computed (exact)",
            (Source::Computed, true) => "computed (APPROXIMATE: convex hull of an open shell)",
            (Source::None, _) => "none (no inertial, no geometry)",
        };
        let i = m.inertia;
        let _ = writeln!(
            s,
            "      {:<24} {:>10.4} kg  com ({:.4}, {:.4}, {:.4})  I diag ({:.4e}, {:.4e}, {:.4e})  {source}",
            m.link, m.mass, m.com[0], m.com[1], m.com[2], i[0][0], i[1][1], i[2][2]
        );
    }
    if !d.hold.is_empty() {
        let _ = writeln!(s, "    hold (static, exact):");
        for h in &d.hold {
            let verdict = match h.ok {
                Some(true) => "ok",
                Some(false) => "EXCEEDS EFFORT",
                None => "no effort declared",
            };
            let effort = h.effort.map_or("-".to_string(), |e| format!("{e}"));
            let _ = writeln!(
                s,
                "      {:<24} required {:>10.4}  effort {:>8}  {verdict}",
                h.joint, h.required, effort
            );
        }
    }
    if let Some(st) = &d.settle {
        let _ = writeln!(
            s,
            "    settle: {} s at {:.0} Hz: peak {:.4} m/s, {:.4} rad/s (explosion at {:.3} m/s, {:.3} rad/s), max drift {:.3e}{}, energy growth {:.3e} J, {}; {:.1}× real time",
            st.duration,
            1.0 / st.dt,
            st.peak_speed.linear,
            st.peak_speed.angular,
            st.threshold.linear,
            st.threshold.angular,
            st.max_drift.value,
            st.max_drift
                .joint
                .as_ref()
                .map(|j| format!(" ({j})"))
                .unwrap_or_default(),
            st.energy_growth,
            if st.exploded { "EXPLODED" } else { "settled" },
            st.realtime_factor
        );
        for p in &st.pairs {
            let _ = writeln!(
                s,
                "      interpenetrating at rest: {} – {} by {:.4} m",
                p.links[0], p.links[1], p.depth
            );
        }
    }
    if let Some(why) = &d.reach_skipped {
        let _ = writeln!(s, "    reach: not run: {why}");
    }
    if !d.reach.is_empty() {
        let _ = writeln!(s, "    reach (driven to each limit and back, others held):");
        for r in &d.reach {
            let how = match (r.stopped_by, r.time) {
                (None, Some(t)) => format!("reached in {t:.3} s"),
                (Some(by), _) => format!(
                    "SHORT: {}{}",
                    crate::label::label(by),
                    r.pair
                        .as_ref()
                        .map(|p| format!(" {} – {}", p[0], p[1]))
                        .unwrap_or_default()
                ),
                (None, None) => String::new(),
            };
            let _ = writeln!(
                s,
                "      {:<24} {:<5} target {:>9.4}  reached {:>9.4}  back {:>9.4}  {how}",
                r.joint, r.direction, r.target, r.reached, r.back
            );
        }
    }
    s
}
