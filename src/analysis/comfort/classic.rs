//! The sinusoidal comfort criteria the thesis surveys (§1.3.1): Janeway's recommended limit,
//! Dieckmann's K value, Sperling's comfort index W_z and its averages. Each takes the
//! amplitude in the unit its author used (the thesis says which); none converts silently.
//!
//! Neighbours: uses nothing else in the crate.

/// Janeway's three segments, eq. 1.3.1(1): J = K·z·w^x with (K, x) = (1/6, 3) for 1–6 Hz,
/// (1, 2) for 6–20 Hz and (20, 1) for 20–60 Hz; z in inches, w in Hz. `None` outside 1–60 Hz,
/// where the thesis gives no segment.
fn janeway_constants(frequency_hz: f64) -> Option<(f64, i32)> {
    match frequency_hz {
        f if (1.0..6.0).contains(&f) => Some((1.0 / 6.0, 3)),
        f if (6.0..20.0).contains(&f) => Some((1.0, 2)),
        f if (20.0..=60.0).contains(&f) => Some((20.0, 1)),
        _ => None,
    }
}

/// Janeway's index J of eq. 1.3.1(1) for a vertical sinusoid of amplitude z (in) at w (Hz).
pub fn janeway_index(amplitude_in: f64, frequency_hz: f64) -> Option<f64> {
    janeway_constants(frequency_hz).map(|(k, x)| k * amplitude_in * frequency_hz.powi(x))
}

/// J at Janeway's recommended limit. The thesis gives only the constants K; Janeway's limits
/// (SAE Journal 1948: z·w³ = 2 for 1–6 Hz, z·w² = 1/3 for 6–20 Hz, z·w = 1/60 for 20–60 Hz,
/// z in inches) all give J = 1/3 with them.
pub const JANEWAY_LIMIT: f64 = 1.0 / 3.0;

/// Largest comfortable amplitude (in) at w by Janeway's limit (fig. 1.2's Janeway line).
pub fn janeway_limit_amplitude(frequency_hz: f64) -> Option<f64> {
    janeway_constants(frequency_hz).map(|(k, x)| JANEWAY_LIMIT / (k * frequency_hz.powi(x)))
}

/// Dieckmann's K, eqs 1.3.1(2)–(4), z in mm, w in Hz: z·w² below 5 Hz (constant
/// acceleration), 5·z·w from 5 to 40 Hz (constant velocity), 200·z above (constant
/// displacement). K = 30 is intolerable for road vehicles, K = 100 for off-road ones.
pub fn dieckmann_k(amplitude_mm: f64, frequency_hz: f64) -> f64 {
    let (z, w) = (amplitude_mm, frequency_hz);
    if w < 5.0 {
        z * w * w
    } else if w <= 40.0 {
        5.0 * z * w
    } else {
        200.0 * z
    }
}

/// Dieckmann's K intolerable for road vehicles (§1.3.1).
pub const DIECKMANN_INTOLERABLE_ROAD: f64 = 30.0;
/// Dieckmann's K intolerable for off-the-road vehicles (§1.3.1).
pub const DIECKMANN_INTOLERABLE_OFF_ROAD: f64 = 100.0;

/// Sperling's frequency factor F(w) for vertical vibration (1956; given only graphically in
/// the thesis's reference 6): 0.325·w² for 0.5–5.9 Hz, 400/w² for 5.9–20 Hz, 1 above 20 Hz
/// (Garg & Dukkipati, Dynamics of Railway Vehicle Systems, 1984). `None` below 0.5 Hz.
pub fn sperling_frequency_factor(frequency_hz: f64) -> Option<f64> {
    match frequency_hz {
        f if f < 0.5 || !f.is_finite() => None,
        f if f < 5.9 => Some(0.325 * f * f),
        f if f < 20.0 => Some(400.0 / (f * f)),
        _ => Some(1.0),
    }
}

/// Sperling's comfort index, eq. 1.3.1(6): W_z = 2.7·(z³·w⁵·F(w))^(1/10) — the transcript's
/// "2.7·10√" is a tenth root. z in **cm** (Sperling's unit, with which 2.7 = 0.896·(2π)^0.6
/// matches the acceleration form; the thesis's text says mm). W_z = 1 is good, 3.5 barely
/// satisfactory.
pub fn sperling_wz(amplitude_cm: f64, frequency_hz: f64) -> Option<f64> {
    sperling_frequency_factor(frequency_hz)
        .map(|f| 2.7 * (amplitude_cm.powi(3) * frequency_hz.powi(5) * f).powf(0.1))
}

/// Sperling's index from the acceleration amplitude b (cm/s²): W_z = 0.896·(b³·F(w)/w)^(1/10).
pub fn sperling_wz_from_acceleration(acceleration_cm_s2: f64, frequency_hz: f64) -> Option<f64> {
    sperling_frequency_factor(frequency_hz)
        .map(|f| 0.896 * (acceleration_cm_s2.powi(3) * f / frequency_hz).powf(0.1))
}

/// Sperling's averages, eqs 1.3.1(7) and (8): (Σ wᵢ·W_zᵢ¹⁰ / Σ wᵢ)^(1/10), the weights wᵢ
/// being the distances lᵢ travelled on each surface (7) or the counts nᵢ of each acceleration
/// level (8). `None` for no entries or a non-positive total weight.
pub fn sperling_average(indices_and_weights: &[(f64, f64)]) -> Option<f64> {
    let total: f64 = indices_and_weights.iter().map(|(_, w)| w).sum();
    if indices_and_weights.is_empty() || total.is_nan() || total <= 0.0 {
        return None;
    }
    let sum: f64 = indices_and_weights
        .iter()
        .map(|(wz, w)| w * wz.powi(10))
        .sum();
    Some((sum / total).powf(0.1))
}

/// Reiher and Meister's six zones of human response to vertical sinusoidal vibration
/// (§1.3.1 table). Their boundaries are curves of fig. 1.2, which the transcript does not
/// carry, so this gives the scale, not a classifier.
pub const REIHER_MEISTER_ZONES: [&str; 6] = [
    "imperceptible",
    "barely perceptible",
    "distinctly perceptible",
    "slightly disagreeable",
    "disagreeable",
    "unbearable",
];
