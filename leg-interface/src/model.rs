//! The traits of a kernel as a value: every generated module's `Kernel` type implements those
//! of the standard outputs it has, so that generic code (a simulator, a linearisation, a
//! controller, a batch) takes any kernel, generated or interpreted, without macros of its own
//! (`leg_kernel::model` has the examples).
//!
//! The traits' methods are a module's functions with the same arguments, except that the body's
//! motion and attitude are the kernel's own types ([`Leg::Body`], [`Leg::Attitude`]): the
//! moving-base input types, or [`Fixed`] on a fixed base (a leg on a rig), where the module's
//! functions take no body argument at all.

use crate::{GroundForce, JointState, Scalar};

/// The body input of a fixed-base kernel: there is none (the leg is mounted on a rig, its
/// gravity direction fixed by the spec).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fixed;

/// A leg kernel of `N` joints evaluated in `T`: what every kernel has.
pub trait Leg<T: Scalar, const N: usize> {
    /// The leg's name (the spec's `name`).
    fn name(&self) -> &str;
    /// The joints' ranges of motion [lower, upper], rad (±∞ where the spec gives none).
    fn joint_limits(&self) -> [[f64; 2]; N];
    /// The body's attitude as the kernel takes it; [`Fixed`] on a fixed base.
    type Attitude;
    /// The body's attitude and motion as the kernel takes them; [`Fixed`] on a fixed base.
    type Body;
    /// The attitude part of `body` (what `gravity_terms` takes).
    fn attitude(body: &Self::Body) -> Self::Attitude;
}

/// The joint-space mass matrix (eq 21) and its factorisation's pivots.
pub trait MassMatrix<T: Scalar, const N: usize>: Leg<T, N> {
    /// `mass_matrix`: H, symmetric positive definite.
    fn mass_matrix(&self, q: &[T; N]) -> [[T; N]; N];
    /// `mass_matrix_pivots`: the pivots D of H = L D Lᵀ, all positive exactly when H is positive
    /// definite (what `leg_kernel::checked::forward_dynamics` looks at).
    fn mass_matrix_pivots(&self, q: &[T; N]) -> [T; N];
}

/// Inverse dynamics (eq 18).
pub trait InverseDynamics<T: Scalar, const N: usize>: Leg<T, N> {
    /// `inverse_dynamics`: the joint torques of the motion `qdd` from `state`.
    fn inverse_dynamics(
        &self,
        state: &JointState<T, N>,
        qdd: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [T; N];
}

/// Forward dynamics (eq 18 solved for q̈).
pub trait ForwardDynamics<T: Scalar, const N: usize>: Leg<T, N> {
    /// `forward_dynamics`: the joint accelerations under the torques `tau`.
    fn forward_dynamics(
        &self,
        state: &JointState<T, N>,
        tau: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [T; N];
}

/// The gravity torques g G n (eq 24).
pub trait GravityTerms<T: Scalar, const N: usize>: Leg<T, N> {
    /// `gravity_terms`: the torques that hold the leg still against gravity in `attitude`.
    fn gravity_terms(&self, q: &[T; N], attitude: &Self::Attitude) -> [T; N];
}

/// The joints' springs and dampers.
pub trait SpringTorque<T: Scalar, const N: usize>: Leg<T, N> {
    /// `spring_torque`: −k (q − q_rest) − c q̇ per joint (zero where a joint has none).
    fn spring_torque(&self, state: &JointState<T, N>) -> [T; N];
}

/// The foot tip's kinematics (eq 42), body components.
pub trait FootKinematics<T: Scalar, const N: usize>: Leg<T, N> {
    /// `shoulder_position`: X0, the shoulder from the body frame's origin, m (the body-frame
    /// foot tip is X0 + `foot_position`).
    fn shoulder_position(&self) -> [T; 3];
    /// `foot_position`: the foot tip relative to the shoulder, m.
    fn foot_position(&self, q: &[T; N]) -> [T; 3];
    /// `foot_jacobian`: ∂(foot tip)/∂q, rows x, y, z.
    fn foot_jacobian(&self, q: &[T; N]) -> [[T; N]; 3];
    /// `foot_jacobian_dot_qd`: J̇ q̇.
    fn foot_jacobian_dot_qd(&self, state: &JointState<T, N>) -> [T; 3];
}

/// The exact derivatives of inverse dynamics.
pub trait InverseDynamicsDerivatives<T: Scalar, const N: usize>: Leg<T, N> {
    /// `inverse_dynamics_dq`: ∂τ/∂q (row i, column j: ∂τ_i/∂q_j).
    fn inverse_dynamics_dq(
        &self,
        state: &JointState<T, N>,
        qdd: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [[T; N]; N];
    /// `inverse_dynamics_dqd`: ∂τ/∂q̇.
    fn inverse_dynamics_dqd(
        &self,
        state: &JointState<T, N>,
        qdd: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [[T; N]; N];
}

/// The exact derivatives of forward dynamics: what a linearisation needs
/// (`leg_kernel::linear::linearise`).
pub trait ForwardDynamicsDerivatives<T: Scalar, const N: usize>: Leg<T, N> {
    /// `forward_dynamics_dq`: ∂q̈/∂q (row i, column j: ∂q̈_i/∂q_j).
    fn forward_dynamics_dq(
        &self,
        state: &JointState<T, N>,
        tau: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [[T; N]; N];
    /// `forward_dynamics_dqd`: ∂q̈/∂q̇.
    fn forward_dynamics_dqd(
        &self,
        state: &JointState<T, N>,
        tau: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [[T; N]; N];
    /// `forward_dynamics_dtau`: ∂q̈/∂τ = H⁻¹.
    fn forward_dynamics_dtau(
        &self,
        state: &JointState<T, N>,
        tau: &[T; N],
        body: &Self::Body,
        force: &GroundForce<T>,
    ) -> [[T; N]; N];
}
