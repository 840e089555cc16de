//! Batches: `batch::map` over slices, and `batch::map_lanes` running the generated body on SIMD
//! lanes (f64x4, f32x8), against the scalar kernel state by state. 1,001 states, so that the
//! last group of lanes is partial.
//!
//! Tolerances, of each output's scale: the lanes run the same body and differ from the scalar
//! kernel only in sin/cos (wide's Cephes polynomials against libm, a few ulps), whose rounding
//! the kernel carries like any other. The scalar kernel's own error against the reference is
//! 7.2e-16 (f64) and 4.9e-7 (f32) of scale over 10,000 states; two such evaluations may differ by
//! a small multiple of it: 1e-14 for f64 lanes, 4e-6 for f32 lanes (measured 2.0e-15, 1.1e-6).

use leg_kernel::batch::{self, LengthMismatch};
use leg_kernel::{Euler321, wright1999_derived as k};
use leg_tests::{Worst, flat, samples, scale, typed, vec_of, wright};

/// One state's arguments of inverse dynamics, as the kernel takes them.
type Inputs<T> = (k::JointState<T>, [T; 4], k::Body<T>, k::GroundForce<T>);

fn inputs<T: leg_kernel::Scalar>(n: usize) -> Vec<Inputs<T>> {
    let chain = leg_codegen::validate::reference::Chain::from_spec(&wright());
    samples(&chain, n, 7)
        .iter()
        .map(|x| {
            let a = typed::<T, 4, Euler321<T>>(x);
            (a.state, a.qdd, a.body, a.force)
        })
        .collect()
}

fn id<T: leg_kernel::Scalar>(x: &Inputs<T>) -> [T; 4] {
    k::inverse_dynamics(&x.0, &x.1, &x.2, &x.3)
}

fn rows<T: Copy + Into<f64>>(v: &[[T; 4]]) -> Vec<Vec<f64>> {
    v.iter().map(|r| vec_of(*r)).collect()
}

fn compare(name: &str, tol: f64, got: &[Vec<f64>], want: &[Vec<f64>]) {
    let mut w = Worst::new(name, tol);
    for (i, (g, e)) in got.iter().zip(want).enumerate() {
        w.see_all(g, e, scale(e, 1.0), i);
    }
    w.assert();
}

#[test]
fn slices_give_the_scalar_kernel_state_by_state() {
    let x = inputs::<f64>(1001);
    let want: Vec<[f64; 4]> = x.iter().map(id).collect();
    let mut got = vec![[0.0; 4]; x.len()];
    batch::map(&x, &mut got, id).expect("equal lengths");
    assert_eq!(got, want);
}

#[test]
fn f64_lanes_give_the_scalar_kernel() {
    let x = inputs::<f64>(1001);
    let want: Vec<[f64; 4]> = x.iter().map(id).collect();
    let mut got = vec![[f64::NAN; 4]; x.len()];
    batch::map_lanes(&x, &mut got, |w| id(&w)).expect("equal lengths");
    compare("inverse dynamics, f64x4 lanes vs scalar", 1e-14, &rows(&got), &rows(&want));
    let mut h = vec![[[0.0; 4]; 4]; x.len()];
    batch::map_lanes(&x, &mut h, |w| k::mass_matrix(&w.0.q)).expect("equal lengths");
    let want: Vec<Vec<f64>> = x.iter().map(|xi| flat(k::mass_matrix(&xi.0.q))).collect();
    compare(
        "mass matrix, f64x4 lanes vs scalar",
        1e-14,
        &h.iter().map(|m| flat(*m)).collect::<Vec<_>>(),
        &want,
    );
}

#[test]
fn f32_lanes_give_the_scalar_kernel() {
    let x = inputs::<f32>(1001);
    let want: Vec<[f32; 4]> = x.iter().map(id).collect();
    let mut got = vec![[f32::NAN; 4]; x.len()];
    batch::map_lanes(&x, &mut got, |w| id(&w)).expect("equal lengths");
    compare("inverse dynamics, f32x8 lanes vs scalar", 4e-6, &rows(&got), &rows(&want));
}

#[test]
fn mismatched_lengths_are_an_error_and_write_nothing() {
    let x = inputs::<f64>(5);
    let mut out = vec![[7.0; 4]; 4];
    let err = LengthMismatch { inputs: 5, outputs: 4 };
    assert_eq!(batch::map(&x, &mut out, id), Err(err));
    assert_eq!(batch::map_lanes(&x, &mut out, |w| id(&w)), Err(err));
    assert!(out.iter().all(|o| *o == [7.0; 4]));
    assert_eq!(err.to_string(), "5 inputs but room for 4 outputs");
    let mut none: Vec<[f64; 4]> = Vec::new();
    assert_eq!(batch::map_lanes(&x[..0], &mut none, |w| id(&w)), Ok(()));
}
