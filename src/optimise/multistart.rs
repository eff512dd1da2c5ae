//! Multi-start: a local solver run from many points of the unit cube — the study's start, the
//! as-built design and a seeded Latin-hypercube set — in parallel with rayon. Every start is
//! independent and its result lands at its own index, so the answer is the same on any
//! number of threads. The best is the least objective among the feasible results (the least
//! violation when none is feasible), the first such on ties; a start reached the best basin
//! when it ends feasible within [`BASIN_TOLERANCE`] of the best objective.
//!
//! Latin hypercube (McKay, Beckman & Conover 1979): each axis cut into `count` equal strata,
//! one point per stratum, strata paired across axes by seeded random permutations, each point
//! uniform within its cell. Xoshiro256++ seeded from the study's seed, so a study always
//! draws the same starts.
//!
//! Neighbours: any [`SmoothProblem`] and any [`Solver`] of it ([`super::sqp::Slp`] in the
//! main job).

use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use super::smooth::SmoothProblem;
use super::solver::{NoProgress, Outcome, Solver};
use super::OptimiseError;

/// Relative distance in objective within which a start counts as reaching the best basin.
pub const BASIN_TOLERANCE: f64 = 1e-4;

/// Where a start came from.
#[derive(Clone, Debug, PartialEq)]
pub enum StartKind {
    /// The study's start point (each variable's `start`, else as built clamped).
    Study,
    /// The as-built design, clamped onto the bounds.
    AsBuilt,
    /// The i-th Latin-hypercube point.
    SpaceFilling(usize),
}

impl std::fmt::Display for StartKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartKind::Study => f.write_str("study start"),
            StartKind::AsBuilt => f.write_str("as built"),
            StartKind::SpaceFilling(i) => write!(f, "Latin hypercube {}", i + 1),
        }
    }
}

/// One start: where from, the unit-cube point and what the solver made of it.
#[derive(Clone, Debug)]
pub struct StartRun<D> {
    /// Where it came from.
    pub kind: StartKind,
    /// The start, unit cube.
    pub start: Vec<f64>,
    /// The solver's result, or why the start could not be evaluated (a singular design).
    pub outcome: Result<Outcome<D>, String>,
}

/// Every start's result and the best of them.
#[derive(Clone, Debug)]
pub struct MultiStart<D> {
    /// The starts, in the order given.
    pub runs: Vec<StartRun<D>>,
    /// Index of the best run.
    pub best: usize,
    /// The best run's outcome.
    pub best_outcome: Outcome<D>,
    /// Runs that ended in the best basin (feasible, objective within [`BASIN_TOLERANCE`]).
    pub in_best_basin: usize,
}

impl<D> MultiStart<D> {
    /// Designs evaluated by all runs together.
    pub fn evaluations(&self) -> usize {
        self.runs
            .iter()
            .filter_map(|r| r.outcome.as_ref().ok())
            .map(|o| o.evaluations)
            .sum()
    }
}

/// A uniform draw in [0, 1) with 53 random bits.
fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// `count` Latin-hypercube points in the unit cube of `dimension`, from `seed`.
pub fn latin_hypercube(dimension: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut points = vec![vec![0.0; dimension]; count];
    for j in 0..dimension {
        let mut strata: Vec<usize> = (0..count).collect();
        // Fisher–Yates.
        for i in (1..count).rev() {
            let k = (rng.next_u64() % (i as u64 + 1)) as usize;
            strata.swap(i, k);
        }
        for (p, &s) in points.iter_mut().zip(&strata) {
            p[j] = (s as f64 + uniform(&mut rng)) / count as f64;
        }
    }
    points
}

/// The best of `outcomes` (feasible first, then objective; else least violation), first on
/// ties: an index into `outcomes`, `None` when none has a result.
pub fn best_index<P: SmoothProblem>(
    problem: &P,
    outcomes: &[Option<&Outcome<P::Design>>],
) -> Option<usize> {
    let key = |o: &Outcome<P::Design>| {
        let d = &o.best;
        if problem.feasible(d) {
            (0, problem.objective(d))
        } else {
            (1, problem.violation(d))
        }
    };
    let mut best: Option<(usize, (i32, f64))> = None;
    for (i, o) in outcomes.iter().enumerate() {
        let Some(o) = o else { continue };
        let k = key(o);
        let better = match best {
            None => true,
            Some((_, b)) => k.0 < b.0 || (k.0 == b.0 && k.1.total_cmp(&b.1).is_lt()),
        };
        if better {
            best = Some((i, k));
        }
    }
    best.map(|b| b.0)
}

/// Run `solver` from each of `starts` (unit cube) in parallel; `Err` only when no start could
/// be evaluated at all.
pub fn multistart<P, S>(
    problem: &P,
    solver: &S,
    starts: Vec<(StartKind, Vec<f64>)>,
) -> Result<MultiStart<P::Design>, OptimiseError>
where
    P: SmoothProblem,
    S: Solver<P> + Sync,
{
    let runs: Vec<StartRun<P::Design>> = starts
        .into_par_iter()
        .map(|(kind, start)| {
            let outcome = problem
                .evaluate_unit(&start)
                .and_then(|d| solver.minimise(problem, &d, &mut NoProgress))
                .map_err(|e| e.to_string());
            StartRun {
                kind,
                start,
                outcome,
            }
        })
        .collect();
    let outcomes: Vec<Option<&Outcome<P::Design>>> =
        runs.iter().map(|r| r.outcome.as_ref().ok()).collect();
    let Some(best) = best_index(problem, &outcomes) else {
        let why = runs
            .iter()
            .find_map(|r| r.outcome.as_ref().err().cloned())
            .unwrap_or_else(|| "no starts".into());
        return Err(OptimiseError::Solver(format!(
            "multi-start: every start failed: {why}"
        )));
    };
    let best_outcome = runs[best].outcome.clone().map_err(OptimiseError::Solver)?;
    let b = &best_outcome.best;
    let (fb, feasible) = (problem.objective(b), problem.feasible(b));
    let in_best_basin = outcomes
        .iter()
        .flatten()
        .filter(|o| {
            feasible
                && problem.feasible(&o.best)
                && problem.objective(&o.best) - fb
                    <= BASIN_TOLERANCE * fb.abs().max(f64::MIN_POSITIVE)
        })
        .count();
    Ok(MultiStart {
        runs,
        best,
        best_outcome,
        in_best_basin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_latin_hypercube_has_one_point_per_stratum_on_every_axis() {
        let pts = latin_hypercube(3, 16, 7);
        for j in 0..3 {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[j] * 16.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..16).collect::<Vec<_>>());
        }
        assert_eq!(pts, latin_hypercube(3, 16, 7));
        assert_ne!(pts, latin_hypercube(3, 16, 8));
    }
}
