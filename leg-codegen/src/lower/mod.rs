//! Lowering a spec into one graph of outputs, each with its declared signature.
//!
//! Not part of the stable API (see the crate docs): the project's own tests and benchmarks
//! read it, and it changes without notice.
//!
//! The kernel's inputs and kinematics are built first ([`crate::mechanics::kinematics`]), the
//! built-in names are views of them (`names`), the spec's formulas are lowered against those
//! (`formula`), and for the derived form the standard outputs come from the derivation
//! instead ([`crate::mechanics::derived`]). Every output gets its arguments from the interface
//! table if it is standard, or from the input groups its formula mentions otherwise.

mod formula;
mod functions;
mod names;
mod vehicle;

pub use crate::formula::Shape;
use crate::{Form, ParamMode};
pub(crate) use formula::fits_f32;
pub use vehicle::lower_vehicle;

use crate::error::{Ctxt, Diagnostic, Error};
use crate::formula::FormulaError;
use crate::interface::InputKey;
use crate::interface::{Arg, GROUPS, InputGroup, OutputGroup, Standard, group_name};
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::mechanics::{derived, kinematics::Kinematics, regressor::BaseParameters};
use crate::problem::{self, Naming};
use crate::spec::{Base, InputDecl, Parameter, Spec};
use names::Binding;
use std::collections::BTreeSet;

/// A lowered value: a shape and its entries (row-major for matrices).
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// The shape.
    pub shape: Shape,
    /// The entries.
    pub nodes: Vec<NodeId>,
}

impl Value {
    pub(crate) fn scalar(n: NodeId) -> Self {
        Value { shape: Shape::Scalar, nodes: vec![n] }
    }
    pub(crate) fn vector(nodes: Vec<NodeId>) -> Self {
        Value { shape: Shape::Vector(nodes.len()), nodes }
    }
    pub(crate) fn matrix(rows: usize, cols: usize, nodes: Vec<NodeId>) -> Self {
        Value { shape: Shape::Matrix(rows, cols), nodes }
    }
}

/// Where an output's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// The spec's formula.
    Formula,
    /// The generator's derivation from the kinematics.
    Derived,
}

/// One output of a kernel, lowered.
#[derive(Debug, Clone)]
pub struct Output {
    /// The function name.
    pub name: String,
    /// The interface's entry, for a standard output.
    pub standard: Option<&'static Standard>,
    /// The arguments, in order: the table's for a standard output, otherwise those covering
    /// the input groups its formula mentions.
    pub args: Vec<Arg>,
    /// The paper's equation the spec names, if any.
    pub eq: Option<String>,
    /// The spec's description, if any.
    pub doc: Option<String>,
    /// Why `check` may pass without a reference (the spec's `unchecked`).
    pub unchecked: Option<String>,
    /// Where the value comes from.
    pub origin: Origin,
    /// The value (a group's: its members' entries one after the other).
    pub value: Value,
    /// The output group this function computes, for a group's function.
    pub group: Option<&'static OutputGroup>,
    /// Where the spec defines it, for a formula output.
    pub loc: Option<crate::error::Loc>,
}

/// What a kernel is, beyond its outputs: everything the emitter needs of the spec.
#[derive(Debug, Clone)]
pub struct Kernel {
    /// The spec's name: the module name.
    pub name: String,
    /// The spec file's name (for the `@generated` header).
    pub file: String,
    /// The spec's description.
    pub description: Option<String>,
    /// The joint count.
    pub dof: usize,
    /// The base and attitude form.
    pub base: Base,
    /// How parameters enter.
    pub params: ParamMode,
    /// Where the standard outputs come from.
    pub form: Form,
    /// The spec's parameters (names, values, units, docs).
    pub parameters: Vec<Parameter>,
    /// The spec's declared inputs.
    pub inputs: Vec<InputDecl>,
    /// Each joint's range of motion, rad (`None`: unbounded).
    pub joint_limits: Vec<Option<[f64; 2]>>,
    /// The chain's base parameters on this kernel's base (derived form).
    pub base_parameters: Option<BaseParameters>,
    /// The joints with a drive (docs/spec.md, "Actuators"), from 1.
    pub drives: Vec<usize>,
    /// Each joint's name (its link's; a vehicle's prefixed with its leg's, `LF_knee`).
    pub joint_names: Vec<String>,
    /// A vehicle's legs (names, first joints), `None` for a leg's kernel.
    pub vehicle: Option<VehicleLegs>,
    /// FNV-1a (64 bits) of the spec as the spec writer writes it: the same for the same leg,
    /// whatever its file's comments and layout.
    pub spec_hash: u64,
}

/// What a vehicle kernel knows of its legs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VehicleLegs {
    /// The legs' names, in declared order.
    pub names: Vec<String>,
    /// Each leg's first joint among the vehicle's.
    pub offsets: Vec<usize>,
}

/// All outputs of a kernel in one graph, so that work is shared across them.
#[derive(Debug, Clone)]
pub struct Model {
    /// The graph.
    pub graph: Graph,
    /// The outputs: the spec's order for the paper form; for the derived form the derived
    /// outputs first (in the interface table's order), then the spec's others.
    pub outputs: Vec<Output>,
    /// The kernel's description.
    pub kernel: Kernel,
}

impl Model {
    /// The output called `name` (a spec's own outputs are known by their names).
    pub fn output(&self, name: &str) -> Option<&Output> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// The standard output `id`, if the kernel has it.
    pub fn standard(&self, id: crate::interface::Id) -> Option<&Output> {
        self.outputs.iter().find(|o| o.group.is_none() && o.standard.is_some_and(|s| s.id == id))
    }
}

/// Names the generated code uses for its own items and arguments, which spec names must not
/// shadow (a runtime parameter `state` would hide the argument of that name).
const ARGUMENT_NAMES: &[&str] = &["p", "state", "attitude", "body", "force", "rates", "accelerations"];

/// The generated types a declared input's newtype must not be named like.
pub(crate) const TYPE_NAMES: &[&str] = &[
    "JointState",
    "Attitude",
    "Body",
    "Params",
    "Kernel",
    "GroundForce",
    "GroundForceFoot",
    "EulerRates",
    "EulerAccelerations",
    "Euler321",
    "Quaternion",
    "RotationMatrix",
    "Down",
];

/// The Rust type name of a declared input: `target_foot_angle` → `TargetFootAngle`.
pub(crate) fn camel_case(name: &str) -> String {
    name.split('_')
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut c = w.chars();
            c.next().map(|f| f.to_uppercase().chain(c).collect::<String>()).unwrap_or_default()
        })
        .collect()
}

/// Lowers every definition and output of `spec` (and, for the derived form, derives the
/// standard outputs); all errors are reported together. The phases, in order: the names
/// reserved (built-ins, parameters, declared inputs), the formulas lowered, the outputs'
/// signatures checked against the interface, the derived outputs merged in, the output groups
/// added, the kernel's metadata.
pub fn lower(spec: &Spec, opts: &crate::Options) -> Result<Model, Error> {
    let (params, form, base) = (opts.params, opts.form, opts.base_of(spec));
    if let Some(l) = spec.links.iter().find(|l| l.actuator.is_some() && form == Form::Paper) {
        let mut cx = Ctxt::default();
        cx.error(l.loc, problem::Kernel::PaperActuators { link: l.name.clone() });
        cx.finish(&spec.path)?;
    }
    let mut cx = Ctxt::default();
    let mut g = Graph::new();
    let kin = Kinematics::build(&mut g, spec, params, base);
    let builtins = names::builtins(&mut g, &kin, base);
    let env = reserve_names(&mut cx, &mut g, spec, params, builtins.names, &builtins.unavailable);
    let mut low = formula::Lowerer::new(
        g,
        base,
        env,
        builtins.unavailable,
        spec.definitions.iter().chain(&spec.outputs),
    );
    low.lower_all(&mut cx);
    let outputs = formula_outputs(&mut cx, &mut low, spec, form, base);
    cx.finish(&spec.path)?;
    let mut g = low.g;
    let (mut outputs, base_parameters) = match form {
        Form::Derived => {
            let values: Vec<f64> = spec.parameters.iter().map(|p| p.value).collect();
            let derived = derived::derive(&mut g, &kin, base, &values);
            (merge_derived(derived.outputs, outputs, base), Some(derived.base_parameters))
        }
        Form::Paper => (outputs, None),
    };
    add_groups(&mut outputs, base);
    let kernel = metadata(spec, params, form, base, base_parameters);
    Ok(Model { graph: g, outputs, kernel })
}

/// The first phase: every name formulas may use, bound. Parameters and declared inputs come
/// after the built-ins, so that a name taken by a built-in (of any base) is an error, not a
/// silent shadow; names the generated code uses for itself are refused too.
fn reserve_names(
    cx: &mut Ctxt,
    g: &mut Graph,
    spec: &Spec,
    params: ParamMode,
    mut env: std::collections::HashMap<String, Binding>,
    unavailable: &std::collections::HashMap<String, String>,
) -> std::collections::HashMap<String, Binding> {
    let taken = |env: &std::collections::HashMap<String, Binding>, name: &str| {
        env.contains_key(name) || unavailable.contains_key(name)
    };
    for d in spec.definitions.iter().chain(&spec.outputs) {
        if taken(&env, &d.name) {
            cx.error(d.loc, Naming::Builtin { name: d.name.clone() });
        }
    }
    let mut declared: Vec<(String, Value, Option<InputGroup>, crate::error::Loc, &'static str)> = Vec::new();
    for (i, p) in spec.parameters.iter().enumerate() {
        let node = crate::mechanics::kinematics::quantity(
            g,
            spec,
            params,
            &crate::spec::Quantity::Param { index: i, negate: false },
        );
        declared.push((p.name.clone(), Value::scalar(node), None, p.loc, "parameter"));
    }
    for (i, decl) in spec.inputs.iter().enumerate() {
        let group = InputGroup::Declared(i as u16);
        let nodes: Vec<NodeId> = (0..decl.size).map(|k| g.input(InputKey::State(group, k as u8))).collect();
        if decl.size == 1 {
            declared.push((decl.name.clone(), Value::scalar(nodes[0]), Some(group), decl.loc, "input"));
        } else {
            for (k, &node) in nodes.iter().enumerate() {
                let name = format!("{}_{}", decl.name, k + 1);
                declared.push((name, Value::scalar(node), Some(group), decl.loc, "input"));
            }
            declared.push((decl.name.clone(), Value::vector(nodes), Some(group), decl.loc, "input"));
        }
        let ty = camel_case(&decl.name);
        if TYPE_NAMES.contains(&ty.as_str()) {
            cx.error(decl.loc, Naming::TypeName { input: decl.name.clone(), ty });
        }
    }
    for (name, value, group, loc, what) in declared {
        let reserved = ARGUMENT_NAMES.contains(&name.as_str())
            || (name.len() > 1 && name.starts_with('t') && name[1..].bytes().all(|b| b.is_ascii_digit()));
        if taken(&env, &name) {
            cx.error(loc, Naming::Shadows { what, name });
        } else if reserved {
            cx.error(loc, Naming::Reserved { what, name });
        } else {
            env.insert(name, Binding { value, groups: group.into_iter().collect() });
        }
    }
    env
}

/// The spec's outputs, lowered, each with its signature: a standard output's is the
/// interface's (its formula may read nothing else, and must have its shape), another's covers
/// the groups its formula mentions. On the spec's own base this is strict: an output or name
/// that base cannot have is an error. On another base the options ask for, outputs that base
/// cannot have (standard ones, and the spec's own whose formulas need what it lacks) are left
/// out, and the uses of what it lacks by the outputs kept are one error.
fn formula_outputs(
    cx: &mut Ctxt,
    low: &mut formula::Lowerer,
    spec: &Spec,
    form: Form,
    base: Base,
) -> Vec<Output> {
    let strict = base == spec.body.base;
    let mut outputs = Vec::new();
    let mut needed = BTreeSet::new();
    for d in &spec.outputs {
        let value = low.value(&d.name);
        let standard = Standard::get(&d.name);
        let args = match standard {
            Some(s) if !s.available(base) => {
                if strict {
                    cx.error(
                        d.loc,
                        problem::Kernel::Unavailable {
                            output: d.name.clone(),
                            because: s.unavailable_because(),
                        },
                    );
                }
                continue;
            }
            Some(s) => {
                check_signature(cx, low, spec, d, s, value.as_ref(), base);
                s.args(base)
            }
            None => {
                // An output of the spec's own that needs what this base lacks is left out, as
                // a standard output would be.
                let mut deps = BTreeSet::new();
                low.needs(&d.name, &mut deps);
                if !strict && low.unavailable_uses.iter().any(|(owner, _)| deps.contains(owner)) {
                    continue;
                }
                Arg::covering(&low.groups(&d.name).into_iter().collect::<Vec<_>>())
            }
        };
        // In the derived form the derivation replaces a derivable output's formula.
        if !(form == Form::Derived && standard.is_some_and(|s| s.derived)) {
            low.needs(&d.name, &mut needed);
        }
        if let Some(value) = value {
            outputs.push(Output {
                name: d.name.clone(),
                standard,
                args,
                eq: d.eq.clone(),
                doc: d.doc.clone(),
                unchecked: d.unchecked.clone(),
                origin: Origin::Formula,
                value,
                group: None,
                loc: Some(d.loc),
            });
        }
    }
    let unavailable: Vec<Diagnostic> = std::mem::take(&mut low.unavailable_uses)
        .into_iter()
        .filter(|(owner, _)| strict || needed.contains(owner))
        .map(|(_, d)| d)
        .collect();
    if strict {
        unavailable.into_iter().for_each(|d| cx.push(d));
    } else if let Some(first) = unavailable.first() {
        cx.error(first.loc, lacking(&unavailable, form, base));
    }
    outputs
}

/// A standard output's formula reads only its declared arguments and has its declared shape.
fn check_signature(
    cx: &mut Ctxt,
    low: &mut formula::Lowerer,
    spec: &Spec,
    d: &crate::spec::Definition,
    s: &Standard,
    value: Option<&Value>,
    base: Base,
) {
    let args = s.args(base);
    let allowed: BTreeSet<InputGroup> = args.iter().flat_map(|a| a.groups()).collect();
    if let Some(extra) = low.groups(&d.name).iter().find(|g| !allowed.contains(g)) {
        let name = match extra {
            InputGroup::Declared(i) => spec.inputs[*i as usize].name.clone(),
            g => group_name(*g, base).unwrap_or_default().to_string(),
        };
        let signature = args.iter().map(|a| a.param()).collect::<Vec<_>>().join(", ");
        let e = FormulaError::Undeclared { output: d.name.clone(), signature, name };
        cx.error(d.loc, e);
    }
    if let (Some(v), Some(expected)) = (value, s.shape.shape(spec.dof())) {
        if v.shape != expected {
            let e = FormulaError::OutputShape { output: d.name.clone(), expected, found: v.shape };
            cx.error(d.loc, e);
        }
    }
}

/// The one error for the uses, by the formulas a kernel on another base keeps, of what that
/// base lacks (the paper's formulas read the body's motion everywhere): what they read, and
/// what serves that base.
fn lacking(unavailable: &[Diagnostic], form: Form, base: Base) -> problem::Kernel {
    let mut names: Vec<String> = Vec::new();
    for d in unavailable {
        if let crate::error::Problem::Formula(FormulaError::Unavailable { name, .. }) = &*d.problem {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    problem::Kernel::Lacking { names, uses: unavailable.len(), base, paper: form == Form::Paper }
}

/// The derived outputs first (in the interface table's order), then the spec's others.
fn merge_derived(
    derived: Vec<(&'static Standard, Shape, Vec<NodeId>)>,
    formulas: Vec<Output>,
    base: Base,
) -> Vec<Output> {
    let mut all: Vec<Output> = derived
        .into_iter()
        .map(|(s, shape, nodes)| Output {
            name: s.name.to_string(),
            standard: Some(s),
            args: s.args(base),
            eq: None,
            doc: None,
            unchecked: None,
            origin: Origin::Derived,
            value: Value { shape, nodes },
            group: None,
            loc: None,
        })
        .collect();
    let names: Vec<String> = all.iter().map(|o| o.name.clone()).collect();
    all.extend(formulas.into_iter().filter(|o| !names.contains(&o.name)));
    all
}

/// For each output group whose members the kernel has: one more function from their nodes.
fn add_groups(outputs: &mut Vec<Output>, base: Base) {
    for grp in GROUPS {
        let members: Option<Vec<&Output>> = grp
            .standards()
            .map(|s| outputs.iter().find(|o| o.standard.is_some_and(|m| m.id == s.id)))
            .collect();
        let Some(members) = members else { continue };
        let nodes: Vec<NodeId> = members.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
        let origin = if members.iter().all(|o| o.origin == Origin::Derived) {
            Origin::Derived
        } else {
            Origin::Formula
        };
        outputs.push(Output {
            name: grp.name.to_string(),
            standard: None,
            args: grp.args(base),
            eq: None,
            doc: None,
            unchecked: None,
            origin,
            value: Value { shape: Shape::Vector(nodes.len()), nodes },
            group: Some(grp),
            loc: None,
        });
    }
}

/// What the emitter needs of the spec besides the outputs.
fn metadata(
    spec: &Spec,
    params: ParamMode,
    form: Form,
    base: Base,
    base_parameters: Option<BaseParameters>,
) -> Kernel {
    Kernel {
        name: spec.name.clone(),
        file: spec.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default(),
        description: spec.description.clone(),
        dof: spec.dof(),
        base,
        params,
        form,
        parameters: spec.parameters.clone(),
        inputs: spec.inputs.clone(),
        joint_limits: spec
            .links
            .iter()
            .map(|l| l.limits.map(|[lo, hi]| [spec.value(&lo), spec.value(&hi)]))
            .collect(),
        base_parameters,
        joint_names: spec.links.iter().map(|l| l.name.clone()).collect(),
        drives: (1..=spec.dof()).filter(|&j| spec.links[j - 1].actuator.is_some()).collect(),
        vehicle: None,
        spec_hash: fnv1a(
            spec.to_yaml(crate::spec::write::Placement::Origins, &Default::default()).as_bytes(),
        ),
    }
}

/// The 64-bit FNV-1a hash.
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}
