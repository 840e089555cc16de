//! The expression IR: a hash-consed DAG of scalar operations.
//!
//! Nodes live in a `Vec` with children before parents, so index order is a valid evaluation
//! order; an identical node is stored once (the memo table), which is the common-subexpression
//! elimination. Constants are keyed by `f64::to_bits`. The simplifying constructors
//! (`add`, `mul`, `sin`, …) are in [`crate::ir::build`].

use std::collections::HashMap;

pub(crate) mod build;
mod diff;

/// Index of a node in a [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    /// The index into [`Graph::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One scalar operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, as `f64::to_bits`.
    Const(u64),
    /// An input, by index into [`Graph::inputs`].
    Input(u32),
    /// `a + b`
    Add(NodeId, NodeId),
    /// `a - b`
    Sub(NodeId, NodeId),
    /// `a * b`
    Mul(NodeId, NodeId),
    /// `a / b`
    Div(NodeId, NodeId),
    /// `-a`
    Neg(NodeId),
    /// `sin a`
    Sin(NodeId),
    /// `cos a`
    Cos(NodeId),
    /// `tan a`
    Tan(NodeId),
    /// `asin a`
    Asin(NodeId),
    /// `acos a`
    Acos(NodeId),
    /// `atan2(y, x)`
    Atan2(NodeId, NodeId),
    /// `sqrt a`
    Sqrt(NodeId),
    /// `|a|`
    Abs(NodeId),
}

impl Node {
    /// The children, in order.
    pub fn children(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input(_) => (None, None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Atan2(a, b) => {
                (Some(a), Some(b))
            }
            Node::Neg(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Tan(a)
            | Node::Asin(a)
            | Node::Acos(a)
            | Node::Sqrt(a)
            | Node::Abs(a) => (Some(a), None),
        };
        a.into_iter().chain(b)
    }
}

/// A group of kernel inputs; each becomes one array argument of a generated function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// Joint angles q.
    Q,
    /// Joint rates q̇.
    Qd,
    /// Joint accelerations q̈.
    Qdd,
    /// Joint torques τ (input of forward dynamics).
    Tau,
    /// Body Euler angles (φ, θ, ψ) of eq 11.
    Euler,
    /// Euler-angle rates.
    EulerD,
    /// Euler-angle accelerations.
    EulerDd,
    /// Body angular velocity ω0, body components.
    Omega0,
    /// Body angular acceleration α0, body components.
    Alpha0,
    /// Inertial acceleration of the body's centre of mass R̈0, body components.
    R0dd,
    /// Ground force on the foot tip, body components.
    Fg,
    /// Ground force on the foot tip, foot-frame components (the paper's F_G).
    FgFoot,
    /// An input the spec declares, by index into `Spec::inputs`.
    Custom(u16),
}

impl Group {
    /// All groups, in argument order.
    pub const ALL: [Group; 12] = [
        Group::Q,
        Group::Qd,
        Group::Qdd,
        Group::Tau,
        Group::Euler,
        Group::EulerD,
        Group::EulerDd,
        Group::Omega0,
        Group::Alpha0,
        Group::R0dd,
        Group::Fg,
        Group::FgFoot,
    ];

    /// The argument and formula name of a built-in group (a spec-declared input is named by
    /// its declaration: [`crate::lower::input_group`]).
    pub fn name(self) -> &'static str {
        match self {
            Group::Q => "q",
            Group::Qd => "qd",
            Group::Qdd => "qdd",
            Group::Tau => "tau",
            Group::Euler => "euler",
            Group::EulerD => "euler_d",
            Group::EulerDd => "euler_dd",
            Group::Omega0 => "omega0",
            Group::Alpha0 => "alpha0",
            Group::R0dd => "r0dd",
            Group::Fg => "fg",
            Group::FgFoot => "fg_foot",
            Group::Custom(_) => "",
        }
    }

    /// Whether the group has one entry per joint (otherwise it is a 3-vector).
    pub fn per_joint(self) -> bool {
        matches!(self, Group::Q | Group::Qd | Group::Qdd | Group::Tau)
    }

    /// What the argument is, for generated docs.
    pub fn doc(self) -> &'static str {
        match self {
            Group::Q => "joint angles q, rad",
            Group::Qd => "joint rates q̇, rad/s",
            Group::Qdd => "joint accelerations q̈, rad/s²",
            Group::Tau => "joint torques τ, N·m",
            Group::Euler => "body Euler angles [φ, θ, ψ] of eq 11, rad",
            Group::EulerD => "Euler-angle rates [φ̇, θ̇, ψ̇], rad/s",
            Group::EulerDd => "Euler-angle accelerations [φ̈, θ̈, ψ̈], rad/s²",
            Group::Omega0 => "body angular velocity ω0, body components, rad/s",
            Group::Alpha0 => "body angular acceleration α0, body components, rad/s²",
            Group::R0dd => "inertial acceleration of the body's centre of mass R̈0, body components, m/s²",
            Group::Fg => "ground force on the foot tip, body components, N",
            Group::FgFoot => "ground force on the foot tip F_G, foot-frame components (e41, e42, e43), N",
            Group::Custom(_) => "",
        }
    }
}

/// What an [`Node::Input`] stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InputKey {
    /// Entry `index` of a state group.
    State(Group, u8),
    /// A link parameter (runtime-parameter kernels), by index into the spec's parameters.
    Param(u32),
}

/// A hash-consed expression DAG.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, NodeId>,
    inputs: Vec<InputKey>,
    input_ids: HashMap<InputKey, u32>,
}

/// Operation counts of the code that computes a set of outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// sin/cos/tan/asin/acos/atan2 calls (a sin and a cos of the same angle count once, as one
    /// `sin_cos` call).
    pub trig: usize,
}

impl OpCounts {
    /// All arithmetic operations and calls.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.sqrt + self.trig
    }
}

impl std::fmt::Display for OpCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ops ({} add, {} mul, {} div, {} neg, {} sqrt, {} trig)",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.neg,
            self.sqrt,
            self.trig
        )
    }
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// All nodes, children before parents.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node behind an id.
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// The input table.
    pub fn inputs(&self) -> &[InputKey] {
        &self.inputs
    }

    /// Stores a node, or returns the id of the identical node stored before.
    pub(crate) fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("more than 2^32 IR nodes"));
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    /// A constant node.
    pub fn constant(&mut self, v: f64) -> NodeId {
        // -0.0 and 0.0 behave alike in every formula here; one node keeps the CSE exact.
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// An input node.
    pub fn input(&mut self, key: InputKey) -> NodeId {
        let next = self.inputs.len() as u32;
        let index = *self.input_ids.entry(key).or_insert(next);
        if index == next {
            self.inputs.push(key);
        }
        self.intern(Node::Input(index))
    }

    /// The constant value of a node, if it is a constant.
    pub fn as_const(&self, id: NodeId) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Marks every node reachable from `roots`.
    pub fn reachable(&self, roots: &[NodeId]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for r in roots {
            live[r.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if live[i] {
                for c in self.nodes[i].children() {
                    live[c.index()] = true;
                }
            }
        }
        live
    }

    /// The inputs that `roots` depend on, in the input table's order.
    pub fn used_inputs(&self, roots: &[NodeId]) -> Vec<InputKey> {
        let live = self.reachable(roots);
        let mut keys: Vec<InputKey> = self
            .nodes
            .iter()
            .zip(&live)
            .filter_map(|(n, &l)| match (n, l) {
                (Node::Input(i), true) => Some(self.inputs[*i as usize]),
                _ => None,
            })
            .collect();
        keys.sort();
        keys
    }

    /// Operation counts of the code computing `roots`.
    pub fn op_counts(&self, roots: &[NodeId]) -> OpCounts {
        let live = self.reachable(roots);
        let mut c = OpCounts::default();
        let mut sin_args = std::collections::HashSet::new();
        let mut cos_args = std::collections::HashSet::new();
        for (n, _) in self.nodes.iter().zip(&live).filter(|(_, l)| **l) {
            match *n {
                Node::Const(_) | Node::Input(_) => {}
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) | Node::Abs(_) => c.neg += 1,
                Node::Sqrt(_) => c.sqrt += 1,
                Node::Sin(a) => {
                    sin_args.insert(a);
                }
                Node::Cos(a) => {
                    cos_args.insert(a);
                }
                Node::Tan(_) | Node::Asin(_) | Node::Acos(_) | Node::Atan2(..) => c.trig += 1,
            }
        }
        c.trig += sin_args.union(&cos_args).count();
        c
    }

    /// The longest chain of dependent operations from an input to any of `roots`.
    pub fn depth(&self, roots: &[NodeId]) -> usize {
        let mut d = vec![0usize; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            let leaf = matches!(n, Node::Const(_) | Node::Input(_));
            d[i] = if leaf { 0 } else { 1 + n.children().map(|c| d[c.index()]).max().unwrap_or(0) };
        }
        roots.iter().map(|r| d[r.index()]).max().unwrap_or(0)
    }

    /// Evaluates every node up to the largest root, with `input` giving the inputs' values.
    ///
    /// The interpreter uses `libm`, as the generated kernels do, so both round alike.
    pub fn eval(&self, roots: &[NodeId], input: &dyn Fn(InputKey) -> f64) -> Vec<f64> {
        let end = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut v = vec![0.0f64; end];
        for i in 0..end {
            let at = |id: NodeId| v[id.index()];
            v[i] = match self.nodes[i] {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input(k) => input(self.inputs[k as usize]),
                Node::Add(a, b) => at(a) + at(b),
                Node::Sub(a, b) => at(a) - at(b),
                Node::Mul(a, b) => at(a) * at(b),
                Node::Div(a, b) => at(a) / at(b),
                Node::Neg(a) => -at(a),
                Node::Sin(a) => libm::sin(at(a)),
                Node::Cos(a) => libm::cos(at(a)),
                Node::Tan(a) => libm::tan(at(a)),
                Node::Asin(a) => libm::asin(at(a)),
                Node::Acos(a) => libm::acos(at(a)),
                Node::Atan2(a, b) => libm::atan2(at(a), at(b)),
                Node::Sqrt(a) => libm::sqrt(at(a)),
                Node::Abs(a) => libm::fabs(at(a)),
            };
        }
        roots.iter().map(|r| v[r.index()]).collect()
    }
}
