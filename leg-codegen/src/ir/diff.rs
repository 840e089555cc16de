//! Symbolic time derivatives by the chain rule (the `ddt` formula function).
//!
//! The rates of the inputs are inputs themselves: q → q̇ → q̈, Euler angles → their rates →
//! their accelerations, ω0 → α0; parameters are constant. An expression that depends on any
//! other input (R̈0, the ground force, τ, a quaternion or matrix attitude, a declared input) has
//! no derivative here.

use crate::ir::{Graph, InputKey, Node, NodeId};
use crate::spec::Base;

/// The input that is the time derivative of `key` on `base`: `Ok(None)` for a constant.
fn rate(key: InputKey, base: Base) -> Result<Option<InputKey>, InputKey> {
    match key {
        InputKey::Param(_) => Ok(None),
        InputKey::State(g, i) => {
            crate::interface::rate(g, base).map(|r| Some(InputKey::State(r, i))).ok_or(key)
        }
    }
}

impl Graph {
    /// d/dt of `root`, for a kernel on `base` (which says whether the attitude has rates).
    /// On failure, the input whose rate is unknown.
    pub fn time_derivative(&mut self, root: NodeId, base: Base) -> Result<NodeId, InputKey> {
        let live = self.reachable(&[root]);
        let mut d: Vec<Option<NodeId>> = vec![None; root.index() + 1];
        for i in 0..=root.index() {
            if !live[i] {
                continue;
            }
            let id = NodeId(i as u32);
            let dd = |n: NodeId| d[n.index()].expect("children are differentiated first");
            let out = match self.node(id) {
                Node::Const(_) => self.constant(0.0),
                Node::Input(k) => match rate(self.inputs()[k as usize], base)? {
                    Some(r) => self.input(r),
                    None => self.constant(0.0),
                },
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
            };
            d[i] = Some(out);
        }
        Ok(d[root.index()].expect("the root is live"))
    }
}

#[cfg(test)]
mod tests {
    use crate::ir::{Graph, Group, InputKey};
    use crate::spec::Base;

    #[test]
    fn chain_rule_through_trig_and_products() {
        let mut g = Graph::new();
        let q = g.input(InputKey::State(Group::Q, 0));
        let s = g.sin(q);
        let f = g.mul(s, q); // q sin q
        let df = g.time_derivative(f, Base::default()).expect("differentiable");
        let (qv, qdv) = (0.7f64, -1.3f64);
        let v = g.eval(&[df], &|k| match k {
            InputKey::State(Group::Q, _) => qv,
            InputKey::State(Group::Qd, _) => qdv,
            _ => 0.0,
        });
        assert!((v[0] - (qv.cos() * qv + qv.sin()) * qdv).abs() < 1e-15);
    }

    #[test]
    fn an_input_without_a_rate_is_reported() {
        let mut g = Graph::new();
        let f = g.input(InputKey::State(Group::Fg, 2));
        assert_eq!(g.time_derivative(f, Base::default()), Err(InputKey::State(Group::Fg, 2)));
        let a = g.input(InputKey::State(Group::Attitude, 0));
        let quaternion = Base::Moving(crate::spec::Attitude::Quaternion);
        assert_eq!(g.time_derivative(a, quaternion), Err(InputKey::State(Group::Attitude, 0)));
        assert!(g.time_derivative(a, Base::default()).is_ok());
    }
}
