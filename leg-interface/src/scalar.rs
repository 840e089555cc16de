//! The scalar trait the generated kernels are generic over.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic a generated kernel body needs. Implemented for `f32` and `f64` without `std`:
/// sine and cosine (one call for both, reduced correctly for every argument) and f32's square
/// root (the FPU's instruction on a Cortex-M4F) from `leg-math`, the rest from `libm`; a SIMD
/// lane type can implement it to run the same body on several
/// states.
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The machine epsilon of the type (for tolerances of rounding).
    const EPSILON: f64;
    /// The scalar nearest to a constant of the generated code.
    fn from_f64(v: f64) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine together (one call where the math library has one).
    fn sin_cos(self) -> (Self, Self);
    /// Tangent.
    fn tan(self) -> Self;
    /// Arc sine.
    fn asin(self) -> Self;
    /// Arc cosine.
    fn acos(self) -> Self;
    /// Four-quadrant arc tangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Hyperbolic tangent (the smooth Coulomb friction law).
    fn tanh(self) -> Self;
    /// −1, 0 or 1 as `self` is negative, zero (either sign) or positive; 0 for NaN. Without a
    /// branch: the sign law of Coulomb friction in a straight-line kernel.
    fn sign(self) -> Self;
    /// The sines and cosines of two angles at once, each bit for bit its `sin_cos` (for f64 one
    /// SIMD evaluation, `leg_math::lanes::sincos64x4`; `sin_cos` of each otherwise, written out:
    /// an array map would keep a loop through the stack where `sin_cos` is a call, as on the
    /// firmware): the generated code's sines and cosines of its input angles, up to four at a
    /// time.
    #[inline(always)]
    fn sin_cos2([a, b]: [Self; 2]) -> ([Self; 2], [Self; 2]) {
        let ((sa, ca), (sb, cb)) = (a.sin_cos(), b.sin_cos());
        ([sa, sb], [ca, cb])
    }
    /// [`Scalar::sin_cos2`] of three angles.
    #[inline(always)]
    fn sin_cos3([a, b, c]: [Self; 3]) -> ([Self; 3], [Self; 3]) {
        let ((sa, ca), (sb, cb), (sc, cc)) = (a.sin_cos(), b.sin_cos(), c.sin_cos());
        ([sa, sb, sc], [ca, cb, cc])
    }
    /// [`Scalar::sin_cos2`] of four angles.
    #[inline(always)]
    fn sin_cos4([a, b, c, d]: [Self; 4]) -> ([Self; 4], [Self; 4]) {
        let ((sa, ca), (sb, cb)) = (a.sin_cos(), b.sin_cos());
        let ((sc, cc), (sd, cd)) = (c.sin_cos(), d.sin_cos());
        ([sa, sb, sc, sd], [ca, cb, cc, cd])
    }
    /// `self × a + b`, rounded once where the target has a fused multiply-add instruction
    /// (`leg_math::mul_add64`), twice (as `self * a + b`) elsewhere: the generated code's sums of
    /// products that the generator marks fused.
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
}

macro_rules! impl_scalar {
    ($t:ty, $(@sin_cos4($sincos4:path))? $sincos:path, $mul_add:path, $tan:path, $asin:path, $acos:path, $atan2:path, $sqrt:path, $abs:path, $tanh:path) => {
        impl Scalar for $t {
            const EPSILON: f64 = <$t>::EPSILON as f64;
            #[inline]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline]
            fn sin(self) -> Self {
                $sincos(self).0
            }
            #[inline]
            fn cos(self) -> Self {
                $sincos(self).1
            }
            // Always: a call would make the kernel save every live register around it.
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            // Two or three angles take four lanes too (the others repeat the first, and are
            // dropped): on AVX one register either way.
            $(
                #[inline(always)]
                fn sin_cos2([a, b]: [Self; 2]) -> ([Self; 2], [Self; 2]) {
                    let ([sa, sb, ..], [ca, cb, ..]) = $sincos4([a, b, a, a]);
                    ([sa, sb], [ca, cb])
                }
                #[inline(always)]
                fn sin_cos3([a, b, c]: [Self; 3]) -> ([Self; 3], [Self; 3]) {
                    let ([sa, sb, sc, _], [ca, cb, cc, _]) = $sincos4([a, b, c, a]);
                    ([sa, sb, sc], [ca, cb, cc])
                }
                #[inline(always)]
                fn sin_cos4(x: [Self; 4]) -> ([Self; 4], [Self; 4]) {
                    $sincos4(x)
                }
            )?
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                $mul_add(self, a, b)
            }
            #[inline]
            fn tan(self) -> Self {
                $tan(self)
            }
            #[inline]
            fn asin(self) -> Self {
                $asin(self)
            }
            #[inline]
            fn acos(self) -> Self {
                $acos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                $atan2(self, x)
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline]
            fn abs(self) -> Self {
                $abs(self)
            }
            #[inline]
            fn tanh(self) -> Self {
                $tanh(self)
            }
            #[inline]
            fn sign(self) -> Self {
                // Two comparisons, no branch (setcc, or VCMP and IT blocks, on a Cortex-M4F).
                <$t>::from(i8::from(self > 0.0) - i8::from(self < 0.0))
            }
        }
    };
}

impl_scalar!(
    f64,
    @sin_cos4(leg_math::lanes::sincos64x4)
    leg_math::sincos64,
    leg_math::mul_add64,
    libm::tan,
    libm::asin,
    libm::acos,
    libm::atan2,
    libm::sqrt,
    libm::fabs,
    libm::tanh
);
impl_scalar!(
    f32,
    leg_math::sincos32,
    leg_math::mul_add32,
    libm::tanf,
    libm::asinf,
    libm::acosf,
    libm::atan2f,
    leg_math::sqrt32,
    libm::fabsf,
    libm::tanhf
);

/// SIMD lanes: the same generated body evaluates 4 (f64) or 8 (f32) states at once. Sine and
/// cosine are `leg_math::lanes`' (each lane's bits what the scalar kernel computes); the other
/// transcendental functions are `wide`'s (Cephes polynomials, lane-wise), except `tanh`, the
/// scalar function's on each lane; `tan` is sin/cos.
#[cfg(feature = "simd")]
macro_rules! impl_scalar_lanes {
    ($t:ty, $e:ty, $sincos:path) => {
        impl Scalar for $t {
            const EPSILON: f64 = <$e>::EPSILON as f64;
            #[inline]
            fn from_f64(v: f64) -> Self {
                <$t>::splat(v as $e)
            }
            #[inline]
            fn sin(self) -> Self {
                $sincos(self).0
            }
            #[inline]
            fn cos(self) -> Self {
                $sincos(self).1
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            // wide's: fused exactly where `leg_math::mul_add64` and `mul_add32` are (the `fma`
            // target feature, AArch64), so each lane rounds as the scalar kernel does.
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                <$t>::mul_add(self, a, b)
            }
            #[inline]
            fn tan(self) -> Self {
                let (s, c) = $sincos(self);
                s / c
            }
            #[inline]
            fn asin(self) -> Self {
                <$t>::asin(self)
            }
            #[inline]
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                <$t>::atan2(self, x)
            }
            #[inline]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            // Lane by lane with the scalar functions: each lane's bits the scalar kernel's.
            #[inline]
            fn tanh(self) -> Self {
                <$t>::from(self.to_array().map(<$e as Scalar>::tanh))
            }
            #[inline]
            fn sign(self) -> Self {
                <$t>::from(self.to_array().map(<$e as Scalar>::sign))
            }
        }
    };
}

#[cfg(feature = "simd")]
impl_scalar_lanes!(wide::f64x4, f64, leg_math::lanes::sincos_f64x4);
#[cfg(feature = "simd")]
impl_scalar_lanes!(wide::f32x8, f32, leg_math::lanes::sincos_f32x8);
