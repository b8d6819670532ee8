//! The Wong-Reece model: Bekker/Reece normal stress, Janosi-Hanamoto shear
//! stress, and their resultants over the contact arc (the paper's eqs. 1-6).
//!
//! The paper's eq. (2) drops the "1 -" of Janosi-Hanamoto; the law used here
//! is tau = sign(j) (c + sigma tan phi) (1 - exp(-|j| / K)), odd in the shear
//! displacement j so that a braking wheel's soil shears backwards.
//!
//! The vertical resultant F_z grows with sinkage for a driven wheel without
//! rebound. Behind the axle (theta < 0, rebound) and when braking the shear
//! pulls the wheel down (tau sin(theta) < 0), so a strongly cohesive soil
//! can give a falling or even negative F_z there; an engine must bound the
//! normal force below by zero.

use crate::quadrature::{NODES, WEIGHTS};
use crate::reaction::GroundReaction;
use crate::roots::brent;
use crate::soil::WongReeceSoil;
use crate::wheel::Wheel;

/// The contact arc's angles \[rad\], from the downward vertical, positive
/// towards the direction of travel: theta_r <= theta_m <= theta_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactAngles {
    /// Entry angle theta_f \[rad\], in [0, pi/2].
    pub theta_f: f64,
    /// Angle of maximum normal stress theta_m \[rad\].
    pub theta_m: f64,
    /// Exit angle theta_r \[rad\], in [-theta_f, 0].
    pub theta_r: f64,
}

/// The resultants of eqs. (3)-(5), split by the stress they come from.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WongReeceResultants {
    /// F_sigma_x = r b int sigma sin(theta) \[N\].
    pub f_sigma_x: f64,
    /// F_sigma_z = r b int sigma cos(theta) \[N\].
    pub f_sigma_z: f64,
    /// F_tau_x = r b int tau cos(theta) \[N\].
    pub f_tau_x: f64,
    /// F_tau_z = r b int tau sin(theta) \[N\].
    pub f_tau_z: f64,
    /// T_tau = r^2 b int tau \[N m\], the torque resisting the spin.
    pub t_tau: f64,
}

impl WongReeceResultants {
    /// Longitudinal resultant F_x = F_tau_x - F_sigma_x \[N\] (eq. 3): the
    /// drawbar pull.
    pub fn fx(&self) -> f64 {
        self.f_tau_x - self.f_sigma_x
    }

    /// Vertical resultant F_z = F_tau_z + F_sigma_z \[N\] (eq. 4).
    pub fn fz(&self) -> f64 {
        self.f_tau_z + self.f_sigma_z
    }

    /// The equivalent system of eq. (6) for a wheel of `radius` \[m\]:
    /// F_n = F_z, F_t = F_tau_x, F_c = F_sigma_x, T_rr = T_tau - F_t r.
    pub fn equivalent(&self, radius: f64) -> GroundReaction {
        GroundReaction {
            normal: self.fz(),
            traction: self.f_tau_x,
            compaction: self.f_sigma_x,
            residual_torque: self.t_tau - self.f_tau_x * radius,
        }
    }
}

/// Normal and shear stress at one point of the rim \[Pa\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stress {
    /// Normal stress sigma \[Pa\], >= 0.
    pub sigma: f64,
    /// Shear stress tau \[Pa\].
    pub tau: f64,
}

impl WongReeceSoil {
    /// The contact angles at `sinkage` \[m\] (clamped to [0, r]) and `slip`
    /// \[-\] (clamped to [-1, 1]).
    pub fn contact_angles(&self, wheel: &Wheel, sinkage: f64, slip: f64) -> ContactAngles {
        let theta_f = wheel.entry_angle(sinkage);
        let z = wheel.sinkage_at_entry_angle(theta_f);
        let rebound = self.params().rebound_ratio * z / wheel.radius();
        let theta_r = -(1.0 - rebound).clamp(-1.0, 1.0).acos();
        let theta_m = self
            .params()
            .theta_m
            .theta_m(slip.clamp(-1.0, 1.0), theta_f, theta_r);
        ContactAngles {
            theta_f,
            theta_m,
            theta_r,
        }
    }

    /// Normal stress sigma(theta) \[Pa\] (eq. 1): in front of theta_m the
    /// sinkage of the rim point, behind it Wong and Reece's mapping of
    /// [theta_r, theta_m] onto [theta_f, theta_m]. Zero outside the arc.
    pub fn normal_stress(&self, wheel: &Wheel, angles: &ContactAngles, theta: f64) -> f64 {
        let ContactAngles {
            theta_f, theta_r, ..
        } = *angles;
        if !(theta_r..=theta_f).contains(&theta) {
            return 0.0;
        }
        let equivalent = rear_mapping(angles, theta);
        self.pressure(
            self.modulus(wheel),
            wheel.radius() * (equivalent.cos() - theta_f.cos()),
        )
    }

    /// Shear displacement j(theta) \[m\] of the soil under a wheel at `slip`:
    /// j = r [(theta_f - theta) - (1 - i)(sin theta_f - sin theta)].
    pub fn shear_displacement(wheel: &Wheel, angles: &ContactAngles, slip: f64, theta: f64) -> f64 {
        wheel.radius()
            * ((angles.theta_f - theta)
                - (1.0 - slip.clamp(-1.0, 1.0)) * (angles.theta_f.sin() - theta.sin()))
    }

    /// Janosi-Hanamoto shear stress \[Pa\] at normal stress `sigma` \[Pa\] and
    /// shear displacement `j` \[m\].
    pub fn shear_stress(&self, sigma: f64, j: f64) -> f64 {
        let p = self.params();
        let strength = p.cohesion + sigma * self.tan_phi();
        (strength * -(-j.abs() / p.shear_modulus_k).exp_m1()).copysign(j)
    }

    /// Both stresses at rim angle `theta` \[rad\] for a wheel at `sinkage`
    /// \[m\] and `slip` \[-\].
    pub fn stresses(&self, wheel: &Wheel, sinkage: f64, slip: f64, theta: f64) -> Stress {
        let angles = self.contact_angles(wheel, sinkage, slip);
        let sigma = self.normal_stress(wheel, &angles, theta);
        let in_arc = (angles.theta_r..=angles.theta_f).contains(&theta);
        let tau = if in_arc {
            self.shear_stress(sigma, Self::shear_displacement(wheel, &angles, slip, theta))
        } else {
            0.0
        };
        Stress { sigma, tau }
    }

    /// The resultants of eqs. (3)-(5) for a wheel at `sinkage` \[m\]
    /// (clamped to [0, r]) and `slip` \[-\] (clamped to [-1, 1]).
    ///
    /// The arc is cut where the integrands are not smooth: at theta_m (the
    /// kink of the normal stress) and, when braking, where the shear
    /// displacement changes sign (tau turns over within a few K of shear
    /// there). Each piece is integrated by a 10-point Gauss-Legendre rule
    /// after the substitution theta = a + (b - a)(3 t^2 - 2 t^3), which
    /// clusters nodes at both ends: it smooths the zeta^n singularity where
    /// the normal stress vanishes and resolves the shear's boundary layer
    /// where j vanishes.
    ///
    /// ```
    /// use terramech::{Preset, Wheel};
    /// let soil = Preset::Table1.soil().wong_reece.unwrap();
    /// let r = soil.resultants(&Wheel::paper(), 0.02, 0.2);
    /// assert!(r.fz() > 0.0 && r.fx() > 0.0 && r.t_tau > 0.0);
    /// ```
    pub fn resultants(&self, wheel: &Wheel, sinkage: f64, slip: f64) -> WongReeceResultants {
        let angles = self.contact_angles(wheel, sinkage, slip);
        if angles.theta_f <= 0.0 {
            return WongReeceResultants::default();
        }
        let slip = slip.clamp(-1.0, 1.0);
        let mut cuts = [angles.theta_m; 5];
        let mut count = 1;
        for root in shear_reversals(&angles, slip).into_iter().flatten() {
            cuts[count] = root;
            count += 1;
        }
        let cuts = &mut cuts[..count];
        cuts.sort_unstable_by(f64::total_cmp);
        let (r, b) = (wheel.radius(), wheel.width());
        let (sin_f, cos_f) = angles.theta_f.sin_cos();
        let modulus = self.modulus(wheel);
        let mut acc = WongReeceResultants::default();
        let mut lo = angles.theta_r;
        for hi in cuts.iter().copied().chain([angles.theta_f]) {
            let len = hi - lo;
            for (t, w) in NODES.into_iter().zip(WEIGHTS) {
                let theta = lo + len * t * t * (3.0 - 2.0 * t);
                let weight = w * len * 6.0 * t * (1.0 - t);
                let (sin, cos) = theta.sin_cos();
                let equivalent = rear_mapping(&angles, theta);
                let sigma = self.pressure(modulus, r * (equivalent.cos() - cos_f));
                let j = r * ((angles.theta_f - theta) - (1.0 - slip) * (sin_f - sin));
                let tau = self.shear_stress(sigma, j);
                acc.f_sigma_x += weight * sigma * sin;
                acc.f_sigma_z += weight * sigma * cos;
                acc.f_tau_x += weight * tau * cos;
                acc.f_tau_z += weight * tau * sin;
                acc.t_tau += weight * tau;
            }
            lo = hi;
        }
        WongReeceResultants {
            f_sigma_x: r * b * acc.f_sigma_x,
            f_sigma_z: r * b * acc.f_sigma_z,
            f_tau_x: r * b * acc.f_tau_x,
            f_tau_z: r * b * acc.f_tau_z,
            t_tau: r * r * b * acc.t_tau,
        }
    }

    /// The equivalent ground reaction (eq. 6) at `sinkage` \[m\] and `slip`.
    pub fn reaction(&self, wheel: &Wheel, sinkage: f64, slip: f64) -> GroundReaction {
        self.resultants(wheel, sinkage, slip)
            .equivalent(wheel.radius())
    }

    /// k(b) of sigma = k(b) zeta^n for this wheel's width.
    fn modulus(&self, wheel: &Wheel) -> f64 {
        let p = self.params();
        p.pressure.modulus(wheel.width(), p.n)
    }

    /// sigma = k(b) zeta^n for a rim point sunk by `zeta` \[m\].
    fn pressure(&self, modulus: f64, zeta: f64) -> f64 {
        modulus * zeta.max(0.0).powf(self.params().n)
    }
}

/// The angle whose rim sinkage gives the normal stress at `theta`: theta
/// itself in front of theta_m; behind it, Wong and Reece's linear mapping of
/// [theta_r, theta_m] onto [theta_f, theta_m].
fn rear_mapping(angles: &ContactAngles, theta: f64) -> f64 {
    let ContactAngles {
        theta_f,
        theta_m,
        theta_r,
    } = *angles;
    if theta >= theta_m {
        theta
    } else {
        theta_f - (theta - theta_r) / (theta_m - theta_r) * (theta_f - theta_m)
    }
}

/// The angles inside (theta_r, theta_f) where the shear displacement
/// j = r g changes sign, g = (theta_f - theta) - (1 - i)(sin theta_f - sin theta).
///
/// g(theta_f) = 0, and g' = (1 - i) cos(theta) - 1 vanishes only at
/// +-acos(1 / (1 - i)), so g is monotone between those angles and has at
/// most one root in each such piece: a sign change at a piece's ends
/// brackets it. For i >= 0, g >= 0 on the arc (|d sin| <= |d theta|), so
/// only braking reverses the shear.
fn shear_reversals(angles: &ContactAngles, slip: f64) -> [Option<f64>; 3] {
    let mut roots = [None; 3];
    if slip >= 0.0 {
        return roots;
    }
    let ContactAngles {
        theta_f, theta_r, ..
    } = *angles;
    let (one_minus_i, sin_f) = (1.0 - slip, theta_f.sin());
    let g = |theta: f64| (theta_f - theta) - one_minus_i * (sin_f - theta.sin());
    let critical = (1.0 / one_minus_i).acos();
    let mut ends = [theta_r, -critical, critical, theta_f];
    for e in &mut ends {
        *e = e.clamp(theta_r, theta_f);
    }
    for (k, pair) in ends.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        // g(theta_f) = 0 is the arc's end, not a reversal.
        let (ga, gb) = (g(a), if b >= theta_f { 0.0 } else { g(b) });
        if b > a && ga * gb < 0.0 {
            roots[k] = Some(brent(g, a, b, 1e-13));
        }
    }
    roots
}
