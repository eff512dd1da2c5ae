//! Is the validated network restrained — and if the eigen-solve says a DOF is free, is it?
//! `model::check_restrained` finds a zero-frequency mode: a DOF no spring holds, or one whose
//! frequency is below 1e-5 of the model's highest, which the solve cannot tell apart. The
//! second is the case of a huge mass or inertia (1e15 beside the thesis's 0.3 … 3) on an
//! ordinary spring: then the message names that key and the real cause, at the key's line.
//!
//! Neighbours: uses `model`, `study::validator`; used by `study::validate`.

use super::validator::{span, Result, Validator};
use crate::model::{check_restrained, DofKind, Model, Network};

/// Below this ratio of a DOF's own frequency √(k_ii/m_ii) to the fastest DOF's, the spread of
/// masses or inertias, not a missing spring, is why the mode reads as 0 Hz.
pub(super) const SPREAD_RATIO: f64 = 1e-4;

impl Validator<'_> {
    /// A located error when some DOF of `network` is free, naming the body (and, when springs
    /// hold it but its mass or inertia dwarfs the rest, that key).
    pub(super) fn restrained(&self, network: &Network) -> Result<()> {
        let model = Model::assemble(network);
        let Err(e) = check_restrained(&model) else {
            return Ok(());
        };
        let Some(i) = model.dofs.iter().position(|d| d.name == e.dof) else {
            return Ok(()); // Study::from_str reports it without a location
        };
        let dof = &model.dofs[i];
        let Some(spec) = self.file.bodies.get(dof.body) else {
            return Ok(());
        };
        let body = spec.name.get_ref();
        let n = model.dofs.len();
        let own = |j: usize| {
            (model.stiffness[(j, j)].max(0.0) / model.mass[(j, j)]).sqrt() / std::f64::consts::TAU
        };
        let fastest = (0..n).map(own).fold(0.0, f64::max);
        let f = own(i);
        if f > 0.0 && f < SPREAD_RATIO * fastest {
            let (field, at) = match dof.kind {
                DofKind::Pitch => ("inertia", spec.inertia.as_ref().map(span)),
                _ => (
                    if spec.mass.is_none() && spec.weight.is_some() {
                        "weight"
                    } else {
                        "mass"
                    },
                    spec.mass.as_ref().or(spec.weight.as_ref()).map(span),
                ),
            };
            return self.err(
                at.unwrap_or_else(|| span(&spec.name)),
                &format!("bodies.{body}.{field}"),
                format!(
                    "DOF `{}` is held by springs (k = {:.4e}) but this {field} ({:.4e}) puts \
                     its own frequency at {f:.3e} Hz against {fastest:.3e} Hz for the fastest \
                     DOF: a spread past {SPREAD_RATIO:e} reads as a free DOF (a 0 Hz mode) to the \
                     eigen-solve; expected a {field} in proportion to the other bodies'",
                    dof.name,
                    model.stiffness[(i, i)],
                    model.mass[(i, i)],
                ),
            );
        }
        self.err(
            span(&spec.name),
            &format!("bodies.{body}"),
            format!(
                "the model is singular: DOF `{}` of body `{body}` is free ({:.0}% of the \
                 zero-frequency mode's kinetic energy): no connector with a stiffness holds it; \
                 expected a spring (stiffness > 0) from `{body}` to another body or to ground \
                 {}",
                dof.name,
                e.share,
                if matches!(dof.kind, DofKind::Pitch) {
                    "away from its c.g. (a station x ≠ 0), or two springs at different stations"
                } else {
                    "that carries its motion"
                }
            ),
        )
    }
}
