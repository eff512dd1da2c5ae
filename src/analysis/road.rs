//! ISO 8608 random road profiles, generated as a sum of sinusoids with random phases.
//!
//! Convention (ISO 8608:2016, displacement PSD, one-sided): Gd(n) = Gd(n0)·(n/n0)^−2 with
//! spatial frequency n in cycles/m, n0 = 0.1 cycles/m, and Gd(n0) the geometric mean of the
//! class: 16·10⁻⁶ m³ for class A, four times more for each class after it (B 64, C 256,
//! D 1024, E 4096, F 16 384, G 65 536, H 262 144 ·10⁻⁶ m³).
//!
//! The band 0.011–2.83 cycles/m (ISO 8608's tabulated octave bands, wavelengths 0.35–90 m) is
//! split into [`BANDS`] log-spaced bins; bin i of width Δnᵢ at its geometric centre nᵢ
//! contributes √(2 Gd(nᵢ) Δnᵢ)·cos(2π nᵢ x + φᵢ) with φᵢ uniform on [0, 2π), so the profile's
//! variance is Σ Gd(nᵢ) Δnᵢ ≈ ∫ Gd dn and its spectrum follows the class line. Phases come
//! from SplitMix64 (Steele, Lea & Flood 2014), kept in-house: a 10-line generator whose
//! sequence never changes under us, so a seed names the same road in every version.
//!
//! Neighbours: uses nothing else in the crate; used by `analysis::transient`,
//! `commands::simulate`, `study::optimisation`, `study::simulation`.

use std::f64::consts::PI;

/// Lower edge of the generated band, cycles/m.
pub const N_LOW: f64 = 0.011;
/// Upper edge of the generated band, cycles/m.
pub const N_HIGH: f64 = 2.83;
/// Reference spatial frequency n0, cycles/m.
pub const N0: f64 = 0.1;
/// Number of sinusoids.
pub const BANDS: usize = 400;
/// Class letters in order.
pub const CLASSES: [char; 8] = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'];

/// Gd(n0) of class index `class` (0 = A), m³.
pub fn class_gd_n0(class: usize) -> f64 {
    16e-6 * 4f64.powi(class as i32)
}

/// SplitMix64: a seeded stream of uniform numbers on [0, 1).
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Next uniform number on [0, 1) (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Next standard normal number (Box–Muller).
    pub fn next_normal(&mut self) -> f64 {
        let u1 = 1.0 - self.next_f64();
        let u2 = self.next_f64();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// A generated profile: height h(x) = Σ aᵢ cos(2π nᵢ x + φᵢ), in metres against metres.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomRoad {
    /// Spatial frequencies nᵢ, cycles/m.
    pub frequency: Vec<f64>,
    /// Amplitudes aᵢ, m.
    pub amplitude: Vec<f64>,
    /// Phases φᵢ, rad.
    pub phase: Vec<f64>,
}

impl RandomRoad {
    /// The ISO 8608 road of class index `class` (0 = A … 7 = H) from `seed`.
    pub fn iso8608(class: usize, seed: u64) -> Self {
        let gd0 = class_gd_n0(class);
        let mut rng = SplitMix64::new(seed);
        let ratio = (N_HIGH / N_LOW).ln();
        let edge = |i: usize| N_LOW * (ratio * i as f64 / BANDS as f64).exp();
        let mut road = RandomRoad {
            frequency: Vec::with_capacity(BANDS),
            amplitude: Vec::with_capacity(BANDS),
            phase: Vec::with_capacity(BANDS),
        };
        for i in 0..BANDS {
            let (lo, hi) = (edge(i), edge(i + 1));
            let n = (lo * hi).sqrt();
            let gd = gd0 * (n / N0).powi(-2);
            road.frequency.push(n);
            road.amplitude.push((2.0 * gd * (hi - lo)).sqrt());
            road.phase.push(2.0 * PI * rng.next_f64());
        }
        road
    }

    /// Height (m) and slope dh/dx at distance `x` (m).
    pub fn at(&self, x: f64) -> (f64, f64) {
        let mut h = 0.0;
        let mut slope = 0.0;
        for ((&n, &a), &p) in self.frequency.iter().zip(&self.amplitude).zip(&self.phase) {
            let arg = 2.0 * PI * n * x + p;
            let (s, c) = arg.sin_cos();
            h += a * c;
            slope -= a * 2.0 * PI * n * s;
        }
        (h, slope)
    }

    /// The profile's variance Σ aᵢ²/2, m².
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| a * a / 2.0).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_scale_the_psd() {
        // Class C is 16 times the PSD of class A: 4 times the r.m.s.
        let a = RandomRoad::iso8608(0, 1).variance().sqrt();
        let c = RandomRoad::iso8608(2, 1).variance().sqrt();
        assert!((c / a - 4.0).abs() < 1e-9);
    }

    #[test]
    fn sampled_profile_has_the_expected_variance() {
        // Over 10 km the sample variance converges on Σ a²/2 whatever the phases.
        let road = RandomRoad::iso8608(3, 42);
        let n = 200_000;
        let xs = (0..n).map(|i| i as f64 * 0.05);
        let mean_sq: f64 = xs.map(|x| road.at(x).0.powi(2)).sum::<f64>() / n as f64;
        let rel = mean_sq / road.variance() - 1.0;
        assert!(rel.abs() < 0.1, "{rel}");
    }

    #[test]
    fn same_seed_same_road() {
        assert_eq!(RandomRoad::iso8608(2, 5), RandomRoad::iso8608(2, 5));
        assert_ne!(RandomRoad::iso8608(2, 5), RandomRoad::iso8608(2, 6));
    }
}
