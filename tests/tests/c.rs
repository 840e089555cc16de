//! The C kernels equal the Rust kernels bit for bit.
//!
//! `build.rs` writes seven kernels (every math function on hostile arguments, the paper's
//! formulas baked and at run time, the derived form on a moving and on a fixed base, the
//! quadruped with a quaternion attitude, and the 6-joint left leg imported from TALOS's URDF)
//! as Rust modules
//! and as C, and compiles the C with `-std=c99 -Wall -Wextra -Wpedantic -Werror
//! -ffp-contract=off -O0` (the optimised C build is the C example's, in CI, on the host and
//! the Cortex-M4F). Both have the flat entry, so one loop calls every function of every
//! kernel on the same 10,000 inputs, in f32 and in f64, and compares the results' bits.
//!
//! The C build with `-O3 -march=native` and contraction (FMA) is compared with a tolerance, and
//! one typed C function is called with leg-kernel's own `repr(C)` values.
#![cfg(c_kernels)]
#![allow(unsafe_code)] // calls into C

use leg_kernel::flat::Function;

mod rust {
    macro_rules! kernels {
        ($($name:ident),*) => {$(
            // Whole kernel modules, of which the test calls the flat entry.
            #[allow(dead_code)]
            pub mod $name {
                include!(concat!(env!("OUT_DIR"), "/", stringify!($name), ".rs"));
            }
        )*};
    }
    kernels!(c_math, c_paper, c_paper_runtime, c_derived, c_fixed, c_quadruped_quaternion, c_talos_leg);
}

/// A flat entry: `(function, input, inputs, output, outputs) -> status`.
type Entry<T> = unsafe extern "C" fn(usize, *const T, usize, *mut T, usize) -> i32;

/// A Rust kernel's flat entry, `call`.
type RustEntry<T> = fn(usize, &[T], &mut [T]) -> Result<(), leg_kernel::flat::CallError>;

/// One kernel: its Rust flat entry, its C build, and its `-O3 -march=native` build when
/// `build.rs` makes one.
struct Kernel {
    name: &'static str,
    functions: &'static [Function],
    rust64: RustEntry<f64>,
    rust32: RustEntry<f32>,
    c64: Entry<f64>,
    c32: Entry<f32>,
    native: Option<(Entry<f64>, Entry<f32>)>,
}

macro_rules! kernel {
    ($name:ident, $lib:literal, $c64:ident, $c32:ident $(; native $native:literal, $n64:ident, $n32:ident)?) => {{
        #[link(name = $lib, kind = "static")]
        unsafe extern "C" {
            fn $c64(f: usize, input: *const f64, inputs: usize, out: *mut f64, outputs: usize) -> i32;
            fn $c32(f: usize, input: *const f32, inputs: usize, out: *mut f32, outputs: usize) -> i32;
        }
        $(
            #[link(name = $native, kind = "static")]
            unsafe extern "C" {
                fn $n64(f: usize, input: *const f64, inputs: usize, out: *mut f64, outputs: usize) -> i32;
                fn $n32(f: usize, input: *const f32, inputs: usize, out: *mut f32, outputs: usize) -> i32;
            }
        )?
        Kernel {
            name: stringify!($name),
            functions: &rust::$name::FUNCTIONS,
            rust64: rust::$name::call::<f64>,
            rust32: rust::$name::call::<f32>,
            c64: $c64,
            c32: $c32,
            native: None $(.or(Some(($n64 as Entry<f64>, $n32 as Entry<f32>))))?,
        }
    }};
}

fn kernels() -> Vec<Kernel> {
    vec![
        kernel!(c_math, "c_math", c_math_call_f64, c_math_call_f32; native "c_math_native", c_math_native_call_f64, c_math_native_call_f32),
        kernel!(c_paper, "c_paper", c_paper_call_f64, c_paper_call_f32),
        kernel!(c_paper_runtime, "c_paper_runtime", c_paper_runtime_call_f64, c_paper_runtime_call_f32),
        kernel!(c_derived, "c_derived", c_derived_call_f64, c_derived_call_f32; native "c_derived_native", c_derived_native_call_f64, c_derived_native_call_f32),
        kernel!(c_fixed, "c_fixed", c_fixed_call_f64, c_fixed_call_f32),
        kernel!(c_quadruped_quaternion, "c_quadruped_quaternion", c_quadruped_quaternion_call_f64, c_quadruped_quaternion_call_f32; native "c_quadruped_quaternion_native", c_quadruped_quaternion_native_call_f64, c_quadruped_quaternion_native_call_f32),
        kernel!(c_talos_leg, "c_talos_leg", c_talos_leg_call_f64, c_talos_leg_call_f32),
    ]
}

/// States per function: as many as the Rust kernels are checked on against the reference.
const STATES: usize = 10_000;

/// A deterministic input: parameters in [0.05, 1.5] (lengths, masses, inertias of a leg's
/// scale and sign), every other entry in [-1.5, 1.5] (angles, rates, attitudes, forces). The
/// kernels' arithmetic is compared, not their physics, so the attitudes need not be unit.
fn input(rng: &mut u64, f: &Function) -> Vec<f64> {
    (0..f.inputs)
        .map(|i| {
            // xorshift64*
            *rng ^= *rng >> 12;
            *rng ^= *rng << 25;
            *rng ^= *rng >> 27;
            let u = (rng.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            if i < f.parameters { 0.05 + 1.45 * u } else { 3.0 * u - 1.5 }
        })
        .collect()
}

/// A random input of function `i` of `k` (f64, and rounded to f32) with the Rust kernel's
/// results in both precisions.
fn rust_at_random(
    k: &Kernel,
    i: usize,
    f: &Function,
    rng: &mut u64,
) -> (Vec<f64>, Vec<f32>, Vec<f64>, Vec<f32>) {
    let x64 = input(rng, f);
    let x32: Vec<f32> = x64.iter().map(|&v| v as f32).collect();
    let mut r64 = vec![0.0; f.outputs];
    (k.rust64)(i, &x64, &mut r64).expect("the Rust entry computes");
    let mut r32 = vec![0.0f32; f.outputs];
    (k.rust32)(i, &x32, &mut r32).expect("the Rust entry computes");
    (x64, x32, r64, r32)
}

/// Calls a C flat entry, asserting it computed.
fn call_c<T: Copy + Default>(entry: Entry<T>, f: usize, input: &[T], outputs: usize) -> Vec<T> {
    let mut out = vec![T::default(); outputs];
    // SAFETY: the pointers are valid for the lengths passed; the entry reads `inputs` and
    // writes `outputs` scalars after checking both against the function's.
    let status = unsafe { entry(f, input.as_ptr(), input.len(), out.as_mut_ptr(), out.len()) };
    assert_eq!(status, 0, "the C entry refused function {f}");
    out
}

/// Bits of a result, every NaN as one (C and Rust may carry different NaN payloads through
/// the same operations only if the compiler reorders them, which the bit-for-bit build
/// forbids; a NaN is still a NaN wherever it came from).
trait Bits: Copy {
    fn bits(self) -> u64;
}
impl Bits for f64 {
    fn bits(self) -> u64 {
        if self.is_nan() { u64::MAX } else { self.to_bits() }
    }
}
impl Bits for f32 {
    fn bits(self) -> u64 {
        if self.is_nan() { u64::MAX } else { u64::from(self.to_bits()) }
    }
}

#[test]
fn c_kernels_equal_rust_kernels_bit_for_bit() {
    let mut report = Vec::new();
    let mut compared = 0usize;
    for k in kernels() {
        let mut rng = 0x5eed_c0de_u64 ^ k.name.len() as u64;
        for (i, f) in k.functions.iter().enumerate() {
            let mut first: Option<String> = None;
            let mut differing = 0;
            for _ in 0..STATES {
                let (x64, x32, r64, r32) = rust_at_random(&k, i, f, &mut rng);
                let c64 = call_c(k.c64, i, &x64, f.outputs);
                let c32 = call_c(k.c32, i, &x32, f.outputs);
                compared += 2 * f.outputs;
                let same = r64.iter().zip(&c64).all(|(a, b)| a.bits() == b.bits())
                    && r32.iter().zip(&c32).all(|(a, b)| a.bits() == b.bits());
                if !same {
                    differing += 1;
                    first.get_or_insert_with(|| {
                        format!("input {x64:?}\n  Rust f64 {r64:?}\n  C    f64 {c64:?}\n  Rust f32 {r32:?}\n  C    f32 {c32:?}")
                    });
                }
            }
            if let Some(example) = first {
                report.push(format!(
                    "{}::{}: {differing} of {STATES} inputs differ; the first:\n  {example}",
                    k.name, f.name
                ));
            }
        }
    }
    assert!(report.is_empty(), "C and Rust differ:\n{}", report.join("\n"));
    eprintln!("{compared} results equal to the bit");
}

#[link(name = "c_math_soft", kind = "static")]
unsafe extern "C" {
    fn c_math_soft_call_f64(f: usize, input: *const f64, inputs: usize, out: *mut f64, outputs: usize)
    -> i32;
    fn c_math_soft_call_f32(f: usize, input: *const f32, inputs: usize, out: *mut f32, outputs: usize)
    -> i32;
}

/// Arguments where math functions go wrong: signed zeros, subnormals of both precisions,
/// the edges of asin's domain, multiples of π/2 and their neighbours (where the reduction
/// cancels), the ends of the reductions (1e5 and beyond), arguments that need the large
/// reduction up to f64::MAX, infinities and NaN; then 2,000 random magnitudes from 1e-30 to
/// 1e300, and all of them negated.
fn hostile() -> Vec<f64> {
    let mut v = vec![
        0.0,
        5e-324,
        1e-310,
        1e-40,
        1e-8,
        0.5,
        1.0,
        1.0 - f64::EPSILON / 2.0,
        1.0 + f64::EPSILON,
        1e5,
        1e5 + 0.5,
        1e6,
        39000.0,
        1e9,
        1e15,
        1e22,
        1e38,
        3.4e38,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    for k in [1.0, 2.0, 3.0, 4.0, 7.0, 1e3, 1e5, 1e8] {
        let x: f64 = k * core::f64::consts::FRAC_PI_2;
        v.extend([x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits() - 1)]);
    }
    // tanh's and expm1's ranges (their branches switch at |x| = 0.2554, 0.5493, 10 and 20,
    // and 2x at 0.5 ln 2, 1.5 ln 2, 27 ln 2 and 56 ln 2): every 0.01 to 45.
    v.extend((1..4500).map(|i| f64::from(i) * 0.01));
    let mut rng = 0xbad_a7e5_u64;
    for _ in 0..2000 {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let e = (rng % 330) as i32 - 30;
        let m = 1.0 + (rng >> 20) as f64 / (1u64 << 44) as f64;
        v.push(m * 10f64.powi(e));
    }
    let negated: Vec<f64> = v.iter().map(|x| -x).collect();
    v.extend(negated);
    v
}

#[test]
fn c_math_equals_rust_math_on_hostile_arguments() {
    let k = &kernels()[0];
    assert_eq!(k.name, "c_math");
    let f = &k.functions[0];
    let names = ["sin", "cos", "tan", "asin", "acos", "sqrt", "abs", "tanh", "sign", "atan2", "sin·cos"];
    assert_eq!(f.outputs, names.len());
    let args = hostile();
    let soft: (Entry<f64>, Entry<f32>) = (c_math_soft_call_f64, c_math_soft_call_f32);
    let mut compared = 0;
    for (i, &a) in args.iter().enumerate() {
        let b = args[(i * 7 + 3) % args.len()];
        let x64 = [a, b];
        let x32 = [a as f32, b as f32];
        let mut r64 = vec![0.0; f.outputs];
        (k.rust64)(0, &x64, &mut r64).expect("the Rust entry computes");
        let mut r32 = vec![0.0f32; f.outputs];
        (k.rust32)(0, &x32, &mut r32).expect("the Rust entry computes");
        for (build, (c64, c32)) in [("C", (k.c64, k.c32)), ("C with LEG_SOFT_MATH", soft)] {
            let c64 = call_c(c64, 0, &x64, f.outputs);
            let c32 = call_c(c32, 0, &x32, f.outputs);
            for (j, name) in names.iter().enumerate() {
                assert_eq!(
                    r64[j].bits(),
                    c64[j].bits(),
                    "{build} f64 {name}({a:e}, {b:e}): Rust {:e}, C {:e}",
                    r64[j],
                    c64[j]
                );
                assert_eq!(
                    r32[j].bits(),
                    c32[j].bits(),
                    "{build} f32 {name}({:e}, {:e}): Rust {:e}, C {:e}",
                    x32[0],
                    x32[1],
                    r32[j],
                    c32[j]
                );
                compared += 2;
            }
        }
    }
    eprintln!("{compared} results of the math functions equal to the bit");
}

/// How far the `-O3 -march=native` build (contraction allowed: every a·b + c may become one
/// fused multiply-add, rounded once instead of twice) may drift: each fusion changes a result
/// by at most an ulp of its terms, and the kernels' chains of a few hundred operations can
/// amplify that by the conditioning of the mass matrix (forward dynamics solves with it). The
/// bound is in ulps of the result's largest entry: 1,000, where these kernels reach 25 (f64)
/// and 43 (f32) on this machine's AVX-512 build, leaving room for another compiler's choice of
/// what to fuse; a wrong term changes a result by about its own size, 10^7 (f32) to 10^15 (f64)
/// ulps of it.
const NATIVE_ULPS: f64 = 1e3;

#[test]
fn c_kernels_built_with_fma_agree_with_rust_to_rounding() {
    // The largest difference seen, in ulps of the result's scale, per precision.
    let mut worst = [(0.0f64, String::new()), (0.0f64, String::new())];
    let (tol64, tol32) = (NATIVE_ULPS * f64::EPSILON, NATIVE_ULPS * f64::from(f32::EPSILON));
    let mut bad = Vec::new();
    let (mut total, mut changed) = (0usize, 0usize);
    for k in kernels() {
        let Some((native64, native32)) = k.native else { continue };
        let mut rng = 0xfa57_u64 ^ k.name.len() as u64;
        for (i, f) in k.functions.iter().enumerate() {
            for _ in 0..STATES / 10 {
                let (x64, x32, r64, r32) = rust_at_random(&k, i, f, &mut rng);
                let n64 = call_c(native64, i, &x64, f.outputs);
                let n32: Vec<f64> = call_c(native32, i, &x32, f.outputs).into_iter().map(f64::from).collect();
                let r32: Vec<f64> = r32.into_iter().map(f64::from).collect();
                for (rust, native, tol, p) in [(&r64, &n64, tol64, "f64"), (&r32, &n32, tol32, "f32")] {
                    let scale = rust.iter().filter(|v| v.is_finite()).fold(1.0f64, |m, v| m.max(v.abs()));
                    // Near-singular mass matrices (random parameters and states) give results
                    // that rounding alone decides; they are left to the bit-for-bit test.
                    if scale > 1e6 || rust.iter().any(|v| !v.is_finite()) {
                        continue;
                    }
                    total += rust.len();
                    changed += rust.iter().zip(native).filter(|(a, b)| a != b).count();
                    let err = rust.iter().zip(native).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
                    let w = &mut worst[usize::from(p == "f32")];
                    if err / (tol / NATIVE_ULPS) > w.0 {
                        *w = (err / (tol / NATIVE_ULPS), format!("{}::{}", k.name, f.name));
                    }
                    if err.is_nan() || err > tol {
                        bad.push(format!(
                            "{}::{} {p}: {err:e} of the result's scale (bound {tol:e})",
                            k.name, f.name
                        ));
                    }
                }
            }
        }
    }
    bad.dedup();
    assert!(bad.is_empty(), "the native build drifts:\n{}", bad.join("\n"));
    eprintln!(
        "native build: {changed} of {total} results differ from Rust's; the largest difference {:.0} ulps of the result's scale in f64 ({}), {:.0} in f32 ({})",
        worst[0].0, worst[0].1, worst[1].0, worst[1].1
    );
    // Contraction must have happened, or this test compares the bit-for-bit build again.
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        assert!(changed > 0, "the native build fused nothing");
    }
}

mod typed {
    //! The typed C functions take leg-kernel's values as they are in memory.
    use leg_kernel::{BodyMotion, Euler321, GroundForce, InverseDynamicsWrench, JointState};

    unsafe extern "C" {
        fn c_derived_inverse_dynamics_f64(
            state: *const JointState<f64, 4>,
            qdd: *const [f64; 4],
            body: *const BodyMotion<f64, Euler321<f64>>,
            force: *const GroundForce<f64>,
            tau: *mut [f64; 4],
        );
        fn c_derived_inverse_dynamics_wrench_f32(
            state: *const JointState<f32, 4>,
            qdd: *const [f32; 4],
            body: *const BodyMotion<f32, Euler321<f32>>,
            force: *const GroundForce<f32>,
        ) -> InverseDynamicsWrench<f32, 4>;
    }

    #[test]
    fn typed_c_functions_take_leg_kernel_values() {
        use super::rust::c_derived as leg;
        let state = JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.5, -1.0, 2.0, 0.1] };
        let qdd = [0.3, -0.2, 0.1, 0.0];
        let body = BodyMotion {
            attitude: Euler321([0.05, -0.1, 0.2]),
            omega0: [0.1, 0.2, -0.3],
            alpha0: [0.0, 0.5, 0.1],
            r0dd: [0.2, 0.0, 1.0],
        };
        let force = GroundForce([1.0, -2.0, 30.0]);
        let mut tau = [0.0; 4];
        // SAFETY: the C function reads the four values and writes four doubles to `tau`.
        unsafe { c_derived_inverse_dynamics_f64(&state, &qdd, &body, &force, &mut tau) };
        let want = leg::inverse_dynamics(&state, &qdd, &body, &force);
        assert_eq!(tau.map(f64::to_bits), want.map(f64::to_bits));

        let f32s = |a: [f64; 3]| a.map(|v| v as f32);
        let state = JointState { q: state.q.map(|v| v as f32), qd: state.qd.map(|v| v as f32) };
        let qdd = qdd.map(|v| v as f32);
        let body = BodyMotion {
            attitude: Euler321(f32s(body.attitude.0)),
            omega0: f32s(body.omega0),
            alpha0: f32s(body.alpha0),
            r0dd: f32s(body.r0dd),
        };
        let force = GroundForce(f32s(force.0));
        // SAFETY: the C function reads the four values and returns the struct by value.
        let got = unsafe { c_derived_inverse_dynamics_wrench_f32(&state, &qdd, &body, &force) };
        let want = leg::inverse_dynamics_wrench(&state, &qdd, &body, &force);
        assert_eq!(got, want);
        assert!(want.tau.iter().all(|t| t.is_finite()), "a state whose torques are numbers");
    }
}
