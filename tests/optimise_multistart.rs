//! Reference problems for the generic solvers (issue 11 item 6): a one-variable problem with
//! an interior optimum in closed form; a two-basin problem where the study's start alone ends
//! in the poorer basin and the multi-start finds the better one; a constrained problem whose
//! Lagrange multiplier is known; the multi-start giving identical results on 1 and 2 threads;
//! `starts` < 1 rejected.

mod common;

use shake::optimise::front::{epsilon_front, hypervolume, knee, BiObjective};
use shake::optimise::kkt::{kkt, Bound};
use shake::optimise::multistart::{latin_hypercube, multistart, StartKind};
use shake::optimise::smooth::{Linearisation, SmoothProblem};
use shake::optimise::sqp::Slp;
use shake::optimise::{NoProgress, OptimiseError, Solver};

/// A function of the unit cube with its gradient.
type Smooth = fn(&[f64]) -> (f64, Vec<f64>);

/// An analytic problem on the unit cube: f(u), its gradient, and constraints g(u) ≤ 0.
struct Analytic {
    n: usize,
    f: Smooth,
    g: Vec<Smooth>,
}

impl SmoothProblem for Analytic {
    type Design = Vec<f64>;
    fn dimension(&self) -> usize {
        self.n
    }
    fn evaluate_unit(&self, u: &[f64]) -> Result<Vec<f64>, OptimiseError> {
        Ok(u.to_vec())
    }
    fn position(&self, d: &Vec<f64>) -> Vec<f64> {
        d.clone()
    }
    fn objective(&self, d: &Vec<f64>) -> f64 {
        (self.f)(d).0
    }
    fn constraints(&self, d: &Vec<f64>) -> Vec<f64> {
        self.g.iter().map(|g| g(d).0).collect()
    }
    fn linearise(&self, d: &Vec<f64>) -> Result<Linearisation, OptimiseError> {
        Ok(Linearisation {
            objective: vec![(self.f)(d)],
            constraints: self.g.iter().map(|g| vec![g(d)]).collect(),
        })
    }
}

const SLP: Slp = Slp {
    tolerance: 1e-8,
    max_iterations: 500,
};

/// x + 1/x with x = 0.2 + 4.8 u ∈ [0.2, 5]: the optimum is x = 1 (u = 1/6), f = 2.
fn reciprocal(u: &[f64]) -> (f64, Vec<f64>) {
    let x = 0.2 + 4.8 * u[0];
    (x + 1.0 / x, vec![(1.0 - 1.0 / (x * x)) * 4.8])
}

#[test]
fn one_variable_interior_optimum_matches_its_closed_form() {
    let p = Analytic {
        n: 1,
        f: reciprocal,
        g: Vec::new(),
    };
    let out = SLP.minimise(&p, &vec![0.9], &mut NoProgress).unwrap();
    assert!(out.converged(), "{}", out.termination);
    let x = 0.2 + 4.8 * out.best[0];
    assert!((x - 1.0).abs() < 1e-5, "x = {x}");
    assert!((p.objective(&out.best) - 2.0).abs() < 1e-8);
    let k = kkt(&p, &out.best)
        .unwrap()
        .expect("a multiplier LP solution");
    assert_eq!(k.bounds, vec![Bound::Free]);
    // The residual is |df/du| at the SLP's point: 4.8·(1 − 1/x²) ≈ 9.6·|x − 1| < 1e-4.
    assert!(k.residual < 1e-4, "{}", k.residual);
}

/// Two Gaussian wells: a shallow one at (0.2, 0.2), a deep one at (0.75, 0.8).
fn two_wells(u: &[f64]) -> (f64, Vec<f64>) {
    let well = |c: [f64; 2], depth: f64| {
        let (dx, dy) = (u[0] - c[0], u[1] - c[1]);
        let e = depth * (-(dx * dx + dy * dy) / 0.02).exp();
        (-e, [e * 2.0 * dx / 0.02, e * 2.0 * dy / 0.02])
    };
    let (a, ga) = well([0.2, 0.2], 1.0);
    let (b, gb) = well([0.75, 0.8], 1.5);
    (a + b, vec![ga[0] + gb[0], ga[1] + gb[1]])
}

#[test]
fn one_start_ends_in_the_poor_basin_and_the_multistart_finds_the_deep_one() {
    let p = Analytic {
        n: 2,
        f: two_wells,
        g: Vec::new(),
    };
    let alone = SLP.minimise(&p, &vec![0.1, 0.15], &mut NoProgress).unwrap();
    assert!(
        (p.objective(&alone.best) + 1.0).abs() < 1e-3,
        "{:?}",
        alone.best
    );
    let mut starts = vec![(StartKind::Study, vec![0.1, 0.15])];
    starts.extend(
        latin_hypercube(2, 15, 1968)
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(i), u)),
    );
    let ms = multistart(&p, &SLP, starts).unwrap();
    let best = &ms.best_outcome.best;
    assert!((p.objective(best) + 1.5).abs() < 1e-3, "{best:?}");
    assert!((best[0] - 0.75).abs() < 1e-3 && (best[1] - 0.8).abs() < 1e-3);
    assert!(ms.in_best_basin >= 1 && ms.in_best_basin < ms.runs.len());
    assert_ne!(ms.best, 0, "the study's start is not the best");
}

fn parabola(u: &[f64]) -> (f64, Vec<f64>) {
    ((u[0] - 1.0).powi(2), vec![2.0 * (u[0] - 1.0)])
}

/// g = x/0.5 − 1 ≤ 0, i.e. x ≤ 0.5.
fn half(u: &[f64]) -> (f64, Vec<f64>) {
    (u[0] / 0.5 - 1.0, vec![2.0])
}

#[test]
fn an_active_limit_has_the_multiplier_of_its_closed_form() {
    // min (x − 1)² s.t. x ≤ 0.5: x* = 0.5, df*/d(limit) = −2(x* − 1) = 1 per unit of x, i.e.
    // 0.5 per unit of the normalised g = x/0.5 − 1.
    let p = Analytic {
        n: 1,
        f: parabola,
        g: vec![half],
    };
    let out = SLP.minimise(&p, &vec![0.1], &mut NoProgress).unwrap();
    assert!((out.best[0] - 0.5).abs() < 1e-6, "{:?}", out.best);
    let k = kkt(&p, &out.best)
        .unwrap()
        .expect("a multiplier LP solution");
    assert!(
        (k.constraint_multipliers[0] - 0.5).abs() < 1e-6,
        "{:?}",
        k.constraint_multipliers
    );
    assert!(k.residual < 1e-6, "{}", k.residual);
}

#[test]
fn a_variable_on_its_bound_is_flagged_with_its_multiplier() {
    // min (u − 2)² on [0, 1]: the optimum is the upper bound, where f' = 2(u − 2) = −2, so the
    // bound's multiplier is 2 (objective per unit-cube length).
    fn beyond(u: &[f64]) -> (f64, Vec<f64>) {
        ((u[0] - 2.0).powi(2), vec![2.0 * (u[0] - 2.0)])
    }
    let p = Analytic {
        n: 1,
        f: beyond,
        g: Vec::new(),
    };
    let out = SLP.minimise(&p, &vec![0.3], &mut NoProgress).unwrap();
    let k = kkt(&p, &out.best)
        .unwrap()
        .expect("a multiplier LP solution");
    assert_eq!(k.bounds, vec![Bound::Upper]);
    assert!(
        (k.bound_multipliers[0] - 2.0).abs() < 1e-6,
        "{:?}",
        k.bound_multipliers
    );
}

#[test]
fn the_multistart_of_the_quarter_car_is_identical_on_one_and_two_threads() {
    let s = common::study("quarter_car_a3.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev =
        shake::optimise::Evaluator::new(shake::optimise::DesignSpace::new(s.baseline(), problem));
    let slp = Slp {
        tolerance: problem.method.tolerance,
        max_iterations: problem.method.max_iterations,
    };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let starts = latin_hypercube(ev.space.dimension(), 6, 3)
                .into_iter()
                .enumerate()
                .map(|(i, u)| (StartKind::SpaceFilling(i), u))
                .collect();
            let ms = multistart(&ev, &slp, starts).unwrap();
            let runs: Vec<(Vec<f64>, f64)> = ms
                .runs
                .iter()
                .map(|r| {
                    let o = r.outcome.as_ref().unwrap();
                    (o.best.x.clone(), o.best.objective.value)
                })
                .collect();
            (ms.best, runs)
        })
    };
    assert_eq!(on(1), on(2));
}

#[test]
fn fewer_than_one_start_is_rejected_at_its_line() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join("quarter_car_a3.toml");
    let src = std::fs::read_to_string(&path).unwrap();
    let bad = src.replace("[method]\n", "[method]\nstarts = 0\n");
    let e = shake::study::Study::from_str(&path, &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("method.starts") && e.contains("found 0"), "{e}");
    let line = bad.lines().position(|l| l == "starts = 0").unwrap() + 1;
    assert!(e.contains(&format!(":{line}:")), "{e}");
}

/// f1 = u1² + u2², f2 = (u1 − 1)² + u2²: the front is u2 = 0, f2 = (1 − √f1)².
struct Convex;

impl SmoothProblem for Convex {
    type Design = Vec<f64>;
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate_unit(&self, u: &[f64]) -> Result<Vec<f64>, OptimiseError> {
        Ok(u.to_vec())
    }
    fn position(&self, d: &Vec<f64>) -> Vec<f64> {
        d.clone()
    }
    fn objective(&self, d: &Vec<f64>) -> f64 {
        d[0] * d[0] + d[1] * d[1]
    }
    fn constraints(&self, _: &Vec<f64>) -> Vec<f64> {
        Vec::new()
    }
    fn linearise(&self, d: &Vec<f64>) -> Result<Linearisation, OptimiseError> {
        Ok(Linearisation {
            objective: vec![(self.objective(d), vec![2.0 * d[0], 2.0 * d[1]])],
            constraints: Vec::new(),
        })
    }
}

impl BiObjective for Convex {
    fn second(&self, d: &Vec<f64>) -> f64 {
        (d[0] - 1.0).powi(2) + d[1] * d[1]
    }
    fn linearise_second(&self, d: &Vec<f64>) -> Result<Vec<(f64, Vec<f64>)>, OptimiseError> {
        Ok(vec![(self.second(d), vec![2.0 * (d[0] - 1.0), 2.0 * d[1]])])
    }
}

#[test]
fn the_epsilon_front_of_a_convex_problem_is_its_analytic_front() {
    let p = Convex;
    let first = SLP
        .minimise(&p, &vec![0.4, 0.6], &mut NoProgress)
        .unwrap()
        .best;
    let front = epsilon_front(&p, &SLP, &first, &vec![0.9, 0.5], 25).unwrap();
    assert!(front.conflicting);
    assert_eq!(front.points.len(), 25);
    for q in &front.points {
        let exact = (1.0 - q.first.sqrt()).powi(2);
        assert!((q.second - exact).abs() < 1e-6, "{} {}", q.first, q.second);
    }
    // The analytic front at the same 25 ε values (f2 = ε, f1 = (1 − √ε)²), reference (1, 1).
    let analytic: Vec<(f64, f64)> = (0..25)
        .map(|i| {
            let eps = 1.0 - i as f64 / 24.0;
            ((1.0 - eps.sqrt()).powi(2), eps)
        })
        .collect();
    let computed: Vec<(f64, f64)> = front.points.iter().map(|q| (q.first, q.second)).collect();
    let (hv, hv_exact) = (
        hypervolume(&computed, (1.0, 1.0)),
        hypervolume(&analytic, (1.0, 1.0)),
    );
    assert!((hv - hv_exact).abs() < 1e-3, "{hv} vs {hv_exact}");
    assert!(knee(&computed).is_some());
}

#[test]
fn measures_that_do_not_conflict_give_one_point_and_say_so() {
    struct Same;
    impl SmoothProblem for Same {
        type Design = Vec<f64>;
        fn dimension(&self) -> usize {
            1
        }
        fn evaluate_unit(&self, u: &[f64]) -> Result<Vec<f64>, OptimiseError> {
            Ok(u.to_vec())
        }
        fn position(&self, d: &Vec<f64>) -> Vec<f64> {
            d.clone()
        }
        fn objective(&self, d: &Vec<f64>) -> f64 {
            (d[0] - 0.5).powi(2)
        }
        fn constraints(&self, _: &Vec<f64>) -> Vec<f64> {
            Vec::new()
        }
        fn linearise(&self, d: &Vec<f64>) -> Result<Linearisation, OptimiseError> {
            Ok(Linearisation {
                objective: vec![(self.objective(d), vec![2.0 * (d[0] - 0.5)])],
                constraints: Vec::new(),
            })
        }
    }
    impl BiObjective for Same {
        fn second(&self, d: &Vec<f64>) -> f64 {
            2.0 * (d[0] - 0.5).powi(2) + 1.0
        }
        fn linearise_second(&self, d: &Vec<f64>) -> Result<Vec<(f64, Vec<f64>)>, OptimiseError> {
            Ok(vec![(self.second(d), vec![4.0 * (d[0] - 0.5)])])
        }
    }
    let first = SLP
        .minimise(&Same, &vec![0.1], &mut NoProgress)
        .unwrap()
        .best;
    let front = epsilon_front(&Same, &SLP, &first, &vec![0.9], 25).unwrap();
    assert!(!front.conflicting);
    assert_eq!(front.points.len(), 1);
}
