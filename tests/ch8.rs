//! Chapter 8.1 (further work): the model in the time domain with the nonlinearities the
//! thesis measured (bump/rebound damper curves, figs 4.13–4.14; suspension 'stiction', figs
//! 4.17–4.18; tyre damping against speed, fig. 4.16), tyres that leave the road, and road
//! input "first at the front tyre/road interface, and then at the rear … with a time delay".

mod common;

use std::path::Path;

use shake::analysis::transient::TransientRecord;
use shake::study::Study;

fn study_with(base: &str, extra: &str) -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(base);
    let src = std::fs::read_to_string(&path).unwrap() + extra;
    Study::from_str(&path, &src).unwrap_or_else(|e| panic!("{e}"))
}

fn run(study: &Study) -> TransientRecord {
    let sim = study.simulation.clone().unwrap();
    study.simulate(&sim).unwrap()
}

const QUARTER_DROP: &str = "\n[simulation]\ncase = \"v3_10\"\nduration = 3\nsample_rate_hz = 320\n\
    [simulation.drop]\nlevel = LEVEL\nstart = 0.1\nrise_time = 0.05\n";

#[test]
fn tyre_carries_the_weights_at_rest_and_lifts_off_but_never_pulls() {
    let g = 386.088_582_677_165_4; // standard gravity, in/s²
    let weight = (1.33 + 0.133) * g; // m5/2 + m3/2 of A.3 under g: 564.8 lbf on the tyre
    let lifting = QUARTER_DROP.replace("LEVEL", "900")
        + "[[simulation.connectors]]\nname = \"tyre\"\nlift_off = true\n";
    let rec = run(&study_with("quarter_car_a3.toml", &lifting));
    let contact = &rec.contact[0].1;
    assert!(
        (contact[0] - weight).abs() < 1e-9 * weight,
        "{}",
        contact[0]
    );
    assert!(contact.iter().all(|c| *c >= 0.0), "a tyre never pulls");
    let first_off = contact
        .iter()
        .position(|c| *c == 0.0)
        .expect("900 lbf up lifts the wheel");
    // Until the wheel leaves the road the run is the linear one; after, it is not.
    let linear = run(&study_with(
        "quarter_car_a3.toml",
        &QUARTER_DROP.replace("LEVEL", "900"),
    ));
    for o in 0..rec.outputs.len() {
        for i in 0..first_off {
            let (a, b) = (rec.outputs[o][i], linear.outputs[o][i]);
            assert!(
                (a - b).abs() <= 1e-6 * b.abs().max(1e-3),
                "output {o} sample {i}"
            );
        }
    }
    let wheel = 1;
    let after = (first_off..rec.time.len())
        .map(|i| (rec.outputs[wheel][i] - linear.outputs[wheel][i]).abs())
        .fold(0.0, f64::max);
    assert!(
        after > 0.1,
        "lift-off changes the wheel's motion: {after} in"
    );
}

#[test]
fn a_straight_damper_curve_is_the_viscous_rate() {
    let dir = common::scratch_dir("ch8_curve");
    std::fs::write(
        dir.join("straight.csv"),
        "velocity,bump,rebound\n0,0,0\n100,1000,1000\n",
    )
    .unwrap();
    let extra = QUARTER_DROP.replace("LEVEL", "255")
        + &format!(
            "[[simulation.connectors]]\nname = \"suspension\"\ndamping_curve = \"{}\"\n",
            dir.join("straight.csv").display()
        );
    // v3_10 is 10 lbf·s/in: the curve with slope 10 both ways must give the same record.
    let curve = run(&study_with("quarter_car_a3.toml", &extra));
    let linear = run(&study_with(
        "quarter_car_a3.toml",
        &QUARTER_DROP.replace("LEVEL", "255"),
    ));
    for o in 0..curve.outputs.len() {
        let scale = linear.outputs[o].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in curve.outputs[o].iter().zip(&linear.outputs[o]) {
            assert!((a - b).abs() <= 1e-6 * scale);
        }
    }
    // The shipped strut curve (stiffer in rebound, §4.3.1) gives a different, asymmetric run.
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/data/front_damper.csv");
    let extra = QUARTER_DROP.replace("LEVEL", "255")
        + &format!(
            "[[simulation.connectors]]\nname = \"suspension\"\ndamping_curve = \"{}\"\n",
            shipped.display()
        );
    let strut = run(&study_with("quarter_car_a3.toml", &extra));
    assert_ne!(strut.outputs[0], linear.outputs[0]);
}

#[test]
fn coulomb_friction_takes_energy_out() {
    // ±50 lbf 'stiction' per front wheel (fig. 4.17) on the lightly damped corner (v3 = 1).
    let base = QUARTER_DROP
        .replace("v3_10", "v3_1")
        .replace("LEVEL", "255");
    let rms = |r: &TransientRecord| {
        let tail: Vec<f64> = r.outputs[0][320..].to_vec();
        (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt()
    };
    let plain = run(&study_with("quarter_car_a3.toml", &base));
    let rubbing = run(&study_with(
        "quarter_car_a3.toml",
        &(base.clone() + "[[simulation.connectors]]\nname = \"suspension\"\nfriction = 50\n"),
    ));
    assert!(
        rms(&rubbing) < 0.5 * rms(&plain),
        "{} vs {}",
        rms(&rubbing),
        rms(&plain)
    );
}

#[test]
fn rear_wheel_meets_the_road_a_wheelbase_later() {
    // A 1 in bump 20 in long, 300 in ahead of the front wheel (met after the 0.5 s fade-in), at 25 mph (440 in/s); wheelbase
    // c + d = 52.15 + 46.3 = 98.45 in (Table 3.1): the rear wheel meets it 0.2237 s later.
    let dir = common::scratch_dir("ch8_bump");
    let profile = dir.join("bump.csv");
    let mut text = String::from("distance,height\n");
    for i in 0..=40 {
        let x = 300.0 + i as f64 * 0.5;
        let h = 0.5 * (1.0 - (2.0 * std::f64::consts::PI * (x - 300.0) / 20.0).cos());
        text.push_str(&format!("{x},{h}\n"));
    }
    std::fs::write(&profile, text).unwrap();
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml"),
    )
    .unwrap();
    let cut = src.find("[simulation]").unwrap();
    let extra = format!(
        "[simulation]\ncase = \"full\"\nduration = 2\nsample_rate_hz = 2000\n\
         [simulation.road]\nfront = \"front_tyre\"\nrear = \"rear_tyre\"\nwheelbase = 98.45\n\
         speed_mph = 25\nprofile_file = \"{}\"\n",
        profile.display()
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968.toml");
    let study = Study::from_str(&path, &(src[..cut].to_string() + &extra)).unwrap();
    let rec = run(&study);
    let (front, rear) = (2, 3); // front_axle_z, rear_axle_z (accelerations)
    let onset = |o: usize| {
        let peak = rec.outputs[o].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        rec.time[rec.outputs[o]
            .iter()
            .position(|v| v.abs() > 0.05 * peak)
            .unwrap()]
    };
    let delay = onset(rear) - onset(front);
    assert!((delay - 98.45 / 440.0).abs() < 0.004, "{delay}");
    assert!(
        (onset(front) - 300.0 / 440.0).abs() < 0.01,
        "{}",
        onset(front)
    );
}
