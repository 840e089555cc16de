//! The results of output groups: several outputs of one kernel function, computed from shared
//! work (the interface's `GROUPS`). Each kernel module names its instance: `leg::ControlStep<T>`
//! is `ControlStep<T, DOF>`.

/// Inverse dynamics with the wrench the leg applies to the body: a free-floating RNEA's whole
/// answer, from one recursion.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct InverseDynamicsWrench<T, const N: usize> {
    /// The joint torques (`inverse_dynamics`), N·m.
    pub tau: [T; N],
    /// The force on the body at the shoulder (`shoulder_force`), body components, N.
    pub shoulder_force: [T; 3],
    /// The torque on the body about the shoulder (`shoulder_torque`), body components, N·m.
    pub shoulder_torque: [T; 3],
}

impl<T: Copy + Default, const N: usize> Default for InverseDynamicsWrench<T, N> {
    fn default() -> Self {
        let z = T::default();
        InverseDynamicsWrench { tau: [z; N], shoulder_force: [z; 3], shoulder_torque: [z; 3] }
    }
}

/// What one step of an operational-space or whole-body controller needs of a leg: the joint
/// torques of the desired motion and the foot's position, Jacobian and J̇ q̇.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct ControlStep<T, const N: usize> {
    /// The joint torques (`inverse_dynamics`), N·m.
    pub tau: [T; N],
    /// The foot tip from the shoulder (`foot_position`), body components, m.
    pub foot_position: [T; 3],
    /// ∂(foot tip)/∂q (`foot_jacobian`), body components, rows x, y, z.
    pub foot_jacobian: [[T; N]; 3],
    /// J̇ q̇ (`foot_jacobian_dot_qd`), body components, m/s².
    pub foot_jacobian_dot_qd: [T; 3],
}

impl<T: Copy + Default, const N: usize> Default for ControlStep<T, N> {
    fn default() -> Self {
        let z = T::default();
        ControlStep {
            tau: [z; N],
            foot_position: [z; 3],
            foot_jacobian: [[z; N]; 3],
            foot_jacobian_dot_qd: [z; 3],
        }
    }
}

/// The derivatives of inverse dynamics by the joint state and accelerations (what Pinocchio's
/// `computeRNEADerivatives` gives), from one function.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct InverseDynamicsPartials<T, const N: usize> {
    /// ∂τ/∂q (`inverse_dynamics_dq`): row i, column j is ∂τ_i/∂q_j, N·m/rad.
    pub dq: [[T; N]; N],
    /// ∂τ/∂q̇ (`inverse_dynamics_dqd`), N·m·s/rad.
    pub dqd: [[T; N]; N],
    /// ∂τ/∂q̈ = H (`mass_matrix`), kg·m².
    pub mass_matrix: [[T; N]; N],
}

impl<T: Copy + Default, const N: usize> Default for InverseDynamicsPartials<T, N> {
    fn default() -> Self {
        let z = [[T::default(); N]; N];
        InverseDynamicsPartials { dq: z, dqd: z, mass_matrix: z }
    }
}

/// The derivatives of forward dynamics (what Pinocchio's `computeABADerivatives` gives), from
/// one function: a linearisation's A and B blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct ForwardDynamicsPartials<T, const N: usize> {
    /// ∂q̈/∂q (`forward_dynamics_dq`): row i, column j is ∂q̈_i/∂q_j, 1/s².
    pub dq: [[T; N]; N],
    /// ∂q̈/∂q̇ (`forward_dynamics_dqd`), 1/s.
    pub dqd: [[T; N]; N],
    /// ∂q̈/∂τ = H⁻¹ (`forward_dynamics_dtau`), 1/(kg·m²).
    pub dtau: [[T; N]; N],
}

impl<T: Copy + Default, const N: usize> Default for ForwardDynamicsPartials<T, N> {
    fn default() -> Self {
        let z = [[T::default(); N]; N];
        ForwardDynamicsPartials { dq: z, dqd: z, dtau: z }
    }
}
