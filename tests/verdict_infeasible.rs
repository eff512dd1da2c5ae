//! Issue 19 item 4: honest infeasibility, on a one-mass fixture built to be infeasible in a
//! known way; and the adaptive budget refused when below one (issue 19, bad input).
//!
//! The fixture: a mass m = 1 lbf·s²/in on a spring k = 100 lbf/in and a damper c to ground,
//! 10 lbf at the mass (eq. 3.3(1)'s single degree of freedom: ω_n = 10 rad/s, c_c = 2√(km) =
//! 20 lbf·s/in). Its displacement peaks at (F/k)/(2η√(1 − η²)), η = c/c_c: a travel limit of
//! 0.15 in needs η ≥ 0.357, a damping-factor limit η ≤ 0.2 forbids it — the two cannot be
//! met together, each can alone, and with η held at 0.2 the travel is at best
//! 0.1/(0.4·√0.96) = 0.2552 in. As built (c = 2, η = 0.1) the travel is 0.5025 in, already
//! beyond its limit, and no limit is written relative to the as-built car.

mod common;

use common::{assert_refused, optimise, scratch_dir};

const FIXTURE: &str = r#"[study]
name = "one mass on a spring and damper, infeasible by construction"
units = "imperial"

[[bodies]]
name = "mass"
kind = "point"
mass = 1

[[connectors]]
name = "suspension"
from = "mass"
to = "ground"
stiffness = 100
damping = 2

[[cases]]
name = "design"

[excitation]
force = 10
body = "mass"

[[outputs]]
name = "mass_acceleration"
body = "mass"

[[outputs]]
name = "mass_displacement"
body = "mass"
quantity = "displacement"

[frequency]
values_hz = [0.5, 1, 1.5, 2, 3, 5]

[[decoupled]]
name = "bounce"
bodies = ["mass"]
connectors = ["suspension"]
critical_for = "suspension"

[[variables]]
name = "suspension_rate"
target = "damping"
connectors = ["suspension"]
lower = 0.5
upper = 40
scale = "log"
unit = "lbf·s/in"

[objective]
output = "mass_acceleration"
band_hz = [0.1, 10]
case = "design"

[[constraints]]
name = "travel"
kind = "output"
output = "mass_displacement"
band_hz = [0.1, 10]
limit = 0.15

[[constraints]]
name = "light_damping"
kind = "damping_factor"
estimate = "bounce"
max = 0.2

[method]
algorithm = "sqp"
starts = 4
"#;

fn write(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("one_mass.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn an_infeasible_pair_is_named_with_each_ones_best_and_never_called_binding() {
    let dir = scratch_dir("verdict_infeasible_pair");
    let study = write(&dir, FIXTURE);
    let out = dir.join("out");
    let run = optimise(&[
        "mounts",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 3, "no feasible design: exit 3\n{}", run.stderr);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let text = format!("{}\n{}\n{report}", run.stdout, run.stderr);
    assert!(
        text.contains("the limits travel, light_damping cannot be met together"),
        "{text}"
    );
    // η held at its 0.2: the travel's best is 0.2552 in (printed to 4 figures; the bisection
    // gives an upper bound within 2⁻⁸ of the factor's range).
    let best = text
        .split("travel at best with the others held ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no best travel in {text}"));
    assert!((best - 0.2552).abs() < 0.01, "best travel {best}");
    assert!(
        text.contains("As built the design already breaks a limit: travel 0.5025 in"),
        "{text}"
    );
    assert!(text.contains("Not met:"), "{text}");
    for line in text.lines().filter(|l| l.contains("Binding:")) {
        assert!(
            !line.contains("travel"),
            "a violated limit called binding: {line}"
        );
    }
    assert!(!text.contains("at the optimum ("), "{text}");
}

#[test]
fn a_budget_below_one_start_is_refused_located() {
    let dir = scratch_dir("verdict_budget_refused");
    let text = FIXTURE.replace("starts = 4\n", "starts = 4\nmax_starts = 0\n");
    let study = write(&dir, &text);
    let out = dir.join("out");
    let line = common::line_of(&text, "max_starts = 0");
    assert_refused(
        "max_starts = 0",
        &[
            "mounts",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &[
            "one_mass.toml",
            &format!("{line}:"),
            "method.max_starts",
            "found 0",
        ],
    );
}
