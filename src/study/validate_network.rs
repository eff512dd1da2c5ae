//! The network a study describes: bodies, connectors (springs, dampers, rate schedules),
//! damping cases, the load and the outputs, each name resolved and each number checked.
//! Built on [`super::validator`]; flexible bodies come from [`super::validate_bodies`].

use std::collections::HashSet;

use toml::Spanned;

use super::error::{list, GROUND};
use super::schema::{self, Parallel, RateSpec};
use super::validator::{span, Result, Validator};
use crate::model::{
    Attachment, Body, BodyKind, Connector, DampingCase, Load, LowFrequencyRate, Network, Probe,
    ProbeTarget, Quantity, RateSchedule,
};

impl Validator<'_> {
    /// A body (or ground) with an optional station.
    pub(super) fn attachment(
        &self,
        net: &Network,
        name: &Spanned<String>,
        x: Option<&Spanned<f64>>,
        key: &str,
        x_key: &str,
    ) -> Result<Attachment> {
        if name.get_ref() == GROUND {
            if let Some(x) = x {
                return self.err(span(x), x_key, "ground has no station: remove this key");
            }
            return Ok(Attachment::Ground);
        }
        let body = self.body_ref(net, name, key)?;
        let x_val = match x {
            Some(x) => self.finite(x, x_key)?,
            None => 0.0,
        };
        if let (BodyKind::Point { .. }, Some(xs)) = (&net.bodies[body].kind, x) {
            if x_val != 0.0 {
                return self.err(
                    span(xs),
                    x_key,
                    format!(
                        "`{}` is a point mass (no pitch), so a station other than 0 means nothing",
                        net.bodies[body].name
                    ),
                );
            }
        }
        if let BodyKind::Flexible(f) = &net.bodies[body].kind {
            if !f.contains(x_val) {
                return self.err(
                    x.map(span).unwrap_or_else(|| span(name)),
                    x_key,
                    format!(
                        "station {x_val} is off the flexible body `{}` (outside its stations or mode shapes)",
                        net.bodies[body].name
                    ),
                );
            }
        }
        Ok(Attachment::Body { body, x: x_val })
    }

    pub(super) fn bodies(&self) -> Result<Vec<Body>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        let units = self.file.study.units;
        let g = units.standard_gravity();
        if self.file.bodies.is_empty() {
            return self.err(0..0, "bodies", "the study defines no [[bodies]]");
        }
        for (i, b) in self.file.bodies.iter().enumerate() {
            let key = format!("bodies[{i}]");
            let name = self.identifier(&b.name, &format!("{key}.name"))?;
            if name == GROUND {
                return self.err(
                    span(&b.name),
                    &format!("{key}.name"),
                    "`ground` is reserved",
                );
            }
            self.unique(&mut seen, &b.name, &format!("{key}.name"))?;
            let key = format!("bodies.{name}");
            if b.kind == schema::BodyKindSpec::Beam {
                let kind = self.beam_body(b, &key)?;
                out.push(Body { name, kind });
                continue;
            }
            if b.kind != schema::BodyKindSpec::Modal {
                self.no_flexible_keys(b, &key)?;
            }
            let mass = match (&b.mass, &b.weight) {
                (Some(m), None) => self.positive(
                    m,
                    &format!("{key}.mass"),
                    &format!("mass in {}", units.mass()),
                )?,
                (None, Some(w)) => {
                    self.positive(
                        w,
                        &format!("{key}.weight"),
                        &format!("weight in {}", units.force()),
                    )? / g
                }
                (Some(m), Some(_)) => {
                    return self.err(span(m), &key, "give `mass` or `weight`, not both")
                }
                (None, None) => {
                    return self.err(span(&b.name), &key, "missing field `mass` (or `weight`)")
                }
            };
            let kind = match b.kind {
                schema::BodyKindSpec::Rigid => {
                    let inertia = match &b.inertia {
                        Some(j) => self.positive(
                            j,
                            &format!("{key}.inertia"),
                            &format!("pitch inertia in {}", units.inertia()),
                        )?,
                        None => {
                            return self.err(
                                span(&b.name),
                                &key,
                                "missing field `inertia`: a rigid body needs its pitch inertia",
                            )
                        }
                    };
                    BodyKind::Rigid { mass, inertia }
                }
                schema::BodyKindSpec::Point => {
                    if let Some(j) = &b.inertia {
                        return self.err(
                            span(j),
                            &format!("{key}.inertia"),
                            "a point mass has no pitch inertia; use kind = \"rigid\"",
                        );
                    }
                    BodyKind::Point { mass }
                }
                schema::BodyKindSpec::Modal => self.modal_body(b, &key, mass)?,
                schema::BodyKindSpec::Beam => self.beam_body(b, &key)?,
            };
            out.push(Body { name, kind });
        }
        Ok(out)
    }

    pub(super) fn parallel(&self, v: &Spanned<Parallel>, key: &str, what: &str) -> Result<f64> {
        for &p in &v.get_ref().parts {
            if !p.is_finite() || p <= 0.0 {
                return self.err(
                    span(v),
                    key,
                    format!("expected a positive finite {what}, found {p}"),
                );
            }
            if let Some(m) = super::magnitude::out_of_range(p, true) {
                return self.err(span(v), key, format!("{what}: {m}"));
            }
        }
        Ok(v.get_ref().total())
    }

    pub(super) fn rate(&self, v: &Spanned<RateSpec>, key: &str) -> Result<RateSchedule> {
        let spec = v.get_ref();
        let at = span(v);
        let mut rate = 0.0;
        for &p in &spec.rate.parts {
            rate += self.non_negative(p, at.clone(), key, &self.damping_unit())?;
        }
        let below = match (spec.below_hz, spec.rate_below) {
            (Some(f), Some(r)) => {
                if !f.is_finite() || f <= 0.0 {
                    return self.err(
                        at,
                        &format!("{key}.below_hz"),
                        format!("expected a positive finite frequency, found {f}"),
                    );
                }
                if let Some(m) = super::magnitude::out_of_range(f, true) {
                    return self.err(at, &format!("{key}.below_hz"), m);
                }
                let r = self.non_negative(
                    r,
                    at.clone(),
                    &format!("{key}.rate_below"),
                    &self.damping_unit(),
                )?;
                Some(LowFrequencyRate {
                    frequency_hz: f,
                    rate: r,
                })
            }
            (None, None) => None,
            (Some(_), None) | (None, Some(_)) => {
                return self.err(
                    at,
                    key,
                    "expected below_hz and rate_below together (the rate below a switching \
                     frequency), found only one"
                        .to_string(),
                );
            }
        };
        let series_stiffness = match spec.series_stiffness {
            Some(kb) if !kb.is_finite() || kb <= 0.0 => {
                return self.err(
                    at,
                    &format!("{key}.series_stiffness"),
                    format!(
                        "expected a positive finite stiffness of the damper's end bushes ({}), \
                         found {kb}",
                        self.file.study.units.stiffness()
                    ),
                );
            }
            Some(kb) => match super::magnitude::out_of_range(kb, true) {
                Some(m) => return self.err(at, &format!("{key}.series_stiffness"), m),
                None => Some(kb),
            },
            None => None,
        };
        Ok(RateSchedule {
            rate,
            below,
            series_stiffness,
        })
    }

    /// A connector's stiffness: `stiffness`, or `natural_frequency_hz` on the mass at `from`
    /// (`a`), times `dynamic_to_static`.
    fn stiffness(
        &self,
        net: &Network,
        c: &schema::ConnectorSpec,
        a: Attachment,
        key: &str,
    ) -> Result<f64> {
        let strut = c
            .damping
            .as_ref()
            .is_some_and(|d| d.get_ref().series_stiffness.is_some());
        let stiffness = match (&c.stiffness, &c.natural_frequency_hz) {
            // A damper strut on end bushes (A.5) carries no spring of its own: its static
            // stiffness is zero, its bushes and damper set its dynamic one.
            (Some(k), None) if strut && k.get_ref().parts == [0.0] => 0.0,
            (Some(k), None) => self.parallel(
                k,
                &format!("{key}.stiffness"),
                &format!("stiffness in {}", self.file.study.units.stiffness()),
            )?,
            (None, Some(f)) => {
                let f = self.positive(f, &format!("{key}.natural_frequency_hz"), "frequency")?;
                let m = match a {
                    Attachment::Body { body, .. } => net.bodies[body].mass(),
                    Attachment::Ground => {
                        return self.err(
                            span(&c.from),
                            &format!("{key}.from"),
                            "natural_frequency_hz needs a body at `from`",
                        )
                    }
                };
                m * (2.0 * std::f64::consts::PI * f).powi(2)
            }
            (Some(k), Some(_)) => {
                return self.err(
                    span(k),
                    key,
                    "give `stiffness` or `natural_frequency_hz`, not both",
                )
            }
            (None, None) => {
                return self.err(
                    span(&c.name),
                    key,
                    "missing field `stiffness` (or `natural_frequency_hz`)",
                )
            }
        };
        Ok(match &c.dynamic_to_static {
            Some(r) => {
                stiffness
                    * self.positive(
                        r,
                        &format!("{key}.dynamic_to_static"),
                        "dynamic-to-static stiffness ratio",
                    )?
            }
            None => stiffness,
        })
    }

    pub(super) fn connectors(&self, net: &Network) -> Result<Vec<Connector>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, c) in self.file.connectors.iter().enumerate() {
            let name = self.identifier(&c.name, &format!("connectors[{i}].name"))?;
            self.unique(&mut seen, &c.name, &format!("connectors[{i}].name"))?;
            let key = format!("connectors.{name}");
            let a = self.attachment(
                net,
                &c.from,
                c.from_x.as_ref(),
                &format!("{key}.from"),
                &format!("{key}.from_x"),
            )?;
            let b = self.attachment(
                net,
                &c.to,
                c.to_x.as_ref(),
                &format!("{key}.to"),
                &format!("{key}.to_x"),
            )?;
            match (a, b) {
                (Attachment::Ground, Attachment::Ground) => {
                    return self.err(span(&c.to), &format!("{key}.to"), "both ends are ground")
                }
                (Attachment::Body { body: p, x: xp }, Attachment::Body { body: q, x: xq })
                    if p == q
                        && (xp == xq || !matches!(net.bodies[p].kind, BodyKind::Flexible(_))) =>
                {
                    return self.err(
                        span(&c.to),
                        &format!("{key}.to"),
                        "both ends are on the same rigid body, so it never deflects",
                    )
                }
                _ => {}
            }
            let stiffness = self.stiffness(net, c, a, &key)?;
            let damping = match &c.damping {
                Some(d) => self.rate(d, &format!("{key}.damping"))?,
                None => RateSchedule::constant(0.0),
            };
            let loss_factor = match &c.loss_factor {
                Some(l) => self.non_negative(
                    *l.get_ref(),
                    span(l),
                    &format!("{key}.loss_factor"),
                    "loss factor",
                )?,
                None => 0.0,
            };
            out.push(Connector {
                name,
                a,
                b,
                stiffness,
                damping,
                loss_factor,
            });
        }
        if out.is_empty() {
            return self.err(0..0, "connectors", "the study defines no [[connectors]]");
        }
        Ok(out)
    }

    pub(super) fn cases(&self, net: &Network) -> Result<Vec<DampingCase>> {
        if self.file.cases.is_empty() {
            return Ok(vec![DampingCase::from_network("nominal", net)]);
        }
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, c) in self.file.cases.iter().enumerate() {
            let name = self.identifier(&c.name, &format!("cases[{i}].name"))?;
            self.unique(&mut seen, &c.name, &format!("cases[{i}].name"))?;
            let mut case = DampingCase::from_network(&name, net);
            case.description = c.description.clone();
            for (conn, rate) in &c.damping {
                let key = format!("cases.{name}.damping.{conn}");
                let Some(j) = net.connector_index(conn) else {
                    return self.err(
                        span(rate),
                        &key,
                        format!(
                            "unknown connector `{conn}`; the connectors are {}",
                            list(net.connectors.iter().map(|c| c.name.as_str()))
                        ),
                    );
                };
                case.rates[j] = self.rate(rate, &key)?;
            }
            out.push(case);
        }
        Ok(out)
    }

    pub(super) fn load(&self, net: &Network) -> Result<Load> {
        let e = &self.file.excitation;
        let amplitude = self.finite(&e.force, "excitation.force")?;
        if amplitude == 0.0 {
            return self.err(
                span(&e.force),
                "excitation.force",
                "the force must not be zero",
            );
        }
        let at = self.attachment(
            net,
            &e.body,
            e.x.as_ref(),
            "excitation.body",
            "excitation.x",
        )?;
        if at == Attachment::Ground {
            return self.err(
                span(&e.body),
                "excitation.body",
                "a force on ground moves nothing",
            );
        }
        Ok(Load { amplitude, at })
    }

    pub(super) fn outputs(&self, net: &Network) -> Result<Vec<Probe>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, o) in self.file.outputs.iter().enumerate() {
            let name = self.identifier(&o.name, &format!("outputs[{i}].name"))?;
            self.unique(&mut seen, &o.name, &format!("outputs[{i}].name"))?;
            let key = format!("outputs.{name}");
            let quantity = match o.quantity.unwrap_or(schema::QuantitySpec::Acceleration) {
                schema::QuantitySpec::Displacement => Quantity::Displacement,
                schema::QuantitySpec::Velocity => Quantity::Velocity,
                schema::QuantitySpec::Acceleration => Quantity::Acceleration,
                schema::QuantitySpec::Force => {
                    out.push(self.force_output(net, o, name, &key)?);
                    continue;
                }
            };
            if let Some(c) = &o.connectors {
                return self.err(
                    span(c),
                    &format!("{key}.connectors"),
                    "`connectors` belongs to a force output: add `quantity = \"force\"`",
                );
            }
            let Some(o_body) = &o.body else {
                return self.err(
                    span(&o.name),
                    &format!("{key}.body"),
                    "a motion output needs `body` (or `quantity = \"force\"` with `connectors`)",
                );
            };
            let body = self.body_ref(net, o_body, &format!("{key}.body"))?;
            let dof = o.dof.as_ref().map(|d| d.get_ref().as_str()).unwrap_or("z");
            let target = match dof {
                "z" => {
                    let a = self.attachment(
                        net,
                        o_body,
                        o.x.as_ref(),
                        &format!("{key}.body"),
                        &format!("{key}.x"),
                    )?;
                    match &o.relative_to {
                        Some(r) => {
                            let b = self.attachment(
                                net,
                                r,
                                o.relative_x.as_ref(),
                                &format!("{key}.relative_to"),
                                &format!("{key}.relative_x"),
                            )?;
                            ProbeTarget::Relative(a, b)
                        }
                        None => ProbeTarget::Point(a),
                    }
                }
                "pitch" => {
                    let d = o.dof.as_ref().map(span).unwrap_or(0..0);
                    if matches!(net.bodies[body].kind, BodyKind::Point { .. }) {
                        return self.err(
                            d,
                            &format!("{key}.dof"),
                            format!(
                                "`{}` is a point mass: it has no pitch",
                                net.bodies[body].name
                            ),
                        );
                    }
                    if let Some(x) = &o.x {
                        return self.err(span(x), &format!("{key}.x"), "pitch has no station");
                    }
                    if let Some(r) = &o.relative_to {
                        return self.err(
                            span(r),
                            &format!("{key}.relative_to"),
                            "relative outputs are vertical (dof = \"z\")",
                        );
                    }
                    ProbeTarget::Pitch(body)
                }
                other => {
                    let d = o.dof.as_ref().map(span).unwrap_or(0..0);
                    return self.err(
                        d,
                        &format!("{key}.dof"),
                        format!("unknown DOF `{other}`: expected \"z\" or \"pitch\""),
                    );
                }
            };
            out.push(Probe {
                name,
                target,
                quantity,
            });
        }
        if out.is_empty() {
            return self.err(0..0, "outputs", "the study defines no [[outputs]]");
        }
        Ok(out)
    }
}
