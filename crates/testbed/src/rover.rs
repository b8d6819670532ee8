//! The four-wheel rover of the demo and the benchmarks, in a plain Rapier
//! world (z up, heading +x): a chassis box and four driven wheels on
//! revolute joints, each wheel a soil wheel of the plugin.

use rapier_terramech::{
    ApplicationMode, RaycastWheelBuilder, Regularization, SoilVehicle, SoilVehicleHandle,
    Suspension, Terramech, WheelBuilder, WheelHandle,
};
use rapier3d::control::{DynamicRayCastVehicleController, WheelTuning};
use rapier3d::prelude::*;
use terramech::steady::Actuation;

use crate::world::SoilWorld;

/// The rover's wheel motors: the paper's eq. (19) law with full torque up
/// to 8 rad/s (2.2 m/s rolling) falling to zero at 12 rad/s (3.4 m/s), so
/// the rover keeps a rover's pace on any ground.
pub fn motor() -> Actuation {
    Actuation::new(250.0, 8.0, 12.0).expect("the motor law is valid")
}

/// The torque \[N m\] of [`motor`] commanded at `command` in [-1, 1] (its
/// sign the direction) on a wheel spinning at `spin` \[rad/s\] relative to
/// the chassis about the axle.
pub fn motor_torque(command: f32, spin: f32) -> f32 {
    let command = command.clamp(-1.0, 1.0);
    command * motor().torque(f64::from(spin * command.signum())) as f32
}

/// The rover's dimensions and masses (SI). The default carries about the
/// paper's quarter-vehicle load, 116 kg, on each wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoverSpec {
    /// Chassis half-extents \[m\].
    pub chassis_half_extents: Vector,
    /// Chassis mass \[kg\].
    pub chassis_mass: f32,
    /// Wheel radius \[m\].
    pub wheel_radius: f32,
    /// Wheel width \[m\].
    pub wheel_width: f32,
    /// Wheel mass \[kg\].
    pub wheel_mass: f32,
    /// Distance between front and rear axles \[m\].
    pub wheelbase: f32,
    /// Distance between left and right wheel centres \[m\].
    pub track: f32,
}

impl Default for RoverSpec {
    fn default() -> Self {
        Self {
            chassis_half_extents: Vector::new(0.7, 0.5, 0.15),
            chassis_mass: 400.0,
            wheel_radius: 0.2794,
            wheel_width: 0.25,
            wheel_mass: 16.0,
            // Skid steering turns only when the traction's yaw moment
            // (track / 2) beats the lateral rows' (wheelbase / 2), so the
            // track is the wider.
            wheelbase: 1.0,
            track: 1.4,
        }
    }
}

/// How a rover's wheels are registered with the soil plugin.
#[derive(Debug)]
pub struct SoilWheels<'a> {
    /// The plugin.
    pub plugin: &'a mut Terramech,
    /// The wheels' application mode.
    pub mode: ApplicationMode,
    /// The wheels' regularized rows.
    pub regularization: Regularization,
}

/// A spawned rover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rover {
    /// The chassis body.
    pub chassis: RigidBodyHandle,
    /// Wheel bodies: front-left, front-right, rear-left, rear-right.
    pub wheel_bodies: [RigidBodyHandle; 4],
    /// The wheels in the plugin, in the same order; None for a rover on
    /// rigid contacts.
    pub wheels: Option<[WheelHandle; 4]>,
    /// The wheel colliders, in the same order.
    pub wheel_colliders: [ColliderHandle; 4],
}

impl Rover {
    /// Spawns a rover with its wheels' lowest points on the plane z = 0 of
    /// `pose`, heading along the pose's x; its wheels are soil wheels of
    /// `soil`'s plugin, or plain rigid cylinders without it.
    pub fn spawn(
        spec: &RoverSpec,
        pose: Pose,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        impulse_joints: &mut ImpulseJointSet,
        mut soil: Option<SoilWheels<'_>>,
    ) -> Self {
        let axle_height = spec.wheel_radius;
        let chassis_offset = Vector::new(0.0, 0.0, axle_height + 0.1);
        let chassis = bodies.insert(
            RigidBodyBuilder::dynamic().pose(pose * Pose::from_translation(chassis_offset)),
        );
        colliders.insert_with_parent(
            ColliderBuilder::cuboid(
                spec.chassis_half_extents.x,
                spec.chassis_half_extents.y,
                spec.chassis_half_extents.z,
            )
            .mass(spec.chassis_mass),
            chassis,
            bodies,
        );
        let (hx, hy) = (0.5 * spec.wheelbase, 0.5 * spec.track);
        let corners = [
            Vector::new(hx, hy, 0.0),
            Vector::new(hx, -hy, 0.0),
            Vector::new(-hx, hy, 0.0),
            Vector::new(-hx, -hy, 0.0),
        ];
        let mut wheel_bodies = [chassis; 4];
        let mut wheel_colliders = [ColliderHandle::invalid(); 4];
        let mut wheels = Vec::with_capacity(4);
        for (k, corner) in corners.into_iter().enumerate() {
            let centre = Vector::new(corner.x, corner.y, axle_height);
            let body = bodies
                .insert(RigidBodyBuilder::dynamic().pose(pose * Pose::from_translation(centre)));
            // The rigid shape (used against non-soil colliders) is a
            // cylinder along the axle; Rapier's cylinders run along y.
            let collider = colliders.insert_with_parent(
                ColliderBuilder::cylinder(0.5 * spec.wheel_width, spec.wheel_radius)
                    .mass(spec.wheel_mass)
                    .friction(0.8),
                body,
                bodies,
            );
            let joint = RevoluteJointBuilder::new(Vector::Y)
                .local_anchor1(centre - chassis_offset)
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            impulse_joints.insert(chassis, body, joint, true);
            if let Some(soil) = soil.as_mut() {
                let wheel = WheelBuilder::new(collider, spec.wheel_radius, spec.wheel_width)
                    .axle(Vector::Y)
                    .mode(soil.mode)
                    .regularization(soil.regularization)
                    .build()
                    .expect("the rover's wheel parameters are valid");
                wheels.push(soil.plugin.wheels.insert(wheel, colliders, bodies));
            }
            wheel_bodies[k] = body;
            wheel_colliders[k] = collider;
        }
        Self {
            chassis,
            wheel_bodies,
            wheels: wheels.try_into().ok(),
            wheel_colliders,
        }
    }

    /// [`Rover::spawn`] into `world`: with its plugin, the wheels are soil
    /// wheels in `mode` with `regularization`; without, rigid cylinders.
    pub fn spawn_in(
        world: &mut SoilWorld,
        pose: Pose,
        mode: ApplicationMode,
        regularization: Regularization,
    ) -> Self {
        let soil = world.plugin.as_mut().map(|plugin| SoilWheels {
            plugin,
            mode,
            regularization,
        });
        Self::spawn(
            &RoverSpec::default(),
            pose,
            &mut world.physics.bodies,
            &mut world.physics.colliders,
            &mut world.physics.impulse_joints,
            soil,
        )
    }

    /// The [`motor_torque`] of every wheel at `throttle` in [-1, 1], for
    /// [`Rover::drive`]; zeros once the chassis is gone.
    pub fn motor_torques(&self, bodies: &RigidBodySet, throttle: f32) -> [f32; 4] {
        let Some(chassis) = bodies.get(self.chassis) else {
            return [0.0; 4];
        };
        let axle = chassis.position().rotation * Vector::Y;
        self.wheel_bodies.map(|body| {
            bodies.get(body).map_or(0.0, |wheel| {
                motor_torque(throttle, (wheel.angvel() - chassis.angvel()).dot(axle))
            })
        })
    }

    /// Applies motor torques \[N m\] about each wheel's axle (front-left,
    /// front-right, rear-left, rear-right; positive drives forward), with
    /// their reactions on the chassis. Replaces the previous call's torques.
    pub fn drive(&self, bodies: &mut RigidBodySet, torques: [f32; 4]) {
        let Some(chassis) = bodies.get(self.chassis) else {
            return;
        };
        let axle = chassis.position().rotation * Vector::Y;
        let total: f32 = torques.iter().sum();
        if let Some(chassis) = bodies.get_mut(self.chassis) {
            chassis.reset_torques(true);
            chassis.add_torque(-axle * total, true);
        }
        for (body, torque) in self.wheel_bodies.iter().zip(torques) {
            if let Some(wheel) = bodies.get_mut(*body) {
                wheel.reset_torques(true);
                wheel.add_torque(axle * torque, true);
            }
        }
    }
}

/// The rover's ray-cast twin: the same chassis carrying the wheels' masses,
/// four ray-cast wheels of the same size and spin inertia (a uniform disc
/// of the wheel's mass) at the wheel centres, on stiff, critically damped
/// suspensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaycastRover {
    /// The chassis body.
    pub chassis: RigidBodyHandle,
    /// Its vehicle in the plugin.
    pub vehicle: SoilVehicleHandle,
}

/// A ray-cast twin's suspension, the same on every wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaycastTuning {
    /// Stiffness per wheel \[N/m\].
    pub stiffness: f32,
    /// Damping as a fraction of critical under a wheel's share of the
    /// rover.
    pub damping_ratio: f32,
}

impl RaycastTuning {
    /// Stiff and critically damped: its natural frequency under a wheel's
    /// share of the rover is 29 rad/s, so the twin's wheels sink as the
    /// rover's unsprung ones do.
    pub const TWIN: Self = Self {
        stiffness: 1.0e5,
        damping_ratio: 1.0,
    };

    /// A car's: 16 rad/s (2.5 Hz), 40% of critical damping, soft enough
    /// for Rapier's `DynamicRayCastVehicleController`, whose suspension
    /// forces are explicit, to roll a rocking chassis without growing (the
    /// twin's rolled it over at 1/60 s on the benchmark's heightfield).
    pub const CAR: Self = Self {
        stiffness: 3.0e4,
        damping_ratio: 0.4,
    };

    /// The damping per wheel \[N s/m\] under a quarter of `mass` \[kg\].
    fn damping(&self, mass: f32) -> f32 {
        2.0 * self.damping_ratio * (self.stiffness * mass / 4.0).sqrt()
    }

    /// The twin's four wheels on this suspension (front-left, front-right,
    /// rear-left, rear-right) in a chassis frame whose x is forward, `up`
    /// up and `left` to the left: hung 0.1 m below the chassis' centre at
    /// the rover's wheel positions, axles along `left` (a positive spin
    /// rolls forward), of the rover's size and the spin inertia of a
    /// uniform disc of its wheel mass.
    pub fn wheels(&self, spec: &RoverSpec, up: Vector, left: Vector) -> [RaycastWheelBuilder; 4] {
        let (hx, hy) = (0.5 * spec.wheelbase, 0.5 * spec.track);
        let damping = self.damping(raycast_chassis_mass(spec));
        let inertia = 0.5 * spec.wheel_mass * spec.wheel_radius * spec.wheel_radius;
        [(hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)].map(|(x, y)| {
            RaycastWheelBuilder::new(
                Vector::X * x + left * y - up * 0.1,
                Suspension::new(RAYCAST_REST_LENGTH, self.stiffness, damping),
                spec.wheel_radius,
                spec.wheel_width,
                inertia,
            )
            .direction(-up)
            .axle(left)
        })
    }
}

/// The examples' `--vehicle`: the demo's rovers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Vehicle {
    /// The six-wheel rocker-bogie rover of
    /// [`RockerBogieSpec`](crate::rocker_bogie::RockerBogieSpec): wheel
    /// bodies on its linkage, the corners steered.
    #[default]
    RockerBogie,
    /// The four-wheel rover of [`RoverSpec`]: wheel bodies on revolute
    /// joints to its chassis, skid steered.
    #[value(name = "four-wheel", alias = "body")]
    FourWheel,
    /// The four-wheel rover's ray-cast twin: one chassis body of the same
    /// total mass on four ray-cast wheels of the same size, spin inertia
    /// and motors.
    Raycast,
}

/// The twin's chassis body and box at `pose` (z up), its wheels touching
/// the plane z = 0 of `pose` on relaxed springs.
fn spawn_raycast_chassis(
    spec: &RoverSpec,
    pose: Pose,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> RigidBodyHandle {
    let chassis = bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(pose * Pose::from_translation(Vector::Z * raycast_chassis_height(spec))),
    );
    let h = spec.chassis_half_extents;
    colliders.insert_with_parent(
        ColliderBuilder::cuboid(h.x, h.y, h.z).mass(raycast_chassis_mass(spec)),
        chassis,
        bodies,
    );
    chassis
}

/// The twin's chassis mass \[kg\]: the rover's chassis carrying its wheels.
pub fn raycast_chassis_mass(spec: &RoverSpec) -> f32 {
    spec.chassis_mass + 4.0 * spec.wheel_mass
}

/// The height of the twin's chassis centre over the ground its wheels touch
/// on relaxed springs \[m\]: the wheel centres r above it, the connection
/// points 0.1 m below the chassis' centre.
pub fn raycast_chassis_height(spec: &RoverSpec) -> f32 {
    spec.wheel_radius + RAYCAST_REST_LENGTH + 0.1
}

/// The twins' suspension rest length \[m\].
pub const RAYCAST_REST_LENGTH: f32 = 0.2;

impl RaycastRover {
    /// Spawns the twin of [`Rover::spawn`]'s rover (wheels' lowest points
    /// on the plane z = 0 of `pose`) on `tuning`'s suspension into `bodies`,
    /// `colliders` and `plugin`.
    pub fn spawn(
        spec: &RoverSpec,
        tuning: &RaycastTuning,
        pose: Pose,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        plugin: &mut Terramech,
    ) -> Self {
        let chassis = spawn_raycast_chassis(spec, pose, bodies, colliders);
        let wheels = tuning
            .wheels(spec, Vector::Z, Vector::Y)
            .map(|w| w.build().expect("the twin's wheel parameters are valid"))
            .to_vec();
        let vehicle = plugin.vehicles.insert(SoilVehicle::new(chassis, wheels));
        Self { chassis, vehicle }
    }

    /// Sets each wheel's drive to [`motor_torque`] at `throttle` in [-1, 1]
    /// at its spin.
    pub fn drive(&self, plugin: &mut Terramech, throttle: f32) {
        if let Some(vehicle) = plugin.vehicles.get_mut(self.vehicle) {
            for wheel in &mut vehicle.wheels {
                wheel.engine_torque = motor_torque(throttle, wheel.spin());
            }
        }
    }
}

/// The rover's ray-cast twin as Rapier's own
/// `DynamicRayCastVehicleController` builds it (z up, heading +x): the
/// same chassis, masses, wheel positions, suspension and motors as
/// [`RaycastRover`], on rigid ground only; the reference the soil ray-cast
/// vehicle's cost is measured against.
#[derive(Debug)]
pub struct RapierRaycastRover {
    /// Rapier's controller; its `chassis` is the chassis body.
    pub controller: DynamicRayCastVehicleController,
}

impl RapierRaycastRover {
    /// Spawns it on `tuning`'s suspension with its wheels' lowest points on
    /// the plane z = 0 of `pose`, as [`RaycastRover::spawn`] does.
    pub fn spawn(
        spec: &RoverSpec,
        tuning: &RaycastTuning,
        pose: Pose,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
    ) -> Self {
        let total = raycast_chassis_mass(spec);
        let chassis = spawn_raycast_chassis(spec, pose, bodies, colliders);
        let mut controller = DynamicRayCastVehicleController::new(chassis);
        controller.index_up_axis = 2;
        controller.index_forward_axis = 0;
        // Rapier's suspension constants are per unit of chassis mass.
        let damping = tuning.damping(total) / total;
        let rapier_tuning = WheelTuning {
            suspension_stiffness: tuning.stiffness / total,
            suspension_compression: damping,
            suspension_damping: damping,
            friction_slip: 0.8,
            max_suspension_force: f32::MAX,
            ..WheelTuning::default()
        };
        let (hx, hy) = (0.5 * spec.wheelbase, 0.5 * spec.track);
        for (x, y) in [(hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)] {
            // Rapier's wheels roll along normal x axle, so the axle that
            // rolls them along +x under a +z normal is -y.
            controller.add_wheel(
                Vector::new(x, y, -0.1),
                -Vector::Z,
                -Vector::Y,
                RAYCAST_REST_LENGTH,
                spec.wheel_radius,
                &rapier_tuning,
            );
        }
        Self { controller }
    }

    /// Sets each wheel's engine force to [`motor_torque`] at `throttle` in
    /// [-1, 1] over the radius, at the spin of a wheel rolling at the
    /// vehicle's speed.
    pub fn drive(&mut self, throttle: f32) {
        let speed = self.controller.current_vehicle_speed;
        for wheel in self.controller.wheels_mut() {
            wheel.engine_force = motor_torque(throttle, speed / wheel.radius) / wheel.radius;
        }
    }

    /// Rapier's update of the vehicle for a step of `dt` \[s\] in `physics`,
    /// before that step.
    pub fn update(&mut self, physics: &mut PhysicsWorld) {
        let filter = QueryFilter::default()
            .exclude_sensors()
            .exclude_rigid_body(self.controller.chassis);
        let queries = physics.broad_phase.as_query_pipeline_mut(
            physics.narrow_phase.query_dispatcher(),
            &mut physics.bodies,
            &mut physics.colliders,
            filter,
        );
        self.controller
            .update_vehicle(physics.integration_parameters.dt, queries);
    }
}
