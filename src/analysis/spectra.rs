//! Spectra of sampled transients (§3.6.1): the thesis's staircase Fourier sum (eqs
//! 3.6.1(2)–(5), programme DAMP17, figs 4.10–4.11) and the FFT of the zero-padded record,
//! plus the record treatments `identify` needs (mean removal, differencing, windows).
//!
//! DAMP17 holds sample Aₙ over the n-th interval of width δt and integrates exactly:
//! f(ω) = Σₙ Aₙ δt (sin φ/φ) e^{−j(2n−1)φ}, φ = ω δt/2 — that is the discrete-time Fourier
//! transform of the samples times the zero-order-hold factor δt (sin φ/φ) e^{−jφ}. The
//! factor is common to force and response, so the two methods give the same transfer
//! mobility; the FFT evaluates the same transform on the bins kΔf of the padded length.
//!
//! Neighbours: uses nothing else in the crate; used by `analysis::identify`.

use std::f64::consts::PI;

use nalgebra::Complex;
use rustfft::FftPlanner;

/// How the transform is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// FFT of the zero-padded record (O(N log N)).
    Fft,
    /// DAMP17's staircase sum, frequency by frequency (O(N) per frequency).
    Staircase,
}

/// Eqs 3.6.1(3)–(4) summed over the samples: the staircase transform at ω (rad/s).
pub fn staircase(samples: &[f64], dt: f64, omega: f64) -> Complex<f64> {
    let phi = omega * dt / 2.0;
    let hold = if phi == 0.0 { dt } else { dt * phi.sin() / phi };
    // e^{−j(2n−1)φ} by recurrence: one complex multiply per sample.
    let step = Complex::from_polar(1.0, -2.0 * phi);
    let mut rot = Complex::from_polar(1.0, -phi);
    let mut sum = Complex::new(0.0, 0.0);
    for (n, &a) in samples.iter().enumerate() {
        sum += rot * a;
        rot *= step;
        // Renormalise now and then so the recurrence's rounding does not drift.
        if n % 1024 == 1023 {
            rot /= rot.norm();
        }
    }
    sum * hold
}

/// Length the FFT pads a record of `n` samples to: the next power of two ≥ `pad`·n.
pub fn padded_length(n: usize, pad: usize) -> usize {
    (n * pad.max(1)).next_power_of_two()
}

/// DFT of `samples` zero-padded to `len`, scaled by δt (so it approximates ∫ f e^{−jωt} dt),
/// bins k = 0 … len/2 at k/(len·δt) Hz.
pub fn fft_spectrum(
    samples: &[f64],
    dt: f64,
    len: usize,
    planner: &mut FftPlanner<f64>,
) -> Vec<Complex<f64>> {
    let mut buf: Vec<rustfft::num_complex::Complex<f64>> = samples
        .iter()
        .map(|&x| rustfft::num_complex::Complex::new(x * dt, 0.0))
        .chain(std::iter::repeat(rustfft::num_complex::Complex::new(
            0.0, 0.0,
        )))
        .take(len)
        .collect();
    planner.plan_fft_forward(len).process(&mut buf);
    buf.iter()
        .take(len / 2 + 1)
        .map(|c| Complex::new(c.re, c.im))
        .collect()
}

/// Subtract the mean of the first `count` samples (DAMP17: RAV, the mean of 15 samples taken
/// before the drop, is the zero of the load cell and of the accelerometer).
pub fn remove_leading_mean(samples: &mut [f64], count: usize) {
    let count = count.min(samples.len());
    if count == 0 {
        return;
    }
    let mean = samples[..count].iter().sum::<f64>() / count as f64;
    for s in samples.iter_mut() {
        *s -= mean;
    }
}

/// First difference xᵢ − xᵢ₋₁ (x₋₁ = 0 after mean removal). Multiplies the z-transform by
/// (1 − z⁻¹): the same factor on force and response, so their ratio is unchanged, but a step
/// that stays at its final level becomes a finite pulse (see [`super::identify`]).
pub fn difference(samples: &[f64]) -> Vec<f64> {
    let mut prev = 0.0;
    samples
        .iter()
        .map(|&x| {
            let d = x - prev;
            prev = x;
            d
        })
        .collect()
}

/// Where a pulse is: first and last sample with |x| above `fraction` of the peak.
pub fn pulse_extent(samples: &[f64], fraction: f64) -> Option<(usize, usize)> {
    let peak = samples.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if peak == 0.0 {
        return None;
    }
    let above = |x: &f64| x.abs() > fraction * peak;
    let first = samples.iter().position(above)?;
    let last = samples.iter().rposition(above)?;
    Some((first, last))
}

/// Force window: zero every sample more than `margin` after the pulse ends (what the load
/// cell reads after the transient is noise, and noise integrated over the whole record
/// swamps the force spectrum's high end).
pub fn force_window(samples: &mut [f64], margin: usize) {
    if let Some((_, last)) = pulse_extent(samples, 0.01) {
        for s in samples.iter_mut().skip(last + margin + 1) {
            *s = 0.0;
        }
    }
}

/// Exponential window e^{−(t − t₀)/τ} from sample `start` on: the transform of the windowed
/// record is the original's at s + 1/τ, so every pole moves left by 1/τ — the identified
/// damping ratio of a mode at ωₙ is high by 1/(τ ωₙ), which `identify` subtracts.
pub fn exponential_window(samples: &mut [f64], dt: f64, start: usize, tau: f64) {
    for (i, s) in samples.iter_mut().enumerate().skip(start) {
        *s *= (-((i - start) as f64) * dt / tau).exp();
    }
}

/// Angular frequency of bin `k` of a transform of length `len`.
pub fn bin_omega(k: usize, len: usize, dt: f64) -> f64 {
    2.0 * PI * k as f64 / (len as f64 * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staircase_of_a_rectangle_is_its_exact_transform() {
        // A pulse of height 2 over [0, 1) s: ∫ 2 e^{−jωt} dt = 2 (1 − e^{−jω})/(jω).
        let dt = 0.01;
        let samples = vec![2.0; 100];
        for w in [0.5, 3.0, 40.0] {
            let exact = (Complex::new(1.0, 0.0) - Complex::from_polar(1.0, -w))
                / Complex::new(0.0, w)
                * 2.0;
            let got = staircase(&samples, dt, w);
            assert!(
                (got - exact).norm() < 1e-9 * exact.norm(),
                "{w}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn staircase_is_the_fft_times_the_hold_factor() {
        let dt = 1.0 / 320.0;
        let x: Vec<f64> = (0..500)
            .map(|i| ((i as f64) * 0.07).sin() * (-(i as f64) / 90.0).exp())
            .collect();
        let len = padded_length(x.len(), 4);
        let spec = fft_spectrum(&x, dt, len, &mut FftPlanner::new());
        for k in [1, 17, 200, 800] {
            let w = bin_omega(k, len, dt);
            let phi = w * dt / 2.0;
            let hold = Complex::from_polar(phi.sin() / phi, -phi);
            let s = staircase(&x, dt, w);
            assert!(
                (s - spec[k] * hold).norm() < 1e-10 * s.norm().max(1e-12),
                "bin {k}"
            );
        }
    }
}
