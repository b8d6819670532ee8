//! The paper's single-wheel rig (section 4): a quarter vehicle restricted to
//! the planar motion (v_x, v_z, omega_y) on flat soil whose surface is
//! z = 0, with the paper's masses and inertia.

use rapier_terramech::{
    SteppingStrategy, Terramech, TerramechSettings, WheelBuilder, WheelHandle, WheelTelemetry,
};
use rapier3d::prelude::*;
use terramech::{Decomposition, Model, Preset};

use crate::world::SoilWorld;

/// m_x = m_z \[kg\] (Table 1).
pub const MASS: f32 = 116.0;
/// I_y \[kg m^2\] (Table 1).
pub const INERTIA: f32 = 0.6245;
/// Wheel radius r \[m\] (Table 1).
pub const RADIUS: f32 = 0.2794;
/// Wheel width b \[m\] (Table 1).
pub const WIDTH: f32 = 0.25;
/// g \[m/s^2\].
pub const G: f32 = 9.81;
/// The wheel load W = m_z g \[N\].
pub const LOAD: f64 = 116.0 * 9.81;

/// The rig: one wheel body with its translations along y and rotations
/// about x and z locked (gyroscopic forces off, since they would leak into
/// the locked axes), a 10 km soil box, the motor torque T_a and the pull
/// F_p re-applied before every step.
pub struct Rig {
    /// The world.
    pub world: SoilWorld,
    /// The wheel's body.
    pub body: RigidBodyHandle,
    /// The wheel in the plugin.
    pub wheel: WheelHandle,
    /// The soil collider.
    pub ground: ColliderHandle,
    /// Motor torque T_a about the axle \[N m\].
    pub torque: f32,
    /// Pull F_p against the motion \[N\].
    pub pull: f32,
}

impl Rig {
    /// The rig stepped at `dt` \[s\] with its wheel centre at `height` \[m\]
    /// on `model`; `builder` configures the wheel.
    pub fn new(
        model: Model,
        builder: impl FnOnce(WheelBuilder) -> WheelBuilder,
        dt: f32,
        height: f32,
    ) -> Self {
        let mut world = SoilWorld::new(dt, true);
        let ground = world.physics.colliders.insert(
            ColliderBuilder::cuboid(5000.0, 5.0, 1.0).translation(Vector::new(0.0, 0.0, -1.0)),
        );
        let body = world.physics.bodies.insert(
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
        let wheel_collider = world.physics.colliders.insert_with_parent(
            ColliderBuilder::ball(RADIUS).density(0.0),
            body,
            &mut world.physics.bodies,
        );
        let wheel = builder(WheelBuilder::new(wheel_collider, RADIUS, WIDTH))
            .build()
            .expect("the rig's wheel parameters are valid");
        let plugin = world.plugin.as_mut().expect("the rig has the plugin");
        plugin.soils.insert(ground, model);
        let wheel = plugin.wheels.insert(
            wheel,
            &mut world.physics.colliders,
            &mut world.physics.bodies,
        );
        Self {
            world,
            body,
            wheel,
            ground,
            torque: 0.0,
            pull: 0.0,
        }
    }

    /// Sets the plugin's stepping strategy.
    pub fn strategy(mut self, stepping: SteppingStrategy) -> Self {
        let plugin = self.plugin_mut();
        let settings = TerramechSettings {
            stepping,
            ..plugin.settings()
        };
        plugin
            .set_settings(settings)
            .expect("the rig's strategies are valid");
        self
    }

    /// The plugin.
    pub fn plugin(&self) -> &Terramech {
        self.world.plugin.as_ref().expect("the rig has the plugin")
    }

    /// The plugin, mutably.
    pub fn plugin_mut(&mut self) -> &mut Terramech {
        self.world.plugin.as_mut().expect("the rig has the plugin")
    }

    /// One step with T_a and F_p applied.
    pub fn step(&mut self) {
        self.step_with_hooks(&());
    }

    /// One step with T_a and F_p applied and `hooks` as the user's hooks.
    pub fn step_with_hooks(&mut self, hooks: &dyn PhysicsHooks) {
        let w = &mut self.world;
        let b = &mut w.physics.bodies[self.body];
        b.reset_forces(false);
        b.reset_torques(false);
        b.add_torque(Vector::Y * self.torque, true);
        let direction = if b.linvel().x < 0.0 { -1.0 } else { 1.0 };
        b.add_force(Vector::X * (-self.pull * direction), true);
        let plugin = w.plugin.as_mut().expect("the rig has the plugin");
        plugin.step_world(&mut w.physics, hooks, &());
    }

    /// v_x \[m/s\].
    pub fn vx(&self) -> f32 {
        self.world.physics.bodies[self.body].linvel().x
    }

    /// v_z \[m/s\].
    pub fn vz(&self) -> f32 {
        self.world.physics.bodies[self.body].linvel().z
    }

    /// omega_y \[rad/s\].
    pub fn omega(&self) -> f32 {
        self.world.physics.bodies[self.body].angvel().y
    }

    /// Height of the wheel centre \[m\].
    pub fn height(&self) -> f32 {
        self.world.physics.bodies[self.body].translation().z
    }

    /// Sets v_x \[m/s\] and omega_y \[rad/s\], v_z = 0.
    pub fn set_velocity(&mut self, vx: f32, omega: f32) {
        let b = &mut self.world.physics.bodies[self.body];
        b.set_linvel(Vector::new(vx, 0.0, 0.0), true);
        b.set_angvel(Vector::new(0.0, omega, 0.0), true);
    }

    /// The wheel's telemetry after the last step.
    pub fn telemetry(&self) -> WheelTelemetry {
        *self
            .plugin()
            .wheels
            .get(self.wheel)
            .expect("the rig's wheel is registered")
            .telemetry()
    }
}

/// The Wong-Reece model on the Table 1 soil.
pub fn wong_reece() -> Model {
    Model::WongReece(
        Preset::Table1
            .soil()
            .wong_reece
            .expect("Table 1 has Wong-Reece"),
    )
}

/// The cone-index model on the Table 1 soil.
pub fn cone_index(decomposition: Decomposition) -> Model {
    Model::ConeIndex(
        Preset::Table1
            .soil()
            .cone_index
            .expect("Table 1 has a cone index"),
        decomposition,
    )
}
