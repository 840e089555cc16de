//! Validation: the one state type and its random draw ([`sample`]), the numeric reference
//! ([`reference`](mod@reference)), the reference value of each standard output ([`oracle`]), and `check`,
//! which compares kernels against it ([`check`]).

pub mod check;
pub mod oracle;
pub mod reference;
pub mod sample;
pub mod vehicle;
