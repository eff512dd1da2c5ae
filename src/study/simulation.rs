//! The `[simulation]` section: what `optimise simulate` integrates (see the README for the
//! keys). Frequency-domain jobs ignore it. Data files it names (damper curves, force
//! histories, road profiles) are read relative to the study's folder and checked here, so a
//! bad file fails at load time with its own row and column.
//!
//! Neighbours: uses `analysis::road`, `model`, `model::nonlinear`, `record`, `study::error`,
//! `units`; used by `study::schema`, `study::validate`.

use std::collections::HashSet;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::error::{Locator, StudyError, GROUND};
use crate::analysis::road::CLASSES;
use crate::model::nonlinear::{
    default_friction_velocity, ConnectorLaw, DamperCurve, Friction, History, ModifiedStep,
    RoadInput, RoadSurface, Simulation, SpeedTable, TransientInput,
};
use crate::model::{Attachment, DampingCase, Network};
use crate::units::UnitSystem;

mod data_files;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    pub case: Option<Spanned<String>>,
    pub duration: Option<Spanned<f64>>,
    pub sample_rate_hz: Option<Spanned<f64>>,
    pub relative_tolerance: Option<Spanned<f64>>,
    pub drop: Option<Spanned<DropSpec>>,
    pub force_history: Option<Spanned<ForceHistorySpec>>,
    pub road: Option<Spanned<RoadSpec>>,
    #[serde(default)]
    pub connectors: Vec<LawSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropSpec {
    pub start: Spanned<f64>,
    pub rise_time: Spanned<f64>,
    pub level: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceHistorySpec {
    pub file: Spanned<String>,
    pub time_column: Option<String>,
    pub force_column: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    pub front: Spanned<String>,
    pub rear: Option<Spanned<String>>,
    pub wheelbase: Option<Spanned<f64>>,
    pub speed_mph: Option<Spanned<f64>>,
    pub speed_kmh: Option<Spanned<f64>>,
    pub iso8608_class: Option<Spanned<String>>,
    pub seed: Option<Spanned<i64>>,
    pub profile_file: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawSpec {
    pub name: Spanned<String>,
    pub damping_curve: Option<Spanned<String>>,
    pub friction: Option<Spanned<f64>>,
    pub friction_velocity: Option<Spanned<f64>>,
    #[serde(default)]
    pub lift_off: bool,
    pub speed_damping: Option<Spanned<SpeedDampingSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedDampingSpec {
    pub speed_mph: Option<Vec<f64>>,
    pub speed_kmh: Option<Vec<f64>>,
    pub rate: Vec<f64>,
    pub elements: Option<f64>,
}

type Result<T> = std::result::Result<T, StudyError>;

/// Study length per second in one mph / one km/h.
fn speed_factor(units: UnitSystem, mph: bool) -> f64 {
    let metres_per_s = if mph { 0.44704 } else { 1.0 / 3.6 };
    metres_per_s / units.to_si().length
}

pub(super) struct Context<'a> {
    pub loc: &'a Locator<'a>,
    pub units: UnitSystem,
    pub network: &'a Network,
    pub cases: &'a [DampingCase],
}

impl Context<'_> {
    fn err<T>(&self, at: std::ops::Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Result<f64> {
        self.loc.positive(v, key, what)
    }

    fn data_path(&self, file: &Spanned<String>) -> std::path::PathBuf {
        let dir = self.loc.path.parent().unwrap_or(Path::new("."));
        dir.join(file.get_ref())
    }

    fn connector(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        self.loc.connector(self.network, name, key)
    }

    /// A connector with one end on ground (a tyre), for road wheels and lift-off.
    fn to_ground(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        let j = self.connector(name, key)?;
        let c = &self.network.connectors[j];
        if c.a != Attachment::Ground && c.b != Attachment::Ground {
            return self.err(
                name.span(),
                key,
                format!("connector `{}` has no end on `{GROUND}`", c.name),
            );
        }
        Ok(j)
    }

    pub fn run(&self, spec: &SimulationSpec) -> Result<Simulation> {
        let case = match &spec.case {
            Some(c) => self.loc.case(self.cases, c, "simulation.case")?,
            None => 0,
        };
        let duration = match &spec.duration {
            Some(d) => self.positive(d, "simulation.duration", "record length in s")?,
            None => 5.0,
        };
        let sample_rate_hz = match &spec.sample_rate_hz {
            Some(r) => self.positive(r, "simulation.sample_rate_hz", "sampling rate in Hz")?,
            None => 320.0,
        };
        if duration * sample_rate_hz < 2.0 {
            let at = spec.duration.as_ref().map(|d| d.span()).unwrap_or(0..0);
            return self.err(
                at,
                "simulation.duration",
                format!(
                    "expected a record of at least 2 samples ({} s at {sample_rate_hz} Hz), found {duration} s",
                    2.0 / sample_rate_hz
                ),
            );
        }
        if duration * sample_rate_hz > 5e6 {
            let at = spec.duration.as_ref().map(|d| d.span()).unwrap_or(0..0);
            return self.err(
                at,
                "simulation.duration",
                format!(
                    "{} samples is more than the 5 000 000 a record may hold",
                    duration * sample_rate_hz
                ),
            );
        }
        let relative_tolerance = match &spec.relative_tolerance {
            Some(t) => {
                let v = self.positive(t, "simulation.relative_tolerance", "tolerance")?;
                if v >= 0.1 {
                    return self.err(
                        t.span(),
                        "simulation.relative_tolerance",
                        "expected a tolerance below 0.1",
                    );
                }
                v
            }
            None => 1e-8,
        };
        let input = self.input(spec)?;
        let laws = self.laws(spec)?;
        Ok(Simulation {
            case,
            duration,
            sample_rate_hz,
            input,
            laws,
            relative_tolerance,
        })
    }

    /// The one input of `[simulation]`: a drop, a force history or a road.
    fn input(&self, spec: &SimulationSpec) -> Result<TransientInput> {
        Ok(match (&spec.drop, &spec.force_history, &spec.road) {
            (Some(d), None, None) => TransientInput::Drop(self.drop_input(d.get_ref())?),
            (None, Some(f), None) => {
                let f = f.get_ref();
                let t = f.time_column.as_deref().unwrap_or("time");
                let p = f.force_column.as_deref().unwrap_or("force");
                let cols = self.data_columns(&f.file, "simulation.force_history.file", &[t, p])?;
                TransientInput::Force(History {
                    x: cols.values[0].clone(),
                    y: cols.values[1].clone(),
                })
            }
            (None, None, Some(r)) => TransientInput::Road(self.road(r)?),
            (d, f, r) => {
                let at = [
                    d.as_ref().map(|x| x.span()),
                    f.as_ref().map(|x| x.span()),
                    r.as_ref().map(|x| x.span()),
                ]
                .into_iter()
                .flatten()
                .nth(1)
                .unwrap_or(0..0);
                return self.err(
                    at,
                    "simulation",
                    "give exactly one input: [simulation.drop], [simulation.force_history] or [simulation.road]",
                );
            }
        })
    }

    /// `[simulation.drop]`: the modified step of §4.1.2.1.
    fn drop_input(&self, d: &DropSpec) -> Result<ModifiedStep> {
        let start = *d.start.get_ref();
        if !start.is_finite() || start < 0.0 {
            return self.err(
                d.start.span(),
                "simulation.drop.start",
                format!("expected a time ≥ 0 in s, found {start}"),
            );
        }
        Ok(ModifiedStep {
            start,
            rise_time: self.positive(
                &d.rise_time,
                "simulation.drop.rise_time",
                "rise time in s",
            )?,
            level: {
                let l = *d.level.get_ref();
                if !l.is_finite() || l == 0.0 {
                    return self.err(
                        d.level.span(),
                        "simulation.drop.level",
                        format!(
                            "expected a non-zero finite force in {}, found {l}",
                            self.units.force()
                        ),
                    );
                }
                l
            },
        })
    }

    /// `[[simulation.connectors]]`: the nonlinear laws, one per connector at most.
    fn laws(&self, spec: &SimulationSpec) -> Result<Vec<ConnectorLaw>> {
        let mut laws = Vec::new();
        let mut seen = HashSet::new();
        for (i, l) in spec.connectors.iter().enumerate() {
            let key = format!("simulation.connectors[{i}]");
            let j = self.connector(&l.name, &format!("{key}.name"))?;
            if !seen.insert(j) {
                return self.err(
                    l.name.span(),
                    &format!("{key}.name"),
                    format!("`{}` has two entries", l.name.get_ref()),
                );
            }
            let key = format!("simulation.connectors.{}", l.name.get_ref());
            if l.lift_off {
                self.to_ground(&l.name, &format!("{key}.lift_off"))?;
            }
            let curve = self.damping_curve(l, &key)?;
            if let (Some(c), Some(file)) = (&curve, &l.damping_curve) {
                self.curve_within_step_limit(c, j, file, &format!("{key}.damping_curve"))?;
            }
            let friction = self.friction(l, &key)?;
            let speed_damping = match &l.speed_damping {
                Some(sd) => Some(self.speed_table(sd, &format!("{key}.speed_damping"))?),
                None => None,
            };
            if curve.is_some() && speed_damping.is_some() {
                return self.err(
                    l.name.span(),
                    &key,
                    "give damping_curve or speed_damping, not both",
                );
            }
            laws.push(ConnectorLaw {
                connector: j,
                curve,
                friction,
                lift_off: l.lift_off,
                speed_damping,
            });
        }
        Ok(laws)
    }

    /// A connector's `damping_curve`: a velocity, bump, rebound CSV.
    fn damping_curve(&self, l: &LawSpec, key: &str) -> Result<Option<DamperCurve>> {
        Ok(match &l.damping_curve {
            Some(file) => {
                let cols = self.data_columns(
                    file,
                    &format!("{key}.damping_curve"),
                    &["velocity", "bump", "rebound"],
                )?;
                let c = DamperCurve::new(
                    cols.values[0].clone(),
                    cols.values[1].clone(),
                    cols.values[2].clone(),
                )
                .map_err(|m| {
                    self.loc.invalid(
                        file.span(),
                        &format!("{key}.damping_curve"),
                        format!("{}: {m}", file.get_ref()),
                    )
                })?;
                Some(c)
            }
            None => None,
        })
    }

    /// A connector's Coulomb `friction` (and its smoothing velocity).
    fn friction(&self, l: &LawSpec, key: &str) -> Result<Option<Friction>> {
        Ok(match &l.friction {
            Some(f) => Some(Friction {
                force: self.positive(
                    f,
                    &format!("{key}.friction"),
                    &format!("friction force in {}", self.units.force()),
                )?,
                velocity: match &l.friction_velocity {
                    Some(v) => {
                        self.positive(v, &format!("{key}.friction_velocity"), "smoothing velocity")?
                    }
                    None => default_friction_velocity(self.units),
                },
            }),
            None => {
                if let Some(v) = &l.friction_velocity {
                    return self.err(
                        v.span(),
                        &format!("{key}.friction_velocity"),
                        "friction_velocity without friction",
                    );
                }
                None
            }
        })
    }

    fn road(&self, spec: &Spanned<RoadSpec>) -> Result<RoadInput> {
        let r = spec.get_ref();
        let front = self.to_ground(&r.front, "simulation.road.front")?;
        let mut wheels = vec![(front, 0.0)];
        match (&r.rear, &r.wheelbase) {
            (Some(rear), Some(wb)) => {
                let j = self.to_ground(rear, "simulation.road.rear")?;
                if j == front {
                    return self.err(
                        rear.span(),
                        "simulation.road.rear",
                        "the rear wheel is the front wheel",
                    );
                }
                wheels.push((
                    j,
                    self.positive(
                        wb,
                        "simulation.road.wheelbase",
                        &format!("wheelbase in {}", self.units.length()),
                    )?,
                ));
            }
            (Some(rear), None) => {
                return self.err(
                    rear.span(),
                    "simulation.road.wheelbase",
                    "a rear wheel needs `wheelbase` (its lag behind the front wheel)",
                )
            }
            (None, Some(wb)) => {
                return self.err(
                    wb.span(),
                    "simulation.road.rear",
                    "`wheelbase` without a `rear` wheel",
                )
            }
            (None, None) => {}
        }
        let speed = match (&r.speed_mph, &r.speed_kmh) {
            (Some(v), None) => {
                self.positive(v, "simulation.road.speed_mph", "speed in mph")?
                    * speed_factor(self.units, true)
            }
            (None, Some(v)) => {
                self.positive(v, "simulation.road.speed_kmh", "speed in km/h")?
                    * speed_factor(self.units, false)
            }
            _ => {
                return self.err(
                    spec.span(),
                    "simulation.road",
                    "give the forward speed as `speed_mph` or `speed_kmh` (one of them)",
                )
            }
        };
        let surface = self.surface(spec)?;
        Ok(RoadInput {
            wheels,
            speed,
            surface,
        })
    }

    /// The road's surface: an ISO 8608 class (and seed) or a profile file.
    fn surface(&self, spec: &Spanned<RoadSpec>) -> Result<RoadSurface> {
        let r = spec.get_ref();
        Ok(match (&r.iso8608_class, &r.profile_file) {
            (Some(c), None) => {
                let letter = c.get_ref().trim().to_ascii_uppercase();
                let Some(class) = CLASSES
                    .iter()
                    .position(|k| letter.len() == 1 && letter.starts_with(*k))
                else {
                    return self.err(
                        c.span(),
                        "simulation.road.iso8608_class",
                        format!("expected a class letter A to H, found `{}`", c.get_ref()),
                    );
                };
                let seed = match &r.seed {
                    Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
                    Some(s) => {
                        return self.err(
                            s.span(),
                            "simulation.road.seed",
                            "expected a whole number ≥ 0",
                        )
                    }
                    None => 1,
                };
                RoadSurface::Iso8608 { class, seed }
            }
            (None, Some(file)) => {
                if let Some(s) = &r.seed {
                    return self.err(
                        s.span(),
                        "simulation.road.seed",
                        "a seed only applies to an iso8608_class road",
                    );
                }
                let cols = self.data_columns(
                    file,
                    "simulation.road.profile_file",
                    &["distance", "height"],
                )?;
                RoadSurface::Profile(History {
                    x: cols.values[0].clone(),
                    y: cols.values[1].clone(),
                })
            }
            _ => {
                return self.err(
                    spec.span(),
                    "simulation.road",
                    "give the surface as `iso8608_class` or `profile_file` (one of them)",
                )
            }
        })
    }

    fn speed_table(&self, sd: &Spanned<SpeedDampingSpec>, key: &str) -> Result<(SpeedTable, f64)> {
        let s = sd.get_ref();
        let (speeds, factor) = match (&s.speed_mph, &s.speed_kmh) {
            (Some(v), None) => (v, speed_factor(self.units, true)),
            (None, Some(v)) => (v, speed_factor(self.units, false)),
            _ => {
                return self.err(
                    sd.span(),
                    key,
                    "give the speeds as `speed_mph` or `speed_kmh` (one of them)",
                )
            }
        };
        if speeds.is_empty() || speeds.len() != s.rate.len() {
            return self.err(
                sd.span(),
                key,
                format!(
                    "expected as many rates as speeds (≥ 1), found {} speeds and {} rates",
                    speeds.len(),
                    s.rate.len()
                ),
            );
        }
        if speeds.windows(2).any(|w| w[1] <= w[0])
            || speeds.iter().any(|v| !v.is_finite() || *v < 0.0)
        {
            return self.err(
                sd.span(),
                key,
                "speeds must be finite, ≥ 0 and ascend strictly",
            );
        }
        if s.rate.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return self.err(
                sd.span(),
                &format!("{key}.rate"),
                format!("rates must be finite and ≥ 0 ({})", self.units.damping()),
            );
        }
        let elements = s.elements.unwrap_or(1.0);
        if !elements.is_finite() || elements <= 0.0 {
            return self.err(
                sd.span(),
                &format!("{key}.elements"),
                format!("expected a positive count, found {elements}"),
            );
        }
        Ok((
            SpeedTable {
                speed: speeds.iter().map(|v| v * factor).collect(),
                rate: s.rate.clone(),
            },
            elements,
        ))
    }
}
