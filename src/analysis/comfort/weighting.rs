//! ISO 2631-1:1997 frequency weightings (Annex A) as the standard defines them: the product of
//! analogue second-order sections, s = j2πf,
//!
//! * band-limiting high-pass  H_h = s² / (s² + ω₁s/Q₁ + ω₁²),
//! * band-limiting low-pass   H_l = ω₂² / (s² + ω₂s/Q₂ + ω₂²),
//! * acceleration–velocity transition  H_t = (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²),
//! * upward step  H_s = (1 + s/(Q₅ω₅) + s²/ω₅²) / (1 + s/(Q₆ω₆) + s²/ω₆²) · (ω₅/ω₆)²,
//!
//! with Q₁ = Q₂ = 1/√2 and the parameters of Table A.2. A weighting with no transition or step
//! omits those sections.
//!
//! Neighbours: uses nothing else in the crate; used by `optimise::evaluate`,
//! `study::optimisation`.

use nalgebra::Complex;
use std::f64::consts::{PI, SQRT_2};

/// Parameters of one weighting (ISO 2631-1 Table A.2), frequencies in Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightingParameters {
    /// f₁, high-pass corner.
    pub f1: f64,
    /// f₂, low-pass corner.
    pub f2: f64,
    /// (f₃, f₄, Q₄) of the acceleration–velocity transition.
    pub transition: Option<(f64, f64, f64)>,
    /// (f₅, Q₅, f₆, Q₆) of the upward step.
    pub step: Option<(f64, f64, f64, f64)>,
}

/// The weightings this tool uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// W_k: vertical (z) whole-body vibration, seated, standing or recumbent (comfort, health).
    Wk,
    /// W_d: horizontal (x, y) whole-body vibration.
    Wd,
}

impl Weighting {
    /// From its usual spelling (`wk`, `Wk`, `wd` …).
    pub fn parse(s: &str) -> Option<Weighting> {
        match s.to_ascii_lowercase().as_str() {
            "wk" => Some(Weighting::Wk),
            "wd" => Some(Weighting::Wd),
            _ => None,
        }
    }

    /// Name as the standard writes it.
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
        }
    }

    /// ISO 2631-1 Table A.2.
    pub fn parameters(self) -> WeightingParameters {
        match self {
            Weighting::Wk => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                transition: Some((12.5, 12.5, 0.63)),
                step: Some((2.37, 0.91, 3.35, 0.91)),
            },
            Weighting::Wd => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                transition: Some((2.0, 2.0, 0.63)),
                step: None,
            },
        }
    }

    /// W(j2πf), complex (magnitude and phase of the analogue filter).
    pub fn response(self, f: f64) -> Complex<f64> {
        self.parameters().response(f)
    }

    /// |W(f)|.
    pub fn magnitude(self, f: f64) -> f64 {
        self.response(f).norm()
    }
}

impl WeightingParameters {
    /// W(j2πf) of these sections.
    pub fn response(&self, f: f64) -> Complex<f64> {
        let w = |hz: f64| 2.0 * PI * hz;
        let s = Complex::new(0.0, w(f.abs()));
        let one = Complex::new(1.0, 0.0);
        let (w1, w2) = (w(self.f1), w(self.f2));
        // Polynomial forms, so f = 0 needs no division by s.
        let mut h = s * s / (s * s + s * (SQRT_2 * w1) + w1 * w1);
        h *= Complex::new(w2 * w2, 0.0) / (s * s + s * (SQRT_2 * w2) + w2 * w2);
        if let Some((f3, f4, q4)) = self.transition {
            let (w3, w4) = (w(f3), w(f4));
            h *= (one + s / w3) / (one + s / (q4 * w4) + s * s / (w4 * w4));
        }
        if let Some((f5, q5, f6, q6)) = self.step {
            let (w5, w6) = (w(f5), w(f6));
            h *= (one + s / (q5 * w5) + s * s / (w5 * w5))
                / (one + s / (q6 * w6) + s * s / (w6 * w6))
                * ((w5 / w6) * (w5 / w6));
        }
        if f < 0.0 {
            h.conj()
        } else {
            h
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weightings_vanish_at_dc_and_are_conjugate_symmetric() {
        for w in [Weighting::Wk, Weighting::Wd] {
            assert_eq!(w.magnitude(0.0), 0.0);
            let a = w.response(3.7);
            let b = w.response(-3.7);
            assert!((a - b.conj()).norm() < 1e-15);
        }
    }

    #[test]
    fn parses_names() {
        assert_eq!(Weighting::parse("Wk"), Some(Weighting::Wk));
        assert_eq!(Weighting::parse("wd"), Some(Weighting::Wd));
        assert_eq!(Weighting::parse("wb"), None);
    }
}
