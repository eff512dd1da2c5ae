//! Properties every linear network must have, on random networks (proptest): the static
//! limit x(0) = K⁻¹F, reciprocity of the FRF matrix, the high-frequency mass line, and
//! agreement with a naive dense complex solve.
// Index loops over matrix entries read as the formulas they check (clippy 1.95 flags them).
#![allow(clippy::needless_range_loop)]

mod common;

use nalgebra::{Complex, DMatrix, DVector};
use proptest::prelude::*;
use shake::analysis::frf::FrfEngine;
use shake::analysis::modes::undamped_modes;
use shake::model::{
    Attachment, Body, BodyKind, Connector, DampingCase, LowFrequencyRate, Model, Network,
    RateSchedule,
};

type C64 = Complex<f64>;

/// Bodies (rigid or point) each held to ground, plus connectors between them.
fn network() -> impl Strategy<Value = Network> {
    let body = (any::<bool>(), 0.1f64..10.0, 1.0f64..500.0);
    prop::collection::vec(body, 1..5).prop_flat_map(|bodies| {
        let n = bodies.len();
        let ground = prop::collection::vec((10.0f64..5000.0, 0.0f64..20.0, -30.0f64..30.0), n);
        let links = prop::collection::vec(
            (
                0..n,
                0..n,
                10.0f64..3000.0,
                0.0f64..40.0,
                0.0f64..0.2,
                -40.0f64..40.0,
                -40.0f64..40.0,
                any::<bool>(),
            ),
            0..6,
        );
        (Just(bodies), ground, links).prop_map(|(bodies, ground, links)| {
            let bodies: Vec<Body> = bodies
                .iter()
                .enumerate()
                .map(|(i, &(rigid, mass, inertia))| Body {
                    name: format!("b{i}"),
                    kind: if rigid {
                        BodyKind::Rigid { mass, inertia }
                    } else {
                        BodyKind::Point { mass }
                    },
                })
                .collect();
            let station = |b: usize, x: f64| match bodies[b].kind {
                BodyKind::Rigid { .. } => x,
                BodyKind::Point { .. } => 0.0,
                BodyKind::Flexible(_) => x,
            };
            let mut connectors = Vec::new();
            for (i, &(k, c, x)) in ground.iter().enumerate() {
                // Two ground springs at different stations hold a rigid body in pitch too.
                for (j, dx) in [0.0, 25.0].iter().enumerate() {
                    connectors.push(Connector {
                        name: format!("g{i}_{j}"),
                        a: Attachment::Body {
                            body: i,
                            x: station(i, x + dx),
                        },
                        b: Attachment::Ground,
                        stiffness: k,
                        damping: RateSchedule::constant(c),
                        loss_factor: 0.0,
                    });
                }
            }
            for (l, &(p, q, k, c, eta, xp, xq, switched)) in links.iter().enumerate() {
                if p == q {
                    continue;
                }
                connectors.push(Connector {
                    name: format!("l{l}"),
                    a: Attachment::Body {
                        body: p,
                        x: station(p, xp),
                    },
                    b: Attachment::Body {
                        body: q,
                        x: station(q, xq),
                    },
                    stiffness: k,
                    damping: RateSchedule {
                        rate: c,
                        below: switched.then_some(LowFrequencyRate {
                            frequency_hz: 3.0,
                            rate: 2.0 * c,
                        }),
                        series_stiffness: None,
                    },
                    loss_factor: eta,
                });
            }
            Network { bodies, connectors }
        })
    })
}

fn engine_for(model: &Model, net: &Network, load: &DVector<f64>) -> FrfEngine {
    FrfEngine::new(
        model,
        net,
        &DampingCase::from_network("own", net),
        load,
        &[],
    )
}

fn unit(n: usize, i: usize) -> DVector<f64> {
    let mut v = DVector::zeros(n);
    v[i] = 1.0;
    v
}

/// Z(ω) assembled directly with nalgebra, for comparison.
fn dense_z(model: &Model, net: &Network, f: f64) -> DMatrix<C64> {
    let w = 2.0 * std::f64::consts::PI * f;
    let case = DampingCase::from_network("own", net);
    let c = model.case_damping(&case).at(f).clone();
    DMatrix::from_fn(model.size(), model.size(), |i, j| {
        C64::new(
            model.stiffness[(i, j)] - w * w * model.mass[(i, j)],
            w * c[(i, j)] + model.hysteretic[(i, j)],
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn agrees_with_a_naive_dense_solve(net in network(), f in 0.1f64..80.0) {
        let model = Model::assemble(&net);
        let n = model.size();
        let load = DVector::from_fn(n, |i, _| 1.0 + i as f64);
        let e = engine_for(&model, &net, &load);
        let mut ws = e.workspace();
        let x = e.displacements(f, &mut ws).unwrap().to_vec();
        let expect = dense_z(&model, &net, f).lu().solve(&load.map(|v| C64::new(v, 0.0))).unwrap();
        let scale = expect.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for i in 0..n {
            prop_assert!((x[i] - expect[i]).norm() <= 1e-9 * scale, "dof {}: {} vs {}", i, x[i], expect[i]);
        }
    }

    #[test]
    fn static_limit_is_k_inverse_f(net in network()) {
        let model = Model::assemble(&net);
        let n = model.size();
        let load = DVector::from_fn(n, |i, _| if i % 2 == 0 { 1.0 } else { -0.5 });
        let e = engine_for(&model, &net, &load);
        let mut ws = e.workspace();
        let x = e.displacements(0.0, &mut ws).unwrap().to_vec();
        // At 0 Hz only K and the hysteretic part iH remain.
        let kh = DMatrix::from_fn(n, n, |i, j| C64::new(model.stiffness[(i, j)], model.hysteretic[(i, j)]));
        let expect = kh.lu().solve(&load.map(|v| C64::new(v, 0.0))).unwrap();
        let scale = expect.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for i in 0..n {
            prop_assert!((x[i] - expect[i]).norm() <= 1e-9 * scale);
        }
        // And with no hysteresis, exactly the real K⁻¹F.
        if model.hysteretic.iter().all(|&h| h == 0.0) {
            let real = model.stiffness.clone().lu().solve(&load).unwrap();
            for i in 0..n {
                prop_assert!(x[i].im.abs() <= 1e-12 * scale);
                prop_assert!((x[i].re - real[i]).abs() <= 1e-9 * scale);
            }
        }
    }

    // H[i][j] against H[j][i]: index loops say it plainest.
    #[allow(clippy::needless_range_loop)]
    #[test]
    fn frf_matrix_is_reciprocal(net in network(), f in 0.1f64..50.0) {
        let model = Model::assemble(&net);
        let n = model.size();
        let mut h = vec![vec![C64::new(0.0, 0.0); n]; n];
        for j in 0..n {
            let e = engine_for(&model, &net, &unit(n, j));
            let mut ws = e.workspace();
            let x = e.displacements(f, &mut ws).unwrap();
            for i in 0..n {
                h[i][j] = x[i];
            }
        }
        let scale = h.iter().flatten().map(|z| z.norm()).fold(0.0, f64::max);
        for i in 0..n {
            for j in 0..i {
                prop_assert!((h[i][j] - h[j][i]).norm() <= 1e-9 * scale, "H[{}][{}] {} vs {}", i, j, h[i][j], h[j][i]);
            }
        }
    }

    #[test]
    fn accelerance_tends_to_the_mass_line(net in network()) {
        let model = Model::assemble(&net);
        let n = model.size();
        let top = undamped_modes(&model).unwrap().last().unwrap().frequency_hz;
        // The mass line needs ω²M to dominate ωC as well as K: ω ≫ ‖M⁻¹C‖ (an upper bound on
        // the damping's own rates), or a heavily damped light body (c/m ≈ 120 /s) stays off it.
        let c = model.case_damping(&DampingCase::from_network("own", &net)).at(1e9).clone();
        let damping_rate = (model.mass.clone().try_inverse().unwrap() * c).abs().row_sum().max();
        let f = 1e4 * top.max(damping_rate / (2.0 * std::f64::consts::PI));
        let load = unit(n, 0);
        let e = engine_for(&model, &net, &load);
        let mut ws = e.workspace();
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        let accel: Vec<C64> = e.displacements(f, &mut ws).unwrap().iter().map(|x| -x * w2).collect();
        let mass_line = model.mass.clone().lu().solve(&load).unwrap();
        for i in 0..n {
            prop_assert!((accel[i] - C64::new(mass_line[i], 0.0)).norm() <= 1e-3 * mass_line.amax());
        }
    }
}
