//! Bevy integration of `rapier-terramech`: soft-soil wheel contact for
//! `bevy_rapier3d` apps.
//!
//! Add [`TerramechPlugin`] next to `RapierPhysicsPlugin::<BevyTerramechHooks>`
//! (or `BevyTerramechHooks<YourHooks>` with
//! [`TerramechPlugin::with_user_hooks`] to keep your own hooks), then mark
//! colliders with [`SoilCollider`] and wheel colliders with [`SoilWheel`],
//! or make a chassis a ray-cast vehicle with [`SoilVehicle`] (driven by its
//! [`SoilVehicleControls`], reporting [`SoilVehicleTelemetry`]).
//! The plugin takes bevy_rapier3d's step over in whichever schedule it
//! steps in, for every `TimestepMode`, with its stages around each Rapier
//! step; a set-up it cannot serve stops the app at startup with a
//! [`TerramechSetupError`]. Each wheel gets a [`SoilWheelTelemetry`] after
//! every step. [`TerramechDebugPlugin`] draws contact patches, sinkage and
//! force arrows with gizmos.
//!
//! A wheel on LETE sand in a windowless app, bevy_rapier3d at its defaults
//! (`PostUpdate`), a fixed 60 Hz step:
//!
//! ```
//! use std::time::Duration;
//!
//! use bevy::prelude::*;
//! use bevy::time::TimeUpdateStrategy;
//! use bevy_rapier3d::prelude::*;
//! use bevy_terramech::{BevyTerramechHooks, ModelKind, SoilCollider, SoilWheel, SoilWheelTelemetry, TerramechPlugin};
//! use rapier_terramech::ReactionComponent;
//! use terramech::Preset;
//!
//! let mut app = App::new();
//! app.add_plugins((
//!     MinimalPlugins,
//!     AssetPlugin::default(),
//!     TransformPlugin,
//!     RapierPhysicsPlugin::<BevyTerramechHooks>::default(),
//!     TerramechPlugin::default(),
//! ))
//! .insert_resource(TimestepMode::Fixed { dt: 1.0 / 60.0, substeps: 1 })
//! .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 60.0)));
//! app.world_mut().spawn((
//!     Collider::cuboid(5.0, 0.5, 5.0),
//!     Transform::from_xyz(0.0, -0.5, 0.0),
//!     SoilCollider::new(Preset::LeteSand.soil(), ModelKind::WongReece),
//! ));
//! // A 40 kg wheel of radius 0.3 m resting on the sand, axle along z.
//! let wheel = app.world_mut().spawn((
//!     RigidBody::Dynamic,
//!     Collider::ball(0.3),
//!     ColliderMassProperties::Mass(40.0),
//!     Transform::from_xyz(0.0, 0.3, 0.0),
//!     SoilWheel::new(0.3, 0.2).with_axle(Vec3::Z),
//! )).id();
//! for _ in 0..60 {
//!     app.update();
//! }
//! let world = app.world_mut();
//! let gravity = world.query::<&RapierConfiguration>().single(world).expect("one context").gravity;
//! let weight = 40.0 * gravity.length();
//! let telemetry = world.get::<SoilWheelTelemetry>(wheel).expect("registered").0;
//! let normal = telemetry.component(ReactionComponent::Normal).applied;
//! assert!((normal - weight).abs() < 0.02 * weight, "{normal} N against {weight} N");
//! ```
//!
//! Units are SI (m, N, N m, s, rad).

mod asset;
mod components;
mod debug;
mod hooks;
mod plugin;
mod systems;

pub use asset::{SoilAsset, SoilAssetLoader};
pub use components::{
    ModelKind, SoilCollider, SoilSource, SoilVehicle, SoilVehicleControls, SoilVehicleTelemetry,
    SoilWheel, SoilWheelTelemetry, WheelControls,
};
pub use debug::{COMPACTION_RED, PatchColour, SINKAGE_RED, TerramechDebugPlugin};
pub use hooks::BevyTerramechHooks;
pub use plugin::{
    TerramechPlugin, TerramechSetup, TerramechSetupError, TerramechState, TerramechSystems,
};
pub use rapier_terramech;

/// The README's Rust snippets, compiled and run as doctests here, where
/// every crate they use is a dependency.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
