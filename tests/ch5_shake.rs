//! Body bending ('shake'), thesis §5.2, §8.1, A.2.6, A.4: the beam and modal forms of a
//! flexible body agree and converge, reduce to the rigid body, reproduce the free-free beam's
//! analytic frequency; A.2.6's and A.4's arithmetic; and the test of the thesis's explanation
//! of the 15–16 Hz engine resonance.

mod common;

use std::f64::consts::PI;

use shake::analysis::frf::FrfEngine;
use shake::analysis::modes::undamped_modes;
use shake::analysis::shake::{
    dominated_frequency_at, effective_foundation_mass, fit_dynamic_ratio, mode_on_connectors,
};
use shake::model::flexible::free_free_beta;
use shake::model::{
    Attachment, Beam, BendingMode, Body, BodyKind, Connector, DampingCase, FlexibleBody, MassForm,
    ModalBody, ModeShape, Model, Network, Probe, ProbeTarget, Quantity, RateSchedule,
};

// A uniform steel-like beam in consistent units: μ = 0.02, EI = 1e8, L = 160.
const MU: f64 = 0.02;
const EI: f64 = 1.0e8;
const L: f64 = 160.0;

fn freqs(net: &Network) -> Vec<f64> {
    undamped_modes(&Model::assemble(net))
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

fn spring(name: &str, a: Attachment, b: Attachment, k: f64, c: f64) -> Connector {
    Connector {
        name: name.into(),
        a,
        b,
        stiffness: k,
        damping: RateSchedule::constant(c),
        loss_factor: 0.0,
    }
}

/// The flexible body on two springs to ground (±50) and a 0.5 mass on a spring at the front
/// end (an engine on its mounts).
fn on_springs(kind: BodyKind) -> Network {
    let at = |x| Attachment::Body { body: 0, x };
    Network {
        bodies: vec![
            Body {
                name: "body".into(),
                kind,
            },
            Body {
                name: "engine".into(),
                kind: BodyKind::Point { mass: 0.5 },
            },
        ],
        connectors: vec![
            spring("front", at(50.0), Attachment::Ground, 300.0, 2.0),
            spring("rear", at(-50.0), Attachment::Ground, 300.0, 2.0),
            spring(
                "mount",
                Attachment::Body { body: 1, x: 0.0 },
                at(70.0),
                4000.0,
                5.0,
            ),
        ],
    }
}

fn beam(elements: usize, form: MassForm) -> BodyKind {
    BodyKind::Flexible(FlexibleBody::Beam(Beam::uniform(
        -L / 2.0,
        L,
        elements,
        MU,
        EI,
        form,
    )))
}

/// The continuum's compact form: rigid m, J = mL²/12 and the first `n` analytic free-free
/// modes, mass-normalised (φ = W/√m).
fn analytic_modal(n: usize) -> BodyKind {
    let m = MU * L;
    let modes = (1..=n)
        .map(|k| {
            let beta = free_free_beta(k);
            BendingMode {
                frequency_hz: beta * beta / (2.0 * PI) * (EI / (MU * L.powi(4))).sqrt(),
                shape: ModeShape::FreeFree {
                    beta,
                    start: -L / 2.0,
                    length: L,
                    scale: 1.0 / m.sqrt(),
                },
            }
        })
        .collect();
    BodyKind::Flexible(FlexibleBody::Modal(ModalBody {
        mass: m,
        inertia: m * L * L / 12.0,
        centre: 0.0,
        modes,
    }))
}

#[test]
fn free_free_uniform_beam_first_bending_frequency_converges_to_the_analytic() {
    // f1 = (β1 L)²/(2π) · √(EI/(μ L⁴)), β1 L = 4.7300 (22.373 = 4.7300²).
    let exact = 4.730_040_7f64.powi(2) / (2.0 * PI) * (EI / (MU * L.powi(4))).sqrt();
    for form in [MassForm::Consistent, MassForm::Lumped] {
        let mut last = f64::INFINITY;
        for n in [2, 4, 8, 16, 32] {
            let b = Beam::uniform(-L / 2.0, L, n, MU, EI, form);
            let (m, k) = b.matrices();
            let e = shake::linalg::generalised_symmetric_eigen(&k, &m).unwrap();
            // Two rigid roots at 0, then the first bending mode.
            assert!(e.values[1].abs() < 1e-6 * e.values[2]);
            let f1 = e.values[2].sqrt() / (2.0 * PI);
            let err = ((f1 - exact) / exact).abs();
            assert!(
                err < last,
                "{form:?}, {n} elements: error {err} did not fall below {last}"
            );
            if form == MassForm::Lumped && n > 4 {
                // Lumped mass converges as h²: each halving cuts the error about four times.
                assert!(err < last / 3.0, "lumped, {n} elements: {err} after {last}");
            }
            last = err;
        }
        // Measured: consistent 32 elements ~1e-8; lumped 32 elements 5.0e-3.
        let tol = if form == MassForm::Consistent {
            1e-6
        } else {
            6e-3
        };
        assert!(last < tol, "{form:?}: 32 elements err {last}");
    }
}

/// Worst relative difference over the lowest five coupled frequencies.
fn worst5(a: &[f64], b: &[f64]) -> f64 {
    (0..5)
        .map(|i| ((a[i] - b[i]) / b[i]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn beam_and_modal_forms_agree_and_converge_with_elements() {
    // Lowest five coupled frequencies (rigid bounce/pitch on springs, engine, two bending).
    // Both forms approach the continuum: the beam as elements shrink (discretisation), the
    // modal form as modes are added (truncation drops the higher modes' flexibility).
    let reference = freqs(&on_springs(beam(64, MassForm::Consistent)));
    let mut last = f64::INFINITY;
    let mut beam_err = Vec::new();
    for n in [2, 4, 8, 16, 32] {
        let e = worst5(
            &freqs(&on_springs(beam(n, MassForm::Consistent))),
            &reference,
        );
        assert!(e < last, "{n} elements: {e} vs {last}");
        beam_err.push(e);
        last = e;
    }
    let mut last = f64::INFINITY;
    let mut modal_err = Vec::new();
    for n in [2, 4, 6] {
        let e = worst5(&freqs(&on_springs(analytic_modal(n))), &reference);
        assert!(e < last, "{n} modes: {e} vs {last}");
        modal_err.push(e);
        last = e;
    }
    // Measured: beam 0.12, 5.6e-3, 4.5e-4, 4.1e-5, 2.5e-6; modal 2.6e-3, 6.3e-4, 5.7e-4.
    assert!(
        beam_err[4] < 1e-5 && modal_err[2] < 1e-3,
        "{beam_err:?} {modal_err:?}"
    );
    // Truncation falls slowly (springs at points load every mode); the compact form of the
    // fine beam itself, with more modes, shows it going on down (measured 2.4e-5 at 20).
    let fine = Beam::uniform(-L / 2.0, L, 64, MU, EI, MassForm::Consistent);
    let mut last = f64::INFINITY;
    for n in [2, 4, 10, 20] {
        let m = ModalBody::from_beam(&fine, n).unwrap();
        let e = worst5(
            &freqs(&on_springs(BodyKind::Flexible(FlexibleBody::Modal(m)))),
            &reference,
        );
        assert!(e < last, "{n} modes of the beam: {e} vs {last}");
        last = e;
    }
    assert!(last < 5e-5, "20 modes of the beam: {last}");
    // Same body, both forms: 32 elements against 6 modes (measured 5.7e-4).
    let agree = worst5(
        &freqs(&on_springs(beam(32, MassForm::Consistent))),
        &freqs(&on_springs(analytic_modal(6))),
    );
    assert!(
        agree < 1e-3,
        "beam (32 elements) vs modal (6 modes): {agree}"
    );
}

#[test]
fn beam_and_modal_forms_give_the_same_frf_at_attachments() {
    let probes: Vec<Probe> = [70.0, 0.0, -50.0]
        .iter()
        .map(|&x| Probe {
            name: format!("z{x}"),
            target: ProbeTarget::Point(Attachment::Body { body: 0, x }),
            quantity: Quantity::Acceleration,
        })
        .collect();
    let response = |net: &Network, f: f64| {
        let model = Model::assemble(net);
        let load = model.unit_load_vector(net, Attachment::Body { body: 0, x: 50.0 });
        let case = DampingCase::from_network("own", net);
        let e = FrfEngine::new(&model, net, &case, &load, &probes);
        let mut ws = e.workspace();
        (0..probes.len())
            .map(|i| e.output(f, i, &mut ws).unwrap())
            .collect::<Vec<_>>()
    };
    // Truncating the modal form drops the higher modes' static flexibility, so the FRFs
    // agree to the truncation, worst above the modes kept: measured over the three stations
    // 3.2% with 4 modes and 1.1% with 6 at 40 Hz, under 0.1% with 6 below 12 Hz.
    let fe = on_springs(beam(32, MassForm::Consistent));
    for (modes, tol) in [(4, 5e-2), (6, 2e-2)] {
        let modal = on_springs(analytic_modal(modes));
        for f in [0.7, 3.0, 12.0, 40.0] {
            // Over the three stations together: one of them may sit near an antiresonance.
            let (a, b) = (response(&modal, f), response(&fe, f));
            let diff: f64 = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).norm_sqr())
                .sum::<f64>()
                .sqrt();
            let size: f64 = b.iter().map(|y| y.norm_sqr()).sum::<f64>().sqrt();
            assert!(
                diff / size < tol,
                "{modes} modes, {f} Hz: modal {a:?}, beam {b:?}"
            );
        }
    }
}

#[test]
fn modal_form_from_a_beam_with_all_modes_is_the_beam() {
    let b = Beam::uniform(-L / 2.0, L, 6, MU, EI, MassForm::Consistent);
    let all = ModalBody::from_beam(&b, 12).unwrap();
    assert_eq!(all.modes.len(), 12);
    let fb = freqs(&on_springs(BodyKind::Flexible(FlexibleBody::Beam(
        b.clone(),
    ))));
    let fm = freqs(&on_springs(BodyKind::Flexible(FlexibleBody::Modal(all))));
    for (x, y) in fb.iter().zip(&fm) {
        assert!((x - y).abs() <= 1e-7 * x.max(1.0), "beam {x} modal {y}");
    }
}

/// The six-DOF study with its body replaced.
fn six_dof_with_body(kind: BodyKind) -> Network {
    let s = common::study("hillman_minx_1968.toml");
    let mut net = s.network.clone();
    let i = net.body_index("body").unwrap();
    net.bodies[i].kind = kind;
    net
}

#[test]
fn rigid_limit_reproduces_the_six_dof_modes() {
    let rigid = freqs(&common::study("hillman_minx_1968.toml").network);
    // No bending modes: exactly the rigid body.
    let none = BodyKind::Flexible(FlexibleBody::Modal(ModalBody {
        mass: 3.22,
        inertia: 6660.0,
        centre: 0.0,
        modes: vec![],
    }));
    assert_eq!(freqs(&six_dof_with_body(none)), rigid);
    // The shake study with its bending mode made very stiff.
    let mut s = common::study("hillman_minx_1968_shake.toml");
    let i = s.network.body_index("body").unwrap();
    if let BodyKind::Flexible(FlexibleBody::Modal(m)) = &mut s.network.bodies[i].kind {
        m.modes[0].frequency_hz = 1.0e5;
    }
    let stiff = freqs(&s.network);
    for (r, f) in rigid.iter().zip(&stiff) {
        assert!(((r - f) / r).abs() < 1e-6, "rigid {r}, stiff modal {f}");
    }
    // A uniform beam with the body's m2 and j2 (L = √(12 j2/m2)) as EI → ∞: the difference
    // falls as 1/EI (measured 2.3e-4 at EI = 1e10, 2.3e-6 at 1e12 lbf·in²).
    let len = (12.0 * 6660.0 / 3.22f64).sqrt();
    let worst = |ei: f64| {
        let b = Beam::uniform(-len / 2.0, len, 8, 3.22 / len, ei, MassForm::Consistent);
        let beam = freqs(&six_dof_with_body(BodyKind::Flexible(FlexibleBody::Beam(
            b,
        ))));
        rigid
            .iter()
            .zip(&beam)
            .map(|(r, f)| ((r - f) / r).abs())
            .fold(0.0, f64::max)
    };
    let (e10, e12) = (worst(1e10), worst(1e12));
    assert!(
        e12 < e10 / 50.0 && e12 < 1e-5,
        "EI 1e10: {e10}, 1e12: {e12}"
    );
}

#[test]
fn a_2_6_effective_mass_and_a_4_optimum_tuning() {
    let s = common::study("hillman_minx_1968_shake.toml");
    let q = shake::commands::quantities(&s).unwrap().values;
    // A.2.6: m7 = 11.7² m1/(15² − 11.7²); printed 1.575, which does not follow.
    let m7 = 11.7f64.powi(2) * 1.01 / (15f64.powi(2) - 11.7f64.powi(2));
    assert_thesis_slip_pair("A.2.6 m7", "1.575", q["front_structure.effective_mass"], m7);
    assert!((effective_foundation_mass(1.01, 11.7, 15.0) - 1.569_16).abs() < 1e-5);
    // ... while its weight (606 lbf, printed beside it) does.
    common::assert_rounds_to(
        "A.2.6 m7 weight (lbf)",
        "606",
        q["front_structure.effective_weight"],
    );
    // A.4(1): 19 × 1.575/(1.01 + 1.575) printed 11.5; it is 11.58.
    let w1 = 19.0 * 1.575 / (1.01 + 1.575);
    assert_thesis_slip_pair(
        "A.4(1) optimum w1",
        "11.5",
        q["engine_absorber.optimum_hz"],
        w1,
    );
    common::assert_rounds_to(
        "A.4(1) optimum w1, exact",
        "11.58",
        q["engine_absorber.optimum_hz"],
    );
    // A.4: μ printed .645, A.4(5) η(optimum) printed .223.
    let mu = 1.01 / 1.575;
    assert_thesis_slip_pair("A.4 μ", ".645", q["engine_absorber.mass_ratio"], mu);
    let eta = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    assert_thesis_slip_pair(
        "A.4(5) η optimum",
        ".223",
        q["engine_absorber.optimum_damping"],
        eta,
    );
}

fn assert_thesis_slip_pair(what: &str, printed: &str, computed: f64, exact: f64) {
    let printed = if printed.starts_with('.') {
        format!("0{printed}")
    } else {
        printed.to_string()
    };
    common::assert_thesis_slip(what, &printed, computed, exact, 1e-12);
}

#[test]
fn the_shake_mode_and_its_effective_mass_at_the_front_station() {
    let s = common::study("hillman_minx_1968_shake.toml");
    let i = s.network.body_index("body").unwrap();
    let BodyKind::Flexible(FlexibleBody::Modal(m)) = &s.network.bodies[i].kind else {
        panic!("the shake study's body is modal");
    };
    // m_eff = 1/φ(c)² = 1.575 at c = 52.15 (A.2.6), 19 Hz free-free (A.4).
    assert!((m.modes[0].effective_mass_at(52.15).unwrap() - 1.575).abs() < 1e-12);
    assert_eq!(m.modes[0].frequency_hz, 19.0);
    // Coupled, the shake mode sits above 19 Hz (the engine absorber and springs push it up).
    let modes = undamped_modes(&s.model()).unwrap();
    let bend = s.model().dof_index("body_bend_1").unwrap();
    let shake = modes
        .iter()
        .max_by(|a, b| a.energy_shares[bend].total_cmp(&b.energy_shares[bend]))
        .unwrap();
    assert!(
        shake.frequency_hz > 19.0 && shake.frequency_hz < 22.0,
        "{}",
        shake.frequency_hz
    );
}

/// A.2.6, §5.2, §8.2 attribute the measured 15–16 Hz engine resonance (11.7 Hz predicted) to
/// the non-rigid body. In the coupled model the flexible front LOWERS the engine mode; the
/// mounts' dynamic stiffness is what can raise it to 15–16 Hz.
#[test]
fn a_flexible_front_lowers_the_engine_mode_and_mount_dynamic_stiffness_explains_15_16_hz() {
    let rigid = common::study("hillman_minx_1968.toml");
    let flex = common::study("hillman_minx_1968_shake.toml");
    let mounts = [
        "engine_mount_front".to_string(),
        "engine_mount_rear".to_string(),
    ];
    let engine_mode = |s: &shake::study::Study| {
        let idx: Vec<usize> = mounts
            .iter()
            .map(|c| s.network.connector_index(c).unwrap())
            .collect();
        mode_on_connectors(&s.model(), &s.network, &idx, "engine_z")
            .unwrap()
            .frequency_hz
    };
    let (f_rigid, f_flex) = (engine_mode(&rigid), engine_mode(&flex));
    common::assert_rounds_to("§3.7.5 engine mode, rigid body", "11.7", f_rigid);
    assert!(
        f_flex < f_rigid - 0.3,
        "flexible {f_flex} Hz vs rigid {f_rigid} Hz"
    );
    assert!(
        (f_flex - 11.29).abs() < 0.005,
        "flexible body engine mode {f_flex}"
    );

    // Den Hartog's premise: the engine on its mounts on a FREE m7 = 1.575 is raised by
    // √((m1 + m7)/m7) — the free-foundation system the A.2.6 factor belongs to.
    let free = Network {
        bodies: vec![
            Body {
                name: "m7".into(),
                kind: BodyKind::Point { mass: 1.575 },
            },
            Body {
                name: "m1".into(),
                kind: BodyKind::Point { mass: 1.01 },
            },
        ],
        connectors: vec![spring(
            "mounts",
            Attachment::Body { body: 1, x: 0.0 },
            Attachment::Body { body: 0, x: 0.0 },
            3254.0,
            0.0,
        )],
    };
    let f = freqs(&free);
    let w1 = (3254.0f64 / 1.01).sqrt() / (2.0 * PI);
    assert!((f[1] - w1 * ((1.01f64 + 1.575) / 1.575).sqrt()).abs() < 1e-9);

    // The dynamic-to-static ratio on both mounts that puts the engine mode at 15 and 16 Hz.
    for (target, lo, hi) in [(15.0, 1.85, 1.95), (16.0, 2.15, 2.25)] {
        let r = fit_dynamic_ratio(&flex.network, &mounts, "engine_z", target).unwrap();
        assert!((lo..hi).contains(&r), "shake model, {target} Hz: ratio {r}");
        let idx: Vec<usize> = mounts
            .iter()
            .map(|c| flex.network.connector_index(c).unwrap())
            .collect();
        let f = dominated_frequency_at(&flex.network, &idx, r, "engine_z").unwrap();
        assert!((f - target).abs() < 1e-6, "{f}");
        let rr = fit_dynamic_ratio(&rigid.network, &mounts, "engine_z", target).unwrap();
        assert!(
            rr < r,
            "the rigid body needs less ({rr}) than the flexible one ({r})"
        );
    }
}

#[test]
fn dynamic_to_static_key_scales_the_mount_stiffness() {
    let base = include_str!("../studies/hillman_minx_1968.toml");
    let text = base.replace(
        "stiffness = 2720               # k1, Table 3.1",
        "stiffness = 2720\ndynamic_to_static = 1.6\nloss_factor = 0.1",
    );
    let s = shake::study::Study::from_str(std::path::Path::new("studies/x.toml"), &text).unwrap();
    let c = &s.network.connectors[s.network.connector_index("engine_mount_front").unwrap()];
    assert_eq!(c.stiffness, 2720.0 * 1.6);
    assert_eq!(c.loss_factor, 0.1);
}

/// `modes`, `summary` and `frf` run on the shake study; frf overlays the rigid counterpart,
/// summary writes the Table 5.1 / 5.2 comparisons.
#[test]
fn commands_run_on_the_shake_study_and_compare_with_the_rigid_car() {
    let s = common::study("hillman_minx_1968_shake.toml");
    let names =
        |a: &shake::report::Artifacts| a.files.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    let modes = shake::commands::modes(&s).unwrap();
    assert!(names(&modes).contains(&"modes.csv".to_string()));
    let grid = shake::study::FrequencyGrid::Linear {
        start_hz: 1.0,
        stop_hz: 30.0,
        points: 30,
    };
    let frf = names(&shake::commands::frf(&s, Some(&grid), None).unwrap());
    for f in [
        "compare_body_z.svg",
        "frf_body_front_z.svg",
        "compare_engine_z.svg",
    ] {
        assert!(frf.contains(&f.to_string()), "{f} not in {frf:?}");
    }
    // body_front_z has no counterpart output: no overlay for it.
    assert!(!frf.contains(&"compare_body_front_z.svg".to_string()));
    let summary = shake::commands::summary(&s).unwrap();
    let file = |n: &str| {
        String::from_utf8(summary.files.iter().find(|f| f.0 == n).unwrap().1.clone()).unwrap()
    };
    let table = file("mode_table.csv");
    assert!(table.starts_with("mode,thesis_experimental,thesis_decoupled,thesis_coupled,thesis_damped_coupled,rigid_counterpart_hz,study_hz"));
    // Table 5.1's engine row: thesis 11.7 & 7.75 coupled; the rigid model 11.65 & 7.741, the
    // shake model lower.
    let engine = table.lines().find(|l| l.starts_with("Engine")).unwrap();
    assert!(
        engine.contains("11.65 & 7.741") && engine.contains("11.29 & 7.291"),
        "{engine}"
    );
    let red = file("mobility_reduction.csv");
    assert!(
        red.starts_with("mode,thesis_theoretical,thesis_experimental,rigid_counterpart_peak_hz")
    );
    // The section's heading names the study's output and cases, not the thesis's table (issue 20
    // item 2: no table name the study did not give).
    let md = file("summary.md");
    assert!(
        md.contains("Decrease of `"),
        "the Table 5.2-style section is in summary.md"
    );
    assert!(
        !md.contains("Table 5.2"),
        "no thesis table name in the report"
    );
}
