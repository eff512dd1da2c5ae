//! Road load cases (issue 10 item 1, §8.1): the tyres' ground ends moved by one road
//! profile, the rear `wheelbase / speed` later, per unit road displacement — against closed
//! forms: a single wheel's transmissibility k*/(k* − mω²), a quarter car's dynamic tyre load
//! k*(z − u) solved by hand, and the wheelbase filter of a two-tyre beam, whose bounce
//! vanishes at f = (2n + 1)·v/(2L) and whose pitch vanishes at f = n·v/L.

mod common;

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Complex;
use shake::analysis::frf::{FrfEngine, LoadShape};
use shake::study::Study;

type C = Complex<f64>;

/// Every output of `study` under its load case `load` and its first damping case.
fn responses(study: &Study, load: &str, freqs: &[f64]) -> Vec<Vec<C>> {
    let model = study.model();
    let l = study.load_case_index(load).expect("load case");
    let shape = LoadShape::of(&model, &study.network, &study.load_cases[l]);
    let engine = FrfEngine::with_loads(
        &model,
        &study.network,
        &study.cases[0],
        &[shape],
        &study.outputs,
    );
    engine.sweep(freqs).expect("not singular")
}

fn close(a: C, b: C, what: &str) {
    assert!(
        (a - b).norm() <= 1e-11 * b.norm().max(1e-300),
        "{what}: {a} vs {b}"
    );
}

/// One wheel: the sprung mass of one corner of A.3 (m5/2 = 1.33 lbf·s²/in) straight on its
/// tyre (k5/2 = 1000 lbf/in, v5/2 = 5 lbf·s/in, A.3) with a hysteretic loss of .05 (assumed:
/// so the test covers every part of k*).
const ONE_WHEEL: &str = r#"
[study]
name = "One mass on a tyre, road input"
units = "imperial"

[[bodies]]
name = "mass"
kind = "point"
mass = 1.33

[[connectors]]
name = "tyre"
from = "mass"
to = "ground"
stiffness = 1000
damping = 5
loss_factor = 0.05

[excitation]
force = 1
body = "mass"

[[load_cases]]
name = "road"
kind = "road"
tyres = ["tyre"]

[[outputs]]
name = "mass_acceleration"
body = "mass"

[[outputs]]
name = "mass_displacement"
body = "mass"
quantity = "displacement"

[[outputs]]
name = "tyre_force"
quantity = "force"
connectors = ["tyre"]

[[outputs]]
name = "tyre_deflection"
body = "mass"
relative_to = "ground"
quantity = "displacement"

[frequency]
values_hz = [0.5, 2, 4.36, 10, 30]
"#;

#[test]
fn one_wheel_on_the_road_transmits_k_star_over_k_star_minus_m_omega_squared() {
    let s = Study::from_str(Path::new("one_wheel.toml"), ONE_WHEEL).expect("valid");
    let freqs = [0.5, 2.0, 4.36, 10.0, 30.0, 100.0];
    let h = responses(&s, "road", &freqs);
    for (f, row) in freqs.iter().zip(&h) {
        let w = 2.0 * PI * f;
        let k = C::new(1000.0, 1000.0 * 0.05) + C::new(0.0, w * 5.0);
        let z = k / (k - 1.33 * w * w);
        close(row[1], z, &format!("z/u at {f} Hz"));
        close(row[0], -w * w * z, &format!("z''/u at {f} Hz"));
        // The tyre's force is k* times its deflection z − u (not z: the ground moves).
        close(row[2], k * (z - 1.0), &format!("tyre force at {f} Hz"));
        close(row[3], z - 1.0, &format!("tyre deflection at {f} Hz"));
    }
    // The same outputs under [excitation] (a unit force on the mass, fixed ground): the
    // deflection is z itself.
    let g = responses(&s, "excitation", &freqs);
    for (f, row) in freqs.iter().zip(&g) {
        let w = 2.0 * PI * f;
        let k = C::new(1000.0, 50.0) + C::new(0.0, w * 5.0);
        close(row[3], 1.0 / (k - 1.33 * w * w), "deflection under a force");
    }
}

/// The quarter car of A.3 (fig. A.3.1), values of A.3 in thesis units: sprung m5/2 = 1.33,
/// unsprung m3/2 = .133 lbf·s²/in, suspension k3/2 = 100 lbf/in with v3/2 = 10 lbf·s/in,
/// tyre k5/2 = 1000 lbf/in with v5/2 = 5 lbf·s/in.
const QUARTER_CAR: &str = r#"
[study]
name = "Quarter car of A.3 on the road"
units = "imperial"

[[bodies]]
name = "sprung"
kind = "point"
mass = 1.33

[[bodies]]
name = "unsprung"
kind = "point"
mass = 0.133

[[connectors]]
name = "suspension"
from = "sprung"
to = "unsprung"
stiffness = 100
damping = 10

[[connectors]]
name = "tyre"
from = "unsprung"
to = "ground"
stiffness = 1000
damping = 5

[excitation]
force = 500
body = "unsprung"

[[load_cases]]
name = "road"
kind = "road"
tyres = ["tyre"]

[[outputs]]
name = "body_acceleration"
body = "sprung"

[[outputs]]
name = "tyre_load"
quantity = "force"
connectors = ["tyre"]

[[outputs]]
name = "tyre_deflection"
body = "unsprung"
relative_to = "ground"
quantity = "displacement"

[[outputs]]
name = "suspension_travel"
body = "sprung"
relative_to = "unsprung"
quantity = "displacement"

[[variables]]
name = "tyre_scale"
target = "stiffness_scale"
connectors = ["tyre"]
lower = 0.5
upper = 2

[[variables]]
name = "added"
target = "added_damping"
connectors = ["suspension"]
lower = 0
upper = 30

[objective]
output = "body_acceleration"
load_case = "road"
band_hz = [0.5, 20]

[[constraints]]
name = "wheel_hop"
kind = "output"
output = "tyre_load"
load_case = "road"
band_hz = [0.5, 20]
limit = 5000
"#;

/// The 2×2 solved by hand: [ks − m2ω², −ks; −ks, ks + kt − m3ω²]·[z2; z3] = [0; kt·u].
fn quarter_car_by_hand(f: f64) -> (C, C, C) {
    let w = 2.0 * PI * f;
    let ks = C::new(100.0, w * 10.0);
    let kt = C::new(1000.0, w * 5.0);
    let a = ks - 1.33 * w * w;
    let d = a * (ks + kt - 0.133 * w * w) - ks * ks;
    (ks * kt / d, a * kt / d, kt)
}

#[test]
fn the_quarter_car_tyre_load_is_k_star_times_road_minus_axle() {
    let s = Study::from_str(Path::new("quarter.toml"), QUARTER_CAR).expect("valid");
    let freqs = [0.7, 1.3, 4.0, 9.5, 14.0, 25.0];
    let h = responses(&s, "road", &freqs);
    for (f, row) in freqs.iter().zip(&h) {
        let (z2, z3, kt) = quarter_car_by_hand(*f);
        let w = 2.0 * PI * f;
        close(row[0], -w * w * z2, &format!("z2''/u at {f} Hz"));
        // Dynamic tyre load: the tyre's k* times its deflection z3 − u; its magnitude is
        // |k*(u − z3)|.
        close(row[1], kt * (z3 - 1.0), &format!("tyre load at {f} Hz"));
        assert!((row[1].norm() - (kt * (1.0 - z3)).norm()).abs() < 1e-9 * row[1].norm());
        close(row[2], z3 - 1.0, &format!("tyre deflection at {f} Hz"));
        // A relative output between two bodies does not see the road.
        close(row[3], z2 - z3, &format!("suspension travel at {f} Hz"));
    }
}

#[test]
fn a_road_measure_gradient_matches_finite_differences() {
    // The tyre's stiffness is a variable, so the road's right-hand side k*·u moves with the
    // design: dF/dp enters the adjoint, and the tyre load's ground term −k*·u its row.
    use shake::optimise::design::DesignSpace;
    use shake::optimise::evaluate::Evaluator;
    use shake::optimise::sensitivity::magnitude_gradient;
    let s = Study::from_str(Path::new("quarter.toml"), QUARTER_CAR).expect("valid");
    let problem = s.optimisation.as_ref().expect("an optimisation");
    let ev = Evaluator::new(DesignSpace::new(s.baseline(), problem));
    let x = vec![1.3, 12.0];
    let u = ev.space.to_unit(&x);
    for probe in 0..2 {
        for f in [1.1, 6.0, 11.5, 18.0] {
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
                    (g[j] - fd).abs() <= 1e-5 * m.max(fd.abs()),
                    "probe {probe} f {f} var {j}: adjoint {} vs FD {fd}",
                    g[j]
                );
            }
        }
    }
    // The objective's value is the body's peak per unit road displacement (the by-hand
    // quarter car at the design's tyre scale is checked above; here: it is finite and the
    // constraint reads the tyre load under the same road).
    let e = ev.evaluate(&x).unwrap();
    assert!(e.objective.value.is_finite() && e.objective.value > 0.0);
    assert!(e.constraints[0].response.is_some());
}

/// A rigid beam on two equal tyres at ±L/2: the body of Table 3.1 (m2 = 3.22 lbf·s²/in,
/// j2 = 6660 lbf·in·s²) on the tyres k5 = k6 = 1800 lbf/in, v5 = v6 = 10 lbf·s/in, with
/// L = c + d = 52.15 + 46.3 = 98.45 in (Table 3.1) and 25 mph = 440 in/s.
const BEAM: &str = r#"
[study]
name = "Rigid beam on two tyres, road input"
units = "imperial"

[[bodies]]
name = "body"
kind = "rigid"
mass = 3.22
inertia = 6660

[[connectors]]
name = "front_tyre"
from = "body"
from_x = 49.225
to = "ground"
stiffness = 1800
damping = 10

[[connectors]]
name = "rear_tyre"
from = "ground"
to = "body"
to_x = -49.225
stiffness = 1800
damping = 10

[excitation]
force = 1
body = "body"

[[load_cases]]
name = "road"
kind = "road"
tyres = ["front_tyre", "rear_tyre"]
speed_mph = 25
wheelbase = 98.45

[[outputs]]
name = "body_z"
body = "body"

[[outputs]]
name = "body_pitch"
body = "body"
dof = "pitch"

[[outputs]]
name = "tyre_forces"
quantity = "force"
connectors = ["rear_tyre", "front_tyre"]

[[outputs]]
name = "rear_deflection"
body = "body"
x = -49.225
relative_to = "ground"
quantity = "displacement"

[frequency]
values_hz = [1, 2.2346368715, 4.4692737430, 6.7039106145]
"#;

const HALF: f64 = 49.225;
const V: f64 = 440.0; // 25 mph in in/s
const L: f64 = 98.45;

/// Bounce and pitch of the beam by hand: z = k*(1 + e)/(2k* − mω²),
/// θ = k*·a·(1 − e)/(2k*a² − jω²), e = e^(−iωL/v).
fn beam_by_hand(f: f64) -> (C, C, C, C) {
    let w = 2.0 * PI * f;
    let k = C::new(1800.0, w * 10.0);
    let e = C::from_polar(1.0, -w * L / V);
    let z = k * (1.0 + e) / (2.0 * k - 3.22 * w * w);
    let th = k * HALF * (1.0 - e) / (2.0 * k * HALF * HALF - 6660.0 * w * w);
    (z, th, k, e)
}

#[test]
fn the_wheelbase_delay_cancels_bounce_and_pitch_at_the_closed_form_frequencies() {
    let s = Study::from_str(Path::new("beam.toml"), BEAM).expect("valid");
    // τ = L/v = 98.45/440 s. Bounce nodes at (2n + 1)·v/(2L) = 2.2346, 6.7039 Hz; pitch
    // nodes at n·v/L = 4.4693, 8.9385 Hz.
    let bounce_nodes = [V / (2.0 * L), 3.0 * V / (2.0 * L)];
    let pitch_nodes = [V / L, 2.0 * V / L];
    assert!((bounce_nodes[0] - 2.234_637).abs() < 1e-6);
    assert!((pitch_nodes[0] - 4.469_274).abs() < 1e-6);
    let h = responses(&s, "road", &bounce_nodes);
    let off = responses(&s, "road", &[1.0, 3.0]);
    let bounce_scale = off.iter().map(|r| r[0].norm()).fold(0.0, f64::max);
    for (f, row) in bounce_nodes.iter().zip(&h) {
        assert!(
            row[0].norm() < 1e-12 * bounce_scale,
            "bounce at {f} Hz: {}",
            row[0]
        );
        assert!(row[1].norm() > 1e-3, "pitch is not cancelled at {f} Hz");
    }
    let h = responses(&s, "road", &pitch_nodes);
    let pitch_scale = off.iter().map(|r| r[1].norm()).fold(0.0, f64::max);
    for (f, row) in pitch_nodes.iter().zip(&h) {
        assert!(
            row[1].norm() < 1e-12 * pitch_scale,
            "pitch at {f} Hz: {}",
            row[1]
        );
        assert!(
            row[0].norm() > 1e-3 * bounce_scale,
            "bounce is not cancelled"
        );
    }
    // Everywhere: the closed forms, the tyres' summed force and the rear deflection.
    let freqs = [0.8, 1.6, 2.9, 5.3, 12.0];
    let h = responses(&s, "road", &freqs);
    for (f, row) in freqs.iter().zip(&h) {
        let w = 2.0 * PI * f;
        let (z, th, k, e) = beam_by_hand(*f);
        close(row[0], -w * w * z, &format!("z''/u at {f} Hz"));
        close(row[1], -w * w * th, &format!("θ''/u at {f} Hz"));
        let front = k * (z + HALF * th - 1.0);
        // The rear tyre is written ground → body: its deflection is u_rear − (z − aθ).
        let rear = k * (e - (z - HALF * th));
        close(row[2], front + rear, &format!("tyre forces at {f} Hz"));
        close(
            row[3],
            z - HALF * th - e,
            &format!("rear deflection at {f} Hz"),
        );
    }
}

#[test]
fn a_speed_in_km_per_hour_gives_the_same_delay() {
    let kmh = common::replaced_once(BEAM, "speed_mph = 25", "speed_kmh = 40.2336");
    let a = Study::from_str(Path::new("mph.toml"), BEAM).expect("valid");
    let b = Study::from_str(Path::new("kmh.toml"), &kmh).expect("valid");
    let freqs = [1.7, 5.0];
    let (ha, hb) = (responses(&a, "road", &freqs), responses(&b, "road", &freqs));
    for (ra, rb) in ha.iter().zip(&hb) {
        for (x, y) in ra.iter().zip(rb) {
            close(*x, *y, "mph against km/h");
        }
    }
}

fn cli(
    name: &str,
    text: &str,
    extra: &[&str],
) -> (Option<i32>, String, String, std::path::PathBuf) {
    let dir = common::scratch_dir(&format!("road_{name}"));
    let study = dir.join(format!("{name}.toml"));
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
        .arg("frf")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        study.display().to_string(),
        out,
    )
}

#[test]
fn frf_writes_road_rows_per_unit_road_displacement() {
    let (code, stderr, _, out) = cli("units", BEAM, &[]);
    assert_eq!(code, Some(0), "{stderr}");
    let csv = std::fs::read_to_string(out.join("frf.csv")).unwrap();
    let unit = |output: &str, load: &str| {
        let row = csv
            .lines()
            .find(|l| l.contains(&format!(",{output},")) && l.ends_with(&format!(",{load}")))
            .unwrap_or_else(|| panic!("{output} {load} in {csv}"));
        row.split(',').nth(5).unwrap().to_string()
    };
    assert_eq!(unit("body_z", "road"), "(in/s²)/in");
    assert_eq!(unit("body_pitch", "road"), "(rad/s²)/in");
    assert_eq!(unit("tyre_forces", "road"), "lbf/in");
    assert_eq!(unit("rear_deflection", "road"), "in/in");
    assert_eq!(unit("body_z", "excitation"), "(in/s²)/lbf");
    // The value at a bounce node is zero to rounding in the file too.
    let row = csv
        .lines()
        .find(|l| l.contains(",body_z,2.2346368715,") && l.ends_with(",road"))
        .expect("the bounce node's row");
    let m: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
    let (z, _, _, _) = beam_by_hand(2.2346368715);
    assert!((m - (2.0 * PI * 2.2346368715f64).powi(2) * z.norm()).abs() < 1e-9);
    assert!(m < 1e-6, "{m}");
    let (code, stderr, _, out) = cli("only", BEAM, &["--load-case", "road"]);
    assert_eq!(code, Some(0), "{stderr}");
    let csv = std::fs::read_to_string(out.join("frf.csv")).unwrap();
    assert!(csv.lines().skip(1).all(|l| l.ends_with(",road")));
}

fn assert_bad(name: &str, text: &str, marker: &str, fragments: &[&str]) {
    let (code, stderr, path, out) = cli(name, text, &[]);
    assert_eq!(code, Some(2), "{name}: {stderr}");
    let line = common::line_of(text, marker);
    assert!(
        stderr.contains(&format!("{path}:{line}:")),
        "{name}: expected line {line} in {stderr}"
    );
    for f in fragments {
        assert!(stderr.contains(f), "{name}: expected `{f}` in {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "{name}: output written despite bad input");
}

fn beam_with(from: &str, to: &str) -> String {
    common::replaced_once(BEAM, from, to)
}

#[test]
fn a_road_case_needs_its_speed_and_wheelbase() {
    let t = beam_with("speed_mph = 25\n", "");
    assert_bad(
        "no_speed",
        &t,
        r#"name = "road""#,
        &["load_cases.road.speed_mph", "speed_kmh", "found none"],
    );
    let t = beam_with("wheelbase = 98.45\n", "");
    assert_bad(
        "no_wheelbase",
        &t,
        r#"name = "road""#,
        &["load_cases.road.wheelbase", "in", "found none"],
    );
    let t = beam_with("speed_mph = 25", "speed_mph = 25\nspeed_kmh = 40");
    assert_bad(
        "two_speeds",
        &t,
        "speed_kmh = 40",
        &["load_cases.road.speed_kmh", "found both"],
    );
    let t = beam_with(
        r#"tyres = ["front_tyre", "rear_tyre"]"#,
        r#"tyres = ["front_tyre"]"#,
    );
    assert_bad(
        "one_tyre_with_speed",
        &t,
        "speed_mph = 25",
        &["load_cases.road.speed_mph", "two `tyres`"],
    );
}

#[test]
fn a_road_speed_must_be_positive_and_plausible() {
    for (name, value, found) in [
        ("zero", "0", "found 0"),
        ("negative", "-30", "found -30"),
        ("absurd", "1000", "found 1000"),
    ] {
        let t = beam_with("speed_mph = 25", &format!("speed_mph = {value}"));
        assert_bad(
            &format!("speed_{name}"),
            &t,
            "speed_mph",
            &["load_cases.road.speed_mph", found],
        );
    }
    let t = beam_with("speed_mph = 25", "speed_kmh = 500");
    assert_bad(
        "speed_kmh_absurd",
        &t,
        "speed_kmh",
        &["load_cases.road.speed_kmh", "up to 400 km/h", "found 500"],
    );
    let t = beam_with("wheelbase = 98.45", "wheelbase = 0");
    assert_bad(
        "wheelbase_zero",
        &t,
        "wheelbase = 0",
        &["load_cases.road.wheelbase", "positive", "found 0"],
    );
    let t = beam_with("wheelbase = 98.45", "wheelbase = 98450");
    assert_bad(
        "wheelbase_absurd",
        &t,
        "wheelbase = 98450",
        &["load_cases.road.wheelbase", "up to 20 m", "found 98450"],
    );
}

#[test]
fn a_road_moves_known_grounded_tyres_once() {
    let t = beam_with(
        r#""front_tyre", "rear_tyre"]"#,
        r#""front_tire", "rear_tyre"]"#,
    );
    assert_bad(
        "unknown_tyre",
        &t,
        r#""front_tire""#,
        &[
            "load_cases.road.tyres",
            "front_tire",
            "front_tyre",
            "rear_tyre",
        ],
    );
    let t = beam_with(
        r#""front_tyre", "rear_tyre"]"#,
        r#""front_tyre", "front_tyre"]"#,
    );
    assert_bad(
        "tyre_twice",
        &t,
        r#""front_tyre", "front_tyre"]"#,
        &["load_cases.road.tyres", "listed twice"],
    );
    let q = common::replaced_once(
        QUARTER_CAR,
        "kind = \"road\"\ntyres = [\"tyre\"]",
        "kind = \"road\"\ntyres = [\"suspension\"]",
    );
    assert_bad(
        "not_grounded",
        &q,
        r#"tyres = ["suspension"]"#,
        &["load_cases.road.tyres", "`suspension` is not grounded"],
    );
    let t = beam_with(r#"tyres = ["front_tyre", "rear_tyre"]"#, "");
    assert_bad(
        "no_tyres",
        &t,
        r#"name = "road""#,
        &["load_cases.road.tyres", "found none"],
    );
}

#[test]
fn a_road_case_refuses_force_keys_and_unknown_kinds() {
    let t = beam_with(r#"kind = "road""#, "kind = \"road\"\nforce = 1");
    assert_bad(
        "road_force",
        &t,
        "force = 1\ntyres",
        &["load_cases.road.force", "per unit road displacement"],
    );
    let t = beam_with(r#"kind = "road""#, r#"kind = "rood""#);
    assert_bad(
        "kind",
        &t,
        r#"kind = "rood""#,
        &["load_cases.road.kind", "rood", "\"force\"", "\"road\""],
    );
    let t = beam_with(r#"kind = "road""#, r#"body = "body""#);
    assert_bad(
        "road_keys_on_force",
        &t,
        r#"tyres = ["front_tyre""#,
        &["load_cases.road.tyres", "kind = \"road\""],
    );
    let t = beam_with(
        "[[outputs]]\nname = \"body_z\"",
        "[[load_cases]]\nname = \"road\"\nkind = \"road\"\ntyres = [\"front_tyre\"]\n\n[[outputs]]\nname = \"body_z\"",
    );
    assert_bad(
        "duplicate",
        &t,
        "name = \"road\"\nkind = \"road\"\ntyres = [\"front_tyre\"]",
        &["load_cases[1].name", "duplicate load case `road`"],
    );
}

#[test]
fn an_output_relative_to_a_ground_the_road_does_not_move_is_refused() {
    // Under the road the ground moves under the tyres; the body's c.g. relative to "ground"
    // would name no road at all.
    let t = beam_with("x = -49.225\nrelative_to", "relative_to");
    assert_bad(
        "relative_cg",
        &t,
        "relative_to = \"ground\"",
        &[
            "outputs.rear_deflection.relative_to",
            "road",
            "`front_tyre` and `rear_tyre`",
        ],
    );
}

/// The optimiser's measures: an objective or a constraint naming a load case the study does
/// not have is refused with the choices, the road case among them.
#[test]
fn a_measure_naming_an_unknown_load_case_lists_the_load_cases() {
    let dir = common::scratch_dir("road_measures");
    for (name, from, to) in [
        (
            "objective",
            "output = \"body_acceleration\"\nload_case = \"road\"",
            "output = \"body_acceleration\"\nload_case = \"rough_road\"",
        ),
        (
            "constraint",
            "output = \"tyre_load\"\nload_case = \"road\"",
            "output = \"tyre_load\"\nload_case = \"rough_road\"",
        ),
    ] {
        let text = common::replaced_once(QUARTER_CAR, from, to);
        let study = dir.join(format!("{name}.toml"));
        std::fs::write(&study, &text).unwrap();
        let out = dir.join(format!("{name}_out"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
            .arg("mounts")
            .arg(&study)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
        let line = common::line_of(&text, "load_case = \"rough_road\"");
        assert!(
            stderr.contains(&format!("{}:{line}:", study.display())),
            "{name}: line {line} in {stderr}"
        );
        for f in ["load_case", "rough_road", "excitation", "road"] {
            assert!(stderr.contains(f), "{name}: `{f}` in {stderr}");
        }
        assert!(!out.exists(), "{name}: written despite bad input");
    }
    let (code, stderr, _, out) = cli("cli_unknown", BEAM, &["--load-case", "rough_road"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("rough_road") && stderr.contains("road") && stderr.contains("excitation")
    );
    assert!(!out.exists());
}

/// `simulate` integrates the study's `[simulation]` input in time; a road load case is a
/// frequency-domain input, so `simulate --load-case road` is refused with where the time
/// domain's road lives, and nothing is written.
#[test]
fn simulate_refuses_a_load_case_and_says_where_the_time_domain_road_is() {
    let dir = common::scratch_dir("road_simulate");
    let study = dir.join("beam.toml");
    std::fs::write(&study, BEAM).unwrap();
    for (name, fragments) in [
        (
            "road",
            &["--load-case road", "[simulation.road]", "frequency-domain"][..],
        ),
        ("rough_road", &["rough_road", "excitation", "road"][..]),
    ] {
        let out = dir.join(format!("{name}_out"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_optimise"))
            .arg("simulate")
            .arg(&study)
            .args(["--load-case", name, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        for f in fragments {
            assert!(stderr.contains(f), "`{f}` in {stderr}");
        }
        assert!(!out.exists(), "written despite the refusal");
    }
}
