//! Issue 20 item 3: `identify` reports a damping ratio only where one is defined. Half power
//! needs both −3 dB points in the band and a lightly damped peak; otherwise a single-mode
//! rational fit (`analysis::peak_damping`), or "undefined" with the reason — and no peak
//! drops out of peaks.csv or stdout because its damping could not be read.
//!
//! The case: a simulated drop (§4.1.2.1's modified step) of an SI car — the six-DOF
//! template in SI, the thesis car of Table 3.1 — read "front_axle_z 13.54 … damping ratio 1.14"
//! for a mode whose state-space ζ is 0.357, and with `--band 0:30` lost the peak.

mod common;

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Complex;
use shake::analysis::modes::{damped_modes, undamped_modes};
use shake::analysis::peak_damping::{identified_peaks, DampingMethod};
use shake::commands::init::Template;
use shake::study::Study;
use shake::units::UnitSystem;

use common::{optimise, scratch_dir};

/// An acceleration mobility of one mode, s²/(s² + 2ζω_n s + ω_n²).
fn one_mode(f: &[f64], fn_hz: f64, zeta: f64) -> Vec<Complex<f64>> {
    let wn = 2.0 * PI * fn_hz;
    f.iter()
        .map(|&x| {
            let s = Complex::new(0.0, 2.0 * PI * x);
            s * s / (s * s + s * (2.0 * zeta * wn) + wn * wn)
        })
        .collect()
}

fn grid(n: usize, top: f64) -> Vec<f64> {
    (1..=n).map(|k| top * k as f64 / n as f64).collect()
}

#[test]
fn a_light_isolated_mode_reads_half_power() {
    let f = grid(600, 30.0);
    let p = identified_peaks(&f, &one_mode(&f, 10.0, 0.03), None);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].method, DampingMethod::HalfPower, "{p:?}");
    // Half power on a 0.05 Hz grid, crossings interpolated linearly: within 0.002 of ζ.
    assert!((p[0].damping_ratio.unwrap() - 0.03).abs() < 0.002, "{p:?}");
}

/// ζ = 0.357 (the mode) with the upper −3 dB point past the band's end: half power is
/// undefined; one mode is exactly what the data are, so the fit returns ζ and f_n.
#[test]
fn a_heavy_mode_cut_by_the_band_is_fitted_exactly() {
    let f = grid(300, 17.0);
    let p = identified_peaks(&f, &one_mode(&f, 13.5, 0.357), None);
    assert_eq!(p.len(), 1, "the peak is kept: {p:?}");
    assert_eq!(p[0].method, DampingMethod::SingleModeFit, "{p:?}");
    assert!(p[0].note.contains("outside the band"), "{p:?}");
    assert!((p[0].damping_ratio.unwrap() - 0.357).abs() < 1e-6, "{p:?}");
    assert!(
        (p[0].natural_frequency_hz.unwrap() - 13.5).abs() < 1e-6,
        "{p:?}"
    );
}

/// peaks.csv as (output, frequency, damping ratio or None, method, note, magnitude, the
/// fit's natural frequency or None).
type PeakRow = (String, f64, Option<f64>, String, String, f64, Option<f64>);

fn peak_rows(path: &Path) -> Vec<PeakRow> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| {
        h.iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    let (o, f, z, m, n) = (
        col("output"),
        col("frequency_hz"),
        col("damping_ratio"),
        col("damping_method"),
        col("note"),
    );
    let (a, w) = (col("magnitude"), col("natural_frequency_hz"));
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            (
                rec[o].to_string(),
                rec[f].parse().unwrap(),
                (!rec[z].is_empty()).then(|| rec[z].parse().unwrap()),
                rec[m].to_string(),
                rec[n].to_string(),
                rec[a].parse().unwrap(),
                (!rec[w].is_empty()).then(|| rec[w].parse().unwrap()),
            )
        })
        .collect()
}

/// The SI six-DOF template with a lighter front axle (45 kg) and less front suspension
/// damping in the drop's case: a heavily damped front-axle hop (state-space ζ ≈ 0.36 at
/// about 14 Hz, the regime) whose acceleration mobility peaks near 16 Hz and stays
/// above its −3 dB level to past 50 Hz.
fn heavy_hop_si_car() -> String {
    let text = Template::SixDof.text_in(UnitSystem::Si);
    let lighter = text.replacen("mass = 60.769", "mass = 45", 1);
    assert_ne!(lighter, text, "the template's front axle mass moved");
    let from =
        "front_suspension = { rate = [2784.52, 654.974], below_hz = 3, rate_below = 2626.9 }";
    assert!(
        lighter.contains(from),
        "the template's front suspension damping moved"
    );
    lighter.replace(
        from,
        "front_suspension = { rate = [800, 250], below_hz = 3, rate_below = 2626.9 }",
    )
}

#[test]
fn a_simulated_drop_of_an_si_car_reads_the_models_damping_or_says_undefined() {
    let dir = scratch_dir("identify_damping_si_drop");
    let study_path = dir.join("heavy_hop_si.toml");
    std::fs::write(&study_path, heavy_hop_si_car()).unwrap();
    let study = study_path.to_str().unwrap();
    let sim = dir.join("sim");
    let run = optimise(&["simulate", study, "--out", sim.to_str().unwrap()]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let record = sim.join("simulation.csv");

    // The model's damped modes under the simulated case (state space).
    let s = Study::load(&study_path).unwrap();
    let model = s.model();
    let undamped = undamped_modes(&model).unwrap();
    let case = &s.cases[s.case_named("suspension_only").unwrap()];
    let damped = damped_modes(&model, case, &undamped).unwrap();
    let hop = damped
        .iter()
        .find(|d| s.network.bodies[d.dominant_body].name == "front_axle")
        .expect("a front-axle mode");
    assert!(hop.damping_ratio > 0.3, "a heavily damped hop: {hop:?}");

    for band in ["0:30", "0:50"] {
        let out = dir.join(format!("id_{}", band.replace(':', "_")));
        let run = optimise(&[
            "identify",
            record.to_str().unwrap(),
            "--force",
            "force",
            "--response",
            "front_axle_z",
            "--response",
            "body_z",
            "--study",
            study,
            "--band",
            band,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.code, 0, "band {band}: {}", run.stderr);
        // Every response has its stdout row.
        for output in ["front_axle_z", "body_z"] {
            assert!(
                run.stdout.lines().any(|l| l.starts_with(output)),
                "band {band}: no stdout row for {output}: {}",
                run.stdout
            );
        }
        let rows = peak_rows(&out.join("peaks.csv"));
        for r in &rows {
            match r.2 {
                Some(z) => assert!(z > 0.0 && z < 1.0, "band {band}: ζ {z}: {r:?}"),
                None => assert!(r.3 == "undefined" && !r.4.is_empty(), "band {band}: {r:?}"),
            }
        }
        // The hop's peak is in peaks.csv (it was dropped: no upper −3 dB point in the band).
        let peak = rows
            .iter()
            .filter(|r| r.0 == "front_axle_z")
            .max_by(|a, b| a.5.total_cmp(&b.5))
            .unwrap_or_else(|| panic!("band {band}: no front_axle_z peak: {rows:?}"));
        assert!(
            peak.1 > hop.natural_hz && peak.1 < 1.3 * hop.natural_hz,
            "band {band}: the acceleration peak lies above f_n {}: {peak:?}",
            hop.natural_hz
        );
        assert_eq!(peak.3, "single_mode_fit", "band {band}: {peak:?}");
        // One mode fitted to a six-DOF response: ζ within 10 % of the state-space ζ (not
        // the half-power 1.14 of the issue).
        let z = peak.2.expect("fitted");
        let fitted_hz = peak.6.expect("the fit's natural frequency");
        assert!(
            (fitted_hz - hop.natural_hz).abs() <= 0.05 * hop.natural_hz,
            "band {band}: fitted f_n {fitted_hz} Hz vs the model's {} Hz",
            hop.natural_hz
        );
        assert!(
            (z - hop.damping_ratio).abs() <= 0.1 * hop.damping_ratio,
            "band {band}: identified ζ {z} vs the model's {} ({peak:?})",
            hop.damping_ratio
        );
    }
}
