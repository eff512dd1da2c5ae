//! Validation of the optimisation sections into a [`Problem`]: variables, constraints,
//! method, carpet and Pareto, each error at the offending value's line:column.

use std::collections::HashSet;

use toml::Spanned;

use super::schema::{
    ConstraintKindSpec, ConstraintSpec, RawOptimisation, ScaleSpec, TargetSpec, VariableSpec,
};
use super::{span, Context, Result};
use crate::model::Probe;
use crate::optimise::problem::{
    Algorithm, Carpet, Constraint, ConstraintKind, Method, Objective, Pareto, Problem, Target,
    Variable,
};
use crate::optimise::problem::{DEFAULT_STARTS, MAX_STARTS};

impl Context<'_> {
    fn target(&self, v: &VariableSpec, key: &str) -> Result<Target> {
        let at = span(&v.target);
        Ok(match v.target.get_ref() {
            TargetSpec::StiffnessScale => Target::StiffnessScale(self.connectors(
                &v.connectors,
                at,
                &format!("{key}.connectors"),
            )?),
            TargetSpec::Damping => {
                Target::Damping(self.connectors(&v.connectors, at, &format!("{key}.connectors"))?)
            }
            TargetSpec::AddedDamping => Target::AddedDamping(self.connectors(
                &v.connectors,
                at,
                &format!("{key}.connectors"),
            )?),
            TargetSpec::DampingFactor => {
                let Some(e) = &v.estimate else {
                    return self.err(
                        at,
                        key,
                        "target \"damping_factor\" needs `estimate` (a [[decoupled]] name)",
                    );
                };
                let estimate = self.estimate(e, &format!("{key}.estimate"))?;
                let connectors =
                    self.connectors(&v.connectors, at, &format!("{key}.connectors"))?;
                for (c, n) in connectors.iter().zip(&v.connectors) {
                    if !self.decoupled[estimate].connectors.contains(c) {
                        return self.err(
                            span(n),
                            &format!("{key}.connectors"),
                            format!(
                                "`{}` is not one of estimate `{}`'s connectors",
                                n.get_ref(),
                                self.decoupled[estimate].name
                            ),
                        );
                    }
                }
                Target::DampingFactor {
                    estimate,
                    connectors,
                }
            }
            TargetSpec::SeriesStiffness => {
                let cs =
                    self.connectors(&v.connectors, at.clone(), &format!("{key}.connectors"))?;
                if *v.lower.get_ref() <= 0.0 {
                    return self.err(
                        span(&v.lower),
                        &format!("{key}.lower"),
                        format!(
                            "expected an end-bush stiffness > 0 ({}), found {}",
                            self.units.stiffness(),
                            v.lower.get_ref()
                        ),
                    );
                }
                if v.as_built.is_none() {
                    if let Some(&c) = cs.iter().find(|&&c| {
                        self.network.connectors[c]
                            .damping
                            .series_stiffness
                            .is_none()
                    }) {
                        return self.err(
                            at,
                            &format!("{key}.as_built"),
                            format!(
                                "connector `{}` has no end bushes as built: give its damping as \
                                 {{ rate, series_stiffness }} or this variable an `as_built`",
                                self.network.connectors[c].name
                            ),
                        );
                    }
                }
                Target::SeriesStiffness(cs)
            }
            TargetSpec::Path => {
                let Some(p) = &v.path else {
                    return self.err(at, key, "target \"path\" needs `path`");
                };
                Target::Path(self.path(p, &format!("{key}.path"))?)
            }
        })
    }

    fn variable(&self, v: &VariableSpec) -> Result<Variable> {
        let key = format!("variables.{}", v.name.get_ref());
        let target = self.target(v, &key)?;
        let lower = *v.lower.get_ref();
        let upper = *v.upper.get_ref();
        if !lower.is_finite() || !upper.is_finite() {
            return self.err(
                span(&v.lower),
                &format!("{key}.lower"),
                "bounds must be finite",
            );
        }
        if lower >= upper {
            return self.err(
                span(&v.lower),
                &format!("{key}.lower"),
                format!("inverted bounds: lower {lower} is not below upper {upper}"),
            );
        }
        let log = match v.scale.as_ref().map_or(ScaleSpec::Linear, |s| *s.get_ref()) {
            ScaleSpec::Linear => false,
            ScaleSpec::Log => {
                if lower <= 0.0 {
                    return self.err(
                        span(&v.lower),
                        &format!("{key}.lower"),
                        "a log-scale variable needs lower > 0",
                    );
                }
                true
            }
        };
        let start = match &v.start {
            Some(s) => {
                let x = *s.get_ref();
                if !(lower..=upper).contains(&x) {
                    return self.err(
                        span(s),
                        &format!("{key}.start"),
                        format!("start {x} is outside the bounds [{lower}, {upper}]"),
                    );
                }
                Some(x)
            }
            None => None,
        };
        let values = match &v.values {
            Some(vals) => {
                let list = vals.get_ref();
                if list.is_empty() {
                    return self.err(span(vals), &format!("{key}.values"), "empty list of values");
                }
                if let Some(x) = list.iter().find(|x| !(lower..=upper).contains(*x)) {
                    return self.err(
                        span(vals),
                        &format!("{key}.values"),
                        format!("value {x} is outside the bounds [{lower}, {upper}]"),
                    );
                }
                Some(list.clone())
            }
            None => None,
        };
        let as_built = match &v.as_built {
            Some(a) if a.get_ref().is_finite() => Some(*a.get_ref()),
            Some(a) => {
                return self.err(
                    span(a),
                    &format!("{key}.as_built"),
                    "expected a finite number",
                )
            }
            None => None,
        };
        Ok(Variable {
            name: v.name.get_ref().clone(),
            target,
            lower,
            upper,
            start,
            log,
            values,
            as_built,
            unit: v.unit.clone(),
        })
    }

    /// A finite number field of constraint `c`.
    fn need(
        &self,
        c: &ConstraintSpec,
        key: &str,
        v: &Option<Spanned<f64>>,
        field: &str,
    ) -> Result<f64> {
        match v {
            Some(x) if x.get_ref().is_finite() => Ok(*x.get_ref()),
            Some(x) => self.err(
                span(x),
                &format!("{key}.{field}"),
                "expected a finite number",
            ),
            None => self.err(span(&c.kind), key, format!("missing field `{field}`")),
        }
    }

    fn constraint_band(&self, c: &ConstraintSpec, key: &str) -> Result<(f64, f64)> {
        match &c.band_hz {
            Some(b) => self.band(b, &format!("{key}.band_hz")),
            None => self.err(span(&c.kind), key, "missing field `band_hz`"),
        }
    }

    fn positive_limit(&self, c: &ConstraintSpec, key: &str) -> Result<f64> {
        let l = self.need(c, key, &c.limit, "limit")?;
        if l <= 0.0 {
            return self.err(
                c.limit.as_ref().map(span).unwrap_or(0..0),
                &format!("{key}.limit"),
                "the limit must be > 0",
            );
        }
        Ok(l)
    }

    /// Engine travel, connector deflection or tyre load: one response constraint per listed
    /// connector, on its deflection (× its rate for a tyre load).
    fn deflection_constraints(
        &self,
        c: &ConstraintSpec,
        key: &str,
        name: &str,
    ) -> Result<Vec<Constraint>> {
        let connectors =
            self.connectors(&c.connectors, span(&c.kind), &format!("{key}.connectors"))?;
        let band_hz = self.constraint_band(c, key)?;
        let limit = self.positive_limit(c, key)?;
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
                        limit,
                        load_case,
                    },
                }
            })
            .collect())
    }

    fn constraint(&self, c: &ConstraintSpec) -> Result<Vec<Constraint>> {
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
                Ok(vec![Constraint {
                    name,
                    kind: ConstraintKind::Response {
                        probe: self.outputs[output].clone(),
                        factor: 1.0,
                        band_hz,
                        limit: self.positive_limit(c, &key)?,
                        load_case,
                    },
                }])
            }
            ConstraintKindSpec::DampingFactor => {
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
                if idle_hz <= 0.0 || ratio <= 0.0 {
                    return self.err(span(&c.kind), &key, "idle_hz and ratio must be > 0");
                }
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

    fn variable_ref(&self, vars: &[Variable], s: &Spanned<String>, key: &str) -> Result<usize> {
        vars.iter()
            .position(|v| &v.name == s.get_ref())
            .map_or_else(
                || self.err(span(s), key, format!("unknown variable `{}`", s.get_ref())),
                Ok,
            )
    }

    fn objective(&self, raw: &RawOptimisation) -> Result<Objective> {
        let Some(obj) = raw.objective else {
            return self.err(
                0..0,
                "objective",
                "missing [objective] section (output, band_hz)",
            );
        };
        let case = match &obj.case {
            Some(c) => self.case(c, "objective.case")?,
            None => self.summary_case,
        };
        Ok(Objective {
            measure: self.measure(obj, "objective")?,
            case,
        })
    }

    fn method(&self, raw: &RawOptimisation) -> Result<Method> {
        Ok(match raw.method {
            Some(m) => {
                let algorithm = match &m.algorithm {
                    Some(a) => Algorithm::from(*a.get_ref()),
                    None => Algorithm::Sqp,
                };
                let tolerance = match &m.tolerance {
                    Some(t) if t.get_ref().is_finite() && *t.get_ref() > 0.0 => *t.get_ref(),
                    Some(t) => {
                        return self.err(
                            span(t),
                            "method.tolerance",
                            "expected a positive tolerance",
                        )
                    }
                    None => 1e-4,
                };
                let max_iterations = match &m.max_iterations {
                    Some(n) if *n.get_ref() >= 1 => *n.get_ref() as usize,
                    Some(n) => {
                        return self.err(span(n), "method.max_iterations", "expected at least 1")
                    }
                    None => 100,
                };
                let seed = match &m.seed {
                    Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
                    Some(s) => return self.err(span(s), "method.seed", "expected a seed ≥ 0"),
                    None => 1968,
                };
                let starts = match &m.starts {
                    Some(n) if (1..=MAX_STARTS as i64).contains(n.get_ref()) => {
                        *n.get_ref() as usize
                    }
                    Some(n) => {
                        return self.err(
                            span(n),
                            "method.starts",
                            format!("expected 1 to {MAX_STARTS} starts, found {}", n.get_ref()),
                        )
                    }
                    None => DEFAULT_STARTS,
                };
                let cross_checks = m
                    .cross_checks
                    .iter()
                    .map(|c| Algorithm::from(*c.get_ref()))
                    .collect();
                Method {
                    algorithm,
                    tolerance,
                    max_iterations,
                    seed,
                    starts,
                    cross_checks,
                }
            }
            None => Method {
                algorithm: Algorithm::Sqp,
                tolerance: 1e-4,
                max_iterations: 100,
                seed: 1968,
                starts: DEFAULT_STARTS,
                cross_checks: Vec::new(),
            },
        })
    }

    fn carpet(&self, raw: &RawOptimisation, variables: &[Variable]) -> Result<Option<Carpet>> {
        Ok(match raw.carpet {
            Some(c) => {
                let x = self.variable_ref(variables, &c.x, "carpet.x")?;
                let y = self.variable_ref(variables, &c.y, "carpet.y")?;
                if x == y {
                    return self.err(
                        span(&c.y),
                        "carpet.y",
                        "carpet axes must be two different variables",
                    );
                }
                let resolution = match &c.resolution {
                    Some(r) if (2..=400).contains(r.get_ref()) => *r.get_ref() as usize,
                    Some(r) => {
                        return self.err(
                            span(r),
                            "carpet.resolution",
                            "expected 2 to 400 points per axis",
                        )
                    }
                    None => 25,
                };
                Some(Carpet { x, y, resolution })
            }
            None => None,
        })
    }

    fn pareto(&self, raw: &RawOptimisation) -> Result<Option<Pareto>> {
        Ok(match raw.pareto {
            Some(p) => {
                let points = match &p.points {
                    Some(n) if (2..=2000).contains(n.get_ref()) => *n.get_ref() as usize,
                    Some(n) => {
                        return self.err(span(n), "pareto.points", "expected 2 to 2000 points")
                    }
                    None => 41,
                };
                Some(Pareto {
                    comfort: self.measure(&p.comfort, "pareto.comfort")?,
                    safety: self.measure(&p.safety, "pareto.safety")?,
                    points,
                })
            }
            None => None,
        })
    }

    pub(in crate::study) fn validate(&self, raw: &RawOptimisation) -> Result<Option<Problem>> {
        if raw.variables.is_empty() {
            if raw.objective.is_some()
                || !raw.constraints.is_empty()
                || raw.carpet.is_some()
                || raw.pareto.is_some()
                || raw.robust.is_some()
            {
                return self.err(
                    0..0,
                    "variables",
                    "an optimisation needs at least one [[variables]] entry",
                );
            }
            return Ok(None);
        }
        let mut seen = HashSet::new();
        let mut variables = Vec::new();
        for (i, v) in raw.variables.iter().enumerate() {
            if !seen.insert(v.name.get_ref().clone()) {
                return self.err(
                    span(&v.name),
                    &format!("variables[{i}].name"),
                    format!("`{}` is defined twice", v.name.get_ref()),
                );
            }
            variables.push(self.variable(v)?);
        }
        let objective = self.objective(raw)?;
        let mut seen = HashSet::new();
        let mut constraints = Vec::new();
        for c in raw.constraints {
            if !seen.insert(c.name.get_ref().clone()) {
                return self.err(
                    span(&c.name),
                    "constraints.name",
                    format!("`{}` is defined twice", c.name.get_ref()),
                );
            }
            constraints.extend(self.constraint(c)?);
        }
        let method = self.method(raw)?;
        if method.algorithm == Algorithm::Grid || method.cross_checks.contains(&Algorithm::Grid) {
            if let Some((i, _)) = variables
                .iter()
                .enumerate()
                .find(|(_, v)| v.values.is_none())
            {
                return self.err(
                    span(&raw.variables[i].name),
                    &format!("variables.{}.values", variables[i].name),
                    "the grid method needs `values` on every variable",
                );
            }
        }
        let carpet = self.carpet(raw, &variables)?;
        let pareto = self.pareto(raw)?;
        let robust = self.robust(raw.robust, &variables, objective.case)?;
        Ok(Some(Problem {
            variables,
            objective,
            constraints,
            method,
            carpet,
            pareto,
            robust,
        }))
    }
}
