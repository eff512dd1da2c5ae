//! The carpets of `optimise mounts` as files: carpet.csv (every carpet's points), carpet.svg
//! (carpet_2.svg … for further carpets) and the report's paragraph under a re-optimised
//! carpet. Formatting only: nothing here calls into `optimise`.
//!
//! Neighbours: values from [`super::carpets`]; drawn with `report::carpet`; called by
//! [`super::views`].

use crate::optimise::problem::{CarpetMode, Measure};
use crate::report::carpet::{render_carpet, CarpetAxis, CarpetLimit, CarpetPlot};
use crate::report::table::{labelled, num, sig, unit_after, Table};

use super::super::JobError;
use super::measure_words::{measure_reading, measure_text, measure_unit};
use super::optimality::constraint_unit;
use super::run::{CarpetRun, MountsRun};

/// carpet.csv: the contract's columns, then the carpet's number and what it draws, its mode,
/// every variable's value at the cell (held, or re-optimised) and, for re-optimised cells,
/// whether the cell's SLP converged and why it stopped (empty for a slice).
pub(super) fn carpet_csv(r: &MountsRun) -> Table {
    let mut header: Vec<String> = vec!["x".into(), "y".into(), "objective".into()];
    header.extend(r.problem.constraints.iter().map(|k| k.name.clone()));
    header.extend(["feasible", "carpet", "shown", "shown_read", "shown_unit"].map(String::from));
    header.push("mode".into());
    header.extend(
        r.problem
            .variables
            .iter()
            .map(|v| format!("{} [{}]", v.name, v.unit)),
    );
    header.extend(["converged", "termination"].map(String::from));
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for (k, c) in r.carpets.iter().enumerate() {
        let measure = shown_measure(r, c);
        let reading = measure_reading(r.study, measure);
        let unit = reading.header(r.study, measure);
        for (i, (e, v)) in c.evaluations.iter().zip(&c.shown).enumerate() {
            let mut row = vec![
                num(e.x[c.spec.x]),
                num(e.x[c.spec.y]),
                num(e.objective.value),
            ];
            row.extend(e.constraints.iter().map(|k| num(k.value)));
            row.push(if e.feasible() { "1" } else { "0" }.into());
            row.push((k + 1).to_string());
            row.push(num(*v));
            row.push(num(v * reading.scale));
            row.push(unit.clone());
            row.push(c.spec.mode.name().into());
            row.extend(e.x.iter().map(|x| num(*x)));
            match c.solves.get(i) {
                Some(s) => {
                    row.push(if s.termination.converged() { "1" } else { "0" }.into());
                    row.push(s.termination.to_string());
                }
                None => row.extend([String::new(), String::new()]),
            }
            t.push(row);
        }
    }
    t
}

/// The measure carpet `c` draws: its `of`, else the objective.
fn shown_measure<'a>(r: &'a MountsRun, c: &'a CarpetRun) -> &'a Measure {
    c.spec
        .shows
        .as_ref()
        .unwrap_or(&r.problem.objective.measure)
}

pub(super) fn carpet_svg(r: &MountsRun, c: &CarpetRun) -> Result<String, JobError> {
    let study = r.study;
    let (sx, sy) = (c.spec.x, c.spec.y);
    let axis = |i: usize| {
        let v = &r.problem.variables[i];
        CarpetAxis {
            label: labelled(&v.name, &v.unit),
            lower: v.lower,
            upper: v.upper,
            log: v.log,
        }
    };
    let (ax, ay) = (axis(sx), axis(sy));
    let measure = shown_measure(r, c);
    let reading = measure_reading(study, measure);
    let value_label = format!(
        "{} ({})",
        study.outputs[measure.output].name,
        reading.label()
    );
    let values: Vec<f64> = c.shown.iter().map(|v| v * reading.scale).collect();
    let (limits, caption) = match c.spec.mode {
        CarpetMode::Slice => (slice_limits(r, c), slice_caption(r, c)),
        CarpetMode::Reoptimise => (feasible_region(r, c), reoptimised_caption(r, c)),
    };
    let title = format!(
        "{}: {} over {} × {}",
        study.name,
        measure_text(study, measure),
        r.problem.variables[sx].name,
        r.problem.variables[sy].name
    );
    let markers = vec![(
        c.as_built_unit.0,
        c.as_built_unit.1,
        study.as_built_label.clone(),
    )];
    Ok(render_carpet(&CarpetPlot {
        title: &title,
        caption: &caption,
        x: &ax,
        y: &ay,
        value_label: &value_label,
        resolution: c.spec.resolution,
        values: &values,
        limits: &limits,
        optimum: c.optimum_unit,
        markers: &markers,
    })?)
}

/// A slice's limits: each constraint's line at its limit.
fn slice_limits(r: &MountsRun, c: &CarpetRun) -> Vec<CarpetLimit> {
    r.problem
        .constraints
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let first = &c.evaluations[0].constraints[i];
            CarpetLimit {
                label: format!(
                    "{} ≤ {} {}",
                    k.name,
                    sig(first.value + first.margin, 3),
                    constraint_unit(r.study, &k.kind)
                ),
                normalised: c
                    .evaluations
                    .iter()
                    .map(|e| e.constraints[i].normalised)
                    .collect(),
            }
        })
        .collect()
}

/// A re-optimised carpet's one limit: where some design meets every limit. At a feasible
/// cell the re-optimised design usually sits on its binding limits (g = 0 to rounding), so
/// each constraint's own line would trace noise; the edge of the feasible region is the
/// line to read. Feasible cells are just below 0 and an infeasible one is its least
/// violation, so the line lies between the last feasible and first infeasible cell, at the
/// feasible one's side.
fn feasible_region(r: &MountsRun, c: &CarpetRun) -> Vec<CarpetLimit> {
    if r.problem.constraints.is_empty() {
        return Vec::new();
    }
    let normalised = c
        .evaluations
        .iter()
        .map(|e| {
            if e.feasible() {
                -f64::MIN_POSITIVE
            } else {
                e.violation()
            }
        })
        .collect();
    vec![CarpetLimit {
        label: "every limit can be met".into(),
        normalised,
    }]
}

/// The cells of `c` where a feasible design was found, and all of them.
fn feasible_count(c: &CarpetRun) -> (usize, usize) {
    let feasible = c.evaluations.iter().filter(|e| e.feasible()).count();
    (feasible, c.evaluations.len())
}

/// "re-optimised at each point: …; 812 of 1681 points feasible".
fn reoptimised_caption(r: &MountsRun, c: &CarpetRun) -> String {
    let others: Vec<&str> = r
        .problem
        .variables
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != c.spec.x && *i != c.spec.y)
        .map(|(_, v)| v.name.as_str())
        .collect();
    let (feasible, all) = feasible_count(c);
    format!(
        "mode reoptimise: {} re-optimised at each point; {feasible} of {all} points feasible",
        others.join(", ")
    )
}

/// The report's paragraph under a re-optimised carpet: what each point is, how many are
/// feasible, how the cells' solves ended and the best point.
pub(super) fn reoptimised_text(r: &MountsRun, c: &CarpetRun) -> String {
    let (feasible, all) = feasible_count(c);
    let converged = c
        .solves
        .iter()
        .filter(|s| s.termination.converged())
        .count();
    let evaluations: usize = c.solves.iter().map(|s| s.evaluations).sum();
    let mut s = format!(
        "Carpet of re-optimised points (`mode = \"reoptimise\"`): at each point {} and {} are \
         held at the point's values and the other variables minimise the objective under \
         every limit (the main job's SLP, warm-started from the neighbouring point). {feasible} \
         of {all} points have a feasible design (hatched where none was found); {converged} of \
         {} solves converged; {evaluations} designs evaluated.",
        r.problem.variables[c.spec.x].name,
        r.problem.variables[c.spec.y].name,
        c.solves.len()
    );
    let best = c
        .evaluations
        .iter()
        .filter(|e| e.feasible())
        .min_by(|a, b| a.objective.value.total_cmp(&b.objective.value));
    if let Some(e) = best {
        let unit = measure_unit(r.study, &r.problem.objective.measure);
        s.push_str(&format!(
            " Least objective on the grid: {} {unit} at {} = {}, {} = {}.",
            sig(e.objective.value, 5),
            r.problem.variables[c.spec.x].name,
            sig(e.x[c.spec.x], 4),
            r.problem.variables[c.spec.y].name,
            sig(e.x[c.spec.y], 4)
        ));
    }
    s
}

/// "other variables held at the optimum: …".
fn slice_caption(r: &MountsRun, c: &CarpetRun) -> String {
    let (sx, sy) = (c.spec.x, c.spec.y);
    let held: Vec<String> = r
        .problem
        .variables
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != sx && *i != sy)
        .map(|(i, v)| {
            format!(
                "{} = {}{}",
                v.name,
                sig(c.held_at[i], 4),
                unit_after(&v.unit)
            )
        })
        .collect();
    if held.is_empty() {
        "no other variables".to_string()
    } else {
        format!("other variables held at the optimum: {}", held.join(", "))
    }
}
