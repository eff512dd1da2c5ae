//! The Monte Carlo check of a design: fresh plain random samples of the parameters (drawn in
//! order from one seeded generator before any evaluation), evaluated with rayon in batches of
//! [`BATCH`] ([`UncertainProblem::evaluate_batch`]: a sample's values do not depend on its
//! batch) into their own slots — the same numbers on any thread count — and summarised per
//! function.
//!
//! Neighbours: any [`UncertainProblem`]; [`super::moments`] for mean and σ.

use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use super::{moments, UncertainParameter, UncertainProblem};
use crate::optimise::OptimiseError;

/// Samples per rayon task of the Monte Carlo check (10 000 samples: 157 tasks).
pub const BATCH: usize = 64;

/// `count` plain random samples of `parameters` from `seed`, drawn in order.
pub fn random_samples(parameters: &[UncertainParameter], count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            parameters
                .iter()
                .map(|p| {
                    // 53 random bits, centred in their cell: q ∈ (0, 1).
                    let q = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
                    p.quantile(q)
                })
                .collect()
        })
        .collect()
}

/// Mean, σ and percentiles of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (N − 1).
    pub sigma: f64,
    /// 5 % percentile (the sorted sample at rank ⌈0.05 N⌉).
    pub p05: f64,
    /// 95 % percentile (rank ⌈0.95 N⌉).
    pub p95: f64,
    /// Least value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    /// The spread of `v` (not empty).
    pub fn of(v: &[f64]) -> Spread {
        let (mean, sigma) = moments(v);
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let rank = |p: f64| s[((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        Spread {
            mean,
            sigma,
            p05: rank(0.05),
            p95: rank(0.95),
            min: s[0],
            max: s[s.len() - 1],
        }
    }
}

/// The Monte Carlo check of one design.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarlo {
    /// Samples drawn.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// The objective's spread.
    pub objective: Spread,
    /// Per constraint: the fraction of samples with g ≤ 0 and the spread of g (normalised).
    pub constraints: Vec<(f64, Spread)>,
}

/// Evaluate `problem` at `u` over `samples` fresh random draws of `parameters` from `seed`
/// (in parallel; the same numbers on any thread count).
pub fn monte_carlo<P: UncertainProblem>(
    problem: &P,
    u: &[f64],
    parameters: &[UncertainParameter],
    samples: usize,
    seed: u64,
) -> Result<MonteCarlo, OptimiseError> {
    let thetas = random_samples(parameters, samples.max(1), seed);
    let batches: Vec<Vec<(f64, Vec<f64>)>> = thetas
        .par_chunks(BATCH)
        .map(|batch| {
            let designs = problem.evaluate_batch(u, batch)?;
            Ok(designs
                .iter()
                .map(|d| (problem.objective(d), problem.constraints(d)))
                .collect())
        })
        .collect::<Result<_, OptimiseError>>()?;
    let values: Vec<(f64, Vec<f64>)> = batches.into_iter().flatten().collect();
    let objective: Vec<f64> = values.iter().map(|v| v.0).collect();
    let m = values[0].1.len();
    let constraints = (0..m)
        .map(|i| {
            let g: Vec<f64> = values.iter().map(|v| v.1[i]).collect();
            let ok = g.iter().filter(|&&x| x <= 1e-9).count();
            (ok as f64 / g.len() as f64, Spread::of(&g))
        })
        .collect();
    Ok(MonteCarlo {
        samples: thetas.len(),
        seed,
        objective: Spread::of(&objective),
        constraints,
    })
}
