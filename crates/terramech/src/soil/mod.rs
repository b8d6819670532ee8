//! Soil parameter sets, their validation and the presets: the Wong-Reece
//! soil and its rate resistance, the cone-index soil, and the presets, one
//! file each.

mod cone_index;
mod damping;
mod presets;
mod wong_reece;

pub use cone_index::{ConeIndexParams, ConeIndexSoil};
pub use damping::{REFERENCE_REBOUND, REFERENCE_WHEEL, ReferenceWheel};
pub use presets::Preset;
pub(crate) use presets::TEXTBOOK_THETA_M;
pub use wong_reece::{
    ABSOLUTE_THETA_M_MAX_RATIO, PressureSinkage, SlipSinkage, ThetaMLaw, WongReeceParams,
    WongReeceSoil,
};

/// The largest modulus, cohesion, cone index, stiffness or damping a soil
/// takes (in its own unit): a thousand times the hardest soils measured,
/// and small enough that every force stays finite for every valid wheel.
pub const MODULUS_MAX: f64 = 1e12;

/// A named soil with the parameters of one or both models; what a soil
/// file holds and what a preset gives.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Soil {
    /// A human-readable name.
    pub name: String,
    /// Wong-Reece parameters, if the soil has them.
    #[cfg_attr(feature = "serde", serde(default))]
    pub wong_reece: Option<WongReeceSoil>,
    /// Cone-index parameters, if the soil has them.
    #[cfg_attr(feature = "serde", serde(default))]
    pub cone_index: Option<ConeIndexSoil>,
}

#[cfg(test)]
mod tests;
