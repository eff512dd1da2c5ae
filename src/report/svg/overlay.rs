//! The layer written over plotters' mesh: curves, dashed vertical lines, the legend, marker
//! circles and their labels, in our own SVG at sub-pixel precision ([`super::frame`]), laid
//! out by [`super::labels`]. Every legend, label and plotting area carries its box as a
//! `data-box="x0 y0 x1 y1"` attribute, so a test (or a user's script) can check the layout.
//!
//! Neighbours: uses [`super::frame`], [`super::labels`]; used by [`super`].

use std::fmt::Write as _;

use super::frame::{self, coord, hex, Frame, PixelBox};
use super::labels::{
    legend_box, place_labels, LABEL_SIZE, LEGEND_PAD, LEGEND_ROW, LEGEND_SAMPLE, MARKER_RADIUS,
};
use super::{LinePlot, Marker, VerticalLine};

/// Series colours, cycled when a plot has more series than entries.
const PALETTE: [(u8, u8, u8); 8] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
];

/// Stroke width of a curve, px.
const CURVE_WIDTH: f64 = 2.0;

/// The overlay being written for one plot.
pub(super) struct Overlay<'p, 'a> {
    plot: &'p LinePlot<'a>,
    /// The main chart's frame (legend and labels go there).
    frame: &'p Frame,
    out: String,
    /// Boxes labels must keep clear of.
    obstacles: Vec<PixelBox>,
    /// Curve vertices in the main chart, in pixels: the legend and labels avoid them.
    points: Vec<(f64, f64)>,
}

impl<'p, 'a> Overlay<'p, 'a> {
    /// An empty overlay on `frame`, the main chart's.
    pub(super) fn new(plot: &'p LinePlot<'a>, frame: &'p Frame) -> Self {
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<g class="plot-area" data-box="{}"></g>"#,
            frame.area.attribute()
        );
        Overlay {
            plot,
            frame,
            out,
            obstacles: Vec::new(),
            points: Vec::new(),
        }
    }

    /// Dashed vertical lines across every frame, labelled at the top of the first.
    pub(super) fn lines(&mut self, lines: &[VerticalLine], frames: &[Frame]) {
        for l in lines {
            let col = self.frame.column(l.x);
            if !l.x.is_finite() || !(self.frame.area.x0..=self.frame.area.x1).contains(&col) {
                continue;
            }
            for f in frames {
                let a = &f.area;
                frame::line(
                    &mut self.out,
                    ((col, a.y0), (col, a.y1)),
                    "#555555",
                    1.0,
                    Some("5 4"),
                );
            }
            let area = &self.frame.area;
            let (w, _) = frame::text_extent(LABEL_SIZE, &l.label);
            let x = if col + 3.0 + w <= area.x1 {
                col + 3.0
            } else {
                col - 3.0 - w
            };
            let b = frame::text_box((x, area.y0 + 2.0), LABEL_SIZE, &l.label);
            let _ = writeln!(
                self.out,
                r#"<g class="line-label" data-box="{}">"#,
                b.attribute()
            );
            frame::text(&mut self.out, (b.x0, b.y0), LABEL_SIZE, &l.label);
            self.out.push_str("</g>\n");
            self.obstacles.push(b);
        }
    }

    /// The chart's curves, per series its runs of drawable points.
    pub(super) fn curves(&mut self, segments: &[Vec<Vec<(f64, f64)>>]) {
        for (i, runs) in segments.iter().enumerate() {
            let colour = hex(PALETTE[i % PALETTE.len()]);
            for run in runs {
                let pixels: Vec<(f64, f64)> = run.iter().map(|&p| self.frame.pixel(p)).collect();
                let drawn = frame::simplify(&pixels, frame::SIMPLIFY_TOLERANCE);
                frame::path(&mut self.out, &drawn, &colour, CURVE_WIDTH, "curve");
                self.points.extend(pixels);
            }
        }
    }

    /// The phase panel's curves on `frame`, coloured like the chart's.
    pub(super) fn phase_curves(&mut self, segments: &[Vec<Vec<(f64, f64)>>], frame: &Frame) {
        let _ = writeln!(
            self.out,
            r#"<g class="phase-area" data-box="{}"></g>"#,
            frame.area.attribute()
        );
        for (i, runs) in segments.iter().enumerate() {
            let colour = hex(PALETTE[i % PALETTE.len()]);
            for run in runs {
                let pixels: Vec<(f64, f64)> = run.iter().map(|&p| frame.pixel(p)).collect();
                let drawn = frame::simplify(&pixels, frame::SIMPLIFY_TOLERANCE);
                frame::path(&mut self.out, &drawn, &colour, CURVE_WIDTH, "phase-curve");
            }
        }
    }

    /// The legend (when any series is labelled), then the markers and their labels.
    pub(super) fn legend_and_markers(&mut self, markers: &[&Marker]) {
        let marker_px: Vec<(f64, f64)> = markers
            .iter()
            .map(|m| self.frame.pixel((m.x, m.y)))
            .collect();
        let entries: Vec<(usize, &str)> = self
            .plot
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .map(|(i, s)| (i, s.label.as_str()))
            .collect();
        if !entries.is_empty() {
            let labels: Vec<&str> = entries.iter().map(|e| e.1).collect();
            let avoid: Vec<(f64, f64)> = self.points.iter().chain(&marker_px).copied().collect();
            let b = legend_box(&self.frame.area, &labels, &avoid);
            self.legend(&b, &entries);
            self.obstacles.push(b);
        }
        let labels: Vec<&str> = markers.iter().map(|m| m.label.as_str()).collect();
        let placed = place_labels(
            &self.frame.area,
            &marker_px,
            &labels,
            &self.obstacles,
            &self.points,
        );
        for ((&at, label), p) in marker_px.iter().zip(&labels).zip(&placed) {
            let _ = writeln!(
                self.out,
                r##"<circle cx="{}" cy="{}" r="{MARKER_RADIUS}" fill="none" stroke="#000000" stroke-width="2"/>"##,
                coord(at.0),
                coord(at.1)
            );
            if let Some(from) = p.leader_from {
                frame::line(&mut self.out, (at, from), "#000000", 0.6, None);
            }
            let _ = writeln!(
                self.out,
                r#"<g class="marker-label" data-box="{}">"#,
                p.bounds.attribute()
            );
            frame::text(&mut self.out, (p.bounds.x0, p.bounds.y0), LABEL_SIZE, label);
            self.out.push_str("</g>\n");
        }
    }

    fn legend(&mut self, b: &PixelBox, entries: &[(usize, &str)]) {
        let _ = writeln!(
            self.out,
            r##"<g class="legend" data-box="{}"><rect x="{}" y="{}" width="{}" height="{}" fill="#FFFFFF" fill-opacity="0.85" stroke="#000000" stroke-opacity="0.5"/>"##,
            b.attribute(),
            coord(b.x0),
            coord(b.y0),
            coord(b.x1 - b.x0),
            coord(b.y1 - b.y0)
        );
        for (row, &(i, label)) in entries.iter().enumerate() {
            let top = b.y0 + LEGEND_PAD + LEGEND_ROW * row as f64;
            let mid = top + LEGEND_ROW / 2.0;
            let x = b.x0 + LEGEND_PAD;
            frame::line(
                &mut self.out,
                ((x, mid), (x + LEGEND_SAMPLE, mid)),
                &hex(PALETTE[i % PALETTE.len()]),
                CURVE_WIDTH,
                None,
            );
            let text_top = mid - frame::text_extent(LABEL_SIZE, label).1 / 2.0;
            frame::text(
                &mut self.out,
                (x + LEGEND_SAMPLE + LEGEND_PAD, text_top),
                LABEL_SIZE,
                label,
            );
        }
        self.out.push_str("</g>\n");
    }

    /// The written layer.
    pub(super) fn finish(self) -> String {
        self.out
    }
}
