//! Design optimisation of mounts and dampers: the problem as types ([`problem`]), design
//! variables onto the model ([`design`]), objective and constraint values ([`evaluate`]) and
//! their gradients ([`sensitivity`]), the problem the solvers see ([`smooth`], implemented
//! for the FRF problem in [`frf_problem`]), the [`Solver`] interface with its [`Termination`]
//! ([`solver`]), the minimax SLP with clarabel subproblems ([`sqp`]), argmin's
//! derivative-free solvers as cross-checks ([`derivative_free`]) and rayon sweeps — grid
//! search, carpets, Pareto fronts ([`sweep`]), carpets whose cells are re-optimised
//! ([`reoptimised_carpet`], on a problem with variables [`pinned`]).
//!
//! Layers: this module sits on `model` and `analysis` and knows nothing of study files; the
//! study layer builds a [`Problem`] and a [`Baseline`], `commands::mounts` runs and renders.
//!
//! ```
//! use shake::optimise::{run, Algorithm, DesignSpace, Evaluator, NoProgress};
//! let src = r#"
//! [study]
//! name = "quarter car"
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
//! damping = 5
//!
//! [excitation]
//! force = 500
//! body = "unsprung"
//!
//! [[outputs]]
//! name = "body_acceleration"
//! body = "sprung"
//!
//! [[variables]]
//! name = "suspension_rate"
//! target = "damping"
//! connectors = ["suspension"]
//! lower = 0.5
//! upper = 40
//! scale = "log"
//!
//! [objective]
//! output = "body_acceleration"
//! band_hz = [0.1, 20]
//! "#;
//! let study = shake::study::Study::from_str("inline.toml".as_ref(), src).unwrap();
//! let problem = study.optimisation.as_ref().unwrap();
//! let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
//! let outcome = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
//! assert!(outcome.converged(), "{}", outcome.termination);
//! assert!(outcome.best.objective.value <= ev.evaluate(&ev.space.start()).unwrap().objective.value);
//! ```

pub mod derivative_free;
pub mod design;
pub mod evaluate;
pub mod frf_problem;
pub mod front;
pub mod kkt;
pub mod multistart;
pub mod pinned;
pub mod powertrain;
pub mod powertrain_robust;
pub mod problem;
pub mod reoptimised_carpet;
pub mod robust;
pub mod sensitivity;
pub mod smooth;
pub mod solver;
pub mod sqp;
mod subproblem;
pub mod sweep;

pub use design::{Baseline, DesignSpace};
pub use evaluate::{Evaluation, Evaluator};
pub use problem::{Algorithm, Method, Problem};
pub use smooth::{Linearisation, SmoothProblem};
pub use solver::{Criterion, NoProgress, Outcome, Progress, Solver, Termination};

use crate::analysis::frf::SingularAt;

/// Why an optimisation could not run at all (a run that stops short is an [`Outcome`] with
/// its [`Termination`], not an error).
#[derive(Debug, thiserror::Error)]
pub enum OptimiseError {
    /// A design hit a singular dynamic stiffness.
    #[error(transparent)]
    Singular(#[from] SingularAt),
    /// A solver failed to start or run.
    #[error("solver: {0}")]
    Solver(String),
}

/// The solver `algorithm` names, with `method`'s settings.
pub fn solver_for<'a>(algorithm: Algorithm, method: &Method) -> Box<dyn Solver<Evaluator<'a>>> {
    match algorithm {
        Algorithm::Sqp => Box::new(sqp::Slp {
            tolerance: method.tolerance,
            max_iterations: method.max_iterations,
        }),
        Algorithm::NelderMead => Box::new(derivative_free::NelderMead {
            tolerance: method.tolerance,
            max_iterations: method.max_iterations,
        }),
        Algorithm::ParticleSwarm => Box::new(derivative_free::ParticleSwarm {
            seed: method.seed,
            max_iterations: method.max_iterations,
        }),
        Algorithm::Grid => Box::new(sweep::Grid),
    }
}

/// Run `algorithm` (with the problem's method settings) from the design space's start point.
pub fn run(
    ev: &Evaluator,
    algorithm: Algorithm,
    progress: &mut dyn Progress,
) -> Result<Outcome, OptimiseError> {
    let method = &ev.space.problem.method;
    let start = ev.evaluate(&ev.space.start())?;
    solver_for(algorithm, method).minimise(ev, &start, progress)
}
