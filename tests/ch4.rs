//! Chapter 4 (§4.1.2, §4.3.2) with §3.6: the drop test of §4.1.2.1 simulated on the model,
//! and the transfer mobility identified back from the simulated record the way DAMP17
//! (figs 4.10–4.11) does it — mean of the first 15 samples removed, staircase Fourier sum
//! (eqs 3.6.1(3)–(5)) or FFT — with the step's truncation handled.

mod common;

use std::path::Path;

use nalgebra::Complex;
use shake::analysis::frf::FrfEngine;
use shake::analysis::identify::{
    identified_peaks, identify, Channels, Estimate, Estimator, Settings, Treatment,
};
use shake::analysis::road::SplitMix64;
use shake::analysis::spectra::{difference, remove_leading_mean, staircase, Method};
use shake::analysis::transient::{time_domain_case, TransientRecord};
use shake::study::Study;

/// The quarter car of A.3 with a drop-test section added (the shipped file has none).
fn quarter_car_drop(case: &str, duration: f64) -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/quarter_car_a3.toml");
    let src = std::fs::read_to_string(&path).unwrap()
        + &format!(
            "\n[simulation]\ncase = \"{case}\"\nduration = {duration}\nsample_rate_hz = 320\n\
             [simulation.drop]\nlevel = 255\nstart = 0.1\nrise_time = 0.05\n"
        );
    Study::from_str(&path, &src).unwrap()
}

fn drop_record(study: &Study, case: &str, duration: f64) -> TransientRecord {
    let mut sim = study.simulation.clone().expect("[simulation]");
    sim.case = study.case_index(case).unwrap();
    sim.duration = duration;
    study.simulate(&sim).unwrap()
}

fn channels(record: &TransientRecord, name: &str) -> Channels {
    Channels {
        name: name.into(),
        dt: record.time[1] - record.time[0],
        force: record.force.clone(),
        responses: record.outputs.clone(),
    }
}

fn settings() -> Settings {
    Settings {
        band: (0.0, 25.0),
        ..Settings::default()
    }
}

/// The model's transfer mobility on the estimate's frequencies, `[point][output]`, with the
/// rates the time-domain run used.
fn model_frf(study: &Study, case: &str, est: &Estimate) -> Vec<Vec<Complex<f64>>> {
    let m = study.model();
    let load = m.unit_load_vector(&study.network, study.load.at);
    let c = time_domain_case(&study.cases[study.case_index(case).unwrap()]);
    FrfEngine::new(&m, &study.network, &c, &load, &study.outputs)
        .sweep(&est.frequencies_hz)
        .unwrap()
}

/// Largest relative complex error |H_id − H_model| / |H_model| over 1–20 Hz, per output.
fn worst_error(study: &Study, case: &str, est: &Estimate) -> Vec<f64> {
    let model = model_frf(study, case, est);
    (0..study.outputs.len())
        .map(|o| {
            est.frequencies_hz
                .iter()
                .enumerate()
                .filter(|(_, f)| (1.0..=20.0).contains(*f))
                .map(|(k, _)| (est.h[o][k] - model[k][o]).norm() / model[k][o].norm())
                .fold(0.0, f64::max)
        })
        .collect()
}

#[test]
fn drop_test_round_trip_matches_the_six_dof_transfer_mobility() {
    // §4.1.2.1: 510 lbf modified step at the front tyre, 5 s at 320 samples/s; figs 3.5–3.10.
    let study = common::study("hillman_minx_1968.toml");
    let rec = drop_record(&study, "full", 5.0);
    let est = identify(&[channels(&rec, "drop")], &settings()).unwrap();
    assert!(est.stepped[0], "the drop record is recognised as a step");
    assert!(est.warnings.is_empty(), "{:?}", est.warnings);
    for (o, e) in worst_error(&study, "full", &est).iter().enumerate() {
        assert!(*e < 0.02, "{}: {e}", study.outputs[o].name);
    }
}

#[test]
fn drop_test_round_trip_matches_the_quarter_car() {
    // Fig. A.3.1's corner for every suspension rate of A.3.
    // Light damping rings longer: v3 = 1 leaves the body float (ζ ≈ 0.04 at 1.38 Hz) at 2.5 %
    // after 10 s, so its record is 30 s.
    for (case, duration) in [("v3_1", 30.0), ("v3_10", 10.0), ("v3_20", 10.0)] {
        let study = quarter_car_drop(case, duration);
        let rec = drop_record(&study, case, duration);
        let est = identify(&[channels(&rec, case)], &settings()).unwrap();
        assert!(est.warnings.is_empty(), "{case}: {:?}", est.warnings);
        for (o, e) in worst_error(&study, case, &est).iter().enumerate() {
            assert!(*e < 0.02, "{case} {}: {e}", study.outputs[o].name);
        }
    }
}

#[test]
fn plain_ratio_of_a_truncated_step_is_wrong_and_differencing_fixes_it() {
    let study = common::study("hillman_minx_1968.toml");
    let rec = drop_record(&study, "full", 5.0);
    let impact = Settings {
        treatment: Treatment::Impact,
        ..settings()
    };
    let plain = identify(&[channels(&rec, "drop")], &impact).unwrap();
    assert!(plain
        .warnings
        .iter()
        .any(|w| w.contains("treated as an impact")));
    let plain_error = worst_error(&study, "full", &plain);
    assert!(plain_error.iter().all(|e| *e > 0.5), "{plain_error:?}");
    // Why: the truncated step's transform is F_T = F_∞ − (the step's missing tail); the
    // response (decayed) is H·F_∞. With F_∞ = D/(1 − e^{−jωδt}), D the transform of the
    // differenced force (a finite pulse), the plain ratio is exactly H·F_∞/F_T.
    let dt = rec.time[1] - rec.time[0];
    let mut force = rec.force.clone();
    remove_leading_mean(&mut force, 15);
    let pulse = difference(&force);
    let model = model_frf(&study, "full", &plain);
    let mut largest_bias: f64 = 0.0;
    for (k, &f) in plain.frequencies_hz.iter().enumerate() {
        if !(1.0..=20.0).contains(&f) {
            continue;
        }
        let w = 2.0 * std::f64::consts::PI * f;
        let f_inf =
            staircase(&pulse, dt, w) / (Complex::new(1.0, 0.0) - Complex::from_polar(1.0, -w * dt));
        let bias = f_inf / staircase(&force, dt, w);
        largest_bias = largest_bias.max((bias - 1.0).norm());
        for (o, model_h) in model[k].iter().enumerate() {
            // The identity needs a response that has decayed by the end of the record: true of
            // the accelerations the thesis measured, not of a displacement, which settles at
            // its static deflection under the step.
            if study.outputs[o].quantity != shake::model::Quantity::Acceleration {
                continue;
            }
            let predicted = model_h * bias;
            let e = (plain.h[o][k] - predicted).norm() / predicted.norm();
            assert!(
                e < 0.02,
                "{f} Hz, output {o}: plain {} predicted {predicted}",
                plain.h[o][k]
            );
        }
    }
    assert!(largest_bias > 1.0, "{largest_bias}");
}

#[test]
fn staircase_sum_agrees_with_the_fft() {
    let study = common::study("hillman_minx_1968.toml");
    let rec = drop_record(&study, "full", 5.0);
    let fft = identify(&[channels(&rec, "drop")], &settings()).unwrap();
    let stair = identify(
        &[channels(&rec, "drop")],
        &Settings {
            method: Method::Staircase,
            ..settings()
        },
    )
    .unwrap();
    assert_eq!(fft.frequencies_hz, stair.frequencies_hz);
    for o in 0..study.outputs.len() {
        let scale = fft.h[o].iter().map(|h| h.norm()).fold(0.0, f64::max);
        for k in 0..fft.frequencies_hz.len() {
            let (a, b) = (fft.h[o][k], stair.h[o][k]);
            assert!(
                (a - b).norm() <= 1e-9 * scale,
                "output {o} bin {k}: {a} vs {b}"
            );
        }
    }
}

/// Mean relative error of |H| over 1–20 Hz against the model.
fn mean_magnitude_error(study: &Study, case: &str, est: &Estimate, o: usize) -> f64 {
    let model = model_frf(study, case, est);
    let errs: Vec<f64> = est
        .frequencies_hz
        .iter()
        .enumerate()
        .filter(|(_, f)| (1.0..=20.0).contains(*f))
        .map(|(k, _)| (est.h[o][k].norm() - model[k][o].norm()) / model[k][o].norm())
        .collect();
    errs.iter().sum::<f64>() / errs.len() as f64
}

fn noisy(
    clean: &TransientRecord,
    records: usize,
    force_noise: f64,
    response_noise: f64,
) -> Vec<Channels> {
    let mut rng = SplitMix64::new(11);
    (0..records)
        .map(|r| {
            let mut c = channels(clean, &format!("r{r}"));
            for v in &mut c.force {
                *v += force_noise * rng.next_normal();
            }
            for ch in &mut c.responses {
                for v in ch.iter_mut() {
                    *v += response_noise * rng.next_normal();
                }
            }
            c
        })
        .collect()
}

#[test]
fn h1_resists_response_noise_and_h2_resists_force_noise() {
    let study = quarter_car_drop("v3_10", 5.0);
    let clean = drop_record(&study, "v3_10", 5.0);
    let body = 0; // body_acceleration
    let run = |records: &[Channels], estimator| {
        identify(
            records,
            &Settings {
                estimator,
                ..settings()
            },
        )
        .unwrap()
    };
    // Noise on the accelerometer: H1 stays unbiased, H2 reads high (G_yy carries the noise).
    let recs = noisy(&clean, 16, 0.0, 0.5);
    let (h1, h2) = (run(&recs, Estimator::H1), run(&recs, Estimator::H2));
    let (e1, e2) = (
        mean_magnitude_error(&study, "v3_10", &h1, body),
        mean_magnitude_error(&study, "v3_10", &h2, body),
    );
    assert!(e1.abs() < 0.05 && e2 > 2.0 * e1.abs(), "H1 {e1}, H2 {e2}");
    let mean_coherence = |e: &Estimate| {
        let g = &e.coherence.as_ref().expect("several records")[body];
        g.iter().sum::<f64>() / g.len() as f64
    };
    assert!(mean_coherence(&h1) < 0.99, "noise lowers the coherence");
    // Noise on the load cell: H2 stays unbiased, H1 reads low (G_ff carries the noise).
    let recs = noisy(&clean, 16, 3.0, 0.0);
    let (h1, h2) = (run(&recs, Estimator::H1), run(&recs, Estimator::H2));
    let (e1, e2) = (
        mean_magnitude_error(&study, "v3_10", &h1, body),
        mean_magnitude_error(&study, "v3_10", &h2, body),
    );
    assert!(e2.abs() < 0.05 && e1 < -2.0 * e2.abs(), "H1 {e1}, H2 {e2}");
    // One clean record: |G_fy|²/(G_ff G_yy) is 1 by construction, so it is undefined (issue 12,
    // class 4), not reported as 1.
    let one = run(&[channels(&clean, "clean")], Estimator::H1);
    assert!(one.coherence.is_none());
}

#[test]
fn truncated_records_and_coarse_sampling_are_reported() {
    // Inherent damping only (§3.8.2 (i)): the rear axle is still ringing after 5 s.
    let study = common::study("hillman_minx_1968.toml");
    let rec = drop_record(&study, "inherent", 5.0);
    let est = identify(&[channels(&rec, "drop")], &settings()).unwrap();
    assert!(
        est.warnings.iter().any(|w| w.contains("truncated")),
        "{:?}",
        est.warnings
    );
    // 20 s lets it decay: no warning, and the round trip holds.
    let long = drop_record(&study, "inherent", 20.0);
    let est = identify(&[channels(&long, "drop")], &settings()).unwrap();
    assert!(est.warnings.is_empty(), "{:?}", est.warnings);
    assert!(worst_error(&study, "inherent", &est)
        .iter()
        .all(|e| *e < 0.02));
    // Eq. 3.6.1(7): at 320 samples/s the limit is 2.095 × 320/2π = 106.7 Hz (§4.1.2.2: 106).
    let wide = Settings {
        band: (0.0, 110.0),
        ..settings()
    };
    let est = identify(&[channels(&long, "drop")], &wide).unwrap();
    assert!(
        est.warnings
            .iter()
            .any(|w| w.contains("3.6.1(7)") && w.contains("106.70")),
        "{:?}",
        est.warnings
    );
    let ok = Settings {
        band: (0.0, 106.0),
        ..settings()
    };
    let warnings = identify(&[channels(&long, "drop")], &ok).unwrap().warnings;
    assert!(
        !warnings.iter().any(|w| w.contains("3.6.1(7)")),
        "{warnings:?}"
    );
    // Up to 106 Hz the band holds zeros of the 0.05 s rise's force spectrum: flagged (issue 12,
    // class 4), the only warning left.
    assert!(
        warnings.len() == 1 && warnings[0].contains("below 1e-3 of its peak"),
        "{warnings:?}"
    );
}

#[test]
fn exponential_window_damping_is_corrected() {
    // The engine bounce peak of z1''/P3 (fig. 3.5) with inherent mount damping only
    // (§3.8.2 (iii), η1 ≈ .05): 10 s, then a τ = 0.5 s window.
    let study = common::study("hillman_minx_1968.toml");
    let rec = drop_record(&study, "suspension_only", 10.0);
    let engine = 0;
    let plain = identify(&[channels(&rec, "a")], &settings()).unwrap();
    let tau = 0.5;
    let windowed = identify(
        &[channels(&rec, "a")],
        &Settings {
            exponential_tau: Some(tau),
            ..settings()
        },
    )
    .unwrap();
    let top = |e: &Estimate, tau| {
        identified_peaks(&e.frequencies_hz, &e.h[engine], tau)
            .into_iter()
            .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
            .unwrap()
    };
    let (p, w) = (top(&plain, None), top(&windowed, Some(tau)));
    assert!(
        (p.frequency_hz - w.frequency_hz).abs() < 0.2,
        "{p:?} vs {w:?}"
    );
    // The window adds 1/(τ ωₙ) ≈ 0.027 at 11.6 Hz; subtracting it recovers the plain figure.
    let added = 1.0 / (tau * 2.0 * std::f64::consts::PI * w.frequency_hz);
    let (w_measured, w_zeta, p_zeta) = (
        w.measured_damping_ratio.unwrap(),
        w.damping_ratio.unwrap(),
        p.damping_ratio.unwrap(),
    );
    assert!(w_measured - p_zeta > 0.5 * added, "{w:?} vs {p:?}");
    assert!((w_zeta - p_zeta).abs() < 0.1 * p_zeta, "{w:?} vs {p:?}");
}
