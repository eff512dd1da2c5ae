//! The adaptive peak scan (`analysis::peaks`) against the full dense scan it stands in for:
//! every shipped study, every case and output, the study's own band, the optimisation bands and
//! a wide one, at the study as written and at random designs of its design space. The
//! reference below is the plain algorithm — every point of the 800-per-decade grid solved,
//! local maxima bracketed by their neighbours, golden section to 1e-10 — so the adaptive scan
//! must find the same peaks, to 1e-9 relative in frequency and magnitude.

mod common;

use shake::analysis::frf::FrfEngine;
use shake::analysis::peaks::{refined_peaks, refined_peaks_of, Peak, SCAN_POINTS_PER_DECADE};
use shake::model::{DampingCase, Model, Network};
use shake::optimise::design::DesignSpace;
use shake::study::Study;

fn golden(engine: &FrfEngine, index: usize, mut a: f64, mut b: f64) -> (f64, f64) {
    let mut ws = engine.workspace();
    let mut mag = |f: f64| engine.output(f, index, &mut ws).unwrap().norm();
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut fc, mut fd) = (mag(c), mag(d));
    while (b - a) > 1e-10 * (a + b) * 0.5 {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = mag(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = mag(d);
        }
    }
    let f = 0.5 * (a + b);
    (f, mag(f))
}

/// Every point of the dense grid solved: (frequency, |H|) of each refined maximum.
fn dense_peaks(engine: &FrfEngine, index: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let lo = if lo > 0.0 { lo } else { hi * 1e-4 };
    let decades = (hi / lo).log10();
    let n = ((decades * SCAN_POINTS_PER_DECADE as f64).ceil() as usize).max(16) + 1;
    let grid: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    let mut ws = engine.workspace();
    let mag: Vec<f64> = grid
        .iter()
        .map(|&f| engine.output(f, index, &mut ws).unwrap().norm())
        .collect();
    (1..n - 1)
        .filter(|&i| mag[i] > mag[i - 1] && mag[i] >= mag[i + 1])
        .map(|i| golden(engine, index, grid[i - 1], grid[i + 1]))
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn check(what: &str, engine: &FrfEngine, lo: f64, hi: f64) -> usize {
    let all: Vec<usize> = (0..engine.output_count()).collect();
    let together = refined_peaks_of(engine, &all, lo, hi).unwrap();
    for &o in &all {
        let want = dense_peaks(engine, o, lo, hi);
        let alone: Vec<Peak> = refined_peaks(engine, o, lo, hi).unwrap();
        for got in [&alone, &together[o]] {
            assert_eq!(
                got.len(),
                want.len(),
                "{what}, output {o}, {lo}–{hi} Hz: {got:?} against the dense scan's {want:?}"
            );
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    close(g.frequency_hz, w.0) && close(g.magnitude, w.1),
                    "{what}, output {o}, {lo}–{hi} Hz: peak {g:?}, dense scan ({}, {})",
                    w.0,
                    w.1
                );
            }
        }
    }
    all.len()
}

fn engine(study: &Study, network: &Network, case: &DampingCase) -> FrfEngine {
    let model = Model::assemble(network);
    let load = model.unit_load_vector(network, study.load.at);
    FrfEngine::new(&model, network, case, &load, &study.outputs)
}

/// The bands a study's jobs scan.
fn bands(study: &Study) -> Vec<(f64, f64)> {
    let f = study.grid.frequencies();
    let mut b = vec![(f[0], f[f.len() - 1]), (0.1, 100.0)];
    if let Some(p) = &study.optimisation {
        b.push(p.objective.measure.band_hz);
        for c in &p.constraints {
            if let shake::study::optimisation::ConstraintKind::Response { band_hz, .. } = &c.kind {
                b.push(*band_hz);
            }
        }
        if let Some(par) = &p.pareto {
            b.push(par.first.measure.band_hz);
            b.push(par.second.measure.band_hz);
        }
    }
    b.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    b.dedup();
    b
}

/// A repeatable uniform stream on [0, 1) (SplitMix64).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / u64::MAX as f64
}

#[test]
fn adaptive_scan_finds_the_dense_scans_peaks_on_every_shipped_study() {
    let mut checked = 0;
    for name in [
        "hillman_minx_1968.toml",
        "quarter_car_a3.toml",
        "shake_absorber_a4.toml",
        "damper_a5.toml",
    ] {
        let study = common::study(name);
        for case in &study.cases {
            let e = engine(&study, &study.network, case);
            for &(lo, hi) in &bands(&study) {
                checked += check(&format!("{name}, case {}", case.name), &e, lo, hi);
            }
        }
        let Some(problem) = &study.optimisation else {
            continue;
        };
        let space = DesignSpace::new(study.baseline(), problem);
        let mut state = 1968;
        for design in 0..40 {
            let u: Vec<f64> = (0..space.dimension())
                .map(|_| uniform(&mut state))
                .collect();
            let (network, case) = space.apply(&space.to_physical(&u));
            let e = engine(&study, &network, &case);
            for &(lo, hi) in &bands(&study) {
                checked += check(&format!("{name}, design {design} {u:?}"), &e, lo, hi);
            }
        }
    }
    assert!(checked > 1000, "only {checked} scans compared");
}
