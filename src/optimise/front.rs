//! Exact Pareto fronts of two measures by the augmented ε-constraint method (Mavrotas 2009,
//! AUGMECON): minimise f1 + δ·f2·(r1/r2) subject to f2 ≤ ε and the problem's constraints, for
//! ε stepped from f2 at the f1-optimum down to f2 at the f2-optimum. Each point is solved by
//! the SLP warm-started from its neighbour — two chains side by side, one from each anchor,
//! meeting in the middle — so every front point is an optimum, not a sample;
//! the small δ term keeps weakly dominated points off the front.
//!
//! Both measures are minimax: f1 = max_k h_k, f2 = max_l q_l. The scalarised objective
//! max_k h_k + w·max_l q_l = max_(k,l) (h_k + w·q_l) is minimax again, over the product of
//! the points.
//!
//! Neighbours: any [`BiObjective`] (a [`SmoothProblem`] with a second measure), the SLP of
//! [`super::sqp`]; the hypervolume and knee are for the report.

use super::smooth::{Linearisation, SmoothProblem};
use super::solver::{NoProgress, Solver};
use super::sqp::Slp;
use super::OptimiseError;

/// Weight δ of the augmenting term, relative to the ratio of the measures' ranges.
pub const AUGMENT: f64 = 1e-4;

/// A problem with a second measure to trade against its objective.
pub trait BiObjective: SmoothProblem {
    /// The second measure f2 (lower is better).
    fn second(&self, design: &Self::Design) -> f64;
    /// Its points' values and unit-cube gradients (f2 = the largest value).
    fn linearise_second(
        &self,
        design: &Self::Design,
    ) -> Result<Vec<(f64, Vec<f64>)>, OptimiseError>;
}

/// `w1·f1 + w2·f2 + offset`, optionally subject to (f2 − ε)/scale ≤ 0, on the problem's
/// constraints. The offset changes no optimum; it keeps the SLP's objective scale (|f| at its
/// start) near the front's extent in f1 rather than near f1's least value, which may be 0.
struct Scalarised<'a, P> {
    inner: &'a P,
    weights: (f64, f64),
    offset: f64,
    epsilon: Option<(f64, f64)>,
}

impl<P: BiObjective> SmoothProblem for Scalarised<'_, P> {
    type Design = P::Design;
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }
    fn evaluate_unit(&self, u: &[f64]) -> Result<P::Design, OptimiseError> {
        self.inner.evaluate_unit(u)
    }
    fn position(&self, d: &P::Design) -> Vec<f64> {
        self.inner.position(d)
    }
    fn objective(&self, d: &P::Design) -> f64 {
        self.weights.0 * self.inner.objective(d)
            + self.weights.1 * self.inner.second(d)
            + self.offset
    }
    fn constraints(&self, d: &P::Design) -> Vec<f64> {
        let mut g = self.inner.constraints(d);
        if let Some((eps, scale)) = self.epsilon {
            g.push((self.inner.second(d) - eps) / scale);
        }
        g
    }
    fn linearise(&self, d: &P::Design) -> Result<Linearisation, OptimiseError> {
        // The two linearisations are independent: side by side, they shorten the ε-chain,
        // which runs one point after another.
        let (lin, second) = rayon::join(
            || self.inner.linearise(d),
            || self.inner.linearise_second(d),
        );
        let (mut lin, second) = (lin?, second?);
        let (w1, w2) = self.weights;
        let mut objective = Vec::with_capacity(lin.objective.len() * second.len());
        for (h, gh) in &lin.objective {
            for (q, gq) in &second {
                let grad = gh.iter().zip(gq).map(|(a, b)| w1 * a + w2 * b).collect();
                objective.push((w1 * h + w2 * q + self.offset, grad));
            }
        }
        lin.objective = objective;
        if let Some((eps, scale)) = self.epsilon {
            lin.constraints.push(
                second
                    .into_iter()
                    .map(|(q, g)| ((q - eps) / scale, g.iter().map(|v| v / scale).collect()))
                    .collect(),
            );
        }
        Ok(lin)
    }
}

/// One front point: the design and its two measures.
#[derive(Clone, Debug)]
pub struct FrontPoint<D> {
    /// The design.
    pub design: D,
    /// f1 (the problem's objective).
    pub first: f64,
    /// f2 (the second measure).
    pub second: f64,
    /// Whether it meets the problem's constraints.
    pub feasible: bool,
}

/// An ε-constraint front.
#[derive(Clone, Debug)]
pub struct Front<D> {
    /// Non-dominated feasible points, by increasing f1.
    pub points: Vec<FrontPoint<D>>,
    /// Every point the sweep solved, including infeasible and dominated ones, in ε order.
    pub solved: Vec<FrontPoint<D>>,
    /// False when the f1-optimum also minimises f2: the measures do not conflict.
    pub conflicting: bool,
    /// SLP evaluations spent.
    pub evaluations: usize,
}

fn point<P: BiObjective>(p: &P, d: P::Design) -> FrontPoint<P::Design> {
    FrontPoint {
        first: p.objective(&d),
        second: p.second(&d),
        feasible: p.feasible(&d),
        design: d,
    }
}

/// The front of `problem` over `count` ε values (≥ 2), from the designs `first_optimum`
/// (least f1) with the SLP `slp`; the f2-optimum is found from `first_optimum` and
/// `second_start`.
pub fn epsilon_front<P: BiObjective>(
    problem: &P,
    slp: &Slp,
    first_optimum: &P::Design,
    second_start: &P::Design,
    count: usize,
) -> Result<Front<P::Design>, OptimiseError> {
    let a = point(problem, first_optimum.clone());
    let s = point(problem, second_start.clone());
    // Magnitudes of the measures (their ranges are not known yet).
    let r1 = (a.first.abs() + s.first.abs()).max(f64::MIN_POSITIVE);
    let r2 = (a.second.abs() + s.second.abs()).max(f64::MIN_POSITIVE);
    // The f2-optimum, with a small f1 term so that ties in f2 go to the least f1.
    let min_second = Scalarised {
        inner: problem,
        weights: (AUGMENT * r2 / r1, 1.0),
        offset: 0.0,
        epsilon: None,
    };
    let mut evaluations = 0;
    let mut best_b: Option<FrontPoint<P::Design>> = None;
    for start in [first_optimum, second_start] {
        let o = slp.minimise(&min_second, start, &mut NoProgress)?;
        evaluations += o.evaluations;
        let b = point(problem, o.best);
        let better = match &best_b {
            None => true,
            Some(x) => (b.feasible, -b.second) > (x.feasible, -x.second),
        };
        if better {
            best_b = Some(b);
        }
    }
    let b = best_b.ok_or_else(|| OptimiseError::Solver("no f2 optimum".into()))?;
    let span = a.second - b.second;
    if span.is_nan() || span <= 1e-6 * r2 {
        return Ok(Front {
            points: vec![a.clone()],
            solved: vec![a],
            conflicting: false,
            evaluations,
        });
    }
    let span1 = (b.first - a.first).abs().max(1e-12 * r1);
    let weights = (1.0, AUGMENT * span1 / span);
    let interior = count.max(2) - 2;
    // Two warm-started chains meet in the middle, side by side: one from the f1-optimum
    // tightening ε, one from the f2-optimum loosening it.
    let eps = |i: usize| a.second - span * i as f64 / (count - 1) as f64;
    let step = |i: usize| Scalarised {
        inner: problem,
        weights,
        offset: span1 - a.first,
        epsilon: Some((eps(i), span)),
    };
    let half = interior.div_ceil(2);
    let (down, up) = rayon::join(
        || chain(problem, slp, &a.design, (1..=half).map(step)),
        || {
            chain(
                problem,
                slp,
                &b.design,
                (half + 1..=interior).rev().map(step),
            )
        },
    );
    let (down, up) = (down?, up?);
    evaluations += down.1 + up.1;
    let mut solved = vec![a.clone()];
    solved.extend(down.0);
    solved.extend(up.0.into_iter().rev());
    solved.push(b);
    let points = non_dominated(&solved);
    Ok(Front {
        points,
        solved,
        conflicting: true,
        evaluations,
    })
}

/// A chain's solved ε points and the evaluations it spent.
type Chain<D> = (Vec<FrontPoint<D>>, usize);

/// The ε points `steps` solved in order, each warm-started from the one before, the first
/// from `from`; the points and the evaluations spent.
fn chain<'a, P: BiObjective + 'a>(
    problem: &P,
    slp: &Slp,
    from: &P::Design,
    steps: impl Iterator<Item = Scalarised<'a, P>>,
) -> Result<Chain<P::Design>, OptimiseError> {
    let mut solved = Vec::new();
    let mut evaluations = 0;
    let mut previous = from.clone();
    let mut last_feasible = from.clone();
    for step in steps {
        let o = slp.minimise(&step, &previous, &mut NoProgress)?;
        evaluations += o.evaluations;
        let (best, spent) = restore(problem, o.best, &last_feasible)?;
        evaluations += spent;
        if problem.feasible(&best) {
            last_feasible = best.clone();
        }
        previous = best.clone();
        solved.push(point(problem, best));
    }
    Ok((solved, evaluations))
}

/// Most bisection steps of [`restore`].
const RESTORE_STEPS: usize = 40;

/// Violations up to this (normalised) are the LP subproblems' feasibility tolerance (10⁻⁸)
/// showing through, which [`restore`] removes; larger ones are left as they are.
const RESTORABLE: f64 = 1e-6;

/// An SLP solution violating a constraint only at the subproblems' tolerance, moved onto the
/// feasible side: bisection on the segment towards the feasible design `towards` (in the unit
/// cube) for the point nearest the solution that meets every constraint. The design returned
/// is evaluated, so its measures are its own. Returns the design and the evaluations spent.
fn restore<P: BiObjective>(
    problem: &P,
    design: P::Design,
    towards: &P::Design,
) -> Result<(P::Design, usize), OptimiseError> {
    let v = problem.violation(&design);
    if v <= 1e-9 || v > RESTORABLE || !problem.feasible(towards) {
        return Ok((design, 0));
    }
    let (u, w) = (problem.position(&design), problem.position(towards));
    let at = |t: f64| -> Vec<f64> { u.iter().zip(&w).map(|(a, b)| a + t * (b - a)).collect() };
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut best = towards.clone();
    let mut spent = 0;
    for _ in 0..RESTORE_STEPS {
        let mid = 0.5 * (lo + hi);
        let d = problem.evaluate_unit(&at(mid))?;
        spent += 1;
        if problem.feasible(&d) {
            hi = mid;
            best = d;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-10 {
            break;
        }
    }
    Ok((best, spent))
}

/// The feasible points no other feasible point dominates, by increasing f1, duplicates merged.
pub fn non_dominated<D: Clone>(all: &[FrontPoint<D>]) -> Vec<FrontPoint<D>> {
    let mut front: Vec<FrontPoint<D>> = all
        .iter()
        .filter(|a| a.feasible)
        .filter(|a| {
            !all.iter().any(|b| {
                b.feasible
                    && b.first <= a.first
                    && b.second <= a.second
                    && (b.first < a.first || b.second < a.second)
            })
        })
        .cloned()
        .collect();
    front.sort_by(|a, b| a.first.total_cmp(&b.first));
    front.dedup_by(|a, b| a.first == b.first && a.second == b.second);
    front
}

/// The area dominated by `front` ((f1, f2) pairs) and bounded by `reference` (both measures
/// minimised; points beyond the reference add nothing).
pub fn hypervolume(front: &[(f64, f64)], reference: (f64, f64)) -> f64 {
    let mut pts: Vec<(f64, f64)> = front
        .iter()
        .copied()
        .filter(|p| p.0 < reference.0 && p.1 < reference.1)
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut area = 0.0;
    let mut ceiling = reference.1;
    for (i, p) in pts.iter().enumerate() {
        let next = pts.get(i + 1).map_or(reference.0, |q| q.0);
        ceiling = ceiling.min(p.1);
        area += (next - p.0) * (reference.1 - ceiling);
    }
    area
}

/// The knee: the front point farthest from the line joining the extremes, both measures
/// scaled to [0, 1] over the front; `None` when the front has fewer than three points or no
/// extent in either measure.
pub fn knee(front: &[(f64, f64)]) -> Option<usize> {
    if front.len() < 3 {
        return None;
    }
    let (lo1, hi1) = extent(front.iter().map(|p| p.0));
    let (lo2, hi2) = extent(front.iter().map(|p| p.1));
    let (s1, s2) = (hi1 - lo1, hi2 - lo2);
    if s1.is_nan() || s2.is_nan() || s1 <= 0.0 || s2 <= 0.0 {
        return None;
    }
    (0..front.len()).max_by(|&i, &j| {
        let d = |k: usize| 1.0 - (front[k].0 - lo1) / s1 - (front[k].1 - lo2) / s2;
        d(i).total_cmp(&d(j))
    })
}

fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hypervolume_of_a_staircase_is_its_area() {
        let hv = hypervolume(&[(0.0, 1.0), (1.0, 0.0)], (2.0, 2.0));
        assert!((hv - 3.0).abs() < 1e-12, "{hv}");
        assert_eq!(knee(&[(0.0, 1.0), (1.0, 0.0)]), None);
        assert_eq!(knee(&[(0.0, 1.0), (0.2, 0.2), (1.0, 0.0)]), Some(1));
    }
}
