//! Assembly of a [`Network`] into named DOFs and the matrices M, K, H and C(ω).
//!
//! Neighbours: uses `model::network`; used by `model::check`, `model::probe`.

use nalgebra::{DMatrix, DVector};

use nalgebra::Complex;

use super::network::{
    Attachment, Body, BodyKind, DampingCase, FlexibleBody, Network, RateSchedule,
};

/// Which motion a DOF is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofKind {
    /// Vertical displacement z at the body's c.g.
    Bounce,
    /// Pitch rotation θ about the body's c.g.
    Pitch,
    /// Modal coordinate q_k of a flexible body's k-th bending mode (1-based).
    Bending(usize),
    /// Vertical displacement w of a beam node (0-based node index).
    NodeBounce(usize),
    /// Rotation w' of a beam node (0-based node index).
    NodeRotation(usize),
}

/// One generalised coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Dof {
    /// `<body>_z`, `<body>_pitch`, `<body>_bend_<k>`, `<body>_node<i>_z`, `<body>_node<i>_rot`.
    pub name: String,
    /// Index of the body it belongs to.
    pub body: usize,
    /// Bounce or pitch.
    pub kind: DofKind,
}

/// The assembled linear model: M ẍ + C(ω) ẋ + (K + iH) x = F.
#[derive(Clone, Debug)]
pub struct Model {
    /// Generalised coordinates, in matrix order.
    pub dofs: Vec<Dof>,
    /// Mass matrix M.
    pub mass: DMatrix<f64>,
    /// Stiffness matrix K.
    pub stiffness: DMatrix<f64>,
    /// Hysteretic matrix H = Σ δ k b bᵀ (the imaginary part of the dynamic stiffness).
    pub hysteretic: DMatrix<f64>,
    /// Per connector, the vector b with deflection = bᵀ x.
    pub incidence: Vec<DVector<f64>>,
    first_dof: Vec<usize>,
}

/// The damping matrix of one case, piecewise constant in frequency.
#[derive(Clone, Debug)]
pub struct CaseDamping {
    /// Switching frequencies, ascending, distinct.
    edges: Vec<f64>,
    /// `matrices[r]` holds for edges[r−1] ≤ f < edges[r].
    matrices: Vec<DMatrix<f64>>,
    /// Dampers on end bushes (Maxwell elements, A.5), left out of `matrices`: their complex
    /// stiffness is not iω times a constant, so they enter Z per frequency.
    series: Vec<SeriesDamper>,
}

/// A damper in series with its end bushes between two attachment points: it adds
/// k*(ω)·b bᵀ to the dynamic stiffness, k* = iωc·k_b/(k_b + iωc).
#[derive(Clone, Debug)]
pub struct SeriesDamper {
    /// Index of the connector it belongs to.
    pub connector: usize,
    /// Its rate c (possibly switching with frequency) and bush stiffness k_b.
    pub rate: RateSchedule,
}

impl CaseDamping {
    /// The viscous matrix C at frequency `f_hz`.
    pub fn at(&self, f_hz: f64) -> &DMatrix<f64> {
        let regime = self.edges.iter().take_while(|&&e| e <= f_hz).count();
        &self.matrices[regime]
    }

    /// Switching frequencies where C jumps (|H| may be discontinuous there).
    pub fn switching_frequencies(&self) -> &[f64] {
        &self.edges
    }

    /// C at `f_hz` with every damper on end bushes taken as rigid-ended (k_b → ∞): the
    /// viscous matrix a quadratic eigenproblem can hold. A Maxwell element needs an internal
    /// state the 2n state-space form does not have; the damped modes use this and say so.
    pub fn rigid_ended_at(&self, model: &Model, f_hz: f64) -> DMatrix<f64> {
        let mut c = self.at(f_hz).clone();
        for d in &self.series {
            let b = &model.incidence[d.connector];
            c += (b * b.transpose()) * d.rate.at(f_hz);
        }
        c
    }

    /// The dampers on end bushes, which [`CaseDamping::at`] leaves out.
    pub fn series_dampers(&self) -> &[SeriesDamper] {
        &self.series
    }
}

/// The named DOFs body number `index` contributes, in matrix order.
fn body_dofs(index: usize, body: &Body) -> Vec<Dof> {
    let dof = |name: String, kind| Dof {
        name,
        body: index,
        kind,
    };
    let n = &body.name;
    match &body.kind {
        BodyKind::Point { .. } => vec![dof(format!("{n}_z"), DofKind::Bounce)],
        BodyKind::Rigid { .. } => vec![
            dof(format!("{n}_z"), DofKind::Bounce),
            dof(format!("{n}_pitch"), DofKind::Pitch),
        ],
        BodyKind::Flexible(FlexibleBody::Modal(m)) => {
            let mut v = vec![
                dof(format!("{n}_z"), DofKind::Bounce),
                dof(format!("{n}_pitch"), DofKind::Pitch),
            ];
            v.extend(
                (1..=m.modes.len()).map(|k| dof(format!("{n}_bend_{k}"), DofKind::Bending(k))),
            );
            v
        }
        BodyKind::Flexible(FlexibleBody::Beam(b)) => (0..b.nodes())
            .flat_map(|i| {
                [
                    dof(format!("{n}_node{i}_z"), DofKind::NodeBounce(i)),
                    dof(format!("{n}_node{i}_rot"), DofKind::NodeRotation(i)),
                ]
            })
            .collect(),
    }
}

impl Model {
    /// Assemble M, K, H and the connector incidence vectors.
    pub fn assemble(network: &Network) -> Model {
        let mut dofs = Vec::new();
        let mut first_dof = Vec::with_capacity(network.bodies.len());
        for (i, body) in network.bodies.iter().enumerate() {
            first_dof.push(dofs.len());
            dofs.extend(body_dofs(i, body));
        }
        let n = dofs.len();
        let mut mass = DMatrix::zeros(n, n);
        let mut stiffness = DMatrix::zeros(n, n);
        for (i, body) in network.bodies.iter().enumerate() {
            let j = first_dof[i];
            match &body.kind {
                BodyKind::Rigid { mass: m, inertia } => {
                    mass[(j, j)] = *m;
                    mass[(j + 1, j + 1)] = *inertia;
                }
                BodyKind::Point { mass: m } => mass[(j, j)] = *m,
                BodyKind::Flexible(f) => {
                    let (m, k) = match f {
                        FlexibleBody::Beam(b) => b.matrices(),
                        FlexibleBody::Modal(b) => b.matrices(),
                    };
                    let d = m.nrows();
                    mass.view_mut((j, j), (d, d)).copy_from(&m);
                    stiffness.view_mut((j, j), (d, d)).copy_from(&k);
                }
            }
        }
        let mut model = Model {
            dofs,
            mass,
            stiffness,
            hysteretic: DMatrix::zeros(n, n),
            incidence: Vec::with_capacity(network.connectors.len()),
            first_dof,
        };
        for c in &network.connectors {
            let b = model.point_vector(network, c.a) - model.point_vector(network, c.b);
            let outer = &b * b.transpose();
            model.stiffness += &outer * c.stiffness;
            model.hysteretic += &outer * (c.stiffness * c.loss_factor);
            model.incidence.push(b);
        }
        model
    }

    /// Number of DOFs.
    pub fn size(&self) -> usize {
        self.dofs.len()
    }

    /// Index of the DOF with this name.
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// Index of the first DOF (bounce) of body `body`.
    pub fn first_dof_of(&self, body: usize) -> usize {
        self.first_dof[body]
    }

    /// The vector v with vertical displacement of the attachment point = vᵀ x: z + x·θ on a
    /// rigid body, z + (x − x_g)·θ + Σ φ_k(x) q_k on a modal body, the Hermite interpolation
    /// of the element containing x on a beam.
    pub fn point_vector(&self, network: &Network, at: Attachment) -> DVector<f64> {
        let mut v = DVector::zeros(self.size());
        if let Attachment::Body { body, x } = at {
            let j = self.first_dof[body];
            match &network.bodies[body].kind {
                BodyKind::Point { .. } => v[j] = 1.0,
                BodyKind::Rigid { .. } => {
                    v[j] = 1.0;
                    v[j + 1] = x;
                }
                BodyKind::Flexible(FlexibleBody::Modal(m)) => {
                    for (i, c) in m.displacement_row(x).into_iter().enumerate() {
                        v[j + i] = c;
                    }
                }
                BodyKind::Flexible(FlexibleBody::Beam(b)) => {
                    for (i, c) in b.displacement_row(x).unwrap_or_default() {
                        v[j + i] = c;
                    }
                }
            }
        }
        v
    }

    /// The vector v with the pitch of body `body` = vᵀ x: the rigid pitch θ of a rigid or
    /// modal body (bending excluded), the section rotation w' at station 0 of a beam.
    pub fn pitch_vector(&self, network: &Network, body: usize) -> DVector<f64> {
        let mut v = DVector::zeros(self.size());
        let j = self.first_dof[body];
        match &network.bodies[body].kind {
            BodyKind::Flexible(FlexibleBody::Beam(b)) => {
                for (i, c) in b.rotation_row(0.0).unwrap_or_default() {
                    v[j + i] = c;
                }
            }
            _ => v[j + 1] = 1.0,
        }
        v
    }

    /// The piecewise-constant damping matrix of a case: one matrix per band between the
    /// switching frequencies of its rate schedules.
    pub fn case_damping(&self, case: &DampingCase) -> CaseDamping {
        let mut edges: Vec<f64> = case
            .rates
            .iter()
            .filter_map(|r| r.below.map(|l| l.frequency_hz))
            .collect();
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let n = self.size();
        let matrices = (0..=edges.len())
            .map(|regime| {
                // Any frequency inside the band gives the band's rates; its lower edge is one.
                let f = if regime == 0 { 0.0 } else { edges[regime - 1] };
                let mut c = DMatrix::zeros(n, n);
                for (b, rate) in self.incidence.iter().zip(&case.rates) {
                    let v = rate.at(f);
                    if v != 0.0 && rate.series_stiffness.is_none() {
                        c += (b * b.transpose()) * v;
                    }
                }
                c
            })
            .collect();
        let series = case
            .rates
            .iter()
            .enumerate()
            .filter(|(_, r)| r.series_stiffness.is_some())
            .map(|(connector, &rate)| SeriesDamper { connector, rate })
            .collect();
        CaseDamping {
            edges,
            matrices,
            series,
        }
    }

    /// Z(ω) = K − ω²M + iωC(ω) + iH + Σ k*_j(ω) b_j b_jᵀ over the series dampers: the one
    /// definition of the dynamic stiffness that the point solvers and the gradients share.
    pub fn dynamic_stiffness(&self, damping: &CaseDamping, f_hz: f64) -> DMatrix<Complex<f64>> {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let c = damping.at(f_hz);
        let mut z = DMatrix::from_fn(self.size(), self.size(), |i, j| {
            Complex::new(
                self.stiffness[(i, j)] - w * w * self.mass[(i, j)],
                w * c[(i, j)] + self.hysteretic[(i, j)],
            )
        });
        for d in &damping.series {
            let k = d.rate.complex_stiffness(f_hz);
            let b = &self.incidence[d.connector];
            for i in 0..self.size() {
                for j in 0..self.size() {
                    z[(i, j)] += k * (b[i] * b[j]);
                }
            }
        }
        z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::network::{Body, Connector, LowFrequencyRate, RateSchedule};

    fn two_mass() -> Network {
        Network {
            bodies: vec![
                Body {
                    name: "body".into(),
                    kind: BodyKind::Rigid {
                        mass: 2.0,
                        inertia: 10.0,
                    },
                },
                Body {
                    name: "axle".into(),
                    kind: BodyKind::Point { mass: 0.5 },
                },
            ],
            connectors: vec![
                Connector {
                    name: "spring".into(),
                    a: Attachment::Body { body: 0, x: 3.0 },
                    b: Attachment::Body { body: 1, x: 0.0 },
                    stiffness: 100.0,
                    damping: RateSchedule {
                        rate: 2.0,
                        below: Some(LowFrequencyRate {
                            frequency_hz: 3.0,
                            rate: 5.0,
                        }),
                        series_stiffness: None,
                    },
                    loss_factor: 0.1,
                },
                Connector {
                    name: "tyre".into(),
                    a: Attachment::Body { body: 1, x: 0.0 },
                    b: Attachment::Ground,
                    stiffness: 1000.0,
                    damping: RateSchedule::constant(1.0),
                    loss_factor: 0.0,
                },
            ],
        }
    }

    #[test]
    fn stiffness_follows_lever_arms() {
        let net = two_mass();
        let m = Model::assemble(&net);
        assert_eq!(m.dofs[1].name, "body_pitch");
        // k b bᵀ with b = (1, 3, −1): K[pitch, pitch] = k·x².
        assert_eq!(m.stiffness[(1, 1)], 900.0);
        assert_eq!(m.stiffness[(0, 2)], -100.0);
        assert_eq!(m.stiffness[(2, 2)], 1100.0);
        assert!((m.hysteretic[(1, 1)] - 90.0).abs() < 1e-12);
    }

    #[test]
    fn damping_switches_below_its_frequency() {
        let net = two_mass();
        let m = Model::assemble(&net);
        let cd = m.case_damping(&DampingCase::from_network("own", &net));
        assert_eq!(cd.at(2.99)[(0, 0)], 5.0);
        assert_eq!(cd.at(3.0)[(0, 0)], 2.0);
        assert_eq!(cd.switching_frequencies(), &[3.0]);
    }
}
