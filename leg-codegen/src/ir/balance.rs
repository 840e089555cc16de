//! Re-association of sums by readiness: a height reduction of the graph.
//!
//! The derivation builds its sums in the order the recursions meet their terms, so the term
//! that arrives last (the outer link's force, rotated in) is often added first and every later
//! term waits for it. [`balance`] gathers each sum whose inner sums nothing else reads into one
//! list of signed terms and adds them earliest-ready first (Huffman's rule on the latency
//! model's ready times), so the late term is added last. The values change only by rounding;
//! the emitters and the interpreter read the rebuilt graph, so they still compute the same bits.

use super::{Graph, Key, Node, NodeId, NodeMap};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A term of a gathered sum: its sign (true: subtracted) and its node in the rebuilt graph.
type Term = (bool, NodeId);

/// Rebuilds the part of `g` reachable from `roots` with every sum re-associated by readiness.
/// A sum (an addition, a subtraction or a negation) is gathered into the sum that reads it when
/// that sum is its only reader. Dead nodes are dropped; the order stays deterministic.
pub fn balance<K: Key>(g: &Graph<K>, roots: &[NodeId]) -> (Graph<K>, Vec<NodeId>) {
    let live = g.reachable(roots);
    let n = g.nodes().len();
    let is_sum = |id: NodeId| matches!(g.node(id), Node::Add(..) | Node::Sub(..) | Node::Neg(_));
    // Per node: how many times it is read (a root counts as a read), and whether only sums read it.
    let mut reads = vec![0u32; n];
    let mut read_by_other = vec![false; n];
    for r in roots {
        reads[r.index()] += 1;
        read_by_other[r.index()] = true;
    }
    for (i, node) in g.nodes().iter().enumerate().filter(|&(i, _)| live[i]) {
        let sum = is_sum(NodeId(i as u32));
        for c in node.children() {
            reads[c.index()] += 1;
            read_by_other[c.index()] |= !sum;
        }
    }
    let gathered = |id: NodeId| is_sum(id) && reads[id.index()] == 1 && !read_by_other[id.index()];
    let mut out = Graph::new();
    let mut map: NodeMap<NodeId> = NodeMap::new(n);
    for (i, node) in g.nodes().iter().enumerate() {
        let id = NodeId(i as u32);
        if !live[i] || gathered(id) {
            continue;
        }
        let new = match *node {
            Node::Input(k) => out.input(g.inputs()[k as usize]),
            Node::Add(..) | Node::Sub(..) | Node::Neg(_) => {
                let mut terms = Vec::new();
                // Depth first, left to right, with an explicit stack: sums may nest deeply.
                let mut stack = vec![(false, id)];
                while let Some((minus, t)) = stack.pop() {
                    if t != id && !gathered(t) {
                        terms.push((minus, map.at(t)));
                        continue;
                    }
                    match g.node(t) {
                        Node::Add(a, b) => stack.extend([(minus, b), (minus, a)]),
                        Node::Sub(a, b) => stack.extend([(!minus, b), (minus, a)]),
                        Node::Neg(a) => stack.push((!minus, a)),
                        _ => unreachable!("only sums are gathered"),
                    }
                }
                add_by_readiness(&mut out, terms)
            }
            other => out.apply(other.map(|c| map.at(c))),
        };
        map.insert(id, new);
    }
    let roots: Vec<NodeId> = roots.iter().map(|&r| map.at(r)).collect();
    debug_assert_eq!(out.verify(&roots), Ok(()));
    (out, roots)
}

/// The signed sum of `terms`, the two earliest-ready partial results added first (ties: the
/// earlier term), through the simplifying constructors.
fn add_by_readiness<K: Key>(g: &mut Graph<K>, terms: Vec<Term>) -> NodeId {
    let mut heap: BinaryHeap<Reverse<(u32, usize, bool, NodeId)>> =
        terms.into_iter().enumerate().map(|(k, (minus, t))| Reverse((g.ready(t), k, minus, t))).collect();
    let mut next = heap.len();
    loop {
        let Some(Reverse((_, _, mx, x))) = heap.pop() else { unreachable!("a sum has a term") };
        let Some(Reverse((_, _, my, y))) = heap.pop() else {
            return if mx { g.neg(x) } else { x };
        };
        let (minus, v) = match (mx, my) {
            (false, false) => (false, g.add(x, y)),
            (false, true) => (false, g.sub(x, y)),
            (true, false) => (false, g.sub(y, x)),
            (true, true) => (true, g.add(x, y)),
        };
        heap.push(Reverse((g.ready(v), next, minus, v)));
        next += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::balance;
    use crate::ir::Graph;

    /// Small integers: every sum of them is exact, so any association gives the same bits.
    const VALUES: [f64; 6] = [0.5, 3.0, -7.0, 11.0, 2.0, -5.0];

    fn value(key: u8) -> f64 {
        VALUES[key as usize]
    }

    #[test]
    fn the_latest_term_is_added_last() {
        let mut g = Graph::new();
        let [x, a, b, c] = [0, 1, 2, 3].map(|k| g.input(k));
        let s = g.sin(x);
        let late = g.sin(s);
        // ((late + a) − b) + c: each addition waits for `late`.
        let s1 = g.add(late, a);
        let s2 = g.sub(s1, b);
        let sum = g.add(s2, c);
        let (h, roots) = balance(&g, &[sum]);
        assert_eq!(g.critical_path(&[sum]), g.ready(late) + 9);
        assert_eq!(h.critical_path(&roots), g.ready(late) + 3);
        assert_eq!(h.eval(&roots, &value), g.eval(&[sum], &value));
        assert_eq!(h.op_counts(&roots), g.op_counts(&[sum]));
    }

    #[test]
    fn signs_survive_regrouping() {
        let mut g = Graph::new();
        let [a, b, c, d, e] = [1, 2, 3, 4, 5].map(|k| g.input(k));
        // a − (b − (c + d)) − (−e), and −(a + b) − c
        let cd = g.add(c, d);
        let inner = g.sub(b, cd);
        let s1 = g.sub(a, inner);
        let ne = g.neg(e);
        let first = g.sub(s1, ne);
        let ab = g.add(a, b);
        let nab = g.neg(ab);
        let second = g.sub(nab, c);
        let (h, roots) = balance(&g, &[first, second]);
        assert_eq!(
            g.eval(&[first, second], &value),
            vec![3.0 - (-7.0 - (11.0 + 2.0)) - 5.0, -(3.0 - 7.0) - 11.0]
        );
        assert_eq!(h.eval(&roots, &value), g.eval(&[first, second], &value));
    }

    #[test]
    fn a_sum_read_twice_is_kept_whole() {
        let mut g = Graph::new();
        let [a, b, c, d] = [1, 2, 3, 4].map(|k| g.input(k));
        let shared = g.add(a, b);
        let s1 = g.add(shared, c);
        let p = g.mul(shared, d);
        let (h, roots) = balance(&g, &[s1, p]);
        // Gathering `shared` into s1 would compute a + b twice.
        assert_eq!(h.op_counts(&roots), g.op_counts(&[s1, p]));
        assert_eq!(h.eval(&roots, &value), g.eval(&[s1, p], &value));
    }
}
