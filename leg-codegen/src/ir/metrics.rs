//! How much code a set of outputs costs: operation counts, the critical path (in operations,
//! and in cycles of a latency model), and which sines and cosines pair up into one `sin_cos`
//! call (the emitter pairs them the same way).

use super::{Graph, Key, Node, NodeId};
use std::collections::BTreeMap;

/// Operation counts of the code that computes a set of outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions (not fused).
    pub add: usize,
    /// Multiplications (not fused away).
    pub mul: usize,
    /// Multiply-adds: an addition or subtraction with a product fused into it (one instruction
    /// where the target has FMA, a multiplication and an addition elsewhere).
    pub fma: usize,
    /// Divisions.
    pub div: usize,
    /// Negations, absolute values and signs.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// sin/cos/tan/asin/acos/atan2/tanh calls (a sin and a cos of the same angle count once, as one
    /// `sin_cos` call).
    pub trig: usize,
}

impl OpCounts {
    /// All arithmetic operations and calls.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.fma + self.div + self.neg + self.sqrt + self.trig
    }
}

impl std::fmt::Display for OpCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ops ({} add, {} mul, {} fma, {} div, {} neg, {} sqrt, {} trig)",
            self.total(),
            self.add,
            self.mul,
            self.fma,
            self.div,
            self.neg,
            self.sqrt,
            self.trig
        )
    }
}

/// The sine and cosine nodes of one angle among the live nodes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SinCos {
    /// `sin(angle)`, if live.
    pub sin: Option<NodeId>,
    /// `cos(angle)`, if live.
    pub cos: Option<NodeId>,
}

impl SinCos {
    /// Both live: one `sin_cos` call computes them.
    pub fn paired(&self) -> Option<(NodeId, NodeId)> {
        self.sin.zip(self.cos)
    }
}

impl<K: Key> Graph<K> {
    /// The sines and cosines among the `live` nodes, by angle.
    pub fn sin_cos(&self, live: &[bool]) -> BTreeMap<NodeId, SinCos> {
        let mut by_angle: BTreeMap<NodeId, SinCos> = BTreeMap::new();
        for (i, n) in self.nodes().iter().enumerate().filter(|(i, _)| live[*i]) {
            match *n {
                Node::Sin(a) => by_angle.entry(a).or_default().sin = Some(NodeId(i as u32)),
                Node::Cos(a) => by_angle.entry(a).or_default().cos = Some(NodeId(i as u32)),
                _ => {}
            }
        }
        by_angle
    }

    /// Operation counts of the code computing `roots` (the nodes it computes: a product
    /// fused into every node that reads it is not one).
    pub fn op_counts(&self, roots: &[NodeId]) -> OpCounts {
        let live = self.computed(roots);
        let mut c = OpCounts::default();
        for (i, (n, _)) in self.nodes().iter().zip(&live).enumerate().filter(|(_, (_, l))| **l) {
            match *n {
                _ if self.fused(NodeId(i as u32)).is_some() => c.fma += 1,
                Node::Const(_) | Node::Input(_) | Node::Sin(_) | Node::Cos(_) => {}
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) | Node::Abs(_) | Node::Sign(_) => c.neg += 1,
                Node::Sqrt(_) => c.sqrt += 1,
                Node::Tan(_) | Node::Asin(_) | Node::Acos(_) | Node::Atan2(..) | Node::Tanh(_) => c.trig += 1,
            }
        }
        c.trig += self.sin_cos(&live).len();
        c
    }

    /// The longest chain of dependent operations from an input to any of `roots`.
    pub fn depth(&self, roots: &[NodeId]) -> usize {
        let mut d = vec![0usize; self.nodes().len()];
        for (i, n) in self.nodes().iter().enumerate() {
            let leaf = matches!(n, Node::Const(_) | Node::Input(_));
            d[i] = if leaf { 0 } else { 1 + n.children().map(|c| d[c.index()]).max().unwrap_or(0) };
        }
        roots.iter().map(|r| d[r.index()]).max().unwrap_or(0)
    }

    /// The critical path of the code computing `roots` in cycles: the latest of their ready
    /// times in the model of [`latency`], every operation starting as soon as its operands
    /// are ready (unbounded issue width: a lower bound on the time of one call).
    pub fn critical_path(&self, roots: &[NodeId]) -> u32 {
        roots.iter().map(|r| self.ready[r.index()]).max().unwrap_or(0)
    }
}

/// The latency of an operation in cycles, in the model of the critical path: a current x86-64
/// core's (AMD Zen 3 and 4, Intel since Skylake, from Agner Fog's instruction tables; a
/// Cortex-M4F's are about a third as many cycles for add and multiply, 14 for divide and root).
/// `fused`: the node is computed as a multiply-add. sin and cos are `leg_math::sincos64`'s
/// chain of 16 dependent operations (the reduction, the polynomials by Estrin's scheme and the
/// quadrant's selection, inlined); the other transcendental functions are calls, of about twice
/// that.
pub fn latency(node: Node, fused: bool) -> u32 {
    match node {
        Node::Const(_) | Node::Input(_) => 0,
        Node::Add(..) | Node::Sub(..) if fused => 4,
        Node::Add(..) | Node::Sub(..) | Node::Mul(..) => 3,
        Node::Div(..) => 13,
        Node::Sqrt(_) => 20,
        Node::Neg(_) | Node::Abs(_) => 1,
        Node::Sign(_) => 6,
        Node::Sin(_) | Node::Cos(_) => 48,
        Node::Tan(_) | Node::Asin(_) | Node::Acos(_) | Node::Atan2(..) | Node::Tanh(_) => 90,
    }
}
