//! ISO 2631-1 weighted r.m.s. on an ISO 8608 road as the optimiser's objective (issue 5 item 4):
//! the road PSD's scaling laws hold exactly, the optimum is interior and both solvers find it,
//! and bad road input is located.

mod common;

use std::path::Path;

use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::{run, NoProgress};
use shake::study::optimisation::Algorithm;
use shake::study::Study;

const SHIPPED: &str = include_str!("../studies/quarter_car_road_comfort.toml");

fn objective_at(text: &str, rate: f64) -> f64 {
    let s = Study::from_str(Path::new("road.toml"), text).unwrap();
    let p = s.optimisation.as_ref().unwrap();
    Evaluator::new(DesignSpace::new(s.baseline(), p))
        .evaluate(&[rate])
        .unwrap()
        .objective
        .value
}

#[test]
fn class_and_speed_scale_as_the_psd_says() {
    // Gd(n0) quadruples per class: a_w doubles. One tyre, S(f) = Gd(n0)·n0²·v/f²: a_w ∝ √v.
    let c = objective_at(SHIPPED, 5.0);
    let d = objective_at(&SHIPPED.replace("class = \"C\"", "class = \"D\""), 5.0);
    let fast = objective_at(&SHIPPED.replace("speed_kmh = 60", "speed_kmh = 120"), 5.0);
    assert!((d / c - 2.0).abs() < 1e-12, "{d} / {c}");
    assert!((fast / c - 2f64.sqrt()).abs() < 1e-12, "{fast} / {c}");
    let mph = objective_at(
        &SHIPPED.replace("speed_kmh = 60", "speed_mph = 37.282271534"),
        5.0,
    );
    assert!((mph / c - 1.0).abs() < 1e-9);
}

#[test]
fn the_road_comfort_optimum_is_interior_and_solvers_agree() {
    let s = common::study("quarter_car_road_comfort.toml");
    let p = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), p));
    let sqp = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
    let nm = run(&ev, Algorithm::NelderMead, &mut NoProgress).unwrap();
    let x = sqp.best.x[0];
    assert!(x > 0.6 && x < 35.0, "optimum at a bound: {x}");
    assert!(
        (nm.best.objective.value - sqp.best.objective.value).abs()
            < 1e-4 * sqp.best.objective.value
    );
    for r in [0.5, 40.0] {
        assert!(ev.evaluate(&[r]).unwrap().objective.value > sqp.best.objective.value);
    }
}

#[test]
fn bad_road_input_is_located() {
    for (from, to, expect) in [
        (
            "class = \"C\"",
            "class = \"Z\"",
            "unknown ISO 8608 class `Z`",
        ),
        (
            "road = { class = \"C\", speed_kmh = 60, tyres = [\"tyre\"] }\n",
            "\n",
            "needs a `road",
        ),
        (
            "output = \"body_acceleration\"\nmeasure",
            "output = \"wheel_displacement\"\nmeasure",
            "not an acceleration",
        ),
        (
            "tyres = [\"tyre\"]",
            "tyres = [\"suspension\"]",
            "to ground",
        ),
        (
            "weighting = \"wk\"",
            "weighting = \"wz\"",
            "unknown weighting `wz`",
        ),
    ] {
        assert_eq!(SHIPPED.matches(from).count(), 1, "{from}");
        let err = Study::from_str(Path::new("road.toml"), &SHIPPED.replace(from, to))
            .unwrap_err()
            .to_string();
        assert!(err.contains(expect) && err.contains("road.toml:"), "{err}");
    }
}

/// Issue 12, class 2: without `band_hz` a weighted_rms measure took the objective's 10–20 Hz
/// default; it now takes ISO 2631-1's 0.5–80 Hz (W_k, W_d), and gives the same a_w as the
/// shipped study, which states that band.
#[test]
fn weighted_rms_defaults_to_the_standards_band() {
    let text = common::replaced_once(
        SHIPPED,
        "band_hz = [0.5, 80]          # ISO 2631-1's band for health and comfort\n",
        "",
    );
    let s = Study::from_str(Path::new("road.toml"), &text).unwrap();
    let band = s.optimisation.as_ref().unwrap().objective.measure.band_hz;
    assert_eq!(band, (0.5, 80.0));
    assert_eq!(objective_at(&text, 5.0), objective_at(SHIPPED, 5.0));
}
