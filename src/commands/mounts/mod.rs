//! `optimise mounts`: the main job. Minimises the study's objective (by default the peak body
//! transfer mobility over 10–20 Hz) over mount stiffness, hydraulic engine damping and
//! suspension damping factor, subject to engine-travel and other limits; cross-checks the
//! minimax SLP with argmin's derivative-free solvers and the thesis's grid search; draws the
//! carpet and the comfort/safety Pareto front → optimum.csv, carpet.csv/svg, pareto.csv/svg,
//! history.csv, reproduction.csv, report.md.
//!
//! Run → result → render: [`run`] computes a typed [`run::MountsRun`] with `optimise` and
//! `analysis`; [`render`] and [`plots`] turn it into files; [`quantities`] names its values
//! for the seeds.

mod carpet_views;
mod carpets;
pub mod conflict;
mod edges;
mod front;
mod limit_state;
mod measure_words;
mod optimality;
mod plots;
mod quantities;
pub mod relax;
mod render;
pub mod robust;
mod robust_optimality;
pub mod run;
mod sag;
pub mod search;
pub mod verdict;
mod views;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::optimise::{OptimiseError, Progress};
use crate::report::table::sig;
use crate::report::Artifacts;
use crate::study::{Study, StudyError};

use super::JobError;

struct Bar(ProgressBar);

impl Progress for Bar {
    fn tick(&mut self, iteration: usize, objective: f64) {
        self.0.set_message(format!(
            "iteration {iteration}: objective {}",
            sig(objective, 5)
        ));
        self.0.tick();
    }
}

/// The spinner's line.
const SPINNER: &str = "{spinner} {msg} [{elapsed}]";

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_spinner())
}

impl run::Stage for Bar {
    fn stage(&mut self, what: &str) {
        self.0.set_style(style(SPINNER));
        self.0.set_message(what.to_string());
    }
}

impl From<OptimiseError> for JobError {
    fn from(e: OptimiseError) -> Self {
        match e {
            OptimiseError::Singular(s) => JobError::Singular(s),
            OptimiseError::Solver(m) => JobError::Analysis(m),
        }
    }
}

fn nothing_to_optimise(study: &Study) -> JobError {
    StudyError::Invalid {
        path: study.path.clone(),
        line: 1,
        column: 1,
        key: "variables".into(),
        message: "nothing to optimise: the study has no [[variables]] and [objective]".into(),
    }
    .into()
}

/// Run the job.
pub fn mounts(study: &Study) -> Result<Artifacts, JobError> {
    let problem = study
        .optimisation
        .as_ref()
        .ok_or_else(|| nothing_to_optimise(study))?;
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(style(SPINNER));
    let mut progress = Bar(bar);
    let result = run::run_mounts(study, problem, &mut progress);
    progress.0.finish_and_clear();
    render::render(&result?)
}
