//! `optimise summary`: decoupled estimates (eqs 3.3, 3.4), exact two-DOF bounce/pitch
//! systems (A.2.3, A.2.4), coupled modes, and the reproduction table of the study's seeds →
//! decoupled.csv, reproduction.csv, summary.md (report.md is the main job's).
//!
//! [`run`] computes a [`Summary`] (with the shake sections of [`super::shake_summary`] and
//! the seeds of [`super::reproduction`]); [`render`] turns it into files and console text.
//!
//! Neighbours: uses `analysis`, `analysis::decoupled`, `commands::reproduction`,
//! `commands::shake_summary`, `report`, `report::markdown`, `report::table`, `study`, `units`.

use std::collections::BTreeMap;

use crate::analysis::decoupled::{bounce_pitch, decoupled, BouncePitchResult, DecoupledResult};
use crate::analysis::modes::damped_modes;
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::Study;
use crate::units::UnitSystem;

use super::modes::undamped;
use super::reproduction::{self, ReproductionRow};
use super::shake_summary::{self, ShakeSummary};
use super::JobError;

/// Everything `summary` computes, by the quantity names seeds refer to.
pub struct Quantities {
    /// Decoupled single-DOF results.
    pub decoupled: Vec<DecoupledResult>,
    /// Two-DOF bounce/pitch results.
    pub bounce_pitch: Vec<BouncePitchResult>,
    /// `name → value` (`mode_3.undamped_hz`, `front_axle_hop.damping_factor` …).
    pub values: BTreeMap<String, f64>,
}

/// Compute every summary quantity of the study.
pub fn quantities(study: &Study) -> Result<Quantities, JobError> {
    let model = study.model();
    let und = undamped(study)?;
    let mut values = BTreeMap::new();
    for (k, m) in und.iter().enumerate() {
        values.insert(format!("mode_{}.undamped_hz", k + 1), m.frequency_hz);
    }
    for case in &study.cases {
        if let Some(d) = damped_modes(&model, case, &und) {
            for m in d {
                let key = format!("{}.mode_{}", case.name, m.undamped + 1);
                values.insert(format!("{key}.damped_hz"), m.damped_hz);
                values.insert(format!("{key}.damping_ratio"), m.damping_ratio);
            }
        }
    }
    let case = &study.cases[study.summary_case];
    let dec: Vec<DecoupledResult> = study
        .decoupled
        .iter()
        .map(|e| decoupled(&study.network, case, e))
        .collect();
    for d in &dec {
        values.insert(format!("{}.frequency_hz", d.name), d.frequency_hz);
        values.insert(format!("{}.damping_factor", d.name), d.damping_factor);
        values.insert(
            format!("{}.damping_factor_at_own_frequency", d.name),
            d.damping_factor_at_own_frequency,
        );
        if let Some(c) = d.critical_rate {
            values.insert(format!("{}.critical_rate", d.name), c);
        }
    }
    let bp: Vec<BouncePitchResult> = study
        .bounce_pitch
        .iter()
        .map(|e| bounce_pitch(&study.network, e))
        .collect();
    for b in &bp {
        values.insert(format!("{}.p", b.name), b.p);
        values.insert(format!("{}.q", b.name), b.q);
        values.insert(format!("{}.r", b.name), b.r);
        for (i, m) in b.modes.iter().enumerate() {
            values.insert(format!("{}_{}.frequency_hz", b.name, i + 1), m.frequency_hz);
            values.insert(
                format!("{}_{}.centre_of_oscillation", b.name, i + 1),
                m.centre_of_oscillation,
            );
        }
    }
    shake_summary::add_quantities(study, &mut values)?;
    Ok(Quantities {
        decoupled: dec,
        bounce_pitch: bp,
        values,
    })
}

/// Everything `summary` reports.
pub struct Summary {
    /// The computed quantities (without the derived ones, which only seeds use).
    pub quantities: Quantities,
    /// The seeds beside what they name.
    pub reproduction: Vec<ReproductionRow>,
    /// Tables 5.1 and 5.2 of the shake model.
    pub shake: ShakeSummary,
}

/// Compute the summary.
pub fn run(study: &Study) -> Result<Summary, JobError> {
    let quantities = quantities(study)?;
    let mut values = quantities.values.clone();
    // Seeds and derived quantities only `mounts` computes are left to it.
    let strict = study.optimisation.is_none() && study.den_hartog.is_none();
    reproduction::add_derived(study, &mut values, strict)?;
    if !strict {
        reproduction::check_seeds_left_to_mounts(study, &values)?;
    }
    let reproduction = reproduction::rows(study, &values, strict)?;
    let shake = shake_summary::run(study)?;
    Ok(Summary {
        quantities,
        reproduction,
        shake,
    })
}

/// Run the job.
pub fn summary(study: &Study) -> Result<Artifacts, JobError> {
    Ok(render(study, &run(study)?))
}

/// decoupled.csv: the decoupled estimates, the bounce/pitch modes and the shake estimates.
fn decoupled_csv(study: &Study, q: &Quantities) -> Table {
    let mut table = Table::new(&[
        "name",
        "frequency_hz",
        "damping_factor",
        "damping_factor_at_own_frequency",
        "critical_rate",
        "centre_of_oscillation",
        "effective_mass",
        "mass_ratio",
    ]);
    let blank = String::new;
    for d in &q.decoupled {
        table.push(vec![
            d.name.clone(),
            num(d.frequency_hz),
            num(d.damping_factor),
            num(d.damping_factor_at_own_frequency),
            d.critical_rate.map(num).unwrap_or_default(),
            blank(),
            blank(),
            blank(),
        ]);
    }
    for b in &q.bounce_pitch {
        for (i, m) in b.modes.iter().enumerate() {
            table.push(vec![
                format!("{}_{}", b.name, i + 1),
                num(m.frequency_hz),
                blank(),
                blank(),
                blank(),
                num(m.centre_of_oscillation),
                blank(),
                blank(),
            ]);
        }
    }
    for r in shake_summary::decoupled_rows(study, &q.values) {
        table.push(r);
    }
    table
}

/// The decoupled estimates as the report and the console show them.
fn decoupled_text(q: &Quantities) -> Table {
    let mut t = Table::new(&[
        "estimate",
        "frequency (Hz)",
        "damping factor η",
        "η at own frequency",
        "critical rate",
    ]);
    for d in &q.decoupled {
        t.push(vec![
            d.name.clone(),
            sig(d.frequency_hz, 4),
            sig(d.damping_factor, 3),
            sig(d.damping_factor_at_own_frequency, 3),
            d.critical_rate.map(|c| sig(c, 3)).unwrap_or_default(),
        ]);
    }
    t
}

/// The bounce/pitch modes as the report and the console show them.
fn bounce_pitch_text(study: &Study, q: &Quantities) -> Table {
    let mut t = Table::new(&["system", "mode", "frequency (Hz)", "centre of oscillation"]);
    for b in &q.bounce_pitch {
        for (i, m) in b.modes.iter().enumerate() {
            t.push(vec![
                b.name.clone(),
                (i + 1).to_string(),
                sig(m.frequency_hz, 4),
                format!(
                    "{} {}",
                    sig(m.centre_of_oscillation, 3),
                    study.units.length()
                ),
            ]);
        }
    }
    t
}

/// summary.md up to the shake sections.
fn report_head(study: &Study, q: &Quantities, dec: &Table, bp: &Table) -> Markdown {
    let case = &study.cases[study.summary_case];
    let mut md = Markdown::new(&format!("{} — summary", study.name));
    md.para(&format!(
        "Generated by `optimise summary {}`. Units: {} (length {}, force {}, mass {}). \
         Damping factors use case `{}`. Stations are positive forward of each c.g.; a centre \
         of oscillation is the station of the mode's node.",
        study.path.display(),
        match study.units {
            UnitSystem::Imperial => "imperial",
            UnitSystem::Si => "SI",
        },
        study.units.length(),
        study.units.force(),
        study.units.mass(),
        case.name
    ));
    if !q.decoupled.is_empty() {
        md.heading("Decoupled estimates (eqs 3.3, 3.4)").table(dec);
    }
    if !q.bounce_pitch.is_empty() {
        md.heading("Two-DOF bounce/pitch systems, solved exactly")
            .table(bp);
    }
    let mut modes_md = Table::new(&["mode", "undamped (Hz)"]);
    for (k, v) in q.values.iter().filter(|(k, _)| k.ends_with(".undamped_hz")) {
        modes_md.push(vec![
            k.trim_end_matches(".undamped_hz").to_string(),
            sig(*v, 4),
        ]);
    }
    md.heading("Coupled undamped modes").table(&modes_md);
    md
}

/// summary.md after the shake sections: reproduction, FRF plots, notes.
fn report_tail(study: &Study, rows: &[ReproductionRow], md: &mut Markdown) {
    if !rows.is_empty() {
        md.heading("Reproduction of the thesis").para(
            "`thesis` is the printed value, `computed` this tool's exact evaluation of the same \
             inputs; the note says why they differ where they do.",
        );
        md.table(&reproduction::markdown_table(rows));
    }
    if !study.outputs.is_empty() {
        md.heading("Transfer mobilities").para(&format!(
            "Written by `optimise frf {}` into the same folder (`frf.csv`, `peaks.csv`).",
            study.path.display()
        ));
        for p in &study.outputs {
            md.image(&p.name, &format!("frf_{}.svg", p.name));
        }
    }
    if !study.notes.is_empty() {
        md.heading("Notes on the source");
        for n in &study.notes {
            md.para(&format!("- {n}"));
        }
    }
}

/// The files and console text of a computed summary.
pub fn render(study: &Study, s: &Summary) -> Artifacts {
    let q = &s.quantities;
    let dec = decoupled_text(q);
    let bp = bounce_pitch_text(study, q);
    let mut md = report_head(study, q, &dec, &bp);
    let mut out = Artifacts::default();
    shake_summary::render(study, &q.values, &s.shake, &mut md, &mut out);
    report_tail(study, &s.reproduction, &mut md);
    out.file("decoupled.csv", decoupled_csv(study, q).to_csv());
    if !s.reproduction.is_empty() {
        out.file(
            "reproduction.csv",
            reproduction::csv_table(&s.reproduction).to_csv(),
        );
    }
    out.file("summary.md", md.finish());
    let mut console = format!("{}: summary\n{}", study.name, dec.to_text());
    if !q.bounce_pitch.is_empty() {
        console.push('\n');
        console.push_str(&bp.to_text());
    }
    if !s.reproduction.is_empty() {
        console.push('\n');
        console.push_str(&reproduction::console_table(&s.reproduction).to_text());
    }
    out.console = console;
    out
}
