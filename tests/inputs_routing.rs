//! Issue 20 items 4 and 14: the user's words are never read as numbers, a study's kind comes
//! from its parsed TOML, each job refuses only what it cannot do, and a damper
//! characteristic's units are stated, never assumed.
//!
//! - The output guard refuses a non-finite number where it is formatted, not the words
//!   "Infinity" or "inf" in a study's name or a seed's source: frf, summary and mounts exit 0
//!   on a study named "Infinity Q50 corner" with a seed from "H-inf".
//! - `[ powertrain ]` (spaces inside the brackets, valid TOML) is a powertrain study to
//!   `check`; `modes` on a powertrain study says to run `optimise powertrain`, exit 2.
//! - A `[simulation]` section beside force outputs (or a damper on end bushes, A.5) is
//!   refused by `simulate` alone, located; `check`, `modes`, `frf` and `mounts` run.
//! - `linearise` on a CSV needs `--units` or units in its column names, exit 2 at the header.

mod common;

use std::path::Path;

use common::{optimise, scratch_dir};

/// One mass on a spring and a damper to ground (m = 1 lbf·s²/in, k = 1000 lbf/in,
/// c = 10 lbf·s/in: f_n = 5.03 Hz), a unit force on it, the damper's rate the variable.
const ISOLATOR: &str = r#"
[study]
name = "NAME"
units = "imperial"

[[bodies]]
name = "mass"
kind = "point"
mass = 1

[[connectors]]
name = "mount"
from = "mass"
to = "ground"
stiffness = 1000
damping = DAMPING

[excitation]
force = 1
body = "mass"

[[outputs]]
name = "mass_acceleration"
body = "mass"

[frequency]
values_hz = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20]

[[variables]]
name = "mount_damping"
target = "damping"
connectors = ["mount"]
lower = 1
upper = 40
unit = "lbf·s/in"

[objective]
output = "mass_acceleration"
band_hz = [1, 20]
"#;

fn isolator(name: &str, damping: &str) -> String {
    ISOLATOR.replace("NAME", name).replace("DAMPING", damping)
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let f = dir.join(name);
    std::fs::write(&f, text).unwrap();
    f.to_str().unwrap().to_string()
}

#[test]
fn words_in_the_users_text_are_not_numbers() {
    let dir = scratch_dir("inputs_routing_words");
    let text = isolator("Infinity Q50 corner", "10")
        + "\n[[seeds]]\nquantity = \"mode_1.undamped_hz\"\nvalue = 5.03\nsource = \"H-inf\"\n";
    let f = write(&dir, "infinity.toml", &text);
    for job in ["frf", "summary", "mounts"] {
        let out = dir.join(job);
        let r = optimise(&[job, &f, "--out", out.to_str().unwrap()]);
        assert_eq!(r.code, 0, "{job}: {}", r.stderr);
        let written: String = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap_or_default())
            .collect();
        assert!(written.contains("Infinity Q50 corner"), "{job}");
        assert!(!written.contains(shake::report::NON_FINITE_MARK), "{job}");
    }
}

#[test]
fn a_powertrain_table_is_found_by_parsing_not_by_a_line_scan() {
    let dir = scratch_dir("inputs_routing_powertrain");
    let src = include_str!("../studies/hillman_minx_1968_powertrain.toml");
    assert!(src.contains("\n[powertrain]"));
    let spaced = write(
        &dir,
        "spaced.toml",
        &src.replacen("\n[powertrain]", "\n[ powertrain ]", 1),
    );
    let r = optimise(&["check", &spaced]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("powertrain study"), "{}", r.stdout);

    let out = dir.join("modes");
    let r = optimise(&["modes", &spaced, "--out", out.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("optimise powertrain"), "{}", r.stderr);
    assert!(!r.stderr.contains("unknown field"), "{}", r.stderr);
    assert!(r.stderr.contains("spaced.toml:"), "{}", r.stderr);
    assert!(!out.exists());
}

#[test]
fn only_simulate_refuses_what_it_cannot_simulate() {
    let dir = scratch_dir("inputs_routing_simulation");
    let drop = "\n[simulation]\nduration = 1\n\n[simulation.drop]\nlevel = 1\nstart = 0.1\nrise_time = 0.05\n";
    let force =
        "\n[[outputs]]\nname = \"mount_force\"\nquantity = \"force\"\nconnectors = [\"mount\"]\n";
    let bushed = "{ rate = 10, series_stiffness = 300 }";
    for (what, text, key) in [
        (
            "force output",
            isolator("iso", "10") + force + drop,
            "outputs.mount_force",
        ),
        (
            "bushed damper",
            isolator("iso", bushed) + drop,
            "simulation.case",
        ),
    ] {
        let f = write(&dir, "sim.toml", &text);
        let r = optimise(&["check", &f]);
        assert_eq!(r.code, 0, "{what}: check: {}", r.stderr);
        assert!(
            r.stdout.contains("`optimise simulate` refuses it"),
            "{what}: {}",
            r.stdout
        );
        assert!(r.stdout.contains(key), "{what}: {}", r.stdout);
        for job in ["modes", "frf", "mounts"] {
            let out = dir.join(job);
            let r = optimise(&[job, &f, "--out", out.to_str().unwrap()]);
            assert_eq!(r.code, 0, "{what}: {job}: {}", r.stderr);
        }
        let out = dir.join("simulate");
        let r = optimise(&["simulate", &f, "--out", out.to_str().unwrap()]);
        assert_eq!(r.code, 2, "{what}: simulate: {}", r.stderr);
        assert!(r.stderr.contains("sim.toml:"), "{what}: {}", r.stderr);
        assert!(r.stderr.contains(key), "{what}: {}", r.stderr);
        assert!(!out.exists(), "{what}");
    }
    // Where `simulate` can run the study, it does.
    let f = write(&dir, "plain.toml", &(isolator("iso", "10") + drop));
    let out = dir.join("plain");
    let r = optimise(&["simulate", &f, "--out", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn a_damper_characteristic_states_its_units() {
    let dir = scratch_dir("inputs_routing_linearise");
    let rows = "0,0,0\n10,100,40\n20,220,90\n30,360,150\n";
    let bare = write(
        &dir,
        "bare.csv",
        &format!("# no unit anywhere\nvelocity,extension_force,compression_force\n{rows}"),
    );
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let r = optimise(&["linearise", &bare, "--out", o]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("bare.csv:2:1"), "{}", r.stderr);
    assert!(r.stderr.contains("--units"), "{}", r.stderr);
    assert!(!out.exists());

    let r = optimise(&["linearise", &bare, "--units", "imperial", "--out", o]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let by_option = std::fs::read_to_string(out.join("linearised.csv")).unwrap();
    assert!(by_option.contains("lbf·s/in"), "{by_option}");

    let named = write(
        &dir,
        "named.csv",
        &format!("velocity [m/s],extension_force [N],compression_force [N]\n{rows}"),
    );
    let out_si = dir.join("si");
    let r = optimise(&["linearise", &named, "--out", out_si.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let si = std::fs::read_to_string(out_si.join("linearised.csv")).unwrap();
    assert!(si.contains("N·s/m"), "{si}");
    // The same numbers in another unit system: the same rate, its unit named.
    let rate = |t: &str| -> String {
        t.lines()
            .find(|l| l.starts_with("hydraulic_rate,"))
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .to_string()
    };
    assert_eq!(rate(&si), rate(&by_option));

    let out_clash = dir.join("clash");
    let r = optimise(&[
        "linearise",
        &named,
        "--units",
        "imperial",
        "--out",
        out_clash.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("named.csv:1:1"), "{}", r.stderr);
    assert!(!out_clash.exists());
}
