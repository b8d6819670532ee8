//! The Wong-Reece model: Bekker/Reece normal stress, Janosi-Hanamoto shear
//! stress, and their resultants over the contact arc (the paper's eqs. 1-6),
//! with the lateral force of a wheel slipping sideways after Ishigami et al.
//! 2007 (J. Field Robotics 24(3), "Terramechanics-based model for steering
//! maneuver of planetary exploration rovers on loose soil").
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

use wide::{f32x4, f64x2};

use crate::lanes::Lanes;
use crate::quadrature::Rule;
use crate::reaction::GroundReaction;
use crate::roots::brent;
use crate::slip::Slip;
use crate::soil::WongReeceSoil;
use crate::trig::{ArcTrig, arc_trig};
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

impl ContactAngles {
    /// The patch's length along the heading, r (sin theta_f - sin theta_r)
    /// \[m\], for a wheel of `radius` \[m\].
    pub fn patch_length(&self, radius: f64) -> f64 {
        crate::contact::ArcSines::of(self).patch_length(radius)
    }
}

/// The resultants of eqs. (3)-(5), split by the stress they come from.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WongReeceResultants {
    /// F_sigma_x = r b int sigma sin(theta) \[N\].
    pub f_sigma_x: f64,
    /// F_sigma_z = r b int sigma cos(theta) \[N\].
    pub f_sigma_z: f64,
    /// F_tau_x = r_s b int tau cos(theta) \[N\], r_s the
    /// [`Wheel::shearing_radius`].
    pub f_tau_x: f64,
    /// F_tau_z = r_s b int tau sin(theta) \[N\].
    pub f_tau_z: f64,
    /// T_tau = r_s^2 b int tau \[N m\], the torque resisting the spin.
    pub t_tau: f64,
    /// The soil's shear strength over the contact patch,
    /// r_s b int (c + sigma tan phi) \[N\]: the Mohr-Coulomb limit of any shear
    /// resultant, and the lateral shear force of a wheel sliding sideways.
    pub shear_strength: f64,
    /// F_tau_y = r_s b int tau_y \[N\]: the lateral shear force on the wheel,
    /// along +y (normal x heading), against the side slip; 0 without one.
    pub f_tau_y: f64,
    /// The sidewall bulldozing force on the wheel along +y \[N\], against
    /// the side slip; 0 without one.
    pub f_bulldozing_y: f64,
    /// The magnitude of the sidewall bulldozing resistance,
    /// int R_b(h) (r - h cos theta) d theta \[N\], whatever the side slip
    /// (0 for a soil without bulk density, or when no side slip was given).
    pub bulldozing: f64,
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

    /// Lateral resultant F_y = F_tau_y + F_bulldozing_y \[N\] along +y
    /// (Ishigami et al. 2007).
    pub fn fy(&self) -> f64 {
        self.f_tau_y + self.f_bulldozing_y
    }

    /// The largest lateral force the patch gives \[N\]: that of a wheel
    /// sliding sideways, its shear strength plus the bulldozing resistance.
    pub fn lateral_capacity(&self) -> f64 {
        self.shear_strength + self.bulldozing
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

/// The side slip of a wheel, for its lateral force.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SideSlip {
    /// tan(beta) \[-\], beta the slip angle: the centre's velocity along +y
    /// (normal x heading) over its speed along the direction of travel.
    /// Any finite value; its magnitude is held to [`SideSlip::TAN_MAX`].
    pub tan_angle: f64,
    /// The magnitude of gravity \[m/s^2\], >= 0: the bulldozing's soil
    /// weight is rho_d g.
    pub gravity: f64,
}

impl SideSlip {
    /// The largest |tan(beta)| \[-\] evaluated: 89.9 degrees, a wheel
    /// sliding sideways.
    pub const TAN_MAX: f64 = 573.0;

    /// tan(beta) held to [-[`Self::TAN_MAX`], [`Self::TAN_MAX`]].
    pub fn tan_held(&self) -> f64 {
        self.tan_angle.clamp(-Self::TAN_MAX, Self::TAN_MAX)
    }
}

/// A soil's virgin pressure-sinkage curve sigma = k(b) z^n for one wheel
/// and slip, and its unloading-reloading modulus K_u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnloadingLaw {
    /// k(b) \[N/m^(n+2)\].
    pub modulus: f64,
    /// n \[-\].
    pub exponent: f64,
    /// K_u \[Pa/m\].
    pub unloading_modulus: f64,
}

impl UnloadingLaw {
    /// The plastic sinkage \[m\] the soil keeps after a wheel pressed it to
    /// `sinkage` below its original surface, where it had kept `rut_depth`
    /// before; see [`WongReeceSoil::plastic_sinkage`].
    pub fn plastic_sinkage(&self, sinkage: f64, rut_depth: f64) -> f64 {
        let rut_depth = rut_depth.max(0.0);
        // A NaN sinkage leaves the rut as it was.
        if sinkage.is_nan() || sinkage <= rut_depth {
            return rut_depth;
        }
        (sinkage - self.virgin_pressure(sinkage) / self.unloading_modulus).clamp(rut_depth, sinkage)
    }

    /// The virgin curve's pressure k(b) z^n \[Pa\] at `sinkage` \[m\].
    pub fn virgin_pressure(&self, sinkage: f64) -> f64 {
        self.modulus * sinkage.powf(self.exponent)
    }

    /// The elastic part zeta* = z_max - z_p \[m\] of the sinkage z_max
    /// that left `rut_depth` z_p: where the reloading line K_u zeta meets
    /// the virgin curve k (zeta + z_p)^n. By fixed point from
    /// k z_p^n / K_u, a contraction by k n z^(n-1) / K_u, far below 1 for
    /// an unloading line stiffer than the curve.
    pub fn reloading_span(&self, rut_depth: f64) -> f64 {
        let mut zeta = self.virgin_pressure(rut_depth) / self.unloading_modulus;
        for _ in 0..4 {
            zeta = self.virgin_pressure(zeta + rut_depth) / self.unloading_modulus;
        }
        zeta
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

    /// Normal stress sigma(theta) \[Pa\] (eq. 1) at `slip` (which sets the
    /// sinkage exponent of a slip-sinkage soil): in front of theta_m the
    /// sinkage of the rim point, behind it Wong and Reece's mapping of
    /// [theta_r, theta_m] onto [theta_f, theta_m]. Zero outside the arc.
    pub fn normal_stress(
        &self,
        wheel: &Wheel,
        angles: &ContactAngles,
        slip: f64,
        theta: f64,
    ) -> f64 {
        if !(angles.theta_r..=angles.theta_f).contains(&theta) {
            return 0.0;
        }
        let (behind_entry, behind_exit) = (
            f64x2::splat(angles.theta_f - theta),
            f64x2::splat(theta - angles.theta_r),
        );
        let equivalent = equivalent_behind_entry(angles, behind_entry, behind_exit);
        Integrand::<f64x2>::new(self, wheel, angles, slip, None, 0.0)
            .sigma(arc_trig(equivalent))
            .first()
    }

    /// Shear displacement j(theta) \[m\] of the soil under a wheel at `slip`:
    /// j = r_s [(theta_f - theta) - (v / r_s omega)(sin theta_f - sin theta)],
    /// r_s the wheel's [`Wheel::shearing_radius`] (r for a smooth wheel),
    /// the slip velocity r omega - v cos theta integrated over the time a
    /// soil element has spent under the rim. v / r omega is 1 - i for a
    /// driven wheel and 1 / (1 + i) for a braked one (Wong and Reece 1967,
    /// part II), held to [`MAX_TRAVEL_RATIO`] for a locked wheel.
    pub fn shear_displacement(wheel: &Wheel, angles: &ContactAngles, slip: f64, theta: f64) -> f64 {
        wheel.shearing_radius()
            * ((angles.theta_f - theta) - travel_ratio(slip) * (angles.theta_f.sin() - theta.sin()))
    }

    /// Janosi-Hanamoto shear stress \[Pa\] at normal stress `sigma` \[Pa\] and
    /// shear displacement `j` \[m\].
    pub fn shear_stress(&self, sigma: f64, j: f64) -> f64 {
        let (sigma, j) = (f64x2::splat(sigma), f64x2::splat(j));
        self.sheared(self.strength(sigma), j).first()
    }

    /// The Mohr-Coulomb strength c + sigma tan(phi) \[Pa\] at a vector of
    /// points.
    #[inline(always)]
    fn strength<L: Lanes>(&self, sigma: L) -> L {
        sigma.mul_add(L::splat(self.tan_phi()), L::splat(self.params().cohesion))
    }

    /// Janosi-Hanamoto shear \[Pa\] of `strength` at shear displacement `j`.
    #[inline(always)]
    fn sheared<L: Lanes>(&self, strength: L, j: L) -> L {
        // 1 - exp(-x) rather than -exp_m1(-x): the absolute error stays at
        // rounding, all the resultants need.
        let sheared = L::ONE - (-j.abs() / L::splat(self.params().shear_modulus_k)).exp();
        (strength * sheared).copysign(j)
    }

    /// Both stresses at rim angle `theta` \[rad\] for a wheel at `sinkage`
    /// \[m\] and `slip` \[-\].
    pub fn stresses(&self, wheel: &Wheel, sinkage: f64, slip: f64, theta: f64) -> Stress {
        let angles = self.contact_angles(wheel, sinkage, slip);
        let sigma = self.normal_stress(wheel, &angles, slip, theta);
        let in_arc = (angles.theta_r..=angles.theta_f).contains(&theta);
        let tau = if in_arc {
            self.shear_stress(sigma, Self::shear_displacement(wheel, &angles, slip, theta))
        } else {
            0.0
        };
        Stress { sigma, tau }
    }

    /// The resultants of eqs. (3)-(5) for a wheel at `sinkage` \[m\]
    /// (clamped to [0, r]) and `slip` \[-\] (clamped to [-1, 1]), without
    /// side slip: [`Self::resultants_with_side_slip`] at tan(beta) = 0,
    /// without the bulldozing term.
    ///
    /// The arc is cut where the integrands are not smooth: at theta_m (the
    /// kink of the normal stress) and, when braking, where the shear
    /// displacement changes sign (tau turns over within a few K of shear
    /// there). For a driven wheel (no reversal), the two pieces share their normal
    /// stresses and take a 14-point Gauss-Legendre rule after the
    /// substitution theta = theta_m +- (piece length) t^2 (6 - 8 t + 3 t^2),
    /// which clusters nodes at theta_m and, more strongly, at the arc's ends:
    /// it smooths the zeta^n singularity where the normal stress vanishes
    /// and resolves the shear's boundary layer where j vanishes. When
    /// braking, each piece takes a 16-point rule after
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
        self.integrate::<f64x2>(wheel, sinkage, slip, None, 0.0, Rule::FULL)
    }

    /// The resultants of a wheel that also slips sideways, with the lateral
    /// force of Ishigami et al. 2007 in the same quadrature pass:
    ///
    /// - the soil under the rim is sheared across the wheel by
    ///   j_y = -r (v / r omega)(theta_f - theta) tan(beta), the side slip
    ///   velocity over the same time in contact as j;
    /// - combined slip: one shear displacement vector (j, j_y) whose stress
    ///   (c + sigma tan phi)(1 - exp(-s)), s = |(j / K, j_y / K_y)|, acts
    ///   along it, as in Jia et al. 2011 (ICRA, "Fast computation of
    ///   wheel-soil interactions for safe and efficient operation of mobile
    ///   robots") with Ishigami's two moduli: with j_y = 0 it is
    ///   Janosi-Hanamoto along the wheel, and sideways sliding takes
    ///   traction away;
    /// - sidewall bulldozing (Ishigami's R_b, from Hegedus' bulldozing
    ///   resistance) for a soil with a bulk density rho_d:
    ///   int R_b(h) (r - h cos theta) d theta against the side slip, with
    ///   R_b = D1 (c h + D2 rho_d g h^2 / 2), h = r (cos theta - cos theta_f),
    ///   D1 = cot X_c + tan(X_c + phi), D2 = cot X_c + cot^2 X_c / cot phi,
    ///   X_c = pi/4 - phi/2.
    ///
    /// ```
    /// use terramech::{Preset, SideSlip, Wheel};
    /// let soil = Preset::LunarRegolith.soil().wong_reece.unwrap();
    /// let side = SideSlip { tan_angle: 0.1, gravity: 1.62 };
    /// let r = soil.resultants_with_side_slip(&Wheel::paper(), 0.02, 0.2, side);
    /// // Sliding towards +y, pushed back towards -y.
    /// assert!(r.f_tau_y < 0.0 && r.f_bulldozing_y < 0.0);
    /// assert!(r.fy().abs() < r.lateral_capacity());
    /// ```
    pub fn resultants_with_side_slip(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
    ) -> WongReeceResultants {
        self.integrate::<f64x2>(wheel, sinkage, slip, Some(side), 0.0, Rule::FULL)
    }

    /// [`Self::resultants_with_side_slip`] for a wheel in a rut: the soil
    /// under it has taken `rut_depth` \[m\] (>= 0) of plastic sinkage
    /// before, and `sinkage` is measured from the rut's floor. A point of
    /// the rim `zeta` below the floor meets the normal stress
    /// min(K_u zeta, k(b) (zeta + z_p)^n): the soil reloads along its
    /// unloading line ([`WongReeceSoil::unloading_modulus`]) until it meets
    /// the virgin pressure-sinkage curve at the sinkage it was loaded to
    /// before, and follows that curve deeper down. The shear strength
    /// follows the normal stress, as on virgin soil. At `rut_depth` = 0
    /// this is [`Self::resultants_with_side_slip`].
    ///
    /// The history is one value for the whole arc, the rut's depth where
    /// the front arc meets it; a rut that starts or ends under the wheel
    /// is met at the front.
    ///
    /// ```
    /// use terramech::{Preset, SideSlip, Wheel};
    /// let soil = Preset::LeteSand.soil().wong_reece.unwrap();
    /// let (wheel, side) = (Wheel::paper(), SideSlip::default());
    /// let virgin = soil.resultants_with_side_slip(&wheel, 0.03, 0.2, side);
    /// // The same wheel 3 cm below the original surface, 2 cm of it in a rut:
    /// let in_rut = soil.resultants_in_rut(&wheel, 0.01, 0.2, side, 0.02);
    /// assert!(in_rut.fz() < virgin.fz() && in_rut.f_sigma_x < virgin.f_sigma_x);
    /// ```
    pub fn resultants_in_rut(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
        rut_depth: f64,
    ) -> WongReeceResultants {
        self.integrate::<f64x2>(wheel, sinkage, slip, Some(side), rut_depth, Rule::FULL)
    }

    /// The plastic sinkage \[m\] the soil keeps after `wheel` at slip `slip`
    /// pressed it to `sinkage` below its original surface, where it had
    /// kept `rut_depth` \[m\] before: z - sigma(z) / K_u when the wheel
    /// loaded it beyond its previous maximum (sigma(z) = k(b) z^n, the
    /// virgin curve), else what it had. Within [rut_depth, max(sinkage,
    /// rut_depth)].
    ///
    /// ```
    /// use terramech::{Preset, Wheel};
    /// let soil = Preset::LeteSand.soil().wong_reece.unwrap();
    /// let wheel = Wheel::paper();
    /// let rut = soil.plastic_sinkage(&wheel, 0.03, 0.2, 0.0);
    /// assert!(rut < 0.03 && rut > 0.029);
    /// // Pressed again no deeper, it keeps its rut.
    /// assert_eq!(soil.plastic_sinkage(&wheel, 0.025, 0.2, rut), rut);
    /// ```
    pub fn plastic_sinkage(&self, wheel: &Wheel, sinkage: f64, slip: f64, rut_depth: f64) -> f64 {
        self.unloading_law(wheel, slip)
            .plastic_sinkage(sinkage, rut_depth)
    }

    /// The virgin curve and the unloading modulus for `wheel` at `slip`,
    /// from which [`UnloadingLaw::plastic_sinkage`] follows.
    pub fn unloading_law(&self, wheel: &Wheel, slip: f64) -> UnloadingLaw {
        let exponent = self.sinkage_exponent(slip);
        UnloadingLaw {
            modulus: self.params().pressure.modulus(wheel.width(), exponent),
            exponent,
            unloading_modulus: self.unloading_modulus(),
        }
    }

    /// [`Self::resultants_with_side_slip`] in single precision, four nodes
    /// at a time: for engines whose solver is f32 anyway (the Rapier
    /// plugin), at a bit over half the cost. The integrands round to f32
    /// (6e-8 relative per operation) but lose no digits to cancellation,
    /// so the resultants keep within 1e-4 of the adaptive reference, as the
    /// f64 ones do, over the same sweep down to a sinkage of 4e-4 r
    /// (`tests/wong_reece_accuracy.rs`; worst 2.9e-5 for both, the rule's
    /// own error).
    pub fn resultants_with_side_slip_f32(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
    ) -> WongReeceResultants {
        self.resultants_in_rut_f32(wheel, sinkage, slip, side, 0.0)
    }

    /// [`Self::resultants_in_rut`] in single precision, as
    /// [`Self::resultants_with_side_slip_f32`].
    pub fn resultants_in_rut_f32(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
        rut_depth: f64,
    ) -> WongReeceResultants {
        self.integrate::<f32x4>(wheel, sinkage, slip, Some(side), rut_depth, Rule::FULL)
    }

    /// [`Self::resultants_in_rut_f32`] by [`Rule::TABLE`], for a
    /// [`crate::ContactTable`]'s nodes.
    pub(crate) fn resultants_for_table(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
        rut_depth: f64,
    ) -> WongReeceResultants {
        self.integrate::<f32x4>(wheel, sinkage, slip, Some(side), rut_depth, Rule::TABLE)
    }

    fn integrate<L: Lanes>(
        &self,
        wheel: &Wheel,
        sinkage: f64,
        slip: f64,
        side: Option<SideSlip>,
        rut_depth: f64,
        rule: Rule,
    ) -> WongReeceResultants {
        let angles = self.contact_angles(wheel, sinkage, slip);
        if angles.theta_f <= 0.0 {
            return WongReeceResultants {
                angles,
                ..WongReeceResultants::default()
            };
        }
        let slip = slip.clamp(-1.0, 1.0);
        let integrand = Integrand::<L>::new(self, wheel, &angles, slip, side, rut_depth);
        let mut acc = Sums([L::ZERO; 8]);
        let mut cuts = [angles.theta_m; 7];
        let mut count = 1;
        for root in shear_reversals(&angles, slip).into_iter().flatten() {
            cuts[count] = root;
            count += 1;
        }
        let kinks = integrand.reloading_kinks();
        let piece = if kinks.iter().any(Option::is_some) {
            rule.in_rut
        } else {
            rule.piece
        };
        for kink in kinks.into_iter().flatten() {
            cuts[count] = kink;
            count += 1;
        }
        if count == 1 && slip >= 0.0 {
            integrand.add_mirrored_pieces(&mut acc, rule.mirrored);
        } else {
            let cuts = &mut cuts[..count];
            cuts.sort_unstable_by(f64::total_cmp);
            let mut lo = angles.theta_r;
            for hi in cuts.iter().copied().chain([angles.theta_f]) {
                integrand.add_piece(&mut acc, lo, hi, piece);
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
            f_tau_y,
            bulldozing,
        ] = acc.0.map(|v| v.reduce_add());
        // The shear acts on the shearing radius, the normal stress on the rim.
        let (r, r_s, b) = (wheel.radius(), wheel.shearing_radius(), wheel.width());
        let against = side.map_or(0.0, |s| {
            if s.tan_angle == 0.0 {
                0.0
            } else {
                -s.tan_angle.signum()
            }
        });
        WongReeceResultants {
            f_sigma_x: r * b * f_sigma_x,
            f_sigma_z: r * b * f_sigma_z,
            f_tau_x: r_s * b * f_tau_x,
            f_tau_z: r_s * b * f_tau_z,
            t_tau: r_s * r_s * b * t_tau,
            shear_strength: r_s * b * shear_strength,
            f_tau_y: r_s * b * f_tau_y,
            f_bulldozing_y: against * bulldozing,
            bulldozing,
            angles,
        }
    }

    /// The equivalent ground reaction (eq. 6) at `sinkage` \[m\] and `slip`.
    pub fn reaction(&self, wheel: &Wheel, sinkage: f64, slip: f64) -> GroundReaction {
        self.resultants(wheel, sinkage, slip)
            .equivalent(wheel.radius())
    }

    /// sigma = k(b) zeta^n \[Pa\] at a vector of rim points sunk by `zeta`
    /// \[m\].
    #[inline(always)]
    fn pressure<L: Lanes>(modulus: f64, n: f64, zeta: L) -> L {
        let zeta = zeta.max(L::ZERO);
        // n = 1 (a linear soil, as in the paper's Table 1) is common and
        // exact without a power; otherwise exp(n ln zeta), zero where zeta
        // is (ln gives -inf or NaN there, which the blend drops).
        let power = if n == 1.0 {
            zeta
        } else {
            zeta.where_gt(L::ZERO, (L::splat(n) * zeta.ln()).exp(), L::ZERO)
        };
        L::splat(modulus) * power
    }
}

/// How far behind the entry, theta_f - theta_e, is the angle theta_e whose
/// rim sinkage gives the normal stress at a node `behind_entry`
/// (theta_f - theta) and `behind_exit` (theta - theta_r) from the arc's
/// ends: the node itself in front of theta_m; behind it, Wong and Reece's
/// linear mapping of [theta_r, theta_m] onto [theta_f, theta_m]. Both
/// distances come from the rule's parametrization, where they do not
/// cancel.
#[inline(always)]
fn equivalent_behind_entry<L: Lanes>(angles: &ContactAngles, behind_entry: L, behind_exit: L) -> L {
    let ContactAngles {
        theta_f,
        theta_m,
        theta_r,
    } = *angles;
    // Where theta_m = theta_r the division gives inf or NaN, in lanes the
    // blend does not take.
    let mapped = behind_exit * L::splat((theta_f - theta_m) / (theta_m - theta_r));
    L::splat(theta_f - theta_m).where_ge(behind_entry, behind_entry, mapped)
}

/// Running sums of the integrals per unit r b (r^2 b for T_tau, 1 for the
/// bulldozing), a vector each: F_sigma_x, F_sigma_z, F_tau_x, F_tau_z,
/// T_tau, strength, F_tau_y, bulldozing.
struct Sums<L>([L; 8]);

/// v / (r omega) at `slip`: 1 - i driving, 1 / (1 + i) braking, held to
/// [`MAX_TRAVEL_RATIO`].
pub(crate) fn travel_ratio(slip: f64) -> f64 {
    Slip::speed(slip.clamp(-1.0, 1.0), 1.0).min(MAX_TRAVEL_RATIO)
}

/// The largest v / (r omega) the shear displacement takes: a locked wheel
/// (i = -1) has an infinite one, and this is far past the point where every
/// element but those within 1e-9 r of the entry is fully sheared.
pub const MAX_TRAVEL_RATIO: f64 = 1e9;

/// What the lateral force needs at every node, fixed for one wheel state.
struct SideTerms {
    /// j_y / (theta_f - theta) = -r_s (v / r_s omega) tan(beta) \[m\].
    j_y_rate: f64,
    /// 1 / K and 1 / K_y \[1/m\].
    inv_k: f64,
    inv_ky: f64,
    /// D1 c \[Pa\] and D1 D2 rho_d g / 2 \[N/m^3\] of R_b; None without bulk
    /// density.
    dozing: Option<(f64, f64)>,
}

impl SideTerms {
    fn new(soil: &WongReeceSoil, shearing_radius: f64, slip: f64, side: SideSlip) -> Self {
        let p = soil.params();
        let dozing = p.bulk_density.map(|rho| {
            let phi = p.friction_angle;
            let x_c = std::f64::consts::FRAC_PI_4 - 0.5 * phi;
            let cot_x = 1.0 / x_c.tan();
            let d1 = cot_x + (x_c + phi).tan();
            let d2 = cot_x + cot_x * cot_x * soil.tan_phi();
            (d1 * p.cohesion, 0.5 * d1 * d2 * rho * side.gravity.max(0.0))
        });
        Self {
            j_y_rate: -shearing_radius * travel_ratio(slip) * side.tan_held(),
            inv_k: 1.0 / p.shear_modulus_k,
            inv_ky: 1.0 / soil.shear_modulus_ky(),
            dozing,
        }
    }
}

/// The integrands of eqs. (3)-(5) for one wheel state, evaluated a vector of
/// nodes at a time. A node is given by x = theta_f - theta, its distance
/// behind the entry: the rim sinkage r (cos theta - cos theta_f) and the
/// shear displacement are small differences of O(1) terms at a shallow
/// sinkage or a small slip, and are taken here from x's [`ArcTrig`]
/// without cancelling.
struct Integrand<'a, L> {
    soil: &'a WongReeceSoil,
    angles: ContactAngles,
    radius: f64,
    /// r_s, the radius of the shear displacement \[m\].
    shearing_radius: f64,
    sin_f: f64,
    cos_f: f64,
    /// v / (r omega).
    rolling: f64,
    /// 1 - (v / r omega) cos(theta_f).
    unrolled_cos_f: f64,
    /// The virgin curve k(b) zeta^n at the slip and the unloading modulus.
    unloading: UnloadingLaw,
    /// The rut's depth z_p \[m\], > 0 in a rut (else 0).
    rut_depth: f64,
    side: Option<SideTerms>,
    lanes: std::marker::PhantomData<L>,
}

impl<'a, L: Lanes> Integrand<'a, L> {
    fn new(
        soil: &'a WongReeceSoil,
        wheel: &Wheel,
        angles: &ContactAngles,
        slip: f64,
        side: Option<SideSlip>,
        rut_depth: f64,
    ) -> Self {
        let (sin_f, cos_f) = angles.theta_f.sin_cos();
        let rolling = travel_ratio(slip);
        // (1 - rho) + rho vers(theta_f): 1 - rho is the slip itself for a
        // driven wheel, where rho cos(theta_f) is nearly 1.
        let vers_f = 2.0 * (0.5 * angles.theta_f).sin().powi(2);
        Self {
            soil,
            angles: *angles,
            radius: wheel.radius(),
            shearing_radius: wheel.shearing_radius(),
            sin_f,
            cos_f,
            rolling,
            unrolled_cos_f: (1.0 - rolling) + rolling * vers_f,
            unloading: soil.unloading_law(wheel, slip),
            rut_depth: if rut_depth > 0.0 { rut_depth } else { 0.0 },
            side: side.map(|side| SideTerms::new(soil, wheel.shearing_radius(), slip, side)),
            lanes: std::marker::PhantomData,
        }
    }

    /// The rim sinkage r (cos theta - cos theta_f) at x = theta_f - theta
    /// \[m\]: r (sin theta_f sin x - cos theta_f vers x).
    #[inline(always)]
    fn rim_sinkage(&self, x: &ArcTrig<L>) -> L {
        let splat = L::splat;
        splat(self.radius) * splat(self.sin_f).mul_add(x.sin, -(splat(self.cos_f) * x.vers))
    }

    /// Where a rut's reloading line meets the virgin curve on the arc, in
    /// front of theta_m and its image behind it: the normal stress kinks
    /// there, so the quadrature cuts the arc at both, zeta*
    /// ([`UnloadingLaw::reloading_span`]) below the rut's floor. None off
    /// a rut or when the arc stays on one side of the kink.
    fn reloading_kinks(&self) -> [Option<f64>; 2] {
        if self.rut_depth <= 0.0 {
            return [None; 2];
        }
        let zeta = self.unloading.reloading_span(self.rut_depth);
        let ContactAngles {
            theta_f,
            theta_m,
            theta_r,
        } = self.angles;
        let cos = theta_f.cos() + zeta / self.radius;
        if !(zeta > 0.0 && cos < 1.0) {
            return [None; 2];
        }
        let kink = cos.acos();
        if kink <= theta_m || kink >= theta_f {
            return [None; 2];
        }
        let rear = theta_r + (theta_f - kink) * (theta_m - theta_r) / (theta_f - theta_m);
        [
            Some(kink),
            (rear > theta_r && rear < theta_m).then_some(rear),
        ]
    }

    /// sigma at the angle `equivalent` behind the entry.
    #[inline(always)]
    fn sigma(&self, equivalent: ArcTrig<L>) -> L {
        let zeta = self.rim_sinkage(&equivalent);
        let UnloadingLaw {
            modulus,
            exponent,
            unloading_modulus,
        } = self.unloading;
        if self.rut_depth > 0.0 {
            let virgin =
                WongReeceSoil::pressure(modulus, exponent, zeta + L::splat(self.rut_depth));
            virgin.min(L::splat(unloading_modulus) * zeta.max(L::ZERO))
        } else {
            WongReeceSoil::pressure(modulus, exponent, zeta)
        }
    }

    /// Adds `weight` times the integrands at `behind_entry` = theta_f - theta
    /// (with its [`ArcTrig`]), where the normal stress is `sigma`.
    // Inlined into the node loops, as are the stresses, so that the wheel's
    // constants are splatted once per evaluation rather than per node
    // vector (criterion, f32 on dry sand: 371 ns, 413 ns when called).
    #[inline(always)]
    fn add(&self, acc: &mut Sums<L>, behind_entry: L, x: ArcTrig<L>, sigma: L, weight: L) {
        let splat = L::splat;
        let (sin_f, cos_f) = (splat(self.sin_f), splat(self.cos_f));
        let cos_x = L::ONE - x.vers;
        let sin = sin_f.mul_add(cos_x, -(cos_f * x.sin));
        let cos = cos_f.mul_add(cos_x, sin_f * x.sin);
        // (theta_f - theta) - rho (sin theta_f - sin theta), with
        // sin theta_f - sin theta = cos theta_f sin x + sin theta_f vers x.
        let j = splat(self.shearing_radius)
            * (x.x_minus_sin + splat(self.unrolled_cos_f) * x.sin
                - splat(self.rolling) * sin_f * x.vers);
        let strength = self.soil.strength(sigma);
        let [sx, sz, tx, tz, tt, st, ty, dz] = &mut acc.0;
        let tau = match &self.side {
            None => self.soil.sheared(strength, j),
            Some(side) => {
                let j_y = splat(side.j_y_rate) * behind_entry;
                let (sx_k, sy_k) = (j * splat(side.inv_k), j_y * splat(side.inv_ky));
                let s = sx_k.mul_add(sx_k, sy_k * sy_k).sqrt();
                let length = j.mul_add(j, j_y * j_y).sqrt();
                // Along the displacement; where it vanishes so does the
                // stress (the division gives NaN there, the blend drops it).
                let per_length =
                    length.where_gt(L::ZERO, strength * (L::ONE - (-s).exp()) / length, L::ZERO);
                *ty += weight * per_length * j_y;
                if let Some((dozing_c, dozing_gamma)) = side.dozing {
                    let h = self.rim_sinkage(&x).max(L::ZERO);
                    let r_b = h * splat(dozing_gamma).mul_add(h, splat(dozing_c));
                    *dz += weight * r_b * (splat(self.radius) - h * cos);
                }
                per_length * j
            }
        };
        let (ws, wt) = (weight * sigma, weight * tau);
        *sx += ws * sin;
        *sz += ws * cos;
        *tx += wt * cos;
        *tz += wt * sin;
        *tt += wt;
        *st += weight * strength;
    }

    /// Adds the integral over [lo, hi], on which the integrands are smooth,
    /// by `rule` (nodes and weights on [0, 1]) after
    /// theta = lo + (hi - lo)(3 t^2 - 2 t^3).
    fn add_piece(&self, acc: &mut Sums<L>, lo: f64, hi: f64, rule: (&[f64], &[f64])) {
        let ContactAngles {
            theta_f, theta_r, ..
        } = self.angles;
        let len = L::splat(hi - lo);
        let (past_hi, past_lo) = (L::splat(theta_f - hi), L::splat(lo - theta_r));
        for (t, w) in nodes::<L>(rule.0, rule.1) {
            let u = L::ONE - t;
            // s = 3 t^2 - 2 t^3 and 1 - s = (1 - t)^2 (1 + 2 t).
            let s = t * t * (L::splat(3.0) - L::splat(2.0) * t);
            let rest = u * u * (L::ONE + L::splat(2.0) * t);
            let weight = w * len * L::splat(6.0) * t * u;
            let behind_entry = len.mul_add(rest, past_hi);
            let behind_exit = len.mul_add(s, past_lo);
            let equivalent = equivalent_behind_entry(&self.angles, behind_entry, behind_exit);
            let sigma = self.sigma(arc_trig(equivalent));
            self.add(acc, behind_entry, arc_trig(behind_entry), sigma, weight);
        }
    }

    /// Adds the integrals over [theta_m, theta_f] and [theta_r, theta_m]
    /// with one normal stress per node pair: the rear mapping is linear, so
    /// the rear point theta_m - (theta_m - theta_r) s(t) maps onto the front
    /// point theta_m + (theta_f - theta_m) s(t) and the two share sigma.
    /// Behind the entry they are (theta_f - theta_m)(1 - s) and
    /// (theta_f - theta_m) + (theta_m - theta_r) s. `rule` is on [0, 1].
    fn add_mirrored_pieces(&self, acc: &mut Sums<L>, rule: (&[f64], &[f64])) {
        let ContactAngles {
            theta_f,
            theta_m,
            theta_r,
        } = self.angles;
        let (front, rear) = (L::splat(theta_f - theta_m), L::splat(theta_m - theta_r));
        for (t, w) in nodes::<L>(rule.0, rule.1) {
            let u = L::ONE - t;
            // s = t^2 (6 - 8 t + 3 t^2) and 1 - s = (1 - t)^3 (1 + 3 t).
            let s = t * t * (L::splat(6.0) - L::splat(8.0) * t + L::splat(3.0) * t * t);
            let rest = u * u * u * (L::ONE + L::splat(3.0) * t);
            let jacobian = w * L::splat(12.0) * t * u * u;
            let behind_entry = front * rest;
            let x = arc_trig(behind_entry);
            let sigma = self.sigma(x);
            self.add(acc, behind_entry, x, sigma, jacobian * front);
            let behind_entry = rear.mul_add(s, front);
            self.add(
                acc,
                behind_entry,
                arc_trig(behind_entry),
                sigma,
                jacobian * rear,
            );
        }
    }
}

/// A rule's nodes and weights, a vector at a time; a last vector that the
/// rule does not fill is padded with t = 1/2 (finite everywhere) of weight
/// zero.
fn nodes<'r, L: Lanes>(nodes: &'r [f64], weights: &'r [f64]) -> impl Iterator<Item = (L, L)> + 'r {
    nodes
        .chunks(L::WIDTH)
        .zip(weights.chunks(L::WIDTH))
        .map(|(t, w)| (L::padded(t, 0.5), L::padded(w, 0.0)))
}

/// The angles inside (theta_r, theta_f) where the shear displacement
/// j = r g changes sign, g = (theta_f - theta) - rho (sin theta_f - sin theta),
/// rho = v / (r omega).
///
/// g(theta_f) = 0, and g' = rho cos(theta) - 1 vanishes only at
/// +-acos(1 / rho), so g is monotone between those angles and has at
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
    let (rolling, sin_f) = (travel_ratio(slip), theta_f.sin());
    let g = |theta: f64| (theta_f - theta) - rolling * (sin_f - theta.sin());
    let critical = (1.0 / rolling).acos();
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
