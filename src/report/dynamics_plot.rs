//! The HTML report's dynamics section: the text summary, then q(t) as inline SVG
//! plots: each joint's drift during the settle (against its allowance, D002) and each
//! driven joint's value during the reach test (against its limits and, with the sweep,
//! its free interval, D010/D011).

use super::plot::Plot;
use crate::sim::Dynamics;
use crate::sim::reach::ReachTrace;
use crate::sim::settle::DriftSeries;
use std::fmt::Write;

const SIZE: [f64; 2] = [360.0, 140.0];

fn unit(rotational: bool) -> &'static str {
    if rotational { "rad" } else { "m" }
}

/// The last time in `points`, at least `floor`.
fn t_end(points: &[(f64, f64)], floor: f64) -> f64 {
    points.last().map_or(floor, |p| p.0.max(floor))
}

/// A joint's drift q(t) − q(0) during the settle, the ±allowance dashed.
pub fn drift_svg(d: &DriftSeries, duration: f64) -> String {
    let points = d.series.points();
    let worst = points.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let span = 1.1 * worst.max(d.allowance);
    let mut plot = Plot::new(
        "drift",
        &format!("settle drift of {}", d.joint),
        SIZE,
        [0.0, t_end(&points, duration)],
        [-span, span],
    );
    for a in [-d.allowance, d.allowance] {
        plot.hline("allowance", a, "#d08000", None);
    }
    plot.polyline("q", &points, "#1565c0");
    plot.axes(
        ["0 s", &format!("{:.2} s", t_end(&points, duration))],
        &format!("{}: q − q(0) ({})", d.joint, unit(d.rotational)),
        [&format!("{:.1e}", -span), &format!("{span:.1e}")],
    );
    plot.finish()
}

/// A joint's value through its reach legs, its limits (and the sweep's free bounds)
/// dashed.
pub fn reach_svg(r: &ReachTrace) -> String {
    let points = r.series.points();
    let (lo, hi) = r.limits;
    let marks: Vec<f64> = [lo, hi]
        .into_iter()
        .chain(r.sweep_free.into_iter().flatten())
        .chain(points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .collect();
    let (min, max) = marks
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let pad = 0.05 * (max - min);
    let mut plot = Plot::new(
        "reach",
        &format!("q(t) of {} during the reach test", r.joint),
        SIZE,
        [0.0, t_end(&points, 0.0)],
        [min - pad, max + pad],
    );
    plot.hline("limit", lo, "#333", Some("lower"));
    plot.hline("limit", hi, "#333", Some("upper"));
    if let Some(free) = r.sweep_free {
        for f in free {
            plot.hline("free", f, "#2e7d32", None);
        }
    }
    plot.polyline("q", &points, "#c00");
    plot.axes(
        ["0 s", &format!("{:.2} s", t_end(&points, 0.0))],
        &format!("{} ({})", r.joint, unit(r.rotational)),
        [&format!("{:.3}", min - pad), &format!("{:.3}", max + pad)],
    );
    plot.finish()
}

/// The section, after the sweep's.
pub fn section(out: &mut String, d: &Dynamics) {
    out.push_str("<h2>Dynamics</h2>\n");
    let _ = writeln!(
        out,
        "<pre class=\"mono\">{}</pre>",
        super::html::esc(&super::dynamics::table(d))
    );
    if let Some(s) = &d.settle
        && !s.drift.is_empty()
    {
        out.push_str(
            "<h3>Settle: each joint's drift q(t) − q(0)</h3>\n<p class=\"muted\">Dashed: the drift allowance (D002 beyond it).</p>\n<div class=\"plots\">",
        );
        for series in &s.drift {
            out.push_str(&drift_svg(series, s.duration));
        }
        out.push_str("</div>\n");
    }
    if !d.reach_traces.is_empty() {
        out.push_str(
            "<h3>Reach: q(t) driven to each limit and back</h3>\n<p class=\"muted\">Dashed: the limits (grey) and the sweep's free interval (green).</p>\n<div class=\"plots\">",
        );
        for r in &d.reach_traces {
            out.push_str(&reach_svg(r));
        }
        out.push_str("</div>\n");
    }
}
