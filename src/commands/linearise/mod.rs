//! `optimise linearise`: equivalent linear viscous rates of measured dampers (§3.2, A.2.1).
//!
//! Two inputs: one damper characteristic (`velocity,extension_force,compression_force` CSV)
//! with its options on the command line, or a plan (TOML) of several dampers with the
//! thesis's printed values, which also writes `reproduction.csv`.
//!
//! Neighbours: uses `analysis::linearise`, `commands::reproduction`, `record`, `report`,
//! `report::table`, `study`, `units`.

mod column_units;
mod options;
mod plan;

use std::collections::BTreeMap;
use std::path::Path;

use crate::analysis::linearise::{
    coulomb_rate, harmonic_rate, rubber_rate, simpson_as_printed, thesis_area_rate, CurveError,
    DamperCurve, Installation,
};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::StudyError;
use crate::units::UnitSystem;

use super::reproduction::{console_table, csv_table, seed_rows};
use super::JobError;
use crate::record::{read_columns, RecordError};

pub use options::{run, LineariseOptions};
pub use plan::{load as load_plan, Plan, PlannedDamper};

/// The three columns of a damper characteristic file.
pub const CURVE_COLUMNS: [&str; 3] = ["velocity", "extension_force", "compression_force"];

/// How the hydraulic part is linearised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Eq. 3.2.1(6): (A_E + A_C)/K².
    ThesisArea,
    /// Equal energy per sinusoidal cycle at a velocity amplitude.
    Harmonic,
}

impl Method {
    /// From its command-line / plan spelling.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "thesis-area" => Some(Method::ThesisArea),
            "harmonic" => Some(Method::Harmonic),
            _ => None,
        }
    }
}

/// The hydraulic damper: a measured characteristic or a rate (a linear damper).
#[derive(Clone, Debug)]
pub enum Hydraulic {
    /// Measured characteristic.
    Curve(DamperCurve),
    /// A linear damper's rate, along its axis, per damper.
    Rate(f64),
}

/// Rubber in parallel (A.2.1 1.(ii)): damping factor δ, spring k, mass m carried.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rubber {
    /// δ (.05 for natural rubber, §3.5).
    pub damping_factor: f64,
    /// k.
    pub stiffness: f64,
    /// m.
    pub mass: f64,
}

/// Everything needed to linearise one damper position.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The hydraulic damper.
    pub hydraulic: Hydraulic,
    /// Linearisation of a measured characteristic.
    pub method: Method,
    /// K of eqs 3.2.1(6) and 3.2.2(1) [default: the table's last velocity].
    pub velocity_limit: Option<f64>,
    /// Velocity amplitude of the harmonic method [default: the velocity limit].
    pub amplitude: Option<f64>,
    /// Coulomb friction ±F per damper position (per wheel), in the vertical.
    pub friction: f64,
    /// Rubber in parallel, if any.
    pub rubber: Option<Rubber>,
    /// Inclination and count per axle.
    pub installation: Installation,
}

/// One computed quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// Name (`equivalent_rate` …).
    pub name: &'static str,
    /// Value in the study's units.
    pub value: f64,
    /// Unit.
    pub unit: String,
    /// How it was obtained.
    pub note: String,
}

impl Setup {
    /// Cross-field checks; the message says which option is missing or conflicting.
    pub fn check(&self) -> Result<(), String> {
        let k = self.limit();
        if self.friction > 0.0 && k.is_none() {
            return Err("friction needs a velocity limit K (eq. 3.2.2(1)): give the velocity limit, or a measured characteristic whose last velocity is K".into());
        }
        if let Hydraulic::Curve(c) = &self.hydraulic {
            let max = c.max_velocity();
            for (what, v) in [
                ("velocity limit", k),
                ("velocity amplitude", self.amplitude),
            ] {
                if let Some(v) = v {
                    if v > max {
                        return Err(format!(
                            "{what} {v} exceeds the characteristic's last velocity {max}"
                        ));
                    }
                }
            }
        }
        if self.method == Method::Harmonic
            && matches!(self.hydraulic, Hydraulic::Rate(_))
            && self.amplitude.is_some()
        {
            return Err(
                "a velocity amplitude applies to a measured characteristic, not to a linear rate"
                    .into(),
            );
        }
        if self.installation.angle_deg >= 90.0 {
            return Err(format!(
                "angle to the vertical {}° must be below 90°",
                self.installation.angle_deg
            ));
        }
        Ok(())
    }

    fn limit(&self) -> Option<f64> {
        match &self.hydraulic {
            Hydraulic::Curve(c) => Some(self.velocity_limit.unwrap_or(c.max_velocity())),
            Hydraulic::Rate(_) => self.velocity_limit,
        }
    }

    /// Linearise: every quantity, in order.
    pub fn compute(&self, units: UnitSystem) -> Result<Vec<Quantity>, String> {
        self.check()?;
        let mut q = Sheet::new(units);
        let k = self.limit();
        if let Some(k) = k {
            q.push("velocity_limit", k, Unit::Velocity, "K".into());
        }
        let inst = self.installation;
        let per = format!("× {} per axle", inst.per_axle);
        let (hydraulic, printed_path) = match &self.hydraulic {
            Hydraulic::Rate(r) => {
                q.push(
                    "hydraulic_rate",
                    *r,
                    Unit::Rate,
                    "a linear damper's rate, per damper, along its axis".into(),
                );
                (*r, None)
            }
            Hydraulic::Curve(curve) => {
                let k = k.unwrap_or(curve.max_velocity());
                let rate = self.curve_rate(curve, k, &mut q)?;
                (rate, printed_weights_rate(curve, k, &mut q))
            }
        };
        let vertical = inst.vertical_rate(hydraulic);
        let vertical_thesis = inst.vertical_rate_thesis(hydraulic);
        let angle = inst.angle_deg;
        q.push(
            "hydraulic_vertical",
            vertical,
            Unit::Rate,
            format!("c·cos²({angle}°) {per}: the vertical rate of an inclined damper"),
        );
        q.push(
            "hydraulic_vertical_thesis",
            vertical_thesis,
            Unit::Rate,
            format!("c·cos({angle}°) {per}: the thesis's convention (A.2.1 2.(i))"),
        );
        let friction = match k {
            Some(k) if self.friction > 0.0 => {
                let r = inst.per_axle * coulomb_rate(self.friction, k);
                q.push(
                    "friction_rate",
                    r,
                    Unit::Rate,
                    format!("4F/(πK) {per}, eq. 3.2.2(1)"),
                );
                r
            }
            _ => 0.0,
        };
        let rubber = match self.rubber {
            Some(r) => {
                let v = rubber_rate(r.damping_factor, r.stiffness, r.mass);
                q.push(
                    "rubber_rate",
                    v,
                    Unit::Rate,
                    "δ·2√(k m), A.2.1 1.(ii)".into(),
                );
                v
            }
            None => 0.0,
        };
        q.push(
            "equivalent_rate",
            vertical + friction + rubber,
            Unit::Rate,
            "hydraulic (cos²) + friction + rubber, eq. 3.2.2(2)".into(),
        );
        q.push(
            "equivalent_rate_thesis",
            vertical_thesis + friction + rubber,
            Unit::Rate,
            "hydraulic (thesis's cos) + friction + rubber".into(),
        );
        if let Some(r) = printed_path {
            let v = inst.vertical_rate_thesis(r);
            q.push(
                "hydraulic_vertical_thesis_printed_weights",
                v,
                Unit::Rate,
                format!("rate_printed_weights·cos({angle}°) {per}: the thesis's own path"),
            );
            q.push(
                "equivalent_rate_thesis_printed_weights",
                v + friction + rubber,
                Unit::Rate,
                "the thesis's own path, eq. 3.2.2(2)".into(),
            );
        }
        Ok(q.out)
    }

    /// The hydraulic rate of a measured characteristic up to K = `k` by the set method.
    fn curve_rate(&self, curve: &DamperCurve, k: f64, q: &mut Sheet) -> Result<f64, String> {
        Ok(match self.method {
            Method::ThesisArea => {
                let a = thesis_area_rate(curve, k).map_err(|e| e.to_string())?;
                q.push(
                    "extension_area",
                    a.extension_area,
                    Unit::Area,
                    format!("A_E, 0 to K by {}", a.rules),
                );
                q.push(
                    "compression_area",
                    a.compression_area,
                    Unit::Area,
                    format!("A_C, 0 to K by {}", a.rules),
                );
                q.push(
                    "hydraulic_rate",
                    a.rate,
                    Unit::Rate,
                    "(A_E + A_C)/K², eq. 3.2.1(6), per damper along its axis".into(),
                );
                a.rate
            }
            Method::Harmonic => {
                let v = self.amplitude.unwrap_or(k);
                q.push(
                    "amplitude",
                    v,
                    Unit::Velocity,
                    "velocity amplitude V of the sinusoidal stroke".into(),
                );
                let r = harmonic_rate(curve, v).map_err(|e| e.to_string())?;
                q.push(
                    "hydraulic_rate",
                    r,
                    Unit::Rate,
                    "equal energy per cycle at V, per damper along its axis".into(),
                );
                r
            }
        })
    }
}

/// The unit a quantity of a linearisation is in.
#[derive(Clone, Copy)]
enum Unit {
    /// A damping rate.
    Rate,
    /// A velocity.
    Velocity,
    /// Force × velocity (the area under a characteristic).
    Area,
}

/// The quantities of one linearisation, in order, with the study's unit names.
struct Sheet {
    out: Vec<Quantity>,
    rate: String,
    velocity: String,
    area: String,
}

impl Sheet {
    fn new(units: UnitSystem) -> Sheet {
        Sheet {
            out: Vec::new(),
            rate: units.damping().to_string(),
            velocity: format!("{}/s", units.length()),
            area: format!("{}·{}/s", units.force(), units.length()),
        }
    }

    fn push(&mut self, name: &'static str, value: f64, unit: Unit, note: String) {
        let unit = match unit {
            Unit::Rate => &self.rate,
            Unit::Velocity => &self.velocity,
            Unit::Area => &self.area,
        }
        .clone();
        self.out.push(Quantity {
            name,
            value,
            unit,
            note,
        });
    }
}

/// A.2.1's own path, where the velocities are evenly spaced: the areas by the Simpson
/// weights as printed (over all ordinates, 0 to the last velocity) and their rate over K².
fn printed_weights_rate(curve: &DamperCurve, k: f64, q: &mut Sheet) -> Option<f64> {
    let h = uniform_spacing(curve.velocity())?;
    if curve.velocity().len() < 3 {
        return None;
    }
    let ae = simpson_as_printed(h, curve.extension());
    let ac = simpson_as_printed(h, curve.compression());
    let note = format!(
        "h/3·(y₀ + y_N + 4Σodd + 2Σeven) over all {} ordinates (0 to {}), as A.2.1 prints it",
        curve.velocity().len(),
        curve.max_velocity()
    );
    q.push(
        "extension_area_printed_weights",
        ae,
        Unit::Area,
        note.clone(),
    );
    q.push("compression_area_printed_weights", ac, Unit::Area, note);
    let r = (ae + ac) / (k * k);
    q.push(
        "rate_printed_weights",
        r,
        Unit::Rate,
        "the printed-weight areas over K²".into(),
    );
    Some(r)
}

/// The spacing of equally spaced velocities, if they are.
fn uniform_spacing(v: &[f64]) -> Option<f64> {
    let h = v[1] - v[0];
    v.windows(2)
        .all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h)
        .then_some(h)
}

/// Read a damper characteristic file; bad rows are named by file line.
pub fn read_curve(path: &Path) -> Result<DamperCurve, RecordError> {
    read_curve_named(path, &CURVE_COLUMNS)
}

/// [`read_curve`] with the three columns as the file names them (`velocity [in/s]` …).
fn read_curve_named(path: &Path, names: &[&str]) -> Result<DamperCurve, RecordError> {
    let c = read_columns(path, names, 0)?;
    let lines = c.lines;
    let Ok([v, e, f]) = <[Vec<f64>; 3]>::try_from(c.values) else {
        return Err(RecordError::Shape {
            path: path.to_path_buf(),
            row: 1,
            message: format!("expected the columns {}", names.join(", ")),
        });
    };
    DamperCurve::new(v, e, f).map_err(|err| {
        let row = match &err {
            CurveError::NotFinite { row, .. }
            | CurveError::Negative { row, .. }
            | CurveError::NotIncreasing { row, .. } => Some(*row),
            CurveError::DoesNotStartAtZero { .. } => Some(1),
            CurveError::TooFewRows { .. } => None,
        };
        let line = row.and_then(|r| lines.get(r - 1).copied()).unwrap_or(1);
        RecordError::Shape {
            path: path.to_path_buf(),
            row: line,
            message: err.to_string(),
        }
    })
}

fn quantity_table(rows: &[(String, Quantity)]) -> (Table, Table) {
    let mut csv = Table::new(&["name", "value", "unit", "note"]);
    let mut text = Table::new(&["quantity", "value", "unit"]);
    for (name, q) in rows {
        csv.push(vec![
            name.clone(),
            num(q.value),
            q.unit.clone(),
            q.note.clone(),
        ]);
        text.push(vec![name.clone(), sig(q.value, 4), q.unit.clone()]);
    }
    (csv, text)
}

/// One characteristic with its options → `linearised.csv`.
pub fn linearise_curve(
    path: &Path,
    setup: &Setup,
    units: UnitSystem,
) -> Result<Artifacts, JobError> {
    let q = setup
        .compute(units)
        .map_err(|m| JobError::Argument(format!("{}: {m}", path.display())))?;
    let rows: Vec<(String, Quantity)> = q.into_iter().map(|q| (q.name.to_string(), q)).collect();
    let (csv, text) = quantity_table(&rows);
    let mut out = Artifacts::default();
    out.file("linearised.csv", csv.to_csv());
    out.console = text.to_text();
    Ok(out)
}

/// A plan → `linearised.csv` (quantities prefixed by damper name) and `reproduction.csv`.
pub fn linearise_plan(plan: &Plan) -> Result<Artifacts, JobError> {
    let mut rows = Vec::new();
    for d in &plan.dampers {
        let q = d.setup.compute(plan.units).map_err(|m| StudyError::Model {
            path: plan.path.clone(),
            message: format!("damper `{}`: {m}", d.name),
        })?;
        rows.extend(q.into_iter().map(|q| (format!("{}.{}", d.name, q.name), q)));
    }
    let (csv, text) = quantity_table(&rows);
    let values: BTreeMap<String, f64> = rows.iter().map(|(n, q)| (n.clone(), q.value)).collect();
    let repro = seed_rows(&plan.path, &plan.seeds, &values, true, "plan")?;
    let mut out = Artifacts::default();
    out.file("linearised.csv", csv.to_csv());
    out.console = format!("{}\n{}", plan.name, text.to_text());
    if !plan.seeds.is_empty() {
        out.file("reproduction.csv", csv_table(&repro).to_csv());
        out.console.push_str(&format!(
            "\nreproduction\n{}",
            console_table(&repro).to_text()
        ));
    }
    Ok(out)
}
