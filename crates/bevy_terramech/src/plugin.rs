//! The plugin, its components and systems.

use std::collections::HashMap;

use bevy::ecs::schedule::{InternedScheduleLabel, ScheduleLabel};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::prelude::{ColliderHandle, IntegrationParameters};
use rapier_terramech::{
    ApplicationMode, Regularization, SteppingStrategy, Terramech, TerramechSettings, WheelBuilder,
    WheelHandle, WheelTelemetry,
};
use terramech::{Decomposition, Model};

use crate::asset::{SoilAsset, SoilAssetLoader};

/// Which model of a soil a collider uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Wong-Reece (the soil's `wong_reece` parameters).
    WongReece,
    /// Cone index (the soil's `cone_index` parameters) in a decomposition.
    ConeIndex(Decomposition),
}

/// Where a soil's parameters come from.
#[derive(Debug, Clone)]
pub enum SoilSource {
    /// A soil value.
    Value(terramech::Soil),
    /// A soil asset; the collider stays rigid until it has loaded.
    Asset(Handle<SoilAsset>),
}

/// Marks a collider as soil.
#[derive(Component, Debug, Clone)]
pub struct SoilCollider {
    /// The soil's parameters.
    pub source: SoilSource,
    /// The model used.
    pub model: ModelKind,
}

impl SoilCollider {
    /// Soil from a value.
    pub fn new(soil: terramech::Soil, model: ModelKind) -> Self {
        Self {
            source: SoilSource::Value(soil),
            model,
        }
    }

    /// Soil from an asset (e.g. `asset_server.load("soils/sand.soil.toml")`).
    pub fn from_asset(handle: Handle<SoilAsset>, model: ModelKind) -> Self {
        Self {
            source: SoilSource::Asset(handle),
            model,
        }
    }

    /// The model, None while the asset loads, an error when the soil lacks
    /// the model's parameters.
    fn resolve(&self, assets: &Assets<SoilAsset>) -> Option<Result<Model, String>> {
        let soil = match &self.source {
            SoilSource::Value(soil) => soil,
            SoilSource::Asset(handle) => &assets.get(handle)?.0,
        };
        let missing = |what: &str| format!("soil '{}' has no {what} parameters", soil.name);
        Some(match self.model {
            ModelKind::WongReece => soil
                .wong_reece
                .map(Model::WongReece)
                .ok_or_else(|| missing("wong_reece")),
            ModelKind::ConeIndex(d) => soil
                .cone_index
                .map(|s| Model::ConeIndex(s, d))
                .ok_or_else(|| missing("cone_index")),
        })
    }
}

/// Marks a wheel collider (centred on the wheel, on a dynamic body) as a
/// soil wheel.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct SoilWheel {
    /// Radius \[m\], in (0, 100].
    pub radius: f32,
    /// Width \[m\], in (0, 100].
    pub width: f32,
    /// Axle direction in the body's frame; positive spin about it rolls
    /// forward.
    pub axle: Vec3,
    /// Implicit or explicit application.
    pub mode: ApplicationMode,
    /// Regularized rows.
    pub regularization: Regularization,
}

impl SoilWheel {
    /// A wheel of `radius` and `width` \[m\], axle along the body's Y,
    /// implicit, not regularized.
    pub fn new(radius: f32, width: f32) -> Self {
        Self {
            radius,
            width,
            axle: Vec3::Y,
            mode: ApplicationMode::Implicit,
            regularization: Regularization::default(),
        }
    }

    /// With the axle along `axle` (body frame).
    pub fn with_axle(mut self, axle: Vec3) -> Self {
        self.axle = axle;
        self
    }

    /// With the application mode.
    pub fn with_mode(mut self, mode: ApplicationMode) -> Self {
        self.mode = mode;
        self
    }

    /// With regularized rows.
    pub fn with_regularization(mut self, regularization: Regularization) -> Self {
        self.regularization = regularization;
        self
    }
}

/// A wheel's telemetry after the last physics step.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct SoilWheelTelemetry(pub WheelTelemetry);

/// The plugin's state: the Rapier-level plugin and the entity maps.
#[derive(Resource, Default)]
pub struct TerramechState {
    /// The Rapier-level plugin (soils, wheels, settings).
    pub plugin: Terramech,
    /// Each wheel entity's plugin wheel (None when its parameters were
    /// invalid) and the component it was built from.
    wheels: HashMap<Entity, (Option<WheelHandle>, SoilWheel)>,
    soils: HashMap<Entity, ColliderHandle>,
}

impl TerramechState {
    /// The plugin's wheel of `entity`.
    pub fn wheel(&self, entity: Entity) -> Option<WheelHandle> {
        self.wheels.get(&entity).and_then(|(h, _)| *h)
    }
}

/// The plugin's systems, in bevy_rapier3d's schedule.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum TerramechSystems {
    /// Registers soil and wheel components (after `PhysicsSet::SyncBackend`).
    Register,
    /// Before each Rapier step: contact, model, rows.
    PreStep,
    /// After each Rapier step: restores forces, writes telemetry.
    PostStep,
}

/// The Bevy plugin. Its systems run in the schedule bevy_rapier3d steps in
/// (`FixedUpdate` by default, to go with `RapierPhysicsPlugin::in_fixed_schedule`).
///
/// Stepping: bevy_rapier3d runs one Rapier step per schedule run with
/// `TimestepMode::Fixed { substeps: 1, .. }`, so the plugin cannot split a
/// step itself. [`SteppingStrategy::SingleSubstep`] (the default here) sets
/// Rapier's solver to one substep; [`SteppingStrategy::SplitSteps`]
/// `{ steps: n }` divides the fixed timestep by n (the fixed schedule then
/// runs n times as often) with one substep each; `Unchanged` leaves
/// Rapier's parameters.
pub struct TerramechPlugin {
    settings: TerramechSettings,
    schedule: InternedScheduleLabel,
}

impl Default for TerramechPlugin {
    fn default() -> Self {
        Self {
            settings: TerramechSettings {
                stepping: SteppingStrategy::SingleSubstep,
                ..TerramechSettings::default()
            },
            schedule: FixedUpdate.intern(),
        }
    }
}

impl TerramechPlugin {
    /// With plugin-wide settings.
    pub fn with_settings(mut self, settings: TerramechSettings) -> Self {
        self.settings = settings;
        self
    }

    /// With a stepping strategy.
    pub fn with_stepping(mut self, stepping: SteppingStrategy) -> Self {
        self.settings.stepping = stepping;
        self
    }

    /// In the schedule bevy_rapier3d runs in (`FixedUpdate` by default).
    pub fn in_schedule(mut self, schedule: impl ScheduleLabel) -> Self {
        self.schedule = schedule.intern();
        self
    }
}

impl Plugin for TerramechPlugin {
    fn build(&self, app: &mut App) {
        let mut state = TerramechState::default();
        state.plugin.settings = self.settings;
        app.insert_resource(state)
            .init_asset::<SoilAsset>()
            .init_asset_loader::<SoilAssetLoader>()
            .configure_sets(
                self.schedule,
                (
                    TerramechSystems::Register
                        .after(PhysicsSet::SyncBackend)
                        .before(PhysicsSet::StepSimulation),
                    TerramechSystems::PreStep
                        .after(TerramechSystems::Register)
                        .before(PhysicsSet::StepSimulation),
                    TerramechSystems::PostStep
                        .after(PhysicsSet::StepSimulation)
                        .before(PhysicsSet::Writeback),
                ),
            )
            .add_systems(
                self.schedule,
                (
                    (apply_stepping, register_soils, register_wheels)
                        .chain()
                        .in_set(TerramechSystems::Register),
                    pre_step.in_set(TerramechSystems::PreStep),
                    post_step.in_set(TerramechSystems::PostStep),
                ),
            );
    }
}

/// Applies the stepping strategy to the Rapier context once it exists.
fn apply_stepping(
    mut done: Local<bool>,
    state: Res<TerramechState>,
    mut context: WriteRapierContext,
    mut mode: ResMut<TimestepMode>,
    mut fixed: ResMut<Time<Fixed>>,
) {
    if *done {
        return;
    }
    let Ok(mut ctx) = context.single_mut() else {
        return;
    };
    let params = &mut ctx.simulation.integration_parameters;
    match state.plugin.settings.stepping {
        SteppingStrategy::SingleSubstep => {
            params.num_solver_iterations = 1;
            params.num_internal_pgs_iterations = params.num_internal_pgs_iterations.max(4);
        }
        SteppingStrategy::SplitSteps { steps } => {
            let steps = steps.max(1) as f32;
            params.num_solver_iterations = 1;
            if let TimestepMode::Fixed { dt, substeps } = *mode {
                *mode = TimestepMode::Fixed {
                    dt: dt / steps,
                    substeps,
                };
                let period = fixed.timestep().as_secs_f64() / f64::from(steps);
                fixed.set_timestep_seconds(period);
            }
        }
        SteppingStrategy::Unchanged => {}
    }
    *done = true;
}

fn register_soils(
    mut state: ResMut<TerramechState>,
    assets: Res<Assets<SoilAsset>>,
    soils: Query<(Entity, Ref<SoilCollider>, &RapierColliderHandle)>,
    mut removed: RemovedComponents<SoilCollider>,
) {
    let state = &mut *state;
    for entity in removed.read() {
        if let Some(handle) = state.soils.remove(&entity) {
            state.plugin.soils.remove(handle);
        }
    }
    for (entity, soil, handle) in &soils {
        let registered = state.soils.get(&entity) == Some(&handle.0);
        if registered && !soil.is_changed() {
            continue;
        }
        match soil.resolve(&assets) {
            None => {}
            Some(Ok(model)) => {
                state.plugin.soils.insert(handle.0, model);
                state.soils.insert(entity, handle.0);
            }
            Some(Err(message)) if !registered => {
                error!("{entity}: {message}; the collider stays rigid");
                state.soils.insert(entity, handle.0);
            }
            Some(Err(_)) => {}
        }
    }
}

fn register_wheels(
    mut commands: Commands,
    mut state: ResMut<TerramechState>,
    mut context: WriteRapierContext,
    wheels: Query<(Entity, &SoilWheel, &RapierColliderHandle)>,
    mut removed: RemovedComponents<SoilWheel>,
) {
    let Ok(mut ctx) = context.single_mut() else {
        return;
    };
    let state = &mut *state;
    for entity in removed.read() {
        if let Some((Some(handle), _)) = state.wheels.remove(&entity) {
            state
                .plugin
                .wheels
                .remove(handle, &mut ctx.joints.impulse_joints);
        }
    }
    for (entity, wheel, collider) in &wheels {
        if state.wheels.get(&entity).is_some_and(|(_, w)| w == wheel) {
            continue;
        }
        let built = WheelBuilder::new(collider.0, wheel.radius, wheel.width)
            .axle(wheel.axle)
            .mode(wheel.mode)
            .regularization(wheel.regularization)
            .build();
        match built {
            Ok(built) => {
                if let Some((Some(old), _)) = state.wheels.remove(&entity) {
                    state
                        .plugin
                        .wheels
                        .remove(old, &mut ctx.joints.impulse_joints);
                }
                let handle = state.plugin.wheels.insert(
                    built,
                    &mut ctx.colliders.colliders,
                    &mut ctx.rigidbody_set.bodies,
                );
                state.wheels.insert(entity, (Some(handle), *wheel));
                commands.entity(entity).insert((
                    ActiveHooks::FILTER_CONTACT_PAIRS,
                    SoilWheelTelemetry::default(),
                ));
            }
            Err(e) => {
                error!("{entity}: {e}; the wheel contacts rigidly");
                state.wheels.insert(entity, (None, *wheel));
            }
        }
    }
}

/// The integration parameters of the coming Rapier step.
fn step_parameters(
    params: &IntegrationParameters,
    mode: &TimestepMode,
    time: &Time,
) -> IntegrationParameters {
    let mut params = *params;
    params.dt = match *mode {
        TimestepMode::Fixed { dt, substeps } | TimestepMode::Interpolated { dt, substeps, .. } => {
            dt / substeps.max(1) as f32
        }
        TimestepMode::Variable {
            max_dt,
            time_scale,
            substeps,
        } => (time.delta_secs() * time_scale).min(max_dt) / substeps.max(1) as f32,
    };
    params
}

fn pre_step(
    mut state: ResMut<TerramechState>,
    mut context: WriteRapierContext,
    mode: Res<TimestepMode>,
    time: Res<Time>,
) {
    let Ok(mut ctx) = context.single_mut() else {
        return;
    };
    let ctx = &mut ctx;
    let params = step_parameters(&ctx.simulation.integration_parameters, &mode, &time);
    state.plugin.pre_step(
        &params,
        &mut ctx.rigidbody_set.bodies,
        &ctx.colliders.colliders,
        &ctx.simulation.narrow_phase,
        &mut ctx.joints.impulse_joints,
    );
}

fn post_step(
    mut state: ResMut<TerramechState>,
    mut context: WriteRapierContext,
    mode: Res<TimestepMode>,
    time: Res<Time>,
    mut telemetry: Query<(Entity, &mut SoilWheelTelemetry)>,
) {
    let Ok(mut ctx) = context.single_mut() else {
        return;
    };
    let ctx = &mut ctx;
    let params = step_parameters(&ctx.simulation.integration_parameters, &mode, &time);
    let state = &mut *state;
    state.plugin.post_step(
        &params,
        &mut ctx.rigidbody_set.bodies,
        &ctx.joints.impulse_joints,
    );
    for (entity, mut t) in &mut telemetry {
        if let Some(wheel) = state
            .wheels
            .get(&entity)
            .and_then(|(h, _)| state.plugin.wheels.get((*h)?))
        {
            t.0 = *wheel.telemetry();
        }
    }
}
