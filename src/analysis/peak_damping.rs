//! Resonances read off an identified transfer mobility, each with a damping ratio only where
//! one is defined (issue 20 item 3).
//!
//! The half-power bandwidth ζ ≈ (f₂ − f₁)/(2 f_peak) (§3.6.3's reading of the curves) rests on
//! an isolated, lightly damped peak: both −3 dB points inside the band and ζ small enough that
//! the bandwidth is 2ζ f_n. On a heavily damped peak the −3 dB points run into the neighbouring
//! modes or past the band (a ζ = 0.357 mode read 1.14). So:
//!
//! 1. both −3 dB points in the band and a half-power ζ ≤ [`HALF_POWER_LIMIT`]: half power;
//! 2. otherwise a single-mode rational fit in the frequency domain over the bins around the
//!    peak where |H| ≥ |H|peak/√2 (and at least [`MIN_FIT_HALF_WIDTH`] bins either side):
//!    H(s) = (n₀ + n₁s + n₂s²)/(s² + b₁s + b₀), s = iω, linear in the unknowns after
//!    multiplying out (Levy), re-weighted by the last denominator (Sanathanan–Koerner) so the
//!    fit is least squares in H itself; ω_n = √b₀, ζ = b₁/(2√b₀). The numerator of order two
//!    holds a displacement, velocity or acceleration mobility and a constant residual of the
//!    other modes;
//! 3. the fit is refused — ζ "undefined", with the reason — when it has no complex pole pair
//!    (b₀ ≤ 0, b₁ ≤ 0 or ζ ≥ 1), its natural frequency lies outside the fitted bins, or it
//!    misses the data by more than [`MAX_FIT_RESIDUAL`] (relative r.m.s.): then one mode does
//!    not describe the peak.
//!
//! Every peak — an interior maximum of |H| with a 3 dB fall on at least one side — is
//! returned; none is dropped for want of a damping ratio. Maxima that stand less than 3 dB
//! above their surroundings on both sides are the estimate's ripple: [`shallow_maxima`]
//! counts them so a report can say how many it left out.
//!
//! Neighbours: uses nalgebra; used by `commands::identify` (through `analysis::identify`).

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

/// Largest half-power damping ratio trusted. On one isolated mode the half-power reading is
/// within 10 % of ζ up to here (ζ = 0.15 reads 0.157 on a displacement and 0.166 on an
/// acceleration mobility); past it the error grows fast (0.2 reads 0.218 and 0.241, 0.3 reads
/// 0.377 and 0.526), before any neighbouring mode widens the peak further.
pub const HALF_POWER_LIMIT: f64 = 0.15;
/// Fewest bins either side of the peak in a single-mode fit.
pub const MIN_FIT_HALF_WIDTH: usize = 3;
/// Largest relative r.m.s. misfit of an accepted single-mode fit.
pub const MAX_FIT_RESIDUAL: f64 = 0.05;
/// Sanathanan–Koerner re-weightings after Levy's first solve.
const REWEIGHTINGS: usize = 8;

/// How a peak's damping ratio was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingMethod {
    /// Half-power bandwidth.
    HalfPower,
    /// Single-mode rational fit.
    SingleModeFit,
    /// Neither applies: no damping ratio.
    Undefined,
}

impl DampingMethod {
    /// The name written in peaks.csv.
    pub fn name(self) -> &'static str {
        match self {
            DampingMethod::HalfPower => "half_power",
            DampingMethod::SingleModeFit => "single_mode_fit",
            DampingMethod::Undefined => "undefined",
        }
    }
}

/// A resonance read off an identified transfer mobility.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifiedPeak {
    /// Peak frequency, Hz (parabola through the three highest bins).
    pub frequency_hz: f64,
    /// |H| at the highest bin.
    pub magnitude: f64,
    /// How the damping ratio was found.
    pub method: DampingMethod,
    /// The damping ratio as measured (half power or fit), `None` when undefined.
    pub measured_damping_ratio: Option<f64>,
    /// The same with the exponential window's 1/(τ ωₙ) removed.
    pub damping_ratio: Option<f64>,
    /// The fit's natural frequency ω_n/2π, Hz (single-mode fit only).
    pub natural_frequency_hz: Option<f64>,
    /// Why the half-power reading was not used, or why the damping is undefined (empty for
    /// half power).
    pub note: String,
}

/// Every interior maximum of |H| at frequencies `f` (Hz) with its damping ratio (see the
/// module's doc), corrected for an exponential window of time constant `tau`.
pub fn identified_peaks(f: &[f64], h: &[Complex<f64>], tau: Option<f64>) -> Vec<IdentifiedPeak> {
    let m: Vec<f64> = h.iter().map(|c| c.norm()).collect();
    let mut out = Vec::new();
    for i in 1..m.len().saturating_sub(1) {
        if !is_peak(&m, i) {
            continue;
        }
        let fp = parabola_peak(f, &m, i);
        let (method, measured, fn_fit, note) = damping_at(f, h, &m, i, fp);
        let correction = |fn_hz: f64| tau.map_or(0.0, |t| 1.0 / (t * 2.0 * PI * fn_hz));
        let fn_hz = fn_fit.unwrap_or(fp);
        out.push(IdentifiedPeak {
            frequency_hz: fp,
            magnitude: m[i],
            method,
            measured_damping_ratio: measured,
            damping_ratio: measured.map(|z| z - correction(fn_hz)),
            natural_frequency_hz: fn_fit,
            note,
        });
    }
    out
}

/// Interior maxima of |H| that are not peaks (see [`is_peak`]): the ripple of an estimate.
pub fn shallow_maxima(h: &[Complex<f64>]) -> usize {
    let m: Vec<f64> = h.iter().map(|c| c.norm()).collect();
    (1..m.len().saturating_sub(1))
        .filter(|&i| is_local_maximum(&m, i) && !is_peak(&m, i))
        .count()
}

fn is_local_maximum(m: &[f64], i: usize) -> bool {
    m[i] > m[i - 1] && m[i] >= m[i + 1]
}

/// A peak is an interior maximum with a 3 dB fall on at least one side: |H| drops below
/// |H|peak/√2 before it rises above |H|peak again or the band ends. A maximum that stands
/// less than 3 dB above its surroundings on both sides is the estimate's ripple (or a plateau
/// of a mass line), not a resonance.
fn is_peak(m: &[f64], i: usize) -> bool {
    if !is_local_maximum(m, i) {
        return false;
    }
    let half = m[i] / 2f64.sqrt();
    let falls = |bins: &mut dyn Iterator<Item = usize>| {
        for j in bins {
            if m[j] > m[i] {
                return false;
            }
            if m[j] < half {
                return true;
            }
        }
        false
    };
    falls(&mut (0..i).rev()) || falls(&mut (i + 1..m.len()))
}

/// The peak's frequency: a parabola through bins i − 1, i, i + 1.
fn parabola_peak(f: &[f64], m: &[f64], i: usize) -> f64 {
    let (y0, y1, y2) = (m[i - 1], m[i], m[i + 1]);
    let denom = y0 - 2.0 * y1 + y2;
    let shift = if denom != 0.0 {
        0.5 * (y0 - y2) / denom
    } else {
        0.0
    };
    f[i] + shift * (f[i + 1] - f[i - 1]) / 2.0
}

type Damping = (DampingMethod, Option<f64>, Option<f64>, String);

/// The damping of the peak at bin `i` (frequency `fp`): half power where it holds, else the
/// single-mode fit, else undefined.
fn damping_at(f: &[f64], h: &[Complex<f64>], m: &[f64], i: usize, fp: f64) -> Damping {
    let half = m[i] / 2f64.sqrt();
    let below = half_power_crossing(f, m, i, half, (0..i).rev());
    let above = half_power_crossing(f, m, i, half, i + 1..m.len());
    let why = match (below, above) {
        (Ok(f1), Ok(f2)) => {
            let zeta = (f2 - f1) / (2.0 * fp);
            if zeta <= HALF_POWER_LIMIT {
                return (DampingMethod::HalfPower, Some(zeta), None, String::new());
            }
            format!(
                "half-power ζ {} > {HALF_POWER_LIMIT}: too heavily damped for the bandwidth",
                crate::report::table::sig(zeta, 3)
            )
        }
        (Err(e), _) | (_, Err(e)) => e,
    };
    let lo = (0..i)
        .rev()
        .take_while(|&j| m[j] >= half)
        .last()
        .unwrap_or(i);
    let hi = (i + 1..m.len())
        .take_while(|&j| m[j] >= half)
        .last()
        .unwrap_or(i);
    let lo = lo.min(i.saturating_sub(MIN_FIT_HALF_WIDTH));
    let hi = hi.max(i + MIN_FIT_HALF_WIDTH).min(m.len() - 1);
    match single_mode_fit(&f[lo..=hi], &h[lo..=hi]) {
        Ok((fn_hz, zeta)) => (
            DampingMethod::SingleModeFit,
            Some(zeta),
            Some(fn_hz),
            format!(
                "{why}; single-mode fit over {}–{} Hz",
                sig4(f[lo]),
                sig4(f[hi])
            ),
        ),
        Err(e) => (DampingMethod::Undefined, None, None, format!("{why}; {e}")),
    }
}

fn sig4(x: f64) -> String {
    crate::report::table::sig(x, 4)
}

/// Where |H| first falls below `half` walking from the peak `i` over `bins`, interpolated;
/// the reason when it does not (the band ends first, or a higher point comes first).
fn half_power_crossing(
    f: &[f64],
    m: &[f64],
    i: usize,
    half: f64,
    bins: impl Iterator<Item = usize>,
) -> Result<f64, String> {
    let side = |j: usize| if j > i { "upper" } else { "lower" };
    let mut last = i;
    for j in bins {
        last = j;
        let previous = if j > i { j - 1 } else { j + 1 };
        if m[j] > m[i] {
            return Err(format!(
                "a higher response at {} Hz comes before the {} −3 dB point",
                sig4(f[j]),
                side(j)
            ));
        }
        if m[j] < half {
            let t = (half - m[j]) / (m[previous] - m[j]);
            return Ok(f[j] + t * (f[previous] - f[j]));
        }
    }
    Err(format!(
        "the {} −3 dB point lies outside the band (|H| still above it at {} Hz)",
        if last >= i { "upper" } else { "lower" },
        sig4(f[last])
    ))
}

/// The single-mode rational fit of `h` at `f` (Hz): (natural frequency Hz, ζ), or why not.
pub fn single_mode_fit(f: &[f64], h: &[Complex<f64>]) -> Result<(f64, f64), String> {
    if f.len() < 3 || f.len() != h.len() {
        return Err("too few bins for a single-mode fit".into());
    }
    // Frequencies scaled by the window's centre for conditioning.
    let w0 = 2.0 * PI * f[f.len() / 2];
    let s: Vec<Complex<f64>> = f
        .iter()
        .map(|&x| Complex::new(0.0, 2.0 * PI * x / w0))
        .collect();
    let mut weight = vec![1.0; f.len()];
    let mut coefficients = None;
    for _ in 0..=REWEIGHTINGS {
        let Some(c) = levy_solve(&s, h, &weight) else {
            break;
        };
        for (k, sk) in s.iter().enumerate() {
            let d = sk * sk + sk * c[4] + c[3];
            weight[k] = 1.0 / d.norm().max(f64::MIN_POSITIVE);
        }
        coefficients = Some(c);
    }
    let c = coefficients.ok_or("the single-mode fit's equations are singular")?;
    let (b0, b1) = (c[3], c[4]);
    if !(b0 > 0.0 && b1 > 0.0 && b0.is_finite() && b1.is_finite()) {
        return Err("the single-mode fit has no complex pole pair (overdamped or several modes): ζ undefined".into());
    }
    let zeta = b1 / (2.0 * b0.sqrt());
    if zeta >= 1.0 {
        return Err(format!(
            "the single-mode fit is overdamped (ζ = {}): ζ undefined",
            crate::report::table::sig(zeta, 3)
        ));
    }
    let fn_hz = b0.sqrt() * w0 / (2.0 * PI);
    if fn_hz < f[0] || fn_hz > f[f.len() - 1] {
        return Err(format!(
            "the single-mode fit's natural frequency {} Hz lies outside the fitted {}–{} Hz: ζ undefined",
            sig4(fn_hz),
            sig4(f[0]),
            sig4(f[f.len() - 1])
        ));
    }
    let residual = relative_misfit(&s, h, &c);
    if residual > MAX_FIT_RESIDUAL {
        return Err(format!(
            "one mode misses the peak by {} % r.m.s. (more than {} %): ζ undefined",
            crate::report::table::sig(residual * 100.0, 2),
            MAX_FIT_RESIDUAL * 100.0
        ));
    }
    Ok((fn_hz, zeta))
}

/// Weighted least squares of n₀ + n₁s + n₂s² − b₀H − b₁sH = s²H (real and imaginary parts
/// as rows): [n₀, n₁, n₂, b₀, b₁].
fn levy_solve(s: &[Complex<f64>], h: &[Complex<f64>], weight: &[f64]) -> Option<DVector<f64>> {
    let rows = 2 * s.len();
    let mut a = DMatrix::<f64>::zeros(rows, 5);
    let mut b = DVector::<f64>::zeros(rows);
    for (k, (&sk, &hk)) in s.iter().zip(h).enumerate() {
        let w = weight[k];
        let terms = [Complex::new(1.0, 0.0), sk, sk * sk, -hk, -sk * hk];
        let rhs = sk * sk * hk;
        for (c, t) in terms.iter().enumerate() {
            a[(2 * k, c)] = w * t.re;
            a[(2 * k + 1, c)] = w * t.im;
        }
        b[2 * k] = w * rhs.re;
        b[2 * k + 1] = w * rhs.im;
    }
    let x = a.svd(true, true).solve(&b, 1e-12).ok()?;
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// ‖H − H_fit‖ / ‖H‖ over the fitted bins.
fn relative_misfit(s: &[Complex<f64>], h: &[Complex<f64>], c: &DVector<f64>) -> f64 {
    let (mut err, mut norm) = (0.0, 0.0);
    for (&sk, &hk) in s.iter().zip(h) {
        let fit = (sk * sk * c[2] + sk * c[1] + c[0]) / (sk * sk + sk * c[4] + c[3]);
        err += (hk - fit).norm_sqr();
        norm += hk.norm_sqr();
    }
    (err / norm.max(f64::MIN_POSITIVE)).sqrt()
}
