//! The rocker-bogie rover (`testbed::rocker_bogie`): its linkage keeps
//! every wheel on the ground over the demo terrain's bumps, where the
//! four-wheel rover, jointed straight to its chassis, lifts wheels; and its
//! steering drives the circle its angles are set for.

use rapier_terramech::{ApplicationMode, Regularization, WheelHandle};
use rapier3d::prelude::*;
use terramech::{Model, Preset};
use testbed::rocker_bogie::{LINKAGE_PGS_ITERATIONS, RockerBogie, RockerBogieSpec};
use testbed::rover::Rover;
use testbed::terrain::{Heightmap, assets_dir};
use testbed::world::SoilWorld;

const DT: f32 = 1.0 / 60.0;

/// Whether every one of `wheels` touched the soil in the last step.
fn all_on_ground(world: &SoilWorld, wheels: &[WheelHandle]) -> bool {
    let plugin = world.plugin.as_ref().unwrap();
    wheels
        .iter()
        .all(|w| plugin.wheels.get(*w).unwrap().telemetry().in_contact)
}

/// A world on the demo terrain and a pose at (x, y) (z up; y > 0 is the
/// firm clay, y < 0 the loose sand), heading +x, 1 cm above the highest
/// ground within 1.5 m of it, from which a rover drops onto its wheels.
/// The default rover at `pose`, its wheels regularized as the demo's are.
fn spawn_rocker_bogie(world: &mut SoilWorld, pose: Pose) -> RockerBogie {
    RockerBogie::spawn_in(
        world,
        &RockerBogieSpec::default(),
        pose,
        ApplicationMode::Implicit,
        Regularization::ALL,
    )
}

fn on_terrain(x: f32, y: f32) -> (SoilWorld, Pose) {
    let heightmap = Heightmap::load(&assets_dir().join("terrain/heightmap.png")).unwrap();
    let (world, _) = SoilWorld::on_demo_terrain(&heightmap, None).unwrap();
    let ground = (-3..=3)
        .flat_map(|i| (-3..=3).map(move |j| (0.5 * i as f32, 0.5 * j as f32)))
        .map(|(dx, dy)| heightmap.height_at_z_up(x + dx, y + dy))
        .fold(f32::MIN, f32::max);
    (
        world,
        Pose::from_translation(Vector::new(x, y, ground + 0.01)),
    )
}

/// The fraction of 15 s at full throttle, from being dropped at (x, y), on
/// which every wheel of the rocker-bogie rover, and of the four-wheel
/// rover, touched the soil.
fn fractions_on_ground(x: f32, y: f32) -> (f64, f64) {
    let steps = (15.0 / DT) as usize;
    // `drive` sets a rover's torques in the world and names its wheels.
    let fraction = |mut world: SoilWorld, drive: &dyn Fn(&mut SoilWorld) -> Vec<WheelHandle>| {
        let mut on = 0usize;
        for _ in 0..steps {
            let wheels = drive(&mut world);
            world.step();
            on += usize::from(all_on_ground(&world, &wheels));
        }
        on as f64 / steps as f64
    };
    let (mut world, pose) = on_terrain(x, y);
    let rover = spawn_rocker_bogie(&mut world, pose);
    let rocker_bogie = fraction(world, &|world| {
        let torques = rover.motor_torques(&world.physics.bodies, 1.0);
        rover.drive(&mut world.physics.bodies, torques);
        rover.wheels.unwrap().to_vec()
    });
    let (mut world, pose) = on_terrain(x, y);
    let rover = Rover::spawn_in(
        &mut world,
        pose,
        ApplicationMode::Implicit,
        Regularization::default(),
    );
    let four_wheel = fraction(world, &|world| {
        let torques = rover.motor_torques(&world.physics.bodies, 1.0);
        rover.drive(&mut world.physics.bodies, torques);
        rover.wheels.unwrap().to_vec()
    });
    (rocker_bogie, four_wheel)
}

/// Over the lanes' 6 cm bumps, on the firm clay and on the loose sand, the
/// rocker-bogie rover has every wheel on the ground on at least 95% of the
/// steps, the drop it is spawned with included. On the clay, which carries
/// the wheels a fraction of a millimetre deep, the four-wheel rover lifts a
/// wheel on half of them; in the sand every wheel of either sinks in.
#[test]
fn every_wheel_stays_on_the_ground_over_the_bumps() {
    for (soil, y) in [("firm", 15.0), ("firm", 10.0), ("loose", -15.0)] {
        let (rocker_bogie, four_wheel) = fractions_on_ground(-60.0, y);
        println!("{soil}: rocker-bogie {rocker_bogie:.3}, four-wheel {four_wheel:.3}");
        assert!(
            rocker_bogie >= 0.95,
            "{soil}: every wheel down on {rocker_bogie:.3} of the steps"
        );
        if soil == "firm" {
            assert!(
                four_wheel < 0.8,
                "the four-wheel rover kept every wheel down on {four_wheel:.3} of the steps"
            );
        }
    }
}

/// Steered for a turn of `radius` [m] (positive left) and held at 1 m/s on
/// flat firm clay, the body's centre (on the middle axle, the turn's line)
/// runs a circle of that radius: after a quarter turn to settle, the mean
/// distance over a full turn from the mean position is the radius within
/// 10%.
fn circle_radius(radius: f32) -> f32 {
    let model = Model::from(Preset::HeavyClay);
    let (mut world, _) = SoilWorld::on_soil_box(Some(model), DT, Rotation::IDENTITY);
    let rover = RockerBogie::spawn_in(
        &mut world,
        &RockerBogieSpec::default(),
        Pose::from_translation(Vector::new(0.0, 0.0, 0.02)),
        ApplicationMode::Implicit,
        Regularization::default(),
    );
    rover.steer(
        &mut world.physics.impulse_joints,
        RockerBogieSpec::default().steering_for(radius),
    );
    let speed = 1.0;
    let lap = std::f32::consts::TAU * radius.abs() / speed;
    let mut path = Vec::new();
    for step in 0..((1.25 * lap + 2.0) / DT) as usize {
        let body = &world.physics.bodies[rover.body];
        let throttle = (2.0 * (speed - body.linvel().length())).clamp(-1.0, 1.0);
        let torques = rover.motor_torques(&world.physics.bodies, throttle);
        rover.drive(&mut world.physics.bodies, torques);
        world.step();
        if step as f32 * DT > 0.25 * lap + 2.0 {
            path.push(world.physics.bodies[rover.body].translation());
        }
    }
    let centre = path.iter().copied().sum::<Vector>() / path.len() as f32;
    path.iter()
        .map(|p| (*p - centre).truncate().length())
        .sum::<f32>()
        / path.len() as f32
}

#[test]
fn the_rover_drives_the_circle_its_steering_is_set_for() {
    for radius in [5.0, -5.0, 10.0] {
        let driven = circle_radius(radius);
        println!("radius {radius} m: drove {driven} m");
        assert!(
            (driven - radius.abs()).abs() < 0.1 * radius.abs(),
            "steered for {radius} m, drove a circle of {driven} m"
        );
    }
}

/// The median over 13 s at full throttle on the firm lane (after 2 s to
/// settle) of the widest gap between a linkage joint's two anchors \[m\],
/// with `pgs_iterations` in the world's integration parameters, on soil
/// or on rigid contacts.
fn median_joint_gap(pgs_iterations: usize, soil: bool) -> f32 {
    let (mut world, pose) = on_terrain(-60.0, 10.0);
    if !soil {
        world.plugin = None;
    }
    world
        .physics
        .integration_parameters
        .num_internal_pgs_iterations = pgs_iterations;
    let rover = spawn_rocker_bogie(&mut world, pose);
    // The world holds only the linkage's joints until the plugin adds the
    // wheels' soil joints in its first step.
    let linkage: Vec<ImpulseJointHandle> = world
        .physics
        .impulse_joints
        .iter()
        .map(|(h, _)| h)
        .collect();
    let mut gaps = Vec::new();
    for step in 0..(15.0 / DT) as usize {
        let torques = rover.motor_torques(&world.physics.bodies, 1.0);
        rover.drive(&mut world.physics.bodies, torques);
        world.step();
        if step as f32 * DT < 2.0 {
            continue;
        }
        let physics = &world.physics;
        let widest = linkage
            .iter()
            .filter_map(|h| physics.impulse_joints.get(*h))
            .map(|joint| {
                let anchor = |body: RigidBodyHandle, frame: &Pose| {
                    physics.bodies[body].position() * frame.translation
                };
                anchor(joint.body1(), &joint.data.local_frame1)
                    .distance(anchor(joint.body2(), &joint.data.local_frame2))
            })
            .fold(0.0, f32::max);
        gaps.push(widest);
    }
    gaps.sort_by(f32::total_cmp);
    gaps[gaps.len() / 2]
}

/// Every joint of the linkage holds its anchors together (revolute and
/// spherical joints alike), so a gap is the solve's error. At
/// `LINKAGE_PGS_ITERATIONS` the widest stays under 0.6 mm, less than half
/// of what the plugin's own minimum of 4 leaves: the demo's setting
/// holds a wheel to within a few times the firm clay's sinkage of where
/// its linkage puts it.
#[test]
fn the_linkage_holds_at_the_demos_solver_setting() {
    let (plugin_minimum, demo) = (
        median_joint_gap(1, true),
        median_joint_gap(LINKAGE_PGS_ITERATIONS, true),
    );
    println!(
        "widest joint gap: {:.3} mm at the plugin's minimum, {:.3} mm at {LINKAGE_PGS_ITERATIONS}, \
         {:.3} mm on rigid contacts at Rapier's defaults",
        plugin_minimum * 1e3,
        demo * 1e3,
        median_joint_gap(1, false) * 1e3
    );
    assert!(demo < 6e-4, "{} mm", demo * 1e3);
    assert!(demo < 0.5 * plugin_minimum);
}
