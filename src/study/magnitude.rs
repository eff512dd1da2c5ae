//! The range of magnitudes a study's numbers may have, shared by every part of the validation.
//!
//! Neighbours: uses nothing else in the crate; used by `study::validator`,
//! `study::validate_bodies`, `study::validate_network`, `study::simulation`.

/// Magnitudes a study's number may have: from 1e-15 (a positive quantity) to 1e15, in any unit
/// system. Real cars sit many decades inside; outside, products such as m ω² and k x², or a
/// division by a speed of 1e-300 km/h, overflow to infinity or NaN in the results.
pub const MAGNITUDE_RANGE: (f64, f64) = (1.0e-15, 1.0e15);

/// "out of range …" when a finite `x` lies beyond the study's magnitude range (0 is allowed
/// where the check allows it; the caller tests the sign).
pub(super) fn out_of_range(x: f64, positive: bool) -> Option<String> {
    let (lo, hi) = MAGNITUDE_RANGE;
    let small = positive && x.abs() < lo;
    (small || x.abs() > hi).then(|| {
        format!(
            "out of range: expected a magnitude {}up to {hi:e}, found {x:e}",
            if positive {
                format!("from {lo:e} ")
            } else {
                String::new()
            }
        )
    })
}
