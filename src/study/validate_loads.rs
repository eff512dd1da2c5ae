//! `[[load_cases]]` and force outputs: the excitations beside `[excitation]` (an engine
//! order's out-of-balance force, a pitch moment; a road in [`super::validate_road`]) and the
//! outputs that sum the forces some connectors carry (issue 10).
//!
//! Neighbours: uses `model`, `study::schema`, `study::validator`; used by `study::validate`,
//! `study::validate_network`.

use std::collections::HashSet;

use toml::Spanned;

use super::schema::{LoadCaseSpec, OutputSpec};
use super::validator::{span, Result, Validator};
use crate::model::{
    Attachment, BodyKind, ConnectorSet, Load, LoadCase, LoadPoint, Network, Probe, ProbeTarget,
    Quantity,
};

/// Most load cases a study may declare (each is a right-hand side of every solve).
const MAX_LOAD_CASES: usize = 32;

impl Validator<'_> {
    /// The default load case (`[excitation]`, named `excitation`) and every `[[load_cases]]`.
    pub(super) fn load_cases(&self, net: &Network, load: &Load) -> Result<Vec<LoadCase>> {
        let specs = &self.file.load_cases;
        if specs.len() > MAX_LOAD_CASES {
            return self.err(
                span(&specs[MAX_LOAD_CASES].name),
                "load_cases",
                format!(
                    "expected at most {MAX_LOAD_CASES} load cases, found {}",
                    specs.len()
                ),
            );
        }
        let mut seen = HashSet::from(["excitation".to_string()]);
        let mut out = vec![LoadCase::from_excitation(load)];
        for (i, spec) in specs.iter().enumerate() {
            let name = self.identifier(&spec.name, &format!("load_cases[{i}].name"))?;
            if !seen.insert(name.clone()) {
                return self.err(
                    span(&spec.name),
                    &format!("load_cases[{i}].name"),
                    format!(
                        "duplicate load case `{name}` (`excitation` is the name of [excitation])"
                    ),
                );
            }
            out.push(self.load_case(net, spec, name)?);
        }
        Ok(out)
    }

    fn load_case(&self, net: &Network, spec: &LoadCaseSpec, name: String) -> Result<LoadCase> {
        let key = format!("load_cases.{name}");
        match spec.kind.as_ref().map(|k| k.get_ref().as_str()) {
            None | Some("force") => {}
            Some("road") => return self.road_case(net, spec, name, &key),
            Some(other) => {
                let at = spec.kind.as_ref().map(span).unwrap_or(0..0);
                return self.err(
                    at,
                    &format!("{key}.kind"),
                    format!(
                        "unknown load case kind `{other}`: expected \"force\" (a force or \
                         moment on a body, the default) or \"road\" (the tyres' ground ends \
                         moved by a road profile)"
                    ),
                );
            }
        }
        for (field, present) in [
            ("tyres", spec.tyres.as_ref().map(span)),
            ("speed_mph", spec.speed_mph.as_ref().map(span)),
            ("speed_kmh", spec.speed_kmh.as_ref().map(span)),
            ("wheelbase", spec.wheelbase.as_ref().map(span)),
        ] {
            if let Some(at) = present {
                return self.err(
                    at,
                    &format!("{key}.{field}"),
                    "this key belongs to a road load case: add `kind = \"road\"`",
                );
            }
        }
        let Some(body) = &spec.body else {
            return self.err(
                span(&spec.name),
                &format!("{key}.body"),
                "a force load case needs `body`, the body it pushes (or `kind = \"road\"`), \
                 found none",
            );
        };
        let Some(force_spec) = &spec.force else {
            return self.err(
                span(&spec.name),
                &format!("{key}.force"),
                "expected force = <amplitude at reference_hz>, found none",
            );
        };
        let point = self.load_point(net, spec, body, &key)?;
        let force = self.finite(force_spec, &format!("{key}.force"))?;
        if force == 0.0 {
            return self.err(
                span(force_spec),
                &format!("{key}.force"),
                "expected a non-zero amplitude, found 0",
            );
        }
        if let Some(m) = super::magnitude::out_of_range(force, true) {
            return self.err(span(force_spec), &format!("{key}.force"), m);
        }
        let exponent = match &spec.exponent {
            Some(e) => self.finite(e, &format!("{key}.exponent"))?,
            None => 0.0,
        };
        let reference_hz = match (&spec.reference_hz, &spec.exponent) {
            (Some(r), _) => self.positive(r, &format!("{key}.reference_hz"), "frequency (Hz)")?,
            (None, Some(e)) if exponent != 0.0 => {
                return self.err(
                    span(e),
                    &format!("{key}.reference_hz"),
                    "an `exponent` needs `reference_hz`, the frequency at which the amplitude \
                     is `force`: expected reference_hz = <Hz>, found none",
                );
            }
            _ => 1.0,
        };
        let band_hz = self.order_band(spec, &key)?;
        Ok(LoadCase {
            name,
            description: spec.description.clone(),
            point,
            force,
            reference_hz,
            exponent,
            band_hz,
        })
    }

    fn load_point(
        &self,
        net: &Network,
        spec: &LoadCaseSpec,
        body: &Spanned<String>,
        key: &str,
    ) -> Result<LoadPoint> {
        let dof = spec
            .dof
            .as_ref()
            .map(|d| d.get_ref().as_str())
            .unwrap_or("z");
        match dof {
            "z" => {
                let at = self.attachment(
                    net,
                    body,
                    spec.x.as_ref(),
                    &format!("{key}.body"),
                    &format!("{key}.x"),
                )?;
                if at == Attachment::Ground {
                    return self.err(
                        span(body),
                        &format!("{key}.body"),
                        "a force on ground moves nothing",
                    );
                }
                Ok(LoadPoint::Force(at))
            }
            "pitch" => {
                let body_index = self.body_ref(net, body, &format!("{key}.body"))?;
                if matches!(net.bodies[body_index].kind, BodyKind::Point { .. }) {
                    return self.err(
                        span(body),
                        &format!("{key}.dof"),
                        format!(
                            "`{}` is a point mass: a moment on it moves nothing",
                            net.bodies[body_index].name
                        ),
                    );
                }
                if let Some(x) = &spec.x {
                    return self.err(span(x), &format!("{key}.x"), "a moment has no station");
                }
                Ok(LoadPoint::Moment(body_index))
            }
            other => {
                let d = spec.dof.as_ref().map(span).unwrap_or(0..0);
                self.err(
                    d,
                    &format!("{key}.dof"),
                    format!(
                        "unknown DOF `{other}`: expected \"z\" (a force) or \"pitch\" (a moment)"
                    ),
                )
            }
        }
    }

    /// Each frequency-dependent load case's amplitude `force · (f / reference_hz)^exponent`
    /// within the magnitude range at the ends of `grid` and of its own engine-order band: an
    /// exponent of 500 underflowed to 5e-320 and the job then refused to draw the result,
    /// though `check` had passed the study.
    pub(super) fn load_amplitudes(&self, cases: &[LoadCase], grid: &[f64]) -> Result<()> {
        for (case, spec) in cases.iter().skip(1).zip(&self.file.load_cases) {
            if case.exponent == 0.0 {
                continue;
            }
            let ends = [grid.first(), grid.last()].into_iter().flatten().copied();
            let band = case.band_hz.map(|(lo, hi)| [lo, hi]).into_iter().flatten();
            // A positive exponent gives an exact zero at 0 Hz, which is no overflow.
            for f in ends.chain(band).filter(|&f| f > 0.0 || case.exponent < 0.0) {
                let a = case.force * (f / case.reference_hz).powf(case.exponent);
                let bad = !a.is_finite() || super::magnitude::out_of_range(a, true).is_some();
                if bad {
                    let at = spec.exponent.as_ref().map_or(span(&spec.name), span);
                    return self.err(
                        at,
                        &format!("load_cases.{}.exponent", case.name),
                        format!(
                            "the amplitude force · (f / reference_hz)^exponent = {} · ({f} / {})^{} \
                             is {a:e} at {f} Hz, a frequency the study computes: expected a \
                             magnitude from {:e} up to {:e}",
                            case.force,
                            case.reference_hz,
                            case.exponent,
                            super::magnitude::MAGNITUDE_RANGE.0,
                            super::magnitude::MAGNITUDE_RANGE.1
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// `order` and `rpm = [idle, max]` → the band order · rpm / 60 Hz.
    fn order_band(&self, spec: &LoadCaseSpec, key: &str) -> Result<Option<(f64, f64)>> {
        match (&spec.order, &spec.rpm) {
            (None, None) => Ok(None),
            (Some(o), Some(r)) => {
                let order = self.positive(o, &format!("{key}.order"), "engine order")?;
                let rpm = r.get_ref();
                let ok = rpm.len() == 2
                    && rpm.iter().all(|v| v.is_finite() && *v > 0.0)
                    && rpm[0] < rpm[1];
                if !ok {
                    return self.err(
                        span(r),
                        &format!("{key}.rpm"),
                        format!(
                            "expected [idle, maximum] engine speeds in rev/min, positive and \
                             ascending, found {rpm:?}"
                        ),
                    );
                }
                for (v, what) in rpm.iter().zip(["idle", "maximum"]) {
                    if let Some(m) = super::magnitude::out_of_range(*v, true) {
                        return self.err(span(r), &format!("{key}.rpm"), format!("{what}: {m}"));
                    }
                }
                let band = (order * rpm[0] / 60.0, order * rpm[1] / 60.0);
                super::grid::check_band(band.0, band.1).or_else(|m| {
                    self.err(
                        span(o),
                        &format!("{key}.order"),
                        format!(
                            "the band order · rpm / 60 = {} to {} Hz: {m}",
                            band.0, band.1
                        ),
                    )
                })?;
                Ok(Some(band))
            }
            (Some(o), None) => self.err(
                span(o),
                &format!("{key}.rpm"),
                "an `order` needs `rpm = [idle, maximum]` (rev/min), found none",
            ),
            (None, Some(r)) => self.err(
                span(r),
                &format!("{key}.order"),
                "`rpm` needs the engine `order` it excites (2 for a four-cylinder's secondary \
                 force), found none",
            ),
        }
    }

    /// A `quantity = "force"` output: the connectors it sums, each named.
    pub(super) fn force_output(
        &self,
        net: &Network,
        o: &OutputSpec,
        name: String,
        key: &str,
    ) -> Result<Probe> {
        for (field, present) in [
            ("body", o.body.as_ref().map(span)),
            ("x", o.x.as_ref().map(span)),
            ("dof", o.dof.as_ref().map(span)),
            ("relative_to", o.relative_to.as_ref().map(span)),
        ] {
            if let Some(at) = present {
                return self.err(
                    at,
                    &format!("{key}.{field}"),
                    "a force output is located by its `connectors`: remove this key",
                );
            }
        }
        let Some(list) = &o.connectors else {
            return self.err(
                span(&o.name),
                &format!("{key}.connectors"),
                "a force output needs `connectors = [...]`, the connectors whose forces it sums",
            );
        };
        if list.get_ref().is_empty() {
            return self.err(
                span(list),
                &format!("{key}.connectors"),
                "expected at least one connector, found none",
            );
        }
        let mut indices = Vec::new();
        for c in list.get_ref() {
            let j = self.connector_ref(net, c, &format!("{key}.connectors"))?;
            if indices.contains(&j) {
                return self.err(
                    span(c),
                    &format!("{key}.connectors"),
                    format!("`{}` is listed twice", c.get_ref()),
                );
            }
            indices.push(j);
        }
        let Some(set) = ConnectorSet::of(&indices) else {
            return self.err(
                span(list),
                &format!("{key}.connectors"),
                format!(
                    "force outputs reach only the first {} connectors of a study",
                    ConnectorSet::CAPACITY
                ),
            );
        };
        Ok(Probe {
            name,
            target: ProbeTarget::Force(set),
            quantity: Quantity::Force,
        })
    }
}
