//! Dynamics kernels of the Wright (1999) four-link leg, generated at compile time from
//! `specs/wright1999.yaml` by `leg-derive`. Nothing of the mathematics here is written by hand:
//! change the spec and the kernel changes.
//!
//! Kernels of the paper's leg, all from `specs/wright1999.yaml`:
//! - [`wright1999`]: the paper's formulas (corrected), link parameters baked into constants (the
//!   firmware build);
//! - [`wright1999_runtime`]: the same formulas, link parameters read from a
//!   [`wright1999_runtime::Params`] argument (design studies, identification);
//! - [`wright1999_derived`]: the dynamics derived by the generator from the spec's kinematics
//!   (the same functions and signatures, about a third of the operations for inverse dynamics).
//!
//! And other legs, derived from their kinematics alone (`specs/`): [`planar3`] (three parallel
//! joints, no foot), [`quadruped`] (hip abduction, hip and knee flexion, full inertia tensors) and
//! [`wright1999_offaxis`] (the paper's leg with off-axis centres of mass and full inertias, where
//! the paper's formulas no longer hold).
//!
//! [`ik`] adds the closed-form inverse kinematics (eq 43): its formulas are generated too, only
//! the choice of branch and the reach checks are written by hand. [`checked`] is forward
//! dynamics that reports a singular mass matrix (degenerate runtime parameters) as an error.
//! [`batch`] evaluates a kernel over slices of states, with the `simd` feature on SIMD lanes.
//! [`model`] has the traits every module's `Kernel` type implements (a kernel as a value, for
//! generic code); [`linear`] turns any kernel into its continuous and discrete state-space form;
//! [`sensitivity`] gives a runtime kernel's outputs' exact derivatives by its parameters.
//!
//! Contracts: no generated function can panic (straight-line IEEE arithmetic; the firmware build
//! in CI proves that no panic machinery is linked) or allocate. A NaN in an input entry a
//! function reads (its doc lists them) gives a NaN in its result; infinities propagate as IEEE
//! says, which is not always to an infinity (atan2(∞, 1) = π/2). [`ik`] and [`checked`] are the
//! calls that can fail, and return `Result`.
//!
//! Every generated function is straight-line code, generic over [`Scalar`] (f32, f64 and, with
//! the `simd` feature, SIMD lanes), whose arguments are the typed values of [`input`] (both from
//! `leg-interface`, re-exported here; generated code names them through this crate): the
//! signature of each standard output is declared (docs/spec.md, "Standard outputs") and depends
//! only on the joint count and the spec's base, never on the parameters' values.
//!
//! ```
//! use leg_kernel::wright1999 as leg;
//! let x = leg::JointState { q: [0.1f64, 0.4, -0.8, 0.3], qd: [0.5, -1.0, 2.0, 0.0] };
//! let qdd = [0.0; 4];
//! // A body at rest, level (Euler angles zero), no ground contact.
//! let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
//! let contact = leg::GroundForce([0.0; 3]);
//! // The motor torques holding the leg in this motion.
//! let tau = leg::inverse_dynamics(&x, &qdd, &body, &contact);
//! // Forward dynamics takes them back to the accelerations.
//! let back = leg::forward_dynamics(&x, &tau, &body, &contact);
//! assert!(back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() < 1e-9));
//! let h: [[f32; 4]; 4] = leg::mass_matrix(&[0.1f32, 0.4, -0.8, 0.3]);
//! assert_eq!(h[0][1], 0.0); // the paper's block structure
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

// The generated code names the scalar trait `::leg_kernel::Scalar`, as it does in other crates.
extern crate self as leg_kernel;

pub mod batch;
pub mod checked;
pub mod flat;
pub mod ik;
pub mod linear;
pub mod model;
pub mod sensitivity;
pub use leg_interface::input::{
    BaseAcceleration, BodyMotion, Contacts, Down, Euler321, EulerAccelerations, EulerRates, FreeFlyer,
    GroundForce, GroundForceFoot, JointState, Quaternion, RotationMatrix, Stance,
};
pub use leg_interface::output::{
    ControlStep, ForwardDynamicsPartials, InverseDynamicsPartials, InverseDynamicsWrench,
};
pub use leg_interface::{Scalar, input, output};

/// Whether `x` is finite: false for NaN (every comparison is) and for ±∞.
fn finite<T: Scalar + PartialOrd>(x: T) -> bool {
    x.abs() < T::from_f64(f64::INFINITY)
}

// The README's examples are doctests of this crate.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
mod readme {}

leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml");
leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", params = runtime, module = wright1999_runtime);
leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, module = wright1999_derived);
leg_derive::leg_kernel!(spec = "../specs/planar3.yaml", form = derived);
leg_derive::leg_kernel!(spec = "../specs/quadruped.yaml", form = derived);
leg_derive::leg_kernel!(spec = "../specs/wright1999_offaxis.yaml", form = derived);
