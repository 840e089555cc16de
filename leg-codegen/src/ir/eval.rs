//! The interpreter: evaluates a graph in f64 with the kernels' own sine and cosine
//! (`leg-math`) and `libm` for the rest, as the generated kernels do, so both round alike.

use super::{Graph, Key, Node, NodeId};

impl<K: Key> Graph<K> {
    /// Evaluates every node up to the largest root, with `input` giving the inputs' values.
    pub fn eval(&self, roots: &[NodeId], input: &dyn Fn(K) -> f64) -> Vec<f64> {
        let end = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut v = vec![0.0f64; end];
        for i in 0..end {
            let at = |id: NodeId| v[id.index()];
            v[i] = match self.nodes()[i] {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input(k) => input(self.inputs()[k as usize]),
                Node::Add(a, b) => at(a) + at(b),
                Node::Sub(a, b) => at(a) - at(b),
                Node::Mul(a, b) => at(a) * at(b),
                Node::Div(a, b) => at(a) / at(b),
                Node::Neg(a) => -at(a),
                Node::Sin(a) => leg_math::sincos64(at(a)).0,
                Node::Cos(a) => leg_math::sincos64(at(a)).1,
                Node::Tan(a) => libm::tan(at(a)),
                Node::Asin(a) => libm::asin(at(a)),
                Node::Acos(a) => libm::acos(at(a)),
                Node::Atan2(a, b) => libm::atan2(at(a), at(b)),
                Node::Sqrt(a) => libm::sqrt(at(a)),
                Node::Abs(a) => libm::fabs(at(a)),
                Node::Tanh(a) => libm::tanh(at(a)),
                Node::Sign(a) => super::build::sign(at(a)),
            };
        }
        roots.iter().map(|r| v[r.index()]).collect()
    }
}
