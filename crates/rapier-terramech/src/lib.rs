//! Soft-soil wheel contact for Rapier.
//!
//! Mark colliders as soil ([`SoilSet`]) and wheel colliders as wheels
//! ([`WheelSet`]); [`Terramech::step_world`] then steps Rapier's
//! `PhysicsWorld` with every wheel touching soil held by the terramechanics
//! model's reaction instead of a rigid contact. The reaction enters Rapier's
//! solver as bounded velocity constraints (the paper's implicit form,
//! eqs. 13-17 of Kovacs et al., "Simulation techniques and models for
//! wheel-soil interaction"), solved together with the rest of the vehicle,
//! or as forces from the state at the step's start (the explicit form,
//! eq. 11) for comparison.
//!
//! A wheel on LETE sand, stepped for a second and its telemetry read:
//!
//! ```
//! use rapier3d::prelude::*;
//! use rapier_terramech::{ReactionComponent, Terramech, WheelBuilder};
//! use terramech::{Model, Preset};
//!
//! let mut world = PhysicsWorld::default(); // y up, 60 Hz
//! let (_, ground) = world.insert(
//!     RigidBodyBuilder::fixed().translation(Vector::new(0.0, -0.5, 0.0)),
//!     ColliderBuilder::cuboid(50.0, 0.5, 50.0),
//! );
//! // A 40 kg wheel of radius 0.3 m resting on the surface, axle along z.
//! let (_, wheel_collider) = world.insert(
//!     RigidBodyBuilder::dynamic()
//!         .translation(Vector::new(0.0, 0.3, 0.0))
//!         .additional_mass(40.0),
//!     ColliderBuilder::ball(0.3).density(0.0),
//! );
//!
//! let mut plugin = Terramech::new();
//! let sand = Preset::LeteSand.soil().wong_reece.expect("a Wong-Reece soil");
//! plugin.soils.insert(ground, Model::WongReece(sand));
//! let wheel = WheelBuilder::new(wheel_collider, 0.3, 0.2)
//!     .axle(Vector::Z)
//!     .build()?;
//! let wheel = plugin.wheels.insert(wheel, &mut world.colliders, &mut world.bodies);
//!
//! for _ in 0..60 {
//!     plugin.step_world(&mut world, &(), &()); // instead of world.step()
//! }
//! let telemetry = plugin.wheels.get(wheel).expect("registered").telemetry();
//! let normal = telemetry.component(ReactionComponent::Normal).applied;
//! let weight = 40.0 * world.gravity.length();
//! assert!(telemetry.in_contact && telemetry.sinkage > 0.0);
//! assert!((normal - weight).abs() < 0.02 * weight, "{normal} N against {weight} N");
//! # Ok::<(), rapier_terramech::TerramechError>(())
//! ```
//!
//! Rapier has no custom-constraint API. The rows are joint motors, which are
//! bounded velocity constraints: each wheel gets two impulse joints to the
//! body carrying the soil (or to a fixed anchor body the plugin creates for
//! soil colliders without a body), one anchored at the wheel centre (normal,
//! compaction, residual torque) and one at the contact point (traction,
//! lateral). Their frames and motors are rewritten before every Rapier step,
//! by the stages of the `step` module (contact query, wheel state, model
//! evaluation, rows, joints, telemetry). [`TerramechHooks`] removes the
//! rigid response between wheel and soil colliders and forwards every other
//! pair to the user's hooks.
//!
//! Units are SI (m, N, N m, s, rad); `_ws` marks world-space values.

mod hooks;
pub mod record;
mod settings;
mod soil;
mod step;
mod telemetry;
pub mod vehicle;
mod wheel;

pub use hooks::TerramechHooks;
pub use record::{DeformationRecord, RecordAxis, RecordSettings};
pub use settings::{
    MAX_SPLIT_STEPS, SINGLE_SUBSTEP_MIN_PGS_ITERATIONS, StepTimings, SteppingStrategy,
    TerramechSettings,
};
pub use soil::SoilSet;
pub use step::{SplitStep, Terramech};
pub use telemetry::{ComponentTelemetry, ReactionComponent, WheelTelemetry};
pub use terramech;

use rapier3d::prelude::ColliderHandle;
pub use vehicle::{
    GroundQuery, RaycastWheel, RaycastWheelBuilder, RaycastWheelTelemetry, SoilVehicle,
    SoilVehicleHandle, SoilVehicleSet, Suspension,
};
pub use wheel::{ApplicationMode, Regularization, Wheel, WheelBuilder, WheelHandle, WheelSet};

/// Invalid wheel or setting parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerramechError {
    /// A parameter out of its range.
    #[error(transparent)]
    Param(#[from] terramech::ParamError),
    /// The wheel's axle direction is zero or not finite.
    #[error("axle = [{0}, {1}, {2}] is invalid: expected a finite, non-zero direction")]
    Axle(f32, f32, f32),
    /// A ray-cast wheel's vector (its `direction` or its
    /// `connection_point`) is not finite, or a direction is zero.
    #[error("{0} = [{1}, {2}, {3}] is invalid: expected a finite{4}")]
    Vector(&'static str, f32, f32, f32, &'static str),
    /// [`WheelBuilder::from_collider`] was given a handle the collider set
    /// does not hold.
    #[error("collider {0:?} is not in the collider set")]
    UnknownCollider(ColliderHandle),
    /// [`WheelBuilder::from_collider`] cannot read a wheel from this shape.
    #[error(
        "collider {0:?} is a {1}, not a cylinder, a rounded cylinder or a ball: use WheelBuilder::new with the wheel's radius and width"
    )]
    WheelShape(ColliderHandle, String),
    /// A record was asked of a collider that is not soil.
    #[error("collider {0:?} is not soil: insert it into the SoilSet first")]
    NotSoil(ColliderHandle),
    /// [`DeformationRecord::from_bytes`] was given bytes that are no record.
    #[error("invalid deformation record bytes: {0}")]
    RecordBytes(&'static str),
    /// A ball collider gives the radius but no width.
    #[error("a wheel built from a ball needs its width: WheelBuilder::width (m, in (0, 100])")]
    MissingWidth,
}
