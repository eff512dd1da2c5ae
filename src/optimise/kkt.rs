//! First-order optimality at a design: Lagrange multipliers from clarabel's duals and the KKT
//! residual.
//!
//! At the design the SLP's linear subproblem (see [`super::sqp`]) is solved once more with a
//! small trust radius [`KKT_RADIUS`], to gap and feasibility 10⁻¹² (again with ρ =
//! [`super::sqp::MAX_PENALTY`] when a multiplier reaches ρ's cap). Clarabel's duals z ≥ 0
//! satisfy q + Aᵀz = 0, which for the epigraph LP reads
//!
//! ```text
//! Σ_k λ_k = 1,   Σ_k λ_k ∇h_k/f0 + Σ_il μ_il ∇g_il + ν⁺ − ν⁻ = 0,   μ_i ≤ ρ
//! ```
//!
//! (λ the objective points' weights, μ the constraint points', ν± the step rows'). A step row
//! of a variable on its bound is the bound's multiplier; a step row of a free variable is
//! the trust region's, and a true KKT point needs none: the KKT residual is the largest
//! |Σ λ ∇h/f0 + Σ μ ∇g ± bound multipliers| per free variable, i.e. what only the trust
//! region held back, times f0 (objective units per unit-cube length). Constraint i's
//! multiplier Σ_l μ_il · f0 is the objective's gain per unit of its normalised value g
//! relaxed; the caller divides by |limit| to state it per unit of the constraint's quantity.
//!
//! Neighbours: the LP of [`super::sqp`], any [`SmoothProblem`].

use super::smooth::Linearisation;
use super::smooth::SmoothProblem;
use super::sqp::{MAX_PENALTY, PENALTY};
use super::subproblem::{solve_lp, Accuracy, Subproblem};
use super::OptimiseError;

/// Trust radius of the multiplier LP (unit cube): small enough that only active rows bind.
pub const KKT_RADIUS: f64 = 1e-3;

/// A unit-cube coordinate within this of 0 or 1 is on its bound.
pub const ON_BOUND: f64 = 1e-6;

/// Which bound a variable sits on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// Inside its range.
    Free,
    /// On its lower bound.
    Lower,
    /// On its upper bound.
    Upper,
}

/// Multipliers and residual at one design, in the objective's units.
#[derive(Clone, Debug, PartialEq)]
pub struct Kkt {
    /// Each variable's bound state.
    pub bounds: Vec<Bound>,
    /// Each variable's bound multiplier (objective per unit-cube length; 0 when free).
    pub bound_multipliers: Vec<f64>,
    /// Each constraint's multiplier: objective per unit of its normalised value g.
    pub constraint_multipliers: Vec<f64>,
    /// Largest stationarity residual over the free variables, objective per unit-cube length.
    pub residual: f64,
}

/// The multipliers and KKT residual of `problem` at `design`; `None` when clarabel returns no
/// solution of the multiplier LP.
pub fn kkt<P: SmoothProblem>(
    problem: &P,
    design: &P::Design,
) -> Result<Option<Kkt>, OptimiseError> {
    let u = problem.position(design);
    let lin = problem.linearise(design)?;
    let f0 = problem.objective(design).abs().max(f64::MIN_POSITIVE);
    let solve = |penalty| match solve_lp(&lin, &u, f0, KKT_RADIUS, Accuracy::Duals, penalty) {
        Subproblem::Solved(lp) => Some(lp),
        Subproblem::Unsolved(_) | Subproblem::Failed(_) => None,
    };
    let Some(mut lp) = solve(PENALTY) else {
        return Ok(None);
    };
    // μ_i ≤ ρ: a multiplier at the cap is the penalty's, not the constraint's; solve again
    // with the largest penalty the SLP uses.
    if capped(&lp.duals, &lin, PENALTY) {
        match solve(MAX_PENALTY) {
            Some(again) => lp = again,
            None => return Ok(None),
        }
    }
    let z = &lp.duals;
    let n = u.len();
    let mut stationarity = vec![0.0; n];
    let mut row = 0;
    for (_, grad) in &lin.objective {
        for (s, g) in stationarity.iter_mut().zip(grad) {
            *s += z[row] * g / f0;
        }
        row += 1;
    }
    let mut constraint_multipliers = Vec::with_capacity(lin.constraints.len());
    for points in &lin.constraints {
        let mut total = 0.0;
        for (_, grad) in points {
            for (s, g) in stationarity.iter_mut().zip(grad) {
                *s += z[row] * g;
            }
            total += z[row];
            row += 1;
        }
        row += 1; // the slack's sign row
        constraint_multipliers.push(total * f0);
    }
    let mut bounds = Vec::with_capacity(n);
    let mut bound_multipliers = Vec::with_capacity(n);
    let mut residual: f64 = 0.0;
    for (j, &uj) in u.iter().enumerate() {
        let (up, down) = (z[row], z[row + 1]);
        row += 2;
        let bound = if uj >= 1.0 - ON_BOUND {
            Bound::Upper
        } else if uj <= ON_BOUND {
            Bound::Lower
        } else {
            Bound::Free
        };
        // Stationarity: Σ λ∇h/f0 + Σ μ∇g + up − down = 0. On a bound its row's dual is the
        // bound's multiplier; what is left unbalanced is the trust region's, the residual.
        let (multiplier, signed) = match bound {
            Bound::Upper => (up, up),
            Bound::Lower => (down, -down),
            Bound::Free => (0.0, 0.0),
        };
        bounds.push(bound);
        bound_multipliers.push(multiplier * f0);
        residual = residual.max((stationarity[j] + signed).abs() * f0);
    }
    Ok(Some(Kkt {
        bounds,
        bound_multipliers,
        constraint_multipliers,
        residual,
    }))
}

/// True when some constraint's summed point duals reach the slack's cap `penalty`.
fn capped(z: &[f64], lin: &Linearisation, penalty: f64) -> bool {
    let mut row = lin.objective.len();
    lin.constraints.iter().any(|points| {
        let total: f64 = z[row..row + points.len()].iter().sum();
        row += points.len() + 1;
        total >= (1.0 - 1e-6) * penalty
    })
}
