//! The layout optimisation's constraints beyond bands (issue 13 item 5): mode separation,
//! wheel-hop clearance, static mount load and deflection — analytic gradients against central
//! differences, a binding limit with its multiplier checked against re-solving with the limit
//! moved, and the study keys' bad input refused (exit 2, located, nothing written).

mod common;

use common::{assert_refused, header, line_of, optimise, replaced_once, scratch_dir};
use nalgebra::Vector3;
use shake::analysis::powertrain::static_loads;
use shake::optimise::powertrain::{optimise_layout, LayoutProblem};
use shake::optimise::sqp::QuasiNewtonSlp;
use shake::optimise::SmoothProblem;
use shake::study::powertrain::PowertrainStudy;

const STUDY: &str = include_str!("../studies/hillman_minx_1968_powertrain.toml");

/// The shipped study without its separation, wheel-hop and mount-load limits, plus `keys`.
fn with_keys(keys: &str) -> String {
    let base = replaced_once(
        STUDY,
        "wheel_hop_clearance_hz = 1.0\nmax_mount_load = 500\n",
        "",
    );
    replaced_once(
        &base,
        "idle_rule = true\n",
        &format!("idle_rule = true\n{keys}\n"),
    )
}

fn load(name: &str, text: &str) -> PowertrainStudy {
    let dir = scratch_dir(&format!("powertrain_limits_{name}"));
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    PowertrainStudy::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

fn problem(name: &str, keys: &str) -> LayoutProblem {
    load(name, &with_keys(keys))
        .layout
        .expect("[layout]")
        .problem
}

const ALL: &str = "min_mode_separation_hz = 0.5\nmin_mode_ratio = 1.05\nwheel_hop_clearance_hz = 1.0\nmax_mount_load = 500\nmax_mount_deflection = 0.2";

#[test]
fn every_limit_point_has_the_gradient_of_its_central_difference() {
    let p = problem("gradients", ALL);
    assert_eq!(
        p.limit_info().len(),
        p.constraints(&p.evaluate_unit(&p.as_built()).unwrap())
            .len()
    );
    let u: Vec<f64> = (0..p.dimension()).map(|i| 0.3 + 0.05 * i as f64).collect();
    let lin = p.linearise(&p.evaluate_unit(&u).unwrap()).unwrap();
    let h = 1e-6;
    let mut checked = 0;
    for j in 0..p.dimension() {
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[j] += h;
        dn[j] -= h;
        let a = p.linearise(&p.evaluate_unit(&up).unwrap()).unwrap();
        let b = p.linearise(&p.evaluate_unit(&dn).unwrap()).unwrap();
        for (i, c) in lin.constraints.iter().enumerate() {
            for (l, (_, grad)) in c.iter().enumerate() {
                let fd = (a.constraints[i][l].0 - b.constraints[i][l].0) / (2.0 * h);
                assert!(
                    (grad[j] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "constraint {i} point {l} ∂/∂u{j}: {} vs {fd}",
                    grad[j]
                );
                checked += 1;
            }
        }
    }
    // 8 variables × (6 band/ceiling/sag rows + 6 ceiling points − 1 + 5 + 5 + 6 + 2 × 6 mounts·cases).
    assert!(checked > 8 * 30, "{checked}");
}

const SLP: QuasiNewtonSlp = QuasiNewtonSlp {
    tolerance: 1e-7,
    max_iterations: 200,
};

#[test]
fn the_optimum_keeps_modes_apart_clear_of_wheel_hop_and_mount_loads_within_the_limit() {
    let s = load(
        "met",
        &with_keys(
            "min_mode_separation_hz = 0.5\nwheel_hop_clearance_hz = 1.0\nmax_mount_load = 500",
        ),
    );
    let p = &s.layout.as_ref().unwrap().problem;
    let as_built = p.evaluate_unit(&p.as_built()).unwrap();
    let f0 = as_built.frequencies_hz();
    // As built the 8.72 and 9.05 Hz modes are 0.33 Hz apart and roll sits 0.33 Hz off hop.
    assert!(f0.windows(2).any(|w| w[1] - w[0] < 0.5), "{f0:?}");
    let o = optimise_layout(p, 16, &SLP).unwrap();
    assert!(p.feasible(&o.best), "{:?}", p.constraints(&o.best));
    // Checked from the frequencies and the statics themselves, not the limit code.
    let f = o.best.frequencies_hz();
    for w in f.windows(2) {
        assert!(w[1] - w[0] >= 0.5 - 1e-6, "{f:?}");
    }
    for x in &f {
        assert!((x - 12.03).abs() >= 1.0 - 1e-6, "{f:?}");
    }
    let model = o.best.system.assemble();
    let w = Vector3::new(
        0.0,
        0.0,
        -s.system.bodies[0].mass * s.units.standard_gravity(),
    );
    let torque = s.crankshaft_axis * s.drive.as_ref().unwrap().reaction();
    for (f, m) in [(w, Vector3::zeros()), (w, torque)] {
        let case = static_loads(&o.best.system, &model, "case", f, m).unwrap();
        for l in &case.mounts {
            assert!(
                l.force_global.norm() <= 500.0 * (1.0 + 1e-6),
                "{}",
                l.force_global
            );
        }
    }
}

/// The front shear rate alone: the roll KED rises with it until the roll mode reaches its
/// band's 12 Hz upper edge, where the optimum sits with that edge binding.
fn shear_only() -> LayoutProblem {
    let mut p = problem("shear", "");
    p.variables.retain(|v| v.name == "front_shear_rate");
    p
}

#[test]
fn a_binding_band_edge_has_the_multiplier_of_re_solving_with_the_edge_moved() {
    let p = shear_only();
    let o = optimise_layout(&p, 4, &SLP).unwrap();
    let info = p.limit_info();
    let i = info
        .iter()
        .position(|c| c.name == "roll mode ≤ 12 Hz")
        .unwrap();
    let g = p.constraints(&o.best);
    assert!(g[i].abs() < 1e-6, "the roll edge should bind: g = {}", g[i]);
    let k = o.kkt.as_ref().expect("multipliers");
    let mu = k.constraint_multipliers[i] / info[i].limit;
    assert!(mu > 0.0, "{mu}");
    // Least KED gained per Hz of the edge moved, by re-solving either side.
    let at = |edge: f64| {
        let mut q = p.clone();
        q.bands.iter_mut().for_each(|b| {
            if b.high_hz == 12.0 {
                b.high_hz = edge;
            }
        });
        let o = optimise_layout(&q, 4, &SLP).unwrap();
        -q.objective(&o.best)
    };
    let h = 0.01;
    let fd = (at(12.0 + h) - at(12.0 - h)) / (2.0 * h);
    assert!(
        (mu - fd).abs() < 0.02 * fd.abs(),
        "multiplier {mu} vs re-solved {fd} per Hz"
    );
    // Every other constraint is slack and has no multiplier.
    for (j, m) in k.constraint_multipliers.iter().enumerate() {
        if j != i {
            assert!(m.abs() < 1e-6, "constraint {j}: {m}");
        }
    }
    assert!(k.residual < 1e-6, "{}", k.residual);
}

#[test]
fn the_cli_prints_multipliers_and_writes_the_constraint_table() {
    let dir = scratch_dir("powertrain_limits_cli");
    let file = dir.join("study.toml");
    std::fs::write(&file, with_keys("max_mount_load = 500")).unwrap();
    let out = dir.join("out");
    let run = optimise(&[
        "powertrain",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for f in [
        "KKT residual",
        "multiplier",
        "static load of every mount ≤ 500",
        "starts reached the best basin",
    ] {
        assert!(run.stdout.contains(f), "`{f}` not in {}", run.stdout);
    }
    assert_eq!(
        header(&out.join("layout_constraints.csv")),
        "constraint,value,limit,margin,unit,normalised,binds,multiplier,multiplier_unit"
    );
    assert!(header(&out.join("optimum.csv")).ends_with(",on_bound,multiplier,multiplier_unit"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Optimality"), "{report}");
}

fn refused(name: &str, keys: &str, needle: &str, fragments: &[&str]) {
    let text = with_keys(keys);
    let dir = scratch_dir(&format!("powertrain_limits_bad_{name}"));
    let file = dir.join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let out = dir.join("out");
    let line = format!("bad.toml:{}:", line_of(&text, needle));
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
fn a_mode_ratio_of_one_or_less_is_refused_where_it_is_written() {
    refused(
        "ratio",
        "min_mode_ratio = 0.9",
        "min_mode_ratio",
        &["layout.min_mode_ratio", "above 1", "0.9"],
    );
}

#[test]
fn a_wheel_hop_clearance_without_a_wheel_hop_frequency_is_refused() {
    let text = replaced_once(
        &with_keys("wheel_hop_clearance_hz = 2"),
        "wheel_hop_hz = 12.03",
        "",
    );
    let text = replaced_once(&text, "wheel_hop_source = \"w3, Table 3.2\"", "");
    let dir = scratch_dir("powertrain_limits_bad_hop");
    let file = dir.join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let out = dir.join("out");
    let line = format!("bad.toml:{}:", line_of(&text, "wheel_hop_clearance_hz"));
    let args = [
        "powertrain",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    assert_refused(
        "hop",
        &args,
        &out,
        &[&line, "layout.wheel_hop_clearance_hz", "wheel_hop_hz"],
    );
}

#[test]
fn a_negative_mount_load_limit_is_refused_where_it_is_written() {
    refused(
        "load",
        "max_mount_load = -10",
        "max_mount_load",
        &["layout.max_mount_load", "positive finite force", "-10"],
    );
    refused(
        "deflection",
        "max_mount_deflection = 0",
        "max_mount_deflection",
        &["layout.max_mount_deflection", "positive finite length"],
    );
    refused(
        "separation",
        "min_mode_separation_hz = nan",
        "min_mode_separation_hz",
        &["layout.min_mode_separation_hz", "positive finite frequency"],
    );
}
