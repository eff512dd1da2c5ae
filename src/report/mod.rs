//! Writing results: CSV tables, SVG plots and markdown. Every command builds all of its files
//! in memory first ([`Artifacts`]) and writes them only once nothing can fail any more, so bad
//! input never leaves half a report behind.
//!
//! Layer: ground primitives (tables, plots, markdown, the artifact writer); it imports nothing
//! from the crate. `commands` renders its typed results with them.

pub mod carpet;
pub mod markdown;
pub mod sketch;
pub mod svg;
pub mod table;

use std::path::{Path, PathBuf};

/// Files a command produces, by name, and what it prints.
#[derive(Debug, Default)]
pub struct Artifacts {
    /// (file name inside the output folder, contents).
    pub files: Vec<(String, Vec<u8>)>,
    /// Text for stdout.
    pub console: String,
    /// Set when the job wrote its files but did not reach its goal (exit code 3): why.
    pub unmet_goal: Option<String>,
    /// Warnings for stderr (the job still succeeded).
    pub warnings: Vec<String>,
}

impl Artifacts {
    /// Add a file.
    pub fn file(&mut self, name: impl Into<String>, contents: impl Into<Vec<u8>>) {
        self.files.push((name.into(), contents.into()));
    }
}

/// Writing the output folder failed.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct WriteError {
    /// File or folder.
    pub path: PathBuf,
    /// Cause.
    pub source: std::io::Error,
}

/// Create `dir` and write every artifact into it (each through a temporary file renamed into
/// place, so a reader never sees a half-written file).
pub fn write_artifacts(dir: &Path, artifacts: &Artifacts) -> Result<Vec<PathBuf>, WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, contents) in &artifacts.files {
        let path = dir.join(name);
        let tmp = dir.join(format!(".{name}.tmp"));
        std::fs::write(&tmp, contents)
            .and_then(|_| std::fs::rename(&tmp, &path))
            .map_err(|source| WriteError {
                path: path.clone(),
                source,
            })?;
        written.push(path);
    }
    Ok(written)
}
