//! The layout optimisation's tables: optimum.csv (with bound multipliers),
//! layout_constraints.csv (value, limit, margin, multiplier), layout_starts.csv, the stdout
//! block and the report's before/after and optimality sections.

use crate::model::spatial::Direction;
use crate::optimise::kkt::Bound;
use crate::optimise::powertrain::{Knob, LayoutDesign, LayoutOutcome, LayoutProblem, Quantity};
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

/// The unit of a constraint's quantity.
fn quantity_unit(study: &PowertrainStudy, q: Quantity) -> String {
    match q {
        Quantity::Frequency => "Hz".into(),
        Quantity::Ratio => "1".into(),
        Quantity::Length => study.units.length().into(),
        Quantity::Force => study.units.force().into(),
    }
}

/// One constraint at the optimum with its multiplier.
struct ConstraintRow {
    name: String,
    value: f64,
    limit: f64,
    /// Distance to the limit on the feasible side, in the quantity's unit (< 0: violated).
    margin: f64,
    unit: String,
    g: f64,
    /// Least-KED share gained per unit of the limit relaxed (from clarabel's duals).
    multiplier: Option<f64>,
}

fn constraint_rows(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    o: &LayoutOutcome,
) -> Vec<ConstraintRow> {
    let (values, g) = (p.limit_values(&o.best), p.constraints(&o.best));
    p.limit_info()
        .into_iter()
        .enumerate()
        .map(|(i, c)| ConstraintRow {
            margin: if c.upper {
                c.limit - values[i]
            } else {
                values[i] - c.limit
            },
            unit: quantity_unit(study, c.quantity),
            multiplier: o
                .kkt
                .as_ref()
                .map(|k| k.constraint_multipliers[i] / c.limit.abs().max(f64::MIN_POSITIVE)),
            name: c.name,
            value: values[i],
            limit: c.limit,
            g: g[i],
        })
        .collect()
}

/// Variable `i`'s bound multiplier per unit of the variable (least-KED share per unit), when it
/// sits on a bound: the unit-cube multiplier times du/dx.
fn bound_multiplier(p: &LayoutProblem, o: &LayoutOutcome, i: usize) -> Option<f64> {
    let k = o.kkt.as_ref()?;
    if k.bounds[i] == Bound::Free {
        return None;
    }
    let v = &p.variables[i];
    let x = v.read(&o.best.system);
    let du_dx = match v.knob {
        Knob::Rate(_) => 1.0 / (x * (v.high / v.low).ln()),
        Knob::Position(_) => 1.0 / (v.high - v.low),
    };
    Some(k.bound_multipliers[i] * du_dx)
}

/// KKT residual, termination and the starts' basin count, in one sentence.
fn optimality_line(o: &LayoutOutcome) -> String {
    let kkt = o
        .kkt
        .as_ref()
        .map_or("KKT residual n/a (no multiplier LP solution)".into(), |k| {
            format!(
                "KKT residual {} (least-KED share per unit-cube length)",
                sig(k.residual, 3)
            )
        });
    format!(
        "{kkt}; best start: {}; {} of {} starts reached the best basin",
        o.termination,
        o.in_best_basin,
        o.starts.len()
    )
}

/// The layout block of stdout: constraints with value, margin and multiplier, then the KKT
/// residual and termination.
pub(super) fn console(study: &PowertrainStudy, p: &LayoutProblem, o: &LayoutOutcome) -> String {
    let mut c = Table::new(&["constraint", "value", "margin", "unit", "multiplier", "per"]);
    for r in constraint_rows(study, p, o) {
        c.push(vec![
            r.name,
            sig(r.value, 4),
            sig(r.margin, 3),
            r.unit.clone(),
            r.multiplier.map_or("n/a".into(), |m| sig(m, 3)),
            format!("share per {}", r.unit),
        ]);
    }
    format!(
        "layout optimum: least target KED {} (as built {})\n{}{}\n",
        sig(least_ked(p, &o.best), 6),
        sig(least_ked(p, &o.as_built), 6),
        c.to_text(),
        optimality_line(o)
    )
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
        "name",
        "value",
        "unit",
        "as_built",
        "low",
        "high",
        "on_bound",
        "multiplier",
        "multiplier_unit",
    ]);
    for (i, (v, &u)) in p.variables.iter().zip(&o.best.u).enumerate() {
        let m = bound_multiplier(p, o, i);
        t.push(vec![
            v.name.clone(),
            num(v.read(&o.best.system)),
            unit(study, v.knob),
            num(v.read(&o.as_built.system)),
            num(v.low),
            num(v.high),
            bound_flag(u).into(),
            m.map_or(String::new(), num),
            m.map_or(String::new(), |_| {
                format!("share per {}", unit(study, v.knob))
            }),
        ]);
    }
    let mut last = vec![
        "least_target_ked".into(),
        num(least_ked(p, &o.best)),
        "share".into(),
        num(least_ked(p, &o.as_built)),
    ];
    last.resize(9, String::new());
    t.push(last);
    out.file("optimum.csv", t.to_csv());
    let mut c = Table::new(&[
        "constraint",
        "value",
        "limit",
        "margin",
        "unit",
        "normalised",
        "binds",
        "multiplier",
        "multiplier_unit",
    ]);
    for r in constraint_rows(study, p, o) {
        c.push(vec![
            r.name,
            num(r.value),
            num(r.limit),
            num(r.margin),
            r.unit.clone(),
            num(r.g),
            (r.g.abs() < BINDING).to_string(),
            r.multiplier.map_or(String::new(), num),
            format!("share per {}", r.unit),
        ]);
    }
    out.file("layout_constraints.csv", c.to_csv());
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
    intro(p, o, md);
    variables_table(study, p, o, md);
    modes_table(p, o, md);
    constraints_table(study, p, o, md);
    optimality(study, p, o, md);
}

/// The heading and what was solved, how, and whether the best design is feasible.
fn intro(p: &LayoutProblem, o: &LayoutOutcome, md: &mut Markdown) {
    md.heading("Layout optimisation: before and after");
    let targets: Vec<&str> = p.targets.iter().map(|d| d.name()).collect();
    let converged = o
        .starts
        .iter()
        .filter(|s| s.2.starts_with("converged"))
        .count();
    md.para(&format!(
        "Maximise the least KED of the {} mode(s) in the {} frame; {} starts of the SLP with a quasi-Newton (damped BFGS) curvature term through the shared multi-start (the as-built layout first, then decorrelated Latin-hypercube points), {} converged, {} in the best basin; analytic eigenvalue, KED, static-deflection and mount-load sensitivities. The best design is {}.",
        targets.join(", "),
        if p.frame == nalgebra::Matrix3::identity() { "c.g." } else { "torque-roll-axis" },
        o.starts.len(), converged, o.in_best_basin,
        if p.feasible(&o.best) { "feasible" } else { "NOT feasible: no start met every constraint" }
    ));
}

/// Each variable as built and at the optimum, with its bounds.
fn variables_table(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    o: &LayoutOutcome,
    md: &mut Markdown,
) {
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
}

/// Each mode's frequency and dominant direction before and after, with the target KED.
fn modes_table(p: &LayoutProblem, o: &LayoutOutcome, md: &mut Markdown) {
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
}

/// Each constraint's g before and after, its value, margin and multiplier.
fn constraints_table(
    study: &PowertrainStudy,
    p: &LayoutProblem,
    o: &LayoutOutcome,
    md: &mut Markdown,
) {
    let mut c = Table::new(&[
        "constraint",
        "as built (g)",
        "optimum (g)",
        "value",
        "margin",
        "binds",
        "multiplier",
    ]);
    let ga = p.constraints(&o.as_built);
    for (i, r) in constraint_rows(study, p, o).into_iter().enumerate() {
        c.push(vec![
            r.name,
            sig(ga[i], 3),
            sig(r.g, 3),
            format!("{} {}", sig(r.value, 4), r.unit),
            sig(r.margin, 3),
            if r.g.abs() < BINDING {
                "yes".into()
            } else {
                String::new()
            },
            r.multiplier.map_or("n/a".into(), |m| {
                format!("{} share per {}", sig(m, 3), r.unit)
            }),
        ]);
    }
    md.para("g = value/limit − 1 for an upper limit, 1 − value/limit for a lower one (a band's lower edge: f_low/f − 1): negative is met, 0 binds, positive is violated. The margin is the distance to the limit on the feasible side.");
    md.table(&c);
}

/// The KKT line and the variables on a bound with their multipliers.
fn optimality(study: &PowertrainStudy, p: &LayoutProblem, o: &LayoutOutcome, md: &mut Markdown) {
    md.heading("Optimality");
    md.para(&format!(
        "Multipliers from clarabel's duals of the SLP's linear subproblem solved once more at the optimum with a trust radius of 10⁻³ (optimise::kkt, as for `optimise mounts`): each is the least target KED (as a share, 1 = 100 %) gained per unit of its limit relaxed; a bound's multiplier is per unit of its variable. {}.",
        optimality_line(o)
    ));
    let mut b = Table::new(&["variable on a bound", "bound", "multiplier", "per"]);
    let mut any = false;
    for (i, v) in p.variables.iter().enumerate() {
        if let Some(m) = bound_multiplier(p, o, i) {
            any = true;
            b.push(vec![
                v.name.clone(),
                bound_flag(o.best.u[i]).into(),
                sig(m, 3),
                format!("share per {}", unit(study, v.knob)),
            ]);
        }
    }
    if !any {
        md.para("No variable sits on a bound.");
    } else {
        md.table(&b);
    }
}
