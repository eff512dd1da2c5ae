//! The command line of `optimise`: clap's definitions of the subcommands, their arguments and
//! the command-line spellings of the library's enums (`main.rs` runs them).

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};
use shake::analysis::comfort::{AccelerationUnit, Weighting};
use shake::analysis::identify::{Estimator, Treatment};
use shake::analysis::spectra::Method;
use shake::commands::linearise::Method as LineariseMethod;
use shake::commands::{self, ResponseColumn};
use shake::study::FrequencyGrid;
use shake::units::UnitSystem;

/// A command-line spelling of a library enum: clap parses and lists the values, `From` hands
/// the library its own type.
macro_rules! arg_enum {
    ($(#[$doc:meta])* $name:ident => $target:ty { $($(#[$vdoc:meta])* $variant:ident => $to:expr),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, ValueEnum)]
        #[value(rename_all = "kebab-case")]
        pub enum $name {
            $($(#[$vdoc])* $variant),+
        }

        impl From<$name> for $target {
            fn from(v: $name) -> $target {
                match v {
                    $($name::$variant => $to),+
                }
            }
        }
    };
}

arg_enum!(
    /// Transform of `identify`.
    MethodArg => Method {
        /// Zero-padded FFT.
        Fft => Method::Fft,
        /// DAMP17's staircase sum, eqs 3.6.1(3)–(5).
        Staircase => Method::Staircase,
    }
);
arg_enum!(
    /// FRF estimator of `identify`.
    EstimatorArg => Estimator {
        /// G_fy / G_ff.
        H1 => Estimator::H1,
        /// G_yy / G_yf.
        H2 => Estimator::H2,
    }
);
arg_enum!(
    /// Record treatment of `identify`.
    TreatmentArg => Treatment {
        /// Step if the force ends away from zero.
        Auto => Treatment::Auto,
        /// Drop test: difference the records.
        Step => Treatment::Step,
        /// Transform as recorded.
        Impact => Treatment::Impact,
    }
);
arg_enum!(
    /// ISO 2631-1 frequency weighting of `comfort`.
    WeightingArg => Weighting {
        /// Vertical.
        Wk => Weighting::Wk,
        /// Horizontal.
        Wd => Weighting::Wd,
    }
);
arg_enum!(
    /// Unit of the acceleration record of `comfort`.
    AccelerationUnitArg => AccelerationUnit {
        /// m/s².
        #[value(name = "m/s2")]
        MetrePerSecondSquared => AccelerationUnit::MetrePerSecondSquared,
        /// mm/s².
        #[value(name = "mm/s2")]
        MillimetrePerSecondSquared => AccelerationUnit::MillimetrePerSecondSquared,
        /// Standard gravity, 9.80665 m/s².
        #[value(name = "g")]
        StandardGravity => AccelerationUnit::StandardGravity,
        /// in/s².
        #[value(name = "in/s2")]
        InchPerSecondSquared => AccelerationUnit::InchPerSecondSquared,
        /// ft/s².
        #[value(name = "ft/s2")]
        FootPerSecondSquared => AccelerationUnit::FootPerSecondSquared,
    }
);
arg_enum!(
    /// Unit system of a data file.
    UnitsArg => UnitSystem {
        /// m, N, s.
        Si => UnitSystem::Si,
        /// in, lbf, s.
        Imperial => UnitSystem::Imperial,
    }
);
arg_enum!(
    /// Linearisation method of `linearise`.
    LineariseMethodArg => LineariseMethod {
        /// Eq. 3.2.1(6): (A_E + A_C)/K².
        ThesisArea => LineariseMethod::ThesisArea,
        /// Equal energy per sinusoidal cycle.
        Harmonic => LineariseMethod::Harmonic,
    }
);

arg_enum!(
    /// Study template of `init`.
    TemplateArg => commands::init::Template {
        /// Six-DOF pitch-plane car (thesis fig. 3.1).
        SixDof => commands::init::Template::SixDof,
        /// One corner (fig. A.3.1).
        QuarterCar => commands::init::Template::QuarterCar,
        /// Six-DOF car with body bending (§5.2).
        Shake => commands::init::Template::Shake,
        /// Engine/transmission on three mounts in 3-D (`optimise powertrain`).
        Powertrain => commands::init::Template::Powertrain,
    }
);

#[derive(Parser)]
#[command(
    name = "optimise",
    version,
    about = "Pitch-plane vehicle vibration: modes, transfer mobilities, mount optimisation"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(clap::Args)]
pub struct Common {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Output folder [default: results/<study file stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Undamped coupled modes and damped modes per case → modes.csv, mode_shapes.csv.
    Modes(Common),
    /// Decoupled estimates, two-DOF bounce/pitch systems, reproduction table →
    /// decoupled.csv, reproduction.csv, summary.md.
    Summary(Common),
    /// Minimax optimisation of mounts and dampers → optimum.csv, carpet.csv/svg,
    /// pareto.csv/svg, history.csv, reproduction.csv, report.md.
    Mounts(Common),
    /// Six-DOF powertrain on its mounts (a powertrain study): modes with KED, torque-roll and
    /// elastic axes, static loads, forced response over rpm → ked.csv, ked_tra.csv, tra.csv,
    /// statics.csv, placement.csv, response.csv, report.md, SVGs.
    Powertrain(Common),
    /// Transfer mobility of every output for every case → frf.csv, peaks.csv, frf_<output>.svg.
    Frf {
        #[command(flatten)]
        common: Common,
        /// Linear grid START:STOP:POINTS in Hz, instead of the study's grid.
        // A value that starts with `-` (`-1:30:10`) is a grid to refuse with its reason,
        // not an unknown flag `-1`.
        #[arg(long, value_parser = FrequencyGrid::parse_linear, allow_hyphen_values = true)]
        grid: Option<FrequencyGrid>,
        /// Only this load case (`excitation` is [excitation]) [default: every load case].
        #[arg(long)]
        load_case: Option<String>,
        /// frf.csv holds the dense curve the plots draw (the grid merged with 200 log-spaced
        /// points per decade) instead of the grid's points only.
        #[arg(long)]
        dense: bool,
    },
    /// Time-domain response to the study's [simulation] input (drop test, force history,
    /// road) → simulation.csv, simulation_<channel>.svg.
    Simulate {
        #[command(flatten)]
        common: Common,
        /// Record length in s, instead of the study's.
        #[arg(long)]
        duration: Option<f64>,
        /// Damping case, instead of the study's.
        #[arg(long)]
        case: Option<String>,
        /// Seed of the ISO 8608 road, instead of the study's.
        #[arg(long)]
        seed: Option<u64>,
        /// Refused with the reason: a [[load_cases]] entry is a frequency-domain input.
        #[arg(long, hide = true)]
        load_case: Option<String>,
    },
    /// Transfer mobility from recorded transients (several records: H1/H2 averaging) →
    /// frf.csv (with coherence), peaks.csv, identify_<output>.svg.
    Identify(Box<IdentifyArgs>),
    /// Equivalent linear viscous rate of a measured damper (§3.2, A.2.1) → linearised.csv
    /// (and reproduction.csv for a plan with seeds).
    Linearise(LineariseArgs),
    /// ISO 2631-1 weighted r.m.s., MTVV, VDV and crest factor of one acceleration column of a
    /// fixed-step record → comfort.csv.
    Comfort(ComfortArgs),
    /// Write a commented study to start from (refuses an existing file without --force).
    Init {
        /// Where to write the study (TOML).
        path: PathBuf,
        /// six-dof, quarter-car, shake or powertrain.
        #[arg(long, value_enum, default_value_t = TemplateArg::SixDof)]
        template: TemplateArg,
        /// The template's units: imperial (the thesis's lbf, in, s) or si (N, m, s, kg).
        #[arg(long, value_enum, default_value_t = UnitsArg::Imperial)]
        units: UnitsArg,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
    /// Validate a study (every key, name and range, the model's restraint) and write nothing.
    Check {
        /// Study file (TOML).
        study: PathBuf,
    },
}

#[derive(clap::Args)]
pub struct IdentifyArgs {
    /// Record files (CSV with a header row); several are averaged.
    #[arg(required = true)]
    pub records: Vec<PathBuf>,
    /// Force column.
    #[arg(long)]
    pub force: String,
    /// Response column, COLUMN or COLUMN=OUTPUT (the study output to compare with); repeatable.
    #[arg(long = "response", required = true, value_parser = parse_response)]
    pub responses: Vec<ResponseColumn>,
    /// Time column.
    #[arg(long, default_value = "time")]
    pub time: String,
    /// Samples at the start whose mean is each channel's zero (DAMP17 uses 15).
    #[arg(long, default_value_t = 15)]
    pub mean_samples: usize,
    /// fft (zero-padded FFT) or staircase (DAMP17's sum, eqs 3.6.1(3)–(5)).
    #[arg(long, value_enum, default_value_t = MethodArg::Fft)]
    pub method: MethodArg,
    /// h1 or h2 (with several records).
    #[arg(long, value_enum, default_value_t = EstimatorArg::H1)]
    pub estimator: EstimatorArg,
    /// auto, step (drop test: difference the records) or impact.
    #[arg(long, value_enum, default_value_t = TreatmentArg::Auto)]
    pub treatment: TreatmentArg,
    /// Zero the force after its pulse.
    #[arg(long)]
    pub force_window: bool,
    /// Exponential window with this time constant in s (damping corrected by 1/(τω)).
    #[arg(long)]
    pub exp_window: Option<f64>,
    /// Band START:STOP in Hz.
    #[arg(long, default_value = "0:30", value_parser = parse_band)]
    pub band: (f64, f64),
    /// Zero-padding factor of the FFT.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub pad: u32,
    /// Frequencies where the force spectrum is below this fraction of its peak in the band are
    /// flagged `low_force` in frf.csv and left out of plots and peaks (0 keeps all).
    #[arg(long, default_value_t = shake::analysis::identify::MIN_FORCE_FRACTION)]
    pub min_force_fraction: f64,
    /// Study whose model transfer mobility is drawn over the measured one.
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// Only this case of the study.
    #[arg(long)]
    pub case: Option<String>,
    /// Name of the estimate (the `case` column of frf.csv).
    #[arg(long)]
    pub name: Option<String>,
    /// Output folder [default: results/<first record stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct ComfortArgs {
    /// Record (CSV with a time column and acceleration columns).
    pub record: PathBuf,
    /// The acceleration column to evaluate.
    #[arg(long)]
    pub column: String,
    /// The time column, s.
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// wk (vertical) or wd (horizontal).
    #[arg(long, value_enum, ignore_case = true, default_value_t = WeightingArg::Wk)]
    pub weighting: WeightingArg,
    /// Unit of the acceleration: m/s2, mm/s2, g, in/s2 or ft/s2. Required unless the column's
    /// name ends in its unit (`seat_z_in_s2`, `seat_z [in/s²]`, `seat_z (g)`).
    #[arg(long, value_enum)]
    pub units: Option<AccelerationUnitArg>,
    /// Output folder [default: results/<record file stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct LineariseArgs {
    /// Damper characteristic CSV (velocity,extension_force,compression_force) or a plan TOML.
    pub input: PathBuf,
    /// Output folder [default: results/<input file stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// thesis-area (eq. 3.2.1(6), (A_E + A_C)/K²; default) or harmonic (equal energy per
    /// cycle).
    #[arg(long, value_enum)]
    pub method: Option<LineariseMethodArg>,
    /// Velocity limit K [default: the last row's velocity].
    #[arg(long)]
    pub velocity_limit: Option<f64>,
    /// Velocity amplitude of the harmonic method [default: K].
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// Coulomb friction ±F per damper position (eq. 3.2.2(1): 4F/(πK)).
    #[arg(long)]
    pub friction: Option<f64>,
    /// Rubber damping factor δ (with --stiffness and --mass: δ·2√(k m)).
    #[arg(long)]
    pub rubber_damping: Option<f64>,
    /// Rubber spring rate k.
    #[arg(long)]
    pub stiffness: Option<f64>,
    /// Mass m carried by the rubber.
    #[arg(long)]
    pub mass: Option<f64>,
    /// Inclination of the damper to the vertical, degrees.
    #[arg(long)]
    pub angle_deg: Option<f64>,
    /// Dampers per axle.
    #[arg(long)]
    pub per_axle: Option<f64>,
    /// Units of the characteristic CSV: imperial (lbf, in/s) or si (N, m/s). Required unless
    /// its column names state them (`velocity [in/s]`, `extension_force [lbf]` …).
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
}

impl LineariseArgs {
    pub fn options(&self) -> commands::linearise::LineariseOptions {
        commands::linearise::LineariseOptions {
            method: self.method.map(Into::into),
            velocity_limit: self.velocity_limit,
            amplitude: self.amplitude,
            friction: self.friction,
            rubber_damping: self.rubber_damping,
            stiffness: self.stiffness,
            mass: self.mass,
            angle_deg: self.angle_deg,
            per_axle: self.per_axle,
            units: self.units.map(Into::into),
        }
    }
}

pub fn parse_response(s: &str) -> Result<ResponseColumn, String> {
    let (column, output) = match s.split_once('=') {
        Some((c, o)) => (c.trim(), Some(o.trim().to_string())),
        None => (s.trim(), None),
    };
    if column.is_empty() || output.as_deref() == Some("") {
        return Err(format!("expected COLUMN or COLUMN=OUTPUT, found `{s}`"));
    }
    Ok(ResponseColumn {
        column: column.to_string(),
        output,
    })
}

pub fn parse_band(s: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b] = parts.as_slice() else {
        return Err(format!("expected START:STOP in Hz, found `{s}`"));
    };
    let (Ok(a), Ok(b)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) else {
        return Err(format!("expected START:STOP in Hz, found `{s}`"));
    };
    if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
        return Err(format!("expected 0 ≤ START < STOP, found `{s}`"));
    }
    Ok((a, b))
}
