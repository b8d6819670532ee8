//! The rate resistance of a Wong-Reece soil: its default, set from a
//! reference wheel's critical damping, and the bearing stiffness it uses.

use super::{MODULUS_MAX, WongReeceSoil};
use crate::roots::brent;
use crate::wheel::Wheel;

/// The wheel the default rate resistance is set for: r = 0.35 m,
/// b = 0.25 m, carrying 320 kg under 9.81 m/s^2 (a quarter of a 1280 kg
/// car). Only the defaults of
/// [`WongReeceParams::damping_r`](super::WongReeceParams::damping_r) and
/// [`WongReeceParams::unloading_modulus`](super::WongReeceParams::unloading_modulus)
/// use it.
pub const REFERENCE_WHEEL: ReferenceWheel = ReferenceWheel {
    radius: 0.35,
    width: 0.25,
    mass: 320.0,
    gravity: 9.81,
};

/// The elastic rebound of [`REFERENCE_WHEEL`] from its static sinkage, as
/// a fraction of it, that sets the default unloading modulus
/// ([`WongReeceSoil::reference_unloading_modulus`]).
pub const REFERENCE_REBOUND: f64 = 0.02;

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

impl WongReeceSoil {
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
        let (wheel, z) = self.reference_static_sinkage();
        let ReferenceWheel { width, mass, .. } = REFERENCE_WHEEL;
        let stiffness = self.bearing_stiffness(&wheel, z, 0.0).max(0.0);
        let length = self
            .contact_angles(&wheel, z, 0.0)
            .patch_length(wheel.radius());
        let damping_r = 2.0 * (mass * stiffness).sqrt() / (width * length);
        if damping_r.is_finite() {
            damping_r.min(MODULUS_MAX)
        } else {
            0.0
        }
    }

    /// The unloading-reloading modulus whose elastic rebound from
    /// [`REFERENCE_WHEEL`]'s static sinkage z is [`REFERENCE_REBOUND`] of
    /// it: K_u = sigma(z) / (0.02 z), sigma(z) the virgin pressure there
    /// \[Pa/m\].
    ///
    /// Chrono's SCM examples give stiffer soils: K = 4e8 Pa/m on the Land
    /// Locomotion Lab's dry sand (`Soil_Params` of its Python vehicle
    /// demos) rebounds 0.14 mm from 56.8 kPa at 5 cm, 0.3% of the sinkage,
    /// which leaves a rut indistinguishable from the sinkage. 2% is a
    /// choice of this crate, stiff against the virgin curve (about 50
    /// times its secant there) and a rebound a multi-pass test resolves;
    /// set [`WongReeceParams::unloading_modulus`](super::WongReeceParams::unloading_modulus)
    /// from measurements where they exist.
    pub fn reference_unloading_modulus(&self) -> f64 {
        let (wheel, z) = self.reference_static_sinkage();
        let n = self.sinkage_exponent(0.0);
        let sigma = self.params().pressure.modulus(wheel.width(), n) * z.powf(n);
        let modulus = sigma / (REFERENCE_REBOUND * z);
        if modulus.is_finite() && modulus > 0.0 {
            modulus.min(MODULUS_MAX)
        } else {
            MODULUS_MAX
        }
    }

    /// [`REFERENCE_WHEEL`] and the sinkage that carries its load at rest
    /// \[m\] (its radius when the soil cannot).
    fn reference_static_sinkage(&self) -> (Wheel, f64) {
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
        (wheel, z)
    }
}
