//! The expression IR: a hash-consed DAG of scalar operations.
//!
//! Not part of the stable API (see the crate docs): the project's own tests and benchmarks
//! read it, and it changes without notice.
//!
//! Nodes live in a `Vec` with children before parents, so index order is a valid evaluation
//! order; an identical node is stored once (the memo table), which is the common-subexpression
//! elimination. Constants are keyed by `f64::to_bits`. The simplifying constructors
//! (`add`, `mul`, `sin`, …) are in [`build`], the re-association of sums by readiness in
//! `balance`, time derivatives in `diff`, the interpreter in `eval` and operation counts and
//! the critical path in `metrics`.
//!
//! Each addition or subtraction with a product among its operands is marked, as it is stored,
//! to be computed as one multiply-add ([`MulAdd`]): fused, one instruction and one rounding,
//! where the target has FMA, and exactly `a * b + c` elsewhere. The mark depends only on the
//! node and its operands, so the emitters and the interpreter, which all follow it, compute
//! the same bits.

use std::collections::HashMap;
use std::fmt::Debug;
use std::hash::Hash;

/// A fixed-seed fast hash (the keys are the generator's own nodes, not adversarial input).
type Map<K, V> = HashMap<K, V, foldhash::fast::FixedState>;

pub use balance::balance;
pub use diff::Rate;
pub use eval::Tape;
pub use metrics::{OpCounts, SinCos, latency};

mod balance;
pub mod build;
mod diff;
mod eval;
mod metrics;

/// What an input node stands for: the graph stores it in its input table and hands it back to
/// whoever evaluates, differentiates or emits the graph, but knows nothing of its meaning.
pub trait Key: Copy + Eq + Hash + Ord + Debug {}

impl<K: Copy + Eq + Hash + Ord + Debug> Key for K {}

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
    /// `tanh a`
    Tanh(NodeId),
    /// The sign of `a`: −1, 0 or 1 (0 at ±0 and for NaN), without a branch.
    Sign(NodeId),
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
            | Node::Abs(a)
            | Node::Tanh(a)
            | Node::Sign(a) => (Some(a), None),
        };
        a.into_iter().chain(b)
    }

    /// The same operation on other children (`f` of each); a leaf is itself.
    pub fn map(self, mut f: impl FnMut(NodeId) -> NodeId) -> Node {
        match self {
            Node::Const(_) | Node::Input(_) => self,
            Node::Add(a, b) => Node::Add(f(a), f(b)),
            Node::Sub(a, b) => Node::Sub(f(a), f(b)),
            Node::Mul(a, b) => Node::Mul(f(a), f(b)),
            Node::Div(a, b) => Node::Div(f(a), f(b)),
            Node::Atan2(a, b) => Node::Atan2(f(a), f(b)),
            Node::Neg(a) => Node::Neg(f(a)),
            Node::Sin(a) => Node::Sin(f(a)),
            Node::Cos(a) => Node::Cos(f(a)),
            Node::Tan(a) => Node::Tan(f(a)),
            Node::Asin(a) => Node::Asin(f(a)),
            Node::Acos(a) => Node::Acos(f(a)),
            Node::Sqrt(a) => Node::Sqrt(f(a)),
            Node::Abs(a) => Node::Abs(f(a)),
            Node::Tanh(a) => Node::Tanh(f(a)),
            Node::Sign(a) => Node::Sign(f(a)),
        }
    }
}

/// An addition or subtraction computed as one multiply-add `(±a) b + (±c)` with a product
/// among its operands (`Scalar::mul_add`): one rounding where the target has FMA.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MulAdd {
    /// The product's first factor.
    pub a: NodeId,
    /// The product's second factor.
    pub b: NodeId,
    /// The addend.
    pub c: NodeId,
    /// The product is subtracted, c − a b: computed as (−a) b + c (exactly the same value).
    pub negate_product: bool,
    /// The addend is subtracted, a b − c: computed as a b + (−c).
    pub negate_addend: bool,
}

/// A value per node of a graph, for the nodes that have one: a side table indexed by node id
/// (cranelift's `SecondaryMap`), so that passes do not index raw vectors by `.index()`.
#[derive(Debug, Clone)]
pub struct NodeMap<T> {
    values: Vec<Option<T>>,
}

impl<T: Clone> NodeMap<T> {
    /// A table for the first `len` nodes, all empty.
    pub fn new(len: usize) -> Self {
        NodeMap { values: vec![None; len] }
    }
}

impl<T> NodeMap<T> {
    /// The value of `id`, if it has one.
    pub fn get(&self, id: NodeId) -> Option<&T> {
        self.values.get(id.index()).and_then(Option::as_ref)
    }

    /// Sets the value of `id` (the table grows as needed).
    pub fn insert(&mut self, id: NodeId, value: T) {
        if id.index() >= self.values.len() {
            self.values.resize_with(id.index() + 1, || None);
        }
        self.values[id.index()] = Some(value);
    }
}

impl<T: Copy> NodeMap<T> {
    /// The value of `id`; a pass that maps children before parents always has it.
    pub fn at(&self, id: NodeId) -> T {
        match self.get(id) {
            Some(v) => *v,
            None => unreachable!("node {} is mapped before it is used", id.0),
        }
    }
}

/// A hash-consed expression DAG over inputs of key type `K`.
#[derive(Debug, Clone)]
pub struct Graph<K> {
    nodes: Vec<Node>,
    /// Per node, its multiply-add form if it has one.
    fused: Vec<Option<MulAdd>>,
    /// Per node, when its value is ready in the latency model of `metrics` (cycles).
    ready: Vec<u32>,
    memo: Map<Node, NodeId>,
    inputs: Vec<K>,
    input_ids: Map<K, u32>,
}

impl<K> Default for Graph<K> {
    fn default() -> Self {
        Graph {
            nodes: Vec::new(),
            fused: Vec::new(),
            ready: Vec::new(),
            memo: Map::default(),
            inputs: Vec::new(),
            input_ids: Map::default(),
        }
    }
}

/// What [`Graph::verify`] found wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Invalid {
    /// A node reads a node that does not come before it.
    Operand {
        /// The node.
        node: u32,
        /// The operand.
        operand: u32,
    },
    /// An input node names no entry of the input table.
    Input {
        /// The node.
        node: u32,
    },
    /// The hash-consing table and the nodes disagree.
    Memo {
        /// The node.
        node: u32,
    },
    /// A root is not a node of the graph.
    Root {
        /// The root.
        root: u32,
    },
}

impl<K: Key> Graph<K> {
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

    /// The input table: what each input node stands for.
    pub fn inputs(&self) -> &[K] {
        &self.inputs
    }

    /// Stores a node, or returns the id of the identical node stored before.
    pub(crate) fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("more than 2^32 IR nodes"));
        let (fused, ready) = self.schedule(node);
        self.nodes.push(node);
        self.fused.push(fused);
        self.ready.push(ready);
        self.memo.insert(node, id);
        id
    }

    /// A new node's multiply-add form and when it is ready. An addition or subtraction with a
    /// product among its operands is always fused (it never costs an instruction more: a
    /// product that other nodes read is computed for them anyway); of two products, the one
    /// that gives the earlier result (on a tie, the first operand).
    fn schedule(&self, node: Node) -> (Option<MulAdd>, u32) {
        let ready = |id: NodeId| self.ready[id.index()];
        let product = |id: NodeId| match self.node(id) {
            Node::Mul(a, b) => Some((a, b)),
            _ => None,
        };
        let candidates = match node {
            Node::Add(x, y) => [(x, y, false, false), (y, x, false, false)],
            Node::Sub(x, y) => [(x, y, false, true), (y, x, true, false)],
            _ => {
                let after = node.children().map(ready).max().unwrap_or(0);
                return (None, after + latency(node, false));
            }
        };
        let fused = candidates
            .into_iter()
            .filter_map(|(p, c, negate_product, negate_addend)| {
                let (a, b) = product(p)?;
                let at = ready(a).max(ready(b)).max(ready(c)) + latency(node, true);
                Some((at, MulAdd { a, b, c, negate_product, negate_addend }))
            })
            .min_by_key(|(at, _)| *at);
        match fused {
            Some((at, m)) => (Some(m), at),
            None => (None, node.children().map(ready).max().unwrap_or(0) + latency(node, false)),
        }
    }

    /// When `id`'s value is ready in the latency model (cycles from the inputs).
    pub(crate) fn ready(&self, id: NodeId) -> u32 {
        self.ready[id.index()]
    }

    /// The multiply-add form of a node, if it has one.
    pub fn fused(&self, id: NodeId) -> Option<MulAdd> {
        self.fused[id.index()]
    }

    /// The nodes the code computing `roots` evaluates: those reachable from them, a product
    /// only if something other than the multiply-adds it is fused into reads it.
    pub fn computed(&self, roots: &[NodeId]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for r in roots {
            live[r.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if !live[i] {
                continue;
            }
            match self.fused[i] {
                Some(m) => [m.a, m.b, m.c].into_iter().for_each(|c| live[c.index()] = true),
                None => self.nodes[i].children().for_each(|c| live[c.index()] = true),
            }
        }
        live
    }

    /// A constant node.
    pub fn constant(&mut self, v: f64) -> NodeId {
        // -0.0 and 0.0 behave alike in every formula here; one node keeps the CSE exact.
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// An input node.
    pub fn input(&mut self, key: K) -> NodeId {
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

    /// The inputs that `roots` depend on, in the keys' order.
    pub fn used_inputs(&self, roots: &[NodeId]) -> Vec<K> {
        let live = self.reachable(roots);
        let mut keys: Vec<K> = self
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

    /// The graph is well formed: every operand defined before its use, every input in the
    /// table, the hash-consing table in step with the nodes, every root a node. The passes
    /// check it in debug builds (so in every test) after they run.
    pub fn verify(&self, roots: &[NodeId]) -> Result<(), Invalid> {
        for (i, n) in self.nodes.iter().enumerate() {
            let node = i as u32;
            if let Some(c) = n.children().find(|c| c.0 >= node) {
                return Err(Invalid::Operand { node, operand: c.0 });
            }
            if let Node::Input(k) = n {
                if *k as usize >= self.inputs.len() {
                    return Err(Invalid::Input { node });
                }
            }
            if self.memo.get(n) != Some(&NodeId(node)) {
                return Err(Invalid::Memo { node });
            }
        }
        match roots.iter().find(|r| r.index() >= self.nodes.len()) {
            Some(r) => Err(Invalid::Root { root: r.0 }),
            None => Ok(()),
        }
    }
}
