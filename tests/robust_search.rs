//! How the robust optimum is searched for (issue 11 item 5, speed): the worst case's
//! corners-only screening and full polish against the full formulation's own multi-start, on
//! a problem whose worst case lies inside the box; and the Monte Carlo check's batches — the
//! pitch-plane problem evaluated in a batch, one perturbed copy of the baseline reused sample
//! after sample, gives exactly what it gives sample by sample on fresh copies, on the shipped
//! six-DOF study's `[robust]` (factors on mount stiffnesses and design-variable bounds).

use std::path::Path;

use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::multistart::{multistart, StartKind};
use shake::optimise::robust::frf::UncertainFrf;
use shake::optimise::robust::search::robust_optimum;
use shake::optimise::robust::{
    random_samples, Formulation, Robust, Scatter, UncertainParameter, UncertainProblem,
};
use shake::optimise::smooth::{Linearisation, SmoothProblem};
use shake::optimise::sqp::Slp;
use shake::optimise::OptimiseError;
use shake::study::Study;

/// Minimise 1 + u subject to g = 0.5 − u + 0.1·(1 − ((θ − 1)/0.15)²) ≤ 0, θ uniform ±15 %:
/// g is largest at θ = 1, the box's centre, where g = 0.6 − u; every corner gives 0.5 − u.
/// The corners alone put the optimum at u = 0.5, the worst case at u = 0.6 (the inner
/// search's first step from a corner, half the box, lands on the centre exactly).
struct InteriorWorst;

impl UncertainProblem for InteriorWorst {
    type Design = (f64, f64);
    fn dimension(&self) -> usize {
        1
    }
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<(f64, f64), OptimiseError> {
        Ok((u[0], theta[0]))
    }
    fn objective(&self, d: &(f64, f64)) -> f64 {
        1.0 + d.0
    }
    fn constraints(&self, d: &(f64, f64)) -> Vec<f64> {
        vec![0.5 - d.0 + 0.1 * (1.0 - ((d.1 - 1.0) / 0.15).powi(2))]
    }
    fn linearise(&self, d: &(f64, f64)) -> Result<Linearisation, OptimiseError> {
        Ok(Linearisation {
            objective: vec![(self.objective(d), vec![1.0])],
            constraints: vec![vec![(self.constraints(d)[0], vec![-1.0])]],
        })
    }
}

#[test]
fn the_corners_only_screening_and_the_full_polish_find_the_interior_worst_case_optimum() {
    let parameters = vec![UncertainParameter {
        name: "theta".into(),
        nominal: 1.0,
        scatter: Scatter::Uniform { half_width: 0.15 },
    }];
    let robust = Robust::new(
        &InteriorWorst,
        parameters,
        Formulation::WorstCase { k: 3.0 },
    )
    .unwrap();
    let slp = Slp {
        tolerance: 1e-10,
        max_iterations: 100,
    };
    let starts = || {
        vec![
            (StartKind::Study, vec![0.9]),
            (StartKind::AsBuilt, vec![0.05]),
            (StartKind::SpaceFilling(0), vec![0.45]),
        ]
    };
    let search = robust_optimum(&robust, &slp, starts()).unwrap();
    let screened = &search.screening.best_outcome.best;
    assert!((screened.u[0] - 0.5).abs() < 1e-8, "{:?}", screened.u);
    let best = search.best();
    assert!((best.u[0] - 0.6).abs() < 1e-8, "{:?}", best.u);
    assert!(robust.constraints(best)[0] <= 1e-9);
    // The full formulation's own multi-start from every start: the same optimum.
    let full = multistart(&robust, &slp, starts()).unwrap();
    assert!((full.best_outcome.best.u[0] - best.u[0]).abs() < 1e-8);
    assert_eq!(
        search.polish.as_ref().unwrap().runs.len(),
        1,
        "one distinct end point"
    );
}

#[test]
fn a_batch_of_samples_is_exactly_the_samples_one_by_one() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml");
    let study = Study::load(&path).unwrap();
    let problem = study.optimisation.as_ref().unwrap();
    let settings = problem.robust.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
    let uncertain = UncertainFrf {
        space: ev.space.clone(),
        targets: settings
            .parameters
            .iter()
            .map(|p| p.target.clone())
            .collect(),
    };
    let thetas = random_samples(&settings.uncertain(), 6, 3);
    let u = vec![0.3, 0.6, 0.2, 0.8];
    let batch = uncertain.evaluate_batch(&u, &thetas).unwrap();
    assert_eq!(batch.len(), thetas.len());
    for (b, t) in batch.iter().zip(&thetas) {
        assert_eq!(*b, uncertain.evaluate(&u, t).unwrap(), "θ = {t:?}");
    }
    // The samples differ: a batch that ignored θ after its first would fail the above.
    assert_ne!(batch[0].evaluation.objective, batch[1].evaluation.objective);
}
