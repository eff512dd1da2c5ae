//! Our own SVG writer for everything drawn on top of plotters' mesh: curves, dashed marker
//! lines, the legend, marker circles and their labels, at sub-pixel precision.
//!
//! plotters' backend coordinates are `i32` and its mapping floors (`limit.0 + floor(len·t)`),
//! so its curves land up to a whole pixel off their data and show stair steps when enlarged.
//! [`Frame`] repeats plotters' mapping in `f64` (same pixel rectangle, same ends, so curves
//! sit on the grid plotters drew) and the writers round to [`DECIMALS`] places.
//!
//! Neighbours: uses [`super::axes`]; used by [`super`] and [`super::labels`].

use std::fmt::Write as _;
use std::ops::Range;

use super::axes::Scale;

/// Decimal places of a written coordinate: 0.01 px is far below what a screen or a printer
/// resolves, and keeps dense curves small.
pub(super) const DECIMALS: usize = 2;

/// An axis-aligned box in pixels (y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelBox {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl PixelBox {
    /// Whether the two boxes share interior area (touching edges do not count).
    pub fn intersects(&self, other: &PixelBox) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// Whether `other` lies entirely inside this box.
    pub fn contains(&self, other: &PixelBox) -> bool {
        other.x0 >= self.x0 && other.x1 <= self.x1 && other.y0 >= self.y0 && other.y1 <= self.y1
    }

    /// Whether the point lies inside (edges included).
    pub fn holds(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }

    /// The `data-box` attribute value: `x0 y0 x1 y1`, so tests and tools can read the
    /// layout back from the file.
    pub fn attribute(&self) -> String {
        format!(
            "{} {} {} {}",
            coord(self.x0),
            coord(self.y0),
            coord(self.x1),
            coord(self.y1)
        )
    }
}

/// One axis: its data range, scale and the pixel positions of its two ends.
#[derive(Clone, Debug)]
struct AxisMap {
    range: Range<f64>,
    scale: Scale,
    /// Pixel of `range.start` and of `range.end`.
    ends: (f64, f64),
}

impl AxisMap {
    fn pixel(&self, v: f64) -> f64 {
        let t = |a: f64, b: f64, v: f64| if b == a { 0.5 } else { (v - a) / (b - a) };
        let t = match self.scale {
            Scale::Linear => t(self.range.start, self.range.end, v),
            Scale::Log => t(self.range.start.ln(), self.range.end.ln(), v.ln()),
        };
        self.ends.0 + (self.ends.1 - self.ends.0) * t
    }
}

/// Data → pixel mapping of one chart's plotting area.
#[derive(Clone, Debug)]
pub struct Frame {
    x: AxisMap,
    y: AxisMap,
    /// The plotting area.
    pub area: PixelBox,
}

impl Frame {
    /// The frame of a plotting area whose pixel rectangle is `x_px × y_px` (plotters'
    /// `get_pixel_range`, end exclusive), showing `x_range × y_range`.
    pub fn new(
        (x_px, y_px): (Range<i32>, Range<i32>),
        (x_range, x_scale): (Range<f64>, Scale),
        (y_range, y_scale): (Range<f64>, Scale),
    ) -> Frame {
        // plotters' ChartBuilder maps the x range onto start..end−1 and the y range onto
        // end−1..start (y grows downwards).
        let (left, right) = (f64::from(x_px.start), f64::from(x_px.end - 1));
        let (top, bottom) = (f64::from(y_px.start), f64::from(y_px.end - 1));
        Frame {
            x: AxisMap {
                range: x_range,
                scale: x_scale,
                ends: (left, right),
            },
            y: AxisMap {
                range: y_range,
                scale: y_scale,
                ends: (bottom, top),
            },
            area: PixelBox {
                x0: left,
                y0: top,
                x1: right,
                y1: bottom,
            },
        }
    }

    /// The pixel of a data point.
    pub fn pixel(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.x.pixel(x), self.y.pixel(y))
    }

    /// The pixel column of an abscissa.
    pub fn column(&self, x: f64) -> f64 {
        self.x.pixel(x)
    }
}

/// A coordinate rounded to [`DECIMALS`] places, without trailing zeros.
pub(super) fn coord(v: f64) -> String {
    let s = format!("{v:.DECIMALS$}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Text escaped for SVG character data and attribute values.
pub(super) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// `#rrggbb` of a colour.
pub(super) fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// A polyline through `pixels` as one `<path>`.
pub(super) fn path(out: &mut String, pixels: &[(f64, f64)], colour: &str, width: f64, class: &str) {
    if pixels.is_empty() {
        return;
    }
    let mut d = String::with_capacity(pixels.len() * 14);
    for (i, &(x, y)) in pixels.iter().enumerate() {
        let _ = write!(
            d,
            "{}{},{}",
            if i == 0 { "M" } else { " L" },
            coord(x),
            coord(y)
        );
    }
    if pixels.len() == 1 {
        // A lone point still shows as a dot with round caps.
        d.push_str(" h0");
    }
    let _ = writeln!(
        out,
        r#"<path class="{class}" d="{d}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-linejoin="round" stroke-linecap="round"/>"#
    );
}

/// Largest distance, px, of a dropped vertex from the drawn polyline: with [`DECIMALS`]
/// rounding (≤ 0.005 px per coordinate) every data point stays within 0.03 px of the curve.
pub(super) const SIMPLIFY_TOLERANCE: f64 = 0.02;

/// `pixels` without the vertices that lie within `tolerance` of the segment joining the
/// kept neighbours (a greedy forward pass): dense sampled curves are mostly straight at
/// screen scale, so this shrinks them severalfold without moving the curve.
///
/// Linear in the number of points: the run from the last kept vertex is tested through a
/// [`Sleeve`] (Zhao & Saalfeld 1997), the directions from that vertex that pass within
/// `tolerance` of every point of the run, so each candidate end costs O(1) instead of a
/// pass over the whole run (which made 100,000 points quadratic).
pub(super) fn simplify(pixels: &[(f64, f64)], tolerance: f64) -> Vec<(f64, f64)> {
    if pixels.len() < 3 {
        return pixels.to_vec();
    }
    let mut kept = vec![pixels[0]];
    let mut anchor = 0;
    let mut sleeve = Sleeve::new(pixels[anchor], tolerance);
    sleeve.include(pixels[anchor + 1]);
    let mut j = 2;
    while j < pixels.len() {
        if sleeve.admits(pixels[j]) {
            sleeve.include(pixels[j]);
            j += 1;
        } else {
            anchor = j - 1;
            kept.push(pixels[anchor]);
            sleeve = Sleeve::new(pixels[anchor], tolerance);
            sleeve.include(pixels[anchor + 1]);
            j = anchor + 2;
        }
    }
    kept.push(pixels[pixels.len() - 1]);
    kept
}

/// The ends `b` for which the segment from `anchor` to `b` passes within `tolerance` of
/// every point included so far: a point `p` at distance d > tolerance from the anchor needs
/// the direction of `b` within asin(tolerance / d) of its own (its distance from the ray),
/// and `b` at least as far out as `p` (so `p` projects inside the segment — conservative: it
/// can keep a vertex the exact test would drop, never the other way). Points within
/// `tolerance` of the anchor fit any segment.
struct Sleeve {
    anchor: (f64, f64),
    tolerance: f64,
    /// Allowed directions, radians, `lo ≤ hi` (unwrapped around their middle); `None`
    /// before any point constrains them.
    directions: Option<(f64, f64)>,
    /// Farthest included point from the anchor.
    reach: f64,
    /// No direction is left: nothing more fits.
    closed: bool,
}

impl Sleeve {
    fn new(anchor: (f64, f64), tolerance: f64) -> Sleeve {
        Sleeve {
            anchor,
            tolerance,
            directions: None,
            reach: 0.0,
            closed: false,
        }
    }

    /// Distance from the anchor and direction of `p`, the direction unwrapped to lie within
    /// π of `near`.
    fn polar(&self, p: (f64, f64), near: f64) -> (f64, f64) {
        let (dx, dy) = (p.0 - self.anchor.0, p.1 - self.anchor.1);
        let mut theta = dy.atan2(dx);
        let tau = std::f64::consts::TAU;
        while theta - near > std::f64::consts::PI {
            theta -= tau;
        }
        while near - theta > std::f64::consts::PI {
            theta += tau;
        }
        ((dx * dx + dy * dy).sqrt(), theta)
    }

    /// Whether the segment from the anchor to `b` passes within tolerance of every point
    /// included so far.
    fn admits(&self, b: (f64, f64)) -> bool {
        #[cfg(test)]
        tests::PROBES.with(|c| c.set(c.get() + 1));
        if self.closed {
            return false;
        }
        let Some((lo, hi)) = self.directions else {
            return true;
        };
        let (d, theta) = self.polar(b, 0.5 * (lo + hi));
        d >= self.reach && theta >= lo && theta <= hi
    }

    /// Narrow the sleeve to `p`.
    fn include(&mut self, p: (f64, f64)) {
        let near = self.directions.map_or(0.0, |(lo, hi)| 0.5 * (lo + hi));
        let (d, theta) = self.polar(p, near);
        if d <= self.tolerance {
            return;
        }
        self.reach = self.reach.max(d);
        let half = (self.tolerance / d).asin();
        let (lo, hi) = match self.directions {
            None => (theta - half, theta + half),
            Some((lo, hi)) => (lo.max(theta - half), hi.min(theta + half)),
        };
        if lo > hi {
            self.closed = true;
        }
        self.directions = Some((lo, hi));
    }
}

/// A straight line segment.
pub(super) fn line(
    out: &mut String,
    (a, b): ((f64, f64), (f64, f64)),
    colour: &str,
    width: f64,
    dash: Option<&str>,
) {
    let dash = dash
        .map(|d| format!(r#" stroke-dasharray="{d}""#))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{width}"{dash}/>"#,
        coord(a.0),
        coord(a.1),
        coord(b.0),
        coord(b.1)
    );
}

/// Text with its top-left corner at `(x, y)` (anchored at the start, baseline one ascent
/// below the top).
pub(super) fn text(out: &mut String, (x, y): (f64, f64), size: f64, body: &str) {
    let _ = writeln!(
        out,
        r##"<text x="{}" y="{}" font-family="sans-serif" font-size="{size}" fill="#000000">{}</text>"##,
        coord(x),
        coord(y + ASCENT * size),
        escape(body)
    );
}

/// Height of a glyph above its baseline, in em (sans-serif faces: about 0.8).
const ASCENT: f64 = 0.8;
/// Average advance of a glyph, in em (sans-serif faces average about 0.55; 0.6 leaves
/// room for the wide ones).
const ADVANCE: f64 = 0.6;
/// Height of a line of text, in em.
const LINE: f64 = 1.15;

/// The box a one-line text of `size` px takes with its top-left corner at `(x, y)`.
pub(super) fn text_box((x, y): (f64, f64), size: f64, body: &str) -> PixelBox {
    let (w, h) = text_extent(size, body);
    PixelBox {
        x0: x,
        y0: y,
        x1: x + w,
        y1: y + h,
    }
}

/// Width and height of a one-line text of `size` px.
pub(super) fn text_extent(size: f64, body: &str) -> (f64, f64) {
    (body.chars().count() as f64 * ADVANCE * size, LINE * size)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance of `p` from the segment `a`–`b`.
    fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (cx, cy) = (a.0 + t * dx, a.1 + t * dy);
        ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt()
    }

    thread_local! {
        /// Candidate ends [`simplify`] tested on this thread: its cost.
        pub(super) static PROBES: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// A curve sampled densely at screen scale: a gentle resonance over 600 px.
    fn dense_curve(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let x = 600.0 * i as f64 / (n - 1) as f64;
                let y = 200.0 - 150.0 / (1.0 + ((x - 300.0) / 40.0).powi(2));
                (x, y)
            })
            .collect()
    }

    #[test]
    fn simplify_costs_a_bounded_number_of_tests_per_point() {
        for n in [1_000, 100_000] {
            let curve = dense_curve(n);
            PROBES.with(|c| c.set(0));
            let kept = simplify(&curve, SIMPLIFY_TOLERANCE);
            let probes = PROBES.with(|c| c.get());
            assert!(probes <= 2 * n, "{n} points: {probes} tests");
            assert!(kept.len() < n / 2, "{n} points kept {}", kept.len());
            let straight: Vec<(f64, f64)> = (0..n).map(|i| (i as f64, 0.5 * i as f64)).collect();
            assert_eq!(simplify(&straight, SIMPLIFY_TOLERANCE).len(), 2);
        }
    }

    #[test]
    fn simplify_keeps_every_point_within_tolerance_of_the_drawn_curve() {
        let mut curve = dense_curve(5_000);
        // A spike, a reversal and repeated points: the cases a sleeve can get wrong.
        curve[2_500].1 -= 30.0;
        curve.extend([(590.0, 150.0), (590.0, 150.0), (610.0, 140.0)]);
        let kept = simplify(&curve, SIMPLIFY_TOLERANCE);
        for &p in &curve {
            let d = kept
                .windows(2)
                .map(|w| segment_distance(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= SIMPLIFY_TOLERANCE + 1e-9, "{p:?} is {d} px off");
        }
        assert_eq!(
            (kept[0], kept[kept.len() - 1]),
            (curve[0], curve[curve.len() - 1])
        );
    }

    #[test]
    fn frame_repeats_plotters_ends_and_keeps_fractions() {
        let f = Frame::new(
            (100..701, 40..441),
            (1.0..100.0, Scale::Log),
            (0.0..10.0, Scale::Linear),
        );
        assert_eq!(f.pixel((1.0, 0.0)), (100.0, 440.0));
        assert_eq!(f.pixel((100.0, 10.0)), (700.0, 40.0));
        let (x, y) = f.pixel((10.0, 2.5));
        assert!((x - 400.0).abs() < 1e-9 && (y - 340.0).abs() < 1e-9);
        let (x, _) = f.pixel((2.0, 0.0));
        assert!((x - (100.0 + 300.0 * 2f64.log10())).abs() < 1e-9);
        assert_eq!(coord(190.30103), "190.3");
        assert_eq!(coord(-0.001), "0");
        assert_eq!(coord(12.0), "12");
    }

    #[test]
    fn boxes_intersect_only_with_shared_area() {
        let a = PixelBox {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        let touching = PixelBox { x0: 10.0, ..a };
        let over = PixelBox {
            x0: 9.0,
            x1: 20.0,
            ..a
        };
        assert!(!a.intersects(&touching));
        assert!(a.intersects(&over) && over.intersects(&a));
    }
}
