//! Carpet plots (Kojima et al., §1.2): filled bands of the objective over two design
//! variables, infeasible cells greyed, the optimum and the as-built design marked. Drawn in
//! unit-cube coordinates so linear and log variables share one code path; tick labels show
//! the physical values.
//!
//! Neighbours: uses `report::svg`, `report::table`; used by `commands::mounts`.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::svg::PlotError;
use super::table::sig;

/// A carpet ready to draw.
pub struct CarpetPlot<'a> {
    /// Title.
    pub title: &'a str,
    /// Axis labels.
    pub x_label: &'a str,
    /// Axis labels.
    pub y_label: &'a str,
    /// Points per axis.
    pub resolution: usize,
    /// Row-major (y outer, x inner) objective values.
    pub objective: &'a [f64],
    /// Row-major feasibility.
    pub feasible: &'a [bool],
    /// Unit → physical value on x and y.
    pub x_value: &'a dyn Fn(f64) -> f64,
    /// Unit → physical value on y.
    pub y_value: &'a dyn Fn(f64) -> f64,
    /// Marked points in unit coordinates with labels.
    pub markers: &'a [(f64, f64, String)],
}

/// Number of filled bands between the objective's minimum and maximum.
const BANDS: usize = 10;

fn band_colour(level: f64) -> RGBColor {
    // A perceptually ordered ramp, dark blue (low: good) to yellow (high).
    let stops = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let t = level.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    RGBColor(
        mix(stops[i].0, stops[i + 1].0),
        mix(stops[i].1, stops[i + 1].1),
        mix(stops[i].2, stops[i + 1].2),
    )
}

/// Cell `k`'s colour: its band's, greyed when infeasible; grey where the objective is not
/// finite.
fn cell_colour(p: &CarpetPlot, k: usize, lo: f64, span: f64) -> RGBColor {
    let v = p.objective[k];
    if !v.is_finite() {
        return RGBColor(190, 190, 190);
    }
    let band = (((v - lo) / span) * BANDS as f64)
        .floor()
        .min(BANDS as f64 - 1.0);
    let c = band_colour(band / (BANDS - 1) as f64);
    if p.feasible[k] {
        c
    } else {
        // Greyed, with the band still readable underneath.
        let g = |a: u8| (a as f64 * 0.35 + 190.0 * 0.65).round() as u8;
        RGBColor(g(c.0), g(c.1), g(c.2))
    }
}

/// The legend beside the carpet, for objective values from `lo` over `span`.
fn legend(area: &DrawingArea<SVGBackend<'_>, Shift>, lo: f64, span: f64) -> Result<(), String> {
    // Legend: one swatch per band with its lower edge, and the infeasible grey.
    let font = ("sans-serif", 12).into_font();
    for b in 0..BANDS {
        let y = 60 + (BANDS - 1 - b) as i32 * 40;
        let c = band_colour(b as f64 / (BANDS - 1) as f64);
        area.draw(&Rectangle::new([(10, y), (30, y + 30)], c.filled()))
            .map_err(|e| e.to_string())?;
        let edge = lo + span * b as f64 / BANDS as f64;
        area.draw(&Text::new(
            format!("≥ {}", sig(edge, 3)),
            (35, y + 10),
            font.clone(),
        ))
        .map_err(|e| e.to_string())?;
    }
    let y = 60 + BANDS as i32 * 40;
    area.draw(&Rectangle::new(
        [(10, y), (30, y + 30)],
        RGBColor(190, 190, 190).filled(),
    ))
    .map_err(|e| e.to_string())?;
    area.draw(&Text::new("infeasible (greyed)", (35, y + 10), font))
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Render to an SVG string.
pub fn render_carpet(p: &CarpetPlot) -> Result<String, PlotError> {
    let finite: Vec<f64> = p
        .objective
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    if finite.is_empty() || p.resolution < 2 {
        return Err(PlotError::Empty {
            title: p.title.to_string(),
        });
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let err = |e: String| PlotError::Draw {
        path: "<memory>".into(),
        message: e,
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 620)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let (plot_area, legend_area) = root.split_horizontally(650);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(p.title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(|e| err(e.to_string()))?;
        let xf = |u: &f64| sig((p.x_value)(*u), 3);
        let yf = |u: &f64| sig((p.y_value)(*u), 3);
        chart
            .configure_mesh()
            .x_desc(p.x_label)
            .y_desc(p.y_label)
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .disable_mesh()
            .draw()
            .map_err(|e| err(e.to_string()))?;
        let n = p.resolution;
        let h = 1.0 / (n - 1) as f64;
        for iy in 0..n {
            for ix in 0..n {
                let k = iy * n + ix;
                let (cx, cy) = (ix as f64 * h, iy as f64 * h);
                let x0 = (cx - h / 2.0).max(0.0);
                let x1 = (cx + h / 2.0).min(1.0);
                let y0 = (cy - h / 2.0).max(0.0);
                let y1 = (cy + h / 2.0).min(1.0);
                let colour = cell_colour(p, k, lo, span);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, y1)],
                        colour.filled(),
                    )))
                    .map_err(|e| err(e.to_string()))?;
            }
        }
        for (x, y, label) in p.markers {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (*x, *y),
                    6,
                    ShapeStyle::from(&RED).stroke_width(2),
                )))
                .map_err(|e| err(e.to_string()))?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (*x + 0.015, *y + 0.015),
                    ("sans-serif", 14).into_font().color(&BLACK),
                )))
                .map_err(|e| err(e.to_string()))?;
        }
        legend(&legend_area, lo, span).map_err(err)?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(svg)
}
