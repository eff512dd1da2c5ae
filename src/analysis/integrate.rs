//! Dormand–Prince 5(4) with error control: the time integrator of `optimise simulate`.
//!
//! Why an explicit adaptive Runge–Kutta (the method §8.1 proposes) and not Newmark/HHT-α:
//! the lumped car is small (a state of 2n ≤ ~80) and not stiff at the linear level — its
//! fastest eigenvalue is about 10² s⁻¹ (the 12 Hz axle hop, damper rates ≤ 45 lbf·s/in on
//! masses ≥ 0.35 lbf·s²/in), well inside the stability region at millisecond steps. Its
//! nonlinearities (piecewise-linear damper curves, tyre lift-off max(0, ·), tanh-smoothed
//! Coulomb friction) keep the force continuous but break its derivatives; an error-controlled
//! step rejects and shrinks at each kink, which localises it to the tolerance without event
//! location, and takes long steps elsewhere. An implicit scheme would need the Jacobian of
//! those non-smooth forces (Newton stalls on the kinks) and HHT-α adds numerical damping,
//! which would bias exactly what `identify` measures. Steep friction (small v_s) does make
//! the problem stiff near zero velocity: the controller then shrinks the step (cost grows
//! like 1/v_s) and [`Settings::max_steps`] bounds the run.
//!
//! Output times are hit exactly (the step is clipped to land on them), so no interpolant is
//! needed and sampled records carry the full fifth-order accuracy.
//!
//! ```
//! use shake::analysis::integrate::{integrate, Settings};
//! // ẏ = −y from y(0) = 1, sampled at t = 0, 0.5, 1: right to about ten times the default
//! // relative tolerance (1e-8 per step).
//! let out = integrate(&[1.0], &[0.0, 0.5, 1.0], &Settings::default(), |_, y, dy| {
//!     dy[0] = -y[0];
//! })
//! .unwrap();
//! assert!((out[2][0] - (-1.0f64).exp()).abs() < 1e-7);
//! ```
//!
//! Neighbours: uses nothing else in the crate; used by `analysis::transient`.

/// Error control and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Relative tolerance, against the largest magnitude each state component has reached.
    pub relative_tolerance: f64,
    /// Absolute floor of the error scale (for components that stay at zero).
    pub absolute_tolerance: f64,
    /// Largest number of attempted steps before giving up.
    pub max_steps: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            relative_tolerance: 1e-8,
            absolute_tolerance: 1e-14,
            max_steps: 5_000_000,
        }
    }
}

/// The integration could not finish.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// Too many steps (a very stiff friction law or a blowing-up model).
    #[error("the time integration needed more than {steps} steps by t = {time:.6} s (stiff friction? lower the tolerance or raise friction_velocity)")]
    TooManySteps {
        /// Steps attempted.
        steps: usize,
        /// Time reached.
        time: f64,
    },
    /// The state became NaN or infinite.
    #[error("the response became non-finite at t = {time:.6} s")]
    NonFinite {
        /// Time reached.
        time: f64,
    },
}

// Dormand & Prince (1980) tableau; B is the fifth-order solution (FSAL: the 7th stage is the
// next step's first), E = b5 − b4 the embedded error weights.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Integrate ẏ = f(t, y) from `y0` at `times[0]` and return the state at every entry of
/// `times` (ascending). `f(t, y, dy)` writes the derivative into `dy`.
pub fn integrate<F>(
    y0: &[f64],
    times: &[f64],
    settings: &Settings,
    mut f: F,
) -> Result<Vec<Vec<f64>>, IntegrationError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let n = y0.len();
    let mut out = Vec::with_capacity(times.len());
    let Some(&t0) = times.first() else {
        return Ok(out);
    };
    let mut t = t0;
    let mut y = y0.to_vec();
    let mut peak: Vec<f64> = y.iter().map(|v| v.abs()).collect();
    let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
    let mut stage = vec![0.0; n];
    let mut y_new = vec![0.0; n];
    f(t, &y, &mut k[0]);
    out.push(y.clone());
    let span = times.last().copied().unwrap_or(t0) - t0;
    let mut h = if times.len() > 1 {
        (times[1] - t0).min(span * 1e-3).max(1e-12)
    } else {
        return Ok(out);
    };
    let mut steps = 0usize;
    for &target in &times[1..] {
        while t < target {
            steps += 1;
            if steps > settings.max_steps {
                return Err(IntegrationError::TooManySteps { steps, time: t });
            }
            // Land exactly on the sample time; a clipped step does not shrink the next one.
            let remaining = target - t;
            let clipped = h >= remaining;
            let step = if clipped { remaining } else { h };
            for s in 1..7 {
                for i in 0..n {
                    let mut acc = y[i];
                    for (j, kj) in k.iter().enumerate().take(s) {
                        acc += step * A[s][j] * kj[i];
                    }
                    stage[i] = acc;
                }
                f(t + C[s] * step, &stage, &mut k[s]);
            }
            // Stage 7 is evaluated at the fifth-order solution itself (FSAL).
            y_new.copy_from_slice(&stage);
            let mut err = 0.0;
            for i in 0..n {
                let mut e = 0.0;
                for (s, ks) in k.iter().enumerate() {
                    e += E[s] * ks[i];
                }
                e *= step;
                let scale = settings.absolute_tolerance
                    + settings.relative_tolerance * peak[i].max(y[i].abs()).max(y_new[i].abs());
                err += (e / scale).powi(2);
            }
            let err = (err / n.max(1) as f64).sqrt();
            if !err.is_finite() {
                if step <= 1e-12 * span.max(1e-300) {
                    return Err(IntegrationError::NonFinite { time: t });
                }
                h = step * 0.1;
                continue;
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                t = if clipped { target } else { t + step };
                y.copy_from_slice(&y_new);
                for (p, v) in peak.iter_mut().zip(&y) {
                    *p = p.max(v.abs());
                }
                k.swap(0, 6);
                if !clipped || factor < 1.0 {
                    h = step * factor;
                }
            } else {
                h = step * factor;
            }
        }
        out.push(y.clone());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_keeps_phase_and_amplitude() {
        // ẍ + ω²x = 0 over ten periods of 12 Hz (the axle-hop rate).
        let w = 2.0 * std::f64::consts::PI * 12.0;
        let times: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let out = integrate(&[1.0, 0.0], &times, &Settings::default(), |_, y, dy| {
            dy[0] = y[1];
            dy[1] = -w * w * y[0];
        })
        .unwrap();
        for (t, y) in times.iter().zip(&out) {
            assert!((y[0] - (w * t).cos()).abs() < 1e-6, "t = {t}: {}", y[0]);
        }
    }

    #[test]
    fn kink_in_the_force_is_resolved() {
        // A one-sided spring (a tyre that lifts off): dropped from x = 1 under unit gravity,
        // in contact (k = 400) for x < 0, back at the top after 2√2 + π/20 ≈ 2.99 s.
        let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.01).collect();
        let out = integrate(&[1.0, 0.0], &times, &Settings::default(), |_, y, dy| {
            dy[0] = y[1];
            dy[1] = -1.0 - 400.0 * y[0].min(0.0);
        })
        .unwrap();
        // Energy is conserved through contact and lift-off: back to the same height.
        let top = out.iter().skip(200).map(|y| y[0]).fold(f64::MIN, f64::max);
        assert!((top - 1.0).abs() < 1e-4, "{top}");
    }
}
