//! The depth of a joint's contacts against its value, as a small inline SVG
//! for the HTML report: a graze and a pass-through can look alike in a
//! contact sheet, and rarely alike in this plot.

use crate::sweep::{JointSweep, Penetration};
use std::fmt::Write;

const WIDTH: f64 = 480.0;
const HEIGHT: f64 = 160.0;
/// Room for the axis labels.
const MARGIN: [f64; 4] = [46.0, 12.0, 10.0, 24.0]; // left, right, top, bottom

/// Maps joint values and depths to pixels.
struct Frame {
    q: [f64; 2],
    depth_max: f64,
}

impl Frame {
    fn x(&self, q: f64) -> f64 {
        let span = (self.q[1] - self.q[0]).max(1e-12);
        MARGIN[0] + (q - self.q[0]) / span * (WIDTH - MARGIN[0] - MARGIN[1])
    }

    fn y(&self, depth: f64) -> f64 {
        HEIGHT - MARGIN[3] - depth / self.depth_max * (HEIGHT - MARGIN[2] - MARGIN[3])
    }
}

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
    let frame = Frame {
        q: searched,
        depth_max: if deepest > 0.0 { 1.1 * deepest } else { 1.0 },
    };
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg class=\"depth\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
viewBox=\"0 0 {WIDTH} {HEIGHT}\" role=\"img\" aria-label=\"depth against joint value for {}\">",
        super::html::esc(&js.joint)
    );
    let (x0, x1) = (frame.x(searched[0]), frame.x(searched[1]));
    let (y0, y1) = (frame.y(0.0), frame.y(frame.depth_max));
    let _ = write!(
        svg,
        "<rect x=\"{x0:.1}\" y=\"{y1:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#999\"/>",
        x1 - x0,
        y0 - y1
    );
    if let Some([lo, hi]) = js.declared {
        for q in [lo, hi] {
            let x = frame.x(q);
            let _ = write!(
                svg,
                "<line class=\"limit\" x1=\"{x:.1}\" y1=\"{y1:.1}\" x2=\"{x:.1}\" y2=\"{y0:.1}\" stroke=\"#333\" stroke-dasharray=\"2 2\"/>"
            );
        }
    }
    if graze > 0.0 {
        let y = frame.y(graze);
        let _ = write!(
            svg,
            "<line class=\"graze\" x1=\"{x0:.1}\" y1=\"{y:.1}\" x2=\"{x1:.1}\" y2=\"{y:.1}\" stroke=\"#d08000\" stroke-dasharray=\"5 3\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"#d08000\" text-anchor=\"end\">graze</text>",
            x1 - 2.0,
            y - 2.0
        );
    }
    for p in &profiles {
        let points: Vec<String> = p
            .profile
            .iter()
            .map(|s| format!("{:.1},{:.1}", frame.x(s[0]), frame.y(s[1])))
            .collect();
        let _ = write!(
            svg,
            "<polyline class=\"profile\" points=\"{}\" fill=\"none\" stroke=\"#c00\" stroke-width=\"1.5\"/>",
            points.join(" ")
        );
    }
    let label = |svg: &mut String, x: f64, y: f64, anchor: &str, text: String| {
        let _ = write!(
            svg,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"10\" text-anchor=\"{anchor}\">{text}</text>"
        );
    };
    label(
        &mut svg,
        x0,
        HEIGHT - 8.0,
        "start",
        format!("{:.3}", searched[0]),
    );
    label(
        &mut svg,
        x1,
        HEIGHT - 8.0,
        "end",
        format!("{:.3}", searched[1]),
    );
    label(
        &mut svg,
        0.5 * (x0 + x1),
        HEIGHT - 8.0,
        "middle",
        format!("{} ({})", super::html::esc(&js.joint), unit(&js.kind)),
    );
    label(&mut svg, x0 - 3.0, y0, "end", "0".into());
    label(
        &mut svg,
        x0 - 3.0,
        y1 + 8.0,
        "end",
        format!("{:.3}", frame.depth_max),
    );
    svg.push_str("</svg>");
    Some(svg)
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
        let start = svg.find("<polyline class=\"profile\" points=\"").unwrap() + 34;
        let end = start + svg[start..].find('"').unwrap();
        svg[start..end]
            .split(' ')
            .map(|xy| {
                let (x, y) = xy.split_once(',').unwrap();
                [x.parse().unwrap(), y.parse().unwrap()]
            })
            .collect()
    }

    #[test]
    fn the_profile_is_drawn_to_scale_with_the_limits_and_the_graze_line() {
        let svg = depth_svg(&sweep(vec![[0.5, 0.0], [1.0, 0.02], [1.25, 0.04]])).unwrap();
        let pts = polyline(&svg);
        assert_eq!(pts.len(), 3);
        // The searched range spans the plot's width; depth 0 sits on its floor.
        let frame = Frame {
            q: [-0.25, 1.25],
            depth_max: 1.1 * 0.04,
        };
        assert!((pts[2][0] - (WIDTH - MARGIN[1])).abs() < 0.06);
        assert!((pts[0][1] - frame.y(0.0)).abs() < 0.06);
        // Twice as deep is twice as high above the floor.
        let floor = frame.y(0.0);
        assert!(((floor - pts[2][1]) - 2.0 * (floor - pts[1][1])).abs() < 0.2);
        assert_eq!(svg.matches("class=\"limit\"").count(), 2);
        assert!(svg.contains("class=\"graze\""));
        assert!(svg.ends_with("</svg>"));
    }

    #[test]
    fn no_depth_no_plot() {
        let mut js = sweep(Vec::new());
        assert!(depth_svg(&js).is_none());
        js.penetration = None;
        assert!(depth_svg(&js).is_none());
    }
}
