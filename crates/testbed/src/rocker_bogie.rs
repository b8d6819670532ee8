//! A six-wheel rocker-bogie rover in plain Rapier (z up, heading +x), built
//! as NASA's Mars rovers are: on each side a rocker on a revolute joint to
//! the body carries the front wheel and, at its rear end, a bogie on a
//! revolute joint that carries the middle and the rear wheel; a
//! differential bar across the top of the body, on a revolute joint about
//! the heading, is tied by a rod to each rocker, so that when one rocker
//! pitches up the other pitches down and the body takes their mean. The
//! four corner wheels steer on knuckles held by position motors; all six
//! are driven. No springs: every wheel follows the ground through the
//! linkage alone.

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
        }
    }
}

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

fn knuckle_shape() -> ColliderBuilder {
    let e = KNUCKLE_HALF_EXTENTS;
    ColliderBuilder::cuboid(e.x, e.y, e.z)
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
    /// The wheels in the plugin, in that order.
    pub wheels: [WheelHandle; 6],
    /// The steering joints: front-left, front-right, rear-left, rear-right.
    pub steering: [ImpulseJointHandle; 4],
    spec: RockerBogieSpec,
}

impl RockerBogie {
    /// Spawns the rover with its wheels' lowest points on the plane z = 0
    /// of `pose`, heading along the pose's x; its wheels are soil wheels of
    /// `world`'s plugin in `mode` with `regularization`.
    pub fn spawn_in(
        world: &mut SoilWorld,
        spec: &RockerBogieSpec,
        pose: Pose,
        mode: ApplicationMode,
        regularization: Regularization,
    ) -> Self {
        let layout = Layout::of(spec);
        let physics = &mut world.physics;
        let (bodies, colliders, joints) = (
            &mut physics.bodies,
            &mut physics.colliders,
            &mut physics.impulse_joints,
        );
        let mut part = |at: Vector, collider: ColliderBuilder| {
            let handle = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(pose * Pose::from_translation(at))
                    .can_sleep(false),
            );
            (
                handle,
                colliders.insert_with_parent(collider, handle, bodies),
            )
        };
        // The linkage's parts collide with nothing: the wheels carry the
        // rover, the body meets what it runs into.
        let ghost = |collider: ColliderBuilder, mass: f32| {
            collider
                .mass(mass)
                .collision_groups(InteractionGroups::none())
        };
        let e = layout.half_extents;
        let parts_mass = 6.0 * spec.wheel_mass
            + 4.0 * spec.arm_mass
            + 4.0 * KNUCKLE_MASS
            + 3.0 * SMALL_PART_MASS;
        let (body, _) = part(
            layout.body,
            ColliderBuilder::cuboid(e.x, e.y, e.z).mass(spec.mass - parts_mass),
        );
        let r = spec.wheel_radius;
        let mut wheel_bodies = [body; 6];
        let mut hubs = [body; 6];
        let mut wheel_colliders = [ColliderHandle::invalid(); 6];
        let mut steering = Vec::with_capacity(4);
        let revolute = |axis: Vector, anchor1: Vector, anchor2: Vector| {
            RevoluteJointBuilder::new(axis)
                .local_anchor1(anchor1)
                .local_anchor2(anchor2)
                .contacts_enabled(false)
        };
        let mut rockers = [body; 2];
        for (side, sign) in [(0, 1.0f32), (1, -1.0)] {
            let y = |v: Vector| Vector::new(v.x, sign * v.y, v.z);
            let rocker_at = y(layout.rocker);
            let bogie_at = y(layout.bogie);
            let (rocker, _) = part(rocker_at, ghost(ColliderBuilder::ball(0.1), spec.arm_mass));
            joints.insert(
                body,
                rocker,
                revolute(Vector::Y, rocker_at - layout.body, Vector::ZERO),
                true,
            );
            let (bogie, _) = part(bogie_at, ghost(ColliderBuilder::ball(0.1), spec.arm_mass));
            joints.insert(
                rocker,
                bogie,
                revolute(Vector::Y, bogie_at - rocker_at, Vector::ZERO),
                true,
            );
            rockers[side] = rocker;
            // Front on the rocker, middle and rear on the bogie.
            for (row, (parent, parent_at)) in
                [(rocker, rocker_at), (bogie, bogie_at), (bogie, bogie_at)]
                    .into_iter()
                    .enumerate()
            {
                let centre = Vector::new(layout.x_wheels[row], sign * 0.5 * spec.track, r);
                let hub = if row == 1 {
                    parent
                } else {
                    let (knuckle, _) = part(centre, ghost(knuckle_shape(), KNUCKLE_MASS));
                    let steer = revolute(Vector::Z, centre - parent_at, Vector::ZERO)
                        .motor_model(MotorModel::ForceBased)
                        .motor_position(0.0, STEER_STIFFNESS, STEER_DAMPING);
                    steering.push((
                        2 * (row / 2) + side,
                        joints.insert(parent, knuckle, steer, true),
                    ));
                    knuckle
                };
                let hub_at = if row == 1 { parent_at } else { centre };
                let (wheel, collider) = part(
                    centre,
                    ColliderBuilder::cylinder(0.5 * spec.wheel_width, r)
                        .mass(spec.wheel_mass)
                        .friction(0.8),
                );
                joints.insert(
                    hub,
                    wheel,
                    revolute(Vector::Y, centre - hub_at, Vector::ZERO),
                    true,
                );
                let k = 2 * row + side;
                wheel_bodies[k] = wheel;
                hubs[k] = hub;
                wheel_colliders[k] = collider;
            }
        }
        // The differential: a bar across the top of the body, turning about
        // the heading, its ends tied by rods to a point of each rocker ahead
        // of its pivot, which rises and falls as the rocker pitches.
        let (bar, _) = part(
            layout.bar,
            ghost(
                ColliderBuilder::capsule_y(0.5 * spec.track - 0.45, 0.04),
                SMALL_PART_MASS,
            ),
        );
        joints.insert(
            body,
            bar,
            revolute(Vector::X, layout.bar - layout.body, Vector::ZERO),
            true,
        );
        for (side, sign) in [(0, 1.0f32), (1, -1.0)] {
            let rocker_at = Vector::new(layout.rocker.x, sign * layout.rocker.y, layout.rocker.z);
            let end = Vector::new(layout.bar.x, sign * layout.rocker.y, layout.bar.z);
            let lower = Vector::new(layout.bar.x, sign * layout.rocker.y, layout.rocker.z);
            let rod_at = 0.5 * (end + lower);
            let half = 0.5 * (end.z - lower.z);
            let (rod, _) = part(
                rod_at,
                ghost(ColliderBuilder::capsule_z(half, 0.03), SMALL_PART_MASS),
            );
            let spherical = |anchor1: Vector, anchor2: Vector| {
                SphericalJointBuilder::new()
                    .local_anchor1(anchor1)
                    .local_anchor2(anchor2)
                    .contacts_enabled(false)
            };
            joints.insert(bar, rod, spherical(end - layout.bar, end - rod_at), true);
            joints.insert(
                rockers[side],
                rod,
                spherical(lower - rocker_at, lower - rod_at),
                true,
            );
        }
        let plugin = world
            .plugin
            .as_mut()
            .expect("the rover's world has the plugin");
        let wheels = wheel_colliders.map(|collider| {
            let wheel = WheelBuilder::new(collider, r, spec.wheel_width)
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
        });
        steering.sort_by_key(|(k, _)| *k);
        Self {
            body,
            wheel_bodies,
            hubs,
            wheels,
            steering: std::array::from_fn(|k| steering[k].1),
            spec: *spec,
        }
    }

    /// The steering angles \[rad\] (front-left, front-right, rear-left,
    /// rear-right, positive turning left) that turn the rover about a point
    /// `radius` \[m\] to its left (negative: right) on the middle axle's
    /// line, every wheel rolling along its circle; straight ahead for an
    /// infinite radius.
    pub fn steering_for(&self, radius: f32) -> [f32; 4] {
        let layout = Layout::of(&self.spec);
        let half_track = 0.5 * self.spec.track;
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

    /// Sets the steering motors' targets to `angles` \[rad\], as
    /// [`Self::steering_for`] orders them.
    pub fn steer(&self, joints: &mut ImpulseJointSet, angles: [f32; 4]) {
        for (handle, angle) in self.steering.iter().zip(angles) {
            if let Some(joint) = joints.get_mut(*handle, true) {
                joint.data.set_motor_position(
                    JointAxis::AngX,
                    angle,
                    STEER_STIFFNESS,
                    STEER_DAMPING,
                );
            }
        }
    }

    /// Every wheel's torque \[N m\] of the spec's motor commanded at
    /// `throttle` in [-1, 1] (its sign the direction), at its spin relative
    /// to its hub.
    pub fn motor_torques(&self, bodies: &RigidBodySet, throttle: f32) -> [f32; 6] {
        let throttle = throttle.clamp(-1.0, 1.0);
        std::array::from_fn(|k| {
            let (Some(wheel), Some(hub)) =
                (bodies.get(self.wheel_bodies[k]), bodies.get(self.hubs[k]))
            else {
                return 0.0;
            };
            let axle = wheel.position().rotation * Vector::Y;
            let spin = (wheel.angvel() - hub.angvel()).dot(axle);
            throttle * self.spec.motor.torque(f64::from(spin * throttle.signum())) as f32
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
