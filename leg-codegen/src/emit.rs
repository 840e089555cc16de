//! Emission: one straight-line generic function per output, with `quote`.
//!
//! Each function binds the inputs it uses, then one `let` per operation in dependency order
//! (the IR's index order), then returns fixed-size arrays. There are no loops, no heap, no
//! indexing and no `unsafe`; the body is generic over the kernel's scalar trait, so f32, f64
//! and SIMD lanes share it.

use crate::ir::{Graph, Group, InputKey, Node, NodeId};
use crate::lower::{Model, Params, Shape};
use crate::spec::Spec;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// Options of emission.
#[derive(Debug, Clone)]
pub struct EmitOptions {
    /// The path of the scalar trait the functions are generic over.
    pub scalar_trait: syn::Path,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions { scalar_trait: syn::parse_quote!(::leg_kernel::Scalar) }
    }
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

fn lit(v: f64) -> TokenStream {
    // `{:?}` prints the shortest text that reads back as the same f64, so output is exact
    // and deterministic.
    let text = format!("{v:?}");
    let text = if text.contains(['.', 'e', 'E']) { text } else { format!("{text}.0") };
    text.parse().expect("a float literal")
}

fn input_name(spec: &Spec, key: InputKey) -> String {
    match key {
        InputKey::State(Group::Euler, i) => ["phi", "theta", "psi"][i as usize].to_string(),
        InputKey::State(Group::EulerD, i) => ["phi_d", "theta_d", "psi_d"][i as usize].to_string(),
        InputKey::State(Group::EulerDd, i) => ["phi_dd", "theta_dd", "psi_dd"][i as usize].to_string(),
        InputKey::State(g @ Group::Custom(_), i) => {
            let (name, size, _) = crate::lower::input_group(spec, g);
            if size == 1 { name } else { format!("{name}_{}", i + 1) }
        }
        InputKey::State(g, i) if g.per_joint() => format!("{}{}", g.name(), i + 1),
        InputKey::State(g, i) => format!("{}_{}", g.name(), i + 1),
        InputKey::Param(p) => spec.parameters[p as usize].name.clone(),
    }
}

/// The whole generated item list of a model.
pub fn items(spec: &Spec, model: &Model, opts: &EmitOptions) -> TokenStream {
    let dof = spec.dof();
    let mut out = TokenStream::new();
    let dof_doc = format!(" Number of joints of the `{}` leg.", spec.name);
    let dof = proc_macro2::Literal::usize_unsuffixed(dof);
    out.extend(quote! {
        #[doc = #dof_doc]
        pub const DOF: usize = #dof;
    });
    let limits = spec.links.iter().map(|l| {
        let (lo, hi) = match &l.limits {
            Some([lo, hi]) => (lit(spec.value(lo)), lit(spec.value(hi))),
            None => (quote! { f64::NEG_INFINITY }, quote! { f64::INFINITY }),
        };
        quote! { [#lo, #hi] }
    });
    out.extend(quote! {
        /// The joints' ranges of motion [lower, upper] from the spec, rad (±∞ where none is given).
        #[allow(clippy::approx_constant)]
        pub const JOINT_LIMITS: [[f64; 2]; #dof] = [#(#limits),*];
    });
    if model.params == Params::Runtime {
        out.extend(params_struct(spec, opts));
    }
    for output in &model.outputs {
        out.extend(function(spec, model, output, opts));
    }
    out
}

fn params_struct(spec: &Spec, opts: &EmitOptions) -> TokenStream {
    let scalar = &opts.scalar_trait;
    let fields = spec.parameters.iter().map(|p| {
        let name = ident(&p.name);
        let doc = match (&p.doc, &p.unit) {
            (Some(d), Some(u)) => format!(" {d} ({u})."),
            (Some(d), None) => format!(" {d}."),
            (None, Some(u)) => format!(" `{}` ({u}).", p.name),
            (None, None) => format!(" `{}`.", p.name),
        };
        quote! { #[doc = #doc] pub #name: T, }
    });
    let nominal = spec.parameters.iter().map(|p| {
        let name = ident(&p.name);
        let v = lit(p.value);
        quote! { #name: T::from_f64(#v), }
    });
    let doc = format!(" The link parameters of the `{}` spec, read at run time.", spec.name);
    quote! {
        #[doc = #doc]
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Params<T> { #(#fields)* }

        #[allow(clippy::approx_constant)]
        impl<T: #scalar> Params<T> {
            /// The values written in the spec.
            pub fn nominal() -> Self { Params { #(#nominal)* } }
        }

        impl<T: #scalar> Default for Params<T> {
            fn default() -> Self { Self::nominal() }
        }
    }
}

fn function(spec: &Spec, model: &Model, output: &crate::lower::Output, opts: &EmitOptions) -> TokenStream {
    let g: &Graph = &model.graph;
    let scalar = &opts.scalar_trait;
    let roots = &output.value.nodes;
    let live = g.reachable(roots);
    let used = g.used_inputs(roots);

    let mut names: HashMap<NodeId, TokenStream> = HashMap::new();
    let mut args = Vec::new();
    let mut binds = Vec::new();
    let mut arg_docs = Vec::new();
    if model.params == Params::Runtime {
        args.push(quote! { p: &Params<T> });
        arg_docs.push("- `p`: the link parameters".to_string());
    }
    for group in crate::lower::input_groups(spec) {
        let (gname, len, gdoc) = crate::lower::input_group(spec, group);
        let n = proc_macro2::Literal::usize_unsuffixed(len);
        if !used.iter().any(|k| matches!(k, InputKey::State(gr, _) if *gr == group)) {
            continue;
        }
        let arg = ident(&gname);
        arg_docs.push(format!("- `{gname}`: {gdoc}"));
        if matches!(group, Group::Custom(_)) && len == 1 {
            // A declared scalar input is passed by value under its own name.
            args.push(quote! { #arg: T });
            continue;
        }
        let pats = (0..len).map(|i| {
            let key = InputKey::State(group, i as u8);
            if used.contains(&key) {
                let n = ident(&input_name(spec, key));
                quote! { #n }
            } else {
                quote! { _ }
            }
        });
        args.push(quote! { #arg: &[T; #n] });
        binds.push(quote! { let [#(#pats),*] = *#arg; });
    }
    for key in &used {
        if let InputKey::Param(_) = key {
            let n = ident(&input_name(spec, *key));
            binds.push(quote! { let #n = p.#n; });
        }
    }

    // sin and cos of the same angle become one `sin_cos` call.
    let mut sin_of: HashMap<NodeId, usize> = HashMap::new();
    let mut cos_of: HashMap<NodeId, usize> = HashMap::new();
    for (i, n) in g.nodes().iter().enumerate().filter(|(i, _)| live[*i]) {
        match *n {
            Node::Sin(a) => {
                sin_of.insert(a, i);
            }
            Node::Cos(a) => {
                cos_of.insert(a, i);
            }
            _ => {}
        }
    }

    // (the temporaries an assignment defines, the assignment)
    let mut lets: Vec<(Vec<Ident>, TokenStream)> = Vec::new();
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let id = NodeId(i as u32);
        let name = |i: usize| format_ident!("t{}", i);
        let r = |c: NodeId| names[&c].clone();
        let expr = match *node {
            Node::Input(k) => {
                let n = ident(&input_name(spec, g.inputs()[k as usize]));
                names.insert(id, quote! { #n });
                continue;
            }
            Node::Const(bits) => {
                let v = lit(f64::from_bits(bits));
                quote! { T::from_f64(#v) }
            }
            Node::Add(a, b) => {
                let (a, b) = (r(a), r(b));
                quote! { #a + #b }
            }
            Node::Sub(a, b) => {
                let (a, b) = (r(a), r(b));
                quote! { #a - #b }
            }
            Node::Mul(a, b) => {
                let (a, b) = (r(a), r(b));
                quote! { #a * #b }
            }
            Node::Div(a, b) => {
                let (a, b) = (r(a), r(b));
                quote! { #a / #b }
            }
            Node::Neg(a) => {
                let a = r(a);
                quote! { -#a }
            }
            Node::Sin(a) | Node::Cos(a) if sin_of.contains_key(&a) && cos_of.contains_key(&a) => {
                let (s, c) = (sin_of[&a], cos_of[&a]);
                if i == s.min(c) {
                    let (sn, cn, arg) = (name(s), name(c), r(a));
                    lets.push((vec![sn.clone(), cn.clone()], quote! { (#sn, #cn) = #arg.sin_cos(); }));
                    names.insert(NodeId(s as u32), quote! { #sn });
                    names.insert(NodeId(c as u32), quote! { #cn });
                }
                continue;
            }
            Node::Sin(a) => call(r(a), "sin"),
            Node::Cos(a) => call(r(a), "cos"),
            Node::Tan(a) => call(r(a), "tan"),
            Node::Asin(a) => call(r(a), "asin"),
            Node::Acos(a) => call(r(a), "acos"),
            Node::Sqrt(a) => call(r(a), "sqrt"),
            Node::Abs(a) => call(r(a), "abs"),
            Node::Atan2(y, x) => {
                let (y, x) = (r(y), r(x));
                quote! { #y.atan2(#x) }
            }
        };
        let n = name(i);
        lets.push((vec![n.clone()], quote! { #n = #expr; }));
        names.insert(id, quote! { #n });
    }

    let leaf = |n: &NodeId| names[n].clone();
    let (ret_ty, ret) = match output.value.shape {
        Shape::Scalar => (quote! { T }, leaf(&roots[0])),
        Shape::Vector(n) => {
            let n = proc_macro2::Literal::usize_unsuffixed(n);
            let items = roots.iter().map(leaf);
            (quote! { [T; #n] }, quote! { [#(#items),*] })
        }
        Shape::Matrix(r, c) => {
            let (r, cl) =
                (proc_macro2::Literal::usize_unsuffixed(r), proc_macro2::Literal::usize_unsuffixed(c));
            let rows = roots.chunks(c).map(|row| {
                let items = row.iter().map(leaf);
                quote! { [#(#items),*] }
            });
            (quote! { [[T; #cl]; #r] }, quote! { [#(#rows),*] })
        }
    };

    // Temporaries are declared 64 at a time and assigned once each. One `let` per temporary
    // would nest one lexical scope per statement, and LLVM's debug-info emission recurses
    // through them: a few thousand crash rustc in debug builds (SIGSEGV). Release code is
    // identical either way.
    let mut body = Vec::new();
    let mut chunk: Vec<&(Vec<Ident>, TokenStream)> = Vec::new();
    let mut width = 0;
    let flush = |chunk: &mut Vec<&(Vec<Ident>, TokenStream)>, body: &mut Vec<TokenStream>| {
        let names: Vec<&Ident> = chunk.iter().flat_map(|(n, _)| n).collect();
        if names.is_empty() {
            return;
        }
        let tys = names.iter().map(|_| quote! { T });
        body.push(quote! { let (#(#names,)*): (#(#tys,)*); });
        body.extend(chunk.drain(..).map(|(_, a)| a.clone()));
    };
    for entry in &lets {
        if width + entry.0.len() > 64 {
            flush(&mut chunk, &mut body);
            width = 0;
        }
        width += entry.0.len();
        chunk.push(entry);
    }
    flush(&mut chunk, &mut body);

    let counts = g.op_counts(roots);
    let mut doc = Vec::new();
    doc.push(output.doc.clone().unwrap_or_else(|| format!("The `{}` output of the spec.", output.name)));
    doc.push(String::new());
    if let Some(eq) = &output.eq {
        doc.push(format!("From eq {eq} of Wright (1999), as corrected in `docs/errata.md`."));
    }
    doc.push(format!("Generated from `{}` by leg-codegen: {counts}.", spec.name));
    if !arg_docs.is_empty() {
        doc.push(String::new());
        doc.push("# Arguments".into());
        doc.extend(arg_docs);
    }
    let doc = doc.iter().map(|line| {
        let line = format!(" {line}");
        quote! { #[doc = #line] }
    });
    let fname = ident(&output.name);
    quote! {
        #(#doc)*
        #[allow(non_snake_case, clippy::all)]
        #[inline]
        #[must_use]
        pub fn #fname<T: #scalar>(#(#args),*) -> #ret_ty {
            #(#binds)*
            #(#body)*
            #ret
        }
    }
}

fn call(a: TokenStream, f: &str) -> TokenStream {
    let f = ident(f);
    quote! { #a.#f() }
}

/// Formats generated items as a file with the `@generated` header.
pub fn file(spec: &Spec, tokens: &TokenStream) -> Result<String, crate::Error> {
    let parsed: syn::File =
        syn::parse2(tokens.clone()).map_err(|e| crate::Error::Format { message: e.to_string() })?;
    let source = spec.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    Ok(format!(
        "// @generated by leg-codegen from {source} (spec `{}`). Do not edit: change the spec.\n\n{}",
        spec.name,
        prettyplease::unparse(&parsed)
    ))
}
