//! Symbolic mechanics on the IR: the Newton–Euler recursion the derived form is built from.

pub mod rnea;
