//! The floating-point functions of the kernels that `libm` does not give them as they need:
//! sine and cosine for f64 cheap enough to inline (no call, around which a kernel must save
//! every live register) and for f32 in single precision only (a Cortex-M4F has no
//! double-precision FPU), an f32 square root by the M4F's VSQRT instruction, and the fused
//! multiply-add of the target where it has one.
//!
//! One crate for the generated kernels (`leg-kernel`) and the generator's interpreter
//! (`leg-codegen`), so that both compute the same bits. Accuracy is tested in
//! `tests/tests/trig.rs` against references more precise than the results.
#![no_std]
#![deny(unsafe_code)]
#![deny(missing_docs)]

use core::ops::{Add, Mul, Neg, Sub};

// fdlibm's constants, bit for bit (Sun Microsystems, 1993; "Permission to use, copy, modify,
// and distribute this software is freely granted, provided that this notice is preserved"), as
// the `libm` crate has them: π/2 in 33-bit pieces, so that k × piece is exact for |k| < 2^20,
// and the minimax polynomials of sin and cos on [−π/4, π/4].
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// Sine and cosine in double precision, inlined into the kernels.
///
/// `libm::sincos` is a call of ~95 instructions that first classifies the argument by its size,
/// and around which the caller must save every live floating-point register. Here, for
/// |x| ≤ 1e5 rad: k = the integer nearest x/(π/2); one round of fdlibm's "medium" reduction,
/// y0 + y1 = x − k (P1 + P1T) with x − k P1 exact (Sterbenz), good to 85 bits; where that
/// cancelled more than 16 bits (x within 2^-16 |x| of a multiple of π/2, rare) the two finer
/// rounds of fdlibm (`near_a_multiple_of_half_pi`); then fdlibm's minimax polynomials, by
/// Estrin's scheme, on the remainder rounded to one double (fdlibm also carries its tail y1
/// through the polynomials; dropping it costs up to half an ulp more): ≤ 2 ulp, as tested
/// against a double-double reference (`tests/tests/trig.rs`: 1.54 ulp found, libm 0.77 on the
/// same arguments). Beyond 1e5 rad, and for NaN and ±∞, it is `libm::sincos`.
#[inline(always)]
pub fn sincos64(x: f64) -> (f64, f64) {
    // NaN too, in one comparison: hence the negation.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(x.abs() <= 1e5) {
        return libm::sincos(x);
    }
    let (k, y) = remainder64(x);
    // The remainder to within half an ulp: one round, or where it cancelled more than 16 bits
    // fdlibm's finer rounds.
    let y = if y.abs() >= x.abs() * (1.0 / 65536.0) { y } else { near_a_multiple_of_half_pi(x, k) };
    let (s, c) = poly64(y);
    // k mod 4: the low bits of k + 1.5 × 2^52, whose unit is 1 (`k as i32` would saturate,
    // which costs a clamp).
    match (k + TO_INT).to_bits() & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// The arithmetic the reductions and polynomials need, so that one body serves a scalar and
/// (feature `simd`) its lanes, which must give the same bits.
trait Arith: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// The element type.
    type E;
    /// A constant.
    fn c(v: Self::E) -> Self;
}

/// What the f64 reduction and polynomials need besides: negation and multiply-adds (the f32
/// ones, Cephes' order, use neither).
trait Fused: Arith + Neg<Output = Self> {
    /// self × b + c, fused exactly where [`mul_add64`] is (the lanes' `mul_add` fuses under the
    /// same target features).
    fn mul_add(self, b: Self, c: Self) -> Self;
}

impl Arith for f64 {
    type E = f64;
    #[inline(always)]
    fn c(v: f64) -> f64 {
        v
    }
}

impl Fused for f64 {
    #[inline(always)]
    fn mul_add(self, b: f64, c: f64) -> f64 {
        mul_add64(self, b, c)
    }
}

impl Arith for f32 {
    type E = f32;
    #[inline(always)]
    fn c(v: f32) -> f32 {
        v
    }
}

/// k = the integer nearest x/(π/2), and x − k (P1 + P1T) in one round. The products go
/// through multiply-adds: k × P1 is exact either way, and where the target fuses, the nearest
/// integer is that of the exact x × 2/π and the P1T term loses one rounding.
#[inline(always)]
fn remainder64<T: Fused<E = f64>>(x: T) -> (T, T) {
    let k = x.mul_add(T::c(INV_PIO2), T::c(TO_INT)) - T::c(TO_INT);
    let r = (-k).mul_add(T::c(PIO2_1), x);
    (k, (-k).mul_add(T::c(PIO2_1T), r))
}

/// fdlibm's minimax polynomials of sin and cos on [−π/4, π/4], y + y³ P(z) and 1 − z/2 + z² Q(z)
/// in z = y², each degree-5 polynomial by Estrin's scheme: three independent multiply-adds
/// (c0 + c1 z, c2 + c3 z, c4 + c5 z) joined by z² and z⁴. The sine and cosine are on every
/// kernel's critical path: Horner's order is five dependent steps after z, Estrin's two after
/// z², which on an FMA target takes the polynomials from 27 and 30 cycles of latency after y
/// to 19 (each step rounds once; the error bound is unchanged, `tests/tests/trig.rs`).
#[inline(always)]
fn poly64<T: Fused<E = f64>>(y: T) -> (T, T) {
    let c = T::c;
    let z = y * y;
    let (z2, pair) = (z * z, |lo: f64, hi: f64| z.mul_add(c(hi), c(lo)));
    let z4 = z2 * z2;
    let p = z4.mul_add(pair(S5, S6), z2.mul_add(pair(S3, S4), pair(S1, S2)));
    let q = z4.mul_add(pair(C5, C6), z2.mul_add(pair(C3, C4), pair(C1, C2)));
    ((z * y).mul_add(p, y), z2.mul_add(q, c(-0.5).mul_add(z, c(1.0))))
}

/// x − k π/2 for x near a multiple of π/2, as fdlibm's second and third rounds with the finer
/// pieces P2 + P2T and P3 + P3T (good to 151 bits), rounded to one double.
#[cold]
#[inline(never)]
fn near_a_multiple_of_half_pi(x: f64, k: f64) -> f64 {
    let t = x - k * PIO2_1;
    let w = k * PIO2_2;
    let r = t - w;
    let w = k * PIO2_2T - ((t - r) - w);
    let y0 = r - w;
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32;
    if exponent(x) - exponent(y0) <= 49 {
        return y0;
    }
    let t = r;
    let w = k * PIO2_3;
    let r = t - w;
    let w = k * PIO2_3T - ((t - r) - w);
    r - w
}

// Cephes' sinf/cosf: 4/π, π/4 in three parts, and the polynomials' coefficients.
const FOUR_OVER_PI: f32 = 1.273_239_5;
const DP1: f32 = 0.785_156_25;
const DP2: f32 = 2.418_756_5e-4;
const DP3: f32 = 3.774_895e-8;
const SF1: f32 = -1.951_529_6e-4;
const SF2: f32 = 8.332_161e-3;
const SF3: f32 = 1.666_665_5e-1;
const CF1: f32 = 2.443_315_7e-5;
const CF2: f32 = 1.388_731_6e-3;
const CF3: f32 = 4.166_664_6e-2;
// Adding and subtracting 1.5 × 2^52 rounds an f64 to the nearest integer.
const TO_INT: f64 = 6_755_399_441_055_744.0;

/// Sine and cosine in single precision only.
///
/// `libm`'s `sinf`/`cosf` evaluate in f64, which a Cortex-M4F (single-precision FPU) runs in
/// software; this is Cephes' `sinf`/`cosf` algorithm, all in f32: for |x| ≤ 8192 rad reduction
/// by π/4 with π/4 split in three parts (Cody–Waite), then minimax polynomials on [−π/4, π/4]:
/// ≤ 2 ulp, or ≤ 2^-26 absolute near a zero of sin or cos, tested on every f32 from 2^-12 to
/// 8192 rad (`tests/tests/trig.rs`). Beyond, out of line, the exact remainder by integer
/// arithmetic against 256 bits of 2/π (`remainder_large32`), so that the same holds for every
/// finite f32; NaN and ±∞ give NaN.
pub fn sincos32(x: f32) -> (f32, f32) {
    let ax = libm::fabsf(x);
    // NaN too, in one comparison: hence the negation.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(ax <= 8192.0) {
        // A tail call: nothing of this frame stays live across it.
        return sincos32_large(x);
    }
    // The octant, made even so that the remainder lies in [−π/4, π/4].
    let mut j = (ax * FOUR_OVER_PI) as u32;
    j += j & 1;
    quadrant32(x, remainder32(ax, j as f32), j >> 1)
}

/// [`sincos32`] beyond 8192 rad and for NaN and ±∞.
#[cold]
#[inline(never)]
fn sincos32_large(x: f32) -> (f32, f32) {
    let ax = libm::fabsf(x);
    if !ax.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let (r, quadrant) = remainder_large32(ax);
    quadrant32(x, r, quadrant)
}

/// sin x and cos x from the remainder r of |x| and its quadrant.
#[inline(always)]
fn quadrant32(x: f32, r: f32, quadrant: u32) -> (f32, f32) {
    let (s, c) = poly32(r);
    let (sin, cos) = match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (if x < 0.0 { -sin } else { sin }, cos)
}

/// 2/π to 256 bits, most significant word first: ⌊2^256 · 2/π⌋.
const TWO_OVER_PI: [u32; 8] =
    [0xA2F9836E, 0x4E441529, 0xFC2757D1, 0xF534DDC0, 0xDB629599, 0x3C439041, 0xFE5163AB, 0xDEBBC561];
/// π/2 · 2^62, rounded.
const PIO2_FIXED: u128 = 0x6487_ED51_10B4_611A;

/// For finite ax > 8192: (ax − q π/2 in [−π/4, π/4], q mod 4), exact up to the final rounding
/// (Payne–Hanek). ax = m 2^k with a 24-bit m; of m · (2/π) 2^k only the bits from 2^1 (the
/// quadrant) down to 2^-96 matter, which are m times a 128-bit window of 2/π: what lies above
/// is a multiple of 4, what lies below changes the fraction by less than 2^-72, while no f32
/// comes nearer a multiple of π/2 than about 2^-30 of a quadrant.
#[inline(always)]
fn remainder_large32(ax: f32) -> (f32, u32) {
    let bits = ax.to_bits();
    let m = u128::from((bits & 0x7f_ffff) | 0x80_0000);
    // ax = m 2^k, 8192 < ax < 2^128: −10 ≤ k ≤ 104. The product's binary point is at bit
    // 256 − k of m ⌊2^256 · 2/π⌋; keep 96 bits below it.
    let k = (bits >> 23) as i32 - 150;
    let low = (256 - 96 - k) as u32;
    // Bits `at`..`at` + 31 of ⌊2^256 · 2/π⌋ (zero above bit 255).
    let word = |i: u32| u64::from(TWO_OVER_PI.get(7usize.wrapping_sub(i as usize)).copied().unwrap_or(0));
    let window = |at: u32| u128::from((((word(at / 32 + 1) << 32) | word(at / 32)) >> (at % 32)) as u32);
    let lo = window(low) | window(low + 32) << 32;
    let hi = window(low + 64) | window(low + 96) << 32;
    // m · (hi 2^64 + lo) mod 2^98: two quadrant bits over 96 fraction bits.
    let product = ((m * hi) << 64).wrapping_add(m * lo);
    let mut quadrant = (product >> 96) as u32 & 3;
    let mut fraction = (product & ((1 << 96) - 1)) as i128;
    if fraction >= 1 << 95 {
        // Nearer the next quadrant.
        fraction -= 1 << 96;
        quadrant += 1;
    }
    // |fraction| 2^-96 quadrants in radians: the top 64 bits times π/2 · 2^62, one rounding to
    // f32, then an exact scaling by 2^-126.
    let magnitude = ((fraction.unsigned_abs() >> 32) * PIO2_FIXED) as f32 * f32::from_bits(0x0080_0000);
    (if fraction < 0 { -magnitude } else { magnitude }, quadrant)
}

/// Cephes' remainder ax − y π/4 for the even octant y, with π/4 in three parts.
#[inline(always)]
fn remainder32<T: Arith<E = f32>>(ax: T, y: T) -> T {
    let c = T::c;
    ((ax - y * c(DP1)) - y * c(DP2)) - y * c(DP3)
}

/// Cephes' minimax polynomials of sin and cos on [−π/4, π/4].
#[inline(always)]
fn poly32<T: Arith<E = f32>>(r: T) -> (T, T) {
    let c = T::c;
    let z = r * r;
    let s = ((c(SF1) * z + c(SF2)) * z - c(SF3)) * z * r + r;
    (s, ((c(CF1) * z - c(CF2)) * z + c(CF3)) * z * z - c(0.5) * z + c(1.0))
}

/// √x in single precision: the Cortex-M4F's VSQRT (14 cycles, no call) on a hard-float ARM
/// target, `libm::sqrtf` elsewhere. (Stable Rust does not yet let inline assembly name a
/// single-precision register class on this target, so the value passes through a core
/// register and s15, which the block declares clobbered: two VMOVs more than ideal.)
#[inline(always)]
pub fn sqrt32(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        let bits: u32;
        // SAFETY: the block moves a value through s15 (declared clobbered) and a core register
        // and executes VSQRT.F32, touching no memory.
        #[allow(unsafe_code)]
        unsafe {
            core::arch::asm!(
                "vmov s15, {x}",
                "vsqrt.f32 s15, s15",
                "vmov {r}, s15",
                x = in(reg) x.to_bits(),
                r = lateout(reg) bits,
                out("s15") _,
                options(pure, nomem, nostack),
            );
        }
        f32::from_bits(bits)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

/// a × b + c, with one rounding where the target has a fused multiply-add instruction (x86-64
/// with the `fma` target feature, as `-C target-cpu=native` on any x86-64 since 2013 enables;
/// AArch64 always), else as `a * b + c` with two. The generated kernels compute the sums of
/// products the generator marks fused (`leg-codegen`'s IR) with it: on a target with FMA one
/// instruction for two and one latency for two, and as before elsewhere, bit for bit.
///
/// Rust does not fuse `a * b + c` by itself (it changes the rounding), and `f64::mul_add` needs
/// `std` (its software fallback is slow, which a kernel without FMA must not pay): hence the
/// target's own instruction where it has one.
#[inline(always)]
pub fn mul_add64(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(all(target_arch = "x86_64", target_feature = "fma"))]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_fmadd_sd, _mm_set_sd};
        // SAFETY: the build enables the `fma` target feature (the cfg above), so every CPU it
        // runs on has VFMADD; the intrinsics touch no memory.
        #[allow(unsafe_code)]
        unsafe {
            _mm_cvtsd_f64(_mm_fmadd_sd(_mm_set_sd(a), _mm_set_sd(b), _mm_set_sd(c)))
        }
    }
    #[cfg(target_arch = "aarch64")]
    {
        use core::arch::aarch64::{vdup_n_f64, vfma_f64, vget_lane_f64};
        // SAFETY: NEON (with FMLA) is part of every AArch64 target; no memory is touched.
        #[allow(unsafe_code)]
        unsafe {
            vget_lane_f64::<0>(vfma_f64(vdup_n_f64(c), vdup_n_f64(a), vdup_n_f64(b)))
        }
    }
    #[cfg(not(any(all(target_arch = "x86_64", target_feature = "fma"), target_arch = "aarch64")))]
    {
        a * b + c
    }
}

/// [`mul_add64`] in single precision (a Cortex-M4F's VFMA is not used: stable Rust has no
/// scalar intrinsic for it there, so the firmware keeps two roundings).
#[inline(always)]
pub fn mul_add32(a: f32, b: f32, c: f32) -> f32 {
    #[cfg(all(target_arch = "x86_64", target_feature = "fma"))]
    {
        use core::arch::x86_64::{_mm_cvtss_f32, _mm_fmadd_ss, _mm_set_ss};
        // SAFETY: the build enables the `fma` target feature (the cfg above), so every CPU it
        // runs on has VFMADD; the intrinsics touch no memory.
        #[allow(unsafe_code)]
        unsafe {
            _mm_cvtss_f32(_mm_fmadd_ss(_mm_set_ss(a), _mm_set_ss(b), _mm_set_ss(c)))
        }
    }
    #[cfg(target_arch = "aarch64")]
    {
        use core::arch::aarch64::{vdup_n_f32, vfma_f32, vget_lane_f32};
        // SAFETY: NEON (with FMLA) is part of every AArch64 target; no memory is touched.
        #[allow(unsafe_code)]
        unsafe {
            vget_lane_f32::<0>(vfma_f32(vdup_n_f32(c), vdup_n_f32(a), vdup_n_f32(b)))
        }
    }
    #[cfg(not(any(all(target_arch = "x86_64", target_feature = "fma"), target_arch = "aarch64")))]
    {
        a * b + c
    }
}

pub mod lanes;
