//! Carpet plots (Kojima et al., §1.2) an engineer reads: filled contour bands of a measure over
//! two design variables with labelled contour lines (marching squares, `super::contour`), each
//! constraint's limit drawn as a line with an arrow to its feasible side, the infeasible area
//! hatched (an SVG pattern, the bands still readable beneath), the optimum as a star, the
//! as-built design as a circle, log axes for log-scale variables, and a caption saying where
//! the other variables are held. Written as SVG directly: plotters has no fill patterns.
//!
//! Drawn in unit-square coordinates (a log variable is uniform in log x there), so the tick
//! marks carry the physical values. Neighbours: `super::contour`, `super::table::sig`; used by
//! `commands::mounts`.

use std::fmt::Write;

use super::contour::{band_polygon, iso_lines, nice_levels, Field};
use super::svg::PlotError;
use super::table::sig;

/// One axis of a carpet: a design variable's name, unit, bounds and scale.
#[derive(Clone, Debug)]
pub struct CarpetAxis {
    /// Label (name and unit).
    pub label: String,
    /// Lower bound (physical).
    pub lower: f64,
    /// Upper bound (physical).
    pub upper: f64,
    /// Logarithmic scale.
    pub log: bool,
}

impl CarpetAxis {
    fn unit(&self, x: f64) -> f64 {
        if self.log {
            (x / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (x - self.lower) / (self.upper - self.lower)
        }
    }

    /// Round physical values for the ticks, as (unit coordinate, value).
    fn ticks(&self) -> Vec<(f64, f64)> {
        let values: Vec<f64> = if self.log {
            let (a, b) = (
                self.lower.log10().floor() as i32,
                self.upper.log10().ceil() as i32,
            );
            let mut v: Vec<f64> = (a..=b)
                .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
                .filter(|x| *x >= self.lower * (1.0 - 1e-9) && *x <= self.upper * (1.0 + 1e-9))
                .collect();
            if v.len() < 3 {
                v = (0..=4)
                    .map(|k| self.lower * (self.upper / self.lower).powf(k as f64 / 4.0))
                    .collect();
            }
            v
        } else {
            let span = self.upper - self.lower;
            nice_levels(self.lower - 1e-9 * span, self.upper + 1e-9 * span, 6)
        };
        values.into_iter().map(|v| (self.unit(v), v)).collect()
    }
}

/// A constraint drawn on a carpet: its name and its normalised value (≤ 0 feasible) at each
/// grid point.
#[derive(Clone, Debug)]
pub struct CarpetLimit {
    /// Legend text (name and limit).
    pub label: String,
    /// Row-major normalised values g (> 0 is a violation).
    pub normalised: Vec<f64>,
}

/// A carpet ready to draw.
pub struct CarpetPlot<'a> {
    /// Title.
    pub title: &'a str,
    /// Caption under the plot (where the other variables are held).
    pub caption: &'a str,
    /// Horizontal axis.
    pub x: &'a CarpetAxis,
    /// Vertical axis.
    pub y: &'a CarpetAxis,
    /// What the colours show (name and unit).
    pub value_label: &'a str,
    /// Points per axis.
    pub resolution: usize,
    /// Row-major (y outer, x inner) values drawn.
    pub values: &'a [f64],
    /// The constraints.
    pub limits: &'a [CarpetLimit],
    /// The optimum in unit coordinates (a star).
    pub optimum: (f64, f64),
    /// Other marked points (unit coordinates, label): circles.
    pub markers: &'a [(f64, f64, String)],
}

const WIDTH: f64 = 900.0;
const HEIGHT: f64 = 680.0;
const LEFT: f64 = 95.0;
const TOP: f64 = 50.0;
const SIZE: f64 = 520.0;
/// About this many contour levels.
const LEVELS: usize = 10;

fn band_colour(t: f64) -> String {
    // A perceptually ordered ramp, dark blue (low: good) to yellow (high).
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    let f = t - i as f64;
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// XML text escaping.
pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

struct Frame {
    n: usize,
}

impl Frame {
    /// Pixel position of unit coordinates.
    fn px(&self, u: f64, v: f64) -> (f64, f64) {
        (LEFT + u * SIZE, TOP + (1.0 - v) * SIZE)
    }
    /// Pixel position of grid coordinates.
    fn grid(&self, p: (f64, f64)) -> (f64, f64) {
        let h = (self.n - 1) as f64;
        self.px(p.0 / h, p.1 / h)
    }
    fn points(&self, poly: &[(f64, f64)]) -> String {
        let mut s = String::new();
        for p in poly {
            let (x, y) = self.grid(*p);
            let _ = write!(s, "{x:.1},{y:.1} ");
        }
        s.trim_end().to_string()
    }
}

/// Fill the region of `field` between `lo` and `hi` with `fill`: whole cells merged along
/// rows, clipped polygons where the region's boundary crosses a cell.
fn fill_region(svg: &mut String, fr: &Frame, field: &Field, lo: f64, hi: f64, fill: &str) {
    let n = fr.n;
    let inside = |v: f64| v.is_finite() && v >= lo && v <= hi;
    for j in 0..n - 1 {
        let mut run: Option<usize> = None;
        for i in 0..=n - 1 {
            let whole = i < n - 1
                && [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
                    .iter()
                    .all(|&(a, b)| inside(field.values[b * n + a]));
            match (whole, run) {
                (true, None) => run = Some(i),
                (false, Some(start)) => {
                    let (x0, y1) = fr.grid((start as f64, j as f64));
                    let (x1, y0) = fr.grid((i as f64, j as f64 + 1.0));
                    let _ = writeln!(
                        svg,
                        r#"<rect x="{x0:.1}" y="{y0:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"#,
                        x1 - x0 + 0.3,
                        y1 - y0 + 0.3
                    );
                    run = None;
                }
                _ => {}
            }
            if !whole && i < n - 1 {
                let poly = band_polygon(field, i, j, lo, hi);
                if !poly.is_empty() {
                    let _ = writeln!(
                        svg,
                        r#"<polygon points="{}" fill="{fill}" stroke="{fill}" stroke-width="0.3"/>"#,
                        fr.points(&poly)
                    );
                }
            }
        }
    }
}

fn polyline(svg: &mut String, fr: &Frame, line: &[(f64, f64)], style: &str) {
    let _ = writeln!(
        svg,
        r#"<polyline points="{}" fill="none" {style}/>"#,
        fr.points(line)
    );
}

/// Text with a white halo under it (a stroked copy first: not every viewer knows
/// `paint-order`).
pub(super) fn text(svg: &mut String, (x, y): (f64, f64), size: u32, anchor: &str, s: &str) {
    let s = esc(s);
    let at = format!(
        r#"x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}""#
    );
    let _ = writeln!(
        svg,
        r#"<text {at} fill="white" stroke="white" stroke-width="3" stroke-linejoin="round">{s}</text><text {at}>{s}</text>"#
    );
}

/// The value of `field` at grid point `p` (bilinear), NaN off the grid.
fn sample(field: &Field, p: (f64, f64)) -> f64 {
    let n = field.nx;
    let (fx, fy) = (p.0.floor(), p.1.floor());
    if fx < 0.0 || fy < 0.0 || fx as usize >= n - 1 || fy as usize >= field.ny - 1 {
        return f64::NAN;
    }
    let (i, j, s, t) = (fx as usize, fy as usize, p.0 - fx, p.1 - fy);
    let v = |a: usize, b: usize| field.values[b * n + a];
    (1.0 - t) * ((1.0 - s) * v(i, j) + s * v(i + 1, j))
        + t * ((1.0 - s) * v(i, j + 1) + s * v(i + 1, j + 1))
}

/// A constraint's limit lines, its label and an arrow to its feasible side.
fn limit_lines(svg: &mut String, fr: &Frame, limit: &CarpetLimit) {
    let field = Field {
        nx: fr.n,
        ny: fr.n,
        values: &limit.normalised,
    };
    let lines = iso_lines(&field, 0.0);
    for line in &lines {
        polyline(svg, fr, line, r##"stroke="#b00020" stroke-width="2.2""##);
    }
    let Some(longest) = lines.iter().max_by_key(|l| l.len()) else {
        return;
    };
    if longest.len() < 2 {
        return;
    }
    let k = (longest.len() - 1) / 2;
    let (p, q) = (longest[k], longest[k + 1]);
    let (tx, ty) = (q.0 - p.0, q.1 - p.1);
    let norm = (tx * tx + ty * ty).sqrt().max(f64::MIN_POSITIVE);
    let (mut nx, mut ny) = (-ty / norm, tx / norm);
    let mid = ((p.0 + q.0) / 2.0, (p.1 + q.1) / 2.0);
    let probe = sample(&field, (mid.0 + 0.7 * nx, mid.1 + 0.7 * ny));
    if probe > 0.0 || (probe.is_nan() && sample(&field, (mid.0 - 0.7 * nx, mid.1 - 0.7 * ny)) < 0.0)
    {
        (nx, ny) = (-nx, -ny);
    }
    let from = fr.grid(mid);
    let reach = 0.06 * SIZE;
    // Grid y grows upwards, pixel y downwards.
    let tip = (from.0 + reach * nx, from.1 - reach * ny);
    let _ = writeln!(
        svg,
        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#b00020" stroke-width="2" marker-end="url(#arrow)"/>"##,
        from.0, from.1, tip.0, tip.1
    );
    text(
        svg,
        (tip.0 + 4.0 * nx, tip.1 - 4.0 * ny + 4.0),
        11,
        if nx >= 0.0 { "start" } else { "end" },
        &format!("{}: feasible side", limit.label),
    );
}

pub(super) fn star(svg: &mut String, (cx, cy): (f64, f64)) {
    let mut pts = String::new();
    for k in 0..10 {
        let r = if k % 2 == 0 { 11.0 } else { 4.5 };
        let a = std::f64::consts::PI * (k as f64 / 5.0 - 0.5);
        let _ = write!(pts, "{:.1},{:.1} ", cx + r * a.cos(), cy + r * a.sin());
    }
    let _ = writeln!(
        svg,
        r##"<polygon points="{}" fill="#ff2d2d" stroke="black" stroke-width="1"/>"##,
        pts.trim_end()
    );
}

fn axes(svg: &mut String, p: &CarpetPlot, fr: &Frame) {
    let _ = writeln!(
        svg,
        r#"<rect x="{LEFT}" y="{TOP}" width="{SIZE}" height="{SIZE}" fill="none" stroke="black"/>"#
    );
    for (u, v) in p.x.ticks() {
        let (x, y) = fr.px(u, 0.0);
        let _ = writeln!(
            svg,
            r#"<line x1="{x:.1}" y1="{y:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/>"#,
            y + 6.0
        );
        text(svg, (x, y + 20.0), 12, "middle", &sig(v, 3));
    }
    for (u, v) in p.y.ticks() {
        let (x, y) = fr.px(0.0, u);
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{x:.1}" y2="{y:.1}" stroke="black"/>"#,
            x - 6.0
        );
        text(svg, (x - 9.0, y + 4.0), 12, "end", &sig(v, 3));
    }
    let scale = |a: &CarpetAxis| if a.log { " (log scale)" } else { "" };
    text(
        svg,
        (LEFT + SIZE / 2.0, TOP + SIZE + 42.0),
        13,
        "middle",
        &format!("{}{}", p.x.label, scale(p.x)),
    );
    let (yx, yy) = (22.0, TOP + SIZE / 2.0);
    let _ = writeln!(
        svg,
        r#"<text x="{yx}" y="{yy}" font-family="sans-serif" font-size="13" text-anchor="middle" transform="rotate(-90 {yx} {yy})">{}{}</text>"#,
        esc(&p.y.label),
        scale(p.y)
    );
    let size = (WIDTH / (0.55 * p.title.chars().count().max(1) as f64)).clamp(10.0, 15.0) as u32;
    text(svg, (WIDTH / 2.0, 28.0), size, "middle", p.title);
    text(svg, (LEFT, TOP + SIZE + 70.0), 12, "start", p.caption);
}

fn legend(svg: &mut String, p: &CarpetPlot, edges: &[f64]) {
    let x = LEFT + SIZE + 40.0;
    text(svg, (x, TOP + 4.0), 12, "start", p.value_label);
    let bands = edges.len() - 1;
    let h = (SIZE * 0.6 / bands as f64).min(28.0);
    for (b, edge) in edges[..bands].iter().enumerate() {
        let y = TOP + 16.0 + (bands - 1 - b) as f64 * h;
        let _ = writeln!(
            svg,
            r#"<rect x="{x}" y="{y:.1}" width="22" height="{h:.1}" fill="{}"/>"#,
            band_colour(b as f64 / (bands - 1).max(1) as f64)
        );
        text(svg, (x + 28.0, y + h + 4.0), 11, "start", &sig(*edge, 4));
    }
    text(
        svg,
        (x + 28.0, TOP + 20.0),
        11,
        "start",
        &sig(edges[bands], 4),
    );
    let y = TOP + 40.0 + bands as f64 * h;
    let _ = writeln!(
        svg,
        r#"<rect x="{x}" y="{y:.1}" width="22" height="18" fill="url(#hatch)" stroke="black"/>"#
    );
    text(
        svg,
        (x + 28.0, y + 13.0),
        11,
        "start",
        "infeasible (hatched)",
    );
    let _ = writeln!(
        svg,
        r##"<line x1="{x}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#b00020" stroke-width="2.2"/>"##,
        y + 36.0,
        x + 22.0,
        y + 36.0
    );
    text(svg, (x + 28.0, y + 40.0), 11, "start", "constraint limit");
    star(svg, (x + 11.0, y + 62.0));
    text(svg, (x + 28.0, y + 66.0), 11, "start", "optimum");
    let _ = writeln!(
        svg,
        r#"<circle cx="{:.1}" cy="{:.1}" r="6" fill="none" stroke="black" stroke-width="2"/>"#,
        x + 11.0,
        y + 88.0
    );
    text(svg, (x + 28.0, y + 92.0), 11, "start", "as built");
}

/// The filled bands between `edges` and the labelled contour lines at `levels`.
fn contour_bands(svg: &mut String, fr: &Frame, field: &Field, edges: &[f64], levels: &[f64]) {
    let bands = edges.len() - 1;
    for b in 0..bands {
        let (a, z) = (
            if b == 0 { f64::NEG_INFINITY } else { edges[b] },
            if b == bands - 1 {
                f64::INFINITY
            } else {
                edges[b + 1]
            },
        );
        fill_region(
            svg,
            fr,
            field,
            a,
            z,
            &band_colour(b as f64 / (bands - 1).max(1) as f64),
        );
    }
    for level in levels {
        for line in iso_lines(field, *level) {
            polyline(
                svg,
                fr,
                &line,
                r#"stroke="black" stroke-width="0.7" stroke-opacity="0.75""#,
            );
            if line.len() >= 8 {
                let at = fr.grid(line[line.len() / 2]);
                text(svg, (at.0, at.1 + 4.0), 10, "middle", &sig(*level, 3));
            }
        }
    }
}

/// The infeasible area (any constraint's normalised value above 0) hatched, then each
/// limit's line with its arrow.
fn hatched_limits(svg: &mut String, fr: &Frame, p: &CarpetPlot) {
    let n = p.resolution;
    let worst: Vec<f64> = (0..n * n)
        .map(|k| {
            p.limits
                .iter()
                .map(|l| l.normalised[k])
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    let wf = Field {
        nx: n,
        ny: n,
        values: &worst,
    };
    fill_region(svg, fr, &wf, 0.0, f64::INFINITY, "url(#hatch)");
    for limit in p.limits {
        limit_lines(svg, fr, limit);
    }
}

/// Render to an SVG string.
pub fn render_carpet(p: &CarpetPlot) -> Result<String, PlotError> {
    let n = p.resolution;
    let finite: Vec<f64> = p.values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() || n < 2 || p.values.len() != n * n {
        return Err(PlotError::Empty {
            title: p.title.to_string(),
        });
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let levels = nice_levels(lo, hi, LEVELS);
    let mut edges = vec![lo];
    edges.extend(&levels);
    edges.push(hi);
    let fr = Frame { n };
    let field = Field {
        nx: n,
        ny: n,
        values: p.values,
    };
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}">"#
    );
    svg.push_str(concat!(
        r#"<defs><pattern id="hatch" width="8" height="8" patternUnits="userSpaceOnUse" patternTransform="rotate(45)">"#,
        r#"<rect width="8" height="8" fill="white" fill-opacity="0.25"/><line x1="0" y1="0" x2="0" y2="8" stroke="black" stroke-width="1.6"/></pattern>"#,
        r##"<marker id="arrow" viewBox="0 0 10 10" refX="8" refY="5" markerWidth="7" markerHeight="7" orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#b00020"/></marker></defs>"##,
        "\n"
    ));
    let _ = writeln!(
        svg,
        r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{LEFT}" y="{TOP}" width="{SIZE}" height="{SIZE}" fill="#bebebe"/>"##
    );
    contour_bands(&mut svg, &fr, &field, &edges, &levels);
    if !p.limits.is_empty() {
        hatched_limits(&mut svg, &fr, p);
    }
    for (u, v, label) in p.markers {
        let (x, y) = fr.px(*u, *v);
        let _ = writeln!(
            svg,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="none" stroke="white" stroke-width="2.5"/>"#
        );
        text(&mut svg, (x + 9.0, y + 16.0), 12, "start", label);
    }
    let (sx, sy) = fr.px(p.optimum.0, p.optimum.1);
    star(&mut svg, (sx, sy));
    text(&mut svg, (sx + 12.0, sy - 8.0), 12, "start", "optimum");
    axes(&mut svg, p, &fr);
    legend(&mut svg, p, &edges);
    svg.push_str("</svg>\n");
    Ok(svg)
}
