//! A problem with some of its variables pinned: the same [`SmoothProblem`] over the remaining
//! (free) coordinates of the unit cube, the pinned ones held at given values. The solvers see
//! a smaller cube; every design it produces is the full problem's design, so its values,
//! feasibility and record are the full problem's own.
//!
//! Used by the re-optimised carpets ([`super::reoptimised_carpet`]): at each cell the two
//! carpet variables are pinned to the cell's values and the others are optimised.
//!
//! ```
//! use shake::optimise::pinned::Pinned;
//! use shake::optimise::smooth::{Linearisation, SmoothProblem};
//! use shake::optimise::{sqp::Slp, NoProgress, OptimiseError, Solver};
//! /// min (u0 − 0.3)² + (u1 − u0)² on [0, 1]².
//! struct Bowl;
//! impl SmoothProblem for Bowl {
//!     type Design = Vec<f64>;
//!     fn dimension(&self) -> usize { 2 }
//!     fn evaluate_unit(&self, u: &[f64]) -> Result<Vec<f64>, OptimiseError> { Ok(u.to_vec()) }
//!     fn position(&self, d: &Vec<f64>) -> Vec<f64> { d.clone() }
//!     fn objective(&self, d: &Vec<f64>) -> f64 { (d[0] - 0.3).powi(2) + (d[1] - d[0]).powi(2) }
//!     fn constraints(&self, _: &Vec<f64>) -> Vec<f64> { Vec::new() }
//!     fn linearise(&self, d: &Vec<f64>) -> Result<Linearisation, OptimiseError> {
//!         let g = vec![2.0 * (d[0] - 0.3) - 2.0 * (d[1] - d[0]), 2.0 * (d[1] - d[0])];
//!         Ok(Linearisation { objective: vec![(self.objective(d), g)], constraints: Vec::new() })
//!     }
//! }
//! // u0 pinned at 0.8: the best u1 is 0.8.
//! let pinned = Pinned::new(&Bowl, &[(0, 0.8)]);
//! let start = pinned.evaluate_unit(&[0.1]).unwrap();
//! let out = Slp { tolerance: 1e-7, max_iterations: 200 }
//!     .minimise(&pinned, &start, &mut NoProgress)
//!     .unwrap();
//! assert_eq!(out.best[0], 0.8);
//! assert!((out.best[1] - 0.8).abs() < 1e-3, "{:?}", out.best);
//! ```

use super::smooth::{Linearisation, SmoothProblem};
use super::OptimiseError;

/// `inner` with the coordinates of `pins` held at their unit-cube values.
#[derive(Clone, Debug)]
pub struct Pinned<'a, P> {
    inner: &'a P,
    /// (coordinate, unit-cube value), coordinates ascending and distinct.
    pins: Vec<(usize, f64)>,
    /// The free coordinates, ascending: free coordinate k is the inner problem's `free[k]`.
    free: Vec<usize>,
}

impl<'a, P: SmoothProblem> Pinned<'a, P> {
    /// `inner` with each (coordinate, value) of `pins` held (values clamped to [0, 1]; a
    /// coordinate outside the problem is ignored, a repeated one takes its last value).
    pub fn new(inner: &'a P, pins: &[(usize, f64)]) -> Self {
        let n = inner.dimension();
        let mut held: Vec<Option<f64>> = vec![None; n];
        for &(j, u) in pins {
            if let Some(h) = held.get_mut(j) {
                *h = Some(u.clamp(0.0, 1.0));
            }
        }
        let pins = held
            .iter()
            .enumerate()
            .filter_map(|(j, h)| h.map(|u| (j, u)))
            .collect();
        let free = (0..n).filter(|&j| held[j].is_none()).collect();
        Pinned { inner, pins, free }
    }

    /// The full unit-cube point of free coordinates `u`.
    pub fn full(&self, u: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.inner.dimension()];
        for (&j, &v) in self.free.iter().zip(u) {
            x[j] = v;
        }
        for &(j, v) in &self.pins {
            x[j] = v;
        }
        x
    }

    /// The free coordinates of a full unit-cube point.
    pub fn reduce(&self, x: &[f64]) -> Vec<f64> {
        self.free.iter().map(|&j| x[j]).collect()
    }
}

impl<P: SmoothProblem> SmoothProblem for Pinned<'_, P> {
    type Design = P::Design;

    fn dimension(&self) -> usize {
        self.free.len()
    }

    fn evaluate_unit(&self, u: &[f64]) -> Result<P::Design, OptimiseError> {
        self.inner.evaluate_unit(&self.full(u))
    }

    fn position(&self, design: &P::Design) -> Vec<f64> {
        self.reduce(&self.inner.position(design))
    }

    fn objective(&self, design: &P::Design) -> f64 {
        self.inner.objective(design)
    }

    fn constraints(&self, design: &P::Design) -> Vec<f64> {
        self.inner.constraints(design)
    }

    fn linearise(&self, design: &P::Design) -> Result<Linearisation, OptimiseError> {
        let lin = self.inner.linearise(design)?;
        // A pinned coordinate never moves: its gradient component has no step to multiply.
        let cut = |points: Vec<(f64, Vec<f64>)>| -> Vec<(f64, Vec<f64>)> {
            points
                .into_iter()
                .map(|(v, g)| {
                    let free = self.free.iter().map(|&j| g.get(j).copied().unwrap_or(0.0));
                    (v, free.collect())
                })
                .collect()
        };
        Ok(Linearisation {
            objective: cut(lin.objective),
            constraints: lin.constraints.into_iter().map(cut).collect(),
        })
    }
}
