//! The Rust writer: the kernel module's items, and each output's function spelled from its
//! [`Plan`].
//!
//! Each output becomes one straight-line generic function whose arguments are the typed values
//! its declared signature names; the body binds the entries the value reads, then one
//! assignment per operation in dependency order (the IR's index order), then returns
//! fixed-size arrays. No loops, no heap, no indexing, no `unsafe`; the body is generic over the
//! kernel crate's `Scalar`, so f32, f64 and SIMD lanes share it.

use super::EmitOptions;
use super::plan::{self, Name, Place, Plan, Read, Returns, Statement};
use crate::ParamMode;
use crate::interface::{Arg, InputGroup, group_doc};
use crate::ir::{Node, NodeId};
use crate::lower::{Kernel, Model, Shape, camel_case};
use crate::mechanics::Graph;
use crate::spec::{Attitude, Base};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::fmt::Write as _;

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
pub(crate) fn items(model: &Model, opts: &EmitOptions) -> String {
    let k = &model.kernel;
    if let Some(legs) = &k.vehicle {
        return vehicle_items(model, legs, opts);
    }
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
    if let (Some(b), Some(_)) = (&k.base_parameters, model.standard(crate::interface::Id::BaseRegressor)) {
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
            #[repr(transparent)]
            pub struct #ty<T>(pub #inner);
        });
    }
    if k.params == ParamMode::Runtime {
        out.extend(params_struct(k, opts));
    }
    let mut source = out.to_string();
    let plans: Vec<Plan> = model.outputs.iter().map(|o| plan::plan(model, o)).collect();
    for plan in &plans {
        source.push_str(&function(model, plan, opts));
    }
    source.push_str(&kernel_value(model, &plans, opts).to_string());
    if opts.flat {
        source.push_str(&flat(k, &plans, opts));
    }
    source
}

/// A vehicle's items: its sizes, legs and joints, the input types its signatures name, and its
/// whole-body functions.
fn vehicle_items(model: &Model, legs: &crate::lower::VehicleLegs, opts: &EmitOptions) -> String {
    let k = &model.kernel;
    let kc = &opts.kernel_crate;
    let (dof, feet) = (usize_lit(k.dof), usize_lit(legs.names.len()));
    let names = &legs.names;
    let firsts = legs.offsets.iter().map(|&o| usize_lit(o));
    let joints = &k.joint_names;
    let limits = k.joint_limits.iter().map(|l| match l {
        Some([lo, hi]) => {
            let (lo, hi) = (lit(*lo), lit(*hi));
            quote! { [#lo, #hi] }
        }
        None => quote! { [f64::NEG_INFINITY, f64::INFINITY] },
    });
    let docs = [
        format!(
            " Number of joints of the `{}` vehicle, all legs: its generalized velocity has 6 + DOF entries.",
            k.name
        ),
        " The legs, in declared order (the order of the joints and of the contacts).".to_string(),
    ];
    let (dof_doc, legs_doc) = (&docs[0], &docs[1]);
    let mut out = quote! {
        #[doc = #dof_doc]
        pub const DOF: usize = #dof;
        /// The number of legs (and feet).
        pub const FEET: usize = #feet;
        #[doc = #legs_doc]
        pub const LEGS: [&str; #feet] = [#(#names),*];
        /// Each leg's first joint among the vehicle's (its joints follow in its chain's order).
        pub const FIRST_JOINT: [usize; #feet] = [#(#firsts),*];
        /// Each joint's name, `LEG_link`.
        pub const JOINT_NAMES: [&str; #dof] = [#(#joints),*];
        /// The joints' ranges of motion [lower, upper] from the legs' specs, rad (±∞ where none is given).
        #[allow(clippy::approx_constant)]
        pub const JOINT_LIMITS: [[f64; 2]; #dof] = [#(#limits),*];
        /// The joints' angles `q` (rad) and rates `qd` (rad/s), all legs.
        pub type JointState<T> = #kc::JointState<T, #dof>;
        /// The ground's force on each foot tip, world components, N (row k: leg k's).
        pub type Contacts<T> = #kc::Contacts<T, #feet>;
        /// The body's attitude, a unit quaternion, body → world.
        pub type Attitude<T> = #kc::Quaternion<T>;
        /// Which feet are held (1) and which are free (0), for `contact_forward_dynamics`.
        pub type Stance<T> = #kc::Stance<T, #feet>;
        #[allow(unused_imports)]
        pub use #kc::{BaseAcceleration, FreeFlyer, Quaternion};
    }
    .to_string();
    let plans: Vec<Plan> = model.outputs.iter().map(|o| plan::plan(model, o)).collect();
    for plan in &plans {
        out.push_str(&function(model, plan, opts));
    }
    if opts.flat {
        out.push_str(&flat(k, &plans, opts));
    }
    out
}

/// The kernel as a value (`leg_kernel::model`): the type `Kernel` (zero-sized with baked
/// parameters, holding the `Params` with runtime ones) and its impls of the interface's
/// `KERNEL_TRAITS` whose members the kernel has all of, each method calling the function.
fn kernel_value(model: &Model, plans: &[Plan], opts: &EmitOptions) -> TokenStream {
    let k = &model.kernel;
    let kc = &opts.kernel_crate;
    let dof = usize_lit(k.dof);
    let runtime = k.params == ParamMode::Runtime;
    let name = &k.name;
    let mut out = if runtime {
        let doc = format!(
            " The `{name}` kernel as a value (`leg_kernel::model`): its trait methods are this module's functions evaluated with `params`."
        );
        quote! {
            #[doc = #doc]
            #[derive(Debug, Clone, Copy, PartialEq)]
            pub struct Kernel<T> {
                /// The link parameters every method uses.
                pub params: Params<T>,
            }
            impl<T: #kc::Scalar> Default for Kernel<T> {
                /// The kernel with the spec's parameters.
                fn default() -> Self { Kernel { params: Params::nominal() } }
            }
        }
    } else {
        let doc = format!(
            " The `{name}` kernel as a value (`leg_kernel::model`), zero-sized: its trait methods are this module's functions."
        );
        quote! {
            #[doc = #doc]
            #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
            pub struct Kernel;
        }
    };
    let self_ty = if runtime {
        quote! { Kernel<T> }
    } else {
        quote! { Kernel }
    };
    let (attitude, body, of_body) = match k.base {
        Base::Fixed => (quote! { #kc::model::Fixed }, quote! { #kc::model::Fixed }, quote! { *body }),
        Base::Moving(_) => (quote! { Attitude<T> }, quote! { Body<T> }, quote! { body.attitude }),
    };
    out.extend(quote! {
        impl<T: #kc::Scalar> #kc::model::Leg<T, #dof> for #self_ty {
            type Attitude = #attitude;
            type Body = #body;
            #[inline]
            fn name(&self) -> &str { #name }
            #[inline]
            fn joint_limits(&self) -> [[f64; 2]; #dof] { JOINT_LIMITS }
            #[inline]
            fn attitude(body: &Self::Body) -> Self::Attitude { #of_body }
        }
    });
    let plan_of = |id| {
        model
            .outputs
            .iter()
            .zip(plans)
            .find_map(|(o, p)| (o.group.is_none() && o.standard.is_some_and(|s| s.id == id)).then_some(p))
    };
    for t in crate::interface::KERNEL_TRAITS {
        let Some(members) = t.members.iter().map(|id| plan_of(*id)).collect::<Option<Vec<&Plan>>>() else {
            continue;
        };
        let methods = t.members.iter().zip(members).map(|(id, plan)| {
            let standard =
                crate::interface::STANDARD.iter().find(|s| s.id == *id).expect("a standard output");
            let fname = ident(plan.name);
            let taken: Vec<Arg> = plan.args.iter().map(|a| a.arg).collect();
            let params = standard.args.iter().map(|a| {
                let ty = match a {
                    Arg::Attitude => quote! { &Self::Attitude },
                    Arg::Body => quote! { &Self::Body },
                    Arg::State => quote! { &#kc::JointState<T, #dof> },
                    Arg::GroundForce => quote! { &#kc::GroundForce<T> },
                    a => arg_type(k, *a),
                };
                let pname = if taken.contains(a) { ident(a.param()) } else { ident("_") };
                quote! { #pname: #ty }
            });
            let p = runtime.then(|| quote! { &self.params, });
            let call = taken.iter().map(|a| ident(a.param()));
            let (ret_ty, _) = returned(plan);
            quote! {
                #[inline]
                fn #fname(&self, #(#params),*) -> #ret_ty { #fname(#p #(#call),*) }
            }
        });
        let tr = ident(t.name);
        out.extend(quote! {
            impl<T: #kc::Scalar> #kc::model::#tr<T, #dof> for #self_ty { #(#methods)* }
        });
    }
    out
}

/// The flat entry (`leg_kernel::flat`): the table of functions and `call`, which unpacks a
/// run of scalars into each function's typed arguments and its result into another.
fn flat(k: &Kernel, plans: &[Plan], opts: &EmitOptions) -> String {
    let kc_path = &opts.kernel_crate;
    let kc = quote!(#kc_path).to_string().replace(' ', "");
    let mut table = String::new();
    let mut arms = String::new();
    for (i, plan) in plans.iter().enumerate() {
        let (inputs, outputs) = (plan.flat_inputs(k), plan.flat_outputs());
        let parameters = if plan.params { k.parameters.len() } else { 0 };
        write!(
            table,
            "{kc}::flat::Function {{ name: \"{}\", parameters: {parameters}, inputs: {inputs}, outputs: {outputs} }},",
            plan.name
        )
            .expect("writes to a String");
        let mut at = 0;
        let mut next = |n: usize| {
            let items: Vec<String> = (at..at + n).map(|j| format!("x[{j}]")).collect();
            at += n;
            items
        };
        let mut body = String::new();
        let mut call_args = Vec::new();
        if plan.params {
            let fields: Vec<String> =
                k.parameters.iter().map(|q| format!("{}: {}", q.name, next(1)[0])).collect();
            write!(body, "let p = Params {{ {} }};", fields.join(", ")).expect("writes to a String");
            call_args.push("&p".to_string());
        }
        for (j, a) in plan.args.iter().enumerate() {
            let value = flat_arg(k, a.arg, &kc, &mut next);
            write!(body, "let a{j} = {value};").expect("writes to a String");
            call_args.push(format!("&a{j}"));
        }
        let entries: Vec<String> = match &plan.returns {
            Returns::Value { shape: Shape::Scalar, .. } => vec!["r".into()],
            Returns::Value { shape, .. } => flat_entries("r", *shape),
            Returns::Group { fields, .. } => {
                fields.iter().flat_map(|(f, shape, _)| flat_entries(&format!("r.{f}"), *shape)).collect()
            }
        };
        write!(
            arms,
            "{i} => {{ let (x, y) = {kc}::flat::arrays::<T, {inputs}, {outputs}>(input, output)?; {unused_x} {body} let r = {}({}); {unused_r} *y = [{}]; Ok(()) }}",
            plan.name,
            call_args.join(", "),
            entries.join(", "),
            // A function of no inputs, or of an empty result, leaves one unread.
            unused_x = if inputs == 0 { "let _ = x;" } else { "" },
            unused_r = if outputs == 0 { "let _ = &r;" } else { "" },
        )
        .expect("writes to a String");
    }
    format!(
        "/// This kernel's functions by index, for [`call`]: each one's name and how many scalars its input and its result hold.
        pub const FUNCTIONS: [{kc}::flat::Function; {count}] = [{table}];
        /// Calls function `function` of [`FUNCTIONS`] on a flat input, writing its result into `output` (the layout of `leg_kernel::flat`: the runtime parameters, then the arguments, each as its `repr(C)` layout; the result's entries, matrices by rows, a group's fields in order).
        ///
        /// # Errors
        /// An unknown function, or a slice whose length is not the function's.
        #[allow(non_snake_case, clippy::all)]
        pub fn call<T: {kc}::Scalar>(function: usize, input: &[T], output: &mut [T]) -> Result<(), {kc}::flat::CallError> {{
            let _ = (&input, &output);
            match function {{ {arms} _ => Err({kc}::flat::CallError::UnknownFunction(function)), }}
        }}",
        count = plans.len()
    )
}

/// An argument's value built from the flat input's next entries.
fn flat_arg(k: &Kernel, arg: Arg, kc: &str, next: &mut impl FnMut(usize) -> Vec<String>) -> String {
    let array = |items: Vec<String>| format!("[{}]", items.join(", "));
    let attitude = |next: &mut dyn FnMut(usize) -> Vec<String>| match k.base {
        Base::Moving(Attitude::Quaternion) => {
            let e = next(4);
            format!("{kc}::Quaternion {{ w: {}, x: {}, y: {}, z: {} }}", e[0], e[1], e[2], e[3])
        }
        Base::Moving(Attitude::RotationMatrix) => {
            let rows: Vec<String> = (0..3).map(|_| array(next(3))).collect();
            format!("{kc}::RotationMatrix([{}])", rows.join(", "))
        }
        Base::Moving(a) => format!("{kc}::{}({})", attitude_type(a), array(next(3))),
        // A fixed base's functions take no attitude.
        Base::Fixed => String::new(),
    };
    match arg {
        Arg::Positions | Arg::Accelerations | Arg::Torques => array(next(k.dof)),
        Arg::State => format!("JointState {{ q: {}, qd: {} }}", array(next(k.dof)), array(next(k.dof))),
        Arg::Attitude => attitude(next),
        Arg::Body => {
            let a = attitude(next);
            let (w, al, r) = (array(next(3)), array(next(3)), array(next(3)));
            format!("Body {{ attitude: {a}, omega0: {w}, alpha0: {al}, r0dd: {r} }}")
        }
        Arg::GroundForce => format!("GroundForce({})", array(next(3))),
        Arg::GroundForceFoot => format!("GroundForceFoot({})", array(next(3))),
        Arg::EulerRates => format!("EulerRates({})", array(next(3))),
        Arg::EulerAccelerations => format!("EulerAccelerations({})", array(next(3))),
        Arg::Declared(i) => {
            let d = &k.inputs[i as usize];
            let v = next(d.size);
            let v = if d.size == 1 { v[0].clone() } else { array(v) };
            format!("{}({v})", camel_case(&d.name))
        }
        Arg::FreeFlyer => {
            let a = attitude(next);
            let (v, w) = (array(next(3)), array(next(3)));
            format!("FreeFlyer {{ attitude: {a}, v: {v}, omega: {w} }}")
        }
        Arg::BaseAcceleration => {
            let (v, w) = (array(next(3)), array(next(3)));
            format!("BaseAcceleration {{ v_dot: {v}, omega_dot: {w} }}")
        }
        Arg::Contacts(feet) => {
            let rows: Vec<String> = (0..feet).map(|_| array(next(3))).collect();
            format!("Contacts([{}])", rows.join(", "))
        }
        Arg::Stance(feet) => format!("Stance({})", array(next(feet as usize))),
    }
}

/// The entries of a result of this shape, by rows.
fn flat_entries(value: &str, shape: Shape) -> Vec<String> {
    match shape {
        Shape::Scalar => vec![value.to_string()],
        Shape::Vector(n) => (0..n).map(|i| format!("{value}[{i}]")).collect(),
        Shape::Matrix(r, c) => {
            (0..r).flat_map(|i| (0..c).map(move |j| format!("{value}[{i}][{j}]"))).collect()
        }
    }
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
    let count = usize_lit(k.parameters.len());
    let names: Vec<&str> = k.parameters.iter().map(|p| p.name.as_str()).collect();
    let idents: Vec<Ident> = k.parameters.iter().map(|p| ident(&p.name)).collect();
    let array = quote! {
        /// The number of link parameters: `Params`' fields, in the spec's order.
        pub const PARAMETERS: usize = #count;

        #[allow(non_snake_case)]
        impl<T: Copy> Params<T> {
            /// The parameters' names, in the order of [`Params::to_array`].
            pub const NAMES: [&'static str; #count] = [#(#names),*];
            /// The parameters as an array, in the spec's order.
            pub fn to_array(self) -> [T; #count] { [#(self.#idents),*] }
            /// The parameters from an array in the spec's order.
            pub fn from_array(values: [T; #count]) -> Self {
                let [#(#idents),*] = values;
                Params { #(#idents),* }
            }
        }
    };
    quote! {
        #array

        #[doc = #doc]
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[repr(C)]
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

/// An argument's Rust type.
fn arg_type(k: &Kernel, arg: Arg) -> TokenStream {
    match arg {
        Arg::Declared(i) => {
            let ty = ident(&camel_case(&k.inputs[i as usize].name));
            quote! { &#ty<T> }
        }
        arg => arg.rust_type(&k.dof.to_string()).parse().expect("a Rust type"),
    }
}

/// Where a group's entries are read from, in Rust (`*q`, `state.q`, `force.0`; an attitude is
/// read by its own fields).
fn place(arg: &str, read: &Read) -> String {
    match (read.place, read.group) {
        (Place::Whole, _) => format!("*{arg}"),
        (Place::Field(f), _) => format!("{arg}.{f}"),
        (Place::Inner, InputGroup::Attitude) => arg.to_string(),
        (Place::Inner, _) => format!("{arg}.0"),
        (Place::Row(k), _) => format!("{arg}.0[{k}]"),
    }
}

/// `let` statements binding the read entries of one group.
fn bind(k: &Kernel, arg: &str, read: &Read) -> String {
    let place = place(arg, read);
    let name_of = |i: usize| read.entries[i].clone().unwrap_or_else(|| "_".to_string());
    let names = plan::entries(k, read.group);
    match (read.group, k.base) {
        (InputGroup::Attitude, Base::Moving(Attitude::Quaternion)) => ["w", "x", "y", "z"]
            .iter()
            .enumerate()
            .filter(|(i, _)| read.entries[*i].is_some())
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
        (InputGroup::Stance(_), _) => format!("let {} = {place};", names[0]),
        _ => format!("let [{}] = {place};", (0..names.len()).map(name_of).collect::<Vec<_>>().join(", ")),
    }
}

/// Consecutive runs of statements that define at most 64 temporaries together.
fn chunks(statements: &[Statement]) -> impl Iterator<Item = &[Statement]> {
    let mut rest = statements;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let (mut n, mut used) = (0, 0);
        while n < rest.len() && used + rest[n].width() <= 64 {
            used += rest[n].width();
            n += 1;
        }
        let (head, tail) = rest.split_at(n);
        rest = tail;
        Some(head)
    })
}

fn function(model: &Model, plan: &Plan, opts: &EmitOptions) -> String {
    let kc = &opts.kernel_crate;
    let (args, binds, arg_docs) = arguments(&model.kernel, plan);
    let text = statements(&model.graph, plan);
    let (ret_ty, ret) = returned(plan);
    let doc = docs(plan, arg_docs).into_iter().map(|line| {
        let line = format!(" {line}");
        quote! { #[doc = #line] }
    });
    let fname = ident(plan.name);
    let signature = quote! {
        #(#doc)*
        #[allow(non_snake_case, clippy::all)]
        #[inline]
        #[must_use]
        pub fn #fname<T: #kc::Scalar>(#(#args),*) -> #ret_ty
    };
    format!("{signature} {{ {binds} {text} {ret} }}")
}

/// The parameters of the signature, the `let`s that bind the entries each one's value reads,
/// and each one's line of the docs.
fn arguments(k: &Kernel, plan: &Plan) -> (Vec<TokenStream>, String, Vec<String>) {
    let mut args = Vec::new();
    let mut binds = String::new();
    let mut arg_docs = Vec::new();
    if plan.params {
        args.push(quote! { p: &Params<T> });
        arg_docs.push("- `p`: the link parameters".to_string());
    }
    for a in &plan.args {
        let (param, ty) = (ident(&a.name), arg_type(k, a.arg));
        args.push(quote! { #param: #ty });
        arg_docs.push(format!("- `{}`: {}", a.name, a.doc));
        for read in &a.reads {
            binds.push_str(&bind(k, &a.name, read));
        }
        if a.reads.is_empty() {
            // Declared by the interface but not read by this value: the signature stays.
            binds.push_str(&format!("let _ = {};", a.name));
        }
    }
    for n in &plan.params_read {
        binds.push_str(&format!("let {n} = p.{n};"));
    }
    if plan.params && plan.params_read.is_empty() {
        // The signature takes the parameters whether or not this value reads them.
        binds.push_str("let _ = p;");
    }
    (args, binds, arg_docs)
}

/// The body's statements, as text: rustc (or syn, for the formatted file) lexes it once.
/// Building them token by token, cloning each operand's tokens into every use, would be most
/// of the generator's time; writing each straight into one buffer avoids a string per node as
/// well.
///
/// Temporaries are declared 64 at a time and assigned once each. One `let` per temporary would
/// nest one lexical scope per statement, and LLVM's debug-info emission recurses through them:
/// a few thousand crash rustc in debug builds (SIGSEGV). Release code is identical either way.
/// An array pattern (`let [t1, t2]: [T; 2];`) declares them in fewer tokens than a tuple: 8%
/// less time for rustc to expand the paper's three kernels.
fn statements(g: &Graph, plan: &Plan) -> String {
    let mut text = String::with_capacity(24 * plan.statements.len());
    for chunk in chunks(&plan.statements) {
        text.push_str("let [");
        let mut count = 0;
        for statement in chunk {
            match *statement {
                Statement::SinCos(s, c, _) => write!(text, "t{}, t{},", s.0, c.0),
                Statement::SinCos4(lanes, len) => {
                    lanes[..len].iter().try_for_each(|(s, c, _)| write!(text, "t{}, t{},", s.0, c.0))
                }
                Statement::One(id) => write!(text, "t{},", id.0),
            }
            .expect("writes to a String");
            count += statement.width();
        }
        write!(text, "]: [T; {count}];").expect("writes to a String");
        chunk.iter().for_each(|st| statement(&mut text, g, plan, st));
    }
    text
}

/// An operand: its temporary or its input's binding.
fn write_name(text: &mut String, plan: &Plan, id: NodeId) {
    match plan.names.at(id) {
        Name::Temp(t) => write!(text, "t{}", t.0),
        Name::Input(key) => text.write_str(&plan.input_names[key as usize]),
    }
    .expect("writes to a String")
}

/// One assignment.
fn statement(text: &mut String, g: &Graph, plan: &Plan, statement: &Statement) {
    let id = match *statement {
        Statement::SinCos(s, c, a) => {
            write!(text, "(t{}, t{}) = ", s.0, c.0).expect("writes to a String");
            write_name(text, plan, a);
            text.push_str(".sin_cos();");
            return;
        }
        Statement::SinCos4(lanes, len) => {
            // ([s…], [c…]) = T::sin_cosN([angle…]).
            let lanes = &lanes[..len];
            text.push_str("([");
            lanes.iter().for_each(|(s, _, _)| write!(text, "t{},", s.0).expect("writes to a String"));
            text.push_str("], [");
            lanes.iter().for_each(|(_, c, _)| write!(text, "t{},", c.0).expect("writes to a String"));
            write!(text, "]) = T::sin_cos{len}([").expect("writes to a String");
            for (_, _, a) in lanes {
                write_name(text, plan, *a);
                text.push(',');
            }
            text.push_str("]);");
            return;
        }
        Statement::One(id) => id,
    };
    write!(text, "t{} = ", id.0).expect("writes to a String");
    if let Some(m) = g.fused(id) {
        // (−a).mul_add(b, c) and a.mul_add(b, −c): the negations are exact, and LLVM folds them
        // into the FNMADD and FMSUB forms.
        if m.negate_product {
            text.push_str("(-");
            write_name(text, plan, m.a);
            text.push(')');
        } else {
            write_name(text, plan, m.a);
        }
        text.push_str(".mul_add(");
        write_name(text, plan, m.b);
        text.push_str(if m.negate_addend { ", -" } else { ", " });
        write_name(text, plan, m.c);
        text.push_str(");");
        return;
    }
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
        Node::Tanh(a) => (a, None, "", ".tanh();"),
        Node::Sign(a) => (a, None, "", ".sign();"),
        Node::Input(_) => unreachable!("inputs are bound, not assigned"),
    };
    write_name(text, plan, a);
    text.push_str(sep);
    if let Some(b) = b {
        write_name(text, plan, b);
    }
    text.push_str(end);
}

/// The return type and the returned expression.
fn returned(plan: &Plan) -> (TokenStream, TokenStream) {
    let leaf = |n: &NodeId| {
        let id = match plan.names.at(*n) {
            Name::Temp(t) => Ident::new(&format!("t{}", t.0), Span::call_site()),
            Name::Input(key) => ident(&plan.input_names[key as usize]),
        };
        quote! { #id }
    };
    let value = |shape: Shape, nodes: &[NodeId]| match shape {
        Shape::Scalar => nodes.iter().map(leaf).collect(),
        Shape::Vector(_) => {
            let items = nodes.iter().map(leaf);
            quote! { [#(#items),*] }
        }
        Shape::Matrix(..) => {
            let rows = shape.rows(nodes).map(|row| {
                let items = row.iter().map(leaf);
                quote! { [#(#items),*] }
            });
            quote! { [#(#rows),*] }
        }
    };
    match &plan.returns {
        Returns::Group { group, fields } => {
            // The group's struct, each field from its member's run of entries.
            let ty = ident(group.kernel_type);
            let fields = fields.iter().map(|(f, shape, nodes)| {
                let (f, v) = (ident(f), value(*shape, nodes));
                quote! { #f: #v }
            });
            (quote! { #ty<T> }, quote! { #ty { #(#fields),* } })
        }
        Returns::Value { shape, nodes, width_is_base_parameters } => {
            let ty = match *shape {
                Shape::Scalar => quote! { T },
                Shape::Vector(n) => {
                    let n = usize_lit(n);
                    quote! { [T; #n] }
                }
                Shape::Matrix(r, c) => {
                    let r = usize_lit(r);
                    // The base regressor's width is named: the number the kernel documents.
                    let width = if *width_is_base_parameters {
                        quote! { BASE_PARAMETERS }
                    } else {
                        let c = usize_lit(c);
                        quote! { #c }
                    };
                    quote! { [[T; #width]; #r] }
                }
            };
            (ty, value(*shape, nodes))
        }
    }
}

/// The function's doc lines: the plan's, its arguments, and the inputs its value reads.
fn docs(plan: &Plan, arg_docs: Vec<String>) -> Vec<String> {
    let mut doc = plan.doc.clone();
    if !arg_docs.is_empty() {
        doc.push(String::new());
        doc.push("# Arguments".into());
        doc.extend(arg_docs);
    }
    let read: Vec<String> = plan.inputs_read.iter().map(|n| format!("`{n}`")).collect();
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
    doc
}

/// Formats generated items as a file with the `@generated` header.
pub(crate) fn file(kernel: &Kernel, source: &str) -> Result<String, crate::Error> {
    let parsed = syn::parse_file(source).map_err(|e| crate::Error::Format { message: e.to_string() })?;
    Ok(format!(
        "// @generated by leg-codegen from {} (spec `{}`). Do not edit: change the spec.\n\n{}",
        kernel.file,
        kernel.name,
        prettyplease::unparse(&parsed)
    ))
}
