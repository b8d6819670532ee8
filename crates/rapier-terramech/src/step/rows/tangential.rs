//! The rows along the ground and about the axle: traction, compaction,
//! residual torque and lateral, hard or regularized.

use super::Row;
use crate::settings::TerramechSettings;
use crate::step::evaluate::Evaluation;
use crate::step::joints::LAYOUT;
use crate::step::state::Kinematics;
use crate::telemetry::ReactionComponent;
use crate::wheel::Regularization;

/// The traction, compaction, residual torque and lateral rows, indexed by
/// [`ReactionComponent`] (the normal's slot left default); `carried` in
/// [0, 1] is the part of the law's normal stress the soil bears (see
/// [`super::rows`]), which the compaction resistance follows.
pub(crate) fn tangential_rows(
    e: &Evaluation,
    k: &Kinematics,
    reg: Regularization,
    settings: &TerramechSettings,
    carried: f64,
) -> [Row; 5] {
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
    rows[ReactionComponent::Traction as usize] =
        row(reg.traction, d.traction, f.traction, k.u_traction);
    rows[ReactionComponent::Compaction as usize] = row(
        reg.compaction,
        carried * d.compaction,
        carried * f.compaction,
        k.u_forward,
    );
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
    rows
}

/// The lateral row (along -lateral, `joints::LAYOUT`). A wheel at rest
/// holds up to its full lateral capacity, so it parks on a side slope; the
/// hold fades out as it starts to move ([`Kinematics::rest`]). A moving
/// wheel's row is the paper's eq. 17 when regularized, bounded by the
/// capacity with the damping that gives the model's force at its slip
/// angle, so the force follows the slip angle smoothly; a hard row is
/// bounded by the force at the step-start slip angle, which collapses once
/// the row grips.
pub(super) fn lateral_row(
    e: &Evaluation,
    k: &Kinematics,
    regularized: bool,
    s: &TerramechSettings,
) -> Row {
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
