//! Re-optimised carpets ("optimal at each grid point", as OpenMDAO's and Dakota's parameter
//! studies call it): at every cell of a grid over two variables x and y, the other variables
//! are optimised with x and y pinned to the cell's values ([`super::pinned::Pinned`]). The map
//! reads as the best objective achievable with that (x, y) and whether any feasible design
//! exists there — the map an engineer picks two parameters from. A plain slice (the others
//! held at the optimum, [`super::sweep::carpet`]) is infeasible almost everywhere once
//! several limits bind at the optimum; this map is not.
//!
//! Each cell is solved by the SLP ([`super::sqp::Slp`]) warm-started from a neighbouring
//! cell's result, on a fixed pattern so that any thread count gives the same numbers: the
//! cell nearest the optimum starts from the optimum; its column is swept up and down from it
//! (two chains side by side); then every row is swept left and right from its cell in that
//! column (rows in parallel, each row's two chains side by side). A cell also evaluates the
//! slice's design (the others at the optimum) and starts from the better of the two; it
//! reports the best design it saw (feasible first, then objective; else least violation), so
//! a cell is never worse than the plain slice's design there.
//!
//! Neighbours: any [`SmoothProblem`] (the FRF problem in the main job); called by
//! `commands::mounts::carpets`.

use rayon::prelude::*;

use super::pinned::Pinned;
use super::smooth::SmoothProblem;
use super::solver::{NoProgress, Solver, Termination};
use super::sqp::Slp;
use super::sweep::unit_steps;
use super::OptimiseError;

/// One re-optimised cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell<D> {
    /// The best design found with x and y at the cell's values.
    pub design: D,
    /// Why the cell's SLP stopped.
    pub termination: Termination,
    /// SLP iterations.
    pub iterations: usize,
    /// Designs evaluated for the cell (its starts included).
    pub evaluations: usize,
}

/// Index of the grid value of `steps` nearest to `u`.
fn nearest(steps: &[f64], u: f64) -> usize {
    let mut best = 0;
    for (k, s) in steps.iter().enumerate() {
        if (s - u).abs() < (steps[best] - u).abs() {
            best = k;
        }
    }
    best
}

/// True when `a` is better than `b`: feasible before infeasible, then the lesser objective;
/// between infeasible designs the lesser violation. Ties keep `b`.
fn better<P: SmoothProblem>(problem: &P, a: &P::Design, b: &P::Design) -> bool {
    match (problem.feasible(a), problem.feasible(b)) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => problem.objective(a) < problem.objective(b),
        (false, false) => problem.violation(a) < problem.violation(b),
    }
}

/// The grid, the pinned coordinates and the solver every cell shares.
struct Sweep<'a, P: SmoothProblem> {
    problem: &'a P,
    axes: (usize, usize),
    steps: Vec<f64>,
    /// The optimum in the unit cube: the slice's design of every cell.
    optimum: Vec<f64>,
    solver: Slp,
}

/// The point of `problem` with variables `axes` (x, y) pinned at unit-cube values `at`, the
/// others optimised by `solver`: started from unit point `from` (its x and y replaced), or
/// from the slice's design there (`optimum`'s other variables) when that is better; the best
/// design of the run and both starts.
pub fn reoptimise_at<P: SmoothProblem>(
    problem: &P,
    axes: (usize, usize),
    at: (f64, f64),
    from: &[f64],
    optimum: &[f64],
    solver: Slp,
) -> Result<Cell<P::Design>, OptimiseError> {
    let pinned = Pinned::new(problem, &[(axes.0, at.0), (axes.1, at.1)]);
    let warm = pinned.evaluate_unit(&pinned.reduce(from))?;
    let mut evaluations = 1;
    let slice_u = pinned.reduce(optimum);
    let slice = if slice_u == pinned.reduce(from) {
        None
    } else {
        evaluations += 1;
        Some(pinned.evaluate_unit(&slice_u)?)
    };
    let start = match &slice {
        Some(s) if better(&pinned, s, &warm) => s,
        _ => &warm,
    };
    let outcome = solver.minimise(&pinned, start, &mut NoProgress)?;
    // The solver counts its start, evaluated here.
    evaluations += outcome.evaluations.saturating_sub(1);
    let mut design = outcome.best;
    for candidate in std::iter::once(&warm).chain(&slice) {
        if better(&pinned, candidate, &design) {
            design = candidate.clone();
        }
    }
    Ok(Cell {
        design,
        termination: outcome.termination,
        iterations: outcome.iterations,
        evaluations,
    })
}

impl<P: SmoothProblem> Sweep<'_, P> {
    /// Cell (i, j) (x at `steps[i]`, y at `steps[j]`), warm-started from unit point `from`.
    fn cell(&self, (i, j): (usize, usize), from: &[f64]) -> Result<Cell<P::Design>, OptimiseError> {
        reoptimise_at(
            self.problem,
            self.axes,
            (self.steps[i], self.steps[j]),
            from,
            &self.optimum,
            self.solver,
        )
    }

    /// The `cells` in order, each warm-started from the one before, the first from `from`.
    fn chain(
        &self,
        cells: impl Iterator<Item = (usize, usize)>,
        from: &[f64],
    ) -> Result<Vec<Cell<P::Design>>, OptimiseError> {
        let mut out: Vec<Cell<P::Design>> = Vec::new();
        for c in cells {
            let start = out
                .last()
                .map_or_else(|| from.to_vec(), |p| self.problem.position(&p.design));
            out.push(self.cell(c, &start)?);
        }
        Ok(out)
    }

    /// Cells k0 + 1 .. and .. k0 − 1 along grid line `line` (row j = `line` when `row`, else
    /// column i = `line`), both chains from `seed` (the cell at k0), side by side; the whole
    /// line in order.
    fn line(
        &self,
        seed: Cell<P::Design>,
        k0: usize,
        line: usize,
        row: bool,
    ) -> Result<Vec<Cell<P::Design>>, OptimiseError> {
        let n = self.steps.len();
        let at = |k: usize| if row { (k, line) } else { (line, k) };
        let from = self.problem.position(&seed.design);
        let (after, before) = rayon::join(
            || self.chain((k0 + 1..n).map(at), &from),
            || self.chain((0..k0).rev().map(at), &from),
        );
        let mut cells = before?;
        cells.reverse();
        cells.push(seed);
        cells.extend(after?);
        Ok(cells)
    }
}

/// Re-optimised carpet of `problem` over variables `axes` (x, y) at `resolution` points per
/// axis (x fastest, y outer: row-major, as [`super::sweep::carpet`]), around `optimum`, each
/// cell solved by `solver`.
pub fn reoptimised_carpet<P: SmoothProblem>(
    problem: &P,
    optimum: &P::Design,
    axes: (usize, usize),
    resolution: usize,
    solver: Slp,
) -> Result<Vec<Cell<P::Design>>, OptimiseError> {
    let sweep = Sweep {
        problem,
        axes,
        steps: unit_steps(resolution.max(2)),
        optimum: problem.position(optimum),
        solver,
    };
    let (i0, j0) = (
        nearest(&sweep.steps, sweep.optimum[axes.0]),
        nearest(&sweep.steps, sweep.optimum[axes.1]),
    );
    let seed = sweep.cell((i0, j0), &sweep.optimum)?;
    let column = sweep.line(seed, j0, i0, false)?;
    let rows: Vec<Vec<Cell<P::Design>>> = column
        .into_par_iter()
        .enumerate()
        .map(|(j, seed)| sweep.line(seed, i0, j, true))
        .collect::<Result<_, _>>()?;
    Ok(rows.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_grid_value_is_found() {
        let steps = unit_steps(5);
        assert_eq!(nearest(&steps, 0.0), 0);
        assert_eq!(nearest(&steps, 0.3), 1);
        assert_eq!(nearest(&steps, 0.9), 4);
    }
}
