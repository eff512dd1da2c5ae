//! What the robust optimum is and why it is one: each variable's bound state, each robust
//! constraint's value and margin in the constraint's own units with its Lagrange multiplier
//! (objective units per the constraint's), the KKT residual and the termination — the
//! nominal optimum's optimality statement, for the robust problem. Formatting only, from the
//! robust run's [`Kkt`] (clarabel's duals of the robust SLP's subproblem) and search, and
//! the constraints' units and limits the caller takes from the nominal report (this file
//! imports neither that report nor the robust run's, so no import circle forms).
//!
//! A robust constraint is the normalised g of each scenario (g = value/limit − 1 for an upper
//! limit, 1 − value/limit for a lower one) taken at its worst or at mean + z_R·σ; the limit
//! does not depend on θ, so the robust value in the constraint's units is limit·(1 ± g), its
//! margin −limit·g, and relaxing the limit by δ moves g by δ/|limit| to first order (every
//! scenario's g moves alike): the multiplier per unit of limit is Σμ·f0/|limit|.

use crate::optimise::evaluate::Evaluation;
use crate::optimise::kkt::{Bound, Kkt};
use crate::optimise::problem::Problem;
use crate::optimise::robust::frf::FrfScenario;
use crate::optimise::robust::search::RobustSearch;
use crate::optimise::robust::RobustDesign;
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::study::Study;

/// What the robust report sets the robust optimum beside (the nominal run's study, problem
/// and optimum) and each constraint's unit and limit as the nominal report states them.
pub struct Nominal<'a> {
    /// The study.
    pub study: &'a Study,
    /// Its problem.
    pub problem: &'a Problem,
    /// The nominal optimum.
    pub best: &'a Evaluation,
    /// Each constraint's unit.
    pub constraint_units: Vec<String>,
    /// Each constraint's limit, in its unit.
    pub limits: Vec<f64>,
}

/// The robust optimum's search and its multipliers.
pub struct RobustOptimum<'a> {
    /// Multipliers and KKT residual (`None` without a multiplier LP solution).
    pub kkt: Option<&'a Kkt>,
    /// The screening and polish.
    pub search: &'a RobustSearch<FrfScenario>,
}

impl RobustOptimum<'_> {
    fn best(&self) -> &RobustDesign<FrfScenario> {
        self.search.best()
    }
}

/// Constraint `i`'s limit (its own units) and whether it is an upper one.
fn limit(r: &Nominal, i: usize) -> (f64, bool) {
    let c = &r.best.constraints[i];
    let l = r.limits[i];
    (l, l == c.value + c.margin)
}

/// Robust constraint `i` (normalised value `g`) in the constraint's units: (value, margin).
pub fn in_units(r: &Nominal, i: usize, g: f64) -> (f64, f64) {
    let (l, upper) = limit(r, i);
    let value = if upper { l * (1.0 + g) } else { l * (1.0 - g) };
    (value, -l.abs() * g)
}

/// Robust constraint `i`'s multiplier, objective units per unit of the constraint's quantity.
pub fn multiplier(r: &Nominal, kkt: &Kkt, i: usize) -> f64 {
    kkt.constraint_multipliers[i] / limit(r, i).0.abs().max(f64::MIN_POSITIVE)
}

/// Robust constraint `i`'s multiplier for people (normalised value `g`): "0 (slack)" where
/// the constraint has room to its limit (its dual is zero up to the LP's round-off), as the
/// nominal table prints it; "n/a" without a multiplier LP solution.
fn multiplier_text(r: &Nominal, rr: &RobustOptimum, i: usize, g: f64) -> String {
    match rr.kkt.as_ref() {
        None => "n/a".into(),
        Some(_) if g < -1e-6 => "0 (slack)".into(),
        Some(k) => sig(multiplier(r, k, i), 3),
    }
}

/// The unit of constraint `i`'s multiplier.
pub fn multiplier_unit(r: &Nominal, obj_unit: &str, i: usize) -> String {
    format!("{obj_unit} per {}", r.constraint_units[i])
}

/// The unit of a bound multiplier.
pub fn bound_multiplier_unit(obj_unit: &str) -> String {
    format!("{obj_unit} per unit-cube length")
}

/// "lower", "upper" or "" for variable `i` of the robust optimum.
pub fn bound_word(rr: &RobustOptimum, i: usize) -> &'static str {
    match rr.kkt.map(|k| k.bounds[i]) {
        Some(Bound::Lower) => "lower",
        Some(Bound::Upper) => "upper",
        _ => "",
    }
}

/// robust.csv's added columns (at_bound, multiplier, multiplier_unit) of variable `i`.
pub fn variable_columns(rr: &RobustOptimum, obj_unit: &str, i: usize) -> [String; 3] {
    let bound = bound_word(rr, i);
    match (rr.kkt, bound.is_empty()) {
        (Some(k), false) => [
            bound.into(),
            num(k.bound_multipliers[i]),
            bound_multiplier_unit(obj_unit),
        ],
        _ => Default::default(),
    }
}

/// robust.csv's added columns of constraint `i`'s robust-value row.
pub fn constraint_columns(
    r: &Nominal,
    rr: &RobustOptimum,
    obj_unit: &str,
    i: usize,
) -> [String; 3] {
    match rr.kkt {
        Some(k) => [
            String::new(),
            num(multiplier(r, k, i)),
            multiplier_unit(r, obj_unit, i),
        ],
        None => Default::default(),
    }
}

/// KKT residual, termination and the basin count of the robust SLP, in one sentence.
pub fn summary_line(rr: &RobustOptimum, obj_unit: &str) -> String {
    let kkt = rr
        .kkt
        .as_ref()
        .map_or("KKT residual n/a (no multiplier LP solution)".into(), |k| {
            format!(
                "KKT residual {} {}",
                sig(k.residual, 3),
                bound_multiplier_unit(obj_unit)
            )
        });
    let s = &rr.search.screening;
    format!(
        "{kkt}; robust SLP: {}; {} of {} starts reached the best basin{}",
        rr.search.best_outcome().termination,
        s.in_best_basin,
        s.runs.len(),
        if rr.search.polish.is_some() {
            " of the corners-only screening"
        } else {
            ""
        }
    )
}

/// The table of the robust optimum's constraints: robust value and margin in the
/// constraint's units, multiplier and its unit.
pub fn constraints_table(r: &Nominal, rr: &RobustOptimum, obj_unit: &str) -> Table {
    let mut t = Table::new(&[
        "robust constraint",
        "value",
        "margin",
        "unit",
        "multiplier",
        "per",
    ]);
    for (i, (con, g)) in r
        .problem
        .constraints
        .iter()
        .zip(&rr.best().constraints)
        .enumerate()
    {
        let (value, margin) = in_units(r, i, g.value());
        t.push(vec![
            con.name.clone(),
            sig(value, 4),
            sig(margin, 3),
            r.constraint_units[i].clone(),
            multiplier_text(r, rr, i, g.value()),
            multiplier_unit(r, obj_unit, i),
        ]);
    }
    t
}

/// The report's paragraph and table on the robust optimum's optimality.
pub fn section(r: &Nominal, rr: &RobustOptimum, obj_unit: &str, md: &mut Markdown) {
    let on_bounds: Vec<String> = r
        .problem
        .variables
        .iter()
        .enumerate()
        .filter(|(i, _)| !bound_word(rr, *i).is_empty())
        .map(|(i, v)| format!("{} at its {} bound", v.name, bound_word(rr, i)))
        .collect();
    md.para(&format!(
        "Optimality of the robust optimum: {}. {} Multipliers come from clarabel's duals of \
         the robust SLP's linear subproblem (every scenario's points as rows) solved at the \
         robust optimum with a trust radius of 10⁻³ (unit cube): what the robust objective \
         would gain per unit of a limit relaxed, in objective units per the constraint's.",
        summary_line(rr, obj_unit),
        if on_bounds.is_empty() {
            "No variable is on a bound.".to_string()
        } else {
            format!("{}.", on_bounds.join(", "))
        }
    ));
    if !r.problem.constraints.is_empty() {
        md.table(&constraints_table(r, rr, obj_unit));
    }
}
