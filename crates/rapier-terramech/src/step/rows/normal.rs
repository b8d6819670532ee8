//! The normal row and its yield: the soil's bearing as a bounded row, held
//! to what carried the wheel in the step before, and what a plastic soil
//! has yielded to.

use terramech::{Bearing, PlasticBearing};

use super::Row;
use crate::step::evaluate::Evaluation;
use crate::step::state::Kinematics;

/// How much the normal rows' bound may exceed the normal force the solver
/// applied in the step before. A bound far above the force a step uses
/// leaves the offset's residual (see [`capped`]), which raises the applied
/// force and with it the next bound: with a bound of g F, offset g F / 2,
/// a solve that cancels only a fraction a of the offset's excess applies
/// W + (1 - a)(g F / 2 - W) under a load W, which settles at W for every
/// a in (0, 1] only if g <= 2.
pub(super) const NORMAL_CAP_GROWTH: f32 = 2.0;

/// The growth of the bound after a step that applied all of it: the load
/// is more than the bound let through (a vehicle set down, a landing), the
/// residual above cannot feed itself, and the bound catches up with the
/// load in a few steps instead of letting the soil yield for many.
pub(super) const NORMAL_CAP_GROWTH_AT_BOUND: f32 = 8.0;

/// The time over which a hard normal row drives a wheel back out of sinkage
/// the soil did not yield to, in solver substeps: the residual of a solve
/// is removed over a few substeps, as Rapier removes a contact's
/// penetration, and no faster, since a correction within one substep asks
/// the few iterations for an impulse they do not deliver either (one
/// substep launched the rover on a nearly rigid soil by 19 mm).
pub(super) const YIELD_CORRECTION_SUBSTEPS: f32 = 4.0;

/// Below this forward speed \[m/s\] a wheel counts as at rest for the
/// plastic normal row, which is then hard: a creep of a centimetre per
/// second brings no fresh soil under the front arc worth climbing onto
/// within a step, and the rolling damping k l / v grows without bound as v
/// goes to zero.
pub(super) const MIN_ROLLING_SPEED: f32 = 1e-2;

/// What the wheel did in the step before (zeros off the soil), and the
/// world's gravity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PreviousStep {
    /// The normal force the soil applied \[N\].
    pub normal: f32,
    /// The normal force of the soil's law at its start \[N\].
    pub law_normal: f32,
    /// Whether that force sat at its bound.
    pub normal_at_bound: bool,
    /// The sinkage at its start \[m\].
    pub sinkage: f32,
    /// Its length \[s\].
    pub dt: f32,
    /// The magnitude of the world's gravity \[m/s^2\].
    pub gravity: f32,
    /// What the soil under the wheel had yielded to.
    pub memory: YieldMemory,
}

/// What a plastic soil under a wheel at rest has yielded to.
///
/// The rate resistance makes the soil viscoplastic: under a force F above
/// the static bearing F_n(z_y) of the sinkage z_y it has yielded to, it
/// yields at dz_y/dt = (F - F_n(z_y)) / (R b l + k dt), the rate law of
/// Chrono's SCM damping R read for the yield (k dt takes the yield's
/// position at the step's end, as an implicit spring's is). The yield is
/// integrated from the force the solver applied, not read from where the
/// wheel went: a hard row below its bound holds the wheel exactly in the
/// step's solution, so sinkage beyond z_y is the residual of a solve that
/// did not converge (a light wheel under a heavy body whose joint the few
/// iterations do not resolve: the wheel is held while the body falls on
/// it, and the joint's correction pushes the wheel in a step later), or of
/// a bound held below the soil's by [`NORMAL_CAP_GROWTH`]. The row drives
/// that sinkage back out ([`plastic_row`]), and the wheel's sinkage at
/// rest is the soil law's, whatever the solver's iterations.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct YieldMemory {
    /// The sinkage z_y the soil yielded to \[m\].
    pub yield_sinkage: f32,
    /// Whether the step's normal row was a plastic soil's hard row; after
    /// any other (rolling, elastic, off the soil) the wheel's sinkage is
    /// the soil's.
    pub hard: bool,
}

impl YieldMemory {
    /// The memory with its sinkage moved by `by` \[m\] (a rut's depth, to
    /// or from the collider's surface), held at 0.
    pub(crate) fn shifted(self, by: f32) -> Self {
        Self {
            yield_sinkage: (self.yield_sinkage + by).max(0.0),
            ..self
        }
    }
}

impl PreviousStep {
    /// The sinkage the soil has yielded to, now that the wheel is at
    /// `sinkage` \[m\] on a soil whose law there is `bearing`: what it had
    /// yielded to, and as much again as the step's force drove it to yield
    /// ([`YieldMemory`]), no deeper than the wheel. A wheel that was not
    /// on a hard row keeps its sinkage: nothing tells a wheel placed in the
    /// soil from one that sank into it (`tests/rolling.rs` digs the paper's
    /// wheel in at twice its static sinkage, and it stays).
    fn yield_sinkage(&self, sinkage: f32, bearing: &Bearing) -> f32 {
        let Bearing::Plastic(p) = bearing else {
            return sinkage;
        };
        if self.sinkage <= 0.0 || !self.memory.hard || sinkage <= 0.0 {
            return sinkage;
        }
        let z = f64::from(sinkage);
        let held = f64::from(self.memory.yield_sinkage).min(z);
        // F_n grows as z^(n + 1/2) at shallow sinkage; the residual is a
        // small part of it, over which the power law is the model's (in
        // f32, as the rows are: half the cost of f64's). A wheel with no
        // residual (most steps at rest) needs no power.
        let bearing_held = if held < z {
            p.force * f64::from((held as f32 / sinkage).powf(p.exponent as f32))
        } else {
            p.force
        };
        let resistance = p.rate_damping + p.stiffness * f64::from(self.dt);
        let excess = (f64::from(self.normal) - bearing_held).max(0.0);
        let yielded = held + excess / resistance * f64::from(self.dt);
        if yielded.is_finite() {
            yielded.min(z) as f32
        } else {
            sinkage
        }
    }
}

/// The normal row of a wheel on `e`'s soil, held to what the step before
/// carried, and what the soil yielded to.
pub(crate) fn normal_row(
    e: &Evaluation,
    k: &Kinematics,
    substep_dt: f32,
    previous: &PreviousStep,
) -> (Row, YieldMemory) {
    let yield_sinkage = previous.yield_sinkage(e.sinkage, &e.soil.bearing);
    let bearing = match e.soil.bearing {
        Bearing::Elastic(e) => Row {
            lower: 0.0,
            upper: e.upper as f32,
            damping: e.damping as f32,
            target: e.rest_speed as f32,
        },
        Bearing::Plastic(plastic) => {
            plastic_row(&plastic, e.sinkage, yield_sinkage, k, substep_dt, previous)
        }
    };
    let memory = YieldMemory {
        yield_sinkage,
        hard: matches!(e.soil.bearing, Bearing::Plastic(_)) && bearing.damping == 0.0,
    };
    let growth = if previous.normal_at_bound {
        NORMAL_CAP_GROWTH_AT_BOUND
    } else {
        NORMAL_CAP_GROWTH
    };
    let cap = growth * previous.normal.max(0.0)
        + k.mass * (previous.gravity + (-k.u_normal).max(0.0) / substep_dt);
    (capped(bearing, cap), memory)
}

/// The normal row of a plastic soil. With u the normal velocity at the
/// step's end and s the speed the sinkage grew at over the step before, the
/// force on the wheel is F(u) = F_n - D u clamped to [0, F_n + (c + k h) s]:
///
/// - a wheel at rest is held (D infinite, a hard row) with up to F_n plus
///   the rate resistance c s and k h s, the rise of F_n over a step's
///   sinkage at that speed (the yield's position taken at the step's end,
///   as an implicit spring's is), and yields under more;
/// - a wheel rolling at forward speed v meets fresh soil under its front
///   arc, so D = k l / v + k h: deeper than the sinkage z_e where F_n
///   carries its load F, the wheel climbs at u = (F_n - F) / D, about
///   v (z - z_e) / l, leaving its rut over the relaxation length l, and
///   k h keeps the climb implicit in the position at large steps.
///
/// A wheel at rest deeper than `yield_sinkage`, the sinkage the soil
/// yielded to ([`YieldMemory`]), is driven back up to it over
/// [`YIELD_CORRECTION_SUBSTEPS`]: with a hard row the target velocity is
/// that rise.
///
/// The sinking speed is read from the sinkage, not from the velocity Rapier
/// reports after a step, which is not always the one that moved the bodies
/// (with joints, the solver's velocity pass after the position update can
/// leave a body reporting a speed at which it does not move): a bound from
/// it held wheels that were not sinking.
///
/// At a steady sinkage the force is F_n whatever D is, so the steady state
/// is the model's, with no memory of how the wheel got there.
pub(super) fn plastic_row(
    p: &PlasticBearing,
    sinkage: f32,
    yield_sinkage: f32,
    k: &Kinematics,
    substep_dt: f32,
    previous: &PreviousStep,
) -> Row {
    let h = f64::from(substep_dt);
    let implicit = p.stiffness * h;
    let sinking = if previous.sinkage <= 0.0 {
        // Touching down: no sinkage to read a speed from yet, and the
        // approach speed is the wheel's own.
        f64::from(-k.u_normal).max(0.0)
    } else if previous.dt > 0.0 {
        f64::from((sinkage - previous.sinkage).max(0.0)) / f64::from(previous.dt)
    } else {
        0.0
    };
    let upper = (p.force + (p.rate_damping + implicit) * sinking) as f32;
    let speed = k.u_forward.abs();
    let rolling = if speed > MIN_ROLLING_SPEED {
        p.stiffness * p.relaxation_length / f64::from(speed)
    } else {
        0.0
    };
    let damping = rolling + implicit;
    if rolling > 0.0 && (damping as f32).is_finite() {
        Row {
            lower: 0.0,
            upper,
            damping: damping as f32,
            target: (p.force / damping) as f32,
        }
    } else {
        Row {
            lower: 0.0,
            upper,
            damping: 0.0,
            target: (sinkage - yield_sinkage).max(0.0) / (YIELD_CORRECTION_SUBSTEPS * substep_dt),
        }
    }
}

/// The normal row held to `cap` \[N\], its damped target moved by its
/// offset.
///
/// The offset that makes [0, F] exact must be cancelled by the motor
/// within the solve's few iterations, so a bound far above the force the
/// step uses (a nearly rigid soil bears meganewtons) leaves a residual that
/// launches the wheel. The bound is held to
/// [`NORMAL_CAP_GROWTH`] times the normal force of the step before
/// (whatever carries the wheel: a chassis, a suspension, a multibody chain,
/// an external push, any gravity) plus what holds the wheel's own body
/// and stops its approach within one substep; where that is less than the soil's bound the soil
/// yields a little further this step, and the force it applied raises the
/// bound for the next.
pub(super) fn capped(mut row: Row, cap: f32) -> Row {
    row.upper = row.upper.min(cap.max(0.0));
    // The damped row's target moves the offset's mid-point into the damping
    // law: with the offset c applied as a force the motor must give
    // -D (u - u_R) - c = -D (u - (u_R - c / D)).
    let (offset, _) = row.split();
    if row.damping > 0.0 {
        row.target -= offset / row.damping;
    }
    row
}
