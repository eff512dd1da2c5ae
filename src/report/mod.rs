//! Writing results: CSV tables, SVG plots and markdown. Every command builds all of its files
//! in memory first ([`Artifacts`]) and writes them only once nothing can fail any more, so bad
//! input never leaves half a report behind.
//!
//! Layer: ground primitives (tables, plots, markdown, the artifact writer); it imports nothing
//! from the crate. `commands` renders its typed results with them.

pub mod carpet;
pub mod contour;
mod finite;
pub mod front_plot;
pub mod html;
pub mod markdown;
pub mod sketch;
pub mod svg;
pub mod table;

use std::path::{Path, PathBuf};

pub use finite::{first_non_finite, strip_marks, NON_FINITE_MARK};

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
    /// How the run was started, for the settings table of each `.html` report.
    pub run: Option<html::RunSettings>,
    /// Every text the input gave (the study's strings and keys): the non-finite guard reads
    /// "Infinity" or "H-inf" there as words, not numbers.
    pub user_text: Vec<String>,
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

/// Largest drawn file (`.svg`, `.html`), bytes: 32 MiB. A browser still opens that; past it a
/// figure has more ticks, points or labels than anyone can read (a study inside every
/// documented range could build a 213 MB chart), so the job is refused as bad input.
pub const MAX_DRAWN_FILE_BYTES: usize = 32 << 20;

/// Largest file of any other kind (tables, JSON), bytes: 1 GiB, above the largest table the
/// documented limits allow on a shipped study (the shake study's frf.csv at 100,000 points
/// would be about 870 MB: 99 rows of about 88 bytes per frequency).
pub const MAX_FILE_BYTES: usize = 1 << 30;

/// The size limit of the file `name`.
pub fn file_byte_limit(name: &str) -> usize {
    if name.ends_with(".svg") || name.ends_with(".html") {
        MAX_DRAWN_FILE_BYTES
    } else {
        MAX_FILE_BYTES
    }
}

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
    /// A file the job built is past its size limit ([`file_byte_limit`]): the study's numbers
    /// make it too large to draw or read. Bad input; nothing is written.
    #[error(
        "`{name}` would be {bytes} bytes, past the limit of {limit} bytes for such a file; \
         nothing was written (docs/limits.md: the study's ranges, frequencies or counts make \
         it too large to draw)"
    )]
    TooLarge {
        /// The file name.
        name: String,
        /// Its size.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// The output folder cannot be created (`--out` names a file, a read-only place …).
    #[error("--out {}: cannot create the output folder: {source}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A file would carry a non-finite number (`inf`, `NaN`): a quantity the job should have
    /// refused or reported as undefined. An internal error; nothing is written.
    #[error(
        "internal error: `{name}` line {line} would contain the non-finite number `{token}`; \
         nothing was written (a quantity overflowed that should have been refused as out of \
         range or reported as undefined; please report it with the input)"
    )]
    NonFinite {
        /// The file name.
        name: String,
        /// 1-based line of the first such number.
        line: usize,
        /// The text found.
        token: String,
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
            WriteError::Name { .. } | WriteError::Folder { .. } | WriteError::TooLarge { .. } => 2,
            WriteError::File { .. } | WriteError::NonFinite { .. } => 1,
        }
    }
}

/// Every artifact name is one file name of at most [`MAX_FILE_NAME_BYTES`], given once.
fn check_names(dir: &Path, files: &[(&str, &[u8])]) -> Result<(), WriteError> {
    let mut seen = std::collections::HashSet::new();
    for &(name, _) in files {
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
        } else if !seen.insert(name) {
            Some("two files of the job have this name".to_string())
        } else {
            None
        };
        if let Some(why) = why {
            return Err(WriteError::Name {
                dir: dir.to_path_buf(),
                name: name.to_string(),
                why,
            });
        }
    }
    Ok(())
}

/// Every file within its size limit ([`file_byte_limit`]).
fn check_sizes(files: &[(&str, &[u8])]) -> Result<(), WriteError> {
    for &(name, contents) in files {
        let limit = file_byte_limit(name);
        if contents.len() > limit {
            return Err(WriteError::TooLarge {
                name: name.to_string(),
                bytes: contents.len(),
                limit,
            });
        }
    }
    Ok(())
}

/// No artifact carries a non-finite number: the one guard every table, report and plot
/// passes, whichever formatting produced it ([`finite`]).
fn check_finite(artifacts: &Artifacts) -> Result<(), WriteError> {
    for (name, contents) in &artifacts.files {
        if let Some((line, token)) = finite::first_non_finite_beside(contents, &artifacts.user_text)
        {
            return Err(WriteError::NonFinite {
                name: name.clone(),
                line,
                token,
            });
        }
    }
    Ok(())
}

/// The `.html` of every `.md` artifact (`report.md` → `report.html`) the job does not write
/// itself: SVGs it links are taken from the job's own files, else from `dir` (a figure an
/// earlier command wrote into the same folder).
fn html_reports(dir: &Path, artifacts: &Artifacts) -> Vec<(String, Vec<u8>)> {
    let image = |file: &str| -> Option<String> {
        let own = artifacts.files.iter().find(|(n, _)| n == file);
        match own {
            Some((_, bytes)) => String::from_utf8(bytes.clone()).ok(),
            None if !file.contains(['/', '\\']) => std::fs::read_to_string(dir.join(file)).ok(),
            None => None,
        }
    };
    artifacts
        .files
        .iter()
        .filter_map(|(name, bytes)| {
            let stem = name.strip_suffix(".md")?;
            let html_name = format!("{stem}.html");
            if artifacts.files.iter().any(|(n, _)| *n == html_name) {
                return None;
            }
            let text = String::from_utf8_lossy(bytes);
            let html = html::to_html(&text, &image, artifacts.run.as_ref());
            Some((html_name, html.into_bytes()))
        })
        .collect()
}

/// Create `dir` and write every artifact into it, and beside each markdown report its
/// self-contained HTML ([`html`]). Each file is first written beside its place under a
/// temporary name; only when all are written are they renamed into place, so a failure
/// part-way (a full disk) leaves neither half a file nor half a report — and a folder this call
/// created is removed again.
pub fn write_artifacts(dir: &Path, artifacts: &Artifacts) -> Result<Vec<PathBuf>, WriteError> {
    check_finite(artifacts)?;
    // Borrowed, not cloned: frf.csv at 100,000 points is a few hundred MB.
    let html = html_reports(dir, artifacts);
    let files: Vec<(&str, &[u8])> = artifacts
        .files
        .iter()
        .chain(&html)
        .map(|(n, c)| (n.as_str(), c.as_slice()))
        .collect();
    check_names(dir, &files)?;
    check_sizes(&files)?;
    let created = !dir.exists();
    std::fs::create_dir_all(dir).map_err(|source| WriteError::Folder {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    let mut failure = None;
    for &(name, contents) in &files {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::table::{num, Table};

    #[test]
    fn a_non_finite_number_is_refused_and_nothing_is_written() {
        let dir = std::env::temp_dir().join(format!("shake_nonfinite_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for bad in [f64::INFINITY, f64::NEG_INFINITY] {
            let mut t = Table::new(&["name", "value"]);
            t.push(vec!["ok".into(), num(1.0)]);
            t.push(vec!["bad".into(), num(bad)]);
            let mut a = Artifacts::default();
            a.file("fine.csv", "x\n1\n");
            a.file("t.csv", t.to_csv());
            let e = write_artifacts(&dir, &a).unwrap_err();
            assert!(matches!(&e, WriteError::NonFinite { name, line: 3, .. } if name == "t.csv"));
            assert_eq!(e.exit_code(), 1);
            assert!(!dir.exists());
        }
        // Formatted by hand (a percentage) it is caught just the same; prose is not.
        assert_eq!(
            first_non_finite(b"| a | -inf% |\n").map(|x| x.1),
            Some("inf".to_string())
        );
        assert_eq!(first_non_finite(b"a\nNaN%\n").map(|x| x.0), Some(2));
        assert_eq!(
            first_non_finite(b"infinite information, info 1e300\n"),
            None
        );
    }

    #[test]
    fn a_file_past_its_size_limit_is_refused_and_nothing_is_written() {
        let dir = std::env::temp_dir().join(format!("shake_too_large_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut a = Artifacts::default();
        a.file("fine.csv", "x\n1\n");
        a.file("chart.svg", vec![b' '; MAX_DRAWN_FILE_BYTES + 1]);
        let e = write_artifacts(&dir, &a).unwrap_err();
        assert!(
            matches!(&e, WriteError::TooLarge { name, limit, .. }
                if name == "chart.svg" && *limit == MAX_DRAWN_FILE_BYTES),
            "{e}"
        );
        assert_eq!(e.exit_code(), 2);
        assert!(!dir.exists());
        // A table of the same size is within its own limit.
        assert_eq!(file_byte_limit("chart.csv"), MAX_FILE_BYTES);
    }
}
