//! Emission: a lowered model into source text. Each function is planned once ([`plan`]),
//! language-neutrally, and spelled by a writer: Rust ([`rust`]) or C ([`c`]).

mod c;
mod plan;
mod rust;

pub use c::CFiles;
pub(crate) use c::files as c_files;
pub(crate) use rust::{file, items};

/// Options of emission.
#[derive(Debug, Clone)]
pub struct EmitOptions {
    /// The path of the kernel crate whose `Scalar` trait and input types the code uses
    /// (default `::leg_kernel`).
    pub kernel_crate: syn::Path,
    /// The prefix of the C writer's names (default: the spec's name): two kernels of one spec
    /// linked into one program need two.
    pub c_prefix: Option<String>,
    /// Whether to write the flat entry too (`leg_kernel::flat`: every function by index on
    /// runs of scalars, for bindings to other languages): `FUNCTIONS` and `call` in Rust,
    /// `PREFIX_functions` and `PREFIX_call_f32`/`_f64` in C.
    pub flat: bool,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions { kernel_crate: syn::parse_quote!(::leg_kernel), c_prefix: None, flat: false }
    }
}
