//! The six-DOF powertrain model restricted to the pitch plane is the pitch-plane model: the
//! engine/transmission of `studies/hillman_minx_1968.toml` on its two mounts to a rigid
//! foundation (A.2.3's two-DOF system, Table 3.1: m1 = 1.01, j1 = 140, k1 = 2720 at a = 4.17,
//! k2 = 534 at b = 22.9) gives the same two frequencies to 1e-10, whether the spatial model is
//! cut down to z and pitch or solved with all six DOFs and mounts placed so that the pitch
//! plane decouples exactly.

mod common;

use common::study;
use nalgebra::Vector3;
use shake::analysis::modes::undamped_modes;
use shake::analysis::powertrain::powertrain_modes;
use shake::linalg::generalised_symmetric_eigen;
use shake::model::spatial::{
    Direction, Inertia, Mount, MountEnd, Orientation, RigidBody, SpatialSystem,
};
use shake::model::{Attachment, Body, BodyKind, Connector, Model, Network};

/// The engine and its two mounts from the pitch-plane study, the body end grounded: A.2.3.
fn engine_on_its_mounts() -> (Network, f64, f64, Vec<(f64, f64)>) {
    let s = study("hillman_minx_1968.toml");
    let e = s.network.body_index("engine").expect("engine body");
    let (mass, inertia) = match s.network.bodies[e].kind {
        BodyKind::Rigid { mass, inertia } => (mass, inertia),
        _ => panic!("the engine is a rigid body"),
    };
    let mounts: Vec<(f64, f64)> = ["engine_mount_front", "engine_mount_rear"]
        .iter()
        .map(|n| {
            let c = &s.network.connectors[s.network.connector_index(n).unwrap()];
            match c.a {
                Attachment::Body { body, x } if body == e => (x, c.stiffness),
                _ => panic!("{n} starts on the engine"),
            }
        })
        .collect();
    let net = Network {
        bodies: vec![Body {
            name: "engine".into(),
            kind: BodyKind::Rigid { mass, inertia },
        }],
        connectors: mounts
            .iter()
            .zip(["front", "rear"])
            .map(|(&(x, k), name)| Connector {
                name: name.into(),
                a: Attachment::Body { body: 0, x },
                b: Attachment::Ground,
                stiffness: k,
                damping: shake::model::RateSchedule::constant(0.0),
                loss_factor: 0.0,
            })
            .collect(),
    };
    (net, mass, inertia, mounts)
}

/// The spatial engine: each pitch-plane mount split into a left and right half 9 in either
/// side of the centre line at c.g. height, with fore-aft and lateral rates of its own.
fn spatial(mass: f64, pitch_inertia: f64, mounts: &[(f64, f64)]) -> SpatialSystem {
    let body = RigidBody {
        name: "engine".into(),
        mass,
        inertia: Inertia {
            xx: 25.0,
            yy: pitch_inertia,
            zz: 130.0,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
        },
        centre_of_gravity: Vector3::zeros(),
    };
    let mut out = Vec::new();
    for &(x, k) in mounts {
        for y in [9.0, -9.0] {
            out.push(Mount {
                name: format!("m{x}_{y}"),
                body: 0,
                to: MountEnd::Ground,
                position: Vector3::new(x, y, 0.0),
                orientation: Orientation::identity(),
                rates: [310.0, 420.0, k / 2.0],
                damping: [0.0; 3],
                loss_factor: [0.0; 3],
            });
        }
    }
    SpatialSystem {
        bodies: vec![body],
        mounts: out,
    }
}

fn pitch_plane_hz() -> (Vec<f64>, SpatialSystem) {
    let (net, mass, inertia, mounts) = engine_on_its_mounts();
    let modes = undamped_modes(&Model::assemble(&net)).unwrap();
    let hz: Vec<f64> = modes.iter().map(|m| m.frequency_hz).collect();
    // A.2.3 exactly: 7.685 and 9.042 Hz (tests/appendix_a2.rs holds them against the thesis).
    assert!(
        (hz[0] - 7.685).abs() < 1e-3 && (hz[1] - 9.0425).abs() < 1e-3,
        "{hz:?}"
    );
    (hz, spatial(mass, inertia, &mounts))
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn spatial_model_cut_to_z_and_pitch_gives_the_a_2_3_frequencies() {
    let (hz, system) = pitch_plane_hz();
    let (m, k) = system
        .assemble()
        .restricted(&[Direction::Z, Direction::Pitch]);
    let eig = generalised_symmetric_eigen(&k, &m).unwrap();
    for (i, f) in hz.iter().enumerate() {
        let g = eig.values[i].sqrt() / (2.0 * std::f64::consts::PI);
        assert!(
            relative(g, *f) < 1e-10,
            "mode {i}: spatial {g} Hz, pitch plane {f} Hz"
        );
    }
}

#[test]
fn six_dof_model_with_a_decoupled_pitch_plane_gives_the_a_2_3_frequencies() {
    let (hz, system) = pitch_plane_hz();
    let modes = powertrain_modes(&system.assemble()).unwrap();
    // The two modes whose energy is all in z and pitch.
    let planar: Vec<f64> = modes
        .iter()
        .filter(|m| m.ked[Direction::Z.index()] + m.ked[Direction::Pitch.index()] > 1.0 - 1e-12)
        .map(|m| m.frequency_hz)
        .collect();
    assert_eq!(planar.len(), 2, "{modes:?}");
    for (g, f) in planar.iter().zip(&hz) {
        assert!(
            relative(*g, *f) < 1e-10,
            "spatial {g} Hz, pitch plane {f} Hz"
        );
    }
}
