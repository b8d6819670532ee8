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
        .max(2.0 * std::f32::consts::SQRT_2 * cell_size);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::RecordSettings;

    const CELL: f32 = 0.05;
    const SHAPE: query::WheelShape = query::WheelShape {
        radius: 0.25,
        half_width: 0.2,
    };

    /// A record (y up, 5 cm cells) with a rut `depth` \[m\] deep swept
    /// back from x = `to` over `length` \[m\], 0.6 m wide about z = 0.
    fn record_with(depth: f32, to: f32, length: f32) -> DeformationRecord {
        let mut record = DeformationRecord::new(RecordSettings::default()).unwrap();
        record.apply(&[Press {
            point: [to, 0.0],
            heading: [1.0, 0.0],
            length,
            half_width: 0.3,
            depth,
        }]);
        record
    }

    /// A wheel heading +x at x `x` on z = 0, `sinkage` \[m\] deep.
    fn frame_at(x: f32, sinkage: f32) -> ContactFrame {
        ContactFrame {
            soil: ColliderHandle::invalid(),
            sinkage,
            normal_ws: Vector::Y,
            forward_ws: Vector::X,
            lateral_ws: Vector::Y.cross(Vector::X),
            point_ws: Vector::new(x, 0.0, 0.0),
        }
    }

    fn depth(record: &DeformationRecord, x: f32, sinkage: f32, floor: Option<(f32, f32)>) -> f32 {
        sample(
            record,
            &Pose::IDENTITY,
            &frame_at(x, sinkage),
            1.0,
            SHAPE,
            floor,
        )
        .unwrap()
        .depth
    }

    /// On firm soil (0.14 mm: the front arc enters 8 mm ahead, within the
    /// cell under the contact point) the wheel does not read the rut its
    /// own press left there and behind it.
    #[test]
    fn a_wheel_never_reads_its_own_press() {
        let own = record_with(0.002, 1.0, CELL);
        assert_eq!(depth(&own, 1.0, 0.00014, None), 0.0);
        // The same rut a few cells ahead is read.
        let ahead = record_with(0.002, 1.5, 0.45);
        assert_eq!(depth(&ahead, 1.0, 0.00014, None), 0.002);
    }

    /// Rolling onto a deeper rut, the floor it stood on deepens to the rut
    /// ahead in proportion to the distance travelled over the reading's
    /// lead (two cell diagonals here, more than the arc's entry), and
    /// reaches it once the wheel has travelled that far; a shallower floor
    /// ahead is met at once.
    #[test]
    fn a_deeper_floor_is_reached_over_the_arc() {
        let record = record_with(0.002, 2.0, 0.95);
        let (x, sinkage) = (1.0, 0.0005);
        let lead = 2.0 * std::f32::consts::SQRT_2 * CELL;
        assert!(((2.0 * SHAPE.radius * sinkage).sqrt()) < lead);
        assert_eq!(depth(&record, x, sinkage, None), 0.002);
        let travelled = 0.006;
        let expected = 0.002 * travelled / lead;
        let got = depth(&record, x, sinkage, Some((0.0, travelled)));
        assert!((got - expected).abs() < 1e-6 * 0.002, "{got} {expected}");
        assert_eq!(depth(&record, x, sinkage, Some((0.0, 2.0 * lead))), 0.002);
        assert_eq!(depth(&record, x, sinkage, Some((0.003, travelled))), 0.002);
    }
}
