//! Band-limited peaks that are real peaks (issue 19 item 1): a peak measure whose maximum is a
//! band edge with |H| still rising outward says so, with the out-of-band maximum; the shipped
//! shake study's objective (z2''/P3, figs 4.30, 3.6) and its [pareto] first measure are the
//! shake resonance itself for every design in its box; a band with no peak to report is bad
//! input (exit 2, located, nothing written).

mod common;

use std::f64::consts::PI;

use shake::analysis::band_edge::{Beyond, Side, SEARCH_FACTOR};
use shake::analysis::comfort::weighting::Weighting;
use shake::analysis::frf::{FrfEngine, LoadShape};
use shake::model::Model;
use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::{measure_value, Evaluator, MeasureValue};
use shake::optimise::problem::{Measure, MeasureKind};
use shake::study::Study;

/// SDOF: mass m on a spring k and a dashpot c to ground, the force on the mass. Natural
/// frequency 10 Hz, damping ratio .05.
const M: f64 = 1.0;
const ZETA: f64 = 0.05;

fn k() -> f64 {
    M * (2.0 * PI * 10.0).powi(2)
}

fn c() -> f64 {
    2.0 * ZETA * (k() * M).sqrt()
}

/// Closed form of the acceleration mobility's maximum, |z''/F| = ω²/|k − mω² + iωc|: with
/// u = ω², d/du of u²/((k − mu)² + uc²) vanishes where 2k(k − mu) + uc² = 0, so
/// u = k/(m − c²/2k).
fn sdof_peak() -> (f64, f64) {
    let (k, c) = (k(), c());
    let u = k / (M - c * c / (2.0 * k));
    let mag = u / ((k - M * u).powi(2) + u * c * c).sqrt();
    (u.sqrt() / (2.0 * PI), mag)
}

fn sdof_study() -> Study {
    let dir = common::scratch_dir("band_edges_sdof");
    let path = dir.join("sdof.toml");
    let toml = format!(
        "[study]\nname = \"SDOF\"\nunits = \"imperial\"\n\n\
         [[bodies]]\nname = \"mass\"\nkind = \"point\"\nmass = {M}\n\n\
         [[connectors]]\nname = \"spring\"\nfrom = \"mass\"\nto = \"ground\"\n\
         stiffness = {}\ndamping = {}\n\n\
         [excitation]\nforce = 1\nbody = \"mass\"\n\n\
         [[outputs]]\nname = \"mass_z\"\nbody = \"mass\"\n",
        k(),
        c()
    );
    std::fs::write(&path, toml).unwrap();
    Study::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The peak measure of the SDOF's acceleration over `band`.
fn sdof_measure(band: (f64, f64)) -> MeasureValue {
    let s = sdof_study();
    let model = Model::assemble(&s.network);
    let load = LoadShape::of(&model, &s.network, &s.load_cases[0]);
    let engine = FrfEngine::with_loads(&model, &s.network, &s.cases[0], &[load], &s.outputs);
    let m = Measure {
        output: 0,
        kind: MeasureKind::Peak,
        band_hz: band,
        normalise_static: false,
        weighting: Weighting::Wk,
        road: None,
        load_case: 0,
    };
    measure_value(&engine, 0, &m, 1.0).unwrap()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn sdof_resonance_just_above_the_band_is_flagged_with_its_closed_form_peak() {
    let (fp, hp) = sdof_peak();
    assert!(fp > 10.02 && fp < 10.03, "closed-form peak at {fp} Hz");
    let v = sdof_measure((2.0, 9.8));
    assert_eq!(v.at_hz, 9.8, "the band maximum is the upper edge");
    let e = v.edge.expect("a rising upper edge is flagged");
    assert_eq!((e.side, e.edge_hz), (Side::Upper, 9.8));
    match e.beyond {
        Beyond::Peak {
            frequency_hz,
            value,
        } => {
            assert!(close(frequency_hz, fp, 1e-7), "{frequency_hz} vs {fp}");
            assert!(close(value, hp, 1e-10), "{value} vs {hp}");
            assert!(value > v.value);
        }
        b => panic!("expected the resonance beyond the edge, got {b:?}"),
    }
}

#[test]
fn sdof_resonance_just_below_the_band_is_flagged_at_the_lower_edge() {
    let (fp, hp) = sdof_peak();
    let v = sdof_measure((10.3, 30.0));
    let e = v.edge.expect("a rising lower edge is flagged");
    assert_eq!((e.side, e.edge_hz), (Side::Lower, 10.3));
    assert!(close(e.beyond.frequency_hz(), fp, 1e-7));
    assert!(close(e.beyond.value(), hp, 1e-10));
}

#[test]
fn sdof_band_holding_its_resonance_is_interior() {
    let (fp, hp) = sdof_peak();
    let v = sdof_measure((5.0, 15.0));
    assert!(v.edge.is_none());
    assert!(close(v.at_hz, fp, 1e-7) && close(v.value, hp, 1e-10));
}

#[test]
fn sdof_band_far_below_its_resonance_still_rises_at_the_end_of_the_search() {
    // |z''/F| ≈ ω²/k below resonance: rising through 1 Hz and on past 2 Hz.
    let v = sdof_measure((0.1, 1.0));
    let e = v.edge.expect("flagged");
    assert!(e.still_rising());
    assert_eq!(e.beyond.frequency_hz(), 1.0 * SEARCH_FACTOR);
    let w = 2.0 * PI * SEARCH_FACTOR;
    let exact = w * w / ((k() - M * w * w).powi(2) + (w * c()).powi(2)).sqrt();
    assert!(close(e.beyond.value(), exact, 1e-10));
}

fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// The shipped main study: its objective (peak z2''/P3, the thesis's 'vehicle ride transfer',
/// fig. 4.30) and the ε-front's first measure are the model's shake resonance, never a band
/// edge, at the as-built design, at the box's corners and at 32 seeded random designs.
#[test]
fn shake_study_objective_and_front_first_measure_are_interior_over_the_box() {
    let s = common::study("hillman_minx_1968_shake.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let first = problem.pareto.as_ref().unwrap().first.measure.clone();
    let n = ev.space.dimension();
    let mut designs = vec![ev.space.as_built()];
    designs.push(ev.space.to_physical(&vec![0.0; n]));
    designs.push(ev.space.to_physical(&vec![1.0; n]));
    let mut state = 19u64;
    for _ in 0..32 {
        let u: Vec<f64> = (0..n).map(|_| uniform(&mut state)).collect();
        designs.push(ev.space.to_physical(&u));
    }
    for x in &designs {
        let (e, extra) = ev.evaluate_with(x, std::slice::from_ref(&first)).unwrap();
        for (what, m, band) in [
            ("objective", &e.objective, problem.objective.measure.band_hz),
            ("pareto first", &extra[0], first.band_hz),
        ] {
            assert!(
                m.edge.is_none() && m.at_hz > band.0 && m.at_hz < band.1,
                "{what} at {x:?}: maximum at {} Hz of {band:?}, edge {:?}",
                m.at_hz,
                m.edge
            );
        }
    }
}

/// A band that holds no resonance and whose edge rises on past the outward search is refused
/// at its key: the shake study's objective moved to 0.2–0.4 Hz, below the body modes
/// (1.3–1.7 Hz, Table 5.1), where z2''/P3 rises through 0.4 Hz and on to 0.8 Hz.
#[test]
fn a_band_with_no_peak_to_report_is_refused_located_and_nothing_is_written() {
    let src = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies/hillman_minx_1968_shake.toml"),
    )
    .unwrap();
    let marker = "[objective]";
    let at = src.find(marker).unwrap();
    let end = at + src[at..].find("case =").unwrap();
    let head = &src[..at];
    let body = &src[at..end];
    let band_line = body.lines().find(|l| l.starts_with("band_hz")).unwrap();
    let bad = format!(
        "{head}{}{}",
        body.replace(band_line, "band_hz = [0.2, 0.4]"),
        &src[end..]
    );
    let line = 1 + bad[..bad.find("band_hz = [0.2, 0.4]").unwrap()]
        .matches('\n')
        .count();
    let dir = common::scratch_dir("band_edges_refused");
    // The study names its rigid counterpart by a relative path.
    std::fs::copy(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml"),
        dir.join("hillman_minx_1968.toml"),
    )
    .unwrap();
    let study = dir.join("shake_low_band.toml");
    std::fs::write(&study, &bad).unwrap();
    let out = dir.join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
        .arg("mounts")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("shake_low_band.toml:{line}:")),
        "not located at line {line}: {stderr}"
    );
    assert!(stderr.contains("objective.band_hz") && stderr.contains("no peak to report"));
    assert!(stderr.contains("0.8 Hz"), "{stderr}");
    assert!(!out.exists(), "nothing is written");
}

/// Posed as it was, over 10–20 Hz, the shake study's objective is read at the 20 Hz edge; the
/// run says so on stdout, in report.md and in the verdict, with the resonance beyond the band
/// (6.230 (in/s²)/lbf at 20.33 Hz as built, the figure issue 19 measured over 5–40 Hz).
#[test]
fn an_edge_limited_objective_is_reported_with_its_out_of_band_peak() {
    let src = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies/hillman_minx_1968_shake.toml"),
    )
    .unwrap();
    let old = common::replaced_once(
        &src,
        "output = \"body_z\"\nband_hz = [10, 40]",
        "output = \"body_z\"\nband_hz = [10, 20]",
    );
    let dir = common::scratch_dir("band_edges_reported");
    std::fs::copy(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml"),
        dir.join("hillman_minx_1968.toml"),
    )
    .unwrap();
    let study = dir.join("shake_10_20.toml");
    std::fs::write(&study, old).unwrap();
    let out = dir.join("out");
    let run = common::optimise(&[
        "mounts",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let as_built = "The objective as built is read at the band's upper edge, 20 Hz, where it \
                    still rises: the resonance beyond the band peaks at 6.230 (in/s²)/lbf at 20.33 Hz";
    assert!(run.stdout.contains(as_built), "{}", run.stdout);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains(as_built), "{report}");
    assert!(report.contains("upper band edge (still rising)"));
    let verdict =
        "The objective is edge-limited: at the optimum it is read at the band's upper edge, 20 Hz";
    assert!(
        run.stdout.contains(verdict) && report.contains(verdict),
        "{}",
        run.stdout
    );
    assert!(report.contains("include moving that resonance out of the band"));
}
