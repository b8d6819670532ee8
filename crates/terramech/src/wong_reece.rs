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

use wide::{CmpGe, CmpGt, f64x2};

use crate::quadrature::{NODES, NODES_14, WEIGHTS, WEIGHTS_14};
use crate::reaction::GroundReaction;
use crate::roots::brent;
use crate::soil::WongReeceSoil;
use crate::trig::sin_cos_arc;
use crate::wheel::Wheel;

/// The contact arc's angles \[rad\], from the downward vertical, positive
/// towards the direction of travel: theta_r <= theta_m <= theta_f.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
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
    /// The soil's shear strength over the contact patch,
    /// r b int (c + sigma tan phi) \[N\]: the Mohr-Coulomb limit of any shear
    /// resultant, and the lateral force of a fully sheared patch (Ishigami
    /// et al. 2007, J. Field Robotics 24(3), eq. for F_y with j_y large).
    pub shear_strength: f64,
    /// The contact arc integrated over.
    pub angles: ContactAngles,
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
        if !(angles.theta_r..=angles.theta_f).contains(&theta) {
            return 0.0;
        }
        let equivalent = rear_mapping(angles, f64x2::splat(theta));
        Integrand::new(self, wheel, angles, 0.0)
            .sigma(sin_cos_arc(equivalent).1)
            .to_array()[0]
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
        self.shear_stress_x2(f64x2::splat(sigma), f64x2::splat(j))
            .to_array()[0]
    }

    /// [`WongReeceSoil::shear_stress`] at two points.
    fn shear_stress_x2(&self, sigma: f64x2, j: f64x2) -> f64x2 {
        let p = self.params();
        let strength = sigma.mul_add(f64x2::splat(self.tan_phi()), f64x2::splat(p.cohesion));
        // 1 - exp(-x) rather than -exp_m1(-x): the absolute error stays at
        // rounding, all the resultants need.
        let sheared = f64x2::ONE - (-j.abs() / f64x2::splat(p.shear_modulus_k)).exp();
        (strength * sheared).copysign(j)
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
    /// there). Without a reversal, the two pieces share their normal
    /// stresses and take a 14-point Gauss-Legendre rule after the
    /// substitution theta = theta_m +- (piece length) t^2 (6 - 8 t + 3 t^2),
    /// which clusters nodes at theta_m and, more strongly, at the arc's ends:
    /// it smooths the zeta^n singularity where the normal stress vanishes
    /// and resolves the shear's boundary layer where j vanishes. With
    /// reversals, each piece takes a 16-point rule after
    /// theta = a + (b - a)(3 t^2 - 2 t^3), clustering at both of its ends.
    /// Both keep within 1e-4 of an adaptive reference over the valid range
    /// (`tests/wong_reece_accuracy.rs`).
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
            return WongReeceResultants {
                angles,
                ..WongReeceResultants::default()
            };
        }
        let slip = slip.clamp(-1.0, 1.0);
        let integrand = Integrand::new(self, wheel, &angles, slip);
        let mut acc = Sums::default();
        let mut cuts = [angles.theta_m; 5];
        let mut count = 1;
        for root in shear_reversals(&angles, slip).into_iter().flatten() {
            cuts[count] = root;
            count += 1;
        }
        if count == 1 {
            integrand.add_mirrored_pieces(&mut acc);
        } else {
            let cuts = &mut cuts[..count];
            cuts.sort_unstable_by(f64::total_cmp);
            let mut lo = angles.theta_r;
            for hi in cuts.iter().copied().chain([angles.theta_f]) {
                integrand.add_piece(&mut acc, lo, hi);
                lo = hi;
            }
        }
        let [
            f_sigma_x,
            f_sigma_z,
            f_tau_x,
            f_tau_z,
            t_tau,
            shear_strength,
        ] = acc.0.map(|v| v.reduce_add());
        let (r, b) = (wheel.radius(), wheel.width());
        WongReeceResultants {
            f_sigma_x: r * b * f_sigma_x,
            f_sigma_z: r * b * f_sigma_z,
            f_tau_x: r * b * f_tau_x,
            f_tau_z: r * b * f_tau_z,
            t_tau: r * r * b * t_tau,
            shear_strength: r * b * shear_strength,
            angles,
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

    /// sigma = k(b) zeta^n \[Pa\] at two rim points sunk by `zeta` \[m\].
    fn pressure_x2(&self, modulus: f64, zeta: f64x2) -> f64x2 {
        let zeta = zeta.max(f64x2::ZERO);
        let n = self.params().n;
        // n = 1 (a linear soil, as in the paper's Table 1) is common and
        // exact without a power; otherwise exp(n ln zeta), zero where zeta
        // is (ln gives -inf or NaN there, which the blend drops).
        let power = if n == 1.0 {
            zeta
        } else {
            zeta.cmp_gt(f64x2::ZERO)
                .blend((f64x2::splat(n) * zeta.ln()).exp(), f64x2::ZERO)
        };
        f64x2::splat(modulus) * power
    }
}

/// The angles whose rim sinkage gives the normal stress at `theta`: theta
/// itself in front of theta_m; behind it, Wong and Reece's linear mapping of
/// [theta_r, theta_m] onto [theta_f, theta_m].
fn rear_mapping(angles: &ContactAngles, theta: f64x2) -> f64x2 {
    let ContactAngles {
        theta_f,
        theta_m,
        theta_r,
    } = *angles;
    // Where theta_m = theta_r the division gives inf or NaN, in lanes the
    // blend does not take.
    let behind = f64x2::splat(theta_f)
        - (theta - f64x2::splat(theta_r)) / f64x2::splat(theta_m - theta_r)
            * f64x2::splat(theta_f - theta_m);
    theta.cmp_ge(f64x2::splat(theta_m)).blend(theta, behind)
}

/// Running sums of the integrals per unit r b (r^2 b for T_tau), two
/// lanes each: F_sigma_x, F_sigma_z, F_tau_x, F_tau_z, T_tau, strength.
#[derive(Default)]
struct Sums([f64x2; 6]);

/// The integrands of eqs. (3)-(5) for one wheel state, evaluated at two
/// nodes at a time.
struct Integrand<'a> {
    soil: &'a WongReeceSoil,
    angles: ContactAngles,
    radius: f64,
    sin_f: f64,
    cos_f: f64,
    /// 1 - i.
    rolling: f64,
    modulus: f64,
}

impl<'a> Integrand<'a> {
    fn new(soil: &'a WongReeceSoil, wheel: &Wheel, angles: &ContactAngles, slip: f64) -> Self {
        // The same sine and cosine as at the nodes: at theta_f the rim
        // sinkage must be exactly zero, or a small n turns rounding into
        // stress.
        let (sin_f, cos_f) = sin_cos_arc(f64x2::splat(angles.theta_f));
        Self {
            soil,
            angles: *angles,
            radius: wheel.radius(),
            sin_f: sin_f.to_array()[0],
            cos_f: cos_f.to_array()[0],
            rolling: 1.0 - slip,
            modulus: soil.modulus(wheel),
        }
    }

    /// sigma at angles whose rim sinkage is that of `equivalent_cos`.
    fn sigma(&self, equivalent_cos: f64x2) -> f64x2 {
        let zeta = f64x2::splat(self.radius) * (equivalent_cos - f64x2::splat(self.cos_f));
        self.soil.pressure_x2(self.modulus, zeta)
    }

    /// Adds `weight` times the integrands at `theta` (with its sine and
    /// cosine), where the normal stress is `sigma`.
    fn add(
        &self,
        acc: &mut Sums,
        theta: f64x2,
        (sin, cos): (f64x2, f64x2),
        sigma: f64x2,
        weight: f64x2,
    ) {
        let splat = f64x2::splat;
        let j = splat(self.radius)
            * ((splat(self.angles.theta_f) - theta)
                - splat(self.rolling) * (splat(self.sin_f) - sin));
        let tau = self.soil.shear_stress_x2(sigma, j);
        let strength = sigma.mul_add(
            splat(self.soil.tan_phi()),
            splat(self.soil.params().cohesion),
        );
        let [sx, sz, tx, tz, tt, st] = &mut acc.0;
        let (ws, wt) = (weight * sigma, weight * tau);
        *sx += ws * sin;
        *sz += ws * cos;
        *tx += wt * cos;
        *tz += wt * sin;
        *tt += wt;
        *st += weight * strength;
    }

    /// Adds the integral over [lo, hi], on which the integrands are smooth,
    /// by the 16-point rule after theta = lo + (hi - lo)(3 t^2 - 2 t^3).
    fn add_piece(&self, acc: &mut Sums, lo: f64, hi: f64) {
        let (lo, len) = (f64x2::splat(lo), f64x2::splat(hi - lo));
        for (t, w) in NODES.chunks_exact(2).zip(WEIGHTS.chunks_exact(2)) {
            let (t, w) = (f64x2::new([t[0], t[1]]), f64x2::new([w[0], w[1]]));
            let theta = lo + len * t * t * (f64x2::splat(3.0) - f64x2::splat(2.0) * t);
            let weight = w * len * f64x2::splat(6.0) * t * (f64x2::ONE - t);
            let sigma = self.sigma(sin_cos_arc(rear_mapping(&self.angles, theta)).1);
            self.add(acc, theta, sin_cos_arc(theta), sigma, weight);
        }
    }

    /// Adds the integrals over [theta_m, theta_f] and [theta_r, theta_m]
    /// with one normal stress per node pair: the rear mapping is linear, so
    /// the rear point theta_m - (theta_m - theta_r) s(t) maps onto the front
    /// point theta_m + (theta_f - theta_m) s(t) and the two share sigma.
    fn add_mirrored_pieces(&self, acc: &mut Sums) {
        let ContactAngles {
            theta_f,
            theta_m,
            theta_r,
        } = self.angles;
        let (front, rear) = (
            f64x2::splat(theta_f - theta_m),
            f64x2::splat(theta_m - theta_r),
        );
        let theta_m = f64x2::splat(theta_m);
        for (t, w) in NODES_14.chunks_exact(2).zip(WEIGHTS_14.chunks_exact(2)) {
            let (t, w) = (f64x2::new([t[0], t[1]]), f64x2::new([w[0], w[1]]));
            let u = f64x2::ONE - t;
            let s = t * t * (f64x2::splat(6.0) - f64x2::splat(8.0) * t + f64x2::splat(3.0) * t * t);
            let jacobian = w * f64x2::splat(12.0) * t * u * u;
            let theta = theta_m + front * s;
            let sin_cos = sin_cos_arc(theta);
            let sigma = self.sigma(sin_cos.1);
            self.add(acc, theta, sin_cos, sigma, jacobian * front);
            let theta = theta_m - rear * s;
            self.add(acc, theta, sin_cos_arc(theta), sigma, jacobian * rear);
        }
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
