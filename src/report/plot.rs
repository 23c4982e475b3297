//! Small inline SVG line plots for the HTML report (no script, no external file):
//! a framed data area, reference lines, polylines and the axis ranges as labels.
//! The depth plot and the dynamics plots draw with it.

use std::fmt::Write;

/// Room for the axis labels: left, right, top, bottom.
pub const MARGIN: [f64; 4] = [46.0, 12.0, 10.0, 24.0];

/// An SVG being drawn: data ranges `x` and `y` mapped onto `width` × `height` pixels
/// inside [`MARGIN`].
pub struct Plot {
    pub width: f64,
    pub height: f64,
    x: [f64; 2],
    y: [f64; 2],
    svg: String,
}

/// A range fit to plot: finite and not empty (a flat series gets a unit span).
fn usable(r: [f64; 2]) -> [f64; 2] {
    let [a, b] = if r[0].is_finite() && r[1].is_finite() {
        r
    } else {
        [0.0, 1.0]
    };
    if b - a > 1e-12 * a.abs().max(b.abs()).max(1e-300) {
        [a, b]
    } else {
        [a - 0.5, a + 0.5]
    }
}

impl Plot {
    /// Opens `<svg class="{class}">` with its accessible `label` (escaped here) and
    /// draws the frame of the data area.
    pub fn new(class: &str, label: &str, size: [f64; 2], x: [f64; 2], y: [f64; 2]) -> Plot {
        let [width, height] = size;
        let mut p = Plot {
            width,
            height,
            x: usable(x),
            y: usable(y),
            svg: String::new(),
        };
        let _ = write!(
            p.svg,
            "<svg class=\"{class}\" width=\"{width}\" height=\"{height}\" \
viewBox=\"0 0 {width} {height}\" role=\"img\" aria-label=\"{}\">",
            super::html::esc(label)
        );
        let (x0, x1, y0, y1) = p.corners();
        let _ = write!(
            p.svg,
            "<rect x=\"{x0:.1}\" y=\"{y1:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#999\"/>",
            x1 - x0,
            y0 - y1
        );
        p
    }

    /// Pixel column of data value `v`.
    pub fn x(&self, v: f64) -> f64 {
        MARGIN[0] + (v - self.x[0]) / (self.x[1] - self.x[0]) * (self.width - MARGIN[0] - MARGIN[1])
    }

    /// Pixel row of data value `v` (up is larger).
    pub fn y(&self, v: f64) -> f64 {
        self.height
            - MARGIN[3]
            - (v - self.y[0]) / (self.y[1] - self.y[0]) * (self.height - MARGIN[2] - MARGIN[3])
    }

    /// Left, right, bottom and top of the data area in pixels.
    fn corners(&self) -> (f64, f64, f64, f64) {
        (
            self.x(self.x[0]),
            self.x(self.x[1]),
            self.y(self.y[0]),
            self.y(self.y[1]),
        )
    }

    /// A dashed vertical line at data value `v` (skipped when not finite).
    pub fn vline(&mut self, class: &str, v: f64, stroke: &str) {
        if !v.is_finite() {
            return;
        }
        let (x, (_, _, y0, y1)) = (self.x(v), self.corners());
        let _ = write!(
            self.svg,
            "<line class=\"{class}\" x1=\"{x:.1}\" y1=\"{y1:.1}\" x2=\"{x:.1}\" y2=\"{y0:.1}\" stroke=\"{stroke}\" stroke-dasharray=\"2 2\"/>"
        );
    }

    /// A dashed horizontal line at data value `v`, labelled `text` at its right end.
    pub fn hline(&mut self, class: &str, v: f64, stroke: &str, text: Option<&str>) {
        if !v.is_finite() {
            return;
        }
        let (y, (x0, x1, _, _)) = (self.y(v), self.corners());
        let _ = write!(
            self.svg,
            "<line class=\"{class}\" x1=\"{x0:.1}\" y1=\"{y:.1}\" x2=\"{x1:.1}\" y2=\"{y:.1}\" stroke=\"{stroke}\" stroke-dasharray=\"5 3\"/>"
        );
        if let Some(t) = text {
            let _ = write!(
                self.svg,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"{stroke}\" text-anchor=\"end\">{}</text>",
                x1 - 2.0,
                y - 2.0,
                super::html::esc(t)
            );
        }
    }

    /// The points (data values) joined; non-finite ones are left out.
    pub fn polyline(&mut self, class: &str, points: &[(f64, f64)], stroke: &str) {
        let pixels: Vec<String> = points
            .iter()
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|&(a, b)| format!("{:.1},{:.1}", self.x(a), self.y(b)))
            .collect();
        if pixels.is_empty() {
            return;
        }
        let _ = write!(
            self.svg,
            "<polyline class=\"{class}\" points=\"{}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"1.5\"/>",
            pixels.join(" ")
        );
    }

    /// The x range under the frame's corners with `x_label` between them, and the y
    /// range beside its left edge. Labels are escaped here.
    pub fn axes(&mut self, x_ends: [&str; 2], x_label: &str, y_ends: [&str; 2]) {
        let (x0, x1, y0, y1) = self.corners();
        let h = self.height;
        for (x, y, anchor, text) in [
            (x0, h - 8.0, "start", x_ends[0]),
            (x1, h - 8.0, "end", x_ends[1]),
            (0.5 * (x0 + x1), h - 8.0, "middle", x_label),
            (x0 - 3.0, y0, "end", y_ends[0]),
            (x0 - 3.0, y1 + 8.0, "end", y_ends[1]),
        ] {
            let _ = write!(
                self.svg,
                "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"10\" text-anchor=\"{anchor}\">{}</text>",
                super::html::esc(text)
            );
        }
    }

    pub fn finish(mut self) -> String {
        self.svg.push_str("</svg>");
        self.svg
    }
}

/// The `points` attribute of the first `<polyline class="{class}">` in `svg`, as
/// pixel pairs (for tests).
pub fn polyline_points(svg: &str, class: &str) -> Option<Vec<[f64; 2]>> {
    let key = format!("<polyline class=\"{class}\" points=\"");
    let start = svg.find(&key)? + key.len();
    let end = start + svg[start..].find('"')?;
    svg[start..end]
        .split(' ')
        .map(|xy| {
            let (x, y) = xy.split_once(',')?;
            Some([x.parse().ok()?, y.parse().ok()?])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_maps_onto_the_frame_and_bad_ranges_still_plot() {
        let mut p = Plot::new("t", "a <b>", [200.0, 100.0], [0.0, 2.0], [-1.0, 1.0]);
        assert_eq!(p.x(0.0), MARGIN[0]);
        assert_eq!(p.x(2.0), 200.0 - MARGIN[1]);
        assert_eq!(p.y(-1.0), 100.0 - MARGIN[3]);
        assert_eq!(p.y(1.0), MARGIN[2]);
        p.polyline("line", &[(0.0, 0.0), (f64::NAN, 1.0), (2.0, 1.0)], "#000");
        let svg = p.finish();
        assert!(svg.contains("aria-label=\"a &lt;b&gt;\""));
        let pts = polyline_points(&svg, "line").unwrap();
        assert_eq!(pts, [[46.0, 43.0], [188.0, 10.0]]);
        // A flat series and an infinite range get a span the plot can divide by.
        let flat = Plot::new("t", "", [200.0, 100.0], [3.0, 3.0], [f64::NAN, 1.0]);
        assert!(flat.x(3.0).is_finite() && flat.y(0.5).is_finite());
    }
}
