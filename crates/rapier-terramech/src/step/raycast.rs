//! The ray-cast wheels' step (see [`crate::vehicle`]): the ground under
//! each wheel, its suspension's equilibrium with the soil, and the rows
//! between its spin and the chassis, solved in closed form.

use rapier3d::prelude::*;
use terramech::Bearing;

use super::StepContext;
use super::evaluate::{Inputs, evaluate};
use super::forces::{self, ForcePair, SavedForces};
use super::query::{self, ContactFrame, WheelShape};
use super::state::Kinematics;
use crate::telemetry::{ComponentTelemetry, ReactionComponent, WheelTelemetry};
use crate::vehicle::{RaycastWheel, RaycastWheelTelemetry, SoilVehicle};
use crate::wheel::{ApplicationMode, Regularization};

/// The least cosine between the suspension and the ground's normal that
/// the sinkage is converted with: a wheel hung within 78 degrees of the
/// ground's plane is treated as at 78 degrees, where a sinkage along the
/// normal would take an unbounded suspension travel.
const MIN_SUSPENSION_COS: f32 = 0.2;

/// The shallowest sinkage the soil's law is linearised at, as a fraction
/// of the radius: the law's stiffness vanishes at zero sinkage.
const MIN_LINEARISATION_SINKAGE: f32 = 1e-4;

/// Passes over a vehicle's stopping rows (compaction, lateral), all its
/// wheels together: projected Gauss-Seidel on the chassis' rigid motion.
const STOPPING_ROW_PASSES: usize = 4;

/// Projected Gauss-Seidel passes over a wheel's traction and brake rows:
/// the pair settles to 1e-3 of its impulse in fewer for every wheel and
/// chassis tried.
const SPIN_ROW_ITERATIONS: usize = 8;

/// The Newton steps that place a wheel meeting the soil: each at least
/// halves the distance to the balance (the stiffness estimate is at most
/// about twice the law's slope).
const FIRST_CONTACT_ITERATIONS: usize = 6;

/// The ground a wheel's cylinder touches at a hub position.
struct Ground {
    frame: ContactFrame,
    centre_ws: Vector,
    model: Option<terramech::Model>,
    friction: f32,
    body: Option<RigidBodyHandle>,
}

/// A wheel on the ground, between its suspension's solve and its rows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch {
    frame: ContactFrame,
    ground_body: Option<RigidBodyHandle>,
    /// Whether the ground is soil.
    soil: bool,
    evaluation: Option<super::evaluate::Evaluation>,
    /// Traction, compaction, residual torque and lateral bounds.
    bounds: [f32; 4],
    /// The normal force \[N\] and what the suspension carries.
    normal: f32,
    suspension_force: f32,
    /// The spin after the drive \[rad/s\].
    spin: f32,
    l: f32,
    sinkage: f32,
    max_normal: f32,
}

/// A force on the chassis (and its reaction on the ground's body).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Push {
    pair: ForcePair,
    force: Vector,
    point: Vector,
    /// The chassis-side stopping rows (compaction along the heading,
    /// lateral), refined over the vehicle's wheels together: each row's
    /// direction, its force so far and its bound.
    stops: [Stop; 2],
}

/// A row that stops the chassis' motion along `direction` at a contact
/// point, holding at most `bound` \[N\].
#[derive(Debug, Clone, Copy)]
struct Stop {
    direction: Vector,
    force: f32,
    bound: f32,
}

/// The chassis as the rows see it.
struct Chassis {
    pose: Pose,
    linvel: Vector,
    angvel: Vector,
    predicted_linvel: Vector,
    predicted_angvel: Vector,
    com: Vector,
    inv_mass: Vector,
    inv_inertia: AngularInertia,
}

impl Chassis {
    fn velocity_at(&self, point: Vector) -> Vector {
        self.linvel + self.angvel.cross(point - self.com)
    }

    /// Adds what `force` at `point` does over a step of `h` to the
    /// predicted velocities.
    fn push(&mut self, force: Vector, point: Vector, h: f32) {
        self.predicted_linvel += self.inv_mass * force * h;
        self.predicted_angvel += (self.inv_inertia * (point - self.com).cross(force)) * h;
    }

    fn predicted_velocity_at(&self, point: Vector) -> Vector {
        self.predicted_linvel + self.predicted_angvel.cross(point - self.com)
    }

    /// The inverse of the mass a row along `dir` at `point` moves.
    fn inv_mass_along(&self, dir: Vector, point: Vector) -> f32 {
        let arm = (point - self.com).cross(dir);
        (self.inv_mass * dir).dot(dir) + (self.inv_inertia * arm).dot(arm)
    }
}

/// The force that brings a velocity `u` to rest over `h` through an
/// inverse mass `inv_mass`, held to +-`bound`: a row that can stop the
/// motion it acts on and never reverse it.
fn stopping(u: f32, inv_mass: f32, h: f32, bound: f32) -> f32 {
    if inv_mass > 0.0 && h > 0.0 {
        (-u / (h * inv_mass)).clamp(-bound, bound)
    } else {
        0.0
    }
}

/// Computes every wheel of `vehicle` for a Rapier step of `context.dt`,
/// writing its state and telemetry, and queues its forces on the chassis.
pub(crate) fn pre_step(
    vehicle: &mut SoilVehicle,
    context: &StepContext<'_>,
    queries: &QueryPipeline<'_>,
    touches: &mut Vec<Option<Touch>>,
    pushes: &mut Vec<Push>,
) {
    let Some(body) = queries.bodies.get(vehicle.chassis) else {
        return;
    };
    // A sleeping chassis keeps its wheels' state until it wakes.
    if !body.is_dynamic() || !body.is_enabled() || body.is_sleeping() {
        return;
    }
    let mprops = body.mass_properties();
    let h = context.dt;
    // The rows act on the velocity the chassis would have at the step's
    // end under the user's forces and gravity, which Rapier integrates in
    // the step: so they hold a chassis parked on a slope or pulled.
    let external = body.user_force() + context.gravity_ws * (body.mass() * body.gravity_scale());
    let mut chassis = Chassis {
        pose: *body.position(),
        linvel: body.linvel(),
        angvel: body.angvel(),
        predicted_linvel: body.linvel() + mprops.effective_inv_mass * external * h,
        predicted_angvel: body.angvel()
            + (mprops.effective_world_inv_inertia * body.user_torque()) * h,
        com: mprops.world_com,
        inv_mass: mprops.effective_inv_mass,
        inv_inertia: mprops.effective_world_inv_inertia,
    };
    if !chassis.pose.translation.is_finite() || !chassis.linvel.is_finite() {
        return;
    }
    touches.clear();
    for wheel in &mut vehicle.wheels {
        touches.push(suspend(wheel, &chassis, context, queries));
    }
    // The rows see the chassis as every wheel's normal force moves it in
    // the step too (a braked car pitching back on its springs must not
    // slide its wheels).
    for touch in touches.iter().flatten() {
        chassis.push(
            touch.frame.normal_ws * touch.normal,
            touch.frame.point_ws,
            h,
        );
    }
    // Wheel after wheel, each row sees what the rows before it did to the
    // chassis (Gauss-Seidel), and the stopping rows are refined over all
    // the wheels together: a parked car's rows share its weight on a slope
    // as the wheels' capacities allow, where one pass left it creeping.
    let first = pushes.len();
    for (wheel, touch) in vehicle.wheels.iter_mut().zip(touches.iter()) {
        if let Some(touch) = touch {
            let push = roll(
                wheel,
                touch,
                vehicle.chassis,
                &chassis,
                context,
                queries.bodies,
            );
            chassis.push(
                push.force - touch.frame.normal_ws * touch.normal,
                push.point,
                h,
            );
            pushes.push(push);
        }
    }
    for _ in 1..STOPPING_ROW_PASSES {
        for push in &mut pushes[first..] {
            for stop in &mut push.stops {
                let u = chassis
                    .predicted_velocity_at(push.point)
                    .dot(stop.direction);
                let inv = chassis.inv_mass_along(stop.direction, push.point);
                let total = (stop.force + stopping(u, inv, h, f32::INFINITY))
                    .clamp(-stop.bound, stop.bound);
                let change = stop.direction * (total - stop.force);
                stop.force = total;
                push.force += change;
                chassis.push(change, push.point, h);
            }
        }
    }
    let mut refined = pushes[first..].iter();
    for (wheel, touch) in vehicle.wheels.iter_mut().zip(touches.iter()) {
        if touch.is_some()
            && let Some(push) = refined.next()
        {
            let c = &mut wheel.telemetry.wheel.components;
            // Compaction is reported against the heading.
            c[ReactionComponent::Compaction as usize].applied = -push.stops[0].force;
            c[ReactionComponent::Lateral as usize].applied = push.stops[1].force;
        }
    }
}

/// Applies the queued forces for the coming Rapier step (restored after it
/// with the user forces saved here).
pub(crate) fn apply(
    pushes: &mut Vec<Push>,
    saved: &mut Vec<SavedForces>,
    bodies: &mut RigidBodySet,
) {
    for push in pushes.drain(..) {
        forces::apply(
            saved,
            bodies,
            push.pair,
            push.force,
            push.point,
            Vector::ZERO,
        );
    }
}

/// The deepest ground the wheel's cylinder touches centred at `centre_ws`.
fn ground_at(
    centre_ws: Vector,
    axle_ws: Vector,
    shape: WheelShape,
    context: &StepContext<'_>,
    queries: &QueryPipeline<'_>,
) -> Option<Ground> {
    let reach = shape.reach();
    let aabb = Aabb::new(
        centre_ws - Vector::splat(reach),
        centre_ws + Vector::splat(reach),
    );
    let mut best: Option<(ContactFrame, ColliderHandle)> = None;
    for (handle, collider) in queries.intersect_aabb_conservative(aabb) {
        let pose = query::collider_pose_ws(collider, queries.bodies);
        let Some(frame) = query::contact_with(handle, collider, &pose, centre_ws, axle_ws, shape)
        else {
            continue;
        };
        if best.as_ref().is_none_or(|(b, _)| query::deeper(&frame, b)) {
            best = Some((frame, handle));
        }
    }
    let (frame, handle) = best?;
    let collider = queries.colliders.get(handle)?;
    Some(Ground {
        frame,
        centre_ws,
        model: context.soils.get(handle).copied(),
        friction: collider.friction(),
        body: collider.parent(),
    })
}

/// One wheel's ground and suspension: where it touches and what its
/// suspension carries there; None (its state written) when it touches
/// nothing.
fn suspend(
    wheel: &mut RaycastWheel,
    chassis: &Chassis,
    context: &StepContext<'_>,
    queries: &QueryPipeline<'_>,
) -> Option<Touch> {
    let h = context.dt;
    let s = wheel.suspension;
    let rotation = chassis.pose.rotation;
    let direction_ws = rotation * wheel.direction_cs;
    let steer = Rotation::from_axis_angle(wheel.direction_cs, wheel.steering);
    let axle_ws = rotation * (steer * wheel.axle_cs);
    let top_ws = chassis.pose.transform_point(wheel.connection_point_cs);
    let (l_min, l_max) = (s.rest_length - s.travel, s.rest_length + s.travel);
    let l_prev = wheel.suspension_length.clamp(l_min, l_max);
    let r = wheel.geometry.radius() as f32;
    let inertia = wheel.inertia;
    let shape = WheelShape {
        radius: r,
        half_width: 0.5 * wheel.geometry.width() as f32,
    };
    let l_free = ((s.stiffness * s.rest_length + s.damping * l_prev / h)
        / (s.stiffness + s.damping / h))
        .clamp(l_min, l_max);
    // The model sees the step-start state, as a body wheel's does; the
    // drive acts first in the rows, the brake after the traction (a
    // stopping row bounded by the brake torque, which slows the spin and
    // never reverses it).
    let spin_start = wheel.spin;
    let spin = spin_start + h * wheel.engine_torque / inertia;
    let brake =
        |spin: f32| spin + h * stopping(spin, 1.0 / inertia, h, wheel.brake.max(0.0)) / inertia;
    let airborne = |wheel: &mut RaycastWheel, spin: f32| {
        // A non-finite control (a NaN torque) stops the wheel, never the
        // world.
        let spin = if spin.is_finite() { spin } else { 0.0 };
        wheel.spin = spin;
        wheel.suspension_length = l_free;
        wheel.sinkage = None;
        wheel.telemetry = RaycastWheelTelemetry {
            suspension_length: l_free,
            spin,
            ..RaycastWheelTelemetry::default()
        };
        None
    };
    let ground = ground_at(
        top_ws + direction_ws * l_prev,
        axle_ws,
        shape,
        context,
        queries,
    )
    .or_else(|| {
        ground_at(
            top_ws + direction_ws * l_max,
            axle_ws,
            shape,
            context,
            queries,
        )
    });
    let Some(ground) = ground else {
        return airborne(wheel, brake(spin));
    };
    let frame = ground.frame;
    let cos = (-direction_ws.dot(frame.normal_ws)).max(MIN_SUSPENSION_COS);
    let l_query = (ground.centre_ws - top_ws).dot(direction_ws);
    let l_touch = l_query - frame.sinkage / cos;
    if l_free <= l_touch {
        return airborne(wheel, brake(spin));
    }
    let ground_body = ground.body.and_then(|b| queries.bodies.get(b));
    let ground_velocity = |p: Vector| ground_body.map_or(Vector::ZERO, |b| b.velocity_at_point(p));
    let relative = |p: Vector| chassis.velocity_at(p) - ground_velocity(p);
    let v_point = relative(frame.point_ws);
    let v_centre = relative(top_ws + direction_ws * l_prev);
    let u_centre = v_centre.dot(frame.forward_ws);
    let kinematics = Kinematics {
        u_normal: v_centre.dot(frame.normal_ws),
        u_forward: u_centre,
        u_lateral: v_centre.dot(frame.lateral_ws),
        u_traction: u_centre - r * spin_start,
        u_rim_lateral: v_point.dot(frame.lateral_ws),
        spin: spin_start,
        mass: 0.0,
    };
    let floor = context.settings.slip_speed_floor;
    // The suspension's length where it carries what the ground bears, and
    // the bounds of the rows along the ground.
    let (l, l_start, evaluation, bounds) = match ground.model {
        Some(model) => {
            let evaluate_at = |sinkage: f32| {
                evaluate(&Inputs {
                    model: &model,
                    geometry: &wheel.geometry,
                    mode: ApplicationMode::Implicit,
                    regularization: Regularization::NONE,
                    sinkage: sinkage.clamp(MIN_LINEARISATION_SINKAGE * r, r),
                    kinematics,
                    slip_speed_floor: floor,
                    substep_dt: h,
                    gravity: context.gravity,
                })
            };
            // Newton on spring(l) = cos F(z), z = (l - l_touch) cos and
            // F(z) = F_n(z_e) + k (z - z_e) + c (z - z_prev) / h, from the
            // sinkage z_e the law was evaluated at: with the law's upper
            // stiffness estimate it never overshoots the equilibrium.
            let newton =
                |e: &super::evaluate::Evaluation, z_prev: f32, l_prev: f32, plastic: bool| {
                    // Placing a wheel is quasi-static: no rate in the suspension.
                    let damping = if plastic { s.damping } else { 0.0 };
                    let z_e = e.sinkage;
                    let (stiffness, rate_damping) = match e.soil.bearing {
                        Bearing::Plastic(p) if plastic => (p.stiffness, p.rate_damping),
                        Bearing::Plastic(p) => (p.stiffness, 0.0),
                        Bearing::Elastic(_) => (e.soil.tangent_stiffness, 0.0),
                    };
                    let (k, c) = (stiffness.max(0.0) as f32, rate_damping.max(0.0) as f32);
                    let k_soil = k + c / h;
                    let offset = e.soil.desired.normal.max(0.0) as f32 - k * z_e - c * z_prev / h;
                    let numerator = s.stiffness * s.rest_length + damping * l_prev / h
                        - cos * offset
                        + cos * cos * k_soil * l_touch;
                    let denominator = s.stiffness + damping / h + k_soil * cos * cos;
                    ((numerator / denominator - l_touch) * cos).clamp(0.0, r)
                };
            // A wheel meeting the soil starts where its suspension and the
            // soil's law balance at the chassis' pose (a few Newton steps on
            // the law alone); after that the soil's yield is its memory.
            let (z_prev, l_start) = match wheel.sinkage {
                Some(z) => (z, l_prev),
                None => {
                    let mut z = ((l_prev - l_touch) * cos).clamp(0.0, r);
                    for _ in 0..FIRST_CONTACT_ITERATIONS {
                        let Some(e) = evaluate_at(z) else { break };
                        z = newton(&e, z, l_prev, false);
                    }
                    (z, l_touch + z / cos)
                }
            };
            let Some(e) = evaluate_at(z_prev) else {
                return airborne(wheel, spin);
            };
            // A plastic soil resists sinking with its rate resistance too,
            // and does not spring back: a wheel rises out of its sinkage
            // only by rolling onto fresh soil, over its front arc's length.
            let rise_rate = match e.soil.bearing {
                Bearing::Plastic(p) => (h * kinematics.u_forward.abs()
                    / (p.relaxation_length.max(1e-6) as f32))
                    .min(1.0),
                Bearing::Elastic(_) => 1.0,
            };
            let sinking = newton(&e, z_prev, l_start, true);
            let sinkage = if sinking < z_prev {
                z_prev + rise_rate * (sinking - z_prev)
            } else {
                sinking
            };
            let l = (l_touch + sinkage / cos)
                .clamp(l_touch.max(l_min), l_max)
                .min(l_touch + r / cos);
            let d = &e.soil.desired;
            let hold = kinematics.rest(floor);
            let lateral = (e.soil.lateral.abs() as f32).max(hold * e.soil.lateral_capacity as f32);
            let bounds = [
                d.traction.abs() as f32,
                d.compaction.abs() as f32,
                d.residual_torque as f32,
                lateral,
            ];
            (l, l_start, Some(e), bounds)
        }
        None => (l_touch.clamp(l_min, l_max), l_prev, None, [0.0; 4]),
    };
    let suspension_force =
        (s.stiffness * (s.rest_length - l) - s.damping * (l - l_start) / h).clamp(0.0, s.max_force);
    let normal = suspension_force / cos;
    let bounds = match evaluation {
        Some(_) => bounds,
        None => {
            let friction = ground.friction * normal;
            [friction, 0.0, 0.0, friction]
        }
    };
    if !normal.is_finite() || !spin.is_finite() || !l.is_finite() {
        return airborne(wheel, 0.0);
    }
    Some(Touch {
        frame,
        ground_body: ground.body,
        soil: ground.model.is_some(),
        evaluation,
        bounds,
        normal,
        suspension_force,
        spin,
        l,
        sinkage: ((l - l_touch) * cos).clamp(0.0, r),
        max_normal: s.max_force / cos,
    })
}

/// One wheel's rows, on the chassis as it would move under every wheel's
/// normal force, the user's forces and gravity; the force it puts on the
/// chassis.
fn roll(
    wheel: &mut RaycastWheel,
    touch: &Touch,
    chassis_handle: RigidBodyHandle,
    chassis: &Chassis,
    context: &StepContext<'_>,
    bodies: &RigidBodySet,
) -> Push {
    let h = context.dt;
    let floor = context.settings.slip_speed_floor;
    let r = wheel.geometry.radius() as f32;
    let inertia = wheel.inertia;
    let Touch {
        frame,
        ground_body,
        soil,
        evaluation,
        bounds,
        normal,
        suspension_force,
        mut spin,
        l,
        sinkage,
        max_normal,
    } = *touch;
    let ground_velocity = ground_body
        .and_then(|b| bodies.get(b))
        .map_or(Vector::ZERO, |b| b.velocity_at_point(frame.point_ws));
    let v_rows = chassis.predicted_velocity_at(frame.point_ws) - ground_velocity;
    let [
        traction_bound,
        compaction_bound,
        residual_torque,
        lateral_bound,
    ] = bounds;
    // Traction: between the spin and the chassis at the contact point.
    let u_forward = v_rows.dot(frame.forward_ws);
    let inv_forward = chassis.inv_mass_along(frame.forward_ws, frame.point_ws);
    let wheel_inv = r * r / inertia;
    // The traction and the brake act on the same spin: solved together
    // (projected Gauss-Seidel on the two rows), a braked wheel holds the
    // chassis as a locked one, where one pass would let the traction spin
    // the wheel back and the brake stop it after the chassis had slid.
    let (mut traction, mut braking) = (0.0, 0.0);
    for _ in 0..SPIN_ROW_ITERATIONS {
        let braked = spin + h * braking / inertia;
        traction = ((r * braked - u_forward) / (h * (inv_forward + wheel_inv)))
            .clamp(-traction_bound, traction_bound);
        let driven = spin - h * traction * r / inertia;
        braking = stopping(driven, 1.0 / inertia, h, wheel.brake.max(0.0));
    }
    spin += h * (braking - traction * r) / inertia;
    // The residual torque on the spin; a braked wheel's (T_rr against its
    // spin) turns it with its spin, as the body wheels' fixed row does.
    let torque = if residual_torque * spin < 0.0 && (r * spin).abs() > floor {
        -residual_torque
    } else {
        stopping(spin, 1.0 / inertia, h, residual_torque.abs())
    };
    spin += h * torque / inertia;
    // Compaction against the chassis' motion, after the traction's.
    let u_after = u_forward + h * traction * inv_forward;
    let compaction = stopping(u_after, inv_forward, h, compaction_bound);
    let inv_lateral = chassis.inv_mass_along(frame.lateral_ws, frame.point_ws);
    let lateral = stopping(v_rows.dot(frame.lateral_ws), inv_lateral, h, lateral_bound);
    let force = frame.normal_ws * normal
        + frame.forward_ws * (traction + compaction)
        + frame.lateral_ws * lateral;
    let (force, spin) = if force.is_finite() && spin.is_finite() {
        (force, spin)
    } else {
        (Vector::ZERO, 0.0)
    };
    wheel.spin = spin;
    wheel.suspension_length = l;
    wheel.sinkage = soil.then_some(sinkage);
    let component = |desired: f32, bound: f32, applied: f32| ComponentTelemetry {
        desired,
        lower: -bound.abs(),
        upper: bound.abs(),
        applied,
        at_bound: (applied.abs() - bound.abs()).abs() <= 1e-3 * bound.abs().max(1e-3),
    };
    let desired = evaluation.map(|e| e.soil.desired);
    let want = |f: fn(&terramech::GroundReaction) -> f64, otherwise: f32| {
        desired.map_or(otherwise, |d| f(&d) as f32)
    };
    let mut components = [ComponentTelemetry::default(); 5];
    components[ReactionComponent::Normal as usize] = ComponentTelemetry {
        lower: 0.0,
        upper: max_normal,
        ..component(want(|d| d.normal.max(0.0), normal), normal, normal)
    };
    components[ReactionComponent::Traction as usize] =
        component(want(|d| d.traction, traction), traction_bound, traction);
    components[ReactionComponent::Compaction as usize] =
        component(want(|d| d.compaction, 0.0), compaction_bound, -compaction);
    components[ReactionComponent::ResidualTorque as usize] =
        component(want(|d| d.residual_torque, 0.0), residual_torque, -torque);
    components[ReactionComponent::Lateral as usize] = component(
        evaluation.map_or(0.0, |e| e.soil.lateral as f32),
        lateral_bound,
        lateral,
    );
    wheel.telemetry = RaycastWheelTelemetry {
        wheel: WheelTelemetry {
            in_contact: true,
            soil: soil.then_some(frame.soil),
            sinkage,
            slip: evaluation.map_or(0.0, |e| e.slip.ratio as f32),
            slip_angle: evaluation.map_or(0.0, |e| e.slip_angle),
            contact_point_ws: frame.point_ws,
            normal_ws: frame.normal_ws,
            forward_ws: frame.forward_ws,
            mobility_number: evaluation.and_then(|e| e.soil.mobility_number.map(|b| b as f32)),
            // The suspension held at the axle's depth carries more than
            // the soil's law there.
            clamped: soil && sinkage >= r,
            components,
        },
        suspension_length: l,
        suspension_force,
        spin,
    };
    Push {
        pair: ForcePair {
            wheel_body: chassis_handle,
            terrain_body: ground_body.unwrap_or(RigidBodyHandle::invalid()),
        },
        force,
        point: frame.point_ws,
        stops: [
            Stop {
                direction: frame.forward_ws,
                force: compaction,
                bound: compaction_bound,
            },
            Stop {
                direction: frame.lateral_ws,
                force: lateral,
                bound: lateral_bound,
            },
        ],
    }
}
