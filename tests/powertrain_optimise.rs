//! The powertrain layout optimisation (issue 13 item 5): analytic sensitivities against central
//! differences, and the optimiser putting an elastic axis on the TRA for a roll mode about it.

use std::path::Path;

use nalgebra::Vector3;
use shake::analysis::powertrain::axes::angle_between_deg;
use shake::analysis::powertrain::{elastic_axes, torque_roll_axis};
use shake::model::spatial::Direction;
use shake::optimise::powertrain::{optimise_layout, Knob, LayoutProblem, LayoutVariable, ModeBand};
use shake::optimise::sqp::Slp;
use shake::optimise::SmoothProblem;
use shake::study::powertrain::PowertrainStudy;

fn shipped() -> PowertrainStudy {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_powertrain.toml");
    PowertrainStudy::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn var(name: &str, knob: Knob, mounts: &[(usize, f64)], low: f64, high: f64) -> LayoutVariable {
    LayoutVariable {
        name: name.into(),
        knob,
        mounts: mounts.to_vec(),
        low,
        high,
    }
}

/// Front pair linked (y mirrored), rear alone: 4 rates, 4 positions.
fn problem(s: &PowertrainStudy) -> LayoutProblem {
    let tra = torque_roll_axis(&s.system, &s.crankshaft_axis).unwrap();
    let front = [(0, 1.0), (1, 1.0)];
    let mirrored = [(0, 1.0), (1, -1.0)];
    LayoutProblem {
        base: s.system.clone(),
        variables: vec![
            var("front_w", Knob::Rate(2), &front, 500.0, 5000.0),
            var("front_v", Knob::Rate(1), &front, 150.0, 1500.0),
            var("rear_w", Knob::Rate(2), &[(2, 1.0)], 150.0, 1500.0),
            var("rear_v", Knob::Rate(1), &[(2, 1.0)], 100.0, 1000.0),
            var("front_y", Knob::Position(1), &mirrored, 6.0, 12.0),
            var("front_z", Knob::Position(2), &front, -8.0, 4.0),
            var("rear_z", Knob::Position(2), &[(2, 1.0)], -8.0, 6.0),
            var("rear_x", Knob::Position(0), &[(2, 1.0)], -26.0, -18.0),
        ],
        frame: tra.frame,
        targets: vec![Direction::Roll],
        bands: vec![ModeBand {
            direction: Direction::Z,
            low_hz: 6.0,
            high_hz: 11.0,
        }],
        ceiling_hz: Some(0.7 * s.idle_firing_hz()),
        sag: Some((
            Vector3::new(
                0.0,
                0.0,
                -s.system.bodies[0].mass * s.units.standard_gravity(),
            ),
            0.25,
        )),
        limits: Default::default(),
    }
}

#[test]
fn analytic_gradients_match_central_differences() {
    let s = shipped();
    let p = problem(&s);
    let u: Vec<f64> = (0..p.dimension()).map(|i| 0.3 + 0.05 * i as f64).collect();
    let d = p.evaluate_unit(&u).unwrap();
    let lin = p.linearise(&d).unwrap();
    let h = 1e-6;
    for j in 0..p.dimension() {
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[j] += h;
        dn[j] -= h;
        let (a, b) = (p.evaluate_unit(&up).unwrap(), p.evaluate_unit(&dn).unwrap());
        let fd_obj = (p.objective(&a) - p.objective(&b)) / (2.0 * h);
        let an = lin.objective[0].1[j];
        assert!(
            (an - fd_obj).abs() < 1e-5 * (1.0 + fd_obj.abs()),
            "objective ∂/∂u{j}: {an} vs {fd_obj}"
        );
        let (ca, cb) = (p.constraints(&a), p.constraints(&b));
        for (i, c) in lin.constraints.iter().enumerate() {
            // The constraint's value is its largest point: compare that point's gradient.
            let top = c
                .iter()
                .enumerate()
                .max_by(|x, y| x.1 .0.total_cmp(&y.1 .0))
                .unwrap()
                .0;
            let fd = (ca[i] - cb[i]) / (2.0 * h);
            let an = c[top].1[j];
            assert!(
                (an - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "constraint {i} ∂/∂u{j}: {an} vs {fd}"
            );
        }
    }
}

#[test]
fn the_optimiser_puts_an_elastic_axis_on_the_tra_and_the_roll_mode_about_it() {
    let s = shipped();
    let p = problem(&s);
    let out = optimise_layout(
        &p,
        16,
        &Slp {
            tolerance: 1e-6,
            max_iterations: 200,
        },
    )
    .unwrap();
    let roll = |d: &shake::optimise::powertrain::LayoutDesign| {
        d.ked[d.mode_of(Direction::Roll)][Direction::Roll.index()]
    };
    assert!(p.feasible(&out.best), "{:?}", p.constraints(&out.best));
    assert!(
        roll(&out.best) >= 0.95,
        "roll KED about the TRA {}",
        roll(&out.best)
    );
    assert!(roll(&out.best) >= roll(&out.as_built));
    let tra = torque_roll_axis(&out.best.system, &s.crankshaft_axis).unwrap();
    let angle = |sys: &shake::model::spatial::SpatialSystem| {
        let e = elastic_axes(sys, &sys.assemble()).unwrap();
        e.axes
            .iter()
            .map(|a| angle_between_deg(&a.direction, &tra.direction))
            .fold(90.0, f64::min)
    };
    eprintln!(
        "roll KED {} → {}, angle {} → {}",
        roll(&out.as_built),
        roll(&out.best),
        angle(&out.as_built.system),
        angle(&out.best.system)
    );
    assert!(angle(&out.best.system) < angle(&out.as_built.system));
}
