//! Sinkage: the static sinkage under a slowly applied load, a dropped
//! wheel settling, and the sinkage on a slope.

use rapier_terramech::{Terramech, WheelBuilder};
use rapier3d::prelude::*;
use terramech::{Decomposition, Model, Preset, Wheel};
use testbed::rig::*;

#[test]
fn slowly_loaded_wheel_sinks_to_the_equilibrium_sinkage_at_1ms() {
    assert_slow_load_reaches_equilibrium(0.001);
}

#[test]
fn slowly_loaded_wheel_sinks_to_the_equilibrium_sinkage_at_60hz() {
    assert_slow_load_reaches_equilibrium(1.0 / 60.0);
}

fn assert_slow_load_reaches_equilibrium(dt: f32) {
    let expected = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, 0.0)
        .unwrap();
    // At rest, touching the surface: the soil carries a shallow wheel
    // from its first millimetre.
    let mut rig = Rig::new(wong_reece(), |w| w, dt, RADIUS);
    // Gravity ramps from 0 to g over 4 s, then holds for 1 s.
    let steps = (5.0 / dt) as usize;
    for k in 0..steps {
        let t = k as f32 * dt;
        rig.world.physics.gravity = Vector::new(0.0, 0.0, -G * (t / 4.0).min(1.0));
        rig.step();
    }
    let z = f64::from(rig.telemetry().sinkage);
    assert!(
        (z - expected).abs() < 0.01 * expected,
        "dt {dt}: sinkage {z} vs {expected}"
    );
    let normal = rig
        .telemetry()
        .component(rapier_terramech::ReactionComponent::Normal)
        .applied;
    assert!(
        (f64::from(normal) - LOAD).abs() < 0.01 * LOAD,
        "dt {dt}: normal {normal}"
    );
}

#[test]
fn dropped_wheel_settles_without_oscillation_or_creep_at_1ms() {
    assert_drop_settles(0.001);
}

#[test]
fn dropped_wheel_settles_without_oscillation_or_creep_at_60hz() {
    assert_drop_settles(1.0 / 60.0);
}

fn assert_drop_settles(dt: f32) {
    let mut rig = Rig::new(wong_reece(), |w| w, dt, RADIUS + 0.05);
    let mut heights = Vec::new();
    let mut max_rise = 0.0f32;
    for _ in 0..(3.0 / dt) as usize {
        rig.step();
        if rig.telemetry().in_contact {
            max_rise = max_rise.max(rig.vz());
        }
        heights.push(rig.height());
    }
    // The soil only yields: the wheel never bounces back up.
    assert!(max_rise < 1e-3, "dt {dt}: rose at {max_rise} m/s");
    let last_second = &heights[heights.len() - (1.0 / dt) as usize..];
    let creep = last_second.first().unwrap() - last_second.last().unwrap();
    assert!(
        creep.abs() < 1e-5,
        "dt {dt}: crept {creep} m in the last second"
    );
    let sinkage = f64::from(rig.telemetry().sinkage);
    let static_z = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, 0.0)
        .unwrap();
    // A drop overshoots the static sinkage, since the soil never springs back.
    assert!(
        sinkage > static_z && sinkage < 3.0 * static_z,
        "dt {dt}: {sinkage} vs static {static_z}"
    );
}

#[test]
fn cone_index_soil_spring_returns_to_w_over_kz() {
    let mut rig = Rig::new(
        cone_index(Decomposition::ForceEquivalent),
        |w| w,
        1.0 / 60.0,
        RADIUS + 0.02,
    );
    for _ in 0..300 {
        rig.step();
    }
    let expected = LOAD / 116.18e3;
    let z = f64::from(rig.telemetry().sinkage);
    assert!(
        (z - expected).abs() < 0.01 * expected,
        "sinkage {z} vs W/k_z {expected}"
    );
}

#[test]
fn sinkage_on_a_15_degree_slope_is_along_the_slope_normal() {
    let angle = 15f32.to_radians();
    let rotation = Rotation::from_axis_angle(Vector::Y, angle);
    let normal = rotation * Vector::Z;
    let wheel = Pose::from_translation(normal * (RADIUS - 0.03));
    let t = pre_step_on(rotation, wheel, Vector::ZERO, Vector::ZERO);
    assert!(t.in_contact);
    assert!((t.sinkage - 0.03).abs() < 1e-5, "sinkage {}", t.sinkage);
    assert!(
        (t.normal_ws - normal).length() < 1e-5,
        "normal {:?}",
        t.normal_ws
    );
}

/// A wheel cambered 10 degrees on level soil: its sinkage is that of the
/// lowest rim point (the lower face's), its contact point the middle of
/// the part of the tread's lowest line below the surface, and its rim
/// speed r omega about the axle; against the cylinder's geometry computed
/// here, sunk deeper than the tilt of its tread (the whole width in the
/// soil) and shallower (only the lower part).
#[test]
fn a_cambered_wheel_touches_with_its_lowest_rim_point() {
    let camber = 10f32.to_radians();
    let rotation = Rotation::from_axis_angle(Vector::X, camber);
    let axle = rotation * Vector::Y;
    // The lower face's centre is (b/2) sin(10 deg) below the wheel's, and
    // its rim reaches r cos(10 deg) below that.
    let lowest = RADIUS * camber.cos() + 0.5 * WIDTH * camber.sin();
    // The tread's bottom line in the centre plane, straight down in the
    // wheel's plane; the line rises towards +axle by sin(10 deg) per metre.
    let down_in_plane = (Vector::NEG_Z - axle * Vector::NEG_Z.dot(axle)).normalize();
    for sinkage in [0.045, 0.02] {
        let height = lowest - sinkage;
        let centre = Vector::new(0.0, 0.0, height);
        let wheel = Pose::from_parts(centre, rotation);
        // Rolling along +x without slip: v = r omega about the axle.
        let omega = 4.0;
        let t = pre_step_on(
            Rotation::IDENTITY,
            wheel,
            Vector::new(RADIUS * omega, 0.0, 0.0),
            axle * omega,
        );
        assert!(t.in_contact);
        assert!(
            (t.sinkage - sinkage).abs() < 1e-5,
            "sinkage {} vs {sinkage}",
            t.sinkage
        );
        // Below the surface from the lower face (at -b/2 along the axle)
        // for sinkage / sin(10 deg), at most the width.
        let sunk = (sinkage / camber.sin()).min(WIDTH);
        let across = -0.5 * WIDTH + 0.5 * sunk;
        let point = centre + down_in_plane * RADIUS + axle * across;
        assert!(
            (t.contact_point_ws - point).length() < 1e-5,
            "sinkage {sinkage}: contact point {:?} vs {point:?}",
            t.contact_point_ws
        );
        // The rim point moves at r omega against the centre: no slip.
        assert!(t.slip.abs() < 1e-4, "slip {}", t.slip);
        assert!((t.forward_ws - Vector::X).length() < 1e-5);
    }
}

/// The telemetry of the pre-step of a wheel (r = RADIUS, b = WIDTH,
/// axle along its local y) at `wheel` moving at `linvel` and `angvel`, on
/// dry sand whose top face is z = 0 turned by `ground`.
fn pre_step_on(
    ground: Rotation,
    wheel: Pose,
    linvel: Vector,
    angvel: Vector,
) -> rapier_terramech::WheelTelemetry {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let normal = ground * Vector::Z;
    let slope = colliders.insert(
        ColliderBuilder::cuboid(50.0, 50.0, 1.0).position(Pose::from_parts(-normal, ground)),
    );
    let body = bodies.insert(RigidBodyBuilder::dynamic().pose(wheel));
    let collider = colliders.insert_with_parent(
        ColliderBuilder::cylinder(0.5 * WIDTH, RADIUS),
        body,
        &mut bodies,
    );
    let mut plugin = Terramech::new();
    plugin.soils.insert(
        slope,
        Model::WongReece(Preset::DrySand.soil().wong_reece.unwrap()),
    );
    let wheel_handle = plugin.wheels.insert(
        WheelBuilder::new(collider, RADIUS, WIDTH).build().unwrap(),
        &mut colliders,
        &mut bodies,
    );
    let mut pipeline = PhysicsPipeline::new();
    let (mut islands, mut broad, mut narrow) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut joints, mut multibody, mut ccd) = (
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        CCDSolver::new(),
    );
    let params = IntegrationParameters::default();
    // One step builds the broad-phase pairs; put the body back and read
    // the next pre-step at the known pose and velocity.
    plugin.step(
        &mut pipeline,
        Vector::ZERO,
        &params,
        &mut islands,
        &mut broad,
        &mut narrow,
        &mut bodies,
        &mut colliders,
        &mut joints,
        &mut multibody,
        &mut ccd,
        &(),
        &(),
    );
    bodies[body].set_position(wheel, true);
    bodies[body].set_linvel(linvel, true);
    bodies[body].set_angvel(angvel, true);
    plugin.pre_step(
        &params,
        Vector::ZERO,
        &mut bodies,
        &colliders,
        &broad,
        &narrow,
        &mut joints,
    );
    *plugin.wheels.get(wheel_handle).unwrap().telemetry()
}

/// Two soil heightfields meeting along a shared edge at the same level,
/// and a wheel resting on one of them 3 cm from the seam, its tread across
/// it: it stands on the one under its centre with an upright normal at the
/// static sinkage of that soil, never on the other's boundary edge (whose
/// nearest point, taken as a plane, tilts towards the wheel).
#[test]
fn a_wheel_at_the_seam_of_two_soil_heightfields_stands_on_the_one_under_it() {
    let mut world = PhysicsWorld::default(); // y up
    // Each 4 m x 2 m, flat at y = 0: one spans z in [-2, 0], the other [0, 2].
    let heights = rapier3d::parry::utils::Array2::new(5, 5, vec![0.0f32; 25]);
    let field = |z: f32| {
        ColliderBuilder::heightfield(heights.clone(), Vector::new(4.0, 1.0, 2.0))
            .translation(Vector::new(0.0, 0.0, z))
    };
    let (_, near) = world.insert(RigidBodyBuilder::fixed(), field(1.0));
    let (_, far) = world.insert(RigidBodyBuilder::fixed(), field(-1.0));
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.3, 0.03))
            .additional_mass(40.0)
            .can_sleep(false),
        ColliderBuilder::ball(0.3).density(0.0),
    );
    let mut plugin = Terramech::new();
    let sand = Model::WongReece(Preset::LeteSand.soil().wong_reece.unwrap());
    plugin.soils.insert(near, sand);
    plugin.soils.insert(far, sand);
    let wheel = WheelBuilder::new(collider, 0.3, 0.25)
        .axle(Vector::Z)
        .build()
        .unwrap();
    let wheel = plugin
        .wheels
        .insert(wheel, &mut world.colliders, &mut world.bodies);
    for _ in 0..120 {
        plugin.step_world(&mut world, &(), &());
    }
    let t = plugin.wheels.get(wheel).unwrap().telemetry();
    let load = 40.0 * world.gravity.length();
    let expected = sand
        .sinkage_for_load(&Wheel::new(0.3, 0.25).unwrap(), f64::from(load), 0.0)
        .unwrap() as f32;
    let depth = 0.3 - world.bodies[body].translation().y;
    assert_eq!(t.soil, Some(near));
    assert!(t.normal_ws.y > 0.999, "normal {:?}", t.normal_ws);
    assert!(
        (depth - expected).abs() < 0.05 * expected,
        "{depth} m against {expected} m"
    );
}
