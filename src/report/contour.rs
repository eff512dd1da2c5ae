//! Contours of a field sampled on a regular grid: iso-lines by marching squares (joined into
//! polylines) and filled regions by clipping each cell against a level (Sutherland–Hodgman
//! with the values interpolated linearly along the cell's edges). Both resolve a saddle cell
//! the same way — the region above the level is joined through the cell's centre — so filled
//! bands and their boundary lines agree.
//!
//! Coordinates are grid indices: point (i, j) is column i, row j; values are row-major (row j
//! holds `nx` values). Neighbours: used by `report::carpet`; uses nothing else.

use std::collections::HashMap;

/// A field on an `nx` × `ny` grid, row-major.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// `nx · ny` values, row j at `j·nx ..`.
    pub values: &'a [f64],
}

impl Field<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }

    /// The corners of cell (i, j), counter-clockwise from (i, j), with their values.
    fn cell(&self, i: usize, j: usize) -> [(f64, f64, f64); 4] {
        let (x, y) = (i as f64, j as f64);
        [
            (x, y, self.at(i, j)),
            (x + 1.0, y, self.at(i + 1, j)),
            (x + 1.0, y + 1.0, self.at(i + 1, j + 1)),
            (x, y + 1.0, self.at(i, j + 1)),
        ]
    }
}

/// Where `level` crosses the edge a → b (linear interpolation).
fn crossing(a: (f64, f64, f64), b: (f64, f64, f64), level: f64) -> (f64, f64, f64) {
    let t = (level - a.2) / (b.2 - a.2);
    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), level)
}

/// The part of polygon `poly` (points with values) where `sign·(v − level) ≥ 0`.
fn clip(poly: &[(f64, f64, f64)], level: f64, sign: f64) -> Vec<(f64, f64, f64)> {
    let inside = |p: &(f64, f64, f64)| sign * (p.2 - level) >= 0.0;
    let mut out = Vec::with_capacity(poly.len() + 2);
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        match (inside(&a), inside(&b)) {
            (true, true) => out.push(b),
            (true, false) => out.push(crossing(a, b, level)),
            (false, true) => {
                out.push(crossing(a, b, level));
                out.push(b);
            }
            (false, false) => {}
        }
    }
    out
}

/// The region of cell (i, j) where `lo ≤ v ≤ hi` (either bound may be infinite), as a
/// polygon in grid coordinates; empty when the cell has no such part or a value is not finite.
pub fn band_polygon(field: &Field, i: usize, j: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let cell = field.cell(i, j);
    if cell.iter().any(|c| !c.2.is_finite()) {
        return Vec::new();
    }
    let mut poly = cell.to_vec();
    if lo.is_finite() {
        poly = clip(&poly, lo, 1.0);
    }
    if hi.is_finite() && poly.len() >= 3 {
        poly = clip(&poly, hi, -1.0);
    }
    if poly.len() < 3 {
        return Vec::new();
    }
    poly.into_iter().map(|p| (p.0, p.1)).collect()
}

/// An edge of the grid: the horizontal edge right of point (i, j) or the vertical one above it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Edge {
    Right(usize, usize),
    Up(usize, usize),
}

/// The iso-line segments of one cell at `level`, as pairs of edges (marching squares; a
/// saddle's low corners are cut off, joining its high ones as [`band_polygon`] does).
fn cell_segments(field: &Field, i: usize, j: usize, level: f64) -> Vec<(Edge, Edge)> {
    let c = field.cell(i, j);
    if c.iter().any(|p| !p.2.is_finite()) {
        return Vec::new();
    }
    let high: Vec<bool> = c.iter().map(|p| p.2 >= level).collect();
    // Edge k runs from corner k to corner k + 1.
    let edges = [
        Edge::Right(i, j),
        Edge::Up(i + 1, j),
        Edge::Right(i, j + 1),
        Edge::Up(i, j),
    ];
    // Walk the boundary: each low corner run is cut off by a segment from the edge entering
    // it to the edge leaving it.
    let mut segments = Vec::new();
    for k in 0..4 {
        let prev = (k + 3) % 4;
        if !high[k] && high[prev] {
            // The run of low corners starting at k.
            let mut end = k;
            while !high[(end + 1) % 4] {
                end = (end + 1) % 4;
            }
            segments.push((edges[prev], edges[end]));
        }
    }
    segments
}

/// The point where `level` crosses `edge`.
fn edge_point(field: &Field, edge: Edge, level: f64) -> (f64, f64) {
    let (a, b) = match edge {
        Edge::Right(i, j) => (
            (i as f64, j as f64, field.at(i, j)),
            (i as f64 + 1.0, j as f64, field.at(i + 1, j)),
        ),
        Edge::Up(i, j) => (
            (i as f64, j as f64, field.at(i, j)),
            (i as f64, j as f64 + 1.0, field.at(i, j + 1)),
        ),
    };
    let p = crossing(a, b, level);
    (p.0, p.1)
}

/// The iso-lines of `field` at `level`, each a polyline in grid coordinates (closed loops end
/// where they start), by marching squares.
pub fn iso_lines(field: &Field, level: f64) -> Vec<Vec<(f64, f64)>> {
    if field.nx < 2 || field.ny < 2 || !level.is_finite() {
        return Vec::new();
    }
    let mut next: HashMap<Edge, Vec<Edge>> = HashMap::new();
    let mut order = Vec::new();
    for j in 0..field.ny - 1 {
        for i in 0..field.nx - 1 {
            for (a, b) in cell_segments(field, i, j, level) {
                next.entry(a).or_default().push(b);
                next.entry(b).or_default().push(a);
                order.push(a);
            }
        }
    }
    let mut lines = Vec::new();
    // Open lines start at an edge with one neighbour (the grid's boundary); loops anywhere.
    let mut starts: Vec<Edge> = order
        .iter()
        .copied()
        .filter(|e| next.get(e).map_or(0, |n| n.len()) == 1)
        .collect();
    starts.extend(order.iter().copied());
    for start in starts {
        if next.get(&start).is_none_or(|n| n.is_empty()) {
            continue;
        }
        let mut line = vec![edge_point(field, start, level)];
        let mut at = start;
        while let Some(to) = next.get_mut(&at).and_then(|n| n.pop()) {
            if let Some(back) = next.get_mut(&to) {
                if let Some(k) = back.iter().position(|e| *e == at) {
                    back.swap_remove(k);
                }
            }
            line.push(edge_point(field, to, level));
            at = to;
        }
        lines.push(line);
    }
    lines
}

/// About `count` round contour levels strictly inside (lo, hi): steps of 1, 2 or 5 × 10ⁿ.
pub fn nice_levels(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || count == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / count as f64;
    let mag = 10f64.powf(raw.log10().floor());
    // The round step whose number of levels is nearest `count`.
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .min_by(|a, b| {
            let off = |s: &f64| ((hi - lo) / s - count as f64).abs();
            off(a).total_cmp(&off(b))
        })
        .unwrap_or(mag);
    let first = (lo / step).floor() as i64 + 1;
    (first..)
        .map(|k| k as f64 * step)
        .take_while(|v| *v < hi)
        .filter(|v| *v > lo)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r(i, j) = distance from the grid's centre: its iso-line at r0 is a circle.
    fn cone(n: usize) -> Vec<f64> {
        let c = (n - 1) as f64 / 2.0;
        (0..n * n)
            .map(|k| {
                let (i, j) = ((k % n) as f64, (k / n) as f64);
                ((i - c).powi(2) + (j - c).powi(2)).sqrt()
            })
            .collect()
    }

    #[test]
    fn the_iso_line_of_a_cone_is_one_closed_circle() {
        let n = 41;
        let v = cone(n);
        let f = Field {
            nx: n,
            ny: n,
            values: &v,
        };
        let lines = iso_lines(&f, 12.0);
        assert_eq!(lines.len(), 1, "{} lines", lines.len());
        let line = &lines[0];
        assert_eq!(line.first(), line.last(), "closed");
        let c = 20.0;
        for p in line {
            let r = ((p.0 - c).powi(2) + (p.1 - c).powi(2)).sqrt();
            // Linear interpolation of r along a cell edge: within a cell's chord error.
            assert!((r - 12.0).abs() < 0.05, "r = {r} at {p:?}");
        }
        // About 2π·12 / (cell size) crossings: one per edge cut.
        assert!(line.len() > 70 && line.len() < 110, "{}", line.len());
    }

    #[test]
    fn the_band_polygons_tile_the_annulus() {
        let n = 41;
        let v = cone(n);
        let f = Field {
            nx: n,
            ny: n,
            values: &v,
        };
        let area = |poly: &[(f64, f64)]| {
            let m = poly.len();
            (0..m)
                .map(|k| {
                    let (a, b) = (poly[k], poly[(k + 1) % m]);
                    a.0 * b.1 - b.0 * a.1
                })
                .sum::<f64>()
                .abs()
                / 2.0
        };
        let mut inner = 0.0;
        let mut ring = 0.0;
        let mut total = 0.0;
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                inner += area(&band_polygon(&f, i, j, f64::NEG_INFINITY, 8.0));
                ring += area(&band_polygon(&f, i, j, 8.0, 12.0));
                total += area(&band_polygon(&f, i, j, f64::NEG_INFINITY, f64::INFINITY));
            }
        }
        let pi = std::f64::consts::PI;
        assert!((total - 1600.0).abs() < 1e-9, "{total}");
        assert!((inner - pi * 64.0).abs() < 0.01 * pi * 64.0, "{inner}");
        assert!((ring - pi * 80.0).abs() < 0.01 * pi * 80.0, "{ring}");
    }

    #[test]
    fn a_saddle_joins_its_high_corners_in_lines_and_fill_alike() {
        // Corners (0,0) and (1,1) high, the other two low.
        let v = [1.0, -1.0, -1.0, 1.0];
        let f = Field {
            nx: 2,
            ny: 2,
            values: &v,
        };
        assert_eq!(iso_lines(&f, 0.0).len(), 2);
        // The high region is one hexagon through both high corners.
        let hex = band_polygon(&f, 0, 0, 0.0, f64::INFINITY);
        assert_eq!(hex.len(), 6, "{hex:?}");
    }

    #[test]
    fn nice_levels_are_round_and_inside() {
        let l = nice_levels(0.03, 0.97, 5);
        assert_eq!(l.len(), 4, "{l:?}");
        for (a, b) in l.iter().zip([0.2, 0.4, 0.6, 0.8]) {
            assert!((a - b).abs() < 1e-12, "{l:?}");
        }
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
        let l = nice_levels(0.0812, 0.2391, 8);
        assert!(
            l.iter().all(|v| *v > 0.0812 && *v < 0.2391) && l.len() >= 5,
            "{l:?}"
        );
    }
}
