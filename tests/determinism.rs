//! The same inputs give bit-identical trajectories: twice in one process,
//! and against a recorded hash.
//!
//! The hash covers every body's pose and velocity and every wheel's
//! sinkage, slip and applied forces, step by step, for three rovers driven
//! by a fixed script over the demo's heightfield with the plugin's default
//! settings. It holds for one build on one kind of machine: Rapier and
//! libm are deterministic there, not across instruction sets or compilers.
//!
//! With the soils' deformation records on, two runs give identical
//! trajectories and records, and a run whose records are saved to bytes
//! and restored midway continues bit-identically.

use rapier_terramech::{ApplicationMode, DeformationRecord, RecordSettings, Regularization};
use rapier3d::prelude::*;
use testbed::rover::Rover;
use testbed::terrain::Heightmap;
use testbed::terrain::assets_dir;
use testbed::world::SoilWorld;

/// The recorded trajectory hash. When a change to the physics is intended,
/// run `cargo test --release --test determinism` and put the hash it
/// prints here. Last changed when a wheel on a heightfield came to bear
/// on the face under its lower tread edge where that is deeper than the
/// plane through the point nearest its centre (`query::contact_with`).
const GOLDEN: u64 = 0xf86f_9736_4d5a_8c3b;

/// FNV-1a over 32-bit words.
struct Fnv(u64);

impl Fnv {
    fn add(&mut self, values: &[f32]) {
        for v in values {
            for byte in v.to_bits().to_le_bytes() {
                self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
}

/// What a run records.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ruts {
    /// No records.
    Off,
    /// Records on a budget of 24 tiles, so that the rovers' tracks make
    /// it forget; restored from their bytes at step `reload` if given.
    On { reload: Option<usize> },
}

fn trajectory_hash() -> u64 {
    trajectory(Ruts::Off).0
}

/// The run's hash and its records' bytes, soil by soil.
fn trajectory(ruts: Ruts) -> (u64, Vec<Vec<u8>>) {
    let heightmap = Heightmap::load(&assets_dir().join("terrain/heightmap.png")).unwrap();
    let record = (ruts != Ruts::Off).then_some(RecordSettings {
        budget_bytes: Some(24 * rapier_terramech::record::TILE_BYTES),
        ..RecordSettings::default()
    });
    let (mut world, terrain) = SoilWorld::on_demo_terrain(&heightmap, record).unwrap();
    // One rover on firm ground, one on the sand, one across the border.
    let rovers: Vec<Rover> = [(-60.0, 15.0), (-60.0, -15.0), (-40.0, 0.0)]
        .into_iter()
        .enumerate()
        .map(|(k, (x, y))| {
            let ground = heightmap.height_at_z_up(x, y) + 0.05;
            Rover::spawn_in(
                &mut world,
                Pose::from_translation(Vector::new(x, y, ground)),
                ApplicationMode::Implicit,
                if k == 0 {
                    Regularization::ALL
                } else {
                    Regularization::default()
                },
            )
        })
        .collect();
    let mut hash = Fnv(0xcbf2_9ce4_8422_2325);
    for step in 0..300 {
        if ruts == (Ruts::On { reload: Some(step) }) {
            let soils = &mut world.plugin.as_mut().unwrap().soils;
            for collider in terrain {
                let bytes = soils.record(collider).unwrap().to_bytes();
                let restored = DeformationRecord::from_bytes(&bytes).unwrap();
                soils.set_record(collider, restored).unwrap();
            }
        }
        // Drive, skid-steer, then brake.
        let torques = match step {
            0..=119 => [80.0; 4],
            120..=199 => [80.0, -40.0, 80.0, -40.0],
            _ => [-60.0; 4],
        };
        for rover in &rovers {
            rover.drive(&mut world.physics.bodies, torques);
        }
        world.step();
        for (_, body) in world.physics.bodies.iter() {
            let (p, q, v, w) = (
                body.translation(),
                body.rotation(),
                body.linvel(),
                body.angvel(),
            );
            hash.add(&[
                p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z,
            ]);
        }
        for (_, wheel) in world.plugin.as_ref().unwrap().wheels.iter() {
            let t = wheel.telemetry();
            hash.add(&[t.sinkage, t.slip]);
            hash.add(&t.components.map(|c| c.applied));
        }
    }
    let soils = &world.plugin.as_ref().unwrap().soils;
    let records = terrain
        .iter()
        .filter_map(|c| soils.record(*c).map(DeformationRecord::to_bytes))
        .collect();
    (hash.0, records)
}

#[test]
fn records_are_deterministic_and_continue_bit_identically_after_a_reload() {
    let first = trajectory(Ruts::On { reload: None });
    let second = trajectory(Ruts::On { reload: None });
    assert_eq!(first, second, "two runs with records differ");
    let reloaded = trajectory(Ruts::On { reload: Some(150) });
    assert_eq!(first, reloaded, "the reloaded run differs");
    let off = trajectory(Ruts::Off).0;
    assert_ne!(first.0, off, "the records changed nothing");
    assert!(
        first.1.iter().all(|bytes| bytes.len() > 100),
        "the rovers left tracks"
    );
}

#[test]
fn same_inputs_give_bit_identical_trajectories() {
    let (first, second) = (trajectory_hash(), trajectory_hash());
    assert_eq!(
        first, second,
        "two runs in one process differ: {first:#018x} vs {second:#018x}"
    );
    println!("trajectory hash {first:#018x}");
    assert_eq!(
        first, GOLDEN,
        "the trajectory hash is {first:#018x}, the recorded one {GOLDEN:#018x}. If the change \
         to the physics is intended, set GOLDEN in tests/determinism.rs to {first:#018x}."
    );
}
