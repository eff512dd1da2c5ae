//! Unit systems: the same car written once in the thesis's units (lbf, in, s) and once in SI,
//! the SI numbers converted here by hand from the exact definitions (1 in = 0.0254 m,
//! 1 lbf = 4.4482216152605 N), must give the same natural frequencies and the same transfer
//! mobilities once those are converted by hand too. Because the conversion is written out here
//! and not taken from `shake::units`, a wrong factor in the tool's own unit handling (standard
//! gravity for `weight`, mass, inertia or station units) fails this test.

use std::path::Path;

use nalgebra::Complex;
use shake::analysis::frf::FrfEngine;
use shake::analysis::modes::undamped_modes;
use shake::study::Study;

/// 1 in in m (exact, international inch).
const IN_M: f64 = 0.0254;
/// 1 lbf in N (exact: 0.45359237 kg × 9.80665 m/s²).
const LBF_N: f64 = 4.448_221_615_260_5;

/// One rigid body (weight, pitch inertia) on a front strut to an axle and a rear spring to
/// ground; stations, a rate switching below 3 Hz (§3.8.2) and a hysteretic loss, so every kind
/// of number a study carries is converted. Values in the study's own units: (weight, axle mass,
/// inertia, front station, rear station, output station, suspension k, rear k, tyre k,
/// suspension c above / below 3 Hz, rear c, tyre c, force).
#[allow(clippy::too_many_arguments)]
fn car(units: &str, v: [f64; 14]) -> Study {
    let text = format!(
        r#"
[study]
name = "units check"
units = "{units}"

[[bodies]]
name = "body"
kind = "rigid"
weight = {}
inertia = {}

[[bodies]]
name = "axle"
kind = "point"
mass = {}

[[connectors]]
name = "front_strut"
from = "body"
from_x = {}
to = "axle"
stiffness = {}
damping = {{ rate = {}, below_hz = 3, rate_below = {} }}
loss_factor = 0.05

[[connectors]]
name = "rear_spring"
from = "body"
from_x = {}
to = "ground"
stiffness = {}
damping = {}

[[connectors]]
name = "tyre"
from = "axle"
to = "ground"
stiffness = {}
damping = {}

[excitation]
force = {}
body = "axle"

[[outputs]]
name = "body_z"
body = "body"
x = {}
quantity = "acceleration"

[[outputs]]
name = "body_pitch"
body = "body"
dof = "pitch"
quantity = "acceleration"

[[outputs]]
name = "strut_travel"
body = "body"
x = {}
relative_to = "axle"
quantity = "displacement"

[frequency]
start_hz = 0.5
stop_hz = 30
points = 60
"#,
        v[0],
        v[2],
        v[1],
        v[3],
        v[6],
        v[9],
        v[10],
        v[4],
        v[7],
        v[11],
        v[8],
        v[12],
        v[13],
        v[5],
        v[3]
    );
    Study::from_str(Path::new(&format!("{units}.toml")), &text)
        .unwrap_or_else(|e| panic!("{units}: {e}"))
}

fn frequencies(s: &Study) -> Vec<f64> {
    let modes = undamped_modes(&s.model()).unwrap();
    modes.iter().map(|m| m.frequency_hz).collect()
}

fn mobilities(s: &Study) -> Vec<Vec<Complex<f64>>> {
    let model = s.model();
    let load = model.unit_load_vector(&s.network, s.load.at);
    let engine = FrfEngine::new(&model, &s.network, &s.cases[0], &load, &s.outputs);
    engine.sweep(&s.grid.frequencies()).unwrap()
}

#[test]
fn the_same_car_in_si_and_imperial_converted_by_hand() {
    // Imperial, in the thesis's units (A.3-like corner with a pitching body).
    let imperial = [
        1243.0, 0.347, 6660.0, 52.15, -45.0, 20.0, 180.0, 150.0, 1800.0, 15.9, 15.0, 5.0, 10.0,
        1000.0,
    ];
    let mass = LBF_N / IN_M; // lbf·s²/in → kg
    let inertia = LBF_N * IN_M; // lbf·s²·in → kg·m²
    let rate = LBF_N / IN_M; // lbf/in → N/m, and lbf·s/in → N·s/m
    let si = [
        imperial[0] * LBF_N,
        imperial[1] * mass,
        imperial[2] * inertia,
        imperial[3] * IN_M,
        imperial[4] * IN_M,
        imperial[5] * IN_M,
        imperial[6] * rate,
        imperial[7] * rate,
        imperial[8] * rate,
        imperial[9] * rate,
        imperial[10] * rate,
        imperial[11] * rate,
        imperial[12] * rate,
        imperial[13] * LBF_N,
    ];
    let (imp, si) = (car("imperial", imperial), car("si", si));

    for (a, b) in frequencies(&imp).iter().zip(&frequencies(&si)) {
        assert!(
            (a - b).abs() <= 1e-9 * a,
            "{a} Hz (imperial) vs {b} Hz (SI)"
        );
    }

    // Per unit force: (in/s²)/lbf → (m/s²)/N; (rad/s²)/lbf → (rad/s²)/N; in/lbf → m/N.
    let factor = [IN_M / LBF_N, 1.0 / LBF_N, IN_M / LBF_N];
    let (h_imp, h_si) = (mobilities(&imp), mobilities(&si));
    assert_eq!(h_imp.len(), 60);
    for (f, (row_imp, row_si)) in h_imp.iter().zip(&h_si).enumerate() {
        for (o, (a, b)) in row_imp.iter().zip(row_si).enumerate() {
            let expected = a * factor[o];
            assert!(
                (b - expected).norm() <= 1e-9 * expected.norm(),
                "point {f}, output {o}: SI {b}, imperial converted {expected}"
            );
        }
    }
}
