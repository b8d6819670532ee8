//! A wheel against its soil's record: the rut its front arc meets, read as
//! the record stood at the step's start, and the press it leaves, applied
//! after every wheel has read.

use rapier3d::prelude::*;
use terramech::UnloadingLaw;

use super::query::{self, ContactFrame};
use crate::record::{DeformationRecord, Press};
use crate::soil::SoilSet;

/// Where a wheel stands on a record this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RutSample {
    /// The rut depth under its front arc \[m\].
    pub depth: f32,
    /// The contact point and the direction of travel, on the record's
    /// plane.
    point: [f32; 2],
    heading: [f32; 2],
    /// The record's cell size \[m\].
    cell_size: f32,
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

/// [`sample`] on the record of `frame`'s soil, if it keeps one.
pub(crate) fn read(
    soils: &SoilSet,
    colliders: &ColliderSet,
    bodies: &RigidBodySet,
    frame: &ContactFrame,
    travel: f32,
    shape: query::WheelShape,
) -> Option<RutSample> {
    let record = soils.record(frame.soil)?;
    let collider = colliders.get(frame.soil)?;
    sample(
        record,
        &query::collider_pose_ws(collider, bodies),
        frame,
        travel,
        shape,
    )
}

/// The rut a wheel of `shape` on `frame`,
/// `frame.sinkage` \[m\] below the collider's own surface and travelling
/// along `travel` (+-1) times the frame's forward, meets where its front
/// arc enters the soil: the record's mean depth across the wheel at the
/// contact point moved forward by r sin(theta_f). None when the record's
/// plane has no direction of travel (a wheel on a face the record does
/// not lie along).
fn sample(
    record: &DeformationRecord,
    pose_ws: &Pose,
    frame: &ContactFrame,
    travel: f32,
    shape: query::WheelShape,
) -> Option<RutSample> {
    let radius = shape.radius;
    let to_local = pose_ws.inverse();
    let up = record.settings().up;
    let [hx, hz] = up.plane(to_local.rotation * (frame.forward_ws * travel));
    let length = hx.hypot(hz);
    if length < 1e-3 {
        return None;
    }
    let heading = [hx / length, hz / length];
    let point = up.plane(to_local.transform_point(frame.point_ws));
    let z = frame.sinkage.clamp(0.0, radius);
    let entry = (z * (2.0 * radius - z)).sqrt();
    let front = [point[0] + heading[0] * entry, point[1] + heading[1] * entry];
    let across = [-heading[1], heading[0]];
    Some(RutSample {
        depth: record.depth_across(front, across, shape.half_width),
        point,
        heading,
        cell_size: record.settings().cell_size,
    })
}

impl RutSample {
    /// The press of a wheel of `half_width` \[m\] that sank `sinkage` \[m\]
    /// below the collider's own surface into a soil of `law`, having moved
    /// `travelled` \[m\] this step: the plastic sinkage it leaves, swept
    /// back from its contact point over the step's travel and at least a
    /// cell, so that a fast wheel leaves no gaps.
    pub(crate) fn press(
        &self,
        law: &UnloadingLaw,
        sinkage: f32,
        travelled: f32,
        half_width: f32,
    ) -> Press {
        Press {
            point: self.point,
            heading: self.heading,
            length: travelled.abs().max(self.cell_size),
            half_width,
            depth: law.plastic_sinkage(f64::from(sinkage), 0.0) as f32,
        }
    }
}
