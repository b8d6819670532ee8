//! Faults at run time: every case ends with a finite world and forces
//! within the rows' bounds; the cases with an equilibrium check it against
//! the weight. (Wheels, soils and bodies removed mid-run, and an airborne
//! wheel, are in `pipeline.rs`.)

use rapier_terramech::{ApplicationMode, ReactionComponent, Regularization, WheelBuilder};
use rapier3d::prelude::*;
use terramech::{Model, Preset, PressureSinkage, WongReeceParams, WongReeceSoil};
use testbed::rig::{G, LOAD, MASS, RADIUS, Rig};
use testbed::rover::{Rover, RoverSpec};
use testbed::world::SoilWorld;

/// Every body's state finite, every wheel's telemetry finite with its
/// applied forces inside its bounds.
fn assert_sane(world: &SoilWorld, what: &str) {
    for (handle, body) in world.physics.bodies.iter() {
        let q = body.rotation();
        let finite = body.translation().is_finite()
            && [q.x, q.y, q.z, q.w].iter().all(|v| v.is_finite())
            && body.linvel().is_finite()
            && body.angvel().is_finite();
        assert!(finite, "{what}: body {handle:?} is not finite: {body:?}");
    }
    let Some(plugin) = &world.plugin else {
        return;
    };
    for (handle, wheel) in plugin.wheels.iter() {
        let t = wheel.telemetry();
        assert!(
            t.sinkage.is_finite() && t.slip.is_finite() && t.slip_angle.is_finite(),
            "{what}: wheel {handle:?} telemetry {t:?}"
        );
        for (k, c) in t.components.iter().enumerate() {
            let values = [c.desired, c.lower, c.upper, c.applied];
            assert!(
                values.iter().all(|v| v.is_finite()) && c.lower <= c.upper,
                "{what}: wheel {handle:?} component {k}: {c:?}"
            );
            let tol = 1e-3 * c.upper.abs().max(c.lower.abs()) + 1e-3;
            if !matches!(wheel.mode(), ApplicationMode::Explicit { .. }) {
                assert!(
                    c.applied >= c.lower - tol && c.applied <= c.upper + tol,
                    "{what}: wheel {handle:?} component {k} outside its bounds: {c:?}"
                );
            }
        }
    }
}

/// A rover on a level soil box of `preset` (Wong-Reece), heading +x.
fn rover_on(preset: Preset, pose: Pose, dt: f32) -> (SoilWorld, Rover) {
    let (world, rover, _) = rover_on_ground(preset, pose, dt);
    (world, rover)
}

/// [`rover_on`], with the soil collider.
fn rover_on_ground(preset: Preset, pose: Pose, dt: f32) -> (SoilWorld, Rover, ColliderHandle) {
    let model = Model::WongReece(preset.soil().wong_reece.unwrap());
    let (mut world, ground) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
    let rover = Rover::spawn_in(
        &mut world,
        pose,
        ApplicationMode::Implicit,
        Regularization::ALL,
    );
    (world, rover, ground)
}

fn run(world: &mut SoilWorld, rover: &Rover, torque: f32, steps: usize, what: &str) {
    for _ in 0..steps {
        rover.drive(&mut world.physics.bodies, [torque; 4]);
        world.step();
        assert_sane(world, what);
    }
}

fn rover_weight() -> f32 {
    let spec = RoverSpec::default();
    (spec.chassis_mass + 4.0 * spec.wheel_mass) * G
}

fn total_normal(world: &SoilWorld) -> f32 {
    world
        .plugin
        .as_ref()
        .unwrap()
        .wheels
        .iter()
        .map(|(_, w)| w.telemetry().component(ReactionComponent::Normal).applied)
        .sum()
}

#[test]
fn rover_upside_down_comes_to_rest() {
    let flipped = Pose::from_parts(
        Vector::new(0.0, 0.0, 1.2),
        Rotation::from_axis_angle(Vector::X, std::f32::consts::PI),
    );
    let (mut world, rover) = rover_on(Preset::DrySand, flipped, 1.0 / 60.0);
    run(&mut world, &rover, 50.0, 240, "upside down");
    let chassis = &world.physics.bodies[rover.chassis];
    assert!(chassis.linvel().length() < 0.05, "{:?}", chassis.linvel());
    let up = chassis.rotation() * Vector::Z;
    assert!(up.z < -0.9, "the rover righted itself: up {up:?}");
}

#[test]
fn wheel_buried_just_past_its_axle_is_clamped_and_reported() {
    assert_buried_wheel_is_clamped_or_out_of_reach(1.01 * RADIUS);
}

#[test]
fn wheel_buried_to_one_and_a_half_radii_is_clamped_and_reported() {
    assert_buried_wheel_is_clamped_or_out_of_reach(1.5 * RADIUS);
}

#[test]
fn wheel_buried_out_of_the_searchs_reach_has_no_contact() {
    assert_buried_wheel_is_clamped_or_out_of_reach(2.5 * RADIUS);
}

fn assert_buried_wheel_is_clamped_or_out_of_reach(depth: f32) {
    // The centre `depth - r` below the surface: sinkage `depth`.
    let mut rig = Rig::new(
        testbed::rig::wong_reece(),
        |w| w,
        1.0 / 60.0,
        RADIUS - depth,
    );
    rig.torque = 100.0;
    for _ in 0..120 {
        rig.step();
        assert_sane(&rig.world, &format!("buried {depth} m"));
    }
    let t = rig.telemetry();
    if depth <= 2.0 * RADIUS {
        assert!(t.in_contact && t.clamped, "depth {depth}: {t:?}");
        // The model is held at the axle: the desired normal is F_n(r).
        let at_axle = testbed::rig::wong_reece()
            .point(
                &terramech::Wheel::paper(),
                terramech::Support::Sinkage(f64::from(RADIUS)),
                f64::from(t.slip),
            )
            .unwrap()
            .fz as f32;
        let desired = t.component(ReactionComponent::Normal).desired;
        assert!(
            (desired - at_axle).abs() <= 1e-3 * at_axle,
            "depth {depth}: desired normal {desired} vs F_n(r) {at_axle}"
        );
        // Yield-only soil: the buried wheel neither sinks further nor
        // pops out.
        let vz = rig.world.physics.bodies[rig.body].linvel().z;
        assert!(vz.abs() < 0.01, "depth {depth}: v_z {vz}");
    } else {
        // Out of reach of the search (the centre more than r below the
        // surface): no soil contact, and nothing non-finite.
        assert!(!t.in_contact, "depth {depth}: {t:?}");
    }
}

#[test]
fn wheel_rides_a_sand_filled_trailer_and_loads_it_with_its_weight() {
    let mut world = SoilWorld::new(1.0 / 60.0, true);
    world.physics.colliders.insert(
        ColliderBuilder::cuboid(500.0, 50.0, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .friction(0.0),
    );
    // The trailer: a 200 kg box on a frictionless floor, pulled along +x,
    // its top (z = 0.4) filled with sand.
    let trailer = world
        .physics
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.2)));
    let bed = world.physics.colliders.insert_with_parent(
        ColliderBuilder::cuboid(2.0, 1.0, 0.2)
            .mass(200.0)
            .friction(0.0),
        trailer,
        &mut world.physics.bodies,
    );
    let wheel_body = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.4 + RADIUS - 0.01))
            .enabled_rotations(false, true, false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                MASS,
                Vector::new(1.0, 0.6245, 1.0),
            )),
    );
    let wheel_collider = world.physics.colliders.insert_with_parent(
        ColliderBuilder::ball(RADIUS).density(0.0),
        wheel_body,
        &mut world.physics.bodies,
    );
    let plugin = world.plugin.as_mut().unwrap();
    plugin.soils.insert(
        bed,
        Model::WongReece(Preset::DrySand.soil().wong_reece.unwrap()),
    );
    let wheel = WheelBuilder::new(wheel_collider, RADIUS, 0.25)
        .build()
        .unwrap();
    let wheel = plugin.wheels.insert(
        wheel,
        &mut world.physics.colliders,
        &mut world.physics.bodies,
    );
    for _ in 0..240 {
        let t = &mut world.physics.bodies[trailer];
        t.reset_forces(true);
        t.add_force(Vector::new(600.0, 0.0, 0.0), true);
        world.step();
        assert_sane(&world, "trailer");
    }
    let (t, w) = (
        &world.physics.bodies[trailer],
        &world.physics.bodies[wheel_body],
    );
    // Carried along: the wheel keeps the trailer's speed (600 N over
    // 316 kg for 4 s, 7.6 m/s) and its place on the bed.
    let expected = 600.0 / (200.0 + MASS) * 4.0;
    assert!(
        (t.linvel().x - expected).abs() < 0.05 * expected,
        "trailer {} vs {expected}",
        t.linvel().x
    );
    assert!(
        (w.linvel().x - t.linvel().x).abs() < 0.02 * expected,
        "wheel {} vs trailer {}",
        w.linvel().x,
        t.linvel().x
    );
    let normal = *world
        .plugin
        .as_ref()
        .unwrap()
        .wheels
        .get(wheel)
        .unwrap()
        .telemetry();
    let applied = normal.component(ReactionComponent::Normal).applied;
    assert!(
        (applied - LOAD as f32).abs() < 0.02 * LOAD as f32,
        "normal {applied} vs the wheel's weight {LOAD}"
    );
}

#[test]
fn rover_at_50_m_per_s_slows_down_without_blowing_up() {
    let (mut world, rover) = rover_on(Preset::DrySand, Pose::IDENTITY, 1.0 / 60.0);
    run(&mut world, &rover, 0.0, 60, "settling");
    for body in std::iter::once(rover.chassis).chain(rover.wheel_bodies) {
        world.physics.bodies[body].set_linvel(Vector::new(50.0, 0.0, 0.0), true);
    }
    for wheel in rover.wheel_bodies {
        world.physics.bodies[wheel].set_angvel(Vector::new(0.0, 50.0 / RADIUS, 0.0), true);
    }
    let mut previous = 50.0;
    for _ in 0..300 {
        run(&mut world, &rover, 0.0, 1, "50 m/s");
        let v = world.physics.bodies[rover.chassis].linvel().length();
        assert!(v <= previous + 0.05, "sped up from {previous} to {v} m/s");
        previous = previous.min(v);
    }
    assert!(previous < 50.0, "soil gave no resistance");
}

#[test]
fn rover_settles_at_a_0_1_ms_timestep() {
    assert_rover_settles(1e-4);
}

#[test]
fn rover_settles_at_a_1_ms_timestep() {
    assert_rover_settles(1e-3);
}

#[test]
fn rover_settles_at_a_60_hz_timestep() {
    assert_rover_settles(1.0 / 60.0);
}

#[test]
fn rover_settles_at_a_50_ms_timestep() {
    assert_rover_settles(0.05);
}

fn assert_rover_settles(dt: f32) {
    let (mut world, rover) = rover_on(Preset::DrySand, Pose::IDENTITY, dt);
    let steps = (3.0 / dt) as usize;
    run(&mut world, &rover, 0.0, steps, &format!("dt {dt}"));
    let normal = total_normal(&world);
    let weight = rover_weight();
    assert!(
        (normal - weight).abs() < 0.05 * weight,
        "dt {dt}: soil carries {normal} N of {weight} N"
    );
}

#[test]
fn rover_sinks_to_its_belly_in_snow() {
    // Snow bears a few hundred newtons per wheel near the axle: the rover
    // sinks until its belly (5 cm below the axles) rests on the snow.
    let (mut world, rover) = rover_on(Preset::Snow, Pose::IDENTITY, 1.0 / 60.0);
    run(&mut world, &rover, 0.0, 240, "snow");
    let chassis = &world.physics.bodies[rover.chassis];
    assert!(chassis.linvel().length() < 0.05, "{:?}", chassis.linvel());
    let plugin = world.plugin.as_ref().unwrap();
    for (_, wheel) in plugin.wheels.iter() {
        let t = wheel.telemetry();
        assert!(t.in_contact && t.sinkage > RADIUS - 0.06, "{t:?}");
    }
    assert!(total_normal(&world) < 0.8 * rover_weight());
}

#[test]
fn nearly_rigid_soil_carries_the_rover_at_almost_no_sinkage() {
    let hard = WongReeceSoil::new(WongReeceParams {
        pressure: PressureSinkage::Bekker {
            bekker_kc: 0.0,
            bekker_kphi: 1e10,
        },
        ..*Preset::HeavyClay.soil().wong_reece.unwrap().params()
    })
    .unwrap();
    let (mut world, rover, ground) = rover_on_ground(Preset::DrySand, Pose::IDENTITY, 1.0 / 60.0);
    world
        .plugin
        .as_mut()
        .unwrap()
        .soils
        .insert(ground, Model::WongReece(hard));
    // The soil's bound is meganewtons: the normal row must not launch the
    // rover.
    let start = world.physics.bodies[rover.chassis].translation().z;
    let mut highest = start;
    for _ in 0..240 {
        run(&mut world, &rover, 0.0, 1, "hard soil");
        highest = highest.max(world.physics.bodies[rover.chassis].translation().z);
    }
    assert!(
        highest < start + 0.005,
        "the chassis rose {} m",
        highest - start
    );
    let normal = total_normal(&world);
    let weight = rover_weight();
    assert!(
        (normal - weight).abs() < 0.05 * weight,
        "soil carries {normal} N of {weight} N"
    );
    let plugin = world.plugin.as_ref().unwrap();
    for (_, wheel) in plugin.wheels.iter() {
        let sinkage = wheel.telemetry().sinkage;
        assert!(sinkage < 0.005, "sinkage {sinkage} m");
    }
}

#[test]
fn zero_torque_keeps_the_rover_finite_and_at_rest() {
    assert_torque_keeps_the_rover_finite(0.0);
}

#[test]
fn a_huge_forward_torque_keeps_the_rover_finite() {
    assert_torque_keeps_the_rover_finite(1e6);
}

#[test]
fn a_huge_reverse_torque_keeps_the_rover_finite() {
    assert_torque_keeps_the_rover_finite(-1e6);
}

fn assert_torque_keeps_the_rover_finite(torque: f32) {
    let (mut world, rover) = rover_on(Preset::DrySand, Pose::IDENTITY, 1.0 / 60.0);
    run(&mut world, &rover, torque, 180, &format!("torque {torque}"));
    let plugin = world.plugin.as_ref().unwrap();
    for (_, wheel) in plugin.wheels.iter() {
        let slip = wheel.telemetry().slip;
        assert!((-1.0..=1.0).contains(&slip), "torque {torque}: slip {slip}");
    }
    if torque == 0.0 {
        let v = world.physics.bodies[rover.chassis].linvel().length();
        assert!(v < 0.01, "an undriven rover moves at {v} m/s");
    }
}
