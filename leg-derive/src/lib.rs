//! `leg_kernel!`: expands a leg spec into a kernel module at compile time.
//!
//! A thin layer, as serde_derive is over its internals: it parses the macro's arguments, calls
//! [`leg_codegen::expand`], and turns every spec error into a `compile_error!` that names the
//! YAML file, line, column and formula.
//!
//! ```ignore
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml");                        // baked
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml", params = runtime, module = wright1999_runtime);
//! ```
//! Arguments: `spec` (path relative to the calling crate's `CARGO_MANIFEST_DIR`), `params`
//! (`baked`, the default, or `runtime`), `form` (`paper`, the default: the spec's formulas, or
//! `derived`: the dynamics derived from the kinematics), `module` (default: the spec's name) and
//! `scalar` (the path of the scalar trait, default `::leg_kernel::Scalar`).

use proc_macro::TokenStream;
use proc_macro2::Span;
use quote::quote_spanned;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Path, Token};

struct Args {
    spec: LitStr,
    params: leg_codegen::Params,
    form: leg_codegen::Form,
    module: Option<Ident>,
    scalar: Option<Path>,
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut spec = None;
        let mut params = leg_codegen::Params::Baked;
        let mut form = leg_codegen::Form::Paper;
        let mut module = None;
        let mut scalar = None;
        while !input.is_empty() {
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "spec" => spec = Some(input.parse::<LitStr>()?),
                "params" => {
                    let v: Ident = input.parse()?;
                    params = match v.to_string().as_str() {
                        "baked" => leg_codegen::Params::Baked,
                        "runtime" => leg_codegen::Params::Runtime,
                        _ => {
                            return Err(syn::Error::new(v.span(), "`params` is `baked` or `runtime`"));
                        }
                    };
                }
                "form" => {
                    let v: Ident = input.parse()?;
                    form = match v.to_string().as_str() {
                        "paper" => leg_codegen::Form::Paper,
                        "derived" => leg_codegen::Form::Derived,
                        _ => return Err(syn::Error::new(v.span(), "`form` is `paper` or `derived`")),
                    };
                }
                "module" => module = Some(input.parse::<Ident>()?),
                "scalar" => scalar = Some(input.parse::<Path>()?),
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown argument `{other}`: expected `spec`, `params`, `form`, `module` or `scalar`"
                        ),
                    ));
                }
            }
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        let spec =
            spec.ok_or_else(|| syn::Error::new(Span::call_site(), "missing `spec = \"path/to/spec.yaml\"`"))?;
        Ok(Args { spec, params, form, module, scalar })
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
    let mut opts = leg_codegen::Options { params: args.params, form: args.form, ..Default::default() };
    if let Some(s) = args.scalar {
        opts.emit.scalar_trait = s;
    }
    let module = args.module.map(|m| m.to_string());
    // The generator works with proc-macro2's own tokens and hands rustc source text to lex in
    // one piece: built through the compiler's proc-macro bridge one token at a time, the three
    // kernels of the paper's spec took 85 ms longer to expand than to generate.
    proc_macro2::fallback::force();
    let expanded = leg_codegen::expand(&path, module.as_deref(), &opts);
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
            let mut msg = format!("{}:{}:{}: {}", path.display(), d.loc.line, d.loc.col, d.message);
            if let Some(f) = &d.formula {
                msg.push_str(&format!("\n    in formula `{f}`"));
            }
            quote_spanned! {span=> compile_error!(#msg); }
        })
        .collect()
}
