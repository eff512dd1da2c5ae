//! The optimiser on the shipped studies.
//!
//! * `evaluations/evaluate_six_dof`: one objective + constraints evaluation of the main job
//!   (`studies/hillman_minx_1968.toml`: peak |z2''/P3| over 10–20 Hz, engine travel across
//!   both mounts over 0.5–30 Hz, engine isolation) at the study's start point — throughput in
//!   evaluations/s.
//! * `evaluations/gradients_six_dof`: the adjoint gradients of everything the SLP linearises at
//!   that point (one SLP iteration is one evaluation plus this).
//! * `optimise/slp_absorber_a4`: one minimax SLP run of the A.4 shake absorber
//!   (`studies/shake_absorber_a4.toml`: mount stiffness and damping, peak |z7/z7,static|
//!   over 1–40 Hz) from its start point to convergence.
//! * `optimise/slp_six_dof`: the main job's SLP run alone (time to optimum).
//! * `optimise/main_job_six_dof`: `shake::commands::mounts` end to end — as-built evaluation,
//!   SLP, Nelder–Mead cross-check, 25 × 25 carpet, 5⁴ Pareto sample, the `[robust]` worst
//!   case and its two 10 000-sample Monte Carlo checks, report — in memory.
//! * `robust/worst_case_4`: the study's robust optimisation alone — worst case over its 4
//!   scattered parameters: the corners-only multi-start SLP from the main job's 16 starts,
//!   then the polish on the full worst case (16 corners + inner search per design) from its
//!   distinct end points (`optimise::robust::search`); no Monte Carlo.
//! * `robust/monte_carlo_10000`: one 10 000-sample Monte Carlo check at the start point.
//! * `optimise/main_job_shake`: `mounts` end to end on the README's main study
//!   (`studies/hillman_minx_1968_shake.toml`: six variables, three load cases — tyre force,
//!   the engine's second order, the road — relative limits resolved at load, 16 starts, the
//!   verdict's relaxed re-solves, its exact front and carpets).
//!
//! `benches/compare_optimise.sh` runs this, the binary and the scipy version side by side.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::sensitivity::gradients;
use shake::optimise::{run, NoProgress};
use shake::study::Study;

fn study(name: &str) -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    Study::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn benches(c: &mut Criterion) {
    let six_dof = study("hillman_minx_1968.toml");
    let absorber = study("shake_absorber_a4.toml");
    let main = six_dof.optimisation.as_ref().expect("the main job");
    let a4 = absorber
        .optimisation
        .as_ref()
        .expect("the A.4 optimisation");
    let ev = Evaluator::new(DesignSpace::new(six_dof.baseline(), main));
    let ev_a4 = Evaluator::new(DesignSpace::new(absorber.baseline(), a4));
    let x0 = ev.space.start();
    let e0 = ev.evaluate(&x0).expect("the start point evaluates");

    let mut g = c.benchmark_group("evaluations");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(1));
    g.bench_function("evaluate_six_dof", |b| {
        b.iter(|| ev.evaluate(black_box(&x0)).expect("evaluates"))
    });
    g.bench_function("gradients_six_dof", |b| {
        b.iter(|| gradients(&ev, black_box(&e0)).expect("gradients"))
    });
    g.finish();

    let mut g = c.benchmark_group("optimise");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("slp_absorber_a4", |b| {
        b.iter(|| run(&ev_a4, a4.method.algorithm, &mut NoProgress).expect("SLP runs"))
    });
    g.bench_function("slp_six_dof", |b| {
        b.iter(|| run(&ev, main.method.algorithm, &mut NoProgress).expect("SLP runs"))
    });
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("main_job_six_dof", |b| {
        b.iter(|| shake::commands::mounts(black_box(&six_dof)).expect("the main job runs"))
    });
    let shake_study = study("hillman_minx_1968_shake.toml");
    g.measurement_time(Duration::from_secs(20));
    g.bench_function("main_job_shake", |b| {
        b.iter(|| shake::commands::mounts(black_box(&shake_study)).expect("the main job runs"))
    });
    g.finish();
}

/// The six-DOF study's `[robust]` worst case alone, and one Monte Carlo check.
fn robust_benches(c: &mut Criterion) {
    use shake::optimise::multistart::{latin_hypercube, StartKind};
    use shake::optimise::robust::frf::UncertainFrf;
    use shake::optimise::robust::search::robust_optimum;
    use shake::optimise::robust::{monte_carlo, Robust, MONTE_CARLO_SAMPLES};
    use shake::optimise::sqp::Slp;

    let six_dof = study("hillman_minx_1968.toml");
    let main = six_dof.optimisation.as_ref().expect("the main job");
    let settings = main.robust.as_ref().expect("the study's [robust]");
    let ev = Evaluator::new(DesignSpace::new(six_dof.baseline(), main));
    let uncertain = UncertainFrf {
        space: ev.space.clone(),
        targets: settings
            .parameters
            .iter()
            .map(|p| p.target.clone())
            .collect(),
    };
    let clamp = |u: Vec<f64>| u.into_iter().map(|v| v.clamp(0.0, 1.0)).collect::<Vec<_>>();
    let mut starts = vec![
        (StartKind::Study, clamp(ev.space.to_unit(&ev.space.start()))),
        (
            StartKind::AsBuilt,
            clamp(ev.space.to_unit(&ev.space.as_built())),
        ),
    ];
    let filling = latin_hypercube(
        ev.space.dimension(),
        main.method.starts - 2,
        main.method.seed,
    );
    starts.extend(
        filling
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(i), u)),
    );
    let slp = Slp {
        tolerance: main.method.tolerance,
        max_iterations: main.method.max_iterations,
    };
    let u0 = clamp(ev.space.to_unit(&ev.space.start()));

    let mut g = c.benchmark_group("robust");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    g.bench_function("worst_case_4", |b| {
        b.iter(|| {
            let robust = Robust::new(
                &uncertain,
                settings.uncertain(),
                settings.formulation.clone(),
            )
            .expect("the worst case builds");
            robust_optimum(&robust, &slp, black_box(starts.clone())).expect("the robust SLP runs")
        })
    });
    g.bench_function("monte_carlo_10000", |b| {
        b.iter(|| {
            monte_carlo(
                &uncertain,
                black_box(&u0),
                &settings.uncertain(),
                MONTE_CARLO_SAMPLES,
                2,
            )
            .expect("the check runs")
        })
    });
    g.finish();
}

criterion_group!(optimise, benches, robust_benches);
criterion_main!(optimise);
