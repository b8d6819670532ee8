//! Ray-cast vehicles on soil: the paper's single wheel as a ray-cast wheel
//! against the history-free steady state, a ray-cast car set down on the
//! stiffest and the softest presets at real-time steps, and the ground a
//! wheel finds over a gap by each query.

use rapier_terramech::{
    GroundQuery, RaycastWheelBuilder, SoilVehicle, SoilVehicleHandle, Suspension,
};
use rapier3d::prelude::*;
use terramech::steady::{Actuation, single_wheel_steady_state};
use terramech::{Model, Preset, Support, Wheel};
use testbed::rig::{G, INERTIA, LOAD, MASS, RADIUS, WIDTH};
use testbed::world::SoilWorld;

/// The section 4.2 rig with its wheel hung on a stiff, critically damped
/// suspension under a 116 kg chassis that moves along x and z only.
struct RaycastRig {
    world: SoilWorld,
    chassis: RigidBodyHandle,
    vehicle: SoilVehicleHandle,
}

const STIFFNESS: f32 = 5.0e4;
const REST_LENGTH: f32 = 0.3;

impl RaycastRig {
    fn new(model: Model, dt: f32) -> Self {
        Self::free_sideways(model, dt, false)
    }

    /// The rig, its chassis also free to move sideways (along y) if
    /// `sideways`.
    fn free_sideways(model: Model, dt: f32, sideways: bool) -> Self {
        let (mut world, _) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
        let z0 = model.sinkage_for_load(&Wheel::paper(), LOAD, 0.0).unwrap() as f32;
        let compression = MASS * G / STIFFNESS;
        let chassis = world.physics.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(
                    0.0,
                    0.0,
                    RADIUS - z0 + REST_LENGTH - compression,
                ))
                .enabled_translations(true, sideways, true)
                .enabled_rotations(false, false, false)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(Vector::ZERO, MASS, Vector::ONE)),
        );
        let damping = 2.0 * (STIFFNESS * MASS).sqrt();
        let wheel = RaycastWheelBuilder::new(
            Vector::ZERO,
            Suspension::new(REST_LENGTH, STIFFNESS, damping),
            RADIUS,
            WIDTH,
            INERTIA,
        )
        .direction(-Vector::Z)
        .axle(Vector::Y)
        .build()
        .unwrap();
        let plugin = world.plugin.as_mut().unwrap();
        let vehicle = plugin
            .vehicles
            .insert(SoilVehicle::new(chassis, vec![wheel]));
        Self {
            world,
            chassis,
            vehicle,
        }
    }

    fn step(&mut self, torque: f32, pull: f32) {
        let w = &mut self.world;
        let plugin = w.plugin.as_mut().unwrap();
        plugin.vehicles.get_mut(self.vehicle).unwrap().wheels[0].engine_torque = torque;
        let b = &mut w.physics.bodies[self.chassis];
        b.reset_forces(false);
        let direction = if b.linvel().x < 0.0 { -1.0 } else { 1.0 };
        b.add_force(Vector::X * (-pull * direction), true);
        plugin.step_world(&mut w.physics, &(), &());
    }

    fn spin(&self) -> f32 {
        let plugin = self.world.plugin.as_ref().unwrap();
        plugin.vehicles.get(self.vehicle).unwrap().wheels[0].spin()
    }

    fn vx(&self) -> f32 {
        self.world.physics.bodies[self.chassis].linvel().x
    }
}

/// Section 4.2 (eq. 19 actuation with T_max, a pull against the motion):
/// the ray-cast wheel's end-of-run slip, spin and speed are within 1% of
/// the steady state the model predicts without simulating, as the body
/// wheel's are (`tests/paper_section4.rs`).
#[test]
fn the_papers_wheel_as_a_raycast_wheel_reaches_the_predicted_steady_state() {
    let wong_reece = Model::from(Preset::Table1);
    for (t_max, pull) in [(150.0, 150.0), (250.0, 250.0)] {
        for dt in [1.0 / 60.0, 1.0 / 30.0] {
            let mut rig = RaycastRig::new(wong_reece, dt);
            let actuation = Actuation::paper(t_max).unwrap();
            for _ in 0..(30.0 / dt) as usize {
                let torque = actuation.torque(f64::from(rig.spin())) as f32;
                rig.step(torque, pull);
                assert!(rig.vx().is_finite() && rig.spin().is_finite());
            }
            let predicted = single_wheel_steady_state(
                &wong_reece,
                &Wheel::paper(),
                Support::Load(LOAD),
                f64::from(pull),
                &actuation,
            )
            .unwrap();
            let (vx, omega) = (f64::from(rig.vx()), f64::from(rig.spin()));
            let slip = 1.0 - vx / (f64::from(RADIUS) * omega);
            let checks = [
                ("slip", slip, predicted.point.slip),
                ("omega", omega, predicted.omega),
                ("v_x", vx, predicted.vx),
            ];
            for (name, got, want) in checks {
                assert!(
                    (got - want).abs() < 0.01 * want.abs(),
                    "T_max {t_max}, dt {dt}: {name} {got} against {want}"
                );
            }
        }
    }
}

/// Driven forward on LETE sand at section 4.2's steady state (T_max 150 N m
/// against a 150 N pull) with a steady sideways pull F on its chassis, the
/// single ray-cast wheel drifts at the side slip angle where
/// the model's lateral force balances the pull: tan(beta) = v_y / v_x of
/// the chassis against the root of F_y(beta) = -F at the wheel's slip and
/// sinkage, both read from the bodies and the springs (sinkage = r + the
/// spring's length under the load - the hub's height).
#[test]
fn pulled_sideways_a_raycast_wheel_drifts_at_the_models_slip_angle() {
    let model = Model::from(Preset::LeteSand);
    let Model::WongReece(soil) = model else {
        unreachable!()
    };
    let dt = 1.0 / 60.0;
    let mut rig = RaycastRig::free_sideways(model, dt, true);
    let pull = 150.0;
    let actuation = Actuation::paper(150.0).unwrap();
    for _ in 0..(30.0 / dt) as usize {
        let torque = actuation.torque(f64::from(rig.spin())) as f32;
        rig.world.physics.bodies[rig.chassis].reset_forces(false);
        rig.world.physics.bodies[rig.chassis].add_force(Vector::new(-150.0, pull, 0.0), true);
        let plugin = rig.world.plugin.as_mut().unwrap();
        plugin.vehicles.get_mut(rig.vehicle).unwrap().wheels[0].engine_torque = torque;
        plugin.step_world(&mut rig.world.physics, &(), &());
    }
    let body = &rig.world.physics.bodies[rig.chassis];
    let (v, height) = (body.linvel(), body.translation().z);
    let spin = rig.spin();
    let slip = f64::from(1.0 - v.x / (RADIUS * spin));
    let spring = REST_LENGTH - MASS * G / STIFFNESS;
    let sinkage = f64::from(RADIUS + spring - height);
    let wheel = Wheel::paper();
    let lateral = |tan: f64| {
        soil.resultants_with_side_slip(
            &wheel,
            sinkage,
            slip,
            terramech::SideSlip {
                tan_angle: tan,
                gravity: f64::from(G),
            },
        )
        .fy()
    };
    // F_y falls with tan(beta) from 0: bisect F_y + pull = 0.
    let (mut lo, mut hi) = (0.0, 1.0);
    assert!(
        lateral(hi) + f64::from(pull) < 0.0,
        "the pull is more than the soil holds"
    );
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if lateral(mid) + f64::from(pull) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let predicted = 0.5 * (lo + hi);
    let measured = f64::from(v.y / v.x);
    assert!(
        v.x > 0.5 && (measured - predicted).abs() < 0.01 * predicted,
        "tan(beta) {measured} (v = {v:?}), the model's {predicted} at slip {slip}, sinkage {sinkage} m"
    );
}

/// A 1200 kg ray-cast car with four 0.35 m wheels on springs of 40 kN/m,
/// set down at rest with its wheels on the surface of `model`'s box.
fn car(model: Model, dt: f32, gravity: f32) -> (SoilWorld, RigidBodyHandle, SoilVehicleHandle) {
    let (world, _) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
    car_in(world, gravity)
}

/// [`car`] in `world`, whose ground's top face is z = 0.
fn car_in(mut world: SoilWorld, gravity: f32) -> (SoilWorld, RigidBodyHandle, SoilVehicleHandle) {
    world.physics.gravity = Vector::new(0.0, 0.0, -gravity);
    let (radius, width, rest, stiffness) = (0.35, 0.25, 0.4, 4.0e4);
    let quarter = 1200.0 / 4.0;
    let damping = 2.0 * (stiffness * quarter).sqrt();
    // The connection points are 0.15 m below the chassis' centre.
    let height = radius + rest + 0.15;
    let chassis = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, height))
            .can_sleep(false),
    );
    world.physics.colliders.insert_with_parent(
        ColliderBuilder::cuboid(1.0, 0.5, 0.15).mass(1200.0),
        chassis,
        &mut world.physics.bodies,
    );
    let wheels = [(0.9, 0.6), (0.9, -0.6), (-0.9, 0.6), (-0.9, -0.6)]
        .map(|(x, y)| {
            RaycastWheelBuilder::new(
                Vector::new(x, y, -0.15),
                Suspension::new(rest, stiffness, damping),
                radius,
                width,
                1.2,
            )
            .direction(-Vector::Z)
            .axle(Vector::Y)
            .build()
            .unwrap()
        })
        .to_vec();
    let plugin = world.plugin.as_mut().unwrap();
    let vehicle = plugin.vehicles.insert(SoilVehicle::new(chassis, wheels));
    (world, chassis, vehicle)
}

/// Set down at rest on heavy clay (the stiffest preset), LETE sand and
/// snow (the softest), at 1/60 and 1/30 s, under Earth and Moon gravity:
/// nothing goes non-finite, the chassis never falls through, every wheel
/// stays on the soil and the car comes to rest.
#[test]
fn a_raycast_car_set_down_on_the_stiffest_and_softest_soils_comes_to_rest() {
    for preset in [Preset::HeavyClay, Preset::LeteSand, Preset::Snow] {
        for dt in [1.0 / 60.0, 1.0 / 30.0] {
            for gravity in [9.81, 1.62] {
                let what = format!("{preset:?} at dt {dt}, g {gravity}");
                let (mut world, chassis, vehicle) = car(Model::from(preset), dt, gravity);
                for _ in 0..(8.0 / dt) as usize {
                    let plugin = world.plugin.as_mut().unwrap();
                    plugin.step_world(&mut world.physics, &(), &());
                    let z = world.physics.bodies[chassis].translation().z;
                    assert!(z.is_finite() && z > 0.1, "{what}: chassis at z = {z}");
                }
                let body = &world.physics.bodies[chassis];
                let speed = body.linvel().length();
                assert!(speed < 0.01, "{what}: still moving at {speed} m/s");
                let plugin = world.plugin.as_ref().unwrap();
                for w in &plugin.vehicles.get(vehicle).unwrap().wheels {
                    let t = w.telemetry();
                    assert!(t.wheel.in_contact && t.spin.is_finite(), "{what}: {t:?}");
                }
            }
        }
    }
}

/// Loaded quasi-statically (gravity rising along a smoothstep over 6 s, as
/// the body wheels' car is loaded in `tests/any_vehicle.rs`), the
/// suspensions carry the weight within 2% and each wheel sits within 2% of
/// the static sinkage of the normal force it reports (the model's,
/// history-free), on heavy clay, LETE sand and snow, on Earth and the Moon
/// (on Earth the snow holds the wheels at their axles, flagged clamped).
#[test]
fn loaded_slowly_each_raycast_wheel_sits_at_its_loads_static_sinkage() {
    let geometry = Wheel::new(0.35, 0.25).unwrap();
    for preset in [Preset::HeavyClay, Preset::LeteSand, Preset::Snow] {
        let model = Model::from(preset);
        for gravity in [9.81, 1.62] {
            let what = format!("{preset:?}, g {gravity}");
            let dt = 1.0 / 60.0;
            let (mut world, _, vehicle) = car(model, dt, 0.0);
            let (ramp, hold) = (6.0, 2.0);
            for k in 0..((ramp + hold) / dt) as usize {
                let t = (k as f32 * dt / ramp).min(1.0);
                let g = gravity * t * t * (3.0 - 2.0 * t);
                world.physics.gravity = Vector::new(0.0, 0.0, -g);
                let plugin = world.plugin.as_mut().unwrap();
                plugin.step_world(&mut world.physics, &(), &());
            }
            let plugin = world.plugin.as_ref().unwrap();
            let wheels = &plugin.vehicles.get(vehicle).unwrap().wheels;
            let carried: f32 = wheels.iter().map(|w| w.telemetry().suspension_force).sum();
            let weight = 1200.0 * gravity;
            assert!(
                (carried - weight).abs() < 0.02 * weight,
                "{what}: the suspensions carry {carried} N of {weight} N"
            );
            for w in wheels {
                let t = w.telemetry();
                let normal = f64::from(t.wheel.components[0].applied);
                // Snow cannot carry a quarter of the car on Earth: the
                // wheel is held at its axle, and says so.
                let Ok(z) = model.sinkage_for_load(&geometry, normal, 0.0) else {
                    assert!(
                        t.wheel.clamped,
                        "{what}: {normal} N on the snow, not clamped"
                    );
                    continue;
                };
                let z = z as f32;
                assert!(
                    (t.wheel.sinkage - z).abs() < 0.02 * z,
                    "{what}: sinkage {} against {z} for {normal} N",
                    t.wheel.sinkage
                );
            }
        }
    }
}

/// On a collider that is not soil the wheels are rigid ray-cast wheels: at
/// rest each spring carries a quarter of the weight at the compression
/// that quarter gives it, and driven the car accelerates at what its
/// torque and the ground's friction allow.
#[test]
fn on_rigid_ground_a_raycast_car_rests_on_its_springs_and_drives() {
    let mut world = SoilWorld::new(1.0 / 60.0, true);
    world.physics.colliders.insert(
        ColliderBuilder::cuboid(1000.0, 1000.0, 1.0)
            .translation(Vector::new(0.0, 0.0, -1.0))
            .friction(0.8),
    );
    let (mut world, chassis, vehicle) = car_in(world, 9.81);
    for _ in 0..480 {
        step(&mut world);
    }
    let plugin = world.plugin.as_ref().unwrap();
    for w in &plugin.vehicles.get(vehicle).unwrap().wheels {
        let t = w.telemetry();
        let quarter = 1200.0 * 9.81 / 4.0;
        assert!(t.wheel.in_contact && t.wheel.soil.is_none(), "{t:?}");
        assert!(
            (t.suspension_force - quarter).abs() < 0.02 * quarter,
            "{t:?}"
        );
        let compression = 0.4 - t.suspension_length;
        assert!((compression - quarter / 4.0e4).abs() < 0.02 * quarter / 4.0e4);
    }
    // 200 N m per wheel: 571 N at each 0.35 m rim, within the friction.
    for _ in 0..60 {
        let plugin = world.plugin.as_mut().unwrap();
        for w in &mut plugin.vehicles.get_mut(vehicle).unwrap().wheels {
            w.engine_torque = 200.0;
        }
        step(&mut world);
    }
    let v = world.physics.bodies[chassis].linvel().x;
    // m a = 4 T / r less what spins the wheels up: I a / r^2 per wheel.
    let a = 4.0 * 200.0 / 0.35 / (1200.0 + 4.0 * 1.2 / (0.35 * 0.35));
    assert!((v - a).abs() < 0.03 * a, "{v} m/s after 1 s, against {a}");
}

/// Driven with 300 N m per wheel on LETE sand, where the steady state gives
/// that torque a positive pull, the car drives off.
#[test]
fn driven_on_sand_a_raycast_car_drives_off() {
    let (mut world, chassis, vehicle) = car(Model::from(Preset::LeteSand), 1.0 / 60.0, 9.81);
    for k in 0..360 {
        let plugin = world.plugin.as_mut().unwrap();
        for w in &mut plugin.vehicles.get_mut(vehicle).unwrap().wheels {
            w.engine_torque = if k < 60 { 0.0 } else { 300.0 };
        }
        plugin.step_world(&mut world.physics, &(), &());
    }
    let v = world.physics.bodies[chassis].linvel().x;
    assert!(v > 1.0, "{v} m/s after 5 s of drive");
}

/// The demo's rover built both ways, its wheels on revolute joints and as
/// its ray-cast twin, driven at full throttle by the same motors on three
/// soils: both reach the steady state the model predicts for a quarter of
/// the rover's weight at zero pull (history-free), speed, slip and sinkage
/// within 2%. (On dry sand and lunar regolith that steady state is at a
/// slightly negative slip, which neither rover settles at: both run 2-3%
/// slower, within 0.6% of each other.)
#[test]
fn the_rover_and_its_raycast_twin_reach_the_same_steady_state() {
    use testbed::rover::{RaycastRover, RaycastTuning, Rover, RoverSpec, motor};
    let spec = RoverSpec::default();
    let dt = 1.0 / 60.0;
    let load = f64::from((spec.chassis_mass + 4.0 * spec.wheel_mass) / 4.0 * G);
    let wheel = Wheel::new(f64::from(spec.wheel_radius), f64::from(spec.wheel_width)).unwrap();
    for preset in [Preset::LeteSand, Preset::SandyLoam, Preset::ClayeySoil] {
        let model = Model::from(preset);
        let predicted =
            single_wheel_steady_state(&model, &wheel, Support::Load(load), 0.0, &motor()).unwrap();
        // Mean over the wheels: speed, slip and sinkage.
        let check = |what: &str, v: f32, slip: f32, sinkage: f32| {
            let checks = [
                ("speed", f64::from(v), predicted.vx),
                ("slip", f64::from(slip), predicted.point.slip),
                ("sinkage", f64::from(sinkage), predicted.point.sinkage),
            ];
            for (name, got, want) in checks {
                assert!(
                    (got - want).abs() < 0.02 * want.abs(),
                    "{preset:?}, {what}: {name} {got} against the steady state's {want}"
                );
            }
        };
        let seconds = 25.0;
        let steps = (seconds / dt) as usize;
        let (mut world, _) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
        let rover = Rover::spawn_in(
            &mut world,
            Pose::IDENTITY,
            rapier_terramech::ApplicationMode::Implicit,
            rapier_terramech::Regularization::default(),
        );
        for _ in 0..steps {
            let torques = rover.motor_torques(&world.physics.bodies, 1.0);
            rover.drive(&mut world.physics.bodies, torques);
            let plugin = world.plugin.as_mut().unwrap();
            plugin.step_world(&mut world.physics, &(), &());
        }
        let plugin = world.plugin.as_ref().unwrap();
        let telemetry: Vec<_> = rover
            .wheels
            .unwrap()
            .map(|h| *plugin.wheels.get(h).unwrap().telemetry())
            .to_vec();
        let mean = |f: fn(&rapier_terramech::WheelTelemetry) -> f32| {
            telemetry.iter().map(f).sum::<f32>() / 4.0
        };
        let v = world.physics.bodies[rover.chassis].linvel().x;
        check("body wheels", v, mean(|t| t.slip), mean(|t| t.sinkage));

        let (mut world, _) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
        let twin = {
            let physics = &mut world.physics;
            let plugin = world.plugin.as_mut().unwrap();
            RaycastRover::spawn(
                &spec,
                &RaycastTuning::TWIN,
                Pose::IDENTITY,
                &mut physics.bodies,
                &mut physics.colliders,
                plugin,
            )
        };
        for _ in 0..steps {
            let plugin = world.plugin.as_mut().unwrap();
            twin.drive(plugin, 1.0);
            plugin.step_world(&mut world.physics, &(), &());
        }
        let plugin = world.plugin.as_ref().unwrap();
        let wheels = &plugin.vehicles.get(twin.vehicle).unwrap().wheels;
        let mean = |f: fn(&rapier_terramech::RaycastWheelTelemetry) -> f32| {
            wheels.iter().map(|w| f(w.telemetry())).sum::<f32>() / 4.0
        };
        let v = world.physics.bodies[twin.chassis].linvel().x;
        check(
            "ray-cast twin",
            v,
            mean(|t| t.wheel.slip),
            mean(|t| t.wheel.sinkage),
        );
    }
}

/// Faults a game meets: a NaN drive torque, a car dropped upside down, a
/// car in the air, its chassis removed. Nothing panics, nothing non-finite
/// reaches the world.
#[test]
fn a_raycast_car_survives_nan_controls_flips_flight_and_removal() {
    let model = Model::from(Preset::LeteSand);
    let finite = |world: &SoilWorld| {
        world
            .physics
            .bodies
            .iter()
            .all(|(_, b)| b.translation().is_finite() && b.linvel().is_finite())
    };
    // A NaN torque on one wheel.
    let (mut world, _, vehicle) = car(model, 1.0 / 60.0, 9.81);
    world
        .plugin
        .as_mut()
        .unwrap()
        .vehicles
        .get_mut(vehicle)
        .unwrap()
        .wheels[0]
        .engine_torque = f32::NAN;
    for _ in 0..120 {
        step(&mut world);
    }
    assert!(finite(&world));
    let wheels = wheels_of(&world, vehicle);
    assert!(wheels.iter().all(|w| w.spin().is_finite()));
    // Upside down, dropped from 1 m.
    let (mut world, chassis, _) = car(model, 1.0 / 60.0, 9.81);
    let body = &mut world.physics.bodies[chassis];
    body.set_position(
        Pose::from_parts(
            Vector::new(0.0, 0.0, 1.5),
            Rotation::from_axis_angle(Vector::X, std::f32::consts::PI),
        ),
        true,
    );
    for _ in 0..240 {
        step(&mut world);
    }
    assert!(finite(&world));
    // In the air, driven: the wheels spin up, the chassis falls freely.
    let (mut world, chassis, vehicle) = car(model, 1.0 / 60.0, 9.81);
    world.physics.bodies[chassis].set_translation(Vector::new(0.0, 0.0, 20.0), true);
    for w in &mut world
        .plugin
        .as_mut()
        .unwrap()
        .vehicles
        .get_mut(vehicle)
        .unwrap()
        .wheels
    {
        w.engine_torque = 10.0;
    }
    for _ in 0..30 {
        step(&mut world);
    }
    let wheels = wheels_of(&world, vehicle);
    for w in wheels {
        // 0.5 s of 10 N m on 1.2 kg m^2.
        assert!((w.spin() - 10.0 * 0.5 / 1.2).abs() < 0.05, "{}", w.spin());
        assert!(!w.telemetry().wheel.in_contact);
    }
    let vz = world.physics.bodies[chassis].linvel().z;
    assert!((vz + 9.81 * 0.5).abs() < 0.05, "{vz} m/s");
    // The chassis removed.
    let physics = &mut world.physics;
    physics.bodies.remove(
        chassis,
        &mut physics.islands,
        &mut physics.colliders,
        &mut physics.impulse_joints,
        &mut physics.multibody_joints,
        true,
    );
    for _ in 0..10 {
        step(&mut world);
    }
    assert!(finite(&world));
}

/// Braked from 3 m/s with 400 N m per wheel on LETE sand, the car stops and
/// no wheel turns back; parked across a 15 degree side slope it holds.
#[test]
fn a_raycast_car_brakes_to_a_stop_and_parks_on_a_side_slope() {
    let model = Model::from(Preset::LeteSand);
    let dt = 1.0 / 60.0;
    let (mut world, chassis, vehicle) = car(model, dt, 9.81);
    for _ in 0..120 {
        step(&mut world);
    }
    world.physics.bodies[chassis].set_linvel(Vector::X * 3.0, true);
    for w in &mut world
        .plugin
        .as_mut()
        .unwrap()
        .vehicles
        .get_mut(vehicle)
        .unwrap()
        .wheels
    {
        w.set_spin(3.0 / 0.35);
        w.brake = 400.0;
    }
    let pitch = |b: &RigidBody| (b.rotation() * Vector::X).z;
    let (mut furthest, mut pitch_there) = (f32::MIN, 0.0);
    for _ in 0..360 {
        step(&mut world);
        let b = &world.physics.bodies[chassis];
        if b.translation().x > furthest {
            (furthest, pitch_there) = (b.translation().x, pitch(b));
        }
        // The brake never turns a wheel backwards.
        let wheels = wheels_of(&world, vehicle);
        assert!(
            wheels.iter().all(|w| w.spin() >= -1e-3),
            "a wheel rolls back"
        );
    }
    let body = &world.physics.bodies[chassis];
    let (v, x) = (body.linvel().x, body.translation().x);
    // The chassis pitches forward on its springs as it stops and back
    // after, about its wheels' contact points, which hold: its centre
    // returns by the pitch's change times its height, within 5 mm.
    let pitch_back = (pitch(body) - pitch_there).abs() * body.translation().z + 5e-3;
    assert!(
        v.abs() < 0.01 && x > furthest - pitch_back && furthest > 0.5,
        "{v} m/s at {x} m, furthest {furthest} m"
    );

    let tilt = Rotation::from_axis_angle(Vector::X, 15f32.to_radians());
    let (world, _) = SoilWorld::on_soil_box(Some(model), dt, tilt);
    let (mut world, chassis, _) = car_in(world, 9.81);
    let body = &mut world.physics.bodies[chassis];
    let pose = *body.position();
    body.set_position(Pose::from_parts(tilt * pose.translation, tilt), true);
    for _ in 0..60 {
        step(&mut world);
    }
    let start = world.physics.bodies[chassis].translation();
    for _ in 0..300 {
        step(&mut world);
    }
    let drift = (world.physics.bodies[chassis].translation() - start).length();
    assert!(drift < 2e-3, "the parked car slid {drift} m in 5 s");
}

/// One step of `world` through its plugin.
/// Over a gap 0.3 m wide and 0.1 m deep between two rigid blocks, a wheel
/// of r = 0.2794 m whose ground is its cylinder rests on the gap's edges,
/// its hub sqrt(r^2 - 0.15^2) above them; one whose ground is the ray along
/// its suspension meets the gap's floor, its hub r above it. Both are
/// judged by the chassis' height, the hub's plus the suspension's length
/// under the chassis' weight.
#[test]
fn over_a_narrow_gap_the_cylinder_rests_on_the_edges_and_the_ray_finds_the_floor() {
    let (half_gap, depth) = (0.15f32, 0.1f32);
    let on_edges = (RADIUS * RADIUS - half_gap * half_gap).sqrt();
    let on_floor = RADIUS - depth;
    let compression = MASS * G / STIFFNESS;
    for (query, hub) in [
        (GroundQuery::Ray, on_floor),
        (GroundQuery::Cylinder, on_edges),
    ] {
        let mut world = SoilWorld::new(1.0 / 60.0, true);
        let colliders = &mut world.physics.colliders;
        for x in [-(5.0 + half_gap), 5.0 + half_gap] {
            colliders.insert(
                ColliderBuilder::cuboid(5.0, 5.0, 1.0).translation(Vector::new(x, 0.0, -1.0)),
            );
        }
        colliders.insert(
            ColliderBuilder::cuboid(half_gap, 5.0, 1.0).translation(Vector::new(
                0.0,
                0.0,
                -1.0 - depth,
            )),
        );
        let chassis = world.physics.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, RADIUS + REST_LENGTH))
                .enabled_translations(false, false, true)
                .enabled_rotations(false, false, false)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(Vector::ZERO, MASS, Vector::ONE)),
        );
        let wheel = RaycastWheelBuilder::new(
            Vector::ZERO,
            Suspension::new(REST_LENGTH, STIFFNESS, 2.0 * (STIFFNESS * MASS).sqrt()),
            RADIUS,
            WIDTH,
            INERTIA,
        )
        .direction(-Vector::Z)
        .axle(Vector::Y)
        .ground_query(query)
        .build()
        .unwrap();
        let plugin = world.plugin.as_mut().unwrap();
        plugin
            .vehicles
            .insert(SoilVehicle::new(chassis, vec![wheel]));
        for _ in 0..180 {
            step(&mut world);
        }
        let z = world.physics.bodies[chassis].translation().z;
        let want = hub + REST_LENGTH - compression;
        assert!(
            (z - want).abs() < 2e-3,
            "{query:?}: the chassis at {z} m, the geometry puts it at {want} m"
        );
    }
}

fn step(world: &mut SoilWorld) {
    let plugin = world.plugin.as_mut().unwrap();
    plugin.step_world(&mut world.physics, &(), &());
}

/// The wheels of `vehicle` in `world`.
fn wheels_of(world: &SoilWorld, vehicle: SoilVehicleHandle) -> &[rapier_terramech::RaycastWheel] {
    &world
        .plugin
        .as_ref()
        .unwrap()
        .vehicles
        .get(vehicle)
        .unwrap()
        .wheels
}
