//! Equivalent linear viscous rates of measured suspension and engine dampers (§3.2, A.2.1).
//!
//! The thesis's model is linear (eq. 3.2.1(1)), its dampers are not: the hydraulic dampers
//! have unequal, non-linear extension and compression characteristics (figs 4.13, 4.14) and
//! the suspensions have Coulomb friction (figs 4.17, 4.18). Each is replaced by a viscous
//! rate doing the same work:
//!
//! * [`thesis_area_rate`]: eq. 3.2.1(6), V_h = (A_E + A_C)/K², the areas under the two stroke
//!   characteristics up to the velocity limit K — exact for a linear damper, and what the
//!   thesis uses.
//! * [`harmonic_rate`]: the standard equivalent linearisation (equal energy per cycle of a
//!   sinusoidal stroke of velocity amplitude V) with the extension and compression curves
//!   interpolated from the table.
//! * [`coulomb_rate`]: eq. 3.2.2(1), V_i = 4F/(πK) (equal energy per cycle again).
//! * [`rubber_rate`]: A.2.1 1.(ii), v_i = δ·2√(k m), a rubber's damping factor δ times the
//!   critical rate of eq. 3.4(2).
//! * [`Installation`]: dampers per axle and the inclination of each to the vertical.
//!
//! ```
//! use shake::analysis::linearise::{harmonic_rate, thesis_area_rate, DamperCurve};
//! // A linear 20 lbf·s/in damper: every method gives 20.
//! let d = DamperCurve::new(vec![0.0, 10.0, 20.0], vec![0.0, 200.0, 400.0], vec![0.0, 200.0, 400.0]).unwrap();
//! assert!((thesis_area_rate(&d, 20.0).unwrap().rate - 20.0).abs() < 1e-12);
//! assert!((harmonic_rate(&d, 15.0).unwrap() - 20.0).abs() < 1e-12);
//! ```
//!
//! Neighbours: uses nothing else in the crate; used by `commands::linearise`,
//! `commands::linearise::options`, `commands::linearise::plan`.

mod area;
mod curve;

pub use area::{area_under, simpson_as_printed, AreaRule, RulesUsed};
pub use curve::{CurveError, DamperCurve};

use std::f64::consts::PI;

/// A velocity limit or amplitude outside the table.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what} {value} is outside the characteristic's velocities (0, {max}]")]
pub struct OutsideTable {
    /// `velocity limit` or `velocity amplitude`.
    pub what: &'static str,
    /// The value asked for.
    pub value: f64,
    /// The table's highest velocity.
    pub max: f64,
}

fn check_inside(curve: &DamperCurve, what: &'static str, value: f64) -> Result<(), OutsideTable> {
    let max = curve.max_velocity();
    if value.is_finite() && value > 0.0 && value <= max * (1.0 + 1e-12) {
        Ok(())
    } else {
        Err(OutsideTable { what, value, max })
    }
}

/// Eq. 3.2.1(6) and its parts.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaRate {
    /// A_E: area under the extension characteristic from 0 to K (force × velocity).
    pub extension_area: f64,
    /// A_C: area under the compression characteristic from 0 to K.
    pub compression_area: f64,
    /// K, the velocity limit.
    pub velocity_limit: f64,
    /// V_h = (A_E + A_C)/K².
    pub rate: f64,
    /// Quadrature rules used (the same for both strokes: they share the velocities).
    pub rules: RulesUsed,
}

/// Eq. 3.2.1(6): V_h = (A_E + A_C)/K², the stroke areas taken up to the velocity limit K.
pub fn thesis_area_rate(curve: &DamperCurve, k: f64) -> Result<AreaRate, OutsideTable> {
    check_inside(curve, "velocity limit", k)?;
    let k = k.min(curve.max_velocity());
    let cut = curve.truncated(k);
    let (extension_area, rules) = area_under(cut.velocity(), cut.extension());
    let (compression_area, _) = area_under(cut.velocity(), cut.compression());
    Ok(AreaRate {
        extension_area,
        compression_area,
        velocity_limit: k,
        rate: (extension_area + compression_area) / (k * k),
        rules,
    })
}

/// Equal energy per cycle at velocity amplitude V.
///
/// For a stroke x = X sin ωt (velocity V cos ωt, V = Xω) the damper dissipates
/// E = ∮F dx = (V/ω)∫₀^{2π} F(V cos θ) cos θ dθ per cycle, the extension curve F_E acting
/// while cos θ > 0 and the compression curve F_C (a magnitude) while cos θ < 0, so
/// E = (2V/ω)∫₀^{π/2} [F_E + F_C](V cos θ) cos θ dθ. A linear damper c dissipates πcV²/ω, so
///
/// c_eq = (2/(πV)) ∫₀^{π/2} [F_E + F_C](V cos θ) cos θ dθ
///      = (2/(πV²)) ∫₀^V \[F_E + F_C\](u) u/√(V² − u²) du,
///
/// independent of ω. With F_E + F_C = a + b·u linear on each table interval the integral is
/// closed-form: ∫u/√(V²−u²) du = −√(V²−u²) and ∫u²/√(V²−u²) du = (V²/2)·asin(u/V) −
/// (u/2)√(V²−u²), so no quadrature error is added to the table's own.
pub fn harmonic_rate(curve: &DamperCurve, amplitude: f64) -> Result<f64, OutsideTable> {
    check_inside(curve, "velocity amplitude", amplitude)?;
    let v = amplitude.min(curve.max_velocity());
    let cut = curve.truncated(v);
    let u = cut.velocity();
    let g: Vec<f64> = cut
        .extension()
        .iter()
        .zip(cut.compression())
        .map(|(e, c)| e + c)
        .collect();
    let root = |x: f64| (v * v - x * x).max(0.0).sqrt();
    let i1 = |x: f64| -root(x);
    let i2 = |x: f64| 0.5 * v * v * (x / v).clamp(-1.0, 1.0).asin() - 0.5 * x * root(x);
    let mut integral = 0.0;
    for j in 0..u.len() - 1 {
        let b = (g[j + 1] - g[j]) / (u[j + 1] - u[j]);
        let a = g[j] - b * u[j];
        integral += a * (i1(u[j + 1]) - i1(u[j])) + b * (i2(u[j + 1]) - i2(u[j]));
    }
    Ok(2.0 / (PI * v * v) * integral)
}

/// Eq. 3.2.2(1): V_i = (4/π)·F/K, the viscous rate dissipating as much per cycle as Coulomb
/// friction ±F at velocity amplitude K.
pub fn coulomb_rate(friction: f64, k: f64) -> f64 {
    4.0 / PI * friction / k
}

/// A.2.1 1.(ii): v_i = δ·2√(k m), rubber of damping factor δ (§3.5: .05 for natural rubber)
/// on a spring k carrying mass m (eq. 3.4(2) for the critical rate).
pub fn rubber_rate(damping_factor: f64, stiffness: f64, mass: f64) -> f64 {
    damping_factor * 2.0 * (stiffness * mass).sqrt()
}

/// How the dampers sit on the car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Installation {
    /// Inclination of each damper to the vertical, degrees.
    pub angle_deg: f64,
    /// Dampers acting in parallel on the axle (2 for a pair of struts).
    pub per_axle: f64,
}

impl Installation {
    /// The vertical rate of `per_axle` dampers of rate c inclined at α: c·cos²α each. A
    /// vertical velocity ż strokes the damper at ż·cos α, and the damper force acts along
    /// its axis, so its vertical component is (c·ż·cos α)·cos α.
    pub fn vertical_rate(&self, c: f64) -> f64 {
        self.per_axle * c * self.angle_deg.to_radians().cos().powi(2)
    }

    /// The thesis's convention (A.2.1 2.(i): 4 lbf·s/in at 17° "is 3.83 in the z direction"
    /// = 4·cos 17°): c·cos α each, one cosine where the geometry gives two.
    pub fn vertical_rate_thesis(&self, c: f64) -> f64 {
        self.per_axle * c * self.angle_deg.to_radians().cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn power_law(gamma: f64, c: f64, vmax: f64, n: usize) -> DamperCurve {
        let v: Vec<f64> = (0..=n).map(|i| vmax * i as f64 / n as f64).collect();
        let f: Vec<f64> = v.iter().map(|&x| c * x.powf(gamma)).collect();
        DamperCurve::new(v, f.clone(), f).unwrap()
    }

    #[test]
    fn harmonic_rate_of_a_quadratic_damper_matches_the_closed_form() {
        // F = c·v² on both strokes: c_eq = 8cV/(3π), the textbook equivalent of a
        // velocity-squared damper. Piecewise-linear interpolation of a fine table converges
        // to it at second order.
        let c = 0.5;
        let v = 30.0;
        let coarse = harmonic_rate(&power_law(2.0, c, v, 50), v).unwrap();
        let fine = harmonic_rate(&power_law(2.0, c, v, 400), v).unwrap();
        let exact = 8.0 * c * v / (3.0 * PI);
        assert!(((fine - exact) / exact).abs() < 1e-4, "{fine} vs {exact}");
        assert!((fine - exact).abs() < (coarse - exact).abs() / 10.0);
    }

    #[test]
    fn harmonic_rate_of_friction_is_eq_3_2_2_1() {
        // A constant resistance F on both strokes (a friction damper) linearises to 4F/(πV).
        let f = 50.0;
        let d = DamperCurve::new(vec![0.0, 1e-9, 40.0], vec![f; 3], vec![f; 3]).unwrap();
        let r = harmonic_rate(&d, 34.0).unwrap();
        assert!((r - coulomb_rate(f, 34.0)).abs() < 1e-6, "{r}");
    }

    #[test]
    fn area_rate_of_a_linear_damper_is_its_rate_for_any_limit() {
        let d = power_law(1.0, 7.0, 36.0, 9);
        for k in [36.0, 34.0, 10.5] {
            assert!((thesis_area_rate(&d, k).unwrap().rate - 7.0).abs() < 1e-12);
        }
    }

    #[test]
    fn limits_outside_the_table_are_refused() {
        let d = power_law(1.0, 7.0, 36.0, 9);
        assert!(thesis_area_rate(&d, 40.0).is_err());
        assert!(thesis_area_rate(&d, 0.0).is_err());
        assert!(harmonic_rate(&d, f64::NAN).is_err());
    }

    #[test]
    fn inclined_damper_loses_cos_squared() {
        let i = Installation {
            angle_deg: 60.0,
            per_axle: 2.0,
        };
        assert!((i.vertical_rate(10.0) - 2.0 * 10.0 * 0.25).abs() < 1e-12);
        assert!((i.vertical_rate_thesis(10.0) - 2.0 * 10.0 * 0.5).abs() < 1e-12);
    }
}
