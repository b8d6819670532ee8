//! Once the world is warm, the plugin's pre- and post-steps allocate
//! nothing, for body wheels and ray-cast vehicles: counted by a global
//! allocator around those calls only (Rapier's own step is not counted).
//!
//! Rapier hands its list of modified bodies to each step and starts a new,
//! empty one, so the first body written after a step regrows that list,
//! whoever writes it. The test writes every body before each of the
//! plugin's calls, as an application driving its bodies does, so that only
//! the plugin's own allocations count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rapier_terramech::{ApplicationMode, Regularization};
use rapier3d::prelude::*;
use terramech::{Decomposition, Model, Preset};
use testbed::rover::{RaycastRover, RaycastTuning, Rover, RoverSpec};
use testbed::world::SoilWorld;

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above, that is from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn counted<T>(f: impl FnOnce() -> T) -> T {
    COUNTING.store(true, Ordering::Relaxed);
    let value = f();
    COUNTING.store(false, Ordering::Relaxed);
    value
}

#[test]
fn pre_and_post_steps_allocate_nothing_once_warm() {
    let mut world = SoilWorld::new(1.0 / 60.0, true);
    let plugin = world.plugin.as_mut().unwrap();
    // Two soil boxes side by side: Wong-Reece at y > 0, cone index at y < 0.
    for (y, model) in [
        (
            10.0,
            Model::WongReece(Preset::DrySand.soil().wong_reece.unwrap()),
        ),
        (
            -10.0,
            Model::ConeIndex(
                Preset::Table1.soil().cone_index.unwrap(),
                Decomposition::TorqueEquivalent,
            ),
        ),
    ] {
        let ground = world.physics.colliders.insert(
            ColliderBuilder::cuboid(100.0, 10.0, 1.0).translation(Vector::new(0.0, y, -1.0)),
        );
        plugin.soils.insert(ground, model);
    }
    // Implicit and explicit, plain and regularized wheels on both soils.
    let mut rovers = Vec::new();
    for (k, (mode, regularization)) in [
        (ApplicationMode::Implicit, Regularization::default()),
        (ApplicationMode::Implicit, Regularization::ALL),
        (
            ApplicationMode::Explicit { damping_ratio: 0.1 },
            Regularization::default(),
        ),
    ]
    .into_iter()
    .enumerate()
    {
        for y in [10.0, -10.0] {
            let pose = Pose::from_translation(Vector::new(4.0 * k as f32, y, 0.0));
            rovers.push(Rover::spawn_in(&mut world, pose, mode, regularization));
        }
    }
    // And the rover's ray-cast twin on both soils and on a rigid box.
    world.physics.colliders.insert(
        ColliderBuilder::cuboid(100.0, 10.0, 1.0).translation(Vector::new(0.0, 30.0, -1.0)),
    );
    let twins: Vec<RaycastRover> = [10.0, -10.0, 30.0]
        .into_iter()
        .map(|y| {
            let SoilWorld { physics, plugin } = &mut world;
            RaycastRover::spawn(
                &RoverSpec::default(),
                &RaycastTuning::TWIN,
                Pose::from_translation(Vector::new(-10.0, y, 0.0)),
                &mut physics.bodies,
                &mut physics.colliders,
                plugin.as_mut().unwrap(),
            )
        })
        .collect();
    let handles: Vec<_> = world.physics.bodies.iter().map(|(h, _)| h).collect();
    let touch = |bodies: &mut RigidBodySet| {
        for &h in &handles {
            bodies.get_mut(h);
        }
    };
    let (mut allocations, mut most_in_contact) = (Vec::new(), 0);
    for step in 0..300 {
        // Drive, then brake: every row and the braking quadrature get used.
        let torque = if step < 150 { 120.0 } else { -60.0 };
        for rover in &rovers {
            rover.drive(&mut world.physics.bodies, [torque; 4]);
        }
        let SoilWorld { physics, plugin } = &mut world;
        let plugin = plugin.as_mut().unwrap();
        for twin in &twins {
            let wheels = &mut plugin.vehicles.get_mut(twin.vehicle).unwrap().wheels;
            for wheel in wheels {
                (wheel.engine_torque, wheel.brake) = if step < 150 {
                    (120.0, 0.0)
                } else {
                    (0.0, 60.0)
                };
            }
        }
        let params = physics.integration_parameters;
        ALLOCATIONS.store(0, Ordering::Relaxed);
        touch(&mut physics.bodies);
        counted(|| {
            plugin.pre_step(
                &params,
                physics.gravity,
                &mut physics.bodies,
                &physics.colliders,
                &physics.broad_phase,
                &physics.narrow_phase,
                &mut physics.impulse_joints,
            )
        });
        physics.step_with_events(&plugin.hooks(&()), &());
        touch(&mut physics.bodies);
        counted(|| plugin.post_step(&params, &mut physics.bodies, &physics.impulse_joints));
        allocations.push(ALLOCATIONS.load(Ordering::Relaxed));
        let in_contact = plugin
            .wheels
            .iter()
            .filter(|(_, w)| w.telemetry().in_contact)
            .count();
        let twins_in_contact = twins
            .iter()
            .flat_map(|t| &plugin.vehicles.get(t.vehicle).unwrap().wheels)
            .filter(|w| w.telemetry().wheel.in_contact)
            .count();
        most_in_contact = most_in_contact.max(in_contact + twins_in_contact);
    }
    assert_eq!(
        most_in_contact,
        24 + 12,
        "every wheel should have been on the ground"
    );
    let warm = &allocations[60..];
    assert!(
        warm.iter().all(|&n| n == 0),
        "allocations per step after warm-up: {warm:?}"
    );
}
