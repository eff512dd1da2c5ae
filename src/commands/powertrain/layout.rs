//! The layout optimisation's tables: optimum.csv, layout_starts.csv and the report's
//! before/after section.

use crate::model::spatial::Direction;
use crate::optimise::powertrain::{Knob, LayoutDesign, LayoutOutcome, LayoutProblem};
use crate::optimise::SmoothProblem;
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::powertrain::PowertrainStudy;

/// Within this of 0 or 1 in the unit cube a variable sits on its bound.
const ON_BOUND: f64 = 1e-6;
/// A constraint within this of its limit binds.
const BINDING: f64 = 1e-4;

fn unit(study: &PowertrainStudy, knob: Knob) -> String {
    match knob {
        Knob::Rate(_) => study.units.stiffness().into(),
        Knob::Position(_) => study.units.length().into(),
    }
}

fn bound_flag(u: f64) -> &'static str {
    if u <= ON_BOUND {
        "lower"
    } else if u >= 1.0 - ON_BOUND {
        "upper"
    } else {
        ""
    }
}

/// Names of the problem's constraints, in its order.
fn constraint_names(p: &LayoutProblem) -> Vec<String> {
    let mut out = Vec::new();
    for b in &p.bands {
        out.push(format!("{} mode ≥ {} Hz", b.direction.name(), b.low_hz));
        out.push(format!("{} mode ≤ {} Hz", b.direction.name(), b.high_hz));
    }
    if let Some(c) = p.ceiling_hz {
        out.push(format!("every mode ≤ {} Hz (Engles)", sig(c, 4)));
    }
    if let Some((_, s)) = p.sag {
        out.push(format!("static sag ≤ {s}"));
    }
    out
}

fn least_ked(p: &LayoutProblem, d: &LayoutDesign) -> f64 {
    -p.objective(d)
}

/// optimum.csv, layout_starts.csv.
pub(super) fn files(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    o: &LayoutOutcome,
    out: &mut Artifacts,
) {
    let mut t = Table::new(&[
        "name", "value", "unit", "as_built", "low", "high", "on_bound",
    ]);
    for (v, &u) in p.variables.iter().zip(&o.best.u) {
        t.push(vec![
            v.name.clone(),
            num(v.read(&o.best.system)),
            unit(study, v.knob),
            num(v.read(&o.as_built.system)),
            num(v.low),
            num(v.high),
            bound_flag(u).into(),
        ]);
    }
    t.push(vec![
        "least_target_ked".into(),
        num(least_ked(p, &o.best)),
        "share".into(),
        num(least_ked(p, &o.as_built)),
        String::new(),
        String::new(),
        String::new(),
    ]);
    out.file("optimum.csv", t.to_csv());
    let mut s = Table::new(&[
        "start",
        "least_target_ked",
        "violation",
        "evaluations",
        "termination",
    ]);
    for (k, (f, v, why, n)) in o.starts.iter().enumerate() {
        let cell = |x: f64| if x.is_finite() { num(x) } else { String::new() };
        s.push(vec![
            k.to_string(),
            cell(-f),
            cell(*v),
            n.to_string(),
            why.clone(),
        ]);
    }
    out.file("layout_starts.csv", s.to_csv());
}

/// The before/after section of report.md.
pub(super) fn section(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    o: &LayoutOutcome,
    md: &mut Markdown,
) {
    md.heading("Layout optimisation: before and after");
    let targets: Vec<&str> = p.targets.iter().map(|d| d.name()).collect();
    let converged = o
        .starts
        .iter()
        .filter(|s| s.2.starts_with("converged"))
        .count();
    md.para(&format!(
        "Maximise the least KED of the {} mode(s) in the {} frame; {} SLP starts (the as-built layout first, then Halton points), {} converged; analytic eigenvalue and KED sensitivities. The best design is {}. Multipliers are not reported yet (the SLP's duals are not exposed on the generic problem).",
        targets.join(", "),
        if p.frame == nalgebra::Matrix3::identity() { "c.g." } else { "torque-roll-axis" },
        o.starts.len(), converged,
        if p.feasible(&o.best) { "feasible" } else { "NOT feasible: no start met every constraint" }
    ));
    let mut v = Table::new(&[
        "variable", "as built", "optimum", "unit", "bounds", "on bound",
    ]);
    for (var, &u) in p.variables.iter().zip(&o.best.u) {
        v.push(vec![
            var.name.clone(),
            sig(var.read(&o.as_built.system), 4),
            sig(var.read(&o.best.system), 4),
            unit(study, var.knob),
            format!("[{}, {}]", var.low, var.high),
            bound_flag(u).into(),
        ]);
    }
    md.table(&v);
    let mut m = Table::new(&[
        "mode",
        "as built Hz",
        "dominant",
        "optimum Hz",
        "dominant ",
        "target KED before → after (%)",
    ]);
    let (fa, fb) = (o.as_built.frequencies_hz(), o.best.frequencies_hz());
    let dominant = |d: &LayoutDesign, k: usize| {
        let e = d.ked[k];
        Direction::ALL[(0..6).fold(0, |b, i| if e[i] > e[b] { i } else { b })].name()
    };
    for k in 0..fa.len() {
        let target = p
            .targets
            .iter()
            .filter(|t| o.as_built.mode_of(**t) == k || o.best.mode_of(**t) == k)
            .map(|t| {
                format!(
                    "{}: {} → {}",
                    t.name(),
                    sig(100.0 * o.as_built.ked[o.as_built.mode_of(*t)][t.index()], 4),
                    sig(100.0 * o.best.ked[o.best.mode_of(*t)][t.index()], 4)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        m.push(vec![
            (k + 1).to_string(),
            sig(fa[k], 4),
            dominant(&o.as_built, k).into(),
            sig(fb[k], 4),
            dominant(&o.best, k).into(),
            target,
        ]);
    }
    md.table(&m);
    let mut c = Table::new(&["constraint", "as built (g)", "optimum (g)", "binds"]);
    let (ga, gb) = (p.constraints(&o.as_built), p.constraints(&o.best));
    for (i, name) in constraint_names(p).iter().enumerate() {
        c.push(vec![
            name.clone(),
            sig(ga[i], 3),
            sig(gb[i], 3),
            if gb[i].abs() < BINDING {
                "yes".into()
            } else {
                String::new()
            },
        ]);
    }
    md.para("g = value/limit − 1: negative is met, 0 binds, positive is violated.");
    md.table(&c);
}
