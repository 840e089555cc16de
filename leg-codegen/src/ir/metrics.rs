//! How much code a set of outputs costs: operation counts, the critical path, and which sines
//! and cosines pair up into one `sin_cos` call (the emitter pairs them the same way).

use super::{Graph, Key, Node, NodeId};
use std::collections::BTreeMap;

/// Operation counts of the code that computes a set of outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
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

    /// Operation counts of the code computing `roots`.
    pub fn op_counts(&self, roots: &[NodeId]) -> OpCounts {
        let live = self.reachable(roots);
        let mut c = OpCounts::default();
        for (n, _) in self.nodes().iter().zip(&live).filter(|(_, l)| **l) {
            match *n {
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
}
