//! Soils of any shape, several in one world, and sleeping wheels.

use rapier_terramech::{Terramech, WheelBuilder, WheelHandle};
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::*;
use terramech::{Model, Preset, Wheel};
use testbed::world::SoilWorld;

const R: f32 = 0.3;
const B: f32 = 0.2;
const M: f32 = 100.0;

/// A y-up world stepped at 60 Hz.
fn new_world() -> SoilWorld {
    SoilWorld::new(1.0 / 60.0, true)
}

fn plugin(world: &mut SoilWorld) -> &mut Terramech {
    world.plugin.as_mut().unwrap()
}

/// A wheel (axle along z) with its lowest point at `x`, y = `y`.
fn add_wheel(
    world: &mut SoilWorld,
    x: f32,
    y: f32,
    can_sleep: bool,
) -> (RigidBodyHandle, WheelHandle) {
    let body = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, y + R, 0.0))
            .enabled_rotations(false, false, true)
            .gyroscopic_forces_enabled(false)
            .can_sleep(can_sleep),
    );
    let collider = world.physics.colliders.insert_with_parent(
        ColliderBuilder::ball(R).mass(M),
        body,
        &mut world.physics.bodies,
    );
    let wheel = WheelBuilder::new(collider, R, B)
        .axle(Vector::Z)
        .build()
        .unwrap();
    let plugin = world.plugin.as_mut().unwrap();
    (
        body,
        plugin.wheels.insert(
            wheel,
            &mut world.physics.colliders,
            &mut world.physics.bodies,
        ),
    )
}

/// One step with gravity `g` [m/s^2] along -y.
fn step(world: &mut SoilWorld, g: f32) {
    world.physics.gravity = Vector::new(0.0, -g, 0.0);
    world.step();
}

fn model(preset: Preset) -> Model {
    Model::WongReece(preset.soil().wong_reece.unwrap())
}

#[test]
fn heightfield_trimesh_and_cuboid_soils_carry_their_wheels_in_one_world() {
    let mut world = new_world();
    let heightfield = world.physics.colliders.insert(
        ColliderBuilder::heightfield_with_flags(
            Array2::new(9, 9, vec![0.0; 81]),
            Vector::new(8.0, 1.0, 8.0),
            HeightFieldFlags::FIX_INTERNAL_EDGES,
        )
        .translation(Vector::new(-10.0, 0.0, 0.0)),
    );
    let v = |x: f32, z: f32| Vector::new(x, 0.0, z);
    let trimesh = world.physics.colliders.insert(
        ColliderBuilder::trimesh(
            vec![v(-4.0, -4.0), v(4.0, -4.0), v(4.0, 4.0), v(-4.0, 4.0)],
            vec![[0, 3, 2], [0, 2, 1]],
        )
        .unwrap(),
    );
    let cuboid = world
        .physics
        .colliders
        .insert(ColliderBuilder::cuboid(4.0, 1.0, 4.0).translation(Vector::new(10.0, -1.0, 0.0)));
    let cases = [
        (heightfield, Preset::DrySand, -10.0),
        (trimesh, Preset::SandyLoam, 0.0),
        (cuboid, Preset::LunarRegolith, 10.0),
    ];
    let mut wheels = Vec::new();
    for (collider, preset, x) in cases {
        plugin(&mut world).soils.insert(collider, model(preset));
        wheels.push(add_wheel(&mut world, x, 0.0, false));
    }
    // Gravity ramps to g over 8 s and holds for 1 s: a slowly applied load.
    let dt = world.physics.integration_parameters.dt;
    for k in 0..(9.0 / dt) as usize {
        step(&mut world, 9.81 * (k as f32 * dt / 8.0).min(1.0));
    }
    let geometry = Wheel::new(f64::from(R), f64::from(B)).unwrap();
    for ((collider, preset, _), (_, handle)) in cases.iter().zip(&wheels) {
        let t = world
            .plugin
            .as_ref()
            .unwrap()
            .wheels
            .get(*handle)
            .unwrap()
            .telemetry();
        assert_eq!(t.soil, Some(*collider), "{}", preset.name());
        let expected = model(*preset)
            .sinkage_for_load(&geometry, f64::from(M) * 9.81, 0.0)
            .unwrap();
        let z = f64::from(t.sinkage);
        assert!(
            (z - expected).abs() < 0.01 * expected,
            "{}: sinkage {z} vs {expected}",
            preset.name()
        );
    }
}

#[test]
fn a_wheel_on_two_soils_uses_the_one_it_sinks_deeper_into() {
    let mut world = new_world();
    // Firm ground with a sand layer 2 cm above it at x > 0.
    let firm = world
        .physics
        .colliders
        .insert(ColliderBuilder::cuboid(10.0, 1.0, 10.0).translation(Vector::new(0.0, -1.0, 0.0)));
    let sand = world
        .physics
        .colliders
        .insert(ColliderBuilder::cuboid(5.0, 0.01, 10.0).translation(Vector::new(5.0, 0.01, 0.0)));
    plugin(&mut world)
        .soils
        .insert(firm, model(Preset::HeavyClay));
    plugin(&mut world)
        .soils
        .insert(sand, model(Preset::DrySand));
    let (_, on_firm) = add_wheel(&mut world, -3.0, 0.0, false);
    let (_, on_sand) = add_wheel(&mut world, 3.0, 0.02, false);
    for _ in 0..120 {
        step(&mut world, 9.81);
    }
    let t = |h| {
        *world
            .plugin
            .as_ref()
            .unwrap()
            .wheels
            .get(h)
            .unwrap()
            .telemetry()
    };
    assert_eq!(t(on_firm).soil, Some(firm));
    assert_eq!(t(on_sand).soil, Some(sand));
    assert!(t(on_sand).sinkage > t(on_firm).sinkage);
}

#[test]
fn a_sleeping_wheel_stays_put_and_wakes_to_drive() {
    let mut world = new_world();
    let ground = world
        .physics
        .colliders
        .insert(ColliderBuilder::cuboid(50.0, 1.0, 50.0).translation(Vector::new(0.0, -1.0, 0.0)));
    plugin(&mut world)
        .soils
        .insert(ground, model(Preset::LeteSand));
    let (body, _) = add_wheel(&mut world, 0.0, 0.0, true);
    let mut slept = false;
    for _ in 0..600 {
        step(&mut world, 9.81);
        slept |= world.physics.bodies[body].is_sleeping();
    }
    assert!(slept, "the wheel never fell asleep");
    assert!(world.physics.bodies[body].is_sleeping());
    let handle = world
        .plugin
        .as_ref()
        .unwrap()
        .wheels
        .iter()
        .next()
        .unwrap()
        .0;
    let asleep = *world
        .plugin
        .as_ref()
        .unwrap()
        .wheels
        .get(handle)
        .unwrap()
        .telemetry();
    assert!(
        asleep.in_contact,
        "a sleeping wheel keeps its last telemetry"
    );
    let y_asleep = world.physics.bodies[body].translation().y;
    assert!(y_asleep.is_finite() && y_asleep < R && y_asleep > 0.0);
    // A drive torque above the compaction resistance's F_c r wakes it;
    // forward spin about +z rolls it towards -x.
    world.physics.bodies[body].add_torque(Vector::new(0.0, 0.0, 200.0), true);
    for _ in 0..60 {
        step(&mut world, 9.81);
    }
    let b = &world.physics.bodies[body];
    assert!(!b.is_sleeping());
    assert!(b.linvel().x < -0.1, "not driving: {:?}", b.linvel());
    assert!(b.translation().y > 0.0);
}
