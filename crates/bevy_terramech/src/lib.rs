//! Bevy integration of `rapier-terramech`: soft-soil wheel contact for
//! `bevy_rapier3d` apps.
//!
//! Add [`TerramechPlugin`] next to `RapierPhysicsPlugin::<TerramechHooks>`
//! (or `TerramechHooks<YourHooks>` to keep your own hooks), run the physics
//! in `FixedUpdate` with `TimestepMode::Fixed { substeps: 1, .. }` so that
//! the plugin's pre-step runs before every Rapier step, then mark colliders
//! with [`SoilCollider`] and wheel colliders with [`SoilWheel`]. Each wheel
//! gets a [`SoilWheelTelemetry`] after every step. [`TerramechDebugPlugin`]
//! draws contact patches, sinkage and force arrows with gizmos.
//!
//! Units are SI (m, N, N m, s, rad).

mod asset;
mod debug;
mod hooks;
mod plugin;

pub use asset::{SoilAsset, SoilAssetLoader};
pub use debug::TerramechDebugPlugin;
pub use hooks::TerramechHooks;
pub use plugin::{
    ModelKind, SoilCollider, SoilSource, SoilWheel, SoilWheelTelemetry, TerramechPlugin,
    TerramechState, TerramechSystems,
};
pub use rapier_terramech;
