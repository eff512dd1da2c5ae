//! A powertrain study's `[robust]`: the layout optimised over mount-rate scatter (issue 13
//! item 5), in the optimisation study's form — the formulation's keys and each parameter's
//! scatter are checked by the shared [`RobustChecks`]; here only what names the powertrain:
//!
//! ```toml
//! [robust]
//! formulation = "worst_case"            # or "mean_plus_k_sigma" (k, reliability, samples, seed)
//!
//! [[robust.parameters]]
//! name = "front_rubber"
//! mounts = ["front_left", "front_right"] # a factor θ (nominal 1) on all three rates of each
//! scatter = { uniform_percent = 15 }
//! ```
//!
//! Neighbours: the schema pieces of [`crate::study::optimisation::robust`]; the types of
//! [`crate::optimise::robust`]; the mounts of the validated system.

use std::collections::HashSet;

use serde::Deserialize;
use toml::Spanned;

use crate::model::spatial::SpatialSystem;
use crate::optimise::robust::{Formulation, UncertainParameter, MAX_WORST_CASE_PARAMETERS};
use crate::study::optimisation::robust::{RobustChecks, RobustSpec, ScatterSpec};
use crate::study::{Locator, StudyError};

type Result<T> = std::result::Result<T, StudyError>;

/// One `[[robust.parameters]]` of a powertrain study.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PowertrainRobustParameterSpec {
    name: Spanned<String>,
    mounts: Spanned<Vec<Spanned<String>>>,
    scatter: Spanned<ScatterSpec>,
}

/// `[robust]` of a powertrain study as written.
pub(crate) type PowertrainRobustSpec = RobustSpec<PowertrainRobustParameterSpec>;

/// The validated robust settings of a powertrain layout.
#[derive(Clone, Debug)]
pub struct PowertrainRobust {
    /// The formulation.
    pub formulation: Formulation,
    /// The parameters θ, in order (nominal 1).
    pub parameters: Vec<UncertainParameter>,
    /// Per parameter, the mounts whose rates it multiplies.
    pub mounts: Vec<Vec<usize>>,
    /// Seed of the Monte Carlo check.
    pub check_seed: u64,
}

/// Validate `[robust]` (at `at`) against the system; `has_layout` says whether the study has
/// the `[layout]` it needs.
pub(super) fn robust(
    loc: &Locator,
    spec: &Spanned<PowertrainRobustSpec>,
    system: &SpatialSystem,
    has_layout: bool,
) -> Result<PowertrainRobust> {
    let r = spec.get_ref();
    if !has_layout {
        return Err(loc.invalid(
            spec.span(),
            "robust",
            "a robust layout needs the [layout] it makes robust",
        ));
    }
    let checks = RobustChecks { loc };
    let formulation = checks.formulation(r)?;
    let k_box = match formulation {
        Formulation::WorstCase { k } => Some(k),
        Formulation::MeanPlusKSigma { .. } => None,
    };
    let seed = match formulation {
        Formulation::MeanPlusKSigma { seed, .. } => seed,
        Formulation::WorstCase { .. } => 0,
    };
    let check_seed = checks.seed_of(&r.check_seed, "robust.check_seed", seed + 1)?;
    if r.parameters.is_empty() {
        return Err(loc.invalid(
            spec.span(),
            "robust.parameters",
            "expected at least one [[robust.parameters]]",
        ));
    }
    if k_box.is_some() && r.parameters.len() > MAX_WORST_CASE_PARAMETERS {
        return Err(loc.invalid(
            spec.span(),
            "robust.parameters",
            format!(
                "a worst case takes 1 to {MAX_WORST_CASE_PARAMETERS} parameters (2ⁿ corners), found {}",
                r.parameters.len()
            ),
        ));
    }
    let (mut names, mut taken) = (HashSet::new(), HashSet::new());
    let (mut parameters, mut mounts) = (Vec::new(), Vec::new());
    for (i, p) in r.parameters.iter().enumerate() {
        let key = |k: &str| format!("robust.parameters[{i}].{k}");
        if let Err(m) = crate::study::names::check_name(p.name.get_ref()) {
            return Err(loc.invalid(p.name.span(), &key("name"), m));
        }
        if !names.insert(p.name.get_ref().clone()) {
            return Err(loc.invalid(
                p.name.span(),
                &key("name"),
                format!("`{}` is defined twice", p.name.get_ref()),
            ));
        }
        if p.mounts.get_ref().is_empty() {
            return Err(loc.invalid(
                p.mounts.span(),
                &key("mounts"),
                "expected at least one mount",
            ));
        }
        let mut list = Vec::new();
        for m in p.mounts.get_ref() {
            let Some(idx) = system.mounts.iter().position(|x| &x.name == m.get_ref()) else {
                let all: Vec<String> = system
                    .mounts
                    .iter()
                    .map(|x| format!("`{}`", x.name))
                    .collect();
                return Err(loc.invalid(
                    m.span(),
                    &key("mounts"),
                    format!(
                        "unknown mount `{}`; the mounts are {}",
                        m.get_ref(),
                        all.join(", ")
                    ),
                ));
            };
            if !taken.insert(idx) {
                return Err(loc.invalid(
                    m.span(),
                    &key("mounts"),
                    format!(
                        "mount `{}` already scatters with another parameter",
                        m.get_ref()
                    ),
                ));
            }
            list.push(idx);
        }
        let scatter = checks.scatter(&p.scatter, &key("scatter"), None, k_box)?;
        parameters.push(UncertainParameter {
            name: p.name.get_ref().clone(),
            nominal: 1.0,
            scatter,
        });
        mounts.push(list);
    }
    Ok(PowertrainRobust {
        formulation,
        parameters,
        mounts,
        check_seed,
    })
}
