//! Soft-soil wheel contact for Rapier.
//!
//! Mark colliders as soil ([`SoilSet`]) and wheel colliders as wheels
//! ([`WheelSet`]); [`Terramech::step`] then steps Rapier with every wheel
//! touching soil held by the terramechanics model's reaction instead of a
//! rigid contact. The reaction enters Rapier's solver as bounded velocity
//! constraints (the paper's implicit form, eqs. 13-17 of Kovacs et al.,
//! "Simulation techniques and models for wheel-soil interaction"), solved
//! together with the rest of the vehicle, or as forces from the state at the
//! step's start (the explicit form, eq. 11) for comparison.
//!
//! Rapier has no custom-constraint API. The rows are joint motors, which are
//! bounded velocity constraints: each wheel gets two impulse joints to the
//! body carrying the soil (or to a fixed anchor body the plugin creates for
//! soil colliders without a body), one anchored at the wheel centre (normal,
//! compaction, residual torque) and one at the contact point (traction,
//! lateral). Their frames and motors are rewritten before every Rapier step.
//! [`TerramechHooks`] removes the rigid response between wheel and soil
//! colliders and forwards every other pair to the user's hooks.
//!
//! Units are SI (m, N, N m, s, rad); `_ws` marks world-space values.

mod contact;
mod hooks;
mod pipeline;
mod soil;
mod wheel;

pub use hooks::TerramechHooks;
pub use pipeline::{StepTimings, SteppingStrategy, Terramech, TerramechSettings};
pub use soil::SoilSet;
pub use terramech;
pub use wheel::{
    ApplicationMode, Component, ComponentTelemetry, Regularization, WheelBuilder, WheelHandle,
    WheelSet, WheelTelemetry,
};

/// Invalid wheel or setting parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerramechError {
    /// A parameter out of its range.
    #[error(transparent)]
    Param(#[from] terramech::ParamError),
    /// The wheel's axle direction is zero or not finite.
    #[error("axle = [{0}, {1}, {2}] is invalid: expected a finite, non-zero direction")]
    Axle(f32, f32, f32),
}
