//! Sine and cosine on the contact arc, where the Wong-Reece integrals spend
//! a third of their time in libm's general-purpose `sincos`.

use crate::lanes::Lanes;

/// The sine of an angle x behind the rim's entry and the two differences
/// that cancel when taken from it: x - sin(x) and vers(x) = 1 - cos(x).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArcTrig<L> {
    pub sin: L,
    pub x_minus_sin: L,
    pub vers: L,
}

/// [`ArcTrig`] of x in [0, pi], each to the lanes' relative precision
/// however small x is (sin x only to absolute precision beyond pi/2,
/// where it falls back to 0). The rim sinkage and the shear displacement
/// of a shallow wheel are small differences of such terms: taken from
/// cos(theta) near 1 in f32 they kept only four digits at a sinkage of
/// 4e-4 r.
///
/// From the half angle h = x/2 <= pi/2, whose Taylor series converge fast:
/// in f64 through h^17 and h^18, truncation error below
/// (pi/2)^19 / 19! = 4e-14, in f32 through h^11 and h^12
/// ([`Lanes::SIN_TERMS`]); then sin x = 2 sin h (1 - vers h),
/// vers x = 2 sin^2 h and x - sin x = 2 (h - sin h) + 2 sin h vers h, sums
/// of terms of one sign. A fraction of the cost of `f64::sin_cos`.
#[inline(always)]
pub(crate) fn arc_trig<L: Lanes>(x: L) -> ArcTrig<L> {
    let h = L::splat(0.5) * x;
    let h2 = h * h;
    // 1/(2k+1)! and 1/(2k)!, alternating in sign, from k = 1: the series
    // of (sin h - h) / h^3 and (cos h - 1) / h^2.
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 9] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    let horner = |coefficients: &[f64]| {
        coefficients
            .iter()
            .rev()
            .fold(L::ZERO, |acc, &c| acc.mul_add(h2, L::splat(c)))
    };
    let h_minus_sin = -(h * h2 * horner(&S[..L::SIN_TERMS - 1]));
    let vers_h = -(h2 * horner(&C[..L::COS_TERMS - 1]));
    let sin_h = h - h_minus_sin;
    let two = L::splat(2.0);
    ArcTrig {
        sin: two * sin_h * (L::ONE - vers_h),
        x_minus_sin: two * sin_h.mul_add(vers_h, h_minus_sin),
        vers: two * sin_h * sin_h,
    }
}

#[cfg(test)]
mod tests {
    use wide::{f32x4, f64x2};

    use super::*;

    /// The worst relative error of [`arc_trig`] in lanes `L` against f64
    /// libm, over [0, pi], at inputs `L` represents exactly; x - sin x
    /// against its own series where libm's difference cancels.
    fn worst<L: Lanes>(round: fn(f64) -> f64) -> f64 {
        let mut worst: f64 = 0.0;
        // From x = 4e-10, whose x^3 / 6 f32 still holds as a normal number.
        for k in 100..=200_000 {
            let x = round(std::f64::consts::PI * (f64::from(k) / 200_000.0).powi(3));
            let t = arc_trig(L::splat(x));
            let x_minus_sin = if x < 0.1 {
                // x^3/3! - x^5/5! + ..., converged far below 1e-16 here.
                (1..12).fold(0.0, |acc, k| {
                    let n = 2 * k + 1;
                    let term = x.powi(n) / (1..=n).map(f64::from).product::<f64>();
                    if k % 2 == 1 { acc + term } else { acc - term }
                })
            } else {
                x - x.sin()
            };
            let vers = 2.0 * (0.5 * x).sin().powi(2);
            // Beyond pi/2, sin x = 2 sin h cos h takes cos h as 1 - vers h:
            // absolute precision there, where sin x falls back to 0.
            let sin_scale = if x > std::f64::consts::FRAC_PI_2 {
                1.0
            } else {
                x.sin()
            };
            for (got, want, scale) in [
                (t.sin, x.sin(), sin_scale),
                (t.x_minus_sin, x_minus_sin, x_minus_sin),
                (t.vers, vers, vers),
            ] {
                worst = worst.max((got.first() - want).abs() / scale);
            }
        }
        worst
    }

    #[test]
    fn matches_libm_over_the_arc_to_relative_precision() {
        let double = worst::<f64x2>(|x| x);
        assert!(double < 1e-13, "f64: worst relative error {double:e}");
        // A few ulps in f32 (6e-8): rounding of the series' terms.
        let single = worst::<f32x4>(|x| f64::from(x as f32));
        assert!(single < 5e-7, "f32: worst relative error {single:e}");
    }
}
