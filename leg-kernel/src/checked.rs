//! Forward dynamics that reports a singular mass matrix instead of returning inf or NaN.
//!
//! The generated `forward_dynamics` is straight-line code: it divides by the pivots of
//! H = L D Lᵀ without looking at them, so a degenerate parameter set (a massless, inertia-free
//! end link, say) gives inf or NaN. With runtime parameters that can happen at run time; this
//! wrapper checks the pivots (the generated `mass_matrix_pivots`) first. Baked kernels with the
//! spec's parameters are checked once and for all by the tests: their H is positive definite.
//!
//! Non-finite inputs: every generated function is IEEE arithmetic without branches, so a NaN or
//! infinite input gives NaN or infinite outputs and never a panic; this wrapper and
//! [`crate::ik`] report them as errors.

use crate::scalar::finite;
use crate::{Scalar, wright1999_runtime as leg};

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

/// [`leg::forward_dynamics`] with the mass matrix's pivots checked first.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics<T: Scalar + PartialOrd>(
    p: &leg::Params<T>,
    q: &[T; 4],
    qd: &[T; 4],
    tau: &[T; 4],
    euler: &[T; 3],
    omega0: &[T; 3],
    alpha0: &[T; 3],
    r0dd: &[T; 3],
    fg: &[T; 3],
) -> Result<[T; 4], DynamicsError<T>> {
    let pivots = leg::mass_matrix_pivots(p, q);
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
    let qdd = leg::forward_dynamics(p, q, qd, tau, euler, omega0, alpha0, r0dd, fg);
    if qdd.iter().all(|&a| finite(a)) { Ok(qdd) } else { Err(DynamicsError::NotFinite) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_massless_inertia_free_foot_is_reported() {
        let z = [0.0; 3];
        let (q, qd, tau) = ([0.1, 0.4, -0.8, 0.3], [0.0; 4], [0.0; 4]);
        let nominal = leg::Params::<f64>::nominal();
        let ok = forward_dynamics(&nominal, &q, &qd, &tau, &z, &z, &z, &z, &z);
        assert!(ok.is_ok(), "{ok:?}");
        let degenerate = leg::Params { m4: 0.0, I4_11: 0.0, I4_22: 0.0, I4_33: 0.0, ..nominal };
        let err = forward_dynamics(&degenerate, &q, &qd, &tau, &z, &z, &z, &z, &z);
        assert!(matches!(err, Err(DynamicsError::SingularMassMatrix { index: 3, .. })), "{err:?}");
        let nan = forward_dynamics(&nominal, &[f64::NAN, 0.0, 0.0, 0.0], &qd, &tau, &z, &z, &z, &z, &z);
        assert_eq!(nan, Err(DynamicsError::NotFinite));
    }
}
