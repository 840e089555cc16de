//! Validation: the numeric reference and `check`, which compares kernels against it.

pub mod check;
pub mod reference;
