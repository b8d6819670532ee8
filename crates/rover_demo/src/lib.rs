//! The rover demo's world in Bevy: a heightfield terrain from a heightmap
//! image with a firm and a loose soil region and a 15 degree ramp, and a
//! rover driven by wheel torques ([`Vehicle`]): the six-wheel rocker-bogie
//! of [`RockerBogieSpec`] with its corners steered, the four-wheel rover
//! of [`RoverSpec`] skid steered, or that one's ray-cast twin. Shared by
//! the `rover` and `soak` examples and the headless rover tests. Bevy is y
//! up; the rover starts heading +x.

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use bevy_terramech::{
    ModelKind, SoilCollider, SoilVehicle, SoilVehicleControls, SoilVehicleTelemetry, SoilWheel,
    SoilWheelTelemetry, TerramechState, WheelControls,
};
use rapier_terramech::{ApplicationMode, RecordSettings, Regularization, WheelTelemetry};
use testbed::rocker_bogie::{LINKAGE_PGS_ITERATIONS, Linkage, PartKind, set_steering};
use testbed::rover::{RaycastTuning, raycast_chassis_height, raycast_chassis_mass};

pub mod plots;

pub use testbed::rocker_bogie::RockerBogieSpec;

pub use testbed::rover::{RoverSpec, Vehicle, motor, motor_torque};
pub use testbed::terrain::{
    Heightmap, SoilRegion, TERRAIN_HEIGHT, TERRAIN_X, TERRAIN_Z, assets_dir,
};

/// The demo's heightmap as a Bevy resource.
#[derive(Resource, Debug, Clone, Deref)]
pub struct Terrain(pub Heightmap);

/// The ramp climbs from x = 20 m to x = 50 m at 15 degrees.
pub const RAMP_START_X: f32 = 20.0;
/// The heights of `rows` (z indices) of `heightmap` as a heightfield
/// collider and a render mesh, both centred on the rows' middle.
fn region_collider_and_mesh(
    heightmap: &Heightmap,
    rows: std::ops::Range<usize>,
) -> (Collider, Mesh, Vec3) {
    let (shape, centre_z) = heightmap.heightfield(rows.clone());
    let nx = heightmap.nx;
    let (dx, dz) = heightmap.spacing();
    let mut positions = Vec::with_capacity(rows.len() * nx);
    for j in rows.clone() {
        for i in 0..nx {
            let x = -TERRAIN_X / 2.0 + i as f32 * dx;
            let z = -TERRAIN_Z / 2.0 + j as f32 * dz - centre_z;
            positions.push([x, heightmap.heights[j * nx + i], z]);
        }
    }
    let mut indices = Vec::new();
    for r in 0..rows.len() as u32 - 1 {
        for i in 0..nx as u32 - 1 {
            let a = r * nx as u32 + i;
            let b = a + nx as u32;
            indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    let mesh = Mesh::new(
        bevy::mesh::PrimitiveTopology::TriangleList,
        bevy::asset::RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_indices(bevy::mesh::Indices::U32(indices))
    .with_computed_smooth_normals();
    (Collider::from(shape), mesh, Vec3::new(0.0, 0.0, centre_z))
}

/// Marks the rover's chassis.
#[derive(Component, Debug, Clone, Copy)]
pub struct RoverChassis;

/// Marks a rover wheel: for four wheels 0 front-left, 1 front-right, 2
/// rear-left, 3 rear-right; for six 0 front-left, 1 front-right, 2
/// middle-left, 3 middle-right, 4 rear-left, 5 rear-right ([`wheel_name`]).
#[derive(Component, Debug, Clone, Copy)]
pub struct RoverWheel(pub usize);

/// The short name (FL, MR, ...) of wheel `index` of a rover of `count`
/// wheels.
pub fn wheel_name(count: usize, index: usize) -> &'static str {
    let names: &[&str] = if count == 6 {
        &["FL", "FR", "ML", "MR", "RL", "RR"]
    } else {
        &["FL", "FR", "RL", "RR"]
    };
    names.get(index).copied().unwrap_or("?")
}

/// A rocker-bogie part's body: what it is and its shape, for the demo's
/// meshes.
#[derive(Component, Debug, Clone)]
pub struct RoverPart {
    /// What it is.
    pub kind: PartKind,
    /// Its collider's shape, in the rover's frame (z up) about its origin;
    /// [`rocker_bogie_frame`] turns that frame onto the body's.
    pub shape: bevy_rapier3d::rapier::geometry::SharedShape,
}

/// On a rocker-bogie wheel's body: the body it turns on (a knuckle or a
/// bogie), which takes its motor's reaction.
#[derive(Component, Debug, Clone, Copy)]
pub struct Hub(pub Entity);

/// A rocker-bogie's steering joint: the corner it turns, 0 front-left, 1
/// front-right, 2 rear-left, 3 rear-right.
#[derive(Component, Debug, Clone, Copy)]
pub struct SteeringJoint(pub usize);

/// The rocker-bogie's frame (x ahead, y left, z up) in Bevy's (y up, the
/// rover's left along -z).
pub fn rocker_bogie_frame() -> Quat {
    Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2)
}

/// The total mass of `vehicle` \[kg\].
pub fn vehicle_mass(vehicle: Vehicle) -> f32 {
    match vehicle {
        Vehicle::RockerBogie => RockerBogieSpec::default().mass,
        Vehicle::FourWheel | Vehicle::Raycast => {
            let spec = RoverSpec::default();
            spec.chassis_mass + 4.0 * spec.wheel_mass
        }
    }
}

/// The driver's command.
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq)]
pub struct Drive {
    /// Throttle in [-1, 1]: fraction of each wheel's motor torque (the
    /// four-wheel rovers' [`motor`], the rocker-bogie's
    /// [`RockerBogieSpec::motor`]), negative backwards.
    pub throttle: f32,
    /// Steering in [-1, 1], positive left (towards -z): the rocker-bogie's
    /// corner wheels turn for a curvature of `steer` over
    /// [`testbed::rocker_bogie::MIN_TURN_RADIUS`]; the four-wheel rovers
    /// skid steer, their left wheels' command less by `steer` and their
    /// right wheels' more.
    pub steer: f32,
}

/// What the scripted course or a user session measured.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Path length of the chassis \[m\].
    pub distance: f32,
    /// Deepest wheel sinkage seen \[m\].
    pub max_sinkage: f32,
    /// Sum and count of |slip| over wheels in contact and steps.
    pub slip_sum: f64,
    /// Number of slip samples.
    pub slip_count: u64,
    /// Whether every state stayed finite.
    pub finite: bool,
    /// Whether the chassis stayed upright (its up axis above the horizon).
    pub upright: bool,
    /// Physics steps measured.
    pub steps: u64,
    /// Fastest chassis speed \[m/s\].
    pub max_speed: f32,
    /// Largest |slip| of a wheel in contact \[-\].
    pub max_slip: f32,
    /// Largest normal force a wheel's soil applied \[N\].
    pub max_normal: f32,
    /// Wheel-steps whose model input was clamped (sinkage past the axle).
    pub clamped: u64,
    /// Steps on which every wheel touched the ground.
    pub all_wheels_on_ground: u64,
    /// The chassis and where it was at the last step.
    last: Option<(Entity, Vec3)>,
}

impl Default for Metrics {
    fn default() -> Self {
        Self {
            distance: 0.0,
            max_sinkage: 0.0,
            slip_sum: 0.0,
            slip_count: 0,
            finite: true,
            upright: true,
            steps: 0,
            max_speed: 0.0,
            max_slip: 0.0,
            max_normal: 0.0,
            clamped: 0,
            all_wheels_on_ground: 0,
            last: None,
        }
    }
}

/// The deepest rut \[m\] and the rutted area \[m^2\] over the soils'
/// records, and the memory they take \[bytes\].
pub fn ruts(state: &TerramechState) -> (f32, f32, usize) {
    state
        .plugin
        .soils
        .records()
        .fold((0.0, 0.0, 0), |(depth, area, bytes), (_, r)| {
            (
                depth.max(r.max_depth()),
                area + r.rut_area(),
                bytes + r.memory_bytes(),
            )
        })
}

impl Metrics {
    /// The fraction of the steps on which every wheel touched the ground.
    pub fn all_wheels_on_ground_fraction(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.all_wheels_on_ground as f64 / self.steps as f64
        }
    }

    /// Mean |slip| over wheels in contact.
    pub fn mean_slip(&self) -> f64 {
        if self.slip_count == 0 {
            0.0
        } else {
            self.slip_sum / self.slip_count as f64
        }
    }
}

/// Where the rover starts, on which wheels, and with which soil model and
/// mode.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct RoverSetup {
    /// Start position of the chassis footprint (x, z) \[m\].
    pub start: Vec2,
    /// Heading about +y \[rad\] (0 is +x).
    pub heading: f32,
    /// The soils' model.
    pub model: ModelKind,
    /// The wheel bodies' application mode (ray-cast wheels are implicit).
    pub mode: ApplicationMode,
    /// The wheels.
    pub vehicle: Vehicle,
    /// Whether the soils remember the ruts the rover leaves
    /// ([`RUT_RECORD`]; default true).
    pub ruts: bool,
}

/// The demo's deformation records: 5 cm cells, within 64 MB, about
/// 37,000 m^2 of track.
pub const RUT_RECORD: RecordSettings = RecordSettings {
    cell_size: 0.05,
    budget_bytes: Some(64 << 20),
    up: rapier_terramech::RecordAxis::Y,
};

impl Default for RoverSetup {
    fn default() -> Self {
        Self {
            start: Vec2::new(-60.0, -10.0),
            heading: 0.0,
            model: ModelKind::WongReece,
            mode: ApplicationMode::Implicit,
            vehicle: Vehicle::default(),
            ruts: true,
        }
    }
}

/// Spawns the terrain: one heightfield collider per soil region (rows of
/// z < 0 firm, z >= 0 loose), keeping [`RUT_RECORD`]s when `setup` asks
/// for ruts. Returns the entities and their render meshes.
pub fn spawn_terrain(
    commands: &mut Commands,
    heightmap: &Heightmap,
    asset_server: &AssetServer,
    setup: &RoverSetup,
) -> Vec<(Entity, SoilRegion, Mesh)> {
    let regions = [SoilRegion::Firm, SoilRegion::Loose]
        .into_iter()
        .zip(heightmap.region_rows());
    regions
        .into_iter()
        .map(|(region, rows)| {
            let (collider, mesh, centre) = region_collider_and_mesh(heightmap, rows);
            let soil =
                SoilCollider::from_asset(asset_server.load(region.asset_path()), setup.model);
            let soil = if setup.ruts {
                soil.with_record(RUT_RECORD)
            } else {
                soil
            };
            let entity = commands
                .spawn((
                    collider,
                    Friction::coefficient(0.8),
                    Transform::from_translation(centre),
                    soil,
                ))
                .id();
            (entity, region, mesh)
        })
        .collect()
}

/// Spawns the rover at `setup`'s start on `heightmap`; returns the chassis
/// and the wheels (entities carrying bodies and colliders, or the ray-cast
/// twin's wheel visuals, children of its chassis).
pub fn spawn_rover(
    commands: &mut Commands,
    heightmap: &Heightmap,
    setup: &RoverSetup,
) -> (Entity, Vec<Entity>) {
    if setup.vehicle == Vehicle::RockerBogie {
        return spawn_rocker_bogie(commands, heightmap, setup);
    }
    let spec = RoverSpec::default();
    let rotation = Quat::from_rotation_y(setup.heading);
    let (hx, hz) = (0.5 * spec.wheelbase, 0.5 * spec.track);
    // Set down at rest on the highest ground under a wheel: that wheel
    // touches the surface and none starts inside it.
    let ground = [(hx, -hz), (hx, hz), (-hx, -hz), (-hx, hz)]
        .map(|(x, z)| {
            let p = rotation * Vec3::new(x, 0.0, z);
            heightmap.height_at(setup.start.x + p.x, setup.start.y + p.z)
        })
        .into_iter()
        .fold(f32::NEG_INFINITY, f32::max);
    let base = Vec3::new(setup.start.x, ground, setup.start.y);
    if setup.vehicle == Vehicle::Raycast {
        let (chassis, wheels) = spawn_raycast_rover(commands, &spec, base, rotation);
        return (chassis, wheels.to_vec());
    }
    let axle_height = spec.wheel_radius;
    let chassis_offset = Vec3::new(0.0, axle_height + 0.1, 0.0);
    let h = spec.chassis_half_extents;
    let chassis = commands
        .spawn((
            RigidBody::Dynamic,
            Collider::cuboid(h.x, h.z, h.y),
            ColliderMassProperties::Mass(spec.chassis_mass),
            Transform::from_translation(base + rotation * chassis_offset).with_rotation(rotation),
            ExternalForce::default(),
            Velocity::default(),
            RoverChassis,
        ))
        .id();
    let corners = [
        Vec3::new(hx, axle_height, -hz),
        Vec3::new(hx, axle_height, hz),
        Vec3::new(-hx, axle_height, -hz),
        Vec3::new(-hx, axle_height, hz),
    ];
    let wheels = corners.map(|corner| {
        let index = corners.iter().position(|c| *c == corner).unwrap_or(0);
        let mut joint = RevoluteJointBuilder::new(Vec3::Z)
            .local_anchor1(corner - chassis_offset)
            .local_anchor2(Vec3::ZERO)
            .build();
        joint.set_contacts_enabled(false);
        commands
            .spawn((
                RigidBody::Dynamic,
                Transform::from_translation(base + rotation * corner).with_rotation(rotation),
                // The wheel's mesh sits on its collider child; visibility
                // propagates through the body.
                Visibility::default(),
                ExternalForce::default(),
                Velocity::default(),
                ImpulseJoint::new(chassis, joint),
                RoverWheel(index),
                children![(
                    // Rapier's cylinders run along y: turn it onto the axle (z).
                    Collider::cylinder(0.5 * spec.wheel_width, spec.wheel_radius),
                    ColliderMassProperties::Mass(spec.wheel_mass),
                    Friction::coefficient(0.8),
                    Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)),
                    // Its size is the collider's; forward (+x) is axle x
                    // up, so the axle is -z, against the cylinder's axis.
                    SoilWheel::from_collider()
                        .with_axle(Vec3::NEG_Z)
                        .with_mode(setup.mode)
                        .with_regularization(Regularization::ALL),
                    RoverWheel(index),
                )],
            ))
            .id()
    });
    (chassis, wheels.to_vec())
}

/// The rocker-bogie rover of [`RockerBogieSpec::default`], set down at rest
/// with its highest wheel on the ground: the [`Linkage`]'s parts as bodies
/// whose axes are Bevy's heading (the chassis' x ahead and y up, as the
/// other rovers'), their colliders and joint frames turned from the
/// rover's z-up frame onto them.
fn spawn_rocker_bogie(
    commands: &mut Commands,
    heightmap: &Heightmap,
    setup: &RoverSetup,
) -> (Entity, Vec<Entity>) {
    let spec = RockerBogieSpec::default();
    let linkage = Linkage::of(&spec);
    let (heading, frame) = (Quat::from_rotation_y(setup.heading), rocker_bogie_frame());
    let offset = |at: Vec3| heading * frame * at;
    let ground = linkage
        .parts
        .iter()
        .filter(|p| matches!(p.kind, PartKind::Wheel(_)))
        .map(|p| {
            let under = offset(Vec3::new(p.at.x, p.at.y, 0.0));
            heightmap.height_at(setup.start.x + under.x, setup.start.y + under.z)
        })
        .fold(f32::NEG_INFINITY, f32::max);
    let base = Vec3::new(setup.start.x, ground, setup.start.y);
    let entities: Vec<Entity> = linkage
        .parts
        .iter()
        .map(|part| {
            let mut body = commands.spawn((
                RigidBody::Dynamic,
                Sleeping::disabled(),
                Transform::from_translation(base + offset(part.at)).with_rotation(heading),
                Visibility::default(),
                ExternalForce::default(),
                Velocity::default(),
                RoverPart {
                    kind: part.kind,
                    shape: part.shape.clone(),
                },
            ));
            let collider = (
                Collider::from(part.shape.clone()),
                ColliderMassProperties::Mass(part.mass),
                Transform::from_rotation(frame),
            );
            match part.kind {
                PartKind::Body => {
                    body.insert(RoverChassis).with_child(collider);
                }
                PartKind::Wheel(k) => {
                    body.insert(RoverWheel(k)).with_child((
                        collider,
                        Friction::coefficient(0.8),
                        // The collider's frame is the rover's, whose axle
                        // is y; in the body's it is -z.
                        SoilWheel::from_collider()
                            .with_axle(frame * Vec3::Y)
                            .with_mode(setup.mode)
                            .with_regularization(Regularization::ALL),
                        RoverWheel(k),
                    ));
                }
                PartKind::Arm | PartKind::Knuckle | PartKind::Differential => {
                    body.with_child((collider, CollisionGroups::new(Group::NONE, Group::NONE)));
                }
            }
            body.id()
        })
        .collect();
    for link in &linkage.links {
        let mut joint = link.joint;
        for local in [&mut joint.local_frame1, &mut joint.local_frame2] {
            *local = bevy_rapier3d::rapier::math::Pose::from_rotation(frame) * *local;
        }
        let mut child = commands.spawn((
            ImpulseJoint::new(
                entities[link.parent],
                TypedJoint::GenericJoint(GenericJoint { raw: joint }),
            ),
            ChildOf(entities[link.child]),
        ));
        if let Some(corner) = link.steering {
            child.insert(SteeringJoint(corner));
        }
    }
    let wheels = linkage.wheels();
    for (wheel, hub) in wheels {
        commands.entity(entities[wheel]).insert(Hub(entities[hub]));
    }
    (
        entities[0],
        wheels.map(|(wheel, _)| entities[wheel]).to_vec(),
    )
}

/// The ray-cast twin with its wheels touching `base`'s height on relaxed
/// springs: the chassis (a [`SoilVehicle`] whose wheels' left is -z) and a
/// visual for each wheel, placed by [`place_raycast_wheels`].
fn spawn_raycast_rover(
    commands: &mut Commands,
    spec: &RoverSpec,
    base: Vec3,
    rotation: Quat,
) -> (Entity, [Entity; 4]) {
    let h = spec.chassis_half_extents;
    let wheels = RaycastTuning::TWIN.wheels(spec, Vec3::Y, Vec3::NEG_Z);
    let chassis = commands
        .spawn((
            RigidBody::Dynamic,
            Collider::cuboid(h.x, h.z, h.y),
            ColliderMassProperties::Mass(raycast_chassis_mass(spec)),
            Transform::from_translation(base + rotation * Vec3::Y * raycast_chassis_height(spec))
                .with_rotation(rotation),
            ExternalForce::default(),
            Velocity::default(),
            RoverChassis,
            SoilVehicle::new(wheels.to_vec()),
            SoilVehicleControls(vec![WheelControls::default(); 4]),
        ))
        .id();
    let visuals = std::array::from_fn(|index| {
        commands
            .spawn((
                Transform::default(),
                Visibility::default(),
                RoverWheel(index),
                RaycastWheelAngle::default(),
                ChildOf(chassis),
            ))
            .id()
    });
    (chassis, visuals)
}

/// A ray-cast wheel visual's turn about its axle \[rad\].
#[derive(Component, Debug, Clone, Copy, Default)]
pub struct RaycastWheelAngle(pub f32);

/// Puts each ray-cast wheel's visual at its hub, turned by its spin, the
/// cylinder (along y) laid along the axle (the chassis' z).
pub fn place_raycast_wheels(
    time: Res<Time>,
    chassis: Query<(&Transform, &SoilVehicleTelemetry), With<RoverChassis>>,
    mut wheels: Query<
        (
            &RoverWheel,
            &ChildOf,
            &mut Transform,
            &mut RaycastWheelAngle,
        ),
        Without<RoverChassis>,
    >,
) {
    for (wheel, parent, mut transform, mut angle) in &mut wheels {
        let Ok((frame, telemetry)) = chassis.get(parent.parent()) else {
            continue;
        };
        let Some(t) = telemetry.0.get(wheel.0) else {
            continue;
        };
        angle.0 = (angle.0 + t.spin * time.delta_secs()) % std::f32::consts::TAU;
        // The chassis' pose of the same physics step as the telemetry (its
        // global transform is last frame's until the frame propagates).
        let local = frame.compute_affine().inverse().transform_point3(t.hub_ws);
        if local.is_finite() {
            transform.translation = local;
            transform.rotation = Quat::from_rotation_z(-angle.0)
                * Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        }
    }
}

/// The rover's bodies: the chassis, the wheel bodies (whose children carry
/// the wheel colliders) and a rocker-bogie's parts; a ray-cast twin's wheel
/// visuals go with its chassis.
pub type RoverBodies = Or<(
    With<RoverChassis>,
    With<RoverPart>,
    (With<RoverWheel>, With<RigidBody>),
)>;

/// Despawns the rover's bodies `rover`; a new rover is set down at
/// `setup`'s start in the next fixed step (see [`PendingRover`]).
pub fn respawn_rover(
    commands: &mut Commands,
    rover: impl IntoIterator<Item = Entity>,
    pending: &mut PendingRover,
) {
    for entity in rover {
        commands.entity(entity).despawn();
    }
    pending.0 = true;
}

/// A four-wheel rover's wheel bodies (a rocker-bogie's have a [`Hub`]).
type FourWheelBodies = (With<RigidBody>, Without<RoverChassis>, Without<Hub>);

/// A wheel body's index, spin and applied force.
type WheelBody = (
    &'static RoverWheel,
    &'static Velocity,
    &'static mut ExternalForce,
);

/// Applies the [`Drive`] as wheel torques about the axles (skid steering)
/// through the [`motor`] law at each wheel's spin relative to the chassis,
/// with the reactions on the chassis. Runs before the physics syncs.
pub fn apply_drive(
    drive: Res<Drive>,
    mut chassis: Query<(&Transform, &Velocity, &mut ExternalForce), With<RoverChassis>>,
    mut wheels: Query<WheelBody, FourWheelBodies>,
) {
    if wheels.is_empty() {
        return;
    }
    let Ok((transform, chassis_velocity, mut chassis_force)) = chassis.single_mut() else {
        return;
    };
    let axle = transform.rotation * Vec3::NEG_Z;
    let (throttle, steer) = (
        drive.throttle.clamp(-1.0, 1.0),
        drive.steer.clamp(-1.0, 1.0),
    );
    let mut total = 0.0;
    for (wheel, velocity, mut force) in &mut wheels {
        // Left wheels (0, 2) slow down to turn left.
        let side = if wheel.0 % 2 == 0 { -steer } else { steer };
        let spin = (velocity.angular - chassis_velocity.angular).dot(axle);
        let torque = motor_torque(throttle + side, spin);
        force.torque = axle * torque;
        total += torque;
    }
    chassis_force.torque = -axle * total;
}

/// The bodies a rocker-bogie's wheels turn on, and the rest of its parts.
type HubBodies = (With<RoverPart>, Without<RoverWheel>);

/// A rocker-bogie wheel's hub, spin and applied force.
type HubWheel = (
    &'static Hub,
    &'static Transform,
    &'static Velocity,
    &'static mut ExternalForce,
);

/// Applies the [`Drive`] to a rocker-bogie: every wheel's torque about its
/// axle through [`RockerBogieSpec::wheel_torque`] at its spin relative to
/// its hub, the reaction on the hub; and the corners' steering towards the
/// angles for the drive's steer ([`RockerBogieSpec::steering_for_command`])
/// at the actuators' rate, written only when they change.
pub fn apply_rocker_bogie_drive(
    drive: Res<Drive>,
    time: Res<Time>,
    mut wheels: Query<HubWheel, With<RoverWheel>>,
    mut hubs: Query<(&Velocity, &mut ExternalForce), HubBodies>,
    mut steering: Query<(&SteeringJoint, &mut ImpulseJoint)>,
) {
    let spec = RockerBogieSpec::default();
    for (_, mut force) in &mut hubs {
        force.torque = Vec3::ZERO;
    }
    for (hub, transform, velocity, mut force) in &mut wheels {
        let Ok((hub_velocity, mut hub_force)) = hubs.get_mut(hub.0) else {
            continue;
        };
        let axle = transform.rotation * (rocker_bogie_frame() * Vec3::Y);
        let torque = spec.wheel_torque(
            drive.throttle,
            (velocity.angular - hub_velocity.angular).dot(axle),
        );
        force.torque = axle * torque;
        hub_force.torque -= axle * torque;
    }
    let angles = spec.steering_for_command(drive.steer);
    for (corner, mut joint) in &mut steering {
        let Some(&angle) = angles.get(corner.0) else {
            continue;
        };
        let held = joint
            .data
            .as_ref()
            .raw
            .motor(JointAxis::AngX)
            .map_or(0.0, |m| m.target_pos);
        let next = spec.steer_towards(held, angle, time.delta_secs());
        if next != held {
            set_steering(&mut joint.data.as_mut().raw, next);
        }
    }
}

/// Applies the [`Drive`] to a ray-cast twin's wheels as [`apply_drive`]
/// does to the wheel bodies: the [`motor`] law at each wheel's spin.
pub fn apply_raycast_drive(
    drive: Res<Drive>,
    mut chassis: Query<
        (&mut SoilVehicleControls, Option<&SoilVehicleTelemetry>),
        With<RoverChassis>,
    >,
) {
    let Ok((mut controls, telemetry)) = chassis.single_mut() else {
        return;
    };
    let (throttle, steer) = (
        drive.throttle.clamp(-1.0, 1.0),
        drive.steer.clamp(-1.0, 1.0),
    );
    for (k, control) in controls.0.iter_mut().enumerate() {
        let side = if k % 2 == 0 { -steer } else { steer };
        let spin = telemetry.and_then(|t| t.0.get(k)).map_or(0.0, |t| t.spin);
        control.engine_torque = motor_torque(throttle + side, spin);
    }
}

/// Accumulates [`Metrics`] after each physics step.
pub fn measure(
    mut metrics: ResMut<Metrics>,
    chassis: Query<(Entity, &Transform, &Velocity), With<RoverChassis>>,
    wheels: Query<&SoilWheelTelemetry>,
    vehicles: Query<&SoilVehicleTelemetry>,
) {
    let Ok((entity, transform, velocity)) = chassis.single() else {
        return;
    };
    let p = transform.translation;
    metrics.finite &= p.is_finite()
        && transform.rotation.is_finite()
        && velocity.linear.is_finite()
        && velocity.angular.is_finite();
    metrics.upright &= (transform.rotation * Vec3::Y).y > 0.0;
    // A respawned rover is a new chassis: its jump is no distance.
    if let Some((_, last)) = metrics.last.filter(|(e, _)| *e == entity) {
        metrics.distance += p.distance(last);
    }
    metrics.last = Some((entity, p));
    metrics.steps += 1;
    metrics.max_speed = metrics.max_speed.max(velocity.linear.length());
    let raycast = vehicles.iter().flat_map(|v| v.0.iter().map(|t| &t.wheel));
    let mut all_on_ground = true;
    for t in wheels.iter().map(|t| &t.0).chain(raycast) {
        let t: &WheelTelemetry = t;
        let normal = t
            .component(rapier_terramech::ReactionComponent::Normal)
            .applied;
        metrics.finite &= t.sinkage.is_finite() && normal.is_finite();
        if t.in_contact {
            metrics.max_sinkage = metrics.max_sinkage.max(t.sinkage);
            metrics.slip_sum += f64::from(t.slip.abs());
            metrics.slip_count += 1;
            metrics.max_slip = metrics.max_slip.max(t.slip.abs());
            metrics.max_normal = metrics.max_normal.max(normal);
            metrics.clamped += u64::from(t.clamped);
        }
        all_on_ground &= t.in_contact;
    }
    metrics.all_wheels_on_ground += u64::from(all_on_ground);
}

/// Whether a rover is to be set down: at start and after a reset. It is
/// set down at rest with its wheels on the surface once both soils are
/// registered (before that its wheels would land on rigid ground), and the
/// soil settles it at its static sinkage.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct PendingRover(pub bool);

impl Default for PendingRover {
    fn default() -> Self {
        Self(true)
    }
}

/// Sets down the [`PendingRover`] once the soils are registered.
fn set_down_rover(
    mut commands: Commands,
    state: Res<TerramechState>,
    heightmap: Res<Terrain>,
    setup: Res<RoverSetup>,
    mut pending: ResMut<PendingRover>,
) {
    if pending.0 && soils_ready(&state) {
        spawn_rover(&mut commands, &heightmap, &setup);
        pending.0 = false;
    }
}

/// Whether both soils have loaded and been registered.
pub fn soils_ready(state: &TerramechState) -> bool {
    state.plugin.soils.len() == 2
}

/// The physics set-up every rover app uses: bevy_rapier3d in `FixedUpdate`
/// at `dt` (each step split in four by the soil plugin's default
/// stepping) with the PGS iterations the rocker-bogie's linkage wants
/// ([`LINKAGE_PGS_ITERATIONS`]), the soil plugin, the drive and the
/// metrics.
pub fn add_rover_physics(app: &mut App, dt: f32) {
    let context = RapierContextInitialization::InitializeDefaultRapierContext {
        integration_parameters: bevy_rapier3d::rapier::prelude::IntegrationParameters {
            num_internal_pgs_iterations: LINKAGE_PGS_ITERATIONS,
            ..default()
        },
        rapier_configuration: RapierConfiguration::new(1.0),
    };
    app.add_plugins((
        RapierPhysicsPlugin::<bevy_terramech::BevyTerramechHooks>::default()
            .in_fixed_schedule()
            .with_custom_initialization(context),
        bevy_terramech::TerramechPlugin::default(),
    ))
    .insert_resource(TimestepMode::Fixed { dt, substeps: 1 })
    .insert_resource(Time::<Fixed>::from_seconds(f64::from(dt)))
    .init_resource::<Drive>()
    .init_resource::<Metrics>()
    .init_resource::<PendingRover>()
    .add_systems(
        FixedUpdate,
        (
            set_down_rover,
            apply_drive,
            apply_rocker_bogie_drive,
            apply_raycast_drive,
        )
            .chain()
            .before(PhysicsSet::SyncBackend),
    )
    .add_systems(FixedUpdate, measure.after(PhysicsSet::Writeback));
}

/// Bevy's asset plugin reading from [`assets_dir`].
pub fn asset_plugin() -> AssetPlugin {
    AssetPlugin {
        file_path: assets_dir().display().to_string(),
        ..AssetPlugin::default()
    }
}

fn spawn_headless_world(
    mut commands: Commands,
    heightmap: Res<Terrain>,
    asset_server: Res<AssetServer>,
    setup: Res<RoverSetup>,
) {
    spawn_terrain(&mut commands, &heightmap, &asset_server, &setup);
}

/// A windowless app (MinimalPlugins, a manual `dt` time step) with the
/// terrain and the rover of `setup`, stepped until the soil assets have
/// loaded and the rover has been set down on them (see [`PendingRover`]);
/// None when an asset fails to load or none has loaded within a minute.
pub fn headless_app(setup: RoverSetup, heightmap: Heightmap, dt: f32) -> Option<App> {
    headless_app_with(setup, heightmap, dt, |_| {})
}

/// [`headless_app`], with `before_plugins` run on the empty app first (to
/// register an asset source of its own, for example).
pub fn headless_app_with(
    setup: RoverSetup,
    heightmap: Heightmap,
    dt: f32,
    before_plugins: impl FnOnce(&mut App),
) -> Option<App> {
    let mut app = App::new();
    before_plugins(&mut app);
    app.add_plugins((MinimalPlugins, asset_plugin(), TransformPlugin))
        .insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
            std::time::Duration::from_secs_f32(dt),
        ))
        .insert_resource(setup)
        .insert_resource(Terrain(heightmap))
        .add_systems(Startup, spawn_headless_world);
    add_rover_physics(&mut app, dt);
    // Loading runs on other threads, as fast as the machine allows: wait
    // for it however many frames it takes (the world has no dynamic body
    // yet, so waiting frames change nothing), up to a minute.
    let started = std::time::Instant::now();
    while started.elapsed() < std::time::Duration::from_secs(60) {
        app.update();
        let world = app.world_mut();
        if world.query::<&RoverChassis>().iter(world).next().is_some() {
            *world.resource_mut::<Metrics>() = Metrics::default();
            return Some(app);
        }
        if soil_load_failed(world) {
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    None
}

/// Whether a soil collider's asset failed to load.
fn soil_load_failed(world: &mut World) -> bool {
    let server = world.resource::<AssetServer>().clone();
    world
        .query::<&SoilCollider>()
        .iter(world)
        .any(|soil| match &soil.source {
            bevy_terramech::SoilSource::Asset(handle) => server
                .get_load_state(handle.id())
                .is_some_and(|state| state.is_failed()),
            bevy_terramech::SoilSource::Value(_) => false,
        })
}
