//! A ray-cast car as a `SoilVehicle` component in a windowless Bevy app (y
//! up, heading +x), in bevy_rapier3d's default schedule and the fixed one:
//! it comes to rest on sand at the height its springs and the soil's
//! static sinkage predict, it drives on rigid ground as F = m a says, and
//! taking it apart does not panic.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_rapier3d::prelude::*;
use bevy_terramech::{
    BevyTerramechHooks, ModelKind, SoilCollider, SoilVehicle, SoilVehicleControls,
    SoilVehicleTelemetry, TerramechPlugin, TerramechState, WheelControls,
};
use rapier_terramech::{RaycastWheelBuilder, Suspension};
use terramech::{Model, Preset, Wheel};

const DT: f32 = 1.0 / 60.0;
/// Chassis mass \[kg\] and half-extents \[m\].
const MASS: f32 = 400.0;
const HALF: Vec3 = Vec3::new(0.8, 0.15, 0.5);
/// Wheels: radius, width \[m\], spin inertia \[kg m^2\].
const R: f32 = 0.3;
const B: f32 = 0.2;
const INERTIA: f32 = 0.8;
/// Suspension: rest length \[m\], stiffness \[N/m\], damping \[N s/m\].
const REST: f32 = 0.25;
const K: f32 = 4.0e4;
const C: f32 = 4.0e3;
/// The connection points' height below the chassis' centre \[m\].
const DROP: f32 = 0.1;

#[derive(Debug, Clone, Copy)]
enum Schedule {
    PostUpdate,
    FixedUpdate,
}

fn app(schedule: Schedule) -> App {
    let rapier = RapierPhysicsPlugin::<BevyTerramechHooks>::default();
    let rapier = match schedule {
        Schedule::PostUpdate => rapier,
        Schedule::FixedUpdate => rapier.in_fixed_schedule(),
    };
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TransformPlugin,
        rapier,
        TerramechPlugin::default(),
    ))
    .insert_resource(TimestepMode::Fixed {
        dt: DT,
        substeps: 1,
    })
    .insert_resource(Time::<Fixed>::from_seconds(f64::from(DT)))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        f64::from(DT),
    )));
    app
}

fn car() -> SoilVehicle {
    let corners = [(0.6, 0.45), (0.6, -0.45), (-0.6, 0.45), (-0.6, -0.45)];
    SoilVehicle::new(
        corners
            .map(|(x, z)| {
                RaycastWheelBuilder::new(
                    Vec3::new(x, -DROP, z),
                    Suspension::new(REST, K, C),
                    R,
                    B,
                    INERTIA,
                )
            })
            .to_vec(),
    )
}

/// A car whose wheels touch y = 0 on relaxed springs.
fn spawn_car(world: &mut World) -> Entity {
    world
        .spawn((
            RigidBody::Dynamic,
            Collider::cuboid(HALF.x, HALF.y, HALF.z),
            ColliderMassProperties::Mass(MASS),
            Transform::from_xyz(0.0, R + REST + DROP, 0.0),
            Velocity::zero(),
            car(),
        ))
        .id()
}

/// A 40 m box whose top face is y = 0, friction 1.
fn spawn_ground(world: &mut World, soil: Option<Preset>) {
    let mut ground = world.spawn((
        Collider::cuboid(20.0, 0.5, 20.0),
        Friction::coefficient(1.0),
        Transform::from_xyz(0.0, -0.5, 0.0),
    ));
    if let Some(preset) = soil {
        ground.insert(SoilCollider::new(preset.soil(), ModelKind::WongReece));
    }
}

fn gravity(app: &mut App) -> f32 {
    let world = app.world_mut();
    world
        .query::<&RapierConfiguration>()
        .single(world)
        .expect("one context")
        .gravity
        .length()
}

/// At rest on LETE sand after 3 s the chassis stands still at the height
/// the springs and the soil give independently: each wheel carries a
/// quarter of the weight, sinks to the model's static sinkage under it and
/// compresses its spring by it over K.
#[test]
fn a_soil_vehicle_rests_on_sand_where_its_springs_and_the_soil_put_it() {
    for schedule in [Schedule::PostUpdate, Schedule::FixedUpdate] {
        let mut app = app(schedule);
        spawn_ground(app.world_mut(), Some(Preset::LeteSand));
        let chassis = spawn_car(app.world_mut());
        for _ in 0..180 {
            app.update();
        }
        let g = gravity(&mut app);
        let quarter = MASS * g / 4.0;
        let model = Model::from(Preset::LeteSand);
        let sinkage = model
            .sinkage_for_load(
                &Wheel::new(f64::from(R), f64::from(B)).unwrap(),
                f64::from(quarter),
                0.0,
            )
            .unwrap() as f32;
        let predicted = R - sinkage + (REST - quarter / K) + DROP;
        let world = app.world();
        let height = world.get::<Transform>(chassis).unwrap().translation.y;
        let v = world.get::<Velocity>(chassis).unwrap().linear.length();
        let telemetry = &world.get::<SoilVehicleTelemetry>(chassis).unwrap().0;
        assert_eq!(telemetry.len(), 4, "{schedule:?}");
        assert!(
            telemetry
                .iter()
                .all(|t| t.wheel.in_contact && t.wheel.soil.is_some()),
            "{schedule:?}: {telemetry:?}"
        );
        assert!(
            (height - predicted).abs() < 2e-3 && v < 1e-2,
            "{schedule:?}: chassis at {height} m moving at {v} m/s; predicted {predicted} m (sinkage {sinkage} m)"
        );
    }
}

/// On rigid ground a constant torque T on each wheel, small enough not to
/// slip, accelerates the car (chassis and wheel spin inertia) at
/// 4 T / r / (m + 4 I / r^2): the chassis' speed after 0.5 s, from rest.
#[test]
fn on_rigid_ground_a_soil_vehicle_accelerates_as_its_torque_says() {
    for schedule in [Schedule::PostUpdate, Schedule::FixedUpdate] {
        let mut app = app(schedule);
        spawn_ground(app.world_mut(), None);
        let chassis = spawn_car(app.world_mut());
        for _ in 0..60 {
            app.update();
        }
        let torque = 100.0;
        app.world_mut()
            .entity_mut(chassis)
            .insert(SoilVehicleControls(vec![
                WheelControls {
                    engine_torque: torque,
                    ..WheelControls::default()
                };
                4
            ]));
        let v0 = app.world().get::<Velocity>(chassis).unwrap().linear.x;
        let steps = 30;
        for _ in 0..steps {
            app.update();
        }
        let v = app.world().get::<Velocity>(chassis).unwrap().linear.x;
        let a = 4.0 * torque / R / (MASS + 4.0 * INERTIA / (R * R));
        let predicted = v0 + a * steps as f32 * DT;
        assert!(
            (v - predicted).abs() < 0.03 * predicted,
            "{schedule:?}: {v} m/s after {steps} steps, predicted {predicted} m/s"
        );
    }
}

/// Removing the component takes the vehicle out of the plugin; despawning
/// a chassis, and a vehicle with an invalid wheel, do not panic.
#[test]
fn removing_and_despawning_a_soil_vehicle_do_not_panic() {
    let mut app = app(Schedule::PostUpdate);
    spawn_ground(app.world_mut(), Some(Preset::LeteSand));
    let kept = spawn_car(app.world_mut());
    let despawned = spawn_car(app.world_mut());
    let mut bad = car();
    bad.wheels[0] = RaycastWheelBuilder::new(Vec3::ZERO, Suspension::new(REST, K, C), -1.0, B, 1.0);
    let invalid = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::cuboid(HALF.x, HALF.y, HALF.z),
            Transform::from_xyz(5.0, 1.0, 0.0),
            bad,
        ))
        .id();
    for _ in 0..10 {
        app.update();
    }
    let state = app.world().resource::<TerramechState>();
    assert!(state.vehicle(kept).is_some() && state.vehicle(despawned).is_some());
    assert!(state.vehicle(invalid).is_none());
    assert_eq!(state.plugin.vehicles.len(), 2);
    app.world_mut().entity_mut(kept).remove::<SoilVehicle>();
    app.world_mut().despawn(despawned);
    for _ in 0..10 {
        app.update();
    }
    let state = app.world().resource::<TerramechState>();
    assert_eq!(state.plugin.vehicles.len(), 0);
    assert!(app.should_exit().is_none());
}
