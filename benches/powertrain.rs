//! The six-DOF powertrain (issue 13) on this machine:
//!
//! * `powertrain/modes_ked`: assemble, modes and KED of the shipped three-mount study
//!   (`studies/hillman_minx_1968_powertrain.toml`) — one design evaluation of the layout problem.
//! * `powertrain/linearise_21`: analytic gradients of objective and constraints for the
//!   benchmark's 21 variables (`benches/powertrain_four_mounts.toml`).
//! * `powertrain/optimise_21_vars_16_starts`: the speed problem — 12 mount rates and 9
//!   position coordinates, KED and frequency constraints, 16 SLP starts (rayon) — to optimum.
//!
//! `benches/powertrain_scipy.py` solves the same problem with numpy `eigh` + scipy SLSQP.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use shake::commands::powertrain::LAYOUT_SLP;
use shake::optimise::kkt::kkt;
use shake::optimise::powertrain::optimise_layout;
use shake::optimise::SmoothProblem;
use shake::study::powertrain::PowertrainStudy;

fn load(path: &str) -> PowertrainStudy {
    PowertrainStudy::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn benches(c: &mut Criterion) {
    let shipped = load("studies/hillman_minx_1968_powertrain.toml");
    let bench = load("benches/powertrain_four_mounts.toml");
    let layout = bench.layout.as_ref().expect("the benchmark has a [layout]");
    let p = &layout.problem;
    let u0 = p.as_built();
    let mut g = c.benchmark_group("powertrain");
    g.measurement_time(Duration::from_secs(5));
    let shipped_problem = &shipped.layout.as_ref().expect("shipped [layout]").problem;
    let su = shipped_problem.as_built();
    g.bench_function("modes_ked", |b| {
        b.iter(|| black_box(shipped_problem.evaluate_unit(black_box(&su)).unwrap()))
    });
    let d = p.evaluate_unit(&u0).unwrap();
    g.bench_function("linearise_21", |b| {
        b.iter(|| black_box(p.linearise(black_box(&d)).unwrap()))
    });
    g.bench_function("kkt_21", |b| {
        b.iter(|| black_box(kkt(p, black_box(&d)).unwrap()))
    });
    g.sample_size(10);
    g.bench_function("optimise_21_vars_16_starts", |b| {
        b.iter(|| black_box(optimise_layout(p, layout.starts, &LAYOUT_SLP).unwrap()))
    });
    g.finish();
    let out = optimise_layout(p, layout.starts, &LAYOUT_SLP).unwrap();
    println!(
        "rust optimum: least roll KED {:.6} (as built {:.6}), feasible {}",
        -p.objective(&out.best),
        -p.objective(&out.as_built),
        p.feasible(&out.best)
    );
    for (k, (f, v, why, n)) in out.starts.iter().enumerate() {
        println!(
            "start {k:2}: least KED {:.6}, violation {v:.1e}, {n} evaluations, {why}",
            -f
        );
    }
    if std::env::var("SHAKE_TRACE").is_ok() {
        let st = shake::optimise::powertrain::starts(p, layout.starts);
        for k in [8usize, 10, 12] {
            let d0 = p.evaluate_unit(&st[k]).unwrap();
            let o = shake::optimise::Solver::minimise(
                &LAYOUT_SLP,
                p,
                &d0,
                &mut shake::optimise::NoProgress,
            )
            .unwrap();
            for h in &o.history {
                println!(
                    "trace start {k}: it {} f {:.9} viol {:.2e} delta {:.2e}",
                    h.0, h.1, h.2, h.3
                );
            }
        }
    }
    // CPU time per call of the pieces of one SLP iteration (load-independent, unlike wall).
    let d = p.evaluate_unit(&u0).unwrap();
    let reps = 400;
    let per = |f: &dyn Fn()| {
        let c = cpu_seconds();
        for _ in 0..reps {
            f();
        }
        (cpu_seconds() - c) / reps as f64 * 1e6
    };
    let ev = per(&|| {
        black_box(p.evaluate_unit(black_box(&u0)).unwrap());
    });
    let lin = per(&|| {
        black_box(p.linearise(black_box(&d)).unwrap());
    });
    let kk = per(&|| {
        black_box(kkt(p, black_box(&d)).unwrap());
    });
    println!("CPU per call: evaluate {ev:.1} µs, linearise {lin:.1} µs, linearise + multiplier LP {kk:.1} µs");
    // Best of five whole runs on one thread and on two (wall and this process's CPU time),
    // for benches/compare_powertrain.sh to set beside scipy's best of its runs.
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a rayon pool");
        let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..5 {
            let (t, c) = (std::time::Instant::now(), cpu_seconds());
            pool.install(|| black_box(optimise_layout(p, layout.starts, &LAYOUT_SLP).unwrap()));
            wall = wall.min(t.elapsed().as_secs_f64());
            cpu = cpu.min(cpu_seconds() - c);
        }
        println!("rust {threads} thread(s): best of 5 {wall:.4} s wall, {cpu:.3} s CPU");
    }
}

/// User + system CPU time of this process, s (Linux /proc; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat
        .rsplit_once(')')
        .map_or(Vec::new(), |(_, r)| r.split_whitespace().collect());
    let tick = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // utime and stime are fields 14 and 15 of stat(5), 11 and 12 after the command name.
    (tick(11) + tick(12)) / 100.0
}

criterion_group!(powertrain, benches);
criterion_main!(powertrain);
