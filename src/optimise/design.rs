//! Design variables → model: maps a point of the design space onto the baseline network and
//! design damping case, and between physical values and the unit cube the solvers work in
//! (u ∈ [0, 1] per variable, linear or logarithmic in the physical value).
//!
//! Neighbours: the [`Baseline`] comes from `model`/`analysis` types (the study layer builds
//! it), the [`Problem`] from [`super::problem`]; [`super::evaluate`] assembles and measures
//! the designs this module produces.

use crate::analysis::decoupled::DecoupledEstimate;
use crate::model::{Attachment, BodyKind, DampingCase, Load, LoadCase, Network, Probe};

use super::problem::{ParameterPath, Problem, Target};

/// The model-level inputs a problem is posed on: the designs are changes to these.
#[derive(Clone, Copy, Debug)]
pub struct Baseline<'a> {
    /// Bodies and connectors as built.
    pub network: &'a Network,
    /// Damping cases ([`super::problem::Objective::case`] picks the design case).
    pub cases: &'a [DampingCase],
    /// The harmonic force: where it acts and its amplitude.
    pub load: &'a Load,
    /// Every load case, `[excitation]` first: a measure's `load_case` indexes these.
    pub load_cases: &'a [LoadCase],
    /// Outputs a [`super::problem::Measure`] may name.
    pub outputs: &'a [Probe],
    /// Decoupled estimates damping-factor targets and constraints name.
    pub decoupled: &'a [DecoupledEstimate],
}

/// The design space of a problem over a baseline.
#[derive(Clone, Debug)]
pub struct DesignSpace<'a> {
    /// The network, cases, load, outputs and estimates the designs change.
    pub baseline: Baseline<'a>,
    /// The optimisation problem.
    pub problem: &'a Problem,
}

impl<'a> DesignSpace<'a> {
    /// The design space of `problem` over `baseline`.
    pub fn new(baseline: Baseline<'a>, problem: &'a Problem) -> Self {
        DesignSpace { baseline, problem }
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
            .map(|(v, &u)| v.to_physical(u))
            .collect()
    }

    /// Unit-cube point of physical values.
    pub fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        self.problem
            .variables
            .iter()
            .zip(x)
            .map(|(v, &x)| v.to_unit(x))
            .collect()
    }

    /// dx/du of each variable at physical values `x`: converts a unit-cube gradient into one
    /// per physical unit (∂f/∂x = (∂f/∂u) / (dx/du)).
    pub fn dx_du(&self, x: &[f64]) -> Vec<f64> {
        self.problem
            .variables
            .iter()
            .zip(x)
            .map(|(v, &x)| v.dx_du(x))
            .collect()
    }

    /// The design case as the study defines it.
    pub fn base_case(&self) -> &DampingCase {
        &self.baseline.cases[self.problem.objective.case]
    }

    /// Each variable's value in the as-built design: its `as_built` where given, else the study
    /// as written — scale 1, no added damping, the case's own rates, damping factors and
    /// parameters.
    pub fn as_built(&self) -> Vec<f64> {
        let net = self.baseline.network;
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
                    let e = &self.baseline.decoupled[*estimate];
                    crate::analysis::decoupled::decoupled(net, case, e).damping_factor
                }
                Target::Path(p) => read_path(net, *p),
                Target::SeriesStiffness(c) => case.rates[c[0]]
                    .series_stiffness
                    .or(net.connectors[c[0]].damping.series_stiffness)
                    .unwrap_or(v.upper),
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
        let mut net = self.baseline.network.clone();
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
                // The variable is the rate from the switching frequency up: the damper's end
                // bushes (A.5) and its rate below the switch are the study's and stay.
                Target::Damping(cs) => {
                    for &c in cs {
                        case.rates[c].rate = value;
                    }
                }
                Target::SeriesStiffness(cs) => {
                    for &c in cs {
                        case.rates[c].series_stiffness = Some(value);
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
                    &self.baseline.decoupled[*estimate],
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
    est: &DecoupledEstimate,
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
