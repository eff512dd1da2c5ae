//! `optimise check STUDY`: load and validate a study — every key, name, range and the
//! model's restraint, exactly as the jobs do before they run — and write nothing. A
//! powertrain study (one with a `[powertrain]` table) is checked as one.
//!
//! Neighbours: uses `study`, `commands::summary`; used by `main.rs`.

use std::path::Path;

use super::JobError;
use crate::study::powertrain::PowertrainStudy;
use crate::study::{Study, StudyError};
use crate::units::UnitSystem;

/// One line saying what the valid study holds, or the located error of the first thing wrong.
pub fn check(path: &Path) -> Result<String, StudyError> {
    let src = crate::study::read_study_text(path)?;
    if crate::study::powertrain::powertrain_table(&src).is_some() {
        let s = PowertrainStudy::from_str(path, &src)?;
        let variables = s.layout.as_ref().map_or(0, |l| l.problem.variables.len());
        return Ok(format!(
            "{}: ok — powertrain study \"{}\" ({}): {} bodies, {} mounts, {} excitations, {} layout variables",
            path.display(),
            s.name,
            units_word(s.units),
            s.system.bodies.len(),
            s.system.mounts.len(),
            s.excitations.len(),
            variables,
        ));
    }
    let s = Study::from_str(path, &src)?;
    // What `summary` refuses once it has computed its quantities (a seed naming nothing any
    // command computes, a derived quantity's unknown operand) is bad input too: `check` runs
    // that computation, in memory, so it passes nothing a job then refuses.
    if let Err(JobError::Study(e)) = super::summary::run(&s) {
        return Err(e);
    }
    let (variables, constraints) = s
        .optimisation
        .as_ref()
        .map_or((0, 0), |o| (o.variables.len(), o.constraints.len()));
    // The other jobs run a study `simulate` cannot integrate; say so rather than refuse it.
    let refused = &s.unsimulatable;
    let simulate = match refused
        .force_output
        .as_ref()
        .or(refused.bushed_case.as_ref())
    {
        Some(r) => format!("\nnote: `optimise simulate` refuses it: {}", r.error(path)),
        None => String::new(),
    };
    Ok(format!(
        "{}: ok — \"{}\" ({}): {} bodies, {} connectors, {} cases, {} outputs, {} variables, {} constraints{simulate}",
        path.display(),
        s.name,
        units_word(s.units),
        s.network.bodies.len(),
        s.network.connectors.len(),
        s.cases.len(),
        s.outputs.len(),
        variables,
        constraints,
    ))
}

/// The spelling of `[study] units`.
fn units_word(u: UnitSystem) -> &'static str {
    match u {
        UnitSystem::Imperial => "imperial",
        UnitSystem::Si => "si",
    }
}
