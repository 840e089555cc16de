//! What a generated leg kernel is called through, without the kernels: the scalar trait the
//! kernels are generic over ([`Scalar`]), their typed inputs ([`input`]) and grouped outputs
//! ([`output`]), the traits of a kernel as a value ([`model`]), and dual numbers for exact
//! derivatives ([`dual`]).
//!
//! `leg-kernel` re-exports all of it, and generated code names these items through the kernel
//! crate (`::leg_kernel::Scalar`); code that is generic over kernels — a simulator, or the
//! command line's interpreted kernel — depends on this crate alone.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod dual;
pub mod input;
pub mod model;
pub mod output;
mod scalar;
pub use input::{
    BaseAcceleration, BodyMotion, Contacts, Down, Euler321, EulerAccelerations, EulerRates, FreeFlyer,
    GroundForce, GroundForceFoot, JointState, Quaternion, RotationMatrix, Stance,
};
pub use output::{ControlStep, ForwardDynamicsPartials, InverseDynamicsPartials, InverseDynamicsWrench};
pub use scalar::Scalar;
