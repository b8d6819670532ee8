//! One wheel on soil against the same world with a rigid contact, the
//! plugin's pre-step work alone, and one ray-cast vehicle's step.

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rapier_terramech::{
    RaycastWheelBuilder, SoilVehicle, SteppingStrategy, Suspension, Terramech, TerramechSettings,
    WheelBuilder,
};
use rapier3d::prelude::*;
use terramech::{Model, Preset};

struct World {
    physics: PhysicsWorld,
    plugin: Terramech,
}

/// A 116 kg wheel at rest on a ground box, as soil or rigid, free to spin
/// about its axle only (as on a chassis: a lone round wheel is neutrally
/// stable about its heading and tips over within a benchmark's millions of
/// steps).
fn world(soil: bool, stepping: SteppingStrategy) -> World {
    let mut physics = PhysicsWorld::new();
    physics.gravity = Vector::new(0.0, 0.0, -9.81);
    let ground = physics
        .colliders
        .insert(ColliderBuilder::cuboid(1e4, 1e4, 1.0).translation(Vector::new(0.0, 0.0, -1.0)));
    let (_, wheel) = physics.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.25))
            .enabled_rotations(false, true, false)
            .gyroscopic_forces_enabled(false)
            .can_sleep(false),
        ColliderBuilder::ball(0.2794).mass(116.0).friction(0.5),
    );
    let mut plugin = Terramech::with_settings(TerramechSettings {
        stepping,
        ..TerramechSettings::default()
    })
    .unwrap();
    if soil {
        plugin.soils.insert(
            ground,
            Model::WongReece(Preset::Table1.soil().wong_reece.unwrap()),
        );
        let w = WheelBuilder::new(wheel, 0.2794, 0.25).build().unwrap();
        plugin
            .wheels
            .insert(w, &mut physics.colliders, &mut physics.bodies);
    }
    let mut w = World { physics, plugin };
    for _ in 0..60 {
        w.step();
    }
    w
}

impl World {
    fn step(&mut self) {
        self.plugin.step_world(&mut self.physics, &(), &());
    }
}

/// The plugin's own work for one step of `p`, without Rapier's: the
/// pre-step, and the post-step that takes its queued forces off again.
fn pre_and_post_step(plugin: &mut Terramech, p: &mut PhysicsWorld) {
    let params = p.integration_parameters;
    plugin.pre_step(
        &params,
        p.gravity,
        &mut p.bodies,
        &p.colliders,
        &p.broad_phase,
        &p.narrow_phase,
        &mut p.impulse_joints,
    );
    plugin.post_step(&params, &mut p.bodies, &p.impulse_joints);
    black_box(&*plugin);
}

fn step(c: &mut Criterion) {
    let mut rigid = world(false, SteppingStrategy::Unchanged);
    c.bench_function("step_rigid_contact", |b| b.iter(|| rigid.step()));
    for (name, stepping) in [
        ("step_soil_split_steps_4", SteppingStrategy::default()),
        ("step_soil_single_substep", SteppingStrategy::SingleSubstep),
        ("step_soil_unchanged", SteppingStrategy::Unchanged),
    ] {
        let mut soil = world(true, stepping);
        c.bench_function(name, |b| b.iter(|| soil.step()));
    }
    let mut soil = world(true, SteppingStrategy::Unchanged);
    c.bench_function("pre_and_post_step_one_wheel", |b| {
        b.iter(|| pre_and_post_step(&mut soil.plugin, &mut soil.physics))
    });
}

/// A 464 kg car on four ray-cast wheels (the demo rover's twin: r =
/// 0.2794 m, b = 0.25 m) rolling at 2 m/s on a box of LETE sand or a rigid
/// one, z up.
fn raycast_world(soil: bool) -> World {
    let mut physics = PhysicsWorld::new();
    physics.gravity = Vector::new(0.0, 0.0, -9.81);
    let ground = physics
        .colliders
        .insert(ColliderBuilder::cuboid(1e4, 1e4, 1.0).translation(Vector::new(0.0, 0.0, -1.0)));
    let (chassis, _) = physics.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.5794))
            .linvel(Vector::new(2.0, 0.0, 0.0))
            .can_sleep(false),
        ColliderBuilder::cuboid(0.7, 0.5, 0.15).mass(464.0),
    );
    let mut plugin = Terramech::new();
    if soil {
        plugin.soils.insert(
            ground,
            Model::WongReece(Preset::LeteSand.soil().wong_reece.unwrap()),
        );
    }
    let wheels = [(0.5, 0.7), (0.5, -0.7), (-0.5, 0.7), (-0.5, -0.7)]
        .map(|(x, y)| {
            RaycastWheelBuilder::new(
                Vector::new(x, y, -0.1),
                Suspension::new(0.2, 3.0e4, 1.5e3),
                0.2794,
                0.25,
                0.62,
            )
            .direction(-Vector::Z)
            .axle(Vector::Y)
            .build()
            .unwrap()
        })
        .to_vec();
    plugin.vehicles.insert(SoilVehicle::new(chassis, wheels));
    let mut w = World { physics, plugin };
    for _ in 0..60 {
        w.step();
    }
    w
}

/// One ray-cast vehicle's step alone: its wheels' ground, suspensions and
/// rows, on soil and on rigid ground, each time from the same warm state
/// (the plugin cloned outside the timing; the chassis rolling as it was).
fn raycast(c: &mut Criterion) {
    for (name, soil) in [
        ("raycast_vehicle_pre_step_soil", true),
        ("raycast_vehicle_pre_step_rigid", false),
    ] {
        let mut w = raycast_world(soil);
        let warm = w.plugin.clone();
        let p = &mut w.physics;
        c.bench_function(name, |b| {
            b.iter_batched_ref(
                || warm.clone(),
                |plugin| pre_and_post_step(plugin, p),
                BatchSize::SmallInput,
            )
        });
    }
}

criterion_group!(benches, step, raycast);
criterion_main!(benches);
