//! The thesis's own comparisons on the six-DOF-plus-bending car (issue 10, item 6), with the
//! front hydraulic damper v_h1 = 40 lbf·s/in (Table 3.1) acting through its end bushes as a
//! Maxwell element (A.5). Bush rates from A.5: 65° Shore natural rubber 1380 lbf/in; 40° Shore
//! and 'Microvon 35' polyurethane foam 900 lbf/in (two bushes in series each).
//!
//! - Ch. 4 conclusions (§4.4, thesis line "Engine dampers, fitted with 65 degrees 'Shore'
//!   hardness end fixing rubbers, are more effective in reducing the 'secondary ride' resonant
//!   amplitudes ... [but] produce more noise transmission"): stiffer bushes lower the 10–20 Hz
//!   body peak and raise the force fed into the body at high frequency.
//! - Ch. 4 / ch. 6 ("a damping factor of .43 ... increased riding comfort of the order of
//!   some 30% to 60%, over the frequency range 10 Hz. to 20 Hz."): the peak body mobility
//!   over 10–20 Hz, (iii) inherent engine damping vs (ii) hydraulic, η1 = .43.
//! - Engles (§1.1: a damping factor of .4 is the maximum for noise transmission): the force
//!   into the body at 100 Hz (the secondary order at 3000 rev/min) with and without it.

use std::path::PathBuf;

use shake::analysis::frf::FrfEngine;
use shake::analysis::peaks::refined_peaks;
use shake::study::Study;

const SHAKE: &str = include_str!("../studies/hillman_minx_1968_shake.toml");

fn path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_shake.toml")
}

fn rep(s: &mut String, from: &str, to: &str) {
    assert_eq!(s.matches(from).count(), 1, "`{from}`");
    *s = s.replacen(from, to, 1);
}

/// The shake study with the front damper as its own strut on bushes of rate `kb` in the
/// `full` case (the mount keeping its inherent v_i1 = 4.8), the study's engine_force_into_body
/// output summing the strut too. `kb = None`: the shipped study (damper rigid-ended).
fn study(kb: Option<f64>) -> Study {
    let mut s = SHAKE.to_string();
    if let Some(kb) = kb {
        let strut = format!(
            "[[connectors]]\nname = \"damper_front\"\nfrom = \"engine\"\nfrom_x = 4.17\n\
             to = \"body\"\nto_x = 52.15\nstiffness = 0\n\
             damping = {{ rate = 40, series_stiffness = {kb} }}\n\n\
             [[connectors]]\nname = \"engine_mount_rear\""
        );
        rep(
            &mut s,
            "[[connectors]]\nname = \"engine_mount_rear\"",
            &strut,
        );
        rep(
            &mut s,
            "engine_mount_front = [40, 4.8]     # v1 = 44.8",
            &format!(
                "engine_mount_front = 4.8\ndamper_front = {{ rate = 40, series_stiffness = {kb} }}"
            ),
        );
        for v in ["4.8       # v_i1, Table 3.1\n", "4.8       # v_i1\n"] {
            rep(
                &mut s,
                &format!("engine_mount_front = {v}"),
                &format!("engine_mount_front = {v}damper_front = 0\n"),
            );
        }
        rep(
            &mut s,
            "connectors = [\"engine_mount_front\", \"engine_mount_rear\"]\n\n[[outputs]]\nname = \"front_wheel_travel\"",
            "connectors = [\"engine_mount_front\", \"engine_mount_rear\", \"damper_front\"]\n\n\
             [[outputs]]\nname = \"front_wheel_travel\"",
        );
    }
    Study::from_str(&path(), &s).expect("the edited study is valid")
}

fn engine(s: &Study, case: &str) -> FrfEngine {
    let model = s.model();
    let load = model.unit_load_vector(&s.network, s.load.at);
    let c = &s.cases[s.case_index(case).expect("case")];
    FrfEngine::new(&model, &s.network, c, &load, &s.outputs)
}

fn output(s: &Study, name: &str) -> usize {
    s.outputs
        .iter()
        .position(|o| o.name == name)
        .expect("output")
}

/// Band maximum of |output|: refined peaks and the band edges.
fn peak(s: &Study, case: &str, name: &str, lo: f64, hi: f64) -> f64 {
    let e = engine(s, case);
    let o = output(s, name);
    let edges = e.sweep(&[lo, hi]).expect("solved");
    refined_peaks(&e, o, lo, hi)
        .expect("solved")
        .iter()
        .map(|p| p.magnitude)
        .chain(edges.iter().map(|r| r[o].norm()))
        .fold(0.0, f64::max)
}

fn at(s: &Study, case: &str, name: &str, f: f64) -> f64 {
    engine(s, case).sweep(&[f]).expect("solved")[0][output(s, name)].norm()
}

#[test]
fn stiffer_end_bushes_lower_the_shake_peak_and_raise_high_frequency_force() {
    let rubber = study(Some(1380.0)); // 65° Shore, A.5
    let foam = study(Some(900.0)); // 40° Shore / Microvon 35, A.5
    let (pr, pf) = (
        peak(&rubber, "full", "body_z", 10.0, 20.0),
        peak(&foam, "full", "body_z", 10.0, 20.0),
    );
    assert!(pr < pf, "10–20 Hz body peak: 65° Shore {pr}, foam {pf}");
    let (fr, ff) = (
        at(&rubber, "full", "engine_force_into_body", 100.0),
        at(&foam, "full", "engine_force_into_body", 100.0),
    );
    assert!(
        fr > ff,
        "force into the body at 100 Hz: 65° Shore {fr}, foam {ff}"
    );
    // Computed values (per lbf of P3): the bushes cost shake control — a rigid-ended
    // damper (the shipped study) gives the lowest peak and the most force.
    let rigid = study(None);
    let p0 = peak(&rigid, "full", "body_z", 10.0, 20.0);
    let f0 = at(&rigid, "full", "engine_force_into_body", 100.0);
    assert!(p0 < pr && f0 > fr, "rigid-ended {p0} {f0}");
    assert!((pr / pf - 0.8666).abs() < 1e-3, "peak ratio {}", pr / pf);
    assert!((fr / ff - 1.1062).abs() < 1e-3, "force ratio {}", fr / ff);
}

#[test]
fn hydraulic_engine_damping_lowers_the_ten_to_twenty_hertz_mobility() {
    // Thesis (ch. 4 conclusions, ch. 6): 30 % to 60 % over 10–20 Hz with η1 = .43 and 65°
    // Shore bushes. Computed: the reduction of the band's peak |body_z|, (iii) → (ii).
    let reduction = |s: &Study| {
        1.0 - peak(s, "full", "body_z", 10.0, 20.0)
            / peak(s, "suspension_only", "body_z", 10.0, 20.0)
    };
    let rigid = reduction(&study(None));
    let rubber = reduction(&study(Some(1380.0)));
    // Rigid-ended dampers (the thesis's model, §5: "no compliance in their end bushes") give
    // 65 %, a little above the claimed range; on 65° Shore bushes 43 %, inside it.
    assert!((rigid - 0.6495).abs() < 2e-3, "rigid-ended: {rigid}");
    assert!(
        (100.0 * rubber - 43.43).abs() < 0.2,
        "65° Shore bushes: {rubber}"
    );
    assert!((0.30..=0.60).contains(&rubber));
}

#[test]
fn engles_damping_costs_noise_at_high_frequency() {
    // η1 = .43 (Table 3.3) sits at Engles's .4 noise limit; its price is the force fed into
    // the body at 100 Hz against inherent mount damping only (η1 = .05, case (iii)). The
    // thesis gives no figure ("some increase in noise transmission"); computed: ×6.99 with
    // rigid-ended dampers, ×1.21 on 65° Shore bushes — the bushes are what keep it small.
    let ratio = |s: &Study| {
        at(s, "full", "engine_force_into_body", 100.0)
            / at(s, "suspension_only", "engine_force_into_body", 100.0)
    };
    let rigid = ratio(&study(None));
    let rubber = ratio(&study(Some(1380.0)));
    assert!((rigid - 6.988).abs() < 2e-3, "rigid-ended ×{rigid}");
    assert!((rubber - 1.206).abs() < 0.002, "65° Shore ×{rubber}");
}
