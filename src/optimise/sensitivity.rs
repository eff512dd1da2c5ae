//! Gradients of the objective and constraints with respect to the unit-cube variables.
//!
//! A peak's value moves with the design through both |H| and the peak frequency, but at a
//! maximum d|H|/dω = 0, so the total derivative is ∂|H|/∂p at the fixed peak frequency
//! (envelope theorem). That is computed by the adjoint method: with Z x = F and Z y = c
//! (Z is symmetric), dH/dp = −(iω)^order · yᵀ (∂Z/∂p) x, one extra solve per point for any
//! number of parameters. ∂Z/∂p = ∂K/∂p − ω²∂M/∂p + i(ω ∂C/∂p + ∂H/∂p), with the matrix
//! derivatives taken by central differences of the assembly in the unit cube (step 10⁻⁶,
//! one-sided at the bounds). Those are exact to rounding only where M, K, C and H are affine
//! in u: linear-scale stiffness, damping, mass and loss-factor variables. For log-scale
//! variables (x is exponential in u), station paths (stations enter K through the lever
//! arms, quadratically) and damping-factor targets (η sets rates through √(k/m)), the
//! differences carry an O(h²) truncation error (one-sided: O(h)) — small beside the SLP's
//! tolerances, and checked against finite differences of |H| in `tests/optimise_main.rs`.
//!
//! Neighbours: values and assemblies from [`super::evaluate`], the unit-cube map of
//! [`super::design`]; the gradients feed [`super::sqp`] and the sensitivity table of
//! `commands::mounts`.

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;

use super::problem::{ConstraintKind, MeasureKind};
use crate::analysis::frf::{GroundTerms, LoadShape, SingularAt};
use crate::model::{CaseDamping, DampingCase, Model, Network, Quantity};

use super::evaluate::{Assembled, Evaluation, Evaluator, MeasureValue};

type C64 = Complex<f64>;

/// d(value)/du for every point the SLP linearises: `objective[k]` for the k-th active
/// objective point, `constraints[i][k]` for constraint i's k-th point (one point for a
/// scalar constraint), of the normalised constraint value g/limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Gradients {
    /// Objective: one gradient per active peak (or a single one for RMS).
    pub objective: Vec<Vec<f64>>,
    /// Constraints.
    pub constraints: Vec<Vec<Vec<f64>>>,
}

/// Matrix derivatives with respect to one unit-cube variable, and the designs a step either
/// side (for the terms that are not affine in the matrices: dampers on end bushes and the
/// rows of force outputs).
struct MatrixDerivative {
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    hysteretic: DMatrix<f64>,
    plus: (Model, Network, DampingCase, CaseDamping),
    minus: (Model, Network, DampingCase, CaseDamping),
    /// Each side's series dampers as (b bᵀ, rate), taken once (every point reuses them).
    series: (SeriesTerms, SeriesTerms),
    step: f64,
}

/// A design's dampers on end bushes: b_j b_jᵀ (complex) and the rate, in the model's order.
type SeriesTerms = Vec<(DMatrix<C64>, crate::model::RateSchedule)>;

/// [`SeriesTerms`] of `model` under `damping`.
fn series_terms(model: &Model, damping: &CaseDamping) -> SeriesTerms {
    damping
        .series_dampers()
        .iter()
        .map(|d| {
            let b = model.incidence[d.connector].map(|v| C64::new(v, 0.0));
            (&b * b.transpose(), d.rate)
        })
        .collect()
}

fn derivatives(ev: &Evaluator, x: &[f64]) -> Vec<MatrixDerivative> {
    let space = &ev.space;
    let u = space.to_unit(x);
    let side = |u: &[f64]| {
        let (n, c) = space.apply(&space.to_physical(u));
        let m = Model::assemble(&n);
        let d = m.case_damping(&c);
        (m, n, c, d)
    };
    (0..x.len())
        .into_par_iter()
        .map(|j| {
            let h = 1e-6;
            let (mut up, mut um) = (u.clone(), u.clone());
            // One-sided at the bounds, where to_physical clamps.
            up[j] = (u[j] + h).min(1.0);
            um[j] = (u[j] - h).max(0.0);
            let step = up[j] - um[j];
            let (plus, minus) = (side(&up), side(&um));
            let series = (
                series_terms(&plus.0, &plus.3),
                series_terms(&minus.0, &minus.3),
            );
            MatrixDerivative {
                series,
                mass: (&plus.0.mass - &minus.0.mass) / step,
                stiffness: (&plus.0.stiffness - &minus.0.stiffness) / step,
                hysteretic: (&plus.0.hysteretic - &minus.0.hysteretic) / step,
                plus,
                minus,
                step,
            }
        })
        .collect()
}

/// The series dampers' part of Z at `f`: Σ k*_j(ω) b_j b_jᵀ.
fn series_part(n: usize, terms: &SeriesTerms, f: f64) -> DMatrix<C64> {
    let mut z = DMatrix::zeros(n, n);
    for (outer, rate) in terms {
        z += outer * rate.complex_stiffness(f);
    }
    z
}

/// dZ/du_j at `f`: the affine parts from the matrix differences, the series dampers from the
/// designs either side.
fn dynamic_stiffness_derivative(dj: &MatrixDerivative, f: f64) -> DMatrix<C64> {
    let w = 2.0 * std::f64::consts::PI * f;
    let dc = (dj.plus.3.at(f) - dj.minus.3.at(f)) / dj.step;
    let n = dj.mass.nrows();
    let mut dz = DMatrix::from_fn(n, n, |i, k| {
        C64::new(
            dj.stiffness[(i, k)] - w * w * dj.mass[(i, k)],
            w * dc[(i, k)] + dj.hysteretic[(i, k)],
        )
    });
    let (sp, sm) = (dj.plus.3.series_dampers(), dj.minus.3.series_dampers());
    if !sp.is_empty() || !sm.is_empty() {
        dz += (series_part(n, &dj.series.0, f) - series_part(n, &dj.series.1, f))
            / C64::from(dj.step);
    }
    dz
}

/// H and dH/du_j of probe `probe` at frequency `f` (per unit of its load case). The adjoint:
/// with H = s·cᵀx, Z x = F, Z y = c (Z symmetric), dH = −s·yᵀ(dZ)x for a motion (s = (iω)^p);
/// for a force output H = rᵀx with r = Σ k*_j b_j, Z y = r, dH = (dr)ᵀx − yᵀ(dZ)x (dr ≠ 0
/// when the design changes those connectors). Z includes the dampers on end bushes. A road
/// load case adds yᵀ(dF) (its right-hand side is the tyres' k*·u) and the derivative of what
/// the output reads of the moving ground.
/// What every gradient point of one probe shares, none of it a function of frequency: the
/// design's damping, the probe's load shape and road terms, and each variable's road terms
/// at the designs either side (taken once per probe, not once per point).
struct ProbeTerms {
    damping: CaseDamping,
    shape: LoadShape,
    ground: GroundTerms,
    /// Per variable, (plus, minus); empty when the load case moves no ground.
    sides: Vec<(GroundTerms, GroundTerms)>,
}

fn probe_terms(ev: &Evaluator, a: &Assembled, d: &[MatrixDerivative], probe: usize) -> ProbeTerms {
    let shape = a.load_shape(&ev.space.baseline, probe);
    let p = &a.probes[probe];
    let road = |m: &Model, n: &Network, c: &DampingCase| {
        GroundTerms::new(m, n, &c.rates, &shape, std::slice::from_ref(p))
    };
    let ground = road(&a.model, &a.network, &a.case);
    let sides = if ground.is_empty() {
        Vec::new()
    } else {
        d.iter()
            .map(|dj| {
                let ((mp, np, cp, _), (mm, nm, cm, _)) = (&dj.plus, &dj.minus);
                (road(mp, np, cp), road(mm, nm, cm))
            })
            .collect()
    };
    ProbeTerms {
        damping: a.model.case_damping(&a.case),
        shape,
        ground,
        sides,
    }
}

fn response_gradient(
    a: &Assembled,
    d: &[MatrixDerivative],
    terms: &ProbeTerms,
    probe: usize,
    f: f64,
) -> Result<(C64, Vec<C64>), SingularAt> {
    let z = a.model.dynamic_stiffness(&terms.damping, f);
    let lu = z.lu();
    let (shape, ground) = (&terms.shape, &terms.ground);
    let p = &a.probes[probe];
    let rhs = |g: &GroundTerms| {
        let amplitude = shape.amplitude(f);
        let mut load = shape.vector.map(|v| C64::new(v * amplitude, 0.0));
        g.add_rhs(f, |i, v| load[i] += v);
        load
    };
    let load = rhs(ground);
    let x = lu.solve(&load).ok_or(SingularAt { frequency_hz: f })?;
    let force = p.quantity == Quantity::Force;
    let (row, s) = if force {
        let r = a.model.response_row(&a.network, &a.case.rates, p, f);
        (r, C64::new(1.0, 0.0))
    } else {
        let w = 2.0 * std::f64::consts::PI * f;
        let c = a.model.probe_vector(&a.network, p.target);
        (
            c.map(|v| C64::new(v, 0.0)),
            C64::new(0.0, w).powu(u32::from(p.quantity.order())),
        )
    };
    let y = lu.solve(&row).ok_or(SingularAt { frequency_hz: f })?;
    let h = s * (row.transpose() * &x)[(0, 0)] + ground.offset(0, f);
    let grads = d
        .iter()
        .enumerate()
        .map(|(j, dj)| {
            let dz = dynamic_stiffness_derivative(dj, f);
            let mut adjoint = -s * (y.transpose() * dz * &x)[(0, 0)];
            let ((mp, np, cp, _), (mm, nm, cm, _)) = (&dj.plus, &dj.minus);
            if !ground.is_empty() {
                // A road pushes through the tyres' k*, which the design may change: dF/dp
                // and the force output's ground term −g·k*·u, from the designs either side.
                let (gp, gm) = &terms.sides[j];
                let df = (rhs(gp) - rhs(gm)) / C64::from(dj.step);
                adjoint += s * (y.transpose() * df)[(0, 0)];
                adjoint += (gp.offset(0, f) - gm.offset(0, f)) / C64::from(dj.step);
            }
            if !force {
                return adjoint;
            }
            let dr = (mp.response_row(np, &cp.rates, p, f) - mm.response_row(nm, &cm.rates, p, f))
                / C64::from(dj.step);
            (dr.transpose() * &x)[(0, 0)] + adjoint
        })
        .collect();
    Ok((h, grads))
}

/// d|H|/du of probe `probe` at fixed frequency `f`, per unit force (public for the test that
/// checks it against finite differences).
pub fn magnitude_gradient(
    ev: &Evaluator,
    x: &[f64],
    probe: usize,
    f: f64,
) -> Result<(f64, Vec<f64>), SingularAt> {
    let a = ev.assemble(x);
    let d = derivatives(ev, x);
    let terms = probe_terms(ev, &a, &d, probe);
    let (h, dh) = response_gradient(&a, &d, &terms, probe, f)?;
    let mag = h.norm();
    Ok((mag, dh.iter().map(|g| (h.conj() * g).re / mag).collect()))
}

/// The road-ride r.m.s. sums several load cases: its gradient by central differences on the
/// unit cube (step 10⁻⁵, one-sided at the bounds; 0 where a neighbour is singular).
fn road_objective_gradient(ev: &Evaluator, u: &[f64]) -> Vec<f64> {
    (0..u.len())
        .map(|j| {
            let (mut up, mut um) = (u.to_vec(), u.to_vec());
            up[j] = (u[j] + 1e-5).min(1.0);
            um[j] = (u[j] - 1e-5).max(0.0);
            let vp = ev
                .evaluate(&ev.space.to_physical(&up))
                .map(|e| e.objective.value);
            let vm = ev
                .evaluate(&ev.space.to_physical(&um))
                .map(|e| e.objective.value);
            match (vp, vm) {
                (Ok(p), Ok(m)) => (p - m) / (up[j] - um[j]),
                _ => 0.0,
            }
        })
        .collect()
}

/// d RMS = (1/RMS) · mean(a · da) with the same Simpson weights as the value, from the
/// gradients of |H| at each quadrature point (`rms` the measure's value and points).
fn rms_gradient(rms: &MeasureValue, point_gradients: &[Vec<f64>], n: usize) -> Vec<f64> {
    let pts = &rms.points;
    let m = pts.len();
    let mut g = vec![0.0; n];
    for (i, (p, gi)) in pts.iter().zip(point_gradients).enumerate() {
        let w = if i == 0 || i == m - 1 {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for j in 0..n {
            g[j] += w * p.1 * gi[j];
        }
    }
    let norm = 3.0 * (m - 1) as f64 * rms.value;
    g.iter().map(|v| v / norm).collect()
}

/// A scalar constraint's gradient: central differences on the unit cube of the decoupled
/// estimate alone (no frequency response is solved).
fn scalar_constraint_gradient(ev: &Evaluator, u: &[f64], index: usize) -> Vec<f64> {
    (0..u.len())
        .map(|j| {
            let (mut up, mut um) = (u.to_vec(), u.to_vec());
            up[j] = (u[j] + 1e-6).min(1.0);
            um[j] = (u[j] - 1e-6).max(0.0);
            let value = |u: &[f64]| {
                ev.scalar_constraint_at(&ev.space.to_physical(u), index)
                    .map(|c| c.normalised)
            };
            match (value(&up), value(&um)) {
                (Some(p), Some(m)) => (p - m) / (up[j] - um[j]),
                _ => 0.0,
            }
        })
        .collect()
}

/// Gradients of everything the SLP linearises at `eval`.
pub fn gradients(ev: &Evaluator, eval: &Evaluation) -> Result<Gradients, SingularAt> {
    let x = &eval.x;
    let a = ev.assemble(x);
    let d = derivatives(ev, x);
    let n = x.len();
    let problem = ev.space.problem;
    let load_cases = ev.space.baseline.load_cases;
    // d(scaled |H|)/du at each point of a measure, including a static normalisation.
    let point_grads = |probe: usize,
                       points: &[(f64, f64)],
                       scale: f64,
                       normalise: bool|
     -> Result<Vec<Vec<f64>>, SingularAt> {
        let terms = probe_terms(ev, &a, &d, probe);
        let (h0, dh0) = if normalise {
            let (h, g) = response_gradient(&a, &d, &terms, probe, 0.0)?;
            (
                h.norm(),
                g.iter()
                    .map(|g| (h.conj() * g).re / h.norm())
                    .collect::<Vec<_>>(),
            )
        } else {
            (1.0, vec![0.0; n])
        };
        // Each point is its own solve: side by side (the SLP chains of the ε-front wait on
        // these), collected in order so the first singular point is the one reported.
        let each: Vec<Result<Vec<f64>, SingularAt>> = points
            .par_iter()
            .map(|&(f, _)| {
                let (h, g) = response_gradient(&a, &d, &terms, probe, f)?;
                let m = h.norm();
                Ok((0..n)
                    .map(|j| {
                        let dm = (h.conj() * g[j]).re / m;
                        scale * (dm * h0 - m * dh0[j]) / (h0 * h0)
                    })
                    .collect())
            })
            .collect();
        each.into_iter().collect()
    };
    let om = &problem.objective.measure;
    let u = ev.space.to_unit(x);
    let mut objective = if om.road.is_some() {
        vec![road_objective_gradient(ev, &u)]
    } else {
        point_grads(0, &eval.objective.points, 1.0, om.normalise_static)?
    };
    if om.kind == MeasureKind::Rms {
        objective = vec![rms_gradient(&eval.objective, &objective, n)];
    }
    let mut constraints = Vec::with_capacity(problem.constraints.len());
    let mut probe = 1;
    for (c, cv) in problem.constraints.iter().zip(&eval.constraints) {
        match &c.kind {
            ConstraintKind::Response {
                factor,
                limit,
                load_case,
                measure,
                ..
            } => {
                let force = load_cases[*load_case].force.abs();
                let scale = force * factor / limit;
                let response = cv.response.as_ref();
                let pts = response.map(|r| r.points.clone()).unwrap_or_default();
                let mut g = point_grads(probe, &pts, scale, false)?;
                if let (MeasureKind::Rms, Some(r)) = (measure, response) {
                    // The points carry |H|·force·factor; the r.m.s. of g's scaled points.
                    let normalised = MeasureValue {
                        value: r.value / limit,
                        at_hz: r.at_hz,
                        points: r.points.iter().map(|&(f, a)| (f, a / limit)).collect(),
                        edge: None,
                    };
                    g = vec![rms_gradient(&normalised, &g, n)];
                }
                probe += 1;
                constraints.push(g);
            }
            _ => {
                let idx = constraints.len();
                constraints.push(vec![scalar_constraint_gradient(ev, &u, idx)]);
            }
        }
    }
    Ok(Gradients {
        objective,
        constraints,
    })
}
