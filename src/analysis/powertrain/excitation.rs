//! Forced response over an rpm range: firing-order torque about the crankshaft and the
//! secondary out-of-balance force, each at its order of crank speed; the force each mount
//! transmits and the motion of named points.
//!
//! Per rpm the complex system (K + iH − ω²M + iωC) q = F is solved once; a mount's
//! transmitted force is its complex stiffness times its deflection, (K_g + iH_g + iωC_g) T q,
//! not a second solve (DESIGN.md, load cases).

use nalgebra::{Complex, DMatrix, DVector, Vector3};

use crate::model::spatial::{SpatialModel, SpatialSystem};

type C64 = Complex<f64>;

/// What drives the powertrain at `order` × crank speed.
#[derive(Clone, Debug, PartialEq)]
pub enum Excitation {
    /// Torque of constant amplitude about `axis` (unit vector): the firing-order gas torque.
    Torque {
        /// Name for tables.
        name: String,
        /// Cycles per crank revolution (2 for a four-stroke four-cylinder).
        order: f64,
        /// Unit vector of the crankshaft axis.
        axis: Vector3<f64>,
        /// Amplitude, force × length.
        amplitude: f64,
    },
    /// Force `coefficient` · Ω² (Ω the crank speed, rad/s) along `direction` at `point`: the
    /// secondary shaking force of an in-line engine, 4 m r² Ω² / l for four cylinders.
    Force {
        /// Name for tables.
        name: String,
        /// Cycles per crank revolution.
        order: f64,
        /// Unit vector of the force.
        direction: Vector3<f64>,
        /// Where it acts (global).
        point: Vector3<f64>,
        /// Amplitude per Ω², force·s².
        coefficient: f64,
    },
}

impl Excitation {
    /// The name.
    pub fn name(&self) -> &str {
        match self {
            Excitation::Torque { name, .. } | Excitation::Force { name, .. } => name,
        }
    }

    /// Its order.
    pub fn order(&self) -> f64 {
        match self {
            Excitation::Torque { order, .. } | Excitation::Force { order, .. } => *order,
        }
    }

    /// Load vector on body 0's DOFs at crank speed `crank_rad_s`.
    pub fn load(&self, system: &SpatialSystem, crank_rad_s: f64) -> DVector<f64> {
        let mut f = DVector::zeros(system.size());
        match self {
            Excitation::Torque {
                axis, amplitude, ..
            } => {
                for i in 0..3 {
                    f[3 + i] = amplitude * axis[i];
                }
            }
            Excitation::Force {
                direction,
                point,
                coefficient,
                ..
            } => {
                let force = direction * (coefficient * crank_rad_s * crank_rad_s);
                let t = system.point_on(0, point);
                f += t.transpose() * DVector::from_column_slice(force.as_slice());
            }
        }
        f
    }
}

/// Complex amplitudes of a point's displacement, global axes.
pub type PointMotion = [C64; 3];

/// The response at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct RpmPoint {
    /// Engine speed, rev/min.
    pub rpm: f64,
    /// Excitation frequency, Hz (order × rpm / 60).
    pub frequency_hz: f64,
    /// Force each mount transmits to its foundation, global axes, complex amplitude.
    pub mount_forces: Vec<[C64; 3]>,
    /// Displacement of each requested point, global axes.
    pub point_motion: Vec<PointMotion>,
}

/// The response to one excitation over the rpm values.
#[derive(Clone, Debug, PartialEq)]
pub struct ForcedResponse {
    /// The excitation's name.
    pub excitation: String,
    /// One entry per rpm.
    pub points: Vec<RpmPoint>,
}

fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|v| C64::new(v, 0.0))
}

fn three(v: &DVector<C64>) -> [C64; 3] {
    [v[0], v[1], v[2]]
}

/// Sweep `excitation` over `rpm`; `points` are (body 0) points whose motion is reported.
/// `None` when the dynamic stiffness is singular at some speed (an undamped resonance hit
/// exactly).
pub fn response_sweep(
    system: &SpatialSystem,
    model: &SpatialModel,
    excitation: &Excitation,
    rpm: &[f64],
    points: &[Vector3<f64>],
) -> Option<ForcedResponse> {
    let (k, h, c, m) = (
        complex(&model.stiffness),
        complex(&model.hysteretic),
        complex(&model.damping),
        complex(&model.mass),
    );
    let i = C64::new(0.0, 1.0);
    let maps: Vec<DMatrix<C64>> = system
        .mounts
        .iter()
        .map(|mt| complex(&system.mount_deflection_map(mt)))
        .collect();
    let point_maps: Vec<DMatrix<C64>> = points
        .iter()
        .map(|p| complex(&system.point_on(0, p)))
        .collect();
    let mut out = Vec::with_capacity(rpm.len());
    for &n in rpm {
        let crank = n / 60.0 * 2.0 * std::f64::consts::PI;
        let omega = excitation.order() * crank;
        let z = &k + &h * i - &m * C64::new(omega * omega, 0.0) + &c * C64::new(0.0, omega);
        let f = complex(&DMatrix::from_column_slice(
            system.size(),
            1,
            excitation.load(system, crank).as_slice(),
        ));
        let q = z.lu().solve(&f)?;
        let q = DVector::from_column_slice(q.as_slice());
        let mount_forces = system
            .mounts
            .iter()
            .zip(&maps)
            .map(|(mt, t)| {
                let zg = complex(&DMatrix::from_column_slice(3, 3, mt.stiffness().as_slice()))
                    + complex(&DMatrix::from_column_slice(
                        3,
                        3,
                        mt.hysteretic().as_slice(),
                    )) * i
                    + complex(&DMatrix::from_column_slice(
                        3,
                        3,
                        mt.damping_matrix().as_slice(),
                    )) * C64::new(0.0, omega);
                three(&(zg * (t * &q)))
            })
            .collect();
        let point_motion = point_maps.iter().map(|t| three(&(t * &q))).collect();
        out.push(RpmPoint {
            rpm: n,
            frequency_hz: omega / (2.0 * std::f64::consts::PI),
            mount_forces,
            point_motion,
        });
    }
    Some(ForcedResponse {
        excitation: excitation.name().to_string(),
        points: out,
    })
}

/// |v| of a complex 3-vector: √(Σ |v_i|²).
pub fn magnitude(v: &[C64; 3]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}
