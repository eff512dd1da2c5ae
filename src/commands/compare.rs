//! Overlay of a study's transfer mobilities on its rigid counterpart's (`[study]
//! rigid_counterpart`): one `compare_<output>.svg` per output both studies have, with every
//! damping case both have, so the shake model's extra resonance and its shifts show against
//! the six-DOF car of fig. 3.1.
//!
//! Neighbours: uses `analysis::frf`, `model`, `report`, `report::svg`, `study`; used by
//! `commands::frf`.

use crate::analysis::frf::FrfEngine;
use crate::model::response_unit;
use crate::report::svg::{render_line_plot, LinePlot, Series};
use crate::report::Artifacts;
use crate::study::Study;

use super::JobError;

/// |H| of output `name` of `study` under case `case` over `frequencies`.
fn magnitudes(
    study: &Study,
    case: usize,
    name: &str,
    frequencies: &[f64],
) -> Result<Option<Vec<(f64, f64)>>, JobError> {
    let Some(probe) = study.outputs.iter().find(|p| p.name == name) else {
        return Ok(None);
    };
    let model = study.model();
    let load = model.unit_load_vector(&study.network, study.load.at);
    let engine = FrfEngine::new(
        &model,
        &study.network,
        &study.cases[case],
        &load,
        std::slice::from_ref(probe),
    );
    let r = engine.sweep(frequencies)?;
    Ok(Some(
        frequencies
            .iter()
            .zip(r)
            .map(|(&f, h)| (f, h[0].norm()))
            .collect(),
    ))
}

/// Add the overlays to `out` (nothing when the study has no rigid counterpart).
pub fn add_overlays(
    study: &Study,
    frequencies: &[f64],
    out: &mut Artifacts,
) -> Result<(), JobError> {
    let Some(rigid) = study.rigid_counterpart.as_deref() else {
        return Ok(());
    };
    for probe in &study.outputs {
        let mut series = Vec::new();
        for (c, case) in study.cases.iter().enumerate() {
            let Some(rc) = rigid.case_index(&case.name) else {
                continue;
            };
            let Some(r) = magnitudes(rigid, rc, &probe.name, frequencies)? else {
                continue;
            };
            let own = magnitudes(study, c, &probe.name, frequencies)?.unwrap_or_default();
            series.push(Series {
                label: format!("{} ({})", case.name, rigid.stem()),
                points: r,
            });
            series.push(Series {
                label: format!("{} ({})", case.name, study.stem()),
                points: own,
            });
        }
        if series.is_empty() {
            continue;
        }
        let title = format!(
            "{}: {} against the rigid counterpart",
            study.name, probe.name
        );
        let y_label = format!("|{}|, {}", probe.name, response_unit(study.units, probe));
        let svg = render_line_plot(&LinePlot::frequency_response(
            &title,
            &y_label,
            &series,
            &[],
        ))?;
        out.file(format!("compare_{}.svg", probe.name), svg);
    }
    Ok(())
}
