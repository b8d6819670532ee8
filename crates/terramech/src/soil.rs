//! Soil parameter sets, their validation and the presets.

use std::f64::consts::FRAC_PI_2;

use crate::error::{Domain, ParamError, check};
use crate::roots::brent;
use crate::wheel::Wheel;

/// The pressure-sinkage law sigma = k(b) zeta^n, in either of its two
/// classic parameterisations. For n = 1 they are the same law with
/// k1 = kc and k2 = kphi.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "form", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum PressureSinkage {
    /// Bekker: sigma = (kc / b + kphi) zeta^n.
    Bekker {
        /// Cohesive modulus kc \[N/m^(n+1)\], in [0, 1e12].
        bekker_kc: f64,
        /// Frictional modulus kphi \[N/m^(n+2)\], in [0, 1e12].
        bekker_kphi: f64,
    },
    /// Reece: sigma = (k1 + k2 b) (zeta / b)^n, the paper's eq. (1).
    Reece {
        /// Cohesive modulus k1 \[Pa\], in [0, 1e12].
        reece_k1: f64,
        /// Frictional modulus k2 \[Pa/m\], in [0, 1e12].
        reece_k2: f64,
    },
}

/// The largest modulus, cohesion, cone index, stiffness or damping a soil
/// takes (in its own unit): a thousand times the hardest soils measured,
/// and small enough that every force stays finite for every valid wheel.
pub const MODULUS_MAX: f64 = 1e12;

impl PressureSinkage {
    /// The factor k(b) of sigma = k(b) zeta^n \[N/m^(n+2)\] for a wheel of
    /// `width` b \[m\] and sinkage exponent `n`.
    pub fn modulus(&self, width: f64, n: f64) -> f64 {
        match *self {
            PressureSinkage::Bekker {
                bekker_kc,
                bekker_kphi,
            } => bekker_kc / width + bekker_kphi,
            PressureSinkage::Reece { reece_k1, reece_k2 } => {
                (reece_k1 + reece_k2 * width) / width.powf(n)
            }
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        let (a, b) = match *self {
            PressureSinkage::Bekker {
                bekker_kc,
                bekker_kphi,
            } => (
                check(
                    "bekker_kc",
                    bekker_kc,
                    "N/m^(n+1)",
                    Domain::Closed(0.0, MODULUS_MAX),
                )?,
                check(
                    "bekker_kphi",
                    bekker_kphi,
                    "N/m^(n+2)",
                    Domain::Closed(0.0, MODULUS_MAX),
                )?,
            ),
            PressureSinkage::Reece { reece_k1, reece_k2 } => (
                check("reece_k1", reece_k1, "Pa", Domain::Closed(0.0, MODULUS_MAX))?,
                check(
                    "reece_k2",
                    reece_k2,
                    "Pa/m",
                    Domain::Closed(0.0, MODULUS_MAX),
                )?,
            ),
        };
        // Both moduli zero would be a soil without bearing capacity.
        if a + b > 0.0 {
            Ok(())
        } else {
            let field = match self {
                PressureSinkage::Bekker { .. } => "bekker_kphi",
                PressureSinkage::Reece { .. } => "reece_k2",
            };
            Err(ParamError {
                field,
                value: b,
                unit: "(with the cohesive modulus also 0)",
                expected: Domain::Positive,
            })
        }
    }
}

/// Where the normal stress peaks: the angle theta_m as a function of slip i.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum ThetaMLaw {
    /// theta_m = c0 + c1 i, an absolute angle, as in the paper's Table 1
    /// (c0 = 0.2 rad, c1 = 0.1 rad), held to at most
    /// [`ABSOLUTE_THETA_M_MAX_RATIO`] theta_f. Taken as it stands, the law
    /// puts theta_m at theta_f while the entry angle is below c0 + c1 i,
    /// and Wong and Reece's rear mapping then leaves no normal stress: the
    /// paper's wheel would fall freely through its first 5.6 mm. Held below
    /// theta_f, the front arc never vanishes and a shallow wheel is carried
    /// from its first millimetre, F_n growing continuously with sinkage.
    Absolute {
        /// c0 \[rad\], in [0, pi/2].
        c0: f64,
        /// c1 \[rad\], in [-pi/2, pi/2].
        c1: f64,
    },
    /// theta_m = (c0 + c1 i) theta_f, Wong and Reece's original ratio law.
    Ratio {
        /// c0 \[-\], in [0, 1].
        c0: f64,
        /// c1 \[-\], in [-1, 1].
        c1: f64,
    },
}

/// The largest theta_m / theta_f of [`ThetaMLaw::Absolute`]. Above the
/// ratios of Wong and Reece's own law in the presets (0.4 + 0.15 i, at
/// most 0.55), and above the 0.63 the paper's wheel reaches at full slip
/// under its 1137.96 N (theta_f = 0.48 rad, theta_m = 0.3 rad), so the
/// paper's results are those of its law as written.
pub const ABSOLUTE_THETA_M_MAX_RATIO: f64 = 0.7;

impl ThetaMLaw {
    fn validate(&self) -> Result<(), ParamError> {
        match *self {
            ThetaMLaw::Absolute { c0, c1 } => {
                check("theta_m.c0", c0, "rad", Domain::Closed(0.0, FRAC_PI_2))?;
                check(
                    "theta_m.c1",
                    c1,
                    "rad",
                    Domain::Closed(-FRAC_PI_2, FRAC_PI_2),
                )?;
            }
            ThetaMLaw::Ratio { c0, c1 } => {
                check("theta_m.c0", c0, "", Domain::Closed(0.0, 1.0))?;
                check("theta_m.c1", c1, "", Domain::Closed(-1.0, 1.0))?;
            }
        }
        Ok(())
    }

    /// theta_m \[rad\] at slip `slip`, entry angle `theta_f` and exit angle
    /// `theta_r`, kept in [theta_r, theta_f].
    pub fn theta_m(&self, slip: f64, theta_f: f64, theta_r: f64) -> f64 {
        let raw = match *self {
            ThetaMLaw::Absolute { c0, c1 } => {
                (c0 + c1 * slip).min(ABSOLUTE_THETA_M_MAX_RATIO * theta_f)
            }
            ThetaMLaw::Ratio { c0, c1 } => (c0 + c1 * slip) * theta_f,
        };
        raw.clamp(theta_r, theta_f)
    }
}

/// A slip-sinkage law: measured wheels sink deeper the more they slip,
/// which plain Wong-Reece, its sinkage exponent fixed, barely shows.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum SlipSinkage {
    /// The sinkage exponent grows with slip, n(i) = n + n1 |i|: Ding et al.
    /// 2011 (J. Terramechanics 48(1), "Experimental study and analysis on
    /// driving wheels' performance for planetary exploration rovers moving
    /// in deformable soil") fitted n = n0 + n1 s to driven wheels (s >= 0);
    /// this crate takes |i| for braking too, so that a skidding wheel also
    /// digs in. The moduli keep their values (and their units for n).
    Ding {
        /// n1 \[-\], in [0, 5 - n] so that n(i) stays in the valid range of n.
        n1: f64,
    },
}

/// The plain parameters of the Wong-Reece model, before validation; what a
/// soil file holds. Build a [`WongReeceSoil`] from it to use it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WongReeceParams {
    /// The pressure-sinkage law and its moduli.
    pub pressure: PressureSinkage,
    /// Sinkage exponent n \[-\], in (0, 5].
    pub n: f64,
    /// Cohesion c \[Pa\], in [0, 1e12].
    pub cohesion: f64,
    /// Internal friction angle phi \[rad\], in (0, pi/2).
    pub friction_angle: f64,
    /// Shear deformation modulus K \[m\] of Janosi-Hanamoto, in (0, 10].
    pub shear_modulus_k: f64,
    /// The law of the angle of maximum normal stress.
    pub theta_m: ThetaMLaw,
    /// Rebound ratio \[-\], in [0, 1]: the exit sinkage behind the wheel as a
    /// fraction of the sinkage. 0 (the default) gives theta_r = 0, the usual
    /// choice for a rigid wheel.
    #[cfg_attr(feature = "serde", serde(default))]
    pub rebound_ratio: f64,
    /// Rate resistance R \[Pa s/m\], in [0, 1e12]: the normal pressure a
    /// sinking wheel meets beyond the static pressure-sinkage law, per m/s
    /// of sinking speed. It is the vertical damping R of Chrono's Soil
    /// Contact Model (projectchrono/chrono, `SCMTerrain`: "vertical damping
    /// R per unit area \[Pa.s/m\] (proportional to vertical speed)"). It
    /// acts only while the soil yields, so a wheel at rest or rolling at a
    /// steady sinkage feels none of it; it is what makes a vehicle set down
    /// at rest settle at its static sinkage instead of overshooting it
    /// (about 1.8x in a rate-independent soil). `None` (the default, and a
    /// soil file without the key) takes the soil's
    /// [`WongReeceSoil::reference_damping_r`].
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub damping_r: Option<f64>,
    /// Lateral shear deformation modulus K_y \[m\], in (0, 10]: the K of
    /// Janosi-Hanamoto for the shear across the wheel (Ishigami et al.
    /// 2007, J. Field Robotics 24(3), who measured K_y below K_x). `None`
    /// (the default, and a soil file without the key) takes
    /// `shear_modulus_k`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub shear_modulus_ky: Option<f64>,
    /// Dry bulk density rho_d \[kg/m^3\], in (0, 1e5]: the soil's weight in
    /// the sidewall bulldozing resistance of a wheel slipping sideways
    /// (Ishigami et al. 2007, after Hegedus' bulldozing resistance), taken
    /// under the world's gravity. `None` (the default, and a soil file
    /// without the key) leaves bulldozing out, as the longitudinal model
    /// always does.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub bulk_density: Option<f64>,
    /// The slip-sinkage law; `None` (the default, and a soil file without
    /// the key) keeps n fixed.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub slip_sinkage: Option<SlipSinkage>,
}

/// The wheel the default rate resistance is set for: r = 0.35 m,
/// b = 0.25 m, carrying 320 kg under 9.81 m/s^2 (a quarter of a 1280 kg
/// car). Only the default of [`WongReeceParams::damping_r`] uses it.
pub const REFERENCE_WHEEL: ReferenceWheel = ReferenceWheel {
    radius: 0.35,
    width: 0.25,
    mass: 320.0,
    gravity: 9.81,
};

/// A wheel and its load; see [`REFERENCE_WHEEL`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceWheel {
    /// Radius \[m\].
    pub radius: f64,
    /// Width \[m\].
    pub width: f64,
    /// The mass it carries \[kg\].
    pub mass: f64,
    /// The gravity it carries it under \[m/s^2\].
    pub gravity: f64,
}

/// A validated Wong-Reece soil; see [`crate::wong_reece`] for the model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "WongReeceParams", into = "WongReeceParams")
)]
pub struct WongReeceSoil {
    params: WongReeceParams,
    tan_phi: f64,
    damping_r: f64,
}

impl WongReeceSoil {
    /// Validates `params`: finite values, moduli >= 0 (not both zero),
    /// n in (0, 5], cohesion >= 0, friction_angle in (0, pi/2),
    /// shear_modulus_k in (0, 10] m, the theta_m coefficients,
    /// rebound_ratio in [0, 1] and damping_r in [0, 1e12] Pa s/m.
    ///
    /// ```
    /// use terramech::{PressureSinkage, ThetaMLaw, WongReeceParams, WongReeceSoil};
    /// let soil = WongReeceSoil::new(WongReeceParams {
    ///     pressure: PressureSinkage::Bekker { bekker_kc: 990.0, bekker_kphi: 1_528_430.0 },
    ///     n: 1.1,
    ///     cohesion: 1040.0,
    ///     friction_angle: 28f64.to_radians(),
    ///     shear_modulus_k: 0.01,
    ///     theta_m: ThetaMLaw::Ratio { c0: 0.4, c1: 0.15 },
    ///     rebound_ratio: 0.0,
    ///     damping_r: None,
    ///     shear_modulus_ky: None,
    ///     bulk_density: None,
    ///     slip_sinkage: None,
    /// })?;
    /// assert!(soil.params().n > 1.0);
    /// let err = WongReeceSoil::new(WongReeceParams { friction_angle: 2.0, ..*soil.params() })
    ///     .unwrap_err();
    /// assert_eq!(err.field, "friction_angle");
    /// # Ok::<(), terramech::ParamError>(())
    /// ```
    pub fn new(params: WongReeceParams) -> Result<Self, ParamError> {
        params.pressure.validate()?;
        check("n", params.n, "", Domain::LeftOpen(0.0, 5.0))?;
        check(
            "cohesion",
            params.cohesion,
            "Pa",
            Domain::Closed(0.0, MODULUS_MAX),
        )?;
        check(
            "friction_angle",
            params.friction_angle,
            "rad",
            Domain::Open(0.0, FRAC_PI_2),
        )?;
        check(
            "shear_modulus_k",
            params.shear_modulus_k,
            "m",
            Domain::LeftOpen(0.0, 10.0),
        )?;
        params.theta_m.validate()?;
        check(
            "rebound_ratio",
            params.rebound_ratio,
            "",
            Domain::Closed(0.0, 1.0),
        )?;
        if let Some(damping_r) = params.damping_r {
            check(
                "damping_r",
                damping_r,
                "Pa s/m",
                Domain::Closed(0.0, MODULUS_MAX),
            )?;
        }
        if let Some(ky) = params.shear_modulus_ky {
            check("shear_modulus_ky", ky, "m", Domain::LeftOpen(0.0, 10.0))?;
        }
        if let Some(rho) = params.bulk_density {
            check("bulk_density", rho, "kg/m^3", Domain::LeftOpen(0.0, 1e5))?;
        }
        if let Some(SlipSinkage::Ding { n1 }) = params.slip_sinkage {
            check(
                "slip_sinkage.n1",
                n1,
                "",
                Domain::Closed(0.0, (5.0 - params.n).max(0.0)),
            )?;
        }
        let mut soil = Self {
            params,
            tan_phi: params.friction_angle.tan(),
            damping_r: 0.0,
        };
        soil.damping_r = params
            .damping_r
            .unwrap_or_else(|| soil.reference_damping_r());
        Ok(soil)
    }

    /// The validated parameters.
    pub fn params(&self) -> &WongReeceParams {
        &self.params
    }

    /// tan(phi), cached.
    pub fn tan_phi(&self) -> f64 {
        self.tan_phi
    }

    /// The sinkage exponent at `slip` \[-\]: n, or the slip-sinkage law's
    /// n(i).
    pub fn sinkage_exponent(&self, slip: f64) -> f64 {
        match self.params.slip_sinkage {
            None => self.params.n,
            Some(SlipSinkage::Ding { n1 }) => self.params.n + n1 * slip.abs().min(1.0),
        }
    }

    /// The lateral shear deformation modulus K_y \[m\]: the parameter, or
    /// `shear_modulus_k` when it is `None`.
    pub fn shear_modulus_ky(&self) -> f64 {
        self.params
            .shear_modulus_ky
            .unwrap_or(self.params.shear_modulus_k)
    }

    /// The rate resistance R in force \[Pa s/m\]: the parameter, or
    /// [`Self::reference_damping_r`] when it is `None`.
    pub fn damping_r(&self) -> f64 {
        self.damping_r
    }

    /// The bearing's tangent stiffness dF_n/dz \[N/m\] of `wheel` at
    /// `sinkage` \[m\] and `slip`, by a central difference over 10^-4 r
    /// either side (held to [0, r]): small against any sinkage the model
    /// resolves, large against the rounding of F_n.
    pub fn bearing_stiffness(&self, wheel: &Wheel, sinkage: f64, slip: f64) -> f64 {
        let radius = wheel.radius();
        let step = 1e-4 * radius;
        let (above, below) = ((sinkage + step).min(radius), (sinkage - step).max(0.0));
        let fz = |z: f64| self.resultants(wheel, z, slip).fz();
        (fz(above) - fz(below)) / (above - below)
    }

    /// The rate resistance that damps [`REFERENCE_WHEEL`] critically on this
    /// soil: R = 2 sqrt(m k) / (b l), with k = dF_n/dz at the wheel's static
    /// sinkage and l = r (sin theta_f - sin theta_r) the length of its
    /// patch, so that c = R b l is the critical damping 2 sqrt(m k) of the
    /// load bouncing on the soil's bearing stiffness \[Pa s/m\].
    ///
    /// A wheel of damping ratio zeta = R b l / (2 sqrt(m k)) set down at
    /// rest overshoots its static sinkage by about 60% at zeta = 0.1, 12%
    /// at 0.5, 3% at 0.7 and not at all from 1 (a rigid-plastic bearing
    /// F = k' z^1.5 integrated with its rate term until the wheel stops).
    /// The reference wheel's load on the Moon (1.62 m/s^2) gives about
    /// zeta = 0.8; heavier loads on the same patch give less.
    pub fn reference_damping_r(&self) -> f64 {
        let ReferenceWheel {
            radius,
            width,
            mass,
            gravity,
        } = REFERENCE_WHEEL;
        let wheel = Wheel::new(radius, width).expect("the reference wheel is valid");
        let load = mass * gravity;
        let fz = |z: f64| self.resultants(&wheel, z, 0.0).fz();
        let z = if fz(radius) > load {
            brent(|z| fz(z) - load, 0.0, radius, 1e-9 * radius)
        } else {
            radius
        };
        let stiffness = self.bearing_stiffness(&wheel, z, 0.0).max(0.0);
        let length = self.contact_angles(&wheel, z, 0.0).patch_length(radius);
        let damping_r = 2.0 * (mass * stiffness).sqrt() / (width * length);
        if damping_r.is_finite() {
            damping_r.min(MODULUS_MAX)
        } else {
            0.0
        }
    }
}

impl TryFrom<WongReeceParams> for WongReeceSoil {
    type Error = ParamError;
    fn try_from(params: WongReeceParams) -> Result<Self, ParamError> {
        Self::new(params)
    }
}

impl From<WongReeceSoil> for WongReeceParams {
    fn from(soil: WongReeceSoil) -> Self {
        soil.params
    }
}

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

/// The built-in soils.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Preset {
    /// The soil of Table 1 of Kovacs, Peiret, Holz, Teichmann, Kovecses,
    /// "Simulation techniques and models for wheel-soil interaction", with
    /// both models: Reece k1 = 5.7 kPa, k2 = 2293.2 kPa/m, n = 1,
    /// c = 1.15 kPa, phi = 0.5498 rad, K = 0.0115 m, theta_m = 0.2 + 0.1 i
    /// rad; CI = 400 kPa, h = 0.1625 m, k_z = 116.18 kN/m, d_z = 10 kN s/m.
    /// The paper treats the wheel as rigid and gives no tyre deflection, so
    /// deflection = 0 is assumed; theta_r = 0 (no rebound), the usual choice
    /// the paper leaves implicit. The paper gives no density: 1600 kg/m^3,
    /// the sand class's (see [`Preset::DrySand`]), is assumed, its c and
    /// phi being a sand's.
    Table1,
    /// Dry sand (Land Locomotion Lab): n = 1.1, kc = 0.99 kN/m^2.1,
    /// kphi = 1528.43 kN/m^3.1, c = 1.04 kPa, phi = 28 deg.
    /// Source: the terrain table of Wong, "Theory of Ground Vehicles", as
    /// reproduced in public simulation code (gz-terramechanics'
    /// soil_params.yaml, PyChrono scripts). K is not in the table: 10 mm is
    /// assumed, the value gz-terramechanics assumes for dry sand. Bulk
    /// density 1600 kg/m^3, the sand texture class's (Campbell and Norman
    /// 1998, ch. 9), for the sidewall bulldozing of a wheel slipping
    /// sideways.
    DrySand,
    /// Sandy loam, 15% moisture: n = 0.7, kc = 5.27 kN/m^1.7,
    /// kphi = 1515.04 kN/m^2.7, c = 1.72 kPa, phi = 29 deg. Source as for
    /// [`Preset::DrySand`]. K is not in the table: 10 mm is assumed, as for
    /// the dry sand. Bulk density 1500 kg/m^3, the sandy loam class's
    /// (Campbell and Norman 1998).
    SandyLoam,
    /// Clayey soil, 38% moisture: n = 0.5, kc = 13.19 kN/m^1.5,
    /// kphi = 692.15 kN/m^2.5, c = 4.14 kPa, phi = 13 deg. Source as for
    /// [`Preset::DrySand`]. K is not in the table: 6 mm is assumed, the value
    /// gz-terramechanics assumes for clay. Bulk density 1190 kg/m^3, the
    /// clay class's (Campbell and Norman 1998).
    ClayeySoil,
    /// Heavy clay, 25% moisture: n = 0.13, kc = 12.70 kN/m^1.13,
    /// kphi = 1555.95 kN/m^2.13, c = 68.95 kPa, phi = 34 deg. Source as for
    /// [`Preset::DrySand`]. K is not in the table: 6 mm is assumed, as for
    /// the clayey soil. Bulk density 1190 kg/m^3, the clay class's
    /// (Campbell and Norman 1998).
    HeavyClay,
    /// Snow (US): n = 1.6, kc = 4.37 kN/m^2.6, kphi = 196.72 kN/m^3.6,
    /// c = 1.03 kPa, phi = 19.7 deg. Source as for [`Preset::DrySand`].
    /// K is not in the table: 10 mm is assumed (no public value was found;
    /// the sand value is the neutral choice). Bulk density 450 kg/m^3
    /// (Richmond and Blaisdell 1981, CRREL: the upper end of shallow snow's
    /// initial densities).
    Snow,
    /// LETE sand: n = 0.79, kc = 102 kN/m^1.79, kphi = 5301 kN/m^2.79,
    /// c = 1.3 kPa, phi = 31.1 deg, K = 1.2 cm. Source as for
    /// [`Preset::DrySand`]. Bulk density 1600 kg/m^3, the sand class's
    /// (Campbell and Norman 1998).
    LeteSand,
    /// Lunar nominal regolith: n = 1, kc = 1.4 kN/m^2, kphi = 820 kN/m^3,
    /// c = 0.17 kPa, phi = 35 deg, K = 1.78 cm. Source as for
    /// [`Preset::DrySand`]. Bulk density 1500 kg/m^3 (Lunar Sourcebook,
    /// 1991, ch. 9), for the sidewall bulldozing of a wheel slipping sideways.
    LunarRegolith,
}

/// The bulk density of the lunar regolith preset \[kg/m^3\]: 1.50 g/cm^3,
/// the mean of the top 15 cm (Carrier, Olhoeft and Mendell, "Physical
/// properties of the lunar surface", Lunar Sourcebook, 1991, ch. 9).
const LUNAR_BULK_DENSITY: f64 = 1500.0;

/// Bulk densities \[kg/m^3\] of the USDA texture classes the textbook soils
/// belong to: sand 1.60, sandy loam 1.50 and clay 1.19 Mg/m^3, from the
/// texture-class table of Campbell and Norman, "An Introduction to
/// Environmental Biophysics" (1998, ch. 9), as tabulated in public
/// crop-model code. Wong's terrain table gives no density; the class is
/// the soil's name (dry sand, LETE sand: sand; sandy loam; clayey soil,
/// heavy clay: clay).
const SAND_BULK_DENSITY: f64 = 1600.0;
const SANDY_LOAM_BULK_DENSITY: f64 = 1500.0;
const CLAY_BULK_DENSITY: f64 = 1190.0;

/// The bulk density of the snow preset \[kg/m^3\]: 0.45 Mg/m^3, the upper
/// end of the initial densities of the shallow snow whose deformation
/// under vehicles Richmond and Blaisdell measured (CRREL, "A macroscopic
/// view of snow deformation under a vehicle", 1981); the US snow of Wong's
/// table comes without one.
const SNOW_BULK_DENSITY: f64 = 450.0;

/// theta_m law assumed for the textbook presets, whose source gives none:
/// Wong and Reece's ratio law with c0 = 0.4, c1 = 0.15, coefficients
/// commonly used for sandy soils in rover terramechanics (e.g. Ishigami et
/// al. 2007, J. Field Robotics, for Toyoura sand).
pub(crate) const TEXTBOOK_THETA_M: ThetaMLaw = ThetaMLaw::Ratio { c0: 0.4, c1: 0.15 };

impl Preset {
    /// Every preset, in the order of the table.
    pub const ALL: [Preset; 8] = [
        Preset::Table1,
        Preset::DrySand,
        Preset::SandyLoam,
        Preset::ClayeySoil,
        Preset::HeavyClay,
        Preset::Snow,
        Preset::LeteSand,
        Preset::LunarRegolith,
    ];

    /// The preset's command-line name, e.g. `table1`, `dry-sand`.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Table1 => "table1",
            Preset::DrySand => "dry-sand",
            Preset::SandyLoam => "sandy-loam",
            Preset::ClayeySoil => "clayey-soil",
            Preset::HeavyClay => "heavy-clay",
            Preset::Snow => "snow",
            Preset::LeteSand => "lete-sand",
            Preset::LunarRegolith => "lunar-regolith",
        }
    }

    /// The preset named `name` (see [`Preset::name`]).
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The preset's soil.
    ///
    /// ```
    /// use terramech::Preset;
    /// let soil = Preset::Table1.soil();
    /// assert!(soil.wong_reece.is_some() && soil.cone_index.is_some());
    /// assert!(Preset::DrySand.soil().cone_index.is_none());
    /// ```
    pub fn soil(self) -> Soil {
        // (n, kc [kN/m^(n+1)], kphi [kN/m^(n+2)], c [kPa], phi [deg], K [m])
        let textbook = |name: &str,
                        (n, kc, kphi, c, phi, k): (f64, f64, f64, f64, f64, f64),
                        bulk_density: Option<f64>| Soil {
            name: name.to_owned(),
            wong_reece: Some(
                WongReeceSoil::new(WongReeceParams {
                    pressure: PressureSinkage::Bekker {
                        bekker_kc: kc * 1e3,
                        bekker_kphi: kphi * 1e3,
                    },
                    n,
                    cohesion: c * 1e3,
                    friction_angle: phi.to_radians(),
                    shear_modulus_k: k,
                    theta_m: TEXTBOOK_THETA_M,
                    rebound_ratio: 0.0,
                    damping_r: None,
                    shear_modulus_ky: None,
                    bulk_density,
                    slip_sinkage: None,
                })
                .expect("preset parameters are valid"),
            ),
            cone_index: None,
        };
        match self {
            Preset::Table1 => Soil {
                name: "Table 1 (Kovacs et al.)".to_owned(),
                wong_reece: Some(
                    WongReeceSoil::new(WongReeceParams {
                        pressure: PressureSinkage::Reece {
                            reece_k1: 5.7e3,
                            reece_k2: 2293.2e3,
                        },
                        n: 1.0,
                        cohesion: 1.15e3,
                        friction_angle: 0.5498,
                        shear_modulus_k: 0.0115,
                        theta_m: ThetaMLaw::Absolute { c0: 0.2, c1: 0.1 },
                        rebound_ratio: 0.0,
                        damping_r: None,
                        shear_modulus_ky: None,
                        bulk_density: Some(SAND_BULK_DENSITY),
                        slip_sinkage: None,
                    })
                    .expect("preset parameters are valid"),
                ),
                cone_index: Some(
                    ConeIndexSoil::new(ConeIndexParams {
                        cone_index: 400e3,
                        section_height: 0.1625,
                        deflection: 0.0,
                        stiffness_kz: 116.18e3,
                        damping_dz: 10e3,
                    })
                    .expect("preset parameters are valid"),
                ),
            },
            Preset::DrySand => textbook(
                "dry sand (LLL)",
                (1.1, 0.99, 1528.43, 1.04, 28.0, 0.010),
                Some(SAND_BULK_DENSITY),
            ),
            Preset::SandyLoam => textbook(
                "sandy loam",
                (0.7, 5.27, 1515.04, 1.72, 29.0, 0.010),
                Some(SANDY_LOAM_BULK_DENSITY),
            ),
            Preset::ClayeySoil => textbook(
                "clayey soil",
                (0.5, 13.19, 692.15, 4.14, 13.0, 0.006),
                Some(CLAY_BULK_DENSITY),
            ),
            Preset::HeavyClay => textbook(
                "heavy clay",
                (0.13, 12.70, 1555.95, 68.95, 34.0, 0.006),
                Some(CLAY_BULK_DENSITY),
            ),
            Preset::Snow => textbook(
                "snow (US)",
                (1.6, 4.37, 196.72, 1.03, 19.7, 0.010),
                Some(SNOW_BULK_DENSITY),
            ),
            Preset::LeteSand => textbook(
                "LETE sand",
                (0.79, 102.0, 5301.0, 1.3, 31.1, 0.012),
                Some(SAND_BULK_DENSITY),
            ),
            Preset::LunarRegolith => textbook(
                "lunar nominal regolith",
                (1.0, 1.4, 820.0, 0.17, 35.0, 0.0178),
                Some(LUNAR_BULK_DENSITY),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1() -> WongReeceParams {
        *Preset::Table1.soil().wong_reece.unwrap().params()
    }

    #[test]
    fn every_preset_is_valid_and_named_uniquely() {
        for p in Preset::ALL {
            assert_eq!(Preset::from_name(p.name()), Some(p));
            assert!(p.soil().wong_reece.is_some());
        }
        assert_eq!(Preset::from_name("quicksand"), None);
    }

    /// The paper's wheel is carried from its first millimetre, F_n growing
    /// with sinkage, where the law as written carries nothing above
    /// r (1 - cos 0.2) = 5.6 mm; at the paper's load theta_m stays below
    /// the bound at every slip, so the law is as written there.
    #[test]
    fn the_absolute_law_carries_a_shallow_wheel() {
        let soil = Preset::Table1.soil().wong_reece.unwrap();
        let wheel = Wheel::paper();
        let mut last = 0.0;
        for m in 1..=60 {
            let z = 1e-4 * f64::from(m);
            let fz = soil.resultants(&wheel, z, 0.0).fz();
            assert!(fz > last, "z {z}: {fz} after {last}");
            last = fz;
        }
        // Within a factor 4 of the z^1.5 growth a Bekker soil's bearing
        // follows, scaled from the 1138 N at the static 31.3 mm.
        let scaled = 1137.96 * (1.0f64 / 31.3).powf(1.5);
        let fz = soil.resultants(&wheel, 1e-3, 0.0).fz();
        assert!(fz > 0.25 * scaled && fz < 4.0 * scaled, "{fz} vs {scaled}");
        for slip in [0.0, 0.5, 1.0] {
            let model = crate::Model::WongReece(soil);
            let z = model.sinkage_for_load(&wheel, 1137.96, slip).unwrap();
            let theta_f = wheel.entry_angle(z);
            assert!(
                0.2 + 0.1 * slip < ABSOLUTE_THETA_M_MAX_RATIO * theta_f,
                "{slip}"
            );
        }
    }

    /// Ding's law: the sinkage under a load grows with slip, and at each
    /// slip the soil is the fixed-exponent soil of n + n1 |i|.
    #[test]
    fn slip_sinkage_digs_a_slipping_wheel_in() {
        let base = *Preset::LeteSand.soil().wong_reece.unwrap().params();
        let ding = WongReeceSoil::new(WongReeceParams {
            slip_sinkage: Some(SlipSinkage::Ding { n1: 0.4 }),
            ..base
        })
        .unwrap();
        let wheel = Wheel::paper();
        for slip in [-0.5, 0.0, 0.3, 0.8] {
            let fixed = WongReeceSoil::new(WongReeceParams {
                n: base.n + 0.4 * f64::abs(slip),
                ..base
            })
            .unwrap();
            assert_eq!(
                ding.resultants(&wheel, 0.03, slip),
                fixed.resultants(&wheel, 0.03, slip)
            );
        }
        let sinkage = |soil: WongReeceSoil, slip| {
            crate::Model::WongReece(soil)
                .sinkage_for_load(&wheel, 1500.0, slip)
                .unwrap()
        };
        let plain = WongReeceSoil::new(base).unwrap();
        let grown = sinkage(ding, 0.6) / sinkage(ding, 0.0);
        let plain_grown = sinkage(plain, 0.6) / sinkage(plain, 0.0);
        assert!(grown > 1.3 * plain_grown, "{grown} vs {plain_grown}");
    }

    #[test]
    fn bekker_and_reece_agree_for_n_one() {
        let bekker = PressureSinkage::Bekker {
            bekker_kc: 5.7e3,
            bekker_kphi: 2293.2e3,
        };
        let reece = PressureSinkage::Reece {
            reece_k1: 5.7e3,
            reece_k2: 2293.2e3,
        };
        let (kb, kr) = (bekker.modulus(0.25, 1.0), reece.modulus(0.25, 1.0));
        assert!((kb - kr).abs() < 1e-9 * kb);
        assert!((kb - (5.7e3 / 0.25 + 2293.2e3)).abs() < 1e-6);
    }

    #[test]
    fn invalid_parameters_name_their_field() {
        let cases: [(WongReeceParams, &str); 9] = [
            (WongReeceParams { n: 0.0, ..table1() }, "n"),
            (
                WongReeceParams {
                    n: f64::NAN,
                    ..table1()
                },
                "n",
            ),
            (
                WongReeceParams {
                    cohesion: -1.0,
                    ..table1()
                },
                "cohesion",
            ),
            (
                WongReeceParams {
                    friction_angle: 0.0,
                    ..table1()
                },
                "friction_angle",
            ),
            (
                WongReeceParams {
                    friction_angle: FRAC_PI_2,
                    ..table1()
                },
                "friction_angle",
            ),
            (
                WongReeceParams {
                    shear_modulus_k: f64::INFINITY,
                    ..table1()
                },
                "shear_modulus_k",
            ),
            (
                WongReeceParams {
                    rebound_ratio: 1.5,
                    ..table1()
                },
                "rebound_ratio",
            ),
            (
                WongReeceParams {
                    damping_r: Some(-1.0),
                    ..table1()
                },
                "damping_r",
            ),
            (
                WongReeceParams {
                    pressure: PressureSinkage::Reece {
                        reece_k1: -5.0,
                        reece_k2: 1.0,
                    },
                    ..table1()
                },
                "reece_k1",
            ),
        ];
        for (params, field) in cases {
            assert_eq!(WongReeceSoil::new(params).unwrap_err().field, field);
        }
        let zero = WongReeceParams {
            pressure: PressureSinkage::Bekker {
                bekker_kc: 0.0,
                bekker_kphi: 0.0,
            },
            ..table1()
        };
        assert_eq!(WongReeceSoil::new(zero).unwrap_err().field, "bekker_kphi");
    }

    #[test]
    fn invalid_cone_index_parameters_name_their_field() {
        let ok = *Preset::Table1.soil().cone_index.unwrap().params();
        let cases = [
            (
                ConeIndexParams {
                    cone_index: 0.0,
                    ..ok
                },
                "cone_index",
            ),
            (
                ConeIndexParams {
                    deflection: 0.2,
                    ..ok
                },
                "deflection",
            ),
            (
                ConeIndexParams {
                    deflection: -0.01,
                    ..ok
                },
                "deflection",
            ),
            (
                ConeIndexParams {
                    stiffness_kz: f64::NAN,
                    ..ok
                },
                "stiffness_kz",
            ),
            (
                ConeIndexParams {
                    damping_dz: -1.0,
                    ..ok
                },
                "damping_dz",
            ),
            (
                ConeIndexParams {
                    section_height: -0.1,
                    ..ok
                },
                "section_height",
            ),
        ];
        for (params, field) in cases {
            assert_eq!(ConeIndexSoil::new(params).unwrap_err().field, field);
        }
    }

    #[test]
    fn theta_m_laws_and_clamping() {
        let abs = ThetaMLaw::Absolute { c0: 0.2, c1: 0.1 };
        assert!((abs.theta_m(0.5, 1.0, 0.0) - 0.25).abs() < 1e-15);
        assert_eq!(abs.theta_m(0.5, 0.1, 0.0), ABSOLUTE_THETA_M_MAX_RATIO * 0.1);
        let ratio = ThetaMLaw::Ratio { c0: 0.4, c1: 0.15 };
        assert!((ratio.theta_m(1.0, 0.5, 0.0) - 0.275).abs() < 1e-15);
        assert_eq!(ratio.theta_m(-1.0, 0.5, 0.2), 0.2);
    }

    /// The default rate resistance damps the reference wheel critically:
    /// its static sinkage by bisection, the bearing stiffness by a
    /// five-point stencil and the patch length from the rim geometry, all
    /// here.
    #[test]
    fn the_reference_damping_is_critical_for_the_reference_wheel() {
        let ReferenceWheel {
            radius,
            width,
            mass,
            gravity,
        } = REFERENCE_WHEEL;
        let wheel = Wheel::new(radius, width).unwrap();
        for preset in [
            Preset::Table1,
            Preset::DrySand,
            Preset::LeteSand,
            Preset::HeavyClay,
        ] {
            let soil = preset.soil().wong_reece.unwrap();
            let fz = |z: f64| soil.resultants(&wheel, z, 0.0).fz();
            let (mut lo, mut hi) = (0.0, radius);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if fz(mid) < mass * gravity {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let z = 0.5 * (lo + hi);
            let d = 1e-3 * z;
            let k = (fz(z - 2.0 * d) - 8.0 * fz(z - d) + 8.0 * fz(z + d) - fz(z + 2.0 * d))
                / (12.0 * d);
            // theta_r = 0 for these presets: the patch runs from the lowest
            // point to the entry, r sin(acos(1 - z / r)).
            let length = radius * (1.0 - (1.0 - z / radius).powi(2)).sqrt();
            let critical = 2.0 * (mass * k).sqrt();
            let damping = soil.damping_r() * width * length;
            assert!(
                (damping - critical).abs() < 1e-3 * critical,
                "{}: c {damping} N s/m, critical {critical} N s/m",
                preset.name()
            );
        }
    }

    /// The overshoots the damping's doc quotes: a rigid-plastic bearing
    /// F = k' z^1.5 with a rate term c u, the load released at rest,
    /// integrated until the wheel stops.
    #[test]
    fn the_quoted_set_down_overshoots_follow_from_the_damping_ratio() {
        let overshoot = |zeta: f64| {
            let (m, w, exponent) = (1.0f64, 1.0f64, 1.5f64);
            let k = w * exponent; // dF/dz at the static sinkage z = 1
            let c = zeta * 2.0 * (m * k).sqrt();
            let (mut z, mut u, h) = (0.0f64, 0.0f64, 1e-4);
            for _ in 0..10_000_000 {
                let a = (w - z.powf(exponent) - c * u) / m;
                u += a * h;
                if u <= 0.0 {
                    break;
                }
                z += u * h;
                if z > 1.0 && a.abs() < 1e-9 {
                    break;
                }
            }
            z - 1.0
        };
        for (zeta, quoted) in [(0.1, 0.6), (0.5, 0.12), (0.7, 0.03)] {
            let got = overshoot(zeta);
            assert!(
                (got - quoted).abs() < 0.02,
                "zeta {zeta}: {got} vs {quoted}"
            );
        }
        assert!(overshoot(1.0) < 0.005);
    }
}
