//! Issue 19 item 2: a search that finds the same optimum twice. The adaptive multi-start
//! (the study's starts, then space-filling batches until three starts reach the best basin
//! or the `[method] max_starts` budget is spent) on the shipped shake study and on a seeded
//! family of small random quarter cars (fig. A.3.1's network with random masses and rates):
//! relaxing a limit by 10 % never reports a worse optimum, tightening it never a better one,
//! and two different seeds agree on the optimum to 1e-6. The regression is the issue's: the
//! shake study with its noise limit at 1.1 × as built reported 2.7434, worse than 2.6964 at
//! the tighter limit.

use std::path::Path;

use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use shake::commands::mounts_run::start_points;
use shake::commands::mounts_search::search;
use shake::optimise::multistart::Stop;
use shake::optimise::Evaluator;
use shake::study::Study;

/// The reported optimum's objective and whether it is feasible, and why the search stopped.
fn optimum(s: &Study) -> (f64, bool, Stop) {
    let ev = Evaluator::new(s.design_space().expect("an optimisation"));
    let ms = search(&ev, start_points(&ev), true).unwrap_or_else(|e| panic!("{e}"));
    let best = &ms.best_outcome.best;
    (best.objective.value, best.feasible(), ms.stop)
}

fn load(name: &str, text: &str) -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    Study::from_str(&path, text).unwrap_or_else(|e| panic!("{e}"))
}

fn shipped(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

/// `text` with `old` replaced once (and it must be there).
fn with(text: &str, old: &str, new: &str) -> String {
    assert!(text.contains(old), "the study no longer has {old:?}");
    text.replacen(old, new, 1)
}

const NOISE: &str = "limit_relative_to_as_built = 1.0 # no noisier than the standard car";

#[test]
fn the_shake_study_with_10_percent_more_noise_allowance_reports_no_worse_optimum() {
    let text = shipped("hillman_minx_1968_shake.toml");
    let tight = optimum(&load("hillman_minx_1968_shake.toml", &text));
    let loose_text = with(&text, NOISE, &NOISE.replace("= 1.0", "= 1.1"));
    let loose = optimum(&load("hillman_minx_1968_shake.toml", &loose_text));
    assert!(tight.1 && loose.1, "both feasible: {tight:?} {loose:?}");
    assert!(
        loose.0 <= tight.0 * (1.0 + 1e-9),
        "noise limit 1.1 × as built gives {} (stopped: {:?}), worse than {} at 1.0 × (stopped: \
         {:?})",
        loose.0,
        loose.2,
        tight.0,
        tight.2
    );
}

#[test]
fn the_shake_study_agrees_with_itself_under_another_seed() {
    let text = shipped("hillman_minx_1968_shake.toml");
    let a = optimum(&load("hillman_minx_1968_shake.toml", &text));
    let other = with(&text, "[method]\n", "[method]\nseed = 7\n");
    let b = optimum(&load("hillman_minx_1968_shake.toml", &other));
    assert!(
        ((a.0 - b.0) / a.0).abs() <= 1e-6,
        "seed 1968: {a:?}; seed 7: {b:?}"
    );
}

/// A quarter car (fig. A.3.1's two masses, suspension and tyre) drawn from `seed`: masses,
/// rates and the wheel-travel limit (relative to as built, `ratio`) random within a factor
/// of about two of A.3's; variables the suspension's damping rate and stiffness scale.
fn random_car(seed: u64, ratio: f64, method_seed: u64) -> String {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut draw = |lo: f64, hi: f64| {
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo * (hi / lo).powf(u)
    };
    let (ms, mu, ks, kt, cs) = (
        draw(0.7, 2.5),
        draw(0.07, 0.25),
        draw(50.0, 200.0),
        draw(600.0, 1500.0),
        draw(2.0, 15.0),
    );
    format!(
        r#"[study]
name = "random quarter car {seed}"
units = "imperial"

[[bodies]]
name = "sprung"
kind = "point"
mass = {ms}

[[bodies]]
name = "unsprung"
kind = "point"
mass = {mu}

[[connectors]]
name = "suspension"
from = "sprung"
to = "unsprung"
stiffness = {ks}
damping = {cs}

[[connectors]]
name = "tyre"
from = "unsprung"
to = "ground"
stiffness = {kt}
damping = 5

[[cases]]
name = "design"

[excitation]
force = 500
body = "unsprung"

[[outputs]]
name = "body_acceleration"
body = "sprung"

[[outputs]]
name = "wheel_displacement"
body = "unsprung"
quantity = "displacement"

[frequency]
values_hz = [0.5, 1, 2, 4, 8, 16, 32]

[[variables]]
name = "suspension_rate"
target = "damping"
connectors = ["suspension"]
lower = 0.5
upper = 40
scale = "log"
unit = "lbf·s/in"

[[variables]]
name = "suspension_stiffness"
target = "stiffness_scale"
connectors = ["suspension"]
lower = 0.5
upper = 2
scale = "log"
unit = "× as built"

[objective]
output = "body_acceleration"
band_hz = [0.1, 30]
case = "design"

[[constraints]]
name = "wheel_travel"
kind = "output"
output = "wheel_displacement"
band_hz = [0.1, 30]
limit_relative_to_as_built = {ratio}

[method]
algorithm = "sqp"
seed = {method_seed}
starts = 8
"#
    )
}

#[test]
fn random_quarter_cars_relaxed_never_worse_tightened_never_better_and_seed_free() {
    for car in 0..4u64 {
        let solve = |ratio: f64, seed: u64| {
            optimum(&load(
                "random_quarter_car.toml",
                &random_car(car, ratio, seed),
            ))
        };
        // As built meets a limit of 1.0 × as built: the base problem is feasible.
        let base = solve(1.0, 1968);
        assert!(base.1, "car {car}: {base:?}");
        let (loose, tight) = (solve(1.1, 1968), solve(1.0 / 1.1, 1968));
        let other_seed = solve(1.0, 11);
        if base.1 {
            assert!(loose.1, "car {car}: the looser problem must stay feasible");
            assert!(
                loose.0 <= base.0 * (1.0 + 1e-9),
                "car {car}: relaxed {loose:?} worse than {base:?}"
            );
        }
        if tight.1 {
            assert!(
                tight.0 >= base.0 * (1.0 - 1e-9),
                "car {car}: tightened {tight:?} better than {base:?}"
            );
        }
        assert!(
            ((base.0 - other_seed.0) / base.0).abs() <= 1e-6,
            "car {car}: seed 1968 {base:?}, seed 11 {other_seed:?}"
        );
    }
}
