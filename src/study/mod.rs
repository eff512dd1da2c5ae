//! Study files: load, validate, and the validated [`Study`] the analyses take.
//!
//! A study is TOML (see `studies/` and the README for the schema). Loading is all-or-nothing:
//! every key is checked (unknown keys, types, ranges, names that must refer to something)
//! before anything is computed or written, and each error names the file, line:column, key
//! and what was expected.
//!
//! This is the only layer that knows TOML. It builds the inputs of the layers below — the
//! [`crate::model`] network, cases, load and outputs, the [`crate::analysis`] estimates, the
//! [`crate::optimise`] problem — and `commands` above it runs the jobs on a
//! [`Study`]. Parsing is `schema` (serde), checking the `validate*` files on one
//! `validator`; errors are [`StudyError`], located by `error`'s `Locator`.
//!
//! ```
//! use std::path::Path;
//! use shake::study::Study;
//!
//! let src = r#"
//! [study]
//! name = "Quarter car"
//! units = "imperial"
//!
//! [[bodies]]
//! name = "sprung"
//! kind = "point"
//! mass = 1.33
//!
//! [[bodies]]
//! name = "unsprung"
//! kind = "point"
//! mass = 0.133
//!
//! [[connectors]]
//! name = "suspension"
//! from = "sprung"
//! to = "unsprung"
//! stiffness = 100
//! damping = 10
//!
//! [[connectors]]
//! name = "tyre"
//! from = "unsprung"
//! to = "ground"
//! stiffness = 1000
//!
//! [excitation]
//! force = 500
//! body = "unsprung"
//!
//! [[outputs]]
//! name = "body_acceleration"
//! body = "sprung"
//! "#;
//! let study = Study::from_str(Path::new("inline.toml"), src)?;
//! assert_eq!(study.network.connectors.len(), 2);
//! assert_eq!(study.cases.len(), 1); // the network's own rates
//! assert_eq!(study.outputs[0].name, "body_acceleration");
//!
//! // A wrong name is located: file, line:column, key, what was expected.
//! let bad = src.replace("to = \"ground\"", "to = \"road\"");
//! let err = Study::from_str(Path::new("inline.toml"), &bad).unwrap_err().to_string();
//! assert!(err.starts_with("inline.toml:"), "{err}");
//! assert!(err.contains("road"), "{err}");
//! # Ok::<(), shake::study::StudyError>(())
//! ```
//!
//! Neighbours: uses nothing else in the crate; used by `commands`, `commands::compare`,
//! `commands::frf`, `commands::identify`, `commands::linearise`, `commands::linearise::plan`,
//! `commands::mounts`, `commands::reproduction`, `commands::shake_summary`, `commands::simulate`,
//! `commands::summary`, `commandses`, `optimise::design`, `optimise::evaluate`.

pub mod band;
mod duplicates;
mod error;
pub mod grid;
mod magnitude;
pub mod names;
pub mod optimisation;
pub mod powertrain;
mod restraint;
mod schema;
mod schema_shake;
mod shake_sections;
mod simulation;
mod source;
mod unsimulatable;
mod validate;
mod validate_bodies;
mod validate_estimates;
mod validate_loads;
mod validate_network;
mod validate_road;
mod validate_shake;
mod validator;

#[cfg(test)]
mod frf_paths_test;

use std::path::{Path, PathBuf};

use crate::analysis::decoupled::{BouncePitchEstimate, DecoupledEstimate};
pub(crate) use error::Locator;
pub use error::StudyError;
pub use grid::FrequencyGrid;
pub use magnitude::MAGNITUDE_RANGE;
pub use shake_sections::{
    Absorber, FrequencyShift, MobilityReduction, ModeRow, ReductionRow, ShakeSections, StiffnessFit,
};
pub use source::{read_study_text, MAX_STUDY_BYTES};
pub use unsimulatable::{Refusal, Unsimulatable};

use crate::analysis::transient::{simulate, time_domain_case, TransientError, TransientRecord};
use crate::model::nonlinear::Simulation;
use crate::model::{check_restrained, DampingCase, Load, LoadCase, Model, Network, Probe};
use crate::units::UnitSystem;

/// Every string and key of a study's TOML (names, sources, notes, units, file names): the
/// user's words, which the output guard never reads as numbers
/// ([`crate::report::Artifacts::user_text`]). Empty for text that is not TOML.
pub fn user_text(src: &str) -> Vec<String> {
    fn walk(v: &toml::Value, out: &mut Vec<String>) {
        match v {
            toml::Value::String(s) => out.push(s.clone()),
            toml::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            toml::Value::Table(t) => {
                for (k, x) in t {
                    out.push(k.clone());
                    walk(x, out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    if let Ok(v) = src.parse::<toml::Table>() {
        walk(&toml::Value::Table(v), &mut out);
    }
    out
}

/// A thesis figure the study reproduces, compared by `optimise summary`.
#[derive(Clone, Debug, PartialEq)]
pub struct Seed {
    /// Name of the computed quantity (`mode_6_undamped_hz`, `front_axle_hop.frequency_hz` …).
    pub quantity: String,
    /// The value the thesis prints.
    pub value: f64,
    /// Where it is printed (table, equation, appendix).
    pub source: String,
    /// Why computed and printed differ, where they do.
    pub note: String,
    /// 1-based line and column of the quantity in the study, for error messages.
    pub location: (usize, usize),
}

/// A validated study.
#[derive(Clone, Debug)]
pub struct Study {
    /// The file it came from.
    pub path: PathBuf,
    /// Title.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Remarks on the source, printed in reports.
    pub notes: Vec<String>,
    /// Units of every number in the file and every output.
    pub units: UnitSystem,
    /// Bodies and connectors.
    pub network: Network,
    /// Damping cases (at least one: the network's own rates when the file has none).
    pub cases: Vec<DampingCase>,
    /// The harmonic force.
    pub load: Load,
    /// Every load case, `[excitation]` first (named `excitation`), then `[[load_cases]]`.
    pub load_cases: Vec<LoadCase>,
    /// Outputs, in file order.
    pub outputs: Vec<Probe>,
    /// Frequency grid for `frf`.
    pub grid: FrequencyGrid,
    /// Case whose rates the decoupled damping factors use (`[summary] damping_case`).
    pub summary_case: usize,
    /// Decoupled estimates for `summary`.
    pub decoupled: Vec<DecoupledEstimate>,
    /// Two-DOF bounce/pitch estimates for `summary`.
    pub bounce_pitch: Vec<BouncePitchEstimate>,
    /// Thesis values to compare against.
    pub seeds: Vec<Seed>,
    /// The optimisation problem, when the study has `[[variables]]`.
    pub optimisation: Option<optimisation::Optimisation>,
    /// Quantities computed from others, for seeds.
    pub derived: Vec<optimisation::Derived>,
    /// Den Hartog's absorber formulas (A.4), when the study names the masses and springs.
    pub den_hartog: Option<optimisation::DenHartog>,
    /// The 'shake' summary sections (A.2.6, A.4, Tables 5.1 and 5.2).
    pub shake: ShakeSections,
    /// A rigid-body study of the same car (`[study] rigid_counterpart`), for comparisons.
    pub rigid_counterpart: Option<Box<Study>>,
    /// How plots mark the as-built design (`[study] as_built_label`, default "as built").
    pub as_built_label: String,
    /// The `[simulation]` section, for `optimise simulate`.
    pub simulation: Option<Simulation>,
    /// What `simulate` would refuse in this study (the other jobs run it).
    pub unsimulatable: Unsimulatable,
}

impl Study {
    /// Read, parse and validate a study file, and check its model is restrained.
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let src = crate::study::read_study_text(path)?;
        Study::from_str(path, &src)
    }

    /// Parse and validate study text; `path` is used in messages only.
    pub fn from_str(path: &Path, src: &str) -> Result<Study, StudyError> {
        let study = validate::parse(path, src)?;
        let model = study.model();
        check_restrained(&model).map_err(|e| StudyError::Model {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(study)
    }

    /// The file stem, used for the default output folder `results/<stem>/`.
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".to_string())
    }

    /// Assemble the model.
    pub fn model(&self) -> Model {
        Model::assemble(&self.network)
    }

    /// The time-domain run of this study's model under `sim` (its case as a time-domain run
    /// takes it, see [`time_domain_case`]): the one call the CLI, the tests and the benches
    /// share.
    pub fn simulate(&self, sim: &Simulation) -> Result<TransientRecord, TransientError> {
        let case = time_domain_case(&self.cases[sim.case]);
        simulate(
            &self.model(),
            &self.network,
            &case,
            &self.load,
            &self.outputs,
            sim,
            self.units,
        )
    }

    /// Index of a case by name.
    pub fn case_index(&self, name: &str) -> Option<usize> {
        self.cases.iter().position(|c| c.name == name)
    }

    /// Index of a case named on the command line (`--case`), or the message that lists the
    /// cases (`Locator::case` does the same for names in the file).
    pub fn load_case_index(&self, name: &str) -> Option<usize> {
        self.load_cases.iter().position(|c| c.name == name)
    }

    pub fn load_case_named(&self, name: &str) -> Result<usize, String> {
        self.load_case_index(name).ok_or_else(|| {
            format!(
                "--load-case: unknown load case `{name}`; the load cases are {}",
                error::list(self.load_cases.iter().map(|c| c.name.as_str()))
            )
        })
    }

    pub fn case_named(&self, name: &str) -> Result<usize, String> {
        self.case_index(name).ok_or_else(|| {
            format!(
                "--case: unknown case `{name}`; the cases are {}",
                error::list(self.cases.iter().map(|c| c.name.as_str()))
            )
        })
    }
}
