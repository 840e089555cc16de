//! The interpreter: evaluates a graph in f64 with the kernels' own sine and cosine
//! (`leg-math`) and `libm` for the rest, as the generated kernels do, so both round alike.

use super::{Graph, Key, Node, NodeId};
use leg_interface::Scalar;

/// One operation's value, from its children's (`at`) and an input's (`input`, by index), in
/// the scalar the kernels are generic over (f64: `leg-math`'s sine and cosine, `libm`'s rest).
fn op<T: Scalar>(node: Node, at: impl Fn(NodeId) -> T, input: impl FnOnce(u32) -> T) -> T {
    match node {
        Node::Const(bits) => T::from_f64(f64::from_bits(bits)),
        Node::Input(k) => input(k),
        Node::Add(a, b) => at(a) + at(b),
        Node::Sub(a, b) => at(a) - at(b),
        Node::Mul(a, b) => at(a) * at(b),
        Node::Div(a, b) => at(a) / at(b),
        Node::Neg(a) => -at(a),
        Node::Sin(a) => at(a).sin(),
        Node::Cos(a) => at(a).cos(),
        Node::Tan(a) => at(a).tan(),
        Node::Asin(a) => at(a).asin(),
        Node::Acos(a) => at(a).acos(),
        Node::Atan2(a, b) => at(a).atan2(at(b)),
        Node::Sqrt(a) => at(a).sqrt(),
        Node::Abs(a) => at(a).abs(),
        Node::Tanh(a) => at(a).tanh(),
        Node::Sign(a) => at(a).sign(),
    }
}

impl<K: Key> Graph<K> {
    /// Evaluates every node up to the largest root, with `input` giving the inputs' values.
    pub fn eval(&self, roots: &[NodeId], input: &dyn Fn(K) -> f64) -> Vec<f64> {
        let end = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut v = vec![0.0f64; end];
        for i in 0..end {
            let x = op::<f64>(self.nodes()[i], |id| v[id.index()], |k| input(self.inputs()[k as usize]));
            v[i] = x;
        }
        roots.iter().map(|r| v[r.index()]).collect()
    }
}

/// The part of a graph some roots need, compacted for evaluation again and again (the
/// command line's interpreted kernels): only the reachable nodes, renumbered in order, and the
/// keys of their inputs. Evaluates as [`Graph::eval`] does, operation for operation.
#[derive(Debug, Clone)]
pub struct Tape<K> {
    nodes: Vec<Node>,
    keys: Vec<K>,
    roots: Vec<NodeId>,
}

impl<K: Key> Graph<K> {
    /// The tape of `roots`.
    pub fn tape(&self, roots: &[NodeId]) -> Tape<K> {
        let live = self.reachable(roots);
        let mut new_id = vec![NodeId(0); live.len()];
        let (mut nodes, mut keys) = (Vec::new(), Vec::new());
        for (i, node) in self.nodes().iter().enumerate().filter(|&(i, _)| live.get(i) == Some(&true)) {
            new_id[i] = NodeId(nodes.len() as u32);
            nodes.push(match *node {
                Node::Input(k) => {
                    keys.push(self.inputs()[k as usize]);
                    Node::Input(keys.len() as u32 - 1)
                }
                n => n.map(|c| new_id[c.index()]),
            });
        }
        Tape { nodes, keys, roots: roots.iter().map(|r| new_id[r.index()]).collect() }
    }
}

impl<K: Key> Tape<K> {
    /// The inputs it reads, in the order `eval`'s `inputs` gives their values.
    pub fn keys(&self) -> &[K] {
        &self.keys
    }

    /// The roots' values, with `inputs[i]` the value of `keys()[i]`; `work` is scratch space
    /// (kept between calls so that evaluating allocates nothing). In f64 it computes what
    /// [`Graph::eval`] does; in [`leg_interface::dual::Dual`] numbers, also the derivatives.
    pub fn eval<T: Scalar>(&self, inputs: &[T], work: &mut Vec<T>, out: &mut [T]) {
        work.clear();
        for node in &self.nodes {
            let x = op(*node, |id| work[id.index()], |k| inputs[k as usize]);
            work.push(x);
        }
        for (o, r) in out.iter_mut().zip(&self.roots) {
            *o = work[r.index()];
        }
    }
}
