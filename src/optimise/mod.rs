//! Design optimisation of mounts and dampers: design variables onto the model
//! ([`design`]), objective and constraint values ([`evaluate`]) and their gradients
//! ([`sensitivity`]), the minimax SLP with clarabel subproblems ([`sqp`]), argmin's
//! derivative-free solvers as cross-checks ([`derivative_free`]) and rayon sweeps — grid
//! search, carpets, Pareto fronts ([`sweep`]).
//!
//! ```no_run
//! use shake::optimise::{run, design::DesignSpace, evaluate::Evaluator, NoProgress};
//! let study = shake::study::Study::load("studies/hillman_minx_1968.toml".as_ref()).unwrap();
//! let problem = study.optimisation.as_ref().unwrap();
//! let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
//! let outcome = run(&ev, problem.method.algorithm, &mut NoProgress).unwrap();
//! println!("{:?} → {}", outcome.best.x, outcome.best.objective.value);
//! ```

pub mod derivative_free;
pub mod design;
pub use design::{Baseline, DesignSpace};
pub mod evaluate;
pub mod problem;
pub mod sensitivity;
pub mod sqp;
pub mod sweep;

use crate::analysis::frf::SingularAt;
use problem::Algorithm;

use evaluate::{Evaluation, Evaluator};

/// Why an optimisation could not run.
#[derive(Debug, thiserror::Error)]
pub enum OptimiseError {
    /// A design hit a singular dynamic stiffness.
    #[error(transparent)]
    Singular(#[from] SingularAt),
    /// A solver failed to start or run.
    #[error("solver: {0}")]
    Solver(String),
}

/// A solver's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The best design found.
    pub best: Evaluation,
    /// Iterations used.
    pub iterations: usize,
    /// Designs evaluated.
    pub evaluations: usize,
    /// True when the solver met its convergence test (not its iteration limit).
    pub converged: bool,
    /// (iteration, objective, violation, trust radius) per iteration.
    pub history: Vec<(usize, f64, f64, f64)>,
}

/// Where a long run reports its iterations (a progress bar in the CLI).
pub trait Progress {
    /// Called once per iteration with the current objective.
    fn tick(&mut self, iteration: usize, objective: f64);
}

/// A [`Progress`] that reports nothing.
pub struct NoProgress;

impl Progress for NoProgress {
    fn tick(&mut self, _: usize, _: f64) {}
}

/// Run `algorithm` from the design space's start point.
pub fn run(
    ev: &Evaluator,
    algorithm: Algorithm,
    progress: &mut dyn Progress,
) -> Result<Outcome, OptimiseError> {
    let method = &ev.space.problem.method;
    let x0 = ev.space.start();
    match algorithm {
        Algorithm::Sqp => sqp::minimise(ev, &x0, method.tolerance, method.max_iterations, progress),
        Algorithm::NelderMead => {
            derivative_free::nelder_mead(ev, &x0, method.tolerance, method.max_iterations)
        }
        Algorithm::ParticleSwarm => {
            derivative_free::particle_swarm(ev, &x0, method.seed, method.max_iterations)
        }
        Algorithm::Grid => sweep::grid(ev),
    }
}
