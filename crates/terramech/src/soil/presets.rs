//! The built-in soils, with the sources of their values.

use super::*;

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
                    unloading_modulus: None,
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
                        unloading_modulus: None,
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
