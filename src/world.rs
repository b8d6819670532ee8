//! A Rapier world with the soil plugin, for the examples and tests.

use rapier_terramech::Terramech;
use rapier3d::prelude::*;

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
