//! The symbolic kinematics of a spec: the body's attitude and gravity, and every link's frame,
//! position, axis and angular velocity, as typed graph nodes.
//!
//! Built once per kernel; the formula language's built-in names (A01, E3, e13, x2, Omega3, …)
//! are views of it, and the derivation reads it directly.

use super::linalg::{Algebra, M3, V3};
use super::rnea;
use crate::ParamMode;
use crate::interface::InputGroup;
use crate::interface::InputKey;
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::spec::{Attitude, Base, CoulombLaw, Gravity, Quantity, Rotation, RotorInertia, RotorModel, Spec};

/// The body: attitude, gravity and the shoulder.
#[derive(Debug, Clone)]
pub struct BodyNodes {
    /// A01 of eq 11: world components → body components (`None` when the attitude is only the
    /// direction of gravity).
    pub a01: Option<M3>,
    /// The world's third axis E3 in body components (A01's third column; `None` likewise).
    pub e3: Option<V3>,
    /// |g|, m/s².
    pub gravity: NodeId,
    /// Gravity's acceleration in body components.
    pub g_body: V3,
    /// X0: the shoulder from the body frame's origin, body components.
    pub shoulder: V3,
}

/// One link: its joint, frame, geometry and inertia.
#[derive(Debug, Clone)]
pub struct LinkNodes {
    /// A_{i,i-1}(q_i): the previous frame's components → this frame's.
    pub rotation: M3,
    /// A_{i,0}: body components → this frame's.
    pub to_link: M3,
    /// The joint axis, this frame.
    pub axis: V3,
    /// The next joint (or the foot tip), this frame.
    pub tip: V3,
    /// The centre of mass from the joint, this frame.
    pub com: V3,
    /// The mass.
    pub mass: NodeId,
    /// The inertia about the centre of mass, this frame.
    pub inertia: M3,
    /// x_i: the link's tip from its joint, body components.
    pub x: V3,
    /// x_Ci: the centre of mass from the joint, body components.
    pub xc: V3,
    /// z_i: the joint axis, body components.
    pub z: V3,
    /// Ω_i = q̇_i z_i (eqs 14, 16), body components.
    pub omega: V3,
    /// The joint's spring and damper (stiffness, rest angle, damping), if any.
    pub spring: Option<[NodeId; 3]>,
    /// The joint's drive, if declared.
    pub actuator: Option<ActuatorNodes>,
}

/// A joint's drive as nodes (docs/spec.md, "Actuators").
#[derive(Debug, Clone, Copy)]
pub struct ActuatorNodes {
    /// N: the motor turns N q.
    pub gear: NodeId,
    /// The rotor's inertia about its axis (motor side) in the full model; the reflected
    /// armature N² I_rotor (or the spec's `armature`) in the reflected one.
    pub inertia: NodeId,
    /// The full rotor model: the rotor spins on the parent link.
    pub full: bool,
    /// The rotor's spin axis in the parent link's frame (the body's for the first joint).
    pub rotor_axis: V3,
    /// Viscous friction b.
    pub viscous: NodeId,
    /// Coulomb friction f_c.
    pub coulomb: NodeId,
    /// ε of the tanh law; `None` for the sign law.
    pub epsilon: Option<NodeId>,
    /// k_t, when declared.
    pub torque_constant: Option<NodeId>,
}

impl ActuatorNodes {
    /// The torque friction takes from the joint at rate `qd`, as the drive must supply it:
    /// b q̇ + f_c sign(q̇), or f_c tanh(q̇/ε).
    pub fn friction(&self, g: &mut Graph, qd: NodeId) -> NodeId {
        let law = match self.epsilon {
            Some(eps) => {
                let u = g.div(qd, eps);
                g.tanh(u)
            }
            None => g.sign(qd),
        };
        let (v, c) = (g.mul(self.viscous, qd), g.mul(self.coulomb, law));
        g.add(v, c)
    }
}

/// The whole chain on its body.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// The body.
    pub body: BodyNodes,
    /// The links from the shoulder out.
    pub links: Vec<LinkNodes>,
}

/// A spec quantity as a node: a constant when baked, a parameter input (or a formula of
/// them) at run time.
pub fn quantity(g: &mut Graph, spec: &Spec, params: ParamMode, q: &Quantity) -> NodeId {
    match (*q, params) {
        (Quantity::Number(v), _) => g.constant(v),
        (Quantity::Param { .. } | Quantity::Expr(_), ParamMode::Baked) => g.constant(spec.value(q)),
        (Quantity::Param { index, negate }, ParamMode::Runtime) => {
            let p = g.input(InputKey::Param(index as u32));
            if negate { g.neg(p) } else { p }
        }
        (Quantity::Expr(i), ParamMode::Runtime) => expression(g, spec, &spec.expressions[i as usize]),
    }
}

/// A formula of parameters as nodes: the parameters inputs (the reader accepted it, so every
/// name is a parameter or `pi` and every call a scalar function).
fn expression(g: &mut Graph, spec: &Spec, ast: &crate::formula::Ast) -> NodeId {
    let mut nodes = Nodes { g, spec };
    crate::formula::fold(ast, &mut nodes).unwrap_or_else(|_| nodes.g.constant(f64::NAN))
}

/// Formulas of parameters folded into a kernel's graph.
struct Nodes<'a> {
    g: &'a mut Graph,
    spec: &'a Spec,
}

impl crate::formula::Scalars for Nodes<'_> {
    type Value = NodeId;

    fn number(&mut self, v: f64) -> NodeId {
        self.g.constant(v)
    }

    fn name(&mut self, n: &str) -> Result<NodeId, crate::formula::FormulaError> {
        Ok(match self.spec.parameters.iter().position(|p| p.name == n) {
            Some(i) => self.g.input(InputKey::Param(i as u32)),
            None => self.g.constant(std::f64::consts::PI),
        })
    }

    fn neg(&mut self, a: NodeId) -> NodeId {
        self.g.neg(a)
    }

    fn binary(&mut self, op: crate::formula::BinOp, x: NodeId, y: NodeId) -> NodeId {
        use crate::formula::BinOp;
        match op {
            BinOp::Add => self.g.add(x, y),
            BinOp::Sub => self.g.sub(x, y),
            BinOp::Mul => self.g.mul(x, y),
            BinOp::Div => self.g.div(x, y),
        }
    }

    fn call(&mut self, name: &str, args: &[NodeId]) -> Option<NodeId> {
        let g = &mut *self.g;
        Some(match (name, args) {
            ("sin", [x]) => g.sin(*x),
            ("cos", [x]) => g.cos(*x),
            ("tan", [x]) => g.tan(*x),
            ("asin", [x]) => g.asin(*x),
            ("acos", [x]) => g.acos(*x),
            ("sqrt", [x]) => g.sqrt(*x),
            ("abs", [x]) => g.abs(*x),
            ("tanh", [x]) => g.tanh(*x),
            ("sign", [x]) => g.sign(*x),
            ("atan2", [y, x]) => g.atan2(*y, *x),
            _ => return None,
        })
    }
}

/// A_{i,i-1}(0) as nodes: constants for a matrix; for URDF's rpy, the transpose of
/// Rz(yaw)·Ry(pitch)·Rx(roll), folded to constants when the angles are.
fn fixed_rotation(g: &mut Graph, spec: &Spec, params: ParamMode, rotation: &Rotation) -> M3 {
    match rotation {
        Rotation::Matrix(m) => Algebra { g }.constants(m),
        Rotation::Rpy(rpy) => {
            let [r, p, y] = rpy.map(|a| quantity(g, spec, params, &a));
            let (sr, cr, sp, cp, sy, cy) = (g.sin(r), g.cos(r), g.sin(p), g.cos(p), g.sin(y), g.cos(y));
            let mut m = |a: NodeId, b: NodeId| g.mul(a, b);
            let (cycp, sycp, cpsr, cpcr) = (m(cy, cp), m(sy, cp), m(cp, sr), m(cp, cr));
            let (cysp, sysp) = (m(cy, sp), m(sy, sp));
            let (cyspsr, syspsr, cyspcr, syspcr) = (m(cysp, sr), m(sysp, sr), m(cysp, cr), m(sysp, cr));
            let (sycr, sysr, cycr, cysr) = (m(sy, cr), m(sy, sr), m(cy, cr), m(cy, sr));
            let r01 = g.sub(cyspsr, sycr);
            let r02 = g.add(cyspcr, sysr);
            let r11 = g.add(syspsr, cycr);
            let r12 = g.sub(syspcr, cysr);
            let r20 = g.neg(sp);
            // A = Rᵀ: row i of A is column i of R.
            [cycp, sycp, r20, r01, r11, cpsr, r02, r12, cpcr]
        }
    }
}

/// The nodes of input group `group`, entries `0..len`.
pub fn inputs(g: &mut Graph, group: InputGroup, len: usize) -> Vec<NodeId> {
    (0..len).map(|i| g.input(InputKey::State(group, i as u8))).collect()
}

fn v3(v: &[NodeId]) -> V3 {
    [v[0], v[1], v[2]]
}

impl Kinematics {
    /// The kinematics of `spec`'s chain on `base`, parameters entering as `params`.
    pub fn build(g: &mut Graph, spec: &Spec, params: ParamMode, base: Base) -> Kinematics {
        Kinematics::build_at(g, spec, params, base, 0)
    }

    /// The same, its joints entries `first..` of the joint inputs (a leg of a vehicle).
    pub fn build_at(g: &mut Graph, spec: &Spec, params: ParamMode, base: Base, first: usize) -> Kinematics {
        let q = |g: &mut Graph, x: &Quantity| quantity(g, spec, params, x);
        let q3 = |g: &mut Graph, v: &[Quantity; 3]| v.map(|x| quantity(g, spec, params, &x));
        let (gravity, g_world) = match &spec.body.gravity {
            Gravity::Down(k) => {
                let k = q(g, k);
                let zero = g.constant(0.0);
                (k, [zero, zero, k])
            }
            Gravity::Vector(v) => {
                let v = q3(g, v);
                let mut al = Algebra { g };
                let n2 = al.dot(v, v);
                (g.sqrt(n2), v)
            }
        };
        let shoulder = q3(g, &spec.body.shoulder);
        let a01 = match base {
            Base::Fixed => {
                let mut al = Algebra { g };
                Some(al.constants(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
            }
            Base::Moving(Attitude::Euler321) => {
                // Eq 11: A01 = Rx(φ) Ry(θ) Rz(ψ), passive.
                let mut al = Algebra { g };
                let mut acc: Option<M3> = None;
                for (k, axis) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].into_iter().enumerate() {
                    let angle = al.g.input(InputKey::State(InputGroup::Attitude, k as u8));
                    let r = al.passive_rotation(axis, angle);
                    acc = Some(match acc {
                        None => r,
                        Some(prev) => al.matmul(&prev, &r),
                    });
                }
                acc
            }
            Base::Moving(Attitude::Quaternion) => {
                let [w, x, y, z] = [0, 1, 2, 3].map(|i| g.input(InputKey::State(InputGroup::Attitude, i)));
                Some(transposed(quaternion_matrix(g, [w, x, y, z])))
            }
            Base::Moving(Attitude::RotationMatrix) => {
                let r = inputs(g, InputGroup::Attitude, 9);
                Some(transposed(std::array::from_fn(|i| r[i])))
            }
            Base::Moving(Attitude::Down) => None,
        };
        let e3 = a01.map(|a| [a[2], a[5], a[8]]);
        let g_body = match (a01, base) {
            (Some(a), _) => Algebra { g }.mul(&a, g_world),
            (None, _) => {
                let down = inputs(g, InputGroup::Attitude, 3);
                Algebra { g }.scale(gravity, v3(&down))
            }
        };
        let body = BodyNodes { a01, e3, gravity, g_body, shoulder };

        // Eqs 13 and 15: A_{i,i-1}(q) = R_passive(axis_i, q_i) · A_{i,i-1}(0); A_{i,0} chains them.
        let mut links: Vec<LinkNodes> = Vec::with_capacity(spec.dof());
        for (idx, link) in spec.links.iter().enumerate() {
            let angle = g.input(InputKey::State(InputGroup::Q, (first + idx) as u8));
            let mut al = Algebra { g };
            let turn = al.passive_rotation(link.axis, angle);
            let fixed = fixed_rotation(g, spec, params, &link.rotation);
            let mut al = Algebra { g };
            let rotation = al.matmul(&turn, &fixed);
            let to_link = match links.last() {
                None => rotation,
                Some(prev) => al.matmul(&rotation, &prev.to_link),
            };
            let to_body = transposed(to_link);
            let tip = q3(g, &link.tip);
            let com = q3(g, &link.com);
            let axis = link.axis.map(|v| g.constant(v));
            let mut al = Algebra { g };
            let x = al.mul(&to_body, tip);
            let xc = al.mul(&to_body, com);
            let z = al.mul(&to_body, axis);
            let rate = al.g.input(InputKey::State(InputGroup::Qd, (first + idx) as u8));
            let omega = al.scale(rate, z);
            let inertia: M3 = std::array::from_fn(|i| q(g, &link.inertia[i / 3][i % 3]));
            let mass = q(g, &link.mass);
            let spring =
                link.spring.as_ref().map(|s| [s.stiffness, s.rest_angle, s.damping].map(|x| q(g, &x)));
            let actuator = link.actuator.as_ref().map(|a| {
                let gear = q(g, &a.gear_ratio);
                let full = a.rotor_model == RotorModel::Full;
                let inertia = match a.inertia {
                    RotorInertia::None => g.constant(0.0),
                    RotorInertia::Armature(v) => q(g, &v),
                    RotorInertia::Rotor(v) if full => q(g, &v),
                    RotorInertia::Rotor(v) => {
                        let (i, n2) = (q(g, &v), g.mul(gear, gear));
                        g.mul(n2, i)
                    }
                };
                // The joint's axis in the parent frame: A_{i,i-1}(0)ᵀ axis (turning about the
                // axis leaves it where it is).
                let rotor_axis = match a.rotor_axis {
                    Some(r) => r.map(|v| g.constant(v)),
                    None => Algebra { g }.mul_t(&fixed, axis),
                };
                ActuatorNodes {
                    gear,
                    inertia,
                    full,
                    rotor_axis,
                    viscous: q(g, &a.viscous),
                    coulomb: q(g, &a.coulomb),
                    epsilon: match a.coulomb_law {
                        CoulombLaw::Sign => None,
                        CoulombLaw::Tanh(e) => Some(q(g, &e)),
                    },
                    torque_constant: a.torque_constant.map(|k| q(g, &k)),
                }
            });
            links.push(LinkNodes {
                rotation,
                to_link,
                axis,
                tip,
                com,
                mass,
                inertia,
                x,
                xc,
                z,
                omega,
                spring,
                actuator,
            });
        }
        Kinematics { body, links }
    }

    /// The chain for the Newton–Euler recursion.
    pub fn chain(&self) -> rnea::Geometry<'_> {
        rnea::Geometry { links: &self.links, shoulder: self.body.shoulder }
    }

    /// A_{n,0}: body components → the foot (last link) frame's.
    pub fn foot_rotation(&self) -> M3 {
        self.links.last().map(|l| l.to_link).expect("a spec has at least one link")
    }
}

/// The rotation matrix of a unit quaternion (w, x, y, z): body → world components.
pub(crate) fn quaternion_matrix(g: &mut Graph, [w, x, y, z]: [NodeId; 4]) -> M3 {
    let two = g.constant(2.0);
    let one = g.constant(1.0);
    let mut p = |a: NodeId, b: NodeId| {
        let ab = g.mul(a, b);
        g.mul(two, ab)
    };
    let (xx, yy, zz) = (p(x, x), p(y, y), p(z, z));
    let (xy, xz, yz) = (p(x, y), p(x, z), p(y, z));
    let (wx, wy, wz) = (p(w, x), p(w, y), p(w, z));
    let diag = |g: &mut Graph, a: NodeId, b: NodeId| {
        let s = g.add(a, b);
        g.sub(one, s)
    };
    let (r00, r11, r22) = (diag(g, yy, zz), diag(g, xx, zz), diag(g, xx, yy));
    [r00, g.sub(xy, wz), g.add(xz, wy), g.add(xy, wz), r11, g.sub(yz, wx), g.sub(xz, wy), g.add(yz, wx), r22]
}

fn transposed(m: M3) -> M3 {
    [m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]]
}
