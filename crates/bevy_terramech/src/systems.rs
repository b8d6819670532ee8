//! The plugin's systems: registration, the step, the telemetry.

use bevy::ecs::system::{SystemParam, SystemParamItem};
use bevy::prelude::*;
use bevy_rapier3d::plugin::context::{
    RapierContextColliders, RapierContextJoints, RapierRigidBodySet, SimulationToRenderTime,
};
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::prelude::IntegrationParameters;
use rapier_terramech::WheelBuilder;

use crate::asset::SoilAsset;
use crate::components::{
    SoilCollider, SoilVehicle, SoilVehicleControls, SoilVehicleTelemetry, SoilWheel,
    SoilWheelTelemetry,
};
use crate::hooks::{BevyTerramechHooks, RapierHooks};
use crate::plugin::{RegisteredWheel, TerramechSetup, TerramechSetupError, TerramechState};

/// Stops the app when it has several Rapier contexts, where the plugin's
/// systems would otherwise find no single context and do nothing.
pub(crate) fn refuse_several_contexts(
    contexts: Query<(), With<RapierContextSimulation>>,
    mut setup: ResMut<TerramechSetup>,
    mut exit: MessageWriter<AppExit>,
) {
    let count = contexts.iter().count();
    if count > 1 {
        let e = TerramechSetupError::SeveralContexts(count);
        error!("{e}");
        setup.0 = Err(e);
        exit.write(AppExit::from_code(2));
    }
}

pub(crate) fn register_soils(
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
                // A soil edited in play keeps the ruts it has.
                match soil.record {
                    Some(settings) if state.plugin.soils.record(handle.0).is_none() => {
                        if let Err(e) = state.plugin.soils.keep_record(handle.0, settings) {
                            error!("{entity}: {e}; the soil keeps no record");
                        }
                    }
                    None => {
                        state.plugin.soils.remove_record(handle.0);
                    }
                    Some(_) => {}
                }
            }
            Some(Err(message)) if !registered => {
                error!("{entity}: {message}; the collider stays rigid");
                state.soils.insert(entity, handle.0);
            }
            Some(Err(_)) => {}
        }
    }
}

pub(crate) fn register_wheels(
    mut commands: Commands,
    mut state: ResMut<TerramechState>,
    mut context: WriteRapierContext,
    wheels: Query<(
        Entity,
        &SoilWheel,
        &RapierColliderHandle,
        Option<&ActiveHooks>,
    )>,
    mut removed: RemovedComponents<SoilWheel>,
) {
    let Ok(mut ctx) = context.single_mut() else {
        return;
    };
    let state = &mut *state;
    for entity in removed.read() {
        let Some(registered) = state.wheels.remove(&entity) else {
            continue;
        };
        if let Some(handle) = registered.handle {
            state.plugin.wheels.remove(
                handle,
                &ctx.colliders.colliders,
                &mut ctx.rigidbody_set.bodies,
                &mut ctx.joints.impulse_joints,
            );
            // The entity may be gone with its wheel: nothing to put back.
            match registered.user_hooks {
                Some(hooks) => commands.entity(entity).try_insert(hooks),
                None => commands.entity(entity).try_remove::<ActiveHooks>(),
            };
        }
    }
    for (entity, wheel, collider, hooks) in &wheels {
        let previous = state.wheels.get(&entity);
        if previous.is_some_and(|r| r.wheel == *wheel) {
            continue;
        }
        // What the user set, not what the plugin added when it registered
        // an earlier version of the component.
        let user_hooks = match previous {
            Some(r) if r.handle.is_some() => r.user_hooks,
            _ => hooks.copied(),
        };
        let built = wheel
            .builder(collider.0, &ctx.colliders.colliders)
            .and_then(WheelBuilder::build);
        match built {
            Ok(built) => {
                if let Some(old) = state.wheels.remove(&entity).and_then(|r| r.handle) {
                    state.plugin.wheels.remove(
                        old,
                        &ctx.colliders.colliders,
                        &mut ctx.rigidbody_set.bodies,
                        &mut ctx.joints.impulse_joints,
                    );
                }
                let handle = state.plugin.wheels.insert(
                    built,
                    &mut ctx.colliders.colliders,
                    &mut ctx.rigidbody_set.bodies,
                );
                state.wheels.insert(
                    entity,
                    RegisteredWheel {
                        handle: Some(handle),
                        wheel: *wheel,
                        user_hooks,
                    },
                );
                // Added to the user's flags (bevy_rapier3d copies the
                // component to the collider), so a wheel that also asked
                // for MODIFY_SOLVER_CONTACTS keeps it.
                let flags =
                    user_hooks.unwrap_or(ActiveHooks::empty()) | ActiveHooks::FILTER_CONTACT_PAIRS;
                commands
                    .entity(entity)
                    .insert((flags, SoilWheelTelemetry::default()));
            }
            Err(e) => {
                error!("{entity}: {e}; the wheel contacts rigidly");
                state.wheels.insert(
                    entity,
                    RegisteredWheel {
                        handle: None,
                        wheel: *wheel,
                        user_hooks,
                    },
                );
            }
        }
    }
}

pub(crate) fn register_vehicles(
    mut commands: Commands,
    mut state: ResMut<TerramechState>,
    vehicles: Query<(Entity, Ref<SoilVehicle>, &RapierRigidBodyHandle)>,
    mut removed: RemovedComponents<SoilVehicle>,
) {
    let state = &mut *state;
    for entity in removed.read() {
        if let Some((_, Some(handle))) = state.vehicles.remove(&entity) {
            state.plugin.vehicles.remove(handle);
        }
    }
    for (entity, vehicle, body) in &vehicles {
        let registered = state.vehicles.get(&entity).map(|v| v.0) == Some(body.0);
        if registered && !vehicle.is_changed() {
            continue;
        }
        if let Some((_, Some(old))) = state.vehicles.remove(&entity) {
            state.plugin.vehicles.remove(old);
        }
        let built: Result<Vec<_>, _> = vehicle.wheels.iter().map(|w| w.build()).collect();
        let handle = match built {
            Ok(wheels) => {
                let vehicle = rapier_terramech::SoilVehicle::new(body.0, wheels);
                commands
                    .entity(entity)
                    .insert(SoilVehicleTelemetry::default());
                Some(state.plugin.vehicles.insert(vehicle))
            }
            Err(e) => {
                error!("{entity}: {e}; the vehicle has no wheels");
                None
            }
        };
        state.vehicles.insert(entity, (body.0, handle));
    }
}

/// Copies each vehicle's controls into its wheels for the coming step.
pub(crate) fn apply_vehicle_controls(
    mut state: ResMut<TerramechState>,
    controls: Query<(Entity, &SoilVehicleControls)>,
) {
    let state = &mut *state;
    for (entity, controls) in &controls {
        let Some(vehicle) = state
            .vehicles
            .get(&entity)
            .and_then(|v| v.1)
            .and_then(|h| state.plugin.vehicles.get_mut(h))
        else {
            continue;
        };
        for (k, wheel) in vehicle.wheels.iter_mut().enumerate() {
            let c = controls.0.get(k).copied().unwrap_or_default();
            wheel.engine_torque = c.engine_torque;
            wheel.brake = c.brake;
            wheel.steering = c.steering;
        }
    }
}

/// The Rapier steps bevy_rapier3d takes in one run of its step for `mode`:
/// `substeps` steps of `step_dt` per pass (one pass, or as many as the
/// interpolated mode's clock needs), and the `dt` it leaves in the
/// context's integration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RapierSteps {
    dt: f32,
    step_dt: f32,
    substeps: u32,
}

impl RapierSteps {
    /// As bevy_rapier3d 0.36's `RapierContextSimulation::step_simulation`
    /// computes them, `delta` \[s\] being the schedule's clock's.
    fn of(mode: TimestepMode, delta: f32) -> Self {
        match mode {
            TimestepMode::Fixed { dt, substeps } => Self {
                dt,
                step_dt: dt / substeps as f32,
                substeps: substeps as u32,
            },
            TimestepMode::Variable {
                max_dt,
                time_scale,
                substeps,
            } => {
                let dt = (delta * time_scale).min(max_dt);
                Self {
                    dt,
                    step_dt: dt / substeps as f32,
                    substeps: substeps as u32,
                }
            }
            TimestepMode::Interpolated {
                dt,
                time_scale,
                substeps,
            } => Self {
                dt,
                step_dt: dt / substeps as f32 * time_scale,
                substeps: substeps as u32,
            },
        }
    }
}

/// One context's parts, as bevy_rapier3d's step takes them.
struct ContextStep<'a, 'w, 's> {
    simulation: &'a mut RapierContextSimulation,
    colliders: &'a mut RapierContextColliders,
    joints: &'a mut RapierContextJoints,
    bodies: &'a mut RapierRigidBodySet,
    sim_to_render_time: &'a mut SimulationToRenderTime,
    gravity: Vec3,
    time: &'a Time,
    collision_events: &'a mut MessageWriter<'w, CollisionEvent>,
    contact_force_events: &'a mut MessageWriter<'s, ContactForceEvent>,
}

impl ContextStep<'_, '_, '_> {
    /// One Rapier step of bevy_rapier3d's at `params`, as the strategy's
    /// split steps with the plugin's stages around each.
    fn rapier_step(
        &mut self,
        state: &mut TerramechState,
        params: &IntegrationParameters,
        user_hooks: &dyn bevy_rapier3d::rapier::prelude::PhysicsHooks,
    ) {
        for split in state.plugin.split_steps(params) {
            state.plugin.pre_split_step(
                &split,
                self.gravity,
                &mut self.bodies.bodies,
                &self.colliders.colliders,
                &self.simulation.broad_phase,
                &self.simulation.narrow_phase,
                &mut self.joints.impulse_joints,
            );
            self.simulation.integration_parameters = split.params;
            let hooks = state.plugin.hooks(user_hooks);
            self.simulation.step_simulation(
                self.colliders,
                self.joints,
                self.bodies,
                self.gravity,
                TimestepMode::Fixed {
                    dt: split.params.dt,
                    substeps: 1,
                },
                Some((self.collision_events, self.contact_force_events)),
                &hooks,
                self.time,
                self.sim_to_render_time,
                None,
            );
            self.simulation
                .send_bevy_events(self.collision_events, self.contact_force_events);
            state.plugin.post_step(
                &split.params,
                &mut self.bodies.bodies,
                &self.joints.impulse_joints,
            );
        }
    }
}

/// bevy_rapier3d's step (its `systems::step_simulation`, which the plugin
/// removes), one Rapier step at a time with the plugin's stages around
/// each: the same steps, events and interpolation for every `TimestepMode`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_simulation<U>(
    mut contexts: Query<(
        &mut RapierContextSimulation,
        &mut RapierContextColliders,
        &mut RapierContextJoints,
        &mut RapierRigidBodySet,
        &RapierConfiguration,
        &mut SimulationToRenderTime,
    )>,
    mut state: ResMut<TerramechState>,
    mode: Res<TimestepMode>,
    hooks: BevyTerramechHooks<U>,
    time: Res<Time>,
    mut collision_events: MessageWriter<CollisionEvent>,
    mut contact_force_events: MessageWriter<ContactForceEvent>,
    mut interpolation: Query<(&RapierRigidBodyHandle, &mut TransformInterpolation)>,
) where
    U: SystemParam + 'static,
    for<'w, 's> SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    let user_hooks = RapierHooks(&hooks);
    for (mut simulation, mut colliders, mut joints, mut bodies, config, mut sim_to_render_time) in
        &mut contexts
    {
        if !config.physics_pipeline_active {
            bodies.propagate_modified_body_positions_to_colliders(&mut colliders);
            simulation.send_bevy_events(&mut collision_events, &mut contact_force_events);
            continue;
        }
        let user_params = simulation.integration_parameters;
        let steps = RapierSteps::of(*mode, time.delta_secs());
        let params = IntegrationParameters {
            dt: steps.step_dt,
            ..user_params
        };
        let mut context = ContextStep {
            simulation: &mut simulation,
            colliders: &mut colliders,
            joints: &mut joints,
            bodies: &mut bodies,
            sim_to_render_time: &mut sim_to_render_time,
            gravity: config.gravity,
            time: &time,
            collision_events: &mut collision_events,
            contact_force_events: &mut contact_force_events,
        };
        if let TimestepMode::Interpolated { dt, .. } = *mode {
            context.sim_to_render_time.diff += time.delta_secs();
            while context.sim_to_render_time.diff > 0.0 {
                // The last pass's start pose is where the rendering
                // interpolates from, as in bevy_rapier3d.
                if context.sim_to_render_time.diff - dt <= 0.0 {
                    for (handle, mut interpolation) in &mut interpolation {
                        if let Some(body) = context.bodies.bodies.get(handle.0) {
                            interpolation.start = Some(*body.position());
                            interpolation.end = None;
                        }
                    }
                }
                for _ in 0..steps.substeps {
                    context.rapier_step(&mut state, &params, &user_hooks);
                }
                context.sim_to_render_time.diff -= dt;
            }
        } else {
            for _ in 0..steps.substeps {
                context.rapier_step(&mut state, &params, &user_hooks);
            }
        }
        // What bevy_rapier3d's step leaves there: the user's parameters at
        // its dt.
        simulation.integration_parameters = IntegrationParameters {
            dt: steps.dt,
            ..user_params
        };
    }
}

/// Each wheel's and vehicle's telemetry after the run's last Rapier step.
pub(crate) fn write_telemetry(
    state: Res<TerramechState>,
    mut telemetry: Query<(Entity, &mut SoilWheelTelemetry)>,
    mut vehicles: Query<(Entity, &mut SoilVehicleTelemetry)>,
) {
    for (entity, mut t) in &mut vehicles {
        if let Some(vehicle) = state
            .vehicle(entity)
            .and_then(|h| state.plugin.vehicles.get(h))
        {
            t.0.clear();
            t.0.extend(vehicle.wheels.iter().map(|w| *w.telemetry()));
        }
    }
    for (entity, mut t) in &mut telemetry {
        if let Some(wheel) = state
            .wheels
            .get(&entity)
            .and_then(|r| state.plugin.wheels.get(r.handle?))
        {
            t.0 = *wheel.telemetry();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rapier_steps_are_bevy_rapiers() {
        let fixed = TimestepMode::Fixed {
            dt: 0.02,
            substeps: 4,
        };
        let steps = RapierSteps::of(fixed, 1.0);
        assert_eq!((steps.dt, steps.substeps), (0.02, 4));
        assert_eq!(steps.step_dt, 0.02 / 4.0);
        let variable = TimestepMode::Variable {
            max_dt: 0.02,
            time_scale: 0.5,
            substeps: 2,
        };
        // min(0.05 s x 0.5, 0.02 s), in 2.
        let steps = RapierSteps::of(variable, 0.05);
        assert_eq!((steps.dt, steps.step_dt, steps.substeps), (0.02, 0.01, 2));
        let interpolated = TimestepMode::Interpolated {
            dt: 0.02,
            time_scale: 0.5,
            substeps: 1,
        };
        let steps = RapierSteps::of(interpolated, 0.05);
        assert_eq!((steps.dt, steps.step_dt, steps.substeps), (0.02, 0.01, 1));
    }
}
