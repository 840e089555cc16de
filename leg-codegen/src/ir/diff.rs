//! Symbolic derivatives by the chain rule, forward mode: time derivatives (the `ddt` formula
//! function), partial derivatives (the `jacobian` function and the derivative outputs), and the
//! substitution of inputs by expressions.
//!
//! For a time derivative the caller says what each input's rate is (another input, as q → q̇,
//! or nothing, for a constant); an input without a rate ends it with that input.

use super::{Graph, Key, Node, NodeId, NodeMap};

/// An input's time derivative, as a time derivative asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rate<K> {
    /// A constant (a link parameter): its derivative is 0.
    Zero,
    /// Another input (q → q̇).
    Input(K),
    /// Not known (a ground force, a declared input): no derivative.
    Unknown,
}

/// How a forward sweep seeds each input's derivative: a node, or the input that has none.
pub type Seed<'a, K> = dyn FnMut(&mut Graph<K>, K) -> Result<NodeId, K> + 'a;

impl<K: Key> Graph<K> {
    /// d/dt of `root`, each input's rate given by `rate`. On failure, the input whose rate is
    /// unknown.
    pub fn time_derivative(&mut self, root: NodeId, rate: &dyn Fn(K) -> Rate<K>) -> Result<NodeId, K> {
        let d = self.tangent(&[root], &mut |g, key| match rate(key) {
            Rate::Zero => Ok(g.constant(0.0)),
            Rate::Input(r) => Ok(g.input(r)),
            Rate::Unknown => Err(key),
        })?;
        Ok(d[0])
    }

    /// ∂(roots)/∂(input `wrt`), every other input held fixed.
    pub fn partial(&mut self, roots: &[NodeId], wrt: K) -> Vec<NodeId> {
        self.tangent(roots, &mut |g, key| Ok(g.constant(if key == wrt { 1.0 } else { 0.0 })))
            .expect("every input has a seed")
    }

    /// The directional derivative of `roots` (forward mode, one sweep for all of them), each
    /// input's own derivative given by `seed`; an error from `seed` ends the sweep.
    pub fn tangent(&mut self, roots: &[NodeId], seed: &mut Seed<K>) -> Result<Vec<NodeId>, K> {
        let Some(last) = roots.iter().map(|r| r.index()).max() else { return Ok(Vec::new()) };
        let live = self.reachable(roots);
        let mut d: NodeMap<NodeId> = NodeMap::new(last + 1);
        for (i, _) in live.iter().enumerate().take(last + 1).filter(|(_, l)| **l) {
            let id = NodeId(i as u32);
            let dd = |n: NodeId| d.at(n);
            let out = match self.node(id) {
                Node::Const(_) => self.constant(0.0),
                Node::Input(k) => seed(self, self.inputs()[k as usize])?,
                Node::Add(a, b) => self.add(dd(a), dd(b)),
                Node::Sub(a, b) => self.sub(dd(a), dd(b)),
                Node::Mul(a, b) => {
                    let (p, q) = (self.mul(dd(a), b), self.mul(a, dd(b)));
                    self.add(p, q)
                }
                Node::Div(a, b) => {
                    // (a/b)' = (a' − (a/b) b') / b
                    let t = self.mul(id, dd(b));
                    let n = self.sub(dd(a), t);
                    self.div(n, b)
                }
                Node::Neg(a) => self.neg(dd(a)),
                Node::Sin(a) => {
                    let c = self.cos(a);
                    self.mul(c, dd(a))
                }
                Node::Cos(a) => {
                    let s = self.sin(a);
                    let m = self.mul(s, dd(a));
                    self.neg(m)
                }
                Node::Tan(a) => {
                    let one = self.constant(1.0);
                    let t2 = self.mul(id, id);
                    let k = self.add(one, t2);
                    self.mul(k, dd(a))
                }
                Node::Asin(a) | Node::Acos(a) => {
                    let one = self.constant(1.0);
                    let a2 = self.mul(a, a);
                    let r = self.sub(one, a2);
                    let r = self.sqrt(r);
                    let q = self.div(dd(a), r);
                    if matches!(self.node(id), Node::Acos(_)) { self.neg(q) } else { q }
                }
                Node::Atan2(y, x) => {
                    let (p, q) = (self.mul(x, dd(y)), self.mul(y, dd(x)));
                    let n = self.sub(p, q);
                    let (x2, y2) = (self.mul(x, x), self.mul(y, y));
                    let r = self.add(x2, y2);
                    self.div(n, r)
                }
                Node::Sqrt(a) => {
                    let two = self.constant(2.0);
                    let den = self.mul(two, id);
                    self.div(dd(a), den)
                }
                Node::Abs(a) => {
                    // sign(a) a', undefined (NaN) at a = 0 as the derivative itself is.
                    let s = self.div(a, id);
                    self.mul(s, dd(a))
                }
                Node::Tanh(a) => {
                    let one = self.constant(1.0);
                    let t2 = self.mul(id, id);
                    let k = self.sub(one, t2);
                    self.mul(k, dd(a))
                }
                // A step: its derivative is 0 away from a = 0 (and taken as 0 there, as the
                // friction law's is documented).
                Node::Sign(_) => self.constant(0.0),
            };
            d.insert(id, out);
        }
        let out: Vec<NodeId> = roots.iter().map(|&r| d.at(r)).collect();
        debug_assert_eq!(self.verify(&out), Ok(()));
        Ok(out)
    }

    /// `roots` with some inputs replaced by other nodes (`with` gives the replacement, `None`
    /// keeps the input), rebuilt through the simplifying constructors.
    pub fn substitute(&mut self, roots: &[NodeId], with: &dyn Fn(K) -> Option<NodeId>) -> Vec<NodeId> {
        let Some(last) = roots.iter().map(|r| r.index()).max() else { return Vec::new() };
        let live = self.reachable(roots);
        let mut map: NodeMap<NodeId> = NodeMap::new(last + 1);
        for (i, _) in live.iter().enumerate().take(last + 1).filter(|(_, l)| **l) {
            let id = NodeId(i as u32);
            let out = match self.node(id) {
                Node::Input(k) => with(self.inputs()[k as usize]).unwrap_or(id),
                node => self.apply(node.map(|c| map.at(c))),
            };
            map.insert(id, out);
        }
        let out: Vec<NodeId> = roots.iter().map(|&r| map.at(r)).collect();
        debug_assert_eq!(self.verify(&out), Ok(()));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::Rate;
    use crate::ir::Graph;

    /// Inputs of a test graph: q, q̇, and a force without a rate.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
    enum In {
        Q(u8),
        Qd(u8),
        Force,
    }

    fn rate(k: In) -> Rate<In> {
        match k {
            In::Q(i) => Rate::Input(In::Qd(i)),
            _ => Rate::Unknown,
        }
    }

    #[test]
    fn chain_rule_through_trig_and_products() {
        let mut g = Graph::new();
        let q = g.input(In::Q(0));
        let s = g.sin(q);
        let f = g.mul(s, q); // q sin q
        let df = g.time_derivative(f, &rate).expect("differentiable");
        let (qv, qdv) = (0.7f64, -1.3f64);
        let v = g.eval(&[df], &|k| match k {
            In::Q(_) => qv,
            In::Qd(_) => qdv,
            In::Force => 0.0,
        });
        assert!((v[0] - (qv.cos() * qv + qv.sin()) * qdv).abs() < 1e-15);
    }

    #[test]
    fn partials_and_substitution() {
        let mut g = Graph::new();
        let (x, y) = (g.input(In::Q(0)), g.input(In::Q(1)));
        let xy = g.mul(x, y);
        let f = g.sin(xy); // sin(x y)
        let d = g.partial(&[f, y], In::Q(0));
        let at = |g: &Graph<In>, roots: &[crate::ir::NodeId]| {
            g.eval(roots, &|k| match k {
                In::Q(0) => 0.4,
                In::Q(1) => -1.7,
                _ => 0.0,
            })
        };
        let v = at(&g, &d);
        assert!((v[0] - (0.4f64 * -1.7).cos() * -1.7).abs() < 1e-15);
        assert_eq!(g.as_const(d[1]), Some(0.0));
        // y → x²: sin(x³).
        let x2 = g.mul(x, x);
        let s = g.substitute(&[f], &|k| (k == In::Q(1)).then_some(x2));
        assert!((at(&g, &s)[0] - 0.4f64.powi(3).sin()).abs() < 1e-15);
    }

    #[test]
    fn an_input_without_a_rate_is_reported() {
        let mut g = Graph::new();
        let f = g.input(In::Force);
        assert_eq!(g.time_derivative(f, &rate), Err(In::Force));
        let q = g.input(In::Q(2));
        assert!(g.time_derivative(q, &rate).is_ok());
    }
}
