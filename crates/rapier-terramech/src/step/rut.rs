//! A wheel against its soil's record: the rut its front arc meets, read as
//! the record stood at the step's start, and the press it leaves, applied
//! after every wheel has read.

use rapier3d::prelude::*;

use super::query::ContactFrame;
use crate::record::{DeformationRecord, Press};

/// Where a wheel stands on a record this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RutSample {
    /// The rut depth under its front arc \[m\].
    pub depth: f32,
    /// The contact point and the direction of travel, on the record's
    /// plane.
    point: [f32; 2],
    heading: [f32; 2],
}

/// The direction a wheel last travelled along its contact frame's forward
/// axis, +1 or -1: a wheel at rest (speed below `floor` \[m/s\]) keeps the
/// last, so that its front arc stays on the soil ahead of it and never on
/// its own rut.
pub(crate) fn travel_sign(u_forward: f32, floor: f32, last: f32) -> f32 {
    if u_forward.abs() > floor {
        u_forward.signum()
    } else if last < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The rut a wheel of `radius` \[m\] and `half_width` \[m\] on `frame`,
/// `total_sinkage` \[m\] below the collider's own surface and travelling
/// along `travel` (+-1) times the frame's forward, meets where its front
/// arc enters the soil: the record's mean depth across the wheel at the
/// contact point moved forward by r sin(theta_f). None when the record's
/// plane has no direction of travel (a wheel on a face the record does
/// not lie along).
pub(crate) fn sample(
    record: &DeformationRecord,
    pose_ws: &Pose,
    frame: &ContactFrame,
    travel: f32,
    radius: f32,
    half_width: f32,
    total_sinkage: f32,
) -> Option<RutSample> {
    let to_local = pose_ws.inverse();
    let up = record.settings().up;
    let [hx, hz] = up.plane(to_local.rotation * (frame.forward_ws * travel));
    let length = hx.hypot(hz);
    if length < 1e-3 {
        return None;
    }
    let heading = [hx / length, hz / length];
    let point = up.plane(to_local.transform_point(frame.point_ws));
    let z = total_sinkage.clamp(0.0, radius);
    let entry = (z * (2.0 * radius - z)).sqrt();
    let front = [point[0] + heading[0] * entry, point[1] + heading[1] * entry];
    let across = [-heading[1], heading[0]];
    Some(RutSample {
        depth: record.depth_across(front, across, half_width),
        point,
        heading,
    })
}

impl RutSample {
    /// The press of a wheel of `half_width` \[m\] that leaves `depth` \[m\]
    /// of plastic sinkage, having moved `travelled` \[m\] this step, on a
    /// record of cells `cell_size` \[m\]: it sweeps back from its contact
    /// point over the step's travel, at least a cell, so that a fast wheel
    /// leaves no gaps.
    pub(crate) fn press(
        &self,
        half_width: f32,
        depth: f32,
        travelled: f32,
        cell_size: f32,
    ) -> Press {
        Press {
            point: self.point,
            heading: self.heading,
            length: travelled.abs().max(cell_size),
            half_width,
            depth,
        }
    }
}
