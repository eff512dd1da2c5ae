//! Appendix A.5 in the transmitted force: the damper's own mass on its end rubbers, driven
//! as the rig drove it, against eq. 3.3(1); and the massless Maxwell element
//! (`series_stiffness`), which has no such resonance and agrees with the massed model far
//! below it (issue 10 item 3).
//!
//! A.5's inputs: "Weight of damper and displacement transducer = 3.7 lb", "Rate of 65 degrees
//! 'Shore' hardness end rubbers (two in series) = 1380 lb./in.", "Rate of 40 degrees 'Shore'
//! hardness and 'Microvon 35' (two in series) = 900 lb./in."; the frequencies "are arrived
//! at using equation 3.3.(1)", f = (1/2π)·√(k/m): with m = 3.7/386.09 = .009583 lbf·s²/in
//! that is 60.40 Hz and 48.77 Hz, which round to the printed 60 and 49 — the printed values
//! follow from A.5's own inputs.
//!
//! The model is A.5's single-DOF reading of the rig: the vibrator's ram (a moved ground end,
//! stroke X) drives the damper's hydraulic element c, whose body (the 3.7 lb) rides on the two
//! end rubbers in series, k, to the load cell (fixed ground). Then
//! z = iωc·X/(k − mω² + iωc); the force into the damper from the ram is
//! F_in = iωc(X − z) = iωc(k − mω²)·X/(k − mω² + iωc), which vanishes at ω² = k/m with a
//! 180° phase change — A.5's "sharp reduction in 'impedance' ... phase shift of 180 degrees",
//! the damper "ineffective ... a solid strut vibrating on its end rubbers"; and the force the
//! rubbers pass to the load cell, F_out = k·z, has |F_out/X| = k/√((k/ω − mω)²/c² + 1),
//! largest exactly at ω² = k/m, where it is k. Neither frequency depends on c: the rate used,
//! 20 lbf·s/in, is one installed front engine damper's (§4.3.1); A.5 gives none for its test.
//!
//! A.5 lumps both rubbers on one side of the mass. With one rubber at each end (each 2k, so
//! that the two in series are k) the strut's body sits between them: free of the hydraulic
//! element it rides on one rubber, √2 × 60.40 = 85.41 Hz; locked, on both, 2 × 60.40 =
//! 120.8 Hz (asserted below, so the reading is on record); A.5's measured dips at 60 and
//! 50 Hz support its own single-DOF reading for the rig.

mod common;

use std::f64::consts::PI;

use common::assert_rounds_to;
use nalgebra::{Complex, DVector};
use shake::analysis::frf::{FrfEngine, GroundMotion, LoadShape};
use shake::analysis::modes::undamped_modes;
use shake::analysis::peaks::refined_peaks;
use shake::model::{
    ground_sign, Attachment, Body, BodyKind, Connector, ConnectorSet, DampingCase, Model, Network,
    Probe, ProbeTarget, Quantity, RateSchedule,
};
use shake::units::UnitSystem;

/// 3.7 lb (A.5) as a mass, lbf·s²/in.
fn damper_mass() -> f64 {
    3.7 / UnitSystem::Imperial.standard_gravity()
}

/// c, lbf·s/in: one installed front engine damper (§4.3.1). The resonance does not depend
/// on it.
const RATE: f64 = 20.0;

/// Ram —(c)— damper body m —(k: the end rubbers in series)— load cell.
fn rig(k: f64) -> Network {
    let body = Attachment::Body { body: 0, x: 0.0 };
    Network {
        bodies: vec![Body {
            name: "damper".into(),
            kind: BodyKind::Point {
                mass: damper_mass(),
            },
        }],
        connectors: vec![
            Connector {
                name: "hydraulic".into(),
                a: Attachment::Ground, // the vibrator's ram
                b: body,
                stiffness: 0.0,
                damping: RateSchedule::constant(RATE),
                loss_factor: 0.0,
            },
            Connector {
                name: "end_rubbers".into(),
                a: body,
                b: Attachment::Ground, // the load cell
                stiffness: k,
                damping: RateSchedule::constant(0.0),
                loss_factor: 0.0,
            },
        ],
    }
}

/// The rig's engine: outputs 0 the force from the ram (F_in/X), 1 the force into the load
/// cell (F_out/X), per inch of stroke.
fn rig_engine(net: &Network) -> FrfEngine {
    let model = Model::assemble(net);
    let stroke = LoadShape {
        vector: DVector::zeros(model.size()),
        reference_hz: 1.0,
        exponent: 0.0,
        ground: vec![GroundMotion {
            connector: 0,
            sign: ground_sign(net, 0).expect("the ram end is ground"),
            delay_s: 0.0,
        }],
    };
    let force = |name: &str, j: usize| Probe {
        name: name.into(),
        target: ProbeTarget::Force(ConnectorSet::of(&[j]).expect("small")),
        quantity: Quantity::Force,
    };
    let probes = [force("from_ram", 0), force("into_load_cell", 1)];
    let case = DampingCase::from_network("rig", net);
    FrfEngine::with_loads(&model, net, &case, &[stroke], &probes)
}

/// Eq. 3.3(1): (1/2π)·√(k/m).
fn eq_3_3_1(k: f64) -> f64 {
    (k / damper_mass()).sqrt() / (2.0 * PI)
}

#[test]
fn the_damper_resonates_on_its_end_rubbers_in_the_transmitted_force() {
    for (k, printed, what) in [
        (1380.0, "60", "65° Shore end rubbers"),
        (900.0, "49", "40° Shore and 'Microvon 35' end fittings"),
    ] {
        let fn_hz = eq_3_3_1(k);
        let engine = rig_engine(&rig(k));
        // The transmitted force's refined peak sits at eq. 3.3(1)'s frequency, |F_out/X| = k.
        let peaks = refined_peaks(&engine, 1, 10.0, 200.0).expect("not singular");
        assert_eq!(peaks.len(), 1, "{what}: one resonance, {peaks:?}");
        let p = &peaks[0];
        assert!(
            (p.frequency_hz - fn_hz).abs() < 1e-6 * fn_hz,
            "{what}: peak at {} Hz, eq. 3.3(1) gives {fn_hz}",
            p.frequency_hz
        );
        assert!(
            (p.magnitude - k).abs() < 1e-9 * k,
            "{what}: {}",
            p.magnitude
        );
        assert_rounds_to(&format!("A.5, {what}"), printed, p.frequency_hz);
        // The force from the ram (A.5's 'impedance') vanishes there, its phase turning 180°.
        let mut ws = engine.workspace();
        let h = |f: f64, ws: &mut _| engine.output(f, 0, ws).expect("not singular");
        let below = h(fn_hz * (1.0 - 1e-4), &mut ws);
        let at = h(fn_hz, &mut ws);
        let above = h(fn_hz * (1.0 + 1e-4), &mut ws);
        assert!(
            at.norm() < 1e-9 * h(0.5 * fn_hz, &mut ws).norm(),
            "{what}: {at}"
        );
        let turn = (above / below).arg().abs().to_degrees();
        assert!((turn - 180.0).abs() < 0.1, "{what}: phase turns {turn}°");
    }
    // The exact values beside the printed ones: 60.40 and 48.77 Hz.
    assert!((eq_3_3_1(1380.0) - 60.3952).abs() < 1e-4);
    assert!((eq_3_3_1(900.0) - 48.7735).abs() < 1e-4);
}

#[test]
fn the_massless_maxwell_element_has_no_such_resonance_and_agrees_far_below_it() {
    let k = 1380.0;
    let maxwell = RateSchedule {
        series_stiffness: Some(k),
        ..RateSchedule::constant(RATE)
    };
    // |k*| = ωc·k/√(k² + ω²c²) rises monotonically towards k, its phase falls from 90° to
    // 0°: no dip, no 180° turn anywhere up to 200 Hz.
    let fs: Vec<f64> = (1..=400).map(|i| 0.5 * f64::from(i)).collect();
    let ks: Vec<Complex<f64>> = fs.iter().map(|&f| maxwell.complex_stiffness(f)).collect();
    assert!(ks.windows(2).all(|w| w[1].norm() > w[0].norm()));
    assert!(ks.iter().all(|z| z.arg() > 0.0 && z.arg() < PI / 2.0));
    // Far below the resonance the massed rig's F_in/X is the Maxwell element's k*: with
    // r = mω²/k and a = iωc/k, F_in/k*·X = (1 − r)(1 + a)/(1 − r + a), so the relative
    // difference is exactly r|a|/|1 − r + a| (below (f/fn)²/(1 − (f/fn)²)).
    let engine = rig_engine(&rig(k));
    let mut ws = engine.workspace();
    let fn_hz = eq_3_3_1(k);
    for f in [0.5, 1.0, 2.0, 5.0, 10.0] {
        let w = 2.0 * PI * f;
        let massed = engine.output(f, 0, &mut ws).expect("not singular");
        let massless = maxwell.complex_stiffness(f);
        let r = damper_mass() * w * w / k;
        let a = Complex::new(0.0, w * RATE / k);
        let expect = r * a.norm() / (1.0 - r + a).norm();
        let rel = (massed - massless).norm() / massless.norm();
        assert!(
            (rel - expect).abs() < 1e-9 * expect,
            "{f} Hz: {rel} vs {expect}"
        );
        let bound = (f / fn_hz).powi(2) / (1.0 - (f / fn_hz).powi(2));
        assert!(rel <= bound, "{f} Hz: {rel} > {bound}");
    }
    // At 1 Hz the two agree to 3 parts in 10⁵.
    let at1 = {
        let massed = engine.output(1.0, 0, &mut ws).expect("not singular");
        (massed - maxwell.complex_stiffness(1.0)).norm() / maxwell.complex_stiffness(1.0).norm()
    };
    assert!(at1 < 3e-4, "{at1}");
}

#[test]
fn with_one_rubber_at_each_end_the_strut_resonates_higher() {
    // Each end rubber 2k, so two in series are A.5's k = 1380 lb/in.
    let k_each = 2.0 * 1380.0;
    let body = Attachment::Body { body: 0, x: 0.0 };
    let rubber = |name: &str, a: Attachment, b: Attachment| Connector {
        name: name.into(),
        a,
        b,
        stiffness: k_each,
        damping: RateSchedule::constant(0.0),
        loss_factor: 0.0,
    };
    let mass = Body {
        name: "damper".into(),
        kind: BodyKind::Point {
            mass: damper_mass(),
        },
    };
    // Hydraulic element free (c → 0): the body rides on one rubber.
    let free = Network {
        bodies: vec![mass.clone()],
        connectors: vec![rubber("end_a", body, Attachment::Ground)],
    };
    // Locked (a solid strut): on both.
    let locked = Network {
        bodies: vec![mass],
        connectors: vec![
            rubber("end_a", body, Attachment::Ground),
            rubber("end_b", Attachment::Ground, body),
        ],
    };
    let f = |net: &Network| undamped_modes(&Model::assemble(net)).expect("modes")[0].frequency_hz;
    let fn_hz = eq_3_3_1(1380.0);
    assert!((f(&free) - 2f64.sqrt() * fn_hz).abs() < 1e-9 * fn_hz);
    assert!((f(&locked) - 2.0 * fn_hz).abs() < 1e-9 * fn_hz);
    assert!((f(&free) - 85.41).abs() < 0.01 && (f(&locked) - 120.79).abs() < 0.01);
}
