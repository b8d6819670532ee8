//! Stage 3, the model evaluation: the wheel's slip and side slip from its
//! velocities, and the soil's contact law
//! ([`terramech::contact`](terramech::contact)) at its sinkage, checked
//! for what f32 rows can carry.

use terramech::{ContactAnswer, ContactState, ContactTable, Model, SideSlip, Slip};

use super::state::Kinematics;
use crate::wheel::{ApplicationMode, Regularization};

/// What one wheel needs from the model this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<'a> {
    pub model: &'a Model,
    pub geometry: &'a terramech::Wheel,
    pub mode: ApplicationMode,
    pub regularization: Regularization,
    /// Sinkage of the lowest rim point below the soil's current surface
    /// \[m\].
    pub sinkage: f32,
    /// The rut depth under the front arc \[m\] (0 on virgin soil).
    pub rut_depth: f32,
    pub kinematics: Kinematics,
    /// [`TerramechSettings::slip_speed_floor`](crate::TerramechSettings) \[m/s\].
    pub slip_speed_floor: f32,
    /// The solver substep \[s\].
    pub substep_dt: f32,
    /// The magnitude of the world's gravity \[m/s^2\].
    pub gravity: f32,
}

/// The model's answer for one wheel and step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Evaluation {
    /// The sinkage it was evaluated at \[m\].
    pub sinkage: f32,
    pub slip: Slip,
    /// atan of lateral over longitudinal centre speed \[rad\].
    pub slip_angle: f32,
    /// Whether the sinkage passed the axle.
    pub clamped: bool,
    /// What the soil's contact law gives at that slip and sinkage.
    pub soil: ContactAnswer,
}

/// Evaluates the model for `inputs`, from `table` when given (the model's
/// table for the wheel); None when a value the rows use would not be
/// finite in f32.
pub(crate) fn evaluate(
    inputs: &Inputs<'_>,
    table: Option<&mut ContactTable>,
) -> Option<Evaluation> {
    let k = &inputs.kinematics;
    let r = inputs.geometry.radius();
    // A grousered wheel's slip is referred to its shearing radius.
    let rim_speed = f64::from(k.rim_speed()) * (inputs.geometry.shearing_radius() / r);
    let slip = Slip::new(
        f64::from(k.u_forward),
        rim_speed,
        f64::from(inputs.slip_speed_floor),
    );
    let slip_angle = k
        .u_lateral
        .atan2(k.u_forward.abs().max(inputs.slip_speed_floor));
    let side = SideSlip {
        tan_angle: f64::from(k.u_lateral * (1.0 - k.rest(inputs.slip_speed_floor)))
            / f64::from(k.u_forward.abs().max(inputs.slip_speed_floor)),
        gravity: f64::from(inputs.gravity),
    };
    let regularization = inputs.regularization;
    let state = ContactState {
        sinkage: f64::from(inputs.sinkage),
        rut_depth: f64::from(inputs.rut_depth),
        slip,
        side,
        normal_speed: f64::from(k.u_normal),
        step: f64::from(inputs.substep_dt),
        // Full slip bounds the regularized longitudinal rows and nothing
        // else.
        full_slip: regularization.traction
            || regularization.compaction
            || regularization.residual_torque,
        tangent_stiffness: matches!(
            inputs.mode,
            ApplicationMode::Explicit { damping_ratio } if damping_ratio > 0.0
        ),
    };
    let soil = match table {
        Some(table) => table.contact(&state),
        None => inputs.model.contact(inputs.geometry, &state),
    };
    let values = [
        soil.desired.normal,
        soil.desired.traction,
        soil.desired.compaction,
        soil.desired.residual_torque,
        soil.full_slip.traction,
        soil.full_slip.compaction,
        soil.full_slip.residual_torque,
        soil.lateral,
        soil.lateral_capacity,
        soil.bearing.magnitude(),
        soil.tangent_stiffness,
    ];
    // The rows are f32: a force finite in f64 can still overflow there.
    values
        .iter()
        .all(|&v| (v as f32).is_finite())
        .then_some(Evaluation {
            sinkage: inputs.sinkage,
            slip,
            slip_angle,
            clamped: f64::from(inputs.sinkage) > r,
            soil,
        })
}

#[cfg(test)]
mod tests {
    use terramech::{Preset, Wheel};

    use super::*;
    use crate::step::state::Kinematics;

    fn inputs<'a>(model: &'a Model, wheel: &'a Wheel, k: Kinematics) -> Inputs<'a> {
        Inputs {
            model,
            geometry: wheel,
            mode: ApplicationMode::Implicit,
            regularization: Regularization::ALL,
            sinkage: 0.02,
            rut_depth: 0.0,
            kinematics: k,
            slip_speed_floor: 0.01,
            substep_dt: 0.004,
            gravity: 9.81,
        }
    }

    /// Rolling at `v` \[m/s\] with the rim at `rim` \[m/s\], sideways at
    /// `lateral` \[m/s\].
    fn rolling(v: f32, rim: f32, lateral: f32) -> Kinematics {
        Kinematics {
            u_forward: v,
            u_traction: v - rim,
            u_lateral: lateral,
            u_rim_lateral: lateral,
            spin: rim / 0.2794,
            mass: 20.0,
            ..Kinematics::default()
        }
    }

    /// Full slip is i = +1 for a wheel driven in reverse, as forwards: the
    /// regularized rows' bounds mirror.
    #[test]
    fn reverse_mirrors_the_full_slip_bounds() {
        let soil = Preset::LeteSand.soil().wong_reece.unwrap();
        let model = Model::WongReece(soil);
        let wheel = Wheel::paper();
        let ahead = evaluate(&inputs(&model, &wheel, rolling(1.0, 1.25, 0.1)), None).unwrap();
        let back = evaluate(&inputs(&model, &wheel, rolling(-1.0, -1.25, 0.1)), None).unwrap();
        assert_eq!(ahead.slip.ratio, back.slip.ratio);
        assert_eq!(back.soil.full_slip, ahead.soil.full_slip.mirrored(-1.0));
        assert_eq!(back.soil.desired, ahead.soil.desired.mirrored(-1.0));
        assert_eq!(back.soil.lateral, ahead.soil.lateral);
    }
}
