//! The robust layout's report section and stdout line: the robust optimum beside the nominal
//! one, their robust (worst-case or mean + k·σ) values and a fresh Monte Carlo check of both.

use crate::optimise::powertrain::LayoutProblem;
use crate::optimise::powertrain_robust::RobustLayoutOutcome;
use crate::optimise::robust::wilson::{wilson_interval, RELIABILITY_CONFIDENCE};
use crate::optimise::robust::{Formulation, Scatter};
use crate::report::markdown::Markdown;
use crate::report::table::{sig, Table};
use crate::study::powertrain::{PowertrainRobust, PowertrainStudy};

fn formulation_text(f: &Formulation) -> String {
    match f {
        Formulation::WorstCase { .. } => "the worst case over the scatter box (every corner plus an inner compass search, each function its own worst)".into(),
        Formulation::MeanPlusKSigma { k, reliability, samples, seed } => format!(
            "mean + {k}·σ of the least KED and each constraint at reliability {reliability} over {samples} Latin-hypercube samples (seed {seed})"
        ),
    }
}

fn scatter_text(s: &Scatter) -> String {
    match s {
        Scatter::Uniform { half_width } => format!("uniform ±{} %", sig(100.0 * half_width, 3)),
        Scatter::Normal { sigma } => format!("normal σ {} %", sig(100.0 * sigma, 3)),
    }
}

/// One line for stdout.
pub(super) fn console(o: &RobustLayoutOutcome) -> String {
    format!(
        "robust layout: robust least target KED {} (nominal optimum {}); Monte Carlo mean {} / 5 % {} (nominal optimum {} / {})\n",
        sig(-o.best.objective.value(), 6),
        sig(-o.at_nominal.objective.value(), 6),
        sig(-o.checks.0.objective.mean, 6),
        sig(-o.checks.0.objective.p95, 6),
        sig(-o.checks.1.objective.mean, 6),
        sig(-o.checks.1.objective.p95, 6),
    )
}

/// The report section.
pub(super) fn section(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    r: &PowertrainRobust,
    o: &RobustLayoutOutcome,
    md: &mut Markdown,
) {
    md.heading("Robust layout over mount-rate scatter");
    let params: Vec<String> = r
        .parameters
        .iter()
        .zip(&r.mounts)
        .map(|(q, ms)| {
            let names: Vec<&str> = ms
                .iter()
                .map(|&m| study.system.mounts[m].name.as_str())
                .collect();
            format!(
                "{} ({}: all three rates × θ, {})",
                q.name,
                names.join(", "),
                scatter_text(&q.scatter)
            )
        })
        .collect();
    md.para(&format!(
        "The layout optimised for {} of: {}. Stated reliability {} (the box's probability for a worst case). {} of {} starts reached the best basin; best start: {}. The Monte Carlo check draws {} fresh samples (seed {}) at both optima.",
        formulation_text(&r.formulation),
        params.join("; "),
        sig(o.stated_reliability, 4),
        o.in_best_basin.0,
        o.in_best_basin.1,
        o.termination,
        o.checks.0.samples,
        o.checks.0.seed,
    ));
    let mut v = Table::new(&["variable", "nominal optimum", "robust optimum"]);
    for (i, var) in p.variables.iter().enumerate() {
        v.push(vec![
            var.name.clone(),
            sig(var.value(o.at_nominal.u[i]), 4),
            sig(var.value(o.best.u[i]), 4),
        ]);
    }
    md.table(&v);
    let mut t = Table::new(&["measure", "nominal optimum", "robust optimum"]);
    t.push(vec![
        "robust least target KED".into(),
        sig(-o.at_nominal.objective.value(), 6),
        sig(-o.best.objective.value(), 6),
    ]);
    let (mc_r, mc_n) = (&o.checks.0, &o.checks.1);
    t.push(vec![
        "Monte Carlo least KED: mean / 5 % / least".into(),
        format!(
            "{} / {} / {}",
            sig(-mc_n.objective.mean, 6),
            sig(-mc_n.objective.p95, 6),
            sig(-mc_n.objective.max, 6)
        ),
        format!(
            "{} / {} / {}",
            sig(-mc_r.objective.mean, 6),
            sig(-mc_r.objective.p95, 6),
            sig(-mc_r.objective.max, 6)
        ),
    ]);
    for (i, c) in p.limit_info().iter().enumerate() {
        t.push(vec![
            format!(
                "{}: robust g / Monte Carlo reliability [95 % Wilson interval]",
                c.name
            ),
            format!(
                "{} / {}",
                sig(o.at_nominal.constraints[i].value(), 3),
                with_interval(mc_n.constraints[i].0, mc_n.samples)
            ),
            format!(
                "{} / {}",
                sig(o.best.constraints[i].value(), 3),
                with_interval(mc_r.constraints[i].0, mc_r.samples)
            ),
        ]);
    }
    md.para("The least KED is shown as a share (1 = 100 %); the 5 % row is the share 95 % of the samples exceed. g ≤ 0 meets a constraint. Each Monte Carlo reliability is followed by its 95 % Wilson score confidence interval in brackets.");
    md.table(&t);
}

/// A Monte Carlo reliability of `samples` draws with its 95 % Wilson score interval.
fn with_interval(p: f64, samples: usize) -> String {
    match wilson_interval(p, samples, RELIABILITY_CONFIDENCE) {
        Some(i) => format!("{} [{}, {}]", sig(p, 4), sig(i.low, 4), sig(i.high, 4)),
        None => sig(p, 4),
    }
}
