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
use quote::quote;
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
    lit_text(v).parse().expect("a float literal")
}

fn lit_text(v: f64) -> String {
    // `{:?}` prints the shortest text that reads back as the same f64, so output is exact
    // and deterministic.
    let text = format!("{v:?}");
    if text.contains(['.', 'e', 'E']) { text } else { format!("{text}.0") }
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

/// The whole generated item list of a model, as Rust source text.
pub fn items(spec: &Spec, model: &Model, opts: &EmitOptions) -> String {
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
    let mut source = out.to_string();
    for output in &model.outputs {
        source.push_str(&function(spec, model, output, opts));
    }
    source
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

fn function(spec: &Spec, model: &Model, output: &crate::lower::Output, opts: &EmitOptions) -> String {
    let g: &Graph = &model.graph;
    let scalar = &opts.scalar_trait;
    let roots = &output.value.nodes;
    let live = g.reachable(roots);
    let used = g.used_inputs(roots);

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

    // The statements are written as text, which rustc (or syn, for the formatted file) lexes
    // once: building them token by token, cloning each operand's tokens into every use, was
    // most of the generator's time.
    // `names[i]`: the Rust name holding node i's value.
    let mut names: Vec<Option<String>> = vec![None; g.nodes().len()];
    // (how many temporaries an assignment defines and their names, the assignment)
    let mut lets: Vec<(usize, String, String)> = Vec::new();
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let r = |c: NodeId| names[c.index()].as_deref().expect("children are named before parents");
        let expr = match *node {
            Node::Input(k) => {
                names[i] = Some(input_name(spec, g.inputs()[k as usize]));
                continue;
            }
            Node::Const(bits) => format!("T::from_f64({})", lit_text(f64::from_bits(bits))),
            Node::Add(a, b) => format!("{} + {}", r(a), r(b)),
            Node::Sub(a, b) => format!("{} - {}", r(a), r(b)),
            Node::Mul(a, b) => format!("{} * {}", r(a), r(b)),
            Node::Div(a, b) => format!("{} / {}", r(a), r(b)),
            Node::Neg(a) => format!("-{}", r(a)),
            Node::Sin(a) | Node::Cos(a) if sin_of.contains_key(&a) && cos_of.contains_key(&a) => {
                let (s, c) = (sin_of[&a], cos_of[&a]);
                if i == s.min(c) {
                    let assign = format!("(t{s}, t{c}) = {}.sin_cos();", r(a));
                    lets.push((2, format!("t{s}, t{c},"), assign));
                    names[s] = Some(format!("t{s}"));
                    names[c] = Some(format!("t{c}"));
                }
                continue;
            }
            Node::Sin(a) => format!("{}.sin()", r(a)),
            Node::Cos(a) => format!("{}.cos()", r(a)),
            Node::Tan(a) => format!("{}.tan()", r(a)),
            Node::Asin(a) => format!("{}.asin()", r(a)),
            Node::Acos(a) => format!("{}.acos()", r(a)),
            Node::Sqrt(a) => format!("{}.sqrt()", r(a)),
            Node::Abs(a) => format!("{}.abs()", r(a)),
            Node::Atan2(y, x) => format!("{}.atan2({})", r(y), r(x)),
        };
        lets.push((1, format!("t{i},"), format!("t{i} = {expr};")));
        names[i] = Some(format!("t{i}"));
    }

    let leaf = |n: &NodeId| {
        let name = names[n.index()].as_deref().expect("outputs are named");
        let id = ident(name);
        quote! { #id }
    };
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
    let mut text = String::new();
    let mut chunk: Vec<&(usize, String, String)> = Vec::new();
    let mut width = 0;
    let flush = |chunk: &mut Vec<&(usize, String, String)>, text: &mut String| {
        if chunk.is_empty() {
            return;
        }
        let count: usize = chunk.iter().map(|(n, _, _)| n).sum();
        text.push_str("let (");
        chunk.iter().for_each(|(_, names, _)| text.push_str(names));
        text.push_str("): (");
        (0..count).for_each(|_| text.push_str("T,"));
        text.push_str(");");
        chunk.drain(..).for_each(|(_, _, assign)| text.push_str(assign));
    };
    for entry in &lets {
        if width + entry.0 > 64 {
            flush(&mut chunk, &mut text);
            width = 0;
        }
        width += entry.0;
        chunk.push(entry);
    }
    flush(&mut chunk, &mut text);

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
    let signature = quote! {
        #(#doc)*
        #[allow(non_snake_case, clippy::all)]
        #[inline]
        #[must_use]
        pub fn #fname<T: #scalar>(#(#args),*) -> #ret_ty
    };
    let binds = quote! { #(#binds)* };
    format!("{signature} {{ {binds} {text} {ret} }}")
}

/// Formats generated items as a file with the `@generated` header.
pub fn file(spec: &Spec, source: &str) -> Result<String, crate::Error> {
    let parsed = syn::parse_file(source).map_err(|e| crate::Error::Format { message: e.to_string() })?;
    let source = spec.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    Ok(format!(
        "// @generated by leg-codegen from {source} (spec `{}`). Do not edit: change the spec.\n\n{}",
        spec.name,
        prettyplease::unparse(&parsed)
    ))
}
