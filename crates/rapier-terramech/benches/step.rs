//! One wheel on soil against the same world with a rigid contact, and the
//! plugin's pre-step work alone.

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rapier_terramech::{SteppingStrategy, Terramech, WheelBuilder};
use rapier3d::prelude::*;
use terramech::{Model, Preset};

struct World {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    ccd: CCDSolver,
    plugin: Terramech,
}

/// A 116 kg wheel at rest on a ground box, as soil or rigid, free to spin
/// about its axle only (as on a chassis: a lone round wheel is neutrally
/// stable about its heading and tips over within a benchmark's millions of
/// steps).
fn world(soil: bool, stepping: SteppingStrategy) -> World {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let ground = colliders
        .insert(ColliderBuilder::cuboid(1e4, 1e4, 1.0).translation(Vector::new(0.0, 0.0, -1.0)));
    let body = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.25))
            .enabled_rotations(false, true, false)
            .gyroscopic_forces_enabled(false)
            .can_sleep(false),
    );
    let wheel = colliders.insert_with_parent(
        ColliderBuilder::ball(0.2794).mass(116.0).friction(0.5),
        body,
        &mut bodies,
    );
    let mut plugin = Terramech::new();
    plugin.settings.stepping = stepping;
    if soil {
        plugin.soils.insert(
            ground,
            Model::WongReece(Preset::Table1.soil().wong_reece.unwrap()),
        );
        let w = WheelBuilder::new(wheel, 0.2794, 0.25).build().unwrap();
        plugin.wheels.insert(w, &mut colliders, &mut bodies);
    }
    let mut w = World {
        pipeline: PhysicsPipeline::new(),
        params: IntegrationParameters::default(),
        islands: IslandManager::new(),
        broad_phase: BroadPhaseBvh::new(),
        narrow_phase: NarrowPhase::new(),
        bodies,
        colliders,
        impulse_joints: ImpulseJointSet::new(),
        multibody_joints: MultibodyJointSet::new(),
        ccd: CCDSolver::new(),
        plugin,
    };
    for _ in 0..60 {
        w.step();
    }
    w
}

impl World {
    fn step(&mut self) {
        self.plugin.step(
            &mut self.pipeline,
            Vector::new(0.0, 0.0, -9.81),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            &(),
            &(),
        );
    }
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
        b.iter(|| {
            let w = &mut soil;
            w.plugin.pre_step(
                &w.params,
                &mut w.bodies,
                &w.colliders,
                &w.narrow_phase,
                &mut w.impulse_joints,
            );
            w.plugin
                .post_step(&w.params, &mut w.bodies, &w.impulse_joints);
            black_box(&w.plugin);
        })
    });
}

criterion_group!(benches, step);
criterion_main!(benches);
