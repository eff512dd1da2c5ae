//! The analyses of a powertrain study, gathered into one typed result.

use nalgebra::Vector3;

use crate::analysis::powertrain::axes::{angle_between_deg, line_distance};
use crate::analysis::powertrain::{
    elastic_axes, ked_in_frame, powertrain_modes, response_sweep, static_loads, torque_roll_axis,
    ElasticAxes, ForcedResponse, PowertrainMode, StaticCase, TorqueRollAxis,
};
use crate::linalg::generalised_symmetric_eigen;
use crate::model::spatial::{Direction, SpatialModel, SpatialSystem};
use crate::optimise::powertrain::{optimise_layout, LayoutOutcome};
use crate::optimise::powertrain_robust::{optimise_robust_layout, RobustLayoutOutcome};
use crate::optimise::sqp::QuasiNewtonSlp;
use crate::study::powertrain::{Band, PowertrainStudy};

use super::JobError;

/// One mode against the placement rules.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacementRow {
    /// 1-based mode number.
    pub mode: usize,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Dominant direction (c.g. KED).
    pub dominant: Direction,
    /// The band the study gives for that direction, if any.
    pub band: Option<Band>,
    /// KED share of the dominant direction.
    pub ked_dominant: f64,
    /// Below idle_factor × idle firing frequency (Engles).
    pub below_idle_rule: bool,
    /// Below pickford_factor × idle firing frequency (Pickford).
    pub below_pickford: bool,
    /// |f − f_hop|, Hz, when the study gives a wheel-hop frequency.
    pub wheel_hop_separation_hz: Option<f64>,
}

impl PlacementRow {
    /// Inside its band (true when there is none).
    pub fn in_band(&self) -> bool {
        self.band
            .as_ref()
            .is_none_or(|b| self.frequency_hz >= b.low_hz && self.frequency_hz <= b.high_hz)
    }

    /// Meets its KED target (true when there is none).
    pub fn meets_ked(&self) -> bool {
        self.band
            .as_ref()
            .and_then(|b| b.min_ked)
            .is_none_or(|k| self.ked_dominant >= k)
    }
}

/// Everything the job computes.
#[derive(Clone, Debug)]
pub struct PowertrainRun {
    /// Assembled matrices.
    pub model: SpatialModel,
    /// Modes, ascending, with the c.g. KED.
    pub modes: Vec<PowertrainMode>,
    /// KED of each mode in the TRA frame.
    pub ked_tra: Vec<[f64; 6]>,
    /// The torque-roll axis.
    pub tra: TorqueRollAxis,
    /// Elastic centre and axes.
    pub elastic: ElasticAxes,
    /// Index of the elastic axis nearest the TRA in direction, the angle (deg) and the
    /// distance between the two lines.
    pub tra_to_elastic: (usize, f64, f64),
    /// Static load cases: weight, drive torque, both.
    pub statics: Vec<StaticCase>,
    /// Forced responses, one per excitation.
    pub responses: Vec<ForcedResponse>,
    /// The modes against the placement rules.
    pub placement: Vec<PlacementRow>,
    /// The z–pitch frequencies of the model restricted to the pitch plane, Hz.
    pub pitch_plane_hz: Vec<f64>,
    /// The layout optimisation, when the study has `[layout]`.
    pub layout: Option<LayoutOutcome>,
    /// Angle (deg) between the TRA and the nearest elastic axis, as built and at the optimum.
    pub layout_axis_angles: Option<(f64, f64)>,
    /// The robust layout, when the study has `[robust]`.
    pub robust: Option<RobustLayoutOutcome>,
}

/// Angle between the TRA and the elastic axis nearest it.
fn nearest_axis_angle(system: &SpatialSystem, tra: &TorqueRollAxis) -> Option<f64> {
    let e = elastic_axes(system, &system.assemble())?;
    Some(
        e.axes
            .iter()
            .map(|a| angle_between_deg(&a.direction, &tra.direction))
            .fold(90.0, f64::min),
    )
}

/// The solver of the layout optimisation: the SLP with a quasi-Newton curvature term, since
/// the least KED has its optimum inside the box (a smooth maximum near 100 %) where the pure
/// LP's steps only reach it slowly; 10⁻⁵ of the unit cube, 100 iterations per start.
pub const LAYOUT_SLP: QuasiNewtonSlp = QuasiNewtonSlp {
    tolerance: 1e-5,
    max_iterations: 100,
};

fn failed(what: &str) -> JobError {
    JobError::Analysis(format!("powertrain: {what}"))
}

/// Run every analysis of the study.
pub fn run(study: &PowertrainStudy) -> Result<PowertrainRun, JobError> {
    let system = &study.system;
    let model = system.assemble();
    let modes = powertrain_modes(&model)
        .ok_or_else(|| failed("the mass matrix is not positive definite"))?;
    let tra = torque_roll_axis(system, &study.crankshaft_axis)
        .ok_or_else(|| failed("the inertia tensor cannot be inverted"))?;
    let ked_tra = modes
        .iter()
        .map(|m| ked_in_frame(&model, m, &tra.frame))
        .collect();
    let elastic =
        elastic_axes(system, &model).ok_or_else(|| failed("the stiffness matrix is singular"))?;
    let tra_to_elastic = (0..3)
        .map(|k| {
            let a = &elastic.axes[k];
            (
                k,
                angle_between_deg(&a.direction, &tra.direction),
                line_distance(&a.point, &a.direction, &tra.point, &tra.direction),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0, 0.0));
    let statics = statics(study, &model)?;
    let points: Vec<Vector3<f64>> = study.points.iter().map(|p| p.1).collect();
    let responses = study
        .excitations
        .iter()
        .map(|e| {
            response_sweep(system, &model, e, &study.rpm, &points).ok_or_else(|| {
                failed(&format!(
                    "{}: the dynamic stiffness is singular at some speed; add damping",
                    e.name()
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let placement = placement(study, &modes);
    let (m2, k2) = model.restricted(&[Direction::Z, Direction::Pitch]);
    let pitch_plane_hz = generalised_symmetric_eigen(&k2, &m2)
        .map(|e| {
            e.values
                .iter()
                .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
                .collect()
        })
        .unwrap_or_default();
    let layout = match &study.layout {
        Some(l) => Some(
            optimise_layout(&l.problem, l.starts, &LAYOUT_SLP)
                .map_err(|e| failed(&e.to_string()))?,
        ),
        None => None,
    };
    let robust = match (&study.layout, &study.robust, &layout) {
        (Some(l), Some(r), Some(o)) => Some(
            optimise_robust_layout(
                &l.problem,
                r.mounts.clone(),
                r.parameters.clone(),
                r.formulation.clone(),
                l.starts,
                &LAYOUT_SLP,
                &o.best.u,
                r.check_seed,
            )
            .map_err(|e| failed(&e.to_string()))?,
        ),
        _ => None,
    };
    let layout_axis_angles = layout.as_ref().and_then(|o| {
        Some((
            nearest_axis_angle(&o.as_built.system, &tra)?,
            nearest_axis_angle(&o.best.system, &tra)?,
        ))
    });
    Ok(PowertrainRun {
        robust,
        layout,
        layout_axis_angles,
        model,
        modes,
        ked_tra,
        tra,
        elastic,
        tra_to_elastic,
        statics,
        responses,
        placement,
        pitch_plane_hz,
    })
}

fn statics(study: &PowertrainStudy, model: &SpatialModel) -> Result<Vec<StaticCase>, JobError> {
    let system = &study.system;
    let weight = Vector3::new(
        0.0,
        0.0,
        -system.bodies[0].mass * study.units.standard_gravity(),
    );
    let mut cases = vec![("weight", weight, Vector3::zeros())];
    if let Some(d) = &study.drive {
        let torque = study.crankshaft_axis * d.reaction();
        cases.push(("drive_torque", Vector3::zeros(), torque));
        cases.push(("weight_and_drive_torque", weight, torque));
    }
    cases
        .into_iter()
        .map(|(name, f, m)| {
            static_loads(system, model, name, f, m)
                .ok_or_else(|| failed("the stiffness matrix is singular"))
        })
        .collect()
}

fn placement(study: &PowertrainStudy, modes: &[PowertrainMode]) -> Vec<PlacementRow> {
    let idle = study.idle_firing_hz();
    let p = &study.placement;
    modes
        .iter()
        .enumerate()
        .map(|(k, m)| PlacementRow {
            mode: k + 1,
            frequency_hz: m.frequency_hz,
            dominant: m.dominant,
            band: p.bands.iter().find(|b| b.mode == m.dominant).cloned(),
            ked_dominant: m.ked[m.dominant.index()],
            below_idle_rule: m.frequency_hz < p.idle_factor * idle,
            below_pickford: m.frequency_hz < p.pickford_factor * idle,
            wheel_hop_separation_hz: p
                .wheel_hop
                .as_ref()
                .map(|(f, _)| (m.frequency_hz - f).abs()),
        })
        .collect()
}
