//! Writing results: CSV tables, SVG plots and markdown. Every command builds all of its files
//! in memory first ([`Artifacts`]) and writes them only once nothing can fail any more, so bad
//! input never leaves half a report behind.
//!
//! Layer: ground primitives (tables, plots, markdown, the artifact writer); it imports nothing
//! from the crate. `commands` renders its typed results with them.

pub mod carpet;
pub mod contour;
pub mod front_plot;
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

/// Longest file name written (bytes): 255 is the limit of ext4, APFS and NTFS, less room for
/// the `.` and `.tmp` of the staging name.
pub const MAX_FILE_NAME_BYTES: usize = 250;

/// Writing the output folder failed. Nothing of the job is left behind in either case.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// A file name the job built is not one file name (too long, empty, a path, twice): bad
    /// input, since names come from the study.
    #[error("cannot write `{name}` into {}: {why}", dir.display())]
    Name {
        /// Output folder.
        dir: PathBuf,
        /// The file name.
        name: String,
        /// What is wrong with it.
        why: String,
    },
    /// The output folder cannot be created (`--out` names a file, a read-only place …).
    #[error("--out {}: cannot create the output folder: {source}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A file could not be written (disk full …).
    #[error("{}: {source}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
}

impl WriteError {
    /// Exit code: 2 for a name or an `--out` the user chose badly, 1 for a failing disk.
    pub fn exit_code(&self) -> u8 {
        match self {
            WriteError::Name { .. } | WriteError::Folder { .. } => 2,
            WriteError::File { .. } => 1,
        }
    }
}

/// Every artifact name is one file name of at most [`MAX_FILE_NAME_BYTES`], given once.
fn check_names(dir: &Path, artifacts: &Artifacts) -> Result<(), WriteError> {
    let mut seen = std::collections::HashSet::new();
    for (name, _) in &artifacts.files {
        let why = if name.is_empty() || name == "." || name == ".." {
            Some("expected a file name, found an empty one".to_string())
        } else if name.contains(['/', '\\', '\0']) {
            Some("expected one file name, found a path".to_string())
        } else if name.len() > MAX_FILE_NAME_BYTES {
            Some(format!(
                "expected a file name of at most {MAX_FILE_NAME_BYTES} bytes, found {} \
                 (shorten the name it is built from)",
                name.len()
            ))
        } else if !seen.insert(name.as_str()) {
            Some("two files of the job have this name".to_string())
        } else {
            None
        };
        if let Some(why) = why {
            return Err(WriteError::Name {
                dir: dir.to_path_buf(),
                name: name.clone(),
                why,
            });
        }
    }
    Ok(())
}

/// Create `dir` and write every artifact into it. Each file is first written beside its place
/// under a temporary name; only when all are written are they renamed into place, so a failure
/// part-way (a full disk) leaves neither half a file nor half a report — and a folder this call
/// created is removed again.
pub fn write_artifacts(dir: &Path, artifacts: &Artifacts) -> Result<Vec<PathBuf>, WriteError> {
    check_names(dir, artifacts)?;
    let created = !dir.exists();
    std::fs::create_dir_all(dir).map_err(|source| WriteError::Folder {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    let mut failure = None;
    for (name, contents) in &artifacts.files {
        let tmp = dir.join(format!(".{name}.tmp"));
        let path = dir.join(name);
        if let Err(source) = std::fs::write(&tmp, contents) {
            let _ = std::fs::remove_file(&tmp);
            failure = Some(WriteError::File { path, source });
            break;
        }
        staged.push((tmp, path));
    }
    if failure.is_none() {
        let renamed = staged
            .iter()
            .position(|(tmp, path)| std::fs::rename(tmp, path).is_err());
        if let Some(i) = renamed {
            let (tmp, path) = &staged[i];
            failure = Some(WriteError::File {
                path: path.clone(),
                source: std::io::Error::other(format!(
                    "cannot rename {} into place",
                    tmp.display()
                )),
            });
            staged.drain(..i);
        }
    }
    match failure {
        None => Ok(staged.into_iter().map(|(_, path)| path).collect()),
        Some(e) => {
            for (tmp, _) in &staged {
                let _ = std::fs::remove_file(tmp);
            }
            if created {
                let _ = std::fs::remove_dir(dir);
            }
            Err(e)
        }
    }
}
