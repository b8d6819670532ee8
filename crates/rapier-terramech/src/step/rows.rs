//! Stage 4, the rows: the bounded velocity constraints of the implicit form
//! (the paper's eqs. 13-17) and the forces of the explicit one (eq. 11),
//! from the evaluation and the wheel's kinematics alone, so that this stage
//! is tested with plain numbers.

use terramech::{Bearing, PlasticBearing};

use super::evaluate::Evaluation;
use super::joints::LAYOUT;
use super::state::Kinematics;
use crate::settings::TerramechSettings;
use crate::telemetry::ReactionComponent;
use crate::wheel::Regularization;

/// How much the normal rows' bound may exceed the normal force the solver
/// applied in the step before. A bound far above the force a step uses
/// leaves the offset's residual (see [`capped`]), which raises the applied
/// force and with it the next bound: with a bound of g F, offset g F / 2,
/// a solve that cancels only a fraction a of the offset's excess applies
/// W + (1 - a)(g F / 2 - W) under a load W, which settles at W for every
/// a in (0, 1] only if g <= 2.
const NORMAL_CAP_GROWTH: f32 = 2.0;

/// The growth of the bound after a step that applied all of it: the load
/// is more than the bound let through (a vehicle set down, a landing), the
/// residual above cannot feed itself, and the bound catches up with the
/// load in a few steps instead of letting the soil yield for many.
const NORMAL_CAP_GROWTH_AT_BOUND: f32 = 8.0;

/// The time over which a hard normal row drives a wheel back out of sinkage
/// the soil did not yield to, in solver substeps: the residual of a solve
/// is removed over a few substeps, as Rapier removes a contact's
/// penetration, and no faster, since a correction within one substep asks
/// the few iterations for an impulse they do not deliver either (one
/// substep launched the rover on a nearly rigid soil by 19 mm).
const YIELD_CORRECTION_SUBSTEPS: f32 = 4.0;

/// Below this forward speed \[m/s\] a wheel counts as at rest for the
/// plastic normal row, which is then hard: a creep of a centimetre per
/// second brings no fresh soil under the front arc worth climbing onto
/// within a step, and the rolling damping k l / v grows without bound as v
/// goes to zero.
const MIN_ROLLING_SPEED: f32 = 1e-2;

/// One bounded velocity row along its joint axis: the force on the wheel
/// along the axis is -damping (u - target) clamped to [lower, upper], or a
/// hard u = target when damping is 0.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Row {
    pub lower: f32,
    pub upper: f32,
    pub damping: f32,
    pub target: f32,
}

/// A force within this fraction of a bound's magnitude (and at least this
/// many newtons) sits at the bound: the solver's few iterations leave a
/// residual of that order.
const AT_BOUND_TOLERANCE: f32 = 1e-3;

impl Row {
    /// Whether `force` (along the row's axis, as the solver applied it)
    /// sits at one of the row's bounds.
    pub fn at_bound(&self, force: f32) -> bool {
        let tol = AT_BOUND_TOLERANCE
            * self
                .upper
                .abs()
                .max(self.lower.abs())
                .max(AT_BOUND_TOLERANCE);
        (force - self.upper).abs() <= tol || (force - self.lower).abs() <= tol
    }

    /// A hard row bounded by +-|bound| (the paper's non-regularized row).
    pub fn hard_symmetric(bound: f32) -> Self {
        Self {
            lower: -bound.abs(),
            upper: bound.abs(),
            ..Self::default()
        }
    }

    /// A force of exactly `force` along the axis (bounds [force, force]),
    /// which the solver applies whatever the motion.
    pub fn fixed(force: f32) -> Self {
        Self {
            lower: force,
            upper: force,
            ..Self::default()
        }
    }

    /// The paper's regularized row: bounds at the full-slip force, damping
    /// lambda_D / |u^k|, with |u^k| held at `speed_floor` or above.
    pub fn regularized(desired: f32, full_slip: f32, u: f32, speed_floor: f32) -> Self {
        let bound = full_slip.abs().max(desired.abs());
        Self {
            lower: -bound,
            upper: bound,
            damping: desired.abs() / u.abs().max(speed_floor),
            target: 0.0,
        }
    }

    /// Symmetric motor half-range and the offset force that makes
    /// [lower, upper] exact: joint warm-starting is off by default, so each
    /// substep starts the motor at zero and the offset is the mid-point.
    pub fn split(&self) -> (f32, f32) {
        (
            0.5 * (self.lower + self.upper),
            0.5 * (self.upper - self.lower),
        )
    }
}

/// Stage 4's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rows {
    /// Indexed by [`ReactionComponent`], each along its joint axis.
    pub rows: [Row; 5],
    /// The lateral force the shear law gives \[N\], along normal x heading.
    pub lateral_desired: f32,
    /// What the soil has yielded to, for the next step.
    pub memory: YieldMemory,
}

/// What the wheel did in the step before (zeros off the soil), and the
/// world's gravity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PreviousStep {
    /// The normal force the soil applied \[N\].
    pub normal: f32,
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

/// The rows (and explicit forces) of one wheel.
pub(crate) fn rows(
    e: &Evaluation,
    k: &Kinematics,
    reg: Regularization,
    settings: &TerramechSettings,
    substep_dt: f32,
    previous: &PreviousStep,
) -> Rows {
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
    let normal = capped(bearing, cap);
    let row = |regularized: bool, desired: f64, full: f64, u: f32| {
        if regularized {
            Row::regularized(
                desired as f32,
                full as f32,
                u,
                settings.regularization_speed_floor,
            )
        } else {
            Row::hard_symmetric(desired as f32)
        }
    };
    let (d, f) = (&e.soil.desired, &e.soil.full_slip);
    let mut rows = [Row::default(); 5];
    rows[ReactionComponent::Normal as usize] = normal;
    rows[ReactionComponent::Traction as usize] =
        row(reg.traction, d.traction, f.traction, k.u_traction);
    rows[ReactionComponent::Compaction as usize] =
        row(reg.compaction, d.compaction, f.compaction, k.u_forward);
    let torque = ReactionComponent::ResidualTorque as usize;
    rows[torque] = if d.residual_torque * f64::from(k.spin) < 0.0
        && k.rim_speed().abs() > settings.slip_speed_floor
    {
        // A braked wheel's T_rr < 0 turns the wheel with its spin: a row
        // that held the spin (symmetric, or damped against it) would apply
        // it the other way, so the row is that torque, [T_rr, T_rr].
        Row::fixed(LAYOUT[torque].sign * d.residual_torque as f32)
    } else {
        row(
            reg.residual_torque,
            d.residual_torque,
            f.residual_torque,
            k.spin,
        )
    };
    rows[ReactionComponent::Lateral as usize] = lateral_row(e, k, reg.lateral, settings);
    Rows {
        rows,
        lateral_desired: e.soil.lateral as f32,
        memory,
    }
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
fn plastic_row(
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
fn capped(mut row: Row, cap: f32) -> Row {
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

/// The lateral row (along -lateral, `joints::LAYOUT`). A wheel at rest
/// holds up to its full lateral capacity, so it parks on a side slope; the
/// hold fades out as it starts to move ([`Kinematics::rest`]). A moving
/// wheel's row is the paper's eq. 17 when regularized, bounded by the
/// capacity with the damping that gives the model's force at its slip
/// angle, so the force follows the slip angle smoothly; a hard row is
/// bounded by the force at the step-start slip angle, which collapses once
/// the row grips.
fn lateral_row(e: &Evaluation, k: &Kinematics, regularized: bool, s: &TerramechSettings) -> Row {
    let hold = k.rest(s.slip_speed_floor);
    let sign = LAYOUT[ReactionComponent::Lateral as usize].sign;
    let force = sign * e.soil.lateral as f32;
    let capacity = e.soil.lateral_capacity as f32;
    if regularized && hold == 0.0 {
        Row::regularized(
            force,
            capacity,
            sign * k.u_rim_lateral,
            s.regularization_speed_floor,
        )
    } else {
        Row::hard_symmetric(force.abs().max(hold * capacity))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use terramech::{GroundReaction, Slip};

    use super::*;
    use terramech::{ContactAnswer, ElasticBearing};

    pub(crate) fn evaluation(normal: f64) -> Evaluation {
        Evaluation {
            sinkage: 0.05,
            slip: Slip {
                ratio: 0.0,
                direction: 1.0,
            },
            slip_angle: 0.0,
            clamped: false,
            soil: ContactAnswer {
                desired: GroundReaction {
                    normal,
                    traction: 300.0,
                    compaction: 120.0,
                    residual_torque: 4.0,
                },
                full_slip: GroundReaction {
                    normal,
                    traction: 900.0,
                    compaction: 150.0,
                    residual_torque: 9.0,
                },
                bearing: Bearing::Plastic(plastic_at(normal)),
                lateral: -250.0,
                lateral_capacity: 800.0,
                mobility_number: None,
                tangent_stiffness: 2.0e5,
            },
        }
    }

    /// A plastic soil bearing `force` at 5 cm: k = 2 F / z, c = 400 N s/m,
    /// l = 0.1 m.
    fn plastic_at(force: f64) -> PlasticBearing {
        PlasticBearing {
            force,
            exponent: 1.0,
            stiffness: 2.0 * force / 0.05,
            rate_damping: 400.0,
            relaxation_length: 0.1,
        }
    }

    /// A step before that carried 500 N, sinking 1 mm in 10 ms, on Earth.
    const PREVIOUS: PreviousStep = PreviousStep {
        normal: 500.0,
        normal_at_bound: false,
        sinkage: 0.049,
        dt: 0.01,
        gravity: 9.81,
        memory: YieldMemory {
            yield_sinkage: 0.049,
            hard: false,
        },
    };

    fn run(e: &Evaluation, k: &Kinematics, substep_dt: f32) -> Rows {
        rows(
            e,
            k,
            Regularization::default(),
            &TerramechSettings::default(),
            substep_dt,
            &PREVIOUS,
        )
    }

    /// The rows of an implicit wheel on [`evaluation`]`(500.0)`, 4 ms substeps.
    fn implicit(k: &Kinematics, reg: Regularization) -> Rows {
        rows(
            &evaluation(500.0),
            k,
            reg,
            &TerramechSettings::default(),
            0.004,
            &PREVIOUS,
        )
    }

    pub(crate) fn at(u_forward: f32, rim_speed: f32) -> Kinematics {
        Kinematics {
            u_forward,
            u_traction: u_forward - rim_speed,
            mass: 20.0,
            ..Kinematics::default()
        }
    }

    #[test]
    fn the_offset_makes_asymmetric_bounds_exact() {
        let row = Row {
            lower: 0.0,
            upper: 10.0,
            ..Row::default()
        };
        let (offset, half) = row.split();
        assert_eq!((offset - half, offset + half), (row.lower, row.upper));
    }

    #[test]
    fn the_normal_bound_follows_the_force_of_the_step_before() {
        let mut k = at(0.0, 0.0);
        k.u_normal = -1.0;
        let dt = 0.01;
        let soft = run(&evaluation(500.0), &k, dt);
        // Soft: F_n plus (c + k h) s, c = 400 N s/m, k h = 2e4 * 0.01, s = 0.1 m/s.
        assert!((soft.rows[0].upper - 560.0).abs() < 1e-3);
        let rigid = run(&evaluation(1e7), &k, dt);
        // Twice the 500 N of the step before, plus what holds the 20 kg
        // wheel and stops its approach at 1 m/s within 10 ms.
        let cap = 2.0 * 500.0 + 20.0 * (PREVIOUS.gravity + 1.0 / dt);
        let normal = rigid.rows[0];
        assert!((normal.upper - cap).abs() < 1e-3 * cap, "{normal:?}");
        assert_eq!(normal.lower, 0.0);
    }

    #[test]
    fn a_plastic_soil_holds_a_wheel_at_rest_and_resists_its_sinking() {
        let e = evaluation(500.0);
        let h = 0.004;
        let r = run(&e, &at(0.0, 0.0), h);
        // Hard (no rise), up to F_n plus (c + k h) s: c = 400 N s/m,
        // k h = 2e4 * 0.004, s = 1 mm in 10 ms.
        let upper = 500.0 + (400.0 + 2.0e4 * 0.004) * 0.1;
        let normal = r.rows[0];
        assert_eq!(
            (normal.lower, normal.damping, normal.target),
            (0.0, 0.0, 0.0)
        );
        assert!((normal.upper - upper).abs() < 1e-3, "{normal:?}");
    }

    #[test]
    fn the_soil_yields_by_its_rate_law_and_the_solvers_residual_is_taken_back() {
        // The wheel is at 50 mm; the soil had yielded to 49 mm, where it
        // bears F_n(49 mm) = 500 (49 / 50)^1 = 490 N (exponent 1 here).
        let e = evaluation(500.0);
        let h = 0.004;
        let after = |normal: f32, yield_sinkage: f32, hard: bool| {
            let previous = PreviousStep {
                normal,
                memory: YieldMemory {
                    yield_sinkage,
                    hard,
                },
                ..PREVIOUS
            };
            let settings = TerramechSettings::default();
            rows(
                &e,
                &at(0.0, 0.0),
                Regularization::default(),
                &settings,
                h,
                &previous,
            )
        };
        let rise = |r: &Rows| r.rows[0].target * YIELD_CORRECTION_SUBSTEPS * h;
        // 400 N is under the 490 N it bears: it did not yield, and the
        // millimetre the wheel went down is taken back.
        let held = after(400.0, 0.049, true);
        assert_eq!(held.memory.yield_sinkage, 0.049);
        assert!((rise(&held) - 0.001).abs() < 1e-7, "{held:?}");
        // 520 N yields it at (520 - 490) / (c + k dt) = 30 / (400 + 2e4 *
        // 0.01) m/s for the step's 10 ms: 0.5 mm.
        let yielded = after(520.0, 0.049, true);
        let expected = 0.049 + 30.0 / 600.0 * 0.01;
        assert!((yielded.memory.yield_sinkage - expected).abs() < 1e-7);
        assert!((rise(&yielded) - (0.05 - expected)).abs() < 1e-7);
        // More force yields it no deeper than the wheel went.
        let pressed = after(2000.0, 0.049, true);
        assert_eq!(
            (pressed.memory.yield_sinkage, pressed.rows[0].target),
            (0.05, 0.0)
        );
        // A wheel above what the soil had yielded to is not pushed further up.
        let above = after(400.0, 0.06, true);
        assert_eq!(
            (above.memory.yield_sinkage, above.rows[0].target),
            (0.05, 0.0)
        );
        // After a rolling (damped) row the wheel's sinkage is the soil's.
        let rolled = after(400.0, 0.049, false);
        assert_eq!(
            (rolled.memory.yield_sinkage, rolled.rows[0].target),
            (0.05, 0.0)
        );
        assert!(rolled.memory.hard);
    }

    #[test]
    fn a_rolling_wheel_climbs_towards_the_sinkage_that_carries_its_load() {
        let e = evaluation(500.0);
        let (h, v) = (0.004f32, 2.0f32);
        let r = run(&e, &at(v, v), h);
        let bearing = r.rows[0];
        // F(u) = F_n - D u with D = k l / v + k h, through the offset:
        // offset + motor = offset - D (u - t).
        let k = 2.0 * 500.0 / 0.05;
        let d = k * 0.1 / f64::from(v) + k * f64::from(h);
        assert!(
            (f64::from(bearing.damping) - d).abs() < 1e-3 * d,
            "{bearing:?}"
        );
        let offset = f64::from(bearing.upper) / 2.0;
        let force_at =
            |u: f64| offset - f64::from(bearing.damping) * (u - f64::from(bearing.target));
        assert!((force_at(0.0) - 500.0).abs() < 1e-2);
        // Carrying 400 N it climbs at (F_n - F) / D.
        let climb = (500.0 - 400.0) / d;
        assert!((force_at(climb) - 400.0).abs() < 1e-2);
    }

    #[test]
    fn hard_rows_are_bounded_by_the_desired_values() {
        let r = implicit(&at(1.0, 1.2), Regularization::default());
        for (component, bound) in [(1, 300.0), (2, 120.0), (3, 4.0)] {
            assert_eq!(r.rows[component], Row::hard_symmetric(bound), "{component}");
        }
    }

    #[test]
    fn regularized_rows_follow_eq_17() {
        let k = at(2.0, 2.5);
        let r = implicit(&k, Regularization::ALL);
        let traction = r.rows[ReactionComponent::Traction as usize];
        assert_eq!((traction.lower, traction.upper), (-900.0, 900.0));
        // d = lambda_D / |u|, u the contact point's speed (-0.5 m/s).
        assert!((traction.damping - 300.0 / 0.5).abs() < 1e-3);
        let compaction = r.rows[ReactionComponent::Compaction as usize];
        assert!((compaction.damping - 120.0 / 2.0).abs() < 1e-4);
        // At rest the damping stops growing at the floor.
        let rest = implicit(&at(0.0, 0.0), Regularization::ALL);
        assert!((rest.rows[1].damping - 300.0 / 0.01).abs() < 1e-1);
    }

    #[test]
    fn a_wheel_at_rest_holds_its_lateral_capacity_and_a_rolling_one_shears() {
        let lateral = ReactionComponent::Lateral as usize;
        for reg in [Regularization::default(), Regularization::NONE] {
            let rest = implicit(&at(0.0, 0.0), reg);
            assert_eq!(rest.rows[lateral], Row::hard_symmetric(800.0));
        }
        // Rolling at 1 m/s, the rim sliding sideways at 0.1 m/s.
        let mut k = at(1.0, 1.0);
        k.u_lateral = 0.1;
        k.u_rim_lateral = 0.1;
        let hard = implicit(&k, Regularization::NONE);
        assert_eq!(hard.rows[lateral], Row::hard_symmetric(250.0));
        // Regularized: bounded by the capacity, and at the step-start rim
        // speed the row's force -d u along -lateral is the model's 250 N
        // against the slip.
        let row = implicit(&k, Regularization::default()).rows[lateral];
        assert_eq!((row.lower, row.upper, row.target), (-800.0, 800.0, 0.0));
        let along_lateral = -(-row.damping * -k.u_rim_lateral);
        assert!((along_lateral + 250.0).abs() < 1e-3, "{row:?}");
        assert_eq!(hard.lateral_desired, -250.0);
    }

    #[test]
    fn a_braked_wheels_residual_torque_turns_it_with_its_spin() {
        // A braked wheel rolling forward: the shear pulls the rim forward,
        // T_rr < 0 turns the wheel with its spin, which a hard row holding
        // the spin would resist.
        let mut e = evaluation(500.0);
        e.soil.desired.traction = -300.0;
        e.soil.desired.residual_torque = -4.0;
        let mut k = at(2.0, 1.5);
        k.spin = 1.5 / 0.3;
        for reg in [Regularization::NONE, Regularization::ALL] {
            let r = rows(&e, &k, reg, &TerramechSettings::default(), 0.004, &PREVIOUS);
            let torque = r.rows[ReactionComponent::ResidualTorque as usize];
            assert_eq!(torque, Row::fixed(-4.0), "{reg:?}");
            // The traction opposes the contact point's forward slip, as its
            // sign does: a resisting row.
            let traction = r.rows[ReactionComponent::Traction as usize];
            assert_eq!(traction.lower, -traction.upper);
        }
        // A driven wheel's T_rr resists the spin: the symmetric row.
        let mut k = at(1.0, 1.5);
        k.spin = 1.5 / 0.3;
        let r = implicit(&k, Regularization::NONE);
        assert_eq!(
            r.rows[ReactionComponent::ResidualTorque as usize],
            Row::hard_symmetric(4.0)
        );
    }

    #[test]
    fn a_spring_normal_row_shifts_its_target_by_the_offset() {
        let mut e = evaluation(500.0);
        e.soil.bearing = Bearing::Elastic(ElasticBearing {
            upper: 1000.0,
            damping: 50.0,
            rest_speed: 0.2,
        });
        let r = run(&e, &at(0.0, 0.0), 0.004);
        // -D (u - u_R) - c = -D (u - (u_R - c / D)) with c = 500.
        let normal = r.rows[0];
        assert!((normal.target - (0.2 - 500.0 / 50.0)).abs() < 1e-5);
    }
}
