//! The cone-index soil (Brixius 1987): its parameters and validation.

use super::MODULUS_MAX;
use crate::error::{Domain, ParamError, check};

/// The plain parameters of the cone-index model (Brixius 1987) before
/// validation; what a soil file holds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ConeIndexParams {
    /// Cone index CI \[Pa\], in (0, 1e12].
    pub cone_index: f64,
    /// Tyre section height h \[m\], in (0, 100]. Used only in the mobility
    /// number.
    pub section_height: f64,
    /// Tyre deflection delta \[m\], in [0, section_height). The paper gives
    /// no formula for it; 0 is a rigid wheel.
    #[cfg_attr(feature = "serde", serde(default))]
    pub deflection: f64,
    /// Vertical soil stiffness k_z \[N/m\], in (0, 1e12]: the spring that carries the
    /// load in this model, which says nothing about the vertical itself.
    pub stiffness_kz: f64,
    /// Vertical soil damping d_z \[N s/m\], in [0, 1e12].
    #[cfg_attr(feature = "serde", serde(default))]
    pub damping_dz: f64,
}

/// A validated cone-index soil; see [`crate::cone_index`] for the model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "ConeIndexParams", into = "ConeIndexParams")
)]
pub struct ConeIndexSoil {
    params: ConeIndexParams,
}

impl ConeIndexSoil {
    /// Validates `params`: each in the range its field documents.
    pub fn new(params: ConeIndexParams) -> Result<Self, ParamError> {
        check(
            "cone_index",
            params.cone_index,
            "Pa",
            Domain::LeftOpen(0.0, MODULUS_MAX),
        )?;
        check(
            "section_height",
            params.section_height,
            "m",
            Domain::LeftOpen(0.0, 100.0),
        )?;
        check(
            "deflection",
            params.deflection,
            "m",
            Domain::Closed(0.0, params.section_height * (1.0 - f64::EPSILON)),
        )?;
        check(
            "stiffness_kz",
            params.stiffness_kz,
            "N/m",
            Domain::LeftOpen(0.0, MODULUS_MAX),
        )?;
        check(
            "damping_dz",
            params.damping_dz,
            "N s/m",
            Domain::Closed(0.0, MODULUS_MAX),
        )?;
        Ok(Self { params })
    }

    /// The validated parameters.
    pub fn params(&self) -> &ConeIndexParams {
        &self.params
    }
}

impl TryFrom<ConeIndexParams> for ConeIndexSoil {
    type Error = ParamError;
    fn try_from(params: ConeIndexParams) -> Result<Self, ParamError> {
        Self::new(params)
    }
}

impl From<ConeIndexSoil> for ConeIndexParams {
    fn from(soil: ConeIndexSoil) -> Self {
        soil.params
    }
}
