//! Symbolic derivatives by the chain rule, forward mode: time derivatives (the `ddt` formula
//! function), partial derivatives (the `jacobian` function and the derivative outputs), and the
//! substitution of inputs by expressions.
//!
//! For time derivatives the rates of the inputs are inputs themselves: q → q̇ → q̈, Euler angles → their rates →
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
        let d = self.tangent(&[root], &mut |g, key| match rate(key, base)? {
            Some(r) => Ok(g.input(r)),
            None => Ok(g.constant(0.0)),
        })?;
        Ok(d[0])
    }

    /// ∂(roots)/∂(input `wrt`), every other input held fixed.
    pub fn partial(&mut self, roots: &[NodeId], wrt: InputKey) -> Vec<NodeId> {
        self.tangent(roots, &mut |g, key| Ok(g.constant(if key == wrt { 1.0 } else { 0.0 })))
            .expect("every input has a seed")
    }

    /// The directional derivative of `roots` (forward mode, one sweep for all of them), each
    /// input's own derivative given by `seed`; an error from `seed` ends the sweep.
    pub fn tangent(
        &mut self,
        roots: &[NodeId],
        seed: &mut dyn FnMut(&mut Graph, InputKey) -> Result<NodeId, InputKey>,
    ) -> Result<Vec<NodeId>, InputKey> {
        let Some(last) = roots.iter().map(|r| r.index()).max() else { return Ok(Vec::new()) };
        let live = self.reachable(roots);
        let mut d: Vec<Option<NodeId>> = vec![None; last + 1];
        for i in 0..=last {
            if !live[i] {
                continue;
            }
            let id = NodeId(i as u32);
            let dd = |n: NodeId| d[n.index()].expect("children are differentiated first");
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
            };
            d[i] = Some(out);
        }
        Ok(roots.iter().map(|r| d[r.index()].expect("roots are live")).collect())
    }

    /// `roots` with some inputs replaced by other nodes (`with` gives the replacement, `None`
    /// keeps the input), rebuilt through the simplifying constructors.
    pub fn substitute(&mut self, roots: &[NodeId], with: &dyn Fn(InputKey) -> Option<NodeId>) -> Vec<NodeId> {
        let Some(last) = roots.iter().map(|r| r.index()).max() else { return Vec::new() };
        let live = self.reachable(roots);
        let mut map: Vec<Option<NodeId>> = vec![None; last + 1];
        for i in 0..=last {
            if !live[i] {
                continue;
            }
            let id = NodeId(i as u32);
            let m = |n: NodeId| map[n.index()].expect("children are rebuilt first");
            let out = match self.node(id) {
                Node::Const(_) => id,
                Node::Input(k) => with(self.inputs()[k as usize]).unwrap_or(id),
                Node::Add(a, b) => self.add(m(a), m(b)),
                Node::Sub(a, b) => self.sub(m(a), m(b)),
                Node::Mul(a, b) => self.mul(m(a), m(b)),
                Node::Div(a, b) => self.div(m(a), m(b)),
                Node::Neg(a) => self.neg(m(a)),
                Node::Sin(a) => self.sin(m(a)),
                Node::Cos(a) => self.cos(m(a)),
                Node::Tan(a) => self.tan(m(a)),
                Node::Asin(a) => self.asin(m(a)),
                Node::Acos(a) => self.acos(m(a)),
                Node::Atan2(a, b) => self.atan2(m(a), m(b)),
                Node::Sqrt(a) => self.sqrt(m(a)),
                Node::Abs(a) => self.abs(m(a)),
            };
            map[i] = Some(out);
        }
        roots.iter().map(|r| map[r.index()].expect("roots are live")).collect()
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
    fn partials_and_substitution() {
        let mut g = Graph::new();
        let (x, y) = (g.input(InputKey::State(Group::Q, 0)), g.input(InputKey::State(Group::Q, 1)));
        let xy = g.mul(x, y);
        let f = g.sin(xy); // sin(x y)
        let d = g.partial(&[f, y], InputKey::State(Group::Q, 0));
        let at = |g: &Graph, roots: &[crate::ir::NodeId]| {
            g.eval(roots, &|k| match k {
                InputKey::State(Group::Q, 0) => 0.4,
                InputKey::State(Group::Q, 1) => -1.7,
                _ => 0.0,
            })
        };
        let v = at(&g, &d);
        assert!((v[0] - (0.4f64 * -1.7).cos() * -1.7).abs() < 1e-15);
        assert_eq!(g.as_const(d[1]), Some(0.0));
        // y → x²: sin(x³).
        let x2 = g.mul(x, x);
        let s = g.substitute(&[f], &|k| (k == InputKey::State(Group::Q, 1)).then_some(x2));
        assert!((at(&g, &s)[0] - 0.4f64.powi(3).sin()).abs() < 1e-15);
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
