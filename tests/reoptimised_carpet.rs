//! Re-optimised carpets (issue 19 item 5): `mode = "reoptimise"` on `[[carpet]]` optimises
//! the variables other than the carpet's two at every point. On the shake study
//! (`hillman_minx_1968_shake.toml`, the thesis's ch. 4 six-DOF car with body bending, §8.1)
//! three limits bind at the optimum, so the plain slice is infeasible almost everywhere; the
//! re-optimised map is the best achievable objective over two variables and where a feasible
//! design exists. Checked: a cell is never worse than the slice's design there, the cell at
//! the optimum's own (x, y) gives the optimum's objective back, the shipped study's carpets
//! have feasible points, one and two threads give the same files, bad modes are refused.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_refused, line_of, optimise, replaced_once, scratch_dir};
use shake::commands::mounts_run::{run_mounts, Stage};
use shake::optimise::multistart::BASIN_TOLERANCE;
use shake::optimise::problem::CarpetMode;
use shake::optimise::reoptimised_carpet::reoptimise_at;
use shake::optimise::sqp::Slp;
use shake::optimise::{sweep, DesignSpace, Evaluator, Progress, SmoothProblem};
use shake::study::Study;

const SHAKE: &str = "hillman_minx_1968_shake.toml";

struct Quiet;
impl Progress for Quiet {
    fn tick(&mut self, _: usize, _: f64) {}
}
impl Stage for Quiet {
    fn stage(&mut self, _: &str) {}
}

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

fn shipped() -> String {
    std::fs::read_to_string(studies().join(SHAKE)).unwrap()
}

/// The shipped shake study without its front and cross-check, both carpets at `resolution`
/// points per axis: the optimum and the carpets, quicker. The study's own 16 starts: with 4
/// the multi-start stops in a worse basin (2.983 against 2.696) and a re-optimised point
/// finds a better feasible design (2.849) than the reported optimum.
fn small_text(resolution: usize) -> String {
    let text = shipped();
    let text = &text[..text.find("[pareto]").expect("the study's [pareto]")];
    let text = replaced_once(
        text,
        "cross_checks = [\"nelder-mead\"]",
        "cross_checks = []",
    );
    let with = format!("mode = \"reoptimise\"\nresolution = {resolution}\n");
    assert_eq!(text.matches("mode = \"reoptimise\"\n").count(), 2);
    text.replace("mode = \"reoptimise\"\n", &with)
}

/// `text` as `dir/study.toml`, beside the rigid counterpart it names.
fn write_study(dir: &Path, text: &str) -> PathBuf {
    std::fs::copy(
        studies().join("hillman_minx_1968.toml"),
        dir.join("hillman_minx_1968.toml"),
    )
    .unwrap();
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn reoptimised_points_beat_the_slice_and_give_the_optimum_back() {
    let n = 7;
    let path = studies().join(SHAKE);
    let s = Study::from_str(&path, &small_text(n)).unwrap_or_else(|e| panic!("{e}"));
    let problem = s.optimisation.as_ref().unwrap();
    let r = run_mounts(&s, problem, &mut Quiet).unwrap_or_else(|e| panic!("{e}"));
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let best = r.best();
    let f_opt = best.objective.value;
    assert!(best.feasible(), "the optimum is feasible");
    let carpet = &r.carpets[0];
    assert_eq!(carpet.spec.mode, CarpetMode::Reoptimise);
    assert_eq!(carpet.evaluations.len(), n * n);
    assert_eq!(carpet.solves.len(), n * n);
    let (x, y) = (carpet.spec.x, carpet.spec.y);

    // The plain slice over the same points (the others held at the optimum).
    let slice = sweep::carpet(&ev, &best.x, (x, y), n, &[]).unwrap();
    let mut slice_feasible = 0;
    for (k, (cell, (plain, _))) in carpet.evaluations.iter().zip(&slice).enumerate() {
        // The same (x, y) at each point, only the other variables differ.
        assert_eq!(
            (cell.x[x], cell.x[y]),
            (plain.x[x], plain.x[y]),
            "point {k}"
        );
        if plain.feasible() {
            slice_feasible += 1;
            assert!(cell.feasible(), "point {k}: the slice is feasible there");
            assert!(
                cell.objective.value <= plain.objective.value,
                "point {k}: re-optimised {} worse than the slice's {}",
                cell.objective.value,
                plain.objective.value
            );
        }
        // No point can beat the optimum by more than the solvers' basin tolerance (the
        // optimum is the least objective over the whole box).
        if cell.feasible() {
            assert!(
                cell.objective.value >= f_opt * (1.0 - BASIN_TOLERANCE),
                "point {k}: {} below the optimum {f_opt}",
                cell.objective.value
            );
        }
    }
    let feasible = carpet.evaluations.iter().filter(|e| e.feasible()).count();
    assert!(
        feasible > slice_feasible,
        "{feasible} feasible re-optimised points vs {slice_feasible} on the slice"
    );

    // At the optimum's own (x, y), warm-started from the grid point nearest to it (not from
    // the optimum), the other variables are optimised back to the optimum's objective.
    let u = ev.space.to_unit(&best.x);
    let steps = sweep::unit_steps(n);
    let near = |v: f64| {
        (0..n)
            .min_by(|&a, &b| (steps[a] - v).abs().total_cmp(&(steps[b] - v).abs()))
            .unwrap()
    };
    let from = ev.position(&carpet.evaluations[near(u[y]) * n + near(u[x])]);
    let method = &problem.method;
    let slp = Slp {
        tolerance: method.tolerance,
        max_iterations: method.max_iterations,
    };
    let at = reoptimise_at(&ev, (x, y), (u[x], u[y]), &from, &u, slp).unwrap();
    let f = at.design.objective.value;
    assert!(at.design.feasible(), "feasible at the optimum's (x, y)");
    assert!(
        (f - f_opt).abs() <= BASIN_TOLERANCE * f_opt,
        "at the optimum's (x, y): {f} vs the optimum's {f_opt}"
    );
}

#[test]
fn the_carpets_are_the_same_on_one_and_two_threads() {
    let dir = scratch_dir("reoptimised_threads");
    let path = write_study(&dir, &small_text(5));
    let on = |threads: &str| {
        let out = dir.join(format!("out_{threads}"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
            .args(["mounts", path.to_str().unwrap(), "--out"])
            .arg(&out)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(out.join("carpet.csv")).unwrap()
    };
    let (one, two) = (on("1"), on("2"));
    assert!(one == two, "carpet.csv differs between one and two threads");
    let text = String::from_utf8(one).unwrap();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (mode, converged, termination) = (col("mode"), col("converged"), col("termination"));
    // The other variables are columns, in their units.
    col("mount_stiffness_rear [× Table 3.1]");
    col("suspension_damping_factor [1]");
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2 * 25);
    for row in &rows {
        assert_eq!(&row[mode], "reoptimise");
        assert!(["0", "1"].contains(&&row[converged]));
        assert!(!row[termination].is_empty());
    }
}

#[test]
fn the_shipped_carpets_show_a_feasible_region() {
    let dir = scratch_dir("reoptimised_shipped");
    let out = dir.join("out");
    let run = optimise(&[
        "mounts",
        &format!("studies/{SHAKE}"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut r = csv::Reader::from_path(out.join("carpet.csv")).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (feasible, carpet, mode) = (col("feasible"), col("carpet"), col("mode"));
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2 * 41 * 41);
    for k in ["1", "2"] {
        let of: Vec<&csv::StringRecord> = rows.iter().filter(|r| &r[carpet] == k).collect();
        assert!(of.iter().all(|r| &r[mode] == "reoptimise"));
        let count = of.iter().filter(|r| &r[feasible] == "1").count();
        assert!(count > 0, "carpet {k}: no feasible point");
    }
    let svg = std::fs::read_to_string(out.join("carpet.svg")).unwrap();
    assert!(
        svg.contains("mode reoptimise"),
        "the caption names the mode"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("points have a feasible design"), "{report}");
}

#[test]
fn bad_carpet_modes_are_refused() {
    let shake = shipped();
    let absorber = std::fs::read_to_string(studies().join("shake_absorber_a4.toml")).unwrap();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "an unknown mode",
            shake.replacen("mode = \"reoptimise\"", "mode = \"optimal\"", 1),
            vec![
                "carpet[0].mode",
                "expected \"slice\" or \"reoptimise\", found \"optimal\"",
            ],
        ),
        (
            "nothing to re-optimise",
            replaced_once(
                &absorber,
                "y = \"mount_damping\"\n",
                "y = \"mount_damping\"\nmode = \"reoptimise\"\n",
            ),
            vec![
                "carpet[0].mode",
                "expected a variable besides x and y to re-optimise",
            ],
        ),
    ];
    for (what, text, fragments) in cases {
        let dir = scratch_dir(&format!("carpet_mode_{}", what.replace(' ', "_")));
        let path = write_study(&dir, &text);
        let out = dir.join("out");
        let needle = ["mode = \"optimal\"", "mode = \"reoptimise\""]
            .into_iter()
            .find(|n| text.contains(n))
            .unwrap();
        let at = format!("study.toml:{}:", line_of(&text, needle));
        let mut expect = vec![at.as_str()];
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
