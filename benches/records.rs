//! Data-file commands on a ten-minute record at 1 kHz (600 000 rows; issue 12, class 3: they
//! were quadratic in rows — 10k rows 1.7 s, 30k 17 s — because the CSV reader counted the
//! file's lines once per row).
//!
//! * `records/comfort_600k`: `commands::comfort` end to end on a 600 000-row CSV (read, fixed
//!   step check, unit conversion, ISO 2631-1 W_k weighting by one 600 000-point FFT pair, the
//!   measures); the file is written once, outside the timing.
//! * `records/weighting_600k`: `time_history_metrics` alone on the same samples.
//! * `records/linearise_600k`: `commands::linearise::run` on a 600 000-row damper
//!   characteristic (read, checks, Simpson areas, harmonic-free thesis-area rate).
//!
//! Figures are in the README ("Speed").

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use shake::analysis::comfort::{time_history_metrics, AccelerationUnit, Weighting};
use shake::commands::linearise::{run as linearise, LineariseOptions};
use shake::commands::{comfort, ComfortOptions};

const ROWS: usize = 600_000;
const RATE_HZ: f64 = 1000.0;

/// A seat acceleration: three sines (1.2, 4.5, 11 Hz) and a deterministic pseudo-random part.
fn samples() -> Vec<f64> {
    let mut state: u64 = 0x2631;
    (0..ROWS)
        .map(|i| {
            let t = i as f64 / RATE_HZ;
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let w = 2.0 * std::f64::consts::PI;
            0.4 * (w * 1.2 * t).sin()
                + 0.3 * (w * 4.5 * t).sin()
                + 0.1 * (w * 11.0 * t).sin()
                + 0.2 * noise
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shake_bench_records_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    dir.join(name)
}

fn ride_file(a: &[f64]) -> PathBuf {
    let path = scratch("ride.csv");
    let mut text = String::with_capacity(ROWS * 24);
    text.push_str("time,seat_z\n");
    for (i, v) in a.iter().enumerate() {
        text.push_str(&format!("{},{v}\n", i as f64 / RATE_HZ));
    }
    std::fs::write(&path, text).expect("write the ride");
    path
}

fn damper_file() -> PathBuf {
    let path = scratch("damper.csv");
    let mut text = String::with_capacity(ROWS * 40);
    text.push_str("velocity,extension_force,compression_force\n");
    for i in 0..ROWS {
        let v = i as f64 * 1e-4;
        text.push_str(&format!("{v},{},{}\n", 12.0 * v.powf(1.5), 5.0 * v));
    }
    std::fs::write(&path, text).expect("write the damper");
    path
}

fn bench(c: &mut Criterion) {
    let a = samples();
    let ride = ride_file(&a);
    let damper = damper_file();
    let options = ComfortOptions {
        column: "seat_z".into(),
        time_column: None,
        weighting: Weighting::Wk,
        units: Some(AccelerationUnit::MetrePerSecondSquared),
    };
    let mut g = c.benchmark_group("records");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("comfort_600k", |b| {
        b.iter(|| comfort(black_box(&ride), &options).expect("comfort"))
    });
    g.bench_function("weighting_600k", |b| {
        b.iter(|| time_history_metrics(black_box(&a), 1.0 / RATE_HZ, Weighting::Wk).expect("a_w"))
    });
    let lin = LineariseOptions::default();
    g.bench_function("linearise_600k", |b| {
        b.iter(|| linearise(black_box(&damper), &lin).expect("linearise"))
    });
    g.finish();
    if let Some(dir) = ride.parent() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
