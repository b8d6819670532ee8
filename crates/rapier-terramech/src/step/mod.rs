//! The per-step work, as stages that run in this order for every wheel
//! before each Rapier step:
//!
//! 1. [`query`]: the contact query, the wheel's deepest soil, its sinkage
//!    and contact frame at the current poses;
//! 2. [`state`]: the wheel's velocities against the soil;
//! 3. [`evaluate`]: slip and the soil model's reaction;
//! 4. [`rows`]: the bounded rows (implicit) or forces (explicit), from plain
//!    numbers;
//! 5. [`joints`]: the rows written into the wheel's joints ([`forces`] adds
//!    the offsets and explicit forces);
//! 6. [`report`]: the telemetry, completed after the step with what the
//!    solver applied.
//!
//! What a wheel carries from one step to the next is its own
//! `StepMemory`, which only the stages write: the telemetry is a report,
//! never read back.

mod evaluate;
mod explicit;
mod forces;
mod joints;
mod query;
mod raycast;
mod report;
mod rows;
mod rut;
mod state;

use web_time::Instant;

use rapier3d::prelude::*;

pub(crate) use joints::WheelJoints;
pub(crate) use raycast::{HeldRows, TractionSlope};
pub(crate) use rows::Row;
use rows::YieldMemory;

use crate::TerramechError;
use crate::hooks::TerramechHooks;
use crate::settings::{StepTimings, SteppingStrategy, TerramechSettings};
use crate::soil::SoilSet;
use crate::telemetry::{ReactionComponent, WheelTelemetry};
use crate::vehicle::SoilVehicleSet;
use crate::wheel::{ApplicationMode, Wheel, WheelSet};
pub(crate) use explicit::ExplicitWheel;
use forces::{ForcePair, SavedForces};

/// The plugin: soils, wheels and the per-step work.
#[derive(Debug, Clone, Default)]
pub struct Terramech {
    /// The soil colliders.
    pub soils: SoilSet,
    /// The wheels.
    pub wheels: WheelSet,
    /// The ray-cast vehicles.
    pub vehicles: SoilVehicleSet,
    settings: TerramechSettings,
    anchor: Option<RigidBodyHandle>,
    saved: Vec<SavedForces>,
    pushes: Vec<raycast::Push>,
    touches: Vec<Option<raycast::Touch>>,
    /// The ray-cast wheels' contact tables, one per soil and wheel size.
    tables: Vec<terramech::ContactTable>,
    /// The step's presses on the soils' records, applied after every
    /// wheel has read them.
    presses: Vec<(ColliderHandle, crate::record::Press)>,
    timings: StepTimings,
}

/// What the pre-step's stages share for one Rapier step.
struct StepContext<'a> {
    soils: &'a SoilSet,
    settings: TerramechSettings,
    substep_dt: f32,
    /// The Rapier step \[s\].
    dt: f32,
    /// The magnitude of the world's gravity \[m/s^2\].
    gravity: f32,
    /// The world's gravity \[m/s^2\].
    gravity_ws: Vector,
}

impl Terramech {
    /// An empty plugin with default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty plugin with `settings`, or the first setting out of range.
    pub fn with_settings(settings: TerramechSettings) -> Result<Self, TerramechError> {
        Ok(Self {
            settings: settings.validate()?,
            ..Self::default()
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> TerramechSettings {
        self.settings
    }

    /// Replaces the settings from the next step on; an invalid setting is
    /// rejected and the old settings stay.
    pub fn set_settings(&mut self, settings: TerramechSettings) -> Result<(), TerramechError> {
        self.settings = settings.validate()?;
        Ok(())
    }

    /// The fixed body the plugin creates to anchor the joints of wheels on
    /// soil colliders that have no body, once one is needed.
    pub fn anchor_body(&self) -> Option<RigidBodyHandle> {
        self.anchor
    }

    /// Where the last [`Terramech::step`] spent its time.
    pub fn timings(&self) -> StepTimings {
        self.timings
    }

    /// Whether the collider pair (`a`, `b`) is a wheel on soil, whose rigid
    /// response the plugin's hooks remove: for engines that wrap hooks
    /// their own way.
    pub fn is_wheel_soil_pair(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        crate::hooks::is_wheel_soil_pair(&self.soils, &self.wheels, a, b)
    }

    /// Hooks to pass to Rapier's `PhysicsPipeline::step` when stepping
    /// yourself with [`Terramech::pre_step`] and [`Terramech::post_step`].
    pub fn hooks<'a, H: PhysicsHooks + ?Sized>(&'a self, user: &'a H) -> TerramechHooks<'a, H> {
        TerramechHooks::new(&self.soils, &self.wheels, user)
    }

    /// Steps `world` by its `integration_parameters.dt` with the configured
    /// [`SteppingStrategy`](crate::SteppingStrategy), `hooks` (yours, or
    /// `&()`) wrapped in the plugin's: the call that replaces
    /// `world.step_with_events(hooks, events)`.
    pub fn step_world(
        &mut self,
        world: &mut PhysicsWorld,
        hooks: &dyn PhysicsHooks,
        events: &dyn EventHandler,
    ) {
        self.step(
            &mut world.physics_pipeline,
            world.gravity,
            &world.integration_parameters,
            &mut world.islands,
            &mut world.broad_phase,
            &mut world.narrow_phase,
            &mut world.bodies,
            &mut world.colliders,
            &mut world.impulse_joints,
            &mut world.multibody_joints,
            &mut world.ccd_solver,
            hooks,
            events,
        );
    }

    /// Steps the world by `integration_parameters.dt` with the configured
    /// [`SteppingStrategy`](crate::SteppingStrategy); the arguments are those
    /// of Rapier's `PhysicsPipeline::step`, with the user's hooks wrapped.
    /// For a world in Rapier's `PhysicsWorld`, [`Terramech::step_world`]
    /// is the short form.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        pipeline: &mut PhysicsPipeline,
        gravity: Vector,
        integration_parameters: &IntegrationParameters,
        islands: &mut IslandManager,
        broad_phase: &mut BroadPhaseBvh,
        narrow_phase: &mut NarrowPhase,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
        ccd_solver: &mut CCDSolver,
        hooks: &dyn PhysicsHooks,
        events: &dyn EventHandler,
    ) {
        let mut timings = StepTimings::default();
        for split in self.split_steps(integration_parameters) {
            let start = Instant::now();
            self.pre_split_step(
                &split,
                gravity,
                bodies,
                colliders,
                broad_phase,
                narrow_phase,
                impulse_joints,
            );
            let pre_step_end = Instant::now();
            let wrapped = TerramechHooks::new(&self.soils, &self.wheels, hooks);
            pipeline.step(
                gravity,
                &split.params,
                islands,
                broad_phase,
                narrow_phase,
                bodies,
                colliders,
                impulse_joints,
                multibody_joints,
                ccd_solver,
                &wrapped,
                events,
            );
            let rapier_end = Instant::now();
            self.post_step(&split.params, bodies, impulse_joints);
            timings.pre_step += pre_step_end - start;
            timings.rapier += rapier_end - pre_step_end;
            timings.post_step += rapier_end.elapsed();
        }
        self.timings = timings;
    }

    /// Before one Rapier step with `params` under `gravity` \[m/s^2\] (the
    /// world's, as passed to Rapier): runs the stages for every awake wheel
    /// and writes the rows (implicit) or the forces (explicit). Pair it with
    /// [`Terramech::post_step`] after the step.
    ///
    /// This manual path is one Rapier step as the caller takes it: it
    /// neither splits the step nor changes `params`, so the settings'
    /// [`SteppingStrategy`](crate::SteppingStrategy) does not apply here
    /// ([`Terramech::step`] and [`Terramech::step_world`] are the paths
    /// that follow it). An engine that calls Rapier's pipeline itself
    /// follows the strategy with [`Terramech::split_steps`] and
    /// [`Terramech::pre_split_step`], as the Bevy plugin does.
    #[allow(clippy::too_many_arguments)]
    pub fn pre_step(
        &mut self,
        params: &IntegrationParameters,
        gravity: Vector,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        broad_phase: &BroadPhaseBvh,
        narrow_phase: &NarrowPhase,
        impulse_joints: &mut ImpulseJointSet,
    ) {
        let split = SplitStep {
            params: *params,
            explicit: Explicit::Evaluate,
        };
        self.pre_split_step(
            &split,
            gravity,
            bodies,
            colliders,
            broad_phase,
            narrow_phase,
            impulse_joints,
        );
    }

    /// The Rapier steps that make up one step of the caller's `params` under
    /// the settings' [`SteppingStrategy`](crate::SteppingStrategy), in
    /// order: take each with [`Terramech::pre_split_step`] before it, Rapier's
    /// pipeline at its [`SplitStep::params`], and [`Terramech::post_step`]
    /// after it.
    ///
    /// The strategy is for the body wheels' rows; a world without body
    /// wheels (ray-cast vehicles only, or none) takes one Rapier step at the
    /// caller's `params`, so that ray-cast vehicles cost what ray-cast cars
    /// cost.
    pub fn split_steps(
        &self,
        params: &IntegrationParameters,
    ) -> impl Iterator<Item = SplitStep> + use<> {
        let stepping = if self.wheels.is_empty() {
            SteppingStrategy::Unchanged
        } else {
            self.settings.stepping
        };
        let params = stepping.rapier_parameters(params);
        (0..stepping.steps_per_call()).map(move |split| SplitStep {
            params,
            // Explicit wheels evaluate once per caller's step, at its dt.
            explicit: if split == 0 {
                Explicit::Evaluate
            } else {
                Explicit::Hold
            },
        })
    }

    /// Before the Rapier step `split` of [`Terramech::split_steps`], under
    /// `gravity` \[m/s^2\] (the world's, as passed to Rapier): runs the stages
    /// for every awake wheel and writes the rows (implicit) or the forces
    /// (explicit, evaluated in a caller's step's first split and held in the
    /// others), and steps the ray-cast vehicles' wheels, finding their
    /// ground through `broad_phase`.
    #[allow(clippy::too_many_arguments)]
    pub fn pre_split_step(
        &mut self,
        split: &SplitStep,
        gravity: Vector,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        broad_phase: &BroadPhaseBvh,
        narrow_phase: &NarrowPhase,
        impulse_joints: &mut ImpulseJointSet,
    ) {
        let (params, explicit) = (&split.params, split.explicit);
        self.saved.clear();
        // A step of no time (a Bevy app's first frame) moves nothing, and
        // the rows' impulses would divide by zero.
        let Some(substep_dt) = substep_dt(params) else {
            return;
        };
        let Self {
            soils,
            wheels,
            vehicles,
            anchor,
            saved,
            pushes,
            touches,
            tables,
            presses,
            settings,
            ..
        } = self;
        presses.clear();
        let context = StepContext {
            soils,
            settings: *settings,
            substep_dt,
            dt: params.dt,
            gravity: gravity.length(),
            gravity_ws: gravity,
        };
        for wheel in wheels.iter_mut() {
            // A sleeping wheel is not integrated: its rows, forces and
            // telemetry stay as they were when it fell asleep.
            let sleeping = colliders
                .get(wheel.collider)
                .and_then(|c| c.parent())
                .and_then(|h| bodies.get(h))
                .is_some_and(|b| b.is_sleeping());
            let held = match (explicit, wheel.mode, &wheel.explicit) {
                (Explicit::Hold, ApplicationMode::Explicit { .. }, Some(held)) => Some(*held),
                _ => None,
            };
            if let Some(held) = held {
                held.apply(saved, bodies);
            } else if !sleeping {
                let world = WheelWorld {
                    bodies: &mut *bodies,
                    colliders,
                    narrow_phase,
                    impulse_joints: &mut *impulse_joints,
                    anchor: &mut *anchor,
                    saved: &mut *saved,
                    presses: &mut *presses,
                };
                pre_step_wheel(wheel, &context, world);
            }
        }
        for (_, vehicle) in vehicles.vehicles.iter_mut() {
            // A driven wheel wakes its chassis, as Rapier's ray-cast
            // controller does: a parked car the user drives off must move.
            let driven = vehicle.wheels.iter().any(|w| w.engine_torque != 0.0);
            if driven
                && bodies.get(vehicle.chassis).is_some_and(|b| b.is_sleeping())
                && let Some(body) = bodies.get_mut(vehicle.chassis)
            {
                body.wake_up(true);
            }
            let filter = QueryFilter::default()
                .exclude_sensors()
                .exclude_rigid_body(vehicle.chassis);
            let queries = broad_phase.as_query_pipeline(
                narrow_phase.query_dispatcher(),
                bodies,
                colliders,
                filter,
            );
            raycast::pre_step(
                vehicle, &context, &queries, tables, touches, pushes, presses,
            );
        }
        raycast::apply(pushes, saved, bodies);
        soils.press(presses);
    }

    /// After the Rapier step: restores the bodies' user forces and reads the
    /// forces the solver applied into each wheel's telemetry.
    pub fn post_step(
        &mut self,
        params: &IntegrationParameters,
        bodies: &mut RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) {
        forces::restore(&mut self.saved, bodies);
        let Some(substep_dt) = substep_dt(params) else {
            return;
        };
        for wheel in self.wheels.iter_mut() {
            if !wheel.memory.in_contact {
                continue;
            }
            match (wheel.mode, wheel.joints) {
                (ApplicationMode::Implicit, Some(joints)) => {
                    let along_axes =
                        joints::applied(joints, &wheel.rows, impulse_joints, substep_dt);
                    let k = ReactionComponent::Normal as usize;
                    let normal = joints::LAYOUT[k].sign * along_axes[k];
                    wheel.memory.normal = normal;
                    wheel.memory.normal_at_bound =
                        normal > 0.0 && wheel.rows[k].at_bound(along_axes[k]);
                    report::record_applied(&mut wheel.telemetry, &wheel.rows, along_axes);
                }
                _ => {
                    let forces = wheel.explicit.map(|e| e.forces).unwrap_or_default();
                    report::record_explicit(&mut wheel.telemetry, &forces);
                }
            }
        }
    }
}

/// What a wheel's stages carry to its next step. Only the stages write it;
/// the telemetry reports the step and is never read back.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct StepMemory {
    /// Whether the wheel touched soil in its last pre-step.
    pub in_contact: bool,
    /// The normal force the soil applied \[N\].
    pub normal: f32,
    /// The normal force of the soil's law at the step's start \[N\].
    pub law_normal: f32,
    /// Whether that force sat at its row's bound.
    pub normal_at_bound: bool,
    /// The sinkage at the step's start below the collider's own surface
    /// \[m\].
    pub sinkage: f32,
    /// What the soil under the wheel has yielded to, its sinkage below the
    /// collider's own surface.
    pub yield_memory: YieldMemory,
    /// The direction it last travelled along its heading, +-1
    /// ([`rut::travel_sign`]).
    pub travel: f32,
    /// The rut depth it stood on \[m\] (its soil's surface below the
    /// collider's own), while it touched the soil.
    pub floor: f32,
}

/// One Rapier step of a caller's step under the stepping strategy, from
/// [`Terramech::split_steps`].
#[derive(Debug, Clone, Copy)]
pub struct SplitStep {
    /// The Rapier step's parameters: the caller's, with the strategy's dt
    /// and solver iterations.
    pub params: IntegrationParameters,
    explicit: Explicit,
}

/// What an explicit wheel does in a pre-step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Explicit {
    /// Evaluates its forces from the current state.
    Evaluate,
    /// Applies the forces evaluated at the start of the call of `step`.
    Hold,
}

/// The solver substep of a Rapier step with `params` \[s\], through which
/// motor impulses and force bounds convert; None unless it is > 0.
fn substep_dt(params: &IntegrationParameters) -> Option<f32> {
    let dt = params.dt / params.num_solver_iterations.max(1) as f32;
    (dt > 0.0).then_some(dt)
}

/// The parts of the world one wheel's pre-step touches.
struct WheelWorld<'a> {
    bodies: &'a mut RigidBodySet,
    colliders: &'a ColliderSet,
    narrow_phase: &'a NarrowPhase,
    impulse_joints: &'a mut ImpulseJointSet,
    anchor: &'a mut Option<RigidBodyHandle>,
    saved: &'a mut Vec<SavedForces>,
    presses: &'a mut Vec<(ColliderHandle, crate::record::Press)>,
}

/// A wheel off the soil this step: its joints off, what it carries on.
fn leave_soil(
    wheel: &mut Wheel,
    impulse_joints: &mut ImpulseJointSet,
    memory: StepMemory,
    telemetry: WheelTelemetry,
) {
    joints::disable(wheel, impulse_joints);
    wheel.memory = memory;
    wheel.telemetry = telemetry;
}

/// The stages for one awake wheel.
fn pre_step_wheel(wheel: &mut Wheel, context: &StepContext<'_>, world: WheelWorld<'_>) {
    let WheelWorld {
        bodies,
        colliders,
        narrow_phase,
        impulse_joints,
        anchor,
        saved,
        presses,
    } = world;
    let memory = wheel.memory;
    // Out of contact, the soil keeps what it yielded to.
    let lost = StepMemory {
        yield_memory: memory.yield_memory,
        travel: memory.travel,
        ..StepMemory::default()
    };
    wheel.explicit = None;
    let contact = query::query(wheel, bodies, colliders, narrow_phase, context.soils);
    let found = contact.and_then(|c| Some((c, state::read(&c, bodies)?)));
    let Some((contact, kinematics)) = found else {
        leave_soil(wheel, impulse_joints, lost, WheelTelemetry::default());
        return;
    };
    let settings = &context.settings;
    let travel = rut::travel_sign(
        kinematics.u_forward,
        settings.slip_speed_floor,
        memory.travel,
    );
    let shape = query::WheelShape::of(wheel);
    let rut = rut::read(
        context.soils,
        colliders,
        bodies,
        &contact.frame,
        travel,
        shape,
        memory
            .in_contact
            .then_some((memory.floor, kinematics.u_forward * context.dt)),
    );
    let rut_depth = rut.map_or(0.0, |r| r.depth);
    // The soil's surface is the rut's floor: sinkage and what the soil
    // yielded to are the law's from there, remembered from the collider's
    // surface, so that a rut deepening under a wheel does not move what it
    // remembers.
    let sinkage = contact.frame.sinkage - rut_depth;
    if sinkage <= 0.0 {
        let memory = StepMemory { travel, ..lost };
        leave_soil(wheel, impulse_joints, memory, WheelTelemetry::default());
        return;
    }
    // The normal rows' bounds follow what carried the wheel and how fast
    // it sank in the step before.
    let previous = rows::PreviousStep {
        normal: memory.normal,
        law_normal: memory.law_normal,
        normal_at_bound: memory.normal_at_bound,
        sinkage: (memory.sinkage - rut_depth).max(0.0),
        dt: context.dt,
        gravity: context.gravity,
        memory: memory.yield_memory.shifted(-rut_depth),
    };
    let terrain_body = match contact.soil_body {
        Some(body) => body,
        None => *anchor.get_or_insert_with(|| bodies.insert(RigidBodyBuilder::fixed())),
    };
    let inputs = evaluate::Inputs {
        model: &contact.model,
        geometry: &wheel.geometry,
        mode: wheel.mode,
        regularization: wheel.regularization,
        sinkage,
        rut_depth,
        kinematics,
        slip_speed_floor: settings.slip_speed_floor,
        substep_dt: context.substep_dt,
        gravity: context.gravity,
    };
    let Some(evaluation) = evaluate::evaluate(&inputs, None) else {
        let telemetry = WheelTelemetry {
            clamped: true,
            ..WheelTelemetry::default()
        };
        leave_soil(wheel, impulse_joints, lost, telemetry);
        return;
    };
    let rows = rows::rows(
        &evaluation,
        &kinematics,
        wheel.regularization,
        settings,
        context.substep_dt,
        &previous,
    );
    wheel.memory = StepMemory {
        in_contact: true,
        // What the explicit form applies; an implicit wheel's is read from
        // its joints after the step.
        normal: evaluation.soil.desired.normal.max(0.0) as f32,
        law_normal: evaluation.soil.desired.normal.max(0.0) as f32,
        normal_at_bound: false,
        sinkage: contact.frame.sinkage,
        yield_memory: rows.memory.shifted(rut_depth),
        travel,
        floor: rut_depth,
    };
    wheel.rows = rows.rows;
    let law = rut.zip(
        contact
            .model
            .unloading_law(&wheel.geometry, evaluation.slip.ratio),
    );
    if let Some((rut, law)) = law {
        let travelled = kinematics.u_forward * context.dt;
        let press = rut.press(&law, contact.frame.sinkage, travelled, shape.half_width);
        presses.push((contact.frame.soil, press));
    }
    let pair = ForcePair {
        wheel_body: contact.body,
        terrain_body,
    };
    match wheel.mode {
        ApplicationMode::Implicit => {
            let joints = joints::ensure(wheel, contact.body, terrain_body, impulse_joints);
            joints::write(&contact, &rows.rows, joints, bodies, impulse_joints);
            let (centre_force, torque, rim_force) = joints::offsets(&contact, &rows.rows);
            forces::apply(saved, bodies, pair, centre_force, contact.centre_ws, torque);
            let rim = contact.frame.point_ws;
            forces::apply(saved, bodies, pair, rim_force, rim, Vector::ZERO);
        }
        ApplicationMode::Explicit { damping_ratio } => {
            joints::disable(wheel, impulse_joints);
            let forces = explicit::ExplicitForces::new(
                &evaluation,
                &kinematics,
                damping_ratio,
                settings.slip_speed_floor,
            );
            wheel.memory.normal = forces.normal;
            wheel.explicit = ExplicitWheel::new(&contact, forces, pair, bodies);
            if let Some(explicit) = &wheel.explicit {
                explicit.apply(saved, bodies);
            }
        }
    }
    wheel.telemetry = report::before_step(&evaluation, &rows, &contact, rut_depth);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WheelBuilder;
    use terramech::{Model, Preset};

    /// The telemetry is a report: overwritten before every step, with
    /// zeros or with nonsense, it changes nothing the bodies do.
    #[test]
    fn editing_the_telemetry_changes_nothing_physical() {
        let run = |edit: bool| {
            let mut world = PhysicsWorld::default();
            let (_, ground) = world.insert(
                RigidBodyBuilder::fixed().translation(Vector::new(0.0, -0.5, 0.0)),
                ColliderBuilder::cuboid(50.0, 0.5, 50.0),
            );
            let (body, collider) = world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(0.0, 0.3, 0.0))
                    .linvel(Vector::X)
                    .angvel(-Vector::Z / 0.3)
                    .additional_mass(40.0)
                    .can_sleep(false),
                ColliderBuilder::ball(0.3).density(0.0),
            );
            let mut plugin = Terramech::new();
            plugin.soils.insert(ground, Model::from(Preset::LeteSand));
            let wheel = WheelBuilder::new(collider, 0.3, 0.2)
                .axle(Vector::Z)
                .build()
                .unwrap();
            let wheel = plugin
                .wheels
                .insert(wheel, &mut world.colliders, &mut world.bodies);
            for k in 0..60u32 {
                if edit {
                    let t = &mut plugin.wheels.get_mut(wheel).unwrap().telemetry;
                    *t = WheelTelemetry::default();
                    if k.is_multiple_of(2) {
                        t.in_contact = true;
                        t.sinkage = 1.0;
                        for c in &mut t.components {
                            c.applied = 1e6;
                            c.at_bound = true;
                        }
                    }
                }
                plugin.step_world(&mut world, &(), &());
            }
            let b = &world.bodies[body];
            let (p, v, w) = (b.translation(), b.linvel(), b.angvel());
            [p.x, p.y, v.x, v.y, w.z]
        };
        let (kept, edited) = (run(false), run(true));
        assert!(
            kept[0] > 0.5 && kept[1] < 0.3,
            "it rolled and sank: {kept:?}"
        );
        assert_eq!(kept, edited);
    }
}
