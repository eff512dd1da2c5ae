//! The transmitted-force constraint of the layout optimisation (issue 13 item 5, "transmitted
//! force over an rpm range"): its peak against the closed form of a body bouncing on four
//! mounts, its analytic gradient against central differences, the limit binding in a small
//! optimisation with the multiplier of re-solving with the limit moved, and the study keys'
//! bad input refused (exit 2, located, nothing written).

mod common;

use common::{assert_refused, line_of, replaced_once, scratch_dir};
use shake::optimise::powertrain::{optimise_layout, LayoutProblem, TransmittedForceLimit};
use shake::optimise::sqp::QuasiNewtonSlp;
use shake::optimise::SmoothProblem;
use shake::study::powertrain::PowertrainStudy;

const STUDY: &str = include_str!("../studies/hillman_minx_1968_powertrain.toml");

const FIRST_VARIABLE: &str = "[[layout.variables]]\nname = \"front_compression_rate\"";

/// The shipped study without its wheel-hop, mount-load and transmitted-force limits, with
/// `table` (a `[layout.transmitted_force]` table) ahead of the layout variables.
fn with_table(table: &str) -> String {
    let base = replaced_once(
        STUDY,
        "wheel_hop_clearance_hz = 1.0\nmax_mount_load = 500\n",
        "",
    );
    let base = match base.find("[layout.transmitted_force]") {
        Some(at) => {
            let end = base[at..].find(FIRST_VARIABLE).unwrap() + at;
            format!("{}{}", &base[..at], &base[end..])
        }
        None => base,
    };
    replaced_once(
        &base,
        FIRST_VARIABLE,
        &format!("{table}\n\n{FIRST_VARIABLE}"),
    )
}

fn load(name: &str, text: &str) -> PowertrainStudy {
    let dir = scratch_dir(&format!("powertrain_transmitted_{name}"));
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    PowertrainStudy::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

fn problem(name: &str, table: &str) -> LayoutProblem {
    load(name, &with_table(table))
        .layout
        .expect("[layout]")
        .problem
}

/// A 100 kg body on four equal mounts at the c.g.'s height, (±0.3, ±0.2, 0) m, vertical rate
/// 50 kN/m each with loss factor η = 0.1 and no viscous damping, shaken by a vertical secondary
/// force at its c.g.: it only bounces, so each mount carries a quarter of
/// |k*/(k* − mω²)| · F with k* = 4k(1 + iη), F = c Ω², ω = 2Ω.
const BOUNCE: &str = r#"
[study]
name = "bounce"
units = "si"
[powertrain]
name = "block"
mass = 100
centre_of_gravity = [0, 0, 0]
inertia = { xx = 4, yy = 6, zz = 7 }
crankshaft_axis = [1, 0, 0]
idle_rpm = 800
firing_order = 2
[[mounts]]
name = "a"
position = [0.3, 0.2, 0]
rates = [20000, 20000, 50000]
loss_factor = [0.1, 0.1, 0.1]
[[mounts]]
name = "b"
position = [0.3, -0.2, 0]
rates = [20000, 20000, 50000]
loss_factor = [0.1, 0.1, 0.1]
[[mounts]]
name = "c"
position = [-0.3, 0.2, 0]
rates = [20000, 20000, 50000]
loss_factor = [0.1, 0.1, 0.1]
[[mounts]]
name = "d"
position = [-0.3, -0.2, 0]
rates = [20000, 20000, 50000]
loss_factor = [0.1, 0.1, 0.1]
[excitation]
rpm = { from = 100, to = 2000, points = 39 }
secondary = { reciprocating_mass = 0.5, crank_radius = 0.04, rod_length = 0.14, cylinders = 4, direction = "z", point = [0, 0, 0] }
[layout]
maximise_ked = ["z"]
frame = "cg"
starts = 1
[layout.transmitted_force]
limit = 1000
mounts = ["a", "b", "c", "d"]
[[layout.variables]]
name = "rate"
mounts = ["a", "b", "c", "d"]
rate = "w"
bounds = [10000, 100000]
"#;

#[test]
fn a_bouncing_body_transmits_the_closed_form_force_and_peaks_where_the_closed_form_says() {
    let s = load("bounce", BOUNCE);
    let p = s.layout.unwrap().problem;
    let (m, k, eta): (f64, f64, f64) = (100.0, 4.0 * 50000.0, 0.1);
    let c = 4.0 * 0.5 * 0.04 * 0.04 / 0.14;
    let d = p.evaluate_system(p.base.clone(), &p.as_built()).unwrap();
    // With x = mω²/k and Ω² = ω²/4 = xk/4m, each mount's |F| = (c/4) (xk/4m) √(1+η²) /
    // √((1−x)² + η²), largest at x = 1 + η², where it is (c k / 16 m) (1 + η²)/η.
    let peak = c * k / (16.0 * m) * (1.0 + eta * eta) / eta;
    let omega = (k * (1.0 + eta * eta) / m).sqrt();
    let rpm = omega / 2.0 * 60.0 / (2.0 * std::f64::consts::PI);
    assert_eq!(d.force_peaks.len(), 4, "{:?}", d.force_peaks);
    for f in &d.force_peaks {
        assert!(
            (f.force - peak).abs() < 1e-9 * peak,
            "{} vs {peak}",
            f.force
        );
        assert!(
            (f.rpm - rpm).abs() < 1e-4 * rpm,
            "{} vs {rpm} rev/min",
            f.rpm
        );
    }
    // Below resonance the force rises with speed, so a scan ending at 150 rev/min peaks at its
    // end with the transmissibility's value there.
    let t = p.limits.transmitted_force.as_ref().unwrap();
    let below = TransmittedForceLimit {
        rpm: vec![50.0, 100.0, 150.0],
        ..t.clone()
    };
    let peaks = below.peaks(&p.base, &p.base.assemble()).unwrap();
    let big_omega = 150.0 / 60.0 * 2.0 * std::f64::consts::PI;
    let w2 = (2.0 * big_omega).powi(2);
    let ks = nalgebra::Complex::new(k, k * eta);
    let closed = (ks / (ks - m * w2)).norm() * c * big_omega * big_omega / 4.0;
    for f in &peaks {
        assert_eq!(f.rpm, 150.0);
        assert!(
            (f.force - closed).abs() < 1e-10 * closed,
            "{} vs {closed}",
            f.force
        );
    }
    // The constraint's value is the worst peak in the study's force unit.
    let info = p.limit_info();
    let i = info
        .iter()
        .position(|c| c.name.starts_with("peak transmitted force"))
        .unwrap();
    assert!((p.limit_values(&d)[i] - peak).abs() < 1e-9 * peak);
    assert_eq!(info[i].limit, 1000.0);
}

const BOTH: &str = "[layout.transmitted_force]\nlimit = 400";

#[test]
fn every_transmitted_force_peak_has_the_gradient_of_its_central_difference() {
    let p = problem("gradients", BOTH);
    let i = p.limit_info().len() - 1;
    let u: Vec<f64> = (0..p.dimension()).map(|i| 0.3 + 0.05 * i as f64).collect();
    let d = p.evaluate_unit(&u).unwrap();
    // Firing torque and secondary force at each of the three mounts.
    assert!(d.force_peaks.len() >= 6, "{:?}", d.force_peaks);
    let lin = p.linearise(&d).unwrap();
    let h = 1e-6;
    for j in 0..p.dimension() {
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[j] += h;
        dn[j] -= h;
        let a = p.evaluate_unit(&up).unwrap().force_peaks;
        let b = p.evaluate_unit(&dn).unwrap().force_peaks;
        assert_eq!(a.len(), d.force_peaks.len());
        assert_eq!(b.len(), d.force_peaks.len());
        for (l, (_, grad)) in lin.constraints[i].iter().enumerate() {
            let fd = (a[l].force - b[l].force) / (2.0 * h) / 400.0;
            assert!(
                (grad[j] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "peak {l} ({:?}) ∂/∂u{j}: {} vs {fd}",
                d.force_peaks[l],
                grad[j]
            );
        }
    }
}

const SLP: QuasiNewtonSlp = QuasiNewtonSlp {
    tolerance: 1e-7,
    max_iterations: 200,
};

/// The front shear rate alone: as built the roll mode sits above its band's 12 Hz edge, and the
/// optimiser softens the front shear to bring it down (losing roll KED). The firing torque's
/// force through the front mounts from 1500 rev/min (above every mode, where a softer mount
/// transmits less) held to 0.9 × the as-built peak asks for more softening than the band
/// does (the band edge alone leaves it at 0.968 ×), so it binds.
fn shear_with_force_limit() -> LayoutProblem {
    let mut p = problem(
        "binding",
        "[layout.transmitted_force]\nrelative_to_as_built = 0.9\nmounts = [\"front_left\", \"front_right\"]\nexcitations = [\"firing\"]\nrpm = [1500, 6000]",
    );
    p.variables.retain(|v| v.name == "front_shear_rate");
    p
}

#[test]
fn a_binding_force_limit_has_the_multiplier_of_re_solving_with_the_limit_moved() {
    let p = shear_with_force_limit();
    let o = optimise_layout(&p, 4, &SLP).unwrap();
    let info = p.limit_info();
    let i = info.len() - 1;
    let g = p.constraints(&o.best);
    assert!(g[i].abs() < 1e-6, "the force limit should bind: g = {g:?}");
    let k = o.kkt.as_ref().expect("multipliers");
    let mu = k.constraint_multipliers[i] / info[i].limit;
    assert!(mu > 0.0, "{mu}");
    let at = |limit: f64| {
        let mut q = p.clone();
        q.limits.transmitted_force.as_mut().unwrap().limit = limit;
        let o = optimise_layout(&q, 4, &SLP).unwrap();
        -q.objective(&o.best)
    };
    let l = info[i].limit;
    let h = 1e-3 * l;
    let fd = (at(l + h) - at(l - h)) / (2.0 * h);
    assert!(
        (mu - fd).abs() < 0.02 * fd.abs(),
        "multiplier {mu} vs re-solved {fd} per unit force"
    );
    for (j, m) in k.constraint_multipliers.iter().enumerate() {
        if j != i {
            assert!(m.abs() < 1e-6, "constraint {j}: {m}");
        }
    }
}

fn refused(name: &str, table: &str, needle: &str, fragments: &[&str]) {
    refused_text(name, &with_table(table), needle, fragments);
}

fn refused_text(name: &str, text: &str, needle: &str, fragments: &[&str]) {
    let dir = scratch_dir(&format!("powertrain_transmitted_bad_{name}"));
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let line = format!("bad.toml:{}:", line_of(text, needle));
    let mut all = vec![line.as_str()];
    all.extend_from_slice(fragments);
    let args = [
        "powertrain",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    assert_refused(name, &args, &out, &all);
}

#[test]
fn bad_transmitted_force_keys_are_refused_where_they_are_written() {
    let t = "[layout.transmitted_force]\n";
    refused(
        "mount",
        &format!("{t}limit = 100\nmounts = [\"front_left\", \"middle\"]"),
        "mounts = [\"front_left\", \"middle\"]",
        &["layout.transmitted_force.mounts", "unknown mount `middle`"],
    );
    refused(
        "limit",
        &format!("{t}limit = 0"),
        "limit = 0",
        &[
            "layout.transmitted_force.limit",
            "positive finite force",
            "lbf",
        ],
    );
    refused(
        "relative",
        &format!("{t}relative_to_as_built = -1"),
        "relative_to_as_built",
        &["layout.transmitted_force.relative_to_as_built", "-1"],
    );
    refused(
        "empty_rpm",
        &format!("{t}limit = 100\nrpm = [3000, 3000]"),
        "rpm = [3000, 3000]",
        &["layout.transmitted_force.rpm", "0 < from < to"],
    );
    refused(
        "zero_rpm",
        &format!("{t}limit = 100\nrpm = [0, 3000]"),
        "rpm = [0, 3000]",
        &["layout.transmitted_force.rpm", "[600, 6000]"],
    );
    refused(
        "both",
        &format!("{t}limit = 100\nrelative_to_as_built = 1"),
        "[layout.transmitted_force]",
        &["layout.transmitted_force", "one of them"],
    );
    refused(
        "twice",
        &format!("{t}limit = 100\nexcitations = [\"firing\", \"firing\"]"),
        "excitations",
        &["layout.transmitted_force.excitations", "listed twice"],
    );
    refused(
        "unknown_key",
        &format!("{t}limit = 100\nmount = [\"rear\"]"),
        "mount = [",
        &["mount"],
    );
}

#[test]
fn a_force_limit_needs_the_excitation_it_names() {
    let text = with_table("[layout.transmitted_force]\nlimit = 100\nexcitations = [\"secondary\"]");
    let at = text.find("secondary = {").unwrap();
    let end = text[at..].find('\n').unwrap() + at;
    let text = format!("{}{}", &text[..at], &text[end + 1..]);
    refused_text(
        "undefined",
        &text,
        "excitations = [\"secondary\"]",
        &[
            "layout.transmitted_force.excitations",
            "`secondary` is not defined",
        ],
    );
    let bare = with_table("[layout.transmitted_force]\nlimit = 100");
    let at = bare.find("[excitation]").unwrap();
    let end = bare[at..].find("[[points]]").unwrap() + at;
    let bare = format!("{}{}", &bare[..at], &bare[end..]);
    refused_text(
        "no_excitation",
        &bare,
        "[layout.transmitted_force]",
        &["layout.transmitted_force", "needs `[excitation]`"],
    );
}
