//! The components users put on their entities.

use bevy::prelude::*;
use bevy_rapier3d::rapier::prelude::{ColliderHandle, ColliderSet};
use rapier_terramech::{
    ApplicationMode, RaycastWheelBuilder, RaycastWheelTelemetry, RecordSettings, Regularization,
    TerramechError, WheelBuilder, WheelTelemetry,
};
use terramech::{Decomposition, Grousers, Model, Preset};

use crate::asset::SoilAsset;

/// Which model of a soil a collider uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Wong-Reece (the soil's `wong_reece` parameters).
    WongReece,
    /// Cone index (the soil's `cone_index` parameters) in a decomposition.
    ConeIndex(Decomposition),
}

/// Where a soil's parameters come from.
#[derive(Debug, Clone)]
pub enum SoilSource {
    /// A soil value (boxed: a soil is a few hundred bytes, a handle a few).
    Value(Box<terramech::Soil>),
    /// A soil asset; the collider stays rigid until it has loaded.
    Asset(Handle<SoilAsset>),
}

/// Marks a collider as soil.
#[derive(Component, Debug, Clone)]
pub struct SoilCollider {
    /// The soil's parameters.
    pub source: SoilSource,
    /// The model used.
    pub model: ModelKind,
    /// Whether and how the soil remembers the ruts wheels leave
    /// (`rapier_terramech::DeformationRecord`); `None` (the default) for
    /// soil that is virgin everywhere, always. The record is read through
    /// `TerramechState::plugin.soils.record`.
    pub record: Option<RecordSettings>,
}

impl SoilCollider {
    /// Soil from a value.
    pub fn new(soil: terramech::Soil, model: ModelKind) -> Self {
        Self {
            source: SoilSource::Value(Box::new(soil)),
            model,
            record: None,
        }
    }

    /// Soil from an asset (e.g. `asset_server.load("soils/sand.soil.toml")`).
    pub fn from_asset(handle: Handle<SoilAsset>, model: ModelKind) -> Self {
        Self {
            source: SoilSource::Asset(handle),
            model,
            record: None,
        }
    }

    /// The soil, remembering its ruts as `settings` say.
    pub fn with_record(mut self, settings: RecordSettings) -> Self {
        self.record = Some(settings);
        self
    }
}

impl From<Model> for SoilCollider {
    /// Soil of this model, the same vocabulary as the Rapier layer's
    /// `SoilSet::insert`.
    fn from(model: Model) -> Self {
        let soil = |wong_reece, cone_index| terramech::Soil {
            name: "model".to_owned(),
            wong_reece,
            cone_index,
        };
        match model {
            Model::WongReece(s) => Self::new(soil(Some(s), None), ModelKind::WongReece),
            Model::ConeIndex(s, d) => Self::new(soil(None, Some(s)), ModelKind::ConeIndex(d)),
        }
    }
}

impl From<Preset> for SoilCollider {
    /// The preset's Wong-Reece soil, as `Model::from(preset)`.
    fn from(preset: Preset) -> Self {
        Self::from(Model::from(preset))
    }
}

impl SoilCollider {
    /// The model, None while the asset loads, an error when the soil lacks
    /// the model's parameters.
    pub(crate) fn resolve(&self, assets: &Assets<SoilAsset>) -> Option<Result<Model, String>> {
        let soil = match &self.source {
            SoilSource::Value(soil) => soil,
            SoilSource::Asset(handle) => &assets.get(handle)?.0,
        };
        let missing = |what: &str| format!("soil '{}' has no {what} parameters", soil.name);
        Some(match self.model {
            ModelKind::WongReece => soil
                .wong_reece
                .map(Model::WongReece)
                .ok_or_else(|| missing("wong_reece")),
            ModelKind::ConeIndex(d) => soil
                .cone_index
                .map(|s| Model::ConeIndex(s, d))
                .ok_or_else(|| missing("cone_index")),
        })
    }
}

/// Marks a wheel collider (centred on the wheel, on a dynamic body) as a
/// soil wheel. A size or axle left `None` is read from the collider when
/// the entity is registered, as
/// [`WheelBuilder::from_collider`](rapier_terramech::WheelBuilder::from_collider)
/// reads it (a cylinder or rounded cylinder gives all three, a ball its
/// radius); a shape it cannot read leaves the wheel rigid with a logged
/// error.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct SoilWheel {
    /// Radius \[m\], in (0, 100]; `None`: the collider's.
    pub radius: Option<f32>,
    /// Width \[m\], in (0, 100]; `None`: the collider's (a ball has none,
    /// so a ball wheel needs one).
    pub width: Option<f32>,
    /// Axle direction in the body's frame, any non-zero length; positive
    /// spin about it rolls forward. `None`: the collider's axis.
    pub axle: Option<Vec3>,
    /// Implicit or explicit application (default implicit).
    pub mode: ApplicationMode,
    /// Regularized rows (default [`Regularization::default()`]).
    pub regularization: Regularization,
    /// Lugs on the rim (see [`terramech::Grousers`]); None (the default) is
    /// a smooth wheel.
    pub grousers: Option<Grousers>,
}

impl SoilWheel {
    /// A wheel of `radius` and `width` \[m\], axle along the body's Y, with
    /// the defaults of the fields.
    pub fn new(radius: f32, width: f32) -> Self {
        Self {
            radius: Some(radius),
            width: Some(width),
            axle: Some(Vec3::Y),
            ..Self::from_collider()
        }
    }

    /// A wheel whose radius, width and axle are its collider's, with the
    /// defaults of the other fields.
    pub fn from_collider() -> Self {
        Self {
            radius: None,
            width: None,
            axle: None,
            mode: ApplicationMode::Implicit,
            regularization: Regularization::default(),
            grousers: None,
        }
    }

    /// The Rapier layer's builder for this wheel on `collider`.
    pub(crate) fn builder(
        &self,
        collider: ColliderHandle,
        colliders: &ColliderSet,
    ) -> Result<WheelBuilder, TerramechError> {
        let mut builder = match (self.radius, self.width, self.axle) {
            (Some(r), Some(b), Some(axle)) => WheelBuilder::new(collider, r, b).axle(axle),
            _ => WheelBuilder::from_collider(collider, colliders)?,
        };
        if let Some(r) = self.radius {
            builder = builder.radius(r);
        }
        if let Some(b) = self.width {
            builder = builder.width(b);
        }
        if let Some(axle) = self.axle {
            builder = builder.axle(axle);
        }
        if let Some(grousers) = self.grousers {
            builder = builder.grousers(grousers);
        }
        Ok(builder.mode(self.mode).regularization(self.regularization))
    }

    /// With the width \[m\] (a ball collider's wheel needs one).
    #[must_use]
    pub fn with_width(mut self, width: f32) -> Self {
        self.width = Some(width);
        self
    }

    /// With lugs on the rim.
    #[must_use]
    pub fn with_grousers(mut self, grousers: Grousers) -> Self {
        self.grousers = Some(grousers);
        self
    }

    /// With the axle along `axle` (body frame).
    #[must_use]
    pub fn with_axle(mut self, axle: Vec3) -> Self {
        self.axle = Some(axle);
        self
    }

    /// With the application mode.
    #[must_use]
    pub fn with_mode(mut self, mode: ApplicationMode) -> Self {
        self.mode = mode;
        self
    }

    /// With regularized rows.
    #[must_use]
    pub fn with_regularization(mut self, regularization: Regularization) -> Self {
        self.regularization = regularization;
        self
    }
}

/// A wheel's telemetry after the last physics step.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct SoilWheelTelemetry(pub WheelTelemetry);

/// Makes a chassis entity (a dynamic rigid body) a ray-cast vehicle: its
/// wheels are not bodies but the Rapier layer's ray-cast wheels
/// ([`rapier_terramech::vehicle`]), each with its own spin and suspension,
/// described in the chassis' frame. On soil colliders they sink and meet
/// the soil's reaction; on any other collider they are rigid wheels with
/// its friction, so this is also a plain ray-cast car. Changing the
/// component rebuilds the vehicle (its wheels' state starts again); a wheel
/// whose parameters are invalid leaves the chassis without wheels and logs
/// the error.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct SoilVehicle {
    /// The wheels, in the order of [`SoilVehicleControls`] and
    /// [`SoilVehicleTelemetry`].
    pub wheels: Vec<RaycastWheelBuilder>,
}

impl SoilVehicle {
    /// A vehicle of `wheels`.
    pub fn new(wheels: Vec<RaycastWheelBuilder>) -> Self {
        Self { wheels }
    }
}

/// What one ray-cast wheel is driven with.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelControls {
    /// Drive torque about the axle \[N m\], positive forward; default 0.
    pub engine_torque: f32,
    /// Brake torque \[N m\], >= 0 (less is none): it slows the spin and
    /// never reverses it; default 0.
    pub brake: f32,
    /// Steering angle \[rad\] about the suspension direction; default 0.
    pub steering: f32,
}

/// The controls of a [`SoilVehicle`]'s wheels, in its wheels' order, read
/// before every physics step; a wheel without an entry is not driven.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct SoilVehicleControls(pub Vec<WheelControls>);

/// A [`SoilVehicle`]'s wheels' telemetry after the last physics step, in
/// its wheels' order: the body wheels' telemetry, the suspension's length
/// and force, the spin, and the hub and axle to draw each wheel at.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct SoilVehicleTelemetry(pub Vec<RaycastWheelTelemetry>);
