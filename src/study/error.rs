//! Errors a study file can have, each pointing at the file, line:column and key.
//!
//! Neighbours: uses `analysis::decoupled`, `model`, `record`; used by `study::optimisation`,
//! `study::simulation`, `study::validate`, `study::validate_network`, `study::validator`.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;

use crate::analysis::decoupled::DecoupledEstimate;
use crate::model::{DampingCase, Network, Probe};

/// The reserved attachment name for the road / rig.
pub const GROUND: &str = "ground";

/// Why a study could not be loaded. Every variant is bad input (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file could not be read.
    #[error("{path}: cannot read the study: {source}")]
    Read {
        /// The study path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML does not parse or does not match the schema (unknown key, wrong type,
    /// missing field).
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The study path.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message (names the key and what was expected).
        message: String,
    },
    /// A value parses but means nothing the model can use.
    #[error("{path}:{line}:{column}: `{key}`: {message}")]
    Invalid {
        /// The study path.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Dotted key of the offending value.
        key: String,
        /// What was expected and what was found.
        message: String,
    },
    /// A data file the study names (damper curve, force history, road profile) is bad.
    #[error(transparent)]
    Data(#[from] crate::record::RecordError),
    /// A data file named at a key of the study is bad: both places are given, the study's
    /// line and key first, then the data file's own line and column.
    #[error("{path}:{line}:{column}: `{key}` names a data file that cannot be used: {source}")]
    DataAt {
        /// The study path.
        path: PathBuf,
        /// 1-based line of the file name in the study.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Dotted key that names the file.
        key: String,
        /// What is wrong in the data file (its path, line and column); boxed, as it is the
        /// largest of the variants.
        source: Box<crate::record::RecordError>,
    },
    /// The study is well formed but its model cannot be solved.
    #[error("{path}: {message}")]
    Model {
        /// The study path.
        path: PathBuf,
        /// What is wrong (a free DOF …).
        message: String,
    },
}

/// Turns byte spans of the source into line:column errors.
pub(crate) struct Locator<'a> {
    pub path: &'a Path,
    pub src: &'a str,
}

impl Locator<'_> {
    /// 1-based line and column of byte offset `at`.
    pub fn line_column(&self, at: usize) -> (usize, usize) {
        let at = at.min(self.src.len());
        let before = &self.src[..at];
        let line = before.matches('\n').count() + 1;
        let column = before
            .rsplit('\n')
            .next()
            .map(|s| s.chars().count())
            .unwrap_or(0)
            + 1;
        (line, column)
    }

    /// An [`StudyError::Invalid`] at `span`.
    pub fn invalid(&self, span: Range<usize>, key: &str, message: impl Into<String>) -> StudyError {
        let (line, column) = self.line_column(span.start);
        StudyError::Invalid {
            path: self.path.to_path_buf(),
            line,
            column,
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// Index of `name` among `names`, or an error that lists them (`kind`: "body",
    /// `kinds`: "bodies").
    fn named<'n>(
        &self,
        found: Option<usize>,
        name: &Spanned<String>,
        key: &str,
        kind: &str,
        kinds: &str,
        names: impl Iterator<Item = &'n str>,
    ) -> Result<usize, StudyError> {
        found.ok_or_else(|| {
            self.invalid(
                name.span(),
                key,
                format!(
                    "unknown {kind} `{}`; the {kinds} are {}",
                    name.get_ref(),
                    list(names)
                ),
            )
        })
    }

    /// A [`StudyError::DataAt`]: the data file named at `span` (`key`) is bad.
    pub fn data_file(
        &self,
        span: Range<usize>,
        key: &str,
        source: crate::record::RecordError,
    ) -> StudyError {
        let (line, column) = self.line_column(span.start);
        StudyError::DataAt {
            path: self.path.to_path_buf(),
            line,
            column,
            key: key.to_string(),
            source: Box::new(source),
        }
    }

    /// The body called `name`, or a located error listing the bodies.
    pub fn body(
        &self,
        net: &Network,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize, StudyError> {
        let names = net.bodies.iter().map(|b| b.name.as_str());
        self.named(
            net.body_index(name.get_ref()),
            name,
            key,
            "body",
            "bodies",
            names,
        )
    }

    /// The connector called `name`, or a located error listing the connectors.
    pub fn connector(
        &self,
        net: &Network,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize, StudyError> {
        let names = net.connectors.iter().map(|c| c.name.as_str());
        self.named(
            net.connector_index(name.get_ref()),
            name,
            key,
            "connector",
            "connectors",
            names,
        )
    }

    /// A positive, finite number within the magnitude range ([`super::magnitude`]), or a
    /// located error naming `what` was expected and what was found.
    pub fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Result<f64, StudyError> {
        let x = *v.get_ref();
        if !x.is_finite() || x <= 0.0 {
            let msg = format!("expected a positive finite {what}, found {x}");
            return Err(self.invalid(v.span(), key, msg));
        }
        if let Some(m) = super::magnitude::out_of_range(x, true) {
            return Err(self.invalid(v.span(), key, format!("{what}: {m}")));
        }
        Ok(x)
    }

    /// The damping case called `name`, or a located error listing the cases.
    pub fn case(
        &self,
        cases: &[DampingCase],
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize, StudyError> {
        let found = cases.iter().position(|c| &c.name == name.get_ref());
        let names = cases.iter().map(|c| c.name.as_str());
        self.named(found, name, key, "case", "cases", names)
    }

    /// The output called `name`, or a located error listing the outputs.
    pub fn output(
        &self,
        outputs: &[Probe],
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize, StudyError> {
        let found = outputs.iter().position(|o| &o.name == name.get_ref());
        let names = outputs.iter().map(|o| o.name.as_str());
        self.named(found, name, key, "output", "outputs", names)
    }

    /// The `[[decoupled]]` estimate called `name`, or a located error listing them.
    pub fn estimate(
        &self,
        estimates: &[DecoupledEstimate],
        name: &Spanned<String>,
        key: &str,
    ) -> Result<usize, StudyError> {
        let found = estimates.iter().position(|e| &e.name == name.get_ref());
        let names = estimates.iter().map(|e| e.name.as_str());
        let kinds = "[[decoupled]] estimates";
        self.named(found, name, key, "estimate", kinds, names)
    }

    /// A [`StudyError::Syntax`] from the TOML parser's error, its Rust type names turned into
    /// words and, where the span sits on a `key = value` line, the key named.
    pub fn syntax(&self, err: &toml::de::Error) -> StudyError {
        let start = err.span().map(|s| s.start);
        let (line, column) = start.map(|s| self.line_column(s)).unwrap_or((1, 1));
        let mut message = err.message().trim().to_string();
        for (rust, words) in [
            ("expected f64", "expected a number"),
            ("expected i64", "expected a whole number"),
            ("expected a sequence", "expected an array"),
            ("expected a string", "expected a quoted string"),
            ("expected a borrowed string", "expected a quoted string"),
            (
                "wanted string or table",
                "expected a quoted string (one of the words listed in docs/reference.md)",
            ),
            ("invalid type: sequence", "invalid type: an array"),
            ("invalid type: map", "invalid type: a table or a date"),
            (
                "data did not match any variant of untagged enum Operand",
                "expected quantity names (quoted strings) or numbers",
            ),
        ] {
            message = message.replace(rust, words);
        }
        // serde names the Rust type a table is read into (`expected struct ScatterSpec`).
        if let Some(at) = message.find("expected struct ") {
            message.replace_range(at.., "expected a table");
        }
        if message.is_empty() {
            // The parser explains nothing when the text ends after `key =`.
            message = "expected a value after `=` (a number, a quoted string, an array or a \
                       table), found nothing"
                .to_string();
        }
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'))
            .map(str::to_string);
        // The parser gives the file's top level no span (or an empty one at 0).
        let top_level = err.span().is_none_or(|s| s.is_empty() && s.start == 0);
        match (start, missing) {
            (_, Some(section)) if top_level => {
                message = format!(
                    "the file has no `[{section}]` section (or `{section} = …` key), which is \
                     required; see docs/reference.md"
                );
            }
            (Some(s), Some(_)) => {
                if let Some(header) = self.header_on_line(s) {
                    message = format!("{header}: {message}");
                }
            }
            _ => {}
        }
        if let Some(key) = start.and_then(|s| self.key_on_line(s)) {
            if !message.contains(&format!("`{key}`")) {
                message = format!("`{key}`: {message}");
            }
        }
        StudyError::Syntax {
            path: self.path.to_path_buf(),
            line,
            column,
            message,
        }
    }

    /// The span of the `[table]` (or first `[[table]]`) header of the table `key` starts with
    /// (`pareto.first` → `[pareto]`), or 0..0 when the file has none: where a key missing
    /// from that table is reported.
    pub fn table_header(&self, key: &str) -> Range<usize> {
        let table = key.split(['.', '[']).next().unwrap_or(key);
        let mut at = 0;
        for line in self.src.split_inclusive('\n') {
            let bare: String = line
                .split('#')
                .next()
                .unwrap_or("")
                .chars()
                .filter(|c| !c.is_whitespace())
                .collect();
            let name = bare.trim_start_matches('[').trim_end_matches(']');
            if bare.starts_with('[') && name == table {
                return at..at + line.trim_end().len();
            }
            at += line.len();
        }
        0..0
    }

    /// The `[table]` or `[[array]]` header of the line holding byte offset `at`, if it is one.
    fn header_on_line(&self, at: usize) -> Option<String> {
        let at = at.min(self.src.len());
        let line_start = self.src[..at].rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.src[at..].find('\n').map_or(self.src.len(), |i| at + i);
        let line = self.src[line_start..line_end].split('#').next()?.trim();
        (line.starts_with('[') && line.ends_with(']')).then(|| format!("`{line}`"))
    }

    /// The key of a `key = value` line holding byte offset `at`, if the offset is in the value.
    fn key_on_line(&self, at: usize) -> Option<String> {
        let at = at.min(self.src.len());
        let line_start = self.src[..at].rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.src[at..].find('\n').map_or(self.src.len(), |i| at + i);
        let line = &self.src[line_start..line_end];
        let eq = line.find('=')?;
        if line_start + eq >= at {
            return None;
        }
        let key = line[..eq].trim();
        let ok = !key.is_empty() && !key.starts_with('#') && !key.starts_with('[');
        ok.then(|| key.to_string())
    }
}

/// `a`, `b`, `c` — or "(none)".
pub(crate) fn list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.map(|n| format!("`{n}`")).collect();
    if v.is_empty() {
        "(none)".to_string()
    } else {
        v.join(", ")
    }
}
