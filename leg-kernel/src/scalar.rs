//! The scalar trait the generated kernels are generic over.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic a generated kernel body needs. Implemented for `f32` and `f64` with `libm`
/// (no `std`); a SIMD lane type can implement it to run the same body on several states.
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
}

macro_rules! impl_scalar {
    ($t:ty, $sin:path, $cos:path, $sincos:path, $tan:path, $asin:path, $acos:path, $atan2:path, $sqrt:path, $abs:path) => {
        impl Scalar for $t {
            const EPSILON: f64 = <$t>::EPSILON as f64;
            #[inline]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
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
        }
    };
}

impl_scalar!(
    f64,
    libm::sin,
    libm::cos,
    libm::sincos,
    libm::tan,
    libm::asin,
    libm::acos,
    libm::atan2,
    libm::sqrt,
    libm::fabs
);
impl_scalar!(
    f32,
    sin32,
    cos32,
    sincos32,
    libm::tanf,
    libm::asinf,
    libm::acosf,
    libm::atan2f,
    libm::sqrtf,
    libm::fabsf
);

/// SIMD lanes: the same generated body evaluates 4 (f64) or 8 (f32) states at once. The
/// transcendental functions are `wide`'s (Cephes polynomials, lane-wise); `tan` is sin/cos.
#[cfg(feature = "simd")]
macro_rules! impl_scalar_lanes {
    ($t:ty, $e:ty) => {
        impl Scalar for $t {
            const EPSILON: f64 = <$e>::EPSILON as f64;
            #[inline]
            fn from_f64(v: f64) -> Self {
                <$t>::splat(v as $e)
            }
            #[inline]
            fn sin(self) -> Self {
                <$t>::sin_cos(self).0
            }
            #[inline]
            fn cos(self) -> Self {
                <$t>::sin_cos(self).1
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                <$t>::sin_cos(self)
            }
            #[inline]
            fn tan(self) -> Self {
                let (s, c) = <$t>::sin_cos(self);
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
        }
    };
}

#[cfg(feature = "simd")]
impl_scalar_lanes!(wide::f64x4, f64);
#[cfg(feature = "simd")]
impl_scalar_lanes!(wide::f32x8, f32);

/// Whether `x` is finite: false for NaN (every comparison is) and for ±∞.
pub(crate) fn finite<T: Scalar + PartialOrd>(x: T) -> bool {
    x.abs() < T::from_f64(f64::INFINITY)
}

fn sin32(x: f32) -> f32 {
    sincos32(x).0
}

fn cos32(x: f32) -> f32 {
    sincos32(x).1
}

/// Sine and cosine in single precision only.
///
/// `libm`'s `sinf`/`cosf` evaluate in f64, which a Cortex-M4F (single-precision FPU) runs in
/// software; this is Cephes' `sinf`/`cosf` algorithm, all in f32: reduction by π/4 with
/// π/4 split in three parts (Cody–Waite), then minimax polynomials on [−π/4, π/4]. Accurate to
/// a few ulps for |x| ≤ 8192 rad (tested against f64 in `tests`); beyond, the reduction loses
/// bits gradually, as the f32 input itself has no more than ~1e-3 rad of resolution there.
fn sincos32(x: f32) -> (f32, f32) {
    const FOUR_OVER_PI: f32 = 1.273_239_5;
    const DP1: f32 = 0.785_156_25;
    const DP2: f32 = 2.418_756_5e-4;
    const DP3: f32 = 3.774_895e-8;
    let ax = libm::fabsf(x);
    // The octant, made even so that the remainder lies in [−π/4, π/4].
    let mut j = (ax * FOUR_OVER_PI) as u32;
    j += j & 1;
    let y = j as f32;
    let r = ((ax - y * DP1) - y * DP2) - y * DP3;
    let z = r * r;
    let s = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
    let c = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    let (sin, cos) = match (j >> 1) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (if x < 0.0 { -sin } else { sin }, cos)
}

#[cfg(test)]
mod tests {
    use super::sincos32;

    #[test]
    fn single_precision_sin_cos_is_accurate() {
        // Against f64 sin/cos at the f32 input, on a dense grid over |x| ≤ 8192 and near 0.
        let mut worst = 0.0f64;
        let mut x = -8192.0f64;
        while x <= 8192.0 {
            for v in [x, x * 1e-4] {
                let xf = v as f32;
                let (s, c) = sincos32(xf);
                let xd = f64::from(xf);
                worst =
                    worst.max((f64::from(s) - libm::sin(xd)).abs()).max((f64::from(c) - libm::cos(xd)).abs());
            }
            x += 0.0137;
        }
        // 2.4e-7 is 4 ulps of 1.0 in f32.
        assert!(worst < 2.4e-7, "largest error {worst:e}");
    }
}
