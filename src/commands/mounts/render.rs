//! The files of `optimise mounts` from a [`MountsRun`]: optimum.csv, history.csv,
//! reproduction.csv, report.md (its plots in [`super::plots`]) and the console summary.
//! Formatting only: nothing here calls into `optimise`.

use crate::optimise::evaluate::Evaluation;
use crate::optimise::problem::MeasureKind;
use crate::report::markdown::Markdown;
use crate::report::table::{labelled, num, sig, unit_cell, Table};
use crate::report::Artifacts;

use super::super::JobError;
use super::optimality::constraint_unit;
use super::run::MountsRun;
use crate::commands::reproduction;
use crate::model::response_unit_under;

/// Turn the run into its files.
pub fn render(r: &MountsRun) -> Result<Artifacts, JobError> {
    let study = r.study;
    let mut values = super::quantities::named_values(r);
    reproduction::add_derived(study, &mut values, true)?;
    let repro_rows = reproduction::rows(study, &values, true)?;
    let (repro_csv, repro_md) = (
        reproduction::csv_table(&repro_rows),
        reproduction::markdown_table(&repro_rows),
    );
    let obj_unit = objective_unit(r);
    let mut out = Artifacts::default();
    out.file("optimum.csv", optimum_csv(r, &obj_unit).to_csv());
    out.file("history.csv", history_csv(r).to_csv());
    if !repro_csv.rows.is_empty() {
        out.file("reproduction.csv", repro_csv.to_csv());
    }
    let status = status_text(r);
    let mut md = Markdown::new(&format!("{} — optimisation", study.name));
    md.para(&generated_by(r));
    if let Some(s) = &status {
        md.para(&format!(
            "**Goal not reached: {s}.** The best point found is reported below."
        ));
    }
    if super::relax::wanted(r.problem) {
        super::verdict::section(r, &obj_unit, &mut md);
    }
    let vt = variables_table(r);
    md.heading("Design variables").table(&vt);
    objective_section(r, &obj_unit, &mut md);
    if !r.problem.constraints.is_empty() {
        md.heading("Constraints").table(&constraints_table(r));
    }
    md.heading("Solvers").table(&solvers_table(r));
    super::optimality::section(r, &obj_unit, &mut md);
    super::views::carpets_and_front(r, &mut out, &mut md)?;
    let robust_console = r.robust.as_ref().map_or(String::new(), |rr| {
        let nominal = super::robust::Nominal {
            study: r.study,
            problem: r.problem,
            best: r.best(),
            constraint_units: (r.problem.constraints.iter())
                .map(|c| super::optimality::constraint_unit(r.study, &c.kind))
                .collect(),
            limits: r
                .best()
                .constraints
                .iter()
                .map(super::optimality::limit_of)
                .collect(),
        };
        super::robust::render(&nominal, rr, &obj_unit, &mut out, &mut md)
    });
    if let Some(dh) = &r.den_hartog {
        super::plots::den_hartog_section(dh, r, &obj_unit, &mut md);
    }
    if !repro_md.rows.is_empty() {
        md.heading("Reproduction of the thesis").table(&repro_md);
    }
    if !study.notes.is_empty() {
        md.heading("Notes on the source");
        for n in &study.notes {
            md.para(&format!("- {n}"));
        }
    }
    out.file("report.md", md.finish());
    let best = r.best();
    out.console = format!(
        "{}: optimum {} = {} ({} as built){}\n{}",
        study.name,
        study.outputs[r.problem.objective.measure.output].name,
        sig(best.objective.value, 5),
        sig(r.as_built.objective.value, 5),
        if best.feasible() { "" } else { ", INFEASIBLE" },
        super::optimality::console_text(r, &obj_unit)
    ) + &super::edges::console(r, &obj_unit)
        + &robust_console;
    if let Some(f) = &r.pareto {
        out.console.push_str(&super::views::front_console(r, f));
    }
    if super::relax::wanted(r.problem) {
        out.console.push_str(&super::verdict::console(r, &obj_unit));
    }
    if let Some(i) = r.beaten_by {
        out.warnings.push(super::optimality::beaten_text(r, i));
    }
    out.unmet_goal = status;
    Ok(out)
}

fn objective_unit(r: &MountsRun) -> String {
    let (study, m) = (r.study, &r.problem.objective.measure);
    if m.road.is_some() {
        format!("{}/s², weighted", study.units.length())
    } else if m.normalise_static {
        "1 (× static)".to_string()
    } else {
        response_unit_under(
            study.units,
            &study.outputs[m.output],
            &study.load_cases[m.load_case],
        )
    }
}

fn bool_cell(b: bool) -> String {
    if b { "1" } else { "0" }.into()
}

fn optimum_csv(r: &MountsRun, obj_unit: &str) -> Table {
    let best = r.best();
    let mut t = Table::new(&[
        "name",
        "value",
        "unit",
        "at_bound",
        "multiplier",
        "multiplier_unit",
    ]);
    for (i, (v, x)) in r.problem.variables.iter().zip(&best.x).enumerate() {
        push_row(
            &mut t,
            vec![v.name.clone(), num(*x), v.unit.clone()],
            super::optimality::variable_columns(r, obj_unit, i),
        );
    }
    push_row(
        &mut t,
        vec![
            "objective".into(),
            num(best.objective.value),
            obj_unit.to_string(),
        ],
        blank(),
    );
    push_row(
        &mut t,
        vec![
            "objective_frequency_hz".into(),
            num(best.objective.at_hz),
            "Hz".into(),
        ],
        blank(),
    );
    constraint_rows(r, obj_unit, &mut t);
    estimate_and_status_rows(r, obj_unit, &mut t);
    t
}

/// optimum.csv's empty at_bound, multiplier and multiplier_unit cells.
fn blank() -> Vec<String> {
    vec![String::new(); 3]
}

/// A row of optimum.csv: name, value, unit, then the added columns.
fn push_row(t: &mut Table, mut cells: Vec<String>, extra: Vec<String>) {
    cells.extend(extra);
    t.push(cells);
}

/// optimum.csv's rows of each constraint: its value (with multiplier) and its margin.
fn constraint_rows(r: &MountsRun, obj_unit: &str, t: &mut Table) {
    let best = r.best();
    for (i, (c, v)) in r
        .problem
        .constraints
        .iter()
        .zip(&best.constraints)
        .enumerate()
    {
        let unit = constraint_unit(r.study, &c.kind);
        push_row(
            t,
            vec![c.name.clone(), num(v.value), unit.clone()],
            super::optimality::constraint_columns(r, obj_unit, i),
        );
        push_row(
            t,
            vec![format!("{}.margin", c.name), num(v.margin), unit],
            blank(),
        );
    }
}

/// optimum.csv's rows of the decoupled estimates, feasibility, convergence, KKT residual and
/// the multi-start's basin count.
fn estimate_and_status_rows(r: &MountsRun, obj_unit: &str, t: &mut Table) {
    let best = r.best();
    for d in &r.estimates {
        push_row(
            t,
            vec![
                format!("{}.damping_factor", d.name),
                num(d.damping_factor),
                "1".into(),
            ],
            blank(),
        );
        push_row(
            t,
            vec![
                format!("{}.frequency_hz", d.name),
                num(d.frequency_hz),
                "Hz".into(),
            ],
            blank(),
        );
    }
    push_row(
        t,
        vec!["feasible".into(), bool_cell(best.feasible()), "bool".into()],
        blank(),
    );
    push_row(
        t,
        vec![
            "converged".into(),
            bool_cell(r.best_run().outcome.converged()),
            "bool".into(),
        ],
        blank(),
    );
    if let Some(k) = &r.kkt {
        push_row(
            t,
            vec!["kkt_residual".into(), num(k.residual), obj_unit.to_string()],
            blank(),
        );
    }
    if let Some(ms) = &r.multistart {
        push_row(
            t,
            vec![
                "starts_in_best_basin".into(),
                ms.in_best_basin.to_string(),
                format!("of {}", ms.runs.len()),
            ],
            blank(),
        );
        push_row(
            t,
            vec![
                "multistart_termination".into(),
                ms.stop.name().into(),
                format!("budget {}", r.problem.method.max_starts),
            ],
            blank(),
        );
    }
}

fn history_csv(r: &MountsRun) -> Table {
    let mut t = Table::new(&["iteration", "objective", "violation", "trust_radius"]);
    for (it, f, v, d) in &r.main.outcome.history {
        t.push(vec![it.to_string(), num(*f), num(*v), num(*d)]);
    }
    t
}

fn generated_by(r: &MountsRun) -> String {
    let (study, problem, main) = (r.study, r.problem, &r.main.outcome);
    let m = &problem.objective.measure;
    format!(
        "Generated by `optimise mounts {}`. Objective: {} of `{}` over {}–{} Hz, case `{}`{}. Solver: {} ({} iterations, {} evaluations, {}).",
        study.path.display(),
        match m.kind {
            MeasureKind::Peak => "refined peak",
            MeasureKind::Rms => "RMS",
            MeasureKind::WeightedRms => "ISO 2631-1 weighted r.m.s. on the road",
        },
        study.outputs[m.output].name,
        m.band_hz.0,
        m.band_hz.1,
        study.cases[problem.objective.case].name,
        if m.normalise_static { ", divided by its static value" } else { "" },
        problem.method.algorithm.name(),
        main.iterations,
        main.evaluations,
        if main.converged() {
            main.termination.to_string()
        } else {
            format!("NOT converged — {}", main.termination)
        },
    )
}

fn variables_table(r: &MountsRun) -> Table {
    let (best, as_built) = (r.best(), &r.as_built);
    let gradient = format!(
        "∂objective/∂x ({} per the variable's unit)",
        objective_unit(r)
    );
    let mut t = Table::new(&[
        "variable",
        "lower",
        "upper",
        "as built",
        "optimum",
        "unit",
        &gradient,
        "elasticity",
        "bound",
    ]);
    for (i, v) in r.problem.variables.iter().enumerate() {
        let dfdx = r.objective_gradient[i];
        let el = dfdx * best.x[i] / best.objective.value;
        t.push(vec![
            v.name.clone(),
            num(v.lower),
            num(v.upper),
            sig(as_built.x[i], 4),
            sig(best.x[i], 4),
            unit_cell(&v.unit),
            sig(dfdx, 3),
            sig(el, 3),
            super::optimality::bound_text(r, i).into(),
        ]);
    }
    t
}

fn objective_section(r: &MountsRun, obj_unit: &str, md: &mut Markdown) {
    let (best, as_built) = (r.best(), &r.as_built);
    let mut t = Table::new(&["", "as built", "optimum", "change"]);
    t.push(vec![
        format!("objective ({obj_unit})"),
        sig(as_built.objective.value, 4),
        sig(best.objective.value, 4),
        format!(
            "{:+.1}%",
            100.0 * (best.objective.value / as_built.objective.value - 1.0)
        ),
    ]);
    t.push(vec![
        "at (Hz)".into(),
        sig(as_built.objective.at_hz, 4),
        sig(best.objective.at_hz, 4),
        String::new(),
    ]);
    t.push(vec![
        "maximum".into(),
        super::edges::placement(&as_built.objective),
        super::edges::placement(&best.objective),
        String::new(),
    ]);
    md.heading("Objective").table(&t);
    for line in super::edges::lines(r, obj_unit) {
        md.para(&line);
    }
    if r.problem.objective.measure.road.is_some() {
        let si = r.study.units.to_si().length;
        md.para(&format!(
            "As ISO 2631-1 expresses it: a_w = {} m/s² as built, {} m/s² at the optimum.",
            sig(as_built.objective.value * si, 3),
            sig(best.objective.value * si, 3)
        ));
    }
}

fn constraints_table(r: &MountsRun) -> Table {
    let mut t = Table::new(&[
        "constraint",
        "as built",
        "optimum",
        "margin",
        "active",
        "multiplier",
        "multiplier unit",
    ]);
    let obj_unit = objective_unit(r);
    for (i, (c, (b, a))) in r
        .problem
        .constraints
        .iter()
        .zip(r.best().constraints.iter().zip(&r.as_built.constraints))
        .enumerate()
    {
        t.push(vec![
            labelled(&c.name, &constraint_unit(r.study, &c.kind)),
            sig(a.value, 4),
            sig(b.value, 4),
            sig(b.margin, 3),
            match super::optimality::limit_state(r, i) {
                super::optimality::LimitState::Active(_) => "**active**".into(),
                super::optimality::LimitState::Violated => "violated".into(),
                super::optimality::LimitState::Slack => String::new(),
            },
            super::optimality::multiplier_text(r, i),
            super::optimality::multiplier_unit(r, &obj_unit, i),
        ]);
    }
    t
}

fn solvers_table(r: &MountsRun) -> Table {
    let variables = super::optimality::variables_header(r);
    let mut t = Table::new(&[
        "solver",
        "objective",
        "evaluations",
        "converged",
        "feasible",
        &variables,
        "termination",
    ]);
    for s in r.solvers() {
        let o = &s.outcome;
        t.push(vec![
            s.algorithm.name().into(),
            sig(o.best.objective.value, 5),
            o.evaluations.to_string(),
            o.converged().to_string(),
            o.best.feasible().to_string(),
            o.best
                .x
                .iter()
                .map(|v| sig(*v, 4))
                .collect::<Vec<_>>()
                .join(", "),
            o.termination.to_string(),
        ]);
    }
    t
}

/// Why the goal was not reached, if it was not: no feasible design, or a main solver that
/// stopped without converging.
fn status_text(r: &MountsRun) -> Option<String> {
    let main = &r.best_run().outcome;
    if !main.best.feasible() {
        return Some(infeasible_text(r, &main.best));
    }
    let name = r.best_run().algorithm.name();
    match &main.termination {
        t if t.converged() => None,
        crate::optimise::Termination::IterationLimit => Some(format!(
            "the {name} solver did not converge in {} iterations",
            main.iterations
        )),
        t => Some(format!("the {name} solver did not converge: {t}")),
    }
}

fn infeasible_text(r: &MountsRun, best: &Evaluation) -> String {
    if let Some(c) = &r.conflict {
        return format!(
            "no feasible design: {}",
            super::verdict::conflict_text(r, c)
        );
    }
    let broken: Vec<&str> = best
        .constraints
        .iter()
        .zip(&r.problem.constraints)
        .filter(|(c, _)| c.normalised > 1e-9)
        .map(|(_, con)| con.name.as_str())
        .collect();
    format!(
        "no feasible design: the best design found breaks {} (no set of up to {} limits was \
         found that cannot be met together)",
        broken.join(", "),
        super::conflict::MAX_CONFLICT
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimise::{Progress, Termination};

    struct Quiet;

    impl Progress for Quiet {
        fn tick(&mut self, _: usize, _: f64) {}
    }

    impl super::super::run::Stage for Quiet {
        fn stage(&mut self, _: &str) {}
    }

    #[test]
    fn a_failed_subproblem_is_an_unmet_goal_with_the_best_point_written() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies")
            .join("quarter_car_a3.toml");
        let study = crate::study::Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let problem = study.optimisation.as_ref().expect("an optimisation");
        let mut r = super::super::run::run_mounts(&study, problem, &mut Quiet).unwrap();
        let message = "clarabel: Bad input data: A and b incompatible dimensions";
        r.main.outcome.termination = Termination::SubproblemFailed {
            message: message.into(),
        };
        let out = render(&r).unwrap();
        let why = out.unmet_goal.expect("exit 3");
        assert!(
            why.contains("subproblem failed") && why.contains(message),
            "{why}"
        );
        let file = |name: &str| {
            let (_, bytes) = out.files.iter().find(|(n, _)| n == name).expect(name);
            String::from_utf8(bytes.clone()).unwrap()
        };
        assert!(file("optimum.csv").contains("converged,0,"));
        let report = file("report.md");
        assert!(report.contains("Goal not reached") && report.contains(message));
    }

    #[test]
    fn a_cross_check_that_beats_the_main_solver_is_the_optimum_and_says_so() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies")
            .join("quarter_car_a3.toml");
        let study = crate::study::Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let problem = study.optimisation.as_ref().expect("an optimisation");
        let mut r = super::super::run::run_mounts(&study, problem, &mut Quiet).unwrap();
        assert_eq!(
            r.beaten_by, None,
            "the SLP's multi-start is the best of this run"
        );
        // The grid's design, made the better one: it must become the reported optimum.
        let grid = r
            .checks
            .iter()
            .position(|c| c.algorithm == crate::optimise::Algorithm::Grid)
            .expect("a grid cross-check");
        r.checks[grid].outcome.best.objective.value = 0.5 * r.main.outcome.best.objective.value;
        r.beaten_by = Some(grid);
        let out = render(&r).unwrap();
        assert!(
            out.warnings
                .iter()
                .any(|w| w.contains("grid found a better design")),
            "{:?}",
            out.warnings
        );
        let report = out
            .files
            .iter()
            .find(|(n, _)| n == "report.md")
            .map(|(_, b)| String::from_utf8(b.clone()).unwrap())
            .unwrap();
        assert!(report.contains("grid found a better design"));
        let x = r.checks[grid].outcome.best.x[0];
        assert!(out.console.contains(&sig(x, 4)), "{}", out.console);
    }
}
