//! The command line end to end on the shipped studies: files named and headed as the output
//! contract (DESIGN.md) says, peaks refined rather than sampled.

mod common;

use common::{header, optimise};

fn rows(path: &std::path::Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn six_dof_study_writes_the_contracted_files() {
    let dir = common::scratch_dir("cli_six_dof");
    let out = dir.to_str().unwrap();
    for cmd in ["modes", "summary", "frf"] {
        let run = optimise(&[cmd, "studies/hillman_minx_1968.toml", "--out", out]);
        assert_eq!(run.code, 0, "{cmd}: {}", run.stderr);
    }
    assert!(header(&dir.join("modes.csv"))
        .starts_with("case,mode,undamped_hz,damped_hz,damping_ratio,dominant_dof"));
    assert!(header(&dir.join("decoupled.csv")).starts_with("name,frequency_hz,damping_factor"));
    assert!(
        header(&dir.join("frf.csv")).starts_with("case,output,frequency_hz,magnitude,phase_deg")
    );
    assert!(header(&dir.join("reproduction.csv"))
        .starts_with("quantity,seed,computed,relative_difference,note"));
    // 3 cases × 7 outputs (figs 3.5–3.10 and the front wheel's travel) × 46 thesis-grid
    // points (A.1.3).
    assert_eq!(rows(&dir.join("frf.csv")).len(), 3 * 7 * 46);
    // 6 undamped rows + 6 per case.
    assert_eq!(rows(&dir.join("modes.csv")).len(), 6 + 3 * 6);
    let names: Vec<String> = rows(&dir.join("decoupled.csv"))
        .iter()
        .map(|r| r[0].to_string())
        .collect();
    for n in [
        "front_axle_hop",
        "rear_axle_hop",
        "engine_bounce",
        "body_bounce",
        "body_engine_bounce",
        "vehicle_on_tyres",
    ] {
        assert!(names.contains(&n.to_string()), "{n} missing from {names:?}");
    }
    for o in [
        "engine_z",
        "body_z",
        "front_axle_z",
        "rear_axle_z",
        "engine_pitch",
        "body_pitch",
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("frf_{o}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("inherent") && svg.contains("suspension_only")
        );
    }
    // Peaks are refined: none sits on a grid sample.
    let grid = shake::study::FrequencyGrid::Thesis.frequencies();
    let peaks = rows(&dir.join("peaks.csv"));
    assert!(!peaks.is_empty());
    // (A maximum at the edge of the §3.8.2 rate switch sits at 3 Hz by construction and is
    // flagged as such.)
    for p in peaks.iter().filter(|p| !p[6].contains("switch")) {
        let f: f64 = p[2].parse().unwrap();
        assert!(
            grid.iter().all(|g| (g - f).abs() > 1e-6),
            "peak at grid point {f}"
        );
    }
}

#[test]
fn grid_option_replaces_the_study_grid() {
    let dir = common::scratch_dir("cli_grid");
    let run = optimise(&[
        "frf",
        "studies/quarter_car_a3.toml",
        "--out",
        dir.to_str().unwrap(),
        "--grid",
        "0.5:20:40",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let r = rows(&dir.join("frf.csv"));
    assert_eq!(r.len(), 5 * 3 * 40);
    assert_eq!(&r[0][2], "0.5");
    assert_eq!(&r[39][2], "20");
}

#[test]
fn every_shipped_study_runs_every_command() {
    for study in [
        "hillman_minx_1968",
        "quarter_car_a3",
        "shake_absorber_a4",
        "damper_a5",
    ] {
        let dir = common::scratch_dir(&format!("cli_all_{study}"));
        for cmd in ["modes", "summary", "frf"] {
            let run = optimise(&[
                cmd,
                &format!("studies/{study}.toml"),
                "--out",
                dir.to_str().unwrap(),
            ]);
            assert_eq!(run.code, 0, "{study} {cmd}: {}", run.stderr);
        }
        // Every seed a shipped study carries names a quantity the tool computes.
        let repro = dir.join("reproduction.csv");
        assert!(repro.exists(), "{study} has no reproduction table");
        for r in rows(&repro) {
            let computed: f64 = r[2].parse().unwrap();
            assert!(computed.is_finite(), "{study}: {}", &r[0]);
        }
    }
}
