//! The explicit form (the paper's eq. 11) in one place: forces from the
//! state at the start of the caller's step, added to the bodies before
//! each Rapier step; the solver never sees them as rows.
//!
//! They are forces, not impulses on the velocities as Rapier's ray-cast
//! vehicle applies its own: an impulse acts through the body's effective
//! inverse mass, which Rapier computes inside its step, so a body's first
//! step (or the one after its mass changed) would get none of it; a force
//! is integrated with the step's mass.

use rapier3d::prelude::*;

use super::evaluate::Evaluation;
use super::forces::{self, ForcePair, SavedForces};
use super::query::WheelContact;
use super::state::{self, Kinematics};

/// The forces of the explicit form \[N, N m\], in the telemetry's sign
/// convention.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ExplicitForces {
    pub normal: f32,
    pub traction: f32,
    pub compaction: f32,
    pub residual_torque: f32,
    pub lateral: f32,
}

impl ExplicitForces {
    /// The model's reaction `e` for a wheel moving as `k`, its normal force
    /// damped by `damping_ratio` times the bearing's tangent stiffness.
    pub fn new(e: &Evaluation, k: &Kinematics, damping_ratio: f32, slip_speed_floor: f32) -> Self {
        let damping = f64::from(damping_ratio) * e.soil.tangent_stiffness.max(0.0);
        let floor = f64::from(slip_speed_floor);
        let d = &e.soil.desired;
        Self {
            normal: (d.normal - damping * f64::from(k.u_normal)).max(0.0) as f32,
            traction: d.traction as f32,
            compaction: d.compaction as f32,
            residual_torque: d.residual_torque as f32,
            // The model's force at the slip angle, faded in over the slip
            // speed floor of sideways rim speed so that a wheel at rest is
            // not pushed.
            lateral: (e.soil.lateral.abs() * -(f64::from(k.u_rim_lateral) / floor).clamp(-1.0, 1.0))
                as f32,
        }
    }

    /// As the telemetry lists its components.
    pub fn components(&self) -> [f32; 5] {
        [
            self.normal,
            self.traction,
            self.compaction,
            self.residual_torque,
            self.lateral,
        ]
    }
}

/// An explicit wheel's forces in world space and where on the wheel they
/// act, kept so that every Rapier step of a caller's step applies the
/// forces evaluated at its start (eq. 11 at the caller's dt, whatever the
/// stepping strategy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ExplicitWheel {
    pub forces: ExplicitForces,
    pair: ForcePair,
    /// Normal and compaction, at the centre, and the residual torque.
    centre_force: Vector,
    torque: Vector,
    /// Traction and lateral, at the contact point.
    rim_force: Vector,
    /// The centre and the contact point relative to the wheel body's
    /// position \[m\], so that later steps push at the same points of the
    /// wheel.
    centre_offset: Vector,
    rim_offset: Vector,
}

impl ExplicitWheel {
    /// `forces` on the wheel of `contact`, between the bodies of `pair`.
    pub fn new(
        contact: &WheelContact,
        forces: ExplicitForces,
        pair: ForcePair,
        bodies: &RigidBodySet,
    ) -> Option<Self> {
        let origin = bodies.get(pair.wheel_body)?.translation();
        let c = &contact.frame;
        Some(Self {
            forces,
            pair,
            centre_force: c.normal_ws * forces.normal - c.forward_ws * forces.compaction,
            torque: -state::spin_axis_ws(contact) * forces.residual_torque,
            rim_force: c.forward_ws * forces.traction + c.lateral_ws * forces.lateral,
            centre_offset: contact.centre_ws - origin,
            rim_offset: c.point_ws - origin,
        })
    }

    /// Adds the forces to the wheel body, and their reaction to the
    /// terrain body when it is dynamic, saving the user forces first.
    pub fn apply(&self, saved: &mut Vec<SavedForces>, bodies: &mut RigidBodySet) {
        let Some(origin) = bodies.get(self.pair.wheel_body).map(|b| b.translation()) else {
            return;
        };
        let (centre, rim) = (origin + self.centre_offset, origin + self.rim_offset);
        forces::apply(
            saved,
            bodies,
            self.pair,
            self.centre_force,
            centre,
            self.torque,
        );
        forces::apply(saved, bodies, self.pair, self.rim_force, rim, Vector::ZERO);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::step::rows::tests::{at, evaluation};

    #[test]
    fn explicit_forces_damp_the_normal_and_oppose_sideways_rim_speed() {
        let mut k = at(1.0, 1.0);
        k.u_normal = -0.1;
        k.u_lateral = 0.1;
        k.u_rim_lateral = 0.5;
        let f = ExplicitForces::new(&evaluation(500.0), &k, 0.1, 0.01);
        // F = F_n - eta k v_n = 500 + 0.1 * 2e5 * 0.1.
        assert!((f.normal - 2500.0).abs() < 1e-2, "{f:?}");
        assert_eq!(f.traction, 300.0);
        // Sliding sideways faster than the slip speed floor: the model's
        // force, against the sliding.
        assert_eq!(f.lateral, -250.0, "{f:?}");
    }
}
