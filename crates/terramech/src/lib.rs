//! Wheel-soil terramechanics models, free of any physics engine.
//!
//! The models of Kovacs, Peiret, Holz, Teichmann and Kovecses, "Simulation
//! techniques and models for wheel-soil interaction":
//!
//! - [`wong_reece`]: the semi-empirical Wong-Reece model, Bekker/Reece
//!   pressure-sinkage and Janosi-Hanamoto shear integrated over the contact
//!   arc (eqs. 1-6);
//! - [`cone_index`]: Brixius' experimental cone-index model (eqs. 7-9) in its
//!   force-equivalent and torque-equivalent forms;
//! - [`steady`]: steady states, pull-slip curves, and the paper's
//!   single-wheel test predicted without simulating.
//!
//! Every quantity is SI: metres, newtons, pascals, seconds, radians. Angles
//! on the rim are measured from the downward vertical through the axle,
//! positive towards the direction of travel. Every model reports the
//! equivalent force system [`GroundReaction`] of the paper's Fig. 1.
//!
//! ```
//! use terramech::{Model, Preset, Support, Wheel};
//! let model = Model::WongReece(Preset::Table1.soil().wong_reece.unwrap());
//! let curve = model.curve(&Wheel::paper(), Support::Load(1137.96), &[0.1, 0.3])?;
//! assert!(curve[1].fx > curve[0].fx);
//! # Ok::<(), terramech::SteadyError>(())
//! ```

#[cfg(feature = "calibrate")]
pub mod calibration;
pub mod cone_index;
pub mod contact;
pub mod error;
#[cfg(feature = "serde")]
pub mod file;
mod lanes;
mod quadrature;
pub mod reaction;
mod roots;
pub mod slip;
pub mod soil;
pub mod steady;
pub mod table;
mod trig;
pub mod validation;
pub mod wheel;
pub mod wong_reece;

pub use cone_index::{CONE_INDEX_LATERAL_SHEAR_K, ConeIndexResult, Decomposition};
pub use contact::{Bearing, ContactAnswer, ContactState, ElasticBearing, PlasticBearing};
pub use error::{Domain, ParamError};
pub use reaction::GroundReaction;
pub use slip::Slip;
pub use soil::{
    ABSOLUTE_THETA_M_MAX_RATIO, ConeIndexParams, ConeIndexSoil, Preset, PressureSinkage,
    REFERENCE_REBOUND, REFERENCE_WHEEL, ReferenceWheel, SlipSinkage, Soil, ThetaMLaw,
    WongReeceParams, WongReeceSoil,
};
pub use steady::{Model, SteadyError, SteadyPoint, Support};
pub use table::ContactTable;
pub use wheel::{Grousers, Wheel};
pub use wong_reece::{
    ContactAngles, MAX_TRAVEL_RATIO, SideSlip, Stress, UnloadingLaw, WongReeceResultants,
};
