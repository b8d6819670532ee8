//! The plugin: its state, its set-up in bevy_rapier3d's schedule, and why
//! a set-up can be refused.

use std::any::type_name;
use std::collections::BTreeMap;
use std::marker::PhantomData;

use bevy::ecs::schedule::{InternedScheduleLabel, ScheduleCleanupPolicy};
use bevy::ecs::system::{SystemParam, SystemParamItem};
use bevy::prelude::*;
use bevy_rapier3d::plugin::systems::step_simulation as rapier_step_simulation;
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::prelude::{ColliderHandle, RigidBodyHandle};
use rapier_terramech::{
    SoilVehicleHandle, SteppingStrategy, Terramech, TerramechError, TerramechSettings, WheelHandle,
};

use crate::asset::{SoilAsset, SoilAssetLoader};
use crate::components::SoilWheel;
use crate::hooks::BevyTerramechHooks;
use crate::systems;

/// The plugin's state: the Rapier-level plugin and the entity maps.
#[derive(Resource, Default)]
pub struct TerramechState {
    /// The Rapier-level plugin (soils, wheels, settings).
    pub plugin: Terramech,
    // Ordered maps: the registration systems walk them, and a hasher's
    // random order must not reach the simulation.
    pub(crate) wheels: BTreeMap<Entity, RegisteredWheel>,
    pub(crate) soils: BTreeMap<Entity, ColliderHandle>,
    /// Each vehicle entity's chassis body and its vehicle, None when its
    /// wheels were invalid.
    pub(crate) vehicles: BTreeMap<Entity, (RigidBodyHandle, Option<SoilVehicleHandle>)>,
}

impl TerramechState {
    /// The plugin's wheel of `entity`.
    pub fn wheel(&self, entity: Entity) -> Option<WheelHandle> {
        self.wheels.get(&entity).and_then(|w| w.handle)
    }

    /// The plugin's ray-cast vehicle of `entity`.
    pub fn vehicle(&self, entity: Entity) -> Option<SoilVehicleHandle> {
        self.vehicles.get(&entity).and_then(|v| v.1)
    }
}

/// A wheel entity as the plugin registered it.
pub(crate) struct RegisteredWheel {
    /// The plugin's wheel, None when the component's parameters were
    /// invalid.
    pub(crate) handle: Option<WheelHandle>,
    /// The component it was built from.
    pub(crate) wheel: SoilWheel,
    /// The entity's own `ActiveHooks` before the plugin added its flag,
    /// put back when the wheel is unregistered.
    pub(crate) user_hooks: Option<ActiveHooks>,
}

/// The plugin's systems, in bevy_rapier3d's schedule.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum TerramechSystems {
    /// Registers soil and wheel components (after `PhysicsSet::SyncBackend`).
    Register,
    /// bevy_rapier3d's step, taken over (in `PhysicsSet::StepSimulation`):
    /// every Rapier step it would take, with the plugin's pre-step before
    /// and post-step after each, then the wheels' telemetry.
    Step,
}

/// Why the plugin cannot run with bevy_rapier3d; the app stops at startup
/// with this message (exit code 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerramechSetupError {
    /// No schedule runs bevy_rapier3d's step.
    #[error(
        "bevy_terramech: no schedule contains PhysicsSet::StepSimulation; add RapierPhysicsPlugin::<BevyTerramechHooks> (before TerramechPlugin when the app is stepped with update() alone)"
    )]
    NoRapierPlugin,
    /// More than one schedule configures bevy_rapier3d's step sets.
    #[error(
        "bevy_terramech: PhysicsSet::StepSimulation is configured in {0} schedules; order systems against it only in the schedule RapierPhysicsPlugin runs in"
    )]
    AmbiguousSchedule(usize),
    /// bevy_rapier3d's schedule has no step system of the hooks type the
    /// plugin was given.
    #[error(
        "bevy_terramech: bevy_rapier3d's schedule has no step of RapierPhysicsPlugin::<{0}>; give RapierPhysicsPlugin the hooks type TerramechPlugin has (TerramechPlugin::default().with_user_hooks::<YourHooks>() for BevyTerramechHooks<YourHooks>), with its default system set-up"
    )]
    StepNotFound(String),
    /// The app has several Rapier contexts; the plugin's soils and wheels
    /// live in one.
    #[error(
        "bevy_terramech: the app has {0} Rapier contexts (RapierContextSimulation entities); the plugin serves one: put the soil wheels' world in a single context"
    )]
    SeveralContexts(usize),
}

/// The schedule the plugin's systems run in, or the error that stopped the
/// app at startup (for tests and tools that run the app without a log).
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct TerramechSetup(pub Result<InternedScheduleLabel, TerramechSetupError>);

/// The Bevy plugin, for `RapierPhysicsPlugin::<BevyTerramechHooks<U>>`
/// (`U` your hooks, `()` by default).
///
/// It takes bevy_rapier3d's step over, in whichever schedule
/// `RapierPhysicsPlugin` steps in (`PostUpdate` by default, `FixedUpdate`
/// with `in_fixed_schedule()`), found when the app starts: its step system
/// takes every Rapier step bevy_rapier3d's would for the app's
/// `TimestepMode` (`Fixed`, `Variable` or `Interpolated`, with any
/// substeps), through bevy_rapier3d's own `step_simulation`, with the
/// plugin's pre-step before and post-step after each. So the
/// [`SteppingStrategy`] is honoured the same way as in the Rapier layer,
/// with the same default ([`TerramechSettings::default`]), and the app's
/// clocks and `TimestepMode` are left as the app set them.
/// A set-up it cannot serve stops the app with a [`TerramechSetupError`].
pub struct TerramechPlugin<U = ()> {
    settings: TerramechSettings,
    user_hooks: PhantomData<fn() -> U>,
}

impl Default for TerramechPlugin {
    fn default() -> Self {
        Self {
            settings: TerramechSettings::default(),
            user_hooks: PhantomData,
        }
    }
}

impl TerramechPlugin {
    /// With plugin-wide settings, or the first setting out of range.
    pub fn with_settings(settings: TerramechSettings) -> Result<Self, TerramechError> {
        Ok(Self {
            settings: settings.validate()?,
            user_hooks: PhantomData,
        })
    }

    /// The default settings with `stepping`, or its error.
    pub fn with_stepping(stepping: SteppingStrategy) -> Result<Self, TerramechError> {
        Self::with_settings(TerramechSettings {
            stepping,
            ..TerramechSettings::default()
        })
    }

    /// For `RapierPhysicsPlugin::<BevyTerramechHooks<V>>`: your hooks `V`
    /// see every pair but the wheel-soil ones.
    pub fn with_user_hooks<V>(self) -> TerramechPlugin<V>
    where
        V: SystemParam + 'static,
        for<'w, 's> SystemParamItem<'w, 's, V>: BevyPhysicsHooks,
    {
        TerramechPlugin {
            settings: self.settings,
            user_hooks: PhantomData,
        }
    }
}

impl<U> Plugin for TerramechPlugin<U>
where
    U: SystemParam + 'static,
    for<'w, 's> SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    fn build(&self, app: &mut App) {
        let plugin =
            Terramech::with_settings(self.settings).expect("the plugin's settings were validated");
        app.insert_resource(TerramechState {
            plugin,
            ..TerramechState::default()
        })
        .init_asset::<SoilAsset>()
        .init_asset_loader::<SoilAssetLoader>()
        .add_systems(Startup, report_setup);
        follow_rapier::<U>(app);
    }

    /// bevy_rapier3d added after this plugin is found here, once every
    /// plugin is built (`App::run` calls this; an app stepped with
    /// `update()` alone must add bevy_rapier3d first).
    fn finish(&self, app: &mut App) {
        if app.world().resource::<TerramechSetup>().0.is_err() {
            follow_rapier::<U>(app);
        }
    }
}

/// Takes bevy_rapier3d's step over in its schedule, if it has one yet,
/// and records the outcome.
fn follow_rapier<U>(app: &mut App)
where
    U: SystemParam + 'static,
    for<'w, 's> SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    let found = rapier_schedule(app).and_then(|schedule| {
        take_over_step::<U>(app, schedule)?;
        Ok(schedule)
    });
    app.insert_resource(TerramechSetup(found));
}

/// Replaces bevy_rapier3d's step system in `schedule` by the plugin's.
fn take_over_step<U>(
    app: &mut App,
    schedule: InternedScheduleLabel,
) -> Result<(), TerramechSetupError>
where
    U: SystemParam + 'static,
    for<'w, 's> SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    let removed = app
        .world_mut()
        .resource_scope(|world, mut schedules: Mut<Schedules>| {
            schedules.remove_systems_in_set(
                schedule,
                rapier_step_simulation::<BevyTerramechHooks<'static, 'static, U>>,
                world,
                ScheduleCleanupPolicy::RemoveSystemsOnly,
            )
        });
    if !matches!(removed, Ok(n) if n > 0) {
        return Err(TerramechSetupError::StepNotFound(
            type_name::<BevyTerramechHooks<'static, 'static, U>>().to_owned(),
        ));
    }
    app.configure_sets(
        schedule,
        (
            TerramechSystems::Register
                .after(PhysicsSet::SyncBackend)
                .before(PhysicsSet::StepSimulation)
                .run_if(setup_ok),
            TerramechSystems::Step
                .in_set(PhysicsSet::StepSimulation)
                .run_if(setup_ok),
        ),
    )
    .add_systems(
        schedule,
        (
            (
                systems::refuse_several_contexts,
                systems::register_soils.run_if(setup_ok),
                systems::register_wheels.run_if(setup_ok),
                systems::register_vehicles.run_if(setup_ok),
                systems::apply_vehicle_controls.run_if(setup_ok),
            )
                .chain()
                .in_set(TerramechSystems::Register),
            (systems::step_simulation::<U>, systems::write_telemetry)
                .chain()
                .in_set(TerramechSystems::Step),
        ),
    );
    Ok(())
}

/// At startup: stops the app with the set-up's error, if any.
fn report_setup(setup: Res<TerramechSetup>, mut exit: MessageWriter<AppExit>) {
    if let Err(e) = &setup.0 {
        error!("{e}");
        exit.write(AppExit::from_code(2));
    }
}

fn setup_ok(setup: Res<TerramechSetup>) -> bool {
    setup.0.is_ok()
}

/// The schedule that holds bevy_rapier3d's step sets.
fn rapier_schedule(app: &App) -> Result<InternedScheduleLabel, TerramechSetupError> {
    let schedules = app.world().resource::<Schedules>();
    let found: Vec<InternedScheduleLabel> = schedules
        .iter()
        .filter(|(_, s)| {
            let sets = &s.graph().system_sets;
            sets.contains(PhysicsSet::SyncBackend)
                && sets.contains(PhysicsSet::StepSimulation)
                && sets.contains(PhysicsSet::Writeback)
        })
        .map(|(_, s)| s.label())
        .collect();
    match found.as_slice() {
        [] => Err(TerramechSetupError::NoRapierPlugin),
        [one] => Ok(*one),
        many => Err(TerramechSetupError::AmbiguousSchedule(many.len())),
    }
}
