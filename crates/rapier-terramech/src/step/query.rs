//! Stage 1, the contact query: where a wheel touches soil, its sinkage and
//! contact frame, from a direct query at the current poses (the narrow
//! phase's manifolds are one step stale when the pre-step reads them).

use rapier3d::prelude::*;
use terramech::Model;

use crate::soil::SoilSet;
use crate::wheel::Wheel;

/// A distance from the wheel centre to the soil surface below this fraction
/// of the radius gives no usable normal (the centre is on the surface).
const MIN_CENTRE_DISTANCE: f32 = 1e-6;

/// An axle within asin(1e-3), 0.06 degrees, of the soil normal has no
/// rolling direction that f32 resolves reliably.
const MIN_HEADING_LENGTH: f32 = 1e-3;

/// A wheel on its deepest soil at the step's start.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WheelContact {
    /// The wheel's body (dynamic and enabled).
    pub body: RigidBodyHandle,
    /// The body carrying the soil collider, if it has one.
    pub soil_body: Option<RigidBodyHandle>,
    /// The wheel centre \[m\].
    pub centre_ws: Vector,
    /// Where and how deep it touches.
    pub frame: ContactFrame,
    /// The soil's model.
    pub model: Model,
}

/// The wheel's contact with the soil it sinks deepest into, among the soil
/// colliders the broad phase pairs it with; None when the wheel is not on a
/// dynamic, enabled body, has a non-finite pose, or touches no soil.
pub(crate) fn query(
    wheel: &Wheel,
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    narrow_phase: &NarrowPhase,
    soils: &SoilSet,
) -> Option<WheelContact> {
    let collider = colliders.get(wheel.collider)?;
    let body_handle = collider.parent()?;
    let body = bodies.get(body_handle)?;
    if !body.is_dynamic() || !body.is_enabled() {
        return None;
    }
    let centre_ws = collider_pose_ws(collider, bodies).translation;
    let axle_ws = body.position().rotation * wheel.axle_local;
    if !centre_ws.is_finite() || !axle_ws.is_finite() {
        return None;
    }
    let shape = WheelShape::of(wheel);
    let mut best: Option<(ContactFrame, Model)> = None;
    let frame_with = |other: ColliderHandle| {
        let soil_collider = colliders.get(other)?;
        let pose = collider_pose_ws(soil_collider, bodies);
        contact_with(other, soil_collider, &pose, centre_ws, axle_ws, shape)
    };
    let consider = |best: &mut Option<(ContactFrame, Model)>, other, model: &Model| {
        if let Some(frame) = frame_with(other)
            && best.as_ref().is_none_or(|(b, _)| deeper(&frame, b))
        {
            *best = Some((frame, *model));
        }
    };
    for pair in narrow_phase.contact_pairs_with(wheel.collider) {
        let other = if pair.collider1 == wheel.collider {
            pair.collider2
        } else {
            pair.collider1
        };
        if let Some(model) = soils.get(other) {
            consider(&mut best, other, model);
        }
    }
    if best.is_none() {
        // The narrow phase pairs a collider only in the step after it
        // came within reach (a wheel just spawned or teleported): without
        // this, such a wheel would get no soil for a step, fall, and land
        // spinning.
        for (other, model) in soils_near(soils, colliders, bodies, shape.aabb(centre_ws)) {
            consider(&mut best, other, model);
        }
    }
    let (frame, model) = best?;
    Some(WheelContact {
        body: body_handle,
        soil_body: colliders.get(frame.soil).and_then(|c| c.parent()),
        centre_ws,
        frame,
        model,
    })
}

/// The soil colliders whose bounding boxes at their bodies' current poses
/// meet `aabb`, scanned directly: the broad and narrow phases know a
/// collider only from the step after it came within reach.
pub(crate) fn soils_near<'a>(
    soils: &'a SoilSet,
    colliders: &'a ColliderSet,
    bodies: &'a RigidBodySet,
    aabb: Aabb,
) -> impl Iterator<Item = (ColliderHandle, &'a Model)> {
    soils.iter().filter(move |(handle, _)| {
        colliders.get(*handle).is_some_and(|c| {
            c.shape()
                .compute_aabb(&collider_pose_ws(c, bodies))
                .intersects(&aabb)
        })
    })
}

/// Whether `a` is the deeper contact; equal sinkages go to the lower
/// collider index, so that the choice does not depend on the order the
/// soils are visited in.
pub(crate) fn deeper(a: &ContactFrame, b: &ContactFrame) -> bool {
    match a.sinkage.total_cmp(&b.sinkage) {
        std::cmp::Ordering::Equal => a.soil.0.into_raw_parts() < b.soil.0.into_raw_parts(),
        order => order.is_gt(),
    }
}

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
    /// The contact point: the middle of the sunk part of the tread's
    /// lowest line ([`WheelShape::contact_point`]).
    pub point_ws: Vector,
}

/// The wheel as the query sees it: a cylinder (its tread) about its axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WheelShape {
    /// Radius \[m\].
    pub radius: f32,
    /// Half the width \[m\].
    pub half_width: f32,
}

impl WheelShape {
    /// The tread of a body wheel.
    pub(crate) fn of(wheel: &Wheel) -> Self {
        Self {
            radius: wheel.radius(),
            half_width: 0.5 * wheel.geometry.width() as f32,
        }
    }

    /// The farthest any point of the tread is from the centre \[m\].
    pub(crate) fn reach(&self) -> f32 {
        self.radius.hypot(self.half_width)
    }

    /// The box around the tread centred at `centre_ws`.
    pub(crate) fn aabb(&self, centre_ws: Vector) -> Aabb {
        let reach = Vector::splat(self.reach());
        Aabb::new(centre_ws - reach, centre_ws + reach)
    }

    /// Where the tread meets the soil, for a soil normal `normal_ws`
    /// (unit).
    ///
    /// The tread's lowest line is the rim's bottom across the width,
    /// w a - r d (d the normal's direction in the wheel's plane, w along
    /// the axle a in [-b/2, b/2]); a cambered wheel tilts it by |a.n|, and
    /// its lowest point, r |d.n| + (b/2) |a.n| below the centre, is on the
    /// lower face's rim.
    fn tread(&self, axle_ws: Vector, normal_ws: Vector) -> Tread {
        let along_axle = axle_ws.dot(normal_ws);
        let in_plane = normal_ws - axle_ws * along_axle;
        let length = in_plane.length();
        // A wheel lying flat touches with its whole face; its centre
        // stands for it.
        let rim = if length > MIN_HEADING_LENGTH {
            in_plane * (self.radius / length)
        } else {
            Vector::ZERO
        };
        Tread {
            lowest: rim.dot(normal_ws) + self.half_width * along_axle.abs(),
            bottom: -rim,
            along_axle,
        }
    }

    /// The contact point from the centre, for the wheel's `sinkage` of the
    /// tread's lowest point: the middle of the part of the lowest line below
    /// the surface. That is the whole width on a level axle (the centre
    /// plane's lowest point) and the lower face's rim for a wheel on its
    /// edge; it moves between them continuously, where the lowest point
    /// itself would jump from face to face as the camber changes sign.
    fn contact_point(&self, tread: &Tread, axle_ws: Vector, sinkage: f32) -> Vector {
        let tilt = tread.along_axle.abs();
        // u from the centre towards the upper face: sunk over
        // [-b/2, min(b/2, z / tilt - b/2)].
        let upper_end = if tilt * self.half_width * 2.0 > sinkage {
            sinkage / tilt - self.half_width
        } else {
            self.half_width
        };
        let middle = 0.5 * (upper_end - self.half_width);
        tread.bottom + axle_ws * (middle * tread.along_axle.signum())
    }
}

/// The tread's lowest line against one soil normal ([`WheelShape::tread`]).
struct Tread {
    /// How far its lowest point is below the centre, along -n \[m\].
    lowest: f32,
    /// Its point in the centre plane, from the centre \[m\].
    bottom: Vector,
    /// a.n, the axle's tilt out of the terrain plane.
    along_axle: f32,
}

/// The contact of a wheel of `shape` centred at `centre_ws` with axle
/// `axle_ws` (unit) against `collider`, if it touches it.
///
/// The nearest surface point to the centre gives the normal; the sinkage
/// is the depth of the wheel's lowest rim point below the plane through
/// that point, exact for a wheel on a plane whatever its camber (a level
/// axle's lowest point is r below the centre, a cambered one's
/// r cos(gamma) + (b/2) sin(gamma)). A centre inside the shape (or behind a
/// heightfield's surface) counts its distance as depth.
pub(crate) fn contact_with(
    handle: ColliderHandle,
    collider: &Collider,
    pose_ws: &Pose,
    centre_ws: Vector,
    axle_ws: Vector,
    shape: WheelShape,
) -> Option<ContactFrame> {
    // A heightfield is a surface over its footprint, not a solid: past its
    // side its nearest point is its boundary edge, whose offset to the
    // centre is no surface normal, and taken as a plane it tilts towards
    // the wheel (at the seam of two soil heightfields, 24 degrees for the
    // demo rover, into which the tread's corner sinks deeper than into the
    // neighbour the wheel stands on).
    if let Some(heightfield) = collider.shape().as_heightfield() {
        let local = pose_ws.inverse_transform_point(centre_ws);
        let footprint = heightfield.root_aabb();
        let inside = |v: f32, lo: f32, hi: f32| (lo..=hi).contains(&v);
        if !(inside(local.x, footprint.mins.x, footprint.maxs.x)
            && inside(local.z, footprint.mins.z, footprint.maxs.z))
        {
            return None;
        }
    }
    // The lowest point is at most sqrt(r^2 + (b/2)^2) from the centre: a
    // surface that far is every sinkage from 0 (centre above it) to twice
    // that (below); the bounded search visits only the heightfield cells
    // under the wheel instead of a cell-wide neighbourhood.
    let projection =
        collider
            .shape()
            .project_point_with_max_dist(pose_ws, centre_ws, false, shape.reach())?;
    let offset = centre_ws - projection.point;
    let distance = offset.length();
    if !distance.is_finite() || distance < MIN_CENTRE_DISTANCE * shape.radius {
        return None;
    }
    let (normal_ws, height) = if projection.is_inside {
        (-offset / distance, -distance)
    } else {
        (offset / distance, distance)
    };
    let centre = frame_on_plane(handle, normal_ws, height, centre_ws, axle_ws, shape);
    let Some(heightfield) = collider.shape().as_heightfield() else {
        return centre;
    };
    // The plane through the point nearest the centre is the face under the
    // middle of the tread; a wide tread over a valley of the heightfield's
    // faces bears on the face under its lower edge instead, and with only
    // the middle's plane a wheel resting on that edge left the soil
    // whenever the face nearest its centre changed.
    let bottom = shape.tread(axle_ws, normal_ws).bottom;
    let mut deepest = centre;
    for side in [-1.0f32, 1.0] {
        let edge_ws = centre_ws + axle_ws * (side * shape.half_width) + bottom;
        let Some((face_normal, on_face)) =
            face_under(heightfield, pose_ws.inverse_transform_point(edge_ws))
        else {
            continue;
        };
        let face_normal_ws = pose_ws.rotation * face_normal;
        // Against a face tilted the other way, the tread's lowest point is
        // its other edge, over another face.
        if side * axle_ws.dot(face_normal_ws) > 0.0 {
            continue;
        }
        let height = (centre_ws - pose_ws.transform_point(on_face)).dot(face_normal_ws);
        let depth = shape.tread(axle_ws, face_normal_ws).lowest - height;
        if depth > deepest.map_or(0.0, |frame| frame.sinkage) {
            deepest = frame_on_plane(handle, face_normal_ws, height, centre_ws, axle_ws, shape);
        }
    }
    deepest
}

/// The face of `heightfield` straight above or below `local` (in the
/// heightfield's frame): its unit normal, pointing up, and one of its
/// corners; None off the footprint or over a removed face. Found from the
/// cell under the point, with no search.
fn face_under(heightfield: &HeightField, local: Vector) -> Option<(Vector, Vector)> {
    let (i, j) = heightfield.cell_at_point(local)?;
    let (first, second) = heightfield.triangles_at(i, j);
    // Which side of a triangle's edge (a, b) the point's vertical line
    // passes, in the horizontal plane.
    let side = |a: Vector, b: Vector| (b.x - a.x) * (local.z - a.z) - (b.z - a.z) * (local.x - a.x);
    let contains = |t: &Triangle| {
        let sides = [side(t.a, t.b), side(t.b, t.c), side(t.c, t.a)];
        sides.iter().all(|s| *s >= 0.0) || sides.iter().all(|s| *s <= 0.0)
    };
    let face = match (first, second) {
        (Some(a), Some(b)) => {
            if contains(&a) {
                a
            } else {
                b
            }
        }
        (Some(t), None) | (None, Some(t)) if contains(&t) => t,
        _ => return None,
    };
    let normal = (face.b - face.a).cross(face.c - face.a);
    let normal = if normal.y < 0.0 { -normal } else { normal };
    let length = normal.length();
    (length > 0.0 && length.is_finite()).then(|| (normal / length, face.a))
}

/// The contact of a wheel of `shape` centred at `centre_ws` with axle
/// `axle_ws` (unit) against the plane of unit normal `normal_ws` (out of
/// the soil) `height` \[m\] below the centre, if it touches it.
pub(crate) fn frame_on_plane(
    handle: ColliderHandle,
    normal_ws: Vector,
    height: f32,
    centre_ws: Vector,
    axle_ws: Vector,
    shape: WheelShape,
) -> Option<ContactFrame> {
    let tread = shape.tread(axle_ws, normal_ws);
    let depth = tread.lowest - height;
    if depth <= 0.0 {
        return None;
    }
    let forward = axle_ws.cross(normal_ws);
    let length = forward.length();
    // An axle along the normal (a wheel lying flat) has no rolling direction;
    // any tangent keeps the soil carrying it rather than letting it fall
    // through.
    let forward_ws = if length < MIN_HEADING_LENGTH {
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
        point_ws: centre_ws + shape.contact_point(&tread, axle_ws, depth),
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

#[cfg(test)]
mod tests {
    use super::*;

    const RADIUS: f32 = 0.25;
    const HALF_WIDTH: f32 = 0.2;

    /// Two faces across the axle (z): level for z < 0 and rising at
    /// `slope` for z > 0, over x in [-1, 1] and z in [-1, 1]; the
    /// heights do not vary along x, so each cell's two triangles share
    /// their plane.
    fn crease(slope: f32) -> Collider {
        let heights = Array2::new(3, 2, vec![0.0, 0.0, slope, 0.0, 0.0, slope]);
        ColliderBuilder::heightfield(heights, Vector::new(2.0, 1.0, 2.0)).build()
    }

    /// The contact of a level wheel (axle along z) centred at z = -0.1,
    /// `height` above the level face.
    fn contact(collider: &Collider, height: f32) -> Option<ContactFrame> {
        contact_with(
            ColliderHandle::invalid(),
            collider,
            &Pose::IDENTITY,
            Vector::new(0.0, height, -0.1),
            Vector::Z,
            WheelShape {
                radius: RADIUS,
                half_width: HALF_WIDTH,
            },
        )
    }

    /// The +z edge, 0.1 m past the crease, dips into the rising face while
    /// the face nearest the centre, the level one, is 2 mm below the rim:
    /// the sinkage is the edge's depth below the rising plane,
    /// (s 0.1 - 0.002) / sqrt(1 + s^2), along that plane's normal.
    #[test]
    fn a_tread_edge_over_a_rising_face_bears_on_it() {
        let slope = 0.2;
        let frame = contact(&crease(slope), RADIUS + 0.002).expect("the edge touches");
        let norm = (1.0 + slope * slope).sqrt();
        let expected = (slope * (HALF_WIDTH - 0.1) - 0.002) / norm;
        assert!(
            (frame.sinkage - expected).abs() < 1e-6,
            "sinkage {} m, expected {expected} m",
            frame.sinkage
        );
        let normal = Vector::new(0.0, 1.0, -slope) / norm;
        assert!(
            frame.normal_ws.distance(normal) < 1e-6,
            "{:?}",
            frame.normal_ws
        );
    }

    /// Over a face falling away past the crease, the level face under the
    /// rest of the tread carries it: the sinkage is the 1 mm the rim is
    /// below that face, not the depth of the -z edge under the falling
    /// face's plane carried across the crease.
    #[test]
    fn a_tread_edge_over_a_falling_face_leaves_the_level_face_bearing() {
        let frame = contact(&crease(-0.2), RADIUS - 0.001).expect("the rim touches");
        assert!(
            (frame.sinkage - 0.001).abs() < 1e-6,
            "sinkage {} m",
            frame.sinkage
        );
        assert!(frame.normal_ws.distance(Vector::Y) < 1e-6);
    }
}
