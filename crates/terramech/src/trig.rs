//! Sine and cosine on the contact arc, where the Wong-Reece integrals spend
//! a third of their time in libm's general-purpose `sincos`.

use wide::f64x2;

/// sin(x) and cos(x) for |x| <= pi/2, the range of every rim angle, by their
/// Taylor series through x^17 and x^18, two at a time: the truncation error
/// is below (pi/2)^19 / 19! = 4e-14, as accurate as the quadrature needs and
/// a fraction of the cost of `f64::sin_cos`.
pub(crate) fn sin_cos_arc(x: f64x2) -> (f64x2, f64x2) {
    let x2 = x * x;
    // 1/(2k+1)! and 1/(2k)!, alternating in sign.
    const S: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 10] = [
        1.0,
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
            .fold(f64x2::ZERO, |acc, &c| acc.mul_add(x2, f64x2::splat(c)))
    };
    (x * horner(&S), horner(&C))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_over_the_arc() {
        let mut worst: f64 = 0.0;
        for k in 0..=200_000 {
            let x = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * f64::from(k) / 200_000.0;
            let (s, c) = sin_cos_arc(f64x2::splat(x));
            let (s, c) = (s.to_array()[0], c.to_array()[0]);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 1e-13, "worst error {worst:e}");
    }
}
