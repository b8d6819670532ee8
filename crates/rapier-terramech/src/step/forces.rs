//! Forces the plugin adds to bodies (the rows' offsets), and the user
//! forces it saves first and restores after the step.

use rapier3d::prelude::*;

/// A body's user force and torque before the pre-step added to them, so the
/// post-step restores them exactly.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SavedForces {
    body: RigidBodyHandle,
    force: Vector,
    torque: AngVector,
}

/// The pair of bodies a wheel's reaction acts between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForcePair {
    pub wheel_body: RigidBodyHandle,
    pub terrain_body: RigidBodyHandle,
}

/// Adds `force` at `point_ws` and `torque` to the wheel body, and their
/// reaction to the terrain body when it is dynamic, saving the user forces
/// first.
pub(crate) fn apply(
    saved: &mut Vec<SavedForces>,
    bodies: &mut RigidBodySet,
    pair: ForcePair,
    force: Vector,
    point_ws: Vector,
    torque: Vector,
) {
    // A zero load (an implicit wheel's rim, whose rows are symmetric) would
    // only save and restore forces for nothing.
    if !force.is_finite()
        || !torque.is_finite()
        || (force == Vector::ZERO && torque == Vector::ZERO)
    {
        return;
    }
    for (handle, sign) in [(pair.wheel_body, 1.0), (pair.terrain_body, -1.0)] {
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

/// Restores the user forces saved by [`apply`], the latest first, so a body
/// saved twice ends with what it had before the first.
pub(crate) fn restore(saved: &mut Vec<SavedForces>, bodies: &mut RigidBodySet) {
    for saved in saved.drain(..).rev() {
        if let Some(body) = bodies.get_mut(saved.body) {
            body.reset_forces(false);
            body.add_force(saved.force, false);
            body.reset_torques(false);
            body.add_torque(saved.torque, false);
        }
    }
}
