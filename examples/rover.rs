//! A rover on soft soil: drive a six-wheel rocker-bogie (or the four-wheel
//! rover, or its ray-cast twin) over a heightfield with firm ground, loose
//! sand and a 15 degree ramp, each wheel's drawbar pull against slip
//! plotted beside it.
//!
//! ```text
//! cargo run --release --example rover                      # interactive
//! cargo run --release --example rover -- --headless --seconds 40
//! cargo run --release --example rover -- --headless --vehicle four-wheel
//! cargo run --release --example rover -- --screenshot shot.png --frames 160
//! ```
//!
//! Keys: W/S or Up/Down throttle, A/D or Left/Right steer (the
//! rocker-bogie's corner wheels; the four-wheel rovers skid steer), C
//! cycles the soil under the rover through the presets, M cycles the soil
//! model, E toggles implicit/explicit, V cycles the vehicles, R resets.
//! Drag with the left mouse button to orbit the camera, scroll to zoom.
//! The wheels are coloured by slip (grey at none, red at full), the contact
//! patches by sinkage (green to red at a fifth of the radius).

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::ExitCode;

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy_rapier3d::prelude::Velocity;
use bevy_rapier3d::rapier::geometry::SharedShape;
use bevy_terramech::{
    ModelKind, PatchColour, SoilAsset, SoilCollider, SoilSource, SoilVehicleTelemetry, SoilWheel,
    SoilWheelTelemetry, TerramechDebugPlugin, TerramechState,
};
use clap::Parser;
use rapier_terramech::{ApplicationMode, ReactionComponent};
use rover_demo::plots::{OperatingPoint, PLOT_SIZE, SlipCurve};
use rover_demo::*;
use terramech::{Decomposition, Preset};
use testbed::rocker_bogie::PartKind;
use testbed::{fail, parse_args};

const PROGRAM: &str = "rover";
const DT: f32 = 1.0 / 60.0;

/// A rover on soft soil (rapier-terramech in bevy_rapier3d).
///
/// Headless, it drives a scripted course (along the firm ground's bumps,
/// onto the loose sand and across it, back onto the firm ground, up the
/// ramp, left on the plateau) at a fixed 60 Hz step without a window and
/// prints one JSON line: distance_m, max_sinkage_m, mean_slip,
/// max_rut_depth_m and rut_area_m2 (the soils' records),
/// all_wheels_on_ground_fraction (the steps on which every wheel touched
/// the ground over all steps), finite, upright, steps. It exits 1 when the run went non-finite or the
/// rover rolled over, 2 on bad flags or, for the window, without a display.
#[derive(Debug, Parser)]
#[command(name = PROGRAM)]
struct Args {
    /// Run without a window: the scripted course.
    #[arg(long)]
    headless: bool,
    /// Simulated time of the headless course [s], in (0, 36000].
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    seconds: f32,
    /// Soil that forgets: no deformation records, every wheel on virgin
    /// soil everywhere (the soils remember the rover's ruts by default).
    #[arg(long)]
    no_ruts: bool,
    /// Drive the scripted course in the window, each frame a quarter of a
    /// second of it, and save a screenshot to FILE.png after `--frames`.
    #[arg(long, value_name = "FILE.png")]
    screenshot: Option<PathBuf>,
    /// Frames before the screenshot, >= 1.
    #[arg(long, default_value_t = 120)]
    frames: u32,
    /// The vehicle: the rocker-bogie rover, the four-wheel rover, or the
    /// four-wheel rover's ray-cast twin (same masses, wheels and motors).
    #[arg(long, value_enum, default_value_t)]
    vehicle: Vehicle,
}

fn main() -> ExitCode {
    let args = match parse_args::<Args>(PROGRAM) {
        Ok(args) => args,
        Err(code) => return code,
    };
    if !(args.seconds > 0.0 && args.seconds <= 36000.0) {
        return fail(
            PROGRAM,
            format!(
                "--seconds = {} is out of range: expected a value in (0, 36000]",
                args.seconds
            ),
        );
    }
    if args.frames == 0 {
        return fail(
            PROGRAM,
            "--frames = 0 is out of range: expected a value >= 1",
        );
    }
    let heightmap = match Heightmap::load(&assets_dir().join("terrain/heightmap.png")) {
        Ok(h) => h,
        Err(e) => return fail(PROGRAM, e),
    };
    let setup = RoverSetup {
        vehicle: args.vehicle,
        ruts: !args.no_ruts,
        ..RoverSetup::default()
    };
    if args.headless {
        headless(setup, heightmap, args.seconds)
    } else if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        // Bevy is built for X11 only (Wayland needs system headers): without
        // DISPLAY, winit would panic when the window opens.
        fail(
            PROGRAM,
            "no display (DISPLAY is not set): run with --headless for the scripted course, or under xvfb-run -a to render",
        )
    } else {
        interactive(setup, heightmap, args.screenshot, args.frames)
    }
}

/// The scripted course: waypoints (x, z) \[m\] driven to in turn at full
/// throttle: along the firm clay's bumps, onto the loose sand (z > 0),
/// across it, back onto the clay, up the firm ramp and left on the
/// plateau. The rocker-bogie, at a rover's pace, drives its first half in
/// 40 s; the four-wheel rovers most of it.
const COURSE: [Vec2; 8] = [
    Vec2::new(-45.0, -10.0),
    Vec2::new(-30.0, 8.0),
    Vec2::new(-14.0, 8.0),
    Vec2::new(0.0, -10.0),
    Vec2::new(18.0, -10.0),
    Vec2::new(48.0, -10.0),
    Vec2::new(60.0, -12.0),
    Vec2::new(62.0, -28.0),
];

/// How near a waypoint counts as reached \[m\].
const ARRIVED: f32 = 3.0;

/// Skid steer per radian of heading error.
const STEER_GAIN: f32 = 2.0;
/// The least command a skid-steered rover's inner wheels keep in a turn:
/// the course steers at most the throttle less this, so that they keep
/// driving forwards rather than reversing into their own ruts.
const INNER_THROTTLE: f32 = 0.1;
/// The shortest distance the rocker-bogie's driver aims its curvature at
/// \[m\]: a waypoint nearer is steered for as if it were this far.
const LOOKAHEAD: f32 = 6.0;

/// The driver of the course: the waypoint it drives to next.
#[derive(Resource, Debug, Default)]
struct Course {
    next: usize,
}

impl Course {
    /// The command for a chassis at `position` (x, z) \[m\] heading
    /// `heading` \[rad\] about +y (0 along +x, positive towards -z): full
    /// throttle towards the next waypoint, and stopped past the last. The
    /// rocker-bogie steers for the arc through the waypoint (pure pursuit:
    /// curvature 2 sin(alpha) / L at bearing alpha and distance L), the
    /// skid-steered rovers in proportion to the heading error.
    fn drive(&mut self, vehicle: Vehicle, position: Vec2, heading: f32) -> Drive {
        while self
            .next_point()
            .is_some_and(|p| p.distance(position) < ARRIVED)
        {
            self.next += 1;
        }
        let Some(target) = self.next_point() else {
            return Drive::default();
        };
        let to = target - position;
        let bearing = (-to.y).atan2(to.x);
        let error = (bearing - heading + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU)
            - std::f32::consts::PI;
        let throttle = 1.0;
        let steer = match vehicle {
            Vehicle::RockerBogie => {
                let curvature = 2.0 * error.sin() / to.length().max(LOOKAHEAD);
                curvature * testbed::rocker_bogie::MIN_TURN_RADIUS
            }
            Vehicle::FourWheel | Vehicle::Raycast => STEER_GAIN * error,
        };
        let most = (throttle - INNER_THROTTLE).max(0.0);
        Drive {
            throttle,
            steer: steer.clamp(-most, most),
        }
    }

    fn next_point(&self) -> Option<Vec2> {
        COURSE.get(self.next).copied()
    }
}

/// The chassis' position (x, z) \[m\] and heading about +y \[rad\]: 0
/// along +x, positive towards -z.
fn chassis_pose(transform: &Transform) -> (Vec2, f32) {
    let forward = transform.rotation * Vec3::X;
    (
        Vec2::new(transform.translation.x, transform.translation.z),
        (-forward.z).atan2(forward.x),
    )
}

/// Drives the [`Course`] each physics step: its command for the chassis as
/// the step starts.
fn drive_course(
    mut course: ResMut<Course>,
    setup: Res<RoverSetup>,
    chassis: Query<&Transform, With<RoverChassis>>,
    mut drive: ResMut<Drive>,
) {
    if let Ok(t) = chassis.single() {
        let (position, heading) = chassis_pose(t);
        *drive = course.drive(setup.vehicle, position, heading);
    }
}

/// Adds the course's driver to `app`'s physics steps.
fn add_course(app: &mut App) {
    app.init_resource::<Course>().add_systems(
        FixedUpdate,
        drive_course
            .before(apply_drive)
            .before(apply_rocker_bogie_drive)
            .before(apply_raycast_drive),
    );
}

fn headless(setup: RoverSetup, heightmap: Heightmap, seconds: f32) -> ExitCode {
    let Some(mut app) = headless_app(setup, heightmap, DT) else {
        eprintln!("{PROGRAM}: the soil assets did not load");
        return ExitCode::from(1);
    };
    add_course(&mut app);
    let steps = (seconds / DT).round() as u64;
    for _ in 0..steps {
        app.update();
    }
    let m = *app.world().resource::<Metrics>();
    let (rut_depth, rut_area, _) = ruts(app.world().resource::<TerramechState>());
    println!(
        "{{\"distance_m\":{},\"max_sinkage_m\":{},\"mean_slip\":{},\"max_rut_depth_m\":{},\"rut_area_m2\":{},\"all_wheels_on_ground_fraction\":{},\"finite\":{},\"upright\":{},\"steps\":{}}}",
        json(m.distance),
        json(m.max_sinkage),
        json(m.mean_slip() as f32),
        json(rut_depth),
        json(rut_area),
        json(m.all_wheels_on_ground_fraction() as f32),
        m.finite,
        m.upright,
        m.steps
    );
    if m.finite && m.upright {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn json(v: f32) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "null".to_owned()
    }
}

#[derive(Resource)]
struct ScreenshotPlan {
    path: PathBuf,
    frames: u32,
    taken: bool,
}

#[derive(Component)]
struct Hud;

#[derive(Resource)]
struct Orbit {
    yaw: f32,
    pitch: f32,
    distance: f32,
}

fn interactive(
    setup: RoverSetup,
    heightmap: Heightmap,
    screenshot: Option<PathBuf>,
    frames: u32,
) -> ExitCode {
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(asset_plugin()).set(WindowPlugin {
        primary_window: Some(Window {
            title: "rapier-terramech rover".to_owned(),
            resolution: (1280, 720).into(),
            ..Window::default()
        }),
        ..WindowPlugin::default()
    }))
    .add_plugins(TerramechDebugPlugin {
        patch_colour: PatchColour::Sinkage,
        ..TerramechDebugPlugin::default()
    })
    .insert_resource(setup)
    .insert_resource(Terrain(heightmap))
    .insert_resource(Orbit {
        // From the rover's left and a little behind: its rockers and
        // bogies side on.
        yaw: -1.9,
        pitch: 0.3,
        distance: 8.0,
    })
    .insert_resource(ClearColor(Color::srgb(0.55, 0.7, 0.85)))
    .add_systems(Startup, spawn_scene)
    .add_systems(
        Update,
        (
            keyboard,
            camera_follow,
            hud,
            switch_keys,
            attach_rover_meshes,
            place_raycast_wheels,
            draw_ruts,
            colour_wheels,
            update_plots,
            cycle_soil,
        ),
    )
    .init_resource::<RutTiles>();
    add_rover_physics(&mut app, DT);
    if let Some(path) = screenshot {
        // The course, a quarter of a second of it per frame whatever the
        // machine renders at: the screenshot shows the same run every time.
        app.insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
            std::time::Duration::from_millis(250),
        ))
        .insert_resource(ScreenshotPlan {
            path,
            frames,
            taken: false,
        })
        .add_systems(Update, take_screenshot);
        add_course(&mut app);
    }
    match app.run() {
        AppExit::Success => ExitCode::SUCCESS,
        AppExit::Error(_) => ExitCode::from(1),
    }
}

/// Lights, camera, HUD, the wheels' plots, and the terrain with meshes
/// coloured by soil.
fn spawn_scene(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut images: ResMut<Assets<Image>>,
    heightmap: Res<Terrain>,
    asset_server: Res<AssetServer>,
    setup: Res<RoverSetup>,
) {
    spawn_plots(&mut commands, &mut images);
    commands.spawn((
        DirectionalLight {
            illuminance: 12_000.0,
            shadow_maps_enabled: true,
            ..DirectionalLight::default()
        },
        Transform::from_xyz(30.0, 60.0, 20.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(-70.0, 6.0, -20.0).looking_at(Vec3::new(-60.0, 0.0, -10.0), Vec3::Y),
    ));
    commands.spawn((
        Text::new("rover"),
        TextFont {
            font_size: FontSize::Px(16.0),
            ..TextFont::default()
        },
        TextColor(Color::WHITE),
        BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.55)),
        Node {
            position_type: PositionType::Absolute,
            top: Val::Px(8.0),
            left: Val::Px(8.0),
            padding: UiRect::all(Val::Px(8.0)),
            ..Node::default()
        },
        Hud,
    ));
    for (entity, region, mesh) in spawn_terrain(&mut commands, &heightmap, &asset_server, &setup) {
        let color = match region {
            SoilRegion::Firm => Color::srgb(0.45, 0.42, 0.38),
            SoilRegion::Loose => Color::srgb(0.86, 0.74, 0.47),
        };
        commands.entity(entity).insert((
            Mesh3d(meshes.add(mesh)),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color: color,
                perceptual_roughness: 0.95,
                ..StandardMaterial::default()
            })),
            SoilCycle::default(),
        ));
    }
}

/// The wheels' plots: an image per wheel in a grid at the window's
/// bottom right, and the curves drawn in them.
#[derive(Resource)]
struct Plots {
    images: Vec<Handle<Image>>,
    nodes: Vec<Entity>,
    curves: Vec<SlipCurve>,
    /// The wheel whose curve is looked at first for recomputing, in turn.
    next: usize,
}

/// The most wheels a rover has.
const MOST_WHEELS: usize = 6;

/// The plots are redrawn every this many frames.
const PLOT_EVERY: u32 = 6;

fn spawn_plots(commands: &mut Commands, images: &mut Assets<Image>) {
    let (w, h) = PLOT_SIZE;
    let mut handles = Vec::with_capacity(MOST_WHEELS);
    let mut nodes = Vec::with_capacity(MOST_WHEELS);
    let grid = commands
        .spawn(Node {
            position_type: PositionType::Absolute,
            right: Val::Px(8.0),
            bottom: Val::Px(8.0),
            display: Display::Grid,
            grid_template_columns: vec![RepeatedGridTrack::px(2, w as f32)],
            column_gap: Val::Px(4.0),
            row_gap: Val::Px(4.0),
            ..Node::default()
        })
        .id();
    for _ in 0..MOST_WHEELS {
        let image = images.add(Image::new_fill(
            bevy::render::render_resource::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            bevy::render::render_resource::TextureDimension::D2,
            &[255, 255, 255, 255],
            bevy::render::render_resource::TextureFormat::Rgba8UnormSrgb,
            bevy::asset::RenderAssetUsages::default(),
        ));
        let node = commands
            .spawn((
                ImageNode::new(image.clone()),
                Node {
                    width: Val::Px(w as f32),
                    height: Val::Px(h as f32),
                    ..Node::default()
                },
                ChildOf(grid),
            ))
            .id();
        handles.push(image);
        nodes.push(node);
    }
    commands.insert_resource(Plots {
        images: handles,
        nodes,
        curves: vec![SlipCurve::default(); MOST_WHEELS],
        next: 0,
    });
}

/// The rover's wheels: wheel bodies' colliders, or a ray-cast vehicle's.
#[derive(bevy::ecs::system::SystemParam)]
struct RoverWheels<'w, 's> {
    state: Res<'w, TerramechState>,
    bodies: Query<'w, 's, (Entity, &'static RoverWheel, &'static SoilWheelTelemetry)>,
    vehicles: Query<'w, 's, (Entity, &'static SoilVehicleTelemetry)>,
}

impl RoverWheels<'_, '_> {
    /// Every wheel's telemetry and geometry, by wheel index.
    fn wheels(&self) -> Vec<(rapier_terramech::WheelTelemetry, terramech::Wheel)> {
        let plugin = &self.state.plugin;
        let mut wheels: Vec<_> = self
            .bodies
            .iter()
            .filter_map(|(entity, index, t)| {
                let wheel = self
                    .state
                    .wheel(entity)
                    .and_then(|h| plugin.wheels.get(h))?;
                Some((index.0, (t.0, *wheel.geometry())))
            })
            .collect();
        for (entity, telemetry) in &self.vehicles {
            let Some(vehicle) = self
                .state
                .vehicle(entity)
                .and_then(|h| plugin.vehicles.get(h))
            else {
                continue;
            };
            wheels.extend(
                vehicle
                    .wheels
                    .iter()
                    .zip(&telemetry.0)
                    .map(|(wheel, t)| (t.wheel, *wheel.geometry()))
                    .enumerate(),
            );
        }
        wheels.sort_by_key(|(index, _)| *index);
        wheels.into_iter().map(|(_, w)| w).collect()
    }

    /// Every wheel's operating point on its soil, by wheel index: None off
    /// the soil.
    fn operating_points(&self) -> Vec<Option<OperatingPoint>> {
        self.wheels()
            .iter()
            .map(|(t, wheel)| {
                let model = *self.state.plugin.soils.get(t.soil?)?;
                let applied = |c: ReactionComponent| f64::from(t.component(c).applied);
                t.in_contact.then_some(OperatingPoint {
                    model,
                    wheel: *wheel,
                    load: applied(ReactionComponent::Normal),
                    slip: f64::from(t.slip),
                    pull: applied(ReactionComponent::Traction)
                        - applied(ReactionComponent::Compaction),
                })
            })
            .collect()
    }
}

/// Redraws each wheel's plot: its steady-state curve (one recomputed per
/// frame at most, where the soil or the load band changed) and where it
/// is on it now.
fn update_plots(
    mut plots: ResMut<Plots>,
    mut images: ResMut<Assets<Image>>,
    mut nodes: Query<&mut Node>,
    wheels: RoverWheels,
    course: Option<Res<Course>>,
    mut frame: Local<u32>,
) {
    // Ten times a second in a window at 60 Hz, where six plots a frame
    // would cost a few milliseconds each; every frame of a screenshot run,
    // whose frames are a quarter of a second apart.
    *frame = frame.wrapping_add(1);
    if course.is_none() && !(*frame).is_multiple_of(PLOT_EVERY) {
        return;
    }
    let points = wheels.operating_points();
    let plots = &mut *plots;
    // One curve a frame, the wheels taking turns.
    let stale = (0..points.len())
        .map(|k| (plots.next + k) % points.len())
        .find(|&k| points[k].is_some_and(|p| plots.curves[k].is_stale(&p)));
    if let Some(k) = stale {
        if let Some(p) = &points[k] {
            plots.curves[k].compute(p);
        }
        plots.next = k + 1;
    }
    for (k, curve) in plots.curves.iter_mut().enumerate() {
        let point = points.get(k).copied().flatten();
        if let Ok(mut node) = nodes.get_mut(plots.nodes[k]) {
            node.display = if k < points.len() {
                Display::Flex
            } else {
                Display::None
            };
        }
        if k >= points.len() {
            continue;
        }
        let (w, h) = PLOT_SIZE;
        let mut rgb = vec![0u8; 3 * (w * h) as usize];
        let name = wheel_name(points.len(), k);
        if let Err(e) = curve.draw(name, point.as_ref(), &mut rgb) {
            warn!("{e}");
            continue;
        }
        if let Some(mut image) = images.get_mut(&plots.images[k]) {
            image.data = Some(
                rgb.chunks_exact(3)
                    .flat_map(|p| [p[0], p[1], p[2], 255])
                    .collect(),
            );
        }
    }
}

/// A wheel's mesh, by the wheel's index.
#[derive(Component, Debug, Clone, Copy)]
struct WheelVisual(usize);

/// Colours each wheel by its slip: grey at none (or off the soil), red at
/// full slip either way.
fn colour_wheels(
    wheels: RoverWheels,
    visuals: Query<(&WheelVisual, &MeshMaterial3d<StandardMaterial>)>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let points = wheels.operating_points();
    for (visual, material) in &visuals {
        let share = points
            .get(visual.0)
            .copied()
            .flatten()
            .map_or(0.0, |p| p.slip.abs().min(1.0) as f32);
        if let Some(mut m) = materials.get_mut(&material.0) {
            m.base_color = LinearRgba::from(Color::srgb(0.3, 0.3, 0.33))
                .mix(&LinearRgba::from(Color::srgb(0.9, 0.1, 0.05)), share)
                .into();
        }
    }
}

/// A soil collider's place in the C key's cycle: its own soil (the asset
/// it was loaded from) or one of the presets.
#[derive(Component, Debug, Default)]
struct SoilCycle {
    /// The soil as spawned; None while a preset is in place of it.
    own: Option<SoilSource>,
    /// The preset in use, an index into [`Preset::ALL`].
    preset: Option<usize>,
}

/// C: the soil under the rover (the soil its first wheel on the ground
/// touches) becomes the next preset that has the model in use, or its own
/// soil again after the last. Its ruts stay.
fn cycle_soil(
    keys: Res<ButtonInput<KeyCode>>,
    wheels: RoverWheels,
    mut soils: Query<(
        &bevy_rapier3d::prelude::RapierColliderHandle,
        &mut SoilCollider,
        &mut SoilCycle,
    )>,
) {
    if !keys.just_pressed(KeyCode::KeyC) {
        return;
    }
    let Some(under) = wheels
        .wheels()
        .iter()
        .find_map(|(t, _)| t.soil.filter(|_| t.in_contact))
    else {
        return;
    };
    for (handle, mut soil, mut cycle) in &mut soils {
        if handle.0 != under {
            continue;
        }
        let has_model = |preset: &Preset| {
            let soil_of = preset.soil();
            match soil.model {
                ModelKind::WongReece => soil_of.wong_reece.is_some(),
                ModelKind::ConeIndex(_) => soil_of.cone_index.is_some(),
            }
        };
        let from = cycle.preset.map_or(0, |k| k + 1);
        let next = (from..Preset::ALL.len()).find(|&k| has_model(&Preset::ALL[k]));
        match next {
            Some(k) => {
                let preset = Box::new(Preset::ALL[k].soil());
                let own = std::mem::replace(&mut soil.source, SoilSource::Value(preset));
                if cycle.preset.is_none() {
                    cycle.own = Some(own);
                }
                cycle.preset = Some(k);
            }
            None => {
                if let Some(own) = cycle.own.take() {
                    soil.source = own;
                }
                cycle.preset = None;
            }
        }
    }
}

/// The soil colliders' names.
#[derive(bevy::ecs::system::SystemParam)]
struct SoilNames<'w, 's> {
    soils: Query<
        'w,
        's,
        (
            &'static bevy_rapier3d::prelude::RapierColliderHandle,
            &'static SoilCollider,
        ),
    >,
    assets: Res<'w, Assets<SoilAsset>>,
}

impl SoilNames<'_, '_> {
    /// The name of the soil collider `handle` has now.
    fn name(&self, handle: bevy_rapier3d::rapier::prelude::ColliderHandle) -> Option<String> {
        let (_, soil) = self.soils.iter().find(|(h, _)| h.0 == handle)?;
        Some(match &soil.source {
            SoilSource::Value(s) => s.name.clone(),
            SoilSource::Asset(asset) => self
                .assets
                .get(asset)
                .map_or_else(|| "loading".to_owned(), |a| a.0.name.clone()),
        })
    }
}

/// The tracks drawn so far, per soil entity: the record's version they
/// show and an entity per tile.
#[derive(Resource, Default)]
struct RutTiles {
    drawn: HashMap<Entity, (u64, HashMap<[i32; 2], Entity>)>,
    material: Option<Handle<StandardMaterial>>,
}

/// How far above the terrain mesh the tracks are drawn \[m\]: the mesh's
/// samples are metres apart and cannot carry a 5 cm rut, so the tracks
/// are a layer on it, shaded by depth.
const TRACK_LIFT: f32 = 0.01;

/// The rut depth drawn darkest \[m\].
const TRACK_FULL_DEPTH: f32 = 0.06;

/// Redraws the tiles of the soils' records that changed since they were
/// last drawn (all of a record's after it forgot some).
fn draw_ruts(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    state: Res<TerramechState>,
    soils: Query<
        (
            Entity,
            &bevy_rapier3d::prelude::RapierColliderHandle,
            &Transform,
        ),
        With<SoilCollider>,
    >,
    heightmap: Res<Terrain>,
    mut tiles: ResMut<RutTiles>,
) {
    let tiles = &mut *tiles;
    let material = tiles
        .material
        .get_or_insert_with(|| {
            materials.add(StandardMaterial {
                base_color: Color::WHITE,
                perceptual_roughness: 1.0,
                ..StandardMaterial::default()
            })
        })
        .clone();
    for (soil, handle, transform) in &soils {
        let Some(record) = state.plugin.soils.record(handle.0) else {
            continue;
        };
        let (version, drawn) = tiles.drawn.entry(soil).or_default();
        if record.forgot_at() > *version {
            for (_, entity) in drawn.drain() {
                commands.entity(entity).despawn();
            }
            *version = 0;
        }
        let cell = record.settings().cell_size;
        for tile in record.tiles_changed_since(*version) {
            let mesh = meshes.add(track_mesh(&tile, cell, transform.translation, &heightmap));
            match drawn.get(&tile.index) {
                Some(&entity) => {
                    commands.entity(entity).insert(Mesh3d(mesh));
                }
                None => {
                    let entity = commands
                        .spawn((
                            Mesh3d(mesh),
                            MeshMaterial3d(material.clone()),
                            Transform::default(),
                        ))
                        .id();
                    drawn.insert(tile.index, entity);
                }
            }
        }
        *version = record.version();
    }
}

/// One tile's rutted cells as quads on the terrain mesh, darker where the
/// rut is deeper; the record's plane is the heightfield's local x-z, whose
/// origin is at `offset`.
fn track_mesh(
    tile: &rapier_terramech::record::TileView<'_>,
    cell: f32,
    offset: Vec3,
    heightmap: &Heightmap,
) -> Mesh {
    let (mut positions, mut colors, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    let side = rapier_terramech::record::TILE_CELLS;
    for (k, &depth) in tile.depth.iter().enumerate() {
        if depth <= 0.0 {
            continue;
        }
        let (i, j) = ((k / side) as f32, (k % side) as f32);
        let x = offset.x + tile.origin[0] + (i + 0.5) * cell;
        let z = offset.z + tile.origin[1] + (j + 0.5) * cell;
        let shade = (depth / TRACK_FULL_DEPTH).min(1.0);
        let color = LinearRgba::from(Color::srgb(0.5, 0.42, 0.3))
            .mix(&LinearRgba::from(Color::srgb(0.16, 0.12, 0.08)), shade);
        let base = positions.len() as u32;
        for (a, b) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
            let (px, pz) = (x + a * cell, z + b * cell);
            positions.push([px, heightmap.surface_at(px, pz) + TRACK_LIFT, pz]);
            colors.push(color.to_f32_array());
        }
        indices.extend_from_slice(&[base, base + 2, base + 1, base, base + 3, base + 2]);
    }
    Mesh::new(
        bevy::mesh::PrimitiveTopology::TriangleList,
        bevy::asset::RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colors)
    .with_inserted_indices(bevy::mesh::Indices::U32(indices))
    .with_computed_smooth_normals()
}

/// A wheel just spawned: a wheel body's collider, or a ray-cast wheel's
/// visual.
type NewWheel = Or<(Added<SoilWheel>, Added<RaycastWheelAngle>)>;

/// A wheel's material, its own: [`colour_wheels`] tints it by slip.
fn wheel_material(materials: &mut Assets<StandardMaterial>) -> MeshMaterial3d<StandardMaterial> {
    MeshMaterial3d(materials.add(StandardMaterial {
        base_color: Color::srgb(0.3, 0.3, 0.33),
        ..StandardMaterial::default()
    }))
}

/// A mesh of `shape` (a rocker-bogie part's, in the rover's frame) and
/// where it sits in that frame; None for a shape the demo does not draw.
fn shape_mesh(shape: &SharedShape) -> Option<(Mesh, Transform)> {
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        return Some((
            Cuboid::new(2.0 * h.x, 2.0 * h.y, 2.0 * h.z).into(),
            Transform::default(),
        ));
    }
    if let Some(c) = shape.as_cylinder() {
        return Some((
            Cylinder::new(c.radius, 2.0 * c.half_height).into(),
            Transform::default(),
        ));
    }
    if let Some(c) = shape.as_capsule() {
        let (a, b) = (c.segment.a, c.segment.b);
        let along = (b - a).normalize_or(Vec3::Y);
        return Some((
            Capsule3d::new(c.radius, a.distance(b)).into(),
            Transform::from_translation(0.5 * (a + b))
                .with_rotation(Quat::from_rotation_arc(Vec3::Y, along)),
        ));
    }
    shape
        .as_ball()
        .map(|b| (Sphere::new(b.radius).into(), Transform::default()))
}

/// Gives the rover's chassis and wheels meshes when they are spawned: the
/// four-wheel rover's box and wheels, the rocker-bogie's parts as their
/// shapes (turned from the rover's frame onto the body's).
fn attach_rover_meshes(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    chassis: Query<Entity, (Added<RoverChassis>, Without<RoverPart>)>,
    wheels: Query<(Entity, &RoverWheel), NewWheel>,
    parts: Query<(Entity, &RoverPart), Added<RoverPart>>,
) {
    let spec = RoverSpec::default();
    for entity in &chassis {
        let h = spec.chassis_half_extents;
        commands.entity(entity).insert((
            Mesh3d(meshes.add(Cuboid::new(2.0 * h.x, 2.0 * h.z, 2.0 * h.y))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color: Color::srgb(0.85, 0.3, 0.15),
                ..StandardMaterial::default()
            })),
        ));
    }
    for (entity, index) in &wheels {
        // A rocker-bogie's wheels are drawn as its parts.
        if parts.contains(entity) {
            continue;
        }
        commands.entity(entity).insert((
            Mesh3d(meshes.add(Cylinder::new(spec.wheel_radius, spec.wheel_width))),
            wheel_material(&mut materials),
            WheelVisual(index.0),
        ));
    }
    for (entity, part) in &parts {
        let Some((mesh, at)) = shape_mesh(&part.shape) else {
            continue;
        };
        let mut visual = commands.spawn((
            Mesh3d(meshes.add(mesh)),
            Transform::from_rotation(rocker_bogie_frame()) * at,
            ChildOf(entity),
        ));
        match part.kind {
            PartKind::Wheel(k) => {
                visual.insert((wheel_material(&mut materials), WheelVisual(k)));
            }
            kind => {
                visual.insert(MeshMaterial3d(materials.add(StandardMaterial {
                    base_color: match kind {
                        PartKind::Body => Color::srgb(0.92, 0.9, 0.85),
                        PartKind::Arm => Color::srgb(0.75, 0.55, 0.2),
                        _ => Color::srgb(0.35, 0.35, 0.38),
                    },
                    metallic: 0.3,
                    ..StandardMaterial::default()
                })));
            }
        }
    }
}

fn keyboard(
    keys: Res<ButtonInput<KeyCode>>,
    mut drive: ResMut<Drive>,
    course: Option<Res<Course>>,
) {
    // A screenshot run drives the course.
    if course.is_some() {
        return;
    }
    let pressed = |a: KeyCode, b: KeyCode| keys.pressed(a) || keys.pressed(b);
    let axis = |plus: bool, minus: bool| f32::from(u8::from(plus)) - f32::from(u8::from(minus));
    drive.throttle = axis(
        pressed(KeyCode::KeyW, KeyCode::ArrowUp),
        pressed(KeyCode::KeyS, KeyCode::ArrowDown),
    );
    drive.steer = axis(
        pressed(KeyCode::KeyA, KeyCode::ArrowLeft),
        pressed(KeyCode::KeyD, KeyCode::ArrowRight),
    );
}

fn switch_keys(
    keys: Res<ButtonInput<KeyCode>>,
    mut commands: Commands,
    mut setup: ResMut<RoverSetup>,
    mut soils: Query<&mut SoilCollider>,
    mut wheels: Query<&mut SoilWheel>,
    rover: Query<Entity, RoverBodies>,
    mut pending: ResMut<PendingRover>,
) {
    if keys.just_pressed(KeyCode::KeyM) {
        setup.model = match setup.model {
            ModelKind::WongReece => ModelKind::ConeIndex(Decomposition::ForceEquivalent),
            ModelKind::ConeIndex(Decomposition::ForceEquivalent) => {
                ModelKind::ConeIndex(Decomposition::TorqueEquivalent)
            }
            ModelKind::ConeIndex(Decomposition::TorqueEquivalent) => ModelKind::WongReece,
        };
        for mut soil in &mut soils {
            soil.model = setup.model;
        }
    }
    if keys.just_pressed(KeyCode::KeyE) {
        setup.mode = match setup.mode {
            ApplicationMode::Implicit => ApplicationMode::Explicit { damping_ratio: 0.1 },
            ApplicationMode::Explicit { .. } => ApplicationMode::Implicit,
        };
        for mut wheel in &mut wheels {
            wheel.mode = setup.mode;
        }
    }
    if keys.just_pressed(KeyCode::KeyV) {
        setup.vehicle = match setup.vehicle {
            Vehicle::RockerBogie => Vehicle::FourWheel,
            Vehicle::FourWheel => Vehicle::Raycast,
            Vehicle::Raycast => Vehicle::RockerBogie,
        };
    }
    if keys.just_pressed(KeyCode::KeyR) || keys.just_pressed(KeyCode::KeyV) {
        respawn_rover(&mut commands, rover.iter(), &mut pending);
    }
}

fn camera_follow(
    mut orbit: ResMut<Orbit>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    chassis: Query<&Transform, (With<RoverChassis>, Without<Camera3d>)>,
    mut camera: Query<&mut Transform, With<Camera3d>>,
) {
    if buttons.pressed(MouseButton::Left) {
        orbit.yaw -= motion.delta.x * 0.005;
        orbit.pitch = (orbit.pitch + motion.delta.y * 0.005).clamp(0.05, 1.4);
    }
    orbit.distance = (orbit.distance * (1.0 - scroll.delta.y * 0.1)).clamp(3.0, 60.0);
    let (Ok(target), Ok(mut cam)) = (chassis.single(), camera.single_mut()) else {
        return;
    };
    let offset = Vec3::new(
        orbit.yaw.cos() * orbit.pitch.cos(),
        orbit.pitch.sin(),
        orbit.yaw.sin() * orbit.pitch.cos(),
    ) * orbit.distance;
    *cam = Transform::from_translation(target.translation + offset)
        .looking_at(target.translation, Vec3::Y);
}

fn hud(
    setup: Res<RoverSetup>,
    drive: Res<Drive>,
    pending: Res<PendingRover>,
    chassis: Query<(&Velocity, &Transform), With<RoverChassis>>,
    wheels: RoverWheels,
    soils: SoilNames,
    mut text: Query<&mut Text, With<Hud>>,
) {
    let Ok(mut text) = text.single_mut() else {
        return;
    };
    let (speed, position) = chassis.single().map_or((0.0, Vec3::ZERO), |(v, t)| {
        (v.linear.length(), t.translation)
    });
    let model = match setup.model {
        ModelKind::WongReece => "Wong-Reece",
        ModelKind::ConeIndex(Decomposition::ForceEquivalent) => "cone index (force-eq.)",
        ModelKind::ConeIndex(Decomposition::TorqueEquivalent) => "cone index (torque-eq.)",
    };
    let (vehicle, mode) = match (setup.vehicle, setup.mode) {
        (Vehicle::Raycast, _) => ("four-wheel ray-cast twin", "implicit"),
        (Vehicle::RockerBogie, mode) => ("rocker-bogie", mode_name(mode)),
        (Vehicle::FourWheel, mode) => ("four-wheel", mode_name(mode)),
    };
    let mut s = format!(
        "speed {speed:5.2} m/s   at ({:.1}, {:.1}) m, height {:.1} m   throttle {:.1} steer {:.1}{}\n{vehicle} [V]   model {model} [M]   {mode} [E]   reset [R]\n",
        position.x,
        position.z,
        position.y,
        drive.throttle,
        drive.steer,
        if pending.0 {
            "   (waiting for the soil to load)"
        } else {
            ""
        },
    );
    s.push_str("wheel   slip   sinkage    F_n      F_t      F_c    soil [C cycles it]\n");
    let rows = wheels.wheels();
    let count = rows.len();
    for (w, (t, _)) in rows.iter().enumerate() {
        let name = wheel_name(count, w);
        let c = &t.components;
        s.push_str(&format!(
            "{name}    {:5.2}  {:5.1} mm  {:7.0}  {:7.0}  {:7.0}   {}\n",
            t.slip,
            t.sinkage * 1000.0,
            c[0].applied,
            c[1].applied,
            c[2].applied,
            if t.in_contact {
                t.soil.and_then(|h| soils.name(h)).unwrap_or_default()
            } else {
                "-".to_owned()
            }
        ));
    }
    s.push_str(
        "W/S throttle  A/D steer  drag to orbit, scroll to zoom\nwheels by slip (grey 0, red 1), patches by sinkage (green 0, red r/5)",
    );
    text.0 = s;
}

fn mode_name(mode: ApplicationMode) -> &'static str {
    match mode {
        ApplicationMode::Implicit => "implicit",
        ApplicationMode::Explicit { .. } => "explicit",
    }
}

fn take_screenshot(
    mut commands: Commands,
    mut plan: ResMut<ScreenshotPlan>,
    mut frames: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    *frames += 1;
    if !plan.taken && *frames >= plan.frames {
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(plan.path.clone()));
        plan.taken = true;
    } else if plan.taken && plan.path.exists() && *frames >= plan.frames + 10 {
        exit.write(AppExit::Success);
    }
}
