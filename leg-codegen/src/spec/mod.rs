//! The typed form of a leg spec: parameters, the body and its declared options, the kinematic
//! chain, and the formula sections.
//!
//! The schema is documented for users in `docs/spec.md`; this module defines it: [`read`]
//! builds a [`Spec`] from YAML (schema errors), [`validate`] holds the physics rules it applies
//! on the way (masses, inertias, rotations), and [`write`](mod@write) is the one writer, whose text
//! `read` reads back to the same spec.

use crate::error::Loc;
use crate::formula::{Ast, FormulaError, Span};
use std::path::PathBuf;

pub mod read;
pub mod validate;
pub mod vehicle;
pub mod write;
pub(crate) mod yaml;

/// A whole spec, as read from one YAML file.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The file it came from (for messages).
    pub path: PathBuf,
    /// The kernel's name (a Rust identifier).
    pub name: String,
    /// Free text describing the leg.
    pub description: Option<String>,
    /// Named link parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// The formulas of parameters that kinematic quantities are written as (`pi / 2`,
    /// `-0.5 * hip_angle`), by [`Quantity::Expr`] index.
    pub expressions: Vec<Ast>,
    /// The body: its base kind and attitude form, gravity, and the shoulder's position.
    pub body: Body,
    /// The serial chain, from the shoulder to the foot.
    pub links: Vec<Link>,
    /// Inputs the spec declares beyond the built-in state (for example an IK target).
    pub inputs: Vec<InputDecl>,
    /// Named intermediate formulas.
    pub definitions: Vec<Definition>,
    /// Named formula outputs: each becomes a kernel function.
    pub outputs: Vec<Definition>,
}

/// A named scalar parameter with its value and unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The name formulas use (`L1`, `x_C2`, `I2_11`).
    pub name: String,
    /// The value, in SI units.
    pub value: f64,
    /// The unit, as written (documentation only).
    pub unit: Option<String>,
    /// What the parameter is.
    pub doc: Option<String>,
    /// Where it is defined.
    pub loc: Loc,
    /// Where its value is written (the scalar a located edit replaces).
    pub value_loc: Loc,
}

/// A number in the kinematic section: a literal, a (possibly negated) parameter, or a formula
/// of parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// A literal value.
    Number(f64),
    /// A parameter, by index into [`Spec::parameters`], negated when `negate`.
    Param {
        /// Index into [`Spec::parameters`].
        index: usize,
        /// Whether the value is negated (`-L1`).
        negate: bool,
    },
    /// A formula of parameters and numbers (the formula language's arithmetic and functions,
    /// and `pi`), by index into [`Spec::expressions`].
    Expr(u32),
}

/// How a link is turned, relative to the previous link, at q_i = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rotation {
    /// A_{i,i-1}(0) itself: rows are this link's unit vectors in the previous frame (numbers).
    Matrix([[f64; 3]; 3]),
    /// URDF's `rpy` of the joint origin: this link's frame is the previous one turned by
    /// Rz(yaw)·Ry(pitch)·Rx(roll) (fixed axes), so A_{i,i-1}(0) is that matrix's transpose.
    Rpy([Quantity; 3]),
}

/// What the leg is mounted on: a declared option that shapes every kernel signature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Base {
    /// A body that moves (the paper's walking vehicle): kernels take the body's attitude and
    /// motion, in the given form.
    Moving(Attitude),
    /// A fixed base (a test stand, a leg on a rig, an arm): the base frame is the world, gravity
    /// is constant in it, and kernels take no body inputs at all.
    Fixed,
}

impl Default for Base {
    fn default() -> Self {
        Base::Moving(Attitude::Euler321)
    }
}

/// How a moving-base kernel is handed the body's attitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Attitude {
    /// Euler 3-2-1 angles [φ, θ, ψ] of eq 11 (the paper's; the kernel computes their sines and
    /// cosines). Also gives the Euler-rate outputs of eq 12.
    #[default]
    Euler321,
    /// A unit quaternion (w, x, y, z), the body's orientation in the world (body → world).
    Quaternion,
    /// A rotation matrix, the body's orientation in the world: body components → world
    /// components (its columns are the body's axes in the world).
    RotationMatrix,
    /// Only the direction of gravity, a unit vector in body components; gravity is that times
    /// the spec's |g|. Kernels needing the whole rotation are not available.
    Down,
}

impl Attitude {
    /// Every form, in documentation order.
    pub const ALL: [Attitude; 4] =
        [Attitude::Euler321, Attitude::Quaternion, Attitude::RotationMatrix, Attitude::Down];

    /// The spec's and the macro's name of the form.
    pub fn name(self) -> &'static str {
        match self {
            Attitude::Euler321 => "euler_321",
            Attitude::Quaternion => "quaternion",
            Attitude::RotationMatrix => "rotation_matrix",
            Attitude::Down => "down",
        }
    }

    /// The form with this name.
    pub fn from_name(name: &str) -> Option<Attitude> {
        Attitude::ALL.into_iter().find(|a| a.name() == name)
    }
}

/// Gravity, as the spec writes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gravity {
    /// The paper's convention: g along the world's third axis E3, which points down.
    Down(Quantity),
    /// The gravitational acceleration in world components (the base frame at identity attitude):
    /// a z-up robot writes `[0, 0, -9.81]`.
    Vector([Quantity; 3]),
}

/// The body the leg is attached to.
#[derive(Debug, Clone)]
pub struct Body {
    /// Gravity.
    pub gravity: Gravity,
    /// X0: the shoulder joint relative to the body frame's origin, body components (`shoulder`,
    /// or the first link's `origin.xyz`).
    pub shoulder: [Quantity; 3],
    /// The base the spec declares (a kernel may be generated for another:
    /// [`crate::Options::base`]).
    pub base: Base,
}

/// One link with the revolute joint at its proximal end.
#[derive(Debug, Clone)]
pub struct Link {
    /// A name for documentation (`hip`, `knee`).
    pub name: String,
    /// How the link is turned relative to the previous one at q_i = 0.
    pub rotation: Rotation,
    /// The joint axis in this link's frame (unit length).
    pub axis: [f64; 3],
    /// The next joint (or, for the last link, the foot tip), in this link's frame: the link's
    /// `tip`, or the next link's `origin.xyz`.
    pub tip: [Quantity; 3],
    /// The centre of mass, from this link's joint, in this link's frame.
    pub com: [Quantity; 3],
    /// The mass.
    pub mass: Quantity,
    /// The inertia tensor about the centre of mass, in this link's frame.
    pub inertia: [[Quantity; 3]; 3],
    /// Why the inertia is taken although it is not a rigid body's (a URDF's, imported as it
    /// is): `None` for every inertia that is physically consistent.
    pub inertia_accepted: Option<String>,
    /// A torsion spring and damper in this joint, if any.
    pub spring: Option<Spring>,
    /// The joint's drive (gearbox, motor rotor, friction), if declared.
    pub actuator: Option<Actuator>,
    /// The joint's range of motion [lower, upper], rad (unbounded when absent).
    pub limits: Option<[Quantity; 2]>,
    /// Where the link is defined.
    pub loc: Loc,
}

/// A kernel input declared by the spec.
#[derive(Debug, Clone, PartialEq)]
pub struct InputDecl {
    /// The argument and formula name.
    pub name: String,
    /// 1 for a scalar, n for an n-vector.
    pub size: usize,
    /// What it is, with its unit.
    pub doc: Option<String>,
    /// Where it is declared.
    pub loc: Loc,
}

/// A torsion spring with a viscous damper acting in a joint.
#[derive(Debug, Clone)]
pub struct Spring {
    /// Stiffness, N·m/rad.
    pub stiffness: Quantity,
    /// The joint angle at which the spring is relaxed, rad.
    pub rest_angle: Quantity,
    /// Damping, N·m·s/rad.
    pub damping: Quantity,
}

/// A joint's drive: a motor whose rotor turns N times the joint through a gearbox, and the
/// joint's friction (docs/spec.md, "Actuators").
#[derive(Debug, Clone)]
pub struct Actuator {
    /// N: the motor's angle is N q (1 for a direct drive; negative when it turns the other way).
    pub gear_ratio: Quantity,
    /// The rotor's inertia, as written.
    pub inertia: RotorInertia,
    /// The rotor's spin axis in the parent link's frame (the body's for the first joint), unit;
    /// `None`: the joint's axis. Only the full rotor model reads it.
    pub rotor_axis: Option<[f64; 3]>,
    /// How the rotor enters the dynamics.
    pub rotor_model: RotorModel,
    /// Viscous friction b, N·m·s/rad (joint side).
    pub viscous: Quantity,
    /// Coulomb friction f_c, N·m (joint side).
    pub coulomb: Quantity,
    /// The law of the Coulomb friction.
    pub coulomb_law: CoulombLaw,
    /// The motor's torque constant k_t, N·m/A (motor side), for the motor-side outputs.
    pub torque_constant: Option<Quantity>,
}

/// A rotor's inertia, as a spec gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RotorInertia {
    /// No rotor inertia (friction only).
    None,
    /// The rotor's inertia about its spin axis, kg·m² (motor side): the joint sees N² times it.
    Rotor(Quantity),
    /// The inertia already reflected to the joint, kg·m² (Pinocchio's and MuJoCo's `armature`).
    Armature(Quantity),
}

/// How a rotor enters the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotorModel {
    /// H gains N² I_rotor on the joint's diagonal and nothing else (Pinocchio's and MuJoCo's
    /// armature).
    #[default]
    Reflected,
    /// The rotor is a body on the parent link spinning at N q̇ relative to it: its gyroscopic
    /// coupling with the parent's rotation enters H, the velocity terms and the body's.
    Full,
}

/// The law of Coulomb friction: f_c times a function of q̇.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoulombLaw {
    /// f_c sign(q̇): 0 at q̇ = 0, its derivative 0 elsewhere.
    Sign,
    /// f_c tanh(q̇ / ε), smooth; ε in rad/s.
    Tanh(Quantity),
}

/// A named formula: a definition or an output.
#[derive(Debug, Clone)]
pub struct Definition {
    /// Its name.
    pub name: String,
    /// The paper's equation it comes from, if any (`"21"`).
    pub eq: Option<String>,
    /// What it is.
    pub doc: Option<String>,
    /// The formula, or a nested list of formulas for a vector or matrix.
    pub value: FormulaValue,
    /// Why `check` may pass without a reference for this output (`unchecked: "..."`).
    pub unchecked: Option<String>,
    /// Where the name is defined.
    pub loc: Loc,
}

/// A formula or a list of them.
#[derive(Debug, Clone)]
pub enum FormulaValue {
    /// One formula, whose own value may be a scalar, vector or matrix.
    Expr(Formula),
    /// A YAML list: a vector of scalars, or (nested) the rows of a matrix.
    List(Vec<FormulaValue>, Loc),
}

/// The text of a formula, its position and its parsed form.
#[derive(Debug, Clone)]
pub struct Formula {
    /// The text as written.
    pub text: String,
    /// Where the text starts in the YAML file.
    pub loc: Loc,
    /// The parsed expression.
    pub ast: Ast,
    /// Where runs of the text stand in the file: (first char, one past the last, file
    /// position of the first), so that a node's [`Span`] maps back to a line and column.
    pub runs: Vec<(u32, u32, Loc)>,
}

impl Formula {
    /// A formula whose text does not come from a file (design studies, tests): every node is
    /// placed at `loc`.
    pub fn new(text: &str, loc: Loc) -> Result<Formula, FormulaError> {
        let ast = crate::formula::parse_formula(text)?;
        Ok(Formula { text: text.to_string(), loc, ast, runs: Vec::new() })
    }

    /// The file position of the node at `span` (the formula's start when unknown).
    pub fn loc_of(&self, span: Span) -> Loc {
        self.runs
            .iter()
            .find(|(start, end, _)| (*start..*end).contains(&span.start))
            .map_or(self.loc, |(start, _, at)| Loc { line: at.line, col: at.col + span.start - start })
    }
}

impl Quantity {
    /// Its value, given the spec's parameters and expressions.
    pub fn value(&self, parameters: &[Parameter], expressions: &[Ast]) -> f64 {
        match *self {
            Quantity::Number(v) => v,
            Quantity::Param { index, negate } => {
                let v = parameters[index].value;
                if negate { -v } else { v }
            }
            Quantity::Expr(i) => constant(&expressions[i as usize], parameters).unwrap_or(f64::NAN),
        }
    }
}

/// The value of a formula of parameters and numbers (a kinematic quantity written as a
/// formula), with `libm`, as the simplifier folds a baked kernel's constants. The kernels build the same
/// formula into their graph ([`crate::mechanics::kinematics::quantity`]): baked, it folds to
/// this number.
pub fn constant(ast: &Ast, parameters: &[Parameter]) -> Result<f64, FormulaError> {
    crate::formula::fold(ast, &mut Numbers(parameters))
}

/// Formulas of parameters folded into numbers, with `libm`.
struct Numbers<'a>(&'a [Parameter]);

impl crate::formula::Scalars for Numbers<'_> {
    type Value = f64;

    fn number(&mut self, v: f64) -> f64 {
        v
    }

    fn name(&mut self, n: &str) -> Result<f64, FormulaError> {
        if n == "pi" {
            return Ok(std::f64::consts::PI);
        }
        match self.0.iter().find(|p| p.name == n) {
            Some(p) => Ok(p.value),
            None => {
                let names = self.0.iter().map(|p| p.name.as_str()).chain(["pi"]);
                let suggestion = crate::error::nearest(n, names).map(String::from);
                Err(FormulaError::UnknownName { name: n.to_string(), suggestion })
            }
        }
    }

    fn neg(&mut self, a: f64) -> f64 {
        -a
    }

    fn binary(&mut self, op: crate::formula::BinOp, x: f64, y: f64) -> f64 {
        use crate::formula::BinOp;
        match op {
            BinOp::Add => x + y,
            BinOp::Sub => x - y,
            BinOp::Mul => x * y,
            BinOp::Div => x / y,
        }
    }

    fn call(&mut self, name: &str, args: &[f64]) -> Option<f64> {
        Some(match (name, args) {
            ("sin", [x]) => libm::sin(*x),
            ("cos", [x]) => libm::cos(*x),
            ("tan", [x]) => libm::tan(*x),
            ("asin", [x]) => libm::asin(*x),
            ("acos", [x]) => libm::acos(*x),
            ("sqrt", [x]) => libm::sqrt(*x),
            ("abs", [x]) => libm::fabs(*x),
            ("tanh", [x]) => libm::tanh(*x),
            ("sign", [x]) => crate::ir::build::sign(*x),
            ("atan2", [y, x]) => libm::atan2(*y, *x),
            _ => return None,
        })
    }
}

/// Rz(yaw)·Ry(pitch)·Rx(roll): the frame URDF's `rpy` turns to, its axes as columns.
pub(crate) fn rpy_matrix([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr, sp, cp, sy, cy) =
        (libm::sin(r), libm::cos(r), libm::sin(p), libm::cos(p), libm::sin(y), libm::cos(y));
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

impl Spec {
    /// The numeric value of a kinematic quantity.
    pub fn value(&self, q: &Quantity) -> f64 {
        q.value(&self.parameters, &self.expressions)
    }

    /// A_{i,i-1}(0) of a link, as numbers.
    pub fn rotation(&self, link: &Link) -> [[f64; 3]; 3] {
        match link.rotation {
            Rotation::Matrix(m) => m,
            Rotation::Rpy(rpy) => {
                let r = rpy_matrix(rpy.map(|q| self.value(&q)));
                std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]))
            }
        }
    }

    /// The values of a 3-vector of quantities.
    pub fn vector(&self, v: &[Quantity; 3]) -> [f64; 3] {
        v.map(|q| self.value(&q))
    }

    /// Gravity in world components (the base frame at identity attitude), m/s².
    pub fn gravity(&self) -> [f64; 3] {
        match &self.body.gravity {
            Gravity::Down(g) => [0.0, 0.0, self.value(g)],
            Gravity::Vector(v) => self.vector(v),
        }
    }

    /// Whether any joint declares an `actuator` (the paper form models none).
    pub fn has_actuators(&self) -> bool {
        self.links.iter().any(|l| l.actuator.is_some())
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The spec's total moving mass (the links'), kg.
    pub fn leg_mass(&self) -> f64 {
        self.links.iter().map(|l| self.value(&l.mass)).sum()
    }

    /// A copy with the formula of definition or output `name` replaced by `text` (for design
    /// studies, and to measure a printed formula of the paper against the corrected one).
    pub fn with_formula(&self, name: &str, text: &str) -> Result<Spec, FormulaError> {
        let mut s = self.clone();
        let d = s
            .definitions
            .iter_mut()
            .chain(s.outputs.iter_mut())
            .find(|d| d.name == name)
            .ok_or_else(|| FormulaError::UnknownName { name: name.to_string(), suggestion: None })?;
        d.value = FormulaValue::Expr(Formula::new(text, d.loc)?);
        Ok(s)
    }

    /// A copy with one parameter changed (for design studies and tests).
    pub fn with_parameter(&self, name: &str, value: f64) -> Option<Spec> {
        let mut s = self.clone();
        s.parameters.iter_mut().find(|p| p.name == name)?.value = value;
        Some(s)
    }
}
