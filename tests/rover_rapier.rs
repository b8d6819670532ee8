//! The four-wheel rover on soil in plain Rapier: it drives, turns by skid
//! steering, and holds a slope sideways.

use rapier_terramech::{ApplicationMode, Regularization};
use rapier3d::prelude::*;
use terramech::{Model, Preset};
use testbed::rover::Rover;
use testbed::world::SoilWorld;

/// A rover on a soil box tilted by `roll` about the heading (x).
fn rover_on(preset: Preset, roll: f32) -> (SoilWorld, Rover) {
    let tilt = Rotation::from_axis_angle(Vector::X, roll);
    let model = Model::WongReece(preset.soil().wong_reece.unwrap());
    let (mut world, _) = SoilWorld::on_soil_box(Some(model), 1.0 / 60.0, tilt);
    let rover = Rover::spawn_in(
        &mut world,
        Pose::from_rotation(tilt),
        ApplicationMode::Implicit,
        Regularization::default(),
    );
    (world, rover)
}

fn chassis<'a>(world: &'a SoilWorld, rover: &Rover) -> &'a RigidBody {
    &world.physics.bodies[rover.chassis]
}

#[test]
fn rover_drives_forward_on_firm_sand() {
    let (mut world, rover) = rover_on(Preset::LeteSand, 0.0);
    for _ in 0..300 {
        rover.drive(&mut world.physics.bodies, [150.0; 4]);
        world.step();
    }
    let c = chassis(&world, &rover);
    assert!(c.translation().x > 2.0, "moved {:?}", c.translation());
    assert!(
        c.translation().y.abs() < 0.1 * c.translation().x,
        "drifted {:?}",
        c.translation()
    );
    assert!(c.linvel().is_finite());
}

#[test]
fn rover_turns_by_skid_steering() {
    let (mut world, rover) = rover_on(Preset::LeteSand, 0.0);
    for _ in 0..240 {
        rover.drive(&mut world.physics.bodies, [150.0, -150.0, 150.0, -150.0]);
        world.step();
    }
    let c = chassis(&world, &rover);
    let heading = c.position().rotation * Vector::X;
    let yaw = heading.y.atan2(heading.x);
    // Left wheels forward, right wheels backward: the rover yaws clockwise.
    assert!(yaw < -0.3, "yaw {yaw} rad");
}

#[test]
fn parked_rover_holds_a_15_degree_side_slope() {
    let (mut world, rover) = rover_on(Preset::DrySand, 15f32.to_radians());
    for _ in 0..60 {
        world.step();
    }
    let start = chassis(&world, &rover).translation();
    for _ in 0..240 {
        world.step();
    }
    let c = chassis(&world, &rover);
    let slid = (c.translation() - start).length();
    assert!(slid < 0.02, "slid {slid} m in 4 s");
    assert!(
        c.linvel().length() < 0.01,
        "still moving at {:?}",
        c.linvel()
    );
}
