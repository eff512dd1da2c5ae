//! Design variables → model: maps a point of the design space onto the study's network and
//! design damping case, and between physical values and the unit cube the solvers work in
//! (u ∈ [0, 1] per variable, linear or logarithmic in the physical value).

use crate::model::{Attachment, BodyKind, DampingCase, Network};
use crate::study::optimisation::{Optimisation, ParameterPath, Target, Variable};
use crate::study::Study;

/// The design space of a study's optimisation.
#[derive(Clone, Debug)]
pub struct DesignSpace<'a> {
    /// The study (its network and cases are the baseline).
    pub study: &'a Study,
    /// The optimisation problem.
    pub problem: &'a Optimisation,
}

fn unit(v: &Variable, x: f64) -> f64 {
    if v.log {
        (x / v.lower).ln() / (v.upper / v.lower).ln()
    } else {
        (x - v.lower) / (v.upper - v.lower)
    }
}

fn physical(v: &Variable, u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    if v.log {
        v.lower * (v.upper / v.lower).powf(u)
    } else {
        v.lower + u * (v.upper - v.lower)
    }
}

impl<'a> DesignSpace<'a> {
    /// The design space of `study` (which must have an optimisation).
    pub fn new(study: &'a Study, problem: &'a Optimisation) -> Self {
        DesignSpace { study, problem }
    }

    /// Number of variables.
    pub fn dimension(&self) -> usize {
        self.problem.variables.len()
    }

    /// Physical values of a unit-cube point.
    pub fn to_physical(&self, u: &[f64]) -> Vec<f64> {
        self.problem
            .variables
            .iter()
            .zip(u)
            .map(|(v, &u)| physical(v, u))
            .collect()
    }

    /// Unit-cube point of physical values.
    pub fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        self.problem
            .variables
            .iter()
            .zip(x)
            .map(|(v, &x)| unit(v, x))
            .collect()
    }

    /// The design case as the study defines it.
    pub fn base_case(&self) -> &DampingCase {
        &self.study.cases[self.problem.objective.case]
    }

    /// Each variable's value in the as-built design: its `as_built` where given, else the study
    /// as written — scale 1, no added damping, the case's own rates, damping factors and
    /// parameters.
    pub fn as_built(&self) -> Vec<f64> {
        let net = &self.study.network;
        let case = self.base_case();
        self.problem
            .variables
            .iter()
            .map(|v| match &v.target {
                _ if v.as_built.is_some() => v.as_built.unwrap_or_default(),
                Target::StiffnessScale(_) => 1.0,
                Target::AddedDamping(_) => 0.0,
                Target::Damping(c) => case.rates[c[0]].rate,
                Target::DampingFactor { estimate, .. } => {
                    let e = &self.study.decoupled[*estimate];
                    crate::analysis::decoupled::decoupled(net, case, e).damping_factor
                }
                Target::Path(p) => read_path(net, *p),
            })
            .collect()
    }

    /// The start point: each variable's `start`, else its as-built value clamped to the bounds.
    pub fn start(&self) -> Vec<f64> {
        let built = self.as_built();
        self.problem
            .variables
            .iter()
            .zip(built)
            .map(|(v, b)| v.start.unwrap_or(b.clamp(v.lower, v.upper)))
            .collect()
    }

    /// The network and design case at physical values `x`. Damping factors are set last, on
    /// the network the other variables have already changed (η depends on k and m).
    pub fn apply(&self, x: &[f64]) -> (Network, DampingCase) {
        let mut net = self.study.network.clone();
        let mut case = self.base_case().clone();
        for (v, &value) in self.problem.variables.iter().zip(x) {
            match &v.target {
                Target::StiffnessScale(cs) => {
                    for &c in cs {
                        net.connectors[c].stiffness *= value;
                    }
                }
                Target::Path(p) => write_path(&mut net, *p, value),
                _ => {}
            }
        }
        for (v, &value) in self.problem.variables.iter().zip(x) {
            match &v.target {
                Target::Damping(cs) => {
                    for &c in cs {
                        case.rates[c] = crate::model::RateSchedule::constant(value);
                    }
                }
                Target::AddedDamping(cs) => {
                    for &c in cs {
                        case.rates[c].rate += value;
                        if let Some(low) = &mut case.rates[c].below {
                            low.rate += value;
                        }
                    }
                }
                _ => {}
            }
        }
        for (v, &value) in self.problem.variables.iter().zip(x) {
            if let Target::DampingFactor {
                estimate,
                connectors,
            } = &v.target
            {
                set_damping_factor(
                    &net,
                    &mut case,
                    &self.study.decoupled[*estimate],
                    connectors,
                    value,
                );
            }
        }
        (net, case)
    }
}

/// Scale the varied connectors' rate schedules so that the estimate's η (eq. 3.4(3)–(7),
/// table rates) equals `eta`: V = 2Σk·η/ω, varied share = V − fixed.
fn set_damping_factor(
    net: &Network,
    case: &mut DampingCase,
    est: &crate::analysis::decoupled::DecoupledEstimate,
    varied: &[usize],
    eta: f64,
) {
    let mass: f64 = est.bodies.iter().map(|&b| net.bodies[b].mass()).sum();
    let k: f64 = est
        .connectors
        .iter()
        .map(|&c| net.connectors[c].stiffness)
        .sum();
    let omega = (k / mass).sqrt();
    let total = 2.0 * k * eta / omega;
    let fixed: f64 = est
        .connectors
        .iter()
        .filter(|c| !varied.contains(c))
        .map(|&c| case.rates[c].rate)
        .sum();
    let need = (total - fixed).max(0.0);
    let have: f64 = varied.iter().map(|&c| case.rates[c].rate).sum();
    for &c in varied {
        let r = &mut case.rates[c];
        if have > 0.0 {
            let s = need / have;
            r.rate *= s;
            if let Some(low) = &mut r.below {
                low.rate *= s;
            }
        } else {
            r.rate = need / varied.len() as f64;
        }
    }
}

fn read_path(net: &Network, p: ParameterPath) -> f64 {
    match p {
        ParameterPath::BodyMass(b) => net.bodies[b].mass(),
        ParameterPath::BodyInertia(b) => match net.bodies[b].kind {
            BodyKind::Rigid { inertia, .. } => inertia,
            // Validation admits inertia paths on rigid bodies only.
            BodyKind::Point { .. } | BodyKind::Flexible(_) => 0.0,
        },
        ParameterPath::Stiffness(c) => net.connectors[c].stiffness,
        ParameterPath::LossFactor(c) => net.connectors[c].loss_factor,
        ParameterPath::FromStation(c) => station(net.connectors[c].a),
        ParameterPath::ToStation(c) => station(net.connectors[c].b),
    }
}

fn station(a: Attachment) -> f64 {
    match a {
        Attachment::Body { x, .. } => x,
        Attachment::Ground => 0.0,
    }
}

fn write_path(net: &mut Network, p: ParameterPath, value: f64) {
    match p {
        ParameterPath::BodyMass(b) => match &mut net.bodies[b].kind {
            BodyKind::Rigid { mass, .. } | BodyKind::Point { mass } => *mass = value,
            // Validation admits mass paths on rigid and point bodies only.
            BodyKind::Flexible(_) => {}
        },
        ParameterPath::BodyInertia(b) => {
            if let BodyKind::Rigid { inertia, .. } = &mut net.bodies[b].kind {
                *inertia = value;
            }
        }
        ParameterPath::Stiffness(c) => net.connectors[c].stiffness = value,
        ParameterPath::LossFactor(c) => net.connectors[c].loss_factor = value,
        ParameterPath::FromStation(c) => {
            if let Attachment::Body { x, .. } = &mut net.connectors[c].a {
                *x = value;
            }
        }
        ParameterPath::ToStation(c) => {
            if let Attachment::Body { x, .. } = &mut net.connectors[c].b {
                *x = value;
            }
        }
    }
}
