//! `optimise mounts` reproductions: appendix A.3 (the suspension damping factors .22, .52 and
//! the compromise .35) and appendix A.4 (Den Hartog's tuning 11.5 Hz and damping .223, the
//! installed .43 and 49 lbf·s/in), plus the continuous optima the thesis's grid cannot see.

mod common;

use std::collections::BTreeMap;

use common::{assert_rounds_to, assert_thesis_slip, study};
use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::{run, NoProgress};
use shake::study::optimisation::Algorithm;

fn reproduction(dir: &std::path::Path) -> BTreeMap<String, f64> {
    csv::Reader::from_path(dir.join("reproduction.csv"))
        .unwrap()
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].to_string(), r[2].parse().unwrap())
        })
        .collect()
}

fn mounts(study: &str, name: &str) -> std::path::PathBuf {
    let dir = common::scratch_dir(name);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args(["mounts", study, "--out", dir.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir
}

#[test]
fn a3_grid_procedure_gives_22_and_52() {
    let dir = mounts("studies/quarter_car_a3.toml", "a3_mounts");
    let q = reproduction(&dir);
    // A.3 discussion: best comfort at 5 lbf·s/in → η3b = 5/23 = .22; best adhesion at 10 →
    // η3w = 10/19.2 = .52. Both from the grid of rates 1, 5, 10, 15, 20 over 0–20 Hz.
    assert_rounds_to(
        "A.3 comfort_damping_factor",
        ".22",
        q["comfort_damping_factor"],
    );
    assert_rounds_to(
        "A.3 safety_damping_factor",
        ".52",
        q["safety_damping_factor"],
    );
    // The compromise 'of the order of .35' (A.3 conclusions): no formula is given; the
    // geometric mean of the two grid factors is .336, which does not round to .35.
    assert_thesis_slip(
        "A.3 compromise_damping_factor",
        ".35",
        q["compromise_damping_factor"],
        (q["comfort_damping_factor"] * q["safety_damping_factor"]).sqrt(),
        1e-12,
    );
}

#[test]
fn a3_continuous_optima_differ_from_the_grid() {
    let s = study("quarter_car_a3.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let sqp = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
    let nm = run(&ev, Algorithm::NelderMead, &mut NoProgress).unwrap();
    let grid = run(&ev, Algorithm::Grid, &mut NoProgress).unwrap();
    // The continuous comfort optimum lies between the grid's 1 and 5 lbf·s/in, where the
    // body-resonance peak and the wheel-hop peak of z2'' are equal (a minimax kink).
    let x = sqp.best.x[0];
    assert!(x > 1.0 && x < 5.0, "continuous comfort optimum {x}");
    assert!(sqp.best.objective.value < grid.best.objective.value * 0.9);
    assert!(
        (nm.best.x[0] - x).abs() < 1e-3 * x,
        "NM {} vs SLP {x}",
        nm.best.x[0]
    );
    let pts = &sqp.best.objective.points;
    assert!(
        pts.len() >= 2 && (pts[0].1 - pts[1].1).abs() < 1e-3 * pts[0].1,
        "peaks {pts:?}"
    );
    // The exact (ε-constraint) front's knee sits between the comfort optimum and the
    // grid's safety rate; along the front comfort worsens as safety improves.
    let dir = mounts("studies/quarter_car_a3.toml", "a3_front");
    let rows: Vec<Vec<f64>> = csv::Reader::from_path(dir.join("pareto.csv"))
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 10, "{} front points", rows.len());
    let knee: Vec<&Vec<f64>> = rows.iter().filter(|r| r[3] == 1.0).collect();
    assert_eq!(knee.len(), 1);
    assert!(knee[0][2] > x && knee[0][2] < 10.0, "knee {}", knee[0][2]);
    for w in rows.windows(2) {
        assert!(w[1][0] >= w[0][0] && w[1][1] <= w[0][1], "{w:?}");
    }
}

#[test]
fn a4_den_hartog_and_the_numerical_absorber() {
    let dir = mounts("studies/shake_absorber_a4.toml", "a4_mounts");
    let q = reproduction(&dir);
    let mu: f64 = 1.01 / 1.575;
    // A.4(1): 19 × 1.575/(1.01 + 1.575) = 11.58 Hz, printed 11.5.
    assert_thesis_slip(
        "A.4(1) tuning",
        "11.5",
        q["den_hartog.tuning_hz"],
        19.0 / (1.0 + mu),
        1e-9,
    );
    // A.4(5): √(3μ/8(1 + μ)³) = .2332 with μ = .641; printed .223.
    let eta = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    assert_thesis_slip(
        "A.4(5) damping factor",
        ".223",
        q["den_hartog.damping_factor"],
        eta,
        1e-9,
    );
    assert_rounds_to(
        "A.4(5) with μ = .645 too",
        ".233",
        (3.0 * 0.645 / (8.0 * 1.645_f64.powi(3))).sqrt(),
    );
    // eq. 3.4(6) with the installed v1 + v2 = 49.54: .43; and 49 lbf·s/in back from .43.
    assert_rounds_to("A.4 η1", ".43", q["engine_on_mounts.damping_factor"]);
    assert_rounds_to("A.4 v1+2", "49", q["engine_damping_rate"]);
}

#[test]
fn a4_minimax_beats_den_hartog_and_puts_damping_on_one_basis() {
    let s = study("shake_absorber_a4.toml");
    let problem = s.optimisation.as_ref().unwrap();
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let sqp = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
    let m1 = 1.01;
    let w7 = 2.0 * std::f64::consts::PI * 19.0;
    let mu: f64 = m1 / 1.575;
    let k_dh = m1 * (w7 / (1.0 + mu)).powi(2);
    let c_dh = 2.0 * m1 * w7 * (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    let dh = ev.evaluate(&[k_dh, c_dh]).unwrap().objective.value;
    // The numerical minimax peak of |z7/z7,static| is no worse than Den Hartog's design …
    assert!(
        sqp.best.objective.value <= dh + 1e-9,
        "{} vs {dh}",
        sqp.best.objective.value
    );
    // … and neither beats the undamped fixed-point height √(1 + 2/μ) (A.4(2)).
    assert!(sqp.best.objective.value >= (1.0 + 2.0 / mu).sqrt());
    // On one absolute basis: Den Hartog's optimum is 56.2 lbf·s/in, more than the installed
    // 49.54 that the thesis calls η = .43 (> .223): the two factors refer to 19 Hz and 9 Hz.
    assert!((c_dh - 56.24).abs() < 0.01);
    assert!(c_dh > 44.8 + 4.74);
    assert!(
        (sqp.best.x[1] - c_dh).abs() / c_dh < 0.05 && (sqp.best.x[0] - k_dh).abs() / k_dh < 0.02
    );
}
