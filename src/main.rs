//! `optimise`: the command line. Parses arguments, loads the study, runs one job, writes its
//! files, maps errors to exit codes (0 ok, 1 a failing disk, 2 bad input, 3 goal not reached).

// The doc comments below are clap's help text, written for a terminal: `[default: …]`,
// `<stem>` and `[simulation]` are meant literally, not as links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use shake::analysis::comfort::Weighting;
use shake::analysis::identify::{Estimator, Settings as IdentifySettings, Treatment};
use shake::analysis::spectra::Method;
use shake::commands::linearise::Method as LineariseMethod;
use shake::commands::{self, IdentifyOptions, JobError, ResponseColumn, SimulateOptions};
use shake::report::{write_artifacts, Artifacts};
use shake::study::powertrain::PowertrainStudy;
use shake::study::{FrequencyGrid, Study};
use shake::units::UnitSystem;

/// Where a run writes without `--out`: `results/<stem>/`, which git ignores, so a run in the
/// repository never overwrites the committed `reports/` (only `reports/regenerate.sh` does).
const DEFAULT_OUT_ROOT: &str = "results";

/// A command-line spelling of a library enum: clap parses and lists the values, `From` hands
/// the library its own type.
macro_rules! arg_enum {
    ($(#[$doc:meta])* $name:ident => $target:ty { $($(#[$vdoc:meta])* $variant:ident => $to:expr),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, ValueEnum)]
        #[value(rename_all = "kebab-case")]
        enum $name {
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
    }
);

#[derive(Parser)]
#[command(
    name = "optimise",
    version,
    about = "Pitch-plane vehicle vibration: modes, transfer mobilities, mount optimisation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args)]
struct Common {
    /// Study file (TOML).
    study: PathBuf,
    /// Output folder [default: results/<study file stem>/].
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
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
        #[arg(long, value_parser = FrequencyGrid::parse_linear)]
        grid: Option<FrequencyGrid>,
        /// Only this load case (`excitation` is [excitation]) [default: every load case].
        #[arg(long)]
        load_case: Option<String>,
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
        /// six-dof, quarter-car or shake.
        #[arg(long, value_enum, default_value_t = TemplateArg::SixDof)]
        template: TemplateArg,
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
struct IdentifyArgs {
    /// Record files (CSV with a header row); several are averaged.
    #[arg(required = true)]
    records: Vec<PathBuf>,
    /// Force column.
    #[arg(long)]
    force: String,
    /// Response column, COLUMN or COLUMN=OUTPUT (the study output to compare with); repeatable.
    #[arg(long = "response", required = true, value_parser = parse_response)]
    responses: Vec<ResponseColumn>,
    /// Time column.
    #[arg(long, default_value = "time")]
    time: String,
    /// Samples at the start whose mean is each channel's zero (DAMP17 uses 15).
    #[arg(long, default_value_t = 15)]
    mean_samples: usize,
    /// fft (zero-padded FFT) or staircase (DAMP17's sum, eqs 3.6.1(3)–(5)).
    #[arg(long, value_enum, default_value_t = MethodArg::Fft)]
    method: MethodArg,
    /// h1 or h2 (with several records).
    #[arg(long, value_enum, default_value_t = EstimatorArg::H1)]
    estimator: EstimatorArg,
    /// auto, step (drop test: difference the records) or impact.
    #[arg(long, value_enum, default_value_t = TreatmentArg::Auto)]
    treatment: TreatmentArg,
    /// Zero the force after its pulse.
    #[arg(long)]
    force_window: bool,
    /// Exponential window with this time constant in s (damping corrected by 1/(τω)).
    #[arg(long)]
    exp_window: Option<f64>,
    /// Band START:STOP in Hz.
    #[arg(long, default_value = "0:30", value_parser = parse_band)]
    band: (f64, f64),
    /// Zero-padding factor of the FFT.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    pad: u32,
    /// Study whose model transfer mobility is drawn over the measured one.
    #[arg(long)]
    study: Option<PathBuf>,
    /// Only this case of the study.
    #[arg(long)]
    case: Option<String>,
    /// Name of the estimate (the `case` column of frf.csv).
    #[arg(long)]
    name: Option<String>,
    /// Output folder [default: results/<first record stem>/].
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct ComfortArgs {
    /// Record (CSV with a time column and acceleration columns).
    record: PathBuf,
    /// The acceleration column to evaluate.
    #[arg(long)]
    column: String,
    /// The time column, s.
    #[arg(long, default_value = "time")]
    time_column: String,
    /// wk (vertical) or wd (horizontal).
    #[arg(long, value_enum, ignore_case = true, default_value_t = WeightingArg::Wk)]
    weighting: WeightingArg,
    /// Units of the acceleration: si (m/s²) or imperial (in/s²).
    #[arg(long, value_enum, default_value_t = UnitsArg::Si)]
    units: UnitsArg,
    /// Output folder [default: results/<record file stem>/].
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct LineariseArgs {
    /// Damper characteristic CSV (velocity,extension_force,compression_force) or a plan TOML.
    input: PathBuf,
    /// Output folder [default: results/<input file stem>/].
    #[arg(long)]
    out: Option<PathBuf>,
    /// thesis-area (eq. 3.2.1(6), (A_E + A_C)/K²; default) or harmonic (equal energy per
    /// cycle).
    #[arg(long, value_enum)]
    method: Option<LineariseMethodArg>,
    /// Velocity limit K [default: the last row's velocity].
    #[arg(long)]
    velocity_limit: Option<f64>,
    /// Velocity amplitude of the harmonic method [default: K].
    #[arg(long)]
    amplitude: Option<f64>,
    /// Coulomb friction ±F per damper position (eq. 3.2.2(1): 4F/(πK)).
    #[arg(long)]
    friction: Option<f64>,
    /// Rubber damping factor δ (with --stiffness and --mass: δ·2√(k m)).
    #[arg(long)]
    rubber_damping: Option<f64>,
    /// Rubber spring rate k.
    #[arg(long)]
    stiffness: Option<f64>,
    /// Mass m carried by the rubber.
    #[arg(long)]
    mass: Option<f64>,
    /// Inclination of the damper to the vertical, degrees.
    #[arg(long)]
    angle_deg: Option<f64>,
    /// Dampers per axle.
    #[arg(long)]
    per_axle: Option<f64>,
    /// Units of the file: imperial (lbf, in, s; default) or si.
    #[arg(long, value_enum)]
    units: Option<UnitsArg>,
}

impl LineariseArgs {
    fn options(&self) -> commands::linearise::LineariseOptions {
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

fn parse_response(s: &str) -> Result<ResponseColumn, String> {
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

fn parse_band(s: &str) -> Result<(f64, f64), String> {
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

fn identify(args: &IdentifyArgs) -> ExitCode {
    let study = match &args.study {
        Some(p) => match Study::load(p) {
            Ok(s) => Some(s),
            Err(e) => {
                tell("error", &e);
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    let opts = IdentifyOptions {
        records: args.records.clone(),
        time: args.time.clone(),
        force: args.force.clone(),
        responses: args.responses.clone(),
        settings: IdentifySettings {
            mean_samples: args.mean_samples,
            method: args.method.into(),
            treatment: args.treatment.into(),
            estimator: args.estimator.into(),
            force_window: args.force_window,
            exponential_tau: args.exp_window,
            band: args.band,
            pad: args.pad as usize,
        },
        name: args.name.clone(),
        case: args.case.clone(),
    };
    let dir = args.out.clone().unwrap_or_else(|| {
        let stem = args.records[0]
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "record".into());
        Path::new(DEFAULT_OUT_ROOT).join(stem)
    });
    finish(&dir, commands::identify(&opts, study.as_ref()))
}

fn run(common: &Common, job: impl FnOnce(&Study) -> Result<Artifacts, JobError>) -> ExitCode {
    run_loaded(common, Study::load, Study::stem, job)
}

/// `powertrain`: its study is a powertrain file, not a pitch-plane one.
fn powertrain(common: &Common) -> ExitCode {
    run_loaded(
        common,
        PowertrainStudy::load,
        PowertrainStudy::stem,
        commands::powertrain,
    )
}

/// Load a study file (exit 2 on bad input, nothing written), then run `job` on it into
/// `--out` or `results/<study stem>/`.
fn run_loaded<S, E: std::fmt::Display>(
    common: &Common,
    load: impl FnOnce(&Path) -> Result<S, E>,
    stem: impl FnOnce(&S) -> String,
    job: impl FnOnce(&S) -> Result<Artifacts, JobError>,
) -> ExitCode {
    let study = match load(&common.study) {
        Ok(s) => s,
        Err(e) => {
            tell("error", &e);
            return ExitCode::from(2);
        }
    };
    let dir = common
        .out
        .clone()
        .unwrap_or_else(|| Path::new(DEFAULT_OUT_ROOT).join(stem(&study)));
    finish(&dir, job(&study))
}

/// Run a job on a data file (no study): output folder `--out` or `results/<file stem>/`.
fn run_on_file(
    input: &Path,
    out: Option<&PathBuf>,
    job: impl FnOnce() -> Result<Artifacts, JobError>,
) -> ExitCode {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "input".into());
    let dir = out
        .cloned()
        .unwrap_or_else(|| Path::new(DEFAULT_OUT_ROOT).join(stem));
    finish(&dir, job())
}

/// Console text on stdout. A reader that stops early (`| head`) closes the pipe; the run has
/// done its work by then, so a failed write ends the printing and nothing else.
fn say(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

/// A message on stderr, which may be closed as well.
fn tell(kind: &str, text: &dyn std::fmt::Display) {
    let _ = writeln!(std::io::stderr().lock(), "{kind}: {text}");
}

/// Write a job's files (nothing when it failed), print its console text and warnings.
fn finish(dir: &Path, result: Result<Artifacts, JobError>) -> ExitCode {
    let artifacts = match result {
        Ok(a) => a,
        Err(e) => {
            tell("error", &e);
            return ExitCode::from(e.exit_code() as u8);
        }
    };
    match write_artifacts(dir, &artifacts) {
        Ok(paths) => {
            for w in &artifacts.warnings {
                tell("warning", w);
            }
            say(&artifacts.console);
            say(&format!(
                "wrote {} files to {}\n",
                paths.len(),
                dir.display()
            ));
            match &artifacts.unmet_goal {
                Some(why) => {
                    tell(
                        "error",
                        &format!(
                            "{why} (best point written to {}, marked in report.md)",
                            dir.display()
                        ),
                    );
                    ExitCode::from(3)
                }
                None => ExitCode::SUCCESS,
            }
        }
        Err(e) => {
            tell("error", &e);
            ExitCode::from(e.exit_code())
        }
    }
}

/// The parsed command line. Every subcommand takes negative numbers as values
/// (`--angle-deg -12`): no option of `optimise` is spelled like a number, so `-12` cannot be a
/// flag.
fn parse_cli() -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    let command = Cli::command().mut_subcommands(|c| c.allow_negative_numbers(true));
    let matches = command.get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

fn main() -> ExitCode {
    let cli = parse_cli();
    match &cli.command {
        Command::Modes(c) => run(c, commands::modes),
        Command::Summary(c) => run(c, commands::summary),
        Command::Mounts(c) => run(c, commands::mounts),
        Command::Powertrain(c) => powertrain(c),
        Command::Frf {
            common,
            grid,
            load_case,
        } => run(common, |s| {
            commands::frf(s, grid.as_ref(), load_case.as_deref())
        }),
        Command::Simulate {
            common,
            duration,
            case,
            seed,
            load_case,
        } => run(common, |s| {
            if let Some(name) = load_case {
                return Err(commands::refuse_simulate_load_case(s, name));
            }
            commands::simulate(
                s,
                &SimulateOptions {
                    duration: *duration,
                    case: case.clone(),
                    seed: *seed,
                },
            )
        }),
        Command::Identify(args) => identify(args),
        Command::Init {
            path,
            template,
            force,
        } => match commands::init::init(path, (*template).into(), *force) {
            Ok(()) => {
                say(&format!("wrote {}\n", path.display()));
                ExitCode::SUCCESS
            }
            Err(e) => {
                tell("error", &e);
                ExitCode::from(2)
            }
        },
        Command::Check { study } => match commands::check(study) {
            Ok(line) => {
                say(&format!("{line}\n"));
                ExitCode::SUCCESS
            }
            Err(e) => {
                tell("error", &e);
                ExitCode::from(2)
            }
        },
        Command::Linearise(a) => run_on_file(&a.input, a.out.as_ref(), || {
            commands::linearise::run(&a.input, &a.options())
        }),
        Command::Comfort(a) => run_on_file(&a.record, a.out.as_ref(), || {
            let options = commands::ComfortOptions {
                column: a.column.clone(),
                time_column: Some(a.time_column.clone()),
                weighting: a.weighting.into(),
                units: a.units.into(),
            };
            commands::comfort(&a.record, &options)
        }),
    }
}
