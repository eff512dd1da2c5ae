//! The static deflection the pitch-plane model can compute for the connectors whose spring
//! rate the design changes (`stiffness_scale`, `connectors.<name>.stiffness`): each body's
//! weight at rest on the as-built and on the optimum's rates (`analysis::sag`). Computed in
//! the job's run stage; [`super::verdict`] says it beside what the model does not check.

use crate::analysis::sag::static_sag;
use crate::optimise::evaluate::Evaluator;
use crate::optimise::problem::{ParameterPath, Target};

/// One connector's static rate and deflection as built and at the optimum.
#[derive(Clone, Debug, PartialEq)]
pub struct SagRow {
    /// Connector index in the network.
    pub connector: usize,
    /// Spring rate as built, study units (force per length).
    pub rate_as_built: f64,
    /// Spring rate at the optimum.
    pub rate_optimum: f64,
    /// |deflection| under the bodies' weights as built, study length units.
    pub sag_as_built: f64,
    /// |deflection| at the optimum.
    pub sag_optimum: f64,
    /// |spring force| at the optimum (the weight share it carries), study force units.
    pub load_optimum: f64,
}

/// The connectors some variable sets the spring rate of, in network order.
fn rate_connectors(ev: &Evaluator) -> Vec<usize> {
    let mut out: Vec<usize> = ev
        .space
        .problem
        .variables
        .iter()
        .flat_map(|v| match &v.target {
            Target::StiffnessScale(cs) => cs.clone(),
            Target::Path(ParameterPath::Stiffness(c)) => vec![*c],
            _ => Vec::new(),
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Static sag of every variable-rate connector at `as_built` and `optimum` (physical
/// values); empty when no variable sets a rate or the model has no static solution.
pub fn sag_rows(
    ev: &Evaluator,
    units: crate::units::UnitSystem,
    as_built: &[f64],
    optimum: &[f64],
) -> Vec<SagRow> {
    let (net_a, _) = ev.space.apply(as_built);
    let (net_o, _) = ev.space.apply(optimum);
    let (Some(a), Some(o)) = (static_sag(&net_a, units), static_sag(&net_o, units)) else {
        return Vec::new();
    };
    rate_connectors(ev)
        .into_iter()
        .map(|c| SagRow {
            connector: c,
            rate_as_built: net_a.connectors[c].stiffness,
            rate_optimum: net_o.connectors[c].stiffness,
            sag_as_built: a[c].deflection.abs(),
            sag_optimum: o[c].deflection.abs(),
            load_optimum: o[c].force.abs(),
        })
        .collect()
}
