//! The Wong-Reece soil: its laws, parameters and validation.

use std::f64::consts::FRAC_PI_2;

use super::MODULUS_MAX;
use crate::error::{Domain, ParamError, check};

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
    /// Unloading-reloading modulus K_u \[Pa/m\], in (0, 1e12]: soil loaded
    /// to a pressure sigma_max and unloaded springs back along
    /// sigma = K_u (z - z_p), z_p = z_max - sigma_max / K_u its plastic
    /// sinkage, and reloads along the same line until it meets the virgin
    /// pressure-sinkage curve again. It is the elastic stiffness K of the
    /// Soil Contact Model (Krenn and Hirzinger 2009; Chrono's `SCMTerrain`,
    /// "elastic stiffness (Pa/m), before plastic yield, must be > Kphi"),
    /// one constant per soil: Wong's measured unloading slope grows with
    /// the sinkage it starts from (k_u = k_0 + A_u z_u, Wong, "Theory of
    /// Ground Vehicles", 4th ed., sec. 2.4.3), which a deformation record
    /// would have to store per point as a second value. Only a soil that
    /// remembers its deformation (a record in the Rapier plugin, or a
    /// `rut_depth` in a [`crate::ContactState`]) uses it. `None` (the
    /// default, and a soil file without the key) takes
    /// [`WongReeceSoil::reference_unloading_modulus`].
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub unloading_modulus: Option<f64>,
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
    unloading_modulus: f64,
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
    ///     unloading_modulus: None,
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
        if let Some(k_u) = params.unloading_modulus {
            check(
                "unloading_modulus",
                k_u,
                "Pa/m",
                Domain::LeftOpen(0.0, MODULUS_MAX),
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
            unloading_modulus: 0.0,
        };
        soil.damping_r = params
            .damping_r
            .unwrap_or_else(|| soil.reference_damping_r());
        soil.unloading_modulus = params
            .unloading_modulus
            .unwrap_or_else(|| soil.reference_unloading_modulus());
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

    /// The unloading-reloading modulus K_u in force \[Pa/m\]: the
    /// parameter, or [`Self::reference_unloading_modulus`] when it is
    /// `None`.
    pub fn unloading_modulus(&self) -> f64 {
        self.unloading_modulus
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
