//! `optimise init` and `optimise check` (issue 12 class 12): every template, written, passes
//! `check` and runs `mounts`; it builds the same model as the shipped study it comes from; an
//! existing file is kept without `--force`; `check` writes nothing and locates what is wrong;
//! the as-built marker comes from the study.

mod common;

use std::path::Path;

use common::{optimise, scratch_dir};
use shake::commands::init::Template;
use shake::study::Study;

const TEMPLATES: [(&str, Template); 3] = [
    ("six-dof", Template::SixDof),
    ("quarter-car", Template::QuarterCar),
    ("shake", Template::Shake),
];

#[test]
fn every_template_is_written_passes_check_and_runs_mounts() {
    let dir = scratch_dir("init_templates");
    for (name, _) in TEMPLATES {
        let path = dir.join(format!("{name}.toml"));
        let p = path.to_str().unwrap();
        let init = optimise(&["init", p, "--template", name]);
        assert_eq!(init.code, 0, "init {name}: {}", init.stderr);
        assert!(path.is_file(), "init {name} wrote no file");

        let check = optimise(&["check", p]);
        assert_eq!(check.code, 0, "check {name}: {}", check.stderr);
        let line = check.stdout.trim();
        assert_eq!(line.lines().count(), 1, "check prints one line: {line}");
        for word in [
            "ok",
            "bodies",
            "connectors",
            "cases",
            "variables",
            "constraints",
        ] {
            assert!(line.contains(word), "check {name}: `{word}` not in {line}");
        }

        let out = dir.join(format!("{name}_out"));
        let run = optimise(&["mounts", p, "--out", out.to_str().unwrap()]);
        assert_eq!(run.code, 0, "mounts on the {name} template: {}", run.stderr);
        assert!(out.join("optimum.csv").is_file());
    }
}

#[test]
fn each_template_builds_the_model_of_its_shipped_study() {
    let dir = scratch_dir("init_same_model");
    for (name, t) in TEMPLATES {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, t.text()).unwrap();
        let mine = Study::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let shipped = Study::load(Path::new(t.source())).unwrap();
        assert_eq!(
            mine.network, shipped.network,
            "{name}: bodies or connectors differ"
        );
        assert_eq!(mine.cases, shipped.cases, "{name}: damping cases differ");
        assert_eq!(mine.outputs, shipped.outputs, "{name}: outputs differ");
        assert_eq!(mine.load, shipped.load, "{name}: excitation differs");
        let variables = |s: &Study| {
            s.optimisation.as_ref().map(|o| {
                o.variables
                    .iter()
                    .map(|v| v.name.clone())
                    .collect::<Vec<_>>()
            })
        };
        assert_eq!(
            variables(&mine),
            variables(&shipped),
            "{name}: variables differ"
        );
        assert!(
            mine.seeds.is_empty(),
            "{name}: a template carries no thesis seeds"
        );
        assert!(
            mine.rigid_counterpart.is_none(),
            "{name}: a template stands alone"
        );
    }
}

#[test]
fn init_keeps_an_existing_file_unless_forced() {
    let dir = scratch_dir("init_exists");
    let path = dir.join("mine.toml");
    std::fs::write(&path, "# my own study\n").unwrap();
    let p = path.to_str().unwrap();
    let run = optimise(&["init", p]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains("already exists") && run.stderr.contains("--force"),
        "{}",
        run.stderr
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "# my own study\n");

    let forced = optimise(&["init", p, "--template", "quarter-car", "--force"]);
    assert_eq!(forced.code, 0, "{}", forced.stderr);
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        Template::QuarterCar.text()
    );

    let nowhere = dir.join("no_such_folder").join("s.toml");
    let run = optimise(&["init", nowhere.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("cannot write"), "{}", run.stderr);
}

#[test]
fn check_locates_the_error_and_writes_nothing() {
    let dir = scratch_dir("check_bad");
    let text = Template::SixDof
        .text()
        .replacen("mass = 0.347", "mass = -0.347", 1);
    let path = dir.join("check_bad_unique_stem.toml");
    std::fs::write(&path, &text).unwrap();
    let run = optimise(&["check", path.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    let line = common::line_of(&text, "mass = -0.347");
    assert!(
        run.stderr
            .contains(&format!("check_bad_unique_stem.toml:{line}:")),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("bodies.front_axle.mass"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/check_bad_unique_stem");
    assert!(!results.exists(), "check wrote a results folder");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "check wrote beside the study"
    );

    let ok = optimise(&["check", "studies/hillman_minx_1968_powertrain.toml"]);
    assert_eq!(ok.code, 0, "{}", ok.stderr);
    assert!(
        ok.stdout.contains("powertrain study") && ok.stdout.contains("mounts"),
        "{}",
        ok.stdout
    );
}

#[test]
fn the_as_built_marker_is_the_studys_label() {
    // The thesis studies say `as_built_label = "as built (thesis)"`; a template (a new car)
    // does not, and its plots say "as built".
    let dir = scratch_dir("init_label");
    let path = dir.join("car.toml");
    std::fs::write(&path, Template::SixDof.text()).unwrap();
    let out = dir.join("out");
    let run = optimise(&[
        "mounts",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let carpet = std::fs::read_to_string(out.join("carpet.svg")).unwrap();
    assert!(
        carpet.contains("as built"),
        "no as-built marker in carpet.svg"
    );
    assert!(
        !carpet.contains("(thesis)"),
        "a new car's plot claims the thesis"
    );
    let shipped = Study::load(Path::new("studies/hillman_minx_1968.toml")).unwrap();
    assert_eq!(shipped.as_built_label, "as built (thesis)");

    let labelled = Template::SixDof.text().replacen(
        "units = \"imperial\"",
        "units = \"imperial\"\nas_built_label = \"\"",
        1,
    );
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, &labelled).unwrap();
    let run = optimise(&["check", bad.to_str().unwrap()]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains("study.as_built_label"),
        "{}",
        run.stderr
    );
}

/// Issue 20 item 14: the SI templates (`--units si`) and the powertrain template in both unit
/// systems are written, pass `check` and run their main job.
#[test]
fn si_and_powertrain_templates_pass_check_and_run_their_main_job() {
    let dir = scratch_dir("init_si_powertrain");
    for (name, units, job, file) in [
        ("six-dof", "si", "mounts", "optimum.csv"),
        ("quarter-car", "si", "mounts", "optimum.csv"),
        ("shake", "si", "mounts", "optimum.csv"),
        ("powertrain", "imperial", "powertrain", "ked.csv"),
        ("powertrain", "si", "powertrain", "ked.csv"),
    ] {
        let path = dir.join(format!("{name}_{units}.toml"));
        let p = path.to_str().unwrap();
        let init = optimise(&["init", p, "--template", name, "--units", units]);
        assert_eq!(init.code, 0, "init {name} {units}: {}", init.stderr);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(&format!("units = \"{units}\"")),
            "{name} {units}: the template's [study] units"
        );
        let check = optimise(&["check", p]);
        assert_eq!(check.code, 0, "check {name} {units}: {}", check.stderr);
        let out = dir.join(format!("{name}_{units}_out"));
        let run = optimise(&[job, p, "--out", out.to_str().unwrap()]);
        assert_eq!(run.code, 0, "{job} on {name} {units}: {}", run.stderr);
        assert!(
            out.join(file).is_file(),
            "{job} on {name} {units}: no {file}"
        );
    }
}

/// Each SI template is the imperial one's physical model: the same undamped natural
/// frequencies (unit-free) to the 6 significant figures of the conversion.
#[test]
fn each_si_template_has_the_natural_frequencies_of_its_imperial_one() {
    use shake::analysis::modes::undamped_modes;
    use shake::analysis::powertrain::modes::powertrain_modes;
    use shake::study::powertrain::PowertrainStudy;
    use shake::units::UnitSystem;

    let dir = scratch_dir("init_si_same_model");
    let close = |a: &[f64], b: &[f64], what: &str| {
        assert_eq!(a.len(), b.len(), "{what}");
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 2e-5 * y.abs(),
                "{what}: {x} Hz (SI) vs {y} Hz"
            );
        }
    };
    for t in Template::ALL {
        let write = |units: UnitSystem, tag: &str| {
            let path = dir.join(format!("{t:?}_{tag}.toml"));
            std::fs::write(&path, t.text_in(units)).unwrap();
            path
        };
        let (si, imperial) = (
            write(UnitSystem::Si, "si"),
            write(UnitSystem::Imperial, "imp"),
        );
        let hz = |path: &Path| -> Vec<f64> {
            if t == Template::Powertrain {
                let s = PowertrainStudy::load(path).unwrap_or_else(|e| panic!("{e}"));
                let modes = powertrain_modes(&s.system.assemble()).unwrap();
                modes.iter().map(|m| m.frequency_hz).collect()
            } else {
                let s = Study::load(path).unwrap_or_else(|e| panic!("{e}"));
                let modes = undamped_modes(&s.model()).unwrap();
                modes.iter().map(|m| m.frequency_hz).collect()
            }
        };
        close(&hz(&si), &hz(&imperial), &format!("{t:?}"));
    }
}
