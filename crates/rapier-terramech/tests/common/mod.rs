//! The paper's single-wheel rig (section 4) in a Rapier world.

#![allow(dead_code)]

use rapier_terramech::{SteppingStrategy, Terramech, WheelBuilder, WheelHandle};
use rapier3d::prelude::*;
use terramech::{Model, Preset};

pub const MASS: f32 = 116.0;
pub const INERTIA: f32 = 0.6245;
pub const RADIUS: f32 = 0.2794;
pub const WIDTH: f32 = 0.25;
pub const G: f32 = 9.81;
pub const LOAD: f64 = 116.0 * 9.81;

/// A quarter vehicle: one wheel restricted to the paper's planar motion
/// (v_x, v_z, omega_y) on flat soil whose surface is z = 0.
pub struct Rig {
    pub pipeline: PhysicsPipeline,
    pub params: IntegrationParameters,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub ccd: CCDSolver,
    pub plugin: Terramech,
    pub body: RigidBodyHandle,
    pub wheel: WheelHandle,
    pub ground: ColliderHandle,
    pub gravity: Vector,
    /// Applied motor torque about the axle [N m] and pull against the
    /// motion [N], re-applied every step.
    pub torque: f32,
    pub pull: f32,
}

impl Rig {
    /// The rig with its wheel centre at height `height`, on `model`.
    pub fn new(
        model: Model,
        builder: impl FnOnce(WheelBuilder) -> WheelBuilder,
        dt: f32,
        height: f32,
    ) -> Self {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = colliders.insert(
            ColliderBuilder::cuboid(5000.0, 5.0, 1.0).translation(Vector::new(0.0, 0.0, -1.0)),
        );
        let body = bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, height))
                .enabled_translations(true, false, true)
                .enabled_rotations(false, true, false)
                .gyroscopic_forces_enabled(false)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    MASS,
                    Vector::new(1.0, INERTIA, 1.0),
                )),
        );
        let wheel_collider = colliders.insert_with_parent(
            ColliderBuilder::ball(RADIUS).density(0.0),
            body,
            &mut bodies,
        );
        let mut plugin = Terramech::new();
        plugin.soils.insert(ground, model);
        let wheel = builder(WheelBuilder::new(wheel_collider, RADIUS, WIDTH))
            .build()
            .unwrap();
        let wheel = plugin.wheels.insert(wheel, &mut colliders, &mut bodies);
        let params = IntegrationParameters {
            dt,
            ..IntegrationParameters::default()
        };
        Self {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            plugin,
            body,
            wheel,
            ground,
            gravity: Vector::new(0.0, 0.0, -G),
            torque: 0.0,
            pull: 0.0,
        }
    }

    pub fn strategy(mut self, stepping: SteppingStrategy) -> Self {
        self.plugin.settings.stepping = stepping;
        self
    }

    pub fn step(&mut self) {
        self.step_with_hooks(&());
    }

    pub fn step_with_hooks(&mut self, hooks: &dyn PhysicsHooks) {
        let b = &mut self.bodies[self.body];
        b.reset_forces(false);
        b.reset_torques(false);
        b.add_torque(Vector::Y * self.torque, true);
        let direction = if b.linvel().x < 0.0 { -1.0 } else { 1.0 };
        b.add_force(Vector::X * (-self.pull * direction), true);
        self.plugin.step(
            &mut self.pipeline,
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            hooks,
            &(),
        );
    }

    pub fn vx(&self) -> f32 {
        self.bodies[self.body].linvel().x
    }

    pub fn vz(&self) -> f32 {
        self.bodies[self.body].linvel().z
    }

    pub fn omega(&self) -> f32 {
        self.bodies[self.body].angvel().y
    }

    pub fn height(&self) -> f32 {
        self.bodies[self.body].translation().z
    }

    pub fn set_velocity(&mut self, vx: f32, omega: f32) {
        let b = &mut self.bodies[self.body];
        b.set_linvel(Vector::new(vx, 0.0, 0.0), true);
        b.set_angvel(Vector::new(0.0, omega, 0.0), true);
    }

    pub fn telemetry(&self) -> rapier_terramech::WheelTelemetry {
        *self.plugin.wheels.get(self.wheel).unwrap().telemetry()
    }
}

pub fn wong_reece() -> Model {
    Model::WongReece(Preset::Table1.soil().wong_reece.unwrap())
}

pub fn cone_index(decomposition: terramech::Decomposition) -> Model {
    Model::ConeIndex(Preset::Table1.soil().cone_index.unwrap(), decomposition)
}
