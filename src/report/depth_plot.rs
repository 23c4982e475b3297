//! The depth of a joint's contacts against its value, as a small inline SVG
//! for the HTML report: a graze and a pass-through can look alike in a
//! contact sheet, and rarely alike in this plot.

use super::plot::Plot;
use crate::sweep::{JointSweep, Penetration};

const SIZE: [f64; 2] = [480.0, 160.0];

/// The plot of `js`'s depth profiles (both directions), its graze depth and
/// declared limits; `None` when the sweep measured no depth.
pub fn depth_svg(js: &JointSweep) -> Option<String> {
    let pen = js.penetration.as_ref()?;
    let profiles: Vec<&Penetration> = [&pen.lower, &pen.upper]
        .into_iter()
        .filter(|p| !p.profile.is_empty())
        .collect();
    if profiles.is_empty() {
        return None;
    }
    let graze = js.graze.unwrap_or(0.0);
    let deepest = profiles
        .iter()
        .flat_map(|p| p.profile.iter().map(|s| s[1]))
        .fold(graze, f64::max);
    let searched = js.searched.unwrap_or([
        profiles
            .iter()
            .flat_map(|p| p.profile.iter().map(|s| s[0]))
            .fold(f64::INFINITY, f64::min),
        profiles
            .iter()
            .flat_map(|p| p.profile.iter().map(|s| s[0]))
            .fold(f64::NEG_INFINITY, f64::max),
    ]);
    let depth_max = if deepest > 0.0 { 1.1 * deepest } else { 1.0 };
    let mut plot = Plot::new(
        "depth",
        &format!("depth against joint value for {}", js.joint),
        SIZE,
        searched,
        [0.0, depth_max],
    );
    if let Some([lo, hi]) = js.limits() {
        for q in [lo, hi] {
            plot.vline("limit", q, "#333");
        }
    }
    if graze > 0.0 {
        plot.hline("graze", graze, "#d08000", Some("graze"));
    }
    for p in &profiles {
        let points: Vec<(f64, f64)> = p.profile.iter().map(|s| (s[0], s[1])).collect();
        plot.polyline("profile", &points, "#c00");
    }
    plot.axes(
        [
            &format!("{:.3}", searched[0]),
            &format!("{:.3}", searched[1]),
        ],
        &format!("{} ({})", js.joint, unit(&js.kind)),
        ["0", &format!("{depth_max:.3}")],
    );
    Some(plot.finish())
}

fn unit(kind: &str) -> &'static str {
    if kind == "prismatic" { "m" } else { "rad" }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Directions;

    fn sweep(profile: Vec<[f64; 2]>) -> JointSweep {
        let mut js = JointSweep::blank("door", "revolute", 0.0, Some([0.0, 1.0]));
        js.searched = Some([-0.25, 1.25]);
        js.graze = Some(0.01);
        js.penetration = Some(Directions {
            upper: Penetration {
                profile,
                ..Penetration::default()
            },
            lower: Penetration::default(),
        });
        js
    }

    fn polyline(svg: &str) -> Vec<[f64; 2]> {
        crate::report::plot::polyline_points(svg, "profile").unwrap()
    }

    #[test]
    fn the_profile_is_drawn_to_scale_with_the_limits_and_the_graze_line() {
        let svg = depth_svg(&sweep(vec![[0.5, 0.0], [1.0, 0.02], [1.25, 0.04]])).unwrap();
        let pts = polyline(&svg);
        assert_eq!(pts.len(), 3);
        // The searched range spans the plot's width; depth 0 sits on its floor.
        let frame = Plot::new("", "", SIZE, [-0.25, 1.25], [0.0, 1.1 * 0.04]);
        let margin = crate::report::plot::MARGIN;
        assert!((pts[2][0] - (SIZE[0] - margin[1])).abs() < 0.06);
        assert!((pts[0][1] - frame.y(0.0)).abs() < 0.06);
        // Twice as deep is twice as high above the floor.
        let floor = frame.y(0.0);
        assert!(((floor - pts[2][1]) - 2.0 * (floor - pts[1][1])).abs() < 0.2);
        assert_eq!(svg.matches("class=\"limit\"").count(), 2);
        assert!(svg.contains("class=\"graze\""));
        assert!(svg.ends_with("</svg>"));
        // A continuous joint's `<limit>` values are ignored (J010): no limit lines.
        let mut turn = sweep(vec![[0.5, 0.0], [1.0, 0.02]]);
        turn.kind = "continuous".into();
        assert_eq!(
            depth_svg(&turn).unwrap().matches("class=\"limit\"").count(),
            0
        );
    }

    #[test]
    fn no_depth_no_plot() {
        let mut js = sweep(Vec::new());
        assert!(depth_svg(&js).is_none());
        js.penetration = None;
        assert!(depth_svg(&js).is_none());
    }
}
