//! The validator's state and its checks of single values: located errors, positive and
//! finite numbers, identifiers, unique and resolved names. The `validate*` files build the
//! study's parts on it; it knows only the parsed file ([`super::schema`]) and the errors
//! ([`super::error`]).
//!
//! Neighbours: uses `model`, `study::error`, `study::schema`; used by `study::validate`,
//! `study::validate_bodies`, `study::validate_estimates`, `study::validate_network`,
//! `study::validate_shake`.

use std::collections::HashSet;
use std::ops::Range;

use toml::Spanned;

use super::error::{Locator, StudyError};
use super::magnitude::out_of_range;
use super::names::MAX_NAME_CHARS;
use super::schema::StudyFile;
use crate::model::Network;

pub(super) type Result<T> = std::result::Result<T, StudyError>;

/// The parsed file and where it came from, for located errors.
pub(super) struct Validator<'a> {
    pub(super) loc: &'a Locator<'a>,
    pub(super) file: StudyFile,
}

/// The byte span of a spanned value.
pub(super) fn span<T>(s: &Spanned<T>) -> Range<usize> {
    s.span()
}

impl Validator<'_> {
    pub(super) fn err<T>(&self, at: Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    pub(super) fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Result<f64> {
        self.loc.positive(v, key, what)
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
        if let Some(m) = out_of_range(v, false) {
            return self.err(at, key, format!("{what}: {m}"));
        }
        Ok(v)
    }

    pub(super) fn damping_unit(&self) -> String {
        format!("damping rate in {}", self.file.study.units.damping())
    }

    pub(super) fn finite(&self, v: &Spanned<f64>, key: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return self.err(span(v), key, format!("expected a finite number, found {x}"));
        }
        if let Some(m) = out_of_range(x, false) {
            return self.err(span(v), key, m);
        }
        Ok(x)
    }

    /// A thesis figure to compare against: the reproduction table divides by it, so it is
    /// non-zero and within the magnitude range, of either sign.
    pub(super) fn seed_value(&self, v: &Spanned<f64>, key: &str) -> Result<f64> {
        let x = self.finite(v, key)?;
        if let Some(m) = out_of_range(x, true) {
            return self.err(
                span(v),
                key,
                format!("a printed value is divided by in the relative difference: {m}"),
            );
        }
        Ok(x)
    }

    /// A name by the one name rule ([`super::names`]), or a located error.
    pub(super) fn identifier(&self, name: &Spanned<String>, key: &str) -> Result<String> {
        match super::names::check_name(name.get_ref()) {
            Ok(()) => Ok(name.get_ref().clone()),
            Err(m) => self.err(span(name), key, m),
        }
    }

    /// `[study] as_built_label`: a short one-line label (≤ 64 characters), default "as built".
    pub(super) fn as_built_label(&self) -> Result<String> {
        let Some(label) = &self.file.study.as_built_label else {
            return Ok("as built".to_string());
        };
        let s = label.get_ref().trim();
        let n = s.chars().count();
        if n == 0 || n > MAX_NAME_CHARS || s.chars().any(char::is_control) {
            return self.err(
                span(label),
                "study.as_built_label",
                format!(
                    "expected a one-line label of 1 to {MAX_NAME_CHARS} characters, found {:?}",
                    label.get_ref()
                ),
            );
        }
        Ok(s.to_string())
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

    /// Each entry of a list of names once: a body listed twice in a sum counts its mass twice.
    pub(super) fn listed_once(&self, names: &[Spanned<String>], key: &str) -> Result<()> {
        let mut seen = HashSet::new();
        for n in names {
            if !seen.insert(n.get_ref().as_str()) {
                return self.err(
                    span(n),
                    key,
                    format!(
                        "expected each name once, found `{}` listed twice",
                        n.get_ref()
                    ),
                );
            }
        }
        Ok(())
    }

    pub(super) fn body_ref(
        &self,
        net: &Network,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize> {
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
}
