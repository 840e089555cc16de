//! Exact sensitivities of a runtime-parameter kernel's outputs to the spec's parameters, for
//! leg design (the paper's third use: which of the leg's parameters matter, and by how much).
//!
//! The generated kernels are generic over the scalar, so they run on [`Dual`] numbers: a value
//! and its derivatives by up to [`LANES`] parameters at once, carried through every operation
//! of the same straight-line body by the chain rule (forward-mode automatic differentiation —
//! exact to rounding, no step size). A function here runs the kernel once per [`LANES`]
//! parameters, each pass seeding the derivatives of its parameters with 1.
//!
//! ```
//! use leg_kernel::{sensitivity, wright1999_runtime as leg};
//! let p = leg::Params::<f64>::nominal();
//! let x = leg::JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.5, -1.0, 2.0, 0.0] };
//! let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
//! let f = leg::GroundForce([0.0, 0.0, -40.0]);
//! // ∂τ/∂p: one row per joint, one column per parameter (leg::Params::NAMES, in order).
//! let d = sensitivity::inverse_dynamics_dparams(
//!     |p| leg::Kernel { params: leg::Params::from_array(p) },
//!     &p.to_array(), &x, &[0.0; 4], &body, &f,
//! );
//! let g = leg::Params::<f64>::NAMES.iter().position(|n| *n == "g").unwrap();
//! // τ is affine in g: its slope is the gravity torques per unit g.
//! let per_g = leg::gravity_terms(&p, &x.q, &body.attitude);
//! assert!((0..4).all(|i| (d[i][g] * p.g - per_g[i]).abs() < 1e-12));
//! ```

use crate::model::{FootKinematics, InverseDynamics, MassMatrix};
use crate::{BodyMotion, Down, Euler321, GroundForce, JointState, Quaternion, RotationMatrix};

pub use leg_interface::dual::{Dual, LANES};

/// A kernel input in f64 as the same input in dual numbers (constants: the inputs are held).
pub trait Promote {
    /// The input in dual numbers.
    type Dual;
    /// The same values, with no derivative.
    fn promote(&self) -> Self::Dual;
}

fn dual<const K: usize>(v: &[f64; K]) -> [Dual; K] {
    v.map(Dual::constant)
}

impl<const N: usize> Promote for JointState<f64, N> {
    type Dual = JointState<Dual, N>;
    fn promote(&self) -> Self::Dual {
        JointState { q: dual(&self.q), qd: dual(&self.qd) }
    }
}

impl Promote for GroundForce<f64> {
    type Dual = GroundForce<Dual>;
    fn promote(&self) -> Self::Dual {
        GroundForce(dual(&self.0))
    }
}

impl Promote for crate::model::Fixed {
    type Dual = crate::model::Fixed;
    fn promote(&self) -> Self::Dual {
        *self
    }
}

macro_rules! promote_wrapped {
    ($($t:ident),*) => {$(
        impl Promote for $t<f64> {
            type Dual = $t<Dual>;
            fn promote(&self) -> Self::Dual {
                $t(dual(&self.0))
            }
        }
    )*};
}
promote_wrapped!(Euler321, Down);

impl Promote for RotationMatrix<f64> {
    type Dual = RotationMatrix<Dual>;
    fn promote(&self) -> Self::Dual {
        RotationMatrix(self.0.map(|row| dual(&row)))
    }
}

impl Promote for Quaternion<f64> {
    type Dual = Quaternion<Dual>;
    fn promote(&self) -> Self::Dual {
        let c = Dual::constant;
        Quaternion { w: c(self.w), x: c(self.x), y: c(self.y), z: c(self.z) }
    }
}

impl<A: Promote> Promote for BodyMotion<f64, A> {
    type Dual = BodyMotion<Dual, A::Dual>;
    fn promote(&self) -> Self::Dual {
        BodyMotion {
            attitude: self.attitude.promote(),
            omega0: dual(&self.omega0),
            alpha0: dual(&self.alpha0),
            r0dd: dual(&self.r0dd),
        }
    }
}

/// Runs `f` on the kernel made by `make` from the parameters `params` once per [`LANES`] of
/// them, each pass seeding its parameters' derivatives, and collects ∂(each value)/∂p: `R` rows
/// of `C` values, each of P columns.
fn by_parameters<K, const P: usize, const R: usize, const C: usize>(
    make: impl Fn([Dual; P]) -> K,
    params: &[f64; P],
    f: impl Fn(&K) -> [[Dual; C]; R],
) -> [[[f64; P]; C]; R] {
    let mut out = [[[0.0; P]; C]; R];
    for first in (0..P).step_by(LANES) {
        let seeded: [Dual; P] = core::array::from_fn(|i| {
            let mut d = Dual::constant(params[i]);
            if let Some(slot) = i.checked_sub(first).filter(|k| *k < LANES) {
                d.d[slot] = 1.0;
            }
            d
        });
        let values = f(&make(seeded));
        for (cells, v) in out.iter_mut().flatten().zip(values.iter().flatten()) {
            for (k, slope) in v.d.iter().enumerate() {
                if let Some(cell) = cells.get_mut(first + k) {
                    *cell = *slope;
                }
            }
        }
    }
    out
}

/// ∂τ/∂p of `inverse_dynamics`: row i, column j is ∂τᵢ/∂pⱼ, the parameters in the order of the
/// kernel's `Params::NAMES` (`make` builds the kernel from them: `|p| leg::Kernel { params:
/// leg::Params::from_array(p) }`), every other argument held.
pub fn inverse_dynamics_dparams<K, B, const N: usize, const P: usize>(
    make: impl Fn([Dual; P]) -> K,
    params: &[f64; P],
    state: &JointState<f64, N>,
    qdd: &[f64; N],
    body: &B,
    force: &GroundForce<f64>,
) -> [[f64; P]; N]
where
    K: InverseDynamics<Dual, N>,
    B: Promote<Dual = K::Body>,
{
    let (x, a, b, f) = (state.promote(), dual(qdd), body.promote(), force.promote());
    let [d] = by_parameters(make, params, |k| [k.inverse_dynamics(&x, &a, &b, &f)]);
    d
}

/// ∂H/∂p of `mass_matrix`: entry `[i][j][k]` is ∂Hᵢⱼ/∂pₖ.
pub fn mass_matrix_dparams<K, const N: usize, const P: usize>(
    make: impl Fn([Dual; P]) -> K,
    params: &[f64; P],
    q: &[f64; N],
) -> [[[f64; P]; N]; N]
where
    K: MassMatrix<Dual, N>,
{
    let q = dual(q);
    by_parameters(make, params, |k| k.mass_matrix(&q))
}

/// ∂(foot tip)/∂p of `foot_position`: row i, column k is ∂xᵢ/∂pₖ (body components).
pub fn foot_position_dparams<K, const N: usize, const P: usize>(
    make: impl Fn([Dual; P]) -> K,
    params: &[f64; P],
    q: &[f64; N],
) -> [[f64; P]; 3]
where
    K: FootKinematics<Dual, N>,
{
    let q = dual(q);
    let [d] = by_parameters(make, params, |k| [k.foot_position(&q)]);
    d
}
