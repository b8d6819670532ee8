//! A six-wheel rocker-bogie rover, described once ([`Linkage`]: its parts
//! and joints in its z-up frame, heading +x) and built in plain Rapier by
//! [`RockerBogie::spawn_in`] or by any other front end (the demo's Bevy
//! one). It is built as NASA's Mars rovers are: on each side a rocker on a
//! revolute joint to the body carries the front wheel and, at its rear
//! end, a bogie on a revolute joint that carries the middle and the rear
//! wheel; a differential bar across the top of the body, on a revolute
//! joint about the heading, is tied by a rod to each rocker, so that when
//! one rocker pitches up the other pitches down and the body takes their
//! mean. The four corner wheels steer on knuckles held by position motors;
//! all six are driven. No springs: every wheel follows the ground through
//! the linkage alone.

use rapier_terramech::{ApplicationMode, Regularization, WheelBuilder, WheelHandle};
use rapier3d::prelude::*;

use terramech::steady::Actuation;

use crate::world::SoilWorld;

/// The rover's dimensions and masses (SI).
///
/// The default is of the Curiosity class: 899 kg in all, 3 m long and 2.7 m
/// wide (NASA/JPL, "Learn About Me: Curiosity", mars.jpl.nasa.gov), six
/// wheels 0.50 m in diameter and about 0.40 m wide (NASA/JPL image
/// captions, 2008 and 2014) on a 2.2 m wheelbase, the body 0.6 m above the
/// ground (NASA/JPL, "Next NASA Mars Rover Gets Its Wheels", 2009). The
/// track follows from the width less a wheel's; the split of the mass
/// between body, arms and wheels, the middle wheel's place and the pivots'
/// heights are this project's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockerBogieSpec {
    /// Total mass \[kg\].
    pub mass: f32,
    /// Each wheel's mass \[kg\].
    pub wheel_mass: f32,
    /// Each rocker's and each bogie's mass \[kg\].
    pub arm_mass: f32,
    /// Wheel radius \[m\].
    pub wheel_radius: f32,
    /// Wheel width \[m\].
    pub wheel_width: f32,
    /// From the front to the rear axle \[m\].
    pub wheelbase: f32,
    /// Between the left and right wheel centres \[m\].
    pub track: f32,
    /// The body's underside above the ground \[m\].
    pub clearance: f32,
    /// Each wheel's motor.
    pub motor: Actuation,
    /// How fast a steering actuator turns its wheel \[rad/s\].
    pub steering_rate: f32,
}

impl Default for RockerBogieSpec {
    fn default() -> Self {
        Self {
            mass: 899.0,
            wheel_mass: 15.0,
            arm_mass: 20.0,
            wheel_radius: 0.25,
            wheel_width: 0.4,
            wheelbase: 2.2,
            track: 2.7 - 0.4,
            clearance: 0.6,
            // Full torque to 4 rad/s (1 m/s), none past 6 rad/s (1.5
            // m/s): a rover's pace, whose 150 N m a wheel climb the demo's
            // 15 degree ramp (the slope's pull is 2.3 kN, the six wheels'
            // 3.6 kN).
            motor: Actuation::new(150.0, 4.0, 6.0).expect("the motor law is valid"),
            // The tightest turn's 39 degrees in half a second: snapped
            // there at 1.5 m/s, the corner wheels met the clay at 35
            // degrees of slip, and the load their side forces moved across
            // the rover lifted wheels off the far side.
            steering_rate: 1.5,
        }
    }
}

impl RockerBogieSpec {
    /// The steering angles \[rad\] (front-left, front-right, rear-left,
    /// rear-right, positive turning left) that turn the rover about a point
    /// `radius` \[m\] to its left (negative: right) on the middle axle's
    /// line, every wheel rolling along its circle; straight ahead for an
    /// infinite radius.
    pub fn steering_for(&self, radius: f32) -> [f32; 4] {
        let layout = Layout::of(self);
        let half_track = 0.5 * self.track;
        let corners = [
            (layout.x_wheels[0], half_track),
            (layout.x_wheels[0], -half_track),
            (layout.x_wheels[2], half_track),
            (layout.x_wheels[2], -half_track),
        ];
        corners.map(|(x, y)| {
            if radius.is_finite() {
                ((x - layout.x_wheels[1]) / (radius - y)).atan()
            } else {
                0.0
            }
        })
    }

    /// The steering angles for a driver's `steer` in [-1, 1] (positive
    /// left): a turn of curvature `steer` / [`MIN_TURN_RADIUS`].
    pub fn steering_for_command(&self, steer: f32) -> [f32; 4] {
        let steer = steer.clamp(-1.0, 1.0);
        self.steering_for(if steer == 0.0 {
            f32::INFINITY
        } else {
            MIN_TURN_RADIUS / steer
        })
    }

    /// A steering actuator's angle \[rad\] a step of `dt` \[s\] after it
    /// held `held`, turning towards `target` at [`Self::steering_rate`].
    pub fn steer_towards(&self, held: f32, target: f32, dt: f32) -> f32 {
        let most = self.steering_rate * dt.max(0.0);
        held + (target - held).clamp(-most, most)
    }

    /// A wheel's torque \[N m\] of the spec's motor commanded at
    /// `throttle` in [-1, 1] (its sign the direction) at `spin` \[rad/s\]
    /// relative to its hub.
    pub fn wheel_torque(&self, throttle: f32, spin: f32) -> f32 {
        let throttle = throttle.clamp(-1.0, 1.0);
        throttle * self.motor.torque(f64::from(spin * throttle.signum())) as f32
    }
}

/// The tightest turn [`RockerBogieSpec::steering_for_command`] steers,
/// about a point on the middle axle's line \[m\]: the inner corner wheels
/// turn 39 degrees and the inner middle wheel rolls on a 1.35 m circle.
pub const MIN_TURN_RADIUS: f32 = 2.5;

/// The PGS iterations per solver substep a world with this rover wants
/// (Rapier's `num_internal_pgs_iterations`, default 1; the soil plugin's
/// split steps take at least 4). From the body to a wheel the linkage runs
/// through up to four joints, over arms 34 and differential parts 170
/// times lighter than the 677 kg body, and closes a loop through the
/// differential, which Rapier's iterations hold together only as far as
/// they converge: at full throttle over the firm lane, the widest-open joint
/// gapped by 2.2 mm (median) at the plugin's 4, about 1 mm at 8 and
/// 0.48 mm at 16, and by 10 mm on rigid contacts at Rapier's defaults
/// (`tests/rocker_bogie.rs` measures it). The firm clay bears a wheel
/// 0.07-0.14 mm deep, so a joint opening by a millimetre lifts a wheel off
/// it: all six wheels were down on 0.943, 0.961 and 0.974 of the demo
/// course's steps at 4, 8 and 16.
pub const LINKAGE_PGS_ITERATIONS: usize = 16;

/// Each differential part's mass \[kg\].
const SMALL_PART_MASS: f32 = 4.0;

/// A steering knuckle's mass \[kg\] and shape, the size of a steering
/// actuator's housing: with the inertia of a 5 cm ball between the wheel
/// and its arm, the chain of joints rang and the corner wheels hopped
/// (sinking 2 to 4 cm into the firm clay with loads from 0 to 4 kN),
/// where with this one they roll as the middle wheels do.
const KNUCKLE_MASS: f32 = 10.0;
const KNUCKLE_HALF_EXTENTS: Vector = Vector::new(0.15, 0.15, 0.25);

/// The steering motors' stiffness \[N m/rad\] and damping \[N m s/rad\]:
/// a knuckle settles on its angle within a tenth of a second against the
/// soil's scrub.
const STEER_STIFFNESS: f32 = 2.0e5;
const STEER_DAMPING: f32 = 2.0e3;

/// Where the parts sit, along x from the body's centre and up from the
/// ground \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layout {
    /// The front, middle and rear axles.
    x_wheels: [f32; 3],
    /// The rocker's pivot on the body, and the bogie's on the rocker.
    rocker: Vector,
    bogie: Vector,
    /// The body's centre, its half-extents, and the differential bar's
    /// pivot on its top.
    body: Vector,
    half_extents: Vector,
    bar: Vector,
}

impl Layout {
    fn of(spec: &RockerBogieSpec) -> Self {
        let half_base = 0.5 * spec.wheelbase;
        let x_wheels = [half_base, 0.0, -half_base];
        let r = spec.wheel_radius;
        // The bogie splits its load evenly between the middle and rear
        // wheels; the rocker's pivot sits where the front wheel takes a
        // third of the side's load and the bogie two thirds.
        let x_bogie = 0.5 * (x_wheels[1] + x_wheels[2]);
        let x_rocker = x_wheels[0] - 2.0 / 3.0 * (x_wheels[0] - x_bogie);
        let rocker = Vector::new(x_rocker, 0.5 * spec.track, spec.clearance + 0.1);
        let bogie = Vector::new(x_bogie, 0.5 * spec.track, 0.5 * (r + rocker.z));
        let half_extents = Vector::new(half_base * 0.8, 0.5 * spec.track - 0.45, 0.25);
        let body = Vector::new(0.0, 0.0, spec.clearance + half_extents.z);
        let bar = Vector::new(x_rocker + 0.4, 0.0, body.z + half_extents.z + 0.05);
        Self {
            x_wheels,
            rocker,
            bogie,
            body,
            half_extents,
            bar,
        }
    }
}

/// What a part of the rover is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartKind {
    /// The body, which carries the rest and meets what the rover runs into.
    Body,
    /// A rocker or a bogie.
    Arm,
    /// A corner wheel's steering knuckle.
    Knuckle,
    /// A wheel, with its index: front-left, front-right, middle-left,
    /// middle-right, rear-left, rear-right.
    Wheel(usize),
    /// The differential's bar or one of its rods.
    Differential,
}

/// One rigid part of the rover.
#[derive(Debug, Clone)]
pub struct Part {
    /// What it is.
    pub kind: PartKind,
    /// Its origin in the rover's frame (x ahead, y left, z up, the wheels'
    /// lowest points on z = 0) \[m\]; every part's axes are the rover's.
    pub at: Vector,
    /// Its collider's shape, about its origin.
    pub shape: SharedShape,
    /// Its mass \[kg\].
    pub mass: f32,
}

impl Part {
    /// Whether its collider meets other colliders: the wheels carry the
    /// rover and the body meets what it runs into; the linkage's parts
    /// collide with nothing.
    pub fn collides(&self) -> bool {
        matches!(self.kind, PartKind::Body | PartKind::Wheel(_))
    }
}

/// A joint between two of the rover's parts, its frames in theirs.
#[derive(Debug, Clone, Copy)]
pub struct Link {
    /// The index of the part it hangs from.
    pub parent: usize,
    /// The index of the part it holds.
    pub child: usize,
    /// The joint, contacts between the two disabled.
    pub joint: GenericJoint,
    /// The corner a steering joint turns: 0 front-left, 1 front-right, 2
    /// rear-left, 3 rear-right.
    pub steering: Option<usize>,
}

/// The rover's parts and joints, for any engine front-end to build: the
/// body is part 0.
#[derive(Debug, Clone)]
pub struct Linkage {
    /// The parts.
    pub parts: Vec<Part>,
    /// The joints.
    pub links: Vec<Link>,
}

impl Linkage {
    /// The rover of `spec`.
    pub fn of(spec: &RockerBogieSpec) -> Self {
        let layout = Layout::of(spec);
        let mut parts = Vec::new();
        let mut links = Vec::new();
        let mut part = |kind: PartKind, at: Vector, shape: SharedShape, mass: f32| {
            parts.push(Part {
                kind,
                at,
                shape,
                mass,
            });
            parts.len() - 1
        };
        let e = layout.half_extents;
        let parts_mass = 6.0 * spec.wheel_mass
            + 4.0 * spec.arm_mass
            + 4.0 * KNUCKLE_MASS
            + 3.0 * SMALL_PART_MASS;
        let body = part(
            PartKind::Body,
            layout.body,
            SharedShape::cuboid(e.x, e.y, e.z),
            spec.mass - parts_mass,
        );
        let mut link = |parent: usize, child: usize, joint: GenericJoint, steering| {
            links.push(Link {
                parent,
                child,
                joint,
                steering,
            });
        };
        let revolute = |axis: Vector, anchor1: Vector, anchor2: Vector| {
            RevoluteJointBuilder::new(axis)
                .local_anchor1(anchor1)
                .local_anchor2(anchor2)
                .contacts_enabled(false)
                .build()
                .into()
        };
        let r = spec.wheel_radius;
        let mut rockers = [body; 2];
        for (side, sign) in [(0, 1.0f32), (1, -1.0)] {
            let y = |v: Vector| Vector::new(v.x, sign * v.y, v.z);
            let rocker_at = y(layout.rocker);
            let bogie_at = y(layout.bogie);
            let hub = |row: usize| Vector::new(layout.x_wheels[row], sign * 0.5 * spec.track, r);
            // Beams between the arm's joints: a rocker from its front
            // wheel's knuckle to its bogie's pivot, a bogie from its
            // middle wheel to its rear one.
            let arm = |a: Vector, b: Vector, at: Vector| SharedShape::capsule(a - at, b - at, 0.06);
            let rocker = part(
                PartKind::Arm,
                rocker_at,
                arm(hub(0), bogie_at, rocker_at),
                spec.arm_mass,
            );
            link(
                body,
                rocker,
                revolute(Vector::Y, rocker_at - layout.body, Vector::ZERO),
                None,
            );
            let bogie = part(
                PartKind::Arm,
                bogie_at,
                arm(hub(1), hub(2), bogie_at),
                spec.arm_mass,
            );
            link(
                rocker,
                bogie,
                revolute(Vector::Y, bogie_at - rocker_at, Vector::ZERO),
                None,
            );
            rockers[side] = rocker;
            // Front on the rocker, middle and rear on the bogie.
            for (row, (parent, parent_at)) in
                [(rocker, rocker_at), (bogie, bogie_at), (bogie, bogie_at)]
                    .into_iter()
                    .enumerate()
            {
                let centre = Vector::new(layout.x_wheels[row], sign * 0.5 * spec.track, r);
                let (hub, hub_at) = if row == 1 {
                    (parent, parent_at)
                } else {
                    let e = KNUCKLE_HALF_EXTENTS;
                    let knuckle = part(
                        PartKind::Knuckle,
                        centre,
                        SharedShape::cuboid(e.x, e.y, e.z),
                        KNUCKLE_MASS,
                    );
                    let mut steer = revolute(Vector::Z, centre - parent_at, Vector::ZERO);
                    set_steering(&mut steer, 0.0);
                    link(parent, knuckle, steer, Some(2 * (row / 2) + side));
                    (knuckle, centre)
                };
                let wheel = part(
                    PartKind::Wheel(2 * row + side),
                    centre,
                    SharedShape::cylinder(0.5 * spec.wheel_width, r),
                    spec.wheel_mass,
                );
                link(
                    hub,
                    wheel,
                    revolute(Vector::Y, centre - hub_at, Vector::ZERO),
                    None,
                );
            }
        }
        // The differential: a bar across the top of the body, turning about
        // the heading, its ends tied by rods to a point of each rocker ahead
        // of its pivot, which rises and falls as the rocker pitches.
        let bar = part(
            PartKind::Differential,
            layout.bar,
            SharedShape::capsule_y(0.5 * spec.track - 0.45, 0.04),
            SMALL_PART_MASS,
        );
        link(
            body,
            bar,
            revolute(Vector::X, layout.bar - layout.body, Vector::ZERO),
            None,
        );
        for (side, sign) in [(0, 1.0f32), (1, -1.0)] {
            let rocker_at = Vector::new(layout.rocker.x, sign * layout.rocker.y, layout.rocker.z);
            let end = Vector::new(layout.bar.x, sign * layout.rocker.y, layout.bar.z);
            let lower = Vector::new(layout.bar.x, sign * layout.rocker.y, layout.rocker.z);
            let rod_at = 0.5 * (end + lower);
            let half = 0.5 * (end.z - lower.z);
            let rod = part(
                PartKind::Differential,
                rod_at,
                SharedShape::capsule_z(half, 0.03),
                SMALL_PART_MASS,
            );
            let spherical = |anchor1: Vector, anchor2: Vector| {
                SphericalJointBuilder::new()
                    .local_anchor1(anchor1)
                    .local_anchor2(anchor2)
                    .contacts_enabled(false)
                    .build()
                    .into()
            };
            link(bar, rod, spherical(end - layout.bar, end - rod_at), None);
            link(
                rockers[side],
                rod,
                spherical(lower - rocker_at, lower - rod_at),
                None,
            );
        }
        Self { parts, links }
    }

    /// Each wheel's part and the part it turns on (a knuckle or a bogie),
    /// by wheel index.
    pub fn wheels(&self) -> [(usize, usize); 6] {
        let mut wheels = [(0, 0); 6];
        for link in &self.links {
            if let PartKind::Wheel(k) = self.parts[link.child].kind {
                wheels[k] = (link.child, link.parent);
            }
        }
        wheels
    }
}

/// Sets a steering joint's position motor to hold `angle` \[rad\]
/// (positive turns the wheel left).
pub fn set_steering(joint: &mut GenericJoint, angle: f32) {
    joint
        .set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
        .set_motor_position(JointAxis::AngX, angle, STEER_STIFFNESS, STEER_DAMPING);
}

/// A spawned rocker-bogie rover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockerBogie {
    /// The body.
    pub body: RigidBodyHandle,
    /// Wheel bodies: front-left, front-right, middle-left, middle-right,
    /// rear-left, rear-right.
    pub wheel_bodies: [RigidBodyHandle; 6],
    /// The body each wheel turns on (a knuckle or a bogie), in that order.
    pub hubs: [RigidBodyHandle; 6],
    /// The wheels in the plugin, in that order; None in a world without
    /// the plugin, where they roll on rigid contacts.
    pub wheels: Option<[WheelHandle; 6]>,
    /// The steering joints: front-left, front-right, rear-left, rear-right.
    pub steering: [ImpulseJointHandle; 4],
    spec: RockerBogieSpec,
}

impl RockerBogie {
    /// Spawns the rover with its wheels' lowest points on the plane z = 0
    /// of `pose`, heading along the pose's x; its wheels are soil wheels of
    /// `world`'s plugin, if it has one, in `mode` with `regularization`.
    pub fn spawn_in(
        world: &mut SoilWorld,
        spec: &RockerBogieSpec,
        pose: Pose,
        mode: ApplicationMode,
        regularization: Regularization,
    ) -> Self {
        let linkage = Linkage::of(spec);
        let physics = &mut world.physics;
        let mut handles = Vec::with_capacity(linkage.parts.len());
        for p in &linkage.parts {
            let body = physics.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(pose * Pose::from_translation(p.at))
                    .can_sleep(false),
            );
            let mut collider = ColliderBuilder::new(p.shape.clone()).mass(p.mass);
            if !p.collides() {
                collider = collider.collision_groups(InteractionGroups::none());
            }
            if matches!(p.kind, PartKind::Wheel(_)) {
                collider = collider.friction(0.8);
            }
            let collider =
                physics
                    .colliders
                    .insert_with_parent(collider, body, &mut physics.bodies);
            handles.push((body, collider));
        }
        let mut steering = [ImpulseJointHandle::invalid(); 4];
        for link in &linkage.links {
            let joint = physics.impulse_joints.insert(
                handles[link.parent].0,
                handles[link.child].0,
                link.joint,
                true,
            );
            if let Some(corner) = link.steering {
                steering[corner] = joint;
            }
        }
        let ends = linkage.wheels();
        let wheels = world.plugin.as_mut().map(|plugin| {
            ends.map(|(wheel, _)| {
                let wheel =
                    WheelBuilder::new(handles[wheel].1, spec.wheel_radius, spec.wheel_width)
                        .axle(Vector::Y)
                        .mode(mode)
                        .regularization(regularization)
                        .build()
                        .expect("the rover's wheel parameters are valid");
                plugin.wheels.insert(
                    wheel,
                    &mut world.physics.colliders,
                    &mut world.physics.bodies,
                )
            })
        });
        Self {
            body: handles[0].0,
            wheel_bodies: ends.map(|(wheel, _)| handles[wheel].0),
            hubs: ends.map(|(_, hub)| handles[hub].0),
            wheels,
            steering,
            spec: *spec,
        }
    }

    /// Sets the steering motors' targets to `angles` \[rad\], as
    /// [`RockerBogieSpec::steering_for`] orders them.
    pub fn steer(&self, joints: &mut ImpulseJointSet, angles: [f32; 4]) {
        for (handle, angle) in self.steering.iter().zip(angles) {
            if let Some(joint) = joints.get_mut(*handle, true) {
                set_steering(&mut joint.data, angle);
            }
        }
    }

    /// Every wheel's torque \[N m\] of the spec's motor commanded at
    /// `throttle` in [-1, 1] (its sign the direction), at its spin relative
    /// to its hub.
    pub fn motor_torques(&self, bodies: &RigidBodySet, throttle: f32) -> [f32; 6] {
        std::array::from_fn(|k| {
            let (Some(wheel), Some(hub)) =
                (bodies.get(self.wheel_bodies[k]), bodies.get(self.hubs[k]))
            else {
                return 0.0;
            };
            let axle = wheel.position().rotation * Vector::Y;
            self.spec
                .wheel_torque(throttle, (wheel.angvel() - hub.angvel()).dot(axle))
        })
    }

    /// Applies `torques` \[N m\] about each wheel's axle (positive drives
    /// forward), with their reactions on the hubs; replaces the previous
    /// call's.
    pub fn drive(&self, bodies: &mut RigidBodySet, torques: [f32; 6]) {
        for hub in self.hubs {
            if let Some(hub) = bodies.get_mut(hub) {
                hub.reset_torques(true);
            }
        }
        for (k, torque) in torques.into_iter().enumerate() {
            let Some(wheel) = bodies.get_mut(self.wheel_bodies[k]) else {
                continue;
            };
            let axle = wheel.position().rotation * Vector::Y;
            wheel.reset_torques(true);
            wheel.add_torque(axle * torque, true);
            if let Some(hub) = bodies.get_mut(self.hubs[k]) {
                hub.add_torque(-axle * torque, true);
            }
        }
    }
}
