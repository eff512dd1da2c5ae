//! The optimisation sections of a study: `[[variables]]`, `[objective]`, `[[constraints]]`,
//! `[method]`, `[[carpet]]`, `[pareto]`, `[[derived]]`, `[den_hartog]`. As written in
//! `schema` (serde, spans); validated in `validate`, `measure` and `derived` into the
//! problem types of [`crate::optimise::problem`] (re-exported here), which know nothing of TOML.

pub(in crate::study) mod band_peaks;
mod derived;
mod measure;
pub(crate) mod robust;
pub(crate) mod schema;
mod validate;
mod validate_constraints;
mod validate_views;

use std::ops::Range;

use toml::Spanned;

use super::band::BandHz;
use super::error::{Locator, StudyError};
use super::grid::check_band;
use crate::analysis::decoupled::DecoupledEstimate;
use crate::model::{Network, Probe};

pub use crate::analysis::den_hartog::DenHartog;
pub use crate::optimise::problem::*;
pub use derived::{Derived, DerivedOp};
pub use schema::Operand;
pub(crate) use schema::{
    CarpetSpec, ConstraintSpec, DenHartogSpec, DerivedSpec, MethodSpec, ObjectiveSpec, ParetoSpec,
    RawOptimisation, VariableSpec,
};
pub(in crate::study) use validate::resolve_limits;

/// The study's optimisation problem (the name the study layer has always used).
pub type Optimisation = Problem;

type Result<T> = std::result::Result<T, StudyError>;

pub(in crate::study) struct Context<'a> {
    pub loc: &'a Locator<'a>,
    pub units: crate::units::UnitSystem,
    pub network: &'a Network,
    pub outputs: &'a [Probe],
    pub load_cases: &'a [crate::model::LoadCase],
    pub cases: &'a [crate::model::DampingCase],
    pub decoupled: &'a [DecoupledEstimate],
    pub summary_case: usize,
}

pub(super) fn span<T>(s: &Spanned<T>) -> Range<usize> {
    s.span()
}

impl Context<'_> {
    pub(super) fn err<T>(&self, at: Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    /// A user's name by the one name rule ([`crate::study::names`]), or a located error.
    pub(super) fn name(&self, name: &Spanned<String>, key: &str) -> Result<String> {
        match crate::study::names::check_name(name.get_ref()) {
            Ok(()) => Ok(name.get_ref().clone()),
            Err(m) => self.err(span(name), key, m),
        }
    }

    pub(super) fn connector(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.connector(self.network, name, key)
    }

    pub(super) fn connectors(
        &self,
        names: &[Spanned<String>],
        at: Range<usize>,
        key: &str,
    ) -> Result<Vec<usize>> {
        if names.is_empty() {
            return self.err(at, key, "list at least one connector in `connectors`");
        }
        names.iter().map(|n| self.connector(n, key)).collect()
    }

    pub(super) fn estimate(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.estimate(self.decoupled, name, key)
    }

    pub(super) fn output(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.output(self.outputs, name, key)
    }

    /// The load case a measure names (`excitation` when none is given).
    pub(super) fn load_case(&self, name: Option<&Spanned<String>>, key: &str) -> Result<usize> {
        let Some(name) = name else { return Ok(0) };
        match self
            .load_cases
            .iter()
            .position(|c| &c.name == name.get_ref())
        {
            Some(i) => Ok(i),
            None => self.err(
                span(name),
                key,
                format!(
                    "unknown load case `{}`: expected one of {}",
                    name.get_ref(),
                    super::error::list(self.load_cases.iter().map(|c| c.name.as_str()))
                ),
            ),
        }
    }

    pub(super) fn case(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.case(self.cases, name, key)
    }

    pub(super) fn band(&self, b: &Spanned<BandHz>, key: &str) -> Result<(f64, f64)> {
        let BandHz { lo, hi } = *b.get_ref();
        check_band(lo, hi).or_else(|m| self.err(span(b), key, m))?;
        Ok((lo, hi))
    }
}

impl super::Study {
    /// The model-level inputs an optimisation of this study is posed on.
    pub fn baseline(&self) -> crate::optimise::Baseline<'_> {
        crate::optimise::Baseline {
            network: &self.network,
            cases: &self.cases,
            load: &self.load,
            load_cases: &self.load_cases,
            outputs: &self.outputs,
            decoupled: &self.decoupled,
        }
    }

    /// The design space of the study's optimisation, when it has one.
    pub fn design_space(&self) -> Option<crate::optimise::DesignSpace<'_>> {
        let problem = self.optimisation.as_ref()?;
        Some(crate::optimise::DesignSpace::new(self.baseline(), problem))
    }
}
