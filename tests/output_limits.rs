//! Output too large to draw (issue 20 item 7): studies inside every documented range whose
//! modes sit at MHz — a powertrain of `mass = 1e-12`, all mount rates 1e15 — wrote a
//! placement chart with a tick every 10 Hz up to 10 MHz (213 MB, and the same again in
//! report.html) with exit 0. The chart's axis now takes round steps, every written file is
//! within its size limit (docs/limits.md), and a file past it is refused with exit 2 and
//! nothing written (`report::tests`).

mod common;

use common::{optimise, replaced_once, scratch_dir};
use shake::report::file_byte_limit;

const STUDY: &str = include_str!("../studies/hillman_minx_1968_powertrain.toml");

/// Most 10 px texts of the placement chart: the frequency axis's tick labels (0 and about
/// eight round steps — `nice_levels` takes the step whose count is nearest eight, never twice
/// that) and the labels of its four rules (Engles, Pickford, idle, wheel hop).
const MOST_SMALL_TEXTS: usize = 1 + 2 * 8 + 4;

/// Run `optimise powertrain` on `text`; the output folder.
fn run(name: &str, text: &str) -> (common::Cli, std::path::PathBuf) {
    let dir = scratch_dir(name);
    let study = dir.join("study.toml");
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let cli = optimise(&[
        "powertrain",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    (cli, out)
}

/// Every written file within its limit, and the placement chart's axis of round ticks.
fn assert_drawable(what: &str, out: &std::path::Path) {
    for entry in std::fs::read_dir(out).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::metadata(&path).unwrap().len() as usize;
        assert!(
            bytes <= file_byte_limit(&name),
            "{what}: {name} is {bytes} bytes"
        );
    }
    let svg = std::fs::read_to_string(out.join("placement.svg")).unwrap();
    let small = svg.matches(r#"font-size="10.0""#).count();
    assert!(
        small <= MOST_SMALL_TEXTS,
        "{what}: {small} tick and rule labels"
    );
    assert!(
        svg.len() < 100_000,
        "{what}: placement.svg {} bytes",
        svg.len()
    );
}

#[test]
fn a_near_massless_powertrain_draws_its_placement_chart_with_round_ticks() {
    // The inertias scale with the mass (by 1e-12/1.01) so that the six DOFs' own
    // frequencies keep the shipped study's spread: a light mass with the shipped inertias is
    // refused at `powertrain.inertia` (the DOF-spread limit), and this test is of the chart.
    let text = replaced_once(
        STUDY,
        "mass = 1.01                          # m1, Table 3.1 (390 lb)",
        "mass = 1e-12",
    );
    let text = replaced_once(
        &text,
        "inertia = { xx = 25, yy = 140, zz = 130, xz = 6 }",
        "inertia = { xx = 2.4752475e-11, yy = 1.3861386e-10, zz = 1.2871287e-10, xz = 5.9405941e-12 }",
    );
    let (cli, out) = run("output_limits_light", &text);
    assert_eq!(cli.code, 0, "{}", cli.stderr);
    assert_drawable("mass = 1e-12", &out);
}

#[test]
fn mounts_of_rate_1e15_draw_their_placement_chart_with_round_ticks() {
    // Without the layout search, whose bounds no rate of 1e15 is inside.
    let (text, _) = STUDY
        .split_once("# Layout optimisation")
        .expect("the layout section");
    let text = text
        .lines()
        .map(|l| {
            if l.starts_with("rates = [") {
                "rates = [1e15, 1e15, 1e15]".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(text.matches("1e15, 1e15, 1e15").count(), 3);
    let (cli, out) = run("output_limits_stiff", &text);
    assert_eq!(cli.code, 0, "{}", cli.stderr);
    assert_drawable("rates 1e15", &out);
}
