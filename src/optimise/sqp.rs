//! Minimax by sequential linear programming on the epigraph form, with a trust region.
//!
//! At the current design u (unit cube) the subproblem is the LP
//!
//! ```text
//! min  t + ρ Σ s_i       over du, t, s
//! s.t. h_k/f0 + ∇h_k/f0 · du ≤ t        every active objective peak k (peaks move and swap)
//!      g_ik + ∇g_ik · du ≤ s_i,  s_i ≥ 0 every active point of constraint i (g = value/limit − 1)
//!      |du_j| ≤ Δ,  0 ≤ u_j + du_j ≤ 1
//! ```
//!
//! solved with clarabel ([`super::subproblem`]); the elastic slacks s keep it feasible from an infeasible start. A step
//! is accepted on the exact-penalty merit φ = f/f0 + ρ Σ max(0, g_i) when the actual
//! reduction is at least a tenth of the predicted one; Δ grows on good steps that reach the
//! trust-region edge and shrinks on rejected ones. Peaks are re-found (refined) every
//! iteration.
//!
//! Termination ([`Termination`]): converged when the predicted reduction or the trust radius
//! falls below the tolerance — at an infeasible design only once the penalty ρ has been
//! raised tenfold up to [`MAX_PENALTY`]; stalled when the radius collapses while clarabel
//! returns no solution (a status other than solved, counted apart from rejected steps);
//! subproblem failed, ending the run at once, when clarabel's settings or solver cannot be
//! built.
//!
//! Neighbours: the problem is any [`SmoothProblem`] (the FRF one in [`super::frf_problem`]);
//! the merit is shared with [`super::derivative_free`].

use super::smooth::{Linearisation, SmoothProblem};
use super::solver::{Criterion, Outcome, Progress, Solver, Termination};
use super::subproblem::{solve_qp, Accuracy, Lp, Subproblem};
use super::OptimiseError;

/// Penalty weight on normalised constraint violation in the merit function and the LP.
pub const PENALTY: f64 = 10.0;

/// Largest penalty weight the SLP escalates to when it stops outside the feasible set.
pub const MAX_PENALTY: f64 = 1e4;

/// Exact-penalty merit of a design, with the objective scaled by `f0`.
pub fn merit<P: SmoothProblem>(problem: &P, d: &P::Design, f0: f64) -> f64 {
    merit_with(problem, d, f0, PENALTY)
}

/// [`merit`] with penalty weight `rho`.
fn merit_with<P: SmoothProblem>(problem: &P, d: &P::Design, f0: f64, rho: f64) -> f64 {
    problem.objective(d) / f0
        + rho
            * problem
                .constraints(d)
                .iter()
                .map(|c| c.max(0.0))
                .sum::<f64>()
}

/// The minimax SLP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slp {
    /// Trust radius and predicted-reduction tolerance, unit-cube units.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl<P: SmoothProblem> Solver<P> for Slp {
    fn name(&self) -> &'static str {
        "sqp"
    }

    fn minimise(
        &self,
        problem: &P,
        start: &P::Design,
        progress: &mut dyn Progress,
    ) -> Result<Outcome<P::Design>, OptimiseError> {
        minimise(
            problem,
            start,
            self.tolerance,
            self.max_iterations,
            progress,
        )
    }
}

/// The SLP with curvature (Fletcher's Sℓ₁QP with a quasi-Newton Hessian): the subproblem of
/// the module docs gains ½ duᵀ B du, B a damped-BFGS (Powell 1978) model of the Hessian of the
/// Lagrangian Σ λ_k h_k/f0 + Σ μ_il g_il, updated after every accepted step from the change
/// in its gradient with the subproblem's duals as multipliers; B starts at zero (the first
/// step is the SLP's) and is scaled by yᵀy/sᵀy at its first update (Nocedal & Wright
/// eq. 6.20). Trust region, merit and tests are the SLP's. On an optimum inside the box (a
/// smooth maximum such as a KED near 100 %) the LP's steps go to the trust-region edge and
/// its convergence is slow; the curvature term makes the step the Newton step there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuasiNewtonSlp {
    /// Trust radius and predicted-reduction tolerance, unit-cube units.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl<P: SmoothProblem> Solver<P> for QuasiNewtonSlp {
    fn name(&self) -> &'static str {
        "sqp-bfgs"
    }

    fn minimise(
        &self,
        problem: &P,
        start: &P::Design,
        progress: &mut dyn Progress,
    ) -> Result<Outcome<P::Design>, OptimiseError> {
        run(
            problem,
            start,
            self.tolerance,
            self.max_iterations,
            true,
            progress,
        )
    }
}

/// The SLP would stop at `e`: when `e` is infeasible and the penalty can still grow, weigh
/// violation ten times more and reopen the trust region (true: go on). A merit minimum
/// outside the feasible set means ρ is below the multipliers there (the l1 penalty is exact
/// only for ρ above them); feasible runs never come here, so they are unchanged.
fn escalate<P: SmoothProblem>(problem: &P, e: &P::Design, rho: &mut f64, delta: &mut f64) -> bool {
    if problem.feasible(e) || *rho >= MAX_PENALTY {
        return false;
    }
    *rho *= 10.0;
    *delta = delta.max(0.05);
    true
}

/// Run the SLP from the evaluated design `start` (counted as the first evaluation).
pub fn minimise<P: SmoothProblem>(
    problem: &P,
    start: &P::Design,
    tolerance: f64,
    max_iterations: usize,
    progress: &mut dyn Progress,
) -> Result<Outcome<P::Design>, OptimiseError> {
    run(problem, start, tolerance, max_iterations, false, progress)
}

/// ∇ of the Lagrangian Σ λ_k h_k/f0 + Σ μ_il g_il with the subproblem's duals `z` (rows in
/// [`Lp::duals`] order); `None` when `lin` has a different number of points than `z` covers.
fn lagrangian_gradient(lin: &Linearisation, z: &[f64], f0: f64, n: usize) -> Option<Vec<f64>> {
    let rows = lin.objective.len() + lin.constraints.iter().map(|c| c.len() + 1).sum::<usize>();
    if z.len() != rows + 2 * n {
        return None;
    }
    let mut g = vec![0.0; n];
    let mut row = 0;
    for (_, grad) in &lin.objective {
        for (s, d) in g.iter_mut().zip(grad) {
            *s += z[row] * d / f0;
        }
        row += 1;
    }
    for points in &lin.constraints {
        for (_, grad) in points {
            for (s, d) in g.iter_mut().zip(grad) {
                *s += z[row] * d;
            }
            row += 1;
        }
        row += 1;
    }
    Some(g)
}

/// Damped BFGS update of `b` (n × n column-major) with step `s` and gradient change `y`
/// (Powell's damping keeps B positive definite: sᵀy ≥ 0.2 sᵀBs).
fn bfgs_update(b: &mut [f64], s: &[f64], y: &[f64], first: bool) {
    let n = s.len();
    let dot = |a: &[f64], c: &[f64]| a.iter().zip(c).map(|(x, z)| x * z).sum::<f64>();
    let (sy, yy) = (dot(s, y), dot(y, y));
    if first {
        if sy <= 0.0 || yy <= 0.0 {
            return;
        }
        b.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            b[i + i * n] = yy / sy;
        }
    }
    let bs: Vec<f64> = (0..n)
        .map(|r| (0..n).map(|c| b[r + c * n] * s[c]).sum())
        .collect();
    let sbs = dot(s, &bs);
    if sbs <= 0.0 {
        return;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r: Vec<f64> = y
        .iter()
        .zip(&bs)
        .map(|(yi, bi)| theta * yi + (1.0 - theta) * bi)
        .collect();
    let sr = dot(s, &r);
    if sr <= 0.0 {
        return;
    }
    for c in 0..n {
        for q in 0..n {
            b[q + c * n] += r[q] * r[c] / sr - bs[q] * bs[c] / sbs;
        }
    }
}

/// A corrected unit-cube point and the subproblem that gave it.
type Corrected = (Vec<f64>, Lp);

/// Fletcher's second-order correction for [`QuasiNewtonSlp`]: a step along a curved active
/// constraint leaves a second-order violation that the merit charges, so the ratio of actual
/// to predicted reduction stays low and the trust radius never grows (the Maratos effect: the
/// run creeps). The subproblem at `u` is solved once more with each constraint point's value
/// replaced by its value at the trial point less its linear change, g(u + du) − ∇g·du, which
/// pulls the step back onto the constraint. Returns the linearisation at the trial point (reused
/// when that point is accepted) and the corrected point and subproblem, when the trial point
/// has the same constraint points as `u` and the subproblem solved.
#[allow(clippy::too_many_arguments)]
fn second_order_correction<P: SmoothProblem>(
    problem: &P,
    here: &Linearisation,
    trial: &P::Design,
    u: &[f64],
    du: &[f64],
    f0: f64,
    delta: f64,
    rho: f64,
    b: Option<&[f64]>,
) -> Result<(Linearisation, Option<Corrected>), OptimiseError> {
    let at_trial = problem.linearise(trial)?;
    let same = here.constraints.len() == at_trial.constraints.len()
        && here
            .constraints
            .iter()
            .zip(&at_trial.constraints)
            .all(|(a, t)| a.len() == t.len());
    if !same {
        return Ok((at_trial, None));
    }
    let mut corrected = here.clone();
    for (points, trial_points) in corrected.constraints.iter_mut().zip(&at_trial.constraints) {
        for ((value, grad), (trial_value, _)) in points.iter_mut().zip(trial_points) {
            *value = trial_value - grad.iter().zip(du).map(|(g, d)| g * d).sum::<f64>();
        }
    }
    let step = match solve_qp(&corrected, u, f0, delta, Accuracy::Step, rho, b) {
        Subproblem::Solved(lp) => {
            let u2 = u
                .iter()
                .zip(&lp.du)
                .map(|(a, d)| (a + d).clamp(0.0, 1.0))
                .collect();
            Some((u2, lp))
        }
        Subproblem::Unsolved(_) | Subproblem::Failed(_) => None,
    };
    Ok((at_trial, step))
}

/// The SLP loop; with `curvature` the quadratic term of [`QuasiNewtonSlp`].
fn run<P: SmoothProblem>(
    problem: &P,
    start: &P::Design,
    tolerance: f64,
    max_iterations: usize,
    curvature: bool,
    progress: &mut dyn Progress,
) -> Result<Outcome<P::Design>, OptimiseError> {
    let mut u = problem.position(start);
    let mut e = start.clone();
    let n = u.len();
    let f0 = problem.objective(&e).abs().max(f64::MIN_POSITIVE);
    let mut delta: f64 = 0.25;
    let mut rho = PENALTY;
    let mut evaluations = 1;
    let mut history = vec![(0, problem.objective(&e), problem.violation(&e), delta)];
    let mut termination = Termination::IterationLimit;
    let mut iterations = 0;
    // The linearisation at `e` (kept over rejected steps: `e` has not moved).
    let mut lin = None;
    let mut hessian = vec![0.0; n * n];
    let mut hessian_started = false;
    // After an accepted step: the step, the duals and linearisation it was taken from.
    let mut last: Option<(Vec<f64>, Vec<f64>, Linearisation)> = None;
    for it in 1..=max_iterations {
        iterations = it;
        progress.tick(it, problem.objective(&e));
        let here_lin = match lin.take() {
            Some(l) => l,
            None => problem.linearise(&e)?,
        };
        if let Some((step, z, before)) = last.take() {
            let grads = (
                lagrangian_gradient(&here_lin, &z, f0, n),
                lagrangian_gradient(&before, &z, f0, n),
            );
            if let (Some(now), Some(then)) = grads {
                let y: Vec<f64> = now.iter().zip(&then).map(|(a, b)| a - b).collect();
                bfgs_update(&mut hessian, &step, &y, !hessian_started);
                hessian_started = true;
            }
        }
        let b = (curvature && hessian_started).then_some(hessian.as_slice());
        let lp = match solve_qp(&here_lin, &u, f0, delta, Accuracy::Step, rho, b) {
            Subproblem::Solved(lp) => lp,
            Subproblem::Failed(message) => {
                termination = Termination::SubproblemFailed { message };
                break;
            }
            // A smaller trust region may give clarabel an LP it can solve.
            Subproblem::Unsolved(status) => {
                delta *= 0.3;
                lin = Some(here_lin);
                if delta < tolerance {
                    termination = Termination::Stalled {
                        reason: format!(
                            "clarabel returned {status:?} for the linear subproblem down to trust radius {delta:.1e}"
                        ),
                    };
                    break;
                }
                continue;
            }
        };
        let here = merit_with(problem, &e, f0, rho);
        let predicted = here - lp.model_merit;
        if predicted <= 1e-3 * tolerance && escalate(problem, &e, &mut rho, &mut delta) {
            // `e` has not moved: its linearisation does not depend on ρ.
            lin = Some(here_lin);
            continue;
        }
        if predicted <= 1e-3 * tolerance {
            termination = Termination::Converged {
                criterion: Criterion::PredictedReduction,
            };
            break;
        }
        let un: Vec<f64> = u
            .iter()
            .zip(&lp.du)
            .map(|(a, d)| (a + d).clamp(0.0, 1.0))
            .collect();
        let (mut un, mut lp) = (un, lp);
        let mut en = problem.evaluate_unit(&un)?;
        evaluations += 1;
        let mut actual = here - merit_with(problem, &en, f0, rho);
        // The linearisation at the trial point, when the correction computed it.
        let mut trial_lin = None;
        if curvature && actual < 0.75 * predicted {
            let (at_trial, corrected) =
                second_order_correction(problem, &here_lin, &en, &u, &lp.du, f0, delta, rho, b)?;
            trial_lin = Some(at_trial);
            if let Some((u2, lp2)) = corrected {
                let e2 = problem.evaluate_unit(&u2)?;
                evaluations += 1;
                let a2 = here - merit_with(problem, &e2, f0, rho);
                if a2 > actual {
                    (un, lp, en, actual, trial_lin) = (u2, lp2, e2, a2, None);
                }
            }
        }
        let step = lp.du.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
        if actual >= 0.1 * predicted {
            if curvature {
                let s: Vec<f64> = un.iter().zip(&u).map(|(a, b)| a - b).collect();
                last = Some((s, lp.duals, here_lin));
            }
            u = un;
            e = en;
            lin = trial_lin;
            if actual >= 0.75 * predicted && step >= 0.9 * delta {
                delta = (2.0 * delta).min(1.0);
            }
        } else {
            delta *= 0.3;
            lin = Some(here_lin);
        }
        history.push((it, problem.objective(&e), problem.violation(&e), delta));
        if delta < tolerance && escalate(problem, &e, &mut rho, &mut delta) {
            continue;
        }
        if delta < tolerance {
            termination = Termination::Converged {
                criterion: Criterion::TrustRadius,
            };
            break;
        }
    }
    Ok(Outcome {
        best: e,
        iterations,
        evaluations,
        termination,
        history,
    })
}
