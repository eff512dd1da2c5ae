//! The plane of two measures: every design evaluated as a faint cloud (infeasible ones as
//! crosses), the exact front as marked points joined in order, the knee, the as-built design
//! and the optimum; "lower is better" on both axes, units in the labels. Written as SVG
//! directly, in the carpet's style.
//!
//! Neighbours: `super::carpet`'s text helpers, `super::contour::nice_levels` for ticks; used by
//! `commands::mounts`.

use std::fmt::Write;

use super::carpet::{esc, star, text};
use super::contour::nice_levels;
use super::svg::PlotError;
use super::table::sig;

/// A front ready to draw (both measures lower-is-better).
pub struct FrontPlot<'a> {
    /// Title.
    pub title: &'a str,
    /// First measure: name and unit.
    pub x_label: &'a str,
    /// Second measure: name and unit.
    pub y_label: &'a str,
    /// Every design evaluated: (first, second, feasible).
    pub cloud: &'a [(f64, f64, bool)],
    /// The front, in order.
    pub front: &'a [(f64, f64)],
    /// Index of the knee in `front`.
    pub knee: Option<usize>,
    /// The optimum (a star).
    pub optimum: (f64, f64),
    /// Other marked designs (circles) with labels.
    pub markers: &'a [(f64, f64, String)],
    /// A line of text under the plot.
    pub caption: &'a str,
}

const WIDTH: f64 = 820.0;
const HEIGHT: f64 = 600.0;
const LEFT: f64 = 100.0;
const TOP: f64 = 50.0;
const W: f64 = 660.0;
const H: f64 = 440.0;

struct Map {
    x: (f64, f64),
    y: (f64, f64),
}

impl Map {
    fn px(&self, p: (f64, f64)) -> (f64, f64) {
        (
            LEFT + (p.0 - self.x.0) / (self.x.1 - self.x.0) * W,
            TOP + (1.0 - (p.1 - self.y.0) / (self.y.1 - self.y.0)) * H,
        )
    }
}

/// The axis range around the front and the markers (the cloud may run off it: it is
/// clipped), padded by 8 %.
fn range(values: impl Iterator<Item = f64> + Clone) -> Option<(f64, f64)> {
    let lo = values
        .clone()
        .filter(|v| v.is_finite())
        .fold(f64::INFINITY, f64::min);
    let hi = values
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return None;
    }
    let pad = if hi > lo {
        0.08 * (hi - lo)
    } else {
        0.1 * lo.abs().max(1e-12)
    };
    Some((lo - pad, hi + pad))
}

/// Render to an SVG string.
pub fn render_front(p: &FrontPlot) -> Result<String, PlotError> {
    let shown = p
        .front
        .iter()
        .copied()
        .chain(std::iter::once(p.optimum))
        .chain(p.markers.iter().map(|m| (m.0, m.1)));
    let (Some(x), Some(y)) = (range(shown.clone().map(|q| q.0)), range(shown.map(|q| q.1))) else {
        return Err(PlotError::Empty {
            title: p.title.to_string(),
        });
    };
    let map = Map { x, y };
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}">"#
    );
    let _ = writeln!(
        svg,
        r#"<defs><clipPath id="plane"><rect x="{LEFT}" y="{TOP}" width="{W}" height="{H}"/></clipPath></defs><rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
    );
    svg.push_str("<g clip-path=\"url(#plane)\">\n");
    for &(a, b, feasible) in p.cloud {
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        let (cx, cy) = map.px((a, b));
        if feasible {
            let _ = writeln!(
                svg,
                r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="2.2" fill="#5a5a5a" fill-opacity="0.25"/>"##
            );
        } else {
            let _ = writeln!(
                svg,
                r##"<path d="M{:.1},{:.1}l5,5m0,-5l-5,5" stroke="#d62728" stroke-opacity="0.45" stroke-width="1"/>"##,
                cx - 2.5,
                cy - 2.5
            );
        }
    }
    let mut line = String::new();
    for q in p.front {
        let (a, b) = map.px(*q);
        let _ = write!(line, "{a:.1},{b:.1} ");
    }
    let _ = writeln!(
        svg,
        r##"<polyline points="{}" fill="none" stroke="#1f77b4" stroke-width="2"/>"##,
        line.trim_end()
    );
    for q in p.front {
        let (a, b) = map.px(*q);
        let _ = writeln!(
            svg,
            r##"<circle cx="{a:.1}" cy="{b:.1}" r="4" fill="#1f77b4" stroke="white"/>"##
        );
    }
    svg.push_str("</g>\n");
    if let Some(k) = p.knee.and_then(|k| p.front.get(k)) {
        let (a, b) = map.px(*k);
        let _ = writeln!(
            svg,
            r##"<path d="M{a:.1},{:.1}l8,8l-8,8l-8,-8z" fill="#ff7f0e" stroke="black"/>"##,
            b - 8.0
        );
        text(&mut svg, (a + 11.0, b - 8.0), 12, "start", "knee");
    }
    for (a, b, label) in p.markers {
        let (cx, cy) = map.px((*a, *b));
        let _ = writeln!(
            svg,
            r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="7" fill="none" stroke="black" stroke-width="2"/>"#
        );
        text(&mut svg, (cx + 10.0, cy + 16.0), 12, "start", label);
    }
    let o = map.px(p.optimum);
    star(&mut svg, o);
    text(&mut svg, (o.0 + 12.0, o.1 - 8.0), 12, "start", "optimum");
    axes(&mut svg, p, &map);
    svg.push_str("</svg>\n");
    Ok(svg)
}

fn axes(svg: &mut String, p: &FrontPlot, map: &Map) {
    let _ = writeln!(
        svg,
        r#"<rect x="{LEFT}" y="{TOP}" width="{W}" height="{H}" fill="none" stroke="black"/>"#
    );
    for v in nice_levels(map.x.0, map.x.1, 7) {
        let (x, y) = map.px((v, map.y.0));
        let _ = writeln!(
            svg,
            r#"<line x1="{x:.1}" y1="{y:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/>"#,
            y + 6.0
        );
        text(svg, (x, y + 20.0), 12, "middle", &sig(v, 3));
    }
    for v in nice_levels(map.y.0, map.y.1, 7) {
        let (x, y) = map.px((map.x.0, v));
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{x:.1}" y2="{y:.1}" stroke="black"/>"#,
            x - 6.0
        );
        text(svg, (x - 9.0, y + 4.0), 12, "end", &sig(v, 3));
    }
    let fit = |s: &str, room: f64| {
        (room / (0.55 * s.chars().count().max(1) as f64)).clamp(9.0, 13.0) as u32
    };
    let xl = format!("{} — lower is better →", p.x_label);
    text(
        svg,
        (LEFT + W / 2.0, TOP + H + 42.0),
        fit(&xl, W + 150.0),
        "middle",
        &xl,
    );
    let (yx, yy) = (24.0, TOP + H / 2.0);
    let yl = format!("← lower is better — {}", p.y_label);
    let _ = writeln!(
        svg,
        r#"<text x="{yx}" y="{yy}" font-family="sans-serif" font-size="{}" text-anchor="middle" transform="rotate(-90 {yx} {yy})">{}</text>"#,
        fit(&yl, H + 100.0),
        esc(&yl)
    );
    text(svg, (WIDTH / 2.0, 28.0), 15, "middle", p.title);
    text(svg, (LEFT, TOP + H + 70.0), 12, "start", p.caption);
    let lx = LEFT + W - 210.0;
    let ly = TOP + 14.0;
    let _ = writeln!(
        svg,
        r##"<rect x="{:.1}" y="{:.1}" width="205" height="62" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
        lx - 4.0,
        ly - 10.0
    );
    let _ = writeln!(
        svg,
        r##"<circle cx="{:.1}" cy="{ly:.1}" r="4" fill="#1f77b4"/>"##,
        lx + 6.0
    );
    text(
        svg,
        (lx + 16.0, ly + 4.0),
        11,
        "start",
        "front (each point an optimum)",
    );
    let _ = writeln!(
        svg,
        r##"<circle cx="{:.1}" cy="{:.1}" r="2.2" fill="#5a5a5a" fill-opacity="0.5"/>"##,
        lx + 6.0,
        ly + 18.0
    );
    text(
        svg,
        (lx + 16.0, ly + 22.0),
        11,
        "start",
        "feasible design evaluated",
    );
    let _ = writeln!(
        svg,
        r##"<path d="M{:.1},{:.1}l5,5m0,-5l-5,5" stroke="#d62728" stroke-width="1"/>"##,
        lx + 3.5,
        ly + 33.5
    );
    text(
        svg,
        (lx + 16.0, ly + 40.0),
        11,
        "start",
        "infeasible design evaluated",
    );
}
