//! Band edges: whether a band maximum of |H(f)| is a resonance inside the band or the band's
//! edge with |H| still rising outward, and, at such an edge, where the rise ends: the nearest
//! maximum beyond the edge, searched out to [`SEARCH_FACTOR`] × the upper edge (or the lower
//! edge ÷ [`SEARCH_FACTOR`]).
//!
//! Why it matters: a minimax over a band that stops short of a resonance minimises the
//! resonance's skirt, and part of any "gain" is the design moving the resonance further out of
//! the band (issue 19). The search outward runs only for a maximum on an edge, so a band that
//! holds its resonance costs one solve more than before, at most.
//!
//! Neighbours: uses [`super::peaks`] (the same adaptive scan and refinement) and
//! [`super::frf`]; used by `optimise::evaluate`, which attaches an [`EdgeLimit`] to a peak
//! measure whose maximum is on an edge.
//!
//! ```
//! use shake::analysis::band_edge::SEARCH_FACTOR;
//! // An upper edge at 20 Hz is searched up to 40 Hz.
//! assert_eq!(20.0 * SEARCH_FACTOR, 40.0);
//! ```

use super::frf::{FrfEngine, SingularAt};
use super::peaks::{refined_peaks, Peak};

/// How far outward an edge's rise is followed: to this factor times an upper edge, or a lower
/// edge divided by it. Twice the edge takes in a resonance an octave away, which is past any
/// band a user meant to hold it; what still rises there is a slope, not a resonance.
pub const SEARCH_FACTOR: f64 = 2.0;

/// Relative step outward at which the rise is tested: small beside any resonance's width
/// (damping ratios of 1e-4 and more), large beside the solve's rounding.
const OUTWARD_STEP: f64 = 1e-6;

/// Which edge of a band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The band's lower end.
    Lower,
    /// The band's upper end.
    Upper,
}

impl Side {
    /// "lower" or "upper".
    pub fn word(self) -> &'static str {
        match self {
            Side::Lower => "lower",
            Side::Upper => "upper",
        }
    }
}

/// Where |H| goes beyond an edge it rises through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beyond {
    /// The nearest maximum beyond the edge: the resonance the band stops short of.
    Peak {
        /// Its frequency, Hz.
        frequency_hz: f64,
        /// |H| there, in the measure's units.
        value: f64,
    },
    /// No maximum within the search: |H| still rises at the search's end.
    StillRising {
        /// The search's end, Hz ([`SEARCH_FACTOR`] from the edge).
        frequency_hz: f64,
        /// |H| there, in the measure's units.
        value: f64,
    },
}

impl Beyond {
    /// Frequency of the out-of-band maximum (or of the search's end), Hz.
    pub fn frequency_hz(&self) -> f64 {
        match *self {
            Beyond::Peak { frequency_hz, .. } | Beyond::StillRising { frequency_hz, .. } => {
                frequency_hz
            }
        }
    }

    /// |H| there, in the measure's units.
    pub fn value(&self) -> f64 {
        match *self {
            Beyond::Peak { value, .. } | Beyond::StillRising { value, .. } => value,
        }
    }
}

/// A band maximum that sits on an edge where |H| still rises outward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeLimit {
    /// Which edge.
    pub side: Side,
    /// The edge, Hz.
    pub edge_hz: f64,
    /// Where the rise outward ends.
    pub beyond: Beyond,
}

impl EdgeLimit {
    /// The same edge with its values multiplied by `scale` (a measure's force × factor).
    pub fn scaled(self, scale: f64) -> EdgeLimit {
        let beyond = match self.beyond {
            Beyond::Peak {
                frequency_hz,
                value,
            } => Beyond::Peak {
                frequency_hz,
                value: value * scale,
            },
            Beyond::StillRising {
                frequency_hz,
                value,
            } => Beyond::StillRising {
                frequency_hz,
                value: value * scale,
            },
        };
        EdgeLimit { beyond, ..self }
    }

    /// True when no maximum was found within the search: the band holds no resonance and
    /// its edge is on a slope that keeps rising (a band with no peak to report).
    pub fn still_rising(&self) -> bool {
        matches!(self.beyond, Beyond::StillRising { .. })
    }
}

/// The edge limit of output `index` at the band edge `edge_hz` on `side`: `None` when |H|
/// does not rise outward there (the edge is not where a resonance is cut off), else where
/// the rise ends. A lower edge at 0 Hz has nothing beyond it.
pub fn edge_limit(
    engine: &FrfEngine,
    index: usize,
    edge_hz: f64,
    side: Side,
) -> Result<Option<EdgeLimit>, SingularAt> {
    if edge_hz <= 0.0 {
        return Ok(None);
    }
    let mut ws = engine.workspace();
    let at_edge = engine.output(edge_hz, index, &mut ws)?.norm();
    let (step, far) = match side {
        Side::Upper => (edge_hz * (1.0 + OUTWARD_STEP), edge_hz * SEARCH_FACTOR),
        Side::Lower => (edge_hz / (1.0 + OUTWARD_STEP), edge_hz / SEARCH_FACTOR),
    };
    if engine.output(step, index, &mut ws)?.norm() <= at_edge {
        return Ok(None);
    }
    let (lo, hi) = match side {
        Side::Upper => (edge_hz, far),
        Side::Lower => (far, edge_hz),
    };
    let peaks = refined_peaks(engine, index, lo, hi)?;
    // The nearest maximum to the edge ends the rise from it (a rise's first extremum is a
    // maximum).
    let nearest: Option<&Peak> = match side {
        Side::Upper => peaks.first(),
        Side::Lower => peaks.last(),
    };
    let beyond = match nearest {
        Some(p) => Beyond::Peak {
            frequency_hz: p.frequency_hz,
            value: p.magnitude,
        },
        None => Beyond::StillRising {
            frequency_hz: far,
            value: engine.output(far, index, &mut ws)?.norm(),
        },
    };
    Ok(Some(EdgeLimit {
        side,
        edge_hz,
        beyond,
    }))
}
