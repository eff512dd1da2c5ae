//! A small SVG canvas for drawings that are not x–y plots: heat maps, engineering views, bar
//! charts. Coordinates are pixels, y down; every number is written with two decimals, and a
//! shape with a non-finite coordinate is left out, so no `NaN` reaches a file.
//!
//! Neighbours: uses nothing else in the crate; used by `commands::powertrain`.

use std::fmt::Write;

/// An SVG document under construction.
#[derive(Clone, Debug)]
pub struct Sketch {
    width: f64,
    height: f64,
    body: String,
}

/// Text anchor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Left-aligned.
    Start,
    /// Centred.
    Middle,
    /// Right-aligned.
    End,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Sketch {
    /// A blank canvas with a white background.
    pub fn new(width: f64, height: f64) -> Sketch {
        let mut s = Sketch {
            width,
            height,
            body: String::new(),
        };
        s.rect(0.0, 0.0, width, height, "#ffffff", None);
        s
    }

    /// A rectangle, optionally outlined.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: Option<&str>) {
        if !finite(&[x, y, w, h]) {
            return;
        }
        let stroke = stroke.map_or(String::new(), |s| format!(" stroke=\"{s}\""));
        let _ = writeln!(
            self.body,
            "<rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{w:.2}\" height=\"{h:.2}\" fill=\"{fill}\"{stroke}/>"
        );
    }

    /// A line; `dash` draws it dashed.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: &str, width: f64, dash: bool) {
        if !finite(&[a.0, a.1, b.0, b.1, width]) {
            return;
        }
        let dash = if dash {
            " stroke-dasharray=\"6,4\""
        } else {
            ""
        };
        let _ = writeln!(
            self.body,
            "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{stroke}\" stroke-width=\"{width:.2}\"{dash}/>",
            a.0, a.1, b.0, b.1
        );
    }

    /// A filled circle.
    pub fn circle(&mut self, c: (f64, f64), r: f64, fill: &str) {
        if !finite(&[c.0, c.1, r]) {
            return;
        }
        let _ = writeln!(
            self.body,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{r:.2}\" fill=\"{fill}\" stroke=\"#000000\"/>",
            c.0, c.1
        );
    }

    /// Black text at a point.
    pub fn text(&mut self, at: (f64, f64), s: &str, size: f64, anchor: Anchor) {
        self.text_in(at, s, size, anchor, "#000000");
    }

    /// Text in colour `fill`.
    pub fn text_in(&mut self, at: (f64, f64), s: &str, size: f64, anchor: Anchor, fill: &str) {
        if !finite(&[at.0, at.1, size]) {
            return;
        }
        let a = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let _ = writeln!(
            self.body,
            "<text x=\"{:.2}\" y=\"{:.2}\" font-family=\"sans-serif\" font-size=\"{size:.1}\" text-anchor=\"{a}\" fill=\"{fill}\">{}</text>",
            at.0,
            at.1,
            escape(s)
        );
    }

    /// The finished SVG.
    pub fn finish(&self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n{}</svg>\n",
            self.body,
            w = self.width,
            h = self.height
        )
    }
}

/// A colour from white (share 0) to deep blue (share 1), clamped.
pub fn heat_colour(share: f64) -> String {
    let s = if share.is_finite() {
        share.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mix = |hi: f64, lo: f64| (hi + (lo - hi) * s).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(255.0, 8.0),
        mix(255.0, 48.0),
        mix(255.0, 107.0)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_shapes_are_left_out_and_text_is_escaped() {
        let mut s = Sketch::new(10.0, 10.0);
        s.line((0.0, f64::NAN), (1.0, 1.0), "#000", 1.0, false);
        s.text((1.0, 1.0), "a < b & c", 10.0, Anchor::Start);
        let out = s.finish();
        assert!(!out.contains("NaN") && !out.contains("<line"));
        assert!(out.contains("a &lt; b &amp; c"));
        assert_eq!(heat_colour(0.0), "#ffffff");
        assert_eq!(heat_colour(1.0), "#08306b");
    }
}
