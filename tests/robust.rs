//! Robust design (issue 11 item 5): the generic formulations on closed-form problems, the
//! Monte Carlo check, thread-count identity, and the shipped six-DOF study's `[robust]`.

mod common;

use std::path::{Path, PathBuf};

use shake::optimise::multistart::{multistart, StartKind};
use shake::optimise::robust::{
    monte_carlo, Formulation, Robust, RobustValue, Scatter, UncertainParameter, UncertainProblem,
};
use shake::optimise::smooth::{Linearisation, SmoothProblem};
use shake::optimise::sqp::Slp;
use shake::optimise::OptimiseError;

/// One mass m·θ₂ on a spring k·θ₁, k = K_LO + u (K_HI − K_LO) the design: minimise the
/// natural frequency f = √(kθ₁/(mθ₂))/2π subject to the static deflection under its weight
/// δ = mθ₂g/(kθ₁) ≤ δ_max. The frequency is worst at (1 + p, 1 − q), the deflection at
/// (1 − p, 1 + q); the robust optimum is k* = m g (1 + q)/((1 − p) δ_max).
struct SpringMass;

const M: f64 = 2.0;
const G: f64 = 9.81;
const DELTA_MAX: f64 = 0.01;
const K_LO: f64 = 500.0;
const K_HI: f64 = 5000.0;
const P: f64 = 0.15;
const Q: f64 = 0.05;

#[derive(Clone, Debug, PartialEq)]
struct Point {
    k: f64,
    theta: Vec<f64>,
}

impl UncertainProblem for SpringMass {
    type Design = Point;
    fn dimension(&self) -> usize {
        1
    }
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<Point, OptimiseError> {
        Ok(Point {
            k: K_LO + u[0].clamp(0.0, 1.0) * (K_HI - K_LO),
            theta: theta.to_vec(),
        })
    }
    fn objective(&self, d: &Point) -> f64 {
        (d.k * d.theta[0] / (M * d.theta[1])).sqrt() / (2.0 * std::f64::consts::PI)
    }
    fn constraints(&self, d: &Point) -> Vec<f64> {
        vec![M * d.theta[1] * G / (d.k * d.theta[0]) / DELTA_MAX - 1.0]
    }
    fn linearise(&self, d: &Point) -> Result<Linearisation, OptimiseError> {
        let dk = K_HI - K_LO;
        let f = self.objective(d);
        let g = self.constraints(d)[0];
        Ok(Linearisation {
            objective: vec![(f, vec![f / (2.0 * d.k) * dk])],
            constraints: vec![vec![(g, vec![-(g + 1.0) / d.k * dk])]],
        })
    }
}

fn parameters() -> Vec<UncertainParameter> {
    vec![
        UncertainParameter {
            name: "spring".into(),
            nominal: 1.0,
            scatter: Scatter::Uniform { half_width: P },
        },
        UncertainParameter {
            name: "mass".into(),
            nominal: 1.0,
            scatter: Scatter::Uniform { half_width: Q },
        },
    ]
}

fn worst(v: &RobustValue) -> usize {
    match v {
        RobustValue::Worst { scenario, .. } => *scenario,
        RobustValue::Moments { .. } => panic!("not a worst case"),
    }
}

#[test]
fn the_worst_case_of_a_spring_mass_is_its_known_corner_for_each_function() {
    let robust = Robust::new(&SpringMass, parameters(), Formulation::WorstCase { k: 3.0 }).unwrap();
    let d = robust.evaluate_unit(&[0.4]).unwrap();
    // Four corners; both functions are monotone in θ, so the inner search adds nothing.
    assert_eq!(d.scenarios.len(), 4);
    assert_eq!(
        d.scenarios[worst(&d.objective)].theta,
        vec![1.0 + P, 1.0 - Q]
    );
    assert_eq!(
        d.scenarios[worst(&d.constraints[0])].theta,
        vec![1.0 - P, 1.0 + Q]
    );
    let k = K_LO + 0.4 * (K_HI - K_LO);
    let f = (k * (1.0 + P) / (M * (1.0 - Q))).sqrt() / (2.0 * std::f64::consts::PI);
    assert_eq!(robust.objective(&d), f);
}

#[test]
fn the_worst_case_optimum_of_a_spring_mass_is_the_closed_form() {
    let robust = Robust::new(&SpringMass, parameters(), Formulation::WorstCase { k: 3.0 }).unwrap();
    let slp = Slp {
        tolerance: 1e-9,
        max_iterations: 200,
    };
    let starts = vec![
        (StartKind::Study, vec![0.9]),
        (StartKind::AsBuilt, vec![0.1]),
    ];
    let ms = multistart(&robust, &slp, starts).unwrap();
    let best = &ms.best_outcome.best;
    let k = K_LO + best.u[0] * (K_HI - K_LO);
    let k_star = M * G * (1.0 + Q) / ((1.0 - P) * DELTA_MAX);
    assert!(
        (k / k_star - 1.0).abs() < 1e-6,
        "k = {k}, closed form {k_star}"
    );
    let nominal = M * G / DELTA_MAX;
    assert!(
        k > 1.2 * nominal,
        "the robust spring is stiffer than the nominal {nominal}"
    );
    // Monte Carlo at the robust optimum: every draw lies in the uniform box, so every draw
    // meets the deflection limit (up to the optimum's own tolerance).
    let mc = monte_carlo(&SpringMass, &best.u, &parameters(), 10_000, 7).unwrap();
    assert!(mc.constraints[0].1.max <= 1e-6, "{:?}", mc.constraints[0]);
    assert!(mc.objective.p95 <= robust.objective(best));
    assert!(mc.objective.p05 < mc.objective.mean && mc.objective.mean < mc.objective.p95);
}

/// f(u, θ) = a θ₁ + b θ₂ + u: linear in θ, so mean and σ are known exactly.
struct Linear;

const A: f64 = 2.0;
const B: f64 = -3.0;

impl UncertainProblem for Linear {
    type Design = (f64, Vec<f64>);
    fn dimension(&self) -> usize {
        1
    }
    fn evaluate(&self, u: &[f64], theta: &[f64]) -> Result<(f64, Vec<f64>), OptimiseError> {
        Ok((u[0], theta.to_vec()))
    }
    fn objective(&self, d: &(f64, Vec<f64>)) -> f64 {
        A * d.1[0] + B * d.1[1] + d.0
    }
    fn constraints(&self, d: &(f64, Vec<f64>)) -> Vec<f64> {
        vec![A * d.1[0] - 2.5]
    }
    fn linearise(&self, d: &(f64, Vec<f64>)) -> Result<Linearisation, OptimiseError> {
        Ok(Linearisation {
            objective: vec![(self.objective(d), vec![1.0])],
            constraints: vec![vec![(self.constraints(d)[0], vec![0.0])]],
        })
    }
}

fn linear_parameters() -> Vec<UncertainParameter> {
    vec![
        UncertainParameter {
            name: "normal".into(),
            nominal: 1.0,
            scatter: Scatter::Normal { sigma: 0.1 },
        },
        UncertainParameter {
            name: "uniform".into(),
            nominal: 2.0,
            scatter: Scatter::Uniform { half_width: 0.3 },
        },
    ]
}

#[test]
fn mean_plus_k_sigma_of_a_linear_function_matches_its_analytic_moments() {
    let (k, reliability) = (2.0, 0.99);
    let f = Formulation::MeanPlusKSigma {
        k,
        reliability,
        samples: 1024,
        seed: 11,
    };
    let robust = Robust::new(&Linear, linear_parameters(), f).unwrap();
    let d = robust.evaluate_unit(&[0.25]).unwrap();
    let mean = A * 1.0 + B * 2.0 + 0.25;
    let sigma = ((A * 0.1).powi(2) + (B * 0.3).powi(2) / 3.0).sqrt();
    let RobustValue::Moments {
        value,
        mean: m,
        sigma: s,
    } = d.objective
    else {
        panic!("not moments")
    };
    // Latin-hypercube sampling of a linear function: the mean to 1e-3 σ, σ to 1 %.
    assert!((m - mean).abs() < 1e-3 * sigma, "mean {m} vs {mean}");
    assert!((s / sigma - 1.0).abs() < 0.01, "σ {s} vs {sigma}");
    assert!((value - (m + k * s)).abs() < 1e-12);
    // The constraint at mean + z_R σ with z_0.99 = 2.3263.
    let c = d.constraints[0].value();
    let exact = A - 2.5 + 2.326_347_874 * A * 0.1;
    assert!((c - exact).abs() < 0.01 * A * 0.1, "{c} vs {exact}");
    // The gradient of mean + kσ in u is the mean's (σ does not depend on u).
    let lin = robust.linearise(&d).unwrap();
    assert!((lin.objective[0].1[0] - 1.0).abs() < 1e-12);
    // Plain Monte Carlo of the same function: within its own sampling error (4 standard
    // errors of the mean, σ/√N).
    let mc = monte_carlo(&Linear, &[0.25], &linear_parameters(), 10_000, 3).unwrap();
    assert!((mc.objective.mean - mean).abs() < 4.0 * sigma / 100.0);
    // σ's standard error is about σ/√(2N) = 0.7 %: 4 of them.
    assert!(
        (mc.objective.sigma / sigma - 1.0).abs() < 0.03,
        "{}",
        mc.objective.sigma
    );
}

#[test]
fn robust_runs_are_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let f = Formulation::MeanPlusKSigma {
                    k: 1.0,
                    reliability: 0.95,
                    samples: 64,
                    seed: 5,
                };
                let robust = Robust::new(&SpringMass, parameters(), f).unwrap();
                let slp = Slp {
                    tolerance: 1e-8,
                    max_iterations: 100,
                };
                let ms = multistart(&robust, &slp, vec![(StartKind::Study, vec![0.8])]).unwrap();
                let u = ms.best_outcome.best.u.clone();
                let mc = monte_carlo(&SpringMass, &u, &parameters(), 2000, 9).unwrap();
                (u, robust.objective(&ms.best_outcome.best), mc)
            })
    };
    assert_eq!(run(1), run(2));
}

const SHIPPED: &str = include_str!("../studies/hillman_minx_1968.toml");

/// Write `text` as a study under a fresh scratch folder: (study path, output folder).
fn scratch_study(name: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = common::scratch_dir(&format!("robust_{name}"));
    let study = dir.join("study.toml");
    std::fs::write(&study, text).unwrap();
    (study, dir.join("out"))
}

/// The shipped study with each `(from, to)` edit made once.
fn edited(edits: &[(&str, &str)]) -> String {
    edits.iter().fold(SHIPPED.to_string(), |t, (a, b)| {
        common::replaced_once(&t, a, b)
    })
}

/// `optimise mounts` refuses the edited study: exit 2, the message at `marker`'s line with
/// every fragment, nothing written.
fn assert_bad(name: &str, edits: &[(&str, &str)], marker: &str, fragments: &[&str]) {
    let text = edited(edits);
    let (study, out) = scratch_study(name, &text);
    let line = common::line_of(&text, marker);
    let s = study.display().to_string();
    let o = out.display().to_string();
    let mut want = vec![format!("{s}:{line}:")];
    want.extend(fragments.iter().map(|f| f.to_string()));
    let want: Vec<&str> = want.iter().map(String::as_str).collect();
    common::assert_refused(name, &["mounts", &s, "--out", &o], &out, &want);
}

const FRONT_RUBBER: &str =
    "connectors = [\"engine_mount_front\"]\nscatter = { uniform_percent = 15 }";
const REAR_RUBBER: &str =
    "connectors = [\"engine_mount_rear\"]\nscatter = { uniform_percent = 15 }";
const WORST: &str = "formulation = \"worst_case\"";
const K: &str = "k = 3                                #";

#[test]
fn an_unknown_parameter_is_refused_with_the_names() {
    assert_bad(
        "unknown_variable",
        &[(
            "variable = \"hydraulic_front\"",
            "variable = \"hydraulic_middle\"",
        )],
        "hydraulic_middle",
        &[
            "robust.parameters[2].variable",
            "unknown design variable `hydraulic_middle`",
            "hydraulic_rear",
        ],
    );
    assert_bad(
        "unknown_connector",
        &[(
            REAR_RUBBER,
            "connectors = [\"engine_mount_middle\"]\nscatter = { uniform_percent = 15 }",
        )],
        "engine_mount_middle",
        &[
            "robust.parameters[1].connectors",
            "engine_mount_middle",
            "engine_mount_rear",
        ],
    );
}

#[test]
fn a_scatter_of_100_percent_or_more_is_refused() {
    for (name, v) in [
        ("scatter_100", "100"),
        ("scatter_150", "150"),
        ("scatter_0", "0"),
    ] {
        let to =
            format!("connectors = [\"engine_mount_front\"]\nscatter = {{ uniform_percent = {v} }}");
        assert_bad(
            name,
            &[(FRONT_RUBBER, &to)],
            &format!("uniform_percent = {v} }}"),
            &[
                "robust.parameters[0].scatter.uniform_percent",
                "below 100 %",
                &format!("found {v}"),
            ],
        );
    }
    assert_bad(
        "sigma_too_wide",
        &[(
            "scatter = { normal_sigma_percent = 5 }\n\n[[robust.parameters]]",
            "scatter = { normal_sigma_percent = 25 }\n\n[[robust.parameters]]",
        )],
        "normal_sigma_percent = 25",
        &["normal_sigma_percent", "at most 20 %", "found 25"],
    );
}

#[test]
fn a_reliability_outside_zero_to_one_is_refused() {
    for (name, r, found) in [
        ("reliability_1", "1.0", "1"),
        ("reliability_0", "0", "0"),
        ("reliability_neg", "-0.5", "-0.5"),
    ] {
        let to = format!("formulation = \"mean_plus_k_sigma\"\nreliability = {r}");
        assert_bad(
            name,
            &[(WORST, &to)],
            &format!("reliability = {r}"),
            &[
                "robust.reliability",
                "strictly between 0 and 1",
                &format!("found {found}"),
            ],
        );
    }
    // A worst case holds over its whole box: a reliability there is refused, not ignored.
    assert_bad(
        "reliability_worst_case",
        &[(WORST, "formulation = \"worst_case\"\nreliability = 0.9")],
        "reliability = 0.9",
        &["robust.reliability", "mean_plus_k_sigma"],
    );
}

#[test]
fn a_negative_k_is_refused() {
    assert_bad(
        "k_negative",
        &[(K, "k = -1 #")],
        "k = -1",
        &["robust.k", "k ≥ 0", "found -1"],
    );
}

#[test]
fn samples_of_zero_or_past_the_limit_are_refused() {
    for (name, n) in [("samples_0", "0"), ("samples_1025", "1025")] {
        let to = format!("formulation = \"mean_plus_k_sigma\"\nsamples = {n}");
        assert_bad(
            name,
            &[(WORST, &to)],
            &format!("samples = {n}"),
            &["robust.samples", "2 to 1024 samples", &format!("found {n}")],
        );
    }
}

#[test]
fn a_duplicate_parameter_is_refused() {
    assert_bad(
        "duplicate_name",
        &[(
            "name = \"rear_mount_rubber\"",
            "name = \"front_mount_rubber\"",
        )],
        "# k2's rubber",
        &[
            "robust.parameters[1].name",
            "`front_mount_rubber` is defined twice",
        ],
    );
    assert_bad(
        "duplicate_quantity",
        &[(REAR_RUBBER, FRONT_RUBBER)],
        "# k2's rubber",
        &[
            "robust.parameters[1]",
            "parameter `front_mount_rubber` already scatters",
        ],
    );
}

#[test]
fn a_parameter_on_a_quantity_a_variable_sets_is_refused() {
    // hydraulic_front adds damping on the front mount: a factor on the study's rate would be
    // lost under the design, so the designed value itself must scatter.
    assert_bad(
        "damping_of_designed_connector",
        &[(
            "target = \"stiffness\"\nconnectors = [\"engine_mount_front\"]",
            "target = \"damping\"\nconnectors = [\"engine_mount_front\"]",
        )],
        "connectors = [\"engine_mount_front\"]\nscatter",
        &[
            "robust.parameters[0].connectors",
            "`hydraulic_front` sets this damping outright",
            "variable = \"hydraulic_front\"",
        ],
    );
    // A designed value scatters about the design: an absolute σ has no fixed nominal.
    assert_bad(
        "absolute_sigma_on_variable",
        &[(
            "scatter = { normal_sigma_percent = 5 }\n\n[[robust.parameters]]",
            "scatter = { normal_sigma = 2 }\n\n[[robust.parameters]]",
        )],
        "normal_sigma = 2",
        &[
            "robust.parameters[2].scatter.normal_sigma",
            "normal_sigma_percent",
        ],
    );
}

/// The shipped study with 2 starts, no cross-check, carpet or front (its `[robust]` as
/// shipped), run on `threads` threads: robust.csv's text.
fn shipped_robust_csv(threads: usize) -> String {
    shipped_robust_run(threads).0
}

/// As [`shipped_robust_csv`]: robust.csv's text, report.md's text and stdout.
fn shipped_robust_run(threads: usize) -> (String, String, String) {
    let text = edited(&[
        ("cross_checks = [\"nelder-mead\"]", "starts = 2"),
        ("[[carpet]]                       # the objective over the two strongest variables (41 × 41)\nx = \"mount_stiffness_scale\"\ny = \"hydraulic_front\"\n", ""),
        ("[pareto]                         # comfort against safety: the exact front\npoints = 25\nfirst = { name = \"comfort\", output = \"body_z\", band_hz = [0.5, 20] }\nsecond = { name = \"safety\", output = \"front_wheel_travel\", band_hz = [0.5, 20] }\n", ""),
    ]);
    let (study, out) = scratch_study(&format!("shipped_{threads}"), &text);
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
        .args([
            "mounts",
            &study.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let read = |f: &str| std::fs::read_to_string(Path::new(&out).join(f)).unwrap();
    (
        read("robust.csv"),
        read("report.md"),
        String::from_utf8_lossy(&run.stdout).into_owned(),
    )
}

/// The Wilson score interval (Wilson 1927) at 95 %, written out here from its closed form
/// rather than through the crate: z = 1.959963984540054.
fn closed_form_wilson(p: f64, n: f64) -> (f64, f64) {
    let z = 1.959_963_984_540_054_f64;
    let d = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / d;
    let half = z / d * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Issue 20 item 15: each Monte Carlo reliability has its 95 % Wilson interval in robust.csv's
/// added columns, in report.md and on stdout.
#[test]
fn each_monte_carlo_reliability_has_its_95_percent_wilson_interval() {
    let (csv, md, stdout) = shipped_robust_run(2);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    assert_eq!(
        &header[..5],
        [
            "name",
            "statistic",
            "nominal_optimum",
            "robust_optimum",
            "unit"
        ]
    );
    let samples = 10_000.0;
    let mut seen = 0;
    for row in csv.lines().map(|l| l.split(',').collect::<Vec<_>>()) {
        if row[1] != "mc_reliability" {
            continue;
        }
        seen += 1;
        for (value, low, high) in [
            (2, "nominal_ci95_low", "nominal_ci95_high"),
            (3, "robust_ci95_low", "robust_ci95_high"),
        ] {
            let p: f64 = row[value].parse().unwrap();
            let (lo, hi) = closed_form_wilson(p, samples);
            let (l, h): (f64, f64) = (
                row[col(low)].parse().unwrap(),
                row[col(high)].parse().unwrap(),
            );
            assert!(
                (l - lo).abs() <= 1e-9 && (h - hi).abs() <= 1e-9,
                "{row:?}: [{l}, {h}] vs [{lo}, {hi}]"
            );
            assert!(l <= p && p <= h, "{row:?}");
        }
    }
    assert_eq!(seen, 3, "three constraints, three reliability rows");
    assert!(
        md.contains("95 % Wilson score confidence interval"),
        "report.md states the level"
    );
    assert!(
        stdout.contains("MC reliability [95 % Wilson]"),
        "stdout: {stdout}"
    );
}

#[test]
fn the_shipped_robust_optimum_meets_its_stated_reliability_identically_on_one_and_two_threads() {
    let one = shipped_robust_csv(1);
    assert_eq!(
        one,
        shipped_robust_csv(2),
        "robust.csv differs between 1 and 2 threads"
    );
    let cell = |name: &str, stat: &str| -> f64 {
        one.lines()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .find(|c| c[0] == name && c[1] == stat)
            .unwrap_or_else(|| panic!("no row {name},{stat}"))[3]
            .parse()
            .unwrap()
    };
    for c in [
        "engine_travel.engine_mount_front",
        "engine_travel.engine_mount_rear",
        "engine_isolation",
    ] {
        let (achieved, stated) = (cell(c, "mc_reliability"), cell(c, "stated_reliability"));
        assert!(
            achieved >= stated,
            "{c}: Monte Carlo reliability {achieved} < stated {stated}"
        );
        // Inside the box the robust constraint holds: its worst case is feasible.
        assert!(cell(c, "worst_case") <= 1e-9, "{c}");
    }
    // The nominal optimum sits on the travel limits, so scatter breaks them about half the time:
    // the robust design is what buys the reliability.
    let nominal: f64 = one
        .lines()
        .find(|l| l.starts_with("engine_travel.engine_mount_front,mc_reliability"))
        .and_then(|l| l.split(',').nth(2))
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert!(nominal < 0.9, "nominal optimum's reliability {nominal}");
    // The robust optimum's optimality (issue 11 item 2): added columns, a positive multiplier
    // on the binding front travel limit, none on the slack ones, the bound flags, the KKT row.
    assert!(one.starts_with(
        "name,statistic,nominal_optimum,robust_optimum,unit,at_bound,multiplier,multiplier_unit,"
    ));
    let columns = |name: &str, stat: &str| -> Vec<String> {
        one.lines()
            .map(|l| l.split(',').map(String::from).collect::<Vec<_>>())
            .find(|c| c[0] == name && c[1] == stat)
            .unwrap_or_else(|| panic!("no row {name},{stat}"))
    };
    let multiplier = |name: &str| -> f64 { columns(name, "worst_case")[6].parse().unwrap() };
    let front = "engine_travel.engine_mount_front";
    assert!(
        cell(front, "worst_case").abs() <= 1e-6,
        "the front travel binds"
    );
    assert!(
        multiplier(front) > 0.0,
        "{:?}",
        columns(front, "worst_case")
    );
    assert_eq!(columns(front, "worst_case")[7], "(in/s²)/lbf per in");
    for slack in ["engine_travel.engine_mount_rear", "engine_isolation"] {
        assert!(cell(slack, "worst_case") < -1e-3, "{slack} is slack");
        assert!(
            multiplier(slack).abs() < 1e-9,
            "{slack}: {}",
            multiplier(slack)
        );
    }
    // Robust value in the limit's units: the front travel sits on its 0.03 in.
    assert!((cell(front, "robust_value") - 0.03).abs() < 1e-9);
    let damping = columns("suspension_damping_factor", "value");
    assert_eq!(damping[5], "lower", "{damping:?}");
    assert!(cell("optimality", "kkt_residual").is_finite());
    assert_eq!(columns("optimality", "converged")[3], "1");
}

/// The crate's Wilson interval against its closed forms: at p̂ = 1 the interval is
/// [n/(n + z²), 1]; 81 of 263 at 95 % is 0.2553 to 0.3662 (the worked example of Newcombe,
/// Stat. Med. 17, 1998, 857–872, Wilson score method); no draws, no interval.
#[test]
fn the_wilson_interval_matches_its_closed_form() {
    use shake::optimise::robust::wilson::wilson_interval;
    let z = 1.959_963_984_540_054_f64;
    let n = 10_000;
    let all = wilson_interval(1.0, n, 0.95).unwrap();
    assert!(
        (all.low - n as f64 / (n as f64 + z * z)).abs() < 1e-8,
        "{all:?}"
    );
    assert!((all.high - 1.0).abs() < 1e-12, "{all:?}");
    let i = wilson_interval(81.0 / 263.0, 263, 0.95).unwrap();
    assert!(
        (i.low - 0.2553).abs() < 5e-5 && (i.high - 0.3662).abs() < 5e-5,
        "{i:?}"
    );
    let (lo, hi) = closed_form_wilson(0.97, 10_000.0);
    let j = wilson_interval(0.97, 10_000, 0.95).unwrap();
    assert!(
        (j.low - lo).abs() < 1e-8 && (j.high - hi).abs() < 1e-8,
        "{j:?}"
    );
    assert_eq!(wilson_interval(0.5, 0, 0.95), None);
    assert_eq!(wilson_interval(f64::NAN, 10, 0.95), None);
}
