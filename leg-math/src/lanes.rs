//! `sin_cos` for `wide`'s lanes, bit for bit what [`sincos64`] and [`sincos32`] give each lane:
//! the same reduction and polynomials, lane-wise and branch-free, with the quadrant chosen by
//! masks. A vector with any lane the scalar functions treat apart (NaN, ±∞, |x| beyond their
//! fast range, an f64 remainder that cancelled) goes lane by lane through the scalar function.

use super::{Arith, Fused, poly32, poly64, remainder32, remainder64, sincos32, sincos64};
use wide::bytemuck::cast;
use wide::{f32x8, f64x4, i32x8, u32x8, u64x4};

impl Arith for f64x4 {
    type E = f64;
    #[inline(always)]
    fn c(v: f64) -> Self {
        f64x4::splat(v)
    }
}

impl Fused for f64x4 {
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        f64x4::mul_add(self, b, c)
    }
}

impl Arith for f32x8 {
    type E = f32;
    #[inline(always)]
    fn c(v: f32) -> Self {
        f32x8::splat(v)
    }
}

/// Sine and cosine of four f64 lanes.
#[inline(always)]
pub fn sincos_f64x4(x: f64x4) -> (f64x4, f64x4) {
    let c = f64x4::splat;
    let (k, y) = remainder64(x);
    let ax = x.abs();
    if (x.is_nan() | ax.simd_gt(c(1e5)) | y.abs().simd_lt(ax * c(1.0 / 65536.0))).any() {
        return each_f64(x);
    }
    let (s, co) = poly64(y);
    // k mod 4: the low bits of k + 1.5 × 2^52, whose unit is 1.
    let n: u64x4 = cast(k + c(super::TO_INT));
    quadrant_f64x4(n, cast(s), cast(co))
}

/// Sine and cosine of four f64 angles in one evaluation of [`sincos_f64x4`] (one AVX register,
/// or two SSE2 ones; branch-free where [`sincos64`] branches on the quadrant): each result has
/// the bits [`sincos64`] gives its angle. The kernels compute the sines and cosines of their
/// inputs (the joint angles, the Euler angles) this way, four at a time.
#[inline(always)]
pub fn sincos64x4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let (s, c) = sincos_f64x4(f64x4::new(x));
    (s.to_array(), c.to_array())
}

/// Sine and cosine of eight f32 lanes.
#[inline(always)]
pub fn sincos_f32x8(x: f32x8) -> (f32x8, f32x8) {
    let c = f32x8::splat;
    let ax = x.abs();
    if (x.is_nan() | ax.simd_gt(c(8192.0))).any() {
        return each_f32(x);
    }
    // The octant, made even.
    let j = (ax * c(super::FOUR_OVER_PI)).trunc_int();
    let j = j + (j & i32x8::splat(1));
    let (s, co) = poly32(remainder32(ax, f32x8::from_i32x8(j)));
    let n: u32x8 = cast(j >> 1);
    let (sin, cos) = quadrant_f32x8(n, cast(s), cast(co));
    // Odd in x (a comparison: −0.0 keeps sin = +0 as the scalar function has it).
    let negative: u32x8 = cast(x.simd_lt(c(0.0)));
    (cast(cast::<_, u32x8>(sin) ^ (negative & u32x8::splat(1 << 31))), cos)
}

macro_rules! quadrant {
    ($name:ident, $u:ty, $f:ty, $sign:expr) => {
        /// (sin, cos) from the polynomials' s and c (as bits) for quadrant n: (s, c), (c, −s),
        /// (−s, −c), (−c, s), by masks and sign flips, as the scalar functions' `match` does.
        #[inline(always)]
        fn $name(n: $u, s: $u, c: $u) -> ($f, $f) {
            let (one, two) = (<$u>::splat(1), <$u>::splat(2));
            let odd = <$u>::splat(0) - (n & one);
            let (sin, cos) = ((c & odd) | (s & !odd), (s & odd) | (c & !odd));
            let sin = sin ^ ((n & two) << ($sign - 1));
            let cos = cos ^ (((n + one) & two) << ($sign - 1));
            (cast(sin), cast(cos))
        }
    };
}

quadrant!(quadrant_f64x4, u64x4, f64x4, 63u32);
quadrant!(quadrant_f32x8, u32x8, f32x8, 31u32);

#[cold]
#[inline(never)]
fn each_f64(x: f64x4) -> (f64x4, f64x4) {
    let pairs = x.to_array().map(sincos64);
    (f64x4::new(pairs.map(|p| p.0)), f64x4::new(pairs.map(|p| p.1)))
}

#[cold]
#[inline(never)]
fn each_f32(x: f32x8) -> (f32x8, f32x8) {
    let pairs = x.to_array().map(sincos32);
    (f32x8::new(pairs.map(|p| p.0)), f32x8::new(pairs.map(|p| p.1)))
}
