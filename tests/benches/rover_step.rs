//! A whole 60 Hz step of one four-wheel rover on soil (the plugin's default
//! settings), on soil that remembers its ruts, and against the same world
//! with rigid wheel contacts; and the plugin's pre- and post-step work for
//! the rover's four wheels.

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rapier_terramech::{ApplicationMode, RecordSettings, Regularization};
use rapier3d::prelude::*;
use terramech::{Model, Preset};
use testbed::rover::Rover;
use testbed::world::SoilWorld;

/// The rover on a soil box of the paper's Table 1 (or a rigid box; with a
/// deformation record of the default settings if `ruts`), driven at a
/// constant 60 N m per wheel and stepped for a second.
fn world(soil: bool, ruts: bool) -> (SoilWorld, Rover) {
    let model = soil.then(|| Model::WongReece(Preset::Table1.soil().wong_reece.unwrap()));
    let (mut world, ground) = SoilWorld::on_soil_box(model, 1.0 / 60.0, Rotation::IDENTITY);
    if ruts && let Some(plugin) = world.plugin.as_mut() {
        let settings = RecordSettings {
            up: rapier_terramech::RecordAxis::Z,
            ..RecordSettings::default()
        };
        plugin.soils.keep_record(ground, settings).unwrap();
    }
    let rover = Rover::spawn_in(
        &mut world,
        Pose::IDENTITY,
        ApplicationMode::Implicit,
        Regularization::default(),
    );
    for _ in 0..60 {
        rover.drive(&mut world.physics.bodies, [60.0; 4]);
        world.step();
    }
    (world, rover)
}

fn rover_step(c: &mut Criterion) {
    for (name, soil, ruts) in [
        ("rover_step_rigid", false, false),
        ("rover_step_soil", true, false),
        ("rover_step_soil_ruts", true, true),
    ] {
        let (mut world, rover) = world(soil, ruts);
        c.bench_function(name, |b| {
            b.iter(|| {
                rover.drive(&mut world.physics.bodies, [60.0; 4]);
                world.step();
            })
        });
    }
    let (mut world, _) = world(true, false);
    c.bench_function("rover_pre_and_post_step_four_wheels", |b| {
        b.iter(|| {
            let w = &mut world;
            let plugin = w.plugin.as_mut().unwrap();
            plugin.pre_step(
                &w.physics.integration_parameters,
                w.physics.gravity,
                &mut w.physics.bodies,
                &w.physics.colliders,
                &w.physics.broad_phase,
                &w.physics.narrow_phase,
                &mut w.physics.impulse_joints,
            );
            plugin.post_step(
                &w.physics.integration_parameters,
                &mut w.physics.bodies,
                &w.physics.impulse_joints,
            );
            black_box(&w.plugin);
        })
    });
}

criterion_group!(benches, rover_step);
criterion_main!(benches);
