//! `optimise check STUDY`: load and validate a study — every key, name, range and the
//! model's restraint, exactly as the jobs do before they run — and write nothing. A
//! powertrain study (one with a `[powertrain]` table) is checked as one.
//!
//! Neighbours: uses `study`; used by `main.rs`.

use std::path::Path;

use crate::study::powertrain::PowertrainStudy;
use crate::study::{Study, StudyError};
use crate::units::UnitSystem;

/// One line saying what the valid study holds, or the located error of the first thing wrong.
pub fn check(path: &Path) -> Result<String, StudyError> {
    let src = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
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
