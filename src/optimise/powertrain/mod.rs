//! Powertrain mount layout as a [`SmoothProblem`] (issue 13 item 5): variables are mount rates
//! (log scale) and position coordinates (linear) with symmetry links; the objective is to
//! maximise the least KED of the named modes in a frame (the TRA frame for decoupling about the
//! torque-roll axis); constraints keep the mode each direction dominates inside its band, every
//! mode below a ceiling (Engles' 0.7 × idle) and the static sag under the weight within a limit.
//!
//! Gradients are analytic: for mass-normalised φ and constant M,
//! dλ_i = φ_iᵀ ∂K φ_i and dφ_i = Σ_{k≠i} φ_k (φ_kᵀ ∂K φ_i)/(λ_i − λ_k) (the modal expansion is
//! exact: all six modes are at hand); the KED share ψ_d (M′ψ)_d is differentiated through
//! ψ = Gᵀφ; the sag through dq = −K⁻¹ ∂K q. `tests/powertrain_optimise.rs` checks each against
//! a central difference.
//!
//! A mode is "the mode direction d dominates" by largest KED in d; where two modes trade that
//! role the objective has a kink, which the SLP's trust region handles as it does the FRF
//! problem's moving peaks.
//!
//! Neighbours: uses `analysis::powertrain`, `model::spatial`, `linalg`, `optimise::smooth`,
//! `optimise::sqp`; used by `study::powertrain` and `commands::powertrain`.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::kkt::{kkt, Kkt};
use super::multistart::{decorrelated_latin_hypercube, multistart, StartKind};
pub mod limits;
pub mod sensitivity;
pub mod transmitted;

use super::smooth::{Linearisation, SmoothProblem};
use super::solver::Solver;
use super::OptimiseError;
use crate::linalg::generalised_symmetric_eigen;
use crate::model::spatial::{Direction, SpatialSystem};
pub use limits::{LayoutLimits, LimitInfo, Quantity};
pub use sensitivity::Sensitivities;
pub use transmitted::{ForcePeak, TransmittedForceLimit};

/// What a layout variable sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    /// The principal rate along axis 0, 1, 2 (u, v, w) of every linked mount; log scale.
    Rate(usize),
    /// Global coordinate 0, 1, 2 (x, y, z) of every linked mount's position; linear.
    Position(usize),
}

/// One variable with its symmetry links.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutVariable {
    /// Name for tables.
    pub name: String,
    /// What it sets.
    pub knob: Knob,
    /// (mount index, sign): a position link of sign −1 mirrors (y of the right-hand mount).
    pub mounts: Vec<(usize, f64)>,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
}

impl LayoutVariable {
    pub(crate) fn value(&self, u: f64) -> f64 {
        match self.knob {
            Knob::Rate(_) => self.low * (self.high / self.low).powf(u),
            Knob::Position(_) => self.low + (self.high - self.low) * u,
        }
    }

    fn unit(&self, v: f64) -> f64 {
        let u = match self.knob {
            Knob::Rate(_) => (v / self.low).ln() / (self.high / self.low).ln(),
            Knob::Position(_) => (v - self.low) / (self.high - self.low),
        };
        u.clamp(0.0, 1.0)
    }

    /// The variable's value in `system` (its first linked mount).
    pub fn read(&self, system: &SpatialSystem) -> f64 {
        let (m, sign) = self.mounts[0];
        match self.knob {
            Knob::Rate(a) => system.mounts[m].rates[a],
            Knob::Position(c) => sign * system.mounts[m].position[c],
        }
    }

    fn write(&self, system: &mut SpatialSystem, v: f64) {
        for &(m, sign) in &self.mounts {
            match self.knob {
                Knob::Rate(a) => system.mounts[m].rates[a] = v,
                Knob::Position(c) => system.mounts[m].position[c] = sign * v,
            }
        }
    }
}

/// A band for the mode a direction dominates.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeBand {
    /// The dominant direction.
    pub direction: Direction,
    /// Lower edge, Hz.
    pub low_hz: f64,
    /// Upper edge, Hz.
    pub high_hz: f64,
}

/// The layout problem.
#[derive(Clone, Debug)]
pub struct LayoutProblem {
    /// The as-built system (body 0 on mounts to ground).
    pub base: SpatialSystem,
    /// Variables.
    pub variables: Vec<LayoutVariable>,
    /// Axes (columns) in which the KED is read: the TRA frame or the identity.
    pub frame: Matrix3<f64>,
    /// Directions whose modes' KED the objective raises (the least of them).
    pub targets: Vec<Direction>,
    /// Frequency bands.
    pub bands: Vec<ModeBand>,
    /// Every mode below this, Hz (Engles' 0.7 × idle firing frequency).
    pub ceiling_hz: Option<f64>,
    /// Weight at the c.g. (force vector) and the largest sag |δz| allowed.
    pub sag: Option<(Vector3<f64>, f64)>,
    /// Separation, wheel-hop clearance and mount limits.
    pub limits: LayoutLimits,
}

/// One evaluated layout.
#[derive(Clone, Debug)]
pub struct LayoutDesign {
    /// Unit-cube point.
    pub u: Vec<f64>,
    /// The system it describes.
    pub system: SpatialSystem,
    /// ω², ascending.
    pub eigenvalues: Vec<f64>,
    /// Mass-normalised shapes, one per column.
    pub shapes: DMatrix<f64>,
    /// KED per mode in the problem's frame.
    pub ked: Vec<[f64; 6]>,
    /// Static deflection under the weight (zero without a sag constraint).
    pub deflection: DVector<f64>,
    /// Static deflection under each of the limits' static loads (none without a mount limit).
    pub statics: Vec<DVector<f64>>,
    /// Peaks of the transmitted force over the limit's rpm range (none without that limit).
    pub force_peaks: Vec<ForcePeak>,
}

impl LayoutDesign {
    /// Frequencies, Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues.iter().map(|l| hz(*l)).collect()
    }

    /// The mode direction `d` dominates most (largest KED in d).
    pub fn mode_of(&self, d: Direction) -> usize {
        let i = d.index();
        (0..self.ked.len()).fold(0, |b, k| {
            if self.ked[k][i] > self.ked[b][i] {
                k
            } else {
                b
            }
        })
    }
}

fn hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

pub(crate) fn frame_matrix(frame: &Matrix3<f64>) -> DMatrix<f64> {
    let e = DMatrix::from_column_slice(3, 3, frame.as_slice());
    let mut g = DMatrix::zeros(6, 6);
    g.view_mut((0, 0), (3, 3)).copy_from(&e);
    g.view_mut((3, 3), (3, 3)).copy_from(&e);
    g
}

impl LayoutProblem {
    /// The unit-cube point of the as-built layout.
    pub fn as_built(&self) -> Vec<f64> {
        self.variables
            .iter()
            .map(|v| v.unit(v.read(&self.base)))
            .collect()
    }

    /// The system at `u`.
    pub fn system_at(&self, u: &[f64]) -> SpatialSystem {
        let mut s = self.base.clone();
        for (v, &x) in self.variables.iter().zip(u) {
            v.write(&mut s, v.value(x));
        }
        s
    }
}

impl LayoutProblem {
    /// The design record of `system`, which sits at `u` (the as-built layout is evaluated
    /// from the base itself, so its values are not round-tripped through the log scale).
    pub fn evaluate_system(
        &self,
        system: SpatialSystem,
        u: &[f64],
    ) -> Result<LayoutDesign, OptimiseError> {
        let model = system.assemble();
        let fail = |w: &str| OptimiseError::Solver(format!("powertrain layout: {w}"));
        let eig = generalised_symmetric_eigen(&model.stiffness, &model.mass)
            .ok_or_else(|| fail("the mass matrix is not positive definite"))?;
        let g = frame_matrix(&self.frame);
        let mass_f = g.transpose() * &model.mass * &g;
        let ked = (0..6)
            .map(|k| {
                let psi = g.transpose() * eig.vectors.column(k);
                let m_psi = &mass_f * &psi;
                let mut e = [0.0; 6];
                for i in 0..6 {
                    e[i] = psi[i] * m_psi[i];
                }
                e
            })
            .collect();
        let mount_limits =
            self.limits.mount_load.is_some() || self.limits.mount_deflection.is_some();
        let chol = if self.sag.is_some() || mount_limits {
            Some(
                model
                    .stiffness
                    .clone()
                    .cholesky()
                    .ok_or_else(|| fail("a mount set leaves a rigid-body mode free"))?,
            )
        } else {
            None
        };
        let deflection = match (&self.sag, &chol) {
            (Some((w, _)), Some(c)) => {
                c.solve(&DVector::from_vec(vec![w.x, w.y, w.z, 0.0, 0.0, 0.0]))
            }
            _ => DVector::zeros(6),
        };
        let statics = match (mount_limits, &chol) {
            (true, Some(c)) => self
                .limits
                .static_loads
                .iter()
                .map(|(_, l)| c.solve(&DVector::from_column_slice(l)))
                .collect(),
            _ => Vec::new(),
        };
        let force_peaks = match &self.limits.transmitted_force {
            Some(t) => t
                .peaks(&system, &model)
                .ok_or_else(|| fail("the dynamic stiffness is singular at some speed"))?,
            None => Vec::new(),
        };
        Ok(LayoutDesign {
            force_peaks,
            u: u.to_vec(),
            system,
            eigenvalues: eig.values.iter().copied().collect(),
            shapes: eig.vectors,
            ked,
            deflection,
            statics,
        })
    }
}

impl SmoothProblem for LayoutProblem {
    type Design = LayoutDesign;

    fn dimension(&self) -> usize {
        self.variables.len()
    }

    fn evaluate_unit(&self, u: &[f64]) -> Result<LayoutDesign, OptimiseError> {
        self.evaluate_system(self.system_at(u), u)
    }

    fn position(&self, d: &LayoutDesign) -> Vec<f64> {
        d.u.clone()
    }

    fn objective(&self, d: &LayoutDesign) -> f64 {
        self.targets
            .iter()
            .map(|&t| -d.ked[d.mode_of(t)][t.index()])
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn constraints(&self, d: &LayoutDesign) -> Vec<f64> {
        self.limit_points(d, None)
            .iter()
            .map(|c| c.iter().map(|p| p.g).fold(f64::NEG_INFINITY, f64::max))
            .collect()
    }

    fn linearise(&self, d: &LayoutDesign) -> Result<Linearisation, OptimiseError> {
        let sens = Sensitivities::new(self, d);
        let objective = self
            .targets
            .iter()
            .map(|&t| {
                let k = d.mode_of(t);
                (
                    -d.ked[k][t.index()],
                    sens.ked[k][t.index()].iter().map(|g| -g).collect(),
                )
            })
            .collect();
        let constraints = self
            .limit_points(d, Some(&sens))
            .into_iter()
            .map(|c| c.into_iter().map(|p| (p.g, p.grad)).collect())
            .collect();
        Ok(Linearisation {
            objective,
            constraints,
        })
    }
}

/// Every start's result and the best.
#[derive(Clone, Debug)]
pub struct LayoutOutcome {
    /// The as-built design.
    pub as_built: LayoutDesign,
    /// Best design any start reached (feasible first, then lowest objective) — never worse than
    /// the as-built design, which is start 0.
    pub best: LayoutDesign,
    /// Per start: (objective, violation, termination text, evaluations).
    pub starts: Vec<(f64, f64, String, usize)>,
    /// Starts that ended feasible within [`super::multistart::BASIN_TOLERANCE`] of the best objective.
    pub in_best_basin: usize,
    /// Why the best start's solver stopped.
    pub termination: String,
    /// Multipliers, bound states and KKT residual at the best design (clarabel's duals of
    /// the SLP's subproblem there, [`kkt`]); `None` when clarabel returned no solution.
    pub kkt: Option<Kkt>,
}

/// Seed of the layout's space-filling starts (the study has no seed key for them), so a
/// study always draws the same starts.
pub const LAYOUT_SEED: u64 = 1968;

/// Deterministic starts: the as-built point, then `count − 1` points of the shared
/// decorrelated Latin hypercube ([`decorrelated_latin_hypercube`], with the as-built point
/// counted in its correlations).
pub fn starts(problem: &LayoutProblem, count: usize) -> Vec<Vec<f64>> {
    starts_after(problem.as_built(), count)
}

/// [`starts`] from the as-built point `as_built` (unit cube).
pub fn starts_after(as_built: Vec<f64>, count: usize) -> Vec<Vec<f64>> {
    let n = as_built.len();
    let mut out = vec![as_built];
    let filling = decorrelated_latin_hypercube(&out, n, count.saturating_sub(1), LAYOUT_SEED);
    out.extend(filling);
    out
}

/// The solver from every start ([`starts`]: as built, then Latin-hypercube points) through the shared
/// multi-start ([`multistart`]: rayon, each result at its own index); the best design any start
/// reached, never worse than the as-built one.
pub fn optimise_layout<S: Solver<LayoutProblem> + Sync>(
    problem: &LayoutProblem,
    count: usize,
    solver: &S,
) -> Result<LayoutOutcome, OptimiseError> {
    let as_built = problem.evaluate_system(problem.base.clone(), &problem.as_built())?;
    let points = starts(problem, count.max(1))
        .into_iter()
        .enumerate()
        .map(|(k, u)| {
            let kind = if k == 0 {
                StartKind::AsBuilt
            } else {
                StartKind::SpaceFilling(k - 1)
            };
            (kind, u)
        })
        .collect();
    let ms = multistart(problem, solver, points)?;
    let starts = ms
        .runs
        .iter()
        .map(|r| match &r.outcome {
            Ok(o) => (
                problem.objective(&o.best),
                problem.violation(&o.best),
                o.termination.to_string(),
                o.evaluations,
            ),
            Err(e) => (f64::NAN, f64::NAN, format!("failed: {e}"), 0),
        })
        .collect();
    let mut best = ms.best_outcome.best;
    // Start 0 is the as-built layout evaluated through the unit cube; the record evaluated
    // from the base itself stands when no start improved on it.
    let improved = match (problem.feasible(&best), problem.feasible(&as_built)) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => problem.objective(&best) < problem.objective(&as_built),
        (false, false) => problem.violation(&best) < problem.violation(&as_built),
    };
    if !improved {
        best = as_built.clone();
    }
    let kkt = kkt(problem, &best)?;
    Ok(LayoutOutcome {
        kkt,
        as_built,
        best,
        starts,
        in_best_basin: ms.in_best_basin,
        termination: ms.best_outcome.termination.to_string(),
    })
}
