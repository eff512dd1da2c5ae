//! Validation of `[[constraints]]` into [`Constraint`]s: each kind's required keys, the
//! response measure (peak, rms) and its limit (absolute or relative to the as-built car), each
//! error at the offending value's line:column. Variables, objective and method are in
//! `validate`.

use toml::Spanned;

use super::schema::{ConstraintKindSpec, ConstraintSpec};
use super::{span, Context, Result};
use crate::model::Probe;
use crate::optimise::problem::{Constraint, ConstraintKind, LimitBasis, MeasureKind};

impl Context<'_> {
    /// A positive number field of constraint `c`, within the study's magnitude range (a
    /// damping factor `min = -0.0` or an `idle_hz` of 1e-300 is divided by).
    pub(super) fn need(
        &self,
        c: &ConstraintSpec,
        key: &str,
        v: &Option<Spanned<f64>>,
        field: &str,
    ) -> Result<f64> {
        match v {
            Some(x) => self
                .loc
                .positive(x, &format!("{key}.{field}"), &format!("`{field}`")),
            None => self.err(span(&c.kind), key, format!("missing field `{field}`")),
        }
    }

    pub(super) fn constraint_band(&self, c: &ConstraintSpec, key: &str) -> Result<(f64, f64)> {
        match &c.band_hz {
            Some(b) => self.band(b, &format!("{key}.band_hz")),
            None => self.err(span(&c.kind), key, "missing field `band_hz`"),
        }
    }

    /// A response constraint's limit: exactly one of `limit` (> 0, the quantity's units),
    /// `limit_relative_to_as_built` (a ratio > 0) and `limit_relative_to_as_built_db` (dB,
    /// amplitude: ratio = 10^(dB/20)). A relative limit is resolved against the as-built
    /// design once the whole study is read.
    pub(super) fn response_limit(
        &self,
        c: &ConstraintSpec,
        key: &str,
    ) -> Result<(f64, LimitBasis)> {
        const KEYS: [&str; 3] = [
            "limit",
            "limit_relative_to_as_built",
            "limit_relative_to_as_built_db",
        ];
        let given: Vec<(&str, &Spanned<f64>)> = KEYS
            .iter()
            .zip([
                &c.limit,
                &c.limit_relative_to_as_built,
                &c.limit_relative_to_as_built_db,
            ])
            .filter_map(|(k, v)| v.as_ref().map(|v| (*k, v)))
            .collect();
        let (field, value) = match given.as_slice() {
            [one] => *one,
            [] => {
                return self.err(
                    span(&c.kind),
                    key,
                    "missing limit: give exactly one of `limit`, `limit_relative_to_as_built` \
                     (ratio, 1.0 = no worse than as built) or `limit_relative_to_as_built_db`",
                )
            }
            [(a, _), (b, second), ..] => {
                return self.err(
                    span(second),
                    &format!("{key}.{b}"),
                    format!(
                        "expected exactly one of `limit`, `limit_relative_to_as_built`, \
                         `limit_relative_to_as_built_db`; found `{a}` and `{b}`"
                    ),
                )
            }
        };
        let x = *value.get_ref();
        let at = span(value);
        let fkey = format!("{key}.{field}");
        if !x.is_finite() {
            return self.err(at, &fkey, format!("expected a finite number, found {x}"));
        }
        // A limit is divided by (the normalised constraint value / limit − 1): 1e-300 passes
        // "> 0" and overflows.
        if field != "limit_relative_to_as_built_db" && x > 0.0 {
            if let Some(m) = crate::study::magnitude::out_of_range(x, true) {
                return self.err(at, &fkey, m);
            }
        }
        match field {
            "limit" if x > 0.0 => Ok((x, LimitBasis::Absolute)),
            "limit" => self.err(at, &fkey, format!("expected a limit > 0, found {x}")),
            "limit_relative_to_as_built" if x > 0.0 && x <= 1e6 => Ok((
                f64::NAN,
                LimitBasis::RelativeToAsBuilt {
                    ratio: x,
                    db: None,
                    as_built_value: f64::NAN,
                },
            )),
            "limit_relative_to_as_built" => self.err(
                at,
                &fkey,
                format!("expected a ratio to the as-built value in (0, 1e6], found {x}"),
            ),
            _ if x.abs() <= 120.0 => Ok((
                f64::NAN,
                LimitBasis::RelativeToAsBuilt {
                    ratio: 10f64.powf(x / 20.0),
                    db: Some(x),
                    as_built_value: f64::NAN,
                },
            )),
            _ => self.err(
                at,
                &fkey,
                format!("expected a margin in dB between −120 and 120, found {x}"),
            ),
        }
    }

    /// A response constraint's measure: `peak` (default) or `rms`.
    pub(super) fn response_measure(&self, c: &ConstraintSpec, key: &str) -> Result<MeasureKind> {
        match &c.measure {
            None => Ok(MeasureKind::Peak),
            Some(m) => match MeasureKind::from(*m.get_ref()) {
                MeasureKind::WeightedRms => self.err(
                    span(m),
                    &format!("{key}.measure"),
                    "expected \"peak\" or \"rms\" for a constraint, found \"weighted_rms\"",
                ),
                k => Ok(k),
            },
        }
    }

    /// Keys only a response constraint reads, refused on a scalar one.
    pub(super) fn refuse_response_keys(&self, c: &ConstraintSpec, key: &str) -> Result<()> {
        let spans = [
            ("measure", c.measure.as_ref().map(span)),
            (
                "limit_relative_to_as_built",
                c.limit_relative_to_as_built.as_ref().map(span),
            ),
            (
                "limit_relative_to_as_built_db",
                c.limit_relative_to_as_built_db.as_ref().map(span),
            ),
        ];
        for (field, at) in spans {
            if let Some(at) = at {
                return self.err(
                    at,
                    &format!("{key}.{field}"),
                    "only a response constraint (engine_travel, connector_deflection, \
                     tyre_load, output) takes this key",
                );
            }
        }
        Ok(())
    }

    /// Engine travel, connector deflection or tyre load: one response constraint per listed
    /// connector, on its deflection (× its rate for a tyre load).
    pub(super) fn deflection_constraints(
        &self,
        c: &ConstraintSpec,
        key: &str,
        name: &str,
    ) -> Result<Vec<Constraint>> {
        let connectors =
            self.connectors(&c.connectors, span(&c.kind), &format!("{key}.connectors"))?;
        let band_hz = self.constraint_band(c, key)?;
        let (limit, basis) = self.response_limit(c, key)?;
        let measure = self.response_measure(c, key)?;
        let load_case = self.load_case(c.load_case.as_ref(), &format!("{key}.load_case"))?;
        let force = *c.kind.get_ref() == ConstraintKindSpec::TyreLoad;
        Ok(connectors
            .iter()
            .map(|&j| {
                let conn = &self.network.connectors[j];
                Constraint {
                    name: if connectors.len() == 1 {
                        name.to_string()
                    } else {
                        format!("{name}.{}", conn.name)
                    },
                    kind: ConstraintKind::Response {
                        probe: Probe {
                            name: format!("{}_deflection", conn.name),
                            target: crate::model::ProbeTarget::Relative(conn.a, conn.b),
                            quantity: crate::model::Quantity::Displacement,
                        },
                        factor: if force { conn.stiffness } else { 1.0 },
                        band_hz,
                        measure,
                        limit,
                        basis,
                        load_case,
                    },
                }
            })
            .collect())
    }

    pub(super) fn constraint(&self, c: &ConstraintSpec) -> Result<Vec<Constraint>> {
        let name = c.name.get_ref().clone();
        let key = format!("constraints.{name}");
        match *c.kind.get_ref() {
            ConstraintKindSpec::EngineTravel
            | ConstraintKindSpec::ConnectorDeflection
            | ConstraintKindSpec::TyreLoad => self.deflection_constraints(c, &key, &name),
            ConstraintKindSpec::Output => {
                let Some(o) = &c.output else {
                    return self.err(span(&c.kind), &key, "missing field `output`");
                };
                let output = self.output(o, &format!("{key}.output"))?;
                let load_case =
                    self.load_case(c.load_case.as_ref(), &format!("{key}.load_case"))?;
                let band_hz = match (&c.band_hz, self.load_cases[load_case].band_hz) {
                    (None, Some(band)) => band,
                    _ => self.constraint_band(c, &key)?,
                };
                let (limit, basis) = self.response_limit(c, &key)?;
                Ok(vec![Constraint {
                    name,
                    kind: ConstraintKind::Response {
                        probe: self.outputs[output].clone(),
                        factor: 1.0,
                        band_hz,
                        measure: self.response_measure(c, &key)?,
                        limit,
                        basis,
                        load_case,
                    },
                }])
            }
            ConstraintKindSpec::DampingFactor => {
                self.refuse_response_keys(c, &key)?;
                let Some(e) = &c.estimate else {
                    return self.err(span(&c.kind), &key, "missing field `estimate`");
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let min = c
                    .min
                    .as_ref()
                    .map(|_| self.need(c, &key, &c.min, "min"))
                    .transpose()?;
                let max = c
                    .max
                    .as_ref()
                    .map(|_| self.need(c, &key, &c.max, "max"))
                    .transpose()?;
                if min.is_none() && max.is_none() {
                    return self.err(span(&c.kind), &key, "give `min`, `max` or both");
                }
                if let (Some(a), Some(b)) = (min, max) {
                    if a >= b {
                        return self.err(
                            c.min.as_ref().map(span).unwrap_or(0..0),
                            &format!("{key}.min"),
                            format!("inverted range: min {a} ≥ max {b}"),
                        );
                    }
                }
                Ok(vec![Constraint {
                    name,
                    kind: ConstraintKind::DampingFactor { estimate, min, max },
                }])
            }
            ConstraintKindSpec::Isolation => {
                self.refuse_response_keys(c, &key)?;
                let Some(e) = &c.estimate else {
                    return self.err(span(&c.kind), &key, "missing field `estimate`");
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let idle_hz = self.need(c, &key, &c.idle_hz, "idle_hz")?;
                let ratio = c
                    .ratio
                    .as_ref()
                    .map(|_| self.need(c, &key, &c.ratio, "ratio"))
                    .transpose()?
                    .unwrap_or(0.7);
                Ok(vec![Constraint {
                    name,
                    kind: ConstraintKind::Isolation {
                        estimate,
                        idle_hz,
                        ratio,
                    },
                }])
            }
        }
    }
}
