//! `[robust]` in `optimise mounts`: the robust optimum beside the nominal one and the Monte
//! Carlo check of both. [`run`] computes a typed [`RobustRun`] (multi-start SLP on the
//! robust formulation of [`crate::optimise::robust`], the same starts as the main solver);
//! [`render`] writes robust.csv, the report's "Robust design" section and the stdout table.
//!
//! robust.csv columns: `name, statistic, nominal_optimum, robust_optimum, unit`. Variables
//! have statistic `value`; the objective and each constraint have `nominal_parameters` (θ
//! at nominal), the formulation's robust value (`worst_case` or `mean_plus_k_sigma`) and the
//! Monte Carlo rows `mc_mean`, `mc_sigma`, `mc_p05`, `mc_p95`; each constraint also has
//! `mc_reliability` (fraction of draws with g ≤ 0) and `stated_reliability`. Constraints are
//! normalised, g = value/limit − 1 (≤ 0 is feasible).

use crate::optimise::evaluate::Evaluator;
use crate::optimise::multistart::{multistart, MultiStart, StartKind};
use crate::optimise::robust::frf::{FrfScenario, UncertainFrf};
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
use super::run::MountsRun;

/// A robust design's record.
pub type Design = RobustDesign<FrfScenario>;

/// Everything the robust part of the run computed.
#[derive(Clone, Debug)]
pub struct RobustRun {
    /// The settings.
    pub settings: RobustSettings,
    /// Every start of the robust SLP.
    pub multistart: MultiStart<Design>,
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
}

impl RobustRun {
    /// The robust optimum.
    pub fn best(&self) -> &Design {
        &self.multistart.best_outcome.best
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
    let ms = multistart(&robust, &slp, starts)?;
    let u_nominal = ev.space.to_unit(&nominal.x);
    let at_nominal = robust.evaluate_unit(&u_nominal)?;
    let u_robust = ms.best_outcome.best.u.clone();
    let nominal_at_robust = ev.evaluate(&ev.space.to_physical(&u_robust))?;
    let params = settings.uncertain();
    let seed = settings.check_seed;
    let mc_nominal = monte_carlo(&uncertain, &u_nominal, &params, MONTE_CARLO_SAMPLES, seed)?;
    let mc_robust = monte_carlo(&uncertain, &u_robust, &params, MONTE_CARLO_SAMPLES, seed)?;
    Ok(RobustRun {
        settings: settings.clone(),
        stated_reliability: robust.stated_reliability(),
        multistart: ms,
        at_nominal,
        nominal_at_robust,
        mc_nominal,
        mc_robust,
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

fn scatter_text(s: &Scatter) -> String {
    match s {
        Scatter::Uniform { half_width } => format!("uniform ±{} %", sig(half_width * 100.0, 4)),
        Scatter::Normal { sigma } => format!("normal, σ = {} %", sig(sigma * 100.0, 4)),
    }
}

fn target_text(r: &MountsRun, t: &ParameterTarget) -> String {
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

/// The rows of robust.csv: (name, statistic, nominal optimum, robust optimum, unit).
fn rows(r: &MountsRun, rr: &RobustRun, obj_unit: &str) -> Vec<[String; 5]> {
    let best = rr.best();
    let stat = statistic(&rr.settings.formulation);
    let nominal = r.best();
    let mut out = Vec::new();
    let mut row = |name: &str, s: &str, a: f64, b: f64, unit: &str| {
        out.push([name.into(), s.into(), num(a), num(b), unit.into()]);
    };
    let xr = &rr.nominal_at_robust.x;
    for (i, v) in r.problem.variables.iter().enumerate() {
        row(&v.name, "value", nominal.x[i], xr[i], &v.unit);
    }
    let spread = |row: &mut dyn FnMut(&str, &str, f64, f64, &str),
                  name: &str,
                  a: &Spread,
                  b: &Spread,
                  unit: &str| {
        row(name, "mc_mean", a.mean, b.mean, unit);
        row(name, "mc_sigma", a.sigma, b.sigma, unit);
        row(name, "mc_p05", a.p05, b.p05, unit);
        row(name, "mc_p95", a.p95, b.p95, unit);
    };
    let (mn, mr) = (&rr.mc_nominal, &rr.mc_robust);
    row(
        "objective",
        "nominal_parameters",
        nominal.objective.value,
        rr.nominal_at_robust.objective.value,
        obj_unit,
    );
    row(
        "objective",
        stat,
        rr.at_nominal.objective.value(),
        best.objective.value(),
        obj_unit,
    );
    spread(
        &mut row,
        "objective",
        &mn.objective,
        &mr.objective,
        obj_unit,
    );
    let g = "1 (g = value/limit − 1)";
    for (i, c) in r.problem.constraints.iter().enumerate() {
        row(
            &c.name,
            "nominal_parameters",
            nominal.constraints[i].normalised,
            rr.nominal_at_robust.constraints[i].normalised,
            g,
        );
        row(
            &c.name,
            stat,
            rr.at_nominal.constraints[i].value(),
            best.constraints[i].value(),
            g,
        );
        spread(
            &mut row,
            &c.name,
            &mn.constraints[i].1,
            &mr.constraints[i].1,
            g,
        );
        row(
            &c.name,
            "mc_reliability",
            mn.constraints[i].0,
            mr.constraints[i].0,
            "1",
        );
        row(
            &c.name,
            "stated_reliability",
            rr.stated_reliability,
            rr.stated_reliability,
            "1",
        );
    }
    out
}

/// robust.csv and the report's section; returns the stdout table.
pub fn render(
    r: &MountsRun,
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
    ]);
    let mut side = Table::new(&[
        "quantity",
        "statistic",
        "nominal optimum",
        "robust optimum",
        "unit",
    ]);
    for row in &rows {
        csv.push(row.to_vec());
        let cell = |s: &str| s.parse::<f64>().map_or(s.to_string(), |x| sig(x, 5));
        side.push(vec![
            row[0].clone(),
            row[1].replace('_', " "),
            cell(&row[2]),
            cell(&row[3]),
            row[4].clone(),
        ]);
    }
    out.file("robust.csv", csv.to_csv());
    md.heading("Robust design");
    md.para(&format!(
        "Formulation: {}. The robust optimum is the best of a multi-start SLP ({} starts, {} of \
         them in the best basin) on the robust problem, whose values at a design are the \
         functions' robust values (the scenarios' epigraph for the worst case). The Monte Carlo \
         check draws {} fresh samples (seed {}, plain random, the parameters' own \
         distributions, not truncated to the box) at both optima.",
        formulation_text(rr),
        rr.multistart.runs.len(),
        rr.multistart.in_best_basin,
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
    md.para("Nominal and robust optimum side by side (constraints as g = value/limit − 1: ≤ 0 is feasible; `mc` rows from the Monte Carlo check):");
    md.table(&side);
    if !rr.best().constraints.iter().all(|c| c.value() <= 1e-9) {
        md.para("**The robust optimum violates a robust constraint: no design meets the limits under this scatter.**");
        out.warnings
            .push("robust design: no design meets every robust constraint".into());
    }
    console(r, rr)
}

fn console(r: &MountsRun, rr: &RobustRun) -> String {
    let best = rr.best();
    let mut t = Table::new(&["robust", "nominal optimum", "robust optimum"]);
    for (i, v) in r.problem.variables.iter().enumerate() {
        t.push(vec![
            v.name.clone(),
            sig(r.best().x[i], 4),
            sig(rr.nominal_at_robust.x[i], 4),
        ]);
    }
    let stat = statistic(&rr.settings.formulation).replace('_', " ");
    t.push(vec![
        format!("objective, {stat}"),
        sig(rr.at_nominal.objective.value(), 5),
        sig(best.objective.value(), 5),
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
    ]);
    for (i, c) in r.problem.constraints.iter().enumerate() {
        t.push(vec![
            format!("{}, MC reliability", c.name),
            sig(rr.mc_nominal.constraints[i].0, 4),
            sig(rr.mc_robust.constraints[i].0, 4),
        ]);
    }
    format!(
        "\nrobust design ({} of {} parameters; stated reliability {}; {} Monte Carlo samples):\n{}",
        statistic(&rr.settings.formulation),
        rr.settings.parameters.len(),
        sig(rr.stated_reliability, 5),
        rr.mc_robust.samples,
        t.to_text()
    )
}
