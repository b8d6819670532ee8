//! The contact pipeline: rigid contacts stay rigid, the user's hooks still
//! run, and wheels, soils and bodies come and go without a panic or a NaN.

use std::sync::atomic::{AtomicUsize, Ordering};

use rapier3d::prelude::*;
use terramech_workspace::rig::*;

struct CountingHooks(AtomicUsize);

impl PhysicsHooks for CountingHooks {
    fn filter_contact_pair(&self, _: &PairFilterContext) -> Option<SolverFlags> {
        self.0.fetch_add(1, Ordering::Relaxed);
        Some(SolverFlags::COMPUTE_IMPULSES)
    }
}

#[test]
fn wheel_on_a_rock_that_is_not_soil_contacts_rigidly_and_user_hooks_run() {
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS + 0.6);
    // A rock on the ground, rigid, under the wheel; the user hooks it.
    let rock = rig.world.colliders.insert(
        ColliderBuilder::cuboid(1.0, 1.0, 0.25)
            .translation(Vector::new(0.0, 0.0, 0.25))
            .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS),
    );
    let hooks = CountingHooks(AtomicUsize::new(0));
    for _ in 0..120 {
        rig.step_with_hooks(&hooks);
    }
    // Resting on the rock's top at z = 0.5: no sinkage into it.
    let height = rig.height();
    assert!((height - (0.5 + RADIUS)).abs() < 0.01, "centre at {height}");
    assert!(!rig.telemetry().in_contact, "the rock is not soil");
    assert!(
        hooks.0.load(Ordering::Relaxed) > 0,
        "the user's hooks never ran"
    );
    let _ = rock;
}

#[test]
fn wheels_soils_and_bodies_removed_mid_run_do_not_panic() {
    // Removing the wheel registration: rigid contact again.
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - 0.02);
    rig.torque = 100.0;
    for _ in 0..30 {
        rig.step();
    }
    assert!(rig.telemetry().in_contact);
    let joints_before = rig.world.impulse_joints.len();
    assert_eq!(joints_before, 2);
    let w = &mut rig.world;
    let plugin = w.plugin.as_mut().unwrap();
    plugin
        .wheels
        .remove(rig.wheel, &mut w.impulse_joints)
        .unwrap();
    assert_eq!(rig.world.impulse_joints.len(), 0);
    for _ in 0..30 {
        rig.step();
    }
    assert!(rig.vx().is_finite() && rig.height().is_finite());

    // Removing the soil under a wheel: the wheel falls onto the rigid ground.
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - 0.02);
    for _ in 0..30 {
        rig.step();
    }
    let ground = rig.ground;
    rig.plugin_mut().soils.remove(ground);
    for _ in 0..30 {
        rig.step();
    }
    assert!(!rig.telemetry().in_contact && rig.height().is_finite());

    // Removing the wheel's body (and with it the joints) from Rapier.
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - 0.02);
    for _ in 0..30 {
        rig.step();
    }
    rig.world.bodies.remove(
        rig.body,
        &mut rig.world.islands,
        &mut rig.world.colliders,
        &mut rig.world.impulse_joints,
        &mut rig.world.multibody_joints,
        true,
    );
    // The world steps on without the body (the rig's step would apply its
    // torque to the removed body).
    for _ in 0..30 {
        rig.world.step();
    }
    assert!(!rig.telemetry().in_contact);

    // Removing the soil collider itself from Rapier.
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - 0.02);
    for _ in 0..30 {
        rig.step();
    }
    rig.world.colliders.remove(
        rig.ground,
        &mut rig.world.islands,
        &mut rig.world.bodies,
        true,
    );
    for _ in 0..30 {
        rig.step();
    }
    assert!(!rig.telemetry().in_contact && rig.height().is_finite());
}

#[test]
fn airborne_wheel_gets_no_constraint_and_spins_past_the_rapier_cap() {
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, 2.0);
    rig.world.gravity = Vector::ZERO;
    rig.torque = 50.0;
    for _ in 0..60 {
        rig.step();
    }
    assert!(!rig.telemetry().in_contact);
    // 1 s at 50 N m on 0.6245 kg m^2: 80 rad/s, past (pi/4)/dt = 47 rad/s.
    let omega = rig.omega();
    assert!((omega - 50.0 / INERTIA).abs() < 0.5, "omega {omega}");
    assert!(
        rig.world
            .impulse_joints
            .iter()
            .all(|(_, j)| !j.data.is_enabled())
    );
}

#[test]
fn telemetry_reports_bounds_and_the_applied_normal() {
    let z0 = wong_reece()
        .sinkage_for_load(&terramech::Wheel::paper(), LOAD, 0.0)
        .unwrap() as f32;
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - z0);
    for _ in 0..60 {
        rig.step();
    }
    let t = rig.telemetry();
    let normal = t.component(rapier_terramech::Component::Normal);
    assert!(t.in_contact && t.soil == Some(rig.ground));
    assert_eq!(normal.lower, 0.0);
    assert!(normal.upper >= normal.applied);
    // At rest the wheel carries its weight.
    assert!(
        (normal.applied - MASS * G).abs() < 0.01 * MASS * G,
        "normal {}",
        normal.applied
    );
    assert!((t.normal_ws - Vector::Z).length() < 1e-5);
}

#[test]
fn wheel_lying_flat_is_still_carried_by_the_soil() {
    // Axle along the soil normal: the wheel has no rolling direction.
    let mut rig = Rig::new(
        wong_reece(),
        |w| w.axle(Vector::Z),
        1.0 / 60.0,
        RADIUS + 0.05,
    );
    for _ in 0..180 {
        rig.step();
    }
    assert!(rig.telemetry().in_contact);
    let height = rig.height();
    assert!(height > 0.0 && height < RADIUS, "centre at {height}");
    assert!(rig.vz().abs() < 1e-3, "still moving at {}", rig.vz());
}
