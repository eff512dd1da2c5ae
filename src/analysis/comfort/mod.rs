//! Ride-comfort criteria, usable as optimisation objectives.
//!
//! * [`weighting`]: ISO 2631-1 W_k (vertical) and W_d (horizontal) as the standard's analogue
//!   filters.
//! * [`iso2631`]: weighted r.m.s., MTVV, VDV and crest factor from an acceleration record, and
//!   weighted r.m.s. from a transfer function and an input PSD.
//! * [`acceleration_unit`]: the unit a record states, converted to the standard's m/s².
//! * [`reaction`]: the comfort reactions of ISO 2631-1 Annex C beside a_w.
//! * [`classic`]: the criteria of the thesis's survey (§1.3.1): Janeway, Dieckmann, Sperling.
//!
//! ```
//! use shake::analysis::comfort::{weighted_rms_from_psd, Weighting};
//! // An acceleration PSD of 0.01 (m/s²)²/Hz flat from 4 to 8 Hz, seen directly (|H| = 1).
//! let f: Vec<f64> = (0..=400).map(|i| 4.0 + i as f64 * 0.01).collect();
//! let aw = weighted_rms_from_psd(&f, &vec![1.0; f.len()], &vec![0.01; f.len()], Weighting::Wk).unwrap();
//! // W_k is close to 1 there: a_w ≈ √(0.01·4) = 0.2.
//! assert!((aw - 0.2).abs() < 0.01);
//! ```
//!
//! Neighbours: uses nothing else in the crate; used by `commands::comfort`.

pub mod acceleration_unit;
pub mod classic;
pub mod iso2631;
pub mod reaction;
pub mod weighting;

pub use acceleration_unit::AccelerationUnit;
pub use iso2631::{
    time_history_metrics, weighted_rms_from_psd, weighted_signal, ComfortError, TimeHistoryMetrics,
};
pub use reaction::{comfort_reaction_text, comfort_reactions, ReactionBand};
pub use weighting::{Weighting, WeightingParameters};
