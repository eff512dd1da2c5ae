//! Powertrain studies (issue 13): a six-DOF powertrain on N mounts, its excitations and its
//! frequency-placement targets, read from TOML and validated with located errors.
//!
//! A powertrain study is its own kind of file — it has no pitch-plane network, excitation or
//! outputs — but it shares the `[study]` section, the [`Locator`](super::Locator) and the error
//! type of the pitch-plane studies. Loading is all-or-nothing like theirs: a non-positive-definite
//! inertia, mounts that leave a rigid-body motion free (the motion is named), axes that are not
//! a rotation, an unknown direction or an rpm of zero are each an error at the line and column
//! that caused it.
//!
//! ```
//! use std::path::Path;
//! use shake::study::powertrain::PowertrainStudy;
//! let bad = r#"
//! [study]
//! name = "t"
//! units = "si"
//! [powertrain]
//! name = "engine"
//! mass = 150
//! centre_of_gravity = [0, 0, 0]
//! inertia = { xx = 8, yy = 10, zz = -1 }
//! crankshaft_axis = [0, 1, 0]
//! idle_rpm = 800
//! firing_order = 2
//! "#;
//! let err = PowertrainStudy::from_str(Path::new("p.toml"), bad).unwrap_err().to_string();
//! assert!(err.starts_with("p.toml:9:"), "{err}");
//! ```

mod layout;
mod placement;
mod robust;
mod schema;
mod transmitted;
mod validate;

pub use layout::Layout;
pub use robust::PowertrainRobust;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use crate::analysis::powertrain::Excitation;
use crate::model::spatial::{Direction, SpatialSystem};
use crate::units::UnitSystem;

use super::StudyError;

/// Where a study file's `[powertrain]` table is (its byte span), when it has one: the one
/// thing that makes it a powertrain study. Read from the parsed TOML, so `[ powertrain ]`,
/// `powertrain = { … }` and `[powertrain.x]` count and a `[powertrain]` in a comment or a
/// string does not; `None` also for text that is not TOML (the loader then says where).
pub fn powertrain_table(src: &str) -> Option<std::ops::Range<usize>> {
    #[derive(serde::Deserialize)]
    struct Kind {
        powertrain: Option<toml::Spanned<toml::Value>>,
    }
    toml::from_str::<Kind>(src)
        .ok()?
        .powertrain
        .map(|p| p.span())
}

/// The drive-torque reaction on the powertrain: torque × first gear × final drive.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveTorque {
    /// Maximum engine torque.
    pub engine_torque: f64,
    /// First-gear ratio.
    pub first_gear: f64,
    /// Final-drive ratio (1 where the final drive is not part of the powertrain).
    pub final_drive: f64,
}

impl DriveTorque {
    /// The reaction torque about the crankshaft axis.
    pub fn reaction(&self) -> f64 {
        self.engine_torque * self.first_gear * self.final_drive
    }
}

/// A frequency band for the mode a direction dominates.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The dominant direction of the mode the band is for.
    pub mode: Direction,
    /// Lower edge, Hz.
    pub low_hz: f64,
    /// Upper edge, Hz.
    pub high_hz: f64,
    /// Least KED share in that direction (0–1), if a target.
    pub min_ked: Option<f64>,
}

/// Frequency-placement rules (§1.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// Engles: every mount frequency below this factor × the idle firing frequency (0.7).
    pub idle_factor: f64,
    /// Pickford: below this factor × the idle firing frequency (0.4).
    pub pickford_factor: f64,
    /// Wheel-hop frequency to keep away from, Hz, and where it comes from.
    pub wheel_hop: Option<(f64, String)>,
    /// Bands per mode.
    pub bands: Vec<Band>,
}

/// A validated powertrain study.
#[derive(Clone, Debug)]
pub struct PowertrainStudy {
    /// The file it came from.
    pub path: PathBuf,
    /// Title.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Remarks on the source.
    pub notes: Vec<String>,
    /// Units of every number in the file and every output.
    pub units: UnitSystem,
    /// The powertrain (body 0) on its mounts.
    pub system: SpatialSystem,
    /// Unit vector of the crankshaft axis.
    pub crankshaft_axis: Vector3<f64>,
    /// Idle speed, rev/min.
    pub idle_rpm: f64,
    /// Firing impulses per crank revolution.
    pub firing_order: f64,
    /// The drive-torque reaction, if stated.
    pub drive: Option<DriveTorque>,
    /// Excitations over `rpm`.
    pub excitations: Vec<Excitation>,
    /// Engine speeds of the forced response, rev/min.
    pub rpm: Vec<f64>,
    /// Named points whose motion is reported.
    pub points: Vec<(String, Vector3<f64>)>,
    /// Placement rules and bands.
    pub placement: Placement,
    /// The mount-layout optimisation (`[layout]`), if any.
    pub layout: Option<Layout>,
    /// The layout made robust over mount-rate scatter (`[robust]`), if any.
    pub robust: Option<PowertrainRobust>,
}

impl PowertrainStudy {
    /// Read and validate a powertrain study file.
    pub fn load(path: &Path) -> Result<PowertrainStudy, StudyError> {
        let src = crate::study::read_study_text(path)?;
        PowertrainStudy::from_str(path, &src)
    }

    /// Parse and validate study text; `path` is used in messages only.
    pub fn from_str(path: &Path, src: &str) -> Result<PowertrainStudy, StudyError> {
        validate::parse(path, src)
    }

    /// The idle firing frequency, Hz: firing order × idle rpm / 60.
    pub fn idle_firing_hz(&self) -> f64 {
        self.firing_order * self.idle_rpm / 60.0
    }

    /// The file stem, for the default output folder.
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "powertrain".to_string())
    }
}
