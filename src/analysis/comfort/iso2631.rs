//! ISO 2631-1 evaluation: frequency-weighted r.m.s. acceleration a_w (eq. 1), the running
//! r.m.s. and its maximum MTVV (eq. 2, τ = 1 s), the fourth-power vibration dose value VDV
//! (eq. 3) and the crest factor, from
//!
//! * a time history of acceleration at a fixed step ([`time_history_metrics`]), weighted by
//!   the analogue W(f) applied bin by bin to the spectrum of the record (exact magnitude and
//!   phase at every bin, no bilinear-transform warping, so any sample rate works). The
//!   filtering is circular: the record is taken as one period of the ride, so its end is the
//!   past its start sees. Filtered from rest instead (zero-padded), a_w carried the filters'
//!   start-up transient (time constant ≈ 0.56 s at the 0.4 Hz band limit), a fixed deficit in
//!   mean square and so a bias ∝ 1/T: 20 s of 0.5 Hz under W_d came out 2 % low, 200 s 0.2 %.
//!   Circularly a periodic record of whole periods gives the steady state at any length, and
//!   a record that begins and ends at rest (a shock) is still filtered from rest; only the
//!   jump between the end and the start of a record that is neither leaks, as in any DFT
//!   analysis. An FFT of any length (rustfft), O(n log n).
//! * a transfer function times an input spectrum ([`weighted_rms_from_psd`]):
//!   a_w = √∫ |W(f)·H(f)|² S(f) df, with S the one-sided PSD of the input (force or road
//!   displacement) and |H| the magnitude of acceleration per unit input (a transfer mobility
//!   in the thesis's sense).
//!
//! Neighbours: uses nothing else in the crate; used by `optimise::evaluate`.

use nalgebra::Complex;
use rustfft::FftPlanner;

use super::Weighting;

/// Why a record or spectrum cannot be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ComfortError {
    /// Too few samples or frequencies.
    #[error("{0}")]
    TooShort(String),
    /// Inputs of different lengths.
    #[error("{0}")]
    Lengths(String),
    /// A non-finite, negative or out-of-order value, at a 0-based index.
    #[error("{what} at index {index}: {value}")]
    BadValue {
        /// Which input.
        what: &'static str,
        /// 0-based index.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// ISO 2631-1 measures of one weighted acceleration record.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeHistoryMetrics {
    /// Record length T = N·Δt, s.
    pub duration: f64,
    /// Unweighted r.m.s. acceleration.
    pub unweighted_rms: f64,
    /// a_w, weighted r.m.s. acceleration (eq. 1).
    pub weighted_rms: f64,
    /// Largest |a_w(t)|.
    pub weighted_peak: f64,
    /// Crest factor: peak / a_w (the basic method holds for ≤ 9, §6.2.1).
    pub crest_factor: f64,
    /// MTVV, maximum 1 s running r.m.s. (eq. 2, linear integration over τ = 1 s).
    pub mtvv: f64,
    /// VDV = (∫ a_w⁴ dt)^¼ (eq. 3).
    pub vdv: f64,
}

impl TimeHistoryMetrics {
    /// MTVV / a_w; above 1.5 the standard asks for the additional methods (§6.3.3).
    /// `None` (undefined) for a record whose a_w is 0.
    pub fn mtvv_ratio(&self) -> Option<f64> {
        (self.weighted_rms > 0.0).then(|| self.mtvv / self.weighted_rms)
    }

    /// VDV / (a_w·T^¼); above 1.75 likewise (§6.3.3). `None` (undefined) when a_w is 0.
    pub fn vdv_ratio(&self) -> Option<f64> {
        (self.weighted_rms > 0.0).then(|| self.vdv / (self.weighted_rms * self.duration.powf(0.25)))
    }
}

fn check_finite(what: &'static str, xs: &[f64], nonnegative: bool) -> Result<(), ComfortError> {
    match xs
        .iter()
        .position(|x| !x.is_finite() || (nonnegative && *x < 0.0))
    {
        Some(index) => Err(ComfortError::BadValue {
            what,
            index,
            value: xs[index],
        }),
        None => Ok(()),
    }
}

/// The weighted acceleration a_w(t) of samples at step `dt`, filtered from rest.
pub fn weighted_signal(
    samples: &[f64],
    dt: f64,
    weighting: Weighting,
) -> Result<Vec<f64>, ComfortError> {
    if samples.len() < 2 {
        return Err(ComfortError::TooShort(format!(
            "{} sample(s); a record needs at least 2",
            samples.len()
        )));
    }
    check_finite("acceleration", samples, false)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(ComfortError::BadValue {
            what: "time step",
            index: 0,
            value: dt,
        });
    }
    let n = samples.len();
    let mut buf: Vec<Complex<f64>> = samples.iter().map(|&x| Complex::new(x, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut buf);
    let df = 1.0 / (n as f64 * dt);
    for (k, b) in buf.iter_mut().enumerate() {
        let f = if k <= n / 2 {
            k as f64 * df
        } else {
            (k as f64 - n as f64) * df
        };
        let mut w = weighting.response(f);
        if 2 * k == n {
            // The Nyquist bin is its own mirror image: only a real factor keeps a_w(t) real.
            w = Complex::new(w.re, 0.0);
        }
        *b *= w;
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    Ok(buf.iter().map(|z| z.re / n as f64).collect())
}

/// ISO 2631-1 measures of an acceleration record at fixed step `dt` (s).
pub fn time_history_metrics(
    samples: &[f64],
    dt: f64,
    weighting: Weighting,
) -> Result<TimeHistoryMetrics, ComfortError> {
    let aw = weighted_signal(samples, dt, weighting)?;
    let n = aw.len() as f64;
    let duration = n * dt;
    let mean_square = |xs: &[f64]| xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64;
    let weighted_rms = mean_square(&aw).sqrt();
    let weighted_peak = aw.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let vdv = (aw.iter().map(|x| x.powi(4)).sum::<f64>() * dt).powf(0.25);
    // Running mean square over the last τ = 1 s (or the whole record if shorter).
    let window = ((1.0 / dt).round() as usize).clamp(1, aw.len());
    let mut sum: f64 = aw[..window].iter().map(|x| x * x).sum();
    let mut max_ms = sum;
    for i in window..aw.len() {
        sum += aw[i] * aw[i] - aw[i - window] * aw[i - window];
        max_ms = max_ms.max(sum);
    }
    Ok(TimeHistoryMetrics {
        duration,
        unweighted_rms: mean_square(samples).sqrt(),
        weighted_rms,
        weighted_peak,
        crest_factor: if weighted_rms > 0.0 {
            weighted_peak / weighted_rms
        } else {
            0.0
        },
        mtvv: (max_ms.max(0.0) / window as f64).sqrt(),
        vdv,
    })
}

/// a_w = √∫ |W(f)·H(f)|² S(f) df by the trapezoid rule on the given frequencies (Hz,
/// increasing): `transfer_magnitude` is |H| (acceleration per unit input), `psd` the one-sided
/// input PSD (input unit² / Hz). With |H| = 1 and S an acceleration PSD this is the weighted
/// r.m.s. of that acceleration.
pub fn weighted_rms_from_psd(
    frequencies: &[f64],
    transfer_magnitude: &[f64],
    psd: &[f64],
    weighting: Weighting,
) -> Result<f64, ComfortError> {
    let n = frequencies.len();
    if transfer_magnitude.len() != n || psd.len() != n {
        return Err(ComfortError::Lengths(format!(
            "{n} frequencies, {} transfer magnitudes, {} PSD values: expected one of each per frequency",
            transfer_magnitude.len(),
            psd.len()
        )));
    }
    if n < 2 {
        return Err(ComfortError::TooShort(format!(
            "{n} frequencies; the integral needs at least 2"
        )));
    }
    check_finite("frequency", frequencies, true)?;
    check_finite("transfer magnitude", transfer_magnitude, true)?;
    check_finite("PSD", psd, true)?;
    if let Some(i) = frequencies.windows(2).position(|w| w[1] <= w[0]) {
        return Err(ComfortError::BadValue {
            what: "frequency (not increasing)",
            index: i + 1,
            value: frequencies[i + 1],
        });
    }
    let g: Vec<f64> = (0..n)
        .map(|i| (weighting.magnitude(frequencies[i]) * transfer_magnitude[i]).powi(2) * psd[i])
        .collect();
    let integral: f64 = (0..n - 1)
        .map(|i| 0.5 * (frequencies[i + 1] - frequencies[i]) * (g[i] + g[i + 1]))
        .sum();
    Ok(integral.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(a: f64, f: f64, fs: f64, seconds: f64) -> Vec<f64> {
        (0..(fs * seconds) as usize)
            .map(|i| a * (2.0 * PI * f * i as f64 / fs).sin())
            .collect()
    }

    #[test]
    fn sine_weighted_rms_vdv_and_crest_follow_the_weighting() {
        // A steady sine of amplitude A at f: a_w = A·|W(f)|/√2, VDV = A|W|(3T/8)^¼, crest √2.
        // The filter's start-up transient (time constant ≈ 0.6 s at f₁ = 0.4 Hz) is a small
        // part of a 120 s record: 1 % tolerance.
        let (a, f, fs, t) = (1.5, 4.0, 256.0, 120.0);
        let m = time_history_metrics(&sine(a, f, fs, t), 1.0 / fs, Weighting::Wk).unwrap();
        let w = Weighting::Wk.magnitude(f);
        let close = |x: f64, y: f64| ((x - y) / y).abs() < 1e-2;
        assert!(close(m.weighted_rms, a * w / 2f64.sqrt()), "{m:?}");
        assert!(close(m.vdv, a * w * (3.0 * t / 8.0).powf(0.25)), "{m:?}");
        // The steady part peaks at A·|W|; the start-up transient overshoots it by a few per
        // cent, which the crest factor (a peak measure) keeps.
        let x = sine(a, f, fs, t);
        let aw = weighted_signal(&x, 1.0 / fs, Weighting::Wk).unwrap();
        let steady_peak = aw[aw.len() / 2..]
            .iter()
            .fold(0.0f64, |p, v| p.max(v.abs()));
        assert!(
            ((steady_peak - a * w) / (a * w)).abs() < 2e-3,
            "{steady_peak}"
        );
        assert!(m.crest_factor >= 2f64.sqrt() * 0.99 && m.crest_factor < 2f64.sqrt() * 1.05);
        assert!(close(m.unweighted_rms, a / 2f64.sqrt()));
        assert!(
            m.mtvv >= m.weighted_rms && m.mtvv_ratio().unwrap() < 1.1,
            "{m:?}"
        );
        assert!((m.vdv_ratio().unwrap() - (3.0f64 / 8.0).powf(0.25) * 2f64.sqrt()).abs() < 2e-2);
    }

    /// Issue 12, class 3: a_w of a periodic record must not depend on its length. Filtered
    /// from rest, 20 s of 0.5 Hz under W_d gave 0.835 against |W_d(0.5 Hz)|·rms = 0.853
    /// (0.851 at 200 s); at any phase it now agrees with the analytic value at both lengths.
    #[test]
    fn periodic_record_weighting_does_not_depend_on_its_length() {
        let (f, fs) = (0.5, 100.0);
        let exact = Weighting::Wd.magnitude(f) / 2f64.sqrt();
        for seconds in [20.0, 200.0] {
            for phase in [0.0, 0.5 * PI, 1.0] {
                let x: Vec<f64> = (0..(fs * seconds) as usize)
                    .map(|i| (2.0 * PI * f * i as f64 / fs + phase).sin())
                    .collect();
                let m = time_history_metrics(&x, 1.0 / fs, Weighting::Wd).unwrap();
                let rel = (m.weighted_rms - exact) / exact;
                assert!(
                    rel.abs() < 1e-3,
                    "{seconds} s, phase {phase}: {m:?} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn a_record_at_rest_first_is_filtered_from_rest() {
        // Zeros, a pulse at 20 s, zeros: what precedes the pulse stays at rest, up to the
        // slowly decaying non-causal tail of a response cut off at Nyquist (the bin-sampled
        // analogue W): 5e-5 of the peak just before the pulse, 4e-6 at 10 s before it.
        let mut x = vec![0.0; 4000];
        for (i, v) in x.iter_mut().enumerate().skip(2000).take(50) {
            *v = (PI * (i - 2000) as f64 / 50.0).sin();
        }
        let aw = weighted_signal(&x, 0.01, Weighting::Wk).unwrap();
        let peak = aw.iter().fold(0.0f64, |p, v| p.max(v.abs()));
        let before = aw[..1000].iter().fold(0.0f64, |p, v| p.max(v.abs()));
        assert!(before < 1e-5 * peak, "{before} vs {peak}");
    }

    #[test]
    fn two_sines_add_in_mean_square() {
        let fs = 512.0;
        let x: Vec<f64> = sine(1.0, 1.0, fs, 100.0)
            .iter()
            .zip(sine(0.5, 10.0, fs, 100.0))
            .map(|(a, b)| a + b)
            .collect();
        let m = time_history_metrics(&x, 1.0 / fs, Weighting::Wd).unwrap();
        let w = |f: f64| Weighting::Wd.magnitude(f);
        let expect = ((w(1.0).powi(2) + (0.5 * w(10.0)).powi(2)) / 2.0).sqrt();
        assert!(((m.weighted_rms - expect) / expect).abs() < 1e-2, "{m:?}");
    }

    #[test]
    fn psd_integral_matches_a_fine_quadrature_and_rejects_bad_input() {
        // White acceleration PSD S₀ from 0.5 to 80 Hz, |H| = 1.
        let f: Vec<f64> = (0..=7950).map(|i| 0.5 + i as f64 * 0.01).collect();
        let ones = vec![1.0; f.len()];
        let s0 = vec![0.02; f.len()];
        let aw = weighted_rms_from_psd(&f, &ones, &s0, Weighting::Wk).unwrap();
        let fine: f64 = (0..79_500)
            .map(|i| {
                let x = 0.5 + (i as f64 + 0.5) * 0.001;
                Weighting::Wk.magnitude(x).powi(2) * 0.02 * 0.001
            })
            .sum();
        assert!(((aw - fine.sqrt()) / aw).abs() < 1e-5);
        assert!(weighted_rms_from_psd(&f[..3], &ones, &s0, Weighting::Wk).is_err());
        assert!(weighted_rms_from_psd(&[1.0, 1.0], &[1.0; 2], &[1.0; 2], Weighting::Wk).is_err());
        assert!(
            weighted_rms_from_psd(&[1.0, 2.0], &[1.0; 2], &[1.0, -1.0], Weighting::Wk).is_err()
        );
    }

    #[test]
    fn bad_records_are_refused() {
        assert!(time_history_metrics(&[1.0], 0.01, Weighting::Wk).is_err());
        assert!(time_history_metrics(&[1.0, f64::NAN], 0.01, Weighting::Wk).is_err());
        assert!(time_history_metrics(&[1.0, 2.0], 0.0, Weighting::Wk).is_err());
    }
}
