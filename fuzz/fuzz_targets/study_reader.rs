//! The study reader under coverage-guided fuzzing: `Study::from_str` and the checks `check`
//! runs, then the cheap jobs on what it accepts. The properties, each a crash when broken:
//! no panic; every refusal located (file:line:column and a key, or a model message naming
//! the file); no accepted study that a job then refuses as bad input (exit 2); no job output
//! carrying `inf` or `NaN`.

#![no_main]

use std::path::PathBuf;

use libfuzzer_sys::fuzz_target;
use shake::study::{Study, StudyError};

fn study_path() -> PathBuf {
    // In studies/, so a study's data files and rigid counterpart resolve as shipped.
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../studies/fuzzed.toml"))
}

fn located(e: &StudyError) -> bool {
    match e {
        StudyError::Syntax { line, column, .. } => *line >= 1 && *column >= 1,
        StudyError::Invalid {
            line, column, key, ..
        } => *line >= 1 && *column >= 1 && !key.is_empty(),
        StudyError::DataAt { line, .. } => *line >= 1,
        StudyError::Model { message, .. } => !message.is_empty(),
        StudyError::Read { .. } | StudyError::Data(_) => false,
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() > 64 * 1024 {
        return;
    }
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = study_path();
    let study = match Study::from_str(&path, text) {
        Ok(s) => s,
        Err(e) => {
            assert!(located(&e), "unlocated refusal: {e}");
            return;
        }
    };
    // `check` runs summary's computation too (a seed naming nothing computed is refused
    // there): such a refusal is check's, located, not a job's surprise.
    if let Err(shake::commands::JobError::Study(e)) = shake::commands::summary(&study) {
        assert!(located(&e), "unlocated refusal: {e}");
        return;
    }
    type Job = fn(&Study) -> Result<shake::report::Artifacts, shake::commands::JobError>;
    let jobs: [(&str, Job); 3] = [
        ("modes", shake::commands::modes),
        ("summary", shake::commands::summary),
        ("frf", |s| shake::commands::frf(s, None, None)),
    ];
    for (name, job) in jobs {
        match job(&study) {
            Ok(a) => {
                for (file, bytes) in &a.files {
                    if let Some((line, word)) = shake::report::first_non_finite(bytes) {
                        panic!("{name}: {file} line {line} holds `{word}` for an accepted study");
                    }
                }
            }
            Err(e) if e.exit_code() == 2 => {
                panic!("{name} refused a study `check` accepts: {e}")
            }
            Err(_) => {}
        }
    }
});
