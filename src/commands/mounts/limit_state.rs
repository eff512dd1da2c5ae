//! A limit's state at a design — slack, active (with its multiplier) or violated — the one
//! test that stdout, report.md, optimum.csv, the verdict and the relaxed re-solves share.

use crate::optimise::evaluate::ConstraintValue;

/// A constraint within this of its limit (normalised, g ≥ −ACTIVE_TOLERANCE) is active: the
/// SLP stops within its trust-radius tolerance of a limit, not on it (1.5e-6 on an SI car's
/// 1.5 mm travel limit with the default tolerance), and the multiplier LP prices it.
pub const ACTIVE_TOLERANCE: f64 = 1e-5;

/// A constraint's state at the reported design: the one view that stdout, report.md,
/// optimum.csv and the verdict print.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LimitState {
    /// Room to its limit: multiplier zero by complementary slackness.
    Slack,
    /// At its limit, with its multiplier (objective units per unit of the constraint's
    /// quantity; `None` without a KKT solution).
    Active(Option<f64>),
    /// Beyond its limit: the design does not meet it.
    Violated,
}

/// A constraint value's state, with its multiplier (if known): violated beyond the
/// feasibility test's 10⁻⁹, active within [`ACTIVE_TOLERANCE`] of its limit, else slack.
pub fn state_of(c: &ConstraintValue, multiplier: Option<f64>) -> LimitState {
    if c.normalised > 1e-9 {
        LimitState::Violated
    } else if c.normalised >= -ACTIVE_TOLERANCE {
        LimitState::Active(multiplier.map(|m| m.max(0.0)))
    } else {
        LimitState::Slack
    }
}
