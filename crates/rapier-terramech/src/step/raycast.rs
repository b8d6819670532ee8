//! The ray-cast wheels' step (see [`crate::vehicle`]): the ground under
//! each wheel, its suspension's equilibrium with the soil, and the rows
//! between the wheels' spins, the soil and the chassis.

use rapier3d::prelude::*;
use terramech::{Bearing, ContactTable, Model};

use super::StepContext;
use super::evaluate::{Inputs, evaluate};
use super::forces::{self, ForcePair, SavedForces};
use super::query::{self, ContactFrame, WheelShape};
use super::rut;
use super::state::Kinematics;
use crate::record::Press;
use crate::telemetry::{ComponentTelemetry, ReactionComponent, WheelTelemetry};
use crate::vehicle::{GroundQuery, RaycastWheel, RaycastWheelTelemetry, SoilVehicle};
use crate::wheel::{ApplicationMode, Regularization};

/// The least cosine between the suspension and the ground's normal that
/// the sinkage is converted with: a wheel hung within 78 degrees of the
/// ground's plane is treated as at 78 degrees, where a sinkage along the
/// normal would take an unbounded suspension travel.
const MIN_SUSPENSION_COS: f32 = 0.2;

/// The shallowest sinkage the soil's law is linearised at, as a fraction
/// of the radius: the law's stiffness vanishes at zero sinkage.
const MIN_LINEARISATION_SINKAGE: f32 = 1e-4;

/// The most projected Gauss-Seidel passes over a vehicle's rows, all its
/// wheels together: a parked car's rows share its weight on a slope as the
/// wheels' capacities allow, where one pass left it creeping.
const MAX_ROW_PASSES: usize = 32;

/// The passes stop once no row's force changes by more than this fraction
/// of the vehicle's normal force in one: the test car parked across a 15
/// degree slope creeps 0.11 mm in 5 s at 2e-4, 0.08 mm at 1e-4 and
/// 0.17 mm at 1e-3 (where an earlier version of the rows crept 1.8 mm);
/// from 1e-4 to 2e-4, `rover_bench` at 10 rovers went from 1.95 to 1.89
/// times Rapier's controller.
const ROW_TOLERANCE: f32 = 2e-4;

/// Projected Gauss-Seidel iterations over a wheel's rows on its spin
/// (traction, brake, residual torque) in each pass: they settle to 1e-3 of
/// their impulse in fewer for every wheel and chassis tried.
const SPIN_ROW_ITERATIONS: usize = 1;

/// The Newton steps that place a wheel meeting the soil: each at least
/// halves the distance to the balance (the stiffness estimate is at most
/// about twice the law's slope).
const FIRST_CONTACT_ITERATIONS: usize = 6;

/// Bisections of the suspension's travel that find where a wheel coming
/// down starts to touch the surface nearest its hub: to a thousandth of
/// the travel.
const TOUCH_BISECTIONS: usize = 10;

/// The ground a wheel's cylinder touches at a hub position.
struct Ground<'a> {
    frame: ContactFrame,
    centre_ws: Vector,
    model: Option<&'a terramech::Model>,
    friction: f32,
    body: Option<RigidBodyHandle>,
}

impl<'a> Ground<'a> {
    /// The ground of `collider` (`frame.soil`), touched as `frame` says by
    /// a wheel centred at `centre_ws`.
    fn new(
        frame: ContactFrame,
        centre_ws: Vector,
        collider: &Collider,
        context: &StepContext<'a>,
    ) -> Self {
        Self {
            frame,
            centre_ws,
            model: context.soils.get(frame.soil),
            friction: collider.friction(),
            body: collider.parent(),
        }
    }
}

/// A wheel on the ground, between its suspension's solve and its rows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch {
    frame: ContactFrame,
    ground_body: Option<RigidBodyHandle>,
    /// Whether the ground is soil.
    soil: bool,
    evaluation: Option<super::evaluate::Evaluation>,
    traction: TractionLaw,
    /// Compaction, residual torque and lateral bounds.
    bounds: [f32; 3],
    /// The lateral row's damping \[N s/m\], 0 for a hard row.
    lateral_damping: f32,
    normal: NormalRow,
    /// The cosine between the suspension and the ground's normal.
    cos: f32,
    /// The suspension's and the soil's stiffness over the step (spring
    /// plus damping over dt) \[N/m\], the soil's infinite where it holds.
    suspension_stiffness: f32,
    soil_stiffness: f32,
    /// The spin after the drive \[rad/s\].
    spin: f32,
    /// The connection point, the suspension's direction and the axle.
    top_ws: Vector,
    direction_ws: Vector,
    axle_ws: Vector,
    /// The suspension's length and the sinkage with the chassis held at
    /// its step-start pose \[m\].
    l: f32,
    sinkage: f32,
    /// The wheel on its soil's record, if the soil keeps one.
    rut: Option<TouchRut>,
}

/// A touching wheel on its soil's record.
#[derive(Debug, Clone, Copy)]
struct TouchRut {
    sample: rut::RutSample,
    law: terramech::UnloadingLaw,
    /// How far the hub moves along the heading in the step \[m\].
    travelled: f32,
}

/// The normal row: the suspension and the soil under it against the
/// chassis' motion along the ground's normal over the step, an implicit
/// spring (a force from the step-start pose alone lets the chassis' roll
/// on a stiff, well-damped suspension grow at 1/60 s).
#[derive(Debug, Clone, Copy)]
struct NormalRow {
    /// The normal force with the chassis held at its step-start pose \[N\].
    start: f32,
    /// What the row holds so far \[N\].
    force: f32,
    /// Its growth per metre the chassis closes on the ground \[N/m\].
    stiffness: f32,
    /// The row's force at a speed v along the normal, every other force
    /// held, is `base` - `slope` v: the spring taken at the step's end.
    base: f32,
    slope: f32,
    /// The most the suspension carries, along the normal \[N\].
    max: f32,
    /// Coulomb's coefficient on rigid ground, whose traction and lateral
    /// bounds follow the normal force.
    friction: Option<f32>,
}

/// The traction against the slip velocity w = r omega - u \[m/s\] (the
/// rim's speed over the ground's, along the heading): on soil the model's
/// traction at the step's start, linearised in w, so that the row solves
/// for the slip the step ends with (a hard row at the step-start traction
/// lets a spin driven by a motor whose torque falls with speed swing
/// between two slips at 1/60 s); on rigid ground Coulomb friction.
#[derive(Debug, Clone, Copy)]
struct TractionLaw {
    /// The slip velocity the law was evaluated at \[m/s\].
    slip_velocity: f32,
    /// The traction there \[N\], along the heading, of the sign of w.
    force: f32,
    /// dF/dw \[N s/m\], >= 0; infinite on rigid ground (a hard row).
    slope: f32,
    /// The most the contact can carry \[N\]: the patch's shear strength on
    /// soil, mu N on rigid ground.
    capacity: f32,
}

impl TractionLaw {
    /// The traction when every other force would leave the slip velocity
    /// at `w_free` and a traction F changes it by -F times the compliance
    /// `gains` were made for: the law at the end-of-step slip (so a steady
    /// wheel's traction is the model's), held between zero and the force
    /// that stops the slip (a row that never reverses the slip it acts on).
    fn solve(&self, w_free: f32, gains: &LawGains) -> f32 {
        let stop = w_free * gains.gain;
        let law = if self.slope.is_finite() {
            gains.damping * (self.force + self.slope * (w_free - self.slip_velocity))
        } else {
            stop
        };
        law.clamp(stop.min(0.0), stop.max(0.0))
            .clamp(-self.capacity, self.capacity)
    }
}

/// What [`TractionLaw::solve`] needs of the compliance a traction meets
/// (the slip velocity's change per newton over the step, > 0): its inverse,
/// and 1 / (1 + slope compliance).
#[derive(Debug, Clone, Copy)]
struct LawGains {
    gain: f32,
    damping: f32,
}

impl LawGains {
    fn new(compliance: f32, slope: f32) -> Self {
        Self {
            gain: 1.0 / compliance,
            damping: 1.0 / (1.0 + slope * compliance),
        }
    }
}

/// The slip velocity step \[m/s\] of the traction's finite difference, as a
/// fraction of the wheel's speed (rim or centre, at least the slip speed
/// floor): one hundredth of a slip ratio.
const TRACTION_SLOPE_STEP: f32 = 0.01;

/// A traction slope is reused while the slip stays within this of where
/// it was taken and the sinkage within [`SLOPE_REUSE_SINKAGE`] of its
/// sinkage (relative): the slope only sets how fast the traction row
/// settles, not where (a steady wheel's traction is the model's at any
/// slope), and a second model evaluation every step cost as much as the
/// first.
const SLOPE_REUSE_SLIP: f64 = 0.02;
const SLOPE_REUSE_SINKAGE: f32 = 0.1;

/// A traction slope, per unit of slip ratio, and where it was taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TractionSlope {
    /// dF/di \[N\].
    per_slip: f32,
    slip: f64,
    sinkage: f32,
    soil: ColliderHandle,
}

/// What a wheel's rows along the ground held when a step's passes ended:
/// the next step starts its passes from them, clamped to its bounds (in
/// `rover_bench`'s fleet the passes fell from 5.5 to 4.9 a step on
/// average, and the cost by 1-2% at 100 rovers and about 8% at 1000).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct HeldRows {
    /// Traction, compaction and lateral force \[N\].
    traction: f32,
    compaction: f32,
    lateral: f32,
    /// Brake and residual torque on the spin \[N m\].
    braking: f32,
    torque: f32,
}

/// One touching wheel's rows and what they have applied so far; its force
/// goes on the chassis (and the reaction on the ground's body).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Push {
    pair: ForcePair,
    point: Vector,
    normal_row: Jacobian,
    forward_row: Jacobian,
    lateral_row: Jacobian,
    /// How a newton on one row changes another's speed over the step
    /// \[m/(N s)\]: the forward and lateral rows' under the normal's, and
    /// the lateral's under the forward's.
    coupling: RowCoupling,
    normal: NormalRow,
    spin: SpinRows,
    /// The compaction along the heading, solved with the traction, and the
    /// lateral row.
    compaction: Bounded,
    lateral: Stop,
}

/// The speed changes one row's force makes along the wheel's other rows
/// (h J_a M^-1 J_b^T).
#[derive(Debug, Clone, Copy)]
struct RowCoupling {
    forward_normal: f32,
    lateral_normal: f32,
    lateral_forward: f32,
}

/// A row's Jacobian on the chassis, a direction at a contact point, and
/// what a unit force along it does over the step.
#[derive(Debug, Clone, Copy)]
struct Jacobian {
    linear: Vector,
    angular: Vector,
    /// h M^-1 J^T: the chassis' velocity change per newton.
    linear_response: Vector,
    angular_response: Vector,
    /// h J M^-1 J^T, the row's speed change per newton \[m/(N s)\], and its
    /// inverse (0 for a chassis that does not move).
    compliance: f32,
    gain: f32,
    /// The ground's speed along the row \[m/s\].
    ground_speed: f32,
}

impl Jacobian {
    fn new(chassis: &Chassis, direction: Vector, point: Vector, ground: Vector, h: f32) -> Self {
        let angular = (point - chassis.com).cross(direction);
        let linear_response = chassis.inv_mass * direction * h;
        let angular_response = (chassis.inv_inertia * angular) * h;
        let compliance = direction.dot(linear_response) + angular.dot(angular_response);
        Self {
            linear: direction,
            angular,
            linear_response,
            angular_response,
            compliance,
            gain: if compliance > 0.0 {
                1.0 / compliance
            } else {
                0.0
            },
            ground_speed: ground.dot(direction),
        }
    }

    /// The chassis' predicted speed along the row over the ground's.
    fn speed(&self, chassis: &Chassis) -> f32 {
        self.linear.dot(chassis.predicted_linvel) + self.angular.dot(chassis.predicted_angvel)
            - self.ground_speed
    }

    fn push(&self, chassis: &mut Chassis, force: f32) {
        chassis.predicted_linvel += self.linear_response * force;
        chassis.predicted_angvel += self.angular_response * force;
    }

    /// The speed change along this row per newton along `other`.
    fn coupling(&self, other: &Jacobian) -> f32 {
        self.linear.dot(other.linear_response) + self.angular.dot(other.angular_response)
    }
}

/// The rows on a wheel's spin and the impulses they hold, as forces and
/// torques over the step.
#[derive(Debug, Clone, Copy)]
struct SpinRows {
    law: TractionLaw,
    /// Traction along the heading \[N\], brake and residual torque on the
    /// spin \[N m\].
    traction: f32,
    braking: f32,
    torque: f32,
    /// The spin after the drive \[rad/s\].
    driven: f32,
    radius: f32,
    /// h / I, the spin's change per newton metre \[rad/(N m s)\], and I / h.
    compliance: f32,
    stiffness: f32,
    /// The traction's [`TractionLaw::solve`] gains through the spin and the
    /// chassis, and through the spin alone (the chassis held along the
    /// heading by the compaction row).
    through_chassis: LawGains,
    spin_only: LawGains,
    /// The brake's torque limit and the residual torque's bound \[N m\].
    brake: f32,
    residual_torque: f32,
}

impl SpinRows {
    /// The spin \[rad/s\] the step ends with under `traction`, `braking`
    /// and `torque`.
    fn spin_with(&self, traction: f32, braking: f32, torque: f32) -> f32 {
        self.driven + self.compliance * (braking + torque - traction * self.radius)
    }
}

/// A row against the chassis' motion along its Jacobian, holding at most
/// `bound` \[N\]: one that stops it (`damping` 0), or a damper of `damping`
/// \[N s/m\] taken at the step's end.
#[derive(Debug, Clone, Copy)]
struct Stop {
    force: f32,
    bound: f32,
    damping: f32,
}

/// A force of at most `bound` \[N\] either way.
#[derive(Debug, Clone, Copy)]
struct Bounded {
    force: f32,
    bound: f32,
}

impl Push {
    /// The force on the chassis \[N\].
    fn force(&self) -> Vector {
        self.normal_row.linear * self.normal.force
            + self.forward_row.linear * (self.spin.traction + self.compaction.force)
            + self.lateral_row.linear * self.lateral.force
    }

    /// What the rows hold \[N\], the torques over the radius.
    fn held(&self) -> [f32; 6] {
        [
            self.normal.force,
            self.spin.traction,
            self.compaction.force,
            self.lateral.force,
            self.spin.braking / self.spin.radius,
            self.spin.torque / self.spin.radius,
        ]
    }

    /// One projected Gauss-Seidel pass over the wheel's rows, each seeing
    /// what every other row of the vehicle holds on `chassis` so far.
    /// Returns the largest change of a force in it \[N\] (torques over the
    /// radius).
    fn relax(&mut self, chassis: &mut Chassis, floor: f32) -> f32 {
        let held = self.held();
        // The three rows share the chassis: their speeds are read once and
        // moved by each other's force changes through the coupling, and
        // the chassis is pushed once at the end.
        let (normal_row, forward_row, lateral_row) =
            (self.normal_row, self.forward_row, self.lateral_row);
        let coupling = self.coupling;
        let mut forward_speed = forward_row.speed(chassis);
        let mut lateral_speed = lateral_row.speed(chassis);
        let j = normal_row;
        let row = &mut self.normal;
        let v_free = j.speed(chassis) - row.force * j.compliance;
        let force = (row.base - row.slope * v_free).clamp(0.0, row.max);
        let normal_change = force - row.force;
        forward_speed += coupling.forward_normal * normal_change;
        lateral_speed += coupling.lateral_normal * normal_change;
        row.force = force;
        if let Some(mu) = row.friction {
            self.spin.law.capacity = mu * force;
            self.lateral.bound = mu * force;
        }
        let j = forward_row;
        let rows = &mut self.spin;
        let compaction = &mut self.compaction;
        let r = rows.radius;
        let old = rows.traction + compaction.force;
        // The traction and the compaction push the chassis along one
        // direction: solved together, as a block, where one after the
        // other they trade force for many passes. Either the compaction
        // holds the chassis (the traction turns the spin alone) or it is
        // at its bound.
        let u_free = forward_speed - old * j.compliance;
        for _ in 0..SPIN_ROW_ITERATIONS {
            let before = rows.spin_with(0.0, rows.braking, rows.torque);
            let held = rows.law.solve(r * before, &rows.spin_only);
            let holding = -u_free * j.gain - held;
            (rows.traction, compaction.force) =
                if j.compliance > 0.0 && holding.abs() <= compaction.bound {
                    (held, holding)
                } else {
                    let force = if j.compliance > 0.0 {
                        holding.signum() * compaction.bound
                    } else {
                        0.0
                    };
                    let w_free = r * before - (u_free + force * j.compliance);
                    (rows.law.solve(w_free, &rows.through_chassis), force)
                };
            let driven = rows.spin_with(rows.traction, 0.0, rows.torque);
            rows.braking = stopping(driven, rows.stiffness, rows.brake);
            // A braked wheel's T_rr (against its spin) turns it with its
            // spin, as the body wheels' fixed row does.
            let turning = rows.spin_with(rows.traction, rows.braking, 0.0);
            let t_rr = rows.residual_torque;
            rows.torque = if t_rr * turning < 0.0 && (r * turning).abs() > floor {
                -t_rr
            } else {
                stopping(turning, rows.stiffness, t_rr.abs())
            };
        }
        let forward_change = rows.traction + compaction.force - old;
        lateral_speed += coupling.lateral_forward * forward_change;
        let (j, stop) = (lateral_row, &mut self.lateral);
        let total = if stop.damping > 0.0 {
            let u_free = lateral_speed - stop.force * j.compliance;
            -stop.damping * u_free / (1.0 + stop.damping * j.compliance)
        } else {
            stop.force + stopping(lateral_speed, j.gain, f32::INFINITY)
        }
        .clamp(-stop.bound, stop.bound);
        let lateral_change = total - stop.force;
        stop.force = total;
        chassis.predicted_linvel += normal_row.linear_response * normal_change
            + forward_row.linear_response * forward_change
            + lateral_row.linear_response * lateral_change;
        chassis.predicted_angvel += normal_row.angular_response * normal_change
            + forward_row.angular_response * forward_change
            + lateral_row.angular_response * lateral_change;
        held.iter()
            .zip(self.held())
            .map(|(b, a)| (a - b).abs())
            .fold(0.0, f32::max)
    }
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
}

/// The force (or torque) that brings a speed `u` to rest over the step
/// through `gain` (1 / (h M^-1), 0 for what cannot move), held to
/// +-`bound`: a row that can stop the motion it acts on and never reverse
/// it.
fn stopping(u: f32, gain: f32, bound: f32) -> f32 {
    (-u * gain).clamp(-bound, bound)
}

/// Computes every wheel of `vehicle` for a Rapier step of `context.dt`,
/// writing its state and telemetry, and queues its forces on the chassis.
pub(crate) fn pre_step(
    vehicle: &mut SoilVehicle,
    context: &StepContext<'_>,
    queries: &QueryPipeline<'_>,
    tables: &mut Vec<ContactTable>,
    touches: &mut Vec<Option<Touch>>,
    pushes: &mut Vec<Push>,
    presses: &mut Vec<(ColliderHandle, Press)>,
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
        touches.push(suspend(wheel, &chassis, context, queries, tables));
    }
    // The rows see the chassis as every wheel's normal force moves it in
    // the step too (a braked car pitching back on its springs must not
    // slide its wheels).
    for touch in touches.iter().flatten() {
        chassis.push(
            touch.frame.normal_ws * touch.normal.force,
            touch.frame.point_ws,
            h,
        );
    }
    // Wheel after wheel, each row sees what the rows before it did to the
    // chassis (Gauss-Seidel), over all the wheels together.
    let first = pushes.len();
    for (wheel, touch) in vehicle.wheels.iter().zip(touches.iter()) {
        if let Some(touch) = touch {
            pushes.push(rows(
                wheel,
                touch,
                vehicle.chassis,
                &chassis,
                queries.bodies,
                h,
            ));
        }
    }
    // The rows start from what they held at the last step's end.
    for push in &pushes[first..] {
        push.forward_row
            .push(&mut chassis, push.spin.traction + push.compaction.force);
        push.lateral_row.push(&mut chassis, push.lateral.force);
    }
    let floor = context.settings.slip_speed_floor;
    let tolerance = ROW_TOLERANCE * pushes[first..].iter().map(|p| p.normal.start).sum::<f32>();
    for _ in 0..MAX_ROW_PASSES {
        let mut change = 0.0f32;
        for push in &mut pushes[first..] {
            change = change.max(push.relax(&mut chassis, floor));
        }
        if change <= tolerance {
            break;
        }
    }
    let mut solved = pushes[first..].iter_mut();
    for (wheel, touch) in vehicle.wheels.iter_mut().zip(touches.iter()) {
        if let Some(touch) = touch
            && let Some(push) = solved.next()
        {
            finish(wheel, touch, push, presses);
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
    // A vehicle's wheels on one ground push the same two bodies: their
    // forces go on as one force and torque about the first wheel's point,
    // saving and restoring the bodies' forces once.
    let mut pending: Option<(ForcePair, Vector, Vector, Vector)> = None;
    for push in pushes.drain(..) {
        let force = push.force();
        match &mut pending {
            Some((pair, point, sum, torque)) if *pair == push.pair => {
                *sum += force;
                *torque += (push.point - *point).cross(force);
            }
            _ => {
                if let Some((pair, point, sum, torque)) = pending {
                    forces::apply(saved, bodies, pair, sum, point, torque);
                }
                pending = Some((push.pair, push.point, force, Vector::ZERO));
            }
        }
    }
    if let Some((pair, point, sum, torque)) = pending {
        forces::apply(saved, bodies, pair, sum, point, torque);
    }
}

/// The ground a ray along the suspension meets ([`GroundQuery::Ray`]), as
/// Rapier's ray-cast controller finds it, and the wheel's contact with the
/// hit's plane at the first of the suspension `lengths` at which it
/// touches it. None when the ray meets nothing, starts inside what it
/// meets (a chassis sunk into the ground) or meets a plane the wheel does
/// not reach, for [`ground_at`]'s search around the hub.
fn ground_along<'a>(
    top_ws: Vector,
    direction_ws: Vector,
    lengths: [f32; 2],
    axle_ws: Vector,
    shape: WheelShape,
    context: &StepContext<'a>,
    queries: &QueryPipeline<'_>,
) -> Option<Ground<'a>> {
    let ray = Ray::new(top_ws, direction_ws);
    let reach = lengths[1] + shape.reach();
    let (handle, hit) = queries.cast_ray_and_get_normal(&ray, reach, true)?;
    let length = hit.normal.length();
    // A degenerate normal (NaN or zero) is no plane to stand on.
    if hit.time_of_impact <= 0.0 || !length.is_normal() {
        return None;
    }
    let normal = hit.normal / length;
    let normal_ws = if normal.dot(direction_ws) > 0.0 {
        -normal
    } else {
        normal
    };
    let point = ray.point_at(hit.time_of_impact);
    let collider = queries.colliders.get(handle)?;
    lengths.into_iter().find_map(|l| {
        let centre_ws = top_ws + direction_ws * l;
        let height = (centre_ws - point).dot(normal_ws);
        let frame = query::frame_on_plane(handle, normal_ws, height, centre_ws, axle_ws, shape)?;
        Some(Ground::new(frame, centre_ws, collider, context))
    })
}

/// The ground a wheel's cylinder touches at a hub position, from the
/// surface nearest the hub ([`GroundQuery::Cylinder`]).
fn ground_at<'a>(
    centre_ws: Vector,
    axle_ws: Vector,
    shape: WheelShape,
    context: &StepContext<'a>,
    queries: &QueryPipeline<'_>,
) -> Option<Ground<'a>> {
    let aabb = shape.aabb(centre_ws);
    let mut best: Option<(ContactFrame, ColliderHandle)> = None;
    let consider = |best: &mut Option<_>, handle: ColliderHandle, collider: &Collider| {
        let pose = query::collider_pose_ws(collider, queries.bodies);
        if let Some(frame) = query::contact_with(handle, collider, &pose, centre_ws, axle_ws, shape)
            && best.as_ref().is_none_or(|(b, _)| query::deeper(&frame, b))
        {
            *best = Some((frame, handle));
        }
    };
    for (handle, collider) in queries.intersect_aabb_conservative(aabb) {
        consider(&mut best, handle, collider);
    }
    if best.is_none() {
        // A world not yet stepped (or a vehicle just moved over new
        // ground) has colliders the broad phase does not hold yet: without
        // this, a car spawned on the ground spends its first step in the
        // air, its wheels spun up by the drive.
        for (handle, _) in query::soils_near(context.soils, queries.colliders, queries.bodies, aabb)
        {
            if let Some(collider) = queries.colliders.get(handle) {
                consider(&mut best, handle, collider);
            }
        }
    }
    let (frame, handle) = best?;
    let collider = queries.colliders.get(handle)?;
    Some(Ground::new(frame, centre_ws, collider, context))
}

/// The table of `soil` for `wheel` among `tables`: the one the wheel
/// holds, one another wheel made, or a new one. Tables are kept for the
/// plugin's life: one per soil and wheel size met.
fn table_for<'t>(
    tables: &'t mut Vec<ContactTable>,
    held: &mut Option<usize>,
    soil: &terramech::WongReeceSoil,
    wheel: &terramech::Wheel,
) -> &'t mut ContactTable {
    let index = match held.filter(|&k| tables.get(k).is_some_and(|t| t.is_for(soil, wheel))) {
        Some(k) => k,
        None => match tables.iter().position(|t| t.is_for(soil, wheel)) {
            Some(k) => k,
            None => {
                tables.push(ContactTable::new(*soil, *wheel));
                tables.len() - 1
            }
        },
    };
    *held = Some(index);
    &mut tables[index]
}

/// The soil's stiffness and rate resistance \[N/m, N s/m\] at the sinkage
/// `e` was evaluated at, for a wheel sinking (`plastic`, with the rate) or
/// placed quasi-statically.
fn bearing_law(e: &super::evaluate::Evaluation, plastic: bool) -> (f32, f32) {
    let (stiffness, rate_damping) = match e.soil.bearing {
        Bearing::Plastic(p) if plastic => (p.stiffness, p.rate_damping),
        Bearing::Plastic(p) => (p.stiffness, 0.0),
        Bearing::Elastic(_) => (e.soil.tangent_stiffness, 0.0),
    };
    (stiffness.max(0.0) as f32, rate_damping.max(0.0) as f32)
}

/// One wheel's ground and suspension: where it touches and what its
/// suspension carries there; None (its state written) when it touches
/// nothing.
fn suspend(
    wheel: &mut RaycastWheel,
    chassis: &Chassis,
    context: &StepContext<'_>,
    queries: &QueryPipeline<'_>,
    tables: &mut Vec<ContactTable>,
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
    let brake = |spin: f32| spin + h * stopping(spin, inertia / h, wheel.brake.max(0.0)) / inertia;
    let airborne = |wheel: &mut RaycastWheel, spin: f32| {
        // A non-finite control (a NaN torque) stops the wheel, never the
        // world.
        let spin = if spin.is_finite() { spin } else { 0.0 };
        wheel.spin = spin;
        wheel.suspension_length = l_free;
        wheel.sinkage = None;
        wheel.held = None;
        wheel.normal_before = None;
        wheel.floor_before = None;
        wheel.telemetry = RaycastWheelTelemetry {
            suspension_length: l_free,
            spin,
            hub_ws: top_ws + direction_ws * l_free,
            axle_ws,
            ..RaycastWheelTelemetry::default()
        };
        None
    };
    let cylinder = || {
        let at = |l: f32| ground_at(top_ws + direction_ws * l, axle_ws, shape, context, queries);
        at(l_prev).or_else(|| {
            // Touching at full travel but not at the last length: the
            // nearest surface's plane, found that deep, does not say where
            // the wheel meets an edge (a gap's, a kerb's), so the length at
            // which it starts to touch is bracketed first.
            let (mut free, mut touching) = (l_prev, (l_max, at(l_max)?));
            for _ in 0..TOUCH_BISECTIONS {
                let l = 0.5 * (free + touching.0);
                match at(l) {
                    Some(ground) => touching = (l, ground),
                    None => free = l,
                }
            }
            Some(touching.1)
        })
    };
    let ground = match wheel.ground_query {
        GroundQuery::Ray => ground_along(
            top_ws,
            direction_ws,
            [l_prev, l_max],
            axle_ws,
            shape,
            context,
            queries,
        )
        .or_else(cylinder),
        GroundQuery::Cylinder => cylinder(),
    };
    let Some(ground) = ground else {
        return airborne(wheel, brake(spin));
    };
    let frame = ground.frame;
    let cos = (-direction_ws.dot(frame.normal_ws)).max(MIN_SUSPENSION_COS);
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
    wheel.travel = rut::travel_sign(u_centre, floor, wheel.travel);
    // On a soil that remembers, the surface is the rut's floor and the
    // wheel's sinkage is remembered from the collider's surface.
    let rut = ground.model.and_then(|model| {
        let sample = rut::read(
            context.soils,
            queries.colliders,
            queries.bodies,
            &frame,
            wheel.travel,
            shape,
            wheel.floor_before.map(|floor| (floor, u_centre * h)),
        )?;
        Some(TouchRut {
            sample,
            law: model.unloading_law(&wheel.geometry, 0.0)?,
            travelled: u_centre * h,
        })
    });
    let rut_depth = rut.map_or(0.0, |t| t.sample.depth);
    let l_query = (ground.centre_ws - top_ws).dot(direction_ws);
    let l_touch = l_query - (frame.sinkage - rut_depth) / cos;
    if l_free <= l_touch {
        return airborne(wheel, brake(spin));
    }
    // The suspension's length where it carries what the ground bears, and
    // the bounds of the rows along the ground.
    let (l, l_start, evaluation, traction, mut bounds, lateral_damping, soil_stiffness) =
        match ground.model {
            Some(model) => {
                let mut table = match model {
                    Model::WongReece(soil) if wheel.tabulated => {
                        Some(table_for(tables, &mut wheel.table, soil, &wheel.geometry))
                    }
                    _ => None,
                };
                let mut evaluate_with = |kinematics: Kinematics, sinkage: f32| {
                    evaluate(
                        &Inputs {
                            model,
                            geometry: &wheel.geometry,
                            mode: ApplicationMode::Implicit,
                            regularization: Regularization::NONE,
                            sinkage: sinkage.clamp(MIN_LINEARISATION_SINKAGE * r, r),
                            rut_depth,
                            kinematics,
                            slip_speed_floor: floor,
                            substep_dt: h,
                            gravity: context.gravity,
                        },
                        table.as_deref_mut(),
                    )
                };
                let mut evaluate_at = |sinkage: f32| evaluate_with(kinematics, sinkage);
                // Newton on spring(l) = cos F(z), z = (l - l_touch) cos and
                // F(z) = F_n(z_e) + k (z - z_e) + c (z - z_prev) / h, from the
                // sinkage z_e the law was evaluated at: with the law's upper
                // stiffness estimate it never overshoots the equilibrium.
                let newton =
                    |e: &super::evaluate::Evaluation, z_prev: f32, l_prev: f32, plastic: bool| {
                        // Placing a wheel is quasi-static: no rate in the suspension.
                        let damping = if plastic { s.damping } else { 0.0 };
                        let z_e = e.sinkage;
                        let (k, c) = bearing_law(e, plastic);
                        let k_soil = k + c / h;
                        let offset =
                            e.soil.desired.normal.max(0.0) as f32 - k * z_e - c * z_prev / h;
                        let numerator = s.stiffness * s.rest_length + damping * l_prev / h
                            - cos * offset
                            + cos * cos * k_soil * l_touch;
                        let denominator = s.stiffness + damping / h + k_soil * cos * cos;
                        ((numerator / denominator - l_touch) * cos).clamp(0.0, r)
                    };
                // A wheel meeting the soil starts where its suspension and the
                // soil's law balance at the chassis' pose (a few Newton steps on
                // the law alone); after that the soil's yield is its memory.
                let (z_prev, l_start) =
                    match wheel.sinkage.map(|z| z - rut_depth).filter(|&z| z > 0.0) {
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
                // A soil that yields gives under more load at its stiffness and
                // rate resistance; one that holds is rigid to the chassis.
                let (sinkage, soil_stiffness) = if sinking < z_prev {
                    (z_prev + rise_rate * (sinking - z_prev), f32::INFINITY)
                } else {
                    let (k, c) = bearing_law(&e, true);
                    (sinking, k + c / h)
                };
                let l = (l_touch + sinkage / cos)
                    .clamp(l_touch.max(l_min), l_max)
                    .min(l_touch + r / cos);
                let d = &e.soil.desired;
                let hold = kinematics.rest(floor);
                let capacity = e.soil.lateral_capacity as f32;
                // At rest a hard row holds up to the patch's capacity (a car
                // parks on a side slope); moving, the paper's eq. 17 as the body
                // wheels' default lateral row: a damper giving the model's force
                // at the slip angle, up to the capacity, so a skid-steered
                // vehicle's wheels slide sideways as the model says.
                let (lateral, lateral_damping) = if hold == 0.0 {
                    let u = kinematics
                        .u_rim_lateral
                        .abs()
                        .max(context.settings.regularization_speed_floor);
                    (capacity, e.soil.lateral.abs() as f32 / u)
                } else {
                    ((e.soil.lateral.abs() as f32).max(hold * capacity), 0.0)
                };
                // The traction's slope from a second evaluation, the slip
                // velocity moved away from zero slip by the rim.
                let slip_velocity = -kinematics.u_traction;
                let signed = |w: f32, traction: f64| w.signum() * traction.abs() as f32;
                let speed = kinematics
                    .u_forward
                    .abs()
                    .max(kinematics.rim_speed().abs())
                    .max(floor);
                let force = signed(slip_velocity, d.traction);
                let near = |c: &TractionSlope| {
                    c.soil == frame.soil
                        && (c.slip - e.slip.ratio).abs() <= SLOPE_REUSE_SLIP
                        && (c.sinkage - z_prev).abs() <= SLOPE_REUSE_SINKAGE * c.sinkage
                };
                let per_slip = match wheel.traction_slope.filter(near) {
                    Some(cached) => cached.per_slip,
                    None => {
                        let dw = TRACTION_SLOPE_STEP
                            * speed
                            * if slip_velocity < 0.0 { -1.0 } else { 1.0 };
                        let moved = Kinematics {
                            u_traction: kinematics.u_traction - dw,
                            spin: kinematics.spin + dw / r,
                            ..kinematics
                        };
                        let per_slip = evaluate_with(moved, z_prev).map_or(0.0, |m| {
                            ((signed(slip_velocity + dw, m.soil.desired.traction) - force) / dw
                                * speed)
                                .max(0.0)
                        });
                        wheel.traction_slope = Some(TractionSlope {
                            per_slip,
                            slip: e.slip.ratio,
                            sinkage: z_prev,
                            soil: frame.soil,
                        });
                        per_slip
                    }
                };
                let slope = per_slip / speed;
                let traction = TractionLaw {
                    slip_velocity,
                    force,
                    slope,
                    capacity,
                };
                let bounds = [d.compaction.abs() as f32, d.residual_torque as f32, lateral];
                (
                    l,
                    l_start,
                    Some(e),
                    traction,
                    bounds,
                    lateral_damping,
                    soil_stiffness,
                )
            }
            None => (
                l_touch.clamp(l_min, l_max),
                l_prev,
                None,
                TractionLaw {
                    slip_velocity: 0.0,
                    force: 0.0,
                    slope: f32::INFINITY,
                    capacity: 0.0,
                },
                [0.0; 3],
                0.0,
                f32::INFINITY,
            ),
        };
    let suspension_force =
        (s.stiffness * (s.rest_length - l) - s.damping * (l - l_start) / h).clamp(0.0, s.max_force);
    let normal = suspension_force / cos;
    if let (Some(e), Some([law, applied])) = (&evaluation, wheel.normal_before) {
        bounds[0] *= super::rows::carried(e, law, applied) as f32;
    }
    let friction = evaluation.is_none().then_some(ground.friction);
    // The suspension's force against the chassis' motion along the
    // normal over the step: its spring and damper in series with the soil.
    let suspension_stiffness = s.stiffness + s.damping / h;
    let stack = 1.0 / (1.0 / suspension_stiffness + 1.0 / soil_stiffness);
    let normal_row = NormalRow {
        start: normal,
        force: normal,
        stiffness: stack / (cos * cos),
        base: 0.0,
        slope: 0.0,
        max: s.max_force / cos,
        friction,
    };
    if !normal.is_finite()
        || !spin.is_finite()
        || !l.is_finite()
        || !normal_row.stiffness.is_finite()
    {
        return airborne(wheel, 0.0);
    }
    Some(Touch {
        frame,
        ground_body: ground.body,
        soil: ground.model.is_some(),
        evaluation,
        traction,
        bounds,
        lateral_damping,
        normal: normal_row,
        cos,
        suspension_stiffness,
        soil_stiffness,
        spin,
        top_ws,
        direction_ws,
        axle_ws,
        l,
        sinkage: ((l - l_touch) * cos).clamp(0.0, r),
        rut,
    })
}

/// A touching wheel's rows on `chassis` over a step of `h`, none of them
/// holding anything yet but the normal force.
fn rows(
    wheel: &RaycastWheel,
    touch: &Touch,
    chassis_handle: RigidBodyHandle,
    chassis: &Chassis,
    bodies: &RigidBodySet,
    h: f32,
) -> Push {
    let frame = touch.frame;
    let [compaction_bound, residual_torque, lateral_bound] = touch.bounds;
    let ground = touch
        .ground_body
        .and_then(|b| bodies.get(b))
        .map_or(Vector::ZERO, |b| b.velocity_at_point(frame.point_ws));
    let row = |direction: Vector| Jacobian::new(chassis, direction, frame.point_ws, ground, h);
    let (normal_row, forward_row, lateral_row) = (
        row(frame.normal_ws),
        row(frame.forward_ws),
        row(frame.lateral_ws),
    );
    // F = (F_start - S h v_free) / (1 + S h^2 J M^-1 J^T).
    let mut normal = touch.normal;
    let damping = 1.0 / (1.0 + normal.stiffness * h * normal_row.compliance);
    normal.base = damping * normal.start;
    normal.slope = damping * normal.stiffness * h;
    let r = wheel.geometry.radius() as f32;
    let compliance = h / wheel.inertia;
    let spin_compliance = r * r * compliance;
    let law = touch.traction;
    let held = wheel.held.unwrap_or_default();
    let capacity = normal.friction.map_or(law.capacity, |mu| mu * normal.start);
    let clamp = |force: f32, bound: f32| force.clamp(-bound.abs(), bound.abs());
    Push {
        pair: ForcePair {
            wheel_body: chassis_handle,
            terrain_body: touch.ground_body.unwrap_or(RigidBodyHandle::invalid()),
        },
        point: frame.point_ws,
        normal_row,
        forward_row,
        lateral_row,
        coupling: RowCoupling {
            forward_normal: forward_row.coupling(&normal_row),
            lateral_normal: lateral_row.coupling(&normal_row),
            lateral_forward: lateral_row.coupling(&forward_row),
        },
        normal,
        spin: SpinRows {
            law,
            traction: clamp(held.traction, capacity),
            braking: clamp(held.braking, wheel.brake.max(0.0)),
            torque: clamp(held.torque, residual_torque),
            driven: touch.spin,
            radius: r,
            compliance,
            stiffness: wheel.inertia / h,
            through_chassis: LawGains::new(forward_row.compliance + spin_compliance, law.slope),
            spin_only: LawGains::new(spin_compliance, law.slope),
            brake: wheel.brake.max(0.0),
            residual_torque,
        },
        compaction: Bounded {
            force: clamp(held.compaction, compaction_bound),
            bound: compaction_bound,
        },
        lateral: Stop {
            force: clamp(held.lateral, lateral_bound),
            bound: lateral_bound,
            damping: touch.lateral_damping,
        },
    }
}

/// Writes a wheel's state and telemetry from its solved rows; rows that
/// came out non-finite apply nothing and stop the wheel.
fn finish(
    wheel: &mut RaycastWheel,
    touch: &Touch,
    push: &mut Push,
    presses: &mut Vec<(ColliderHandle, Press)>,
) {
    let Touch {
        frame,
        soil,
        evaluation,

        bounds: [compaction_bound, residual_torque, _],
        cos,
        suspension_stiffness,
        soil_stiffness,
        top_ws,
        direction_ws,
        axle_ws,
        l,
        sinkage,
        rut,
        ..
    } = *touch;
    let rows = push.spin;
    let spin = rows.spin_with(rows.traction, rows.braking, rows.torque);
    if !push.force().is_finite() || !spin.is_finite() {
        push.normal.force = 0.0;
        push.spin.traction = 0.0;
        push.compaction.force = 0.0;
        push.lateral.force = 0.0;
    }
    // What the chassis' motion added to the normal force compressed the
    // suspension and sank the wheel, in proportion to their compliances.
    let row = push.normal;
    let (normal, lateral_bound, law) = (row.force, push.lateral.bound, push.spin.law);
    let added = normal - row.start;
    let s = wheel.suspension;
    let l = (l - added * cos / suspension_stiffness)
        .clamp(s.rest_length - s.travel, s.rest_length + s.travel);
    let sinkage = (sinkage + added / soil_stiffness).clamp(0.0, rows.radius);
    let suspension_force = normal * cos;
    let spin = if spin.is_finite() { spin } else { 0.0 };
    let (traction, torque) = (push.spin.traction, push.spin.torque);
    let (compaction, lateral) = (push.compaction.force, push.lateral.force);
    wheel.spin = spin;
    wheel.suspension_length = l;
    let rut_depth = rut.map_or(0.0, |t| t.sample.depth);
    let total_sinkage = sinkage + rut_depth;
    wheel.sinkage = soil.then_some(total_sinkage);
    wheel.normal_before = evaluation.map(|e| [e.soil.desired.normal.max(0.0) as f32, normal]);
    wheel.floor_before = soil.then_some(rut_depth);
    if let Some(t) = rut {
        let half_width = 0.5 * wheel.geometry.width() as f32;
        let press = t
            .sample
            .press(&t.law, total_sinkage, t.travelled, half_width);
        presses.push((frame.soil, press));
    }
    wheel.held = Some(HeldRows {
        traction,
        compaction,
        lateral,
        braking: push.spin.braking,
        torque,
    });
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
        upper: row.max,
        ..component(want(|d| d.normal.max(0.0), normal), normal, normal)
    };
    components[ReactionComponent::Traction as usize] =
        component(want(|d| d.traction, traction), law.capacity, traction);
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
            sinkage: total_sinkage,
            rut_depth,
            slip: evaluation.map_or(0.0, |e| e.slip.ratio as f32),
            slip_angle: evaluation.map_or(0.0, |e| e.slip_angle),
            contact_point_ws: frame.point_ws,
            normal_ws: frame.normal_ws,
            forward_ws: frame.forward_ws,
            mobility_number: evaluation.and_then(|e| e.soil.mobility_number.map(|b| b as f32)),
            // The suspension held at the axle's depth carries more than
            // the soil's law there; the depth is (l - l_touch) cos, held to
            // r, which rounds to within a few f32 ulps of it.
            clamped: soil && sinkage >= rows.radius * (1.0 - 8.0 * f32::EPSILON),
            components,
        },
        suspension_length: l,
        suspension_force,
        spin,
        hub_ws: top_ws + direction_ws * l,
        axle_ws,
    };
}
