//! The robust optimum's Lagrange multipliers (issue 11 items 2 and 5): clarabel's duals of
//! the robust SLP's subproblem, checked against a finite difference of the robust optimum's
//! objective with respect to the binding limit, in both formulations; an inactive robust
//! constraint's multiplier is zero.

use shake::optimise::kkt::{kkt, Bound};
use shake::optimise::multistart::{multistart, StartKind};
use shake::optimise::robust::{Formulation, Robust, Scatter, UncertainParameter, UncertainProblem};
use shake::optimise::smooth::{Linearisation, SmoothProblem};
use shake::optimise::sqp::Slp;
use shake::optimise::OptimiseError;

/// One mass m·θ₂ on a spring k·θ₁, k = K_LO + u (K_HI − K_LO) the design: minimise the
/// natural frequency f = √(kθ₁/(mθ₂))/2π subject to the static deflection under its weight
/// mθ₂g/(kθ₁) ≤ δ_max (binds: a softer spring is always better) and the spring's rate
/// kθ₁ ≤ K_CAP (inactive at the optimum, k ≈ 2 400 N/m). The worst case's optimum is
/// k* = m g (1 + q)/((1 − p) δ_max), so f* ∝ δ_max^(−1/2) and the multiplier per unit of
/// δ_max is −df*/dδ_max = f*/(2 δ_max).
struct SpringMass {
    deflection_limit: f64,
}

const M: f64 = 2.0;
const G: f64 = 9.81;
const DELTA_MAX: f64 = 0.01;
const K_LO: f64 = 500.0;
const K_HI: f64 = 5000.0;
const K_CAP: f64 = 10_000.0;
const P: f64 = 0.15;
const Q: f64 = 0.05;

#[derive(Clone, Debug, PartialEq)]
struct Point {
    k: f64,
    theta: Vec<f64>,
}

impl UncertainProblem for SpringMass {
    type Design = Point;
    fn dimension(&self) -> usize {
        1
    }
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<Point, OptimiseError> {
        Ok(Point {
            k: K_LO + u[0].clamp(0.0, 1.0) * (K_HI - K_LO),
            theta: theta.to_vec(),
        })
    }
    fn objective(&self, d: &Point) -> f64 {
        (d.k * d.theta[0] / (M * d.theta[1])).sqrt() / (2.0 * std::f64::consts::PI)
    }
    fn constraints(&self, d: &Point) -> Vec<f64> {
        vec![
            M * d.theta[1] * G / (d.k * d.theta[0]) / self.deflection_limit - 1.0,
            d.k * d.theta[0] / K_CAP - 1.0,
        ]
    }
    fn linearise(&self, d: &Point) -> Result<Linearisation, OptimiseError> {
        let dk = K_HI - K_LO;
        let f = self.objective(d);
        let g = self.constraints(d);
        Ok(Linearisation {
            objective: vec![(f, vec![f / (2.0 * d.k) * dk])],
            constraints: vec![
                vec![(g[0], vec![-(g[0] + 1.0) / d.k * dk])],
                vec![(g[1], vec![d.theta[0] / K_CAP * dk])],
            ],
        })
    }
}

fn parameters() -> Vec<UncertainParameter> {
    vec![
        UncertainParameter {
            name: "spring".into(),
            nominal: 1.0,
            scatter: Scatter::Uniform { half_width: P },
        },
        UncertainParameter {
            name: "mass".into(),
            nominal: 1.0,
            scatter: Scatter::Normal { sigma: Q / 3.0 },
        },
    ]
}

/// The robust optimum's objective and its multipliers per unit of each constraint's limit
/// (the deflection's in objective units per metre), and the optimum's bound state.
fn robust_optimum(formulation: &Formulation, deflection_limit: f64) -> (f64, Vec<f64>, Bound) {
    let problem = SpringMass { deflection_limit };
    let robust = Robust::new(&problem, parameters(), formulation.clone()).unwrap();
    let slp = Slp {
        tolerance: 1e-12,
        max_iterations: 200,
    };
    let starts = vec![
        (StartKind::Study, vec![0.9]),
        (StartKind::AsBuilt, vec![0.1]),
    ];
    let ms = multistart(&robust, &slp, starts).unwrap();
    let best = &ms.best_outcome.best;
    assert!(
        robust.constraints(best).iter().all(|&g| g <= 1e-9),
        "the robust optimum is feasible: {:?}",
        robust.constraints(best)
    );
    let k = kkt(&robust, best)
        .unwrap()
        .expect("a multiplier LP solution");
    // g = δ/δ_max − 1 at every scenario: a unit of δ_max moves the robust g by 1/δ_max.
    let per_limit = vec![
        k.constraint_multipliers[0] / deflection_limit,
        k.constraint_multipliers[1] / K_CAP,
    ];
    (robust.objective(best), per_limit, k.bounds[0])
}

/// (f(δ_max + h) − f(δ_max))/h against −λ. f* ∝ δ_max^(−1/2) in both formulations (every
/// scenario's deflection is k-proportional, so the binding robust value scales as 1/k), so
/// the forward difference's truncation error is |f''|h/2 = (3h/(4 δ_max))·|f'|: the
/// tolerance is twice that, relative.
fn assert_multiplier_is_the_limit_derivative(formulation: Formulation) {
    let (f0, lambda, bound) = robust_optimum(&formulation, DELTA_MAX);
    assert_eq!(bound, Bound::Free, "the optimum is interior in k");
    let h = 1e-4 * DELTA_MAX;
    let (f1, _, _) = robust_optimum(&formulation, DELTA_MAX + h);
    let slope = (f1 - f0) / h;
    let tolerance = 2.0 * 0.75 * h / DELTA_MAX;
    assert!(
        lambda[0] > 0.0 && (slope + lambda[0]).abs() <= tolerance * lambda[0],
        "{formulation:?}: multiplier {} per m, finite difference {slope} (tolerance {tolerance} relative)",
        lambda[0]
    );
    // The closed form of the objective's slope: f*/(2 δ_max).
    let closed = f0 / (2.0 * DELTA_MAX);
    assert!(
        (lambda[0] / closed - 1.0).abs() < 1e-6,
        "{formulation:?}: multiplier {} against f*/(2 δ_max) = {closed}",
        lambda[0]
    );
    // The rate cap is far from binding (kθ₁ ≈ 0.28 K_CAP): no multiplier.
    assert!(
        lambda[1].abs() <= 1e-9 * lambda[0],
        "{formulation:?}: inactive constraint's multiplier {}",
        lambda[1]
    );
}

#[test]
fn the_worst_case_multiplier_is_the_robust_optimum_s_slope_in_its_limit() {
    assert_multiplier_is_the_limit_derivative(Formulation::WorstCase { k: 3.0 });
}

#[test]
fn the_mean_plus_k_sigma_multiplier_is_the_robust_optimum_s_slope_in_its_limit() {
    assert_multiplier_is_the_limit_derivative(Formulation::MeanPlusKSigma {
        k: 3.0,
        reliability: 0.99,
        samples: 64,
        seed: 5,
    });
}
