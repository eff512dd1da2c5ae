//! The Wilson score interval of a Monte Carlo reliability: the fraction of n independent draws
//! that meet a constraint is a binomial proportion p̂, and the Wilson interval (Wilson 1927)
//! keeps its coverage near the stated level where the normal (Wald) interval fails — at p̂ = 1,
//! the usual reliability of a robust optimum, Wald's interval has zero width, Wilson's does not.
//!
//! With z = Φ⁻¹(1 − α/2):
//! centre = (p̂ + z²/2n) / (1 + z²/n),
//! half width = z / (1 + z²/n) · √(p̂(1 − p̂)/n + z²/4n²).
//!
//! Neighbours: uses [`super::normal::normal_quantile`]; used by the reports of the robust
//! Monte Carlo check.

use super::normal::normal_quantile;

/// The confidence level of the intervals the reports print.
pub const RELIABILITY_CONFIDENCE: f64 = 0.95;

/// A two-sided confidence interval of a proportion, both ends in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// The Wilson score interval at `level` (e.g. 0.95) of the proportion `fraction` of `samples`
/// draws; `None` for no draws or a fraction or level outside its range.
pub fn wilson_interval(fraction: f64, samples: usize, level: f64) -> Option<Interval> {
    if samples == 0 || !(0.0..=1.0).contains(&fraction) || !(level > 0.0 && level < 1.0) {
        return None;
    }
    let n = samples as f64;
    let z = normal_quantile(0.5 + level / 2.0);
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (fraction + z2 / (2.0 * n)) / denominator;
    let half = z / denominator * (fraction * (1.0 - fraction) / n + z2 / (4.0 * n * n)).sqrt();
    Some(Interval {
        low: (centre - half).max(0.0),
        high: (centre + half).min(1.0),
    })
}
