//! SVG line plots for reports: frequency responses, transmissibilities and
//! optimisation traces.
//!
//! Vibration quantities span several decades in both frequency and amplitude,
//! and resonances show up as straight asymptotes and symmetric peaks only on
//! logarithmic axes, so each axis can be switched between [`Scale::Linear`]
//! and [`Scale::Log`] independently.
//!
//! plotters' SVG backend draws the background, caption, grid, axes and tick labels, without
//! any font feature: it writes `<text>` elements itself and leaves glyph rendering to the
//! viewer. Its coordinates are whole pixels, so everything that shows data — curves, dashed
//! lines, the legend, markers and labels — is written by our own layer ([`overlay`]) with
//! coordinates to 0.01 px, the legend in the emptiest corner and labels placed apart
//! ([`labels`]). [`render_decorated`] adds a phase panel and vertical marker lines (the FRF
//! plots' damping-rate switch).
//!
//! Neighbours: uses nothing else in the crate; used by `commands`, `commands::compare`,
//! `commands::frf`, `commands::identify`, `commands::mounts`, `commands::simulate`,
//! `report::carpet`.

use std::fmt::Display;
use std::ops::Range;
use std::panic::{catch_unwind, AssertUnwindSafe};

use plotters::backend::SVGBackend;
use plotters::chart::ChartBuilder;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::style::{Color, IntoFont, BLACK, WHITE};

mod axes;
mod frame;
mod labels;
mod overlay;

pub use axes::Scale;
use axes::{axis_range, bounds, drawable, format_tick, split_drawable};
use frame::Frame;
pub use frame::PixelBox;

/// Width of the rendered SVG in pixels.
const WIDTH: u32 = 800;
/// Height of the rendered SVG in pixels.
const HEIGHT: u32 = 500;
/// Font family written into the SVG; resolved by the viewer.
const FONT: &str = "sans-serif";
/// Path reported in [`PlotError::Draw`] for in-memory rendering.
const MEMORY_PATH: &str = "<memory>";
/// One curve on a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text for the curve.
    pub label: String,
    /// Points `(x, y)` in drawing order. Points with a non-finite coordinate,
    /// or a non-positive coordinate on a logarithmic axis, are skipped and
    /// the line is broken at the gap.
    pub points: Vec<(f64, f64)>,
}

/// A marked point (e.g. a refined resonance peak, an optimum) drawn as a
/// circle with a short text label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Abscissa of the marked point.
    pub x: f64,
    /// Ordinate of the marked point.
    pub y: f64,
    /// Text drawn next to the circle.
    pub label: String,
}

/// Description of a line plot: titles, axis scaling, curves and markers.
#[derive(Debug, Clone, Copy)]
pub struct LinePlot<'a> {
    /// Caption drawn above the chart.
    pub title: &'a str,
    /// Label of the horizontal axis.
    pub x_label: &'a str,
    /// Label of the vertical axis.
    pub y_label: &'a str,
    /// Scaling of the horizontal axis.
    pub x_scale: Scale,
    /// Scaling of the vertical axis.
    pub y_scale: Scale,
    /// Curves, coloured in order from a fixed palette.
    pub series: &'a [Series],
    /// Marked points, drawn on top of the curves.
    pub markers: &'a [Marker],
}

/// Caption font size: 22 px, smaller for long titles so they fit the 800 px width (a glyph
/// averages about 0.55 em).
fn caption_size(title: &str) -> u32 {
    let chars = title.chars().count().max(1) as f64;
    (760.0 / (0.55 * chars)).clamp(11.0, 22.0) as u32
}

impl<'a> LinePlot<'a> {
    /// A frequency response: `y_label` against frequency in Hz, both axes logarithmic.
    pub fn frequency_response(
        title: &'a str,
        y_label: &'a str,
        series: &'a [Series],
        markers: &'a [Marker],
    ) -> LinePlot<'a> {
        LinePlot {
            title,
            x_label: "frequency, Hz",
            y_label,
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series,
            markers,
        }
    }
}

/// Errors from rendering a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Neither the series nor the markers contain a drawable point.
    #[error("plot `{title}` has no finite points to draw")]
    Empty {
        /// Title of the offending plot.
        title: String,
    },
    /// The series hold more points than a plot draws ([`MAX_PLOT_POINTS`]).
    #[error(
        "plot `{title}` has {points} points, past the limit of {MAX_PLOT_POINTS} points per plot"
    )]
    TooManyPoints {
        /// Title of the offending plot.
        title: String,
        /// Points of its series (and phase panel) together.
        points: usize,
    },
    /// The plotting backend failed, or an axis range was too wide to draw;
    /// `path` is `<memory>` for in-memory rendering.
    #[error("drawing `{path}`: {message}")]
    Draw {
        /// Output the plot was being drawn to.
        path: String,
        /// Backend error message.
        message: String,
    },
}

/// Things drawn on a plot beyond its curves and markers.
#[derive(Debug, Clone, Copy, Default)]
pub struct Decorations<'a> {
    /// A phase panel under the chart, on the same x axis: these curves in degrees
    /// (−180…180), coloured like the chart's series in order. A run of NaN breaks a curve (at
    /// a ±180° wrap, say).
    pub phase: Option<&'a [Series]>,
    /// Vertical dashed lines across the chart (and the phase panel), each labelled at the top.
    pub lines: &'a [VerticalLine],
}

/// A labelled vertical dashed line at one abscissa (e.g. where damping rates switch).
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalLine {
    /// Abscissa.
    pub x: f64,
    /// Text drawn beside the line's top.
    pub label: String,
}

/// One series' unbroken runs of drawable points.
type Runs = Vec<Vec<(f64, f64)>>;

/// Most points of one plot, its series and phase panel together: 40 curves of the largest
/// frequency grid (100,000 points, docs/limits.md) with its dense plotting points.
pub const MAX_PLOT_POINTS: usize = 4_400_000;

/// Height of the phase panel, px.
const PHASE_HEIGHT: u32 = 230;

/// Render the plot to an SVG string (800x500 px), so callers can build every
/// file in memory before writing any.
///
/// Axis ranges are taken from the drawable series points and markers: linear
/// axes are padded by 5 % of the span, a logarithmic y axis by a factor 1.2,
/// and a logarithmic x axis runs from the smallest positive to the largest
/// value.
///
/// # Errors
///
/// [`PlotError::TooManyPoints`] past [`MAX_PLOT_POINTS`]; [`PlotError::Empty`] if nothing is
/// drawable; [`PlotError::Draw`] if the
/// backend fails or an axis range is too wide to draw (a linear span, or a
/// log axis's ratio of ends, that overflows `f64`).
pub fn render_line_plot(plot: &LinePlot) -> Result<String, PlotError> {
    render_decorated(plot, &Decorations::default())
}

/// [`render_line_plot`] with a phase panel and vertical lines; with a phase panel the SVG is
/// [`PHASE_HEIGHT`] px taller.
///
/// plotters draws the background, caption, grid, axes and tick labels; curves, lines, the
/// legend, markers and labels are written by [`overlay`] at sub-pixel precision.
///
/// # Errors
///
/// As [`render_line_plot`].
pub fn render_decorated(plot: &LinePlot, decorations: &Decorations) -> Result<String, PlotError> {
    let points: usize = plot
        .series
        .iter()
        .chain(decorations.phase.unwrap_or(&[]))
        .map(|s| s.points.len())
        .sum();
    if points > MAX_PLOT_POINTS {
        return Err(PlotError::TooManyPoints {
            title: plot.title.to_string(),
            points,
        });
    }
    let segments: Vec<Runs> = plot
        .series
        .iter()
        .map(|s| split_drawable(&s.points, plot.x_scale, plot.y_scale))
        .collect();
    let markers: Vec<&Marker> = plot
        .markers
        .iter()
        .filter(|m| drawable((m.x, m.y), plot.x_scale, plot.y_scale))
        .collect();

    let all = segments
        .iter()
        .flatten()
        .flatten()
        .copied()
        .chain(markers.iter().map(|m| (m.x, m.y)));
    let Some((x_min, x_max, y_min, y_max)) = bounds(all) else {
        return Err(PlotError::Empty {
            title: plot.title.to_string(),
        });
    };
    let x_range = axis_range(x_min, x_max, plot.x_scale, false, "x").map_err(draw_error)?;
    let y_range = axis_range(y_min, y_max, plot.y_scale, true, "y").map_err(draw_error)?;
    let phase: Option<Vec<Runs>> = decorations.phase.map(|p| {
        p.iter()
            .map(|s| split_drawable(&s.points, plot.x_scale, Scale::Linear))
            .collect()
    });
    let height = HEIGHT + if phase.is_some() { PHASE_HEIGHT } else { 0 };

    let mut svg = String::new();
    // plotters unwraps internally in a few places; keep a panic from
    // escaping to the caller even though sanitised ranges should avoid them.
    let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<Vec<Frame>, String> {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(message)?;
        let x = (x_range.clone(), plot.x_scale);
        let mut main = Mesh {
            caption: Some(plot.title),
            x_desc: plot.x_label,
            y_desc: plot.y_label,
            x: x.clone(),
            y: (y_range.clone(), plot.y_scale),
        };
        let frames = if phase.is_some() {
            let (top, bottom) = root.split_vertically(HEIGHT);
            main.x_desc = "";
            let lower = Mesh {
                caption: None,
                x_desc: plot.x_label,
                y_desc: "phase, degrees",
                x,
                y: (-180.0..180.0, Scale::Linear),
            };
            vec![main.draw(&top)?, lower.draw(&bottom)?]
        } else {
            vec![main.draw(&root)?]
        };
        root.present().map_err(message)?;
        Ok(frames)
    }));
    let frames = match outcome {
        Ok(Ok(frames)) => frames,
        Ok(Err(msg)) => return Err(draw_error(msg)),
        Err(_) => return Err(draw_error("plotting backend panicked")),
    };
    let mut layer = overlay::Overlay::new(plot, &frames[0]);
    layer.lines(decorations.lines, &frames);
    layer.curves(&segments);
    if let (Some(curves), Some(frame)) = (&phase, frames.get(1)) {
        layer.phase_curves(curves, frame);
    }
    layer.legend_and_markers(&markers);
    let at = svg.rfind("</svg>").unwrap_or(svg.len());
    svg.insert_str(at, &layer.finish());
    Ok(svg)
}

/// What plotters draws of one chart: caption, grid, axes, tick labels and axis titles.
struct Mesh<'s> {
    caption: Option<&'s str>,
    x_desc: &'s str,
    y_desc: &'s str,
    x: (Range<f64>, Scale),
    y: (Range<f64>, Scale),
}

impl Mesh<'_> {
    /// Draw onto `area`; the plotting area's data → pixel frame.
    fn draw(&self, area: &DrawingArea<SVGBackend<'_>, Shift>) -> Result<Frame, String> {
        let (xr, yr) = (self.x.0.clone(), self.y.0.clone());
        let pixels = match (self.x.1, self.y.1) {
            (Scale::Linear, Scale::Linear) => self.draw_on(area, xr, yr)?,
            (Scale::Linear, Scale::Log) => self.draw_on(area, xr, yr.log_scale())?,
            (Scale::Log, Scale::Linear) => self.draw_on(area, xr.log_scale(), yr)?,
            (Scale::Log, Scale::Log) => self.draw_on(area, xr.log_scale(), yr.log_scale())?,
        };
        Ok(Frame::new(pixels, self.x.clone(), self.y.clone()))
    }

    fn draw_on<X, Y>(
        &self,
        area: &DrawingArea<SVGBackend<'_>, Shift>,
        x_spec: X,
        y_spec: Y,
    ) -> Result<(Range<i32>, Range<i32>), String>
    where
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut builder = ChartBuilder::on(area);
        if let Some(title) = self.caption {
            builder.caption(title, (FONT, caption_size(title)).into_font());
        }
        let mut chart = builder
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x_spec, y_spec)
            .map_err(message)?;
        chart
            .configure_mesh()
            .x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 13))
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .light_line_style(BLACK.mix(0.06))
            .bold_line_style(BLACK.mix(0.2))
            .draw()
            .map_err(message)?;
        Ok(chart.plotting_area().get_pixel_range())
    }
}

/// Stringify a backend error.
fn message(e: impl Display) -> String {
    e.to_string()
}

/// A [`PlotError::Draw`] for in-memory rendering.
fn draw_error(msg: impl Into<String>) -> PlotError {
    PlotError::Draw {
        path: MEMORY_PATH.to_string(),
        message: msg.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot<'a>(
        title: &'a str,
        scales: (Scale, Scale),
        series: &'a [Series],
        markers: &'a [Marker],
    ) -> LinePlot<'a> {
        let mut p = LinePlot::frequency_response(title, "Mobility (m/N s)", series, markers);
        p.x_label = "Frequency (Hz)";
        (p.x_scale, p.y_scale) = scales;
        p
    }

    fn decade_curve(label: &str, gain: f64) -> Series {
        Series {
            label: label.to_string(),
            points: (0..=40)
                .map(|i| {
                    let f = 10f64.powf(i as f64 / 20.0);
                    (f, gain / (1.0 + f * f))
                })
                .collect(),
        }
    }

    #[test]
    fn log_log_two_series_renders_labels_and_title() {
        let series = [
            decade_curve("front mount", 1.0),
            decade_curve("rear mount", 3.0),
        ];
        let markers = [Marker {
            x: 1.0,
            y: 0.5,
            label: "peak 1.00 Hz".to_string(),
        }];
        let p = plot(
            "Pitch mobility",
            (Scale::Log, Scale::Log),
            &series,
            &markers,
        );
        let svg = render_line_plot(&p).expect("renders");
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.contains("Pitch mobility"));
        assert!(svg.contains("front mount"));
        assert!(svg.contains("rear mount"));
        assert!(svg.contains("peak 1.00 Hz"));
        assert!(svg.contains("Frequency (Hz)"));
        assert!(svg.contains("<circle"));
        assert!(svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn all_nan_is_empty() {
        let series = [Series {
            label: "nan".to_string(),
            points: vec![(f64::NAN, f64::NAN), (1.0, f64::INFINITY)],
        }];
        let markers = [Marker {
            x: f64::NAN,
            y: 1.0,
            label: "bad".to_string(),
        }];
        let p = plot("Nothing", (Scale::Linear, Scale::Linear), &series, &markers);
        match render_line_plot(&p) {
            Err(PlotError::Empty { title }) => assert_eq!(title, "Nothing"),
            other => panic!("expected Empty, got {other:?}"),
        }
    }

    #[test]
    fn log_axis_skips_non_positive_points() {
        let series = [Series {
            label: "with zeros".to_string(),
            points: vec![(0.0, 1.0), (1.0, 0.0), (2.0, -3.0), (3.0, 2.0), (4.0, 5.0)],
        }];
        let p = plot("Skips", (Scale::Log, Scale::Log), &series, &[]);
        let svg = render_line_plot(&p).expect("renders");
        assert!(svg.contains("with zeros"));

        let only_bad = [Series {
            label: "bad".to_string(),
            points: vec![(0.0, 1.0), (1.0, -1.0)],
        }];
        let p = plot("All bad", (Scale::Log, Scale::Log), &only_bad, &[]);
        assert!(matches!(render_line_plot(&p), Err(PlotError::Empty { .. })));
    }

    #[test]
    fn degenerate_and_extreme_ranges_render() {
        let cases = [
            vec![(1.0, 1.0)],
            vec![(0.0, 0.0), (0.0, 0.0)],
            vec![(-8e307, -8e307), (8e307, 8e307)],
            vec![(1e-300, 1e-300), (1e300, 1e300)],
            vec![(1e-150, 1e-150), (1e150, 1e150)],
            vec![(f64::MIN_POSITIVE, 5e-324), (f64::MAX, f64::MAX)],
            vec![(5e-324, 5e-324)],
            vec![(1e-20, 1e-20), (2e-20, 2e-20)],
        ];
        for points in cases {
            for scales in [
                (Scale::Linear, Scale::Linear),
                (Scale::Linear, Scale::Log),
                (Scale::Log, Scale::Linear),
                (Scale::Log, Scale::Log),
            ] {
                let series = [Series {
                    label: String::new(),
                    points: points.clone(),
                }];
                let p = plot("Edge <&> case", scales, &series, &[]);
                match render_line_plot(&p) {
                    Ok(svg) => assert!(svg.contains("Edge &lt;&amp;&gt; case")),
                    Err(PlotError::Empty { .. }) => {}
                    Err(PlotError::Draw { message, .. }) if message.contains("too wide") => {}
                    Err(e) => panic!("{points:?} {scales:?}: {e}"),
                }
            }
        }
    }

    #[test]
    fn overflowing_linear_span_is_a_draw_error() {
        let series = [Series {
            label: "huge".to_string(),
            points: vec![(-1e308, 0.0), (1e308, 1.0)],
        }];
        let p = plot("Huge", (Scale::Linear, Scale::Linear), &series, &[]);
        match render_line_plot(&p) {
            Err(PlotError::Draw { path, message }) => {
                assert_eq!(path, "<memory>");
                assert!(message.contains("x axis"), "{message}");
            }
            other => panic!("expected Draw, got {other:?}"),
        }

        let decades = [Series {
            label: "decades".to_string(),
            points: vec![(1.0, 1e-300), (2.0, 1e300)],
        }];
        let p = plot("Decades", (Scale::Linear, Scale::Log), &decades, &[]);
        match render_line_plot(&p) {
            Err(PlotError::Draw { message, .. }) => {
                assert!(message.contains("y axis"), "{message}");
            }
            other => panic!("expected Draw, got {other:?}"),
        }
    }

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(format_tick(0.30000000000000004), "0.3");
        assert_eq!(format_tick(1000.0), "1000");
        assert_eq!(format_tick(1e6), "1e6");
        assert_eq!(format_tick(2.5e-4), "2.5e-4");
        assert_eq!(format_tick(0.0), "0");
    }

    #[test]
    fn a_plot_past_its_point_limit_is_refused_before_drawing() {
        let half = MAX_PLOT_POINTS / 2 + 1;
        let series = vec![Series {
            label: "a".into(),
            points: (0..half).map(|i| (i as f64 + 1.0, 1.0)).collect(),
        }];
        let phase = series.clone();
        let plot = LinePlot::frequency_response("Dense", "|H|", &series, &[]);
        let decorations = Decorations {
            phase: Some(&phase),
            lines: &[],
        };
        match render_decorated(&plot, &decorations) {
            Err(PlotError::TooManyPoints { points, .. }) => assert_eq!(points, 2 * half),
            other => panic!("expected TooManyPoints, got {:?}", other.map(|s| s.len())),
        }
    }
}
