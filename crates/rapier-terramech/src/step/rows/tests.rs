use terramech::{GroundReaction, Slip};

use super::normal::*;
use super::row::*;
use super::*;
use terramech::{Bearing, PlasticBearing};
use terramech::{ContactAnswer, ElasticBearing};

pub(crate) fn evaluation(normal: f64) -> Evaluation {
    Evaluation {
        sinkage: 0.05,
        slip: Slip {
            ratio: 0.0,
            direction: 1.0,
        },
        slip_angle: 0.0,
        clamped: false,
        soil: ContactAnswer {
            desired: GroundReaction {
                normal,
                traction: 300.0,
                compaction: 120.0,
                residual_torque: 4.0,
            },
            full_slip: GroundReaction {
                normal,
                traction: 900.0,
                compaction: 150.0,
                residual_torque: 9.0,
            },
            bearing: Bearing::Plastic(plastic_at(normal)),
            lateral: -250.0,
            lateral_capacity: 800.0,
            mobility_number: None,
            tangent_stiffness: 2.0e5,
        },
    }
}

/// A plastic soil bearing `force` at 5 cm: k = 2 F / z, c = 400 N s/m,
/// l = 0.1 m.
fn plastic_at(force: f64) -> PlasticBearing {
    PlasticBearing {
        force,
        exponent: 1.0,
        stiffness: 2.0 * force / 0.05,
        rate_damping: 400.0,
        relaxation_length: 0.1,
    }
}

/// A step before that carried 500 N, sinking 1 mm in 10 ms, on Earth.
const PREVIOUS: PreviousStep = PreviousStep {
    normal: 500.0,
    law_normal: 500.0,
    normal_at_bound: false,
    sinkage: 0.049,
    dt: 0.01,
    gravity: 9.81,
    memory: YieldMemory {
        yield_sinkage: 0.049,
        hard: false,
    },
};

fn run(e: &Evaluation, k: &Kinematics, substep_dt: f32) -> Rows {
    rows(
        e,
        k,
        Regularization::default(),
        &TerramechSettings::default(),
        substep_dt,
        &PREVIOUS,
    )
}

/// The rows of an implicit wheel on [`evaluation`]`(500.0)`, 4 ms substeps.
fn implicit(k: &Kinematics, reg: Regularization) -> Rows {
    rows(
        &evaluation(500.0),
        k,
        reg,
        &TerramechSettings::default(),
        0.004,
        &PREVIOUS,
    )
}

pub(crate) fn at(u_forward: f32, rim_speed: f32) -> Kinematics {
    Kinematics {
        u_forward,
        u_traction: u_forward - rim_speed,
        mass: 20.0,
        ..Kinematics::default()
    }
}

#[test]
fn the_offset_makes_asymmetric_bounds_exact() {
    let row = Row {
        lower: 0.0,
        upper: 10.0,
        ..Row::default()
    };
    let (offset, half) = row.split();
    assert_eq!((offset - half, offset + half), (row.lower, row.upper));
}

#[test]
fn the_normal_bound_follows_the_force_of_the_step_before() {
    let mut k = at(0.0, 0.0);
    k.u_normal = -1.0;
    let dt = 0.01;
    let soft = run(&evaluation(500.0), &k, dt);
    // Soft: F_n plus (c + k h) s, c = 400 N s/m, k h = 2e4 * 0.01, s = 0.1 m/s.
    assert!((soft.rows[0].upper - 560.0).abs() < 1e-3);
    let rigid = run(&evaluation(1e7), &k, dt);
    // Twice the 500 N of the step before, plus what holds the 20 kg
    // wheel and stops its approach at 1 m/s within 10 ms.
    let cap = 2.0 * 500.0 + 20.0 * (PREVIOUS.gravity + 1.0 / dt);
    let normal = rigid.rows[0];
    assert!((normal.upper - cap).abs() < 1e-3 * cap, "{normal:?}");
    assert_eq!(normal.lower, 0.0);
}

#[test]
fn a_plastic_soil_holds_a_wheel_at_rest_and_resists_its_sinking() {
    let e = evaluation(500.0);
    let h = 0.004;
    let r = run(&e, &at(0.0, 0.0), h);
    // Hard (no rise), up to F_n plus (c + k h) s: c = 400 N s/m,
    // k h = 2e4 * 0.004, s = 1 mm in 10 ms.
    let upper = 500.0 + (400.0 + 2.0e4 * 0.004) * 0.1;
    let normal = r.rows[0];
    assert_eq!(
        (normal.lower, normal.damping, normal.target),
        (0.0, 0.0, 0.0)
    );
    assert!((normal.upper - upper).abs() < 1e-3, "{normal:?}");
}

#[test]
fn the_soil_yields_by_its_rate_law_and_the_solvers_residual_is_taken_back() {
    // The wheel is at 50 mm; the soil had yielded to 49 mm, where it
    // bears F_n(49 mm) = 500 (49 / 50)^1 = 490 N (exponent 1 here).
    let e = evaluation(500.0);
    let h = 0.004;
    let after = |normal: f32, yield_sinkage: f32, hard: bool| {
        let previous = PreviousStep {
            normal,
            memory: YieldMemory {
                yield_sinkage,
                hard,
            },
            ..PREVIOUS
        };
        let settings = TerramechSettings::default();
        rows(
            &e,
            &at(0.0, 0.0),
            Regularization::default(),
            &settings,
            h,
            &previous,
        )
    };
    let rise = |r: &Rows| r.rows[0].target * YIELD_CORRECTION_SUBSTEPS * h;
    // 400 N is under the 490 N it bears: it did not yield, and the
    // millimetre the wheel went down is taken back.
    let held = after(400.0, 0.049, true);
    assert_eq!(held.memory.yield_sinkage, 0.049);
    assert!((rise(&held) - 0.001).abs() < 1e-7, "{held:?}");
    // 520 N yields it at (520 - 490) / (c + k dt) = 30 / (400 + 2e4 *
    // 0.01) m/s for the step's 10 ms: 0.5 mm.
    let yielded = after(520.0, 0.049, true);
    let expected = 0.049 + 30.0 / 600.0 * 0.01;
    assert!((yielded.memory.yield_sinkage - expected).abs() < 1e-7);
    assert!((rise(&yielded) - (0.05 - expected)).abs() < 1e-7);
    // More force yields it no deeper than the wheel went.
    let pressed = after(2000.0, 0.049, true);
    assert_eq!(
        (pressed.memory.yield_sinkage, pressed.rows[0].target),
        (0.05, 0.0)
    );
    // A wheel above what the soil had yielded to is not pushed further up.
    let above = after(400.0, 0.06, true);
    assert_eq!(
        (above.memory.yield_sinkage, above.rows[0].target),
        (0.05, 0.0)
    );
    // After a rolling (damped) row the wheel's sinkage is the soil's.
    let rolled = after(400.0, 0.049, false);
    assert_eq!(
        (rolled.memory.yield_sinkage, rolled.rows[0].target),
        (0.05, 0.0)
    );
    assert!(rolled.memory.hard);
}

#[test]
fn a_rolling_wheel_climbs_towards_the_sinkage_that_carries_its_load() {
    let e = evaluation(500.0);
    let (h, v) = (0.004f32, 2.0f32);
    let r = run(&e, &at(v, v), h);
    let bearing = r.rows[0];
    // F(u) = F_n - D u with D = k l / v + k h, through the offset:
    // offset + motor = offset - D (u - t).
    let k = 2.0 * 500.0 / 0.05;
    let d = k * 0.1 / f64::from(v) + k * f64::from(h);
    assert!(
        (f64::from(bearing.damping) - d).abs() < 1e-3 * d,
        "{bearing:?}"
    );
    let offset = f64::from(bearing.upper) / 2.0;
    let force_at = |u: f64| offset - f64::from(bearing.damping) * (u - f64::from(bearing.target));
    assert!((force_at(0.0) - 500.0).abs() < 1e-2);
    // Carrying 400 N it climbs at (F_n - F) / D.
    let climb = (500.0 - 400.0) / d;
    assert!((force_at(climb) - 400.0).abs() < 1e-2);
}

#[test]
fn hard_rows_are_bounded_by_the_desired_values() {
    let r = implicit(&at(1.0, 1.2), Regularization::default());
    for (component, bound) in [(1, 300.0), (2, 120.0), (3, 4.0)] {
        assert_eq!(r.rows[component], Row::hard_symmetric(bound), "{component}");
    }
}

#[test]
fn regularized_rows_follow_eq_17() {
    let k = at(2.0, 2.5);
    let r = implicit(&k, Regularization::ALL);
    let traction = r.rows[ReactionComponent::Traction as usize];
    assert_eq!((traction.lower, traction.upper), (-900.0, 900.0));
    // d = lambda_D / |u|, u the contact point's speed (-0.5 m/s).
    assert!((traction.damping - 300.0 / 0.5).abs() < 1e-3);
    let compaction = r.rows[ReactionComponent::Compaction as usize];
    assert!((compaction.damping - 120.0 / 2.0).abs() < 1e-4);
    // At rest the damping stops growing at the floor.
    let rest = implicit(&at(0.0, 0.0), Regularization::ALL);
    assert!((rest.rows[1].damping - 300.0 / 0.01).abs() < 1e-1);
}

#[test]
fn a_wheel_at_rest_holds_its_lateral_capacity_and_a_rolling_one_shears() {
    let lateral = ReactionComponent::Lateral as usize;
    for reg in [Regularization::default(), Regularization::NONE] {
        let rest = implicit(&at(0.0, 0.0), reg);
        assert_eq!(rest.rows[lateral], Row::hard_symmetric(800.0));
    }
    // Rolling at 1 m/s, the rim sliding sideways at 0.1 m/s.
    let mut k = at(1.0, 1.0);
    k.u_lateral = 0.1;
    k.u_rim_lateral = 0.1;
    let hard = implicit(&k, Regularization::NONE);
    assert_eq!(hard.rows[lateral], Row::hard_symmetric(250.0));
    // Regularized: bounded by the capacity, and at the step-start rim
    // speed the row's force -d u along -lateral is the model's 250 N
    // against the slip.
    let row = implicit(&k, Regularization::default()).rows[lateral];
    assert_eq!((row.lower, row.upper, row.target), (-800.0, 800.0, 0.0));
    let along_lateral = -(-row.damping * -k.u_rim_lateral);
    assert!((along_lateral + 250.0).abs() < 1e-3, "{row:?}");
    assert_eq!(hard.lateral_desired, -250.0);
}

#[test]
fn a_braked_wheels_residual_torque_turns_it_with_its_spin() {
    // A braked wheel rolling forward: the shear pulls the rim forward,
    // T_rr < 0 turns the wheel with its spin, which a hard row holding
    // the spin would resist.
    let mut e = evaluation(500.0);
    e.soil.desired.traction = -300.0;
    e.soil.desired.residual_torque = -4.0;
    let mut k = at(2.0, 1.5);
    k.spin = 1.5 / 0.3;
    for reg in [Regularization::NONE, Regularization::ALL] {
        let r = rows(&e, &k, reg, &TerramechSettings::default(), 0.004, &PREVIOUS);
        let torque = r.rows[ReactionComponent::ResidualTorque as usize];
        assert_eq!(torque, Row::fixed(-4.0), "{reg:?}");
        // The traction opposes the contact point's forward slip, as its
        // sign does: a resisting row.
        let traction = r.rows[ReactionComponent::Traction as usize];
        assert_eq!(traction.lower, -traction.upper);
    }
    // A driven wheel's T_rr resists the spin: the symmetric row.
    let mut k = at(1.0, 1.5);
    k.spin = 1.5 / 0.3;
    let r = implicit(&k, Regularization::NONE);
    assert_eq!(
        r.rows[ReactionComponent::ResidualTorque as usize],
        Row::hard_symmetric(4.0)
    );
}

#[test]
fn a_spring_normal_row_shifts_its_target_by_the_offset() {
    let mut e = evaluation(500.0);
    e.soil.bearing = Bearing::Elastic(ElasticBearing {
        upper: 1000.0,
        damping: 50.0,
        rest_speed: 0.2,
    });
    let r = run(&e, &at(0.0, 0.0), 0.004);
    // -D (u - u_R) - c = -D (u - (u_R - c / D)) with c = 500.
    let normal = r.rows[0];
    assert!((normal.target - (0.2 - 500.0 / 50.0)).abs() < 1e-5);
}

/// A wheel the soil carried with 500 N in the step before, where the law
/// at its sinkage bore 2000 N (rolled onto firmer soil), meets a quarter
/// of the law's compaction resistance; one the law carried, all of it; on
/// an elastic soil, all of it whatever carried it.
#[test]
fn the_compaction_follows_the_part_of_the_law_that_carries_the_wheel() {
    let bound = |e: &Evaluation, law_normal: f32| {
        let previous = PreviousStep {
            law_normal,
            ..PREVIOUS
        };
        let r = rows(
            e,
            &at(1.0, 1.0),
            Regularization::NONE,
            &TerramechSettings::default(),
            0.004,
            &previous,
        );
        r.rows[ReactionComponent::Compaction as usize].upper
    };
    let e = evaluation(2000.0);
    assert!((bound(&e, 2000.0) - 0.25 * 120.0).abs() < 1e-4);
    assert!((bound(&e, 500.0) - 120.0).abs() < 1e-4);
    let mut elastic = e;
    elastic.soil.bearing = Bearing::Elastic(ElasticBearing {
        upper: 4000.0,
        damping: 100.0,
        rest_speed: 0.0,
    });
    assert!((bound(&elastic, 2000.0) - 120.0).abs() < 1e-4);
}
