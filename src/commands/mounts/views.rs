//! The carpets and the exact front of `optimise mounts` as files: carpet.csv, carpet.svg
//! (carpet_2.svg …, written by [`super::carpet_views`]), pareto.csv, pareto.svg and their
//! report sections.
//! Formatting only: nothing here calls into `optimise`.
//!
//! Neighbours: values from [`super::carpets`] and [`super::front`]; drawn with
//! `report::carpet` and `report::front_plot`.

use crate::optimise::problem::CarpetMode;
use crate::report::front_plot::{render_front, FrontPlot};
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::Study;

use super::super::JobError;
use super::carpet_views;
use super::front::PlanePoint;
use super::run::{FrontRun, MountsRun};
use crate::report::table::unit_after;

pub use super::measure_words::{measure_reading, measure_text, measure_unit, Reading};

const NO_FEASIBLE: &str = "no feasible design on the front: every ε point violates a constraint";

/// The carpets' and the front's files and report sections.
pub fn carpets_and_front(
    r: &MountsRun,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> Result<(), JobError> {
    if !r.carpets.is_empty() {
        out.file("carpet.csv", carpet_views::carpet_csv(r).to_csv());
        md.heading("Carpets");
    }
    for (k, c) in r.carpets.iter().enumerate() {
        let name = if k == 0 {
            "carpet.svg".to_string()
        } else {
            format!("carpet_{}.svg", k + 1)
        };
        out.file(name.clone(), carpet_views::carpet_svg(r, c)?);
        md.image(&format!("carpet {}", k + 1), &name);
        if c.spec.mode == CarpetMode::Reoptimise {
            md.para(&carpet_views::reoptimised_text(r, c));
        }
    }
    if let Some(f) = &r.pareto {
        front_files(r, f, out, md)?;
    }
    Ok(())
}

/// The front as the report reads it: each measure times its [`Reading::scale`] (the
/// hypervolume times both), so a measure under a named load case reads in the unit of a
/// constraint on it.
pub fn read_front(study: &Study, f: &FrontRun) -> FrontRun {
    let (s1, s2) = (
        measure_reading(study, &f.spec.first.measure).scale,
        measure_reading(study, &f.spec.second.measure).scale,
    );
    let scaled = |p: &PlanePoint| PlanePoint {
        first: p.first * s1,
        second: p.second * s2,
        ..p.clone()
    };
    FrontRun {
        front: f.front.iter().map(scaled).collect(),
        cloud: f.cloud.iter().map(scaled).collect(),
        as_built: scaled(&f.as_built),
        optimum: scaled(&f.optimum),
        hypervolume: f
            .hypervolume
            .map(|(hv, (a, b))| (hv * s1 * s2, (a * s1, b * s2))),
        ..f.clone()
    }
}

/// pareto.csv: the two measures per unit of their load cases (the contract's first columns),
/// the variables, the knee flag, then each measure under a named load case as read (× its
/// amplitude), its unit in the header.
fn pareto_csv(r: &MountsRun, f: &FrontRun) -> Table {
    let study = r.study;
    let (m1, m2) = (&f.spec.first, &f.spec.second);
    let (u1, u2) = (
        measure_unit(study, &m1.measure),
        measure_unit(study, &m2.measure),
    );
    let mut header = vec![format!("{} [{u1}]", m1.name), format!("{} [{u2}]", m2.name)];
    header.extend(
        r.problem
            .variables
            .iter()
            .map(|v| format!("{} [{}]", v.name, v.unit)),
    );
    header.push("knee".into());
    let read: Vec<(usize, Reading)> = [m1, m2]
        .iter()
        .enumerate()
        .map(|(k, m)| (k, measure_reading(study, &m.measure)))
        .filter(|(_, rd)| !rd.under.is_empty())
        .collect();
    for (k, rd) in &read {
        let m = if *k == 0 { m1 } else { m2 };
        header.push(format!("{} [{}]", m.name, rd.header(study, &m.measure)));
    }
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for (i, p) in f.front.iter().enumerate() {
        let mut row = vec![num(p.first), num(p.second)];
        row.extend(p.x.iter().map(|v| num(*v)));
        row.push(if f.knee == Some(i) { "1" } else { "0" }.into());
        for (k, rd) in &read {
            row.push(num(if *k == 0 { p.first } else { p.second } * rd.scale));
        }
        t.push(row);
    }
    t
}

fn front_files(
    r: &MountsRun,
    f: &FrontRun,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> Result<(), JobError> {
    let study = r.study;
    out.file("pareto.csv", pareto_csv(r, f).to_csv());
    let raw = f;
    let f = &read_front(study, raw);
    let (m1, m2) = (&f.spec.first, &f.spec.second);
    let (u1, u2) = (
        measure_reading(study, &m1.measure).label(),
        measure_reading(study, &m2.measure).label(),
    );
    let cloud: Vec<(f64, f64, bool)> = f
        .cloud
        .iter()
        .map(|p| (p.first, p.second, p.feasible))
        .collect();
    let front: Vec<(f64, f64)> = f.front.iter().map(|p| (p.first, p.second)).collect();
    let x_label = format!("{}: {} ({u1})", m1.name, measure_text(study, &m1.measure));
    let y_label = format!("{}: {} ({u2})", m2.name, measure_text(study, &m2.measure));
    let caption = match (&f.hypervolume, f.conflicting) {
        (Some((hv, rf)), true) => format!(
            "{} front points by ε-constraint; hypervolume {} {} to the reference point ({} {}, {} {})",
            f.front.len(),
            sig(*hv, 4),
            hypervolume_unit(study, f),
            sig(rf.0, 4),
            measure_reading(study, &m1.measure).unit,
            sig(rf.1, 4),
            measure_reading(study, &m2.measure).unit
        ),
        _ => format!(
            "{} and {} do not conflict: one design minimises both",
            m1.name, m2.name
        ),
    };
    let title = format!("{}: {} against {}", study.name, m1.name, m2.name);
    let markers = vec![(
        f.as_built.first,
        f.as_built.second,
        study.as_built_label.clone(),
    )];
    out.file(
        "pareto.svg",
        render_front(&FrontPlot {
            title: &title,
            x_label: &x_label,
            y_label: &y_label,
            cloud: &cloud,
            front: &front,
            knee: f.knee,
            optimum: (f.optimum.first, f.optimum.second),
            markers: &markers,
            caption: &caption,
        })?,
    );
    md.heading(&format!("Front: {} against {}", m1.name, m2.name));
    md.para(&front_text(r, raw));
    md.image("front", "pareto.svg");
    Ok(())
}

/// The hypervolume's unit: the product of the two measures' units as read.
fn hypervolume_unit(study: &Study, f: &FrontRun) -> String {
    format!(
        "{} × {}",
        measure_reading(study, &f.spec.first.measure).unit,
        measure_reading(study, &f.spec.second.measure).unit
    )
}

/// The front's line on stdout, each measure as read ([`read_front`]) with its unit.
pub fn front_console(r: &MountsRun, f: &FrontRun) -> String {
    let study = r.study;
    let f = &read_front(study, f);
    let (m1, m2) = (&f.spec.first.name, &f.spec.second.name);
    let (r1, r2) = (
        measure_reading(study, &f.spec.first.measure),
        measure_reading(study, &f.spec.second.measure),
    );
    if f.front.is_empty() {
        return format!("front {m1} vs {m2}: {NO_FEASIBLE}\n");
    }
    match (&f.hypervolume, f.conflicting) {
        (Some((hv, rf)), true) => format!(
            "front {m1} vs {m2}: {} optimal designs, {m1} {}–{} {}, {m2} {}–{} {}; hypervolume {} {} (reference {m1} {}, {m2} {})\n",
            f.front.len(),
            sig(f.front[0].first, 5),
            sig(f.front[f.front.len() - 1].first, 5),
            r1.label(),
            sig(f.front[f.front.len() - 1].second, 5),
            sig(f.front[0].second, 5),
            r2.label(),
            sig(*hv, 5),
            hypervolume_unit(study, f),
            sig(rf.0, 5),
            sig(rf.1, 5)
        ),
        _ => format!(
            "front {m1} vs {m2}: the two measures do not conflict — one design minimises both ({m1} {} {}, {m2} {} {}); no front drawn\n",
            sig(f.front[0].first, 5),
            r1.unit,
            sig(f.front[0].second, 5),
            r2.label()
        ),
    }
}

/// The front's paragraph in the report, each measure as read ([`read_front`]) with its unit.
pub fn front_text(r: &MountsRun, f: &FrontRun) -> String {
    let study = r.study;
    let f = &read_front(study, f);
    let (m1, m2) = (&f.spec.first, &f.spec.second);
    let (r1, r2) = (
        measure_reading(study, &m1.measure),
        measure_reading(study, &m2.measure),
    );
    let (u1, u2) = (&r1.unit, &r2.unit);
    let design = |x: &[f64]| {
        r.problem
            .variables
            .iter()
            .zip(x)
            .map(|(v, x)| format!("{} = {}{}", v.name, sig(*x, 4), unit_after(&v.unit)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if f.front.is_empty() {
        return format!("{}.", NO_FEASIBLE);
    }
    if !f.conflicting {
        let p = &f.front[0];
        return format!(
            "{} and {} do not conflict: their constrained optima coincide (within {} relative), \
             so there is no front to draw — one design minimises both: {} {} {u1}, {} {} {}, at {}.",
            m1.name,
            m2.name,
            super::front::COINCIDE,
            m1.name,
            sig(p.first, 5),
            m2.name,
            sig(p.second, 5),
            r2.label(),
            design(&p.x)
        );
    }
    let (a, b) = (&f.front[0], &f.front[f.front.len() - 1]);
    let mut s = format!(
        "{} non-dominated designs, each the optimum of the constrained problem with {} ≤ ε \
         (augmented ε-constraint, {} ε values, {} solver evaluations). {} runs from {} {} (its \
         own optimum) to {} (at the {} optimum), {} from {} to {} {}.",
        f.front.len(),
        m2.name,
        f.spec.points,
        f.evaluations,
        m1.name,
        sig(a.first, 5),
        r1.label(),
        sig(b.first, 5),
        m2.name,
        m2.name,
        sig(a.second, 5),
        sig(b.second, 5),
        r2.label()
    );
    if let Some((hv, rf)) = &f.hypervolume {
        s.push_str(&format!(
            " Hypervolume {} {} with the reference point ({} {} {u1}, {} {} {u2}) = the front's worst values + 10 % of its extent.",
            sig(*hv, 5),
            hypervolume_unit(study, f),
            m1.name,
            sig(rf.0, 5),
            m2.name,
            sig(rf.1, 5)
        ));
    }
    match f.knee.map(|k| &f.front[k]) {
        Some(k) => s.push_str(&format!(
            " Knee (farthest from the line joining the extremes, both measures scaled to the front): {} {} {u1}, {} {} {u2}, at {}.",
            m1.name,
            sig(k.first, 4),
            m2.name,
            sig(k.second, 4),
            design(&k.x)
        )),
        None => s.push_str(" No knee: the front has fewer than three points or no extent."),
    }
    s
}
