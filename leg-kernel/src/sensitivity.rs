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
use crate::{BodyMotion, Down, Euler321, GroundForce, JointState, Quaternion, RotationMatrix, Scalar};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// How many derivatives one [`Dual`] carries: a kernel runs ⌈P / 8⌉ times for P parameters.
pub const LANES: usize = 8;

/// A value and its derivatives by `LANES` variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    /// The value.
    pub v: f64,
    /// ∂v/∂pₖ for the pass's parameters.
    pub d: [f64; LANES],
}

impl Dual {
    /// A constant (no derivative).
    pub fn constant(v: f64) -> Dual {
        Dual { v, d: [0.0; LANES] }
    }

    /// `self` with value `v` and derivatives `self.d` times `slope` (the chain rule of a
    /// function of one argument).
    fn chain(self, v: f64, slope: f64) -> Dual {
        Dual { v, d: self.d.map(|d| d * slope) }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual { v: self.v + o.v, d: core::array::from_fn(|k| self.d[k] + o.d[k]) }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual { v: self.v - o.v, d: core::array::from_fn(|k| self.d[k] - o.d[k]) }
    }
}

// The product and quotient rules use the other operations, as they must.
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual { v: self.v * o.v, d: core::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]) }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let v = self.v / o.v;
        Dual { v, d: core::array::from_fn(|k| (self.d[k] - v * o.d[k]) / o.v) }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual { v: -self.v, d: self.d.map(|d| -d) }
    }
}

/// The f64 functions: a dual's value is computed as the f64 kernel computes it.
type F = f64;

impl Scalar for Dual {
    const EPSILON: f64 = f64::EPSILON;
    fn from_f64(v: f64) -> Self {
        Dual::constant(v)
    }
    fn sin(self) -> Self {
        let (s, c) = <F as Scalar>::sin_cos(self.v);
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = <F as Scalar>::sin_cos(self.v);
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = <F as Scalar>::sin_cos(self.v);
        (self.chain(s, c), self.chain(c, -s))
    }
    fn tan(self) -> Self {
        let t = <F as Scalar>::tan(self.v);
        self.chain(t, 1.0 + t * t)
    }
    fn asin(self) -> Self {
        self.chain(<F as Scalar>::asin(self.v), 1.0 / <F as Scalar>::sqrt(1.0 - self.v * self.v))
    }
    fn acos(self) -> Self {
        self.chain(<F as Scalar>::acos(self.v), -1.0 / <F as Scalar>::sqrt(1.0 - self.v * self.v))
    }
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx) / (x² + y²).
        let r2 = x.v * x.v + self.v * self.v;
        Dual {
            v: <F as Scalar>::atan2(self.v, x.v),
            d: core::array::from_fn(|k| (x.v * self.d[k] - self.v * x.d[k]) / r2),
        }
    }
    fn sqrt(self) -> Self {
        let s = <F as Scalar>::sqrt(self.v);
        self.chain(s, 0.5 / s)
    }
    fn abs(self) -> Self {
        // The slope of |x| is sign(x); at 0 the kernels' abs is a norm's, whose value matters.
        self.chain(<F as Scalar>::abs(self.v), <F as Scalar>::sign(self.v))
    }
    fn tanh(self) -> Self {
        let t = <F as Scalar>::tanh(self.v);
        self.chain(t, 1.0 - t * t)
    }
    fn sign(self) -> Self {
        Dual::constant(<F as Scalar>::sign(self.v))
    }
}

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
