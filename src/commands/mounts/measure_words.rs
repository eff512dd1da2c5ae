//! How a measure reads in the mounts job's files: its unit (per unit of its load case's force,
//! or under the load case's amplitude) and its one-line description — shared by the front's
//! and the carpets' views.

use crate::model::{response_unit_under, LoadPoint};
use crate::optimise::problem::{Measure, MeasureKind};
use crate::report::table::{plain, sig};
use crate::study::Study;

use super::optimality::amplitude_unit;

/// A measure's unit: per unit of its load case's force at the reference frequency (or of its
/// road displacement).
pub fn measure_unit(study: &Study, m: &Measure) -> String {
    let unit = if m.road.is_some() {
        format!("{}/s², weighted", study.units.length())
    } else if m.normalise_static {
        "1 (× static)".to_string()
    } else {
        response_unit_under(
            study.units,
            &study.outputs[m.output],
            &study.load_cases[m.load_case],
        )
    };
    if m.load_case == 0 {
        unit
    } else {
        format!("{unit} of {}", study.load_cases[m.load_case].name)
    }
}

/// How a measure is read in the report, stdout, the CSV columns added for it and the plots:
/// the value computed (per unit of its load case) times `scale`, in `unit`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// Multiplier on the computed value: the load case's amplitude (at its reference
    /// frequency) for a named `[[load_cases]]` force or moment, 1 otherwise.
    pub scale: f64,
    /// The unit the scaled value is in.
    pub unit: String,
    /// " under engine_secondary (124 lbf at 50 Hz, ∝ f²)", or "" for the default load case.
    pub under: String,
}

impl Reading {
    /// "lbf under engine_secondary (124 lbf at 50 Hz, ∝ f²)".
    pub fn label(&self) -> String {
        format!("{}{}", self.unit, self.under)
    }

    /// The unit and load case's name, short enough for a CSV header: "lbf under engine_secondary".
    pub fn header(&self, study: &Study, m: &Measure) -> String {
        if m.load_case == 0 {
            self.unit.clone()
        } else {
            format!("{} under {}", self.unit, study.load_cases[m.load_case].name)
        }
    }
}

/// How measure `m` reads: under a named `[[load_cases]]` with a force or moment amplitude, the
/// response per unit of it times that amplitude, in the unit a constraint on the same
/// response uses (lbf for a transmitted force): so the noise front reads against the noise
/// limit. Under the study's `[excitation]` (the objective's load case) a measure stays a
/// transfer function per unit force, as the objective and the thesis's mobilities do; under
/// a road case (amplitude 1) it stays per unit road displacement.
pub fn measure_reading(study: &Study, m: &Measure) -> Reading {
    let case = &study.load_cases[m.load_case];
    let physical = matches!(case.point, LoadPoint::Force(_) | LoadPoint::Moment(_));
    if m.load_case == 0 || !physical || m.road.is_some() || m.normalise_static {
        return Reading {
            scale: 1.0,
            unit: measure_unit(study, m),
            under: String::new(),
        };
    }
    let per = match case.point {
        LoadPoint::Moment(_) => format!("{}·{}", study.units.force(), study.units.length()),
        _ => study.units.force().to_string(),
    };
    let growth = if case.exponent == 0.0 {
        String::new()
    } else if case.exponent == 2.0 {
        ", ∝ f²".to_string()
    } else {
        format!(", ∝ f^{}", plain(case.exponent))
    };
    let at = if case.exponent == 0.0 {
        String::new()
    } else {
        format!(" at {} Hz", plain(case.reference_hz))
    };
    Reading {
        scale: case.force.abs(),
        unit: amplitude_unit(study, &study.outputs[m.output]),
        under: format!(
            " under {} ({} {per}{at}{growth})",
            case.name,
            plain(case.force.abs())
        ),
    }
}

/// "peak of body_z over 10–20 Hz".
pub fn measure_text(study: &Study, m: &Measure) -> String {
    let kind = match m.kind {
        MeasureKind::Peak => "peak",
        MeasureKind::Rms => "RMS",
        MeasureKind::WeightedRms => "weighted RMS",
    };
    format!(
        "{kind} of {} over {}–{} Hz",
        study.outputs[m.output].name,
        sig(m.band_hz.0, 4),
        sig(m.band_hz.1, 4)
    )
}
