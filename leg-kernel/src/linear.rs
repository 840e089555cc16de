//! The state-space form of any kernel at a state, for state-space controllers (LQR, MPC): the
//! continuous linearisation from the exact derivatives, and its discrete form at a time step
//! (zero-order hold on the torques).
//!
//! With the state x = [q, q̇] and the input u = τ, forward dynamics q̈ = f(q, q̇, τ) linearised
//! about (x₀, u₀) gives for the deviations δx, δu
//!
//! ```text
//! δẋ = A δx + B δu,   A = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]],   B = [[0], [∂q̈/∂τ]] = [[0], [H⁻¹]],
//! ```
//!
//! every other argument (the body's motion, the ground force) held as given. At an equilibrium
//! (q̇₀ = 0 and q̈₀ = 0: torques holding a posture) that is the whole first-order model; elsewhere
//! the point's own motion [q̇₀, q̈₀] is not part of it. The discrete form at a step `dt` holds u
//! constant over the step: δx⁺ = Φ δx + Γ δu with Φ = e^{A dt}, Γ = ∫₀^dt e^{A s} ds B, both from
//! one exponential of the augmented matrix [[A, B], [0, 0]] dt (scaling and squaring of a
//! degree-13 Taylor series, ‖·‖₁ ≤ ½ after scaling: truncation below 1e-16 of the result).
//!
//! ```
//! use leg_kernel::{linear, wright1999_derived as leg};
//! // The leg on a level body at rest, held in a posture by its gravity torques.
//! let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
//! let x: leg::JointState<f64> = leg::JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.0; 4] };
//! let hold = leg::gravity_terms(&x.q, &body.attitude);
//! let lin = linear::linearise(&leg::Kernel, &x, &hold, &body, &leg::GroundForce([0.0; 3]));
//! assert_eq!(lin.a(0, 4), Some(1.0)); // q̇ is the rate of q
//! assert_eq!(lin.a(8, 0), None); // A is 8 × 8
//! let step = lin.discretise(1e-3).expect("a finite model and a positive step");
//! assert!((step.a(0, 0).unwrap() - 1.0).abs() < 1e-3);
//! ```

use crate::finite;
use crate::model::{ForwardDynamicsDerivatives, SpringTorque};
use crate::{GroundForce, JointState, Scalar};

/// An N × N block.
type Block<T, const N: usize> = [[T; N]; N];

/// The continuous linearisation of forward dynamics at a state: the lower blocks of
/// `A = [[0, I], [dq, dqd]]` and `B = [[0], [dtau]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearisation<T, const N: usize> {
    /// ∂q̈/∂q, 1/s² (`forward_dynamics_dq`).
    pub dq: [[T; N]; N],
    /// ∂q̈/∂q̇, 1/s (`forward_dynamics_dqd`).
    pub dqd: [[T; N]; N],
    /// ∂q̈/∂τ = H⁻¹, 1/(kg·m²) (`forward_dynamics_dtau`).
    pub dtau: [[T; N]; N],
}

/// The discrete linearisation at a time step, zero-order hold: δx⁺ = Φ δx + Γ δu, in N × N
/// blocks (`phi[r][c]` is block row r, column c of the 2N × 2N Φ; `gamma[r]` block row r of the
/// 2N × N Γ; row and column 0 are q's, 1 are q̇'s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete<T, const N: usize> {
    /// Φ = e^{A dt}.
    pub phi: [[[[T; N]; N]; 2]; 2],
    /// Γ = ∫₀^dt e^{A s} ds B.
    pub gamma: [[[T; N]; N]; 2],
    /// The time step, s.
    pub dt: T,
}

/// Why a linearisation has no discrete form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiscretiseError {
    /// The time step is zero, negative, NaN or infinite.
    Step,
    /// An entry of the linearisation is NaN or infinite (a singular mass matrix, or a state
    /// outside the kernel's domain).
    NotFinite,
}

impl core::fmt::Display for DiscretiseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            DiscretiseError::Step => "the time step must be positive and finite",
            DiscretiseError::NotFinite => "the linearisation has a NaN or infinite entry",
        })
    }
}

/// The linearisation of `kernel`'s forward dynamics at `state` under the torques `tau`, the
/// body's motion and the ground force held as given (three calls of the exact derivatives).
pub fn linearise<T: Scalar, const N: usize, K: ForwardDynamicsDerivatives<T, N>>(
    kernel: &K,
    state: &JointState<T, N>,
    tau: &[T; N],
    body: &K::Body,
    force: &GroundForce<T>,
) -> Linearisation<T, N> {
    Linearisation {
        dq: kernel.forward_dynamics_dq(state, tau, body, force),
        dqd: kernel.forward_dynamics_dqd(state, tau, body, force),
        dtau: kernel.forward_dynamics_dtau(state, tau, body, force),
    }
}

/// The linearisation with the leg's springs and dampers acting, as a simulation applies them
/// (forward dynamics under `tau` + `spring_torque(state)`, `tau` the motors' torques): A's lower
/// blocks gain H⁻¹ ∂spring/∂q and H⁻¹ ∂spring/∂q̇. The springs are affine in q and q̇
/// (−k (q − q_rest) − c q̇), so their slopes are unit differences, exact to rounding.
pub fn linearise_with_springs<T: Scalar, const N: usize, K>(
    kernel: &K,
    state: &JointState<T, N>,
    tau: &[T; N],
    body: &K::Body,
    force: &GroundForce<T>,
) -> Linearisation<T, N>
where
    K: ForwardDynamicsDerivatives<T, N> + SpringTorque<T, N>,
{
    let spring = kernel.spring_torque(state);
    let total: [T; N] = core::array::from_fn(|i| tau[i] + spring[i]);
    let mut lin = linearise(kernel, state, &total, body, force);
    let one = T::from_f64(1.0);
    for j in 0..N {
        let (mut dq, mut dqd) = (*state, *state);
        dq.q[j] = state.q[j] + one;
        dqd.qd[j] = state.qd[j] + one;
        let (sq, sqd) = (kernel.spring_torque(&dq), kernel.spring_torque(&dqd));
        for i in 0..N {
            let (mut a, mut b) = (zero(), zero());
            for (l, (hil, (up_q, up_qd))) in lin.dtau[i].iter().zip(sq.iter().zip(&sqd)).enumerate() {
                a = a + *hil * (*up_q - spring[l]);
                b = b + *hil * (*up_qd - spring[l]);
            }
            lin.dq[i][j] = lin.dq[i][j] + a;
            lin.dqd[i][j] = lin.dqd[i][j] + b;
        }
    }
    lin
}

fn zero<T: Scalar>() -> T {
    T::from_f64(0.0)
}

fn identity<T: Scalar, const N: usize>() -> Block<T, N> {
    core::array::from_fn(|i| core::array::from_fn(|j| T::from_f64(if i == j { 1.0 } else { 0.0 })))
}

/// The entry (`row`, `col`) of a matrix of `R` × `C` blocks, `None` outside it.
fn entry<T: Copy, const N: usize, const R: usize, const C: usize>(
    blocks: &[[&Block<T, N>; C]; R],
    row: usize,
    col: usize,
) -> Option<T> {
    blocks.get(row / N.max(1))?.get(col / N.max(1))?.get(row % N.max(1))?.get(col % N.max(1)).copied()
}

impl<T: Scalar, const N: usize> Linearisation<T, N> {
    /// Entry (`row`, `col`) of the 2N × 2N matrix A; `None` outside it.
    pub fn a(&self, row: usize, col: usize) -> Option<T> {
        let (z, i) = ([[zero(); N]; N], identity());
        entry(&[[&z, &i], [&self.dq, &self.dqd]], row, col)
    }

    /// Entry (`row`, `col`) of the 2N × N matrix B; `None` outside it.
    pub fn b(&self, row: usize, col: usize) -> Option<T> {
        let z = [[zero(); N]; N];
        entry(&[[&z], [&self.dtau]], row, col)
    }
}

impl<T: Scalar + PartialOrd, const N: usize> Linearisation<T, N> {
    /// The discrete form at the step `dt` (s), the torques held over the step.
    pub fn discretise(&self, dt: T) -> Result<Discrete<T, N>, DiscretiseError> {
        if !(finite(dt) && dt > zero()) {
            return Err(DiscretiseError::Step);
        }
        let mut entries = self.dq.iter().chain(&self.dqd).chain(&self.dtau).flatten();
        if !entries.all(|v| finite(*v)) {
            return Err(DiscretiseError::NotFinite);
        }
        // M = [[A, B], [0, 0]] dt in 3 × 3 blocks of N × N: rows and columns q, q̇, τ.
        let z = [[zero(); N]; N];
        let scale = |b: &Block<T, N>| b.map(|row| row.map(|v| v * dt));
        let eye = scale(&identity());
        let mut m = [[z, eye, z], [scale(&self.dq), scale(&self.dqd), scale(&self.dtau)], [z, z, z]];
        // Halve until ‖M‖₁ ≤ ½: 2^-s M. The norm is finite (entries and dt are), so at most
        // about 1,100 halvings reach it; the bound only makes that explicit.
        let mut norm = norm1(&m);
        let mut squarings = 0u32;
        while norm > T::from_f64(0.5) && squarings < 1100 {
            m = m.map(|row| row.map(|b| b.map(|r| r.map(|v| v * T::from_f64(0.5)))));
            norm = norm * T::from_f64(0.5);
            squarings += 1;
        }
        // e^X ≈ I + X (I + X/2 (I + X/3 (… (I + X/13)))), Horner's form of the Taylor series.
        let one = blocks_identity();
        let mut e = one;
        for k in (1..=13).rev() {
            let x = multiply(&m, &e);
            let inv_k = T::from_f64(1.0 / f64::from(k));
            e = add(&one, &x.map(|row| row.map(|b| b.map(|r| r.map(|v| v * inv_k)))));
        }
        for _ in 0..squarings {
            e = multiply(&e, &e);
        }
        let [[e00, e01, e02], [e10, e11, e12], _] = e;
        let out = Discrete { phi: [[e00, e01], [e10, e11]], gamma: [e02, e12], dt };
        let mut all = out.phi.iter().flatten().chain(&out.gamma).flatten().flatten();
        if all.all(|v| finite(*v)) { Ok(out) } else { Err(DiscretiseError::NotFinite) }
    }
}

impl<T: Scalar, const N: usize> Discrete<T, N> {
    /// Entry (`row`, `col`) of the 2N × 2N matrix Φ; `None` outside it.
    pub fn a(&self, row: usize, col: usize) -> Option<T> {
        let [[a, b], [c, d]] = &self.phi;
        entry(&[[a, b], [c, d]], row, col)
    }

    /// Entry (`row`, `col`) of the 2N × N matrix Γ; `None` outside it.
    pub fn b(&self, row: usize, col: usize) -> Option<T> {
        let [a, b] = &self.gamma;
        entry(&[[a], [b]], row, col)
    }

    /// One step of the deviations: (δq⁺, δq̇⁺) = Φ (δq, δq̇) + Γ δτ.
    pub fn step(&self, dq: &[T; N], dqd: &[T; N], dtau: &[T; N]) -> ([T; N], [T; N]) {
        let row = |r: usize| {
            let (phi, gamma) = (&self.phi[r], &self.gamma[r]);
            core::array::from_fn(|i| {
                let mut v = zero();
                for j in 0..N {
                    v = v + phi[0][i][j] * dq[j] + phi[1][i][j] * dqd[j] + gamma[i][j] * dtau[j];
                }
                v
            })
        };
        (row(0), row(1))
    }
}

/// A 3 × 3 matrix of N × N blocks.
type Blocks<T, const N: usize> = [[Block<T, N>; 3]; 3];

fn blocks_identity<T: Scalar, const N: usize>() -> Blocks<T, N> {
    let z = [[zero(); N]; N];
    core::array::from_fn(|r| core::array::from_fn(|c| if r == c { identity() } else { z }))
}

fn add<T: Scalar, const N: usize>(a: &Blocks<T, N>, b: &Blocks<T, N>) -> Blocks<T, N> {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| {
            core::array::from_fn(|i| core::array::from_fn(|j| a[r][c][i][j] + b[r][c][i][j]))
        })
    })
}

fn multiply<T: Scalar, const N: usize>(a: &Blocks<T, N>, b: &Blocks<T, N>) -> Blocks<T, N> {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| {
            core::array::from_fn(|i| {
                core::array::from_fn(|j| {
                    let mut v = zero();
                    for k in 0..3 {
                        for l in 0..N {
                            v = v + a[r][k][i][l] * b[k][c][l][j];
                        }
                    }
                    v
                })
            })
        })
    })
}

/// ‖M‖₁: the largest column sum of absolute values.
fn norm1<T: Scalar + PartialOrd, const N: usize>(m: &Blocks<T, N>) -> T {
    let mut largest = zero();
    for c in 0..3 {
        for j in 0..N {
            let mut sum = zero();
            for row in m {
                for r in &row[c] {
                    sum = sum + r[j].abs();
                }
            }
            if sum > largest {
                largest = sum;
            }
        }
    }
    largest
}
