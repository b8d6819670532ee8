//! Stage 6, the telemetry: what each wheel reports, its desired values and
//! bounds before the step and the applied values after it.

use super::evaluate::Evaluation;
use super::explicit::ExplicitForces;
use super::joints::LAYOUT;
use super::query::WheelContact;
use super::rows::{Row, Rows};
use crate::telemetry::{ComponentTelemetry, WheelTelemetry};

/// The telemetry of a wheel whose rows were just built; applied values
/// follow after the step.
/// `rut_depth` \[m\] is the rut its front arc met.
pub(crate) fn before_step(
    e: &Evaluation,
    rows: &Rows,
    contact: &WheelContact,
    rut_depth: f32,
) -> WheelTelemetry {
    let d = &e.soil.desired;
    let desired = [
        d.normal.max(0.0) as f32,
        d.traction as f32,
        d.compaction as f32,
        d.residual_torque as f32,
        rows.lateral_desired,
    ];
    let mut components = [ComponentTelemetry::default(); 5];
    for (k, c) in components.iter_mut().enumerate() {
        let row = &rows.rows[k];
        let (lower, upper) = if LAYOUT[k].sign < 0.0 {
            (-row.upper, -row.lower)
        } else {
            (row.lower, row.upper)
        };
        *c = ComponentTelemetry {
            desired: desired[k],
            lower,
            upper,
            applied: 0.0,
            at_bound: false,
        };
    }
    let frame = &contact.frame;
    WheelTelemetry {
        in_contact: true,
        soil: Some(frame.soil),
        sinkage: frame.sinkage,
        rut_depth,
        slip: e.slip.ratio as f32,
        slip_angle: e.slip_angle,
        contact_point_ws: frame.point_ws,
        normal_ws: frame.normal_ws,
        forward_ws: frame.forward_ws,
        mobility_number: e.soil.mobility_number.map(|bn| bn as f32),
        clamped: e.clamped,
        components,
    }
}

/// Records the forces `rows` applied, each along its joint axis.
pub(crate) fn record_applied(
    telemetry: &mut WheelTelemetry,
    rows: &[Row; 5],
    along_axes: [f32; 5],
) {
    for (k, c) in telemetry.components.iter_mut().enumerate() {
        c.applied = LAYOUT[k].sign * along_axes[k];
        c.at_bound = rows[k].at_bound(along_axes[k]);
    }
}

/// Records the forces an explicit wheel applied.
pub(crate) fn record_explicit(telemetry: &mut WheelTelemetry, forces: &ExplicitForces) {
    for (c, applied) in telemetry.components.iter_mut().zip(forces.components()) {
        c.applied = applied;
        c.at_bound = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::telemetry::ReactionComponent;

    #[test]
    fn applied_values_take_the_components_signs() {
        let mut t = WheelTelemetry::default();
        for c in &mut t.components {
            (c.lower, c.upper) = (-10.0, 10.0);
        }
        let rows = [Row::hard_symmetric(10.0); 5];
        record_applied(&mut t, &rows, [5.0, 5.0, 5.0, 5.0, 10.0]);
        let applied = |c: ReactionComponent| t.component(c).applied;
        assert_eq!(applied(ReactionComponent::Normal), 5.0);
        assert_eq!(applied(ReactionComponent::Traction), 5.0);
        // Compaction resists along -X; the lateral axis Z is -lateral.
        assert_eq!(applied(ReactionComponent::Compaction), -5.0);
        assert_eq!(applied(ReactionComponent::ResidualTorque), 5.0);
        assert_eq!(applied(ReactionComponent::Lateral), -10.0);
        assert!(t.component(ReactionComponent::Lateral).at_bound);
        assert!(!t.component(ReactionComponent::Normal).at_bound);
    }
}
