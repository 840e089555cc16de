//! A kernel as a value: every generated module has a type `Kernel` that implements the traits
//! (defined in `leg-interface`, re-exported here) of the standard outputs it has, so that generic code (a simulator, a linearisation, a
//! controller, a batch) takes any kernel without macros of its own.
//!
//! A kernel with baked parameters is the zero-sized `leg::Kernel`; one with runtime parameters
//! is `leg::Kernel { params }`, its functions evaluated with those parameters. The traits'
//! methods are the module's functions with the same arguments, except that the body's motion
//! and attitude are the kernel's own types ([`Leg::Body`], [`Leg::Attitude`]): the moving-base
//! input types, or [`Fixed`] on a fixed base (a leg on a rig), where the module's functions take
//! no body argument at all. Which traits a kernel implements follows from the outputs it has
//! (the interface's `KERNEL_TRAITS` table): every derived kernel has them all.
//!
//! ```
//! use leg_kernel::model::{ForwardDynamics, Leg, MassMatrix};
//! use leg_kernel::{JointState, GroundForce, Scalar};
//!
//! // Any leg, any base, any scalar: the kinetic energy ½ q̇ᵀ H q̇ and one explicit Euler step.
//! fn kinetic<T: Scalar, const N: usize>(k: &impl MassMatrix<T, N>, x: &JointState<T, N>) -> T {
//!     let h = k.mass_matrix(&x.q);
//!     let mut e = T::from_f64(0.0);
//!     for (row, qi) in h.iter().zip(&x.qd) {
//!         for (hij, qj) in row.iter().zip(&x.qd) {
//!             e = e + *qi * *hij * *qj;
//!         }
//!     }
//!     e * T::from_f64(0.5)
//! }
//! fn step<K: ForwardDynamics<f64, N>, const N: usize>(k: &K, x: &mut JointState<f64, N>, body: &K::Body, dt: f64) {
//!     let qdd = k.forward_dynamics(x, &[0.0; N], body, &GroundForce([0.0; 3]));
//!     for i in 0..N {
//!         x.q[i] += dt * x.qd[i];
//!         x.qd[i] += dt * qdd[i];
//!     }
//! }
//!
//! use leg_kernel::{quadruped, wright1999_runtime};
//! let mut x = JointState { q: [0.1, 0.4, -0.8], qd: [1.0, 0.0, 0.5] };
//! step(&quadruped::Kernel, &mut x, &quadruped::Body::at_rest(quadruped::Euler321([0.0; 3])), 1e-3);
//! assert!(kinetic(&quadruped::Kernel, &x) > 0.0);
//! let paper = wright1999_runtime::Kernel { params: wright1999_runtime::Params::<f64>::nominal() };
//! let y = JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.0, 1.0, 0.0, 0.0] };
//! assert!(kinetic(&paper, &y) > 0.0);
//! assert_eq!(Leg::<f64, 3>::joint_limits(&quadruped::Kernel), quadruped::JOINT_LIMITS);
//! ```

pub use leg_interface::model::*;
