//! Modes of the six-DOF powertrain: KED rows sum to 100 %, a symmetric four-mount layout
//! decouples lateral and roll exactly where the focalisation closed form puts the mounts,
//! turning the whole model turns the modes and leaves the frequencies, the TRA follows I⁻¹·t,
//! and a mount set whose roll elastic axis lies on the TRA gives a roll mode about the TRA.

use std::path::Path;

use nalgebra::{DMatrix, Matrix3, Vector3};
use shake::analysis::powertrain::axes::{angle_between_deg, frame_along};
use shake::analysis::powertrain::{
    elastic_axes, ked_in_frame, powertrain_modes, torque_roll_axis, PowertrainMode,
};
use shake::model::spatial::{
    Direction, Inertia, Mount, MountEnd, Orientation, RigidBody, SpatialSystem,
};
use shake::study::powertrain::PowertrainStudy;

fn shipped() -> PowertrainStudy {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_powertrain.toml");
    PowertrainStudy::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn mount(name: &str, p: [f64; 3], rates: [f64; 3], orientation: Orientation) -> Mount {
    Mount {
        name: name.into(),
        body: 0,
        to: MountEnd::Ground,
        position: Vector3::from(p),
        orientation,
        rates,
        damping: [0.0; 3],
        loss_factor: [0.0; 3],
    }
}

fn body(inertia: Inertia) -> RigidBody {
    RigidBody {
        name: "engine".into(),
        mass: 150.0,
        inertia,
        centre_of_gravity: Vector3::zeros(),
    }
}

const DIAGONAL: Inertia = Inertia {
    xx: 6.0,
    yy: 14.0,
    zz: 12.0,
    xy: 0.0,
    xz: 0.0,
    yz: 0.0,
};

/// Four identical mounts at (±a, ±b, −h), compression axes tilted α towards the centre line
/// in the y–z plane, compression rate r·k_s, shear k_s (SI).
fn four_mounts(h: f64, alpha: f64, r: f64) -> SpatialSystem {
    let (a, b, ks) = (0.3, 0.25, 1.0e5);
    let mut mounts = Vec::new();
    for (i, (sx, sy)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .enumerate()
    {
        mounts.push(mount(
            &format!("m{i}"),
            [sx * a, sy * b, -h],
            [0.8 * ks, ks, r * ks],
            Orientation::from_euler(sy * alpha, 0.0, 0.0),
        ));
    }
    SpatialSystem {
        bodies: vec![body(DIAGONAL)],
        mounts,
    }
}

/// Focalisation: lateral and roll decouple when h/b = (r − 1) tan α / (1 + r tan² α).
fn focal_height(alpha: f64, r: f64) -> f64 {
    let t = alpha.tan();
    0.25 * (r - 1.0) * t / (1.0 + r * t * t)
}

fn most(modes: &[PowertrainMode], d: Direction) -> f64 {
    modes.iter().map(|m| m.ked[d.index()]).fold(0.0, f64::max)
}

#[test]
fn ked_rows_sum_to_100_percent_at_the_cg_and_in_the_tra_frame() {
    let s = shipped();
    let model = s.system.assemble();
    let modes = powertrain_modes(&model).unwrap();
    let tra = torque_roll_axis(&s.system, &s.crankshaft_axis).unwrap();
    for m in &modes {
        let sum: f64 = m.ked.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12, "c.g. row sums to {sum}");
        let sum_tra: f64 = ked_in_frame(&model, m, &tra.frame).iter().sum();
        assert!((sum_tra - 1.0).abs() < 1e-12, "TRA row sums to {sum_tra}");
    }
}

#[test]
fn a_symmetric_four_mount_layout_decouples_lateral_and_roll_at_the_focal_height() {
    let (alpha, r) = (40f64.to_radians(), 5.0);
    let h = focal_height(alpha, r);
    assert!(h > 0.05 && h < 0.3, "h = {h}");
    let modes = powertrain_modes(&four_mounts(h, alpha, r).assemble()).unwrap();
    assert!(
        most(&modes, Direction::Y) > 1.0 - 1e-12,
        "lateral: {modes:?}"
    );
    assert!(
        most(&modes, Direction::Roll) > 1.0 - 1e-12,
        "roll: {modes:?}"
    );
    // The closed-form frequencies of the decoupled pair.
    let (s, c) = alpha.sin_cos();
    let (ks, kc) = (1.0e5, r * 1.0e5);
    let (kyy, kzz, kyz) = (
        kc * s * s + ks * c * c,
        kc * c * c + ks * s * s,
        (ks - kc) * s * c,
    );
    let (b, m) = (0.25, 150.0);
    let lateral = (4.0 * kyy / m).sqrt() / (2.0 * std::f64::consts::PI);
    // roll stiffness Σ (h² k_yy + 2 h y k_yz(y) + y² k_zz): k_yz changes sign with y, y k_yz does not.
    let roll = (4.0 * (h * h * kyy + 2.0 * h * b * kyz + b * b * kzz) / DIAGONAL.xx).sqrt()
        / (2.0 * std::f64::consts::PI);
    for (want, d) in [(lateral, Direction::Y), (roll, Direction::Roll)] {
        let got = modes.iter().find(|m| m.dominant == d).unwrap().frequency_hz;
        assert!(
            ((got - want) / want).abs() < 1e-10,
            "{d:?}: {got} Hz, closed form {want} Hz"
        );
    }
    // Away from the focal height the two couple.
    let off = powertrain_modes(&four_mounts(1.3 * h, alpha, r).assemble()).unwrap();
    assert!(
        most(&off, Direction::Y) < 0.999 && most(&off, Direction::Roll) < 0.999,
        "{off:?}"
    );
}

fn rotation() -> Matrix3<f64> {
    Orientation::from_euler(0.3, -0.5, 1.1).0
}

#[test]
fn turning_the_whole_model_turns_the_modes_and_keeps_the_frequencies() {
    let s = shipped();
    let r = rotation();
    let (model, turned) = (s.system.assemble(), s.system.rotated(&r).assemble());
    let (a, b) = (
        powertrain_modes(&model).unwrap(),
        powertrain_modes(&turned).unwrap(),
    );
    let mut g = DMatrix::zeros(6, 6);
    let rd = DMatrix::from_column_slice(3, 3, r.as_slice());
    g.view_mut((0, 0), (3, 3)).copy_from(&rd);
    g.view_mut((3, 3), (3, 3)).copy_from(&rd);
    for (p, q) in a.iter().zip(&b) {
        let rel = ((p.frequency_hz - q.frequency_hz) / p.frequency_hz).abs();
        assert!(
            rel < 1e-10,
            "{} Hz became {} Hz",
            p.frequency_hz,
            q.frequency_hz
        );
        // The turned shape is G φ up to sign: mass-weighted overlap ±1.
        let overlap = (&q.shape.transpose() * &turned.mass * &g * &p.shape)[(0, 0)];
        assert!((overlap.abs() - 1.0).abs() < 1e-8, "overlap {overlap}");
        // Read in the turned axes, the KED is the original's.
        let back = ked_in_frame(&turned, q, &r);
        for i in 0..6 {
            assert!((back[i] - p.ked[i]).abs() < 1e-8, "{back:?} vs {:?}", p.ked);
        }
    }
}

#[test]
fn the_torque_roll_axis_is_along_the_inverse_inertia_times_the_crank_axis() {
    let s = shipped();
    let tra = torque_roll_axis(&s.system, &s.crankshaft_axis).unwrap();
    // Crank along x: I⁻¹ e_x ∝ (I_zz, 0, I_xz) for I_xy = I_yz = 0 (positive products), so the
    // TRA leans atan(I_xz / I_zz) from x, nose up for I_xz > 0.
    let i = s.system.bodies[0].inertia;
    let want = (i.xz / i.zz).atan().to_degrees();
    assert!(
        (tra.angle_to_crankshaft_deg - want).abs() < 1e-10,
        "{} vs {want}",
        tra.angle_to_crankshaft_deg
    );
    assert!(tra.direction.z > 0.0);
    // A free body under a torque about the crank turns about the TRA: I·(direction) ∥ t.
    let t = i.tensor() * tra.direction;
    assert!(t.normalize().cross(&s.crankshaft_axis).norm() < 1e-12);
}

/// Mounts at c.g. height, aligned with the axes, on an inertia with a product, then the whole
/// mount set turned so its roll elastic axis lies along the TRA: put there by construction
/// (the layout optimiser of issue 13 item 5 is not built).
#[test]
fn a_roll_elastic_axis_on_the_tra_gives_a_roll_mode_about_the_tra() {
    let inertia = Inertia {
        xz: 2.0,
        ..DIAGONAL
    };
    let free = SpatialSystem {
        bodies: vec![body(inertia)],
        mounts: Vec::new(),
    };
    let tra = torque_roll_axis(&free, &Vector3::x()).unwrap();
    assert!(tra.angle_to_crankshaft_deg > 5.0);
    let along = frame_along(&tra.direction);
    let ks = 2.0e5;
    let mut mounts = Vec::new();
    for (i, (x, y)) in [(0.3, 0.25), (0.3, -0.25), (-0.3, 0.25), (-0.3, -0.25)]
        .iter()
        .enumerate()
    {
        let p = along * Vector3::new(*x, *y, 0.0);
        mounts.push(mount(
            &format!("m{i}"),
            [p.x, p.y, p.z],
            [ks, ks, 4.0 * ks],
            Orientation(along),
        ));
    }
    let system = SpatialSystem {
        bodies: vec![body(inertia)],
        mounts,
    };
    let model = system.assemble();
    let elastic = elastic_axes(&system, &model).unwrap();
    let nearest = elastic
        .axes
        .iter()
        .map(|a| angle_between_deg(&a.direction, &tra.direction))
        .fold(90.0, f64::min);
    assert!(nearest < 1e-6, "elastic axis {nearest}° from the TRA");
    assert!(elastic.centre_residual < 1e-9 && elastic.centre.norm() < 1e-12);
    let modes = powertrain_modes(&model).unwrap();
    let roll = modes
        .iter()
        .map(|m| ked_in_frame(&model, m, &tra.frame)[Direction::Roll.index()])
        .fold(0.0, f64::max);
    assert!(roll >= 0.95, "roll KED about the TRA {roll}");
}
