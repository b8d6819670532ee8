//! What a wheel reports after each step.

use rapier3d::prelude::{ColliderHandle, Vector};

/// The components of the soil's reaction on a wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ReactionComponent {
    /// Normal force F_n \[N\] along the soil normal, at the centre.
    Normal = 0,
    /// Traction F_t \[N\] along the heading, at the contact point.
    Traction,
    /// Compaction resistance F_c \[N\] against the heading, at the centre.
    Compaction,
    /// Residual resistance torque T_rr \[N m\] against the spin.
    ResidualTorque,
    /// Lateral force \[N\] along normal x heading, at the contact point.
    Lateral,
}

impl ReactionComponent {
    /// Every component, in index order.
    pub const ALL: [ReactionComponent; 5] = [
        ReactionComponent::Normal,
        ReactionComponent::Traction,
        ReactionComponent::Compaction,
        ReactionComponent::ResidualTorque,
        ReactionComponent::Lateral,
    ];
}

/// One component's desired and applied values, in the sign convention of
/// `terramech::GroundReaction`: normal along the soil normal, traction
/// along the heading, compaction and residual torque as resistances
/// (positive against forward motion and forward spin), lateral along
/// normal x heading.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ComponentTelemetry {
    /// The model's desired value lambda_D \[N or N m\].
    pub desired: f32,
    /// The lower bound given to the solver \[N or N m\].
    pub lower: f32,
    /// The upper bound given to the solver \[N or N m\].
    pub upper: f32,
    /// What the solver (implicit) or the force (explicit) applied \[N or N m\].
    pub applied: f32,
    /// Whether the applied value sits at a bound.
    pub at_bound: bool,
}

/// What happened to a wheel in the last step; read it after each step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelTelemetry {
    /// Whether the wheel touched soil.
    pub in_contact: bool,
    /// The soil collider it touched.
    pub soil: Option<ColliderHandle>,
    /// Sinkage \[m\] of the lowest rim point below the soil collider's own
    /// surface.
    pub sinkage: f32,
    /// The rut depth its front arc met \[m\], 0 on virgin soil or a soil
    /// without a record: the soil model saw `sinkage - rut_depth`, the
    /// sinkage below the rut's floor.
    pub rut_depth: f32,
    /// Longitudinal slip ratio \[-\] in [-1, 1].
    pub slip: f32,
    /// Slip angle \[rad\]: atan of lateral over longitudinal centre speed.
    pub slip_angle: f32,
    /// Contact point in world space \[m\]: on the tread's lowest line, at
    /// the middle of its part below the surface (the centre plane's lowest
    /// rim point for a level axle).
    pub contact_point_ws: Vector,
    /// Soil normal in world space.
    pub normal_ws: Vector,
    /// Heading in the terrain plane, world space.
    pub forward_ws: Vector,
    /// The mobility number Bn used (cone-index soils).
    pub mobility_number: Option<f32>,
    /// Whether the model's inputs left its valid range and were clamped
    /// (sinkage beyond the axle, a non-finite state).
    pub clamped: bool,
    /// Per component, indexed by [`ReactionComponent`].
    pub components: [ComponentTelemetry; 5],
}

impl WheelTelemetry {
    /// The telemetry of one component.
    pub fn component(&self, component: ReactionComponent) -> &ComponentTelemetry {
        &self.components[component as usize]
    }
}
