//! From the file as written ([`schema`]) to a [`Study`]: every name resolved, every number
//! range-checked, errors located.

use std::collections::HashSet;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::error::{list, Locator, StudyError, GROUND};
use super::grid::{check_band, FrequencyGrid};
use super::schema::{self, Parallel, RateSpec, StudyFile};
use super::{BouncePitchEstimate, DecoupledEstimate, Seed, Study};
use crate::model::{
    Attachment, Body, BodyKind, Connector, DampingCase, Load, LowFrequencyRate, Network, Probe,
    ProbeTarget, Quantity, RateSchedule,
};

pub(super) type Result<T> = std::result::Result<T, StudyError>;

pub(super) fn parse(path: &Path, src: &str) -> Result<Study> {
    let loc = Locator { path, src };
    let file: StudyFile = toml::from_str(src).map_err(|e| loc.syntax(&e))?;
    Validator { loc: &loc, file }.run()
}

pub(super) struct Validator<'a> {
    pub(super) loc: &'a Locator<'a>,
    pub(super) file: StudyFile,
}

pub(super) fn span<T>(s: &Spanned<T>) -> Range<usize> {
    s.span()
}

impl Validator<'_> {
    fn run(self) -> Result<Study> {
        let units = self.file.study.units;
        let bodies = self.bodies()?;
        let mut network = Network {
            bodies,
            connectors: Vec::new(),
        };
        network.connectors = self.connectors(&network)?;
        let cases = self.cases(&network)?;
        let load = self.load(&network)?;
        let outputs = self.outputs(&network)?;
        let grid = self.grid()?;
        let summary_case = self.summary_case(&cases)?;
        let decoupled = self.decoupled(&network)?;
        let bounce_pitch = self.bounce_pitch(&network)?;
        let shake = self.shake_sections(&network, &cases, &outputs)?;
        let seeds = self
            .file
            .seeds
            .iter()
            .enumerate()
            .map(|(i, s)| {
                self.finite(&s.value, &format!("seeds[{i}].value"))?;
                Ok(Seed {
                    quantity: s.quantity.get_ref().clone(),
                    value: *s.value.get_ref(),
                    source: s.source.clone(),
                    note: s.note.clone(),
                    location: self.loc.line_column(span(&s.quantity).start),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let ctx = super::optimisation::Context {
            loc: self.loc,
            units,
            network: &network,
            outputs: &outputs,
            cases: &cases,
            decoupled: &decoupled,
            summary_case,
        };
        let derived = ctx.derived(&self.file.derived)?;
        let den_hartog = self
            .file
            .den_hartog
            .as_ref()
            .map(|d| ctx.den_hartog(d))
            .transpose()?;
        let optimisation = ctx.validate(&super::optimisation::RawOptimisation {
            variables: &self.file.variables,
            objective: self.file.objective.as_ref(),
            constraints: &self.file.constraints,
            method: self.file.method.as_ref(),
            carpet: self.file.carpet.as_ref(),
            pareto: self.file.pareto.as_ref(),
        })?;
        let simulation = match &self.file.simulation {
            Some(spec) => Some(
                super::simulation::Context {
                    loc: self.loc,
                    units,
                    network: &network,
                    cases: &cases,
                }
                .run(spec)?,
            ),
            None => None,
        };
        Ok(Study {
            path: self.loc.path.to_path_buf(),
            name: self.file.study.name.clone(),
            description: self.file.study.description.clone(),
            notes: self.file.study.notes.clone(),
            units,
            network,
            cases,
            load,
            outputs,
            grid,
            summary_case,
            decoupled,
            bounce_pitch,
            seeds,
            optimisation,
            derived,
            den_hartog,
            shake,
            rigid_counterpart: self.rigid_counterpart()?,
            simulation,
        })
    }

    pub(super) fn err<T>(&self, at: Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    pub(super) fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !x.is_finite() || x <= 0.0 {
            return self.err(
                span(v),
                key,
                format!("expected a positive finite {what}, found {x}"),
            );
        }
        Ok(x)
    }

    pub(super) fn non_negative(
        &self,
        v: f64,
        at: Range<usize>,
        key: &str,
        what: &str,
    ) -> Result<f64> {
        if !v.is_finite() || v < 0.0 {
            return self.err(at, key, format!("expected a finite {what} ≥ 0, found {v}"));
        }
        Ok(v)
    }

    fn damping_unit(&self) -> String {
        format!("damping rate in {}", self.file.study.units.damping())
    }

    pub(super) fn finite(&self, v: &Spanned<f64>, key: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return self.err(span(v), key, format!("expected a finite number, found {x}"));
        }
        Ok(x)
    }

    pub(super) fn identifier(&self, name: &Spanned<String>, key: &str) -> Result<String> {
        let s = name.get_ref();
        let ok = !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !ok {
            return self.err(
                span(name),
                key,
                format!("expected a name of letters, digits, `_` or `-`, found `{s}`"),
            );
        }
        Ok(s.clone())
    }

    pub(super) fn unique(
        &self,
        seen: &mut HashSet<String>,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<()> {
        if !seen.insert(name.get_ref().clone()) {
            return self.err(
                span(name),
                key,
                format!("`{}` is defined twice", name.get_ref()),
            );
        }
        Ok(())
    }

    fn body_ref(&self, net: &Network, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.body(net, name, key)
    }

    pub(super) fn connector_ref(
        &self,
        net: &Network,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize> {
        self.loc.connector(net, name, key)
    }

    /// A body (or ground) with an optional station.
    fn attachment(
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

    fn bodies(&self) -> Result<Vec<Body>> {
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

    fn parallel(&self, v: &Spanned<Parallel>, key: &str, what: &str) -> Result<f64> {
        for &p in &v.get_ref().parts {
            if !p.is_finite() || p <= 0.0 {
                return self.err(
                    span(v),
                    key,
                    format!("expected a positive finite {what}, found {p}"),
                );
            }
        }
        Ok(v.get_ref().total())
    }

    fn rate(&self, v: &Spanned<RateSpec>, key: &str) -> Result<RateSchedule> {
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
                let r =
                    self.non_negative(r, at, &format!("{key}.rate_below"), &self.damping_unit())?;
                Some(LowFrequencyRate {
                    frequency_hz: f,
                    rate: r,
                })
            }
            _ => None,
        };
        Ok(RateSchedule { rate, below })
    }

    fn connectors(&self, net: &Network) -> Result<Vec<Connector>> {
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
            let stiffness = match (&c.stiffness, &c.natural_frequency_hz) {
                (Some(k), None) => self.parallel(
                    k,
                    &format!("{key}.stiffness"),
                    &format!("stiffness in {}", self.file.study.units.stiffness()),
                )?,
                (None, Some(f)) => {
                    let f =
                        self.positive(f, &format!("{key}.natural_frequency_hz"), "frequency")?;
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
                        &key,
                        "give `stiffness` or `natural_frequency_hz`, not both",
                    )
                }
                (None, None) => {
                    return self.err(
                        span(&c.name),
                        &key,
                        "missing field `stiffness` (or `natural_frequency_hz`)",
                    )
                }
            };
            let stiffness = match &c.dynamic_to_static {
                Some(r) => {
                    stiffness
                        * self.positive(
                            r,
                            &format!("{key}.dynamic_to_static"),
                            "dynamic-to-static stiffness ratio",
                        )?
                }
                None => stiffness,
            };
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

    fn cases(&self, net: &Network) -> Result<Vec<DampingCase>> {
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

    fn load(&self, net: &Network) -> Result<Load> {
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

    fn outputs(&self, net: &Network) -> Result<Vec<Probe>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for (i, o) in self.file.outputs.iter().enumerate() {
            let name = self.identifier(&o.name, &format!("outputs[{i}].name"))?;
            self.unique(&mut seen, &o.name, &format!("outputs[{i}].name"))?;
            let key = format!("outputs.{name}");
            let body = self.body_ref(net, &o.body, &format!("{key}.body"))?;
            let dof = o.dof.as_ref().map(|d| d.get_ref().as_str()).unwrap_or("z");
            let target = match dof {
                "z" => {
                    let a = self.attachment(
                        net,
                        &o.body,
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
            let quantity = match o.quantity.unwrap_or(schema::QuantitySpec::Acceleration) {
                schema::QuantitySpec::Displacement => Quantity::Displacement,
                schema::QuantitySpec::Velocity => Quantity::Velocity,
                schema::QuantitySpec::Acceleration => Quantity::Acceleration,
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

    fn grid(&self) -> Result<FrequencyGrid> {
        let Some(f) = &self.file.frequency else {
            return Ok(FrequencyGrid::Thesis);
        };
        let ranged = f.start_hz.is_some() || f.stop_hz.is_some() || f.points.is_some();
        if let Some(g) = &f.grid {
            if g.get_ref() != "thesis" {
                return self.err(
                    span(g),
                    "frequency.grid",
                    format!("unknown grid `{}`: expected \"thesis\"", g.get_ref()),
                );
            }
            if ranged || f.values_hz.is_some() {
                return self.err(
                    span(g),
                    "frequency",
                    "give `grid`, or start_hz/stop_hz/points, or values_hz: only one",
                );
            }
            return Ok(FrequencyGrid::Thesis);
        }
        if let Some(v) = &f.values_hz {
            if ranged {
                return self.err(
                    span(v),
                    "frequency",
                    "give values_hz or start_hz/stop_hz/points, not both",
                );
            }
            let vals = v.get_ref();
            if vals.is_empty() {
                return self.err(span(v), "frequency.values_hz", "empty list of frequencies");
            }
            for w in vals.windows(2) {
                if w[1] <= w[0] {
                    return self.err(
                        span(v),
                        "frequency.values_hz",
                        format!(
                            "frequencies must ascend strictly, found {} then {}",
                            w[0], w[1]
                        ),
                    );
                }
            }
            if vals.iter().any(|x| !x.is_finite() || *x < 0.0) {
                return self.err(
                    span(v),
                    "frequency.values_hz",
                    "frequencies must be finite and ≥ 0",
                );
            }
            return Ok(FrequencyGrid::Values(vals.clone()));
        }
        let (Some(start), Some(stop), Some(points)) = (&f.start_hz, &f.stop_hz, &f.points) else {
            return self.err(
                0..0,
                "frequency",
                "expected `grid = \"thesis\"`, `values_hz = [...]`, or all of start_hz, stop_hz, points",
            );
        };
        check_band(*start.get_ref(), *stop.get_ref())
            .or_else(|m| self.err(span(start), "frequency.start_hz", m))?;
        let n = *points.get_ref();
        if n < 2 {
            return self.err(
                span(points),
                "frequency.points",
                format!("expected at least 2 points, found {n}"),
            );
        }
        let n = n as usize;
        let spacing = f
            .spacing
            .as_ref()
            .map(|s| s.get_ref().as_str())
            .unwrap_or("linear");
        match spacing {
            "linear" => Ok(FrequencyGrid::Linear {
                start_hz: *start.get_ref(),
                stop_hz: *stop.get_ref(),
                points: n,
            }),
            "log" => {
                if *start.get_ref() <= 0.0 {
                    return self.err(
                        span(start),
                        "frequency.start_hz",
                        "a log grid needs start_hz > 0",
                    );
                }
                Ok(FrequencyGrid::Log {
                    start_hz: *start.get_ref(),
                    stop_hz: *stop.get_ref(),
                    points: n,
                })
            }
            other => self.err(
                f.spacing.as_ref().map(span).unwrap_or(0..0),
                "frequency.spacing",
                format!("unknown spacing `{other}`: expected \"linear\" or \"log\""),
            ),
        }
    }

    fn summary_case(&self, cases: &[DampingCase]) -> Result<usize> {
        let Some(name) = self
            .file
            .summary
            .as_ref()
            .and_then(|s| s.damping_case.as_ref())
        else {
            return Ok(0);
        };
        self.loc.case(cases, name, "summary.damping_case")
    }

    fn decoupled(&self, net: &Network) -> Result<Vec<DecoupledEstimate>> {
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

    fn bounce_pitch(&self, net: &Network) -> Result<Vec<BouncePitchEstimate>> {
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
