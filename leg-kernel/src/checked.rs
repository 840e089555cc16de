//! Forward dynamics that reports a singular mass matrix instead of returning inf or NaN, for any
//! kernel.
//!
//! The generated `forward_dynamics` is straight-line code: it divides by the pivots of
//! H = L D Lᵀ without looking at them, so a degenerate parameter set (a massless, inertia-free
//! end link, say) gives inf or NaN. With runtime parameters that can happen at run time; this
//! check looks at the pivots (the generated `mass_matrix_pivots`) first. Baked kernels with the
//! spec's parameters are checked once and for all by the tests: their H is positive definite.
//!
//! ```
//! use leg_kernel::{checked, wright1999_runtime as leg};
//! let p = leg::Params::<f64>::nominal();
//! let x = leg::JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.0; 4] };
//! let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
//! let f = leg::GroundForce([0.0; 3]);
//! let qdd = checked::forward_dynamics(leg::mass_matrix_pivots(&p, &x.q), || {
//!     leg::forward_dynamics(&p, &x, &[0.0; 4], &body, &f)
//! });
//! assert!(qdd.is_ok());
//! ```
//!
//! Non-finite inputs: every generated function is IEEE arithmetic without branches, so a NaN in
//! an input the function reads gives NaN outputs and never a panic (each function's doc lists
//! what it reads); this check and [`crate::ik`] report them as errors.

use crate::Scalar;
use crate::finite;

/// Why forward dynamics has no answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DynamicsError<T> {
    /// H is not positive definite: pivot `index` of its LDLᵀ factorisation is `pivot`, not
    /// above 1e-9 of the largest (kg·m²).
    SingularMassMatrix {
        /// Which pivot (joint order).
        index: usize,
        /// Its value.
        pivot: T,
    },
    /// An input or the result is NaN or infinite.
    NotFinite,
}

/// `forward_dynamics()` of any kernel, run only when `pivots` (that kernel's
/// `mass_matrix_pivots` at the same q and parameters) show H positive definite.
pub fn forward_dynamics<T: Scalar + PartialOrd, const N: usize>(
    pivots: [T; N],
    forward_dynamics: impl FnOnce() -> [T; N],
) -> Result<[T; N], DynamicsError<T>> {
    if !pivots.iter().all(|&d| finite(d)) {
        return Err(DynamicsError::NotFinite);
    }
    let largest = pivots.iter().fold(T::from_f64(0.0), |m, &d| if d.abs() > m { d.abs() } else { m });
    // A relative threshold: H's pivots span the links' inertias, 1e-4 to 1e-1 kg·m² for the
    // paper's leg; a pivot a billion times below the largest is a missing inertia, not physics.
    let floor = largest * T::from_f64(1e-9);
    if let Some(index) = pivots.iter().position(|&d| d <= floor) {
        return Err(DynamicsError::SingularMassMatrix { index, pivot: pivots[index] });
    }
    let qdd = forward_dynamics();
    if qdd.iter().all(|&a| finite(a)) { Ok(qdd) } else { Err(DynamicsError::NotFinite) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{planar3, wright1999_runtime as leg};

    #[test]
    fn a_massless_inertia_free_foot_is_reported() {
        let x = leg::JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.0; 4] };
        let (body, f) = (leg::Body::at_rest(leg::Euler321([0.0; 3])), leg::GroundForce([0.0; 3]));
        let fd = |p: &leg::Params<f64>, x: &leg::JointState<f64>| {
            forward_dynamics(leg::mass_matrix_pivots(p, &x.q), || {
                leg::forward_dynamics(p, x, &[0.0; 4], &body, &f)
            })
        };
        let nominal = leg::Params::<f64>::nominal();
        assert!(fd(&nominal, &x).is_ok());
        let degenerate = leg::Params { m4: 0.0, I4_11: 0.0, I4_22: 0.0, I4_33: 0.0, ..nominal };
        let err = fd(&degenerate, &x);
        assert!(matches!(err, Err(DynamicsError::SingularMassMatrix { index: 3, .. })), "{err:?}");
        let nan = leg::JointState { q: [f64::NAN, 0.0, 0.0, 0.0], ..x };
        assert_eq!(fd(&nominal, &nan), Err(DynamicsError::NotFinite));
    }

    #[test]
    fn any_kernel_any_joint_count() {
        let x = planar3::JointState { q: [0.2f64, -0.5, 0.9], qd: [1.0, 0.0, -1.0] };
        let (body, f) = (planar3::Body::at_rest(planar3::Euler321([0.0; 3])), planar3::GroundForce([0.0; 3]));
        let qdd = forward_dynamics(planar3::mass_matrix_pivots(&x.q), || {
            planar3::forward_dynamics(&x, &[0.0; 3], &body, &f)
        });
        assert!(qdd.is_ok_and(|a| a.iter().all(|v| v.is_finite())));
    }
}
