//! The CLI's jobs as library functions: each takes a validated study, runs the analyses and
//! returns its files in memory ([`Artifacts`](crate::report::Artifacts)). `main.rs` only parses arguments, calls one
//! of these, writes the artifacts and maps errors to exit codes.
//!
//! Layer: the top of the library, above [`crate::study`]; `main.rs` is the only caller. Each
//! job is run → typed result → render: the run calls [`crate::analysis`] or
//! [`crate::optimise`] on the study's inputs, the renderer builds [`crate::report`] tables and
//! plots from the result and never calls back into a solver. Errors are one [`JobError`], a
//! variant per cause, each with its exit code.

mod check;
mod comfort;
mod compare;
mod frf;
mod identify;
pub mod init;
pub mod linearise;
mod modes;
mod mounts;
pub mod powertrain;
mod reproduction;
mod shake_summary;
mod simulate;
mod summary;

pub use check::check;
pub use comfort::{comfort, ComfortOptions};
pub use frf::{frf, frf_with};
pub use identify::{identify, IdentifyOptions, ResponseColumn};
pub use modes::modes;
pub use mounts::mounts;
pub use mounts::run as mounts_run;
pub use mounts::search as mounts_search;
pub use powertrain::powertrain;
pub use simulate::{quantity_unit, refuse_simulate_load_case, simulate, SimulateOptions};
pub use summary::{quantities, summary};

use crate::analysis::frf::SingularAt;
use crate::analysis::transient::TransientError;
use crate::record::RecordError;
use crate::report::svg::PlotError;
use crate::study::StudyError;

/// Why a job failed.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// Bad input found while running (a seed naming an unknown quantity …): exit 2.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The model cannot be solved at a requested frequency: exit 3.
    #[error("{0}; choose a grid that avoids it or add damping")]
    Singular(#[from] SingularAt),
    /// An analysis could not produce a result (eigen-solver failure …): exit 3.
    #[error("{0}")]
    Analysis(String),
    /// A data file (record, damper characteristic) is bad: a missing column, a cell that is
    /// not a finite number, uneven sampling …: exit 2.
    #[error(transparent)]
    Data(#[from] RecordError),
    /// Command-line values that are out of range or make no sense together: exit 2.
    #[error("{0}")]
    Argument(String),
    /// A time-domain run failed: exit 2 when the study cannot be integrated as written,
    /// 3 when the integrator gave up.
    #[error(transparent)]
    Transient(#[from] TransientError),
    /// A plot could not be drawn (an axis range from the input too wide to draw …): exit 2,
    /// since what is plotted comes from the input.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

impl JobError {
    /// Process exit code (DESIGN.md: 2 bad input, 3 goal not reached).
    pub fn exit_code(&self) -> i32 {
        match self {
            JobError::Study(_) | JobError::Data(_) | JobError::Argument(_) | JobError::Plot(_) => 2,
            JobError::Transient(TransientError::Integration(_)) => 3,
            JobError::Transient(_) => 2,
            JobError::Singular(_) | JobError::Analysis(_) => 3,
        }
    }
}
