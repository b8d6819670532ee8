//! Where a wheel touches soil: sinkage and the contact frame, from a direct
//! query at the current poses (the narrow phase's manifolds are one step
//! stale when the pre-step reads them).

use rapier3d::prelude::*;

/// A wheel's contact with one soil collider.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactFrame {
    /// The soil collider.
    pub soil: ColliderHandle,
    /// Sinkage of the wheel's lowest point below the soil surface \[m\].
    pub sinkage: f32,
    /// Soil surface normal, pointing out of the soil.
    pub normal_ws: Vector,
    /// Longitudinal direction: the wheel's heading in the terrain plane,
    /// axle x normal.
    pub forward_ws: Vector,
    /// Lateral direction, normal x forward.
    pub lateral_ws: Vector,
    /// The contact point: the wheel's lowest point, centre - r n.
    pub point_ws: Vector,
}

/// The contact of a round wheel of `radius` centred at `centre_ws` with
/// axle `axle_ws` (unit) against `collider`, if it touches it.
///
/// The nearest surface point to the centre gives the normal and the
/// sinkage r - distance, exact for a round wheel on any surface shape,
/// slopes included; a centre inside the shape (or behind a heightfield's
/// surface) gives r + distance.
pub(crate) fn contact_with(
    handle: ColliderHandle,
    collider: &Collider,
    pose_ws: &Pose,
    centre_ws: Vector,
    axle_ws: Vector,
    radius: f32,
) -> Option<ContactFrame> {
    // A surface within one radius of the centre is every sinkage in
    // [0, 2r] (centre above or below it); the bounded search visits only
    // the heightfield cells under the wheel instead of a cell-wide
    // neighbourhood.
    let projection = collider
        .shape()
        .project_point_with_max_dist(pose_ws, centre_ws, false, radius)?;
    let offset = centre_ws - projection.point;
    let distance = offset.length();
    if !distance.is_finite() || distance < 1e-6 * radius {
        return None;
    }
    let (normal_ws, depth) = if projection.is_inside {
        (-offset / distance, radius + distance)
    } else {
        (offset / distance, radius - distance)
    };
    if depth <= 0.0 {
        return None;
    }
    let forward = axle_ws.cross(normal_ws);
    let length = forward.length();
    // An axle along the normal (a wheel lying flat) has no rolling direction;
    // any tangent keeps the soil carrying it rather than letting it fall
    // through.
    let forward_ws = if length < 1e-3 {
        normal_ws.any_orthonormal_vector()
    } else {
        forward / length
    };
    Some(ContactFrame {
        soil: handle,
        sinkage: depth,
        normal_ws,
        forward_ws,
        lateral_ws: normal_ws.cross(forward_ws),
        point_ws: centre_ws - normal_ws * radius,
    })
}

/// A collider's pose from its body's current pose: the collider's own pose
/// is only synchronised by the next pipeline step, so a body the user just
/// moved would otherwise be read where it was.
pub(crate) fn collider_pose_ws(collider: &Collider, bodies: &RigidBodySet) -> Pose {
    match (
        collider.parent().and_then(|h| bodies.get(h)),
        collider.position_wrt_parent(),
    ) {
        (Some(body), Some(local)) => *body.position() * *local,
        _ => *collider.position(),
    }
}
