//! `optimise modes`: undamped coupled modes and damped modes per case → modes.csv,
//! mode_shapes.csv.

use crate::analysis::modes::{damped_modes, undamped_modes, UndampedMode};
use crate::model::Model;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::Study;

use super::JobError;

/// Undamped modes of the study's model (shared with `summary`).
pub(super) fn undamped(study: &Study) -> Result<Vec<UndampedMode>, JobError> {
    undamped_modes(&study.model())
        .ok_or_else(|| JobError::Analysis("the mass matrix is not positive definite".into()))
}

/// Run the job.
pub fn modes(study: &Study) -> Result<Artifacts, JobError> {
    let model = study.model();
    let und = undamped(study)?;
    let mut table = Table::new(&[
        "case",
        "mode",
        "undamped_hz",
        "damped_hz",
        "damping_ratio",
        "dominant_dof",
        "natural_hz",
        "mac",
        "dominant_energy_share",
        "dominant_body",
    ]);
    let mut console = Table::new(&[
        "case",
        "mode",
        "undamped Hz",
        "damped Hz",
        "ζ",
        "dominant DOF",
        "dominant body",
    ]);
    let body_name = |b: usize| study.network.bodies[b].name.clone();
    for (k, m) in und.iter().enumerate() {
        let dof = &model.dofs[m.dominant_dof].name;
        table.push(vec![
            "undamped".into(),
            (k + 1).to_string(),
            num(m.frequency_hz),
            num(m.frequency_hz),
            "0".into(),
            dof.clone(),
            num(m.frequency_hz),
            "1".into(),
            num(m.energy_shares[m.dominant_dof]),
            body_name(m.dominant_body),
        ]);
        console.push(vec![
            "undamped".into(),
            (k + 1).to_string(),
            sig(m.frequency_hz, 4),
            sig(m.frequency_hz, 4),
            "0".into(),
            dof.clone(),
            body_name(m.dominant_body),
        ]);
    }
    for case in &study.cases {
        let damped = damped_modes(&model, case, &und).ok_or_else(|| {
            JobError::Analysis(format!(
                "the damped eigen-solve failed for case `{}`",
                case.name
            ))
        })?;
        for d in &damped {
            let dof = &model.dofs[d.dominant_dof].name;
            let u = &und[d.undamped];
            table.push(vec![
                case.name.clone(),
                (d.undamped + 1).to_string(),
                num(u.frequency_hz),
                num(d.damped_hz),
                num(d.damping_ratio),
                dof.clone(),
                num(d.natural_hz),
                num(d.mac),
                String::new(),
                body_name(d.dominant_body),
            ]);
            console.push(vec![
                case.name.clone(),
                (d.undamped + 1).to_string(),
                sig(u.frequency_hz, 4),
                sig(d.damped_hz, 4),
                sig(d.damping_ratio, 3),
                dof.clone(),
                body_name(d.dominant_body),
            ]);
        }
    }
    let mut out = Artifacts::default();
    out.file("modes.csv", table.to_csv());
    out.file("mode_shapes.csv", shapes(&model, &und).to_csv());
    out.console = format!("{}: modes\n{}", study.name, console.to_text());
    let bushed: Vec<&str> = study
        .cases
        .iter()
        .filter(|c| c.rates.iter().any(|r| r.series_stiffness.is_some()))
        .map(|c| c.name.as_str())
        .collect();
    if !bushed.is_empty() {
        out.console.push_str(&format!(
            "\nnote: in case(s) {}, dampers on end bushes enter the damped modes as rigid-ended \
             (the bushes' internal state is not in the 2n state-space form); frf and mounts \
             solve them exactly.",
            bushed.join(", ")
        ));
    }
    Ok(out)
}

/// mode_shapes.csv: each undamped mode's shape, scaled to its largest entry.
fn shapes(model: &Model, und: &[UndampedMode]) -> Table {
    let mut shapes = Table::new(&["mode", "undamped_hz", "dof", "shape", "energy_share"]);
    for (k, m) in und.iter().enumerate() {
        // Scale to the largest translational-or-rotational entry so shapes read as ratios.
        let peak = m
            .shape
            .iter()
            .fold(0.0_f64, |a, &v| if v.abs() > a.abs() { v } else { a });
        for (i, &v) in m.shape.iter().enumerate() {
            shapes.push(vec![
                (k + 1).to_string(),
                num(m.frequency_hz),
                model.dofs[i].name.clone(),
                num(if peak != 0.0 { v / peak } else { v }),
                num(m.energy_shares[i]),
            ]);
        }
    }
    shapes
}
