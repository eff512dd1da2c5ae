//! Measures under named load cases in the optimiser (issue 10): the analytic gradients of a
//! transmitted force through a damper on end bushes, with the bush stiffness as a variable,
//! against finite differences; and two load cases on one mass whose optimum sits where the
//! noise constraint is active at its band edge, against the closed form.

use std::path::Path;

use shake::optimise::design::DesignSpace;
use shake::optimise::evaluate::Evaluator;
use shake::optimise::sensitivity::magnitude_gradient;
use shake::optimise::{run, NoProgress};
use shake::study::optimisation::Algorithm;
use shake::study::Study;

/// m1 (Table 3.1) on a mount and a damper strut on 65° Shore end rubbers (k_b = 1380 lbf/in,
/// A.5; v_h1 = 40 lbf·s/in, Table 3.1), a secondary force growing as f².
const BUSHED: &str = r#"
[study]
name = "Engine on a mount and a bushed damper strut"
units = "imperial"

[[bodies]]
name = "engine"
kind = "point"
mass = 1.01

[[connectors]]
name = "mount"
from = "engine"
to = "ground"
stiffness = 2720
damping = 4.8

[[connectors]]
name = "strut"
from = "engine"
to = "ground"
stiffness = 0
damping = { rate = 40, series_stiffness = 1380 }

[excitation]
force = 1000
body = "engine"

[[load_cases]]
name = "secondary"
body = "engine"
force = 1
reference_hz = 50
exponent = 2
order = 2
rpm = [600, 5000]

[[outputs]]
name = "engine_z"
body = "engine"
quantity = "acceleration"

[[outputs]]
name = "into_ground"
quantity = "force"
connectors = ["mount", "strut"]

[[variables]]
name = "mount_scale"
target = "stiffness_scale"
connectors = ["mount"]
lower = 0.5
upper = 2
scale = "log"

[[variables]]
name = "bush"
target = "series_stiffness"
connectors = ["strut"]
lower = 500
upper = 5000
scale = "log"

[[variables]]
name = "added"
target = "added_damping"
connectors = ["strut"]
lower = 0
upper = 80

[objective]
output = "engine_z"
band_hz = [5, 30]

[[constraints]]
name = "noise"
kind = "output"
output = "into_ground"
load_case = "secondary"
limit = 10
"#;

#[test]
fn a_bushed_damper_force_gradient_matches_finite_differences() {
    let s = Study::from_str(Path::new("bushed.toml"), BUSHED).expect("valid");
    let problem = s.optimisation.as_ref().expect("an optimisation");
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let x = vec![1.2, 1800.0, 25.0];
    let u = ev.space.to_unit(&x);
    for probe in 0..2 {
        for f in [4.0, 9.5, 33.0, 70.0] {
            let (m, g) = magnitude_gradient(&ev, &x, probe, f).unwrap();
            for j in 0..x.len() {
                let h = 1e-5;
                let (mut up, mut um) = (u.clone(), u.clone());
                up[j] += h;
                um[j] -= h;
                let at = |u: &[f64]| {
                    magnitude_gradient(&ev, &ev.space.to_physical(u), probe, f)
                        .unwrap()
                        .0
                };
                let fd = (at(&up) - at(&um)) / (2.0 * h);
                assert!(
                    (g[j] - fd).abs() <= 1e-5 * m.max(fd.abs()) + 1e-12,
                    "probe {probe} f {f} var {j}: adjoint {} vs FD {fd}",
                    g[j]
                );
            }
        }
    }
    // The constraint's band is the secondary order's: 2 × 600/60 to 2 × 5000/60 Hz.
    let e = ev.evaluate(&x).unwrap();
    let r = e.constraints[0].response.as_ref().unwrap();
    assert!(r.points.iter().all(|p| (20.0..=166.67).contains(&p.0)));
}

/// One mass m on a spring k, undamped. Objective: the r.m.s. over 0.5–2 Hz of its displacement
/// per unit force under `[excitation]`, 1/(k − mω²) below resonance, which falls as k rises (an
/// r.m.s., not a peak: the band's maximum is its upper edge on the slope below the resonance,
/// which a peak objective refuses as no peak to report, issue 19). Constraint: the force
/// it passes to ground under a secondary force of amplitude (f/20)² over the order's band
/// 20–83 Hz, k(ω/ω_r)²/(mω² − k), largest at the band's lower edge (it falls with f above
/// resonance) — so the optimum is the k at which that edge value meets the limit L:
/// k = L·m·ω_lo²/(1 + L) (ω_lo = ω_r = 2π·20).
const TWO_LOADS: &str = r#"
[study]
name = "One mass, two load cases"
units = "imperial"

[[bodies]]
name = "m"
kind = "point"
mass = 1.01

[[connectors]]
name = "spring"
from = "m"
to = "ground"
stiffness = 2000

[excitation]
force = 1
body = "m"

[[load_cases]]
name = "secondary"
body = "m"
force = 1
reference_hz = 20
exponent = 2
order = 2
rpm = [600, 2500]

[[outputs]]
name = "x"
body = "m"
quantity = "displacement"

[[outputs]]
name = "to_ground"
quantity = "force"
connectors = ["spring"]

[[variables]]
name = "k"
target = "path"
path = "connectors.spring.stiffness"
lower = 1000
upper = 15000
start = 2000

[objective]
output = "x"
band_hz = [0.5, 2]
measure = "rms"

[[constraints]]
name = "noise"
kind = "output"
output = "to_ground"
load_case = "secondary"
limit = 0.5
"#;

#[test]
fn two_load_cases_on_one_mass_meet_at_the_band_edge() {
    let s = Study::from_str(Path::new("two.toml"), TWO_LOADS).expect("valid");
    let problem = s.optimisation.as_ref().expect("an optimisation");
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let out = run(&ev, Algorithm::Sqp, &mut NoProgress).unwrap();
    let w = 2.0 * std::f64::consts::PI * 20.0;
    let limit = 0.5;
    let closed = limit * 1.01 * w * w / (1.0 + limit);
    let k = out.best.x[0];
    assert!(out.best.feasible());
    assert!(
        (k - closed).abs() < 1e-4 * closed,
        "k {k} vs closed form {closed}"
    );
    let noise = &out.best.constraints[0];
    assert!(
        noise.normalised.abs() < 1e-6,
        "active: {}",
        noise.normalised
    );
    assert_eq!(noise.response.as_ref().unwrap().at_hz, 20.0);
}
