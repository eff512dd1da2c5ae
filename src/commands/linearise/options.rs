//! The command-line form of a linearisation: one characteristic file and its options.
//!
//! Neighbours: uses `analysis::linearise`, `report`, `study` (the magnitude range), `units`.

use std::path::Path;

use crate::analysis::linearise::Installation;
use crate::report::Artifacts;
use crate::study::MAGNITUDE_RANGE;
use crate::units::UnitSystem;

use super::{linearise_curve, linearise_plan, load_plan, Hydraulic, Method, Rubber, Setup};
use crate::commands::JobError;

/// Options as typed (all optional; checked by [`run`]).
#[derive(Clone, Debug, Default)]
pub struct LineariseOptions {
    /// The method [default: thesis-area].
    pub method: Option<Method>,
    /// K.
    pub velocity_limit: Option<f64>,
    /// V of the harmonic method.
    pub amplitude: Option<f64>,
    /// Coulomb friction ±F per damper position.
    pub friction: Option<f64>,
    /// Rubber damping factor δ.
    pub rubber_damping: Option<f64>,
    /// Rubber spring k.
    pub stiffness: Option<f64>,
    /// Mass m on the rubber.
    pub mass: Option<f64>,
    /// Inclination to the vertical, degrees.
    pub angle_deg: Option<f64>,
    /// Dampers per axle.
    pub per_axle: Option<f64>,
    /// Units of a characteristic CSV (required unless its column names state them).
    pub units: Option<UnitSystem>,
}

impl LineariseOptions {
    fn any_set(&self) -> bool {
        self.method.is_some()
            || self.velocity_limit.is_some()
            || self.amplitude.is_some()
            || self.friction.is_some()
            || self.rubber_damping.is_some()
            || self.stiffness.is_some()
            || self.mass.is_some()
            || self.angle_deg.is_some()
            || self.per_axle.is_some()
            || self.units.is_some()
    }
}

/// A number option: finite, ≥ 0 (> 0 if `positive`), and, unless 0, inside the magnitudes a
/// study's numbers may have (past them δ·2√(k m) and A/K² overflow to infinity).
fn checked(name: &str, v: Option<f64>, positive: bool) -> Result<Option<f64>, JobError> {
    let (lo, hi) = MAGNITUDE_RANGE;
    match v {
        Some(x) if !x.is_finite() || x < 0.0 || (positive && x == 0.0) => {
            Err(JobError::Argument(format!(
                "--{name}: expected a finite number {}, found {x}",
                if positive { "> 0" } else { "≥ 0" }
            )))
        }
        Some(x) if x != 0.0 && !(lo..=hi).contains(&x) => Err(JobError::Argument(format!(
            "--{name}: out of range: expected a magnitude from {lo:e} up to {hi:e}, found {x:e}"
        ))),
        other => Ok(other),
    }
}

/// Run `optimise linearise INPUT`: a `.toml` plan, or a characteristic CSV with `options`.
pub fn run(input: &Path, options: &LineariseOptions) -> Result<Artifacts, JobError> {
    if input.extension().is_some_and(|e| e == "toml") {
        if options.any_set() {
            return Err(JobError::Argument(format!(
                "{}: a plan sets method, limits, friction, rubber, angle and count per damper; the command-line options apply to a single characteristic CSV",
                input.display()
            )));
        }
        return linearise_plan(&load_plan(input)?);
    }
    let method = options.method.unwrap_or(Method::ThesisArea);
    let header = super::column_units::curve_header(input)?;
    let units = super::column_units::curve_units(input, &header, options.units)?;
    if method == Method::ThesisArea && options.amplitude.is_some() {
        return Err(JobError::Argument(
            "--amplitude applies to --method harmonic; the thesis-area method uses --velocity-limit".into(),
        ));
    }
    let rubber = match (options.rubber_damping, options.stiffness, options.mass) {
        (None, None, None) => None,
        (Some(d), Some(k), Some(m)) => Some(Rubber {
            damping_factor: checked("rubber-damping", Some(d), false)?.unwrap_or(d),
            stiffness: checked("stiffness", Some(k), false)?.unwrap_or(k),
            mass: checked("mass", Some(m), false)?.unwrap_or(m),
        }),
        _ => {
            return Err(JobError::Argument(
                "rubber damping needs all three of --rubber-damping δ, --stiffness k and --mass m (v_i = δ·2√(k m))".into(),
            ))
        }
    };
    let angle = checked("angle-deg", options.angle_deg, false)?.unwrap_or(0.0);
    let setup = Setup {
        hydraulic: Hydraulic::Curve(super::read_curve_named(
            input,
            &header.names.iter().map(String::as_str).collect::<Vec<_>>(),
        )?),
        method,
        velocity_limit: checked("velocity-limit", options.velocity_limit, true)?,
        amplitude: checked("amplitude", options.amplitude, true)?,
        friction: checked("friction", options.friction, false)?.unwrap_or(0.0),
        rubber,
        installation: Installation {
            angle_deg: angle,
            per_axle: checked("per-axle", options.per_axle, true)?.unwrap_or(1.0),
        },
    };
    linearise_curve(input, &setup, units)
}
