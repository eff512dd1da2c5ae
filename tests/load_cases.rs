//! Load cases, transmitted force and dampers on end bushes (issue 10) against closed forms.
//!
//! One mass m on a damper c in series with its end bushes k_b (a Maxwell element, A.5) to
//! ground: under a unit force the mass moves x = 1/(k* − mω²) with k* = iωc·k_b/(k_b + iωc),
//! and the force the connector carries into the ground is k*·x, so its transmissibility is
//! |k*/(k* − mω²)|.

use nalgebra::{Complex, DVector};
use shake::analysis::frf::{FrfEngine, LoadShape};
use shake::model::{
    Attachment, Body, BodyKind, Connector, ConnectorSet, DampingCase, Model, Network, Probe,
    ProbeTarget, Quantity, RateSchedule,
};

const MASS: f64 = 1.01; // m1, Table 3.1 (lbf·s²/in)
const RATE: f64 = 40.0; // v_h1, Table 3.1 (lbf·s/in)
const BUSH: f64 = 1380.0; // k_b, the example (lbf/in)

fn bushed_mass(spring: f64, series: Option<f64>) -> Network {
    Network {
        bodies: vec![Body {
            name: "m".into(),
            kind: BodyKind::Point { mass: MASS },
        }],
        connectors: vec![Connector {
            name: "damper".into(),
            a: Attachment::Body { body: 0, x: 0.0 },
            b: Attachment::Ground,
            stiffness: spring,
            damping: RateSchedule {
                series_stiffness: series,
                ..RateSchedule::constant(RATE)
            },
            loss_factor: 0.0,
        }],
    }
}

fn probes() -> Vec<Probe> {
    vec![
        Probe {
            name: "force".into(),
            target: ProbeTarget::Force(ConnectorSet::of(&[0]).expect("one connector")),
            quantity: Quantity::Force,
        },
        Probe {
            name: "x".into(),
            target: ProbeTarget::Point(Attachment::Body { body: 0, x: 0.0 }),
            quantity: Quantity::Displacement,
        },
    ]
}

fn maxwell(f: f64) -> Complex<f64> {
    let iwc = Complex::new(0.0, 2.0 * std::f64::consts::PI * f * RATE);
    iwc * BUSH / (BUSH + iwc)
}

#[test]
fn one_mass_on_a_bushed_damper_transmits_k_star_over_k_star_minus_m_omega_squared() {
    let net = bushed_mass(0.0, Some(BUSH));
    let model = Model::assemble(&net);
    let load = model.unit_load_vector(&net, Attachment::Body { body: 0, x: 0.0 });
    let case = DampingCase::from_network("own", &net);
    let engine = FrfEngine::new(&model, &net, &case, &load, &probes());
    let freqs = [0.5, 2.0, 5.5, 12.0, 30.0, 60.0, 200.0];
    let h = engine.sweep(&freqs).expect("not singular above 0 Hz");
    for (f, row) in freqs.iter().zip(&h) {
        let w = 2.0 * std::f64::consts::PI * f;
        let k = maxwell(*f);
        let expect = k / (k - MASS * w * w);
        assert!(
            (row[0] - expect).norm() < 1e-12 * expect.norm(),
            "force at {f} Hz"
        );
        assert!((row[1] - 1.0 / (k - MASS * w * w)).norm() < 1e-12 / (k - MASS * w * w).norm());
    }
    // Above the bushes' corner frequency k_b/(2πc) = 5.5 Hz the damper locks and the mass
    // rides on k_b alone: stiffer bushes (or none, k_b → ∞) pass more force at 200 Hz.
    let force_at = |series: Option<f64>| {
        let net = bushed_mass(0.0, series);
        let e = FrfEngine::new(
            &model,
            &net,
            &DampingCase::from_network("own", &net),
            &load,
            &probes(),
        );
        e.sweep(&[200.0]).expect("solved")[0][0].norm()
    };
    let (soft, stiff, rigid) = (
        force_at(Some(BUSH)),
        force_at(Some(4.0 * BUSH)),
        force_at(None),
    );
    assert!(soft < stiff && stiff < rigid, "{soft} {stiff} {rigid}");
}

#[test]
fn a_plain_damper_force_is_spring_plus_viscous_times_deflection() {
    let net = bushed_mass(400.0, None);
    let model = Model::assemble(&net);
    let load = model.unit_load_vector(&net, Attachment::Body { body: 0, x: 0.0 });
    let case = DampingCase::from_network("own", &net);
    let engine = FrfEngine::new(&model, &net, &case, &load, &probes());
    let f = 3.0;
    let w = 2.0 * std::f64::consts::PI * f;
    let k = Complex::new(400.0, w * RATE);
    let h = engine.sweep(&[f]).expect("solved");
    assert!((h[0][0] - k / (k - MASS * w * w)).norm() < 1e-12);
}

#[test]
fn several_load_cases_share_one_factorisation_and_scale_with_frequency() {
    let net = bushed_mass(400.0, Some(BUSH));
    let model = Model::assemble(&net);
    let unit = model.unit_load_vector(&net, Attachment::Body { body: 0, x: 0.0 });
    let case = DampingCase::from_network("own", &net);
    let loads = [
        LoadShape::constant(unit.clone()),
        LoadShape {
            vector: unit.clone() * 2.0,
            reference_hz: 20.0,
            exponent: 2.0,
            ground: Vec::new(),
        },
    ];
    let engine = FrfEngine::with_loads(&model, &net, &case, &loads, &probes());
    assert_eq!(engine.output_count(), 4);
    let single = FrfEngine::new(&model, &net, &case, &unit, &probes());
    for f in [5.0, 20.0, 45.0] {
        let both = engine.sweep(&[f]).expect("solved");
        let one = single.sweep(&[f]).expect("solved");
        let scale = 2.0 * (f / 20.0_f64).powi(2);
        for o in 0..2 {
            assert_eq!(both[0][o], one[0][o]);
            assert!((both[0][2 + o] - one[0][o] * scale).norm() < 1e-13 * one[0][o].norm() * scale);
        }
    }
    let _ = DVector::<f64>::zeros(1);
}
