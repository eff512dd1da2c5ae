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

/// Every study's engine under all its load cases at once (the general path the optimiser's
/// measures use), each case once as written and once with every damper on end bushes given
/// a rate (so the Maxwell terms are live where the study has such dampers).
fn general_engines(study: &Study) -> Vec<FrfEngine> {
    use crate::analysis::frf::LoadShape;
    let model = study.model();
    let shapes: Vec<LoadShape> = study
        .load_cases
        .iter()
        .map(|c| LoadShape::of(&model, &study.network, c))
        .collect();
    let mut engines = Vec::new();
    for case in &study.cases {
        let mut damped = case.clone();
        for r in &mut damped.rates {
            if r.series_stiffness.is_some() && r.rate == 0.0 {
                r.rate = 17.5;
            }
        }
        for c in [case, &damped] {
            engines.push(FrfEngine::with_loads(
                &model,
                &study.network,
                c,
                &shapes,
                &study.outputs,
            ));
        }
    }
    engines
}

fn same_bits(a: Complex<f64>, b: Complex<f64>, at: &str) {
    assert_eq!(a.re.to_bits(), b.re.to_bits(), "{at}");
    assert_eq!(a.im.to_bits(), b.im.to_bits(), "{at}");
}

/// The general path's SIMD sweep of a few outputs (`sweep_outputs_into`, what the peak
/// scans call) gives the one-point path's bits, on every study under all its load cases,
/// with and without live series dampers, across a rate switch and a ragged last group.
#[test]
fn general_sweeps_match_the_one_point_path() {
    let mut freqs: Vec<f64> = (0..91).map(|i| 0.05 + 0.331 * i as f64).collect();
    freqs.extend([3.0, 2.999_999_999, 1e-3, 2.5]);
    let mut simd_sweeps = 0;
    for study in studies() {
        for e in general_engines(&study) {
            let no = e.output_count();
            // All outputs, then a few spread over the loads (as a scan asks).
            let few: Vec<usize> = (0..no).step_by(3).collect();
            for indices in [(0..no).collect::<Vec<_>>(), few] {
                let m = indices.len();
                let check = |got: &[Complex<f64>], width: &str| {
                    let mut ws = e.workspace();
                    for (p, &f) in freqs.iter().enumerate() {
                        for (k, &i) in indices.iter().enumerate() {
                            let want = e.output(f, i, &mut ws).expect("point");
                            let at = format!("{} {width} {f} Hz #{i}", study.name);
                            same_bits(got[p * m + k], want, &at);
                        }
                    }
                };
                let mut got = vec![Complex::new(0.0, 0.0); freqs.len() * m];
                e.sweep_outputs_into(&freqs, &indices, &mut got)
                    .expect("sweep");
                check(&got, "widest");
                #[cfg(target_arch = "x86_64")]
                {
                    use std::arch::is_x86_feature_detected as has;
                    if has!("avx2") && has!("fma") {
                        // SAFETY: the CPU has AVX2 and FMA.
                        let r = unsafe { e.general_sweep_avx2(&freqs, &indices, &mut got) };
                        if let Some(r) = r {
                            r.expect("sweep");
                            check(&got, "2 × AVX2");
                            simd_sweeps += 1;
                        }
                    }
                    if has!("avx512f") && has!("fma") {
                        // SAFETY: the CPU has AVX-512F and FMA.
                        let r = unsafe { e.general_sweep_avx512(&freqs, &indices, &mut got) };
                        if let Some(r) = r {
                            r.expect("sweep");
                            check(&got, "2 × AVX-512");
                            simd_sweeps += 1;
                        }
                    }
                }
            }
        }
    }
    // Every study here has at most 8 DOFs: on an x86 CPU with AVX2 the lanes did run.
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        assert!(simd_sweeps > 0);
    }
    let _ = simd_sweeps;
}

/// `outputs_at` — each lane its own frequency and output, what the peak refinement's
/// side-by-side golden-section searches call — gives [`FrfEngine::output`]'s bits for every
/// pair, on the lockstep engines and the general ones, for 1 to 19 pairs (every lane width).
#[test]
fn outputs_at_match_output_at_each_pair() {
    for study in studies() {
        let model = study.model();
        let load = model.unit_load_vector(&study.network, study.load.at);
        let mut engines = general_engines(&study);
        for case in &study.cases {
            engines.push(FrfEngine::new(
                &model,
                &study.network,
                case,
                &load,
                &study.outputs,
            ));
        }
        for e in engines {
            let no = e.output_count();
            if no == 0 {
                continue;
            }
            let mut ws = e.workspace();
            for count in [1, 2, 5, 8, 9, 16, 19] {
                let points: Vec<(f64, usize)> = (0..count)
                    .map(|j| {
                        (
                            0.7 + 1.37 * j as f64 + 0.01 * count as f64,
                            (j * 7 + count) % no,
                        )
                    })
                    .collect();
                let mut got = vec![Complex::new(0.0, 0.0); count];
                let mut check = |got: &[Complex<f64>], width: &str| {
                    for (g, &(f, i)) in got.iter().zip(&points) {
                        let want = e.output(f, i, &mut ws).expect("point");
                        let at = format!("{} {width} {count} pairs, {f} Hz #{i}", study.name);
                        same_bits(*g, want, &at);
                    }
                };
                e.outputs_at(&points, &mut got).expect("outputs_at");
                check(&got, "widest");
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
                {
                    // SAFETY: the CPU has AVX2 and FMA.
                    unsafe { e.outputs_at_avx2(&points, &mut got) }.expect("outputs_at");
                    check(&got, "2 × AVX2");
                }
            }
        }
    }
}
