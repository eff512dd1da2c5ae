//! The SLP's linear subproblem (a quadratic one for the quasi-Newton SLP): the epigraph LP
//! written out in [`super::sqp`]'s module docs, built as clarabel's sparse A z ≤ b and solved
//! with clarabel; its step, model merit and duals (which [`super::kkt`] reads as multipliers).
//!
//! Neighbours: used by [`super::sqp`] (every step) and [`super::kkt`] (the multipliers at an
//! optimum); the linearisation comes from [`super::smooth`].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

use super::smooth::Linearisation;

/// A solved linear subproblem.
pub(crate) struct Lp {
    /// The step in the unit cube.
    pub(crate) du: Vec<f64>,
    /// The LP's merit at the step (t + ρ Σ s).
    pub(crate) model_merit: f64,
    /// Clarabel's duals z ≥ 0 (q + Aᵀz = 0), one per row: the objective points, then per
    /// constraint its points and its slack's sign row, then per variable the upper and the
    /// lower step row.
    pub(crate) duals: Vec<f64>,
}

/// What one linear subproblem gave.
pub(crate) enum Subproblem {
    /// Clarabel solved it.
    Solved(Lp),
    /// Clarabel ran but returned this status (not solved or almost solved).
    Unsolved(SolverStatus),
    /// Clarabel's settings or solver could not be built: this message.
    Failed(String),
}

/// How accurately clarabel solves a subproblem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Accuracy {
    /// Clarabel's defaults (gap and feasibility 10⁻⁸): enough for a step.
    Step,
    /// Gap and feasibility 10⁻¹²: the duals are read as multipliers.
    Duals,
}

/// The LP of the SLP (`sqp`'s module docs) at `u` from the linearisation `lin`, objective scaled by `f0`.
pub(crate) fn solve_lp(
    lin: &Linearisation,
    u: &[f64],
    f0: f64,
    delta: f64,
    accuracy: Accuracy,
    penalty: f64,
) -> Subproblem {
    solve_qp(lin, u, f0, delta, accuracy, penalty, None)
}

/// The LP of the SLP plus ½ duᵀ B du in its objective when `curvature` gives B (n × n,
/// column-major, symmetric positive semi-definite): the quasi-Newton SLP's QP.
pub(crate) fn solve_qp(
    lin: &Linearisation,
    u: &[f64],
    f0: f64,
    delta: f64,
    accuracy: Accuracy,
    penalty: f64,
    curvature: Option<&[f64]>,
) -> Subproblem {
    let n = u.len();
    let mc = lin.constraints.len();
    let nz = n + 1 + mc;
    let (mut rows, mut cols, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    let push = |r: usize,
                c: usize,
                v: f64,
                rows: &mut Vec<usize>,
                cols: &mut Vec<usize>,
                vals: &mut Vec<f64>| {
        if v != 0.0 {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
    };
    for (value, grad) in &lin.objective {
        for (j, &g) in grad.iter().enumerate().take(n) {
            push(row, j, g / f0, &mut rows, &mut cols, &mut vals);
        }
        push(row, n, -1.0, &mut rows, &mut cols, &mut vals);
        b.push(-value / f0);
        row += 1;
    }
    for (i, points) in lin.constraints.iter().enumerate() {
        for (value, grad) in points {
            for (j, &g) in grad.iter().enumerate().take(n) {
                push(row, j, g, &mut rows, &mut cols, &mut vals);
            }
            push(row, n + 1 + i, -1.0, &mut rows, &mut cols, &mut vals);
            b.push(-value);
            row += 1;
        }
        push(row, n + 1 + i, -1.0, &mut rows, &mut cols, &mut vals);
        b.push(0.0);
        row += 1;
    }
    for (j, &uj) in u.iter().enumerate() {
        push(row, j, 1.0, &mut rows, &mut cols, &mut vals);
        b.push(delta.min(1.0 - uj).max(0.0));
        row += 1;
        push(row, j, -1.0, &mut rows, &mut cols, &mut vals);
        b.push(delta.min(uj).max(0.0));
        row += 1;
    }
    let a = CscMatrix::new_from_triplets(row, nz, rows, cols, vals);
    let mut q = vec![0.0; nz];
    q[n] = 1.0;
    for qi in q.iter_mut().skip(n + 1) {
        *qi = penalty;
    }
    let p = match curvature {
        // Clarabel takes P's upper triangle.
        Some(h) => {
            let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
            for c in 0..n {
                for r in 0..=c {
                    if h[r + c * n] != 0.0 {
                        pr.push(r);
                        pc.push(c);
                        pv.push(h[r + c * n]);
                    }
                }
            }
            CscMatrix::new_from_triplets(nz, nz, pr, pc, pv)
        }
        None => CscMatrix::new_from_triplets(nz, nz, Vec::new(), Vec::new(), Vec::new()),
    };
    let mut out = solve_program(&p, &a, &b, &q, n, accuracy);
    if let (Some(h), Subproblem::Solved(lp)) = (curvature, &mut out) {
        lp.model_merit += 0.5 * quadratic(h, &lp.du);
    }
    out
}

/// xᵀ H x for H n × n column-major.
fn quadratic(h: &[f64], x: &[f64]) -> f64 {
    let n = x.len();
    (0..n)
        .map(|c| x[c] * (0..n).map(|r| h[r + c * n] * x[r]).sum::<f64>())
        .sum()
}

/// Solve min qᵀz s.t. A z ≤ b with clarabel (see [`solve_program`]), no quadratic term.
#[cfg(test)]
fn solve_linear_program(
    a: &CscMatrix<f64>,
    b: &[f64],
    q: &[f64],
    n: usize,
    accuracy: Accuracy,
) -> Subproblem {
    let nz = q.len();
    let p = CscMatrix::new_from_triplets(nz, nz, Vec::new(), Vec::new(), Vec::new());
    solve_program(&p, a, b, q, n, accuracy)
}

/// Solve min ½zᵀPz + qᵀz s.t. A z ≤ b with clarabel (A z + s = b, s ≥ 0); z = (du, t,
/// slacks), `n` design variables first.
fn solve_program(
    p: &CscMatrix<f64>,
    a: &CscMatrix<f64>,
    b: &[f64],
    q: &[f64],
    n: usize,
    accuracy: Accuracy,
) -> Subproblem {
    let mut builder = DefaultSettingsBuilder::default();
    builder.verbose(false);
    if accuracy == Accuracy::Duals {
        builder
            .tol_gap_abs(1e-12)
            .tol_gap_rel(1e-12)
            .tol_feas(1e-12);
    }
    let settings = match builder.build() {
        Ok(s) => s,
        Err(e) => return Subproblem::Failed(format!("clarabel settings: {e}")),
    };
    let cones = [NonnegativeConeT(b.len())];
    let mut solver = match DefaultSolver::new(p, q, a, b, &cones, settings) {
        Ok(s) => s,
        Err(e) => return Subproblem::Failed(format!("clarabel: {e}")),
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        status => return Subproblem::Unsolved(status),
    }
    let z = &solver.solution.x;
    // No constraint, no slack: the sum below is empty and the weight does not matter.
    let penalty = q.get(n + 1).copied().unwrap_or(0.0);
    let model_merit = z[n] + penalty * z[n + 1..].iter().map(|s| s.max(0.0)).sum::<f64>();
    Subproblem::Solved(Lp {
        du: z[..n].to_vec(),
        model_merit,
        duals: solver.solution.z.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SLP's default penalty weight (`sqp::PENALTY`).
    const PENALTY: f64 = 10.0;

    fn box_lp(m: usize) -> (CscMatrix<f64>, Vec<f64>) {
        // min t over (du, t, s) with du ≤ 1, −du ≤ 1, −t ≤ 0, −s ≤ 0.
        let a = CscMatrix::new_from_triplets(
            4,
            3,
            vec![0, 1, 2, 3],
            vec![0, 0, 1, 2],
            vec![1.0, -1.0, -1.0, -1.0],
        );
        let mut b = vec![1.0, 1.0, 0.0, 0.0];
        b.truncate(m);
        (a, b)
    }

    #[test]
    fn a_solvable_lp_is_solved() {
        let (a, b) = box_lp(4);
        match solve_linear_program(&a, &b, &[0.0, 1.0, PENALTY], 1, Accuracy::Step) {
            Subproblem::Solved(lp) => assert!(lp.model_merit.abs() < 1e-6, "{}", lp.model_merit),
            Subproblem::Unsolved(s) => panic!("unsolved: {s:?}"),
            Subproblem::Failed(m) => panic!("failed: {m}"),
        }
    }

    #[test]
    fn a_subproblem_clarabel_cannot_build_is_a_failure_with_its_message() {
        // b one row short of A: clarabel refuses to build the solver.
        let (a, b) = box_lp(3);
        match solve_linear_program(&a, &b, &[0.0, 1.0, PENALTY], 1, Accuracy::Step) {
            Subproblem::Failed(m) => assert!(m.contains("dimensions"), "{m}"),
            _ => panic!("expected a build failure"),
        }
    }
}
