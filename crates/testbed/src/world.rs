//! A Rapier world with the soil plugin, for the examples and tests.

use rapier_terramech::{RecordSettings, Terramech};
use rapier3d::prelude::*;
use terramech::Model;

use crate::terrain::{Heightmap, SoilRegion};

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

    /// A world stepped at 1/60 s on the demo's terrain in a z-up world
    /// ([`Heightmap::insert_z_up`]), each region soil of its file's
    /// Wong-Reece model, keeping a record of `record`'s settings if given.
    /// Returns the regions' colliders, firm then loose.
    pub fn on_demo_terrain(
        heightmap: &Heightmap,
        record: Option<RecordSettings>,
    ) -> Result<(Self, [ColliderHandle; 2]), String> {
        let mut world = Self::new(1.0 / 60.0, true);
        let terrain = heightmap.insert_z_up(&mut world.physics.colliders);
        let plugin = world.plugin.as_mut().expect("the world has the plugin");
        for (collider, region) in terrain.into_iter().zip(SoilRegion::ALL) {
            plugin.soils.insert(collider, region.model()?);
            if let Some(settings) = record {
                plugin
                    .soils
                    .keep_record(collider, settings)
                    .map_err(|e| e.to_string())?;
            }
        }
        Ok((world, terrain))
    }

    /// One step of `integration_parameters.dt`.
    pub fn step(&mut self) {
        match &mut self.plugin {
            Some(plugin) => plugin.step_world(&mut self.physics, &(), &()),
            None => self.physics.step(),
        }
    }
}
