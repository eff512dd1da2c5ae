//! Transfer mobility from recorded transients (§3.6, §4.1.2.2, §4.3.2): the ratio of the
//! response spectrum to the force spectrum, with H1/H2 averaging over several records.
//!
//! The drop test's force is a step that stays at its final level to the end of the record
//! (fig. 4.22a). Such a record is not a finite-energy transient: the transform of the
//! truncated step is A(1 − e^{−jωT})/(jω) (its DFT sees the implied periodic square wave,
//! which steps back to zero at the wrap), while the response — an acceleration that has
//! decayed — carries no trace of that step down. The plain ratio is then
//! H(ω)/(1 − e^{−jωT}): wrong by a factor that swings between ½ and ∞ every 1/T Hz (T the
//! time from the step to the record's end). The fix used here is to difference both records
//! first: (1 − z⁻¹) multiplies both z-transforms, so the ratio is still H, and the
//! differenced force is a pulse that is over long before the record ends — a finite-energy
//! transient whose transform truncation does not disturb. This also removes any constant
//! offset the mean of the first samples missed. (The thesis's ratio of two staircase sums,
//! DAMP17, has the 1/(1 − e^{−jωT}) factor: with T = 3.125 s its zeros are 0.32 Hz apart,
//! which is why §4.3.2 needed a 3-minute force record to draw fig. 3.4.)
//!
//! Estimators, per frequency, over records r: G_ff = Σ|F_r|², G_yy = Σ|Y_r|²,
//! G_fy = Σ F_r* Y_r; H1 = G_fy/G_ff (unbiased by noise on the response), H2 = G_yy/G_fy*
//! (unbiased by noise on the force), coherence γ² = |G_fy|²/(G_ff G_yy) = H1/H2.
//!
//! Neighbours: uses `analysis::spectra`; used by `commands::identify`.

use std::f64::consts::PI;

use nalgebra::Complex;
use rustfft::FftPlanner;

use super::spectra::{
    bin_omega, difference, exponential_window, fft_spectrum, force_window, padded_length,
    pulse_extent, remove_leading_mean, staircase, Method,
};

/// How a record's force is treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Treatment {
    /// Step if the force ends away from zero (more than [`STEP_FRACTION`] of its peak).
    Auto,
    /// A step (the drop test): difference force and responses.
    Step,
    /// A transient that returns to zero (an impact): transform as recorded.
    Impact,
}

/// Which estimator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Estimator {
    /// G_fy / G_ff.
    H1,
    /// G_yy / G_yf.
    H2,
}

/// Settings of one identification.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Samples at the start whose mean is the zero of each channel (DAMP17: 15).
    pub mean_samples: usize,
    /// Transform.
    pub method: Method,
    /// Force treatment.
    pub treatment: Treatment,
    /// Estimator.
    pub estimator: Estimator,
    /// Zero the force after its pulse.
    pub force_window: bool,
    /// Exponential window time constant τ, s.
    pub exponential_tau: Option<f64>,
    /// Band reported, Hz.
    pub band: (f64, f64),
    /// Zero-padding factor (the FFT length is the next power of two ≥ pad × samples).
    pub pad: usize,
    /// Bins where the force spectrum |F| is below this fraction of its peak in the band are
    /// flagged: H = Y/F there is noise over nearly nothing (default [`MIN_FORCE_FRACTION`]).
    pub min_force_fraction: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            mean_samples: 15,
            method: Method::Fft,
            treatment: Treatment::Auto,
            estimator: Estimator::H1,
            force_window: false,
            exponential_tau: None,
            band: (0.0, 30.0),
            pad: 4,
            min_force_fraction: MIN_FORCE_FRACTION,
        }
    }
}

/// Default of [`Settings::min_force_fraction`]: 1e-3 of the force spectrum's peak (−60 dB),
/// about the dynamic range of a load cell and its 16-bit recorder; below it the ratio Y/F
/// divides by the noise floor (the drop test's 0.05 s rise puts a zero of F at 30 Hz, where
/// it gave |H| = 1.2e7).
pub const MIN_FORCE_FRACTION: f64 = 1e-3;

/// A force ending above this fraction of its peak is a step (auto treatment).
pub const STEP_FRACTION: f64 = 0.1;
/// A response whose last 5 % exceeds this fraction of its peak has not decayed.
pub const TRUNCATION_FRACTION: f64 = 0.02;

/// One record's channels, already read and checked for even sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct Channels {
    /// Record name (the `case` of frf.csv).
    pub name: String,
    /// Sampling interval δt, s.
    pub dt: f64,
    /// Force samples.
    pub force: Vec<f64>,
    /// Response samples, one vector per response channel.
    pub responses: Vec<Vec<f64>>,
}

/// The estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Per response channel, H at each frequency.
    pub h: Vec<Vec<Complex<f64>>>,
    /// Per response channel, γ² at each frequency; `None` for one record, where
    /// |G_fy|²/(G_ff G_yy) = 1 identically and says nothing about noise (undefined).
    pub coherence: Option<Vec<Vec<f64>>>,
    /// Per frequency, whether the force spectrum there is below
    /// [`Settings::min_force_fraction`] of its peak (H not measured).
    pub low_force: Vec<bool>,
    /// Per record, whether it was treated as a step.
    pub stepped: Vec<bool>,
    /// Things the user should know (sampling rule, truncation), one line each.
    pub warnings: Vec<String>,
}

/// Bad settings or records.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct IdentifyError(pub String);

fn tail_ratio(x: &[f64]) -> f64 {
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if peak == 0.0 {
        return 0.0;
    }
    let n = (x.len() / 20).max(5).min(x.len());
    x[x.len() - n..].iter().fold(0.0f64, |m, v| m.max(v.abs())) / peak
}

/// One sampling interval for all records, each longer than the mean's samples.
fn check_records(records: &[Channels], s: &Settings) -> Result<f64, IdentifyError> {
    let Some(first) = records.first() else {
        return Err(IdentifyError("no records".into()));
    };
    let dt = first.dt;
    for r in records {
        if ((r.dt - dt) / dt).abs() > 1e-6 {
            return Err(IdentifyError(format!(
                "record `{}` is sampled every {} s, `{}` every {} s: averaged records need one sampling interval",
                r.name, r.dt, first.name, dt
            )));
        }
        if r.force.len() <= s.mean_samples {
            return Err(IdentifyError(format!(
                "record `{}` has {} samples: not more than the {} used for the mean",
                r.name,
                r.force.len(),
                s.mean_samples
            )));
        }
    }
    Ok(dt)
}

/// The transform bins (of `len` points at `dt`) inside the band.
fn band_bins(len: usize, dt: f64, s: &Settings) -> Result<Vec<usize>, IdentifyError> {
    let bins: Vec<usize> = (1..=len / 2)
        .filter(|&k| {
            let f = bin_omega(k, len, dt) / (2.0 * PI);
            f >= s.band.0 && f <= s.band.1
        })
        .collect();
    if bins.is_empty() {
        return Err(IdentifyError(format!(
            "no frequency of the transform lies in the band {}–{} Hz",
            s.band.0, s.band.1
        )));
    }
    Ok(bins)
}

/// Auto- and cross-spectra summed over the records, per bin: G_ff, and G_yy, G_fy per
/// response.
struct Spectra {
    g_ff: Vec<f64>,
    g_yy: Vec<Vec<f64>>,
    g_fy: Vec<Vec<Complex<f64>>>,
}

impl Spectra {
    fn new(bins: usize, outputs: usize) -> Spectra {
        Spectra {
            g_ff: vec![0.0; bins],
            g_yy: vec![vec![0.0; bins]; outputs],
            g_fy: vec![vec![Complex::new(0.0, 0.0); bins]; outputs],
        }
    }

    /// Add record `r` (zeroed, differenced if a step, windowed with the records' common
    /// interval `dt`, transformed by `transform`); returns whether it was treated as a step.
    fn add(
        &mut self,
        r: &Channels,
        s: &Settings,
        dt: f64,
        transform: &mut impl FnMut(&[f64]) -> Vec<Complex<f64>>,
        warnings: &mut Vec<String>,
    ) -> Result<bool, IdentifyError> {
        let mut force = r.force.clone();
        remove_leading_mean(&mut force, s.mean_samples);
        let peak = force.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if peak == 0.0 {
            return Err(IdentifyError(format!(
                "record `{}`: the force is constant: nothing excites the structure",
                r.name
            )));
        }
        let ends_high = tail_ratio(&force) > STEP_FRACTION;
        let step = match s.treatment {
            Treatment::Auto => ends_high,
            Treatment::Step => true,
            Treatment::Impact => false,
        };
        if ends_high && !step {
            warnings.push(format!(
                "record `{}`: the force ends at {:.0}% of its peak but is treated as an impact: the spectra carry the truncated step's leakage",
                r.name,
                tail_ratio(&force) * 100.0
            ));
        }
        let prepare = |x: &mut Vec<f64>| {
            if step {
                *x = difference(x);
            }
        };
        prepare(&mut force);
        let start = pulse_extent(&force, 0.01).map(|p| p.0).unwrap_or(0);
        if s.force_window {
            force_window(&mut force, 5);
        }
        if let Some(tau) = s.exponential_tau {
            exponential_window(&mut force, dt, start, tau);
        }
        let f_spec = transform(&force);
        for (k, v) in f_spec.iter().enumerate() {
            self.g_ff[k] += v.norm_sqr();
        }
        for (o, resp) in r.responses.iter().enumerate() {
            let mut y = resp.clone();
            remove_leading_mean(&mut y, s.mean_samples);
            prepare(&mut y);
            let decay = tail_ratio(&y);
            if decay > TRUNCATION_FRACTION && s.exponential_tau.is_none() {
                warnings.push(format!(
                    "record `{}`, response {}: still at {:.1}% of its peak in the last 5% of the record: truncated (record longer, or use an exponential window)",
                    r.name,
                    o + 1,
                    decay * 100.0
                ));
            }
            if let Some(tau) = s.exponential_tau {
                exponential_window(&mut y, dt, start, tau);
            }
            let y_spec = transform(&y);
            for k in 0..self.g_ff.len() {
                self.g_yy[o][k] += y_spec[k].norm_sqr();
                self.g_fy[o][k] += f_spec[k].conj() * y_spec[k];
            }
        }
        Ok(step)
    }

    /// H by `estimator` and the coherence γ², per response and bin.
    fn estimate(&self, estimator: Estimator) -> (Vec<Vec<Complex<f64>>>, Vec<Vec<f64>>) {
        let (nf, outputs) = (self.g_ff.len(), self.g_yy.len());
        let (g_ff, g_yy, g_fy) = (&self.g_ff, &self.g_yy, &self.g_fy);
        let mut h = vec![Vec::with_capacity(nf); outputs];
        let mut coherence = vec![Vec::with_capacity(nf); outputs];
        for o in 0..outputs {
            for k in 0..nf {
                let value = match estimator {
                    Estimator::H1 => g_fy[o][k] / g_ff[k],
                    Estimator::H2 => Complex::new(g_yy[o][k], 0.0) / g_fy[o][k].conj(),
                };
                h[o].push(value);
                let denom = g_ff[k] * g_yy[o][k];
                coherence[o].push(if denom > 0.0 {
                    g_fy[o][k].norm_sqr() / denom
                } else {
                    0.0
                });
            }
        }
        (h, coherence)
    }
}

/// Estimate the transfer mobility of every response channel from `records`.
pub fn identify(records: &[Channels], s: &Settings) -> Result<Estimate, IdentifyError> {
    let dt = check_records(records, s)?;
    let outputs = records[0].responses.len();
    let mut warnings = Vec::new();
    // Eq. 3.6.1(7): δt ≤ 2.095/ω_max (no fewer than about three intervals per period).
    let omega_max = 2.0 * PI * s.band.1;
    if dt > 2.095 / omega_max {
        warnings.push(format!(
            "sampling interval {dt} s breaks eq. 3.6.1(7) for {} Hz: δt ≤ 2.095/ω_max = {:.6} s; results above {:.2} Hz are not reliable",
            s.band.1,
            2.095 / omega_max,
            2.095 / dt / (2.0 * PI)
        ));
    }
    let longest = records.iter().map(|r| r.force.len()).max().unwrap_or(0);
    let len = padded_length(longest, s.pad);
    let bins = band_bins(len, dt, s)?;
    let mut planner = FftPlanner::new();
    let mut transform = |x: &[f64]| -> Vec<Complex<f64>> {
        match s.method {
            Method::Fft => {
                let spec = fft_spectrum(x, dt, len, &mut planner);
                bins.iter().map(|&k| spec[k]).collect()
            }
            Method::Staircase => bins
                .iter()
                .map(|&k| staircase(x, dt, bin_omega(k, len, dt)))
                .collect(),
        }
    };
    let mut spectra = Spectra::new(bins.len(), outputs);
    let mut stepped = Vec::new();
    for r in records {
        stepped.push(spectra.add(r, s, dt, &mut transform, &mut warnings)?);
    }
    let (h, coherence) = spectra.estimate(s.estimator);
    let frequencies_hz: Vec<f64> = bins
        .iter()
        .map(|&k| bin_omega(k, len, dt) / (2.0 * PI))
        .collect();
    let low_force = low_force_bins(&spectra.g_ff, s.min_force_fraction);
    if let Some(w) = low_force_warning(&frequencies_hz, &low_force, s.min_force_fraction) {
        warnings.push(w);
    }
    Ok(Estimate {
        frequencies_hz,
        h,
        coherence: (records.len() > 1).then_some(coherence),
        low_force,
        stepped,
        warnings,
    })
}

/// Bins whose force amplitude √G_ff is below `fraction` of its largest in the band.
fn low_force_bins(g_ff: &[f64], fraction: f64) -> Vec<bool> {
    let peak = g_ff.iter().fold(0.0f64, |m, &g| m.max(g)).sqrt();
    g_ff.iter().map(|&g| g.sqrt() < fraction * peak).collect()
}

/// The warning for flagged bins: how many, and the frequency ranges they form.
pub fn low_force_warning(f: &[f64], low: &[bool], fraction: f64) -> Option<String> {
    let count = low.iter().filter(|&&l| l).count();
    if count == 0 {
        return None;
    }
    let mut ranges = Vec::new();
    let mut i = 0;
    while i < low.len() {
        if low[i] {
            let start = i;
            while i + 1 < low.len() && low[i + 1] {
                i += 1;
            }
            ranges.push(if start == i {
                format!("{:.3} Hz", f[i])
            } else {
                format!("{:.3}–{:.3} Hz", f[start], f[i])
            });
        }
        i += 1;
    }
    let shown = ranges.len().min(5);
    let more = if ranges.len() > shown {
        format!(" and {} more ranges", ranges.len() - shown)
    } else {
        String::new()
    };
    Some(format!(
        "the force spectrum is below {fraction:e} of its peak (--min-force-fraction) at {count} of {} frequencies ({}{more}): the transfer mobility is not measured there; flagged `low_force` in frf.csv, left out of the plots and peaks",
        low.len(),
        ranges[..shown].join(", ")
    ))
}

pub use super::peak_damping::{identified_peaks, shallow_maxima, DampingMethod, IdentifiedPeak};
