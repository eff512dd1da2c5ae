//! The Monte Carlo check's batches (issue 11 item 5, speed): the pitch-plane problem
//! evaluated in a batch, one perturbed copy of the baseline reused sample after sample, gives
//! exactly what it gives sample by sample on fresh copies — on the shipped six-DOF study's
//! `[robust]`, whose factors touch mount stiffnesses and design-variable bounds.

use std::path::Path;

use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::robust::frf::UncertainFrf;
use shake::optimise::robust::{random_samples, UncertainProblem};
use shake::study::Study;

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
