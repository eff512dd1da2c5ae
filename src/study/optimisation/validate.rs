//! Validation of the optimisation sections into a [`Problem`]: variables, objective and
//! method (constraints in `validate_constraints`, carpets and the front in `validate_views`),
//! each error at the offending value's line:column.

use std::collections::HashSet;

use toml::Spanned;

use super::schema::{ConstraintSpec, RawOptimisation, ScaleSpec, TargetSpec, VariableSpec};
use super::{span, Context, Result};
use crate::optimise::problem::{
    Algorithm, Constraint, ConstraintKind, LimitBasis, Method, Objective, ParameterPath, Problem,
    Target, Variable,
};
use crate::optimise::problem::{DEFAULT_MAX_STARTS, DEFAULT_STARTS, MAX_STARTS};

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
        for (x, at, bound) in [(lower, &v.lower, "lower"), (upper, &v.upper, "upper")] {
            if let Some(message) = crate::study::magnitude::out_of_range(x, false) {
                return self.err(span(at), &format!("{key}.{bound}"), message);
            }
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
            Some(a) if a.get_ref().is_finite() => {
                if let Some(message) = crate::study::magnitude::out_of_range(*a.get_ref(), false) {
                    return self.err(span(a), &format!("{key}.as_built"), message);
                }
                Some(*a.get_ref())
            }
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

    /// The last of `vars` drives no quantity an earlier one drives: two variables on one
    /// rate (a `stiffness_scale` and a `path` on one spring, a `damping` and an
    /// `added_damping` on one damper) are one direction of the search, twice.
    fn one_driver(&self, vars: &[Variable], spec: &VariableSpec, i: usize) -> Result<()> {
        let Some((last, earlier)) = vars.split_last() else {
            return Ok(());
        };
        let mine = driven(&last.target);
        for other in earlier {
            if let Some(q) = driven(&other.target).into_iter().find(|q| mine.contains(q)) {
                let what = match q {
                    Driven::Stiffness(c) => format!("the stiffness of `{}`", self.cname(c)),
                    Driven::Damping(c) => format!("the damping of `{}`", self.cname(c)),
                    Driven::Bushes(c) => format!("the end bushes of `{}`", self.cname(c)),
                    Driven::Other(_) => "the same model parameter".to_string(),
                };
                return self.err(
                    span(&spec.target),
                    &format!("variables[{i}].target"),
                    format!(
                        "`{}` drives {what}, which variable `{}` already drives: expected one \
                         variable per quantity",
                        last.name, other.name
                    ),
                );
            }
        }
        Ok(())
    }

    fn cname(&self, c: usize) -> &str {
        &self.network.connectors[c].name
    }

    pub(super) fn variable_ref(
        &self,
        vars: &[Variable],
        s: &Spanned<String>,
        key: &str,
    ) -> Result<usize> {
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
                    Some(t) => self.loc.positive(t, "method.tolerance", "tolerance")?,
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
                let max_starts = match &m.max_starts {
                    Some(n) if (starts as i64..=MAX_STARTS as i64).contains(n.get_ref()) => {
                        *n.get_ref() as usize
                    }
                    Some(n) => {
                        return self.err(
                            span(n),
                            "method.max_starts",
                            format!(
                                "expected a budget of {starts} (the starts) to {MAX_STARTS} \
                                 starts, found {}",
                                n.get_ref()
                            ),
                        )
                    }
                    None => DEFAULT_MAX_STARTS.max(starts),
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
                    max_starts,
                    cross_checks,
                }
            }
            None => Method {
                algorithm: Algorithm::Sqp,
                tolerance: 1e-4,
                max_iterations: 100,
                seed: 1968,
                starts: DEFAULT_STARTS,
                max_starts: DEFAULT_MAX_STARTS,
                cross_checks: Vec::new(),
            },
        })
    }

    pub(in crate::study) fn validate(&self, raw: &RawOptimisation) -> Result<Option<Problem>> {
        if raw.variables.is_empty() {
            if raw.objective.is_some()
                || !raw.constraints.is_empty()
                || !raw.carpets.is_empty()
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
            self.name(&v.name, &format!("variables[{i}].name"))?;
            if !seen.insert(v.name.get_ref().clone()) {
                return self.err(
                    span(&v.name),
                    &format!("variables[{i}].name"),
                    format!("`{}` is defined twice", v.name.get_ref()),
                );
            }
            variables.push(self.variable(v)?);
            self.one_driver(&variables, &raw.variables[i], i)?;
        }
        let objective = self.objective(raw)?;
        let mut seen = HashSet::new();
        let mut constraints = Vec::new();
        for (i, c) in raw.constraints.iter().enumerate() {
            self.name(&c.name, &format!("constraints[{i}].name"))?;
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
        let carpets = self.carpets(raw, &variables)?;
        let pareto = self.pareto(raw, &variables)?;
        let robust = self.robust(raw.robust, &variables, objective.case)?;
        Ok(Some(Problem {
            variables,
            objective,
            constraints,
            method,
            carpets,
            pareto,
            robust,
        }))
    }
}

/// Resolve the study's relative limits against its as-built design
/// ([`crate::optimise::evaluate::resolve_relative_limits`]); a singular as-built design or an
/// as-built value of zero (no ratio of it is a limit) is an error at the constraint's limit key.
pub(in crate::study) fn resolve_limits(
    loc: &super::Locator,
    specs: &[ConstraintSpec],
    study: &mut super::super::Study,
) -> Result<()> {
    let Some(mut problem) = study.optimisation.take() else {
        return Ok(());
    };
    let at = |name: &str| {
        let spec = specs.iter().find(|c| c.name.get_ref() == name);
        let field = spec.and_then(|c| {
            c.limit_relative_to_as_built
                .as_ref()
                .map(|v| ("limit_relative_to_as_built", span(v)))
                .or_else(|| {
                    c.limit_relative_to_as_built_db
                        .as_ref()
                        .map(|v| ("limit_relative_to_as_built_db", span(v)))
                })
        });
        field.map_or((String::from("limit"), 0..0), |(f, s)| (f.to_string(), s))
    };
    let relative: Vec<&Constraint> = problem
        .constraints
        .iter()
        .filter(|c| {
            matches!(
                c.kind,
                ConstraintKind::Response {
                    basis: LimitBasis::RelativeToAsBuilt { .. },
                    ..
                }
            )
        })
        .collect();
    if let Some(first) = relative.first() {
        let name = first
            .name
            .split('.')
            .next()
            .unwrap_or(&first.name)
            .to_string();
        if let Err(e) =
            crate::optimise::evaluate::resolve_relative_limits(study.baseline(), &mut problem)
        {
            let (field, s) = at(&name);
            return Err(loc.invalid(
                s,
                &format!("constraints.{name}.{field}"),
                format!(
                    "cannot evaluate the as-built design the relative limit is taken from: {e}"
                ),
            ));
        }
    }
    for c in &problem.constraints {
        if let ConstraintKind::Response {
            limit,
            basis: LimitBasis::RelativeToAsBuilt { as_built_value, .. },
            ..
        } = c.kind
        {
            if !(limit.is_finite() && limit > 0.0) {
                let name = c.name.split('.').next().unwrap_or(&c.name).to_string();
                let (field, s) = at(&name);
                return Err(loc.invalid(
                    s,
                    &format!("constraints.{name}.{field}"),
                    format!(
                        "the as-built design's value is {as_built_value}: no ratio of it is a \
                         limit > 0; give an absolute `limit`"
                    ),
                ));
            }
        }
    }
    study.optimisation = Some(problem);
    Ok(())
}

/// A quantity a design variable changes.
#[derive(Clone, Debug, PartialEq)]
enum Driven {
    Stiffness(usize),
    Damping(usize),
    Bushes(usize),
    Other(ParameterPath),
}

/// The quantities `t` changes.
fn driven(t: &Target) -> Vec<Driven> {
    match t {
        Target::StiffnessScale(cs) => cs.iter().map(|&c| Driven::Stiffness(c)).collect(),
        Target::Damping(cs) | Target::AddedDamping(cs) => {
            cs.iter().map(|&c| Driven::Damping(c)).collect()
        }
        Target::DampingFactor { connectors, .. } => {
            connectors.iter().map(|&c| Driven::Damping(c)).collect()
        }
        Target::SeriesStiffness(cs) => cs.iter().map(|&c| Driven::Bushes(c)).collect(),
        Target::Path(ParameterPath::Stiffness(c)) => vec![Driven::Stiffness(*c)],
        Target::Path(p) => vec![Driven::Other(*p)],
    }
}
