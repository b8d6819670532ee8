//! A rolling wheel finds its equilibrium: deeper than the sinkage that
//! carries its load at its slip, it climbs back, because its front arc meets
//! soil it has not compacted; at rest it only yields. A car that is not
//! stuck physically (the steady state gives its torque a positive pull)
//! drives off. Every expectation is the model's steady state, computed here
//! (`Model::sinkage_for_load`, `Model::point`).

use rapier_terramech::{ApplicationMode, RecordSettings, Regularization};
use rapier3d::prelude::*;
use terramech::{Model, Preset, Support, Wheel};
use testbed::car::{Car, CarSpec, Layout};
use testbed::rig::{LOAD, RADIUS, Rig, wong_reece};
use testbed::rover::{RaycastRover, RaycastTuning, Rover, RoverSpec};
use testbed::terrain::{Heightmap, assets_dir};
use testbed::world::SoilWorld;

const DT: f32 = 1.0 / 60.0;

/// The paper's wheel resting at twice its static sinkage (as after a dig).
fn dug_in() -> (Rig, f32) {
    let z0 = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, 0.0)
        .unwrap() as f32;
    let rig = Rig::new(wong_reece(), |w| w, DT, RADIUS - 2.0 * z0);
    (rig, z0)
}

#[test]
fn a_wheel_at_rest_deeper_than_its_static_sinkage_stays_there() {
    let (mut rig, z0) = dug_in();
    let start = rig.height();
    let mut highest = start;
    for _ in 0..(3.0 / DT) as usize {
        rig.step();
        highest = highest.max(rig.height());
    }
    assert!(
        highest - start < 1e-5,
        "rose {} m from a sinkage of {} m",
        highest - start,
        2.0 * z0
    );
    // The first step's bound is only what holds the wheel's own weight
    // (nothing carried it before): the soil yields by that step's sag,
    // 0.17 mm, and not after.
    let z = rig.telemetry().sinkage;
    assert!(
        (z - 2.0 * z0).abs() < 0.01 * z0,
        "sinkage {z} m, started at {} m",
        2.0 * z0
    );
}

/// Rolls the dug-in wheel at `speed` [m/s] and slip `slip` (the centre's
/// speed and the spin prescribed every step, the height free) for
/// `revolutions` turns; returns the sinkage against the one that carries
/// the load at that slip.
fn roll_out(speed: f32, slip: f32, revolutions: f32) -> (f64, f64) {
    let (mut rig, _) = dug_in();
    let omega = speed / (RADIUS * (1.0 - slip));
    let seconds = revolutions * std::f32::consts::TAU / omega;
    for _ in 0..(seconds / DT) as usize {
        let b = &mut rig.world.physics.bodies[rig.body];
        let vz = b.linvel().z;
        b.set_linvel(Vector::new(speed, 0.0, vz), true);
        b.set_angvel(Vector::new(0.0, omega, 0.0), true);
        rig.step();
    }
    let equilibrium = wong_reece()
        .sinkage_for_load(&Wheel::paper(), LOAD, f64::from(slip))
        .unwrap();
    (f64::from(rig.telemetry().sinkage), equilibrium)
}

#[test]
fn a_rolling_wheel_climbs_back_to_the_sinkage_that_carries_its_load() {
    for (speed, slip) in [(1.0, 0.0), (2.0, 0.1), (4.0, 0.3)] {
        let (z, equilibrium) = roll_out(speed, slip, 3.0);
        assert!(
            (z - equilibrium).abs() < 0.05 * equilibrium,
            "{speed} m/s, slip {slip}: sinkage {z} m after 3 turns, equilibrium {equilibrium} m"
        );
    }
}

/// The torque-slip point of the steady-state curve at `load` where the
/// torque is `torque`: bisection on the model's torque over slip.
fn steady_pull(model: &Model, wheel: &Wheel, load: f64, torque: f64) -> f64 {
    let at = |i: f64| model.point(wheel, Support::Load(load), i).unwrap();
    let (mut lo, mut hi) = (0.0, 1.0);
    assert!(at(hi).torque > torque, "the wheel cannot take {torque} N m");
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if at(mid).torque < torque {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(0.5 * (lo + hi)).fx
}

/// The 1280 kg car set down at rest on `preset`, then 300 N m on every
/// wheel for 10 s: where the steady state gives a positive pull, it drives
/// off.
fn assert_drives_off(preset: Preset) {
    let model = Model::WongReece(preset.soil().wong_reece.unwrap());
    let spec = CarSpec::default();
    let wheel = Wheel::new(f64::from(spec.wheel_radius), f64::from(spec.wheel_width)).unwrap();
    let quarter = f64::from(spec.mass(Layout::Revolute) * 9.81) / 4.0;
    let pull = steady_pull(&model, &wheel, quarter, 300.0);
    assert!(pull > 100.0, "{preset:?}: the steady pull is {pull} N");
    let (mut world, _) = SoilWorld::on_soil_box(Some(model), DT, Rotation::IDENTITY);
    let car = Car::spawn(&mut world, &spec, Layout::Revolute);
    for _ in 0..(1.0 / DT) as usize {
        world.step();
    }
    let start = world.physics.bodies[car.chassis].translation().x;
    for _ in 0..(10.0 / DT) as usize {
        car.drive(&mut world.physics.bodies, 300.0);
        world.step();
    }
    let chassis = &world.physics.bodies[car.chassis];
    let travelled = chassis.translation().x - start;
    // 4 x the pull on 1280 kg for 10 s would carry it tens of metres; the
    // test asks for a car that moves, not for the pull's exact value.
    assert!(
        travelled > 5.0 && chassis.linvel().x > 0.5,
        "{preset:?}: travelled {travelled} m, {} m/s, with a steady pull of {pull} N per wheel",
        chassis.linvel().x
    );
}

#[test]
fn a_car_that_is_not_stuck_drives_off_lete_sand() {
    assert_drives_off(Preset::LeteSand);
}

#[test]
fn a_car_that_is_not_stuck_drives_off_sandy_loam() {
    assert_drives_off(Preset::SandyLoam);
}

/// The demo's rover, or its ray-cast twin, driven at full throttle from
/// its loose sand, where its wheels sink 6 to 8 cm, across the seam onto
/// the firm clay, whose surface is level with the sand's: the clay carries
/// the wheels a few millimetres deep, so each wheel meets it as a kerb of
/// its sand sinkage and, rolling, climbs onto it (`rows::carried`).
/// Returns the chassis' distance into the clay half [m] and its speed
/// [m/s] after 8 s.
fn drive_out_of_the_sand(raycast: bool, ruts: bool) -> (f32, f32) {
    let heightmap = Heightmap::load(&assets_dir().join("terrain/heightmap.png")).unwrap();
    let record = ruts.then_some(RecordSettings::default());
    let (mut world, _) = SoilWorld::on_demo_terrain(&heightmap, record).unwrap();
    // Loose sand is y < 0 in the testbed's z-up frame; the heading crosses
    // the seam at 35 degrees.
    let (x, y) = (-60.0, -6.0);
    let ground = heightmap.height_at_z_up(x, y) + 0.05;
    let pose = Pose::from_parts(
        Vector::new(x, y, ground),
        Rotation::from_axis_angle(Vector::Z, 35f32.to_radians()),
    );
    let chassis = if raycast {
        let plugin = world.plugin.as_mut().unwrap();
        let twin = RaycastRover::spawn(
            &RoverSpec::default(),
            &RaycastTuning::TWIN,
            pose,
            &mut world.physics.bodies,
            &mut world.physics.colliders,
            plugin,
        );
        for _ in 0..(8.0 / DT) as usize {
            twin.drive(world.plugin.as_mut().unwrap(), 1.0);
            world.step();
        }
        twin.chassis
    } else {
        let rover = Rover::spawn_in(
            &mut world,
            pose,
            ApplicationMode::Implicit,
            Regularization::default(),
        );
        for _ in 0..(8.0 / DT) as usize {
            let torques = rover.motor_torques(&world.physics.bodies, 1.0);
            rover.drive(&mut world.physics.bodies, torques);
            world.step();
        }
        rover.chassis
    };
    let chassis = &world.physics.bodies[chassis];
    (chassis.translation().y, chassis.linvel().length())
}

#[test]
fn a_rover_driven_out_of_loose_sand_climbs_onto_firm_ground() {
    for raycast in [false, true] {
        for ruts in [false, true] {
            let (into_clay, speed) = drive_out_of_the_sand(raycast, ruts);
            // At 35 degrees and about 3 m/s, 8 s carry it some 12 m
            // across; the test asks that it crossed and kept going.
            assert!(
                into_clay > 4.0 && speed > 1.5,
                "ray-cast {raycast}, ruts {ruts}: {into_clay} m into the firm half, {speed} m/s"
            );
        }
    }
}
