//! `optimise powertrain STUDY`: the six-DOF powertrain on its mounts (issue 13) → ked.csv,
//! ked_tra.csv, tra.csv, statics.csv, placement.csv, response.csv, report.md, ked.svg,
//! views.svg, placement.svg, response_<excitation>.svg.
//!
//! Run → typed result ([`run::PowertrainRun`]) → render ([`render`], [`plots`]); the renderers
//! never call back into an analysis.

mod layout;
mod plots;
mod render;
mod robust;
mod run;

pub use run::{run, PlacementRow, PowertrainRun, LAYOUT_SLP};

use crate::report::Artifacts;
use crate::study::powertrain::PowertrainStudy;

use super::JobError;

/// Run the job: analyses, then every file in memory.
pub fn powertrain(study: &PowertrainStudy) -> Result<Artifacts, JobError> {
    let result = run(study)?;
    let mut artifacts = Artifacts::default();
    render::tables(study, &result, &mut artifacts);
    if let (Some(l), Some(o)) = (&study.layout, &result.layout) {
        layout::files(study, &l.problem, o, &mut artifacts);
    }
    plots::figures(study, &result, &mut artifacts)?;
    artifacts.console = render::console(study, &result);
    if let (Some(l), Some(o)) = (&study.layout, &result.layout) {
        artifacts
            .console
            .push_str(&layout::console(study, &l.problem, o));
    }
    if let Some(r) = &result.robust {
        artifacts.console.push_str(&robust::console(r));
    }
    Ok(artifacts)
}
