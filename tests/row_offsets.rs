//! What the telemetry reports as applied is what moved the bodies: a
//! braked wheel's spin changes by the torques the telemetry lists (the
//! user's brake and the soil's rows), whatever row carried them, and an
//! explicit wheel's momentum by the forces it lists.

use rapier_terramech::{ReactionComponent, SteppingStrategy};
use terramech::Wheel;
use testbed::rig::{INERTIA, LOAD, RADIUS, Rig, wong_reece};

/// A wheel rolling at 2 m/s and braked to slip -0.3 by a 60 N m brake:
/// over one step, I_y d(omega) equals dt times the brake plus the torque
/// of every row about the axle (traction and lateral at the contact point,
/// the residual torque), each as the telemetry reports it applied.
#[test]
fn a_braked_wheels_spin_changes_by_the_torques_the_telemetry_reports() {
    const DT: f32 = 1.0 / 60.0;
    let z0 = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, -0.3)
        .unwrap() as f32;
    let mut rig =
        Rig::new(wong_reece(), |w| w, DT, RADIUS - z0).strategy(SteppingStrategy::SingleSubstep);
    let (v, brake) = (2.0, -60.0);
    // Ten steps to settle into the soil, each restarted at the same motion.
    for _ in 0..10 {
        rig.set_velocity(v, v * (1.0 - 0.3) / RADIUS);
        rig.torque = brake;
        rig.step();
    }
    rig.set_velocity(v, v * (1.0 - 0.3) / RADIUS);
    let before = rig.omega();
    let centre = rig.world.physics.bodies[rig.body].translation();
    rig.step();
    let after = rig.omega();
    let t = rig.telemetry();
    assert!(t.in_contact && t.slip < -0.2, "{t:?}");
    let applied = |c: ReactionComponent| t.component(c).applied;
    let lever = t.contact_point_ws - centre;
    let lateral_ws = t.normal_ws.cross(t.forward_ws);
    let spin_axis = lateral_ws;
    let rim_force = t.forward_ws * applied(ReactionComponent::Traction)
        + lateral_ws * applied(ReactionComponent::Lateral);
    let residual = applied(ReactionComponent::ResidualTorque);
    let torque = brake + lever.cross(rim_force).dot(spin_axis) - residual;
    let expected = DT * torque;
    let got = INERTIA * (after - before);
    assert!(
        (got - expected).abs() < 0.01 * expected.abs(),
        "I d(omega) = {got} N m s, the reported torques give {expected} N m s \
         (brake {brake}, rows {}, T_rr {residual})",
        torque - brake + residual
    );
    // The residual torque is a large enough share that leaving it out
    // would fail the check above.
    assert!(
        residual.abs() * DT > 0.02 * expected.abs(),
        "T_rr {residual} N m"
    );
}

/// An explicit wheel's forces are applied as the telemetry reports them:
/// over one step, m dv and I d(omega) equal dt times the reported normal,
/// traction, compaction and residual torque, with gravity and the motor.
#[test]
fn an_explicit_wheels_momentum_changes_by_the_forces_the_telemetry_reports() {
    use rapier_terramech::ApplicationMode;
    use testbed::rig::{G, MASS};
    const DT: f32 = 1.0 / 60.0;
    let z0 = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, 0.2)
        .unwrap() as f32;
    let explicit = ApplicationMode::Explicit { damping_ratio: 0.0 };
    let mut rig = Rig::new(wong_reece(), |w| w.mode(explicit), DT, RADIUS - z0)
        .strategy(SteppingStrategy::SingleSubstep);
    let (v, drive) = (1.0, 150.0);
    rig.set_velocity(v, v / (1.0 - 0.2) / RADIUS);
    rig.torque = drive;
    let (vx, vz, omega) = (rig.vx(), rig.vz(), rig.omega());
    let centre = rig.world.physics.bodies[rig.body].translation();
    rig.step();
    let t = rig.telemetry();
    assert!(t.in_contact && t.slip > 0.1, "{t:?}");
    let applied = |c: ReactionComponent| t.component(c).applied;
    let (normal, traction) = (
        applied(ReactionComponent::Normal),
        applied(ReactionComponent::Traction),
    );
    let compaction = applied(ReactionComponent::Compaction);
    let residual = applied(ReactionComponent::ResidualTorque);
    let close = |got: f32, want: f32, what: &str| {
        assert!(
            (got - want).abs() < 0.01 * want.abs(),
            "{what}: {got} from the bodies, {want} from the telemetry"
        );
    };
    close(MASS * (rig.vz() - vz), DT * (normal - MASS * G), "m dv_z");
    close(
        MASS * (rig.vx() - vx),
        DT * (traction - compaction),
        "m dv_x",
    );
    // Traction and lateral act at the contact point, the rest at the
    // centre.
    let lever = t.contact_point_ws - centre;
    let lateral_ws = t.normal_ws.cross(t.forward_ws);
    let rim_force = t.forward_ws * traction + lateral_ws * applied(ReactionComponent::Lateral);
    let torque = drive + lever.cross(rim_force).dot(lateral_ws) - residual;
    close(INERTIA * (rig.omega() - omega), DT * torque, "I d(omega)");
}
