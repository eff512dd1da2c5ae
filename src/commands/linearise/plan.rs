//! A linearisation plan: several measured or rated dampers, each with its friction, rubber,
//! inclination and count per axle, and the thesis's printed values to compare (A.2.1). TOML,
//! every key checked, errors by file, line:column and key.
//!
//! Neighbours: uses `analysis::linearise`, `study`, `units`.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::analysis::linearise::Installation;
use crate::study::{Locator, Seed, StudyError};
use crate::units::UnitSystem;

use super::{Hydraulic, Method, Rubber, Setup};
use crate::commands::JobError;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    linearisation: Header,
    dampers: Vec<DamperSpec>,
    #[serde(default)]
    seeds: Vec<SeedSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    name: String,
    units: UnitSystem,
    #[serde(default)]
    notes: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RubberSpec {
    damping_factor: Spanned<f64>,
    stiffness: Spanned<f64>,
    mass: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DamperSpec {
    name: Spanned<String>,
    #[serde(default)]
    source: String,
    curve: Option<Spanned<String>>,
    rate: Option<Spanned<f64>>,
    #[serde(default)]
    method: Option<Spanned<String>>,
    velocity_limit: Option<Spanned<f64>>,
    amplitude: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
    angle_deg: Option<Spanned<f64>>,
    per_axle: Option<Spanned<f64>>,
    rubber: Option<RubberSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeedSpec {
    quantity: Spanned<String>,
    value: Spanned<f64>,
    #[serde(default)]
    source: String,
    #[serde(default)]
    note: String,
}

/// One damper of a plan.
#[derive(Clone, Debug)]
pub struct PlannedDamper {
    /// Name (the thesis symbol: `v3` …); prefixes its quantities.
    pub name: String,
    /// Where the thesis gives it.
    pub source: String,
    /// What to compute.
    pub setup: Setup,
}

/// A validated plan.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The file.
    pub path: PathBuf,
    /// Title.
    pub name: String,
    /// Units of every number in the plan and its data files.
    pub units: UnitSystem,
    /// Remarks on the source.
    pub notes: Vec<String>,
    /// The dampers, in file order.
    pub dampers: Vec<PlannedDamper>,
    /// Printed values to compare.
    pub seeds: Vec<Seed>,
}

/// Read and validate a plan; curve paths are relative to the plan's folder.
pub fn load(path: &Path) -> Result<Plan, JobError> {
    let src = crate::study::read_study_text(path)?;
    let loc = Locator { path, src: &src };
    let file: PlanFile = toml::from_str(&src).map_err(|e| loc.syntax(&e))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut dampers: Vec<PlannedDamper> = Vec::new();
    for (i, d) in file.dampers.into_iter().enumerate() {
        let damper = DamperCheck {
            loc: &loc,
            index: i,
        }
        .damper(d, base, &dampers)?;
        dampers.push(damper);
    }
    Ok(Plan {
        path: path.to_path_buf(),
        name: file.linearisation.name,
        units: file.linearisation.units,
        notes: file.linearisation.notes,
        dampers,
        seeds: seeds(&loc, file.seeds)?,
    })
}

/// The plan's seeds, each value finite and non-zero.
fn seeds(loc: &Locator, specs: Vec<SeedSpec>) -> Result<Vec<Seed>, StudyError> {
    specs
        .into_iter()
        .map(|s| {
            let location = loc.line_column(s.quantity.span().start);
            if !s.value.get_ref().is_finite() || *s.value.get_ref() == 0.0 {
                return Err(loc.invalid(
                    s.value.span(),
                    "seeds.value",
                    "expected a finite, non-zero number",
                ));
            }
            Ok(Seed {
                quantity: s.quantity.into_inner(),
                value: s.value.into_inner(),
                source: s.source,
                note: s.note,
                location,
            })
        })
        .collect()
}

/// The checks of `[[dampers]]` entry `index`.
struct DamperCheck<'a> {
    loc: &'a Locator<'a>,
    index: usize,
}

impl DamperCheck<'_> {
    fn key(&self, k: &str) -> String {
        format!("dampers[{}].{k}", self.index)
    }

    /// A finite number, > 0 when `positive`, else ≥ 0, within the study's magnitude range
    /// (a `velocity_limit` of 1e-300 is divided by).
    fn number(&self, v: &Spanned<f64>, k: &str, positive: bool) -> Result<f64, StudyError> {
        let x = *v.get_ref();
        let ok = x.is_finite() && if positive { x > 0.0 } else { x >= 0.0 };
        if ok {
            match crate::study::MAGNITUDE_RANGE {
                (lo, hi) if (x != 0.0 && x < lo) || x > hi => Err(self.loc.invalid(
                    v.span(),
                    &self.key(k),
                    format!("out of range: expected 0 or a magnitude from {lo:e} up to {hi:e}, found {x:e}"),
                )),
                _ => Ok(x),
            }
        } else {
            let want = if positive { "> 0" } else { "≥ 0" };
            Err(self.loc.invalid(
                v.span(),
                &self.key(k),
                format!("expected a finite number {want}, found {x}"),
            ))
        }
    }

    /// [`Self::number`] of an optional key.
    fn opt(
        &self,
        v: &Option<Spanned<f64>>,
        k: &str,
        positive: bool,
    ) -> Result<Option<f64>, StudyError> {
        v.as_ref().map(|s| self.number(s, k, positive)).transpose()
    }

    /// `curve` (relative to `base`) or `rate`: exactly one.
    fn hydraulic(&self, d: &DamperSpec, base: &Path) -> Result<Hydraulic, JobError> {
        Ok(match (&d.curve, &d.rate) {
            (Some(c), None) => {
                let file = base.join(c.get_ref());
                let curve = super::read_curve(&file)
                    .map_err(|e| self.loc.data_file(c.span(), &self.key("curve"), e))?;
                Hydraulic::Curve(curve)
            }
            (None, Some(r)) => Hydraulic::Rate(self.number(r, "rate", false)?),
            _ => {
                return Err(self
                    .loc
                    .invalid(
                        d.name.span(),
                        &self.key("curve"),
                        "give exactly one of `curve` (a CSV characteristic) or `rate` (a linear damper)",
                    )
                    .into())
            }
        })
    }

    /// `method`, thesis-area by default.
    fn method(&self, d: &DamperSpec) -> Result<Method, StudyError> {
        match &d.method {
            None => Ok(Method::ThesisArea),
            Some(m) => Method::parse(m.get_ref()).ok_or_else(|| {
                self.loc.invalid(
                    m.span(),
                    &self.key("method"),
                    format!(
                        "expected \"thesis-area\" or \"harmonic\", found \"{}\"",
                        m.get_ref()
                    ),
                )
            }),
        }
    }

    /// The entry as a damper, its name unique among `taken`.
    fn damper(
        &self,
        d: DamperSpec,
        base: &Path,
        taken: &[PlannedDamper],
    ) -> Result<PlannedDamper, JobError> {
        let name = d.name.get_ref().trim().to_string();
        if name.is_empty() || taken.iter().any(|o| o.name == name) {
            return Err(self
                .loc
                .invalid(
                    d.name.span(),
                    &self.key("name"),
                    "expected a unique, non-empty name",
                )
                .into());
        }
        let hydraulic = self.hydraulic(&d, base)?;
        let method = self.method(&d)?;
        let rubber = match &d.rubber {
            None => None,
            Some(r) => Some(Rubber {
                damping_factor: self.number(&r.damping_factor, "rubber.damping_factor", false)?,
                stiffness: self.number(&r.stiffness, "rubber.stiffness", false)?,
                mass: self.number(&r.mass, "rubber.mass", false)?,
            }),
        };
        let angle = self.opt(&d.angle_deg, "angle_deg", false)?.unwrap_or(0.0);
        if angle >= 90.0 {
            let span = d
                .angle_deg
                .as_ref()
                .map(|a| a.span())
                .unwrap_or(d.name.span());
            return Err(self
                .loc
                .invalid(
                    span,
                    &self.key("angle_deg"),
                    format!("expected an angle to the vertical below 90°, found {angle}"),
                )
                .into());
        }
        let setup = Setup {
            hydraulic,
            method,
            velocity_limit: self.opt(&d.velocity_limit, "velocity_limit", true)?,
            amplitude: self.opt(&d.amplitude, "amplitude", true)?,
            friction: self.opt(&d.friction, "friction", false)?.unwrap_or(0.0),
            rubber,
            installation: Installation {
                angle_deg: angle,
                per_axle: self.opt(&d.per_axle, "per_axle", true)?.unwrap_or(1.0),
            },
        };
        setup
            .check()
            .map_err(|m| self.loc.invalid(d.name.span(), &self.key("name"), m))?;
        Ok(PlannedDamper {
            name,
            source: d.source,
            setup,
        })
    }
}
