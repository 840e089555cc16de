//! `leg_kernel!`: expands a leg spec, or a URDF's chain, into a kernel module at compile time.
//!
//! A thin layer, as serde_derive is over its internals: it parses the macro's arguments, calls
//! [`leg_codegen::expand`], and turns every spec or URDF error into a `compile_error!` that
//! names the file, line, column and formula (rendered by [`leg_codegen::Diagnostic::render`],
//! as the command line and `build.rs` print them).
//!
//! ```ignore
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml");                        // baked
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml", params = runtime, module = wright1999_runtime);
//! leg_derive::leg_kernel!(spec = "specs/wright1999.yaml", form = derived, attitude = rotation_matrix);
//! ```
//! A URDF's chain instead of a spec (the URDF stays the source; the spec is imported at every
//! build, as `leg-codegen import` shows it):
//! ```ignore
//! leg_derive::leg_kernel!(urdf = "robot.urdf", base_link = "base", foot_link = "LF_FOOT", module = lf);
//! ```
//! with optional `foot_offset = [x, y, z]` (m, in the foot link's frame), `gravity = [x, y, z]`
//! (m/s², default `[0, 0, -9.81]`), `name`, `lock = "JOINT[=VALUE],…"` (joints taken as fixed;
//! `""`: every joint branching off the chain, at 0) and `repair_inertia = true`; its form is
//! derived unless said otherwise. The import's warnings are not shown by the macro:
//! `leg-codegen import` prints them.
//!
//! Arguments: `spec` (path relative to the calling crate's `CARGO_MANIFEST_DIR`) or `urdf`,
//! `params` (`baked`, the default, or `runtime`), `form` (`paper`, the default for a spec: its
//! formulas, or `derived`: the dynamics derived from the kinematics), `base` (`fixed` to mount
//! the leg on a rig whatever the spec says), `attitude` (another attitude form than the
//! spec's: `euler_321`, `quaternion`, `rotation_matrix` or `down`), `module` (default: the spec's
//! name) and `kernel_crate` (the path of the crate with `Scalar` and the input types, default
//! `::leg_kernel`).

use proc_macro::TokenStream;
use proc_macro2::Span;
use quote::quote_spanned;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Path, Token};

struct Args {
    /// The spec or URDF file, as written.
    file: LitStr,
    /// What to import, for a URDF.
    import: Option<leg_codegen::urdf::ImportOptions>,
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

/// `[x, y, z]` of number literals.
fn vector(input: ParseStream) -> syn::Result<[f64; 3]> {
    let array: syn::ExprArray = input.parse()?;
    let number = |e: &syn::Expr| -> syn::Result<f64> {
        let (negate, lit) = match e {
            syn::Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => (true, &*u.expr),
            e => (false, e),
        };
        let v = match lit {
            syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Float(f), .. }) => f.base10_parse::<f64>()?,
            syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => i.base10_parse::<f64>()?,
            other => return Err(syn::Error::new_spanned(other, "a number")),
        };
        Ok(if negate { -v } else { v })
    };
    let values = array.elems.iter().map(number).collect::<syn::Result<Vec<f64>>>()?;
    values.try_into().map_err(|_| syn::Error::new_spanned(&array, "three numbers, [x, y, z]"))
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        use leg_codegen::{Attitude, Form, ParamMode};
        let (mut spec, mut urdf) = (None, None);
        let (mut base_link, mut foot_link, mut foot_offset, mut gravity, mut name) =
            (None, None, None, None, None);
        let (mut lock, mut repair): (Option<LitStr>, bool) = (None, false);
        let mut opts = leg_codegen::Options::default();
        let (mut fixed, mut attitude, mut form) = (false, None, None);
        let mut module = None;
        while !input.is_empty() {
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "spec" => spec = Some(input.parse::<LitStr>()?),
                "urdf" => urdf = Some(input.parse::<LitStr>()?),
                "base_link" => base_link = Some(input.parse::<LitStr>()?.value()),
                "foot_link" => foot_link = Some(input.parse::<LitStr>()?.value()),
                "foot_offset" => foot_offset = Some(vector(input)?),
                "gravity" => gravity = Some(vector(input)?),
                "name" => name = Some(input.parse::<LitStr>()?.value()),
                "lock" => lock = Some(input.parse::<LitStr>()?),
                "repair_inertia" => repair = input.parse::<syn::LitBool>()?.value,
                "params" => {
                    let modes = [("baked", ParamMode::Baked), ("runtime", ParamMode::Runtime)];
                    opts.params = choice(&input.parse()?, "params", &modes)?;
                }
                "form" => {
                    let forms = [("paper", Form::Paper), ("derived", Form::Derived)];
                    form = Some(choice(&input.parse()?, "form", &forms)?);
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
                            "unknown argument `{other}`: expected `spec` or `urdf` (with `base_link`, `foot_link`, `foot_offset`, `gravity`, `name`, `lock`, `repair_inertia`), `params`, `form`, `base`, `attitude`, `module` or `kernel_crate`"
                        ),
                    ));
                }
            }
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        opts.base = leg_codegen::requested_base(fixed, attitude);
        let (file, import) = match (spec, urdf) {
            (Some(spec), None) => (spec, None),
            (None, Some(urdf)) => {
                let missing =
                    |what: &str| syn::Error::new(urdf.span(), format!("a URDF needs `{what} = \"link\"`"));
                let mut import = leg_codegen::urdf::ImportOptions::new(
                    base_link.ok_or_else(|| missing("base_link"))?,
                    foot_link.ok_or_else(|| missing("foot_link"))?,
                );
                import.foot_offset = foot_offset.unwrap_or(import.foot_offset);
                import.gravity = gravity.unwrap_or(import.gravity);
                import.name = name;
                import.repair_inertia = repair;
                if let Some(l) = lock {
                    // `JOINT[=VALUE],…`, as the command line's `--lock`; empty: every branch.
                    for item in l.value().split(',').map(str::trim).filter(|t| !t.is_empty()) {
                        let (joint, value) = match item.split_once('=') {
                            Some((j, v)) => {
                                let v = v.trim().parse::<f64>().map_err(|_| {
                                    syn::Error::new(l.span(), format!("`lock`: `{v}` is not a number"))
                                })?;
                                (j.trim().to_string(), v)
                            }
                            None => (item.to_string(), 0.0),
                        };
                        import.lock.joints.push((joint, value));
                    }
                    import.lock.branches = import.lock.joints.is_empty();
                }
                (urdf, Some(import))
            }
            (Some(s), Some(_)) => return Err(syn::Error::new(s.span(), "give `spec` or `urdf`, not both")),
            (None, None) => {
                let msg = "missing `spec = \"path/to/spec.yaml\"` or `urdf = \"robot.urdf\"`";
                return Err(syn::Error::new(Span::call_site(), msg));
            }
        };
        // A URDF has kinematics only: its standard outputs are derived unless said otherwise.
        let default_form = if import.is_some() { Form::Derived } else { Form::Paper };
        opts.form = form.unwrap_or(default_form);
        Ok(Args { file, import, opts, module })
    }
}

/// Expands a leg spec, or a URDF's chain, into a `pub mod` holding its kernel functions.
#[proc_macro]
pub fn leg_kernel(input: TokenStream) -> TokenStream {
    let args = syn::parse_macro_input!(input as Args);
    let root = std::env::var_os("CARGO_MANIFEST_DIR").map(std::path::PathBuf::from).unwrap_or_default();
    // Canonical, so that messages and the rebuild tracking name the real file.
    let joined = root.join(args.file.value());
    let path = std::fs::canonicalize(&joined).unwrap_or(joined);
    let source = match args.import {
        Some(import) => leg_codegen::Input::Urdf(path, Box::new(import)),
        None => leg_codegen::Input::Spec(path),
    };
    let module = args.module.map(|m| m.to_string());
    // The generator works with proc-macro2's own tokens and hands rustc source text to lex in
    // one piece: built through the compiler's proc-macro bridge one token at a time, the three
    // kernels of the paper's spec took 85 ms longer to expand than to generate.
    proc_macro2::fallback::force();
    let expanded = leg_codegen::expand(&source, module.as_deref(), &args.opts);
    proc_macro2::fallback::unforce();
    match expanded {
        Ok(text) => text.parse().unwrap_or_else(|e| {
            let msg = format!("leg-codegen produced code rustc cannot lex (a generator bug): {e}");
            quote_spanned! {args.file.span()=> compile_error!(#msg); }.into()
        }),
        Err(e) => errors(&e, &args.file).into(),
    }
}

fn errors(e: &leg_codegen::Error, file: &LitStr) -> proc_macro2::TokenStream {
    let span = file.span();
    let (leg_codegen::Error::Spec { path, diagnostics } | leg_codegen::Error::Urdf { path, diagnostics }) = e
    else {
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
