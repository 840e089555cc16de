//! Simplifying constructors of the IR, and the angle-sum expansion pass.
//!
//! Every node is built through these constructors, so the rules apply everywhere: constant
//! folding (with `libm`, so that folding is the same on every machine), the 0 and 1
//! identities, double negation, negation pulled outwards (so `-a*b` and `a*-b` share a node),
//! canonical operand order for `+` and `*`, and sin² + cos² = 1.
//! [`expand_angle_sums`] then rewrites sin/cos of sums of angles with the sum formulas, so a
//! kernel calls sin and cos once per joint angle and builds S23, C234 from them.

use super::{Graph, Key, Node, NodeId, NodeMap};

impl<K: Key> Graph<K> {
    fn is_const(&self, id: NodeId, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    fn neg_inner(&self, id: NodeId) -> Option<NodeId> {
        match self.node(id) {
            Node::Neg(a) => Some(a),
            _ => None,
        }
    }

    /// `a + b`
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x + y);
        }
        if self.is_const(a, 0.0) {
            return b;
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        if let Some(nb) = self.neg_inner(b) {
            return self.sub(a, nb);
        }
        if let Some(na) = self.neg_inner(a) {
            return self.sub(b, na);
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        // a + (b - a) = b
        if let Node::Sub(x, y) = self.node(b) {
            if y == a {
                return x;
            }
        }
        if let Node::Sub(x, y) = self.node(a) {
            if y == b {
                return x;
            }
        }
        if let Some(k) = self.pythagorean(a, b) {
            return k;
        }
        // c1 + (c2 + x) = (c1 + c2) + x: baked parameters leave many constant terms.
        for (c, other) in [(a, b), (b, a)] {
            if let (Some(c1), Node::Add(p, r)) = (self.as_const(c), self.node(other)) {
                if let Some(c2) = self.as_const(p).or(self.as_const(r)) {
                    let x = if self.as_const(p).is_some() { r } else { p };
                    let k = self.constant(c1 + c2);
                    return self.add(k, x);
                }
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `k sin²x + k cos²x = k` (with k = 1 when there is no coefficient).
    fn pythagorean(&mut self, a: NodeId, b: NodeId) -> Option<NodeId> {
        let (ka, sa) = self.square_term(a)?;
        let (kb, sb) = self.square_term(b)?;
        if ka != kb {
            return None;
        }
        let pair = match (self.node(sa), self.node(sb)) {
            (Node::Sin(x), Node::Cos(y)) | (Node::Cos(x), Node::Sin(y)) => x == y,
            _ => false,
        };
        pair.then(|| ka.unwrap_or_else(|| self.constant(1.0)))
    }

    /// `t*t` → (None, t); `k*(t*t)` → (Some(k), t).
    fn square_term(&self, id: NodeId) -> Option<(Option<NodeId>, NodeId)> {
        let Node::Mul(x, y) = self.node(id) else {
            return None;
        };
        if x == y {
            return Some((None, x));
        }
        for (k, s) in [(x, y), (y, x)] {
            if let Node::Mul(p, r) = self.node(s) {
                if p == r {
                    return Some((Some(k), p));
                }
            }
        }
        None
    }

    /// `a - b`
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x - y);
        }
        if a == b {
            return self.constant(0.0);
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        if self.is_const(a, 0.0) {
            return self.neg(b);
        }
        if let Some(nb) = self.neg_inner(b) {
            return self.add(a, nb);
        }
        if let Some(na) = self.neg_inner(a) {
            let s = self.add(na, b);
            return self.neg(s);
        }
        // (x + y) - y = x
        if let Node::Add(x, y) = self.node(a) {
            if y == b {
                return x;
            }
            if x == b {
                return y;
            }
        }
        self.intern(Node::Sub(a, b))
    }

    /// `a * b`
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), None) => return self.scale(x, b),
            (None, Some(y)) => return self.scale(y, a),
            (None, None) => {}
        }
        match (self.neg_inner(a), self.neg_inner(b)) {
            (Some(x), Some(y)) => return self.mul(x, y),
            (Some(x), None) => {
                let m = self.mul(x, b);
                return self.neg(m);
            }
            (None, Some(y)) => {
                let m = self.mul(a, y);
                return self.neg(m);
            }
            (None, None) => {}
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `k * x` for a constant k, with constant factors gathered.
    fn scale(&mut self, k: f64, x: NodeId) -> NodeId {
        if k == 0.0 {
            return self.constant(0.0);
        }
        if k == 1.0 {
            return x;
        }
        if k < 0.0 {
            let m = self.scale(-k, x);
            return self.neg(m);
        }
        if let Some(inner) = self.neg_inner(x) {
            let m = self.scale(k, inner);
            return self.neg(m);
        }
        if let Node::Mul(p, r) = self.node(x) {
            if let Some(c) = self.as_const(p) {
                return self.scale(k * c, r);
            }
        }
        let kc = self.constant(k);
        let (a, b) = if kc <= x { (kc, x) } else { (x, kc) };
        self.intern(Node::Mul(a, b))
    }

    /// `a / b`
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x / y);
        }
        if self.is_const(a, 0.0) {
            return a;
        }
        if let Some(y) = self.as_const(b) {
            // A multiplication is an order of magnitude cheaper than a division on an M4F.
            return self.scale(1.0 / y, a);
        }
        if a == b {
            return self.constant(1.0);
        }
        match (self.neg_inner(a), self.neg_inner(b)) {
            (Some(x), Some(y)) => return self.div(x, y),
            (Some(x), None) => {
                let d = self.div(x, b);
                return self.neg(d);
            }
            (None, Some(y)) => {
                let d = self.div(a, y);
                return self.neg(d);
            }
            (None, None) => {}
        }
        self.intern(Node::Div(a, b))
    }

    /// `-a`
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.as_const(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `sin a`
    pub fn sin(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.as_const(a) {
            return self.constant(libm::sin(x));
        }
        if let Some(x) = self.neg_inner(a) {
            let s = self.sin(x);
            return self.neg(s);
        }
        self.intern(Node::Sin(a))
    }

    /// `cos a`
    pub fn cos(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.as_const(a) {
            return self.constant(libm::cos(x));
        }
        if let Some(x) = self.neg_inner(a) {
            return self.cos(x);
        }
        self.intern(Node::Cos(a))
    }

    /// Applies a one-argument function with constant folding.
    fn unary(&mut self, a: NodeId, f: fn(f64) -> f64, node: fn(NodeId) -> Node) -> NodeId {
        match self.as_const(a) {
            Some(x) => self.constant(f(x)),
            None => self.intern(node(a)),
        }
    }

    /// `tan a`
    pub fn tan(&mut self, a: NodeId) -> NodeId {
        self.unary(a, libm::tan, Node::Tan)
    }

    /// `asin a`
    pub fn asin(&mut self, a: NodeId) -> NodeId {
        self.unary(a, libm::asin, Node::Asin)
    }

    /// `acos a`
    pub fn acos(&mut self, a: NodeId) -> NodeId {
        self.unary(a, libm::acos, Node::Acos)
    }

    /// `sqrt a`
    pub fn sqrt(&mut self, a: NodeId) -> NodeId {
        self.unary(a, libm::sqrt, Node::Sqrt)
    }

    /// `|a|`
    pub fn abs(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.neg_inner(a) {
            return self.abs(x);
        }
        self.unary(a, libm::fabs, Node::Abs)
    }

    /// `tanh a`
    pub fn tanh(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.neg_inner(a) {
            let t = self.tanh(x);
            return self.neg(t);
        }
        self.unary(a, libm::tanh, Node::Tanh)
    }

    /// The sign of `a`: −1, 0 or 1, and 0 for NaN (as the kernels' `sign`).
    pub fn sign(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.neg_inner(a) {
            let s = self.sign(x);
            return self.neg(s);
        }
        self.unary(a, sign, Node::Sign)
    }

    /// `atan2(y, x)`
    pub fn atan2(&mut self, y: NodeId, x: NodeId) -> NodeId {
        match (self.as_const(y), self.as_const(x)) {
            (Some(a), Some(b)) => self.constant(libm::atan2(a, b)),
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    /// `a^n` for an integer n, as a chain of multiplications (square and multiply).
    pub fn powi(&mut self, a: NodeId, n: i32) -> NodeId {
        if n < 0 {
            let one = self.constant(1.0);
            let p = self.powi(a, -n);
            return self.div(one, p);
        }
        let mut result = self.constant(1.0);
        let mut base = a;
        let mut e = n as u32;
        while e > 0 {
            if e & 1 == 1 {
                result = self.mul(result, base);
            }
            e >>= 1;
            if e > 0 {
                base = self.mul(base, base);
            }
        }
        result
    }
}

impl<K: Key> Graph<K> {
    /// `node`, whose children are nodes of this graph, built through the simplifying
    /// constructors: the one rebuild every pass that maps a graph node by node uses. An input
    /// node is stored as it is (its index must be into this graph's input table).
    pub fn apply(&mut self, node: Node) -> NodeId {
        match node {
            Node::Const(bits) => self.constant(f64::from_bits(bits)),
            Node::Input(_) => self.intern(node),
            Node::Add(a, b) => self.add(a, b),
            Node::Sub(a, b) => self.sub(a, b),
            Node::Mul(a, b) => self.mul(a, b),
            Node::Div(a, b) => self.div(a, b),
            Node::Neg(a) => self.neg(a),
            Node::Sin(a) => self.sin(a),
            Node::Cos(a) => self.cos(a),
            Node::Tan(a) => self.tan(a),
            Node::Asin(a) => self.asin(a),
            Node::Acos(a) => self.acos(a),
            Node::Atan2(a, b) => self.atan2(a, b),
            Node::Sqrt(a) => self.sqrt(a),
            Node::Abs(a) => self.abs(a),
            Node::Tanh(a) => self.tanh(a),
            Node::Sign(a) => self.sign(a),
        }
    }
}

/// −1, 0 or 1: the kernels' `sign` (0 at ±0 and for NaN, where every comparison is false).
pub fn sign(x: f64) -> f64 {
    f64::from(i8::from(x > 0.0) - i8::from(x < 0.0))
}

/// Rebuilds the part of `g` reachable from `roots` with sin/cos of sums and differences of
/// angles expanded by the sum formulas. Dead nodes are dropped; the order stays deterministic.
pub fn expand_angle_sums<K: Key>(g: &Graph<K>, roots: &[NodeId]) -> (Graph<K>, Vec<NodeId>) {
    let mut out = Graph::new();
    let live = g.reachable(roots);
    let mut map: NodeMap<NodeId> = NodeMap::new(g.nodes().len());
    let mut trig = SumTrig::default();
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let new = match *node {
            Node::Input(k) => out.input(g.inputs()[k as usize]),
            Node::Sin(a) => trig.of(&mut out, Trig::Sin, map.at(a)),
            Node::Cos(a) => trig.of(&mut out, Trig::Cos, map.at(a)),
            other => out.apply(other.map(|c| map.at(c))),
        };
        map.insert(NodeId(i as u32), new);
    }
    let roots: Vec<NodeId> = roots.iter().map(|&r| map.at(r)).collect();
    debug_assert_eq!(out.verify(&roots), Ok(()));
    (out, roots)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Trig {
    Sin,
    Cos,
}

/// The sines and cosines of sums already expanded, so that each is built once: an angle that is
/// a chain of k sums costs O(k), not O(2^k), and is expanded with an explicit stack, not by
/// recursion, whatever k.
#[derive(Default)]
struct SumTrig {
    done: std::collections::HashMap<(Trig, NodeId), NodeId>,
}

impl SumTrig {
    /// sin or cos of `angle` in `g`, with sums and differences expanded: sin(x ± y) = sin x cos y
    /// ± cos x sin y, cos(x ± y) = cos x cos y ∓ sin x sin y, the four factors built in that
    /// order (sin x, cos x, sin y, cos y) as a recursive expansion would build them.
    fn of<K: Key>(&mut self, g: &mut Graph<K>, f: Trig, angle: NodeId) -> NodeId {
        let mut stack: Vec<(Trig, NodeId, usize)> = vec![(f, angle, 0)];
        while let Some(&(f, a, k)) = stack.last() {
            if self.done.contains_key(&(f, a)) {
                stack.pop();
                continue;
            }
            let (x, y, sum) = match g.node(a) {
                Node::Add(x, y) => (x, y, true),
                Node::Sub(x, y) => (x, y, false),
                _ => {
                    let v = match f {
                        Trig::Sin => g.sin(a),
                        Trig::Cos => g.cos(a),
                    };
                    self.done.insert((f, a), v);
                    stack.pop();
                    continue;
                }
            };
            let factors = [(Trig::Sin, x), (Trig::Cos, x), (Trig::Sin, y), (Trig::Cos, y)];
            if let Some(&(ff, n)) = factors.get(k) {
                if let Some(top) = stack.last_mut() {
                    top.2 += 1;
                }
                if !self.done.contains_key(&(ff, n)) {
                    stack.push((ff, n, 0));
                }
                continue;
            }
            let [sx, cx, sy, cy] = factors.map(|key| self.done[&key]);
            let v = match (f, sum) {
                (Trig::Sin, _) => {
                    let (p, q) = (g.mul(sx, cy), g.mul(cx, sy));
                    if sum { g.add(p, q) } else { g.sub(p, q) }
                }
                (Trig::Cos, _) => {
                    let (p, q) = (g.mul(cx, cy), g.mul(sx, sy));
                    if sum { g.sub(p, q) } else { g.add(p, q) }
                }
            };
            self.done.insert((f, a), v);
            stack.pop();
        }
        self.done[&(f, angle)]
    }
}

#[cfg(test)]
mod tests {
    use crate::ir::{Graph, Node};

    /// Inputs by number: the IR takes any key.
    fn q(g: &mut Graph<u8>, i: u8) -> crate::ir::NodeId {
        g.input(i)
    }

    #[test]
    fn identical_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let (a, b) = (q(&mut g, 0), q(&mut g, 1));
        let s1 = g.add(a, b);
        let s2 = g.add(b, a);
        assert_eq!(s1, s2);
        let m1 = g.mul(s1, a);
        let m2 = g.mul(a, s2);
        assert_eq!(m1, m2);
    }

    #[test]
    fn identities_and_folding() {
        let mut g = Graph::new();
        let a = q(&mut g, 0);
        let (zero, one, two) = (g.constant(0.0), g.constant(1.0), g.constant(2.0));
        assert_eq!(g.add(a, zero), a);
        assert_eq!(g.mul(one, a), a);
        assert_eq!(g.mul(a, zero), zero);
        let na = g.neg(a);
        assert_eq!(g.neg(na), a);
        let three = g.add(one, two);
        assert_eq!(g.as_const(three), Some(3.0));
        let s = g.sin(zero);
        assert_eq!(g.as_const(s), Some(0.0));
        let r = g.sqrt(two);
        assert_eq!(g.as_const(r), Some(libm::sqrt(2.0)));
        assert_eq!(g.sub(a, a), zero);
        // -a * -a = a * a
        let m = g.mul(na, na);
        assert_eq!(g.node(m), Node::Mul(a, a));
    }

    #[test]
    fn pythagorean_identity() {
        let mut g = Graph::new();
        let x = q(&mut g, 2);
        let (s, c) = (g.sin(x), g.cos(x));
        let (s2, c2) = (g.mul(s, s), g.mul(c, c));
        let sum = g.add(s2, c2);
        assert_eq!(g.as_const(sum), Some(1.0));
        let k = q(&mut g, 3);
        let (ks, kc) = (g.mul(k, s2), g.mul(c2, k));
        assert_eq!(g.add(ks, kc), k);
    }

    #[test]
    fn angle_sums_use_one_sin_cos_per_joint() {
        let mut g = Graph::new();
        let (a, b, c) = (q(&mut g, 1), q(&mut g, 2), q(&mut g, 3));
        let ab = g.add(a, b);
        let abc = g.add(ab, c);
        let s = g.sin(abc);
        let k = g.cos(ab);
        let (h, roots) = super::expand_angle_sums(&g, &[s, k]);
        assert_eq!(h.op_counts(&roots).trig, 3);
        let vals = [0.0, 0.3, -1.2, 2.5];
        let input = |key: u8| vals[key as usize];
        let got = h.eval(&roots, &input);
        assert!((got[0] - (0.3f64 - 1.2 + 2.5).sin()).abs() < 1e-15);
        assert!((got[1] - (0.3f64 - 1.2).cos()).abs() < 1e-15);
    }

    #[test]
    fn powers_are_multiplications() {
        let mut g = Graph::new();
        let a = q(&mut g, 0);
        let p = g.powi(a, 5);
        let c = g.op_counts(&[p]);
        assert_eq!((c.mul, c.div), (3, 0));
    }
}
