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
    floor: Option<(f32, f32)>,
) -> Option<RutSample> {
    let record = soils.record(frame.soil)?;
    let collider = colliders.get(frame.soil)?;
    sample(
        record,
        &query::collider_pose_ws(collider, bodies),
        frame,
        travel,
        shape,
        floor,
    )
}

/// The rut a wheel of `shape` on `frame`,
/// `frame.sinkage` \[m\] below the collider's own surface and travelling
/// along `travel` (+-1) times the frame's forward, meets where its front
/// arc enters the soil: the record's shallowest depth across the wheel at the
/// contact point moved forward by r sin(theta_f), and by at least a cell's
/// diagonal. `floor` is the rut depth \[m\] the wheel stood on in its
/// step before, if it touched the soil then, and how far it has travelled
/// since \[m\]. None when the record's plane has no direction of travel (a
/// wheel on a face the record does not lie along).
///
/// The wheel's own press covers the cell under its contact point, and on
/// firm soil its front arc enters within that cell (8 mm ahead of it at
/// 0.14 mm of sinkage under a 0.25 m wheel, in 5 cm cells): read there, a
/// wheel met its own rut, sank into it, pressed it deeper and met that,
/// until a rut 2 to 5 mm deep ran under every firm-ground wheel where the
/// soil bears it at 0.14 mm, and the wheels behind bounced off its steps.
/// A cell's diagonal ahead, the cell read has its centre ahead of the
/// contact point, where no press of this wheel reaches.
fn sample(
    record: &DeformationRecord,
    pose_ws: &Pose,
    frame: &ContactFrame,
    travel: f32,
    shape: query::WheelShape,
    floor: Option<(f32, f32)>,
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
    let cell_size = record.settings().cell_size;
    let entry = (z * (2.0 * radius - z))
        .sqrt()
        .max(std::f32::consts::SQRT_2 * cell_size);
    let front = [point[0] + heading[0] * entry, point[1] + heading[1] * entry];
    let across = [-heading[1], heading[0]];
    let ahead = record.depth_across(front, across, shape.half_width);
    // A floor deeper than the one the wheel stood on is a rut's edge its
    // arc rolls over: the floor deepens to it over the arc's length. Taken
    // at once, it left the wheel micrometres above or below the new floor
    // on firm soil, bearing nothing: the wheel fell through a step under
    // its whole load and landed millimetres deep, leaving a dip the wheels
    // behind it fell into in turn. A shallower floor ahead meets the front
    // arc at once.
    let depth = match floor {
        Some((stood_on, travelled)) if ahead > stood_on => {
            stood_on + (ahead - stood_on) * (travelled.abs() / entry).min(1.0)
        }
        _ => ahead,
    };
    Some(RutSample {
        depth,
        point,
        heading,
        cell_size,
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
