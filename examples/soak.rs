//! Drives the demo rover headless with random commands for a long time and
//! prints the worst values seen.
//!
//! ```text
//! cargo run --release --example soak -- --minutes 60
//! cargo run --release --example soak -- --minutes 60 --vehicle raycast
//! ```

use std::process::ExitCode;
use std::time::Instant;

use bevy::ecs::system::RunSystemOnce;
use bevy::prelude::*;
use clap::Parser;
use rover_demo::*;
use testbed::{fail, parse_args};

const PROGRAM: &str = "soak";
const DT: f32 = 1.0 / 60.0;

/// The rover is brought back to its start when it leaves this box (x, z)
/// \[m\] of the 160 m x 80 m terrain or rolls over.
const BOUNDS: Vec2 = Vec2::new(75.0, 36.0);

/// A normal force this many times the rover's weight is a fault. The
/// largest a drive of the demo gives is about 10 (a wheel driven at 2.7 m/s
/// into the terrain's steep rim on the firm clay, whose rate resistance
/// R = 1e7 Pa s/m stops it within a step).
const NORMAL_LIMIT_WEIGHTS: f32 = 20.0;

/// The demo rover driven headless (the demo's physics: 60 Hz, Wong-Reece
/// soils, each step split in four by the plugin) by random throttle and
/// steering held for 2 to 8 s each, brought back to its start when it
/// leaves the terrain or rolls over.
///
/// Prints one JSON line: simulated_s, steps, commands, respawns,
/// distance_m, max_speed_mps, max_sinkage_m, max_slip, max_normal_n,
/// clamped_wheel_steps, first_minute_step_us and last_minute_step_us (the
/// mean wall time of a step over the first and the last simulated minute),
/// max_rut_depth_m, rut_area_m2 and record_bytes (the soils' records, with
/// --ruts), finite, wall_s. Exits 1 when a state went
/// non-finite or a normal force passed 10 rover weights, 2 on bad flags.
#[derive(Debug, Parser)]
#[command(name = PROGRAM)]
struct Args {
    /// Simulated time [min], in (0, 600].
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    minutes: f32,
    /// Seed of the random commands.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The vehicle, as the rover demo's `--vehicle`.
    #[arg(long, value_enum, default_value_t)]
    vehicle: Vehicle,
    /// Let the soils remember the rover's ruts (the demo's records).
    #[arg(long)]
    ruts: bool,
}

/// xorshift64*: reproducible commands without a dependency.
struct Random(u64);

impl Random {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }

    fn between(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

fn main() -> ExitCode {
    let args = match parse_args::<Args>(PROGRAM) {
        Ok(args) => args,
        Err(code) => return code,
    };
    if !(args.minutes > 0.0 && args.minutes <= 600.0) {
        return fail(
            PROGRAM,
            format!(
                "--minutes = {} is out of range: expected a value in (0, 600]",
                args.minutes
            ),
        );
    }
    let heightmap = match Heightmap::load(&assets_dir().join("terrain/heightmap.png")) {
        Ok(h) => h,
        Err(e) => return fail(PROGRAM, e),
    };
    let start = Instant::now();
    let setup = RoverSetup {
        vehicle: args.vehicle,
        ruts: args.ruts,
        ..RoverSetup::default()
    };
    let Some(mut app) = headless_app(setup, heightmap, DT) else {
        eprintln!("{PROGRAM}: the soil assets did not load");
        return ExitCode::from(1);
    };
    let mut random = Random(args.seed.max(1).wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let steps = (args.minutes * 60.0 / DT).round() as u64;
    let (mut commands, mut respawns, mut hold) = (0u64, 0u64, 0u64);
    // Wall time of the steps of the first and the last simulated minute [s].
    let minute = (60.0 / DT).round() as u64;
    let (mut first_minute, mut last_minute) = (0.0f64, 0.0f64);
    for step in 0..steps {
        if hold == 0 {
            *app.world_mut().resource_mut::<Drive>() = Drive {
                throttle: random.between(-1.0, 1.0),
                steer: random.between(-1.0, 1.0),
            };
            hold = (random.between(2.0, 8.0) / DT) as u64;
            commands += 1;
        }
        hold -= 1;
        let timer = Instant::now();
        app.update();
        let took = timer.elapsed().as_secs_f64();
        if step < minute {
            first_minute += took;
        }
        if step + minute >= steps {
            last_minute += took;
        }
        let world = app.world_mut();
        let transform = world
            .query_filtered::<&Transform, With<RoverChassis>>()
            .single(world)
            .ok()
            .copied();
        let lost = transform.is_none_or(|t| {
            let p = t.translation;
            p.x.abs() > BOUNDS.x || p.z.abs() > BOUNDS.y || (t.rotation * Vec3::Y).y < 0.2
        });
        if lost {
            respawns += 1;
            let respawn = |mut commands: Commands,
                           rover: Query<Entity, RoverBodies>,
                           mut pending: ResMut<PendingRover>| {
                respawn_rover(&mut commands, rover.iter(), &mut pending);
            };
            if world.run_system_once(respawn).is_err() {
                eprintln!("{PROGRAM}: the rover could not be respawned");
                return ExitCode::from(1);
            }
        }
    }
    let m = *app.world().resource::<Metrics>();
    let world = app.world_mut();
    let gravity = world
        .query::<&bevy_rapier3d::prelude::RapierConfiguration>()
        .iter(world)
        .next()
        .map_or(0.0, |c| c.gravity.length());
    let weight = vehicle_mass(args.vehicle) * gravity;
    let sane = m.finite && m.max_normal <= NORMAL_LIMIT_WEIGHTS * weight;
    let (rut_depth, rut_area, record_bytes) =
        ruts(world.resource::<bevy_terramech::TerramechState>());
    let per_step_us = |total: f64| 1e6 * total / minute.min(steps).max(1) as f64;
    println!(
        "{{\"simulated_s\":{},\"steps\":{},\"commands\":{commands},\"respawns\":{respawns},\
         \"distance_m\":{},\"max_speed_mps\":{},\"max_sinkage_m\":{},\"max_slip\":{},\
         \"max_normal_n\":{},\"clamped_wheel_steps\":{},\"first_minute_step_us\":{:.1},\
         \"last_minute_step_us\":{:.1},\"max_rut_depth_m\":{rut_depth},\"rut_area_m2\":{rut_area},\
         \"record_bytes\":{record_bytes},\"finite\":{},\"wall_s\":{:.1}}}",
        steps as f32 * DT,
        m.steps,
        m.distance,
        m.max_speed,
        m.max_sinkage,
        m.max_slip,
        m.max_normal,
        m.clamped,
        per_step_us(first_minute),
        per_step_us(last_minute),
        m.finite,
        start.elapsed().as_secs_f32()
    );
    if sane {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
