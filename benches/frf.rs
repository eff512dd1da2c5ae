//! Six-DOF FRF of the Hillman Minx study (fig. 3.1, Table 3.1), "full" damping case.
//!
//! * `frf/outputs_into_1thread`: a plain loop of `FrfEngine::outputs_into` over N = 10 000
//!   linearly spaced points 0.5–100 Hz on the calling thread (throughput in points/s).
//! * `frf/sweep_all_threads`: `FrfEngine::sweep` over the same points on rayon's global pool.
//! * `frf/sweep_1thread_pool`: the same sweep inside a 1-thread rayon pool.
//! * `frf/sweep_into_all_threads`, `frf/sweep_into_1thread_pool`: `FrfEngine::sweep_into`
//!   (caller-owned flat buffer) on the global pool and in a 1-thread pool: the lockstep path
//!   without the `Vec<Vec<_>>` of `sweep`.
//! * `kernel/solve_complex_6x6`: `linalg::solve_complex_in_place` on a fixed 6×6 complex
//!   matrix (Z at 10 Hz), including the 36 + 6 element copy that restores the inputs;
//!   `kernel/copy_only_6x6` times that copy alone.
//! * `kernel/lockstep_6x6`: `linalg::LockstepKernel6`, 16 systems (Z at 10.0–11.5 Hz) loaded
//!   from lane layout and solved in SIMD lockstep; throughput in systems/s.
//! * `peak/fma_zmm`: independent AVX-512 fused multiply-adds, to measure the machine's
//!   floating-point bound in the same run (throughput in flops/s).
//!
//! `benches/compare_frf.sh` runs this and the numpy version side by side.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use nalgebra::Complex;

use shake::analysis::frf::FrfEngine;
use shake::linalg::{solve_complex_in_place, LockstepKernel6};
use shake::study::Study;

const POINTS: usize = 10_000;
const F_LO: f64 = 0.5;
const F_HI: f64 = 100.0;
const KERNEL_HZ: f64 = 10.0;

fn study() -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml");
    Study::load(&path).expect("load the Hillman Minx study")
}

fn frequencies() -> Vec<f64> {
    (0..POINTS)
        .map(|i| F_LO + (F_HI - F_LO) * i as f64 / (POINTS - 1) as f64)
        .collect()
}

fn engine(study: &Study) -> FrfEngine {
    let model = study.model();
    let load = model.unit_load_vector(&study.network, study.load.at);
    let case = study
        .cases
        .iter()
        .find(|c| c.name == "full")
        .unwrap_or(&study.cases[1]);
    FrfEngine::new(&model, &study.network, case, &load, &study.outputs)
}

/// Z = K − ω²M + i(ωC + H) at `f_hz`, row-major, and the unit load, as the engine builds them.
fn dynamic_stiffness(study: &Study, f_hz: f64) -> (Vec<Complex<f64>>, Vec<Complex<f64>>) {
    let model = study.model();
    let load = model.unit_load_vector(&study.network, study.load.at);
    let case = &study.cases[1];
    let c = model.case_damping(case);
    let c = c.at(f_hz);
    let n = model.size();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let mut a = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            a.push(Complex::new(
                model.stiffness[(i, j)] - w * w * model.mass[(i, j)],
                w * c[(i, j)] + model.hysteretic[(i, j)],
            ));
        }
    }
    let b = load.iter().map(|&v| Complex::new(v, 0.0)).collect();
    (a, b)
}

fn bench_frf(c: &mut Criterion) {
    let study = study();
    let engine = engine(&study);
    let freqs = frequencies();
    let pool1 = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("1-thread rayon pool");

    // The three paths must agree to the bit before timing them.
    let reference = engine.sweep(&freqs).expect("sweep");
    let single = pool1.install(|| engine.sweep(&freqs)).expect("sweep");
    assert!(reference == single, "sweep differs between thread counts");
    {
        let mut ws = engine.workspace();
        let mut out = vec![Complex::new(0.0, 0.0); engine.output_count()];
        for (f, r) in freqs.iter().zip(&reference) {
            engine
                .outputs_into(*f, &mut ws, &mut out)
                .expect("outputs_into");
            assert!(&out == r, "outputs_into differs from sweep at {f} Hz");
        }
    }

    let mut g = c.benchmark_group("frf");
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function("outputs_into_1thread", |b| {
        let mut ws = engine.workspace();
        let mut out = vec![Complex::new(0.0, 0.0); engine.output_count()];
        b.iter(|| {
            let mut acc = Complex::new(0.0, 0.0);
            for &f in black_box(&freqs) {
                engine
                    .outputs_into(f, &mut ws, &mut out)
                    .expect("outputs_into");
                acc += out[0];
            }
            black_box(acc)
        })
    });
    g.bench_function("sweep_all_threads", |b| {
        b.iter(|| black_box(engine.sweep(black_box(&freqs)).expect("sweep")))
    });
    g.bench_function("sweep_1thread_pool", |b| {
        b.iter(|| pool1.install(|| black_box(engine.sweep(black_box(&freqs)).expect("sweep"))))
    });
    g.bench_function("sweep_into_all_threads", |b| {
        let mut out = vec![Complex::new(0.0, 0.0); POINTS * engine.output_count()];
        b.iter(|| {
            engine
                .sweep_into(black_box(&freqs), &mut out)
                .expect("sweep_into");
            black_box(out[0])
        })
    });
    g.bench_function("sweep_into_1thread_pool", |b| {
        let mut out = vec![Complex::new(0.0, 0.0); POINTS * engine.output_count()];
        b.iter(|| {
            pool1.install(|| {
                engine
                    .sweep_into(black_box(&freqs), &mut out)
                    .expect("sweep_into")
            });
            black_box(out[0])
        })
    });
    g.finish();

    let (a0, b0) = dynamic_stiffness(&study, KERNEL_HZ);
    let n = b0.len();
    {
        let (mut a, mut x) = (a0.clone(), b0.clone());
        assert!(solve_complex_in_place(n, &mut a, &mut x));
    }
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(1));
    g.bench_function("solve_complex_6x6", |bch| {
        let (mut a, mut x) = (a0.clone(), b0.clone());
        bch.iter(|| {
            a.copy_from_slice(black_box(&a0));
            x.copy_from_slice(black_box(&b0));
            let ok = solve_complex_in_place(n, &mut a, &mut x);
            black_box((ok, x[0]))
        })
    });
    g.bench_function("copy_only_6x6", |bch| {
        let (mut a, mut x) = (a0.clone(), b0.clone());
        bch.iter(|| {
            a.copy_from_slice(black_box(&a0));
            x.copy_from_slice(black_box(&b0));
            black_box((&mut a, &mut x));
        })
    });
    {
        let systems: Vec<_> = (0..16)
            .map(|l| dynamic_stiffness(&study, KERNEL_HZ + 0.1 * l as f64))
            .collect();
        let a: Vec<_> = systems.iter().map(|s| s.0.clone()).collect();
        let b: Vec<_> = systems.iter().map(|s| s.1.clone()).collect();
        let kernel = LockstepKernel6::new(&a, &b);
        // The lanes solve what the one-point solve does.
        let mut expect = Complex::new(0.0, 0.0);
        for (mut a, mut b) in systems {
            assert!(solve_complex_in_place(6, &mut a, &mut b));
            expect += b[0];
        }
        assert_eq!(kernel.solve(), Some(expect), "lockstep kernel differs");
        g.throughput(Throughput::Elements(kernel.width() as u64));
        g.bench_function("lockstep_6x6", |bch| {
            bch.iter(|| black_box(black_box(&kernel).solve()))
        });
        g.throughput(Throughput::Elements(1));
    }
    // Same solve through iter_batched, as a cross-check that the copy does not dominate.
    g.bench_function("solve_complex_6x6_batched", |bch| {
        bch.iter_batched_ref(
            || (a0.clone(), b0.clone()),
            |(a, x)| black_box(solve_complex_in_place(n, a, x)),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

/// Chains of independent AVX-512 fused multiply-adds: 16 accumulators (more than the
/// FMA latency × ports in flight), `reps` rounds; 16 · 8 · 2 · reps flops.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn fma_chains(seed: f64, reps: usize) -> f64 {
    use std::arch::x86_64::*;
    let x = _mm512_set1_pd(1.0 + 1e-12);
    let y = _mm512_set1_pd(-1e-12);
    let mut acc = [_mm512_set1_pd(seed); 16];
    for _ in 0..reps {
        for a in acc.iter_mut() {
            *a = _mm512_fmadd_pd(*a, x, y);
        }
    }
    acc.iter().map(|&a| _mm512_reduce_add_pd(a)).sum()
}

fn bench_peak(c: &mut Criterion) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        const REPS: usize = 10_000;
        let mut g = c.benchmark_group("peak");
        g.throughput(Throughput::Elements((16 * 8 * 2 * REPS) as u64));
        g.bench_function("fma_zmm", |b| {
            // SAFETY: the CPU has AVX-512F.
            b.iter(|| black_box(unsafe { fma_chains(black_box(1.0), REPS) }))
        });
        g.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_frf, bench_peak
}
criterion_main!(benches);
