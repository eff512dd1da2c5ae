//! The problem the solvers see: a smooth minimax problem on the unit cube,
//!
//! ```text
//! min_u  max_k h_k(u)   s.t.  g_il(u) ≤ 0  (every point l of every constraint i),  u ∈ [0, 1]ⁿ
//! ```
//!
//! with g normalised by its limit (g = value/limit − 1 for an upper limit). A
//! [`SmoothProblem`] evaluates a design at a unit-cube point into its own record
//! ([`SmoothProblem::Design`]), reads the objective and the constraint values off that record,
//! and linearises it: each objective point's value and gradient, each constraint point's
//! value and gradient ([`Linearisation`]). The SLP, Nelder–Mead, particle swarm, multi-start
//! and the fronts need nothing else, so any model — the pitch-plane FRF problem
//! ([`super::evaluate::Evaluator`]) or a 3-D powertrain's modal problem — can use them.
//!
//! ```
//! use shake::optimise::smooth::{Linearisation, SmoothProblem};
//! use shake::optimise::{sqp::Slp, NoProgress, OptimiseError, Solver};
//! /// min (u − 0.3)² on [0, 1].
//! struct Bowl;
//! impl SmoothProblem for Bowl {
//!     type Design = Vec<f64>;
//!     fn dimension(&self) -> usize { 1 }
//!     fn evaluate_unit(&self, u: &[f64]) -> Result<Vec<f64>, OptimiseError> { Ok(u.to_vec()) }
//!     fn position(&self, d: &Vec<f64>) -> Vec<f64> { d.clone() }
//!     fn objective(&self, d: &Vec<f64>) -> f64 { (d[0] - 0.3).powi(2) }
//!     fn constraints(&self, _: &Vec<f64>) -> Vec<f64> { Vec::new() }
//!     fn linearise(&self, d: &Vec<f64>) -> Result<Linearisation, OptimiseError> {
//!         Ok(Linearisation {
//!             objective: vec![((d[0] - 0.3).powi(2), vec![2.0 * (d[0] - 0.3)])],
//!             constraints: Vec::new(),
//!         })
//!     }
//! }
//! let slp = Slp { tolerance: 1e-7, max_iterations: 200 };
//! let start = Bowl.evaluate_unit(&[0.9]).unwrap();
//! let out = slp.minimise(&Bowl, &start, &mut NoProgress).unwrap();
//! assert!((out.best[0] - 0.3).abs() < 1e-3, "{:?}", out.best);
//! ```
//!
//! Neighbours: implemented by [`super::evaluate::Evaluator`] (with gradients from
//! [`super::sensitivity`]); used by [`super::sqp`], [`super::derivative_free`] and the
//! solvers built on them.

use super::OptimiseError;

/// Values and unit-cube gradients of everything the SLP linearises at one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearisation {
    /// Each active objective point k: (h_k, ∇h_k). The objective is the largest h_k; a smooth
    /// (non-minimax) objective has one point.
    pub objective: Vec<(f64, Vec<f64>)>,
    /// Each constraint i, in the problem's order: its points (g_il, ∇g_il), normalised so that
    /// g ≤ 0 is feasible. A constraint with no points only contributes its slack.
    pub constraints: Vec<Vec<(f64, Vec<f64>)>>,
}

/// A smooth minimax problem on the unit cube (see the module docs).
pub trait SmoothProblem: Sync {
    /// Everything the problem knows about one design (returned as the optimum).
    type Design: Clone + Send + Sync + std::fmt::Debug;

    /// Number of variables n.
    fn dimension(&self) -> usize;

    /// The design at unit-cube point `u` (each coordinate in [0, 1]). `Err` when it cannot be
    /// evaluated (a singular design): a search treats it as the worst possible.
    fn evaluate_unit(&self, u: &[f64]) -> Result<Self::Design, OptimiseError>;

    /// Where `design` sits in the unit cube.
    fn position(&self, design: &Self::Design) -> Vec<f64>;

    /// The objective value f = max_k h_k, in the problem's units.
    fn objective(&self, design: &Self::Design) -> f64;

    /// Each constraint's normalised value (> 0 is a violation), in the problem's order.
    fn constraints(&self, design: &Self::Design) -> Vec<f64>;

    /// Values and gradients at `design`.
    fn linearise(&self, design: &Self::Design) -> Result<Linearisation, OptimiseError>;

    /// Largest normalised violation (0 when feasible).
    fn violation(&self, design: &Self::Design) -> f64 {
        self.constraints(design)
            .iter()
            .map(|c| c.max(0.0))
            .fold(0.0, f64::max)
    }

    /// True when no constraint is violated (to 1e-9 of its limit).
    fn feasible(&self, design: &Self::Design) -> bool {
        self.violation(design) <= 1e-9
    }
}
