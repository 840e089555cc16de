//! The kernels' own sine and cosine (`leg_kernel::Scalar::sin_cos`) against references more
//! precise than their results, as libm's accuracy is stated: errors in ulps of the exact value.
//!
//! - f64, |x| ≤ 1e5 rad: ≤ 2 ulp, against a double-double evaluation (reduction by π/2 in three
//!   pieces, 161 bits, and the Taylor series to 1e-34), at uniform, small and near-multiple-of-π/2
//!   arguments. Beyond 1e5 and for non-finite x the kernels use `libm::sincos`: checked equal.
//! - f32: every f32 in 2^-12 ≤ |x| ≤ 8192 rad (419 million arguments, both signs), against f64
//!   libm rounded: ≤ 2 ulp of the result where |sin| or |cos| ≥ 1/8, else ≤ 2^-26 absolute (near
//!   a zero the three-part Cody–Waite reduction's absolute error bounds the result, not its
//!   size); below 2^-12 sin x = x and cos x = 1 to the last bit, checked on a sample; beyond 8192
//!   rad (the exact integer reduction) the same bounds on 20,000 arguments in every binade to
//!   f32::MAX; NaN and ±∞ give NaN.
//! - Lanes (`wide`'s f64x4 and f32x8, as the batches use them): each lane's bits are the scalar
//!   kernel's, NaN and ±∞ and arguments beyond the fast ranges mixed into the vectors.
//!
//! Measured on 2026-12-22 (baseline x86-64; the polynomials by Estrin's scheme, 1.533 in Horner's
//! order): f64 1.541 ulp at worst over 777,330 arguments (libm 0.765 against the same reference); f32 1.562 ulp and 1.118e-8 absolute over all 419,430,402 arguments to 8192
//! rad, 1.532 ulp and 1.119e-8 beyond.

use leg_codegen::rng::Rng;
use leg_kernel::Scalar;

/// A double-double number hi + lo.
#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd(p, a.mul_add(b, -p))
}

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.0, o.0);
        let t = two_sum(self.1, o.1);
        let v = two_sum(s.0, s.1 + t.0);
        two_sum(v.0, v.1 + t.1)
    }
    fn neg(self) -> Dd {
        Dd(-self.0, -self.1)
    }
    fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.0, o.0);
        two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
    }
    fn scale(self, k: f64) -> Dd {
        let p = two_prod(self.0, k);
        two_sum(p.0, p.1 + self.1 * k)
    }
}

/// π/2 in three doubles (hi, mid, lo: 0x3FF921FB54442D18, 0x3C91A62633145C07,
/// 0xB91F1976B7ED8FBC).
const PIO2: [f64; 3] = [
    f64::from_bits(0x3FF9_21FB_5444_2D18),
    f64::from_bits(0x3C91_A626_3314_5C07),
    f64::from_bits(0xB91F_1976_B7ED_8FBC),
];

/// sin x and cos x in double-double.
fn reference(x: f64) -> (Dd, Dd) {
    let k = (x / PIO2[0]).round();
    // x − k π/2: each product exact in double-double.
    let r =
        Dd(x, 0.0).add(two_prod(k, PIO2[0]).neg()).add(two_prod(k, PIO2[1]).neg()).add(Dd(-k * PIO2[2], 0.0));
    // Taylor series of sin and cos at r, |r| ≤ π/4 (+ a little).
    let r2 = r.mul(r);
    let (mut s, mut c) = (r, Dd(1.0, 0.0));
    let (mut ts, mut tc) = (r, Dd(1.0, 0.0));
    for n in 1..=30 {
        let n = n as f64;
        ts = ts.mul(r2).scale(-1.0 / ((2.0 * n) * (2.0 * n + 1.0)));
        tc = tc.mul(r2).scale(-1.0 / ((2.0 * n - 1.0) * (2.0 * n)));
        s = s.add(ts);
        c = c.add(tc);
    }
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

/// |got − exact| in ulps of the exact value.
fn ulps(got: f64, exact: Dd) -> f64 {
    let err = ((got - exact.0) - exact.1).abs();
    let ulp = if exact.0 == 0.0 {
        f64::MIN_POSITIVE
    } else {
        f64::EPSILON * 2f64.powi(exact.0.abs().log2().floor() as i32)
    };
    err / ulp
}

#[test]
fn f64_within_two_ulp_to_1e5_rad() {
    let mut rng = Rng::new(2018);
    let mut args: Vec<f64> = Vec::new();
    args.extend((0..300_000).map(|_| rng.sym(1e5)));
    args.extend((0..300_000).map(|_| rng.sym(2.0 * std::f64::consts::PI)));
    // Small magnitudes down to 1e-300.
    args.extend((0..50_000).map(|_| rng.sym(1.0) * 10f64.powf(-300.0 * rng.unit())));
    // The doubles nearest multiples of π/2, and their neighbours: the reduction's hard cases.
    for k in (1..63_662i64).step_by(7) {
        let x = (k as f64) * PIO2[0];
        for d in -3i64..=3 {
            let y = f64::from_bits((x.to_bits() as i64 + d) as u64);
            args.extend([y, -y]);
        }
    }
    let (mut worst, mut at) = (0.0f64, 0.0);
    let mut against_libm = 0.0f64;
    for &x in &args {
        let (s, c) = Scalar::sin_cos(x);
        let (rs, rc) = reference(x);
        let e = ulps(s, rs).max(ulps(c, rc));
        if e > worst {
            (worst, at) = (e, x);
        }
        let (ls, lc) = libm::sincos(x);
        against_libm = against_libm.max(ulps(ls, rs)).max(ulps(lc, rc));
    }
    eprintln!(
        "f64 sin_cos over {} arguments: largest error {worst:.3} ulp at x = {at:e} (libm's own: {against_libm:.3} ulp)",
        args.len()
    );
    assert!(worst <= 2.0, "{worst} ulp at {at:e}");
    // The reference is itself right: libm is within its documented 1 ulp of it.
    assert!(against_libm <= 1.0, "libm against the reference: {against_libm} ulp");
}

#[test]
fn f64_beyond_1e5_and_non_finite_is_libm() {
    let mut rng = Rng::new(7);
    for _ in 0..10_000 {
        let x = rng.sym(1.0).signum() * 1.0001e5 * 10f64.powf(300.0 * rng.unit());
        assert_eq!(Scalar::sin_cos(x), libm::sincos(x));
    }
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = Scalar::sin_cos(x);
        assert!(s.is_nan() && c.is_nan());
    }
}

/// f32 error: in ulps of the f32 rounding of the exact value, or, near a zero, in absolute terms.
fn f32_error(got: f32, exact: f64) -> (f64, f64) {
    let r = exact as f32;
    let ulp =
        f64::from(f32::EPSILON) * 2f64.powi(f64::from(r.abs()).log2().floor() as i32).max(2f64.powi(-126));
    let err = (f64::from(got) - exact).abs();
    (err / ulp, err)
}

#[test]
fn f32_every_argument_to_8192_rad() {
    // Two threads, one per core, each taking every other exponent's binade.
    let worst = |bits: std::ops::Range<u32>| {
        let mut w = (0.0f64, 0.0f64, 0.0f32);
        for b in bits {
            let x = f32::from_bits(b);
            for x in [x, -x] {
                let (s, c) = Scalar::sin_cos(x);
                let (es, ec) = libm::sincos(f64::from(x));
                for (got, exact) in [(s, es), (c, ec)] {
                    let (u, a) = f32_error(got, exact);
                    // Relative where the value is away from a zero, absolute near one.
                    let u = if exact.abs() < 2f64.powi(-3) { 0.0 } else { u };
                    let a = if exact.abs() < 2f64.powi(-3) { a } else { 0.0 };
                    if u > w.0 || a > w.1 {
                        w = (w.0.max(u), w.1.max(a), x);
                    }
                }
            }
        }
        w
    };
    let (lo, hi) = ((2f32).powi(-12).to_bits(), 8192f32.to_bits());
    let mid = lo + (hi - lo) / 2;
    let other = std::thread::spawn(move || worst(mid..hi + 1));
    let (u1, a1, x1) = worst(lo..mid);
    let (u2, a2, x2) = other.join().expect("the thread finishes");
    let (u, a) = (u1.max(u2), a1.max(a2));
    eprintln!(
        "f32 sin_cos over every f32 with 2^-12 ≤ |x| ≤ 8192 ({} arguments): {u:.3} ulp where |value| ≥ 1/8 (near x = {}), {a:.3e} absolute near zeros",
        2 * (hi - lo + 1),
        if u1 >= u2 { x1 } else { x2 }
    );
    assert!(u <= 2.0, "{u} ulp");
    assert!(a <= 2f64.powi(-26), "{a:e} absolute");
}

#[test]
fn f32_small_and_large_arguments() {
    let mut rng = Rng::new(11);
    // Below 2^-12: the polynomials give x and 1 to the last bit.
    for _ in 0..100_000 {
        let x = (rng.sym(1.0) * 2f64.powi(-12) * 10f64.powf(-30.0 * rng.unit())) as f32;
        let (s, c) = Scalar::sin_cos(x);
        assert!(s == x && c == 1.0, "{x:e}: {s:e}, {c}");
    }
    // Beyond 8192 rad, every binade to f32::MAX, by the exact reduction: the same bounds as the
    // exhaustive range's.
    let (mut u, mut a) = (0.0f64, 0.0f64);
    for exponent in 141u32..=254 {
        for _ in 0..20_000 {
            let x = f32::from_bits(exponent << 23 | (rng.next_u64() as u32 & 0x7f_ffff));
            for x in [x, -x] {
                let (s, c) = Scalar::sin_cos(x);
                let (es, ec) = libm::sincos(f64::from(x));
                for (got, exact) in [(s, es), (c, ec)] {
                    let (ui, ai) = f32_error(got, exact);
                    if exact.abs() < 2f64.powi(-3) {
                        a = a.max(ai);
                    } else {
                        u = u.max(ui);
                    }
                }
            }
        }
    }
    eprintln!(
        "f32 sin_cos beyond 8192 rad (4,560,000 arguments): {u:.3} ulp where |value| ≥ 1/8, {a:.3e} absolute near zeros"
    );
    assert!(u <= 2.0 && a <= 2f64.powi(-26), "{u} ulp, {a:e} absolute");
    for x in [f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
        let (s, c) = Scalar::sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
}

/// Arguments for the lane tests: ordinary angles, the reduction's hard cases, and the ones the
/// scalar functions send elsewhere (NaN, ±∞, beyond their fast range), shuffled so that every
/// kind shares vectors with the others.
fn lane_arguments(rng: &mut Rng, fast_range: f64) -> Vec<f64> {
    let mut args: Vec<f64> = (0..40_000).map(|_| rng.sym(10.0)).collect();
    args.extend((0..40_000).map(|_| rng.sym(fast_range)));
    args.extend((1..2_000).map(|k| k as f64 * PIO2[0]));
    args.extend([0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -3e5, 2.0 * fast_range]);
    args.extend((0..200).map(|_| rng.sym(1e9)));
    for i in (1..args.len()).rev() {
        args.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    args
}

#[test]
fn lanes_give_each_lane_the_scalar_bits() {
    use wide::{f32x8, f64x4};
    let mut rng = Rng::new(4);
    let args = lane_arguments(&mut rng, 1e5);
    for chunk in args.chunks_exact(4) {
        let x: [f64; 4] = chunk.try_into().expect("four");
        let (s, c) = Scalar::sin_cos(f64x4::new(x));
        for (i, &xi) in x.iter().enumerate() {
            let (ws, wc) = Scalar::sin_cos(xi);
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(same(s.to_array()[i], ws) && same(c.to_array()[i], wc), "f64x4 lane {i} at x = {xi:e}");
        }
    }
    let args = lane_arguments(&mut rng, 8192.0);
    for chunk in args.chunks_exact(8) {
        let x: [f32; 8] = core::array::from_fn(|i| chunk[i] as f32);
        let (s, c) = Scalar::sin_cos(f32x8::new(x));
        for (i, &xi) in x.iter().enumerate() {
            let (ws, wc) = Scalar::sin_cos(xi);
            let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(same(s.to_array()[i], ws) && same(c.to_array()[i], wc), "f32x8 lane {i} at x = {xi:e}");
        }
    }
}
