//! Where the legend and the marker labels go: the legend in the corner of the plotting area
//! that hides the fewest curve points, then each label by a greedy placer — near positions
//! first, then rings stacked further away, the first ring with a free position wins and,
//! within it, the position covering the fewest curve points — so no two labels overprint
//! each other, the legend or a dashed-line label. Labels that had to move away from their
//! marker get a thin leader line.
//!
//! Neighbours: uses [`super::frame`]; used by [`super`].

use super::frame::{text_box, text_extent, PixelBox};

/// Font size of legend entries and marker labels, px.
pub(super) const LABEL_SIZE: f64 = 11.0;
/// Gap between a marker and its label, px.
const GAP: f64 = 6.0;
/// Rings of stacked positions tried above and below a marker before giving up.
const RINGS: usize = 10;
/// Inset of the legend from the plotting area's edges, px.
const LEGEND_INSET: f64 = 8.0;
/// Legend row height, px.
pub(super) const LEGEND_ROW: f64 = 17.0;
/// Legend padding inside its border, px.
pub(super) const LEGEND_PAD: f64 = 6.0;
/// Length of the line sample in a legend row, px.
pub(super) const LEGEND_SAMPLE: f64 = 22.0;
/// Radius of a marker circle, px.
pub(super) const MARKER_RADIUS: f64 = 4.0;

/// The legend's box for `labels`: the corner of `area` whose box covers the fewest of the
/// `points`, upper right on a tie.
pub(super) fn legend_box(area: &PixelBox, labels: &[&str], points: &[(f64, f64)]) -> PixelBox {
    let text_w = labels
        .iter()
        .map(|l| text_extent(LABEL_SIZE, l).0)
        .fold(0.0, f64::max);
    let w = 2.0 * LEGEND_PAD + LEGEND_SAMPLE + LEGEND_PAD + text_w;
    let h = 2.0 * LEGEND_PAD + LEGEND_ROW * labels.len() as f64;
    let (l, r) = (area.x0 + LEGEND_INSET, area.x1 - LEGEND_INSET - w);
    let (t, b) = (area.y0 + LEGEND_INSET, area.y1 - LEGEND_INSET - h);
    let corners = [(r, t), (l, t), (r, b), (l, b)];
    let boxes = corners.map(|(x, y)| PixelBox {
        x0: x,
        y0: y,
        x1: x + w,
        y1: y + h,
    });
    let covered = |b: &PixelBox| points.iter().filter(|&&p| b.holds(p)).count();
    let mut best = boxes[0];
    let mut best_count = covered(&best);
    for b in &boxes[1..] {
        let c = covered(b);
        if c < best_count {
            (best, best_count) = (*b, c);
        }
    }
    best
}

/// A marker's label as placed: its box and, when it sits away from the marker, where its
/// leader line starts on the box.
#[derive(Clone, Debug)]
pub(super) struct PlacedLabel {
    /// The text's box; the text's top-left corner is the box's.
    pub bounds: PixelBox,
    /// The point of the box nearest the marker, for a leader line, when the label had to
    /// move off the near positions.
    pub leader_from: Option<(f64, f64)>,
}

/// Candidate top-left corners for a `w × h` label at marker pixel `(px, py)`, ring by ring:
/// ring 0 the six positions touching the marker, ring k the four corner positions moved k
/// label heights up (above) or down (below).
fn rings(px: f64, py: f64, w: f64, h: f64) -> Vec<Vec<(f64, f64)>> {
    let (right, left) = (px + GAP, px - GAP - w);
    let (above, below) = (py - GAP - h, py + GAP);
    let mut out = vec![vec![
        (right, above),
        (left, above),
        (right, below),
        (left, below),
        (px + GAP + MARKER_RADIUS, py - h / 2.0),
        (px - GAP - MARKER_RADIUS - w, py - h / 2.0),
    ]];
    for k in 1..=RINGS {
        let step = k as f64 * (h + 2.0);
        out.push(vec![
            (right, above - step),
            (left, above - step),
            (right, below + step),
            (left, below + step),
        ]);
    }
    out
}

/// Place one label per marker (`markers` in pixels), clear of `obstacles`, of each other and
/// of every marker circle, inside `area`. A label with no free position anywhere goes where
/// it overlaps least.
pub(super) fn place_labels(
    area: &PixelBox,
    markers: &[(f64, f64)],
    labels: &[&str],
    obstacles: &[PixelBox],
    points: &[(f64, f64)],
) -> Vec<PlacedLabel> {
    let mut taken: Vec<PixelBox> = obstacles.to_vec();
    taken.extend(markers.iter().map(|&(x, y)| PixelBox {
        x0: x - MARKER_RADIUS - 1.0,
        y0: y - MARKER_RADIUS - 1.0,
        x1: x + MARKER_RADIUS + 1.0,
        y1: y + MARKER_RADIUS + 1.0,
    }));
    let covered = |b: &PixelBox| points.iter().filter(|&&p| b.holds(p)).count();
    let overlap = |b: &PixelBox, taken: &[PixelBox]| -> f64 {
        taken
            .iter()
            .map(|t| {
                let w = (b.x1.min(t.x1) - b.x0.max(t.x0)).max(0.0);
                let h = (b.y1.min(t.y1) - b.y0.max(t.y0)).max(0.0);
                w * h
            })
            .sum()
    };
    let mut placed = Vec::with_capacity(markers.len());
    for (&(px, py), label) in markers.iter().zip(labels) {
        let (w, h) = text_extent(LABEL_SIZE, label);
        let mut choice: Option<(usize, PixelBox)> = None;
        let mut fallback: Option<(f64, usize, PixelBox)> = None;
        for (ring, corners) in rings(px, py, w, h).into_iter().enumerate() {
            let mut best: Option<(usize, PixelBox)> = None;
            for corner in corners {
                let b = text_box(corner, LABEL_SIZE, label);
                if !area.contains(&b) {
                    continue;
                }
                let o = overlap(&b, &taken);
                if o > 0.0 {
                    if fallback.is_none_or(|(fo, _, _)| o < fo) {
                        fallback = Some((o, ring, b));
                    }
                    continue;
                }
                let c = covered(&b);
                if best.is_none_or(|(bc, _)| c < bc) {
                    best = Some((c, b));
                }
            }
            if let Some((_, b)) = best {
                choice = Some((ring, b));
                break;
            }
        }
        let (ring, bounds) = choice
            .or(fallback.map(|(_, r, b)| (r, b)))
            .unwrap_or_else(|| (0, text_box((px + GAP, py - GAP - h), LABEL_SIZE, label)));
        taken.push(bounds);
        let leader_from = (ring > 0).then(|| {
            (
                px.clamp(bounds.x0, bounds.x1),
                py.clamp(bounds.y0, bounds.y1),
            )
        });
        placed.push(PlacedLabel {
            bounds,
            leader_from,
        });
    }
    placed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area() -> PixelBox {
        PixelBox {
            x0: 0.0,
            y0: 0.0,
            x1: 700.0,
            y1: 400.0,
        }
    }

    #[test]
    fn crowded_markers_get_disjoint_labels_clear_of_the_legend() {
        // Five peaks within a few pixels of each other, right under the legend.
        let markers: Vec<(f64, f64)> = (0..5).map(|i| (600.0 + 3.0 * i as f64, 40.0)).collect();
        let labels = ["front 12.3 Hz"; 5];
        let legend = legend_box(&area(), &["front", "rear"], &markers);
        let placed = place_labels(&area(), &markers, &labels, &[legend], &[]);
        for (i, a) in placed.iter().enumerate() {
            assert!(area().contains(&a.bounds));
            assert!(!a.bounds.intersects(&legend), "label {i} under the legend");
            for b in &placed[i + 1..] {
                assert!(!a.bounds.intersects(&b.bounds), "{a:?} and {b:?}");
            }
        }
        assert!(placed.iter().any(|p| p.leader_from.is_some()));
    }

    #[test]
    fn legend_avoids_the_corner_the_curve_fills() {
        // A curve crowding the upper right: the legend goes to the upper left.
        let points: Vec<(f64, f64)> = (0..100).map(|i| (600.0 + i as f64, 20.0)).collect();
        let b = legend_box(&area(), &["a"], &points);
        assert!(b.x0 < 100.0 && b.y0 < 100.0, "{b:?}");
    }
}
