//! Bit-identity of the frequency-response engine's sweep paths on every shipped study: the
//! engine ([`crate::analysis::frf`]) knows no study files, so these checks live a layer up,
//! where the studies load.

use nalgebra::Complex;

use crate::analysis::frf::FrfEngine;
use crate::study::Study;

fn studies() -> Vec<Study> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("studies/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        // Linearisation plans (damper_linearisation_a2_1.toml) live here too; they are
        // not studies. Powertrain studies (`[powertrain]`) have no pitch-plane network.
        .filter(|p| {
            std::fs::read_to_string(p).is_ok_and(|t| {
                t.lines().any(|l| l.trim() == "[study]")
                    && !t.lines().any(|l| l.trim() == "[powertrain]")
            })
        })
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| Study::load(p).expect("study loads"))
        .collect()
}

/// The lockstep sweep and the one-point path give the same bits at every point, on every
/// study and case, across a damping-rate switch and a ragged last group.
#[test]
fn sweep_matches_outputs_into_bit_for_bit() {
    let mut freqs: Vec<f64> = (0..1003).map(|i| 0.1 + 0.1 * i as f64).collect();
    freqs.extend([3.0, 2.999_999_999, 0.0, 1e-3]);
    for study in studies() {
        let model = study.model();
        let load = model.unit_load_vector(&study.network, study.load.at);
        for case in &study.cases {
            let e = FrfEngine::new(&model, &study.network, case, &load, &study.outputs);
            let all = e.sweep(&freqs).expect("sweep");
            let mut ws = e.workspace();
            let mut out = vec![Complex::new(0.0, 0.0); e.output_count()];
            for (f, got) in freqs.iter().zip(&all) {
                e.outputs_into(*f, &mut ws, &mut out).expect("point");
                for (a, b) in got.iter().zip(&out) {
                    assert_eq!(a.re.to_bits(), b.re.to_bits(), "{} {f} Hz", study.name);
                    assert_eq!(a.im.to_bits(), b.im.to_bits(), "{} {f} Hz", study.name);
                }
            }
        }
    }
}

/// Every SIMD path this CPU can run — not only the widest, which `sweep` picks — gives
/// the one-point path's bits, with a ragged last group and a damping-rate switch.
#[test]
fn every_lane_width_matches_the_one_point_path() {
    let mut freqs: Vec<f64> = (0..203).map(|i| 0.05 + 0.137 * i as f64).collect();
    freqs.extend([3.0, 2.999_999_999, 0.0, 1e-3, 2.5]);
    for study in studies() {
        let model = study.model();
        let load = model.unit_load_vector(&study.network, study.load.at);
        for case in &study.cases {
            let e = FrfEngine::new(&model, &study.network, case, &load, &study.outputs);
            let no = e.output_count();
            let mut reference = vec![Complex::new(0.0, 0.0); freqs.len() * no];
            let mut ws = e.workspace();
            for (f, out) in freqs.iter().zip(reference.chunks_exact_mut(no)) {
                e.outputs_into(*f, &mut ws, out).expect("point");
            }
            let same = |got: &[Complex<f64>], width: &str| {
                for (k, (a, b)) in got.iter().zip(&reference).enumerate() {
                    let at = format!("{} {width} at {} Hz", study.name, freqs[k / no]);
                    assert_eq!(a.re.to_bits(), b.re.to_bits(), "{at}");
                    assert_eq!(a.im.to_bits(), b.im.to_bits(), "{at}");
                }
            };
            let mut got = vec![Complex::new(0.0, 0.0); freqs.len() * no];
            assert!(e.sweep_points(&freqs, &mut got).is_ok());
            same(&got, "1 lane");
            #[cfg(target_arch = "x86_64")]
            {
                use std::arch::is_x86_feature_detected as has;
                if has!("avx2") && has!("fma") {
                    // SAFETY: the CPU has AVX2 and FMA.
                    assert!(unsafe { e.sweep_chunk_avx2(&freqs, &mut got) }.is_ok());
                    same(&got, "2 × AVX2");
                }
                if has!("avx512f") && has!("fma") {
                    // SAFETY: the CPU has AVX-512F and FMA.
                    assert!(unsafe { e.sweep_chunk_avx512(&freqs, &mut got) }.is_ok());
                    same(&got, "2 × AVX-512");
                }
            }
        }
    }
}
