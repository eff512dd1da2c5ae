//! Shared scans: the objective, constraints and Pareto measures of one assembly equal each
//! measure computed alone on an engine with only its own probe.

use shake::optimise::evaluate::{measure_value, Evaluator};
use shake::optimise::problem::{ConstraintKind, Measure, MeasureKind};
use shake::optimise::DesignSpace;
use shake::study::Study;

#[test]
fn shared_scans_give_the_one_by_one_values() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join("hillman_minx_1968.toml");
    let study = Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let problem = study.optimisation.as_ref().expect("the main job");
    let pareto = problem.pareto.as_ref().expect("a Pareto section");
    let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
    for u in [[0.5; 4], [0.0, 1.0, 0.2, 0.9], [1.0, 0.3, 0.7, 0.0]] {
        let x = ev.space.to_physical(&u);
        let extra = [pareto.first.measure.clone(), pareto.second.measure.clone()];
        let (e, m) = ev.evaluate_with(&x, &extra).unwrap();
        // Each measure alone, on an engine with only its own probe.
        let a = ev.assemble(&x);
        assert_eq!(
            e.objective,
            measure_value(&a.engine, 0, &problem.objective.measure, 1.0).unwrap()
        );
        assert_eq!(m[0], ev.measure(&x, &pareto.first.measure).unwrap());
        assert_eq!(m[1], ev.measure(&x, &pareto.second.measure).unwrap());
        assert_eq!(e.constraints.len(), problem.constraints.len());
        let force = study.load.amplitude.abs();
        let mut probe = 1;
        for (i, (c, k)) in e.constraints.iter().zip(&problem.constraints).enumerate() {
            match &k.kind {
                ConstraintKind::Response {
                    factor, band_hz, ..
                } => {
                    let m = Measure {
                        output: 0,
                        kind: MeasureKind::Peak,
                        band_hz: *band_hz,
                        normalise_static: false,
                        weighting: shake::analysis::comfort::weighting::Weighting::Wk,
                        road: None,
                        load_case: 0,
                    };
                    let alone = measure_value(&a.engine, a.output_index(probe), &m, force * factor)
                        .unwrap();
                    assert_eq!(c.response.as_ref(), Some(&alone));
                    probe += 1;
                }
                _ => assert_eq!(Some(c), ev.scalar_constraint_at(&x, i).as_ref()),
            }
        }
    }
}
