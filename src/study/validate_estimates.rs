//! The `[[decoupled]]` single-DOF estimates (eqs 3.3, 3.4) and `[[bounce_pitch]]` two-DOF
//! systems (A.2.3, A.2.4) of `summary`, their masses, springs and dampers resolved in the
//! network. Built on [`super::validator`].

use std::collections::HashSet;

use super::validator::{span, Result, Validator};
use crate::analysis::decoupled::{BouncePitchEstimate, DecoupledEstimate};
use crate::model::{Attachment, BodyKind, Network};

impl Validator<'_> {
    pub(super) fn decoupled(&self, net: &Network) -> Result<Vec<DecoupledEstimate>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, d) in self.file.decoupled.iter().enumerate() {
            let name = self.identifier(&d.name, &format!("decoupled[{i}].name"))?;
            self.unique(&mut seen, &d.name, &format!("decoupled[{i}].name"))?;
            let key = format!("decoupled.{name}");
            if d.bodies.get_ref().is_empty() {
                return self.err(
                    span(&d.bodies),
                    &format!("{key}.bodies"),
                    "list at least one body",
                );
            }
            if d.connectors.get_ref().is_empty() {
                return self.err(
                    span(&d.connectors),
                    &format!("{key}.connectors"),
                    "list at least one connector",
                );
            }
            self.listed_once(d.bodies.get_ref(), &format!("{key}.bodies"))?;
            self.listed_once(d.connectors.get_ref(), &format!("{key}.connectors"))?;
            let bodies = d
                .bodies
                .get_ref()
                .iter()
                .map(|b| self.body_ref(net, b, &format!("{key}.bodies")))
                .collect::<Result<Vec<_>>>()?;
            let connectors = d
                .connectors
                .get_ref()
                .iter()
                .map(|c| self.connector_ref(net, c, &format!("{key}.connectors")))
                .collect::<Result<Vec<_>>>()?;
            let critical_for = match &d.critical_for {
                Some(c) => {
                    let j = self.connector_ref(net, c, &format!("{key}.critical_for"))?;
                    if !connectors.contains(&j) {
                        return self.err(
                            span(c),
                            &format!("{key}.critical_for"),
                            "must be one of this estimate's connectors",
                        );
                    }
                    Some(j)
                }
                None => None,
            };
            out.push(DecoupledEstimate {
                name,
                bodies,
                connectors,
                critical_for,
                source: d.source.clone(),
            });
        }
        Ok(out)
    }

    pub(super) fn bounce_pitch(&self, net: &Network) -> Result<Vec<BouncePitchEstimate>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, d) in self.file.bounce_pitch.iter().enumerate() {
            let name = self.identifier(&d.name, &format!("bounce_pitch[{i}].name"))?;
            self.unique(&mut seen, &d.name, &format!("bounce_pitch[{i}].name"))?;
            let key = format!("bounce_pitch.{name}");
            let body = self.body_ref(net, &d.body, &format!("{key}.body"))?;
            if !matches!(net.bodies[body].kind, BodyKind::Rigid { .. }) {
                return self.err(
                    span(&d.body),
                    &format!("{key}.body"),
                    "a bounce/pitch estimate needs a rigid body",
                );
            }
            let add_masses = d
                .add_masses
                .iter()
                .map(|b| self.body_ref(net, b, &format!("{key}.add_masses")))
                .collect::<Result<Vec<_>>>()?;
            self.listed_once(d.connectors.get_ref(), &format!("{key}.connectors"))?;
            let mut connectors = Vec::new();
            for c in d.connectors.get_ref() {
                let j = self.connector_ref(net, c, &format!("{key}.connectors"))?;
                let conn = &net.connectors[j];
                let on_body =
                    |a: Attachment| matches!(a, Attachment::Body { body: b, .. } if b == body);
                if !on_body(conn.a) && !on_body(conn.b) {
                    return self.err(
                        span(c),
                        &format!("{key}.connectors"),
                        format!(
                            "connector `{}` has no end on `{}`",
                            conn.name, net.bodies[body].name
                        ),
                    );
                }
                connectors.push(j);
            }
            if connectors.is_empty() {
                return self.err(
                    span(&d.connectors),
                    &format!("{key}.connectors"),
                    "list at least one connector",
                );
            }
            out.push(BouncePitchEstimate {
                name,
                body,
                add_masses,
                connectors,
                source: d.source.clone(),
            });
        }
        Ok(out)
    }
}
