//! Batches: `batch::map` over slices, and `batch::map_lanes` running the generated body on SIMD
//! lanes (f64x4, f32x8), against the scalar kernel state by state. 1,001 states, so that the
//! last group of lanes is partial.
//!
//! Exact: the lanes run the same body with IEEE lane arithmetic and the kernels' own sin/cos,
//! whose lanes give each lane the scalar function's bits (`tests/trig.rs`), so every state's
//! result is the scalar kernel's to the last bit.

use leg_kernel::batch::{self, LengthMismatch};
use leg_kernel::{Euler321, wright1999_derived as k};
use leg_tests::{samples, typed, wright};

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
    assert_eq!(got, want, "inverse dynamics, f64x4 lanes vs scalar");
    let mut h = vec![[[0.0; 4]; 4]; x.len()];
    batch::map_lanes(&x, &mut h, |w| k::mass_matrix(&w.0.q)).expect("equal lengths");
    let want: Vec<[[f64; 4]; 4]> = x.iter().map(|xi| k::mass_matrix(&xi.0.q)).collect();
    assert_eq!(h, want, "mass matrix, f64x4 lanes vs scalar");
}

#[test]
fn f32_lanes_give_the_scalar_kernel() {
    let x = inputs::<f32>(1001);
    let want: Vec<[f32; 4]> = x.iter().map(id).collect();
    let mut got = vec![[f32::NAN; 4]; x.len()];
    batch::map_lanes(&x, &mut got, |w| id(&w)).expect("equal lengths");
    assert_eq!(got, want, "inverse dynamics, f32x8 lanes vs scalar");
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
