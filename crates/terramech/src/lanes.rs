//! The SIMD vectors the Wong-Reece integrals run on: two f64 lanes for the
//! model's own evaluation, four f32 lanes for engines whose solver is f32
//! (twice the nodes per instruction, and shorter series for the sine and
//! cosine).

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use wide::{CmpGe, CmpGt, f32x4, f64x2};

/// What the integrands need of a vector of nodes.
pub(crate) trait Lanes:
    Copy
    + Add<Output = Self>
    + AddAssign
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Nodes per vector.
    const WIDTH: usize;
    /// How many terms of sin's and cos's Taylor series are taken on
    /// |x| <= pi/2: the first term left out is below 4e-14 in f64 (as
    /// accurate as the quadrature needs) and half an ulp of 1 in f32.
    const SIN_TERMS: usize;
    const COS_TERMS: usize;
    const ZERO: Self;
    const ONE: Self;

    fn splat(value: f64) -> Self;
    /// `values` in the first lanes (at most [`Self::WIDTH`]), `pad` in the
    /// rest.
    fn padded(values: &[f64], pad: f64) -> Self;
    /// The first lane.
    fn first(self) -> f64;
    fn reduce_add(self) -> f64;
    fn mul_add(self, m: Self, a: Self) -> Self;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn abs(self) -> Self;
    fn max(self, other: Self) -> Self;
    fn min(self, other: Self) -> Self;
    fn copysign(self, sign: Self) -> Self;
    /// `then` in the lanes where `self > other`, `otherwise` in the rest.
    fn where_gt(self, other: Self, then: Self, otherwise: Self) -> Self;
    /// `then` in the lanes where `self >= other`, `otherwise` in the rest.
    fn where_ge(self, other: Self, then: Self, otherwise: Self) -> Self;
}

macro_rules! lanes {
    ($vector:ty, $element:ty, $width:expr, $sin_terms:expr, $cos_terms:expr) => {
        impl Lanes for $vector {
            const WIDTH: usize = $width;
            const SIN_TERMS: usize = $sin_terms;
            const COS_TERMS: usize = $cos_terms;
            const ZERO: Self = <$vector>::ZERO;
            const ONE: Self = <$vector>::ONE;

            #[inline(always)]
            fn splat(value: f64) -> Self {
                <$vector>::splat(value as $element)
            }
            #[inline(always)]
            fn padded(values: &[f64], pad: f64) -> Self {
                let mut lanes = [pad as $element; $width];
                for (lane, &v) in lanes.iter_mut().zip(values) {
                    *lane = v as $element;
                }
                <$vector>::new(lanes)
            }
            #[inline(always)]
            fn first(self) -> f64 {
                f64::from(self.to_array()[0])
            }
            #[inline(always)]
            fn reduce_add(self) -> f64 {
                f64::from(<$vector>::reduce_add(self))
            }
            #[inline(always)]
            fn mul_add(self, m: Self, a: Self) -> Self {
                <$vector>::mul_add(self, m, a)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$vector>::sqrt(self)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                <$vector>::exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                <$vector>::ln(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$vector>::abs(self)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                <$vector>::max(self, other)
            }
            #[inline(always)]
            fn min(self, other: Self) -> Self {
                <$vector>::min(self, other)
            }
            #[inline(always)]
            fn copysign(self, sign: Self) -> Self {
                <$vector>::copysign(self, sign)
            }
            #[inline(always)]
            fn where_gt(self, other: Self, then: Self, otherwise: Self) -> Self {
                self.cmp_gt(other).blend(then, otherwise)
            }
            #[inline(always)]
            fn where_ge(self, other: Self, then: Self, otherwise: Self) -> Self {
                self.cmp_ge(other).blend(then, otherwise)
            }
        }
    };
}

// f64: (pi/2)^19 / 19! = 4e-14 and (pi/2)^20 / 20! = 5e-15. f32:
// (pi/2)^13 / 13! = 6e-8 and (pi/2)^14 / 14! = 6e-9, half an ulp of 1.
lanes!(f64x2, f64, 2, 9, 10);
lanes!(f32x4, f32, 4, 6, 7);
