//! The verdict of `optimise mounts` in an engineer's words: what the mounts, dampers and
//! bushes should be (each variable as built → optimum), what binds and what relaxing it by
//! 10 % buys (re-solved, not extrapolated), which variables sit on a bound and what the bound
//! costs, and what the optimum costs in noise, travel and road holding against the as-built
//! car. Written for every study with a response limit, relative to the as-built car or
//! absolute: the answer to "what should they be, and what does it cost". When no design
//! meets every limit it says so: the design is "the best found", violated limits are "not
//! met" (never binding), and a limit the as-built car already breaks is named.
//!
//! The re-solves are [`super::relax`]'s, in the job's run stage; [`section`] and [`console`]
//! only format the [`MountsRun`].

use crate::optimise::kkt::Bound;
use crate::optimise::problem::{ConstraintKind, LimitBasis};
use crate::report::markdown::Markdown;
use crate::report::table::{sig, unit_after, unit_cell, Table};

use super::optimality::{active, constraint_unit, limit_of, limit_state, LimitState};
use super::relax::{Relaxed, RELAXATION};
use super::run::MountsRun;

/// "+12 %" or "−3.4 %" from `from` to `to`; "" when `from` is 0.
fn change(from: f64, to: f64) -> String {
    if from == 0.0 {
        return if to == 0.0 {
            "none".into()
        } else {
            "added".into()
        };
    }
    let p = 100.0 * (to / from - 1.0);
    format!("{}{} %", if p < 0.0 { "−" } else { "+" }, sig(p.abs(), 3))
}

/// Amplitude ratio in dB, 20 log10(to/from).
fn db(from: f64, to: f64) -> String {
    if from > 0.0 && to > 0.0 {
        let d = 20.0 * (to / from).log10();
        if d.abs() < 0.005 {
            // At its limit: "−0.00 dB" would read as a loss that is not there.
            return "0.00 dB".into();
        }
        format!("{}{:.2} dB", if d < 0.0 { "−" } else { "+" }, d.abs())
    } else {
        "n/a".into()
    }
}

/// Each variable: as built, optimum, change, bound and what the bound costs.
fn variables_table(r: &MountsRun, obj_unit: &str) -> Table {
    let best = r.best();
    let mut t = Table::new(&[
        "variable",
        "as built",
        "optimum",
        "change",
        "unit",
        "on a bound",
    ]);
    for (i, v) in r.problem.variables.iter().enumerate() {
        t.push(vec![
            v.name.clone(),
            sig(r.as_built.x[i], 4),
            sig(best.x[i], 4),
            change(r.as_built.x[i], best.x[i]),
            unit_cell(&v.unit),
            bound_cost(r, obj_unit, i),
        ]);
    }
    t
}

/// True when the objective alone would improve by moving variable `i` off its bound into
/// the box: the constraints, not the objective, hold it there.
fn held_by_constraints(r: &MountsRun, i: usize) -> bool {
    let g = r.objective_gradient.get(i).copied().unwrap_or(0.0);
    match r.kkt.as_ref().map(|k| k.bounds[i]) {
        Some(Bound::Lower) => g < 0.0,
        Some(Bound::Upper) => g > 0.0,
        _ => false,
    }
}

/// "lower (0.25): moving it 10 % further would lower the objective by ≈ x" or "".
fn bound_cost(r: &MountsRun, obj_unit: &str, i: usize) -> String {
    let Some(k) = &r.kkt else {
        return String::new();
    };
    let v = &r.problem.variables[i];
    let (name, at) = match k.bounds[i] {
        Bound::Free => return String::new(),
        Bound::Lower => ("lower", v.lower),
        Bound::Upper => ("upper", v.upper),
    };
    let multiplier = format!(
        "bound multiplier {} {}",
        sig(super::optimality::bound_multiplier(r, i).unwrap_or(0.0), 3),
        super::optimality::bound_multiplier_unit(r, obj_unit, i)
    );
    if held_by_constraints(r, i) {
        // The objective's own slope points into the box: the binding limits price it out.
        return format!(
            "{name} ({}{}): the objective alone would gain from moving it in (∂objective/∂x = \
             {} {obj_unit} per {}), but the binding constraints cost more than that gains \
             ({multiplier})",
            sig(at, 4),
            unit_after(&v.unit),
            sig(r.objective_gradient[i], 3),
            unit_cell(&v.unit)
        );
    }
    if at == 0.0 {
        // A rate or rate scale cannot go below nothing: the multiplier says each bit costs.
        return format!(
            "{name} (0): none wanted — any of it makes the objective worse ({multiplier})"
        );
    }
    // 10 % of the bound's value, in unit-cube length.
    let dx = RELAXATION * at.abs();
    let du = if v.log {
        (1.0 + RELAXATION).ln() / (v.upper / v.lower).ln()
    } else {
        dx / (v.upper - v.lower)
    };
    format!(
        "{name} ({}{}): the objective keeps improving past it and no modelled limit stops it \
         first, so the bound (the design range the study allows) is what holds it; \
         {multiplier}, ≈ {} {obj_unit} less objective for the bound moved 10 %",
        sig(at, 4),
        unit_after(&v.unit),
        sig(k.bound_multipliers[i] * du, 3)
    )
}

/// Each constraint: as built, optimum, change in dB, its limit, binding, multiplier and what
/// 10 % more of it buys.
fn constraints_table(r: &MountsRun, obj_unit: &str) -> Table {
    let best = r.best();
    let mut t = Table::new(&[
        "constraint",
        "as built",
        "optimum",
        "change",
        "limit",
        "unit",
        "binds",
        "multiplier",
        "10 % more limit gives",
    ]);
    for (i, c) in r.problem.constraints.iter().enumerate() {
        let (a, b) = (r.as_built.constraints[i].value, best.constraints[i].value);
        let limit = b + best.constraints[i].margin;
        let relaxed = r.relaxed.iter().find(|x| x.constraint == i);
        let state = limit_state(r, i);
        let binds = matches!(state, LimitState::Active(_));
        t.push(vec![
            c.name.clone(),
            sig(a, 4),
            sig(b, 4),
            match c.kind {
                ConstraintKind::Response { .. } => db(a, b),
                _ => change(a, b),
            },
            limit_text(&c.kind, limit),
            unit_cell(&constraint_unit(r.study, &c.kind)),
            match state {
                LimitState::Active(_) => "yes",
                LimitState::Slack => "no",
                LimitState::Violated => "violated",
            }
            .into(),
            match state {
                LimitState::Active(Some(_)) => format!(
                    "{} {}",
                    super::optimality::multiplier_text(r, i),
                    super::optimality::multiplier_unit(r, obj_unit, i)
                ),
                _ => super::optimality::multiplier_text(r, i),
            },
            match relaxed {
                Some(Relaxed {
                    objective: Some(o), ..
                }) => format!("{} ({})", sig(*o, 4), change(best.objective.value, *o)),
                Some(Relaxed {
                    objective: None, ..
                }) => "no feasible re-solve".into(),
                None if binds && !matches!(c.kind, ConstraintKind::Response { .. }) => {
                    "n/a (not a response limit)".into()
                }
                None if binds => "not re-solved (multiplier 0)".into(),
                None => String::new(),
            },
        ]);
    }
    t
}

/// The limit, with the as-built value and ratio it came from.
fn limit_text(kind: &ConstraintKind, limit: f64) -> String {
    match kind {
        ConstraintKind::Response {
            basis:
                LimitBasis::RelativeToAsBuilt {
                    ratio,
                    db: Some(d),
                    as_built_value,
                },
            ..
        } => format!(
            "{} ({d:+} dB on as built {}: ×{})",
            sig(limit, 4),
            sig(*as_built_value, 4),
            sig(*ratio, 4)
        ),
        ConstraintKind::Response {
            basis:
                LimitBasis::RelativeToAsBuilt {
                    ratio,
                    as_built_value,
                    ..
                },
            ..
        } => format!(
            "{} (×{} as built {})",
            sig(limit, 4),
            sig(*ratio, 4),
            sig(*as_built_value, 4)
        ),
        _ => sig(limit, 4),
    }
}

/// The sentences of the answer: objective gain, what binds (or what cannot be met), what
/// the as-built car already breaks, what sits on a bound.
fn summary(r: &MountsRun, obj_unit: &str) -> Vec<String> {
    let best = r.best();
    let (a, b) = (r.as_built.objective.value, best.objective.value);
    let feasible = best.feasible();
    let at = if feasible {
        "at the optimum"
    } else {
        "at the best design found, which does not meet every limit"
    };
    let mut lines = vec![format!(
        "Objective {} {obj_unit} as built → {} {at} ({}, {}).",
        sig(a, 4),
        sig(b, 4),
        change(a, b),
        db(a, b)
    )];
    lines.extend(super::edges::verdict_line(r, obj_unit));
    if let Some(text) = broken_as_built(r) {
        lines.push(text);
    }
    let n = r.problem.constraints.len();
    let names = |want: &dyn Fn(usize) -> bool| -> Vec<String> {
        (0..n)
            .filter(|&i| want(i))
            .map(|i| r.problem.constraints[i].name.clone())
            .collect()
    };
    let violated = names(&|i| limit_state(r, i) == LimitState::Violated);
    if !violated.is_empty() {
        lines.push(format!(
            "Not met: {} — no design the search found meets every limit together (violated \
             limits are not binding ones: the design is beyond them, not on them).",
            violated.join(", ")
        ));
    }
    if let Some(c) = &r.conflict {
        lines.push(format!("{}.", upper_first(&conflict_text(r, c))));
    }
    let binds = names(&|i| active(r, i) && limit_state(r, i) != LimitState::Active(Some(0.0)));
    let free = names(&|i| limit_state(r, i) == LimitState::Active(Some(0.0)));
    if !free.is_empty() {
        lines.push(format!(
            "At the limit but priced at 0 (active, multiplier 0): {} — moving it alone buys \
             nothing to first order.",
            free.join(", ")
        ));
    }
    lines.push(if !binds.is_empty() {
        format!(
            "Binding: {} — the {} would improve if these were allowed to be worse.",
            binds.join(", "),
            if feasible { "optimum" } else { "design" }
        )
    } else if feasible {
        "No constraint binds: the optimum is limited by the variables' bounds alone.".into()
    } else {
        "No met constraint sits at its limit.".into()
    });
    let on_bound = |held: bool| -> Vec<String> {
        r.kkt
            .iter()
            .flat_map(|k| k.bounds.iter().enumerate())
            .filter(|(i, b)| **b != Bound::Free && held_by_constraints(r, *i) == held)
            .map(|(i, b)| {
                format!(
                    "{} ({})",
                    r.problem.variables[i].name,
                    if *b == Bound::Lower { "lower" } else { "upper" }
                )
            })
            .collect()
    };
    let (pushed, held) = (on_bound(false), on_bound(true));
    if !pushed.is_empty() {
        lines.push(format!(
            "On a bound, pushed there by the objective: {}. Physics puts the optimum there — \
             no modelled limit stops the variable first; what the bound costs is in the table \
             (bound multiplier).",
            pushed.join(", ")
        ));
    }
    if !held.is_empty() {
        lines.push(format!(
            "On a bound, held there by the binding constraints: {} — the objective alone would \
             move it into the range, the limits it would break cost more.",
            held.join(", ")
        ));
    }
    lines
}

/// "the limits a and b cannot be met together: a at best 1.2 mm with the others held
/// (limit 1 mm); …" — the smallest conflicting set of [`super::conflict`].
pub fn conflict_text(r: &MountsRun, c: &super::conflict::Conflict) -> String {
    let names: Vec<&str> = c
        .members
        .iter()
        .map(|&i| r.problem.constraints[i].name.as_str())
        .collect();
    let head = if names.len() == 1 {
        format!(
            "the limit {} cannot be met by any design searched",
            names[0]
        )
    } else {
        format!(
            "the limits {} cannot be met together (each can once the others are let go)",
            names.join(", ")
        )
    };
    let held = if names.len() == 1 {
        "at best"
    } else {
        "at best with the others held"
    };
    let best: Vec<String> = c
        .members
        .iter()
        .zip(&c.best_values)
        .map(|(&i, v)| {
            let con = &r.problem.constraints[i];
            let unit = unit_after(&constraint_unit(r.study, &con.kind));
            let limit = limit_of(&r.best().constraints[i]);
            match v {
                Some(v) => format!(
                    "{} {held} {}{unit} against its limit {}{unit}",
                    con.name,
                    sig(*v, 4),
                    sig(limit, 4)
                ),
                None => format!("{} (limit {}{unit})", con.name, sig(limit, 4)),
            }
        })
        .collect();
    format!("{head}: {}", best.join("; "))
}

fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

/// "As built the car already breaks …": each limit the as-built design does not meet, with
/// its value against the limit; `None` when it meets them all.
fn broken_as_built(r: &MountsRun) -> Option<String> {
    let broken: Vec<String> = r
        .problem
        .constraints
        .iter()
        .zip(&r.as_built.constraints)
        .filter(|(_, c)| c.normalised > 1e-9)
        .map(|(con, c)| {
            let unit = unit_after(&constraint_unit(r.study, &con.kind));
            format!(
                "{} {}{unit} against its limit {}{unit}",
                con.name,
                sig(c.value, 4),
                sig(limit_of(c), 4)
            )
        })
        .collect();
    (!broken.is_empty()).then(|| {
        format!(
            "As built the design already breaks {}: {}.",
            if broken.len() == 1 {
                "a limit"
            } else {
                "limits"
            },
            broken.join("; ")
        )
    })
}

/// What the pitch-plane model does not check, and the static sag it can compute: each
/// variable-rate connector's deflection under the bodies' weights as built and at the
/// optimum. `None` when no variable sets a spring rate.
pub fn not_modelled(r: &MountsRun) -> Option<String> {
    if r.static_sag.is_empty() {
        return None;
    }
    let (study, net) = (r.study, &r.study.network);
    let (len, force) = (study.units.length(), study.units.force());
    let stiffness = study.units.stiffness();
    let g = study.units.standard_gravity();
    let mut carried: Vec<usize> = r
        .static_sag
        .iter()
        .filter_map(|s| match net.connectors[s.connector].a {
            crate::model::Attachment::Body { body, .. } => Some(body),
            crate::model::Attachment::Ground => None,
        })
        .collect();
    carried.sort_unstable();
    carried.dedup();
    let weights: Vec<String> = carried
        .iter()
        .map(|&b| {
            format!(
                "{} m·g = {} {force}",
                net.bodies[b].name,
                sig(net.bodies[b].mass() * g, 4)
            )
        })
        .collect();
    let rows: Vec<String> = r
        .static_sag
        .iter()
        .map(|s| {
            format!(
                "{} {} {len} as built ({} {stiffness}) → {} {len} at the optimum ({} {stiffness}, \
                 carrying {} {force}; {})",
                net.connectors[s.connector].name,
                sig(s.sag_as_built, 4),
                sig(s.rate_as_built, 4),
                sig(s.sag_optimum, 4),
                sig(s.rate_optimum, 4),
                sig(s.load_optimum, 4),
                change(s.sag_as_built, s.sag_optimum)
            )
        })
        .collect();
    Some(format!(
        "**Not checked here.** This pitch-plane model has no limit on the mounts' static sag \
         under the engine's weight and does not model their wind-up under drive torque (torque \
         roll): a softer mount sags and rolls more, and nothing above stops it. The static \
         deflection it can compute, at rest under every body's weight at its c.g. (K x = \
         weight{}{}): {}. Check sag and torque roll against the mounts' travel with `optimise \
         powertrain` (the six-DOF powertrain model, e.g. \
         studies/hillman_minx_1968_powertrain.toml: static sag and mount loads under weight and \
         drive torque) before adopting these rates.",
        if weights.is_empty() { "" } else { "; " },
        weights.join(", "),
        rows.join("; ")
    ))
}

/// The report's "Verdict" section.
pub fn section(r: &MountsRun, obj_unit: &str, md: &mut Markdown) {
    md.heading("Verdict: what the mounts, dampers and bushes should be, and what it costs");
    md.para(&summary(r, obj_unit).join(" "));
    md.table(&variables_table(r, obj_unit));
    let design = if r.best().feasible() {
        "the optimum"
    } else {
        "the best design found"
    };
    md.para(&format!(
        "Constraints at the as-built design and at {design} (change in dB for responses: \
         20 log10(new/as built)). A multiplier is the objective's local gain per unit of \
         limit; the last column re-solves the problem with that limit {} % looser (the study's \
         adaptive multi-start, started from the optimum and the main search's end points), \
         rather than extrapolating the multiplier.",
        sig(100.0 * RELAXATION, 2)
    ));
    md.table(&constraints_table(r, obj_unit));
    if !r.estimates.is_empty() {
        let e: Vec<String> = r
            .estimates
            .iter()
            .map(|d| {
                format!(
                    "{} {} Hz, η = {}",
                    d.name,
                    sig(d.frequency_hz, 4),
                    sig(d.damping_factor, 3)
                )
            })
            .collect();
        md.para(&format!(
            "Decoupled estimates at {design} (natural frequency, eqs 3.3; damping factor η = \
             c/c_c, eqs 3.4): {}.",
            e.join("; ")
        ));
    }
    if let Some(text) = not_modelled(r) {
        md.para(&text);
    }
}

/// The short stdout block.
pub fn console(r: &MountsRun, obj_unit: &str) -> String {
    let best = r.best();
    let mut text = String::from("verdict:\n");
    for line in summary(r, obj_unit) {
        text.push_str(&format!("  {line}\n"));
    }
    for (i, v) in r.problem.variables.iter().enumerate() {
        text.push_str(&format!(
            "  {}: {} → {}{} ({})\n",
            v.name,
            sig(r.as_built.x[i], 4),
            sig(best.x[i], 4),
            unit_after(&v.unit),
            change(r.as_built.x[i], best.x[i])
        ));
    }
    for (i, c) in r.problem.constraints.iter().enumerate() {
        if let ConstraintKind::Response { .. } = c.kind {
            let (a, b) = (r.as_built.constraints[i].value, best.constraints[i].value);
            text.push_str(&format!(
                "  {}: {} → {}{} ({})\n",
                c.name,
                sig(a, 4),
                sig(b, 4),
                unit_after(&constraint_unit(r.study, &c.kind)),
                db(a, b)
            ));
        }
    }
    if !r.static_sag.is_empty() {
        let len = r.study.units.length();
        let rows: Vec<String> = r
            .static_sag
            .iter()
            .map(|s| {
                format!(
                    "{} {} → {} {len}",
                    r.study.network.connectors[s.connector].name,
                    sig(s.sag_as_built, 4),
                    sig(s.sag_optimum, 4)
                )
            })
            .collect();
        text.push_str(&format!(
            "  not checked: static sag and torque roll (use optimise powertrain); static sag under \
             weight {}\n",
            rows.join(", ")
        ));
    }
    text
}
