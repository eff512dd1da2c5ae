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
//! draws the same starts. [`decorrelated_latin_hypercube`] draws the same kind of axes and
//! keeps, axis by axis, the least correlated of several (the mount-layout search, whose few
//! starts span up to 64 variables).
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

/// One Latin-hypercube axis of `count` points: the strata in a seeded random order
/// (Fisher–Yates), each point uniform within its stratum.
fn latin_column(rng: &mut Xoshiro256PlusPlus, count: usize) -> Vec<f64> {
    let mut strata: Vec<usize> = (0..count).collect();
    for i in (1..count).rev() {
        let k = (rng.next_u64() % (i as u64 + 1)) as usize;
        strata.swap(i, k);
    }
    strata
        .iter()
        .map(|&s| (s as f64 + uniform(rng)) / count as f64)
        .collect()
}

/// `count` Latin-hypercube points in the unit cube of `dimension`, from `seed`.
pub fn latin_hypercube(dimension: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut points = vec![vec![0.0; dimension]; count];
    for j in 0..dimension {
        for (p, v) in points.iter_mut().zip(latin_column(&mut rng, count)) {
            p[j] = v;
        }
    }
    points
}

/// Candidate axes drawn per axis by [`decorrelated_latin_hypercube`].
pub const AXIS_CANDIDATES: usize = 64;

/// `v` centred and scaled to unit length (all zeros when it has no spread), so the dot
/// product of two such vectors is their Pearson correlation.
fn standardised(v: &[f64]) -> Vec<f64> {
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    let c: Vec<f64> = v.iter().map(|x| x - mean).collect();
    let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm > 0.0 {
        c.iter().map(|x| x / norm).collect()
    } else {
        vec![0.0; v.len()]
    }
}

/// `count` Latin-hypercube points of `dimension` that follow the points `fixed` (each of
/// `dimension`), with the correlation between axes held down: axis by axis, the one of
/// [`AXIS_CANDIDATES`] seeded Latin axes whose largest |Pearson correlation| with the axes
/// already chosen — over `fixed` and the new points together — is least (a greedy form of
/// the correlation criterion of pyDOE's `lhs`; Owen 1994 on why plain Latin hypercubes with
/// few points and many axes correlate). When there are fewer points than axes the axes
/// cannot all be uncorrelated, but the worst pair stays far below a plain draw's.
pub fn decorrelated_latin_hypercube(
    fixed: &[Vec<f64>],
    dimension: usize,
    count: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut chosen: Vec<Vec<f64>> = Vec::with_capacity(dimension);
    let mut points = vec![vec![0.0; dimension]; count];
    for j in 0..dimension {
        let mut best: Option<(f64, Vec<f64>, Vec<f64>)> = None;
        let candidates = if j == 0 { 1 } else { AXIS_CANDIDATES };
        for _ in 0..candidates {
            let axis = latin_column(&mut rng, count);
            let whole: Vec<f64> = fixed
                .iter()
                .map(|p| p[j])
                .chain(axis.iter().copied())
                .collect();
            let z = standardised(&whole);
            let worst = chosen
                .iter()
                .map(|c| c.iter().zip(&z).map(|(a, b)| a * b).sum::<f64>().abs())
                .fold(0.0, f64::max);
            if best.as_ref().is_none_or(|b| worst < b.0) {
                best = Some((worst, axis, z));
            }
        }
        if let Some((_, axis, z)) = best {
            for (p, v) in points.iter_mut().zip(axis) {
                p[j] = v;
            }
            chosen.push(z);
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
    multistart_counted(problem, solver, starts, &|| {})
}

/// [`multistart`], calling `done` (from the worker threads) as each start finishes, so a
/// long multi-start can show its count.
pub fn multistart_counted<P, S>(
    problem: &P,
    solver: &S,
    starts: Vec<(StartKind, Vec<f64>)>,
    done: &(dyn Fn() + Sync),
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
            done();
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
