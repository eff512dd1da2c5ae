//! `[robust]` and `[[robust.parameters]]`: the schema as written and its validation into
//! [`RobustSettings`] (see [`crate::optimise::robust`] for what the formulations compute).
//!
//! ```toml
//! [robust]
//! formulation = "worst_case"      # or "mean_plus_k_sigma"
//! k = 3                           # mean + kσ objective; half-width in σ of a normal box
//! reliability = 0.99865           # mean_plus_k_sigma only: constraints at mean + z_R σ
//! samples = 64                    # mean_plus_k_sigma only: 2 … 1024
//! seed = 1                        # the samples' seed; check_seed: the Monte Carlo check's
//!
//! [[robust.parameters]]
//! name = "front_rubber"
//! target = "stiffness"            # or "damping" (connectors no design variable damps)
//! connectors = ["engine_mount_front"]
//! scatter = { uniform_percent = 15 }
//!
//! [[robust.parameters]]
//! name = "front_damper"
//! variable = "hydraulic_front"    # the designed value itself scatters
//! scatter = { normal_sigma_percent = 5 }
//! ```
//!
//! Every parameter is a factor θ (nominal 1) on the quantity as the design sets it. A
//! quantity a design variable drives scatters about the designed value, so its scatter is
//! relative (`uniform_percent`, `normal_sigma_percent`); an absolute `normal_sigma` (in the
//! quantity's units) is only accepted where no variable drives the quantity, and a
//! `target` on a quantity a variable sets outright must name the variable instead.
//!
//! Neighbours: resolved names from [`super::Context`]; the types in
//! [`crate::optimise::robust::settings`].

use std::collections::HashSet;

use serde::Deserialize;
use toml::Spanned;

use super::{span, Context, Result};
use crate::optimise::problem::{ParameterPath, Target, Variable};
use crate::optimise::robust::settings::{
    Formulation, ParameterTarget, RobustParameter, RobustSettings, Scatter, UncertainParameter,
};
use crate::optimise::robust::{MAX_SAMPLES, MAX_WORST_CASE_PARAMETERS};
use crate::study::error::Locator;

/// Default k.
pub const DEFAULT_K: f64 = 3.0;
/// Default reliability (z_R = 3).
pub const DEFAULT_RELIABILITY: f64 = 0.998_650_101_968_37;
/// Default samples of mean + k·σ.
pub const DEFAULT_SAMPLES: usize = 64;
/// Largest σ of a normal parameter, percent: a draw at or below zero is then 5σ away
/// (probability 2.9·10⁻⁷), and a run that draws one stops with a message.
pub const MAX_SIGMA_PERCENT: f64 = 20.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum FormulationSpec {
    WorstCase,
    MeanPlusKSigma,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ParameterTargetSpec {
    Stiffness,
    Damping,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScatterSpec {
    pub(crate) uniform_percent: Option<Spanned<f64>>,
    pub(crate) normal_sigma_percent: Option<Spanned<f64>>,
    pub(crate) normal_sigma: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobustParameterSpec {
    pub(crate) name: Spanned<String>,
    pub(crate) target: Option<Spanned<ParameterTargetSpec>>,
    #[serde(default)]
    pub(crate) connectors: Vec<Spanned<String>>,
    pub(crate) variable: Option<Spanned<String>>,
    pub(crate) scatter: Spanned<ScatterSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobustSpec<P = RobustParameterSpec> {
    pub(crate) formulation: Spanned<FormulationSpec>,
    pub(crate) k: Option<Spanned<f64>>,
    pub(crate) reliability: Option<Spanned<f64>>,
    pub(crate) samples: Option<Spanned<i64>>,
    pub(crate) seed: Option<Spanned<i64>>,
    pub(crate) check_seed: Option<Spanned<i64>>,
    #[serde(default = "Vec::new")]
    pub(crate) parameters: Vec<P>,
}

/// A quantity a parameter scatters, for the duplicate check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Quantity {
    Stiffness(usize),
    Damping(usize),
    Variable(usize),
}

/// The checks of `[robust]` that know nothing of the pitch-plane model: the formulation's
/// keys and a parameter's scatter. A study of another model (a powertrain) validates its own
/// parameter targets and calls these for the rest.
pub(crate) struct RobustChecks<'a> {
    /// Where errors point.
    pub(crate) loc: &'a Locator<'a>,
}

impl RobustChecks<'_> {
    fn err<T>(&self, at: std::ops::Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    pub(crate) fn seed_of(&self, s: &Option<Spanned<i64>>, key: &str, default: u64) -> Result<u64> {
        match s {
            Some(s) if *s.get_ref() >= 0 => Ok(*s.get_ref() as u64),
            Some(s) => self.err(
                span(s),
                key,
                format!("expected a seed ≥ 0, found {}", s.get_ref()),
            ),
            None => Ok(default),
        }
    }

    pub(crate) fn formulation<P>(&self, r: &RobustSpec<P>) -> Result<Formulation> {
        let k = match &r.k {
            Some(k) if k.get_ref().is_finite() && *k.get_ref() >= 0.0 => *k.get_ref(),
            Some(k) => {
                return self.err(
                    span(k),
                    "robust.k",
                    format!("expected k ≥ 0, found {}", k.get_ref()),
                )
            }
            None => DEFAULT_K,
        };
        Ok(match r.formulation.get_ref() {
            FormulationSpec::WorstCase => {
                let only = "applies to formulation = \"mean_plus_k_sigma\"; a worst case holds \
                            with reliability 1 over its whole box";
                if let Some(x) = &r.reliability {
                    return self.err(span(x), "robust.reliability", only);
                }
                if let Some(x) = &r.samples {
                    return self.err(span(x), "robust.samples", only);
                }
                if let Some(x) = &r.seed {
                    return self.err(span(x), "robust.seed", only);
                }
                Formulation::WorstCase { k }
            }
            FormulationSpec::MeanPlusKSigma => {
                let reliability = match &r.reliability {
                    Some(x) if *x.get_ref() > 0.0 && *x.get_ref() < 1.0 => *x.get_ref(),
                    Some(x) => {
                        return self.err(
                            span(x),
                            "robust.reliability",
                            format!(
                                "expected a reliability strictly between 0 and 1, found {}",
                                x.get_ref()
                            ),
                        )
                    }
                    None => DEFAULT_RELIABILITY,
                };
                let samples = match &r.samples {
                    Some(n) if (2..=MAX_SAMPLES as i64).contains(n.get_ref()) => {
                        *n.get_ref() as usize
                    }
                    Some(n) => {
                        return self.err(
                            span(n),
                            "robust.samples",
                            format!("expected 2 to {MAX_SAMPLES} samples, found {}", n.get_ref()),
                        )
                    }
                    None => DEFAULT_SAMPLES,
                };
                Formulation::MeanPlusKSigma {
                    k,
                    reliability,
                    samples,
                    seed: self.seed_of(&r.seed, "robust.seed", 1)?,
                }
            }
        })
    }

    /// The scatter of parameter `p` (`key`: its `scatter` key), about the quantity's fixed
    /// `nominal` value (`None`: a design variable drives it, so only relative scatter), with
    /// the worst-case box half-width `k_box` in σ (`None` for sampling).
    pub(crate) fn scatter(
        &self,
        spec: &Spanned<ScatterSpec>,
        key: &str,
        nominal: Option<f64>,
        k_box: Option<f64>,
    ) -> Result<Scatter> {
        let s = spec.get_ref();
        let given = [
            s.uniform_percent.is_some(),
            s.normal_sigma_percent.is_some(),
            s.normal_sigma.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            return self.err(
                span(spec),
                key,
                "give exactly one of `uniform_percent`, `normal_sigma_percent`, `normal_sigma`",
            );
        }
        let positive = |v: &Spanned<f64>, k: &str, max: f64, why: &str| -> Result<f64> {
            let x = *v.get_ref();
            if !x.is_finite() || x <= 0.0 || x > max || (max == 100.0 && x >= 100.0) {
                return self.err(span(v), k, format!("expected {why}, found {x}"));
            }
            Ok(x)
        };
        let scatter = if let Some(u) = &s.uniform_percent {
            let x = positive(
                u,
                &format!("{key}.uniform_percent"),
                100.0,
                "a scatter above 0 and below 100 %",
            )?;
            Scatter::Uniform {
                half_width: x / 100.0,
            }
        } else if let Some(n) = &s.normal_sigma_percent {
            let why = format!("a σ above 0 and at most {MAX_SIGMA_PERCENT} %");
            let x = positive(
                n,
                &format!("{key}.normal_sigma_percent"),
                MAX_SIGMA_PERCENT,
                &why,
            )?;
            Scatter::Normal { sigma: x / 100.0 }
        } else if let Some(n) = &s.normal_sigma {
            let k = format!("{key}.normal_sigma");
            let Some(nominal) = nominal else {
                return self.err(
                    span(n),
                    &k,
                    "a design variable drives this quantity, so it scatters about the designed \
                     value: give its σ relative, as `normal_sigma_percent`",
                );
            };
            let x = positive(n, &k, f64::INFINITY, "a positive σ in the quantity's units")?;
            if x / nominal * 100.0 > MAX_SIGMA_PERCENT {
                let msg = format!(
                    "σ = {x} is {:.3} % of the nominal {nominal}: at most {MAX_SIGMA_PERCENT} % allowed",
                    x / nominal * 100.0
                );
                return self.err(span(n), &k, msg);
            }
            Scatter::Normal { sigma: x / nominal }
        } else {
            return self.err(span(spec), key, "no scatter given");
        };
        if let (Scatter::Normal { sigma }, Some(k)) = (scatter, k_box) {
            if k * sigma >= 1.0 {
                return self.err(
                    span(spec),
                    key,
                    format!(
                        "the worst-case box ±k·σ = ±{:.1} % reaches zero: lower k or σ",
                        k * sigma * 100.0
                    ),
                );
            }
        }
        Ok(scatter)
    }
}

impl Context<'_> {
    fn checks(&self) -> RobustChecks<'_> {
        RobustChecks { loc: self.loc }
    }

    /// The variable driving quantity `q` (a connector's stiffness or damping), if one does,
    /// and whether it sets the quantity outright (so a factor on the baseline would be lost).
    fn driver(&self, variables: &[Variable], q: Quantity) -> Option<(usize, bool)> {
        variables.iter().enumerate().find_map(|(j, v)| {
            let hit = match (q, &v.target) {
                (Quantity::Stiffness(c), Target::StiffnessScale(cs)) => {
                    cs.contains(&c).then_some(false)
                }
                (Quantity::Stiffness(c), Target::Path(ParameterPath::Stiffness(d))) => {
                    (c == *d).then_some(true)
                }
                (Quantity::Damping(c), Target::Damping(cs) | Target::AddedDamping(cs)) => {
                    cs.contains(&c).then_some(true)
                }
                (Quantity::Damping(c), Target::DampingFactor { connectors, .. }) => {
                    connectors.contains(&c).then_some(true)
                }
                _ => None,
            };
            hit.map(|outright| (j, outright))
        })
    }

    /// A `target` parameter: its connectors resolved, the quantities it scatters and their
    /// common fixed nominal value (`None` when a design variable drives one of them).
    fn connector_target(
        &self,
        p: &RobustParameterSpec,
        t: &Spanned<ParameterTargetSpec>,
        key: &str,
        variables: &[Variable],
        design_case: usize,
    ) -> Result<(ParameterTarget, Vec<Quantity>, Option<f64>)> {
        let ck = format!("{key}.connectors");
        let cs = self.connectors(&p.connectors, span(t), &ck)?;
        let stiffness = *t.get_ref() == ParameterTargetSpec::Stiffness;
        let mut quantities = Vec::new();
        let mut nominal = Some(None::<f64>);
        for (&c, n) in cs.iter().zip(&p.connectors) {
            let q = if stiffness {
                Quantity::Stiffness(c)
            } else {
                Quantity::Damping(c)
            };
            if let Some((j, outright)) = self.driver(variables, q) {
                if outright {
                    return self.err(
                        span(n),
                        &ck,
                        format!(
                            "design variable `{}` sets this {} outright: scatter the designed \
                             value with `variable = \"{}\"` instead",
                            variables[j].name,
                            if stiffness { "stiffness" } else { "damping" },
                            variables[j].name
                        ),
                    );
                }
                nominal = None;
            }
            let value = if stiffness {
                self.network.connectors[c].stiffness
            } else {
                self.cases[design_case].rates[c].rate
            };
            if let Some(slot) = &mut nominal {
                match slot {
                    Some(v) if *v != value => nominal = Some(Some(f64::NAN)),
                    _ => *slot = Some(value),
                }
            }
            quantities.push(q);
        }
        let target = if stiffness {
            ParameterTarget::Stiffness(cs)
        } else {
            ParameterTarget::Damping(cs)
        };
        Ok((target, quantities, nominal.flatten()))
    }

    fn robust_parameter(
        &self,
        p: &RobustParameterSpec,
        key: &str,
        variables: &[Variable],
        k_box: Option<f64>,
        design_case: usize,
    ) -> Result<(RobustParameter, Vec<Quantity>)> {
        let (target, quantities, nominal) = match (&p.target, &p.variable) {
            (Some(_), Some(v)) => {
                return self.err(
                    span(v),
                    key,
                    "give either `variable` or `target` with `connectors`, not both",
                )
            }
            (None, Some(v)) => {
                if let Some(c) = p.connectors.first() {
                    return self.err(
                        span(c),
                        &format!("{key}.connectors"),
                        "a `variable` parameter takes no `connectors`",
                    );
                }
                let Some(j) = variables.iter().position(|x| &x.name == v.get_ref()) else {
                    return self.err(
                        span(v),
                        &format!("{key}.variable"),
                        format!(
                            "unknown design variable `{}`; the variables are {}",
                            v.get_ref(),
                            crate::study::error::list(variables.iter().map(|x| x.name.as_str()))
                        ),
                    );
                };
                (
                    ParameterTarget::Variable(j),
                    vec![Quantity::Variable(j)],
                    None,
                )
            }
            (Some(t), None) => self.connector_target(p, t, key, variables, design_case)?,
            (None, None) => {
                return self.err(
                    span(&p.name),
                    key,
                    "give `target` with `connectors`, or `variable`",
                )
            }
        };
        if let (Some(n), Some(s)) = (nominal, &p.scatter.get_ref().normal_sigma) {
            if !(n.is_finite() && n > 0.0) {
                return self.err(
                    span(s),
                    &format!("{key}.normal_sigma"),
                    "the listed connectors' nominal values differ (or are zero): give σ relative, \
                     as `normal_sigma_percent`, or one parameter per connector",
                );
            }
        }
        let scatter =
            self.checks()
                .scatter(&p.scatter, &format!("{key}.scatter"), nominal, k_box)?;
        Ok((
            RobustParameter {
                parameter: UncertainParameter {
                    name: p.name.get_ref().clone(),
                    nominal: 1.0,
                    scatter,
                },
                target,
            },
            quantities,
        ))
    }

    /// `[robust]`, validated against the problem's variables.
    pub(super) fn robust(
        &self,
        spec: Option<&RobustSpec>,
        variables: &[Variable],
        design_case: usize,
    ) -> Result<Option<RobustSettings>> {
        let Some(r) = spec else { return Ok(None) };
        let formulation = self.checks().formulation(r)?;
        let k_box = match formulation {
            Formulation::WorstCase { k } => Some(k),
            Formulation::MeanPlusKSigma { .. } => None,
        };
        if r.parameters.is_empty() {
            return self.err(
                span(&r.formulation),
                "robust.parameters",
                "list at least one [[robust.parameters]] entry",
            );
        }
        if k_box.is_some() && r.parameters.len() > MAX_WORST_CASE_PARAMETERS {
            return self.err(
                span(&r.parameters[MAX_WORST_CASE_PARAMETERS].name),
                "robust.parameters",
                format!(
                    "a worst case evaluates 2ⁿ corners per design: at most {MAX_WORST_CASE_PARAMETERS} \
                     parameters, found {} (use mean_plus_k_sigma for more)",
                    r.parameters.len()
                ),
            );
        }
        let mut names = HashSet::new();
        let mut owners: Vec<(Quantity, String)> = Vec::new();
        let mut parameters = Vec::new();
        for (i, p) in r.parameters.iter().enumerate() {
            let key = format!("robust.parameters[{i}]");
            self.name(&p.name, &format!("{key}.name"))?;
            if !names.insert(p.name.get_ref().clone()) {
                return self.err(
                    span(&p.name),
                    &format!("{key}.name"),
                    format!("`{}` is defined twice", p.name.get_ref()),
                );
            }
            let (param, quantities) =
                self.robust_parameter(p, &key, variables, k_box, design_case)?;
            for q in quantities {
                if let Some((_, other)) = owners.iter().find(|(o, _)| *o == q) {
                    return self.err(
                        span(&p.name),
                        &key,
                        format!(
                            "`{}` scatters a quantity parameter `{other}` already scatters",
                            p.name.get_ref()
                        ),
                    );
                }
                owners.push((q, p.name.get_ref().clone()));
            }
            parameters.push(param);
        }
        // check_seed = seed + 1, so the check never redraws the optimisation's samples; a worst
        // case draws none and takes `seed`'s documented default, 1 (docs/reference.md).
        let seed = match &formulation {
            Formulation::MeanPlusKSigma { seed, .. } => *seed,
            Formulation::WorstCase { .. } => 1,
        };
        let check_seed =
            self.checks()
                .seed_of(&r.check_seed, "robust.check_seed", seed.wrapping_add(1))?;
        Ok(Some(RobustSettings {
            formulation,
            parameters,
            check_seed,
        }))
    }
}
