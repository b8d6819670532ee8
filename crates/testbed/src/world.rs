//! A Rapier world with the soil plugin, for the examples and tests.

use rapier_terramech::Terramech;
use rapier3d::prelude::*;
use terramech::Model;

/// Rapier's `PhysicsWorld` and the plugin, stepped together.
pub struct SoilWorld {
    /// Rapier's sets, pipeline and parameters; `integration_parameters.dt`
    /// is the step.
    pub physics: PhysicsWorld,
    /// The soil plugin; `None` steps Rapier alone (every contact rigid).
    pub plugin: Option<Terramech>,
}

impl SoilWorld {
    /// An empty z-up world stepped at `dt` \[s\], with or without the plugin.
    pub fn new(dt: f32, soil: bool) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters.dt = dt;
        Self {
            physics,
            plugin: soil.then(Terramech::new),
        }
    }

    /// A world stepped at `dt` on a 2 km square box whose top face is the
    /// plane z = 0 turned by `tilt`, friction 0.8: soil of `model` through
    /// the plugin, or a rigid box in a world without it. Returns the box.
    pub fn on_soil_box(model: Option<Model>, dt: f32, tilt: Rotation) -> (Self, ColliderHandle) {
        let mut world = Self::new(dt, model.is_some());
        let ground = world.physics.colliders.insert(
            ColliderBuilder::cuboid(1000.0, 1000.0, 1.0)
                .position(Pose::from_parts(tilt * Vector::new(0.0, 0.0, -1.0), tilt))
                .friction(0.8),
        );
        if let (Some(plugin), Some(model)) = (world.plugin.as_mut(), model) {
            plugin.soils.insert(ground, model);
        }
        (world, ground)
    }

    /// One step of `integration_parameters.dt`.
    pub fn step(&mut self) {
        match &mut self.plugin {
            Some(plugin) => plugin.step_world(&mut self.physics, &(), &()),
            None => self.physics.step(),
        }
    }
}
