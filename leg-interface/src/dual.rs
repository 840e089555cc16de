//! Dual numbers: a value and its derivatives by up to [`LANES`] variables at once, carried
//! through every operation of a kernel's straight-line body by the chain rule (forward-mode
//! automatic differentiation: exact to rounding, no step size). Their values are computed as the
//! f64 kernel computes them. `leg_kernel::sensitivity` runs generated kernels on them; the
//! command line's interpreter runs its tapes on them (`leg-codegen design`).

use crate::Scalar;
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
    // The value fused as the f64 kernel fuses it; the derivative by the product and sum rules.
    fn mul_add(self, a: Self, b: Self) -> Self {
        Dual {
            v: <F as Scalar>::mul_add(self.v, a.v, b.v),
            d: core::array::from_fn(|k| self.d[k] * a.v + self.v * a.d[k] + b.d[k]),
        }
    }
}
