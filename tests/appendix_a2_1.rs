//! Appendix A.2.1: equivalent linear viscous damping rates of the test vehicle (eqs 3.2.1(6),
//! 3.2.2(1), 3.2.2(2), 3.4(2)), from the ordinates the printed Simpson sums imply
//! (studies/data/*.csv) and the plan studies/damper_linearisation_a2_1.toml.

mod common;

use std::path::Path;

use common::{assert_rounds_to, assert_thesis_slip};
use shake::analysis::linearise::{coulomb_rate, rubber_rate, simpson_as_printed, Installation};
use shake::commands::linearise::{linearise_plan, load_plan, read_curve};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `computed` to `sig` significant figures equals `printed` (the thesis prints areas to three).
fn rounds_to_sig(what: &str, printed: f64, sig: i32, computed: f64) -> bool {
    let scale = 10f64.powi(computed.abs().log10().floor() as i32 + 1 - sig);
    let r = (computed / scale).round() * scale;
    let ok = (r - printed).abs() < 1e-9 * printed.abs();
    eprintln!("{what}: printed {printed}, computed {computed} → {r} at {sig} s.f.");
    ok
}

fn plan_values() -> Vec<(String, f64)> {
    let plan = load_plan(&root().join("studies/damper_linearisation_a2_1.toml")).unwrap();
    let art = linearise_plan(&plan).unwrap();
    let csv = &art
        .files
        .iter()
        .find(|f| f.0 == "linearised.csv")
        .unwrap()
        .1;
    csv::Reader::from_reader(csv.as_slice())
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].to_string(), r[1].parse().unwrap())
        })
        .collect()
}

fn value(values: &[(String, f64)], name: &str) -> f64 {
    values
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no quantity {name}"))
        .1
}

#[test]
fn engine_mount_dampers_v1_v2() {
    // A.2.1 1.: two 20 lbf·s/in dampers; rubber .05 on k1 = 2720 with m8 = .855.
    let q = plan_values();
    assert_rounds_to("v_h1", "40", value(&q, "v1.hydraulic_vertical_thesis"));
    assert_rounds_to("v_i1", "4.8", rubber_rate(0.05, 2720.0, 0.855));
    assert_rounds_to("v_i1 (plan)", "4.8", value(&q, "v1.rubber_rate"));
    assert_rounds_to("v1", "44.8", value(&q, "v1.equivalent_rate_thesis"));
    // A.2.1 2.: 4 lbf·s/in at 17°, "3.83 in the z direction" = 4·cos 17° (one cosine).
    assert_rounds_to("v_h2", "3.83", value(&q, "v2.hydraulic_vertical_thesis"));
    let cos2 = 4.0 * 17f64.to_radians().cos().powi(2);
    assert!((value(&q, "v2.hydraulic_vertical") - cos2).abs() < 1e-12);
    assert_thesis_slip(
        "v_h2 as c·cos²α",
        "3.83",
        value(&q, "v2.hydraulic_vertical"),
        cos2,
        1e-12,
    );
    // v_i2 uses m9 = .155 although the text writes √(k2 m1); with m1 = 1.01 it would be 2.32.
    assert_rounds_to("v_i2", ".91", value(&q, "v2.rubber_rate"));
    assert!(rubber_rate(0.05, 534.0, 1.01) > 2.3);
    // v2 = 3.83 + .91 = 4.74 adds the rounded parts; unrounded, 3.825 + .910 = 4.735 → 4.73.
    assert_rounds_to("v2 from the printed parts", "4.74", 3.83 + 0.91);
    let exact_v2 = 4.0 * 17f64.to_radians().cos() + 0.1 * (534.0f64 * 0.155).sqrt();
    assert_thesis_slip(
        "v2",
        "4.74",
        value(&q, "v2.equivalent_rate_thesis"),
        exact_v2,
        1e-12,
    );
}

#[test]
fn printed_ordinates_span_ten_points_at_four_inches_per_second() {
    // The factor 4/3 is h/3 with h = 4 in/s; each sum has 1 + 4 + 4 + 1 = 10 ordinates, so the
    // table runs 0–36 in/s (nine intervals), not to the stated limit K = 34 in/s.
    for f in ["front_damper_fig_4_13.csv", "rear_damper_fig_4_14.csv"] {
        let c = read_curve(&root().join("studies/data").join(f)).unwrap();
        let v = c.velocity();
        assert_eq!(v.len(), 10, "{f}");
        assert!(v.windows(2).all(|w| w[1] - w[0] == 4.0), "{f}");
        assert_eq!(c.max_velocity(), 36.0, "{f}");
    }
}

#[test]
fn front_strut_simpson_sums_v_h3() {
    let c = read_curve(&root().join("studies/data/front_damper_fig_4_13.csv")).unwrap();
    let ae = simpson_as_printed(4.0, c.extension());
    let ac = simpson_as_printed(4.0, c.compression());
    // A_E = 4/3(10 + 460 + 4(25 + 100 + 210 + 333) + 2(60 + 150 + 270 + 400)) = 4/3·4902.
    assert!((ae - 4.0 / 3.0 * 4902.0).abs() < 1e-9);
    assert!(
        !rounds_to_sig("A_E front", 6550.0, 3, ae),
        "6536 should not round to 6550"
    );
    // A_C = 4/3(10 + 140 + 4(25 + 72 + 102 + 120) + 2(50 + 90 + 112 + 128)) = 2914.7 → 2910.
    assert!(rounds_to_sig("A_C front", 2910.0, 3, ac));
    // (6550 + 2910)/34² = 8.18 → "8.2" per damper.
    assert_rounds_to(
        "v_h3 per damper (printed areas)",
        "8.2",
        (6550.0 + 2910.0) / 34f64.powi(2),
    );
    assert_rounds_to(
        "v_h3 per damper (printed weights)",
        "8.2",
        (ae + ac) / 34f64.powi(2),
    );
    // "v_h3 = 2 (8.2) cos.78 degrees": literally 3.41.
    assert_rounds_to(
        "2·8.2·cos 78°",
        "3.41",
        2.0 * 8.2 * 78f64.to_radians().cos(),
    );
    // The vertical component the thesis means is sin 78° = cos 12° (its one-cosine
    // convention): 16.0, not 15.9 — the printed figure needs a cosine read as .97.
    let q = plan_values();
    let exact = 2.0 * (ae + ac) / 34f64.powi(2) * 12f64.to_radians().cos();
    assert_thesis_slip(
        "v_h3",
        "15.9",
        value(&q, "v3.hydraulic_vertical_thesis_printed_weights"),
        exact,
        1e-12,
    );
    assert_rounds_to("2·8.2·.97", "15.9", 2.0 * 8.2 * 0.97);
    // The physically right figure: areas to K = 34 (Simpson 0–32, trapezoid 32–34) and c·cos²α.
    let inst = Installation {
        angle_deg: 12.0,
        per_axle: 2.0,
    };
    let area_34 = 4.0 / 3.0 * (10.0 + 400.0 + 4.0 * 668.0 + 2.0 * 480.0)
        + 2.0 * (400.0 + 430.0) / 2.0
        + 4.0 / 3.0 * (10.0 + 128.0 + 4.0 * 319.0 + 2.0 * 252.0)
        + 2.0 * (128.0 + 134.0) / 2.0;
    let physical = inst.vertical_rate(area_34 / 34f64.powi(2));
    assert!((value(&q, "v3.hydraulic_vertical") - physical).abs() < 1e-9);
    // v_i3 = 1.27(50)(2)/34 = 3.74; v3 = 15.9 + 3.74 = 19.64 (the thesis's sum).
    assert_rounds_to("v_i3", "3.74", value(&q, "v3.friction_rate"));
    assert_rounds_to(
        "v_i3 (eq. 3.2.2(1))",
        "3.74",
        2.0 * coulomb_rate(50.0, 34.0),
    );
    assert_rounds_to("v3 from the printed parts", "19.64", 15.9 + 3.74);
    assert_thesis_slip(
        "v3",
        "19.64",
        value(&q, "v3.equivalent_rate_thesis_printed_weights"),
        exact + 2.0 * coulomb_rate(50.0, 34.0),
        1e-12,
    );
}

#[test]
fn rear_damper_simpson_sums_v_h4() {
    let c = read_curve(&root().join("studies/data/rear_damper_fig_4_14.csv")).unwrap();
    let ae = simpson_as_printed(4.0, c.extension());
    let ac = simpson_as_printed(4.0, c.compression());
    // A_E = 4/3(10 + 230 + 4(30 + 100 + 160 + 190) + 2(75 + 120 + 170 + 210)) = 4413, not 3080;
    // 3080 is the sum with only the first 2-weighted ordinate: 4/3(240 + 1920 + 2·75).
    assert!((ae - 4.0 / 3.0 * 3310.0).abs() < 1e-9);
    assert!(!rounds_to_sig("A_E rear", 3080.0, 3, ae));
    assert!((4.0 / 3.0 * (240.0 + 1920.0 + 2.0 * 75.0) - 3080.0f64).abs() < 1e-9);
    // A_C with the printed last ordinate 15: 2313, not 2450; with 115: 2447 → 2450.
    assert!(!rounds_to_sig("A_C rear (15)", 2450.0, 3, ac));
    let mut read_115 = c.compression().to_vec();
    read_115[9] = 115.0;
    assert!(rounds_to_sig(
        "A_C rear (115)",
        2450.0,
        3,
        simpson_as_printed(4.0, &read_115)
    ));
    // v_h4 = (3080 + 2450)/34² per wheel "which gives 11.32 per axle": two dampers give 9.57.
    let from_printed = 2.0 * (3080.0 + 2450.0) / 34f64.powi(2);
    assert!((from_printed - 11.32).abs() > 1.0);
    let q = plan_values();
    assert_thesis_slip(
        "v_h4",
        "11.32",
        value(&q, "v4.hydraulic_vertical_thesis_printed_weights"),
        2.0 * (ae + ac) / 34f64.powi(2),
        1e-12,
    );
    assert_rounds_to("v_i4", "1.87", value(&q, "v4.friction_rate"));
    assert_rounds_to("v4 from the printed parts", "13.19", 11.32 + 1.87);
}

#[test]
fn committed_reproduction_is_current() {
    let plan = load_plan(&root().join("studies/damper_linearisation_a2_1.toml")).unwrap();
    let art = linearise_plan(&plan).unwrap();
    for name in ["linearised.csv", "reproduction.csv"] {
        let fresh = &art.files.iter().find(|f| f.0 == name).unwrap().1;
        let committed =
            std::fs::read(root().join("reports/damper_linearisation_a2_1").join(name)).unwrap();
        assert!(
            fresh == &committed,
            "reports/damper_linearisation_a2_1/{name} is stale: rerun `bash reports/regenerate.sh`"
        );
    }
}
