//! `[pareto]` and `[[carpet]]` of `optimise mounts` (issue 11 items 3–4, issue 10 item 7):
//! the exact shake–noise front of the shake study (every point feasible, non-dominated, in
//! order, its ends the two constrained single-measure optima), the message when two measures
//! do not conflict, the carpets' files, and bad input refused.

mod common;

use std::path::Path;

use common::{assert_refused, optimise, replaced_once, scratch_dir, study};
use shake::optimise::multistart::{latin_hypercube, multistart, StartKind};
use shake::optimise::problem::{Objective, Problem};
use shake::optimise::sqp::Slp;
use shake::optimise::{DesignSpace, Evaluator, SmoothProblem};

const SHAKE: &str = "hillman_minx_1968_shake.toml";

fn shipped() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies")
            .join(SHAKE),
    )
    .unwrap()
}

fn rows(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `text` as `dir/study.toml`, beside the rigid counterpart it names.
fn write_study(dir: &Path, text: &str) -> std::path::PathBuf {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    std::fs::copy(
        studies.join("hillman_minx_1968.toml"),
        dir.join("hillman_minx_1968.toml"),
    )
    .unwrap();
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The constrained optimum of `problem` from the main job's starts.
fn optimum(ev: &Evaluator) -> f64 {
    let method = &ev.space.problem.method;
    let clamp = |u: Vec<f64>| u.into_iter().map(|v| v.clamp(0.0, 1.0)).collect::<Vec<_>>();
    let mut starts = vec![
        (StartKind::Study, clamp(ev.space.to_unit(&ev.space.start()))),
        (
            StartKind::AsBuilt,
            clamp(ev.space.to_unit(&ev.space.as_built())),
        ),
    ];
    starts.extend(
        latin_hypercube(ev.space.dimension(), method.starts - 2, method.seed)
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(i), u)),
    );
    let slp = Slp {
        tolerance: method.tolerance,
        max_iterations: method.max_iterations,
    };
    let ms = multistart(ev, &slp, starts).unwrap();
    assert!(ev.feasible(&ms.best_outcome.best));
    ms.best_outcome.best.objective.value
}

#[test]
fn the_shake_noise_front_is_exact() {
    let out = scratch_dir("front_shake");
    let run = optimise(&[
        "mounts",
        &format!("studies/{SHAKE}"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("front shake vs noise: 25 optimal designs"),
        "{}",
        run.stdout
    );
    let (header, front) = rows(&out.join("pareto.csv"));
    assert_eq!(header[0], "shake [(in/s²)/lbf]");
    assert_eq!(header[1], "noise [lbf/lbf of engine_secondary]");
    let s = study(SHAKE);
    let problem = s.optimisation.as_ref().unwrap();
    let pareto = problem.pareto.as_ref().unwrap();
    let n = problem.variables.len();
    assert_eq!(header[2 + n], "knee");
    // Added after the contract's columns: noise as the report reads it, × the load case's
    // 124 lbf (at 50 Hz), in the noise constraint's lbf.
    assert_eq!(header.len(), 4 + n);
    assert_eq!(header[3 + n], "noise [lbf under engine_secondary]");
    let amplitude = s.load_cases[pareto.second.measure.load_case].force;
    assert_eq!(amplitude, 124.0);
    for r in &front {
        assert!(
            (r[3 + n] - amplitude * r[1]).abs() <= 1e-12 * r[3 + n],
            "{r:?}"
        );
    }
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    for r in &front {
        // Feasible, and the measures are the design's own.
        let x = &r[2..2 + n];
        let e = ev.evaluate(x).unwrap();
        assert!(e.feasible(), "{r:?} violates by {}", e.violation());
        let m1 = ev.measure(x, &pareto.first.measure).unwrap().value;
        let m2 = ev.measure(x, &pareto.second.measure).unwrap().value;
        assert!(
            (m1 - r[0]).abs() <= 1e-12 * m1 && (m2 - r[1]).abs() <= 1e-12 * m2,
            "{r:?}"
        );
    }
    // In order: shake rises, noise falls, strictly (non-dominated, no duplicates).
    for w in front.windows(2) {
        assert!(w[1][0] > w[0][0] && w[1][1] < w[0][1], "{w:?}");
    }
    assert_eq!(
        front.iter().filter(|r| r[2 + n] == 1.0).count(),
        1,
        "one knee"
    );
    // The ends are the constrained single-measure optima.
    let posed = |m: &shake::optimise::problem::Measure| Problem {
        objective: Objective {
            measure: m.clone(),
            case: problem.objective.case,
        },
        ..problem.clone()
    };
    let (p1, p2) = (posed(&pareto.first.measure), posed(&pareto.second.measure));
    let f1 = optimum(&Evaluator::new(DesignSpace::new(s.baseline(), &p1)));
    let f2 = optimum(&Evaluator::new(DesignSpace::new(s.baseline(), &p2)));
    let (first, last) = (&front[0], &front[front.len() - 1]);
    assert!(
        (first[0] - f1).abs() <= 1e-6 * f1,
        "shake end {} vs optimum {f1}",
        first[0]
    );
    assert!(
        last[1] <= f2 * (1.0 + 1e-6),
        "noise end {} vs optimum {f2}",
        last[1]
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Hypervolume") && report.contains("reference point"));
    for f in ["carpet.svg", "carpet_2.svg", "pareto.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        let bad = ["NaN", "\"inf", ",inf", " inf", "-inf"];
        assert!(!bad.iter().any(|b| svg.contains(b)), "{f}");
    }
    let svg = std::fs::read_to_string(out.join("carpet.svg")).unwrap();
    assert!(svg.contains("url(#hatch)") && svg.contains("mode reoptimise"));
    assert!(std::fs::read_to_string(out.join("pareto.svg"))
        .unwrap()
        .contains("lower is better"));
    // Two 41 × 41 carpets in carpet.csv; `shown_unit` names the unit of `shown_read`.
    let mut r = csv::Reader::from_path(out.join("carpet.csv")).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(&h[..3], ["x", "y", "objective"]);
    let unit = h.iter().position(|c| c == "shown_unit").unwrap();
    assert_eq!(h[unit - 1], "shown_read");
    let units: Vec<String> = r
        .records()
        .map(|rec| rec.unwrap()[unit].to_string())
        .collect();
    assert_eq!(units.len(), 2 * 41 * 41);
    assert_eq!(units[0], "(in/s²)/lbf");
    assert_eq!(units[units.len() - 1], "lbf under engine_secondary");
}

#[test]
fn measures_that_do_not_conflict_say_so() {
    let text = replaced_once(
        &shipped(),
        "second = { name = \"noise\", output = \"force_into_body\", load_case = \"engine_secondary\" }",
        "second = { name = \"shake_again\", output = \"body_z\", band_hz = [10, 40] }",
    );
    let dir = scratch_dir("front_no_conflict");
    let path = write_study(&dir, &text);
    let out = dir.join("out");
    let run = optimise(&[
        "mounts",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("do not conflict"), "{}", run.stdout);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("do not conflict"), "{report}");
    let (_, front) = rows(&out.join("pareto.csv"));
    assert_eq!(front.len(), 1);
    assert_eq!(front[0][0], front[0][1]);
}

#[test]
fn bad_carpets_and_fronts_are_refused() {
    let base = shipped();
    let carpet = "[[carpet]]                       # the objective over the front mounts: stiffness × damping (41 × 41)\nx = \"mount_stiffness_front\"\ny = \"hydraulic_front\"\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "one variable twice",
            replaced_once(
                &base,
                carpet,
                &carpet.replace("y = \"hydraulic_front\"", "y = \"mount_stiffness_front\""),
            ),
            vec!["carpet[0].y", "on both axes"],
        ),
        (
            "unknown variable",
            replaced_once(
                &base,
                carpet,
                &carpet.replace("y = \"hydraulic_front\"", "y = \"front_damping\""),
            ),
            vec!["carpet[0].y", "unknown variable `front_damping`"],
        ),
        (
            "resolution too fine",
            replaced_once(&base, carpet, &format!("{carpet}resolution = 500\n")),
            vec![
                "carpet[0].resolution",
                "expected 3 to 201 points per axis, found 500",
            ],
        ),
        (
            "resolution too coarse",
            replaced_once(&base, carpet, &format!("{carpet}resolution = 2\n")),
            vec!["carpet[0].resolution", "found 2"],
        ),
        (
            "the old single [carpet]",
            replaced_once(&base, carpet, &carpet.replace("[[carpet]]", "[carpet]")),
            vec!["carpet"],
        ),
        (
            "too few front points",
            replaced_once(&base, "points = 25", "points = 2"),
            vec!["pareto.points", "expected 3 to 200 front points, found 2"],
        ),
        (
            "a measure without a name",
            replaced_once(&base, "first = { name = \"shake\", ", "first = { "),
            vec!["pareto.first", "missing field `name`"],
        ),
        (
            "a measure named like a variable",
            replaced_once(
                &base,
                "second = { name = \"noise\"",
                "second = { name = \"hydraulic_rear\"",
            ),
            vec!["pareto.second.name", "already a variable's"],
        ),
        (
            "an unknown load case",
            replaced_once(
                &base,
                "name = \"noise\", output = \"force_into_body\", load_case = \"engine_secondary\"",
                "name = \"noise\", output = \"force_into_body\", load_case = \"engine_tertiary\"",
            ),
            vec![
                "pareto.second.load_case",
                "unknown load case `engine_tertiary`",
            ],
        ),
    ];
    for (what, text, fragments) in cases {
        let dir = scratch_dir(&format!("front_bad_{}", what.replace(' ', "_")));
        let path = write_study(&dir, &text);
        let out = dir.join("out");
        let mut expect = vec!["study.toml:"];
        expect.extend(fragments);
        assert_refused(
            what,
            &[
                "mounts",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &out,
            &expect,
        );
    }
}
