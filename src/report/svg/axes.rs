//! Axis geometry of the SVG plots: which points a scale can show, the data bounds, the
//! padded axis ranges and the tick labels. Knows nothing of plotters; [`super`] draws with it.
//!
//! Neighbours: uses nothing else in the crate.

use std::ops::Range;

/// Multiplicative padding of a logarithmic y axis.
const LOG_PAD: f64 = 1.2;
/// Fractional padding of a linear axis.
const LINEAR_PAD: f64 = 0.05;

/// Widest logarithmic axis drawn, in decades.
const MAX_DECADES: f64 = 60.0;

/// Axis scaling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced decades; only positive values can be shown.
    Log,
}

/// Whether a point can be placed on axes with the given scales.
pub(super) fn drawable((x, y): (f64, f64), x_scale: Scale, y_scale: Scale) -> bool {
    let ok = |v: f64, scale: Scale| v.is_finite() && (scale == Scale::Linear || v > 0.0);
    ok(x, x_scale) && ok(y, y_scale)
}

/// Split `points` into maximal runs of drawable points.
pub(super) fn split_drawable(
    points: &[(f64, f64)],
    x_scale: Scale,
    y_scale: Scale,
) -> Vec<Vec<(f64, f64)>> {
    points
        .split(|&p| !drawable(p, x_scale, y_scale))
        .filter(|run| !run.is_empty())
        .map(<[(f64, f64)]>::to_vec)
        .collect()
}

/// `(x_min, x_max, y_min, y_max)` of the points, or `None` if there are none.
pub(super) fn bounds(points: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64, f64, f64)> {
    points.fold(None, |acc, (x, y)| {
        Some(match acc {
            None => (x, x, y, y),
            Some((x0, x1, y0, y1)) => (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
        })
    })
}

/// Padded axis range for data spanning `min..=max` (finite, and positive on a
/// log axis). `pad_log` selects the factor-1.2 padding of a log axis.
///
/// Padding that overflows (or, on a log axis, underflows to zero) falls back
/// to the data range; a range whose span (linear) or ratio (log) is not a
/// finite `f64` is an error because plotters cannot place ticks on it.
pub(super) fn axis_range(
    min: f64,
    max: f64,
    scale: Scale,
    pad_log: bool,
    axis: &str,
) -> Result<Range<f64>, String> {
    let (lo, hi) = match scale {
        Scale::Linear => {
            let span = max - min;
            let pad = if span > 0.0 && span.is_finite() {
                span * LINEAR_PAD
            } else if max != 0.0 {
                max.abs() * LINEAR_PAD
            } else {
                1.0
            };
            (min - pad, max + pad)
        }
        Scale::Log => {
            // A single value still needs a non-empty decade range.
            let factor = if pad_log || min == max { LOG_PAD } else { 1.0 };
            (min / factor, max * factor)
        }
    };
    let lo = if lo.is_finite() && (scale == Scale::Linear || lo > 0.0) {
        lo
    } else {
        min
    };
    let hi = if hi.is_finite() { hi } else { max };
    // plotters' tick placement loops forever on an infinite span (linear) or
    // an infinite ratio of the ends (log), and draws a grid line per decade, so a
    // log axis is also capped at MAX_DECADES.
    let spannable = |lo: f64, hi: f64| match scale {
        Scale::Linear => (hi - lo).is_finite(),
        Scale::Log => (hi / lo).is_finite() && (hi / lo).log10() <= MAX_DECADES,
    };
    if spannable(lo, hi) {
        Ok(lo..hi)
    } else if spannable(min, max) {
        Ok(min..max)
    } else {
        Err(format!(
            "{axis} axis range {min:e}..{max:e} is too wide to draw"
        ))
    }
}

/// Tick label with at most six significant digits and no float noise.
pub(super) fn format_tick(v: f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    let magnitude = rounded.abs();
    if rounded == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&magnitude) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}
