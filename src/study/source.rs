//! Reading a study (or plan) file's text: a size limit checked while reading, so
//! `check /dev/zero` stops after 4 MiB instead of reading 2 GB, and invalid UTF-8 located by
//! line:column like every other error.
//!
//! Neighbours: uses `study::error`; used by `study`, `study::powertrain`, `commands::check`,
//! `commands::linearise::plan`.

use std::io::Read;
use std::path::Path;

use super::error::StudyError;

/// Largest study file, bytes: the biggest shipped study is about 30 kB; 4 MiB leaves room
/// for any hand-written one and bounds what a mistyped path can make the reader hold.
pub const MAX_STUDY_BYTES: u64 = 4 * 1024 * 1024;

/// The text of `path`, or a located error: over [`MAX_STUDY_BYTES`] (refused before reading
/// more than that), or not UTF-8 (at the line:column of the first bad byte).
pub fn read_study_text(path: &Path) -> Result<String, StudyError> {
    let read_error = |source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(read_error)?;
    let mut bytes = Vec::new();
    file.take(MAX_STUDY_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > MAX_STUDY_BYTES {
        return Err(read_error(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "the file is larger than {} MiB, the limit of a study file; is it the study?",
                MAX_STUDY_BYTES / (1024 * 1024)
            ),
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // `good` is valid UTF-8 by construction; lossy only to avoid a second error path.
        let before = String::from_utf8_lossy(good);
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        StudyError::Syntax {
            path: path.to_path_buf(),
            line,
            column,
            message: format!(
                "invalid UTF-8 (byte 0x{:02x}): a study is UTF-8 text",
                e.as_bytes().get(good.len()).copied().unwrap_or_default()
            ),
        }
    })
}
