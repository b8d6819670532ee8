//! The per-step work: contact, model, rows; and the stepping strategies.

use std::time::{Duration, Instant};

use rapier3d::math::{Matrix, Pose, Rotation};
use rapier3d::prelude::*;
use terramech::{Model, Slip};

use crate::contact::{ContactFrame, collider_pose_ws, contact_with};
use crate::hooks::TerramechHooks;
use crate::soil::SoilSet;
use crate::wheel::{
    ApplicationMode, Component, ComponentTelemetry, Wheel, WheelJoints, WheelSet, WheelTelemetry,
};

/// How [`Terramech::step`] steps Rapier so that the traction row's
/// Jacobian is that of the wheel point at the contact for the whole step.
///
/// A joint's anchor rides with the wheel through Rapier's solver substeps,
/// so with Rapier's default 4 substeps at 16 ms a fast-spinning wheel's
/// traction row turns with the rim and the traction is wrong (it can flip
/// sign). Each strategy below keeps the row at the step-start pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteppingStrategy {
    /// Step Rapier `steps` times at dt / `steps` with one solver substep
    /// each, rebuilding the rows before each. The rest of the world is
    /// solved as with Rapier's default `steps` substeps; collision detection
    /// runs `steps` times, so with 4 a step costs from about one rigid-contact
    /// step (a fleet on a heightfield, whose wheel contacts are the costly
    /// part of a rigid step, `rover_bench`) to 3.4 (one rover on a box,
    /// the `rover_step` benchmark), and event handlers see `steps` steps. The default, with 4: at 16 ms
    /// it reproduces the paper's single-wheel claims (`tests/paper_section4.rs`),
    /// which one substep of 16 ms does not (the yield-only soil's bound
    /// lags a whole step and the wheel sinks deeper).
    SplitSteps {
        /// Rapier steps per call, >= 1.
        steps: u32,
    },
    /// One Rapier step with a single solver substep for the whole world
    /// (`num_solver_iterations` = 1, `num_internal_pgs_iterations` raised to
    /// at least 4): the paper's eq. (14) at the full step. The choice for
    /// large fleets: it costs a third of a rigid-contact Rapier step where
    /// `SplitSteps { steps: 4 }` costs about one (the `rover_bench`
    /// example), but articulated chains with large mass ratios (a 10-link
    /// pendulum with a 100:1 tip mass) may lose stability, and at 16 ms a
    /// yield-only soil's wheel sinks deeper than with split steps.
    SingleSubstep,
    /// The caller's integration parameters, rows built once per step: exact
    /// at small steps (1 ms), wrong for fast spin at large ones.
    Unchanged,
}

impl Default for SteppingStrategy {
    fn default() -> Self {
        SteppingStrategy::SplitSteps { steps: 4 }
    }
}

/// Plugin-wide settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerramechSettings {
    /// How [`Terramech::step`] steps Rapier.
    pub stepping: SteppingStrategy,
    /// Speed \[m/s\] below which slip stops dividing by the speed (so a
    /// wheel at rest has zero slip), > 0. Default 0.05 m/s.
    pub slip_speed_floor: f32,
    /// Speed \[m/s\] below which a regularized row's damping
    /// lambda_D / |u^k| stops growing, > 0. Default 0.01 m/s.
    pub regularization_speed_floor: f32,
}

impl Default for TerramechSettings {
    fn default() -> Self {
        Self {
            stepping: SteppingStrategy::default(),
            slip_speed_floor: 0.05,
            regularization_speed_floor: 0.01,
        }
    }
}

/// Wall-clock times of the last [`Terramech::step`], summed over its Rapier
/// steps: the plugin's own work against Rapier's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTimings {
    /// In [`Terramech::pre_step`].
    pub pre_step: Duration,
    /// In Rapier's `PhysicsPipeline::step`.
    pub rapier: Duration,
    /// In [`Terramech::post_step`].
    pub post_step: Duration,
}

/// The plugin: soils, wheels and the per-step work.
#[derive(Debug, Clone, Default)]
pub struct Terramech {
    /// The soil colliders.
    pub soils: SoilSet,
    /// The wheels.
    pub wheels: WheelSet,
    /// Settings.
    pub settings: TerramechSettings,
    anchor: Option<RigidBodyHandle>,
    saved: Vec<SavedForces>,
    timings: StepTimings,
}

/// A body's user force and torque before the pre-step added to them, so the
/// post-step restores them exactly.
#[derive(Debug, Clone, Copy)]
struct SavedForces {
    body: RigidBodyHandle,
    force: Vector,
    torque: AngVector,
}

/// One bounded velocity row: force on the wheel along the row axis is
/// -damping (u - target) clamped to [lower, upper], or a hard u = target
/// when damping is 0.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    lower: f32,
    upper: f32,
    damping: f32,
    target: f32,
}

impl Row {
    fn hard_symmetric(bound: f32) -> Self {
        Self {
            lower: -bound.abs(),
            upper: bound.abs(),
            ..Self::default()
        }
    }

    /// The paper's regularized row: bounds at the full-slip force, damping
    /// lambda_D / |u^k|.
    fn regularized(desired: f32, full_slip: f32, u: f32, floor: f32) -> Self {
        let bound = full_slip.abs().max(desired.abs());
        Self {
            lower: -bound,
            upper: bound,
            damping: desired.abs() / u.abs().max(floor),
            target: 0.0,
        }
    }

    /// Symmetric motor half-range and the offset force that makes
    /// [lower, upper] exact: joint warm-starting is off by default, so each
    /// substep starts the motor at zero and the offset is the mid-point.
    fn split(&self) -> (f32, f32) {
        (
            0.5 * (self.lower + self.upper),
            0.5 * (self.upper - self.lower),
        )
    }
}

fn finite_or_zero(v: f32) -> f32 {
    if v.is_finite() { v } else { 0.0 }
}

impl Terramech {
    /// An empty plugin with default settings.
    pub fn new() -> Self {
        Self::default()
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

    /// Steps the world by `integration_parameters.dt` with the configured
    /// [`SteppingStrategy`]; the arguments are those of Rapier's
    /// `PhysicsPipeline::step`, with the user's hooks wrapped.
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
        let mut params = *integration_parameters;
        let steps = match self.settings.stepping {
            SteppingStrategy::SplitSteps { steps } => {
                let steps = steps.max(1);
                params.dt /= steps as f32;
                params.num_solver_iterations = 1;
                steps
            }
            SteppingStrategy::SingleSubstep => {
                params.num_solver_iterations = 1;
                params.num_internal_pgs_iterations = params.num_internal_pgs_iterations.max(4);
                1
            }
            SteppingStrategy::Unchanged => 1,
        };
        let mut timings = StepTimings::default();
        for _ in 0..steps {
            let start = Instant::now();
            self.pre_step(&params, bodies, colliders, narrow_phase, impulse_joints);
            let pre_step_end = Instant::now();
            let wrapped = TerramechHooks::new(&self.soils, &self.wheels, hooks);
            pipeline.step(
                gravity,
                &params,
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
            self.post_step(&params, bodies, impulse_joints);
            timings.pre_step += pre_step_end - start;
            timings.rapier += rapier_end - pre_step_end;
            timings.post_step += rapier_end.elapsed();
        }
        self.timings = timings;
    }

    /// Before one Rapier step with `params`: finds each wheel's soil contact
    /// at the current poses, evaluates the model, and writes the rows
    /// (implicit) or the forces (explicit). Pair it with
    /// [`Terramech::post_step`] after the step.
    pub fn pre_step(
        &mut self,
        params: &IntegrationParameters,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        narrow_phase: &NarrowPhase,
        impulse_joints: &mut ImpulseJointSet,
    ) {
        self.saved.clear();
        let substep_dt = params.dt / params.num_solver_iterations.max(1) as f32;
        let settings = self.settings;
        let Self {
            soils,
            wheels,
            anchor,
            saved,
            ..
        } = self;
        for wheel in wheels.iter_mut() {
            // A sleeping wheel is not integrated: its rows, forces and
            // telemetry stay as they were when it fell asleep.
            let sleeping = colliders
                .get(wheel.collider)
                .and_then(|c| c.parent())
                .and_then(|h| bodies.get(h))
                .is_some_and(|b| b.is_sleeping());
            if sleeping {
                continue;
            }
            let state = WheelState::read(
                wheel,
                bodies,
                colliders,
                narrow_phase,
                impulse_joints,
                soils,
            );
            let Some(state) = state else {
                disable_joints(wheel, impulse_joints);
                wheel.telemetry = WheelTelemetry::default();
                continue;
            };
            let terrain_body = match colliders.get(state.contact.soil).and_then(|c| c.parent()) {
                Some(body) => body,
                None => *anchor.get_or_insert_with(|| bodies.insert(RigidBodyBuilder::fixed())),
            };
            let Some(rows) = state.rows(wheel, &settings, substep_dt) else {
                disable_joints(wheel, impulse_joints);
                wheel.telemetry = WheelTelemetry {
                    clamped: true,
                    ..WheelTelemetry::default()
                };
                continue;
            };
            wheel.telemetry = rows.telemetry;
            match wheel.mode {
                ApplicationMode::Implicit => {
                    let joints = ensure_joints(wheel, state.body, terrain_body, impulse_joints);
                    write_joints(&state, &rows, joints, bodies, impulse_joints);
                    let offset = rows.rows[Component::Normal as usize].split().0;
                    apply(
                        saved,
                        bodies,
                        state.body,
                        terrain_body,
                        state.contact.normal_ws * offset,
                        state.centre_ws,
                        Vector::ZERO,
                    );
                }
                ApplicationMode::Explicit { .. } => {
                    disable_joints(wheel, impulse_joints);
                    let c = &state.contact;
                    let e = &rows.explicit;
                    apply(
                        saved,
                        bodies,
                        state.body,
                        terrain_body,
                        c.normal_ws * e.normal - c.forward_ws * e.compaction,
                        state.centre_ws,
                        -state.spin_axis_ws * e.residual_torque,
                    );
                    apply(
                        saved,
                        bodies,
                        state.body,
                        terrain_body,
                        c.forward_ws * e.traction + c.lateral_ws * e.lateral,
                        c.point_ws,
                        Vector::ZERO,
                    );
                }
            }
        }
    }

    /// After the Rapier step: restores the bodies' user forces and reads the
    /// forces the solver applied into each wheel's telemetry.
    pub fn post_step(
        &mut self,
        params: &IntegrationParameters,
        bodies: &mut RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) {
        for saved in self.saved.drain(..).rev() {
            if let Some(body) = bodies.get_mut(saved.body) {
                body.reset_forces(false);
                body.add_force(saved.force, false);
                body.reset_torques(false);
                body.add_torque(saved.torque, false);
            }
        }
        let substep_dt = params.dt / params.num_solver_iterations.max(1) as f32;
        for wheel in self.wheels.iter_mut() {
            let t = &mut wheel.telemetry;
            if !t.in_contact {
                continue;
            }
            match (wheel.mode, wheel.joints) {
                (ApplicationMode::Implicit, Some(joints)) => {
                    let motor = |joint: ImpulseJointHandle, axis: JointAxis| {
                        impulse_joints
                            .get(joint)
                            .map_or(0.0, |j| -j.data.motors[axis as usize].impulse / substep_dt)
                    };
                    let c = &mut t.components;
                    let normal_offset = 0.5 * (c[0].lower + c[0].upper);
                    c[Component::Normal as usize].applied =
                        normal_offset + motor(joints.centre, JointAxis::LinY);
                    c[Component::Compaction as usize].applied =
                        -motor(joints.centre, JointAxis::LinX);
                    c[Component::ResidualTorque as usize].applied =
                        motor(joints.centre, JointAxis::AngZ);
                    c[Component::Traction as usize].applied = motor(joints.rim, JointAxis::LinX);
                    c[Component::Lateral as usize].applied = motor(joints.rim, JointAxis::LinZ);
                    for component in c.iter_mut() {
                        let tol = 1e-3 * component.upper.abs().max(component.lower.abs()).max(1e-3);
                        component.at_bound = (component.applied - component.upper).abs() <= tol
                            || (component.applied - component.lower).abs() <= tol;
                    }
                }
                _ => {
                    for component in &mut t.components {
                        component.applied = component.desired;
                        component.at_bound = false;
                    }
                }
            }
        }
    }
}

/// The wheel's kinematic state against its soil at the step's start.
struct WheelState {
    body: RigidBodyHandle,
    model: Model,
    contact: ContactFrame,
    centre_ws: Vector,
    /// The axle, perpendicular to the normal: forward spin is positive
    /// about it.
    spin_axis_ws: Vector,
    /// Velocity of the centre relative to the soil's body, along the
    /// normal, forward and lateral directions \[m/s\].
    u_normal: f32,
    u_forward: f32,
    u_lateral: f32,
    /// Velocity of the contact point relative to the soil, along forward and
    /// lateral \[m/s\].
    u_traction: f32,
    u_rim_lateral: f32,
    /// Spin relative to the soil about the spin axis \[rad/s\].
    spin: f32,
    /// The mass the wheel carries \[kg\]: its body's, and each dynamic body
    /// jointed to it shared equally among that body's dynamic joints (a
    /// chassis on four wheels puts a quarter on each).
    supported_mass: f32,
}

impl WheelState {
    fn read(
        wheel: &Wheel,
        bodies: &RigidBodySet,
        colliders: &ColliderSet,
        narrow_phase: &NarrowPhase,
        impulse_joints: &ImpulseJointSet,
        soils: &SoilSet,
    ) -> Option<Self> {
        let collider = colliders.get(wheel.collider)?;
        let body_handle = collider.parent()?;
        let body = bodies.get(body_handle)?;
        if !body.is_dynamic() || !body.is_enabled() {
            return None;
        }
        let centre_ws = collider_pose_ws(collider, bodies).translation;
        let axle_ws = body.position().rotation * wheel.axle_local;
        if !centre_ws.is_finite() || !axle_ws.is_finite() {
            return None;
        }
        let radius = wheel.radius();
        let mut best: Option<(ContactFrame, Model)> = None;
        for pair in narrow_phase.contact_pairs_with(wheel.collider) {
            let other = if pair.collider1 == wheel.collider {
                pair.collider2
            } else {
                pair.collider1
            };
            let (Some(model), Some(soil_collider)) = (soils.get(other), colliders.get(other))
            else {
                continue;
            };
            let pose = collider_pose_ws(soil_collider, bodies);
            if let Some(frame) =
                contact_with(other, soil_collider, &pose, centre_ws, axle_ws, radius)
                && best.as_ref().is_none_or(|(b, _)| frame.sinkage > b.sinkage)
            {
                best = Some((frame, *model));
            }
        }
        let (contact, model) = best?;
        let terrain = colliders
            .get(contact.soil)
            .and_then(|c| c.parent())
            .and_then(|h| bodies.get(h));
        let relative = |p: Vector| {
            body.velocity_at_point(p) - terrain.map_or(Vector::ZERO, |t| t.velocity_at_point(p))
        };
        let omega = body.angvel() - terrain.map_or(Vector::ZERO, |t| t.angvel());
        let v_centre = relative(centre_ws);
        let v_point = relative(contact.point_ws);
        let spin_axis_ws = contact.normal_ws.cross(contact.forward_ws);
        let dynamic_neighbours = |of: RigidBodyHandle| {
            impulse_joints
                .attached_joints(of)
                .filter_map(move |(b1, b2, _, _)| {
                    let other = if b1 == of { b2 } else { b1 };
                    bodies
                        .get(other)
                        .filter(|b| b.is_dynamic())
                        .map(|b| (other, b))
                })
        };
        let carried: f32 = dynamic_neighbours(body_handle)
            .map(|(other, b)| b.mass() / dynamic_neighbours(other).count().max(1) as f32)
            .sum();
        let state = Self {
            body: body_handle,
            model,
            contact,
            centre_ws,
            spin_axis_ws,
            u_normal: v_centre.dot(contact.normal_ws),
            u_forward: v_centre.dot(contact.forward_ws),
            u_lateral: v_centre.dot(contact.lateral_ws),
            u_traction: v_point.dot(contact.forward_ws),
            u_rim_lateral: v_point.dot(contact.lateral_ws),
            spin: omega.dot(spin_axis_ws),
            supported_mass: body.mass() + carried,
        };
        let finite = [
            state.u_normal,
            state.u_forward,
            state.u_lateral,
            state.u_traction,
            state.u_rim_lateral,
            state.spin,
            state.supported_mass,
        ]
        .iter()
        .all(|v| v.is_finite());
        finite.then_some(state)
    }

    /// The model's reaction and the rows (or explicit forces) for this state;
    /// None when the model gives a non-finite value.
    fn rows(&self, wheel: &Wheel, settings: &TerramechSettings, substep_dt: f32) -> Option<Rows> {
        let geometry = &wheel.geometry;
        let r = geometry.radius();
        let sinkage = f64::from(self.contact.sinkage);
        let clamped = sinkage > r;
        let rim_speed = f64::from(self.u_forward - self.u_traction);
        let slip = Slip::new(
            f64::from(self.u_forward),
            rim_speed,
            f64::from(settings.slip_speed_floor),
        );
        let slip_angle = self
            .u_lateral
            .atan2(self.u_forward.abs().max(settings.slip_speed_floor));
        let u_normal = f64::from(self.u_normal);
        let reg = wheel.regularization;
        // Full-slip values bound the regularized rows and nothing else.
        let needs_full_slip = reg.traction || reg.compaction || reg.residual_torque;
        let full_slip_ratio = slip.direction.signum();
        let mut normal_row;
        let (
            desired,
            full_slip,
            lateral_capacity,
            mobility_number,
            tangent_stiffness,
            arc,
            shear_k,
        ) = match &self.model {
            Model::WongReece(soil) => {
                let resultants = soil.resultants(geometry, sinkage, slip.ratio);
                let desired = resultants.equivalent(r).mirrored(slip.direction);
                let full_slip = if needs_full_slip {
                    soil.reaction(geometry, sinkage, full_slip_ratio)
                        .mirrored(slip.direction)
                } else {
                    desired
                };
                let normal = desired.normal.max(0.0);
                normal_row = Row {
                    lower: 0.0,
                    upper: normal as f32,
                    ..Row::default()
                };
                // The tangent stiffness dF_n/dz, needed only for explicit
                // damping.
                let damped = matches!(
                    wheel.mode,
                    ApplicationMode::Explicit { damping_ratio } if damping_ratio > 0.0
                );
                let k = if damped {
                    let above = (sinkage + 1e-4 * r).min(r);
                    let below = (sinkage - 1e-4 * r).max(0.0);
                    let normal = |z| soil.reaction(geometry, z, slip.ratio).normal;
                    (normal(above) - normal(below)) / (above - below)
                } else {
                    0.0
                };
                let angles = resultants.angles;
                let arc = r * (angles.theta_f - angles.theta_r);
                (
                    desired,
                    full_slip,
                    resultants.shear_strength,
                    None,
                    k,
                    arc,
                    soil.params().shear_modulus_k,
                )
            }
            Model::ConeIndex(soil, decomposition) => {
                let p = soil.params();
                let (k_z, d_z) = (p.stiffness_kz, p.damping_dz);
                // Implicit spring-damper: F = k_z z^(k+1) - d_z u_n with
                // z^(k+1) = z^k - h u_n is the regularized row
                // F = -D (u_n - u_R), D = k_z h + d_z, u_R = k_z z^k / D.
                let h = f64::from(substep_dt);
                let d = k_z * h + d_z;
                let upper = k_z * (sinkage + r) + d_z * u_normal.abs();
                normal_row = Row {
                    lower: 0.0,
                    upper: upper as f32,
                    damping: d as f32,
                    target: (k_z * sinkage / d) as f32,
                };
                let load = (k_z * sinkage - d_z * u_normal).max(0.0);
                let evaluate = |i: f64| {
                    soil.evaluate(geometry, load, i)
                        .reaction(*decomposition, r, load)
                        .mirrored(slip.direction)
                };
                let desired = evaluate(slip.ratio);
                // The model has no stress distribution: its full-slip
                // traction stands for the shear strength (cheap here).
                let full_slip = evaluate(full_slip_ratio);
                let bn = soil.mobility_number(geometry, load);
                let arc = r * geometry.entry_angle(sinkage);
                (
                    desired,
                    full_slip,
                    full_slip.traction.abs(),
                    bn.is_finite().then_some(bn as f32),
                    k_z,
                    arc,
                    CONE_INDEX_LATERAL_SHEAR_K,
                )
            }
        };
        let values = [
            desired.normal,
            desired.traction,
            desired.compaction,
            desired.residual_torque,
            full_slip.traction,
            full_slip.compaction,
            full_slip.residual_torque,
            lateral_capacity,
            tangent_stiffness,
        ];
        // The rows are f32: a force finite in f64 can still overflow there.
        if !values.iter().all(|&v| (v as f32).is_finite()) {
            return None;
        }
        // The offset that makes [0, F_n] exact must be cancelled by the motor
        // within the solve's few iterations, so a bound far above the force
        // the step uses (a nearly rigid soil bears meganewtons) leaves a
        // residual that launches the wheel. The bound is held to what stops
        // the carried mass within one substep and holds it at 4 g (2 g
        // stalled the demo rover where its ramp meets the plain): where
        // that is less than F_n the soil yields a little further this step,
        // and the approach speed raises the bound for the next.
        let cap = self.supported_mass * (self.u_normal.abs() / substep_dt + 4.0 * 9.81);
        normal_row.upper = normal_row.upper.min(cap);
        // The regularized normal row's target moves the offset's mid-point
        // into the damping law: with the offset c applied as a force the
        // motor must give -D (u - u_R) - c = -D (u - (u_R - c / D)).
        let (offset, _) = normal_row.split();
        if normal_row.damping > 0.0 {
            normal_row.target -= offset / normal_row.damping;
        }
        let floor = settings.regularization_speed_floor;
        let row = |regularized: bool, desired: f64, full: f64, u: f32| {
            if regularized {
                Row::regularized(desired as f32, full as f32, u, floor)
            } else {
                Row::hard_symmetric(desired as f32)
            }
        };
        // Lateral: Janosi-Hanamoto shear along the lateral shear
        // displacement j_y = r (1 - i)(theta_f - theta) tan(beta) (Ishigami
        // et al. 2007, J. Field Robotics 24(3)), averaged over the arc, with
        // the patch's shear strength as its limit. A spinning wheel (i -> 1)
        // loses lateral grip, which lets skid steering turn; a wheel at rest
        // holds its full capacity, which parks it on a side slope.
        let capacity = lateral_capacity;
        let floor_speed = f64::from(settings.slip_speed_floor);
        let tan_beta =
            f64::from(self.u_lateral).abs() / f64::from(self.u_forward).abs().max(floor_speed);
        let j_max = arc * (1.0 - slip.ratio) * tan_beta;
        let moving = f64::from(self.u_forward).abs().max(rim_speed.abs());
        let hold = (2.0 - moving / floor_speed).clamp(0.0, 1.0);
        let sheared = mean_shear_fraction(j_max / shear_k);
        let lateral_force = capacity * sheared;
        let lateral_bound = capacity * sheared.max(hold);
        let lateral_desired = -(lateral_force * f64::from(self.u_lateral.signum())) as f32;
        let rows = [
            normal_row,
            row(
                reg.traction,
                desired.traction,
                full_slip.traction,
                self.u_traction,
            ),
            row(
                reg.compaction,
                desired.compaction,
                full_slip.compaction,
                self.u_forward,
            ),
            row(
                reg.residual_torque,
                desired.residual_torque,
                full_slip.residual_torque,
                self.spin,
            ),
            Row::hard_symmetric(lateral_bound as f32),
        ];
        let explicit = match wheel.mode {
            ApplicationMode::Explicit { damping_ratio } => {
                let damping = f64::from(damping_ratio) * tangent_stiffness.max(0.0);
                let floor = f64::from(settings.slip_speed_floor);
                ExplicitForces {
                    normal: (desired.normal - damping * u_normal).max(0.0) as f32,
                    traction: desired.traction as f32,
                    compaction: desired.compaction as f32,
                    residual_torque: desired.residual_torque as f32,
                    lateral: -(lateral_bound
                        * (f64::from(self.u_rim_lateral) / floor).clamp(-1.0, 1.0))
                        as f32,
                }
            }
            ApplicationMode::Implicit => ExplicitForces::default(),
        };
        let desired_values = [
            desired.normal.max(0.0) as f32,
            desired.traction as f32,
            desired.compaction as f32,
            desired.residual_torque as f32,
            lateral_desired,
        ];
        let mut components = [ComponentTelemetry::default(); 5];
        for (k, c) in components.iter_mut().enumerate() {
            let row = &rows[k];
            // Compaction and residual torque are resistances: their rows act
            // along -forward and -spin, so their bounds flip sign.
            let (lower, upper) = match Component::ALL[k] {
                Component::Compaction | Component::ResidualTorque => (-row.upper, -row.lower),
                _ => (row.lower, row.upper),
            };
            *c = ComponentTelemetry {
                desired: desired_values[k],
                lower,
                upper,
                applied: 0.0,
                at_bound: false,
            };
        }
        Some(Rows {
            rows,
            explicit,
            telemetry: WheelTelemetry {
                in_contact: true,
                soil: Some(self.contact.soil),
                sinkage: self.contact.sinkage,
                slip: slip.ratio as f32,
                slip_angle,
                contact_point_ws: self.contact.point_ws,
                normal_ws: self.contact.normal_ws,
                forward_ws: self.contact.forward_ws,
                mobility_number,
                clamped,
                components,
            },
        })
    }
}

/// Shear deformation modulus K \[m\] assumed for the lateral shear of a
/// cone-index soil, which has none: 10 mm, the value public simulation code
/// assumes for dry sand (gz-terramechanics).
const CONE_INDEX_LATERAL_SHEAR_K: f64 = 0.01;

/// The mean of 1 - exp(-s) over s in [0, x]: Janosi-Hanamoto shear averaged
/// over a shear displacement growing linearly from 0 to x K along the arc.
fn mean_shear_fraction(x: f64) -> f64 {
    if x < 1e-6 {
        0.5 * x
    } else {
        1.0 + (-x).exp_m1() / x
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct ExplicitForces {
    normal: f32,
    traction: f32,
    compaction: f32,
    residual_torque: f32,
    lateral: f32,
}

struct Rows {
    rows: [Row; 5],
    explicit: ExplicitForces,
    telemetry: WheelTelemetry,
}

/// Adds `force` at `point_ws` and `torque` to the wheel body, and their
/// reaction to the terrain body when it is dynamic, saving the user forces
/// first.
fn apply(
    saved: &mut Vec<SavedForces>,
    bodies: &mut RigidBodySet,
    wheel_body: RigidBodyHandle,
    terrain_body: RigidBodyHandle,
    force: Vector,
    point_ws: Vector,
    torque: Vector,
) {
    if !force.is_finite() || !torque.is_finite() {
        return;
    }
    for (handle, sign) in [(wheel_body, 1.0), (terrain_body, -1.0)] {
        let Some(body) = bodies.get_mut(handle) else {
            continue;
        };
        if !body.is_dynamic() {
            continue;
        }
        saved.push(SavedForces {
            body: handle,
            force: body.user_force(),
            torque: body.user_torque(),
        });
        let lever = point_ws - body.center_of_mass();
        body.add_force(force * sign, false);
        body.add_torque((lever.cross(force) + torque) * sign, false);
    }
}

fn disable_joints(wheel: &mut Wheel, impulse_joints: &mut ImpulseJointSet) {
    if let Some(joints) = wheel.joints {
        for handle in [joints.centre, joints.rim] {
            match impulse_joints.get_mut(handle, false) {
                Some(joint) if joint.data.is_enabled() => joint.data.set_enabled(false),
                Some(_) => {}
                None => wheel.joints = None,
            }
        }
    }
}

/// The wheel's joints to `terrain_body`, created (or re-created when the
/// soil's body changed or Rapier removed them with a body).
fn ensure_joints(
    wheel: &mut Wheel,
    wheel_body: RigidBodyHandle,
    terrain_body: RigidBodyHandle,
    impulse_joints: &mut ImpulseJointSet,
) -> WheelJoints {
    if let Some(joints) = wheel.joints {
        let alive =
            impulse_joints.get(joints.centre).is_some() && impulse_joints.get(joints.rim).is_some();
        if alive && joints.terrain_body == terrain_body {
            return joints;
        }
        impulse_joints.remove(joints.centre, false);
        impulse_joints.remove(joints.rim, false);
    }
    // No locked axes: every row is a motor, and contacts between the two
    // bodies stay enabled (rocks on the terrain body still collide).
    let joint = GenericJointBuilder::new(JointAxesMask::empty()).build();
    let joints = WheelJoints {
        terrain_body,
        centre: impulse_joints.insert(terrain_body, wheel_body, joint, true),
        rim: impulse_joints.insert(terrain_body, wheel_body, joint, true),
    };
    wheel.joints = Some(joints);
    joints
}

/// A joint, its anchor and the rows it carries.
type AnchoredRows<'a> = (ImpulseJointHandle, Vector, &'a [(JointAxis, Row)]);

/// Writes the rows into the joints: frames at the step-start pose (X along
/// the heading, Y along the normal, Z = X x Y against the spin axis) and one
/// force-based motor per row.
fn write_joints(
    state: &WheelState,
    rows: &Rows,
    joints: WheelJoints,
    bodies: &RigidBodySet,
    impulse_joints: &mut ImpulseJointSet,
) {
    let c = &state.contact;
    let rotation = Rotation::from_mat3(&Matrix::from_cols(
        c.forward_ws,
        c.normal_ws,
        c.forward_ws.cross(c.normal_ws),
    ));
    let terrain_pose = bodies
        .get(joints.terrain_body)
        .map_or(Pose::IDENTITY, |b| *b.position());
    let Some(wheel_pose) = bodies.get(state.body).map(|b| *b.position()) else {
        return;
    };
    let r = &rows.rows;
    let centre_rows = [
        (JointAxis::LinY, r[Component::Normal as usize]),
        (JointAxis::LinX, r[Component::Compaction as usize]),
        (JointAxis::AngZ, r[Component::ResidualTorque as usize]),
    ];
    let rim_rows = [
        (JointAxis::LinX, r[Component::Traction as usize]),
        (JointAxis::LinZ, r[Component::Lateral as usize]),
    ];
    let anchored: [AnchoredRows<'_>; 2] = [
        (joints.centre, state.centre_ws, &centre_rows),
        (joints.rim, c.point_ws, &rim_rows),
    ];
    for (handle, anchor_ws, axes) in anchored {
        let Some(joint) = impulse_joints.get_mut(handle, false) else {
            continue;
        };
        let frame_ws = Pose::from_parts(anchor_ws, rotation);
        let data = &mut joint.data;
        data.set_local_frame1(terrain_pose.inv_mul(&frame_ws));
        data.set_local_frame2(wheel_pose.inv_mul(&frame_ws));
        for &(axis, row) in axes {
            let (_, half_range) = row.split();
            data.set_motor_model(axis, MotorModel::ForceBased);
            data.set_motor(
                axis,
                0.0,
                finite_or_zero(row.target),
                0.0,
                finite_or_zero(row.damping).max(0.0),
            );
            data.set_motor_max_force(axis, finite_or_zero(half_range).max(0.0));
        }
        if !data.is_enabled() {
            data.set_enabled(true);
        }
    }
}
