//! A Rapier world with the soil plugin, for the examples and tests.

use rapier_terramech::Terramech;
use rapier3d::prelude::*;
use terramech::Model;

/// Rapier's sets and pipeline, and the plugin, stepped together.
pub struct SoilWorld {
    /// Rapier's pipeline.
    pub pipeline: PhysicsPipeline,
    /// Integration parameters; `dt` is the step.
    pub params: IntegrationParameters,
    /// Gravity \[m/s^2\].
    pub gravity: Vector,
    /// Rapier's island manager.
    pub islands: IslandManager,
    /// Rapier's broad phase.
    pub broad_phase: BroadPhaseBvh,
    /// Rapier's narrow phase.
    pub narrow_phase: NarrowPhase,
    /// Bodies.
    pub bodies: RigidBodySet,
    /// Colliders.
    pub colliders: ColliderSet,
    /// Impulse joints.
    pub impulse_joints: ImpulseJointSet,
    /// Multibody joints.
    pub multibody_joints: MultibodyJointSet,
    /// CCD solver.
    pub ccd: CCDSolver,
    /// The soil plugin; `None` steps Rapier alone (every contact rigid).
    pub plugin: Option<Terramech>,
}

impl SoilWorld {
    /// An empty z-up world stepped at `dt` \[s\], with or without the plugin.
    pub fn new(dt: f32, soil: bool) -> Self {
        Self {
            pipeline: PhysicsPipeline::new(),
            params: IntegrationParameters {
                dt,
                ..IntegrationParameters::default()
            },
            gravity: Vector::new(0.0, 0.0, -9.81),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            plugin: soil.then(Terramech::new),
        }
    }

    /// A world stepped at `dt` on a 2 km square box whose top face is the
    /// plane z = 0 turned by `tilt`, friction 0.8: soil of `model` through
    /// the plugin, or a rigid box in a world without it. Returns the box.
    pub fn on_soil_box(model: Option<Model>, dt: f32, tilt: Rotation) -> (Self, ColliderHandle) {
        let mut world = Self::new(dt, model.is_some());
        let ground = world.colliders.insert(
            ColliderBuilder::cuboid(1000.0, 1000.0, 1.0)
                .position(Pose::from_parts(tilt * Vector::new(0.0, 0.0, -1.0), tilt))
                .friction(0.8),
        );
        if let (Some(plugin), Some(model)) = (world.plugin.as_mut(), model) {
            plugin.soils.insert(ground, model);
        }
        (world, ground)
    }

    /// One step of `params.dt`.
    pub fn step(&mut self) {
        match &mut self.plugin {
            Some(plugin) => plugin.step(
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
                &(),
                &(),
            ),
            None => self.pipeline.step(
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
                &(),
                &(),
            ),
        }
    }
}
