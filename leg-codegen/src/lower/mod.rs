//! Lowering a spec's formulas into the IR.
//!
//! Every formula sees the built-in names of the spec's kinematic section (docs/spec.md lists
//! them): the inputs, the parameters, the rotation matrices of eqs 11, 13 and 15, the unit
//! vectors e_ij, the link vectors and the joint angular velocities Ω_i, all in body components.

use crate::error::{Ctxt, Diagnostic, Error};
use crate::ir::{Graph, Group, InputKey, NodeId};
use crate::mechanics::rnea::{self as derive, Algebra, M3, Motion, V3};
use crate::spec::read::suggestion;
use crate::spec::{Ast, BinOp, Definition, Formula, FormulaValue, Quantity, Spec};
use std::collections::HashMap;

/// How link parameters enter a kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Params {
    /// Folded into constants at generation time (the firmware default).
    #[default]
    Baked,
    /// Read from a generated `Params` struct argument at run time.
    Runtime,
}

/// Where a kernel's standard outputs come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Form {
    /// The spec's formulas (for the paper's leg: the paper's equations, corrected).
    #[default]
    Paper,
    /// Derived by symbolic Newton–Euler from the spec's kinematics alone ([`crate::mechanics::rnea`]);
    /// the spec's other outputs (those with non-standard names) are kept.
    Derived,
}

/// The standard outputs the derived form provides, in its order.
pub const DERIVED: &[&str] = &[
    "mass_matrix",
    "velocity_terms",
    "gravity_terms",
    "ground_force_map",
    "ground_torques",
    "ground_torques_body",
    "body_motion_terms",
    "inverse_dynamics",
    "forward_dynamics",
    "mass_matrix_pivots",
    "shoulder_force",
    "shoulder_torque",
    "spring_torque",
    "foot_position",
    "foot_frame",
    "foot_jacobian",
    "foot_jacobian_dot_qd",
    "body_rotation",
    "omega0_from_euler_rates",
    "alpha0_from_euler",
];

/// The shape of a formula's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Scalar,
    /// A vector of n numbers.
    Vector(usize),
    /// A matrix, rows × columns.
    Matrix(usize, usize),
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Shape::Scalar => write!(f, "a scalar"),
            Shape::Vector(n) => write!(f, "a {n}-vector"),
            Shape::Matrix(r, c) => write!(f, "a {r}×{c} matrix"),
        }
    }
}

/// A lowered value: a shape and its entries (row-major for matrices).
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// The shape.
    pub shape: Shape,
    /// The entries.
    pub nodes: Vec<NodeId>,
}

impl Value {
    fn scalar(n: NodeId) -> Self {
        Value { shape: Shape::Scalar, nodes: vec![n] }
    }
    fn vector(nodes: Vec<NodeId>) -> Self {
        Value { shape: Shape::Vector(nodes.len()), nodes }
    }
    fn matrix(rows: usize, cols: usize, nodes: Vec<NodeId>) -> Self {
        Value { shape: Shape::Matrix(rows, cols), nodes }
    }
}

/// The name, length and description of an input group of `spec`.
pub fn input_group(spec: &Spec, group: Group) -> (String, usize, String) {
    match group {
        Group::Custom(i) => {
            let d = &spec.inputs[i as usize];
            (d.name.clone(), d.size, d.doc.clone().unwrap_or_default())
        }
        g => (g.name().to_string(), if g.per_joint() { spec.dof() } else { 3 }, g.doc().to_string()),
    }
}

/// Every input group of `spec`, in argument order: the built-in ones, then the declared ones.
pub fn input_groups(spec: &Spec) -> Vec<Group> {
    Group::ALL.into_iter().chain((0..spec.inputs.len()).map(|i| Group::Custom(i as u16))).collect()
}

/// One output of a kernel, lowered.
#[derive(Debug, Clone)]
pub struct Output {
    /// The function name.
    pub name: String,
    /// The paper's equation, if given.
    pub eq: Option<String>,
    /// The spec's description.
    pub doc: Option<String>,
    /// The value.
    pub value: Value,
}

/// All outputs of a spec in one graph, so that work is shared across them.
#[derive(Debug, Clone)]
pub struct Model {
    /// The graph.
    pub graph: Graph,
    /// The outputs: the spec's order for the paper form; for the derived form the derived
    /// outputs first (in [`DERIVED`]'s order), then the spec's others.
    pub outputs: Vec<Output>,
    /// How parameters enter.
    pub params: Params,
}

const FUNCTIONS: &[&str] = &[
    "ddt",
    "ldl_pivots",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan2",
    "sqrt",
    "abs",
    "powi",
    "cross",
    "dot",
    "transpose",
    "solve",
];

/// Lowers every definition and output of `spec` (and, for the derived form, derives the
/// standard outputs); all errors are reported together.
pub fn lower(spec: &Spec, params: Params, form: Form) -> Result<Model, Error> {
    let mut cx = Ctxt::default();
    let mut l = Lowerer::new(spec, params);
    l.builtins();
    l.declared(&mut cx);
    let defs: HashMap<&str, &Definition> =
        spec.definitions.iter().chain(&spec.outputs).map(|d| (d.name.as_str(), d)).collect();
    for d in spec.definitions.iter().chain(&spec.outputs) {
        if l.env.contains_key(&d.name) {
            cx.error(d.loc, format!("`{}` is a built-in name and cannot be redefined", d.name));
        }
    }
    let mut st = State { defs, done: HashMap::new(), stack: Vec::new() };
    for d in &spec.definitions {
        l.definition(&mut cx, &mut st, d);
    }
    let mut outputs = Vec::new();
    for d in &spec.outputs {
        if let Some(value) = l.definition(&mut cx, &mut st, d) {
            outputs.push(Output { name: d.name.clone(), eq: d.eq.clone(), doc: d.doc.clone(), value });
        }
    }
    cx.finish(&spec.path)?;
    if form == Form::Derived {
        let mut derived = l.derived();
        derived.extend(outputs.into_iter().filter(|o| !DERIVED.contains(&o.name.as_str())));
        outputs = derived;
    }
    Ok(Model { graph: l.g, outputs, params })
}

struct State<'s> {
    defs: HashMap<&'s str, &'s Definition>,
    done: HashMap<String, Option<Value>>,
    stack: Vec<String>,
}

struct Lowerer<'s> {
    spec: &'s Spec,
    params: Params,
    g: Graph,
    env: HashMap<String, Value>,
    chain: derive::Chain,
}

/// A formula error, before the formula's location is attached.
type Fail = String;

impl<'s> Lowerer<'s> {
    fn new(spec: &'s Spec, params: Params) -> Self {
        let chain = derive::Chain { links: Vec::new(), tip: [NodeId(0); 3] };
        Lowerer { spec, params, g: Graph::new(), env: HashMap::new(), chain }
    }

    fn quantity(&mut self, q: &Quantity) -> NodeId {
        match (*q, self.params) {
            (Quantity::Number(v), _) => self.g.constant(v),
            (Quantity::Param { index, negate }, Params::Baked) => {
                let v = self.spec.parameters[index].value;
                self.g.constant(if negate { -v } else { v })
            }
            (Quantity::Param { index, negate }, Params::Runtime) => {
                let p = self.g.input(InputKey::Param(index as u32));
                if negate { self.g.neg(p) } else { p }
            }
        }
    }

    fn consts(&mut self, m: &[[f64; 3]; 3]) -> Vec<NodeId> {
        m.iter().flatten().map(|&v| self.g.constant(v)).collect()
    }

    fn matmul(&mut self, a: &[NodeId], (r, k): (usize, usize), b: &[NodeId], c: usize) -> Vec<NodeId> {
        let mut out = Vec::with_capacity(r * c);
        for i in 0..r {
            for j in 0..c {
                let mut acc = self.g.constant(0.0);
                for t in 0..k {
                    let p = self.g.mul(a[i * k + t], b[t * c + j]);
                    acc = self.g.add(acc, p);
                }
                out.push(acc);
            }
        }
        out
    }

    fn transpose(m: &[NodeId], r: usize, c: usize) -> Vec<NodeId> {
        (0..c).flat_map(|j| (0..r).map(move |i| m[i * c + j])).collect()
    }

    /// The passive rotation about unit axis u by angle: cos·I − sin·[u]× + (1 − cos)·u uᵀ.
    fn passive_rotation(&mut self, u: [f64; 3], angle: NodeId) -> Vec<NodeId> {
        let (s, c) = (self.g.sin(angle), self.g.cos(angle));
        let one = self.g.constant(1.0);
        let omc = self.g.sub(one, c);
        let skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
        let mut m = Vec::with_capacity(9);
        for i in 0..3 {
            for j in 0..3 {
                let diag = if i == j { c } else { self.g.constant(0.0) };
                let ks = self.g.constant(skew[i][j]);
                let sk = self.g.mul(ks, s);
                let kc = self.g.constant(u[i] * u[j]);
                let uu = self.g.mul(kc, omc);
                let t = self.g.sub(diag, sk);
                m.push(self.g.add(t, uu));
            }
        }
        m
    }

    fn state(&mut self, group: Group, i: usize) -> NodeId {
        self.g.input(InputKey::State(group, i as u8))
    }

    fn bind(&mut self, name: impl Into<String>, v: Value) {
        self.env.insert(name.into(), v);
    }

    /// Binds the spec's parameters and declared inputs, after the built-ins: a name taken by a
    /// built-in is an error, not a silent shadow.
    fn declared(&mut self, cx: &mut Ctxt) {
        let spec = self.spec;
        let mut bind = |l: &mut Self, name: String, v: Value, loc, what: &str| {
            if l.env.contains_key(&name) {
                cx.error(
                    loc,
                    format!(
                        "{what} `{name}` has the name of a built-in (docs/spec.md lists them): rename it"
                    ),
                );
            } else {
                l.bind(name, v);
            }
        };
        for (i, p) in spec.parameters.iter().enumerate() {
            let node = self.quantity(&Quantity::Param { index: i, negate: false });
            bind(self, p.name.clone(), Value::scalar(node), p.loc, "parameter");
        }
        for (i, decl) in spec.inputs.iter().enumerate() {
            let group = Group::Custom(i as u16);
            let nodes: Vec<NodeId> = (0..decl.size).map(|k| self.state(group, k)).collect();
            if decl.size == 1 {
                bind(self, decl.name.clone(), Value::scalar(nodes[0]), decl.loc, "input");
            } else {
                for (k, &node) in nodes.iter().enumerate() {
                    bind(self, format!("{}_{}", decl.name, k + 1), Value::scalar(node), decl.loc, "input");
                }
                bind(self, decl.name.clone(), Value::vector(nodes), decl.loc, "input");
            }
        }
    }

    fn builtins(&mut self) {
        let spec = self.spec;
        let n = spec.dof();
        for group in Group::ALL {
            let len = if group.per_joint() { n } else { 3 };
            let nodes: Vec<NodeId> = (0..len).map(|i| self.state(group, i)).collect();
            let scalar_names: Vec<String> = match group {
                Group::Euler => vec!["phi".into(), "theta".into(), "psi".into()],
                Group::EulerD => vec!["phi_d".into(), "theta_d".into(), "psi_d".into()],
                Group::EulerDd => vec!["phi_dd".into(), "theta_dd".into(), "psi_dd".into()],
                g if g.per_joint() => (1..=n).map(|i| format!("{}{i}", g.name())).collect(),
                g => (1..=3).map(|i| format!("{}_{i}", g.name())).collect(),
            };
            for (name, &node) in scalar_names.into_iter().zip(&nodes) {
                self.bind(name, Value::scalar(node));
            }
            self.bind(group.name(), Value::vector(nodes));
        }
        let gravity = self.quantity(&spec.body.gravity);
        self.bind("gravity", Value::scalar(gravity));
        let x0: Vec<NodeId> = spec.body.shoulder.iter().map(|q| self.quantity(q)).collect();
        self.bind("X0", Value::vector(x0));
        // Eq 11: A01 = Rx(φ) Ry(θ) Rz(ψ), passive, inertial → body components.
        let mut a01: Option<Vec<NodeId>> = None;
        for (k, axis) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].into_iter().enumerate() {
            let angle = self.state(Group::Euler, k);
            let r = self.passive_rotation(axis, angle);
            a01 = Some(match a01 {
                None => r,
                Some(acc) => self.matmul(&acc, (3, 3), &r, 3),
            });
        }
        let a01 = a01.unwrap_or_default();
        let e3: Vec<NodeId> = (0..3).map(|i| a01[i * 3 + 2]).collect();
        self.bind("A01", Value::matrix(3, 3, a01));
        self.bind("E3", Value::vector(e3));
        let (zero, one) = (self.g.constant(0.0), self.g.constant(1.0));
        for (k, name) in ["e01", "e02", "e03"].into_iter().enumerate() {
            let v = (0..3).map(|i| if i == k { one } else { zero }).collect();
            self.bind(name, Value::vector(v));
        }
        // Eqs 13 and 15: A_{i,i-1}(q) = R_passive(axis_i, q_i) · A_{i,i-1}(0); A_{i,0} chains them.
        let mut a_i0: Option<Vec<NodeId>> = None;
        for (idx, link) in spec.links.iter().enumerate() {
            let i = idx + 1;
            let q = self.state(Group::Q, idx);
            let rot = self.passive_rotation(link.axis, q);
            let fixed = self.consts(&link.rotation);
            let a = self.matmul(&rot, (3, 3), &fixed, 3);
            self.bind(format!("A{i}{}", i - 1), Value::matrix(3, 3, a.clone()));
            let a0 = match a_i0 {
                None => a,
                Some(prev) => self.matmul(&a, (3, 3), &prev, 3),
            };
            if i > 1 {
                self.bind(format!("A{i}0"), Value::matrix(3, 3, a0.clone()));
            }
            for r in 0..3 {
                self.bind(format!("e{i}{}", r + 1), Value::vector(a0[r * 3..r * 3 + 3].to_vec()));
            }
            let to_body = Self::transpose(&a0, 3, 3);
            let tip: Vec<NodeId> = link.tip.iter().map(|q| self.quantity(q)).collect();
            let com: Vec<NodeId> = link.com.iter().map(|q| self.quantity(q)).collect();
            let axis: Vec<NodeId> = link.axis.iter().map(|&v| self.g.constant(v)).collect();
            let x = self.matmul(&to_body, (3, 3), &tip, 1);
            let xc = self.matmul(&to_body, (3, 3), &com, 1);
            let z = self.matmul(&to_body, (3, 3), &axis, 1);
            let qd = self.state(Group::Qd, idx);
            let omega = z.iter().map(|&c| self.g.mul(c, qd)).collect();
            self.bind(format!("x{i}"), Value::vector(x));
            self.bind(format!("xc{i}"), Value::vector(xc));
            self.bind(format!("z{i}"), Value::vector(z));
            self.bind(format!("Omega{i}"), Value::vector(omega));
            let inertia: Vec<NodeId> = link.inertia.iter().flatten().map(|q| self.quantity(q)).collect();
            self.bind(format!("I{i}"), Value::matrix(3, 3, inertia.clone()));
            let mass = self.quantity(&link.mass);
            self.bind(format!("mass{i}"), Value::scalar(mass));
            let v3 = |v: &[NodeId]| [v[0], v[1], v[2]];
            let origin = match self.chain.links.len() {
                0 => v3(&self.env["X0"].nodes),
                _ => self.chain.tip,
            };
            let rotation: M3 = self.env[&format!("A{i}{}", i - 1)].nodes.clone().try_into().expect("3×3");
            self.chain.links.push(derive::Link {
                rotation,
                axis: v3(&axis),
                origin,
                com: v3(&com),
                mass,
                inertia: inertia.clone().try_into().expect("3×3"),
            });
            self.chain.tip = v3(&tip);
            a_i0 = Some(a0);
        }
    }

    fn v3(&self, name: &str) -> V3 {
        let v = &self.env[name].nodes;
        [v[0], v[1], v[2]]
    }

    fn states(&mut self, group: Group, len: usize) -> Vec<NodeId> {
        (0..len).map(|i| self.state(group, i)).collect()
    }

    /// The standard outputs, derived from the kinematics by symbolic Newton–Euler.
    fn derived(&mut self) -> Vec<Output> {
        let n = self.spec.dof();
        let zero = self.g.constant(0.0);
        let one = self.g.constant(1.0);
        let (zn, z3) = (vec![zero; n], [zero; 3]);
        let (qd, qdd, tau) =
            (self.states(Group::Qd, n), self.states(Group::Qdd, n), self.states(Group::Tau, n));
        let [omega0, alpha0, r0dd, fg, fg_foot] =
            [Group::Omega0, Group::Alpha0, Group::R0dd, Group::Fg, Group::FgFoot].map(|grp| {
                let v = self.states(grp, 3);
                [v[0], v[1], v[2]]
            });
        let gravity = self.env["gravity"].nodes[0];
        let e3 = self.v3("E3");
        let foot_from_body: M3 = self.env[&if n == 1 { "A10".to_string() } else { format!("A{n}0") }]
            .nodes
            .clone()
            .try_into()
            .expect("3×3");
        let chain = self.chain.clone();
        let mut al = Algebra { g: &mut self.g };
        let g_e3 = al.scale(gravity, e3);
        let base = al.sub(r0dd, g_e3);
        let no_gravity = al.neg(g_e3);
        let fg_tip = al.mul(&foot_from_body, fg);
        let push = |al: &mut Algebra, f: V3| al.neg(f);
        let (fg_tip_push, fg_foot_push) = (push(&mut al, fg_tip), push(&mut al, fg_foot));
        let motion = |qd: &[NodeId], qdd: &[NodeId], w: V3, wd: V3, base: V3, f: V3| Motion {
            qd: qd.to_vec(),
            qdd: qdd.to_vec(),
            omega0: w,
            alpha0: wd,
            base,
            tip_force: f,
        };
        let g = &mut *al.g;
        let full = chain.rnea(g, &motion(&qd, &qdd, omega0, alpha0, base, fg_tip));
        let mut h = vec![zero; n * n];
        for j in 0..n {
            let mut unit = zn.clone();
            unit[j] = one;
            let col = chain.rnea(g, &motion(&zn, &unit, z3, z3, z3, z3)).tau;
            // The lower triangle, mirrored: H is symmetric to the last bit.
            for i in j..n {
                h[i * n + j] = col[i];
                h[j * n + i] = col[i];
            }
        }
        let velocity = chain.rnea(g, &motion(&qd, &zn, z3, z3, z3, z3)).tau;
        let gravity_terms = chain.rnea(g, &motion(&zn, &zn, z3, z3, no_gravity, z3)).tau;
        // A F_G = Jᵀ F: the pass with the tip force reversed gives it with the sign of eq 18.
        let ground_body = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, fg_tip_push)).tau;
        let ground_foot = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, fg_foot_push)).tau;
        let mut map = vec![zero; n * 3];
        for k in 0..3 {
            let mut e = [zero; 3];
            e[k] = g.constant(-1.0);
            let col = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, e)).tau;
            for i in 0..n {
                map[i * 3 + k] = col[i];
            }
        }
        // d: what the body's motion adds to the torques of q̇ alone, with the sign of eq 18.
        let moving = chain.rnea(g, &motion(&qd, &zn, omega0, alpha0, r0dd, z3)).tau;
        let body: Vec<NodeId> = (0..n).map(|i| g.sub(velocity[i], moving[i])).collect();
        let bias = chain.rnea(g, &motion(&qd, &zn, omega0, alpha0, base, fg_tip)).tau;
        let rhs: Vec<NodeId> = (0..n).map(|i| g.sub(tau[i], bias[i])).collect();
        let qdd_fd = solve_symmetric(g, &h, &rhs, n);
        let pivots = ldl(g, &h, n).2;
        let mut al = Algebra { g };
        let shoulder_force = al.neg(full.root.0);
        let shoulder_torque = al.neg(full.root.1);

        let mut out = Vec::new();
        let mut put = |name: &str, what: &str, value: Value| {
            let doc = format!("{what} Derived from the spec's kinematics by symbolic Newton–Euler.");
            out.push(Output { name: name.to_string(), eq: None, doc: Some(doc), value });
        };
        put("mass_matrix", "The joint-space mass matrix H (the H of eq 18).", Value::matrix(n, n, h));
        put("velocity_terms", "The velocity torques B v of eq 18.", Value::vector(velocity));
        put("gravity_terms", "The gravity torques g G n of eq 18.", Value::vector(gravity_terms));
        put(
            "ground_force_map",
            "A: A F_G = Jᵀ F with F_G in foot-frame components.",
            Value::matrix(n, 3, map),
        );
        put(
            "ground_torques",
            "A F_G, the ground force in foot-frame components.",
            Value::vector(ground_foot),
        );
        put("ground_torques_body", "A F_G, the ground force in body components.", Value::vector(ground_body));
        put("body_motion_terms", "The body-motion torques d of eq 18.", Value::vector(body));
        put(
            "inverse_dynamics",
            "Inverse dynamics: the joint torques τ (ground force in body components).",
            Value::vector(full.tau),
        );
        put(
            "forward_dynamics",
            "Forward dynamics: q̈ from τ, by an unrolled LDLᵀ solve of H.",
            Value::vector(qdd_fd),
        );
        put(
            "mass_matrix_pivots",
            "The pivots D of H = L D Lᵀ: all positive exactly when H is positive definite.",
            Value::vector(pivots),
        );
        put(
            "shoulder_force",
            "The force the leg applies to the body at the shoulder, body components.",
            Value::vector(shoulder_force.to_vec()),
        );
        put(
            "shoulder_torque",
            "The torque the leg applies to the body about the shoulder point, body components.",
            Value::vector(shoulder_torque.to_vec()),
        );
        for (name, what, value) in self.derived_kinematics() {
            out.push(Output { name: name.to_string(), eq: None, doc: Some(what.to_string()), value });
        }
        out
    }

    /// The kinematic standard outputs of the derived form.
    fn derived_kinematics(&mut self) -> Vec<(&'static str, &'static str, Value)> {
        let n = self.spec.dof();
        let zero = self.g.constant(0.0);
        let springs: Vec<NodeId> = (0..n)
            .map(|i| match self.spec.links[i].spring.clone() {
                Some(sp) => {
                    let (k, rest, c) = (
                        self.quantity(&sp.stiffness),
                        self.quantity(&sp.rest_angle),
                        self.quantity(&sp.damping),
                    );
                    let (q, qd) = (self.state(Group::Q, i), self.state(Group::Qd, i));
                    let stretch = self.g.sub(q, rest);
                    let (ks, cv) = (self.g.mul(k, stretch), self.g.mul(c, qd));
                    let t = self.g.add(ks, cv);
                    self.g.neg(t)
                }
                None => zero,
            })
            .collect();
        let xs: Vec<V3> = (1..=n).map(|i| self.v3(&format!("x{i}"))).collect();
        let zs: Vec<V3> = (1..=n).map(|i| self.v3(&format!("z{i}"))).collect();
        let foot_rot = self.env[&if n == 1 { "A10".to_string() } else { format!("A{n}0") }].nodes.clone();
        let a01 = self.env["A01"].nodes.clone();
        let g = &mut self.g;
        let mut al = Algebra { g };
        // The tip from each joint, outermost first.
        let mut from = vec![al.zero(); n];
        let mut acc = al.zero();
        for i in (0..n).rev() {
            acc = al.add(acc, xs[i]);
            from[i] = acc;
        }
        let cols: Vec<V3> = (0..n).map(|i| al.cross(zs[i], from[i])).collect();
        let jac: Vec<NodeId> = (0..3).flat_map(|r| cols.iter().map(move |c| c[r])).collect();
        let qd: Vec<NodeId> = (0..n).map(|i| al.g.input(InputKey::State(Group::Qd, i as u8))).collect();
        let mut jdot_qd = Vec::with_capacity(3);
        for r in 0..3 {
            let mut sum = al.g.constant(0.0);
            for (c, &rate) in qd.iter().enumerate() {
                let d = al.g.time_derivative(jac[r * n + c]).expect("J depends on q only");
                let t = al.g.mul(d, rate);
                sum = al.g.add(sum, t);
            }
            jdot_qd.push(sum);
        }
        // ω0 from Euler rates: [ω0]× = −Ȧ01 A01ᵀ, differentiated symbolically; α0 = dω0/dt.
        let a01dot: Vec<NodeId> = a01
            .iter()
            .map(|&e| al.g.time_derivative(e).expect("A01 depends on the Euler angles only"))
            .collect();
        let entry = |al: &mut Algebra, r: usize, c: usize| {
            let mut s = al.g.constant(0.0);
            for k in 0..3 {
                let p = al.g.mul(a01dot[r * 3 + k], a01[c * 3 + k]);
                s = al.g.sub(s, p);
            }
            s
        };
        let omega = [entry(&mut al, 2, 1), entry(&mut al, 0, 2), entry(&mut al, 1, 0)];
        let alpha: Vec<NodeId> = omega
            .iter()
            .map(|&w| al.g.time_derivative(w).expect("ω0 depends on the Euler angles and rates"))
            .collect();
        vec![
            ("spring_torque", "The torque of each joint's spring and damper.", Value::vector(springs)),
            (
                "foot_position",
                "The foot tip relative to the shoulder, body components.",
                Value::vector(from[0].to_vec()),
            ),
            (
                "foot_frame",
                "The foot frame: columns are the last link's unit vectors, body components.",
                Value::matrix(3, 3, Self::transpose(&foot_rot, 3, 3)),
            ),
            ("foot_jacobian", "The foot Jacobian ∂(foot tip)/∂q, body components.", Value::matrix(3, n, jac)),
            (
                "foot_jacobian_dot_qd",
                "J̇ q̇: the foot tip's acceleration at q̈ = 0 on a fixed body, body components.",
                Value::vector(jdot_qd),
            ),
            ("body_rotation", "A01 of eq 11: inertial → body components.", Value::matrix(3, 3, a01)),
            (
                "omega0_from_euler_rates",
                "ω0 (body components) from the Euler angles and rates: [ω0]× = −Ȧ01 A01ᵀ.",
                Value::vector(omega.to_vec()),
            ),
            (
                "alpha0_from_euler",
                "α0 = dω0/dt from the Euler angles, rates and accelerations.",
                Value::vector(alpha),
            ),
        ]
    }

    fn definition(&mut self, cx: &mut Ctxt, st: &mut State<'s>, d: &'s Definition) -> Option<Value> {
        if let Some(v) = st.done.get(&d.name) {
            return v.clone();
        }
        st.stack.push(d.name.clone());
        let v = self.formula_value(cx, st, &d.value);
        st.stack.pop();
        st.done.insert(d.name.clone(), v.clone());
        v
    }

    fn formula_value(&mut self, cx: &mut Ctxt, st: &mut State<'s>, fv: &'s FormulaValue) -> Option<Value> {
        match fv {
            FormulaValue::Expr(f) => self.expr(cx, st, f, &f.ast),
            FormulaValue::List(items, loc) => {
                let mut vals = Vec::new();
                let mut ok = true;
                for item in items {
                    match self.formula_value(cx, st, item) {
                        Some(v) => vals.push(v),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                match stack_values(vals) {
                    Ok(v) => Some(v),
                    Err(msg) => {
                        cx.error(*loc, msg);
                        None
                    }
                }
            }
        }
    }

    /// Lowers one expression. An error is recorded where it is found and gives `None`, as does
    /// a sub-expression that failed; every sub-expression is still visited, so one formula
    /// reports all of its mistakes, and a failed definition is reported once, not at each use.
    fn expr(&mut self, cx: &mut Ctxt, st: &mut State<'s>, f: &Formula, ast: &Ast) -> Option<Value> {
        let result = match ast {
            Ast::Num(v) => Ok(Value::scalar(self.g.constant(*v))),
            Ast::Var(name) => {
                if let Some(v) = self.env.get(name) {
                    return Some(v.clone());
                }
                let Some(&d) = st.defs.get(name.as_str()) else {
                    let names = self.env.keys().map(String::as_str).chain(st.defs.keys().copied());
                    let msg = format!("unknown name `{name}`{}", suggestion(name, names));
                    return self.fail(cx, f, msg);
                };
                if let Some(pos) = st.stack.iter().position(|n| n == name) {
                    let mut cycle = st.stack[pos..].to_vec();
                    cycle.push(name.clone());
                    return self.fail(cx, f, format!("definition cycle: {}", cycle.join(" → ")));
                }
                return self.definition(cx, st, d);
            }
            Ast::Neg(a) => {
                let v = self.expr(cx, st, f, a)?;
                Ok(self.map(&v, |g, x| g.neg(x)))
            }
            Ast::Bin(op, a, b) => {
                let (x, y) = (self.expr(cx, st, f, a), self.expr(cx, st, f, b));
                self.binary(*op, x?, y?)
            }
            Ast::List(items) => {
                let vals: Vec<Option<Value>> = items.iter().map(|i| self.expr(cx, st, f, i)).collect();
                stack_values(vals.into_iter().collect::<Option<Vec<_>>>()?)
            }
            Ast::Call(name, args) => {
                if !FUNCTIONS.contains(&name.as_str()) {
                    for a in args {
                        self.expr(cx, st, f, a);
                    }
                    let msg =
                        format!("unknown function `{name}`{}", suggestion(name, FUNCTIONS.iter().copied()));
                    return self.fail(cx, f, msg);
                }
                if name == "powi" {
                    return self.powi(cx, st, f, args);
                }
                let vals: Vec<Option<Value>> = args.iter().map(|a| self.expr(cx, st, f, a)).collect();
                self.call(name, vals.into_iter().collect::<Option<Vec<_>>>()?)
            }
        };
        match result {
            Ok(v) => Some(v),
            Err(msg) => self.fail(cx, f, msg),
        }
    }

    fn fail(&self, cx: &mut Ctxt, f: &Formula, msg: Fail) -> Option<Value> {
        cx.push(Diagnostic::new(f.loc, msg).in_formula(&f.text));
        None
    }

    fn powi(&mut self, cx: &mut Ctxt, st: &mut State<'s>, f: &Formula, args: &[Ast]) -> Option<Value> {
        let [base, exp] = args else {
            let msg = format!("`powi` takes 2 arguments (base, integer exponent), found {}", args.len());
            return self.fail(cx, f, msg);
        };
        let n = match exp {
            Ast::Num(v) if v.fract() == 0.0 && v.abs() <= 64.0 => Some(*v as i32),
            Ast::Neg(inner) => match **inner {
                Ast::Num(v) if v.fract() == 0.0 && v.abs() <= 64.0 => Some(-(v as i32)),
                _ => None,
            },
            _ => None,
        };
        let b = self.expr(cx, st, f, base);
        let Some(n) = n else {
            return self.fail(cx, f, "the exponent of `powi` must be an integer literal (|n| ≤ 64)".into());
        };
        match scalar_of(&b?, "powi") {
            Ok(x) => Some(Value::scalar(self.g.powi(x, n))),
            Err(msg) => self.fail(cx, f, msg),
        }
    }

    fn map(&mut self, v: &Value, f: impl Fn(&mut Graph, NodeId) -> NodeId) -> Value {
        Value { shape: v.shape, nodes: v.nodes.iter().map(|&n| f(&mut self.g, n)).collect() }
    }

    fn binary(&mut self, op: BinOp, x: Value, y: Value) -> Result<Value, Fail> {
        use Shape::*;
        match op {
            BinOp::Add | BinOp::Sub => {
                if x.shape != y.shape {
                    let sym = if op == BinOp::Add { '+' } else { '-' };
                    return Err(format!("dimension mismatch: {} {sym} {}", x.shape, y.shape));
                }
                let nodes = x
                    .nodes
                    .iter()
                    .zip(&y.nodes)
                    .map(|(&a, &b)| if op == BinOp::Add { self.g.add(a, b) } else { self.g.sub(a, b) })
                    .collect();
                Ok(Value { shape: x.shape, nodes })
            }
            BinOp::Div => {
                let d = match y.shape {
                    Scalar => y.nodes[0],
                    s => {
                        return Err(format!("dimension mismatch: division by {s} (divide by scalars only)"));
                    }
                };
                Ok(self.map(&x, |g, a| g.div(a, d)))
            }
            BinOp::Mul => match (x.shape, y.shape) {
                (Scalar, _) => {
                    let k = x.nodes[0];
                    Ok(self.map(&y, |g, a| g.mul(k, a)))
                }
                (_, Scalar) => {
                    let k = y.nodes[0];
                    Ok(self.map(&x, |g, a| g.mul(a, k)))
                }
                (Matrix(r, k), Vector(n)) if k == n => {
                    Ok(Value::vector(self.matmul(&x.nodes, (r, k), &y.nodes, 1)))
                }
                (Matrix(r, k), Matrix(n, c)) if k == n => {
                    Ok(Value::matrix(r, c, self.matmul(&x.nodes, (r, k), &y.nodes, c)))
                }
                (Vector(_), Vector(_)) => Err(format!(
                    "dimension mismatch: {} * {} (use dot(a, b) or cross(a, b))",
                    x.shape, y.shape
                )),
                (a, b) => Err(format!("dimension mismatch: {a} * {b}")),
            },
        }
    }

    fn call(&mut self, name: &str, args: Vec<Value>) -> Result<Value, Fail> {
        let arity = match name {
            "atan2" | "cross" | "dot" | "solve" => 2,
            _ => 1,
        };
        if args.len() != arity {
            let s = if arity == 1 { "" } else { "s" };
            return Err(format!("`{name}` takes {arity} argument{s}, found {}", args.len()));
        }
        let g = &mut self.g;
        Ok(match name {
            "sin" | "cos" | "tan" | "asin" | "acos" | "sqrt" | "abs" => {
                let a = scalar_of(&args[0], name)?;
                Value::scalar(match name {
                    "sin" => g.sin(a),
                    "cos" => g.cos(a),
                    "tan" => g.tan(a),
                    "asin" => g.asin(a),
                    "acos" => g.acos(a),
                    "sqrt" => g.sqrt(a),
                    _ => g.abs(a),
                })
            }
            "atan2" => {
                let (y, x) = (scalar_of(&args[0], name)?, scalar_of(&args[1], name)?);
                Value::scalar(g.atan2(y, x))
            }
            "cross" => {
                let (a, b) = (vec3_of(&args[0])?, vec3_of(&args[1])?);
                let c = Algebra { g }.cross([a[0], a[1], a[2]], [b[0], b[1], b[2]]);
                Value::vector(c.to_vec())
            }
            "dot" => {
                let (Shape::Vector(n), Shape::Vector(m)) = (args[0].shape, args[1].shape) else {
                    return Err(format!(
                        "`dot` takes two vectors, found {} and {}",
                        args[0].shape, args[1].shape
                    ));
                };
                if n != m {
                    return Err(format!("dimension mismatch: dot of a {n}-vector and a {m}-vector"));
                }
                let mut acc = g.constant(0.0);
                for (&a, &b) in args[0].nodes.iter().zip(&args[1].nodes) {
                    let p = g.mul(a, b);
                    acc = g.add(acc, p);
                }
                Value::scalar(acc)
            }
            "ddt" => {
                let mut nodes = Vec::with_capacity(args[0].nodes.len());
                for &n in &args[0].nodes {
                    nodes.push(g.time_derivative(n).map_err(|key| {
                        let what = match key {
                            InputKey::State(grp, _) => grp.name(),
                            InputKey::Param(_) => "a parameter",
                        };
                        let what = if what.is_empty() { "a declared input" } else { what };
                        format!("`ddt`: the expression depends on `{what}`, whose rate is not an input")
                    })?);
                }
                Value { shape: args[0].shape, nodes }
            }
            "transpose" => match args[0].shape {
                Shape::Matrix(r, c) => Value::matrix(c, r, Self::transpose(&args[0].nodes, r, c)),
                s => return Err(format!("`transpose` takes a matrix, found {s}")),
            },
            "ldl_pivots" => match args[0].shape {
                Shape::Matrix(r, c) if r == c => Value::vector(ldl(g, &args[0].nodes, r).2),
                s => return Err(format!("`ldl_pivots` takes a square matrix, found {s}")),
            },
            "solve" => {
                let (Shape::Matrix(r, c), Shape::Vector(n)) = (args[0].shape, args[1].shape) else {
                    return Err(format!(
                        "`solve(M, b)` takes a square matrix and a vector, found {} and {}",
                        args[0].shape, args[1].shape
                    ));
                };
                if r != c || c != n {
                    return Err(format!(
                        "dimension mismatch: solve with {} and {}",
                        args[0].shape, args[1].shape
                    ));
                }
                Value::vector(solve_symmetric(g, &args[0].nodes, &args[1].nodes, n))
            }
            _ => unreachable!("every name in FUNCTIONS is handled"),
        })
    }
}

/// The unrolled LDLᵀ factorisation of symmetric M (lower triangle read): the unit lower
/// factor L (row-major), the pivots' reciprocals and the pivots D.
fn ldl(g: &mut Graph, m: &[NodeId], n: usize) -> (Vec<NodeId>, Vec<NodeId>, Vec<NodeId>) {
    let mut l = vec![g.constant(0.0); n * n];
    let mut dinv = Vec::with_capacity(n);
    let mut d = Vec::with_capacity(n);
    let one = g.constant(1.0);
    for j in 0..n {
        let mut djj = m[j * n + j];
        for k in 0..j {
            let t = g.mul(l[j * n + k], l[j * n + k]);
            let t = g.mul(t, d[k]);
            djj = g.sub(djj, t);
        }
        d.push(djj);
        dinv.push(g.div(one, djj));
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                let t = g.mul(l[i * n + k], l[j * n + k]);
                let t = g.mul(t, d[k]);
                s = g.sub(s, t);
            }
            l[i * n + j] = g.mul(s, dinv[j]);
        }
    }
    (l, dinv, d)
}

/// Solves M x = b for symmetric positive definite M by an unrolled LDLᵀ factorisation, reading
/// M's lower triangle. Entries that are constant zero fold away, so block structure in M gives a
/// block solve without being special-cased.
fn solve_symmetric(g: &mut Graph, m: &[NodeId], b: &[NodeId], n: usize) -> Vec<NodeId> {
    let (l, dinv, _) = ldl(g, m, n);
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            let t = g.mul(l[i * n + k], y[k]);
            y[i] = g.sub(y[i], t);
        }
    }
    let mut x: Vec<NodeId> = (0..n).map(|i| g.mul(y[i], dinv[i])).collect();
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = g.mul(l[k * n + i], x[k]);
            x[i] = g.sub(x[i], t);
        }
    }
    x
}

fn scalar_of(v: &Value, f: &str) -> Result<NodeId, Fail> {
    match v.shape {
        Shape::Scalar => Ok(v.nodes[0]),
        s => Err(format!("`{f}` takes a scalar, found {s}")),
    }
}

fn vec3_of(v: &Value) -> Result<&[NodeId], Fail> {
    match v.shape {
        Shape::Vector(3) => Ok(&v.nodes),
        s => Err(format!("`cross` takes 3-vectors, found {s}")),
    }
}

/// `[a, b, c]` of scalars is a vector; a list of equal-length vectors is a matrix (its rows).
fn stack_values(vals: Vec<Value>) -> Result<Value, Fail> {
    let Some(first) = vals.first() else {
        return Err("an empty list is not a value".into());
    };
    match first.shape {
        Shape::Scalar => {
            if let Some(bad) = vals.iter().find(|v| v.shape != Shape::Scalar) {
                return Err(format!(
                    "matrix of the wrong shape: a vector's entries must be scalars, found {}",
                    bad.shape
                ));
            }
            Ok(Value::vector(vals.into_iter().map(|v| v.nodes[0]).collect()))
        }
        Shape::Vector(n) => {
            if let Some((i, bad)) = vals.iter().enumerate().find(|(_, v)| v.shape != Shape::Vector(n)) {
                return Err(format!(
                    "matrix of the wrong shape: row 1 is {}, row {} is {}",
                    Shape::Vector(n),
                    i + 1,
                    bad.shape
                ));
            }
            let rows = vals.len();
            Ok(Value::matrix(rows, n, vals.into_iter().flat_map(|v| v.nodes).collect()))
        }
        Shape::Matrix(..) => Err("matrix of the wrong shape: a list of matrices is not a value".into()),
    }
}
