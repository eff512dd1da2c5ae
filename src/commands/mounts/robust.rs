//! `[robust]` in `optimise mounts`: the robust optimum beside the nominal one and the Monte
//! Carlo check of both. [`run`] computes a typed [`RobustRun`] (the robust optimum of
//! [`crate::optimise::robust::search`] from the main solver's starts);
//! [`render`] writes robust.csv, the report's "Robust design" section and the stdout table.
//!
//! robust.csv columns: `name, statistic, nominal_optimum, robust_optimum, unit`. Variables
//! have statistic `value`; the objective and each constraint have `nominal_parameters` (θ
//! at nominal), the formulation's robust value (`worst_case` or `mean_plus_k_sigma`) and the
//! Monte Carlo rows `mc_mean`, `mc_sigma`, `mc_p05`, `mc_p95`; each constraint also has
//! `mc_reliability` (fraction of draws with g ≤ 0) and `stated_reliability`; the columns
//! `nominal_ci95_low, nominal_ci95_high, robust_ci95_low, robust_ci95_high` after the added
//! ones hold the 95 % Wilson score interval of each `mc_reliability` (empty elsewhere). Constraints are
//! normalised, g = value/limit − 1 (≤ 0 is feasible). Added columns `at_bound, multiplier,
//! multiplier_unit` state the robust optimum's optimality ([`super::robust_optimality`]): a
//! variable's bound and bound multiplier on its `value` row, a constraint's Lagrange
//! multiplier on its robust row; each constraint's robust value and margin in its own units
//! are the rows `robust_value` and `robust_margin`, and `optimality` rows give the KKT
//! residual and whether the robust SLP converged.

use crate::optimise::evaluate::Evaluator;
use crate::optimise::kkt::{kkt, Kkt};
use crate::optimise::multistart::StartKind;
use crate::optimise::robust::frf::{FrfScenario, UncertainFrf};
use crate::optimise::robust::search::{robust_optimum, RobustSearch};
use crate::optimise::robust::wilson::{wilson_interval, RELIABILITY_CONFIDENCE};
use crate::optimise::robust::{
    monte_carlo, Formulation, MonteCarlo, ParameterTarget, Robust, RobustDesign, RobustSettings,
    Scatter, Spread, MONTE_CARLO_SAMPLES,
};
use crate::optimise::sqp::Slp;
use crate::optimise::{Evaluation, SmoothProblem};
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;

use super::super::JobError;
use super::robust_optimality as optimality;

pub use super::robust_optimality::Nominal;

/// A robust design's record.
pub type Design = RobustDesign<FrfScenario>;

/// Everything the robust part of the run computed.
#[derive(Clone, Debug)]
pub struct RobustRun {
    /// The settings.
    pub settings: RobustSettings,
    /// The robust SLP's screening and polish.
    pub search: RobustSearch<FrfScenario>,
    /// The robust formulation at the nominal optimum.
    pub at_nominal: Design,
    /// The nominal problem (θ = 1) at the robust optimum.
    pub nominal_at_robust: Evaluation,
    /// Monte Carlo of the nominal optimum.
    pub mc_nominal: MonteCarlo,
    /// Monte Carlo of the robust optimum.
    pub mc_robust: MonteCarlo,
    /// The reliability the formulation states per constraint.
    pub stated_reliability: f64,
    /// Multipliers and KKT residual of the robust problem at the robust optimum (`None` when
    /// clarabel returns no solution of the multiplier LP).
    pub kkt: Option<Kkt>,
}

impl RobustRun {
    /// The robust optimum.
    pub fn best(&self) -> &Design {
        self.search.best()
    }

    /// The robust optimum's search and multipliers, for [`optimality`].
    fn optimum(&self) -> optimality::RobustOptimum<'_> {
        optimality::RobustOptimum {
            kkt: self.kkt.as_ref(),
            search: &self.search,
        }
    }
}

/// The robust optimisation of `ev`'s problem from `starts`, and the Monte Carlo checks of it
/// and of the nominal optimum `nominal`.
pub fn run(
    ev: &Evaluator,
    settings: &RobustSettings,
    nominal: &Evaluation,
    starts: Vec<(StartKind, Vec<f64>)>,
) -> Result<RobustRun, JobError> {
    let uncertain = UncertainFrf {
        space: ev.space.clone(),
        targets: settings
            .parameters
            .iter()
            .map(|p| p.target.clone())
            .collect(),
    };
    let robust = Robust::new(
        &uncertain,
        settings.uncertain(),
        settings.formulation.clone(),
    )?;
    let method = &ev.space.problem.method;
    let slp = Slp {
        tolerance: method.tolerance,
        max_iterations: method.max_iterations,
    };
    let u_nominal = ev.space.to_unit(&nominal.x);
    let params = settings.uncertain();
    let seed = settings.check_seed;
    // The nominal optimum's check does not wait for the robust one: both at once.
    let (search, mc_nominal) = rayon::join(
        || robust_optimum(&robust, &slp, starts),
        || monte_carlo(&uncertain, &u_nominal, &params, MONTE_CARLO_SAMPLES, seed),
    );
    let (search, mc_nominal) = (search?, mc_nominal?);
    let kkt = kkt(&robust, search.best())?;
    let at_nominal = robust.evaluate_unit(&u_nominal)?;
    let u_robust = search.best().u.clone();
    let nominal_at_robust = ev.evaluate(&ev.space.to_physical(&u_robust))?;
    let mc_robust = monte_carlo(&uncertain, &u_robust, &params, MONTE_CARLO_SAMPLES, seed)?;
    Ok(RobustRun {
        settings: settings.clone(),
        stated_reliability: robust.stated_reliability(),
        search,
        at_nominal,
        nominal_at_robust,
        mc_nominal,
        mc_robust,
        kkt,
    })
}

/// The formulation's name as written in a study (the robust rows' statistic).
fn statistic(f: &Formulation) -> &'static str {
    match f {
        Formulation::WorstCase { .. } => "worst_case",
        Formulation::MeanPlusKSigma { .. } => "mean_plus_k_sigma",
    }
}

fn formulation_text(rr: &RobustRun) -> String {
    let n = rr.settings.parameters.len();
    match &rr.settings.formulation {
        Formulation::WorstCase { k } => format!(
            "worst case over the scatter box of {n} parameters ({} corners plus an inner compass \
             search from each function's worst corner; normal parameters over mean ± {k}σ); \
             each constraint holds with reliability 1 inside the box, whose probability is {}",
            1usize << n,
            sig(rr.stated_reliability, 6)
        ),
        Formulation::MeanPlusKSigma {
            k,
            reliability,
            samples,
            seed,
        } => format!(
            "objective mean + {k}σ, each constraint at mean + z_R σ ≤ limit with R = {reliability} \
             (normal approximation of the chance constraint), over {samples} fixed Latin-hypercube \
             samples (seed {seed}, common random numbers)"
        ),
    }
}

/// How the robust optimum was found: the screening and the polish.
fn search_text(rr: &RobustRun) -> String {
    let s = &rr.search.screening;
    match &rr.search.polish {
        None => format!(
            "The robust optimum is the best of a multi-start SLP ({} starts, {} of them in the \
             best basin, {} robust designs evaluated) on the robust problem, whose values at a \
             design are the functions' robust values.",
            s.runs.len(),
            s.in_best_basin,
            s.evaluations()
        ),
        Some(p) => format!(
            "The robust optimum is found in two phases: a multi-start SLP on the worst case over \
             the {} corners alone (starts: {}; in the best basin: {}; design evaluations: {}), \
             then the SLP on the full worst case (corners plus the inner search) from the \
             screening's distinct end points (end points: {}; design evaluations: {}); the best \
             of the latter is the robust optimum. \
             The corners alone give a lower bound of the full worst case (equal where every \
             function is monotone in θ over the box); only fully evaluated designs compete. Both \
             phases linearise in epigraph form: every scenario's points are rows of the minimax \
             LP.",
            1usize << rr.settings.parameters.len(),
            s.runs.len(),
            s.in_best_basin,
            s.evaluations(),
            p.runs.len(),
            p.evaluations()
        ),
    }
}

fn scatter_text(s: &Scatter) -> String {
    match s {
        Scatter::Uniform { half_width } => format!("uniform ±{} %", sig(half_width * 100.0, 4)),
        Scatter::Normal { sigma } => format!("normal, σ = {} %", sig(sigma * 100.0, 4)),
    }
}

fn target_text(r: &Nominal, t: &ParameterTarget) -> String {
    let names = |cs: &[usize]| {
        cs.iter()
            .map(|&c| r.study.network.connectors[c].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match t {
        ParameterTarget::Stiffness(cs) => format!("stiffness of {}", names(cs)),
        ParameterTarget::Damping(cs) => format!("damping rate of {}", names(cs)),
        ParameterTarget::Variable(j) => format!("design variable {}", r.problem.variables[*j].name),
    }
}

/// One robust.csv row: name, statistic, nominal optimum, robust optimum, unit, and the added
/// columns at_bound, multiplier, multiplier_unit (empty unless given).
fn push(out: &mut Vec<Vec<String>>, name: &str, s: &str, a: f64, b: f64, unit: &str) {
    out.push(vec![name.into(), s.into(), num(a), num(b), unit.into()]);
    out.last_mut()
        .expect("just pushed")
        .extend([String::new(), String::new(), String::new()]);
}

/// The added columns of the last row.
fn added(out: &mut [Vec<String>], columns: [String; 3]) {
    if let Some(row) = out.last_mut() {
        row.truncate(5);
        row.extend(columns);
    }
}

/// The 95 % Wilson score intervals of the last row's two reliabilities (nominal, robust), in
/// the columns after the added ones.
fn interval_columns(out: &mut [Vec<String>], a: f64, b: f64, n_a: usize, n_b: usize) {
    let ends = |p: f64, n: usize| {
        wilson_interval(p, n, RELIABILITY_CONFIDENCE).map_or([String::new(), String::new()], |i| {
            [num(i.low), num(i.high)]
        })
    };
    if let Some(row) = out.last_mut() {
        row.truncate(8);
        row.extend(ends(a, n_a));
        row.extend(ends(b, n_b));
    }
}

/// `p` with its 95 % Wilson interval, for the report's and stdout's tables.
fn with_interval(p: f64, samples: usize) -> String {
    match wilson_interval(p, samples, RELIABILITY_CONFIDENCE) {
        Some(i) => format!("{} [{}, {}]", sig(p, 4), sig(i.low, 4), sig(i.high, 4)),
        None => sig(p, 4),
    }
}

/// The Monte Carlo rows of one function.
fn spread(out: &mut Vec<Vec<String>>, name: &str, a: &Spread, b: &Spread, unit: &str) {
    push(out, name, "mc_mean", a.mean, b.mean, unit);
    push(out, name, "mc_sigma", a.sigma, b.sigma, unit);
    push(out, name, "mc_p05", a.p05, b.p05, unit);
    push(out, name, "mc_p95", a.p95, b.p95, unit);
}

/// The rows of robust.csv (see the module's doc).
fn rows(r: &Nominal, rr: &RobustRun, obj_unit: &str) -> Vec<Vec<String>> {
    let best = rr.best();
    let stat = statistic(&rr.settings.formulation);
    let nominal = r.best;
    let mut out = Vec::new();
    let xr = &rr.nominal_at_robust.x;
    for (i, v) in r.problem.variables.iter().enumerate() {
        push(&mut out, &v.name, "value", nominal.x[i], xr[i], &v.unit);
        added(
            &mut out,
            optimality::variable_columns(&rr.optimum(), obj_unit, i),
        );
    }
    let (mn, mr) = (&rr.mc_nominal, &rr.mc_robust);
    let (o, u) = ("objective", obj_unit);
    let at_robust = &rr.nominal_at_robust;
    push(
        &mut out,
        o,
        "nominal_parameters",
        nominal.objective.value,
        at_robust.objective.value,
        u,
    );
    let (a, b) = (rr.at_nominal.objective.value(), best.objective.value());
    push(&mut out, o, stat, a, b, u);
    spread(&mut out, o, &mn.objective, &mr.objective, u);
    let g = "1 (g = value/limit − 1)";
    for (i, c) in r.problem.constraints.iter().enumerate() {
        let n = &c.name;
        let (a, b) = (
            nominal.constraints[i].normalised,
            at_robust.constraints[i].normalised,
        );
        push(&mut out, n, "nominal_parameters", a, b, g);
        let (a, b) = (
            rr.at_nominal.constraints[i].value(),
            best.constraints[i].value(),
        );
        push(&mut out, n, stat, a, b, g);
        added(
            &mut out,
            optimality::constraint_columns(r, &rr.optimum(), obj_unit, i),
        );
        let unit = &r.constraint_units[i];
        let ((va, ma), (vb, mb)) = (optimality::in_units(r, i, a), optimality::in_units(r, i, b));
        push(&mut out, n, "robust_value", va, vb, unit);
        push(&mut out, n, "robust_margin", ma, mb, unit);
        spread(&mut out, n, &mn.constraints[i].1, &mr.constraints[i].1, g);
        let (a, b) = (mn.constraints[i].0, mr.constraints[i].0);
        push(&mut out, n, "mc_reliability", a, b, "1");
        interval_columns(&mut out, a, b, rr.mc_nominal.samples, rr.mc_robust.samples);
        let sr = rr.stated_reliability;
        push(&mut out, n, "stated_reliability", sr, sr, "1");
    }
    if let Some(k) = &rr.kkt {
        let unit = optimality::bound_multiplier_unit(obj_unit);
        push(
            &mut out,
            "optimality",
            "kkt_residual",
            f64::NAN,
            k.residual,
            &unit,
        );
    }
    let converged = rr.search.best_outcome().converged();
    push(
        &mut out,
        "optimality",
        "converged",
        f64::NAN,
        f64::NAN,
        "bool",
    );
    out.last_mut().expect("just pushed")[3] = if converged { "1" } else { "0" }.into();
    out
}

/// robust.csv and the report's section; returns the stdout table.
pub fn render(
    r: &Nominal,
    rr: &RobustRun,
    obj_unit: &str,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> String {
    let rows = rows(r, rr, obj_unit);
    let mut csv = Table::new(&[
        "name",
        "statistic",
        "nominal_optimum",
        "robust_optimum",
        "unit",
        "at_bound",
        "multiplier",
        "multiplier_unit",
        "nominal_ci95_low",
        "nominal_ci95_high",
        "robust_ci95_low",
        "robust_ci95_high",
    ]);
    let mut side = Table::new(&[
        "quantity",
        "statistic",
        "nominal optimum",
        "robust optimum",
        "unit",
    ]);
    for row in &rows {
        let mut full = row.clone();
        full.resize(12, String::new());
        csv.push(full);
        let cell = |s: &str| s.parse::<f64>().map_or(s.to_string(), |x| sig(x, 5));
        let (a, b) = if row[1] == "mc_reliability" {
            let p = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
            (
                with_interval(p(&row[2]), rr.mc_nominal.samples),
                with_interval(p(&row[3]), rr.mc_robust.samples),
            )
        } else {
            (cell(&row[2]), cell(&row[3]))
        };
        side.push(vec![
            row[0].clone(),
            row[1].replace('_', " "),
            a,
            b,
            row[4].clone(),
        ]);
    }
    out.file("robust.csv", csv.to_csv());
    md.heading("Robust design");
    md.para(&format!(
        "Formulation: {}. {} The Monte Carlo check draws {} fresh samples (seed {}, plain \
         random, the parameters' own distributions, not truncated to the box) at both optima.",
        formulation_text(rr),
        search_text(rr),
        rr.mc_robust.samples,
        rr.mc_robust.seed
    ));
    let mut pt = Table::new(&["parameter", "scatters", "distribution", "worst-case box"]);
    let k = match rr.settings.formulation {
        Formulation::WorstCase { k } | Formulation::MeanPlusKSigma { k, .. } => k,
    };
    for p in &rr.settings.parameters {
        let (lo, hi) = p.parameter.bounds(k);
        pt.push(vec![
            p.parameter.name.clone(),
            target_text(r, &p.target),
            scatter_text(&p.parameter.scatter),
            format!("× [{}, {}]", sig(lo, 4), sig(hi, 4)),
        ]);
    }
    md.table(&pt);
    md.para("Nominal and robust optimum side by side (constraints as g = value/limit − 1: ≤ 0 is feasible; `mc` rows from the Monte Carlo check; each MC reliability is followed by its 95 % Wilson score confidence interval in brackets):");
    md.table(&side);
    optimality::section(r, &rr.optimum(), obj_unit, md);
    if !rr.best().constraints.iter().all(|c| c.value() <= 1e-9) {
        md.para("**The robust optimum violates a robust constraint: no design meets the limits under this scatter.**");
        out.warnings
            .push("robust design: no design meets every robust constraint".into());
    }
    console(r, rr, obj_unit)
}

fn console(r: &Nominal, rr: &RobustRun, obj_unit: &str) -> String {
    let best = rr.best();
    let mut t = Table::new(&["robust", "nominal optimum", "robust optimum", "bound"]);
    for (i, v) in r.problem.variables.iter().enumerate() {
        let bound = optimality::bound_word(&rr.optimum(), i);
        t.push(vec![
            v.name.clone(),
            sig(r.best.x[i], 4),
            sig(rr.nominal_at_robust.x[i], 4),
            if bound.is_empty() {
                String::new()
            } else {
                format!("at {bound} bound")
            },
        ]);
    }
    let stat = statistic(&rr.settings.formulation).replace('_', " ");
    t.push(vec![
        format!("objective, {stat}"),
        sig(rr.at_nominal.objective.value(), 5),
        sig(best.objective.value(), 5),
        String::new(),
    ]);
    t.push(vec![
        "objective, MC mean ± σ".into(),
        format!(
            "{} ± {}",
            sig(rr.mc_nominal.objective.mean, 4),
            sig(rr.mc_nominal.objective.sigma, 2)
        ),
        format!(
            "{} ± {}",
            sig(rr.mc_robust.objective.mean, 4),
            sig(rr.mc_robust.objective.sigma, 2)
        ),
        String::new(),
    ]);
    for (i, c) in r.problem.constraints.iter().enumerate() {
        t.push(vec![
            format!("{}, MC reliability [95 % Wilson]", c.name),
            with_interval(rr.mc_nominal.constraints[i].0, rr.mc_nominal.samples),
            with_interval(rr.mc_robust.constraints[i].0, rr.mc_robust.samples),
            String::new(),
        ]);
    }
    let constraints = if r.problem.constraints.is_empty() {
        String::new()
    } else {
        optimality::constraints_table(r, &rr.optimum(), obj_unit).to_text()
    };
    format!(
        "\nrobust design ({} of {} parameters; stated reliability {}; {} Monte Carlo samples):\n{}{}{}\n",
        statistic(&rr.settings.formulation),
        rr.settings.parameters.len(),
        sig(rr.stated_reliability, 5),
        rr.mc_robust.samples,
        t.to_text(),
        constraints,
        optimality::summary_line(&rr.optimum(), obj_unit)
    )
}
