//! The rover demo's world, headless: loose sand against firm ground, the
//! ramp, and turning, for the rocker-bogie and the four-wheel rover.

use std::path::Path;

use bevy::asset::io::file::FileAssetReader;
use bevy::asset::io::{
    AssetReader, AssetReaderError, AssetSourceBuilder, AssetSourceId, ErasedAssetReader,
    PathStream, Reader,
};
use bevy::ecs::schedule::{LogLevel, ScheduleBuildSettings, ScheduleLabel};
use bevy::prelude::*;
use rover_demo::*;

const DT: f32 = 1.0 / 60.0;

fn heightmap() -> Heightmap {
    Heightmap::load(&assets_dir().join("terrain/heightmap.png")).unwrap()
}

/// Drives `vehicle` from (x, z) with `drive` for `seconds`; returns the
/// metrics and the chassis transform.
fn drive_from(
    vehicle: Vehicle,
    x: f32,
    z: f32,
    drive: Drive,
    seconds: f32,
) -> (Metrics, Transform) {
    drive_watching(vehicle, x, z, drive, seconds, |_| {})
}

/// [`drive_from`], handing `watch` the chassis transform after every step.
fn drive_watching(
    vehicle: Vehicle,
    x: f32,
    z: f32,
    drive: Drive,
    seconds: f32,
    mut watch: impl FnMut(&Transform),
) -> (Metrics, Transform) {
    let setup = RoverSetup {
        start: Vec2::new(x, z),
        vehicle,
        ..RoverSetup::default()
    };
    let mut app = headless_app(setup, heightmap(), DT).expect("the soils load");
    *app.world_mut().resource_mut::<Drive>() = drive;
    let mut transform = Transform::default();
    for _ in 0..(seconds / DT) as usize {
        app.update();
        let world = app.world_mut();
        transform = *world
            .query_filtered::<&Transform, With<RoverChassis>>()
            .single(world)
            .unwrap();
        watch(&transform);
    }
    (*app.world().resource::<Metrics>(), transform)
}

const FULL: Drive = Drive {
    throttle: 1.0,
    steer: 0.0,
};

#[test]
fn loose_sand_sinks_deeper_and_slips_more_than_firm_ground() {
    for vehicle in [Vehicle::RockerBogie, Vehicle::FourWheel] {
        let (firm, _) = drive_from(vehicle, -60.0, -15.0, FULL, 8.0);
        let (sand, _) = drive_from(vehicle, -60.0, 15.0, FULL, 8.0);
        println!("{vehicle:?}: firm {firm:?}\nsand {sand:?}");
        assert!(firm.finite && sand.finite && firm.upright && sand.upright);
        assert!(
            sand.max_sinkage > 1.5 * firm.max_sinkage,
            "{vehicle:?}: sinkage sand {} firm {}",
            sand.max_sinkage,
            firm.max_sinkage
        );
        assert!(
            sand.mean_slip() > firm.mean_slip(),
            "{vehicle:?}: slip sand {} firm {}",
            sand.mean_slip(),
            firm.mean_slip()
        );
        assert!(
            firm.distance > 5.0,
            "{vehicle:?}: firm distance {}",
            firm.distance
        );
    }
}

#[test]
fn climbs_the_firm_ramp_and_slows_on_the_sand_ramp() {
    let (firm, firm_end) = drive_from(Vehicle::FourWheel, 5.0, -15.0, FULL, 20.0);
    let (sand, sand_end) = drive_from(Vehicle::FourWheel, 5.0, 15.0, FULL, 20.0);
    println!("firm {firm:?} {firm_end:?}\nsand {sand:?} {sand_end:?}");
    assert!(
        firm_end.translation.y > 4.0,
        "firm ramp reached {}",
        firm_end.translation
    );
    assert!(
        sand_end.translation.x < firm_end.translation.x,
        "sand {} vs firm {}",
        sand_end.translation,
        firm_end.translation
    );
}

#[test]
fn skid_steering_turns_the_rover() {
    let steer = Drive {
        throttle: 0.0,
        steer: 1.0,
    };
    // The yaw summed step by step, so that a turn past half a revolution
    // still counts.
    let (mut yaw, mut last) = (0.0f32, Vec3::X);
    let (m, _) = drive_watching(Vehicle::FourWheel, -60.0, -15.0, steer, 10.0, |transform| {
        let heading = transform.rotation * Vec3::X;
        yaw += (last.x * heading.z - last.z * heading.x).atan2(last.dot(heading));
        last = heading;
    });
    println!("{m:?} yaw {yaw}");
    // Steering left turns the heading from +x towards -z.
    assert!(yaw < -0.3, "yaw {yaw} rad");
    assert!(m.upright);
}

/// Driven straight from the firm ground onto the loose sand, the rover
/// keeps going, and each wheel's sinkage on the sand is
/// within 10% of the steady state's at its load and slip (the sand's
/// Wong-Reece model, `Model::sinkage_for_load`, for the wheel's geometry
/// in the plugin), on soil without records, where the wheels behind meet
/// virgin soil as the steady state does.
#[test]
fn drives_from_the_firm_ground_onto_the_sand_and_keeps_going() {
    use bevy_terramech::{SoilWheelTelemetry, TerramechState};
    use terramech::Model;
    let soil = terramech::Soil::load(assets_dir().join("soils/loose.soil.toml")).unwrap();
    let model = Model::WongReece(soil.wong_reece.unwrap());
    // Each starts 6 m before the sand and must end well onto it: the
    // four-wheel rover at up to 3 m/s, the rocker-bogie at a rover's 1.5
    // and at full throttle, since a wheel of its carrying 1470 N rolls
    // through this sand only on 110 N m (`drawbar_curve --soil-file
    // assets/soils/loose.soil.toml --load 1470 --radius 0.25 --width
    // 0.4`: zero pull at zero slip), more than 0.6 of its motors' 150.
    let runs = [
        (Vehicle::FourWheel, 0.6, 12.0, 8.0),
        (Vehicle::RockerBogie, 1.0, 14.0, 4.0),
    ];
    for (vehicle, throttle, seconds, onto) in runs {
        let setup = RoverSetup {
            start: Vec2::new(-40.0, -6.0),
            heading: -std::f32::consts::FRAC_PI_2,
            ruts: false,
            vehicle,
            ..RoverSetup::default()
        };
        let mut app = headless_app(setup, heightmap(), DT).expect("the soils load");
        *app.world_mut().resource_mut::<Drive>() = Drive {
            throttle,
            steer: 0.0,
        };
        for _ in 0..(seconds / DT) as usize {
            app.update();
        }
        let world = app.world_mut();
        let (transform, velocity) = world
            .query_filtered::<(&Transform, &bevy_rapier3d::prelude::Velocity), With<RoverChassis>>()
            .single(world)
            .map(|(t, v)| (*t, *v))
            .unwrap();
        let wheels: Vec<_> = world
            .query::<(Entity, &SoilWheelTelemetry)>()
            .iter(world)
            .map(|(e, t)| (e, t.0))
            .collect();
        let state = world.resource::<TerramechState>();
        println!("{vehicle:?}: {transform:?} {velocity:?}");
        assert!(
            transform.translation.z > onto,
            "{vehicle:?} at {}",
            transform.translation
        );
        assert!(velocity.linear.length() > 0.5, "{vehicle:?}: {velocity:?}");
        assert_eq!(
            wheels.len(),
            if vehicle == Vehicle::RockerBogie {
                6
            } else {
                4
            }
        );
        for (entity, t) in wheels {
            let wheel = state
                .wheel(entity)
                .and_then(|h| state.plugin.wheels.get(h))
                .unwrap()
                .geometry();
            let load = f64::from(
                t.component(rapier_terramech::ReactionComponent::Normal)
                    .applied,
            );
            let slip = f64::from(t.slip).clamp(-1.0, 1.0);
            let steady = model.sinkage_for_load(wheel, load, slip).unwrap();
            let z = f64::from(t.sinkage);
            println!("slip {slip} load {load} sinkage {z} steady {steady}");
            assert!(
                (z - steady).abs() < 0.1 * steady,
                "{vehicle:?}: sinkage {z} m at slip {slip}, {load} N: steady state {steady} m"
            );
        }
    }
}

/// Full left steer at half throttle: the rocker-bogie's corner wheels
/// start turning in the first step and reach the angles the steer sets
/// at the actuators' rate, and the rover turns left on the curvature they
/// are set for (within 15% once the turn is established, on the firm clay
/// over the bumps).
#[test]
fn the_rocker_bogie_steers_at_once() {
    let spec = RockerBogieSpec::default();
    let setup = RoverSetup {
        start: Vec2::new(-60.0, -15.0),
        vehicle: Vehicle::RockerBogie,
        ..RoverSetup::default()
    };
    let mut app = headless_app(setup, heightmap(), DT).expect("the soils load");
    *app.world_mut().resource_mut::<Drive>() = Drive {
        throttle: 0.5,
        steer: 1.0,
    };
    let target = spec.steering_for_command(1.0);
    let widest = target.iter().fold(0.0f32, |m, a| m.max(a.abs()));
    let (mut yaw, mut last, mut travelled, mut previous) = (0.0f32, Vec3::X, 0.0f32, None);
    for step in 1..=(8.0 / DT) as usize {
        app.update();
        let world = app.world_mut();
        let chassis = *world
            .query_filtered::<&Transform, With<RoverChassis>>()
            .single(world)
            .unwrap();
        // The knuckles' angles to the chassis about its up axis.
        let mut knuckles = world.query::<(&RoverPart, &Transform)>();
        let mut angles: Vec<f32> = knuckles
            .iter(world)
            .filter(|(p, _)| p.kind == testbed::rocker_bogie::PartKind::Knuckle)
            .map(|(_, t)| {
                let forward = chassis.rotation.inverse() * (t.rotation * Vec3::X);
                (-forward.z).atan2(forward.x).abs()
            })
            .collect();
        angles.sort_by(f32::total_cmp);
        let mut set: Vec<f32> = target.iter().map(|a| a.abs()).collect();
        set.sort_by(f32::total_cmp);
        let t = step as f32 * DT;
        if step == 3 {
            println!("after {t} s: knuckles at {angles:?}");
            assert!(angles.iter().all(|a| *a > 0.5 * spec.steering_rate * DT));
        }
        if (t - widest / spec.steering_rate - 0.3).abs() < 0.5 * DT {
            println!("after {t} s: knuckles at {angles:?}, set {set:?}");
            for (angle, set) in angles.iter().zip(&set) {
                assert!(
                    (angle - set).abs() < 0.1 * set,
                    "a knuckle at {angle} rad of {set}"
                );
            }
        }
        if t > 3.0 {
            let heading = chassis.rotation * Vec3::X;
            yaw += (last.x * heading.z - last.z * heading.x).atan2(last.dot(heading));
            if let Some(p) = previous {
                travelled += chassis.translation.distance(p);
            }
        }
        last = chassis.rotation * Vec3::X;
        previous = Some(chassis.translation);
    }
    let curvature = -yaw / travelled;
    let set = 1.0 / testbed::rocker_bogie::MIN_TURN_RADIUS;
    println!("curvature {curvature} 1/m over {travelled} m, set {set}");
    assert!(
        (curvature - set).abs() < 0.15 * set,
        "turned at {curvature} 1/m, steered for {set}"
    );
}

/// The file reader, each read a few frames late: the soil assets arrive
/// as they might on a busy machine.
struct LateReader(Box<dyn ErasedAssetReader>);

impl LateReader {
    fn wait() {
        std::thread::sleep(std::time::Duration::from_millis(150));
    }
}

impl AssetReader for LateReader {
    async fn read<'a>(&'a self, path: &'a Path) -> Result<Box<dyn Reader + 'a>, AssetReaderError> {
        Self::wait();
        self.0.read(path).await
    }

    async fn read_meta<'a>(
        &'a self,
        path: &'a Path,
    ) -> Result<Box<dyn Reader + 'a>, AssetReaderError> {
        Self::wait();
        self.0.read_meta(path).await
    }

    async fn read_directory<'a>(
        &'a self,
        path: &'a Path,
    ) -> Result<Box<PathStream>, AssetReaderError> {
        self.0.read_directory(path).await
    }

    async fn is_directory<'a>(&'a self, path: &'a Path) -> Result<bool, AssetReaderError> {
        self.0.is_directory(path).await
    }
}

/// Every body's pose and velocity and every wheel's telemetry, as bits.
fn world_bits(app: &mut App) -> Vec<u32> {
    let world = app.world_mut();
    let mut bits = Vec::new();
    let mut sets = world.query::<&bevy_rapier3d::plugin::context::RapierRigidBodySet>();
    for (_, body) in sets.single(world).unwrap().bodies.iter() {
        let (p, q, v, w) = (
            body.translation(),
            body.rotation(),
            body.linvel(),
            body.angvel(),
        );
        bits.extend(
            [
                p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z,
            ]
            .map(f32::to_bits),
        );
    }
    let mut wheels = world.query::<(&RoverWheel, &bevy_terramech::SoilWheelTelemetry)>();
    let mut telemetry: Vec<_> = wheels.iter(world).map(|(w, t)| (w.0, t.0)).collect();
    telemetry.sort_by_key(|(index, _)| *index);
    for (_, t) in telemetry {
        bits.push(t.sinkage.to_bits());
        bits.extend(t.components.iter().map(|c| c.applied.to_bits()));
    }
    bits
}

/// The same course run twice gives bit-identical bodies and telemetry,
/// with the soil files read late in one run: the course's clock starts
/// once the rover is set down on the loaded soils.
#[test]
fn the_course_is_bit_identical_when_the_soils_load_late() {
    let run = |late: bool| {
        let app = headless_app_with(RoverSetup::default(), heightmap(), DT, |app| {
            if late {
                let root = assets_dir().display().to_string();
                app.register_asset_source(
                    AssetSourceId::Default,
                    AssetSourceBuilder::new(move || {
                        Box::new(LateReader(Box::new(FileAssetReader::new(&root))))
                    }),
                );
            }
        });
        let mut app = app.expect("the soils load");
        *app.world_mut().resource_mut::<Drive>() = FULL;
        for _ in 0..120 {
            app.update();
        }
        world_bits(&mut app)
    };
    let (prompt, late) = (run(false), run(true));
    assert!(prompt.len() > 100, "{} numbers", prompt.len());
    assert!(prompt == late, "the late run differs");
}

/// No two systems of the rover app that touch the same data run in an
/// order left to the multi-threaded executor, whose choice can change with
/// the machine's load: the schedules build with ambiguities as errors.
#[test]
fn the_rover_apps_schedules_have_no_ambiguous_systems() {
    let schedules = [
        First.intern(),
        PreUpdate.intern(),
        Update.intern(),
        PostUpdate.intern(),
        Last.intern(),
        FixedFirst.intern(),
        FixedPreUpdate.intern(),
        FixedUpdate.intern(),
        FixedPostUpdate.intern(),
        FixedLast.intern(),
    ];
    let app = headless_app_with(RoverSetup::default(), heightmap(), DT, |app| {
        for label in schedules {
            app.edit_schedule(label, |schedule| {
                schedule.set_build_settings(ScheduleBuildSettings {
                    ambiguity_detection: LogLevel::Error,
                    ..ScheduleBuildSettings::default()
                });
            });
        }
    });
    let mut app = app.expect("the soils load");
    app.update();
}
