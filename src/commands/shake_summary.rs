//! The 'shake' parts of `optimise summary`: A.2.6's effective foundation mass, A.4's Den
//! Hartog optimum, the dynamic-stiffness fits, and Tables 5.1 and 5.2 with this study and
//! its rigid counterpart side by side → rows in decoupled.csv, mode_table.csv,
//! mobility_reduction.csv and sections of summary.md.
//!
//! [`run`] computes what the sections need beyond the summary's quantities ([`ShakeSummary`]);
//! [`render`] writes them. `summary` (its only caller) owns the rest of the report.
//!
//! Neighbours: uses `analysis`, `analysis::shake`, `report`, `report::markdown`, `report::table`,
//! `study`; used by `commands::summary`.

use std::collections::BTreeMap;

use crate::analysis::modes::undamped_modes;
use crate::analysis::shake::{
    den_hartog, effective_foundation_mass, fit_dynamic_ratio, mobility_reduction, modes_by_row,
    Reduction,
};
use crate::report::markdown::Markdown;
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;
use crate::study::Study;

use super::JobError;

/// Add the shake quantities seeds may name: `<shift>.effective_mass`,
/// `<shift>.effective_weight`, `<absorber>.optimum_hz` / `.mass_ratio` /
/// `.frequency_ratio` / `.optimum_damping`, `<fit>.dynamic_to_static` (and
/// `<fit>.rigid_dynamic_to_static` on the rigid counterpart).
pub fn add_quantities(study: &Study, values: &mut BTreeMap<String, f64>) -> Result<(), JobError> {
    let g = study.units.standard_gravity();
    for s in &study.shake.frequency_shifts {
        let m = effective_foundation_mass(s.mass, s.rigid_hz, s.measured_hz);
        values.insert(format!("{}.effective_mass", s.name), m);
        values.insert(format!("{}.effective_weight", s.name), m * g);
    }
    for a in &study.shake.absorbers {
        let o = den_hartog(a.absorber_mass, a.main_mass, a.main_hz);
        values.insert(format!("{}.optimum_hz", a.name), o.optimum_hz);
        values.insert(format!("{}.mass_ratio", a.name), o.mass_ratio);
        values.insert(format!("{}.frequency_ratio", a.name), o.frequency_ratio);
        values.insert(format!("{}.optimum_damping", a.name), o.optimum_damping);
    }
    for f in &study.shake.stiffness_fits {
        let r = fit_dynamic_ratio(&study.network, &f.connectors, &f.dof, f.target_hz)
            .map_err(|e| JobError::Analysis(format!("dynamic_stiffness_fit `{}`: {e}", f.name)))?;
        values.insert(format!("{}.dynamic_to_static", f.name), r);
        if let Some(rigid) = &study.rigid_counterpart {
            if let Ok(r) = fit_dynamic_ratio(&rigid.network, &f.connectors, &f.dof, f.target_hz) {
                values.insert(format!("{}.rigid_dynamic_to_static", f.name), r);
            }
        }
    }
    Ok(())
}

/// Rows for decoupled.csv (columns name, frequency_hz, damping_factor, …, effective_mass,
/// mass_ratio; 10 columns in all).
pub fn decoupled_rows(study: &Study, values: &BTreeMap<String, f64>) -> Vec<Vec<String>> {
    let v = |k: String| values.get(&k).map(|&x| num(x)).unwrap_or_default();
    let mut rows = Vec::new();
    for s in &study.shake.frequency_shifts {
        let mut r = vec![String::new(); 8];
        r[0] = s.name.clone();
        r[6] = v(format!("{}.effective_mass", s.name));
        rows.push(r);
    }
    for a in &study.shake.absorbers {
        let mut r = vec![String::new(); 8];
        r[0] = a.name.clone();
        r[1] = v(format!("{}.optimum_hz", a.name));
        r[2] = v(format!("{}.optimum_damping", a.name));
        r[7] = v(format!("{}.mass_ratio", a.name));
        rows.push(r);
    }
    rows
}

/// One model's column of a Table 5.2 row.
fn reduction_of(study: &Study, row: usize) -> Result<Option<Reduction>, JobError> {
    let Some(spec) = &study.shake.mobility_reduction else {
        return Ok(None);
    };
    let (Some(o), Some(a), Some(b)) = (
        study.outputs.iter().find(|p| p.name == spec.output),
        study.case_index(&spec.from_case),
        study.case_index(&spec.to_case),
    ) else {
        return Ok(None);
    };
    let model = study.model();
    let load = model.unit_load_vector(&study.network, study.load.at);
    Ok(mobility_reduction(
        &model,
        &study.network,
        &load,
        o,
        (&study.cases[a], &study.cases[b]),
        &spec.rows[row].band,
    )?)
}

/// Table 5.1 for both models: each row's undamped frequencies, Hz.
pub struct ModeFrequencies {
    /// This study's, per `[[mode_table]]` row.
    pub own: Vec<Vec<f64>>,
    /// The rigid counterpart's, when the study has one.
    pub rigid: Option<Vec<Vec<f64>>>,
}

/// One Table 5.2 row for both models (`None`: the band holds no peak of that model).
pub struct RowReduction {
    /// This study's.
    pub own: Option<Reduction>,
    /// The rigid counterpart's (outer `None`: the study has none).
    pub rigid: Option<Option<Reduction>>,
}

/// What the shake sections compute beyond the summary's quantities.
pub struct ShakeSummary {
    /// Table 5.1, when the study has a `[[mode_table]]`.
    pub mode_frequencies: Option<ModeFrequencies>,
    /// Table 5.2, one per `[mobility_reduction]` row.
    pub reductions: Vec<RowReduction>,
}

/// Undamped frequencies of `study` sorted into mode-table rows (each row's DOF names).
fn row_frequencies(study: &Study, rows: &[Vec<String>]) -> Result<Vec<Vec<f64>>, JobError> {
    let model = study.model();
    let modes = undamped_modes(&model)
        .ok_or_else(|| JobError::Analysis("the mass matrix is not positive definite".into()))?;
    Ok(modes_by_row(&model, &modes, rows))
}

/// Compute Tables 5.1 and 5.2 for the study and its rigid counterpart.
pub fn run(study: &Study) -> Result<ShakeSummary, JobError> {
    let sh = &study.shake;
    let rigid = study.rigid_counterpart.as_deref();
    let mode_frequencies = if sh.mode_table.is_empty() {
        None
    } else {
        let rows: Vec<Vec<String>> = sh.mode_table.iter().map(|r| r.dofs.clone()).collect();
        let own = row_frequencies(study, &rows)?;
        let rigid = rigid.map(|r| row_frequencies(r, &rows)).transpose()?;
        Some(ModeFrequencies { own, rigid })
    };
    let mut reductions = Vec::new();
    if let Some(spec) = &sh.mobility_reduction {
        for i in 0..spec.rows.len() {
            let own = reduction_of(study, i)?;
            let rigid = match rigid {
                Some(r) => {
                    let mut s = r.clone();
                    s.shake.mobility_reduction = Some(spec.clone());
                    Some(reduction_of(&s, i)?)
                }
                None => None,
            };
            reductions.push(RowReduction { own, rigid });
        }
    }
    Ok(ShakeSummary {
        mode_frequencies,
        reductions,
    })
}

/// Report sections and CSVs.
pub fn render(
    study: &Study,
    values: &BTreeMap<String, f64>,
    shake: &ShakeSummary,
    md: &mut Markdown,
    out: &mut Artifacts,
) {
    estimates_section(study, values, md);
    stiffness_fits_section(study, values, md);
    let rigid_name = study
        .rigid_counterpart
        .as_deref()
        .map(|r| r.stem())
        .unwrap_or_else(|| "–".into());
    if let Some(f) = &shake.mode_frequencies {
        mode_table_section(study, f, &rigid_name, md, out);
    }
    if !shake.reductions.is_empty() {
        reduction_section(study, &shake.reductions, &rigid_name, md, out);
    }
}

/// A.2.6's effective foundation mass and A.4's Den Hartog optimum.
fn estimates_section(study: &Study, values: &BTreeMap<String, f64>, md: &mut Markdown) {
    let sh = &study.shake;
    let u = study.units;
    if sh.frequency_shifts.is_empty() && sh.absorbers.is_empty() {
        return;
    }
    let mut t = Table::new(&["estimate", "inputs", "result", "source"]);
    for s in &sh.frequency_shifts {
        t.push(vec![
            s.name.clone(),
            format!("m1 = {}, {} → {} Hz", s.mass, s.rigid_hz, s.measured_hz),
            format!(
                "m7 = w_r² m1/(w_m² − w_r²) = {} {} ({} {})",
                sig(values[&format!("{}.effective_mass", s.name)], 4),
                u.mass(),
                sig(values[&format!("{}.effective_weight", s.name)], 4),
                u.force()
            ),
            s.source.clone(),
        ]);
    }
    for a in &sh.absorbers {
        let k = |q: &str| values[&format!("{}.{q}", a.name)];
        t.push(vec![
            a.name.clone(),
            format!(
                "m1 = {}, m7 = {}, w7 = {} Hz",
                a.absorber_mass, a.main_mass, a.main_hz
            ),
            format!(
                "μ = {}, optimum w1 = w7/(1 + μ) = {} Hz, η optimum = {}",
                sig(k("mass_ratio"), 4),
                sig(k("optimum_hz"), 4),
                sig(k("optimum_damping"), 3)
            ),
            a.source.clone(),
        ]);
    }
    md.heading("Effective foundation mass and Den Hartog's absorber")
        .para("Den Hartog's factor √((m1 + m7)/m7) and the optimum tuning are for a mass m1 on springs on a FREE main mass m7; each row's source is the study's.")
        .table(&t);
}

/// The dynamic-stiffness fits.
fn stiffness_fits_section(study: &Study, values: &BTreeMap<String, f64>, md: &mut Markdown) {
    let fits = &study.shake.stiffness_fits;
    if fits.is_empty() {
        return;
    }
    let mut t = Table::new(&[
        "fit",
        "connectors",
        "mode (largest share of)",
        "target (Hz)",
        "dynamic/static (this study)",
        "dynamic/static (rigid counterpart)",
    ]);
    for f in fits {
        t.push(vec![
            f.name.clone(),
            f.connectors.join(", "),
            format!("`{}`", f.dof),
            sig(f.target_hz, 4),
            sig(values[&format!("{}.dynamic_to_static", f.name)], 4),
            values
                .get(&format!("{}.rigid_dynamic_to_static", f.name))
                .map(|&r| sig(r, 4))
                .unwrap_or_else(|| "–".into()),
        ]);
    }
    md.heading("Mount dynamic stiffness that puts the engine mode at the measured frequency")
        .para("Ratio of dynamic to static stiffness on the listed connectors (k·r, loss factor unchanged) for which the mode they carry (at least half its strain energy in them; of those, the one with the largest kinetic-energy share of the DOF) sits at the target: stepped from r = 1 along that mode, then bisected.")
        .table(&t);
}

/// Table 5.1 → mode_table.csv and its section.
fn mode_table_section(
    study: &Study,
    f: &ModeFrequencies,
    rigid_name: &str,
    md: &mut Markdown,
    out: &mut Artifacts,
) {
    let join = |v: &[f64]| {
        if v.is_empty() {
            "–".to_string()
        } else {
            v.iter().map(|&f| sig(f, 4)).collect::<Vec<_>>().join(" & ")
        }
    };
    let mut csv = Table::new(&[
        "mode",
        "thesis_experimental",
        "thesis_decoupled",
        "thesis_coupled",
        "thesis_damped_coupled",
        "rigid_counterpart_hz",
        "study_hz",
    ]);
    let mut t = Table::new(&[
        "dominant mode",
        "experimental",
        "decoupled",
        "coupled",
        "damped coupled",
        &format!("this tool: {rigid_name}"),
        &format!("this tool: {}", study.stem()),
    ]);
    for (i, r) in study.shake.mode_table.iter().enumerate() {
        let rc = f
            .rigid
            .as_ref()
            .map(|o| join(&o[i]))
            .unwrap_or_else(|| "–".into());
        let row = vec![
            r.mode.clone(),
            r.experimental.clone(),
            r.decoupled.clone(),
            r.coupled.clone(),
            r.damped_coupled.clone(),
            rc,
            join(&f.own[i]),
        ];
        csv.push(row.clone());
        t.push(row);
    }
    out.file("mode_table.csv", csv.to_csv());
    md.heading("Natural frequencies: the study's reference values beside both models (Hz)")
        .para("Reference columns as the study's `[[mode_table]]` gives them. This tool's undamped modes sit in the row whose DOFs carry the largest share of their kinetic energy.")
        .table(&t);
}

/// A model's Table 5.2 cells: CSV peak, CSV decrease, report text.
fn reduction_cells(r: &Option<Reduction>) -> (String, String, String) {
    match r {
        Some(r) => (
            num(r.from.0),
            num(r.decrease_percent),
            format!("{} Hz → {:.0}%", sig(r.from.0, 3), r.decrease_percent),
        ),
        None => (String::new(), String::new(), "not in model".into()),
    }
}

/// Table 5.2 → mobility_reduction.csv and its section.
fn reduction_section(
    study: &Study,
    reductions: &[RowReduction],
    rigid_name: &str,
    md: &mut Markdown,
    out: &mut Artifacts,
) {
    let Some(spec) = &study.shake.mobility_reduction else {
        return;
    };
    let mut csv = Table::new(&[
        "mode",
        "thesis_theoretical",
        "thesis_experimental",
        "rigid_counterpart_peak_hz",
        "rigid_counterpart_decrease_percent",
        "study_peak_hz",
        "study_decrease_percent",
    ]);
    let mut t = Table::new(&[
        "mode",
        "thesis theoretical",
        "thesis experimental",
        &format!("{rigid_name}: peak Hz → % decrease"),
        &format!("{}: peak Hz → % decrease", study.stem()),
    ]);
    for (row, r) in spec.rows.iter().zip(reductions) {
        let own = reduction_cells(&r.own);
        let other = match &r.rigid {
            Some(x) => reduction_cells(x),
            None => (String::new(), String::new(), "–".into()),
        };
        let thesis = [
            row.mode.clone(),
            row.theoretical.clone(),
            row.experimental.clone(),
        ];
        csv.push([&thesis[..], &[other.0, other.1, own.0, own.1]].concat());
        t.push([&thesis[..], &[other.2, own.2]].concat());
    }
    out.file("mobility_reduction.csv", csv.to_csv());
    md.heading(&format!(
        "Decrease of `{}` at each resonance, `{}` → `{}`",
        spec.output, spec.from_case, spec.to_case
    ))
    .para("Percentage decrease of the largest |response| in each band (a fixed band, or ±10% about the model's undamped mode dominated by the row's DOF) when the engine damping goes from the lightly damped to the damped case. The peak frequency shown is the lightly damped case's.")
    .table(&t);
}
