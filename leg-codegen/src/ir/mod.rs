//! The expression IR: a hash-consed DAG of scalar operations.
//!
//! Nodes live in a `Vec` with children before parents, so index order is a valid evaluation
//! order; an identical node is stored once (the memo table), which is the common-subexpression
//! elimination. Constants are keyed by `f64::to_bits`. The simplifying constructors
//! (`add`, `mul`, `sin`, …) are in [`build`], time derivatives in `diff`, the interpreter in
//! `eval` and operation counts in `metrics`.

use std::collections::HashMap;

/// A fixed-seed fast hash (the keys are the generator's own nodes, not adversarial input).
type Map<K, V> = HashMap<K, V, foldhash::fast::FixedState>;

pub use crate::interface::Group;
pub use metrics::{OpCounts, SinCos};

pub mod build;
mod diff;
mod eval;
mod metrics;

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
    pub fn children(self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match self {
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

/// What an [`Node::Input`] stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InputKey {
    /// Entry `index` of an input group.
    State(Group, u8),
    /// A link parameter (runtime-parameter kernels), by index into the spec's parameters.
    Param(u32),
}

/// A hash-consed expression DAG.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: Map<Node, NodeId>,
    inputs: Vec<InputKey>,
    input_ids: Map<InputKey, u32>,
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
}
