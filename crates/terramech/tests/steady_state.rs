//! Steady-state solvers checked against the equations written here: the
//! reference quadrature for Wong-Reece, Brixius' equations by hand, and the
//! paper's eq. (18) and (19) at rest.

mod common;

use common::Reference;
use terramech::steady::{Actuation, single_wheel_steady_state};
use terramech::{Decomposition, Model, Preset, SteadyError, Support, Wheel};

const LOAD: f64 = 116.0 * 9.81;

fn table1_wong_reece() -> Model {
    Model::WongReece(Preset::Table1.soil().wong_reece.unwrap())
}

/// Brixius by hand for the paper's wheel and Table 1 (delta = 0):
/// Bn = (CI b d / W) / (1 + 3 b / d); returns (Bn, Q, M, P).
fn brixius_by_hand(load: f64, slip: f64) -> (f64, f64, f64, f64) {
    let (ci, r, b) = (400e3, 0.2794, 0.25);
    let d = 2.0 * r;
    let bn = ci * b * d / load / (1.0 + 3.0 * b / d);
    let q = r * load * (0.88 * (1.0 - (-0.1 * bn).exp()) * (1.0 - (-7.5 * slip).exp()) + 0.04);
    let m = load * (1.0 / bn + 0.5 * slip / bn.sqrt() + 0.04);
    (bn, q, m, q / r - m)
}

#[test]
fn sinkage_carries_the_load_by_the_reference_quadrature() {
    let wheel = Wheel::paper();
    for preset in [
        Preset::Table1,
        Preset::DrySand,
        Preset::SandyLoam,
        Preset::LunarRegolith,
    ] {
        let soil = preset.soil().wong_reece.unwrap();
        let model = Model::WongReece(soil);
        for slip in [-0.3, 0.0, 0.1, 0.3, 0.9] {
            let z = model.sinkage_for_load(&wheel, LOAD, slip).unwrap();
            let fz = Reference::new(soil.params(), &wheel, z, slip).fz();
            assert!(
                (fz - LOAD).abs() < 1e-4 * LOAD,
                "{} slip {slip}: F_z({z}) = {fz}",
                preset.name()
            );
        }
    }
}

#[test]
fn cone_index_matches_brixius_by_hand_in_both_decompositions() {
    let soil = Preset::Table1.soil().cone_index.unwrap();
    let wheel = Wheel::paper();
    for slip in [0.0, 0.1, 0.3, 1.0] {
        let (bn, q, m, p) = brixius_by_hand(LOAD, slip);
        let got = soil.evaluate(&wheel, LOAD, slip);
        assert!((got.mobility_number - bn).abs() < 1e-9 * bn);
        assert!((got.torque_q - q).abs() < 1e-9 * q);
        assert!((got.resistance_m - m).abs() < 1e-9 * m);
        assert!((got.pull() - p).abs() < 1e-6);
        let force = got.reaction(Decomposition::ForceEquivalent, 0.2794, LOAD);
        assert!((force.traction - q / 0.2794).abs() < 1e-6);
        assert!((force.compaction - m).abs() < 1e-6 && force.residual_torque == 0.0);
        let torque = got.reaction(Decomposition::TorqueEquivalent, 0.2794, LOAD);
        assert!((torque.traction - p).abs() < 1e-6 && torque.compaction == 0.0);
        assert!((torque.residual_torque - m * 0.2794).abs() < 1e-6);
        // Both decompositions are the same system of forces.
        assert!((force.pull() - torque.pull()).abs() < 1e-6);
        assert!((force.spin_resistance(0.2794) - torque.spin_resistance(0.2794)).abs() < 1e-6);
    }
    // Deflection enters Bn through (1 + 5 delta / h).
    let soft = terramech::ConeIndexSoil::new(terramech::ConeIndexParams {
        deflection: 0.01625,
        ..*soil.params()
    })
    .unwrap();
    let ratio = soft.mobility_number(&wheel, LOAD) / soil.mobility_number(&wheel, LOAD);
    assert!((ratio - 1.5).abs() < 1e-12);
}

#[test]
fn cone_index_sinkage_is_the_soil_spring() {
    let model = Model::ConeIndex(
        Preset::Table1.soil().cone_index.unwrap(),
        Decomposition::ForceEquivalent,
    );
    let p = model
        .point(&Wheel::paper(), Support::Load(LOAD), 0.2)
        .unwrap();
    assert!((p.sinkage - LOAD / 116.18e3).abs() < 1e-12);
    assert_eq!(
        p.mobility_number
            .map(|bn| (bn - brixius_by_hand(LOAD, 0.2).0).abs() < 1e-9),
        Some(true)
    );
}

#[test]
fn slip_for_pull_inverts_the_pull_slip_relation() {
    let wheel = Wheel::paper();
    let model = table1_wong_reece();
    let Model::WongReece(soil) = model else {
        unreachable!()
    };
    for pull in [-100.0, 0.0, 150.0, 250.0] {
        let p = model
            .slip_for_pull(&wheel, Support::Load(LOAD), pull)
            .unwrap();
        let reference = Reference::new(soil.params(), &wheel, p.sinkage, p.slip);
        assert!(
            (reference.fx() - pull).abs() < 1e-3 * LOAD,
            "pull {pull}: {}",
            reference.fx()
        );
        assert!((reference.fz() - LOAD).abs() < 1e-4 * LOAD);
    }
    let ci = Model::ConeIndex(
        Preset::Table1.soil().cone_index.unwrap(),
        Decomposition::TorqueEquivalent,
    );
    let p = ci
        .slip_for_pull(&wheel, Support::Load(LOAD), 150.0)
        .unwrap();
    assert!((brixius_by_hand(LOAD, p.slip).3 - 150.0).abs() < 1e-6);
    match ci.slip_for_pull(&wheel, Support::Load(LOAD), 5000.0) {
        Err(SteadyError::PullUnreachable { max, .. }) => assert!(max < 5000.0),
        other => panic!("expected PullUnreachable, got {other:?}"),
    }
}

/// Eq. (19), written here.
fn motor(t_max: f64, omega: f64) -> f64 {
    (t_max * (50.0 - omega) / 20.0).clamp(0.0, t_max)
}

#[test]
fn single_wheel_steady_state_satisfies_eq_18_at_rest() {
    let wheel = Wheel::paper();
    let r = wheel.radius();
    let cone = Preset::Table1.soil().cone_index.unwrap();
    let cases = [
        (
            Model::ConeIndex(cone, Decomposition::ForceEquivalent),
            250.0,
            250.0,
        ),
        (
            Model::ConeIndex(cone, Decomposition::TorqueEquivalent),
            150.0,
            150.0,
        ),
    ];
    for (model, t_max, pull) in cases {
        let s = single_wheel_steady_state(
            &model,
            &wheel,
            Support::Load(LOAD),
            pull,
            &Actuation::paper(t_max).unwrap(),
        )
        .unwrap();
        let slip = 1.0 - s.vx / (r * s.omega);
        assert!((slip - s.point.slip).abs() < 1e-9);
        let (_, q, _, p) = brixius_by_hand(LOAD, slip);
        // m dv/dt = F_x - F_p and I domega/dt = T_a - Q vanish.
        assert!((p - pull).abs() < 1e-6, "pull {p}");
        assert!((motor(t_max, s.omega) - q).abs() < 1e-6, "torque {q}");
    }
    // Wong-Reece at a held sinkage, checked with the reference quadrature.
    let model = table1_wong_reece();
    let Model::WongReece(soil) = model else {
        unreachable!()
    };
    let z = 0.03;
    let s = single_wheel_steady_state(
        &model,
        &wheel,
        Support::Sinkage(z),
        150.0,
        &Actuation::paper(150.0).unwrap(),
    )
    .unwrap();
    let slip = 1.0 - s.vx / (r * s.omega);
    let reference = Reference::new(soil.params(), &wheel, z, slip);
    assert!(
        (reference.fx() - 150.0).abs() < 0.1,
        "F_x {}",
        reference.fx()
    );
    assert!(
        (motor(150.0, s.omega) - reference.torque()).abs() < 0.05,
        "T {}",
        reference.torque()
    );
}

#[test]
fn errors_name_the_problem() {
    let wheel = Wheel::paper();
    let snow = Model::WongReece(Preset::Snow.soil().wong_reece.unwrap());
    match snow.sinkage_for_load(&wheel, 1e6, 0.1) {
        Err(e @ SteadyError::CannotCarryLoad { .. }) => {
            assert!(e.to_string().contains("cannot carry"))
        }
        other => panic!("expected CannotCarryLoad, got {other:?}"),
    }
    for load in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        let err = snow.sinkage_for_load(&wheel, load, 0.1).unwrap_err();
        assert!(err.to_string().starts_with("load = "), "{err}");
    }
    assert!(
        snow.point(&wheel, Support::Load(LOAD), 1.5)
            .unwrap_err()
            .to_string()
            .starts_with("slip = 1.5")
    );
    let cone = Model::ConeIndex(
        Preset::Table1.soil().cone_index.unwrap(),
        Decomposition::ForceEquivalent,
    );
    // 150 N m cannot drive the wheel against 250 N of pull on this soil.
    let err = single_wheel_steady_state(
        &cone,
        &wheel,
        Support::Load(LOAD),
        250.0,
        &Actuation::paper(50.0).unwrap(),
    );
    assert!(
        matches!(err, Err(SteadyError::TorqueUnreachable { .. })),
        "{err:?}"
    );
}
