//! Reference computations written from the paper's equations, independent
//! of the crate's quadrature: the Wong-Reece stresses and an adaptive
//! Gauss-Kronrod quadrature of them.

#![allow(dead_code)]

use terramech::{
    ABSOLUTE_THETA_M_MAX_RATIO, PressureSinkage, SlipSinkage, ThetaMLaw, Wheel, WongReeceParams,
};

/// The model's angles and stresses, written again from NOTES.md section 1.
pub struct Reference {
    pub k: f64,
    pub n: f64,
    pub c: f64,
    pub tan_phi: f64,
    pub big_k: f64,
    pub r: f64,
    /// The radius the soil is sheared at: r + lambda h with grousers
    /// (Ding et al. 2011's shearing radius), r without.
    pub rs: f64,
    pub b: f64,
    pub theta_f: f64,
    pub theta_m: f64,
    pub theta_r: f64,
    pub slip: f64,
    /// tan of the slip angle, K_y, and the bulldozing's D1 c and
    /// D1 D2 gamma / 2 (zero without bulk density).
    pub tan_beta: f64,
    pub big_ky: f64,
    pub dozing_c: f64,
    pub dozing_gamma: f64,
    /// In a rut: its depth z_p [m] and the unloading modulus K_u [Pa/m].
    pub rut: Option<(f64, f64)>,
}

impl Reference {
    pub fn new(p: &WongReeceParams, wheel: &Wheel, z: f64, slip: f64) -> Self {
        Self::with_side_slip(p, wheel, z, slip, 0.0, 0.0)
    }

    /// The reference of a wheel with side slip tan(beta) = `tan_beta` under
    /// `gravity` [m/s^2].
    pub fn with_side_slip(
        p: &WongReeceParams,
        wheel: &Wheel,
        z: f64,
        slip: f64,
        tan_beta: f64,
        gravity: f64,
    ) -> Self {
        let (r, b) = (wheel.radius(), wheel.width());
        let rs = wheel
            .grousers()
            .map_or(r, |g| r + g.lug_effect() * g.height());
        // Ding et al. 2011: n = n0 + n1 |i|.
        let n = match p.slip_sinkage {
            None => p.n,
            Some(SlipSinkage::Ding { n1 }) => p.n + n1 * slip.abs(),
        };
        let k = match p.pressure {
            PressureSinkage::Bekker {
                bekker_kc,
                bekker_kphi,
            } => bekker_kc / b + bekker_kphi,
            PressureSinkage::Reece { reece_k1, reece_k2 } => (reece_k1 + reece_k2 * b) / b.powf(n),
        };
        let theta_f = (1.0 - z / r).acos();
        let theta_r = -(1.0 - p.rebound_ratio * z / r).acos();
        let theta_m = match p.theta_m {
            ThetaMLaw::Absolute { c0, c1 } => {
                (c0 + c1 * slip).min(ABSOLUTE_THETA_M_MAX_RATIO * theta_f)
            }
            ThetaMLaw::Ratio { c0, c1 } => (c0 + c1 * slip) * theta_f,
        }
        .clamp(theta_r, theta_f);
        // Hegedus' bulldozing as Ishigami et al. 2007 write it.
        let phi = p.friction_angle;
        let x_c = std::f64::consts::PI / 4.0 - phi / 2.0;
        let d1 = 1.0 / x_c.tan() + (x_c + phi).tan();
        let d2 = 1.0 / x_c.tan() + (1.0 / x_c.tan()).powi(2) / (1.0 / phi.tan());
        let (dozing_c, dozing_gamma) = match p.bulk_density {
            Some(rho) => (d1 * p.cohesion, d1 * d2 * rho * gravity / 2.0),
            None => (0.0, 0.0),
        };
        Self {
            k,
            n,
            c: p.cohesion,
            tan_phi: p.friction_angle.tan(),
            big_k: p.shear_modulus_k,
            r,
            rs,
            b,
            theta_f,
            theta_m,
            theta_r,
            slip,
            tan_beta,
            big_ky: p.shear_modulus_ky.unwrap_or(p.shear_modulus_k),
            dozing_c,
            dozing_gamma,
            rut: None,
        }
    }

    /// The reference of a wheel `z` below the floor of a rut `rut_depth`
    /// deep in a soil of unloading modulus `k_u` [Pa/m]: the rim `zeta`
    /// below the floor meets min(K_u zeta, k (zeta + z_p)^n), the soil's
    /// reloading line until it meets the virgin curve.
    pub fn in_rut(
        p: &WongReeceParams,
        wheel: &Wheel,
        z: f64,
        slip: f64,
        rut_depth: f64,
        k_u: f64,
    ) -> Self {
        Self {
            rut: Some((rut_depth, k_u)),
            ..Self::new(p, wheel, z, slip)
        }
    }

    /// v / (r omega), infinite for a locked wheel.
    fn travel(&self) -> f64 {
        if self.slip >= 0.0 {
            1.0 - self.slip
        } else {
            1.0 / (1.0 + self.slip)
        }
    }

    /// The shear displacements (j_x, j_y) at `t`, written from the slip
    /// velocities integrated over the time in contact (theta_f - t) / omega,
    /// and whether they are infinite (a locked wheel: then the pair is
    /// their direction).
    fn displacement(&self, t: f64) -> (f64, f64, bool) {
        let rho = self.travel();
        let (ds, dt) = (self.theta_f.sin() - t.sin(), self.theta_f - t);
        if rho.is_infinite() {
            return (-self.rs * ds, -self.rs * dt * self.tan_beta, true);
        }
        (
            self.rs * (dt - rho * ds),
            -self.rs * rho * dt * self.tan_beta,
            false,
        )
    }

    /// (tau_x, tau_y): the stress (c + sigma tan phi)(1 - exp(-s)) along
    /// the displacement, s = |(j_x / K, j_y / K_y)|.
    fn taus(&self, t: f64) -> (f64, f64) {
        let (jx, jy, infinite) = self.displacement(t);
        let strength = self.c + self.sigma(t) * self.tan_phi;
        let length = jx.hypot(jy);
        if length == 0.0 {
            return (0.0, 0.0);
        }
        let sheared = if infinite {
            1.0
        } else {
            1.0 - (-(jx / self.big_k).hypot(jy / self.big_ky)).exp()
        };
        let tau = strength * sheared;
        (tau * jx / length, tau * jy / length)
    }

    /// R_b(h) (r - h cos t), h the rim's depth below the entry [N/m].
    pub fn bulldozing_integrand(&self, t: f64) -> f64 {
        let h = (self.r * (t.cos() - self.theta_f.cos())).max(0.0);
        (self.dozing_c * h + self.dozing_gamma * h * h) * (self.r - h * t.cos())
    }

    /// [F_tau_y, bulldozing magnitude] and their absolute integrals.
    pub fn lateral(&self) -> ([f64; 2], [f64; 2]) {
        let rb = self.rs * self.b;
        let mut value = [0.0; 2];
        let mut l1 = [0.0; 2];
        let integrands: [(&dyn Fn(f64) -> f64, f64); 2] = [
            (&|t| self.taus(t).1, rb),
            (&|t| self.bulldozing_integrand(t), 1.0),
        ];
        for (q, (f, scale)) in integrands.iter().enumerate() {
            for (a, b) in self.pieces() {
                value[q] += scale * adaptive(f, a, b, 1e-10);
                l1[q] += scale * adaptive(&|t| f(t).abs(), a, b, 1e-10);
            }
        }
        (value, l1)
    }

    /// The arc cut at theta_m and wherever j_x changes sign (found here by
    /// scanning), where the integrands are not smooth.
    fn pieces(&self) -> Vec<(f64, f64)> {
        let mut cuts = vec![self.theta_r, self.theta_m, self.theta_f];
        // In a rut, where the reloading line meets the virgin curve (by
        // bisection on the front arc) and its image behind theta_m.
        if let Some((z_p, k_u)) = self.rut {
            let gap = |t: f64| {
                let zeta = self.r * (t.cos() - self.theta_f.cos());
                k_u * zeta - self.k * (zeta + z_p).powf(self.n)
            };
            let (mut lo, mut hi) = (self.theta_m, self.theta_f);
            if gap(lo) > 0.0 {
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if gap(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let kink = 0.5 * (lo + hi);
                cuts.push(kink);
                let f = (self.theta_f - kink) / (self.theta_f - self.theta_m);
                cuts.push(self.theta_r + f * (self.theta_m - self.theta_r));
            }
        }
        let n = 4000;
        let jx = |t: f64| self.displacement(t).0;
        for m in 0..n {
            let a = self.theta_r + (self.theta_f - self.theta_r) * m as f64 / n as f64;
            let b = self.theta_r + (self.theta_f - self.theta_r) * (m + 1) as f64 / n as f64;
            if m + 1 < n && jx(a) * jx(b) < 0.0 {
                let (mut lo, mut hi) = (a, b);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if jx(lo) * jx(mid) <= 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                cuts.push(0.5 * (lo + hi));
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.windows(2).map(|w| (w[0], w[1])).collect()
    }

    pub fn sigma(&self, t: f64) -> f64 {
        let eq = if t >= self.theta_m {
            t
        } else {
            self.theta_f
                - (t - self.theta_r) / (self.theta_m - self.theta_r) * (self.theta_f - self.theta_m)
        };
        let zeta = (self.r * (eq.cos() - self.theta_f.cos())).max(0.0);
        match self.rut {
            None => self.k * zeta.powf(self.n),
            Some((z_p, k_u)) => (k_u * zeta).min(self.k * (zeta + z_p).powf(self.n)),
        }
    }

    pub fn tau(&self, t: f64) -> f64 {
        self.taus(t).0
    }

    /// [F_sigma_x, F_sigma_z, F_tau_x, F_tau_z, T_tau, shear strength] and
    /// the integrals of the absolute integrands, the scale the relative
    /// error is taken on.
    pub fn resultants(&self) -> ([f64; 6], [f64; 6]) {
        // The normal stress acts on the rim, the shear on the shearing radius.
        let (rb, rsb) = (self.r * self.b, self.rs * self.b);
        let scale = [rb, rb, rsb, rsb, rsb * self.rs, rsb];
        let mut value = [0.0; 6];
        let mut l1 = [0.0; 6];
        let integrands: [&dyn Fn(f64) -> f64; 6] = [
            &|t| self.sigma(t) * t.sin(),
            &|t| self.sigma(t) * t.cos(),
            &|t| self.tau(t) * t.cos(),
            &|t| self.tau(t) * t.sin(),
            &|t| self.tau(t),
            &|t| self.c + self.sigma(t) * self.tan_phi,
        ];
        let pieces = self.pieces();
        for (q, f) in integrands.iter().enumerate() {
            for &(a, b) in &pieces {
                value[q] += scale[q] * adaptive(f, a, b, 1e-10);
                l1[q] += scale[q] * adaptive(&|t| f(t).abs(), a, b, 1e-10);
            }
        }
        (value, l1)
    }
}

/// Gauss-Kronrod 7-15 on [a, b]: (Kronrod estimate, error estimate).
fn gk15(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    const XK: [f64; 8] = [
        0.991_455_371_120_812_6,
        0.949_107_912_342_758_5,
        0.864_864_423_359_769_1,
        0.741_531_185_599_394_4,
        0.586_087_235_467_691_1,
        0.405_845_151_377_397_2,
        0.207_784_955_007_898_5,
        0.0,
    ];
    const WK: [f64; 8] = [
        0.022_935_322_010_529_22,
        0.063_092_092_629_978_55,
        0.104_790_010_322_250_2,
        0.140_653_259_715_525_9,
        0.169_004_726_639_267_9,
        0.190_350_578_064_785_4,
        0.204_432_940_075_298_9,
        0.209_482_141_084_727_8,
    ];
    const WG: [f64; 4] = [
        0.129_484_966_168_869_7,
        0.279_705_391_489_276_7,
        0.381_830_050_505_118_9,
        0.417_959_183_673_469_4,
    ];
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let fc = f(c);
    let mut kronrod = WK[7] * fc;
    let mut gauss = WG[3] * fc;
    for i in 0..7 {
        let (f1, f2) = (f(c - h * XK[i]), f(c + h * XK[i]));
        kronrod += WK[i] * (f1 + f2);
        if i % 2 == 1 {
            gauss += WG[i / 2] * (f1 + f2);
        }
    }
    (kronrod * h, ((kronrod - gauss) * h).abs())
}

/// int_a^b f to a relative accuracy `rel` of int_a^b |f|, by bisection
/// with the absolute tolerance split between the halves.
pub fn adaptive(f: &dyn Fn(f64) -> f64, a: f64, b: f64, rel: f64) -> f64 {
    fn recurse(f: &dyn Fn(f64) -> f64, a: f64, b: f64, abs_tol: f64, depth: u32) -> f64 {
        let (whole, err) = gk15(f, a, b);
        if err <= abs_tol || depth == 0 {
            return whole;
        }
        let m = 0.5 * (a + b);
        recurse(f, a, m, 0.5 * abs_tol, depth - 1) + recurse(f, m, b, 0.5 * abs_tol, depth - 1)
    }
    if b <= a {
        return 0.0;
    }
    let scale = gk15(&|t| f(t).abs(), a, b).0.abs();
    recurse(f, a, b, rel * scale.max(1e-300), 30)
}

impl Reference {
    /// F_z = F_sigma_z + F_tau_z [N].
    pub fn fz(&self) -> f64 {
        let (v, _) = self.resultants();
        v[1] + v[3]
    }

    /// Drawbar pull F_x = F_tau_x - F_sigma_x [N].
    pub fn fx(&self) -> f64 {
        let (v, _) = self.resultants();
        v[2] - v[0]
    }

    /// T_tau [N m].
    pub fn torque(&self) -> f64 {
        self.resultants().0[4]
    }
}
