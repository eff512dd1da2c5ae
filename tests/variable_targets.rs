//! Issue 20 item 1: a design variable changes only what it names. At the as-built design
//! ([`DesignSpace::as_built`]) every target — stiffness scale, damping rate, added damping,
//! damping factor (eqs 3.4(1)–(7)), a path, the end bushes' k_b (A.5) — gives back the study's
//! own network and design case, so `mounts`' as-built objective is what `frf` computes for the
//! same file (same output, band and case; the peak over the band, band edges included).
//! Checked for a variable of every target on every connector, body and estimate of every
//! shipped study with an objective and of every `init` template, and end to end on a one-mass
//! isolator whose damper acts through end bushes (the failing case of the issue).

mod common;

use std::path::Path;

use shake::analysis::frf::{FrfEngine, LoadShape};
use shake::analysis::peaks::refined_peaks;
use shake::commands::init::Template;
use shake::model::{Attachment, BodyKind, DampingCase, Network};
use shake::optimise::evaluate::Evaluator;
use shake::optimise::problem::{MeasureKind, ParameterPath, Target, Variable};
use shake::study::Study;
use shake::units::UnitSystem;

/// Every variable target the study's network, design case and estimates admit, one
/// connector, body or estimate at a time.
fn targets(study: &Study, case: &DampingCase) -> Vec<Target> {
    let net = &study.network;
    let mut out = Vec::new();
    for (c, conn) in net.connectors.iter().enumerate() {
        out.push(Target::StiffnessScale(vec![c]));
        out.push(Target::Damping(vec![c]));
        out.push(Target::AddedDamping(vec![c]));
        out.push(Target::Path(ParameterPath::Stiffness(c)));
        out.push(Target::Path(ParameterPath::LossFactor(c)));
        if matches!(conn.a, Attachment::Body { .. }) {
            out.push(Target::Path(ParameterPath::FromStation(c)));
        }
        if matches!(conn.b, Attachment::Body { .. }) {
            out.push(Target::Path(ParameterPath::ToStation(c)));
        }
        if case.rates[c].series_stiffness.is_some() {
            out.push(Target::SeriesStiffness(vec![c]));
        }
    }
    for (b, body) in net.bodies.iter().enumerate() {
        match body.kind {
            BodyKind::Rigid { .. } => {
                out.push(Target::Path(ParameterPath::BodyMass(b)));
                out.push(Target::Path(ParameterPath::BodyInertia(b)));
            }
            BodyKind::Point { .. } => out.push(Target::Path(ParameterPath::BodyMass(b))),
            BodyKind::Flexible(_) => {}
        }
    }
    for (e, est) in study.decoupled.iter().enumerate() {
        for &c in &est.connectors {
            out.push(Target::DampingFactor {
                estimate: e,
                connectors: vec![c],
            });
        }
        out.push(Target::DampingFactor {
            estimate: e,
            connectors: est.connectors.clone(),
        });
    }
    out
}

fn variable(target: Target) -> Variable {
    Variable {
        name: "probe".into(),
        target,
        lower: 1e-9,
        upper: 1e9,
        start: None,
        log: false,
        values: None,
        as_built: None,
        unit: String::new(),
    }
}

/// Equal to the last few bits: a damping factor is set by a rescale s = need/have that is 1
/// only to rounding.
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

fn same_case(a: &DampingCase, b: &DampingCase) -> Result<(), String> {
    for (i, (x, y)) in a.rates.iter().zip(&b.rates).enumerate() {
        let below = match (x.below, y.below) {
            (None, None) => true,
            (Some(p), Some(q)) => close(p.rate, q.rate) && p.frequency_hz == q.frequency_hz,
            _ => false,
        };
        if !close(x.rate, y.rate) || !below || x.series_stiffness != y.series_stiffness {
            return Err(format!("connector {i}: as built {x:?}, study {y:?}"));
        }
    }
    Ok(())
}

/// The study's objective as `frf` computes it on the file as written: the largest of |H| at
/// the band edges and at the refined interior peaks, in the objective's case and load case.
fn frf_peak(study: &Study, o: &shake::optimise::problem::Objective) -> f64 {
    let m = &o.measure;
    let model = study.model();
    let shape = LoadShape::of(&model, &study.network, &study.load_cases[m.load_case]);
    let engine = FrfEngine::with_loads(
        &model,
        &study.network,
        &study.cases[o.case],
        &[shape],
        &study.outputs,
    );
    let (lo, hi) = m.band_hz;
    let mut ws = engine.workspace();
    let norm = if m.normalise_static {
        engine.output(0.0, m.output, &mut ws).unwrap().norm()
    } else {
        1.0
    };
    let edges = [lo, hi].map(|f| engine.output(f, m.output, &mut ws).unwrap().norm());
    let peaks = refined_peaks(&engine, m.output, lo, hi).unwrap();
    peaks
        .iter()
        .map(|p| p.magnitude)
        .chain(edges)
        .fold(0.0, f64::max)
        / norm
}

/// Every target on `study`: the as-built design is the study, and its objective is `frf`'s.
fn check_study(what: &str, study: &Study) -> usize {
    let Some(problem) = &study.optimisation else {
        return 0;
    };
    let case = &study.cases[problem.objective.case];
    let by_frf = match problem.objective.measure.kind {
        MeasureKind::Peak if problem.objective.measure.road.is_none() => {
            Some(frf_peak(study, &problem.objective))
        }
        _ => None,
    };
    let mut checked = 0;
    for target in targets(study, case) {
        let mut p = problem.clone();
        p.variables = vec![variable(target.clone())];
        let space = shake::optimise::DesignSpace::new(study.baseline(), &p);
        let x = space.as_built();
        let (net, built_case): (Network, DampingCase) = space.apply(&x);
        if let Err(e) = same_case(&built_case, case) {
            panic!("{what}: {target:?} at its as-built value {x:?} changes the case: {e}");
        }
        assert_eq!(
            net, study.network,
            "{what}: {target:?} at its as-built value {x:?} changes the network"
        );
        if let Some(frf) = by_frf {
            let ev = Evaluator::new(space.clone());
            let objective = ev.evaluate(&x).unwrap().objective.value;
            assert!(
                (objective - frf).abs() <= 1e-9 * frf,
                "{what}: {target:?}: as-built objective {objective}, frf's peak {frf}"
            );
        }
        checked += 1;
    }
    checked
}

#[test]
fn every_target_at_its_as_built_value_is_the_study_as_written() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut with_objective = 0;
    for path in &files {
        let src = std::fs::read_to_string(path).unwrap();
        // A powertrain study is another job's file (`optimise powertrain`).
        let Ok(study) = Study::from_str(path, &src) else {
            continue;
        };
        let n = check_study(&path.display().to_string(), &study);
        with_objective += usize::from(n > 0);
    }
    // Every pitch-plane template in both unit systems (the powertrain template is
    // `optimise powertrain`'s file, with no pitch-plane variables).
    for t in Template::ALL {
        if t == Template::Powertrain {
            continue;
        }
        for units in [UnitSystem::Imperial, UnitSystem::Si] {
            let study = Study::from_str(Path::new("template.toml"), t.text_in(units)).unwrap();
            assert!(
                check_study(t.source(), &study) > 0,
                "{} {units:?}",
                t.source()
            );
        }
    }
    assert!(
        with_objective >= 5,
        "{with_objective} shipped studies checked"
    );
}

/// One mass on a spring to ground and a damper on end bushes (A.5: c in series with k_b)
/// beside it, the damper's rate the design variable.
const ISOLATOR: &str = r#"
[study]
name = "One-mass isolator, bushed damper"
units = "imperial"

[[bodies]]
name = "mass"
kind = "point"
mass = 1

[[connectors]]
name = "mount"
from = "mass"
to = "ground"
stiffness = 1000
damping = { rate = 10, series_stiffness = 300 }

[excitation]
force = 1
body = "mass"

[[outputs]]
name = "mass_acceleration"
body = "mass"

[frequency]
values_hz = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20]

[[variables]]
name = "mount_damping"
target = "damping"
connectors = ["mount"]
lower = 1
upper = 40
unit = "lbf·s/in"

[objective]
output = "mass_acceleration"
band_hz = [1, 20]
"#;

#[test]
fn a_damping_variable_keeps_the_end_bushes_of_a_one_mass_isolator() {
    let study = Study::from_str(Path::new("isolator.toml"), ISOLATOR).unwrap();
    assert_eq!(check_study("isolator", &study), 8);
    // The same with a rate switch instead of the bushes.
    let switched = ISOLATOR.replace("series_stiffness = 300", "below_hz = 4, rate_below = 40");
    let study = Study::from_str(Path::new("isolator.toml"), &switched).unwrap();
    check_study("switched isolator", &study);
}

/// End to end: the as-built objective `mounts` prints (5 figures) is the peak of |H| that
/// `frf` writes to peaks.csv for the same file.
#[test]
fn mounts_as_built_objective_is_frf_peak_on_the_bushed_isolator() {
    let dir = common::scratch_dir("variable_targets_isolator");
    let file = dir.join("isolator.toml");
    std::fs::write(&file, ISOLATOR).unwrap();
    let f = file.to_str().unwrap();
    let frf_out = dir.join("frf");
    let r = common::optimise(&["frf", f, "--out", frf_out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let peaks = std::fs::read_to_string(frf_out.join("peaks.csv")).unwrap();
    let header: Vec<&str> = peaks.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "magnitude").unwrap();
    let frf_peak = peaks
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    let mounts_out = dir.join("mounts");
    let r = common::optimise(&["mounts", f, "--out", mounts_out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let as_built: f64 = r
        .stdout
        .split(" as built)")
        .next()
        .and_then(|s| s.rsplit('(').next())
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    // Printed to 5 significant figures: half a unit in the fifth.
    assert!(
        (as_built - frf_peak).abs() <= 5e-5 * frf_peak,
        "mounts as built {as_built}, frf peak {frf_peak}\n{}",
        r.stdout
    );
}
