//! Symbolic mechanics on the IR: the chain's kinematics as typed nodes, vector algebra and the
//! unrolled factorisation, the Newton–Euler recursion and its inertial-parameter regressor, the
//! base parameters, and the derived form built from them.

pub mod derived;
pub mod kinematics;
pub mod linalg;
pub mod regressor;
pub mod rnea;
