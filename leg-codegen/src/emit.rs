//! Emission: the kernel module's items, from the lowered model and the interface.
//!
//! Each output becomes one straight-line generic function whose arguments are the typed values
//! its declared signature names; the body binds the entries the value reads, then one
//! assignment per operation in dependency order (the IR's index order), then returns
//! fixed-size arrays. No loops, no heap, no indexing, no `unsafe`; the body is generic over the
//! kernel crate's `Scalar`, so f32, f64 and SIMD lanes share it.

use crate::interface::InputKey;
use crate::interface::{Arg, InputGroup, entry_names, group_doc};
use crate::ir::{Node, NodeId};
use crate::lower::{Kernel, Model, Origin, Output, ParamMode, Shape, camel_case};
use crate::mechanics::Graph;
use crate::spec::{Attitude, Base};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::fmt::Write as _;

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

fn usize_lit(n: usize) -> proc_macro2::Literal {
    proc_macro2::Literal::usize_unsuffixed(n)
}

/// The names of the entries of a group, as the generated code binds them.
fn entries(k: &Kernel, group: InputGroup) -> Vec<String> {
    match group {
        InputGroup::Declared(i) => {
            let d = &k.inputs[i as usize];
            if d.size == 1 {
                vec![d.name.clone()]
            } else {
                (1..=d.size).map(|j| format!("{}_{j}", d.name)).collect()
            }
        }
        g => entry_names(g, k.dof, k.base),
    }
}

fn input_name(k: &Kernel, key: InputKey) -> String {
    match key {
        InputKey::State(g, i) => entries(k, g)[i as usize].clone(),
        InputKey::Param(p) => k.parameters[p as usize].name.clone(),
    }
}

/// The attitude type of a moving base, in the kernel crate.
fn attitude_type(a: Attitude) -> &'static str {
    match a {
        Attitude::Euler321 => "Euler321",
        Attitude::Quaternion => "Quaternion",
        Attitude::RotationMatrix => "RotationMatrix",
        Attitude::Down => "Down",
    }
}

/// The whole generated item list of a model, as Rust source text.
pub fn items(model: &Model, opts: &EmitOptions) -> String {
    let k = &model.kernel;
    let kc = &opts.kernel_crate;
    let dof = usize_lit(k.dof);
    let mut out = TokenStream::new();
    let dof_doc = format!(" Number of joints of the `{}` leg.", k.name);
    out.extend(quote! {
        #[doc = #dof_doc]
        pub const DOF: usize = #dof;
    });
    let limits = k.joint_limits.iter().map(|l| match l {
        Some([lo, hi]) => {
            let (lo, hi) = (lit(*lo), lit(*hi));
            quote! { [#lo, #hi] }
        }
        None => quote! { [f64::NEG_INFINITY, f64::INFINITY] },
    });
    out.extend(quote! {
        /// The joints' ranges of motion [lower, upper] from the spec, rad (±∞ where none is given).
        #[allow(clippy::approx_constant)]
        pub const JOINT_LIMITS: [[f64; 2]; #dof] = [#(#limits),*];
        /// This leg's joint state: the angles `q` (rad) and rates `qd` (rad/s).
        pub type JointState<T> = #kc::JointState<T, #dof>;
        // The input types this kernel's signatures name, so that `leg::GroundForce(f)` reads.
        #[allow(unused_imports)]
        pub use #kc::{GroundForce, GroundForceFoot};
    });
    for grp in model.outputs.iter().filter_map(|o| o.group) {
        let (ty, doc) = (ident(grp.kernel_type), format!(" What `{}` returns, for this leg.", grp.name));
        out.extend(quote! {
            #[doc = #doc]
            pub type #ty<T> = #kc::#ty<T, #dof>;
        });
    }
    if let (Some(b), Some(_)) = (&k.base_parameters, model.output("base_regressor")) {
        let count = usize_lit(b.count());
        let head = format!(
            " The number of base parameters of the `{}` leg on this kernel's base: the combinations β = P π of the {} inertial parameters (m, m·c, I about the joint per link) that its torques determine, the columns of `base_regressor`. The chain's structure fixes them, not the parameters' values{}:",
            k.name,
            b.full,
            if k.params == ParamMode::Runtime {
                " (the coefficients below are at the spec's values)"
            } else {
                ""
            }
        );
        let lines = b.describe().into_iter().map(|l| format!(" - {l}"));
        let docs: Vec<String> =
            std::iter::once(head).chain(std::iter::once(String::new())).chain(lines).collect();
        out.extend(quote! {
            #(#[doc = #docs])*
            pub const BASE_PARAMETERS: usize = #count;
        });
    }
    if let Base::Moving(a) = k.base {
        let ty = ident(attitude_type(a));
        let doc = format!(
            " The body's attitude as this kernel takes it: {}.",
            group_doc(InputGroup::Attitude, k.base)
        );
        out.extend(quote! {
            #[doc = #doc]
            pub type Attitude<T> = #kc::#ty<T>;
            /// The body's attitude and motion (ω0, α0, R̈0), as this kernel takes them.
            pub type Body<T> = #kc::BodyMotion<T, Attitude<T>>;
            #[allow(unused_imports)]
            pub use #kc::#ty;
        });
        if a == Attitude::Euler321 {
            out.extend(quote! {
                #[allow(unused_imports)]
                pub use #kc::{EulerAccelerations, EulerRates};
            });
        }
    }
    for d in &k.inputs {
        let ty = ident(&camel_case(&d.name));
        let doc =
            format!(" {} (the spec's declared input `{}`).", d.doc.as_deref().unwrap_or("An input"), d.name);
        let inner = if d.size == 1 {
            quote! { T }
        } else {
            let n = usize_lit(d.size);
            quote! { [T; #n] }
        };
        out.extend(quote! {
            #[doc = #doc]
            #[derive(Debug, Clone, Copy, PartialEq, Default)]
            pub struct #ty<T>(pub #inner);
        });
    }
    if k.params == ParamMode::Runtime {
        out.extend(params_struct(k, opts));
    }
    let mut source = out.to_string();
    for output in &model.outputs {
        source.push_str(&function(model, output, opts));
    }
    source
}

fn params_struct(k: &Kernel, opts: &EmitOptions) -> TokenStream {
    let kc = &opts.kernel_crate;
    let fields = k.parameters.iter().map(|p| {
        let name = ident(&p.name);
        let doc = match (&p.doc, &p.unit) {
            (Some(d), Some(u)) => format!(" {d} ({u})."),
            (Some(d), None) => format!(" {d}."),
            (None, Some(u)) => format!(" `{}` ({u}).", p.name),
            (None, None) => format!(" `{}`.", p.name),
        };
        quote! { #[doc = #doc] pub #name: T, }
    });
    let nominal = k.parameters.iter().map(|p| {
        let name = ident(&p.name);
        let v = lit(p.value);
        quote! { #name: T::from_f64(#v), }
    });
    let doc = format!(" The link parameters of the `{}` spec, read at run time.", k.name);
    quote! {
        #[doc = #doc]
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Params<T> { #(#fields)* }

        #[allow(clippy::approx_constant)]
        impl<T: #kc::Scalar> Params<T> {
            /// The values written in the spec.
            pub fn nominal() -> Self { Params { #(#nominal)* } }
        }

        impl<T: #kc::Scalar> Default for Params<T> {
            fn default() -> Self { Self::nominal() }
        }
    }
}

/// An argument's name, Rust type, doc, and for each of its groups the place its entries are
/// read from (`state.q`, `body.attitude`, …).
fn arg_parts(k: &Kernel, arg: Arg) -> (String, TokenStream, String, Vec<(InputGroup, String)>) {
    let doc = |g: InputGroup| group_doc(g, k.base);
    let ty = |arg: Arg| -> TokenStream { arg.rust_type(&k.dof.to_string()).parse().expect("a Rust type") };
    let one = |g: InputGroup, place: &str| vec![(g, place.to_string())];
    let p = arg.param().to_string();
    match arg {
        Arg::Positions => (p, ty(arg), doc(InputGroup::Q).into(), one(InputGroup::Q, "*q")),
        Arg::State => (
            p,
            ty(arg),
            format!("the joint state: {}, and {}", doc(InputGroup::Q), doc(InputGroup::Qd)),
            vec![(InputGroup::Q, "state.q".into()), (InputGroup::Qd, "state.qd".into())],
        ),
        Arg::Accelerations => (p, ty(arg), doc(InputGroup::Qdd).into(), one(InputGroup::Qdd, "*qdd")),
        Arg::Torques => (p, ty(arg), doc(InputGroup::Tau).into(), one(InputGroup::Tau, "*tau")),
        Arg::Attitude => {
            (p, ty(arg), doc(InputGroup::Attitude).into(), one(InputGroup::Attitude, "attitude"))
        }
        Arg::Body => (
            p,
            ty(arg),
            format!(
                "the body: `attitude`, {}; `omega0`, {}; `alpha0`, {}; `r0dd`, {}",
                doc(InputGroup::Attitude),
                doc(InputGroup::Omega0),
                doc(InputGroup::Alpha0),
                doc(InputGroup::R0dd)
            ),
            vec![
                (InputGroup::Attitude, "body.attitude".into()),
                (InputGroup::Omega0, "body.omega0".into()),
                (InputGroup::Alpha0, "body.alpha0".into()),
                (InputGroup::R0dd, "body.r0dd".into()),
            ],
        ),
        Arg::GroundForce => (p, ty(arg), doc(InputGroup::Fg).into(), one(InputGroup::Fg, "force.0")),
        Arg::GroundForceFoot => {
            (p, ty(arg), doc(InputGroup::FgFoot).into(), one(InputGroup::FgFoot, "force.0"))
        }
        Arg::EulerRates => (p, ty(arg), doc(InputGroup::EulerD).into(), one(InputGroup::EulerD, "rates.0")),
        Arg::EulerAccelerations => {
            (p, ty(arg), doc(InputGroup::EulerDd).into(), one(InputGroup::EulerDd, "accelerations.0"))
        }
        Arg::Declared(i) => {
            let d = &k.inputs[i as usize];
            let ty = ident(&camel_case(&d.name));
            let place = format!("{}.0", d.name);
            (
                d.name.clone(),
                quote! { &#ty<T> },
                d.doc.clone().unwrap_or_default(),
                one(InputGroup::Declared(i), &place),
            )
        }
    }
}

/// `let` statements binding the used entries of one group read from `place`.
fn bind(k: &Kernel, group: InputGroup, place: &str, used: &[InputKey]) -> String {
    let names = entries(k, group);
    let name_of = |i: usize| {
        if used.contains(&InputKey::State(group, i as u8)) { names[i].clone() } else { "_".to_string() }
    };
    match (group, k.base) {
        (InputGroup::Attitude, Base::Moving(Attitude::Quaternion)) => ["w", "x", "y", "z"]
            .iter()
            .enumerate()
            .filter(|(i, _)| name_of(*i) != "_")
            .map(|(i, f)| format!("let {} = {place}.{f};", names[i]))
            .collect(),
        (InputGroup::Attitude, Base::Moving(Attitude::RotationMatrix)) => {
            let rows: Vec<String> = (0..3)
                .map(|r| format!("[{}]", (0..3).map(|c| name_of(r * 3 + c)).collect::<Vec<_>>().join(", ")))
                .collect();
            format!("let [{}] = {place}.0;", rows.join(", "))
        }
        (InputGroup::Attitude, _) => {
            format!("let [{}] = {place}.0;", (0..names.len()).map(name_of).collect::<Vec<_>>().join(", "))
        }
        (InputGroup::Declared(i), _) if k.inputs[i as usize].size == 1 => {
            format!("let {} = {place};", names[0])
        }
        _ => format!("let [{}] = {place};", (0..names.len()).map(name_of).collect::<Vec<_>>().join(", ")),
    }
}

/// What holds a node's value in a generated function.
#[derive(Clone, Copy)]
enum Name {
    /// The temporary `t<id>`.
    Temp(NodeId),
    /// An input's binding, by index into the graph's input table.
    Input(u32),
}

/// One assignment of a generated function.
enum Statement {
    /// `t<id> = …;`
    One(NodeId),
    /// `(t<sin>, t<cos>) = angle.sin_cos();`
    SinCos(NodeId, NodeId, NodeId),
}

/// Consecutive runs of statements that define at most 64 temporaries together.
fn chunks(statements: &[Statement]) -> impl Iterator<Item = &[Statement]> {
    let width = |s: &Statement| if matches!(s, Statement::SinCos(..)) { 2 } else { 1 };
    let mut rest = statements;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let (mut n, mut used) = (0, 0);
        while n < rest.len() && used + width(&rest[n]) <= 64 {
            used += width(&rest[n]);
            n += 1;
        }
        let (head, tail) = rest.split_at(n);
        rest = tail;
        Some(head)
    })
}

fn function(model: &Model, output: &Output, opts: &EmitOptions) -> String {
    let k = &model.kernel;
    let g: &Graph = &model.graph;
    let kc = &opts.kernel_crate;
    let roots = &output.value.nodes;
    let live = g.reachable(roots);
    let used = g.used_inputs(roots);

    let mut args = Vec::new();
    let mut binds = String::new();
    let mut arg_docs = Vec::new();
    if k.params == ParamMode::Runtime {
        args.push(quote! { p: &Params<T> });
        arg_docs.push("- `p`: the link parameters".to_string());
    }
    for &arg in &output.args {
        let (name, ty, doc, places) = arg_parts(k, arg);
        let param = ident(&name);
        args.push(quote! { #param: #ty });
        arg_docs.push(format!("- `{name}`: {doc}"));
        let mut any = false;
        for (group, place) in places {
            if used.iter().any(|key| matches!(key, InputKey::State(gr, _) if *gr == group)) {
                binds.push_str(&bind(k, group, &place, &used));
                any = true;
            }
        }
        if !any {
            // Declared by the interface but not read by this value: the signature stays.
            binds.push_str(&format!("let _ = {name};"));
        }
    }
    for key in &used {
        if let InputKey::Param(_) = key {
            let n = input_name(k, *key);
            binds.push_str(&format!("let {n} = p.{n};"));
        }
    }

    // sin and cos of the same angle become one `sin_cos` call.
    let pairs = g.sin_cos(&live);

    // The statements are written as text, which rustc (or syn, for the formatted file) lexes
    // once: building them token by token, cloning each operand's tokens into every use, was
    // most of the generator's time; writing each straight into one buffer avoids a string per
    // node as well.
    let input_names: Vec<String> = g.inputs().iter().map(|&key| input_name(k, key)).collect();
    // `names[i]`: what holds node i's value.
    let mut names: Vec<Option<Name>> = vec![None; g.nodes().len()];
    let mut statements = Vec::new();
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let id = NodeId(i as u32);
        match *node {
            Node::Input(key) => names[i] = Some(Name::Input(key)),
            Node::Sin(a) | Node::Cos(a) if pairs[&a].paired().is_some() => {
                let (s, c) = pairs[&a].paired().expect("paired");
                if id == s.min(c) {
                    statements.push(Statement::SinCos(s, c, a));
                    names[s.index()] = Some(Name::Temp(s));
                    names[c.index()] = Some(Name::Temp(c));
                }
            }
            _ => {
                statements.push(Statement::One(id));
                names[i] = Some(Name::Temp(id));
            }
        }
    }
    let write_name = |text: &mut String, id: NodeId| {
        match names[id.index()].expect("children are named before parents") {
            Name::Temp(t) => write!(text, "t{}", t.0),
            Name::Input(key) => text.write_str(&input_names[key as usize]),
        }
        .expect("writes to a String")
    };
    let write_statement = |text: &mut String, statement: &Statement| {
        let id = match *statement {
            Statement::SinCos(s, c, a) => {
                write!(text, "(t{}, t{}) = ", s.0, c.0).expect("writes to a String");
                write_name(text, a);
                text.push_str(".sin_cos();");
                return;
            }
            Statement::One(id) => id,
        };
        write!(text, "t{} = ", id.0).expect("writes to a String");
        let (a, b, sep, end) = match g.node(id) {
            Node::Const(bits) => {
                write!(text, "T::from_f64({});", lit_text(f64::from_bits(bits))).expect("writes to a String");
                return;
            }
            Node::Neg(a) => {
                text.push('-');
                (a, None, "", ";")
            }
            Node::Add(a, b) => (a, Some(b), " + ", ";"),
            Node::Sub(a, b) => (a, Some(b), " - ", ";"),
            Node::Mul(a, b) => (a, Some(b), " * ", ";"),
            Node::Div(a, b) => (a, Some(b), " / ", ";"),
            Node::Atan2(y, x) => (y, Some(x), ".atan2(", ");"),
            Node::Sin(a) => (a, None, "", ".sin();"),
            Node::Cos(a) => (a, None, "", ".cos();"),
            Node::Tan(a) => (a, None, "", ".tan();"),
            Node::Asin(a) => (a, None, "", ".asin();"),
            Node::Acos(a) => (a, None, "", ".acos();"),
            Node::Sqrt(a) => (a, None, "", ".sqrt();"),
            Node::Abs(a) => (a, None, "", ".abs();"),
            Node::Input(_) => unreachable!("inputs are bound, not assigned"),
        };
        write_name(text, a);
        text.push_str(sep);
        if let Some(b) = b {
            write_name(text, b);
        }
        text.push_str(end);
    };

    let leaf = |n: &NodeId| {
        let id = match names[n.index()].expect("outputs are named") {
            Name::Temp(t) => Ident::new(&format!("t{}", t.0), Span::call_site()),
            Name::Input(key) => ident(&input_names[key as usize]),
        };
        quote! { #id }
    };
    let (ret_ty, ret) = match (output.group, output.value.shape) {
        (Some(grp), _) => {
            // The group's struct, each field from its member's run of entries.
            let ty = ident(grp.kernel_type);
            let mut at = 0;
            let fields = grp.standards().zip(grp.fields).map(|(s, f)| {
                let shape = s.shape.shape(k.dof).unwrap_or(Shape::Vector(0));
                let part = roots.get(at..at + shape.len()).unwrap_or(&[]);
                at += shape.len();
                let value = match shape {
                    Shape::Scalar => part.iter().map(leaf).collect(),
                    Shape::Vector(_) => {
                        let items = part.iter().map(leaf);
                        quote! { [#(#items),*] }
                    }
                    Shape::Matrix(..) => {
                        let rows = shape.rows(part).map(|row| {
                            let items = row.iter().map(leaf);
                            quote! { [#(#items),*] }
                        });
                        quote! { [#(#rows),*] }
                    }
                };
                let f = ident(f);
                quote! { #f: #value }
            });
            (quote! { #ty<T> }, quote! { #ty { #(#fields),* } })
        }
        (None, shape) => match shape {
            Shape::Scalar => (quote! { T }, roots.iter().map(leaf).collect()),
            Shape::Vector(n) => {
                let n = usize_lit(n);
                let items = roots.iter().map(leaf);
                (quote! { [T; #n] }, quote! { [#(#items),*] })
            }
            Shape::Matrix(r, c) => {
                let (r, cl) = (usize_lit(r), usize_lit(c));
                let rows = shape.rows(roots).map(|row| {
                    let items = row.iter().map(leaf);
                    quote! { [#(#items),*] }
                });
                // The base regressor's width is named: the number the kernel documents.
                let width = match output.standard.map(|s| s.id) {
                    Some(crate::interface::Id::BaseRegressor) => quote! { BASE_PARAMETERS },
                    _ => quote! { #cl },
                };
                (quote! { [[T; #width]; #r] }, quote! { [#(#rows),*] })
            }
        },
    };

    // Temporaries are declared 64 at a time and assigned once each. One `let` per temporary
    // would nest one lexical scope per statement, and LLVM's debug-info emission recurses
    // through them: a few thousand crash rustc in debug builds (SIGSEGV). Release code is
    // identical either way. An array pattern (`let [t1, t2]: [T; 2];`) declares them in fewer
    // tokens than a tuple: 8% less time for rustc to expand the paper's three kernels.
    let mut text = String::with_capacity(24 * statements.len());
    for chunk in chunks(&statements) {
        text.push_str("let [");
        let mut count = 0;
        for statement in chunk {
            match *statement {
                Statement::SinCos(s, c, _) => write!(text, "t{}, t{},", s.0, c.0),
                Statement::One(id) => write!(text, "t{},", id.0),
            }
            .expect("writes to a String");
            count += if matches!(statement, Statement::SinCos(..)) { 2 } else { 1 };
        }
        write!(text, "]: [T; {count}];").expect("writes to a String");
        chunk.iter().for_each(|statement| write_statement(&mut text, statement));
    }

    let counts = g.op_counts(roots);
    let mut doc = Vec::new();
    match (output.standard, &output.doc) {
        (_, _) if output.group.is_some() => {
            doc.push(output.group.map(|g| g.doc).unwrap_or_default().to_string())
        }
        (Some(s), _) => doc.push(s.doc.to_string()),
        (None, Some(d)) => doc.push(d.clone()),
        (None, None) => doc.push(format!("The `{}` output of the spec.", output.name)),
    }
    doc.push(String::new());
    let eq = output.eq.as_ref().map(|e| format!(" (eq {e})")).unwrap_or_default();
    match (output.origin, output.standard) {
        (Origin::Derived, _) => {
            doc.push("Derived form: from the spec's kinematics by symbolic Newton–Euler.".into())
        }
        (Origin::Formula, Some(_)) => {
            doc.push(format!("Paper form: the spec's formula{eq}."));
            if let Some(d) = &output.doc {
                doc.push(d.clone());
            }
        }
        (Origin::Formula, None) if !eq.is_empty() => doc.push(format!("The spec's formula{eq}.")),
        (Origin::Formula, None) => {}
    }
    doc.push(format!("Generated from `{}` by leg-codegen: {counts}.", k.name));
    if !arg_docs.is_empty() {
        doc.push(String::new());
        doc.push("# Arguments".into());
        doc.extend(arg_docs);
    }
    let read: Vec<String> = used
        .iter()
        .filter(|k| matches!(k, InputKey::State(..)))
        .map(|key| format!("`{}`", input_name(k, *key)))
        .collect();
    doc.push(String::new());
    doc.push("# Inputs read".into());
    doc.push(if read.is_empty() {
        "None: the value is constant for these parameters.".into()
    } else {
        format!(
            "{}. A NaN in any of these gives a NaN in the result; no other entry of the arguments can change it.",
            read.join(", ")
        )
    });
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
        pub fn #fname<T: #kc::Scalar>(#(#args),*) -> #ret_ty
    };
    format!("{signature} {{ {binds} {text} {ret} }}")
}

/// Formats generated items as a file with the `@generated` header.
pub fn file(kernel: &Kernel, source: &str) -> Result<String, crate::Error> {
    let parsed = syn::parse_file(source).map_err(|e| crate::Error::Format { message: e.to_string() })?;
    Ok(format!(
        "// @generated by leg-codegen from {} (spec `{}`). Do not edit: change the spec.\n\n{}",
        kernel.file,
        kernel.name,
        prettyplease::unparse(&parsed)
    ))
}
