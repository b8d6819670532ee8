//! The contact pipeline: rigid contacts stay rigid, the user's hooks still
//! run, and wheels, soils and bodies come and go without a panic or a NaN.

use std::sync::atomic::{AtomicUsize, Ordering};

use rapier3d::prelude::*;
use testbed::rig::*;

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
    let rock = rig.world.physics.colliders.insert(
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

/// A rig that has rolled on the soil for half a second, sunk into it.
fn sunk_rig() -> Rig {
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS - 0.02);
    rig.torque = 100.0;
    for _ in 0..30 {
        rig.step();
    }
    assert!(rig.telemetry().in_contact);
    assert!(rig.height() < RADIUS - 0.02, "sunk to {}", rig.height());
    rig
}

/// Whether the wheel's collider has an active rigid contact with the
/// ground box (a wheel on soil has none: the plugin's hooks drop the pair).
fn rigid_contact(rig: &Rig) -> bool {
    let physics = &rig.world.physics;
    let wheel = physics.bodies[rig.body].colliders()[0];
    physics
        .narrow_phase
        .contact_pair(wheel, rig.ground)
        .is_some_and(|pair| pair.has_any_active_contact())
}

/// Unregisters the rig's wheel.
fn unregister(rig: &mut Rig) {
    let w = &mut rig.world;
    let plugin = w.plugin.as_mut().unwrap();
    plugin
        .wheels
        .remove(
            rig.wheel,
            &w.physics.colliders,
            &mut w.physics.bodies,
            &mut w.physics.impulse_joints,
        )
        .unwrap();
}

#[test]
fn an_unregistered_wheel_contacts_the_ground_rigidly_again() {
    let mut rig = sunk_rig();
    assert!(!rigid_contact(&rig));
    assert_eq!(rig.world.physics.impulse_joints.len(), 2);
    unregister(&mut rig);
    assert_eq!(rig.world.physics.impulse_joints.len(), 0);
    // The same wheel never registered, driven the same way on the same
    // box: where Rapier's rigid contact alone holds it.
    let mut plain = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, RADIUS);
    unregister(&mut plain);
    plain.torque = rig.torque;
    for _ in 0..60 {
        rig.step();
        plain.step();
    }
    // The rigid box pushes the sunk wheel out to where it holds the
    // plain one.
    assert!(rigid_contact(&rig));
    let (height, expected) = (rig.height(), plain.height());
    assert!(
        (height - expected).abs() < 1e-3,
        "centre at {height} m, Rapier alone holds it at {expected} m"
    );
}

#[test]
fn soil_removed_from_the_plugin_becomes_rigid_ground() {
    let mut rig = sunk_rig();
    let ground = rig.ground;
    rig.plugin_mut().soils.remove(ground);
    for _ in 0..30 {
        rig.step();
    }
    assert!(!rig.telemetry().in_contact);
    assert!(rigid_contact(&rig));
    let height = rig.height();
    assert!((height - RADIUS).abs() < 0.005, "centre at {height}");
}

#[test]
fn removing_the_wheels_body_from_rapier_does_not_panic() {
    let mut rig = sunk_rig();
    let physics = &mut rig.world.physics;
    physics.bodies.remove(
        rig.body,
        &mut physics.islands,
        &mut physics.colliders,
        &mut physics.impulse_joints,
        &mut physics.multibody_joints,
        true,
    );
    // The world steps on without the body (the rig's step would apply its
    // torque to the removed body).
    for _ in 0..30 {
        rig.world.step();
    }
    assert!(!rig.telemetry().in_contact);
    assert_eq!(rig.world.physics.impulse_joints.len(), 0);
}

#[test]
fn removing_the_soil_collider_from_rapier_lets_the_wheel_fall() {
    let mut rig = sunk_rig();
    let before = rig.height();
    let physics = &mut rig.world.physics;
    physics
        .colliders
        .remove(rig.ground, &mut physics.islands, &mut physics.bodies, true);
    for _ in 0..30 {
        rig.step();
    }
    assert!(!rig.telemetry().in_contact);
    // Nothing is left under it: half a second of free fall, 1.2 m.
    let fallen = before - rig.height();
    assert!((fallen - 0.5 * G * 0.25).abs() < 0.1, "fell {fallen} m");
}

#[test]
fn airborne_wheel_gets_no_constraint_and_spins_past_the_rapier_cap() {
    let mut rig = Rig::new(wong_reece(), |w| w, 1.0 / 60.0, 2.0);
    rig.world.physics.gravity = Vector::ZERO;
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
            .physics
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
    let normal = t.component(rapier_terramech::ReactionComponent::Normal);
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
