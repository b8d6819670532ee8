//! A single-wheel tester driving one wheel over the same strip of soil
//! that remembers, pass after pass: a carriage holds the wheel's forward
//! speed and its slip (as a soil bin's carriage and drive do), the wheel
//! is free to sink under its load, and what the soil pushes is read from
//! the wheel's change of momentum over each step.

use rapier_terramech::{ReactionComponent, RecordAxis, RecordSettings, WheelBuilder};
use rapier3d::prelude::*;
use terramech::{Model, Wheel};

use crate::world::SoilWorld;

/// The tester's wheel: the paper's (Table 1), r = 0.2794 m, b = 0.25 m.
pub fn wheel() -> Wheel {
    Wheel::paper()
}

/// The spin inertia \[kg m^2\]: the drive's flywheel, so heavy that the
/// soil's torque over a step changes the spin by under 1%, and the torque
/// is read from that change.
const SPIN_INERTIA: f32 = 1e3;

/// The carriage's forward speed \[m/s\].
pub const SPEED: f32 = 0.5;

/// The strip's length \[m\]: the first 30% of it is the run-in, where the
/// wheel settles from its drop; each pass is measured over the rest.
pub const STRIP: f32 = 3.0;

/// One pass: the wheel's steady state over the measured part of the strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassRow {
    /// 1 for the first pass.
    pub pass: usize,
    /// The mean sinkage below the undisturbed surface \[m\].
    pub sinkage: f64,
    /// The mean rut depth the record keeps along the measured part after
    /// the pass \[m\].
    pub rut_depth: f64,
    /// The mean drawbar pull, the soil's forward force on the wheel \[N\].
    pub drawbar_pull: f64,
    /// The mean torque the soil resists the spin with \[N m\].
    pub torque: f64,
    /// The mean compaction resistance the solver applied \[N\].
    pub compaction: f64,
}

/// A pass of the wheel carrying each of `loads` \[N\] in turn, at slip
/// `slip` in [0, 0.9], over `model`'s soil under 9.81 m/s^2, stepped at
/// 1/60 s. The
/// wheel is set down at the strip's start for each pass at the height it
/// left it, so that every pass starts in the rut the ones before left.
pub fn run(model: Model, loads: &[f32], slip: f32) -> Vec<PassRow> {
    let dt = 1.0 / 60.0;
    let mut world = SoilWorld::new(dt, true);
    let gravity = world.physics.gravity.length();
    let carried = |load: f32| {
        MassProperties::new(
            Vector::ZERO,
            load / gravity,
            Vector::new(1.0, SPIN_INERTIA, 1.0),
        )
    };
    let geometry = wheel();
    let (r, b) = (geometry.radius() as f32, geometry.width() as f32);
    // The soil's top face is z = 0.
    let ground = world
        .physics
        .colliders
        .insert(ColliderBuilder::cuboid(50.0, 5.0, 1.0).translation(Vector::new(0.0, 0.0, -1.0)));
    let body = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, r))
            .enabled_translations(true, false, true)
            .enabled_rotations(false, true, false)
            .gyroscopic_forces_enabled(false)
            .can_sleep(false)
            .additional_mass_properties(carried(loads.first().copied().unwrap_or(0.0))),
    );
    let collider = world.physics.colliders.insert_with_parent(
        ColliderBuilder::ball(r).density(0.0),
        body,
        &mut world.physics.bodies,
    );
    let plugin = world.plugin.as_mut().expect("the tester has the plugin");
    plugin.soils.insert(ground, model);
    plugin
        .soils
        .keep_record(
            ground,
            RecordSettings {
                cell_size: 0.02,
                up: RecordAxis::Z,
                ..RecordSettings::default()
            },
        )
        .expect("the tester's record settings are valid");
    let spec = WheelBuilder::new(collider, r, b)
        .axle(Vector::Y)
        .build()
        .expect("the tester's wheel is valid");
    let handle = plugin.wheels.insert(
        spec,
        &mut world.physics.colliders,
        &mut world.physics.bodies,
    );
    // Rolling about +y moves the wheel along +x when the spin is positive.
    let spin = SPEED / (r * (1.0 - slip));
    let start = 0.5;
    let mut height = r;
    let mut rows = Vec::with_capacity(loads.len());
    for (pass, &load) in (1..).zip(loads) {
        let mass = load / gravity;
        {
            let b = &mut world.physics.bodies[body];
            b.set_additional_mass_properties(carried(load), true);
            b.set_translation(Vector::new(start, 0.0, height), true);
            b.set_linvel(Vector::new(SPEED, 0.0, 0.0), true);
            b.set_angvel(Vector::new(0.0, spin, 0.0), true);
        }
        let mut sums = [0.0f64; 4];
        let mut samples = 0usize;
        let measured_from = start + 0.3 * STRIP;
        loop {
            let b = &mut world.physics.bodies[body];
            b.set_linvel(Vector::new(SPEED, 0.0, b.linvel().z), true);
            b.set_angvel(Vector::new(0.0, spin, 0.0), true);
            world.step();
            let b = &world.physics.bodies[body];
            let x = b.translation().x;
            if x > start + STRIP {
                height = b.translation().z;
                break;
            }
            if x < measured_from {
                continue;
            }
            let plugin = world.plugin.as_ref().expect("the tester has the plugin");
            let t = plugin
                .wheels
                .get(handle)
                .expect("the tester's wheel")
                .telemetry();
            let pull = mass * (b.linvel().x - SPEED) / dt;
            let torque = -SPIN_INERTIA * (b.angvel().y - spin) / dt;
            let compaction = t.component(ReactionComponent::Compaction).applied;
            // The sinkage below z = 0, from where the wheel is.
            let sinkage = r - b.translation().z;
            for (s, v) in sums.iter_mut().zip([sinkage, pull, torque, compaction]) {
                *s += f64::from(v);
            }
            samples += 1;
        }
        let record = world
            .plugin
            .as_ref()
            .and_then(|p| p.soils.record(ground))
            .expect("the soil keeps its record");
        let (from, to) = (measured_from, start + STRIP - r);
        let points = 50;
        let rut = (0..points)
            .map(|k| {
                let x = from + (to - from) * (k as f32 + 0.5) / points as f32;
                f64::from(record.depth_at(x, 0.0))
            })
            .sum::<f64>()
            / points as f64;
        let n = samples.max(1) as f64;
        rows.push(PassRow {
            pass,
            sinkage: sums[0] / n,
            rut_depth: rut,
            drawbar_pull: sums[1] / n,
            torque: sums[2] / n,
            compaction: sums[3] / n,
        });
    }
    rows
}
