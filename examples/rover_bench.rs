//! Step cost of N demo rovers on the demo's heightfield, with the soil
//! plugin against the same world with rigid wheel contacts; Rapier only.
//!
//! ```text
//! cargo run --release --example rover_bench -- --rovers 1,10,100,1000 --steps 60
//! ```

use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use rapier_terramech::{
    ApplicationMode, RecordSettings, Regularization, SteppingStrategy, TerramechSettings,
};
use rapier3d::prelude::*;
use terramech::Model;
use testbed::rocker_bogie::{LINKAGE_PGS_ITERATIONS, RockerBogie, RockerBogieSpec};
use testbed::rover::{RapierRaycastRover, RaycastRover, RaycastTuning, Rover, RoverSpec, Vehicle};
use testbed::terrain::Heightmap;
use testbed::terrain::{SoilRegion, assets_dir};
use testbed::world::SoilWorld;
use testbed::{fail, parse_args};

const PROGRAM: &str = "rover_bench";

/// Lanes across the terrain (along y) and the spacing of the grid \[m\]:
/// 1000 four-wheel rovers fill 50 columns of 20 lanes, with room to drive
/// for a few seconds before the columns close up or reach the terrain's
/// end; the rocker-bogie rovers, 2.7 m long, take columns 3.2 m apart
/// ([`column_spacing`]), 40 of them before the rim. Every
/// rover starts on the flat ground inside the rim (`assets/terrain`), whose
/// 45 degree slopes rise from |y| = 34 m and from x = -74 m: a first column
/// on the rim sent its rovers down the slope (the lone rover of
/// `--rovers 1` started in the rim's corner).
const LANES: usize = 20;
const LANE_SPACING: f32 = 3.2;
const FIRST_COLUMN_X: f32 = -72.0;

/// The distance between columns of `vehicle` \[m\], and how many fit.
fn column_spacing(vehicle: Vehicle) -> (f32, usize) {
    match vehicle {
        Vehicle::RockerBogie => (3.2, 40),
        Vehicle::FourWheel | Vehicle::Raycast => (2.6, 50),
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum SteppingArg {
    /// The plugin's default.
    Default,
    /// Four Rapier steps of dt/4 per step.
    SplitSteps,
    /// One Rapier step with one solver substep.
    SingleSubstep,
    /// The caller's integration parameters.
    Unchanged,
}

/// Microseconds per 60 Hz step of N rovers like the demo's (the six-wheel
/// rocker-bogie or the four-wheel rover, driven at full throttle by their
/// motors, firm and loose Wong-Reece soil on the demo's heightfield), with
/// the soil plugin at its default settings and with rigid contacts
/// (friction 0.8, Rapier's default integration parameters; the
/// rocker-bogie's two worlds at its linkage's `LINKAGE_PGS_ITERATIONS`),
/// stepped interleaved in one process.
///
/// Prints CSV to stdout: rovers, steps (timed steps per repeat),
/// us_per_step_rigid, us_per_step_soil (medians over the repeats), ratio
/// (soil / rigid). Stderr gets, per rover count, the plugin's own pre- and
/// post-step time per wheel and step. Bad input exits with code 2 and a
/// one-line message.
#[derive(Debug, Parser)]
#[command(name = PROGRAM)]
struct Args {
    /// Rover counts, comma-separated, each in [1, 1000] (four wheels) or
    /// [1, 800] (rocker-bogie).
    #[arg(long, value_delimiter = ',', default_value = "1,10,100,1000")]
    rovers: Vec<usize>,
    /// Timed steps per repeat, >= 1.
    #[arg(long, default_value_t = 60)]
    steps: usize,
    /// Repeats per rover count, alternating rigid and soil, >= 1.
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Untimed steps before the first repeat, settling the rovers.
    #[arg(long, default_value_t = 60)]
    warmup: usize,
    /// The plugin's stepping strategy.
    #[arg(long, value_enum, default_value = "default")]
    stepping: SteppingArg,
    /// Regularize every regularizable row, as the demo's wheels do (one
    /// more model evaluation per wheel and step, for the rows' full-slip
    /// bounds).
    #[arg(long)]
    regularized: bool,
    /// The rovers: the rocker-bogie or the four-wheel rover, with wheel
    /// bodies (against the same rovers on rigid contacts), or the
    /// four-wheel rover's ray-cast twin (against Rapier's
    /// `DynamicRayCastVehicleController` twin on the rigid terrain).
    #[arg(long, value_enum, default_value = "four-wheel")]
    vehicle: Vehicle,
    /// Let the soils remember the rovers' ruts (deformation records of
    /// 5 cm cells): compare the soil figures with a run without.
    #[arg(long)]
    ruts: bool,
}

fn main() -> ExitCode {
    let args: Args = match parse_args(PROGRAM) {
        Ok(args) => args,
        Err(code) => return code,
    };
    let max = LANES * column_spacing(args.vehicle).1;
    if let Some(bad) = args.rovers.iter().find(|&&n| n == 0 || n > max) {
        return fail(PROGRAM, format!("--rovers: {bad} is not in [1, {max}]"));
    }
    if args.steps == 0 || args.repeats == 0 {
        return fail(PROGRAM, "--steps and --repeats must be at least 1");
    }
    let heightmap = match Heightmap::load(&assets_dir().join("terrain/heightmap.png")) {
        Ok(h) => h,
        Err(e) => return fail(PROGRAM, e),
    };
    let soils = match SoilRegion::ALL.map(SoilRegion::model) {
        [Ok(firm), Ok(loose)] => [firm, loose],
        [Err(e), _] | [_, Err(e)] => return fail(PROGRAM, e),
    };
    let stepping = match args.stepping {
        SteppingArg::Default => SteppingStrategy::default(),
        SteppingArg::SplitSteps => SteppingStrategy::SplitSteps { steps: 4 },
        SteppingArg::SingleSubstep => SteppingStrategy::SingleSubstep,
        SteppingArg::Unchanged => SteppingStrategy::Unchanged,
    };
    let regularization = if args.regularized {
        Regularization::ALL
    } else {
        Regularization::default()
    };
    eprintln!(
        "{PROGRAM}: soil stepping {stepping:?}, {regularization:?}, ruts {}; one thread",
        args.ruts
    );
    let soil = SoilSetup {
        models: &soils,
        stepping,
        regularization,
        ruts: args.ruts,
    };
    match args.vehicle {
        Vehicle::RockerBogie | Vehicle::FourWheel => {
            println!("rovers,steps,us_per_step_rigid,us_per_step_soil,ratio")
        }
        Vehicle::Raycast => {
            println!("rovers,steps,us_per_step_rapier_raycast,us_per_step_soil_raycast,ratio")
        }
    }
    for &count in &args.rovers {
        let poses = starting_poses(&heightmap, count, args.vehicle);
        let (mut reference, mut soil): (Box<dyn Fleet>, Box<dyn Fleet>) = match args.vehicle {
            Vehicle::FourWheel => (
                Box::new(BodyFleet::new(&heightmap, &poses, None)),
                Box::new(BodyFleet::new(&heightmap, &poses, Some(&soil))),
            ),
            Vehicle::RockerBogie => (
                Box::new(RockerBogieFleet::new(&heightmap, &poses, None)),
                Box::new(RockerBogieFleet::new(&heightmap, &poses, Some(&soil))),
            ),
            Vehicle::Raycast => (
                Box::new(RapierRaycastFleet::new(&heightmap, &poses)),
                Box::new(SoilRaycastFleet::new(&heightmap, &poses, &soil)),
            ),
        };
        for _ in 0..args.warmup {
            reference.step();
            soil.step();
        }
        let (mut t_reference, mut t_soil, mut t_plugin) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..args.repeats {
            t_reference.push(time(reference.as_mut(), args.steps).0);
            let (total, plugin) = time(soil.as_mut(), args.steps);
            t_soil.push(total);
            t_plugin.push(plugin);
        }
        for fleet in [&reference, &soil] {
            if !finite(fleet.world()) {
                return fail(
                    PROGRAM,
                    format!("{count} rovers: a body left the finite range"),
                );
            }
        }
        let (r, s) = (median(&mut t_reference), median(&mut t_soil));
        println!("{count},{},{r:.2},{s:.2},{:.3}", args.steps, s / r);
        eprintln!(
            "{PROGRAM}: {count} rovers: plugin pre+post step {:.3} us per wheel, Rapier {:.1} us per rover; reference {}, soil {}",
            median(&mut t_plugin) / (wheels_per_rover(args.vehicle) * count) as f64,
            (s - median(&mut t_plugin)) / count as f64,
            reference.progress(),
            soil.progress(),
        );
    }
    ExitCode::SUCCESS
}

fn wheels_per_rover(vehicle: Vehicle) -> usize {
    match vehicle {
        Vehicle::RockerBogie => 6,
        Vehicle::FourWheel | Vehicle::Raycast => 4,
    }
}

/// The soil side's models (firm, loose) and plugin settings.
struct SoilSetup<'a> {
    models: &'a [Model],
    stepping: SteppingStrategy,
    regularization: Regularization,
    ruts: bool,
}

/// `count` rovers' poses of `vehicle` on the flat ground inside the rim, in
/// columns of [`LANES`] lanes, each just above the highest ground under its
/// wheels.
fn starting_poses(heightmap: &Heightmap, count: usize, vehicle: Vehicle) -> Vec<Pose> {
    let (half_length, half_width) = match vehicle {
        Vehicle::RockerBogie => {
            let spec = RockerBogieSpec::default();
            (0.5 * spec.wheelbase, 0.5 * spec.track)
        }
        Vehicle::FourWheel | Vehicle::Raycast => {
            let spec = RoverSpec::default();
            (0.5 * spec.wheelbase, 0.5 * spec.track)
        }
    };
    let (spacing, _) = column_spacing(vehicle);
    (0..count)
        .map(|k| {
            let x = FIRST_COLUMN_X + (k / LANES) as f32 * spacing;
            // Lanes alternate between the firm half (y > 0) and the loose
            // one, outwards from the soils' boundary at y = 0, so that a
            // lone rover starts on the firm ground as the demo's does and a
            // fleet splits evenly between the soils.
            let lane = k % LANES;
            let side = if lane.is_multiple_of(2) { 1.0 } else { -1.0 };
            let y = side * (0.5 + (lane / 2) as f32) * LANE_SPACING;
            let (hx, hy) = (half_length, half_width);
            let ground = [(0.0, 0.0), (hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)]
                .into_iter()
                .map(|(dx, dy)| heightmap.height_at_z_up(x + dx, y + dy))
                .fold(f32::MIN, f32::max);
            Pose::from_translation(Vector::new(x, y, ground + 0.02))
        })
        .collect()
}

/// A world of rovers on the terrain, driven at full throttle.
trait Fleet {
    /// One 60 Hz step: the drive, then the world's step.
    fn step(&mut self);
    fn world(&self) -> &SoilWorld;
    /// How far the rovers have come, for the log.
    fn progress(&self) -> String {
        let world = self.world();
        let (sum, n) = world
            .physics
            .bodies
            .iter()
            .filter(|(_, b)| b.mass() > 100.0)
            .fold((0.0, 0), |(s, n), (_, b)| (s + b.linvel().x, n + 1));
        format!("mean chassis speed {:.2} m/s", sum / n.max(1) as f32)
    }
}

/// A world with the terrain: soil of `soil`'s models through the plugin at
/// its settings, or rigid without.
fn terrain_world(heightmap: &Heightmap, soil: Option<&SoilSetup<'_>>) -> SoilWorld {
    let mut world = SoilWorld::new(1.0 / 60.0, soil.is_some());
    let terrain = heightmap.insert_z_up(&mut world.physics.colliders);
    if let (Some(plugin), Some(soil)) = (world.plugin.as_mut(), soil) {
        plugin
            .set_settings(TerramechSettings {
                stepping: soil.stepping,
                ..plugin.settings()
            })
            .expect("the benchmark's strategies are valid");
        for (collider, model) in terrain.into_iter().zip(soil.models) {
            plugin.soils.insert(collider, *model);
            if soil.ruts {
                plugin
                    .soils
                    .keep_record(collider, RecordSettings::default())
                    .expect("the default record settings are valid");
            }
        }
    }
    world
}

/// The demo's rovers, on soil or rigid wheel contacts.
struct BodyFleet {
    world: SoilWorld,
    rovers: Vec<Rover>,
}

impl BodyFleet {
    fn new(heightmap: &Heightmap, poses: &[Pose], soil: Option<&SoilSetup<'_>>) -> Self {
        let regularization = soil.map_or(Regularization::default(), |s| s.regularization);
        let mut world = terrain_world(heightmap, soil);
        let rovers = poses
            .iter()
            .map(|&pose| {
                Rover::spawn_in(&mut world, pose, ApplicationMode::Implicit, regularization)
            })
            .collect();
        Self { world, rovers }
    }
}

impl Fleet for BodyFleet {
    fn step(&mut self) {
        for rover in &self.rovers {
            // The demo's motors hold the rigid rovers to a rover's pace; a
            // constant torque low enough to do that (25 N m) does not turn
            // a wheel on the loose sand, and every rover there stood still.
            let torques = rover.motor_torques(&self.world.physics.bodies, 1.0);
            rover.drive(&mut self.world.physics.bodies, torques);
        }
        self.world.step();
    }

    fn world(&self) -> &SoilWorld {
        &self.world
    }
}

/// Rocker-bogie rovers, on soil or rigid wheel contacts.
struct RockerBogieFleet {
    world: SoilWorld,
    rovers: Vec<RockerBogie>,
}

impl RockerBogieFleet {
    fn new(heightmap: &Heightmap, poses: &[Pose], soil: Option<&SoilSetup<'_>>) -> Self {
        let regularization = soil.map_or(Regularization::default(), |s| s.regularization);
        let mut world = terrain_world(heightmap, soil);
        // What the demo runs it at, on rigid contacts as on soil.
        world
            .physics
            .integration_parameters
            .num_internal_pgs_iterations = LINKAGE_PGS_ITERATIONS;
        let spec = RockerBogieSpec::default();
        let rovers = poses
            .iter()
            .map(|&pose| {
                RockerBogie::spawn_in(
                    &mut world,
                    &spec,
                    pose,
                    ApplicationMode::Implicit,
                    regularization,
                )
            })
            .collect();
        Self { world, rovers }
    }
}

impl Fleet for RockerBogieFleet {
    fn step(&mut self) {
        for rover in &self.rovers {
            let torques = rover.motor_torques(&self.world.physics.bodies, 1.0);
            rover.drive(&mut self.world.physics.bodies, torques);
        }
        self.world.step();
    }

    fn world(&self) -> &SoilWorld {
        &self.world
    }
}

/// Rapier's `DynamicRayCastVehicleController` twins on the rigid terrain.
struct RapierRaycastFleet {
    world: SoilWorld,
    rovers: Vec<RapierRaycastRover>,
}

impl RapierRaycastFleet {
    fn new(heightmap: &Heightmap, poses: &[Pose]) -> Self {
        let mut world = terrain_world(heightmap, None);
        let physics = &mut world.physics;
        let rovers = poses
            .iter()
            .map(|&pose| {
                RapierRaycastRover::spawn(
                    &RoverSpec::default(),
                    &RaycastTuning::CAR,
                    pose,
                    &mut physics.bodies,
                    &mut physics.colliders,
                )
            })
            .collect();
        Self { world, rovers }
    }
}

impl Fleet for RapierRaycastFleet {
    fn step(&mut self) {
        for rover in &mut self.rovers {
            rover.drive(1.0);
            rover.update(&mut self.world.physics);
        }
        self.world.step();
    }

    fn world(&self) -> &SoilWorld {
        &self.world
    }
}

/// The plugin's ray-cast twins on the soil terrain.
struct SoilRaycastFleet {
    world: SoilWorld,
    rovers: Vec<RaycastRover>,
}

impl SoilRaycastFleet {
    fn new(heightmap: &Heightmap, poses: &[Pose], soil: &SoilSetup<'_>) -> Self {
        let mut world = terrain_world(heightmap, Some(soil));
        let SoilWorld { physics, plugin } = &mut world;
        let plugin = plugin.as_mut().expect("a soil world has the plugin");
        let rovers = poses
            .iter()
            .map(|&pose| {
                RaycastRover::spawn(
                    &RoverSpec::default(),
                    &RaycastTuning::CAR,
                    pose,
                    &mut physics.bodies,
                    &mut physics.colliders,
                    plugin,
                )
            })
            .collect();
        Self { world, rovers }
    }
}

impl Fleet for SoilRaycastFleet {
    fn step(&mut self) {
        if let Some(plugin) = self.world.plugin.as_mut() {
            for rover in &self.rovers {
                rover.drive(plugin, 1.0);
            }
        }
        self.world.step();
    }

    fn world(&self) -> &SoilWorld {
        &self.world
    }
}

/// Microseconds per step over `steps` steps, in all and in the plugin's
/// pre- and post-steps.
fn time(fleet: &mut dyn Fleet, steps: usize) -> (f64, f64) {
    let mut plugin = 0.0;
    let start = Instant::now();
    for _ in 0..steps {
        fleet.step();
        if let Some(t) = fleet.world().plugin.as_ref().map(|p| p.timings()) {
            plugin += (t.pre_step + t.post_step).as_secs_f64();
        }
    }
    let per_step = 1e6 / steps as f64;
    (start.elapsed().as_secs_f64() * per_step, plugin * per_step)
}

fn finite(world: &SoilWorld) -> bool {
    world
        .physics
        .bodies
        .iter()
        .all(|(_, b)| b.translation().is_finite() && b.linvel().is_finite())
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_unstable_by(f64::total_cmp);
    values[values.len() / 2]
}
