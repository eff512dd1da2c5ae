//! `optimise init PATH [--template six-dof|quarter-car|shake|powertrain] [--units imperial|si]
//! [--force]`: write a commented study to start a new car from. Each template is one of the
//! shipped studies with the thesis's comparison figures (`[[seeds]]`, `[[derived]]`, the
//! Table 5.1/5.2 and A.2.6/A.4 sections, the powertrain's notes) and the link to another file
//! left out, so it stands alone wherever it is written; tests hold that each imperial template
//! builds the same model as its shipped study, that each SI template is the same physical
//! model (its natural frequencies equal the imperial one's), and that every template passes
//! `check` and runs its main job. An existing file is never overwritten without `--force`.
//!
//! Neighbours: uses `units`; used by `main.rs`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::units::UnitSystem;

/// The studies `init` can start from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Template {
    /// The six-DOF pitch-plane car of thesis fig. 3.1 (`studies/hillman_minx_1968.toml`).
    SixDof,
    /// One corner, fig. A.3.1 (`studies/quarter_car_a3.toml`).
    QuarterCar,
    /// The six-DOF car with body bending, §5.2 (`studies/hillman_minx_1968_shake.toml`).
    Shake,
    /// The engine/transmission on three mounts in 3-D
    /// (`studies/hillman_minx_1968_powertrain.toml`), for `optimise powertrain`.
    Powertrain,
}

impl Template {
    /// Every template, in the order `--help` lists them.
    pub const ALL: [Template; 4] = [
        Template::SixDof,
        Template::QuarterCar,
        Template::Shake,
        Template::Powertrain,
    ];

    /// The study text written in imperial units (the thesis's, as the shipped studies).
    pub fn text(self) -> &'static str {
        self.text_in(UnitSystem::Imperial)
    }

    /// The study text written in `units`: the SI texts are the imperial ones converted to 6
    /// significant figures, the same physical model.
    pub fn text_in(self, units: UnitSystem) -> &'static str {
        match (self, units) {
            (Template::SixDof, UnitSystem::Imperial) => include_str!("templates/six_dof.toml"),
            (Template::SixDof, UnitSystem::Si) => include_str!("templates/six_dof_si.toml"),
            (Template::QuarterCar, UnitSystem::Imperial) => {
                include_str!("templates/quarter_car.toml")
            }
            (Template::QuarterCar, UnitSystem::Si) => include_str!("templates/quarter_car_si.toml"),
            (Template::Shake, UnitSystem::Imperial) => include_str!("templates/shake.toml"),
            (Template::Shake, UnitSystem::Si) => include_str!("templates/shake_si.toml"),
            (Template::Powertrain, UnitSystem::Imperial) => {
                include_str!("templates/powertrain.toml")
            }
            (Template::Powertrain, UnitSystem::Si) => include_str!("templates/powertrain_si.toml"),
        }
    }

    /// The shipped study the template comes from (relative to the repository).
    pub fn source(self) -> &'static str {
        match self {
            Template::SixDof => "studies/hillman_minx_1968.toml",
            Template::QuarterCar => "studies/quarter_car_a3.toml",
            Template::Shake => "studies/hillman_minx_1968_shake.toml",
            Template::Powertrain => "studies/hillman_minx_1968_powertrain.toml",
        }
    }
}

/// Why `init` wrote nothing (every cause is exit 2: the path is the user's input).
#[derive(Debug, thiserror::Error)]
pub enum InitError {
    /// The file is there and `--force` was not given.
    #[error("{0}: already exists; choose another path or pass --force to overwrite it")]
    Exists(PathBuf),
    /// The file could not be written (no such folder, no permission …).
    #[error("{path}: cannot write the study: {source}")]
    Write {
        /// The path asked for.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Write `template` in `units` to `path`: a new file only, unless `force`. With `force` the text goes to a
/// temporary file beside `path` first and is renamed over it, so a failing disk never leaves a
/// half-written study.
pub fn init(
    path: &Path,
    template: Template,
    units: UnitSystem,
    force: bool,
) -> Result<(), InitError> {
    let text = template.text_in(units);
    let io = |source| InitError::Write {
        path: path.to_path_buf(),
        source,
    };
    if !force {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::AlreadyExists => InitError::Exists(path.to_path_buf()),
                _ => io(e),
            })?;
        return f.write_all(text.as_bytes()).map_err(|e| {
            let _ = std::fs::remove_file(path);
            io(e)
        });
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".init-tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })
}
