//! The plugin in a Bevy app with MinimalPlugins and a manual time step, no
//! window: a wheel sinks into soil, rests rigidly on a rock that is not
//! soil, and the user's own hooks still run; the plugin follows
//! bevy_rapier3d into whichever schedule and timestep mode it steps with,
//! and stops the app saying what to change when it cannot.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_rapier3d::prelude::*;
use bevy_terramech::{
    BevyTerramechHooks, ModelKind, SoilCollider, SoilWheel, SoilWheelTelemetry, TerramechPlugin,
    TerramechSetup, TerramechSetupError,
};
use rapier_terramech::{ReactionComponent, SteppingStrategy};
use terramech::{Model, Preset, Wheel};

#[derive(Resource, Default)]
struct Calls(AtomicUsize);

/// The user's own hooks: count the pairs they are asked about.
#[derive(SystemParam)]
struct CountingHooks<'w> {
    calls: Res<'w, Calls>,
}

impl BevyPhysicsHooks for CountingHooks<'_> {
    fn filter_contact_pair(&self, _: PairFilterContextView) -> Option<SolverFlags> {
        self.calls.0.fetch_add(1, Ordering::Relaxed);
        Some(SolverFlags::COMPUTE_IMPULSES)
    }
}

const DT: f32 = 1.0 / 60.0;
const R: f32 = 0.3;
const M: f32 = 100.0;

fn app() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TransformPlugin,
        RapierPhysicsPlugin::<BevyTerramechHooks<CountingHooks>>::default().in_fixed_schedule(),
        TerramechPlugin::default().with_user_hooks::<CountingHooks>(),
    ))
    .init_resource::<Calls>()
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

fn wheel(commands: &mut World, x: f32) -> Entity {
    commands
        .spawn((
            RigidBody::Dynamic,
            Collider::ball(R),
            ColliderMassProperties::Mass(M),
            LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y,
            Transform::from_xyz(x, R + 0.001, 0.0),
            SoilWheel::new(R, 0.2).with_axle(Vec3::Z),
        ))
        .id()
}

/// A 10 m sand box whose top face is y = 0.
fn spawn_sand(world: &mut World) {
    world.spawn((
        Collider::cuboid(5.0, 0.5, 5.0),
        Transform::from_xyz(0.0, -0.5, 0.0),
        SoilCollider::new(Preset::LeteSand.soil(), ModelKind::WongReece),
    ));
}

#[test]
fn wheel_sinks_into_soil_and_rests_rigidly_on_a_rock() {
    let mut app = app();
    let world = app.world_mut();
    spawn_sand(world);
    world.spawn((
        Collider::cuboid(1.0, 0.25, 1.0),
        Transform::from_xyz(10.0, 0.25, 0.0),
        ActiveHooks::FILTER_CONTACT_PAIRS,
    ));
    let on_soil = wheel(world, 0.0);
    let on_rock = wheel(world, 10.0);
    world
        .entity_mut(on_rock)
        .insert(Transform::from_xyz(10.0, 0.5 + R + 0.001, 0.0));
    for _ in 0..240 {
        app.update();
    }
    let world = app.world_mut();
    let t = world
        .get::<SoilWheelTelemetry>(on_soil)
        .expect("the wheel was registered")
        .0;
    assert!(t.in_contact, "{t:?}");
    // At rest the slip is 0; the wheel sank to at least the static sinkage.
    let geometry = Wheel::new(f64::from(R), 0.2).unwrap();
    let model = Model::WongReece(Preset::LeteSand.soil().wong_reece.unwrap());
    let static_z = model
        .sinkage_for_load(&geometry, f64::from(M) * 9.81, 0.0)
        .unwrap() as f32;
    assert!(
        t.sinkage >= 0.99 * static_z && t.sinkage < 2.5 * static_z,
        "sinkage {} vs static {static_z}",
        t.sinkage
    );
    let normal = t.components[0].applied;
    assert!(
        (normal - M * 9.81).abs() < 0.02 * M * 9.81,
        "normal {normal}"
    );
    let rock = world.get::<Transform>(on_rock).unwrap().translation;
    assert!((rock.y - (0.5 + R)).abs() < 0.01, "on the rock at {rock}");
    assert!(
        !world
            .get::<SoilWheelTelemetry>(on_rock)
            .unwrap()
            .0
            .in_contact
    );
    assert!(
        world.resource::<Calls>().0.load(Ordering::Relaxed) > 0,
        "the user's hooks never ran"
    );
}

#[test]
fn removing_the_wheel_component_and_despawning_do_not_panic() {
    let mut app = app();
    let world = app.world_mut();
    spawn_sand(world);
    let a = wheel(world, 0.0);
    let b = wheel(world, 2.0);
    for _ in 0..30 {
        app.update();
    }
    app.world_mut().entity_mut(a).remove::<SoilWheel>();
    app.world_mut().despawn(b);
    for _ in 0..30 {
        app.update();
    }
    let y = app.world().get::<Transform>(a).unwrap().translation.y;
    assert!(y.is_finite());
}

#[test]
fn changing_the_soil_model_and_the_wheel_mode_takes_effect() {
    let mut app = app();
    let world = app.world_mut();
    let ground = world
        .spawn((
            Collider::cuboid(5.0, 0.5, 5.0),
            Transform::from_xyz(0.0, -0.5, 0.0),
            SoilCollider::new(Preset::Table1.soil(), ModelKind::WongReece),
        ))
        .id();
    let w = wheel(world, 0.0);
    for _ in 0..30 {
        app.update();
    }
    let handle = app.world().get::<RapierColliderHandle>(ground).unwrap().0;
    let model = |app: &App| {
        *app.world()
            .resource::<bevy_terramech::TerramechState>()
            .plugin
            .soils
            .get(handle)
            .unwrap()
    };
    assert!(matches!(model(&app), Model::WongReece(_)));
    app.world_mut()
        .get_mut::<SoilCollider>(ground)
        .unwrap()
        .model = ModelKind::ConeIndex(terramech::Decomposition::TorqueEquivalent);
    for _ in 0..120 {
        app.update();
    }
    assert!(matches!(
        model(&app),
        Model::ConeIndex(_, terramech::Decomposition::TorqueEquivalent)
    ));
    let t = app.world().get::<SoilWheelTelemetry>(w).unwrap().0;
    assert!(t.in_contact && t.mobility_number.is_some(), "{t:?}");
    // Explicit application drops the wheel's joints.
    let enabled_joints = |app: &mut App| {
        let world = app.world_mut();
        let mut q = world.query::<&bevy_rapier3d::plugin::context::RapierContextJoints>();
        let joints = q.single(world).unwrap();
        joints
            .impulse_joints
            .iter()
            .filter(|(_, j)| j.data.is_enabled())
            .count()
    };
    assert_eq!(enabled_joints(&mut app), 2);
    app.world_mut().get_mut::<SoilWheel>(w).unwrap().mode =
        rapier_terramech::ApplicationMode::Explicit { damping_ratio: 0.1 };
    for _ in 0..5 {
        app.update();
    }
    assert_eq!(enabled_joints(&mut app), 0);
}

/// Where bevy_rapier3d steps.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Schedule {
    PostUpdate,
    FixedUpdate,
}

/// A windowless app with bevy_rapier3d in `schedule` with `mode`, the soil
/// plugin with `stepping`, the sand box and one wheel resting on it.
fn app_in(schedule: Schedule, mode: TimestepMode, stepping: SteppingStrategy) -> (App, Entity) {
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
        TerramechPlugin::with_stepping(stepping).unwrap(),
    ))
    .insert_resource(mode)
    .insert_resource(Time::<Fixed>::from_seconds(f64::from(DT)))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        f64::from(DT),
    )));
    spawn_sand(app.world_mut());
    let wheel = wheel(app.world_mut(), 0.0);
    (app, wheel)
}

/// The normal force on a wheel resting on sand for 4 s, against its weight.
fn assert_carries_its_weight(schedule: Schedule, mode: TimestepMode) {
    let (mut app, wheel) = app_in(schedule, mode, SteppingStrategy::SingleSubstep);
    for _ in 0..240 {
        app.update();
    }
    assert!(app.should_exit().is_none(), "{schedule:?} {mode:?}");
    let t = app.world().get::<SoilWheelTelemetry>(wheel).unwrap().0;
    let normal = t.component(ReactionComponent::Normal).applied;
    assert!(
        t.in_contact && (normal - M * 9.81).abs() < 0.02 * M * 9.81,
        "{schedule:?} {mode:?}: normal {normal} N against {} N",
        M * 9.81
    );
}

const FIXED: TimestepMode = TimestepMode::Fixed {
    dt: DT,
    substeps: 1,
};
const VARIABLE: TimestepMode = TimestepMode::Variable {
    max_dt: DT,
    time_scale: 1.0,
    substeps: 1,
};
const INTERPOLATED: TimestepMode = TimestepMode::Interpolated {
    dt: DT,
    time_scale: 1.0,
    substeps: 1,
};

#[test]
fn in_post_update_with_a_fixed_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::PostUpdate, FIXED);
}

#[test]
fn in_post_update_with_a_variable_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::PostUpdate, VARIABLE);
}

#[test]
fn in_fixed_update_with_a_fixed_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::FixedUpdate, FIXED);
}

#[test]
fn in_fixed_update_with_a_variable_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::FixedUpdate, VARIABLE);
}

#[test]
fn in_post_update_with_an_interpolated_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::PostUpdate, INTERPOLATED);
}

#[test]
fn in_fixed_update_with_an_interpolated_timestep_the_wheel_carries_its_weight() {
    assert_carries_its_weight(Schedule::FixedUpdate, INTERPOLATED);
}

#[test]
fn with_bevy_rapier_substeps_the_wheel_carries_its_weight() {
    let mode = TimestepMode::Fixed {
        dt: DT,
        substeps: 4,
    };
    assert_carries_its_weight(Schedule::FixedUpdate, mode);
}

/// The wheel's body in the Rapier world (not its rendered transform):
/// position and velocities.
fn wheel_body(app: &mut App, wheel: Entity) -> [f32; 13] {
    let world = app.world_mut();
    let handle = world.get::<RapierRigidBodyHandle>(wheel).unwrap().0;
    let mut sets = world.query::<&bevy_rapier3d::plugin::context::RapierRigidBodySet>();
    let body = &sets.single(world).unwrap().bodies[handle];
    let (p, q) = (body.translation(), body.rotation());
    let (v, w) = (body.linvel(), body.angvel());
    [
        p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z,
    ]
}

/// The same Rapier steps, however bevy_rapier3d's mode gets there, give
/// bit-identical bodies: a wheel rolling on for 64 steps of 1/64 s taken as one per update, as
/// four substeps of a 1/16 s step, by the interpolated mode's clock at
/// 1/32 s a frame, and as a strategy's 4 split steps of 1/16 s. With
/// 2^-n steps the step sizes are exact, so any difference is the plugin
/// taking a different step, or none, where bevy_rapier3d takes one.
#[test]
fn every_timestep_mode_takes_the_same_rapier_steps() {
    let h = 1.0 / 64.0;
    let run = |mode: TimestepMode, stepping, frame: f32, updates: usize| {
        let (mut app, wheel) = app_in(Schedule::PostUpdate, mode, stepping);
        // Rolling at 1 m/s, so that every step moves it.
        app.world_mut().entity_mut(wheel).insert((
            Velocity {
                linear: Vec3::X,
                angular: Vec3::NEG_Z / R,
            },
            Sleeping::disabled(),
        ));
        app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f32(
            frame,
        )));
        for _ in 0..updates {
            app.update();
        }
        assert!(app.should_exit().is_none(), "{mode:?}");
        wheel_body(&mut app, wheel)
    };
    let single = SteppingStrategy::SingleSubstep;
    let one_per_update = run(TimestepMode::Fixed { dt: h, substeps: 1 }, single, h, 64);
    let substeps = run(
        TimestepMode::Fixed {
            dt: 4.0 * h,
            substeps: 4,
        },
        single,
        4.0 * h,
        16,
    );
    let interpolated = TimestepMode::Interpolated {
        dt: h,
        time_scale: 1.0,
        substeps: 1,
    };
    // Bevy's clock does not advance in the first update, where the fixed
    // modes take their first step and the interpolated one none.
    let by_clock = run(interpolated, single, 2.0 * h, 33);
    let split = SteppingStrategy::SplitSteps { steps: 4 };
    let split_steps = run(
        TimestepMode::Fixed {
            dt: 4.0 * h,
            substeps: 1,
        },
        split,
        4.0 * h,
        16,
    );
    // The wheel rolled on and sank: the runs are not trivially equal.
    assert!(
        one_per_update[0] > 0.5 && one_per_update[1] < R,
        "{one_per_update:?}"
    );
    assert_eq!(substeps, one_per_update, "substeps");
    assert_eq!(by_clock, one_per_update, "interpolated");
    assert_eq!(split_steps, one_per_update, "split steps");
}

/// The plugin leaves the app's clocks and bevy_rapier3d's mode as the app
/// set them, whatever its stepping strategy.
#[test]
fn the_apps_clocks_and_timestep_mode_are_left_alone() {
    let split = SteppingStrategy::SplitSteps { steps: 4 };
    let (mut app, _) = app_in(Schedule::FixedUpdate, FIXED, split);
    for _ in 0..10 {
        app.update();
    }
    let world = app.world();
    assert_eq!(*world.resource::<TimestepMode>(), FIXED);
    assert_eq!(
        world.resource::<Time<Fixed>>().timestep(),
        Duration::from_secs_f64(f64::from(DT))
    );
}

/// TerramechPlugin not told the user's hooks type finds no step of its
/// own to take over, and says what to change.
#[test]
fn a_hooks_type_the_plugin_was_not_given_stops_the_app_saying_so() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TransformPlugin,
        RapierPhysicsPlugin::<BevyTerramechHooks<CountingHooks>>::default(),
        TerramechPlugin::default(),
    ))
    .init_resource::<Calls>();
    app.update();
    assert_eq!(app.should_exit(), Some(AppExit::from_code(2)));
    let e = app
        .world()
        .resource::<TerramechSetup>()
        .0
        .clone()
        .unwrap_err();
    assert!(matches!(e, TerramechSetupError::StepNotFound(_)), "{e}");
    assert!(e.to_string().contains("with_user_hooks"), "{e}");
}

#[test]
fn invalid_settings_are_a_typed_error() {
    let e = TerramechPlugin::with_stepping(SteppingStrategy::SplitSteps { steps: 0 })
        .err()
        .expect("0 steps are refused");
    assert!(e.to_string().contains("steps = 0"), "{e}");
}

/// bevy_rapier3d added after the soil plugin: found once the app finishes
/// building its plugins (as `App::run` does).
#[test]
fn bevy_rapier_added_after_the_plugin_is_followed_once_plugins_finish() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TransformPlugin,
        TerramechPlugin::default(),
        RapierPhysicsPlugin::<BevyTerramechHooks>::default(),
    ))
    .insert_resource(FIXED)
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        f64::from(DT),
    )));
    spawn_sand(app.world_mut());
    let wheel = wheel(app.world_mut(), 0.0);
    app.finish();
    app.cleanup();
    for _ in 0..240 {
        app.update();
    }
    assert_eq!(app.should_exit(), None);
    let t = app.world().get::<SoilWheelTelemetry>(wheel).unwrap().0;
    let normal = t.component(ReactionComponent::Normal).applied;
    assert!(
        (normal - M * 9.81).abs() < 0.02 * M * 9.81,
        "normal {normal} N"
    );
}

#[test]
fn without_bevy_rapier_the_app_stops_saying_what_to_add() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TerramechPlugin::default(),
    ));
    app.finish();
    app.update();
    assert_eq!(app.should_exit(), Some(AppExit::from_code(2)));
    let setup = app.world().resource::<TerramechSetup>().0.clone();
    assert_eq!(setup, Err(TerramechSetupError::NoRapierPlugin));
}

/// A wheel whose entity asked for MODIFY_SOLVER_CONTACTS (a conveyor, a
/// one-way platform) keeps it beside the plugin's flag, on the entity and
/// on the collider bevy_rapier3d copies it to, and gets back exactly its
/// own flags when it stops being a soil wheel.
#[test]
fn the_users_active_hooks_are_kept_and_given_back() {
    let mut app = app();
    let world = app.world_mut();
    spawn_sand(world);
    let wheel = wheel(world, 0.0);
    world
        .entity_mut(wheel)
        .insert(ActiveHooks::MODIFY_SOLVER_CONTACTS);
    for _ in 0..3 {
        app.update();
    }
    let both = ActiveHooks::MODIFY_SOLVER_CONTACTS | ActiveHooks::FILTER_CONTACT_PAIRS;
    let flags = |app: &mut App| {
        let world = app.world_mut();
        let on_entity = *world.get::<ActiveHooks>(wheel).unwrap();
        let handle = world.get::<RapierColliderHandle>(wheel).unwrap().0;
        let mut contexts = world.query::<&RapierContextColliders>();
        let on_collider = contexts.single(world).unwrap().colliders[handle].active_hooks();
        (on_entity, on_collider)
    };
    let (entity, collider) = flags(&mut app);
    assert_eq!(entity, both);
    assert!(collider.contains(bevy_rapier3d::rapier::prelude::ActiveHooks::MODIFY_SOLVER_CONTACTS));
    assert!(collider.contains(bevy_rapier3d::rapier::prelude::ActiveHooks::FILTER_CONTACT_PAIRS));
    // A changed component is registered again, and keeps the user's flags.
    app.world_mut()
        .entity_mut(wheel)
        .insert(SoilWheel::new(R, 0.25).with_axle(Vec3::Z));
    app.update();
    assert_eq!(flags(&mut app).0, both);
    app.world_mut().entity_mut(wheel).remove::<SoilWheel>();
    for _ in 0..2 {
        app.update();
    }
    let (entity, collider) = flags(&mut app);
    assert_eq!(entity, ActiveHooks::MODIFY_SOLVER_CONTACTS);
    assert!(!collider.contains(bevy_rapier3d::rapier::prelude::ActiveHooks::FILTER_CONTACT_PAIRS));
}

/// A second Rapier context stops the app with a typed error, where the
/// plugin's systems would otherwise find no single context and do nothing.
#[test]
fn a_second_rapier_context_stops_the_app_saying_so() {
    let mut app = app();
    let world = app.world_mut();
    spawn_sand(world);
    wheel(world, 0.0);
    app.update();
    assert_eq!(app.should_exit(), None);
    app.world_mut().spawn(RapierContextSimulation::default());
    let mut exit = None;
    for _ in 0..3 {
        app.update();
        exit = exit.or(app.should_exit());
    }
    assert_eq!(exit, Some(AppExit::from_code(2)));
    let setup = app.world().resource::<TerramechSetup>().0.clone();
    assert_eq!(setup, Err(TerramechSetupError::SeveralContexts(2)));
}

/// Soil from a preset or a model, in the Rapier layer's vocabulary,
/// registers that model.
#[test]
fn soil_colliders_from_a_preset_and_a_model_register_that_model() {
    use terramech::Decomposition;
    let mut app = app();
    let cone = Model::ConeIndex(
        Preset::Table1.soil().cone_index.unwrap(),
        Decomposition::TorqueEquivalent,
    );
    let world = app.world_mut();
    let sand = world
        .spawn((
            Collider::cuboid(5.0, 0.5, 5.0),
            SoilCollider::from(Preset::LeteSand),
        ))
        .id();
    let table = world
        .spawn((
            Collider::cuboid(5.0, 0.5, 5.0),
            Transform::from_xyz(20.0, 0.0, 0.0),
            SoilCollider::from(cone),
        ))
        .id();
    for _ in 0..3 {
        app.update();
    }
    let world = app.world();
    let state = world.resource::<bevy_terramech::TerramechState>();
    let model = |e: Entity| {
        let handle = world.get::<RapierColliderHandle>(e).unwrap().0;
        *state.plugin.soils.get(handle).unwrap()
    };
    assert_eq!(model(sand), Model::from(Preset::LeteSand));
    assert_eq!(model(table), cone);
}

/// The telemetry is a report: a user who clears it before every step, or
/// fills it with nonsense, changes nothing the bodies do.
#[test]
fn editing_the_telemetry_changes_nothing_physical() {
    fn scribble(mut telemetry: Query<&mut SoilWheelTelemetry>, mut k: Local<u32>) {
        *k += 1;
        for mut t in &mut telemetry {
            t.0 = Default::default();
            if k.is_multiple_of(2) {
                t.0.in_contact = true;
                t.0.sinkage = 1.0;
                for c in &mut t.0.components {
                    c.applied = 1e6;
                    c.at_bound = true;
                }
            }
        }
    }
    let run = |edit: bool| {
        let (mut app, wheel) = app_in(Schedule::FixedUpdate, FIXED, SteppingStrategy::default());
        app.world_mut().entity_mut(wheel).insert((
            Velocity {
                linear: Vec3::X,
                angular: Vec3::NEG_Z / R,
            },
            Sleeping::disabled(),
        ));
        if edit {
            app.add_systems(FixedUpdate, scribble.before(PhysicsSet::SyncBackend));
        }
        for _ in 0..120 {
            app.update();
        }
        wheel_body(&mut app, wheel)
    };
    let (kept, edited) = (run(false), run(true));
    assert!(kept[1] < R, "the wheel sank: {kept:?}");
    assert_eq!(kept, edited);
}

/// A wheel whose size is its collider's: a cylinder turned onto z gives
/// its radius, height and axis; a shape with no wheel in it leaves the
/// wheel rigid, and a given width completes a ball.
#[test]
fn a_soil_wheel_reads_its_size_from_its_collider() {
    let mut app = app();
    let world = app.world_mut();
    spawn_sand(world);
    let body = |world: &mut World, x: f32, collider: Collider, wheel: SoilWheel| {
        world
            .spawn((
                RigidBody::Dynamic,
                Transform::from_xyz(x, 1.0, 0.0),
                children![(
                    collider,
                    Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
                    wheel,
                )],
            ))
            .id()
    };
    let tyre = body(
        world,
        0.0,
        Collider::cylinder(0.1, 0.3),
        SoilWheel::from_collider(),
    );
    let ball = body(
        world,
        2.0,
        Collider::ball(0.25),
        SoilWheel::from_collider().with_width(0.15),
    );
    let cuboid = body(
        world,
        4.0,
        Collider::cuboid(0.2, 0.2, 0.2),
        SoilWheel::from_collider(),
    );
    for _ in 0..3 {
        app.update();
    }
    let world = app.world_mut();
    let child = |world: &World, e: Entity| world.get::<Children>(e).unwrap()[0];
    let state = world.resource::<bevy_terramech::TerramechState>();
    let wheel = |e: Entity| {
        let handle = state.wheel(child(world, e))?;
        let w = state.plugin.wheels.get(handle).unwrap();
        Some((w.radius(), w.width(), w.axle()))
    };
    let (r, b, axle) = wheel(tyre).expect("a cylinder is read");
    assert_eq!((r, b), (0.3, 0.2));
    assert!((axle - Vec3::Z).length() < 1e-6, "{axle}");
    let (r, b, _) = wheel(ball).expect("a ball with a width is read");
    assert_eq!((r, b), (0.25, 0.15));
    assert_eq!(wheel(cuboid), None, "a cuboid is no wheel");
}
