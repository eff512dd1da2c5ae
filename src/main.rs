//! `optimise`: the command line. Parses arguments (clap's definitions are in `cli`), loads the
//! study, runs one job, writes its files, maps errors to exit codes (0 ok, 1 a failing disk,
//! 2 bad input, 3 goal not reached).

// The doc comments below are clap's help text, written for a terminal: `[default: …]`,
// `<stem>` and `[simulation]` are meant literally, not as links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use shake::analysis::identify::Settings as IdentifySettings;
use shake::commands::{self, IdentifyOptions, JobError, SimulateOptions};
use shake::report::{write_artifacts, Artifacts};
use shake::study::powertrain::PowertrainStudy;
use shake::study::Study;

/// Where a run writes without `--out`: `results/<stem>/`, which git ignores, so a run in the
/// repository never overwrites the committed `reports/` (only `reports/regenerate.sh` does).
const DEFAULT_OUT_ROOT: &str = "results";

mod cli;

use cli::{Cli, Command, Common, IdentifyArgs};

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
            min_force_fraction: args.min_force_fraction,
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
    // The study's own words and its file's name (reports quote the command line).
    let mut user_text = std::fs::read_to_string(&common.study)
        .map(|src| shake::study::user_text(&src))
        .unwrap_or_default();
    user_text.push(common.study.display().to_string());
    finish(
        &dir,
        job(&study).map(|mut a| {
            a.user_text = user_text;
            a
        }),
    )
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
    let text = shake::report::strip_marks(text);
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

/// A message on stderr, which may be closed as well.
fn tell(kind: &str, text: &dyn std::fmt::Display) {
    let text = shake::report::strip_marks(&text.to_string());
    let _ = writeln!(std::io::stderr().lock(), "{kind}: {text}");
}

/// The settings table of the HTML reports: the command line (program by its name, not its
/// path), the study file it names, the version and rayon's thread count.
fn run_settings() -> shake::report::html::RunSettings {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let study = args.iter().find(|a| a.ends_with(".toml")).cloned();
    shake::report::html::RunSettings {
        command_line: std::iter::once("optimise".to_string())
            .chain(args)
            .collect::<Vec<_>>()
            .join(" "),
        study,
        version: env!("CARGO_PKG_VERSION").to_string(),
        threads: rayon::current_num_threads(),
    }
}

/// Write a job's files (nothing when it failed), print its console text and warnings.
fn finish(dir: &Path, result: Result<Artifacts, JobError>) -> ExitCode {
    let mut artifacts = match result {
        Ok(a) => a,
        Err(e) => {
            tell("error", &e);
            return ExitCode::from(e.exit_code() as u8);
        }
    };
    artifacts.run = Some(run_settings());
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
            dense,
        } => run(common, |s| {
            commands::frf_with(s, grid.as_ref(), load_case.as_deref(), *dense)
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
            units,
            force,
        } => match commands::init::init(path, (*template).into(), (*units).into(), *force) {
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
                units: a.units.map(Into::into),
            };
            commands::comfort(&a.record, &options)
        }),
    }
}
