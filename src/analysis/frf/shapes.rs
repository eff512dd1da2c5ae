//! What the general path of [`super::FrfEngine`] adds to a sweep: a load case's right-hand
//! side with its frequency law, and a force output's connector terms.
//!
//! Neighbours: part of `analysis::frf`; uses `model`.

use nalgebra::DVector;

use crate::model::{Connector, LoadCase, Model, Network, RateSchedule};

/// One load case's right-hand side: a generalised force vector of unit amplitude at
/// `reference_hz`, scaled at f by (f / reference_hz)^exponent (an engine's out-of-balance
/// force grows as f², exponent 2).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadShape {
    /// Generalised force of a unit force (or moment) at the reference frequency.
    pub vector: DVector<f64>,
    /// Frequency at which the amplitude is one, Hz (ignored when `exponent` is 0).
    pub reference_hz: f64,
    /// Power of frequency the amplitude follows.
    pub exponent: f64,
}

impl LoadShape {
    /// A load whose amplitude does not change with frequency (the thesis's P3).
    pub fn constant(vector: DVector<f64>) -> Self {
        LoadShape {
            vector,
            reference_hz: 1.0,
            exponent: 0.0,
        }
    }

    /// A load case's shape: its unit-amplitude vector and its frequency law.
    pub fn of(model: &Model, network: &Network, case: &LoadCase) -> Self {
        LoadShape {
            vector: model.load_case_vector(network, case),
            reference_hz: case.reference_hz,
            exponent: case.exponent,
        }
    }

    /// Amplitude at `f_hz` relative to the one at the reference frequency.
    pub fn amplitude(&self, f_hz: f64) -> f64 {
        if self.exponent == 0.0 {
            1.0
        } else {
            (f_hz / self.reference_hz).powf(self.exponent)
        }
    }
}

/// One connector's part of a force output.
#[derive(Clone, Debug)]
pub(super) struct ForceTerm {
    pub(super) incidence: Vec<f64>,
    pub(super) connector: Connector,
    pub(super) rate: RateSchedule,
}
