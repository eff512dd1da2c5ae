//! Time-domain run and identification on the Hillman Minx study (fig. 3.1, Table 3.1).
//!
//! * `transient/drop_5s`: `simulate` of the shipped drop test (§4.1.2.1: 5 s at 320 samples/s,
//!   Dormand–Prince 5(4) at rtol 1e-8), six DOF, linear laws.
//! * `transient/road_10s_quarter_car`: the shipped quarter-car road study (ISO 8608 class C at
//!   25 mph, 400 sinusoids, strut curve, friction, lift-off), 10 s.
//! * `identify/fft` and `identify/staircase`: the drop record's six responses over 0–25 Hz
//!   (FFT of the 4× zero-padded record against DAMP17's sum at the same 640 frequencies).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use shake::analysis::identify::{identify, Channels, Settings};
use shake::analysis::spectra::Method;
use shake::analysis::transient::TransientRecord;
use shake::study::Study;

fn load(name: &str) -> Study {
    Study::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies")
            .join(name),
    )
    .unwrap()
}

fn run(study: &Study) -> TransientRecord {
    let sim = study.simulation.clone().unwrap();
    study.simulate(&sim).unwrap()
}

fn benches(c: &mut Criterion) {
    let six = load("hillman_minx_1968.toml");
    let road = load("quarter_car_road.toml");
    let mut g = c.benchmark_group("transient");
    g.measurement_time(Duration::from_secs(5)).sample_size(10);
    g.bench_function("drop_5s", |b| b.iter(|| black_box(run(&six))));
    g.bench_function("road_10s_quarter_car", |b| b.iter(|| black_box(run(&road))));
    g.finish();
    let rec = run(&six);
    let ch = [Channels {
        name: "drop".into(),
        dt: rec.time[1] - rec.time[0],
        force: rec.force.clone(),
        responses: rec.outputs.clone(),
    }];
    let mut g = c.benchmark_group("identify");
    g.measurement_time(Duration::from_secs(5)).sample_size(10);
    for (name, method) in [("fft", Method::Fft), ("staircase", Method::Staircase)] {
        let s = Settings {
            method,
            band: (0.0, 25.0),
            ..Settings::default()
        };
        g.bench_function(name, |b| b.iter(|| black_box(identify(&ch, &s).unwrap())));
    }
    g.finish();
}

criterion_group!(transient, benches);
criterion_main!(transient);
