//! Areas under a stroke characteristic (eqs 3.2.1(3)–(4): A_E = W_E, A_C = W_C). The thesis
//! uses Simpson's rule; Simpson's 1/3 rule needs an even number of equal intervals, so a table
//! with an odd number of equal intervals gets the 3/8 rule on its last three (as
//! `scipy.integrate.simpson` does), and unequal spacing falls back to the trapezoid rule.
//!
//! Neighbours: uses nothing else in the crate.

use std::fmt;

/// A quadrature rule used on a stretch of the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AreaRule {
    /// Composite Simpson 1/3 (even number of equal intervals).
    Simpson,
    /// Simpson 3/8 on three equal intervals.
    SimpsonThreeEighths,
    /// Trapezoid rule (unequal intervals, or a single one).
    Trapezoid,
}

impl fmt::Display for AreaRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AreaRule::Simpson => "Simpson 1/3",
            AreaRule::SimpsonThreeEighths => "Simpson 3/8",
            AreaRule::Trapezoid => "trapezoid",
        })
    }
}

/// The rules used over a velocity range, in order: (rule, from, to).
#[derive(Clone, Debug, PartialEq)]
pub struct RulesUsed(pub Vec<(AreaRule, f64, f64)>);

impl fmt::Display for RulesUsed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|(r, a, b)| format!("{r} on {a}–{b}"))
            .collect();
        f.write_str(&parts.join(", "))
    }
}

/// Relative tolerance for "equal" intervals: tables typed by hand have spacings like 0.1
/// that are not exact in binary.
const EQUAL_SPACING: f64 = 1e-9;

/// Area under (x, y) from `x[0]` to `x[last]` (x strictly increasing, at least two points), and
/// the rules used.
pub fn area_under(x: &[f64], y: &[f64]) -> (f64, RulesUsed) {
    let n = x.len() - 1;
    let h = x[1] - x[0];
    let mut uniform = 1;
    while uniform < n && ((x[uniform + 1] - x[uniform]) - h).abs() <= EQUAL_SPACING * h.abs() {
        uniform += 1;
    }
    let mut rules = Vec::new();
    let mut area = 0.0;
    let simpson_end = match uniform {
        1 => 0,
        m if m % 2 == 0 => m,
        m => m - 3,
    };
    if simpson_end >= 2 {
        let mut s = y[0] + y[simpson_end];
        for (i, yi) in y.iter().enumerate().take(simpson_end).skip(1) {
            s += if i % 2 == 1 { 4.0 * yi } else { 2.0 * yi };
        }
        area += h / 3.0 * s;
        rules.push((AreaRule::Simpson, x[0], x[simpson_end]));
    }
    let mut done = simpson_end;
    if uniform >= 3 && uniform % 2 == 1 {
        let j = simpson_end;
        area += 3.0 * h / 8.0 * (y[j] + 3.0 * y[j + 1] + 3.0 * y[j + 2] + y[j + 3]);
        rules.push((AreaRule::SimpsonThreeEighths, x[j], x[j + 3]));
        done = uniform;
    }
    if done < n {
        for i in done..n {
            area += 0.5 * (x[i + 1] - x[i]) * (y[i] + y[i + 1]);
        }
        rules.push((AreaRule::Trapezoid, x[done], x[n]));
    }
    (area, RulesUsed(rules))
}

/// The thesis's arithmetic of A.2.1 3.(i) and 4.(i): h/3·(y₀ + y_N + 4·Σ odd + 2·Σ even
/// interior ordinates), applied whatever the number of intervals. With an odd number of
/// intervals (the ten ordinates A.2.1 prints) this is not Simpson's rule; the reproduction
/// shows it beside [`area_under`].
pub fn simpson_as_printed(h: f64, ordinates: &[f64]) -> f64 {
    let n = ordinates.len() - 1;
    let mut s = ordinates[0] + ordinates[n];
    for (i, y) in ordinates.iter().enumerate().take(n).skip(1) {
        s += if i % 2 == 1 { 4.0 * y } else { 2.0 * y };
    }
    h / 3.0 * s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(x: f64) -> f64 {
        x * x * x - 2.0 * x + 1.0
    }

    #[test]
    fn simpson_rules_are_exact_for_cubics() {
        // ∫₀^L (x³ − 2x + 1) dx = L⁴/4 − L² + L.
        for n in [2usize, 3, 4, 5, 7, 8] {
            let x: Vec<f64> = (0..=n).map(|i| i as f64 * 0.5).collect();
            let y: Vec<f64> = x.iter().map(|&v| cubic(v)).collect();
            let l = x[n];
            let exact = l.powi(4) / 4.0 - l * l + l;
            let (a, rules) = area_under(&x, &y);
            assert!(
                (a - exact).abs() < 1e-12,
                "n = {n}: {a} vs {exact} ({rules})"
            );
            assert!(rules.0.iter().all(|r| r.0 != AreaRule::Trapezoid));
        }
    }

    #[test]
    fn uneven_tail_falls_back_to_trapezoid() {
        let x = [0.0, 1.0, 2.0, 2.5];
        let y = [0.0, 1.0, 2.0, 2.5];
        let (a, rules) = area_under(&x, &y);
        assert!((a - 2.5 * 2.5 / 2.0).abs() < 1e-12);
        assert_eq!(rules.to_string(), "Simpson 1/3 on 0–2, trapezoid on 2–2.5");
    }

    #[test]
    fn printed_weights_equal_simpson_for_an_even_count() {
        let y = [1.0, 3.0, 2.0, 5.0, 4.0];
        let x = [0.0, 2.0, 4.0, 6.0, 8.0];
        assert!((simpson_as_printed(2.0, &y) - area_under(&x, &y).0).abs() < 1e-12);
    }
}
