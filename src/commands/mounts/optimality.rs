//! What the optimum is and why it is one: each variable's bound state, each constraint's
//! Lagrange multiplier in the objective's units per the constraint's, the KKT residual, the
//! multi-start's starts and basin count, and whether a cross-check beat the main solver.
//! Formatting only, from the [`MountsRun`].

use crate::model::{response_unit_under, LoadPoint};
use crate::optimise::evaluate::ConstraintValue;
use crate::optimise::kkt::Bound;
use crate::optimise::multistart::{Stop, BASIN_QUORUM, BASIN_RADIUS, BASIN_TOLERANCE};
use crate::optimise::problem::ConstraintKind;
use crate::report::markdown::Markdown;
use crate::report::table::{dimensionless, num, sig, unit_cell, Table};
use crate::study::Study;

pub use super::limit_state::{state_of, LimitState};
use super::run::MountsRun;

/// The unit of a constraint's value.
pub fn constraint_unit(study: &Study, kind: &ConstraintKind) -> String {
    match kind {
        ConstraintKind::Response {
            factor,
            probe,
            load_case,
            ..
        } => {
            // A road case's value is per unit road displacement (its amplitude is 1).
            let case = &study.load_cases[*load_case];
            if matches!(case.point, LoadPoint::Road(_)) {
                return if *factor == 1.0 {
                    response_unit_under(study.units, probe, case)
                } else {
                    format!("{}/{}", study.units.force(), study.units.length())
                };
            }
            if *factor != 1.0 {
                study.units.force().into()
            } else {
                amplitude_unit(study, probe)
            }
        }
        ConstraintKind::DampingFactor { .. } => "1".into(),
        ConstraintKind::Isolation { .. } => "Hz".into(),
    }
}

/// The unit of `probe`'s response per unit force times a force amplitude: the response's
/// own unit (lbf for a force, in for a displacement, in/s² for an acceleration).
pub fn amplitude_unit(study: &Study, probe: &crate::model::Probe) -> String {
    if probe.quantity == crate::model::Quantity::Force {
        return study.units.force().into();
    }
    let per_force = crate::model::probe::response_unit(study.units, probe);
    let f = format!("/{}", study.units.force());
    let unit = per_force.strip_suffix(&f).unwrap_or(&per_force);
    unit.trim_start_matches('(')
        .trim_end_matches(')')
        .to_string()
}

/// "at lower bound", "at upper bound" or "" for variable `i` of the optimum.
pub fn bound_text(r: &MountsRun, i: usize) -> &'static str {
    match r.kkt.as_ref().map(|k| k.bounds[i]) {
        Some(Bound::Lower) => "at lower bound",
        Some(Bound::Upper) => "at upper bound",
        _ => "",
    }
}

/// A constraint's limit in its own units: the g = value/limit − 1 (upper) or 1 − value/limit
/// (lower) normalisation that reproduces its normalised value.
pub fn limit_of(c: &ConstraintValue) -> f64 {
    let upper = c.value + c.margin;
    if ((c.value / upper - 1.0) - c.normalised).abs() <= 1e-9 * (1.0 + c.normalised.abs()) {
        upper
    } else {
        c.value - c.margin
    }
}

/// Constraint `i`'s multiplier at the optimum, objective units per unit of the constraint's
/// quantity: Σ μ f0 (per unit of g) over |limit|. `None` without a KKT solution.
pub fn multiplier(r: &MountsRun, i: usize) -> Option<f64> {
    let k = r.kkt.as_ref()?;
    let limit = limit_of(&r.best().constraints[i]).abs();
    Some(k.constraint_multipliers[i] / limit.max(f64::MIN_POSITIVE))
}

/// Constraint `i`'s state at the reported design.
pub fn limit_state(r: &MountsRun, i: usize) -> LimitState {
    state_of(&r.best().constraints[i], multiplier(r, i))
}

/// True when constraint `i` is at its limit at the reported design.
pub fn active(r: &MountsRun, i: usize) -> bool {
    matches!(limit_state(r, i), LimitState::Active(_))
}

/// Constraint `i`'s multiplier for people: "0 (slack)" for a constraint with room to its
/// limit (complementary slackness: its dual is zero up to the LP's round-off, which printed
/// as 1e-14 reads as a price), "active, multiplier 0" for one at its limit that costs
/// nothing, "violated" for one the design does not meet, "n/a" without a KKT solution.
pub fn multiplier_text(r: &MountsRun, i: usize) -> String {
    match limit_state(r, i) {
        LimitState::Slack => "0 (slack)".into(),
        LimitState::Violated => "violated (not met)".into(),
        LimitState::Active(None) => "active, n/a".into(),
        LimitState::Active(Some(0.0)) => "active, multiplier 0".into(),
        LimitState::Active(Some(m)) => sig(m, 3),
    }
}

/// Constraint `i`'s multiplier as optimum.csv writes it: the printed view's number (0 when
/// slack), empty without a KKT solution or when violated.
pub fn multiplier_value(r: &MountsRun, i: usize) -> Option<f64> {
    match limit_state(r, i) {
        LimitState::Slack => multiplier(r, i).map(|_| 0.0),
        LimitState::Active(m) => m,
        LimitState::Violated => None,
    }
}

/// The unit of constraint `i`'s multiplier.
pub fn multiplier_unit(r: &MountsRun, obj_unit: &str, i: usize) -> String {
    let unit = constraint_unit(r.study, &r.problem.constraints[i].kind);
    if dimensionless(&unit) {
        format!("{obj_unit} per unit")
    } else {
        format!("{obj_unit} per {unit}")
    }
}

/// The short table of stdout: variables with bound flags, constraints with margin and
/// multiplier, the KKT residual and the termination.
pub fn console_text(r: &MountsRun, obj_unit: &str) -> String {
    let best = r.best();
    let mut v = Table::new(&["variable", "optimum", "unit", "bound"]);
    for (i, var) in r.problem.variables.iter().enumerate() {
        v.push(vec![
            var.name.clone(),
            sig(best.x[i], 4),
            unit_cell(&var.unit),
            bound_text(r, i).into(),
        ]);
    }
    let mut text = v.to_text();
    if !r.problem.constraints.is_empty() {
        let mut c = Table::new(&["constraint", "value", "margin", "unit", "multiplier", "per"]);
        for (i, (con, cv)) in r
            .problem
            .constraints
            .iter()
            .zip(&best.constraints)
            .enumerate()
        {
            c.push(vec![
                con.name.clone(),
                sig(cv.value, 4),
                sig(cv.margin, 3),
                unit_cell(&constraint_unit(r.study, &con.kind)),
                multiplier_text(r, i),
                multiplier_unit(r, obj_unit, i),
            ]);
        }
        text.push_str(&c.to_text());
    }
    text.push_str(&format!("{}\n", summary_line(r, obj_unit)));
    text
}

/// KKT residual, termination and the multi-start's basin count, in one sentence.
fn summary_line(r: &MountsRun, obj_unit: &str) -> String {
    let run = r.best_run();
    let kkt = r
        .kkt
        .as_ref()
        .map_or("KKT residual n/a (no multiplier LP solution)".into(), |k| {
            format!(
                "KKT residual {} {obj_unit} per unit-cube length",
                sig(k.residual, 3)
            )
        });
    let starts = r.multistart.as_ref().map_or(String::new(), |m| {
        format!(
            "; {} of {} starts reached the best basin ({})",
            m.in_best_basin,
            m.runs.len(),
            stop_text(m.stop, r.problem.method.max_starts)
        )
    });
    format!(
        "{kkt}; {}: {}{starts}",
        run.algorithm.name(),
        run.outcome.termination
    )
}

/// Why the multi-start stopped adding starts, in words.
pub fn stop_text(stop: Stop, max_starts: usize) -> String {
    match stop {
        Stop::Quorum => {
            format!("stopped adding starts: {BASIN_QUORUM} reached it (budget {max_starts} starts)")
        }
        Stop::Budget => format!(
            "budget of {max_starts} starts spent before {BASIN_QUORUM} reached it: the best \
             basin may not be the global one"
        ),
        Stop::Fixed => "a fixed set of starts".into(),
    }
}

/// Variable `i`'s bound multiplier in objective units per the variable's own unit (the
/// objective's gain per unit of the bound moved outward): the KKT's multiplier per
/// unit-cube length over dx/du at the bound (upper − lower on a linear axis, x ln(upper/lower)
/// on a log one). `None` when free or without a KKT solution.
pub fn bound_multiplier(r: &MountsRun, i: usize) -> Option<f64> {
    let k = r.kkt.as_ref()?;
    let v = &r.problem.variables[i];
    let at = match k.bounds[i] {
        Bound::Free => return None,
        Bound::Lower => v.lower,
        Bound::Upper => v.upper,
    };
    let dx_du = if v.log {
        at * (v.upper / v.lower).ln()
    } else {
        v.upper - v.lower
    };
    Some(k.bound_multipliers[i] / dx_du.abs().max(f64::MIN_POSITIVE))
}

/// The unit of variable `i`'s bound multiplier: objective units per the variable's unit.
pub fn bound_multiplier_unit(r: &MountsRun, obj_unit: &str, i: usize) -> String {
    let unit = &r.problem.variables[i].unit;
    if dimensionless(unit) {
        format!("{obj_unit} per unit")
    } else {
        format!("{obj_unit} per {unit}")
    }
}

/// Optimum.csv's added columns (at_bound, multiplier, multiplier_unit) for variable `i`.
pub fn variable_columns(r: &MountsRun, obj_unit: &str, i: usize) -> Vec<String> {
    let bound = match r.kkt.as_ref().map(|k| k.bounds[i]) {
        Some(Bound::Lower) => "lower",
        Some(Bound::Upper) => "upper",
        _ => "",
    };
    match bound_multiplier(r, i) {
        Some(m) => vec![bound.into(), num(m), bound_multiplier_unit(r, obj_unit, i)],
        None => vec![bound.into(), String::new(), String::new()],
    }
}

/// Optimum.csv's added columns for constraint `i`.
pub fn constraint_columns(r: &MountsRun, obj_unit: &str, i: usize) -> Vec<String> {
    vec![
        String::new(),
        multiplier_value(r, i).map_or(String::new(), num),
        multiplier_unit(r, obj_unit, i),
    ]
}

/// "variables (mount_stiffness_front, …)": which value is which in a table's list column.
pub fn variables_header(r: &MountsRun) -> String {
    let names: Vec<&str> = r
        .problem
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    format!("variables ({})", names.join(", "))
}

/// The report's section: KKT, the starts, and a cross-check that beat the main solver.
pub fn section(r: &MountsRun, obj_unit: &str, md: &mut Markdown) {
    md.heading("Optimality");
    if let Some(i) = r.beaten_by {
        md.para(&beaten_text(r, i));
    }
    md.para(&format!(
        "{}. Multipliers come from clarabel's duals of the SLP's linear subproblem solved at the \
         optimum with a trust radius of 10⁻³ (unit cube): a constraint's multiplier is what the \
         objective would gain per unit of its limit relaxed (objective units per the \
         constraint's); a residual near zero says the optimum is a first-order KKT point.",
        summary_line(r, obj_unit)
    ));
    if let Some(ms) = &r.multistart {
        let variables = variables_header(r);
        let mut t = Table::new(&[
            "start",
            "objective",
            "feasible",
            "evaluations",
            "termination",
            &variables,
        ]);
        for run in &ms.runs {
            match &run.outcome {
                Ok(o) => t.push(vec![
                    run.kind.to_string(),
                    sig(o.best.objective.value, 5),
                    o.best.feasible().to_string(),
                    o.evaluations.to_string(),
                    o.termination.to_string(),
                    o.best
                        .x
                        .iter()
                        .map(|v| sig(*v, 4))
                        .collect::<Vec<_>>()
                        .join(", "),
                ]),
                Err(e) => t.push(vec![
                    run.kind.to_string(),
                    String::new(),
                    String::new(),
                    String::new(),
                    format!("start failed: {e}"),
                    String::new(),
                ]),
            }
        }
        md.para(&format!(
            "Multi-start: {} from {} starts (the study's start, the as-built design and Latin \
             hypercubes seeded from {}: a first batch of {}, then batches of {} while fewer than \
             {BASIN_QUORUM} starts had reached the best basin), {} evaluations in all; best from \
             the {}; {} reached the best basin (feasible, objective within {} relative and the \
             design within {} of the best on every unit-cube axis); {}.",
            r.main.algorithm.name(),
            ms.runs.len(),
            r.problem.method.seed,
            r.problem.method.starts,
            r.problem.method.starts,
            ms.evaluations(),
            ms.runs[ms.best].kind,
            ms.in_best_basin,
            sig(BASIN_TOLERANCE, 1),
            sig(BASIN_RADIUS, 1),
            stop_text(ms.stop, r.problem.method.max_starts),
        ));
        md.table(&t);
    }
}

/// The sentence that says a cross-check beat the main solver (also on stderr).
pub fn beaten_text(r: &MountsRun, i: usize) -> String {
    let check = &r.checks[i];
    format!(
        "The cross-check {} found a better design (objective {}) than {} (objective {}): it is \
         the reported optimum.",
        check.algorithm.name(),
        sig(check.outcome.best.objective.value, 5),
        r.main.algorithm.name(),
        sig(r.main.outcome.best.objective.value, 5)
    )
}
