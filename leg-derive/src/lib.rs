//! `leg_kernel!`: expands a leg spec into a kernel module at compile time.
//!
//! A thin layer, as serde_derive is over its internals: it parses the macro's arguments, calls
//! [`leg_codegen::expand`], and turns every spec error into a `compile_error!` that names the
//! YAML file, line, column and formula (rendered by [`leg_codegen::Diagnostic::render`], as the
//! command line and `build.rs` print them).
//!
//! ```ignore
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml");                        // baked
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml", params = runtime, module = wright1999_runtime);
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml", form = derived, attitude = rotation_matrix);
//! ```
//! Arguments: `spec` (path relative to the calling crate's `CARGO_MANIFEST_DIR`), `params`
//! (`baked`, the default, or `runtime`), `form` (`paper`, the default: the spec's formulas, or
//! `derived`: the dynamics derived from the kinematics), `base` (`fixed` to mount the leg on a
//! rig whatever the spec says), `attitude` (another attitude form than the spec's: `euler_321`,
//! `quaternion`, `rotation_matrix` or `down`), `module` (default: the spec's name) and
//! `kernel_crate` (the path of the crate with `Scalar` and the input types, default
//! `::leg_kernel`).

use proc_macro::TokenStream;
use proc_macro2::Span;
use quote::quote_spanned;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Path, Token};

struct Args {
    spec: LitStr,
    opts: leg_codegen::Options,
    module: Option<Ident>,
}

fn choice<T: Copy>(v: &Ident, what: &str, options: &[(&str, T)]) -> syn::Result<T> {
    let word = v.to_string();
    options.iter().find(|(name, _)| *name == word).map(|(_, t)| *t).ok_or_else(|| {
        let names: Vec<String> = options.iter().map(|(n, _)| format!("`{n}`")).collect();
        syn::Error::new(v.span(), format!("`{what}` is one of {}", names.join(", ")))
    })
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        use leg_codegen::{Attitude, Base, Form, ParamMode};
        let mut spec = None;
        let mut opts = leg_codegen::Options::default();
        let (mut fixed, mut attitude) = (false, None);
        let mut module = None;
        while !input.is_empty() {
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "spec" => spec = Some(input.parse::<LitStr>()?),
                "params" => {
                    let modes = [("baked", ParamMode::Baked), ("runtime", ParamMode::Runtime)];
                    opts.params = choice(&input.parse()?, "params", &modes)?;
                }
                "form" => {
                    opts.form = choice(
                        &input.parse()?,
                        "form",
                        &[("paper", Form::Paper), ("derived", Form::Derived)],
                    )?
                }
                "base" => fixed = choice(&input.parse()?, "base", &[("fixed", true), ("moving", false)])?,
                "attitude" => {
                    let forms: Vec<(&str, Attitude)> = Attitude::ALL.iter().map(|a| (a.name(), *a)).collect();
                    attitude = Some(choice(&input.parse()?, "attitude", &forms)?);
                }
                "module" => module = Some(input.parse::<Ident>()?),
                "kernel_crate" => opts.emit.kernel_crate = input.parse::<Path>()?,
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown argument `{other}`: expected `spec`, `params`, `form`, `base`, `attitude`, `module` or `kernel_crate`"
                        ),
                    ));
                }
            }
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        opts.base = match (fixed, attitude) {
            (true, _) => Some(Base::Fixed),
            (false, Some(a)) => Some(Base::Moving(a)),
            (false, None) => None,
        };
        let spec =
            spec.ok_or_else(|| syn::Error::new(Span::call_site(), "missing `spec = \"path/to/spec.yaml\"`"))?;
        Ok(Args { spec, opts, module })
    }
}

/// Expands a leg spec into a `pub mod` holding its kernel functions.
#[proc_macro]
pub fn leg_kernel(input: TokenStream) -> TokenStream {
    let args = syn::parse_macro_input!(input as Args);
    let root = std::env::var_os("CARGO_MANIFEST_DIR").map(std::path::PathBuf::from).unwrap_or_default();
    // Canonical, so that messages and the rebuild tracking name the real file.
    let joined = root.join(args.spec.value());
    let path = std::fs::canonicalize(&joined).unwrap_or(joined);
    let module = args.module.map(|m| m.to_string());
    // The generator works with proc-macro2's own tokens and hands rustc source text to lex in
    // one piece: built through the compiler's proc-macro bridge one token at a time, the three
    // kernels of the paper's spec took 85 ms longer to expand than to generate.
    proc_macro2::fallback::force();
    let expanded = leg_codegen::expand(&path, module.as_deref(), &args.opts);
    proc_macro2::fallback::unforce();
    match expanded {
        Ok(text) => text.parse().unwrap_or_else(|e| {
            let msg = format!("leg-codegen produced code rustc cannot lex (a generator bug): {e}");
            quote_spanned! {args.spec.span()=> compile_error!(#msg); }.into()
        }),
        Err(e) => errors(&e, &args.spec).into(),
    }
}

fn errors(e: &leg_codegen::Error, spec: &LitStr) -> proc_macro2::TokenStream {
    let span = spec.span();
    let leg_codegen::Error::Spec { path, diagnostics } = e else {
        let msg = e.to_string();
        return quote_spanned! {span=> compile_error!(#msg); };
    };
    diagnostics
        .iter()
        .map(|d| {
            let msg = d.render(path);
            quote_spanned! {span=> compile_error!(#msg); }
        })
        .collect()
}
