//! A car as users build one, in three common layouts, for the tests that
//! the soil carries any vehicle: a 1200 kg chassis on four 20 kg wheels
//! (r = 0.35 m, b = 0.25 m), z up, heading +x, its wheels' lowest points on
//! z = 0 at rest.

use rapier_terramech::{Terramech, WheelBuilder, WheelHandle};
use rapier3d::prelude::*;

use crate::world::SoilWorld;

/// How the wheels hang from the chassis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Revolute impulse joints straight to the chassis.
    Revolute,
    /// Each wheel on a revolute joint to a 10 kg upright, the upright on a
    /// sprung prismatic joint (limits and a position motor) to the chassis.
    SprungUpright,
    /// Revolute multibody joints, the chassis the root.
    Multibody,
}

impl Layout {
    /// Every layout.
    pub const ALL: [Layout; 3] = [Layout::Revolute, Layout::SprungUpright, Layout::Multibody];
}

/// The car's dimensions and masses (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarSpec {
    /// Chassis mass \[kg\].
    pub chassis_mass: f32,
    /// Wheel mass \[kg\].
    pub wheel_mass: f32,
    /// Upright mass \[kg\] ([`Layout::SprungUpright`]).
    pub upright_mass: f32,
    /// Wheel radius \[m\].
    pub wheel_radius: f32,
    /// Wheel width \[m\].
    pub wheel_width: f32,
    /// Distance between the axles \[m\].
    pub wheelbase: f32,
    /// Distance between left and right wheel centres \[m\].
    pub track: f32,
    /// Suspension stiffness \[N/m\] and damping \[N s/m\] per wheel.
    pub spring: (f32, f32),
}

impl Default for CarSpec {
    fn default() -> Self {
        Self {
            chassis_mass: 1200.0,
            wheel_mass: 20.0,
            upright_mass: 10.0,
            wheel_radius: 0.35,
            wheel_width: 0.25,
            wheelbase: 2.6,
            track: 1.5,
            // 1.6 Hz and a damping ratio of about 0.4 for a quarter car.
            spring: (30_000.0, 2_500.0),
        }
    }
}

impl CarSpec {
    /// The car's total mass in `layout` \[kg\].
    pub fn mass(&self, layout: Layout) -> f32 {
        let upright = if layout == Layout::SprungUpright {
            self.upright_mass
        } else {
            0.0
        };
        self.chassis_mass + 4.0 * (self.wheel_mass + upright)
    }
}

/// A spawned car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    /// The chassis body.
    pub chassis: RigidBodyHandle,
    /// The bodies the wheels' drive torques react on (the chassis or the
    /// uprights), front-left, front-right, rear-left, rear-right.
    pub hubs: [RigidBodyHandle; 4],
    /// The wheel bodies, in the same order.
    pub wheel_bodies: [RigidBodyHandle; 4],
    /// The wheels in the plugin, in the same order.
    pub wheels: [WheelHandle; 4],
}

impl Car {
    /// Spawns the car into `world` (which must have the plugin) at rest,
    /// its wheels touching the plane z = 0, its springs preloaded for the
    /// world's gravity.
    pub fn spawn(world: &mut SoilWorld, spec: &CarSpec, layout: Layout) -> Self {
        let plugin: &mut Terramech = world.plugin.as_mut().expect("a car needs the soil plugin");
        let physics = &mut world.physics;
        let bodies = &mut physics.bodies;
        let colliders = &mut physics.colliders;
        let r = spec.wheel_radius;
        let chassis_centre = Vector::new(0.0, 0.0, r + 0.3);
        let chassis = bodies.insert(RigidBodyBuilder::dynamic().translation(chassis_centre));
        colliders.insert_with_parent(
            ColliderBuilder::cuboid(0.5 * spec.wheelbase + 0.4, 0.5 * spec.track - 0.3, 0.2)
                .mass(spec.chassis_mass),
            chassis,
            bodies,
        );
        let (hx, hy) = (0.5 * spec.wheelbase, 0.5 * spec.track);
        let corners = [(hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)];
        let mut hubs = [chassis; 4];
        let mut wheel_bodies = [chassis; 4];
        let mut wheels = Vec::with_capacity(4);
        for (k, (x, y)) in corners.into_iter().enumerate() {
            let centre = Vector::new(x, y, r);
            let body = bodies.insert(RigidBodyBuilder::dynamic().translation(centre));
            let collider = colliders.insert_with_parent(
                ColliderBuilder::cylinder(0.5 * spec.wheel_width, r)
                    .mass(spec.wheel_mass)
                    .friction(0.8),
                body,
                bodies,
            );
            let axle = |anchor: Vector| {
                RevoluteJointBuilder::new(Vector::Y)
                    .local_anchor1(anchor)
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false)
            };
            match layout {
                Layout::Revolute => {
                    physics.impulse_joints.insert(
                        chassis,
                        body,
                        axle(centre - chassis_centre),
                        true,
                    );
                }
                Layout::Multibody => {
                    physics
                        .multibody_joints
                        .insert(chassis, body, axle(centre - chassis_centre), true)
                        .expect("a wheel on the chassis makes no loop");
                }
                Layout::SprungUpright => {
                    let upright = bodies.insert(RigidBodyBuilder::dynamic().translation(centre));
                    colliders.insert_with_parent(
                        ColliderBuilder::ball(0.05)
                            .mass(spec.upright_mass)
                            .collision_groups(InteractionGroups::none()),
                        upright,
                        bodies,
                    );
                    // Preloaded to carry the chassis at the spawn height
                    // under the world's gravity, as a car's ride height is
                    // set: the chassis does not fall onto its springs.
                    let (stiffness, damping) = spec.spring;
                    let preload = 0.25 * spec.chassis_mass * physics.gravity.length() / stiffness;
                    let strut = PrismaticJointBuilder::new(Vector::Z)
                        .local_anchor1(centre - chassis_centre)
                        .local_anchor2(Vector::ZERO)
                        .limits([-0.2, 0.2])
                        .motor_model(MotorModel::ForceBased)
                        .motor_position(-preload, stiffness, damping)
                        .contacts_enabled(false);
                    physics.impulse_joints.insert(chassis, upright, strut, true);
                    physics
                        .impulse_joints
                        .insert(upright, body, axle(Vector::ZERO), true);
                    hubs[k] = upright;
                }
            }
            let wheel = WheelBuilder::new(collider, r, spec.wheel_width)
                .build()
                .expect("the car's wheel parameters are valid");
            wheels.push(plugin.wheels.insert(wheel, colliders, bodies));
            wheel_bodies[k] = body;
        }
        Self {
            chassis,
            hubs,
            wheel_bodies,
            wheels: wheels.try_into().expect("four wheels"),
        }
    }

    /// Applies `torque` \[N m\] about every wheel's axle (positive drives
    /// forward), each reacting on its hub. Replaces the previous torques.
    pub fn drive(&self, bodies: &mut RigidBodySet, torque: f32) {
        for body in self.hubs {
            if let Some(hub) = bodies.get_mut(body) {
                hub.reset_torques(true);
            }
        }
        for (hub, wheel) in self.hubs.iter().zip(self.wheel_bodies) {
            let Some(axle) = bodies.get(*hub).map(|b| b.position().rotation * Vector::Y) else {
                continue;
            };
            if let Some(hub) = bodies.get_mut(*hub) {
                hub.add_torque(-axle * torque, true);
            }
            if let Some(wheel) = bodies.get_mut(wheel) {
                wheel.reset_torques(true);
                wheel.add_torque(axle * torque, true);
            }
        }
    }
}
