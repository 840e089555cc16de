//! Symbolic mechanics on the IR: the chain's kinematics as typed nodes, vector algebra and the
//! unrolled factorisation, the Newton–Euler recursion and its inertial-parameter regressor, the
//! base parameters, and the derived form built from them.
//!
//! Not part of the stable API (see the crate docs): the project's own tests and benchmarks
//! read it, and it changes without notice.

pub mod derived;
pub mod kinematics;
pub mod linalg;
pub mod regressor;
pub mod rnea;
pub mod vehicle;

use crate::interface::{InputKey, rate};
use crate::ir::Rate;
use crate::spec::Base;

/// A kernel's expression graph: its inputs are the interface's ([`InputKey`]).
pub type Graph = crate::ir::Graph<InputKey>;

/// An input's time derivative on `base`, as the graph's time derivative takes it: parameters
/// are constant, q → q̇ → q̈, Euler angles → rates → accelerations, ω0 → α0, and any other
/// input (R̈0, the ground force, τ, a quaternion or matrix attitude, a declared input) has
/// none.
pub fn rate_on(base: Base) -> impl Fn(InputKey) -> Rate<InputKey> {
    move |key| match key {
        InputKey::Param(_) => Rate::Zero,
        InputKey::State(g, i) => rate(g, base).map_or(Rate::Unknown, |r| Rate::Input(InputKey::State(r, i))),
    }
}
