//! Robust design (issue 11 item 5): the generic formulations on closed-form problems, the
//! Monte Carlo check, thread-count identity, and the shipped six-DOF study's `[robust]`.

use shake::optimise::multistart::{multistart, StartKind};
use shake::optimise::robust::{
    monte_carlo, Formulation, Robust, RobustValue, Scatter, UncertainParameter, UncertainProblem,
};
use shake::optimise::smooth::{Linearisation, SmoothProblem};
use shake::optimise::sqp::Slp;
use shake::optimise::OptimiseError;

/// One mass m·θ₂ on a spring k·θ₁, k = K_LO + u (K_HI − K_LO) the design: minimise the
/// natural frequency f = √(kθ₁/(mθ₂))/2π subject to the static deflection under its weight
/// δ = mθ₂g/(kθ₁) ≤ δ_max. The frequency is worst at (1 + p, 1 − q), the deflection at
/// (1 − p, 1 + q); the robust optimum is k* = m g (1 + q)/((1 − p) δ_max).
struct SpringMass;

const M: f64 = 2.0;
const G: f64 = 9.81;
const DELTA_MAX: f64 = 0.01;
const K_LO: f64 = 500.0;
const K_HI: f64 = 5000.0;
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
        vec![M * d.theta[1] * G / (d.k * d.theta[0]) / DELTA_MAX - 1.0]
    }
    fn linearise(&self, d: &Point) -> Result<Linearisation, OptimiseError> {
        let dk = K_HI - K_LO;
        let f = self.objective(d);
        let g = self.constraints(d)[0];
        Ok(Linearisation {
            objective: vec![(f, vec![f / (2.0 * d.k) * dk])],
            constraints: vec![vec![(g, vec![-(g + 1.0) / d.k * dk])]],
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
            scatter: Scatter::Uniform { half_width: Q },
        },
    ]
}

fn worst(v: &RobustValue) -> usize {
    match v {
        RobustValue::Worst { scenario, .. } => *scenario,
        RobustValue::Moments { .. } => panic!("not a worst case"),
    }
}

#[test]
fn the_worst_case_of_a_spring_mass_is_its_known_corner_for_each_function() {
    let robust = Robust::new(&SpringMass, parameters(), Formulation::WorstCase { k: 3.0 }).unwrap();
    let d = robust.evaluate_unit(&[0.4]).unwrap();
    // Four corners; both functions are monotone in θ, so the inner search adds nothing.
    assert_eq!(d.scenarios.len(), 4);
    assert_eq!(
        d.scenarios[worst(&d.objective)].theta,
        vec![1.0 + P, 1.0 - Q]
    );
    assert_eq!(
        d.scenarios[worst(&d.constraints[0])].theta,
        vec![1.0 - P, 1.0 + Q]
    );
    let k = K_LO + 0.4 * (K_HI - K_LO);
    let f = (k * (1.0 + P) / (M * (1.0 - Q))).sqrt() / (2.0 * std::f64::consts::PI);
    assert_eq!(robust.objective(&d), f);
}

#[test]
fn the_worst_case_optimum_of_a_spring_mass_is_the_closed_form() {
    let robust = Robust::new(&SpringMass, parameters(), Formulation::WorstCase { k: 3.0 }).unwrap();
    let slp = Slp {
        tolerance: 1e-9,
        max_iterations: 200,
    };
    let starts = vec![
        (StartKind::Study, vec![0.9]),
        (StartKind::AsBuilt, vec![0.1]),
    ];
    let ms = multistart(&robust, &slp, starts).unwrap();
    let best = &ms.best_outcome.best;
    let k = K_LO + best.u[0] * (K_HI - K_LO);
    let k_star = M * G * (1.0 + Q) / ((1.0 - P) * DELTA_MAX);
    assert!(
        (k / k_star - 1.0).abs() < 1e-6,
        "k = {k}, closed form {k_star}"
    );
    let nominal = M * G / DELTA_MAX;
    assert!(
        k > 1.2 * nominal,
        "the robust spring is stiffer than the nominal {nominal}"
    );
    // Monte Carlo at the robust optimum: every draw lies in the uniform box, so every draw
    // meets the deflection limit (up to the optimum's own tolerance).
    let mc = monte_carlo(&SpringMass, &best.u, &parameters(), 10_000, 7).unwrap();
    assert!(mc.constraints[0].1.max <= 1e-6, "{:?}", mc.constraints[0]);
    assert!(mc.objective.p95 <= robust.objective(best));
    assert!(mc.objective.p05 < mc.objective.mean && mc.objective.mean < mc.objective.p95);
}

/// f(u, θ) = a θ₁ + b θ₂ + u: linear in θ, so mean and σ are known exactly.
struct Linear;

const A: f64 = 2.0;
const B: f64 = -3.0;

impl UncertainProblem for Linear {
    type Design = (f64, Vec<f64>);
    fn dimension(&self) -> usize {
        1
    }
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<(f64, Vec<f64>), OptimiseError> {
        Ok((u[0], theta.to_vec()))
    }
    fn objective(&self, d: &(f64, Vec<f64>)) -> f64 {
        A * d.1[0] + B * d.1[1] + d.0
    }
    fn constraints(&self, d: &(f64, Vec<f64>)) -> Vec<f64> {
        vec![A * d.1[0] - 2.5]
    }
    fn linearise(&self, d: &(f64, Vec<f64>)) -> Result<Linearisation, OptimiseError> {
        Ok(Linearisation {
            objective: vec![(self.objective(d), vec![1.0])],
            constraints: vec![vec![(self.constraints(d)[0], vec![0.0])]],
        })
    }
}

fn linear_parameters() -> Vec<UncertainParameter> {
    vec![
        UncertainParameter {
            name: "normal".into(),
            nominal: 1.0,
            scatter: Scatter::Normal { sigma: 0.1 },
        },
        UncertainParameter {
            name: "uniform".into(),
            nominal: 2.0,
            scatter: Scatter::Uniform { half_width: 0.3 },
        },
    ]
}

#[test]
fn mean_plus_k_sigma_of_a_linear_function_matches_its_analytic_moments() {
    let (k, reliability) = (2.0, 0.99);
    let f = Formulation::MeanPlusKSigma {
        k,
        reliability,
        samples: 1024,
        seed: 11,
    };
    let robust = Robust::new(&Linear, linear_parameters(), f).unwrap();
    let d = robust.evaluate_unit(&[0.25]).unwrap();
    let mean = A * 1.0 + B * 2.0 + 0.25;
    let sigma = ((A * 0.1).powi(2) + (B * 0.3).powi(2) / 3.0).sqrt();
    let RobustValue::Moments {
        value,
        mean: m,
        sigma: s,
    } = d.objective
    else {
        panic!("not moments")
    };
    // Latin-hypercube sampling of a linear function: the mean to 1e-3 σ, σ to 1 %.
    assert!((m - mean).abs() < 1e-3 * sigma, "mean {m} vs {mean}");
    assert!((s / sigma - 1.0).abs() < 0.01, "σ {s} vs {sigma}");
    assert!((value - (m + k * s)).abs() < 1e-12);
    // The constraint at mean + z_R σ with z_0.99 = 2.3263.
    let c = d.constraints[0].value();
    let exact = A - 2.5 + 2.326_347_874 * A * 0.1;
    assert!((c - exact).abs() < 0.01 * A * 0.1, "{c} vs {exact}");
    // The gradient of mean + kσ in u is the mean's (σ does not depend on u).
    let lin = robust.linearise(&d).unwrap();
    assert!((lin.objective[0].1[0] - 1.0).abs() < 1e-12);
    // Plain Monte Carlo of the same function: within its own sampling error (4 standard
    // errors of the mean, σ/√N).
    let mc = monte_carlo(&Linear, &[0.25], &linear_parameters(), 10_000, 3).unwrap();
    assert!((mc.objective.mean - mean).abs() < 4.0 * sigma / 100.0);
    // σ's standard error is about σ/√(2N) = 0.7 %: 4 of them.
    assert!(
        (mc.objective.sigma / sigma - 1.0).abs() < 0.03,
        "{}",
        mc.objective.sigma
    );
}

#[test]
fn robust_runs_are_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let f = Formulation::MeanPlusKSigma {
                    k: 1.0,
                    reliability: 0.95,
                    samples: 64,
                    seed: 5,
                };
                let robust = Robust::new(&SpringMass, parameters(), f).unwrap();
                let slp = Slp {
                    tolerance: 1e-8,
                    max_iterations: 100,
                };
                let ms = multistart(&robust, &slp, vec![(StartKind::Study, vec![0.8])]).unwrap();
                let u = ms.best_outcome.best.u.clone();
                let mc = monte_carlo(&SpringMass, &u, &parameters(), 2000, 9).unwrap();
                (u, robust.objective(&ms.best_outcome.best), mc)
            })
    };
    assert_eq!(run(1), run(2));
}
