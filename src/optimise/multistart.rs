//! Multi-start: a local solver run from many points of the unit cube — the study's start, the
//! as-built design and a seeded Latin-hypercube set — in parallel with rayon. Every start is
//! independent and its result lands at its own index, so the answer is the same on any
//! number of threads. The best is the least objective among the feasible results (the least
//! violation when none is feasible), the first such on ties.
//!
//! **Same basin.** A start reached the best basin when its end is feasible, its objective
//! is within [`BASIN_TOLERANCE`] (relative) of the best one, *and* its design is within
//! [`BASIN_RADIUS`] of the best design on every unit-cube axis: two ends with the same value
//! but different designs are two optima, not one found twice. When no start ends feasible,
//! the same test on the least violation in place of the objective.
//!
//! **Adaptive.** [`adaptive_multistart`] runs the given starts, then adds batches of
//! space-filling starts (each batch a Latin hypercube of its own seed, the batches in a fixed
//! order) until [`BASIN_QUORUM`] independent starts have reached the best basin — and, when
//! asked to confirm, a whole batch has found no better basin — or the budget of starts is
//! spent, and says which ([`Stop`]). Each batch runs in parallel, the
//! batches one after another: the answer is the same on any thread count.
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

/// Largest distance on any unit-cube axis (a fraction of the variable's range, of its
/// logarithm for a log variable) between a start's end and the best design for the two to
/// count as the same basin.
pub const BASIN_RADIUS: f64 = 1e-2;

/// Independent starts that must reach the best basin before the adaptive multi-start stops
/// adding starts.
pub const BASIN_QUORUM: usize = 3;

/// Why the adaptive multi-start stopped adding starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// [`BASIN_QUORUM`] or more starts reached the best basin.
    Quorum,
    /// The budget of starts was spent first.
    Budget,
    /// A fixed set of starts, run once ([`multistart`]).
    Fixed,
}

impl Stop {
    /// Short name, for optimum.csv's `multistart_termination`.
    pub fn name(self) -> &'static str {
        match self {
            Stop::Quorum => "basin_quorum",
            Stop::Budget => "budget_spent",
            Stop::Fixed => "fixed_starts",
        }
    }
}

/// Where a start came from.
#[derive(Clone, Debug, PartialEq)]
pub enum StartKind {
    /// The study's start point (each variable's `start`, else as built clamped).
    Study,
    /// The as-built design, clamped onto the bounds.
    AsBuilt,
    /// The i-th Latin-hypercube point.
    SpaceFilling(usize),
    /// A known design given to start from (an optimum of a neighbouring problem).
    Warm(String),
}

impl std::fmt::Display for StartKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartKind::Study => f.write_str("study start"),
            StartKind::AsBuilt => f.write_str("as built"),
            StartKind::SpaceFilling(i) => write!(f, "Latin hypercube {}", i + 1),
            StartKind::Warm(what) => write!(f, "warm start ({what})"),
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
    /// Runs that ended in the best basin (see the module's doc: feasible, objective within
    /// [`BASIN_TOLERANCE`], design within [`BASIN_RADIUS`]).
    pub in_best_basin: usize,
    /// Why no more starts were added.
    pub stop: Stop,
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
    let runs = run_starts(problem, solver, starts);
    tally(problem, runs, Stop::Fixed)
}

/// How far the adaptive multi-start may go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Most starts in all (the given ones included), at least 1.
    pub max_starts: usize,
    /// Starts per added batch, at least 1.
    pub batch: usize,
    /// Seed of the added batches' Latin hypercubes.
    pub seed: u64,
    /// Stop only after a batch that found no better basin (at least one batch is added to
    /// the given starts): a first batch can put its quorum in a poorer basin when the best
    /// one draws few starts (the shake study with its noise limit at 1.1 × as built: 3 of 16
    /// starts end at 2.7434, none at 1.590).
    pub confirm: bool,
}

/// Solve from these starting points, then add space-filling ones until [`BASIN_QUORUM`]
/// starts reach the best basin or `budget.max_starts` is spent (see the module's doc). The
/// entry point for any re-solve that knows good designs to start from: pass them as
/// [`StartKind::Warm`] starts beside the usual ones. `Err` only when no start could be
/// evaluated at all.
pub fn adaptive_multistart<P, S>(
    problem: &P,
    solver: &S,
    starts: Vec<(StartKind, Vec<f64>)>,
    budget: Budget,
) -> Result<MultiStart<P::Design>, OptimiseError>
where
    P: SmoothProblem,
    S: Solver<P> + Sync,
{
    let mut starts = starts;
    starts.truncate(budget.max_starts.max(1));
    let mut runs = run_starts(problem, solver, starts);
    let (mut added, mut round) = (0, 0u64);
    let mut previous_best: Option<usize> = None;
    loop {
        round += 1;
        let ms = tally(problem, runs, Stop::Quorum)?;
        let improved = previous_best.is_none_or(|p| {
            let (Ok(now), Ok(before)) = (&ms.runs[ms.best].outcome, &ms.runs[p].outcome) else {
                return true;
            };
            !same_basin(problem, &before.best, &now.best)
        });
        let confirmed = !budget.confirm || (round > 1 && !improved);
        if ms.in_best_basin >= BASIN_QUORUM && confirmed {
            return Ok(ms);
        }
        previous_best = Some(ms.best);
        let room = budget.max_starts.saturating_sub(ms.runs.len());
        if room == 0 {
            return Ok(MultiStart {
                stop: Stop::Budget,
                ..ms
            });
        }
        runs = ms.runs;
        let count = budget.batch.max(1).min(room);
        // A batch seed of its own (golden-ratio increments keep the streams apart).
        let seed = budget
            .seed
            .wrapping_add(round.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let batch: Vec<(StartKind, Vec<f64>)> = latin_hypercube(problem.dimension(), count, seed)
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(added + i), u))
            .collect();
        added += count;
        runs.extend(run_starts(problem, solver, batch));
    }
}

/// Each start's run, in the order given (parallel).
fn run_starts<P, S>(
    problem: &P,
    solver: &S,
    starts: Vec<(StartKind, Vec<f64>)>,
) -> Vec<StartRun<P::Design>>
where
    P: SmoothProblem,
    S: Solver<P> + Sync,
{
    starts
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
        .collect()
}

/// The best of `runs` and how many reached its basin.
fn tally<P: SmoothProblem>(
    problem: &P,
    runs: Vec<StartRun<P::Design>>,
    stop: Stop,
) -> Result<MultiStart<P::Design>, OptimiseError> {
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
    let in_best_basin = outcomes
        .iter()
        .flatten()
        .filter(|o| same_basin(problem, &best_outcome.best, &o.best))
        .count();
    Ok(MultiStart {
        runs,
        best,
        best_outcome,
        in_best_basin,
        stop,
    })
}

/// True when `end` lies in the basin of `best` (see the module's doc); for an infeasible
/// `best` (no start found a feasible design) the same test on the least violation instead of
/// the objective, so that a problem with no feasible design stops once three starts agree on
/// how close it comes.
pub fn same_basin<P: SmoothProblem>(problem: &P, best: &P::Design, end: &P::Design) -> bool {
    let measure = |d: &P::Design| {
        if problem.feasible(best) {
            problem.objective(d)
        } else {
            problem.violation(d)
        }
    };
    if problem.feasible(best) != problem.feasible(end) {
        return false;
    }
    let fb = measure(best);
    let close_in_value = measure(end) - fb <= BASIN_TOLERANCE * fb.abs().max(f64::MIN_POSITIVE);
    close_in_value
        && problem
            .position(best)
            .iter()
            .zip(problem.position(end))
            .all(|(a, b)| (a - b).abs() <= BASIN_RADIUS)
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
