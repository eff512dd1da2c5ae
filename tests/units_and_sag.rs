//! What the main job's answer reads in (issue 10, items 2–4 of issue 11): a measure under a
//! named load case with a force amplitude reads × that amplitude, in the unit of a
//! constraint on it, in the report, stdout, the CSV columns added for it and the SVG axes; a
//! dimensionless unit never prints as "1"; and the verdict states the static sag the
//! pitch-plane model can compute (closed form m·g/k for one mass on one mount) beside what
//! it does not check.

use std::path::Path;

use shake::report::table::sig;
use shake::study::Study;
use shake::units::UnitSystem;

/// m1 = 1.01 lbf·s²/in (Table 3.1's engine) on one mount k = 2720 lbf/in (k1, Table 3.1) to
/// ground; a secondary force of 124 lbf at 50 Hz growing as f² (the shake study's assumed
/// engine order). Shake: engine_z per unit tyre-like force under `[excitation]` over 2–6 Hz,
/// below the 8.3 Hz mode, which a stiffer mount lowers; noise: the force into the ground
/// under the secondary force over its order band, which a softer mount lowers. The noise
/// limit is 1.5 × as built, so the optimum stiffens the mount until the limit binds.
const ONE_MOUNT: &str = r#"
[study]
name = "One mass on one mount"
units = "imperial"

[[bodies]]
name = "engine"
kind = "point"
mass = 1.01

[[connectors]]
name = "mount"
from = "engine"
to = "ground"
stiffness = 2720
damping = 4.8

[excitation]
force = 1000
body = "engine"

[[load_cases]]
name = "secondary"
body = "engine"
force = 124
reference_hz = 50
exponent = 2
order = 2
rpm = [600, 5000]

[[outputs]]
name = "engine_z"
body = "engine"

[[outputs]]
name = "into_ground"
quantity = "force"
connectors = ["mount"]

[[variables]]
name = "mount_scale"
target = "stiffness_scale"
connectors = ["mount"]
lower = 0.5
upper = 4
scale = "log"
unit = "× k1"

[[decoupled]]
name = "engine_bounce"
bodies = ["engine"]
connectors = ["mount"]

[[variables]]
name = "eta"
target = "damping_factor"
estimate = "engine_bounce"
connectors = ["mount"]
lower = 0.02
upper = 0.4
unit = "1"

[objective]
output = "engine_z"
band_hz = [2, 6]

[[constraints]]
name = "noise"
kind = "output"
output = "into_ground"
load_case = "secondary"
limit_relative_to_as_built = 1.5

[method]
starts = 2

[[carpet]]
x = "mount_scale"
y = "eta"
resolution = 5
of = { output = "into_ground", load_case = "secondary" }

[pareto]
points = 5
first = { name = "shake", output = "engine_z", band_hz = [2, 6] }
second = { name = "noise", output = "into_ground", load_case = "secondary" }
"#;

struct Run {
    files: Vec<(String, String)>,
    console: String,
}

impl Run {
    fn file(&self, name: &str) -> &str {
        &self
            .files
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .1
    }

    /// optimum.csv's value of `name`.
    fn optimum(&self, name: &str) -> f64 {
        self.file("optimum.csv")
            .lines()
            .find_map(|l| {
                let mut cells = l.split(',');
                (cells.next() == Some(name)).then(|| cells.next().unwrap().parse().unwrap())
            })
            .unwrap_or_else(|| panic!("no {name} in optimum.csv"))
    }
}

fn run(text: &str) -> Run {
    let study =
        Study::from_str(Path::new("one_mount.toml"), text).unwrap_or_else(|e| panic!("{e}"));
    let out = shake::commands::mounts(&study).unwrap_or_else(|e| panic!("{e}"));
    Run {
        files: out
            .files
            .into_iter()
            .map(|(n, b)| (n, String::from_utf8(b).unwrap()))
            .collect(),
        console: out.console,
    }
}

#[test]
fn a_measure_under_a_named_load_case_reads_in_the_constraints_unit_everywhere() {
    let r = run(ONE_MOUNT);
    let noise = r.optimum("noise");
    let report = r.file("report.md");
    // The constraint is in lbf; the front's noise must read in lbf too, × 124 lbf.
    assert!(r.file("optimum.csv").contains("noise,") && report.contains("| noise (lbf) |"));
    let under = "lbf under secondary (124 lbf at 50 Hz, ∝ f²)";
    assert!(report.contains(under), "report: {report}");
    assert!(r.console.contains(under), "stdout: {}", r.console);
    let pareto = r.file("pareto.csv");
    let header = pareto.lines().next().unwrap();
    // The contract's columns kept (per unit force), the read one added with its unit.
    assert!(
        header.starts_with("shake [(in/s²)/lbf],noise [lbf/lbf of secondary],"),
        "{header}"
    );
    assert!(
        header.ends_with(",knee,noise [lbf under secondary]"),
        "{header}"
    );
    // Each added value is the per-unit one × 124 lbf, and the front reaches the limit's side.
    let cols: Vec<&str> = header.split(',').collect();
    let (old, new) = (1, cols.len() - 1);
    let mut read = Vec::new();
    for l in pareto.lines().skip(1) {
        let c: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        assert!(
            (c[new] - 124.0 * c[old]).abs() <= 1e-12 * c[new].abs(),
            "{l}"
        );
        read.push(c[new]);
    }
    // The report and stdout give the front's noise range in the same numbers as the file.
    let (first, last) = (sig(read[0], 5), sig(read[read.len() - 1], 5));
    let range = format!("noise from {first} to {last} {under}");
    assert!(report.contains(&range), "`{range}` not in {report}");
    let range = format!("noise {last}–{first} {under}");
    assert!(r.console.contains(&range), "`{range}` not in {}", r.console);
    let least = read.iter().copied().fold(f64::INFINITY, f64::min);
    let most = read.iter().copied().fold(0.0, f64::max);
    assert!(
        least <= noise * (1.0 + 1e-6) && most >= noise * (1.0 - 1e-3),
        "front noise {least}–{most} lbf must span the optimum's {noise} lbf"
    );
    let svg = r.file("pareto.svg");
    assert!(svg.contains("lbf under secondary"), "front axis unit");
    assert!(!svg.contains("lbf/lbf"), "front axis still per unit force");
    let carpet = r.file("carpet.svg");
    assert!(
        carpet.contains("into_ground (lbf under secondary"),
        "carpet value label"
    );
    let csv = r.file("carpet.csv");
    let header = csv.lines().next().unwrap();
    assert!(header.contains(",feasible,carpet,shown,shown_read,shown_unit"));
    let unit = header.split(',').position(|h| h == "shown_unit").unwrap();
    for l in csv.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        let (shown, read): (f64, f64) =
            (c[unit - 2].parse().unwrap(), c[unit - 1].parse().unwrap());
        assert!((read - 124.0 * shown).abs() <= 1e-12 * read.abs(), "{l}");
        assert_eq!(c[unit], "lbf under secondary");
    }
}

#[test]
fn a_dimensionless_variable_shows_a_dash_in_tables_and_nothing_in_sentences() {
    let r = run(ONE_MOUNT);
    let report = r.file("report.md");
    let eta = sig(r.optimum("eta"), 4);
    assert!(report.contains(&format!("| {eta} | — |")), "{report}");
    assert!(
        !report.contains(" | 1 |"),
        "a bare unit 1 in a table: {report}"
    );
    assert!(!r.console.contains(&format!("{eta} 1")), "{}", r.console);
    assert!(!report.contains(&format!("{eta} 1")), "{report}");
}

#[test]
fn the_verdict_states_the_static_sag_as_m_g_over_k_and_what_is_not_checked() {
    let r = run(ONE_MOUNT);
    let report = r.file("report.md");
    let (m, k) = (1.01, 2720.0);
    let g = UnitSystem::Imperial.standard_gravity();
    let scale = r.optimum("mount_scale");
    assert!(
        scale > 1.0 + 1e-3,
        "the optimum stiffens the mount: {scale}"
    );
    let (built, optimum) = (m * g / k, m * g / (k * scale));
    for (what, sag) in [("as built", built), ("at the optimum", optimum)] {
        let text = format!("{} in {what}", sig(sag, 4));
        assert!(
            report.contains(&text),
            "`{text}` not in the verdict: {report}"
        );
    }
    // 1/k: the optimum's sag over the as-built one is the inverse of the rate scale.
    assert!((optimum / built * scale - 1.0).abs() < 1e-12);
    assert!(report.contains(&format!("engine m·g = {} lbf", sig(m * g, 4))));
    assert!(report.contains("torque roll") && report.contains("`optimise powertrain`"));
    assert!(r
        .console
        .contains("not checked: static sag and torque roll"));
}

#[test]
fn a_variable_on_a_bound_is_said_to_be_held_by_the_limits_or_pushed_by_the_objective() {
    let r = run(ONE_MOUNT);
    let report = r.file("report.md");
    let pushed = report.contains("On a bound, pushed there by the objective: eta");
    let held = report.contains("On a bound, held there by the binding constraints: eta");
    assert!(
        pushed != held,
        "eta sits on its lower bound: exactly one reason, {report}"
    );
    // The reason follows the sign of ∂objective/∂x in the design-variables table: at a
    // lower bound, a negative slope means the objective alone would move it in.
    let row = report
        .lines()
        .find(|l| l.starts_with("| eta | 0.02 | 0.4 |"))
        .expect("eta's design-variables row");
    let slope: f64 = row.split('|').nth(7).unwrap().trim().parse().unwrap();
    assert_eq!(held, slope < 0.0, "{row}");
    // Issue 19 item 3: the bound multiplier in the variable's own unit (eta's is 1, so
    // "per unit"), not per unit-cube length.
    let after = report
        .split("bound multiplier ")
        .nth(1)
        .expect("a bound multiplier in the verdict");
    let words: Vec<&str> = after.split_whitespace().take(4).collect();
    assert_eq!(words.len(), 4, "{after}");
    assert_eq!(
        [words[1], words[2], words[3].trim_end_matches([')', ','])],
        ["(in/s²)/lbf", "per", "unit"],
        "bound multiplier unit: {words:?}"
    );
}
