//! `optimise mounts`: the main job. Minimises the study's objective (by default the peak body
//! transfer mobility over 10–20 Hz) over mount stiffness, hydraulic engine damping and
//! suspension damping factor, subject to engine-travel and other limits; cross-checks the
//! minimax SLP with argmin's derivative-free solvers and the thesis's grid search; draws the
//! carpet and the comfort/safety Pareto front → optimum.csv, carpet.csv/svg, pareto.csv/svg,
//! history.csv, reproduction.csv, report.md.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::analysis::decoupled::decoupled;
use crate::optimise::design::DesignSpace;
use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::sensitivity::gradients;
use crate::optimise::sweep::{self, TradeOff};
use crate::optimise::{run, OptimiseError, Outcome, Progress};
use crate::report::carpet::{render_carpet, CarpetPlot};
use crate::report::markdown::Markdown;
use crate::report::svg::{render_line_plot, LinePlot, Marker, Scale, Series};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::optimisation::{Algorithm, ConstraintKind, Optimisation, ParameterPath, Target};
use crate::study::{Study, StudyError};

use super::frf::response_unit;
use super::JobError;

/// Designs within this fraction of a limit count as on it (an active constraint).
const ACTIVE_TOLERANCE: f64 = 1e-3;

struct Bar(ProgressBar);

impl Progress for Bar {
    fn tick(&mut self, iteration: usize, objective: f64) {
        self.0.set_message(format!(
            "iteration {iteration}: objective {}",
            sig(objective, 5)
        ));
        self.0.tick();
    }
}

impl From<OptimiseError> for JobError {
    fn from(e: OptimiseError) -> Self {
        match e {
            OptimiseError::Singular(s) => JobError::Singular(s),
            OptimiseError::Solver(m) => JobError::Analysis(m),
        }
    }
}

fn nothing_to_optimise(study: &Study) -> JobError {
    StudyError::Invalid {
        path: study.path.clone(),
        line: 1,
        column: 1,
        key: "variables".into(),
        message: "nothing to optimise: the study has no [[variables]] and [objective]".into(),
    }
    .into()
}

/// Run the job.
pub fn mounts(study: &Study) -> Result<Artifacts, JobError> {
    let problem = study
        .optimisation
        .as_ref()
        .ok_or_else(|| nothing_to_optimise(study))?;
    let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
    let space = &ev.space;
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    let mut progress = Bar(bar);

    let as_built_x = space.as_built();
    let as_built = ev.evaluate(&as_built_x)?;
    let main = run(&ev, problem.method.algorithm, &mut progress)?;
    let mut checks: Vec<(Algorithm, Outcome)> = Vec::new();
    for &alg in &problem.method.cross_checks {
        progress
            .0
            .set_message(format!("cross-check: {}", alg.name()));
        checks.push((alg, run(&ev, alg, &mut progress)?));
    }
    let best = &main.best;

    let carpet = match &problem.carpet {
        Some(c) => {
            progress.0.set_message("carpet");
            Some((c, sweep::carpet(&ev, &best.x, c.x, c.y, c.resolution)?))
        }
        None => None,
    };
    let pareto = match &problem.pareto {
        Some(p) => {
            progress.0.set_message("pareto front");
            Some((
                p,
                sweep::pareto_front(&ev, p, &[as_built_x.clone(), best.x.clone()])?,
            ))
        }
        None => None,
    };
    progress.0.finish_and_clear();

    // Sensitivities of the objective at the optimum: per physical unit and as elasticities.
    let grads = gradients(&ev, best)?;
    let u = space.to_unit(&best.x);
    let dxdu: Vec<f64> = problem
        .variables
        .iter()
        .zip(&best.x)
        .map(|(v, &x)| {
            if v.log {
                x * (v.upper / v.lower).ln()
            } else {
                v.upper - v.lower
            }
        })
        .collect();
    let dfdx: Vec<f64> = grads.objective.first().map_or(vec![0.0; u.len()], |g| {
        g.iter().zip(&dxdu).map(|(g, d)| g / d).collect()
    });

    let (net_opt, case_opt) = space.apply(&best.x);
    let mut values: BTreeMap<String, f64> = super::quantities(study)?.values;
    let mut put = |k: String, v: f64| {
        values.insert(k, v);
    };
    put("optimum.objective".into(), best.objective.value);
    put("optimum.objective_hz".into(), best.objective.at_hz);
    put("as_built.objective".into(), as_built.objective.value);
    for (i, v) in problem.variables.iter().enumerate() {
        put(format!("optimum.{}", v.name), best.x[i]);
        put(format!("as_built.{}", v.name), as_built_x[i]);
    }
    for (c, (b, a)) in problem
        .constraints
        .iter()
        .zip(best.constraints.iter().zip(&as_built.constraints))
    {
        put(format!("optimum.{}", c.name), b.value);
        put(format!("as_built.{}", c.name), a.value);
    }
    for e in &study.decoupled {
        let d = decoupled(&net_opt, &case_opt, e);
        put(
            format!("optimum.{}.damping_factor", e.name),
            d.damping_factor,
        );
        put(format!("optimum.{}.frequency_hz", e.name), d.frequency_hz);
    }
    for (alg, o) in std::iter::once((problem.method.algorithm, &main))
        .chain(checks.iter().map(|(a, o)| (*a, o)))
    {
        put(format!("{}.objective", alg.name()), o.best.objective.value);
        for (i, v) in problem.variables.iter().enumerate() {
            put(format!("{}.{}", alg.name(), v.name), o.best.x[i]);
        }
    }
    if let Some((p, (front, _))) = &pareto {
        let name = |v: &str| v.to_string();
        if let Some(k) = sweep::knee(front) {
            put("pareto.knee.comfort".into(), k.comfort);
            put("pareto.knee.safety".into(), k.safety);
            for (i, v) in problem.variables.iter().enumerate() {
                put(format!("pareto.knee.{}", name(&v.name)), k.x[i]);
            }
        }
        if let (Some(first), Some(last)) = (front.first(), front.last()) {
            for (i, v) in problem.variables.iter().enumerate() {
                put(format!("pareto.comfort_optimum.{}", v.name), first.x[i]);
                put(format!("pareto.safety_optimum.{}", v.name), last.x[i]);
            }
        }
        if problem.variables.iter().all(|v| v.values.is_some()) {
            let lists: Vec<Vec<f64>> = problem
                .variables
                .iter()
                .map(|v| v.values.clone().unwrap_or_default())
                .collect();
            let combos = sweep::combinations(&lists);
            let score = |m: &crate::study::optimisation::Measure| -> Result<Vec<f64>, JobError> {
                combos.iter().map(|x| Ok(ev.measure(x, m)?.value)).collect()
            };
            let comfort = score(&p.comfort)?;
            let safety = score(&p.safety)?;
            let argmin = |v: &[f64]| {
                v.iter()
                    .enumerate()
                    .min_by(|a, b| a.1.total_cmp(b.1))
                    .map(|(i, _)| i)
                    .unwrap_or(0)
            };
            let (ic, is) = (argmin(&comfort), argmin(&safety));
            for (i, v) in problem.variables.iter().enumerate() {
                put(format!("grid_comfort.{}", v.name), combos[ic][i]);
                put(format!("grid_safety.{}", v.name), combos[is][i]);
            }
        }
    }
    if let Some(dh) = &study.den_hartog {
        den_hartog(study, problem, &ev, dh, &as_built_x, &mut values)?;
    }
    super::reproduction::add_derived(study, &mut values, true)?;
    let (repro_csv, repro_md) = super::reproduction::reproduction(study, &values, true)?;

    // ---- files ----
    let obj_unit = response_unit(
        study.units,
        &study.outputs[problem.objective.measure.output],
    );
    let obj_unit = if problem.objective.measure.road.is_some() {
        format!("{}/s², weighted", study.units.length())
    } else if problem.objective.measure.normalise_static {
        "1 (× static)".to_string()
    } else {
        obj_unit
    };
    let mut optimum = Table::new(&["name", "value", "unit"]);
    for (i, v) in problem.variables.iter().enumerate() {
        optimum.push(vec![v.name.clone(), num(best.x[i]), v.unit.clone()]);
    }
    optimum.push(vec![
        "objective".into(),
        num(best.objective.value),
        obj_unit.clone(),
    ]);
    optimum.push(vec![
        "objective_frequency_hz".into(),
        num(best.objective.at_hz),
        "Hz".into(),
    ]);
    for (c, v) in problem.constraints.iter().zip(&best.constraints) {
        let unit = constraint_unit(study, &c.kind);
        optimum.push(vec![c.name.clone(), num(v.value), unit.clone()]);
        optimum.push(vec![format!("{}.margin", c.name), num(v.margin), unit]);
    }
    for e in &study.decoupled {
        let d = decoupled(&net_opt, &case_opt, e);
        optimum.push(vec![
            format!("{}.damping_factor", e.name),
            num(d.damping_factor),
            "1".into(),
        ]);
        optimum.push(vec![
            format!("{}.frequency_hz", e.name),
            num(d.frequency_hz),
            "Hz".into(),
        ]);
    }
    optimum.push(vec![
        "feasible".into(),
        if best.feasible() { "1" } else { "0" }.into(),
        "bool".into(),
    ]);
    optimum.push(vec![
        "converged".into(),
        if main.converged() { "1" } else { "0" }.into(),
        "bool".into(),
    ]);
    let mut out = Artifacts::default();
    out.file("optimum.csv", optimum.to_csv());
    let mut history = Table::new(&["iteration", "objective", "violation", "trust_radius"]);
    for (it, f, v, d) in &main.history {
        history.push(vec![it.to_string(), num(*f), num(*v), num(*d)]);
    }
    out.file("history.csv", history.to_csv());
    if !repro_csv.rows.is_empty() {
        out.file("reproduction.csv", repro_csv.to_csv());
    }
    let mut md = Markdown::new(&format!("{} — optimisation", study.name));
    let status = status_text(problem, &main, &as_built, &carpet);
    md.para(&format!(
        "Generated by `optimise mounts {}`. Objective: {} of `{}` over {}–{} Hz, case `{}`{}. Solver: {} ({} iterations, {} evaluations, {}).",
        study.path.display(),
        match problem.objective.measure.kind {
            crate::study::optimisation::MeasureKind::Peak => "refined peak",
            crate::study::optimisation::MeasureKind::Rms => "RMS",
            crate::study::optimisation::MeasureKind::WeightedRms => "ISO 2631-1 weighted r.m.s. on the road",
        },
        study.outputs[problem.objective.measure.output].name,
        problem.objective.measure.band_hz.0,
        problem.objective.measure.band_hz.1,
        study.cases[problem.objective.case].name,
        if problem.objective.measure.normalise_static { ", divided by its static value" } else { "" },
        problem.method.algorithm.name(),
        main.iterations,
        main.evaluations,
        if main.converged() { "converged" } else { "NOT converged" },
    ));
    if let Some(s) = &status {
        md.para(&format!(
            "**Goal not reached: {s}.** The best point found is reported below."
        ));
    }
    let mut vt = Table::new(&[
        "variable",
        "lower",
        "upper",
        "as built",
        "optimum",
        "unit",
        "∂objective/∂x",
        "elasticity",
    ]);
    for (i, v) in problem.variables.iter().enumerate() {
        let el = dfdx[i] * best.x[i] / best.objective.value;
        vt.push(vec![
            v.name.clone(),
            num(v.lower),
            num(v.upper),
            sig(as_built_x[i], 4),
            sig(best.x[i], 4),
            v.unit.clone(),
            sig(dfdx[i], 3),
            sig(el, 3),
        ]);
    }
    md.heading("Design variables").table(&vt);
    let mut rt = Table::new(&["", "as built", "optimum", "change"]);
    rt.push(vec![
        format!("objective ({obj_unit})"),
        sig(as_built.objective.value, 4),
        sig(best.objective.value, 4),
        format!(
            "{:+.1}%",
            100.0 * (best.objective.value / as_built.objective.value - 1.0)
        ),
    ]);
    rt.push(vec![
        "at (Hz)".into(),
        sig(as_built.objective.at_hz, 4),
        sig(best.objective.at_hz, 4),
        String::new(),
    ]);
    md.heading("Objective").table(&rt);
    if problem.objective.measure.road.is_some() {
        let si = study.units.to_si().length;
        md.para(&format!(
            "As ISO 2631-1 expresses it: a_w = {} m/s² as built, {} m/s² at the optimum.",
            sig(as_built.objective.value * si, 3),
            sig(best.objective.value * si, 3)
        ));
    }
    if !problem.constraints.is_empty() {
        let mut ct = Table::new(&["constraint", "as built", "optimum", "margin", "active"]);
        for (c, (b, a)) in problem
            .constraints
            .iter()
            .zip(best.constraints.iter().zip(&as_built.constraints))
        {
            let active = b.normalised.abs() <= ACTIVE_TOLERANCE;
            ct.push(vec![
                format!("{} ({})", c.name, constraint_unit(study, &c.kind)),
                sig(a.value, 4),
                sig(b.value, 4),
                sig(b.margin, 3),
                if active {
                    "**active**".into()
                } else if b.normalised > 0.0 {
                    "violated".into()
                } else {
                    String::new()
                },
            ]);
        }
        md.heading("Constraints").table(&ct);
    }
    let mut xt = Table::new(&[
        "solver",
        "objective",
        "evaluations",
        "converged",
        "feasible",
        "variables",
    ]);
    for (alg, o) in std::iter::once((problem.method.algorithm, &main))
        .chain(checks.iter().map(|(a, o)| (*a, o)))
    {
        xt.push(vec![
            alg.name().into(),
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
        ]);
    }
    md.heading("Solvers").table(&xt);
    if let Some((c, evals)) = &carpet {
        let (csv, svg) = carpet_files(study, problem, c, evals, &as_built_x, best)?;
        out.file("carpet.csv", csv);
        out.file("carpet.svg", svg);
        md.heading("Carpet").image("carpet", "carpet.svg");
    }
    if let Some((p, (front, all))) = &pareto {
        let (csv, svg) = pareto_files(study, problem, front, all, &as_built_x, best, p)?;
        out.file("pareto.csv", csv);
        out.file("pareto.svg", svg);
        md.heading("Comfort and safety")
            .image("pareto", "pareto.svg");
        if let Some(k) = sweep::knee(front) {
            md.para(&format!(
                "{} non-dominated designs. Knee (farthest from the line joining the extremes, both axes scaled to the front): comfort {}, safety {}, at {}.",
                front.len(),
                sig(k.comfort, 4),
                sig(k.safety, 4),
                problem.variables.iter().zip(&k.x).map(|(v, x)| format!("{} = {}", v.name, sig(*x, 4))).collect::<Vec<_>>().join(", ")
            ));
        }
    }
    if let Some(dh) = &study.den_hartog {
        md.heading("Den Hartog's absorber formulas against the numerical optimum");
        md.para(
            "Den Hartog refers his damping factor to c_c = 2·m1·ω7 (the main mass's frequency, 19 Hz); \
             eq. 3.4(6) refers η1 to 2·m1·ω1 (the engine on its mounts). The rates below put both on \
             one basis, lbf·s/in.",
        );
        md.table(&den_hartog_table(study, dh, &values, best));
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
    out.console = format!(
        "{}: optimum {} = {} ({} as built){}\n{}",
        study.name,
        study.outputs[problem.objective.measure.output].name,
        sig(best.objective.value, 5),
        sig(as_built.objective.value, 5),
        if best.feasible() { "" } else { ", INFEASIBLE" },
        vt.to_text()
    );
    out.unmet_goal = status;
    Ok(out)
}

fn constraint_unit(study: &Study, kind: &ConstraintKind) -> String {
    match kind {
        ConstraintKind::Response { factor, probe, .. } => {
            if *factor != 1.0 {
                study.units.force().into()
            } else if probe.is_rotation() {
                "rad".into()
            } else {
                study.units.length().into()
            }
        }
        ConstraintKind::DampingFactor { .. } => "1".into(),
        ConstraintKind::Isolation { .. } => "Hz".into(),
    }
}

/// Why the goal was not reached, if it was not: no feasible design, or no convergence.
fn status_text(
    problem: &Optimisation,
    main: &Outcome,
    as_built: &Evaluation,
    carpet: &Option<(&crate::study::optimisation::Carpet, Vec<Evaluation>)>,
) -> Option<String> {
    if !main.best.feasible() {
        let (i, c) = main
            .best
            .constraints
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.normalised.total_cmp(&b.1.normalised))?;
        // The best this constraint reached anywhere we looked.
        let mut best = c.value.min(as_built.constraints[i].value);
        if let Some((_, evals)) = carpet {
            for e in evals {
                best = best.min(e.constraints[i].value);
            }
        }
        let limit = c.value + c.margin;
        return Some(format!(
            "no feasible design: constraint `{}` cannot be met (limit {}, best achievable value found {})",
            problem.constraints[i].name,
            sig(limit, 4),
            sig(best, 4)
        ));
    }
    if !main.converged() {
        return Some(format!(
            "the {} solver did not converge in {} iterations",
            problem.method.algorithm.name(),
            main.iterations
        ));
    }
    None
}

fn carpet_files(
    study: &Study,
    problem: &Optimisation,
    c: &crate::study::optimisation::Carpet,
    evals: &[Evaluation],
    as_built: &[f64],
    best: &Evaluation,
) -> Result<(Vec<u8>, String), JobError> {
    let mut header: Vec<String> = vec!["x".into(), "y".into(), "objective".into()];
    header.extend(problem.constraints.iter().map(|k| k.name.clone()));
    header.push("feasible".into());
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for e in evals {
        let mut row = vec![num(e.x[c.x]), num(e.x[c.y]), num(e.objective.value)];
        row.extend(e.constraints.iter().map(|k| num(k.value)));
        row.push(if e.feasible() { "1" } else { "0" }.into());
        t.push(row);
    }
    let space = DesignSpace::new(study.baseline(), problem);
    let objective: Vec<f64> = evals.iter().map(|e| e.objective.value).collect();
    let feasible: Vec<bool> = evals.iter().map(|e| e.feasible()).collect();
    let vx = problem.variables[c.x].clone();
    let vy = problem.variables[c.y].clone();
    let ux = |x: f64| {
        if vx.log {
            (x / vx.lower).ln() / (vx.upper / vx.lower).ln()
        } else {
            (x - vx.lower) / (vx.upper - vx.lower)
        }
    };
    let uy = |y: f64| {
        if vy.log {
            (y / vy.lower).ln() / (vy.upper / vy.lower).ln()
        } else {
            (y - vy.lower) / (vy.upper - vy.lower)
        }
    };
    let fx = |u: f64| space.to_physical(&unit_vec(problem.variables.len(), c.x, u))[c.x];
    let fy = |u: f64| space.to_physical(&unit_vec(problem.variables.len(), c.y, u))[c.y];
    let markers = vec![
        (ux(best.x[c.x]), uy(best.x[c.y]), "optimum".to_string()),
        (
            ux(as_built[c.x]).clamp(0.0, 1.0),
            uy(as_built[c.y]).clamp(0.0, 1.0),
            "as built (thesis)".to_string(),
        ),
    ];
    let title = format!(
        "objective over {} × {} (others at the optimum)",
        vx.name, vy.name
    );
    let x_label = format!("{} {}", vx.name, vx.unit);
    let y_label = format!("{} {}", vy.name, vy.unit);
    let svg = render_carpet(&CarpetPlot {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        resolution: c.resolution,
        objective: &objective,
        feasible: &feasible,
        x_value: &fx,
        y_value: &fy,
        markers: &markers,
    })?;
    Ok((t.to_csv(), svg))
}

fn unit_vec(n: usize, i: usize, u: f64) -> Vec<f64> {
    let mut v = vec![0.0; n];
    v[i] = u;
    v
}

fn pareto_files(
    study: &Study,
    problem: &Optimisation,
    front: &[TradeOff],
    all: &[TradeOff],
    as_built: &[f64],
    best: &Evaluation,
    p: &crate::study::optimisation::Pareto,
) -> Result<(Vec<u8>, String), JobError> {
    let mut header: Vec<String> = vec!["comfort".into(), "safety".into()];
    header.extend(problem.variables.iter().map(|v| v.name.clone()));
    header.push("knee".into());
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    let knee = sweep::knee(front);
    for f in front {
        let mut row = vec![num(f.comfort), num(f.safety)];
        row.extend(f.x.iter().map(|v| num(*v)));
        row.push(if knee == Some(f) { "1" } else { "0" }.into());
        t.push(row);
    }
    let find = |x: &[f64]| all.iter().find(|a| a.x == x);
    let mut markers = Vec::new();
    if let Some(k) = knee {
        markers.push(Marker {
            x: k.comfort,
            y: k.safety,
            label: "knee".into(),
        });
    }
    if let Some(a) = find(as_built) {
        markers.push(Marker {
            x: a.comfort,
            y: a.safety,
            label: "as built (thesis)".into(),
        });
    }
    if let Some(o) = find(&best.x) {
        markers.push(Marker {
            x: o.comfort,
            y: o.safety,
            label: "optimum".into(),
        });
    }
    let series = vec![Series {
        label: "non-dominated front".into(),
        points: front.iter().map(|f| (f.comfort, f.safety)).collect(),
    }];
    let cu = response_unit(study.units, &study.outputs[p.comfort.output]);
    let su = response_unit(study.units, &study.outputs[p.safety.output]);
    let x_label = format!(
        "comfort: {} of {} ({cu})",
        if p.comfort.kind == crate::study::optimisation::MeasureKind::Peak {
            "peak"
        } else {
            "RMS"
        },
        study.outputs[p.comfort.output].name
    );
    let y_label = format!(
        "safety: {} of {} ({su})",
        if p.safety.kind == crate::study::optimisation::MeasureKind::Peak {
            "peak"
        } else {
            "RMS"
        },
        study.outputs[p.safety.output].name
    );
    let title = format!("{}: comfort vs safety", study.name);
    let svg = render_line_plot(&LinePlot {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: &series,
        markers: &markers,
    })?;
    Ok((t.to_csv(), svg))
}

fn den_hartog_table(
    study: &Study,
    dh: &crate::study::optimisation::DenHartog,
    values: &BTreeMap<String, f64>,
    best: &Evaluation,
) -> Table {
    let get = |k: &str| {
        values
            .get(&format!("den_hartog.{k}"))
            .copied()
            .unwrap_or(f64::NAN)
    };
    let m_abs = study.network.bodies[dh.absorber].mass();
    let w_main = 2.0 * PI * get("main_hz");
    let problem = study.optimisation.as_ref();
    // The optimum's absorber rate and stiffness, where the variables name them.
    let (mut k_opt, mut c_opt) = (f64::NAN, f64::NAN);
    if let Some(p) = problem {
        let (net, case) = DesignSpace::new(study.baseline(), p).apply(&best.x);
        k_opt = net.connectors[dh.absorber_spring].stiffness;
        c_opt = case.rates[dh.absorber_spring].rate;
    }
    let mut t = Table::new(&[
        "",
        "Den Hartog (A.4(1), (5))",
        "numerical minimax optimum",
        "as built (Table 3.1)",
    ]);
    let installed = get("installed_rate");
    let k_built = study.network.connectors[dh.absorber_spring].stiffness;
    let tuning = |k: f64| (k / m_abs).sqrt() / (2.0 * PI);
    t.push(vec![
        "absorber tuning (Hz)".into(),
        sig(get("tuning_hz"), 4),
        sig(tuning(k_opt), 4),
        sig(tuning(k_built), 4),
    ]);
    t.push(vec![
        "mount stiffness (lbf/in)".into(),
        sig(get("optimum_stiffness"), 4),
        sig(k_opt, 4),
        sig(k_built, 4),
    ]);
    t.push(vec![
        "mount damping rate (lbf·s/in)".into(),
        sig(get("optimum_rate"), 4),
        sig(c_opt, 4),
        sig(installed, 4),
    ]);
    let main_basis = |c: f64| c / (2.0 * m_abs * w_main);
    t.push(vec![
        "damping factor on 2·m1·ω7".into(),
        sig(get("damping_factor"), 3),
        sig(main_basis(c_opt), 3),
        sig(main_basis(installed), 3),
    ]);
    let own = |c: f64, k: f64| c / (2.0 * (k * m_abs).sqrt());
    t.push(vec![
        "damping factor on 2·m1·ω1 (eq. 3.4(6))".into(),
        sig(own(get("optimum_rate"), get("optimum_stiffness")), 3),
        sig(own(c_opt, k_opt), 3),
        sig(own(installed, k_built), 3),
    ]);
    t.push(vec![
        "peak of z7/z7,static (A.4(3))".into(),
        format!(
            "{} (fixed points √(1 + 2/μ) = {})",
            sig(get("objective"), 4),
            sig(get("fixed_point_magnification"), 4)
        ),
        sig(best.objective.value, 4),
        sig(
            values
                .get("as_built.objective")
                .copied()
                .unwrap_or(f64::NAN),
            4,
        ),
    ]);
    t
}

/// Den Hartog's absorber formulas (A.4) against the numerical optimum.
fn den_hartog(
    study: &Study,
    problem: &Optimisation,
    ev: &Evaluator,
    dh: &crate::study::optimisation::DenHartog,
    as_built: &[f64],
    values: &mut BTreeMap<String, f64>,
) -> Result<(), JobError> {
    let net = &study.network;
    let m_main = net.bodies[dh.main].mass();
    let m_abs = net.bodies[dh.absorber].mass();
    let k_main = net.connectors[dh.main_spring].stiffness;
    let mu = m_abs / m_main;
    let w_main = (k_main / m_main).sqrt();
    let f_main = w_main / (2.0 * PI);
    let f_opt = f_main / (1.0 + mu);
    let eta_opt = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    // Den Hartog's critical damping is c_c = 2 m Ω_n with Ω_n the main system's frequency.
    let c_opt = 2.0 * m_abs * w_main * eta_opt;
    let k_opt = m_abs * (2.0 * PI * f_opt).powi(2);
    let case = ev.space.base_case();
    let installed = case.rates[dh.absorber_spring].rate;
    let k_abs = net.connectors[dh.absorber_spring].stiffness;
    let w_abs = (k_abs / m_abs).sqrt();
    let mut put = |k: &str, v: f64| {
        values.insert(format!("den_hartog.{k}"), v);
    };
    put("mass_ratio", mu);
    put("main_hz", f_main);
    put("tuning_hz", f_opt);
    put("optimum_stiffness", k_opt);
    put("damping_factor", eta_opt);
    put("optimum_rate", c_opt);
    put("fixed_point_magnification", (1.0 + 2.0 / mu).sqrt());
    put("installed_rate", installed);
    put(
        "installed_factor_main_basis",
        installed / (2.0 * m_abs * w_main),
    );
    put(
        "installed_factor_own_basis",
        installed / (2.0 * m_abs * w_abs),
    );
    // The objective at Den Hartog's design, where the variables can express it.
    let mut x = as_built.to_vec();
    let mut set = 0;
    for (i, v) in problem.variables.iter().enumerate() {
        match &v.target {
            Target::Path(ParameterPath::Stiffness(c)) if *c == dh.absorber_spring => {
                x[i] = k_opt;
                set += 1;
            }
            Target::Damping(cs) if cs == &[dh.absorber_spring] => {
                x[i] = c_opt;
                set += 1;
            }
            _ => {}
        }
    }
    if set == 2 {
        put("objective", ev.evaluate(&x)?.objective.value);
    }
    Ok(())
}
