//! What `optimise simulate` cannot integrate in a study the frequency-domain jobs run: found
//! and located when the study is loaded, raised by `simulate` alone, so a `[simulation]`
//! section never makes `check`, `modes` or `mounts` refuse a study they can run.
//!
//! Neighbours: uses `model`, `study::error`; used by `study::validate`, `commands::simulate`.

use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::error::{Locator, StudyError};
use crate::model::{DampingCase, Network, Probe, Quantity};

/// Why `optimise simulate` cannot run a study that the other jobs can, each located in the
/// file when the study was loaded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Unsimulatable {
    /// `[simulation] case` puts a damper on end bushes; `--case` may name another case.
    pub bushed_case: Option<Refusal>,
    /// The study has a force output.
    pub force_output: Option<Refusal>,
}

/// A located refusal kept for later: [`Refusal::error`] is the [`StudyError::Invalid`] it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted key.
    pub key: String,
    /// What was expected and what was found.
    pub message: String,
}

impl Refusal {
    fn of(e: StudyError) -> Option<Refusal> {
        match e {
            StudyError::Invalid {
                line,
                column,
                key,
                message,
                ..
            } => Some(Refusal {
                line,
                column,
                key,
                message,
            }),
            _ => None,
        }
    }

    /// The error, in the study at `path`.
    pub fn error(&self, path: &Path) -> StudyError {
        StudyError::Invalid {
            path: path.to_path_buf(),
            line: self.line,
            column: self.column,
            key: self.key.clone(),
            message: self.message.clone(),
        }
    }
}

/// The study's inputs [`unsimulatable`] looks at.
pub(super) struct Simulated<'a> {
    pub loc: &'a Locator<'a>,
    pub network: &'a Network,
    pub cases: &'a [DampingCase],
    pub outputs: &'a [Probe],
    /// The span of each output's name, in the order of `outputs`.
    pub output_spans: &'a [Range<usize>],
    /// `[simulation] case`, if given (else the first case).
    pub case: Option<&'a Spanned<String>>,
}

/// What `simulate` cannot integrate in this study, located now and raised by `simulate`
/// alone (the frequency-domain jobs run such a study): a damper on end bushes in the
/// simulated case (the integrator has no state for a Maxwell element) and force outputs
/// (it records motions only).
pub(super) fn unsimulatable(s: &Simulated) -> Unsimulatable {
    let at = s.case.map(|c| c.span()).unwrap_or(0..0);
    let case = match s.case {
        Some(c) => s.loc.case(s.cases, c, "simulation.case").unwrap_or(0),
        None => 0,
    };
    let c = &s.cases[case];
    let bushed_case = c
        .rates
        .iter()
        .position(|r| r.series_stiffness.is_some())
        .and_then(|j| {
            Refusal::of(s.loc.invalid(
                at,
                "simulation.case",
                format!(
                    "case `{}` puts connector `{}`'s damper on end bushes (series_stiffness): \
                     `simulate` does not integrate a Maxwell element; expected a case whose \
                     dampers act directly (the frequency-domain commands handle it)",
                    c.name, s.network.connectors[j].name
                ),
            ))
        });
    let force_output = s
        .outputs
        .iter()
        .position(|p| p.quantity == Quantity::Force)
        .and_then(|i| {
            let p = &s.outputs[i];
            let at = s.output_spans.get(i).cloned().unwrap_or(0..0);
            Refusal::of(s.loc.invalid(
                at,
                &format!("outputs.{}", p.name),
                format!(
                    "output `{}` is a transmitted force: `simulate` records motions only; \
                     expected no force outputs for `simulate` (the frequency-domain \
                     commands handle them)",
                    p.name
                ),
            ))
        });
    Unsimulatable {
        bushed_case,
        force_output,
    }
}
