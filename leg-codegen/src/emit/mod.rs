//! Emission: a lowered model into source text. Each function is planned once ([`plan`]),
//! language-neutrally, and spelled by a writer ([`rust`]).

mod plan;
mod rust;

pub(crate) use rust::{file, items};

/// Options of emission.
#[derive(Debug, Clone)]
pub struct EmitOptions {
    /// The path of the kernel crate whose `Scalar` trait and input types the code uses
    /// (default `::leg_kernel`).
    pub kernel_crate: syn::Path,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions { kernel_crate: syn::parse_quote!(::leg_kernel) }
    }
}
