//! One generated function, planned once from the lowered model and the interface, for every
//! writer (Rust now, C next): its arguments and the entries each binds, the statements in
//! dependency order with sin/cos pairs scheduled, what it returns, and its documentation. A
//! writer only spells the plan in its language.

use crate::ParamMode;
use crate::interface::{Arg, InputGroup, InputKey, OutputGroup, entry_names, group_doc, group_len};
use crate::ir::{Node, NodeId, NodeMap, OpCounts};
use crate::lower::{Kernel, Model, Origin, Output, Shape};
use crate::mechanics::Graph;

/// Where one group of an argument's entries is, structurally: the writer spells the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Place {
    /// The argument is the group's array (`q`, `qdd`, `tau`).
    Whole,
    /// A field of the argument (`state.q`, `body.omega0`), by name.
    Field(&'static str),
    /// The argument's one wrapped value (`GroundForce(f)`, a declared input).
    Inner,
    /// Row `k` of the argument's wrapped rows (`contacts.0[k]`: one foot's force).
    Row(usize),
}

/// One group an argument carries, and which of its entries the function reads.
#[derive(Debug, Clone)]
pub(crate) struct Read {
    /// The group.
    pub group: InputGroup,
    /// Where it is in the argument.
    pub place: Place,
    /// Per entry, its binding name if the function reads it.
    pub entries: Vec<Option<String>>,
}

/// One argument of a function.
#[derive(Debug, Clone)]
pub(crate) struct ArgPlan {
    /// Its typed kind.
    pub arg: Arg,
    /// Its parameter name.
    pub name: String,
    /// What it is, with units.
    pub doc: String,
    /// The groups it carries that the function reads (none: the argument is unread).
    pub reads: Vec<Read>,
}

/// What holds a node's value in the function body.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Name {
    /// The temporary of that node.
    Temp(NodeId),
    /// An input's binding, by index into the graph's input table.
    Input(u32),
}

/// One assignment of the function body.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Statement {
    /// `t = <node>`.
    One(NodeId),
    /// `(sin, cos) = sin_cos(angle)`.
    SinCos(NodeId, NodeId, NodeId),
    /// Two to four of those at once (`T::sin_cos2` to `T::sin_cos4`), for angles that are
    /// inputs: the first `len` of the (sin, cos, angle) triples.
    SinCos4([(NodeId, NodeId, NodeId); 4], usize),
}

impl Statement {
    /// How many temporaries it defines.
    pub fn width(&self) -> usize {
        match self {
            Statement::SinCos(..) => 2,
            Statement::SinCos4(_, len) => 2 * len,
            Statement::One(_) => 1,
        }
    }
}

/// What a function returns.
#[derive(Debug, Clone)]
pub(crate) enum Returns {
    /// A value: a scalar, a vector or a matrix (rows of `Shape::rows`), its width named by the
    /// kernel's `BASE_PARAMETERS` for the base regressor.
    Value { shape: Shape, nodes: Vec<NodeId>, width_is_base_parameters: bool },
    /// An output group's struct, one field per member.
    Group { group: &'static OutputGroup, fields: Vec<(&'static str, Shape, Vec<NodeId>)> },
}

/// A function, planned.
pub(crate) struct Plan<'m> {
    /// The function's name.
    pub name: &'m str,
    /// Its documentation, line by line (the meaning, the form and equation, the op counts;
    /// the writer adds the arguments and the inputs read in its own syntax).
    pub doc: Vec<String>,
    /// Whether it takes the runtime parameters first.
    pub params: bool,
    /// Its arguments, in order.
    pub args: Vec<ArgPlan>,
    /// The parameters the body reads from the runtime parameters, by name.
    pub params_read: Vec<String>,
    /// The assignments, in dependency order.
    pub statements: Vec<Statement>,
    /// What holds each live node's value.
    pub names: NodeMap<Name>,
    /// The binding name of each graph input.
    pub input_names: Vec<String>,
    /// The return value.
    pub returns: Returns,
    /// The state inputs it reads, by binding name, in the interface's order.
    pub inputs_read: Vec<String>,
}

impl Plan<'_> {
    /// How many scalars the flat entry's input of this function holds: the runtime
    /// parameters, then each argument's entries.
    pub fn flat_inputs(&self, k: &Kernel) -> usize {
        let params = if self.params { k.parameters.len() } else { 0 };
        params + self.args.iter().map(|a| arg_len(k, a.arg)).sum::<usize>()
    }

    /// How many scalars its result holds.
    pub fn flat_outputs(&self) -> usize {
        match &self.returns {
            Returns::Value { nodes, .. } => nodes.len(),
            Returns::Group { fields, .. } => fields.iter().map(|(_, _, nodes)| nodes.len()).sum(),
        }
    }
}

/// How many scalars an argument holds (its `repr(C)` layout is that many in a row).
pub(crate) fn arg_len(k: &Kernel, arg: Arg) -> usize {
    arg.groups()
        .into_iter()
        .map(|g| match g {
            InputGroup::Declared(i) => k.inputs[i as usize].size,
            g => group_len(g, k.dof, k.base),
        })
        .sum()
}

/// The binding names of a group's entries.
pub(crate) fn entries(k: &Kernel, group: InputGroup) -> Vec<String> {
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

/// The binding name of an input.
pub(crate) fn input_name(k: &Kernel, key: InputKey) -> String {
    match key {
        InputKey::State(g, i) => entries(k, g)[i as usize].clone(),
        InputKey::Param(p) => k.parameters[p as usize].name.clone(),
    }
}

/// An argument's name, doc, and where each of its groups is.
pub(crate) fn arg_layout(k: &Kernel, arg: Arg) -> (String, String, Vec<(InputGroup, Place)>) {
    use InputGroup as G;
    let doc = |g: InputGroup| group_doc(g, k.base);
    let one = |g: InputGroup, place: Place| vec![(g, place)];
    let p = arg.param().to_string();
    match arg {
        Arg::Positions => (p, doc(G::Q).into(), one(G::Q, Place::Whole)),
        Arg::State => (
            p,
            format!("the joint state: {}, and {}", doc(G::Q), doc(G::Qd)),
            vec![(G::Q, Place::Field("q")), (G::Qd, Place::Field("qd"))],
        ),
        Arg::Accelerations => (p, doc(G::Qdd).into(), one(G::Qdd, Place::Whole)),
        Arg::Torques => (p, doc(G::Tau).into(), one(G::Tau, Place::Whole)),
        Arg::Attitude => (p, doc(G::Attitude).into(), one(G::Attitude, Place::Inner)),
        Arg::Body => (
            p,
            format!(
                "the body: `attitude`, {}; `omega0`, {}; `alpha0`, {}; `r0dd`, {}",
                doc(G::Attitude),
                doc(G::Omega0),
                doc(G::Alpha0),
                doc(G::R0dd)
            ),
            vec![
                (G::Attitude, Place::Field("attitude")),
                (G::Omega0, Place::Field("omega0")),
                (G::Alpha0, Place::Field("alpha0")),
                (G::R0dd, Place::Field("r0dd")),
            ],
        ),
        Arg::GroundForce => (p, doc(G::Fg).into(), one(G::Fg, Place::Inner)),
        Arg::GroundForceFoot => (p, doc(G::FgFoot).into(), one(G::FgFoot, Place::Inner)),
        Arg::EulerRates => (p, doc(G::EulerD).into(), one(G::EulerD, Place::Inner)),
        Arg::EulerAccelerations => (p, doc(G::EulerDd).into(), one(G::EulerDd, Place::Inner)),
        Arg::Declared(i) => {
            let d = &k.inputs[i as usize];
            (d.name.clone(), d.doc.clone().unwrap_or_default(), one(G::Declared(i), Place::Inner))
        }
        Arg::FreeFlyer => (
            p,
            format!(
                "the floating base: `attitude`, {}; `v`, {}; `omega`, {}",
                doc(G::Attitude),
                doc(G::V0),
                doc(G::Omega0)
            ),
            vec![
                (G::Attitude, Place::Field("attitude")),
                (G::V0, Place::Field("v")),
                (G::Omega0, Place::Field("omega")),
            ],
        ),
        Arg::BaseAcceleration => (
            p,
            format!("the base's acceleration: `v_dot`, {}; `omega_dot`, {}", doc(G::V0d), doc(G::Alpha0)),
            vec![(G::V0d, Place::Field("v_dot")), (G::Alpha0, Place::Field("omega_dot"))],
        ),
        Arg::Contacts(feet) => (
            p,
            format!("row k: {} of leg k (legs in declared order)", doc(G::Contact(0))),
            (0..feet).map(|f| (G::Contact(f), Place::Row(f as usize))).collect(),
        ),
        Arg::Stance(feet) => (
            p,
            format!("entry k: {} (leg k's foot, legs in declared order)", doc(G::Stance(0))),
            (0..feet).map(|f| (G::Stance(f), Place::Row(f as usize))).collect(),
        ),
    }
}

/// The largest function (in operations) whose statements go in order of their earliest start
/// in the latency model; larger ones keep the graph's order. Measured against Pinocchio's
/// generated code (docs/performance.md): in start order fixed-base inverse dynamics (179
/// operations) took 6% less time and the inverse dynamics + wrench group 10% less, but the
/// derivative groups (700 operations and more), whose many values then live at once, 9–15%
/// more; the control step (428) took 58 instructions more (860 → 918) and stays in the
/// graph's order.
const BY_START_UP_TO: usize = 400;

/// The plan of `output`'s function.
pub(crate) fn plan<'m>(model: &'m Model, output: &'m Output) -> Plan<'m> {
    let k = &model.kernel;
    let g: &Graph = &model.graph;
    let roots = &output.value.nodes;
    // What the body computes: a product fused into every multiply-add that reads it is not.
    let live = g.computed(roots);
    let used = g.used_inputs(roots);
    let args = output
        .args
        .iter()
        .map(|&arg| {
            let (name, doc, places) = arg_layout(k, arg);
            let reads = places
                .into_iter()
                .filter(|(group, _)| {
                    used.iter().any(|key| matches!(key, InputKey::State(gr, _) if gr == group))
                })
                .map(|(group, place)| {
                    let entries = entries(k, group)
                        .into_iter()
                        .enumerate()
                        .map(|(i, n)| used.contains(&InputKey::State(group, i as u8)).then_some(n))
                        .collect();
                    Read { group, place, entries }
                })
                .collect();
            ArgPlan { arg, name, doc, reads }
        })
        .collect();
    let params_read =
        used.iter().filter(|key| matches!(key, InputKey::Param(_))).map(|&key| input_name(k, key)).collect();
    // sin and cos of the same angle become one `sin_cos`.
    let pairs = g.sin_cos(&live);
    let mut names: NodeMap<Name> = NodeMap::new(g.nodes().len());
    let mut statements = Vec::new();
    let counts = g.op_counts(roots);
    let mut order: Vec<usize> = (0..g.nodes().len()).filter(|&i| live[i]).collect();
    if counts.total() <= BY_START_UP_TO {
        // Each statement where the latency model can start it: the compiler's scheduler then
        // starts the sines and cosines and every chain as early as they can go.
        order.sort_by_key(|&i| {
            let id = NodeId(i as u32);
            (g.ready(id).saturating_sub(crate::ir::latency(g.node(id), g.fused(id).is_some())), i)
        });
    }
    for i in order {
        let node = &g.nodes()[i];
        let id = NodeId(i as u32);
        match *node {
            Node::Input(key) => names.insert(id, Name::Input(key)),
            Node::Sin(a) | Node::Cos(a) if pairs[&a].paired().is_some() => {
                if let Some((s, c)) = pairs[&a].paired().filter(|(s, c)| id == *s.min(c)) {
                    statements.push(Statement::SinCos(s, c, a));
                    names.insert(s, Name::Temp(s));
                    names.insert(c, Name::Temp(c));
                }
            }
            _ => {
                statements.push(Statement::One(id));
                names.insert(id, Name::Temp(id));
            }
        }
    }
    let statements = batch_sin_cos(g, statements);
    let returns = match output.group {
        Some(grp) => {
            let mut at = 0;
            let fields = grp
                .standards()
                .zip(grp.fields)
                .map(|(s, &f)| {
                    let shape = s.shape.shape(k.dof).unwrap_or(Shape::Vector(0));
                    let part = roots.get(at..at + shape.len()).unwrap_or(&[]).to_vec();
                    at += shape.len();
                    (f, shape, part)
                })
                .collect();
            Returns::Group { group: grp, fields }
        }
        None => Returns::Value {
            shape: output.value.shape,
            nodes: roots.clone(),
            width_is_base_parameters: output
                .standard
                .is_some_and(|s| s.id == crate::interface::Id::BaseRegressor),
        },
    };
    let inputs_read =
        used.iter().filter(|key| matches!(key, InputKey::State(..))).map(|&key| input_name(k, key)).collect();
    Plan {
        name: &output.name,
        doc: doc(k, output, &counts),
        params: k.params == ParamMode::Runtime,
        args,
        params_read,
        statements,
        names,
        input_names: g.inputs().iter().map(|&key| input_name(k, key)).collect(),
        returns,
        inputs_read,
    }
}

/// The statements with the sin/cos pairs of input angles four at a time, each batch where its
/// first pair was (the angles are inputs: every batch member's value is ready there).
fn batch_sin_cos(g: &Graph, statements: Vec<Statement>) -> Vec<Statement> {
    let of_input = |st: &Statement| match *st {
        Statement::SinCos(s, c, a) if matches!(g.node(a), Node::Input(_)) => Some((s, c, a)),
        _ => None,
    };
    let pairs: Vec<(NodeId, NodeId, NodeId)> = statements.iter().filter_map(of_input).collect();
    if pairs.len() < 2 {
        return statements;
    }
    let mut batches = pairs.chunks(4).map(|chunk| {
        let mut lanes = [chunk[0]; 4];
        lanes[..chunk.len()].copy_from_slice(chunk);
        match chunk.len() {
            1 => Statement::SinCos(chunk[0].0, chunk[0].1, chunk[0].2),
            n => Statement::SinCos4(lanes, n),
        }
    });
    let mut seen = 0;
    let mut out = Vec::with_capacity(statements.len());
    for st in statements {
        if of_input(&st).is_none() {
            out.push(st);
            continue;
        }
        if seen % 4 == 0 {
            out.extend(batches.next());
        }
        seen += 1;
    }
    out
}

/// A function's documentation: what it is, where its value comes from, its cost.
fn doc(k: &Kernel, output: &Output, counts: &OpCounts) -> Vec<String> {
    let mut doc = Vec::new();
    match (output.group, output.standard, &output.doc) {
        (Some(g), _, _) => doc.push(g.doc.to_string()),
        (None, Some(s), _) => doc.push(s.doc.to_string()),
        (None, None, Some(d)) => doc.push(d.clone()),
        (None, None, None) => doc.push(format!("The `{}` output of the spec.", output.name)),
    }
    doc.push(String::new());
    let eq = output.eq.as_ref().map(|e| format!(" (eq {e})")).unwrap_or_default();
    match (output.origin, output.standard) {
        (Origin::Derived, _) => {
            doc.push("Derived form: from the spec's kinematics by symbolic Newton–Euler.".into());
            let drives: Vec<String> = k.drives.iter().map(|j| format!("q{j}")).collect();
            if !drives.is_empty() && output.group.is_none() && output.standard.is_some_and(|s| s.dynamic()) {
                doc.push(format!(
                    "The drives of {} are in it (docs/spec.md, \"Actuators\"): their gears, rotors and friction{}.",
                    drives.join(", "),
                    if output.standard.is_some_and(|s| s.id == crate::interface::Id::Regressor) {
                        "; after the links' ten columns each, three per drive: its armature N² I_rotor, viscous b and Coulomb f_c"
                    } else {
                        ""
                    }
                ));
            }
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
    doc
}
