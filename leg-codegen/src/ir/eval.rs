//! The interpreter: evaluates a graph in f64 with the kernels' own sine and cosine
//! (`leg-math`) and `libm` for the rest, and the nodes marked fused as multiply-adds, as the
//! generated kernels do, so both round alike.

use super::{Graph, Key, MulAdd, Node, NodeId};
use leg_interface::Scalar;

/// One operation's value, from its children's (`at`) and an input's (`input`, by index), in
/// the scalar the kernels are generic over (f64: `leg-math`'s sine and cosine, `libm`'s rest).
fn op<T: Scalar>(step: Step, at: impl Fn(NodeId) -> T, input: impl FnOnce(u32) -> T) -> T {
    let node = match step {
        Step::Node(node) => node,
        Step::MulAdd(m) => {
            let a = if m.negate_product { -at(m.a) } else { at(m.a) };
            let c = if m.negate_addend { -at(m.c) } else { at(m.c) };
            return a.mul_add(at(m.b), c);
        }
    };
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

/// What the interpreter computes for a node: its operation, or its multiply-add form.
#[derive(Debug, Clone, Copy)]
enum Step {
    Node(Node),
    MulAdd(MulAdd),
}

impl<K: Key> Graph<K> {
    /// How `id` is computed.
    fn step(&self, id: NodeId) -> Step {
        self.fused(id).map_or(Step::Node(self.node(id)), Step::MulAdd)
    }

    /// Evaluates every node up to the largest root, with `input` giving the inputs' values.
    pub fn eval(&self, roots: &[NodeId], input: &dyn Fn(K) -> f64) -> Vec<f64> {
        let end = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut v = vec![0.0f64; end];
        for i in 0..end {
            let id = NodeId(i as u32);
            let x = op::<f64>(self.step(id), |id| v[id.index()], |k| input(self.inputs()[k as usize]));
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
    steps: Vec<Step>,
    keys: Vec<K>,
    roots: Vec<NodeId>,
}

impl<K: Key> Graph<K> {
    /// The tape of `roots`.
    pub fn tape(&self, roots: &[NodeId]) -> Tape<K> {
        let live = self.computed(roots);
        let mut new_id = vec![NodeId(0); live.len()];
        let (mut steps, mut keys) = (Vec::new(), Vec::new());
        for i in (0..live.len()).filter(|&i| live[i]) {
            new_id[i] = NodeId(steps.len() as u32);
            let at = |c: NodeId| new_id[c.index()];
            steps.push(match self.step(NodeId(i as u32)) {
                Step::Node(Node::Input(k)) => {
                    keys.push(self.inputs()[k as usize]);
                    Step::Node(Node::Input(keys.len() as u32 - 1))
                }
                Step::Node(n) => Step::Node(n.map(at)),
                Step::MulAdd(m) => Step::MulAdd(MulAdd { a: at(m.a), b: at(m.b), c: at(m.c), ..m }),
            });
        }
        Tape { steps, keys, roots: roots.iter().map(|r| new_id[r.index()]).collect() }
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
        for step in &self.steps {
            let x = op(*step, |id| work[id.index()], |k| inputs[k as usize]);
            work.push(x);
        }
        for (o, r) in out.iter_mut().zip(&self.roots) {
            *o = work[r.index()];
        }
    }
}
