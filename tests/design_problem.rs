//! The honest constraints of issue 10 (item 4) and the main study's design problem (item 5):
//! the band r.m.s. against its closed form on one mass, its analytic gradient against finite
//! differences, relative limits (ratio and dB) resolved exactly against the as-built design,
//! exactly one limit key, and the README's main job (the shake study) feasible, better than
//! as built, with its noise limit binding.

use std::path::{Path, PathBuf};

use shake::commands::mounts_run::{run_mounts, Stage};
use shake::optimise::evaluate::Evaluator;
use shake::optimise::sensitivity::gradients;
use shake::optimise::Progress;
use shake::study::optimisation::{ConstraintKind, LimitBasis};
use shake::study::Study;

/// One undamped mass on a spring (m = 1 lbf·s²/in, k = 10 000 lbf/in: f_n = 15.92 Hz), a unit
/// force on it; its displacement's r.m.s. over 2–10 Hz bounded by `LIMIT`.
const ONE_MASS: &str = r#"
[study]
name = "One mass on a spring"
units = "imperial"

[[bodies]]
name = "mass"
kind = "point"
mass = 1

[[connectors]]
name = "spring"
from = "mass"
to = "ground"
stiffness = 10000

[excitation]
force = 1
body = "mass"

[[outputs]]
name = "z"
body = "mass"
quantity = "displacement"

[[variables]]
name = "stiffness"
target = "path"
path = "connectors.spring.stiffness"
lower = 5000
upper = 20000

[objective]
output = "z"
band_hz = [2, 10]

[[constraints]]
name = "z_rms"
kind = "output"
output = "z"
band_hz = [2, 10]
measure = "rms"
LIMIT
"#;

fn path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("one_mass.toml")
}

fn one_mass(limit: &str) -> Study {
    Study::from_str(&path(), &ONE_MASS.replace("LIMIT", limit)).unwrap_or_else(|e| panic!("{e}"))
}

fn refused(limit: &str) -> String {
    match Study::from_str(&path(), &ONE_MASS.replace("LIMIT", limit)) {
        Ok(_) => panic!("accepted: {limit}"),
        Err(e) => e.to_string(),
    }
}

/// √(∫ |H|² df / (f2 − f1)) for |H| = 1/(k − m(2πf)²) below resonance: with x = f/f_n,
/// ∫ dx/(1 − x²)² = x/(2(1 − x²)) + ¼ ln((1 + x)/(1 − x)).
fn closed_form_rms(k: f64, m: f64, f1: f64, f2: f64) -> f64 {
    let fn_ = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    let anti = |f: f64| {
        let x = f / fn_;
        x / (2.0 * (1.0 - x * x)) + 0.25 * ((1.0 + x) / (1.0 - x)).ln()
    };
    (fn_ * (anti(f2) - anti(f1)) / (k * k) / (f2 - f1)).sqrt()
}

fn evaluator(s: &Study) -> Evaluator<'_> {
    Evaluator::new(s.design_space().expect("an optimisation"))
}

#[test]
fn band_rms_of_one_mass_is_its_closed_form() {
    let s = one_mass("limit = 1");
    let ev = evaluator(&s);
    for k in [6000.0, 10000.0, 18000.0] {
        let e = ev.evaluate(&[k]).unwrap();
        let exact = closed_form_rms(k, 1.0, 2.0, 10.0);
        let rms = e.constraints[0].value;
        assert!(
            (rms / exact - 1.0).abs() < 1e-9,
            "k = {k}: rms {rms}, closed form {exact}"
        );
    }
}

#[test]
fn band_rms_gradient_matches_finite_differences() {
    let s = one_mass("limit = 1e-4");
    let ev = evaluator(&s);
    let x = [9000.0];
    let e = ev.evaluate(&x).unwrap();
    let g = gradients(&ev, &e).unwrap();
    assert_eq!(g.constraints[0].len(), 1, "one linearisation of an r.m.s.");
    let u = ev.space.to_unit(&x);
    let h = 1e-6;
    let at = |du: f64| {
        ev.evaluate(&ev.space.to_physical(&[u[0] + du]))
            .unwrap()
            .constraints[0]
            .normalised
    };
    let fd = (at(h) - at(-h)) / (2.0 * h);
    let an = g.constraints[0][0][0];
    assert!(
        (an / fd - 1.0).abs() < 1e-5,
        "analytic {an}, finite difference {fd}"
    );
}

#[test]
fn a_relative_limit_is_the_ratio_times_the_as_built_value() {
    let s = one_mass("limit_relative_to_as_built = 0.8");
    let ev = evaluator(&s);
    let as_built = ev.evaluate(&ev.space.as_built()).unwrap().constraints[0].value;
    let problem = s.optimisation.as_ref().unwrap();
    let ConstraintKind::Response { limit, basis, .. } = &problem.constraints[0].kind else {
        panic!("a response constraint")
    };
    assert_eq!(*limit, 0.8 * as_built);
    assert_eq!(
        *basis,
        LimitBasis::RelativeToAsBuilt {
            ratio: 0.8,
            db: None,
            as_built_value: as_built
        }
    );
    // As built the constraint sits 20 % over a limit of 0.8 × itself.
    let e = ev.evaluate(&ev.space.as_built()).unwrap();
    assert!((e.constraints[0].normalised - 0.25).abs() < 1e-12);
}

#[test]
fn a_db_limit_is_an_amplitude_ratio_on_the_as_built_value() {
    let s = one_mass("limit_relative_to_as_built_db = -6");
    let ev = evaluator(&s);
    let as_built = ev.evaluate(&ev.space.as_built()).unwrap().constraints[0].value;
    let ConstraintKind::Response { limit, basis, .. } =
        &s.optimisation.as_ref().unwrap().constraints[0].kind
    else {
        panic!("a response constraint")
    };
    let ratio = 10f64.powf(-6.0 / 20.0);
    assert!((limit / (ratio * as_built) - 1.0).abs() < 1e-15, "{limit}");
    assert!(matches!(basis, LimitBasis::RelativeToAsBuilt { db: Some(d), .. } if *d == -6.0));
}

#[test]
fn exactly_one_limit_key_is_required() {
    let both = refused("limit = 1\nlimit_relative_to_as_built = 1.0");
    for want in [
        "one_mass.toml",
        "constraints.z_rms.limit_relative_to_as_built",
        "exactly one",
        "found `limit` and `limit_relative_to_as_built`",
    ] {
        assert!(both.contains(want), "missing `{want}` in: {both}");
    }
    let text = ONE_MASS.replace("LIMIT", "limit = 1\nlimit_relative_to_as_built = 1.0");
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with("limit_relative_to_as_built"))
        .unwrap();
    let at = format!(":{line}:30:");
    assert!(
        both.contains(&at),
        "expected {at} (the second key's value) in: {both}"
    );
    let none = refused("");
    assert!(
        none.contains("constraints.z_rms") && none.contains("missing limit"),
        "{none}"
    );
    let negative = refused("limit_relative_to_as_built = -1");
    assert!(
        negative.contains("ratio") && negative.contains("found -1"),
        "{negative}"
    );
    let db = refused("limit_relative_to_as_built_db = 400");
    assert!(db.contains("dB") && db.contains("found 400"), "{db}");
    let weighted = Study::from_str(
        &path(),
        &ONE_MASS
            .replace("measure = \"rms\"", "measure = \"weighted_rms\"")
            .replace("LIMIT", "limit = 1"),
    )
    .map(|_| ())
    .expect_err("refused")
    .to_string();
    assert!(weighted.contains("constraints.z_rms.measure"), "{weighted}");
}

#[test]
fn a_relative_limit_on_a_scalar_constraint_is_refused() {
    let text = ONE_MASS.replace("LIMIT", "limit = 1").replace(
        "[objective]",
        "[[decoupled]]\nname = \"bounce\"\nbodies = [\"mass\"]\nconnectors = [\"spring\"]\n\n\
         [objective]",
    )
        + "\n[[constraints]]\nname = \"iso\"\nkind = \"isolation\"\nestimate = \"bounce\"\n\
         idle_hz = 20\nlimit_relative_to_as_built = 1.0\n";
    let e = Study::from_str(&path(), &text)
        .map(|_| ())
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("constraints.iso.limit_relative_to_as_built") && e.contains("response"),
        "{e}"
    );
}

struct Quiet;
impl Progress for Quiet {
    fn tick(&mut self, _: usize, _: f64) {}
}
impl Stage for Quiet {
    fn stage(&mut self, _: &str) {}
}

#[test]
fn the_main_study_beats_the_standard_car_within_its_noise() {
    // The shipped study without its carpet, front and cross-check (the optimum is the SLP's).
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_shake.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = text
        .find("cross_checks = [\"nelder-mead\"]")
        .expect("the method");
    let s = Study::from_str(&path, &text[..cut]).unwrap_or_else(|e| panic!("{e}"));
    let problem = s.optimisation.as_ref().unwrap();
    let r = run_mounts(&s, problem, &mut Quiet).unwrap();
    let best = r.best();
    assert!(best.feasible(), "violation {}", best.violation());
    assert!(best.objective.value <= r.as_built.objective.value);
    // Every relative limit is exactly met by the as-built car.
    for c in &r.as_built.constraints {
        assert!(c.normalised <= 1e-12, "{c:?}");
    }
    // What binds after looking: the noise limit (force into the body under the engine's
    // second order no worse than the standard car's), with a positive multiplier.
    let noise = problem
        .constraints
        .iter()
        .position(|c| c.name == "noise")
        .unwrap();
    assert!(best.constraints[noise].normalised > -1e-6);
    let kkt = r.kkt.as_ref().expect("multipliers");
    assert!(kkt.constraint_multipliers[noise] > 0.0);
    // Relaxing it by 10 % buys a lower objective (re-solved).
    let relaxed = r.relaxed.iter().find(|x| x.constraint == noise).unwrap();
    assert!(relaxed.objective.unwrap() < best.objective.value);
}
