//! The solver interface, after argmin's (`crates/argmin/src/core/`): a [`Solver`] takes the
//! problem (any [`SmoothProblem`]; the FRF one is the [`Evaluator`]), an evaluated start
//! design and an observer ([`Progress`]), and returns an [`Outcome`] that says why it stopped
//! ([`Termination`]) — the truth, not a guess from the iteration count.
//!
//! Implemented by the minimax SLP ([`super::sqp::Slp`]), argmin's Nelder–Mead and particle
//! swarm ([`super::derivative_free`]) and the thesis's grid search ([`super::sweep::Grid`]).

use std::fmt;

use super::evaluate::Evaluation;
#[cfg(doc)]
use super::evaluate::Evaluator;
use super::smooth::SmoothProblem;
use super::OptimiseError;

/// The test a converged solver met.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    /// SLP: the linearised merit predicts a reduction below 10⁻³ × tolerance (first-order
    /// stationary point of the exact-penalty merit).
    PredictedReduction,
    /// SLP: the trust radius fell below the tolerance after rejected steps (no better point
    /// within that distance in the unit cube).
    TrustRadius,
    /// Nelder–Mead: the standard deviation of the simplex's merit values fell below
    /// 10⁻² × tolerance (argmin's `SolverConverged`).
    SimplexSpread,
    /// Grid: every combination of the listed values was evaluated.
    Exhaustive,
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Criterion::PredictedReduction => "predicted merit reduction below tolerance",
            Criterion::TrustRadius => "trust radius below tolerance",
            Criterion::SimplexSpread => "simplex spread below tolerance",
            Criterion::Exhaustive => "every grid point evaluated",
        })
    }
}

/// Why a solver stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Termination {
    /// It met its convergence test.
    Converged {
        /// The test met.
        criterion: Criterion,
    },
    /// It used its iteration limit without meeting a convergence test (particle swarm has
    /// none: it always runs its iterations).
    IterationLimit,
    /// It stopped short of both its test and its limit: the SLP's trust region collapsed
    /// while clarabel returned no solution of its linear subproblems (a status other than
    /// solved, which is not a rejected step), or argmin stopped for another reason.
    Stalled {
        /// Why, in the solver's words.
        reason: String,
    },
    /// A subproblem could not be set up or solved at all; the run ended there.
    SubproblemFailed {
        /// What the subproblem solver said.
        message: String,
    },
}

impl Termination {
    /// True for [`Termination::Converged`].
    pub fn converged(&self) -> bool {
        matches!(self, Termination::Converged { .. })
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Termination::Converged { criterion } => write!(f, "converged: {criterion}"),
            Termination::IterationLimit => f.write_str("iteration limit reached"),
            Termination::Stalled { reason } => write!(f, "stalled: {reason}"),
            Termination::SubproblemFailed { message } => {
                write!(f, "subproblem failed: {message}")
            }
        }
    }
}

/// A solver's result; `D` is the problem's design record ([`SmoothProblem::Design`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome<D = Evaluation> {
    /// The best design found.
    pub best: D,
    /// Iterations used.
    pub iterations: usize,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// (iteration, objective, violation, trust radius) per iteration.
    pub history: Vec<(usize, f64, f64, f64)>,
}

impl<D> Outcome<D> {
    /// True when the solver met its convergence test.
    pub fn converged(&self) -> bool {
        self.termination.converged()
    }
}

/// The observer: where a long run reports its iterations (a progress bar in the CLI).
pub trait Progress {
    /// Called once per iteration with the current objective.
    fn tick(&mut self, iteration: usize, objective: f64);
}

/// A [`Progress`] that reports nothing.
pub struct NoProgress;

impl Progress for NoProgress {
    fn tick(&mut self, _: usize, _: f64) {}
}

/// A minimiser of a [`SmoothProblem`].
pub trait Solver<P: SmoothProblem> {
    /// Name as written in a study (`sqp`, `nelder-mead` …).
    fn name(&self) -> &'static str;

    /// Minimise from the evaluated design `start`, reporting iterations to `observer`.
    /// `Err` only when no result can be had at all; a solver that stops short says so in
    /// [`Outcome::termination`] and still returns its best point.
    fn minimise(
        &self,
        problem: &P,
        start: &P::Design,
        observer: &mut dyn Progress,
    ) -> Result<Outcome<P::Design>, OptimiseError>;
}
