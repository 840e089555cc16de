//! The typed form of a leg spec: parameters, kinematics and formula sections.
//!
//! The schema is documented for users in `docs/spec.md`; this module is its single definition.

use crate::error::Loc;
use std::path::PathBuf;

pub mod read;
mod yaml;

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
    /// The body: gravity and the shoulder's position.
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
}

/// A number in the kinematic section: a literal or a (possibly negated) parameter.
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
}

/// The moving body the leg is attached to.
#[derive(Debug, Clone)]
pub struct Body {
    /// Gravitational acceleration, along the inertial E3 axis (down).
    pub gravity: Quantity,
    /// X0: the shoulder joint relative to the body's centre of mass, body components.
    pub shoulder: [Quantity; 3],
}

/// One link with the revolute joint at its proximal end.
#[derive(Debug, Clone)]
pub struct Link {
    /// A name for documentation (`hip`, `knee`).
    pub name: String,
    /// A_{i,i-1} at q_i = 0: rows are this link's unit vectors in the previous frame.
    pub rotation: [[f64; 3]; 3],
    /// The joint axis in this link's frame (unit length).
    pub axis: [f64; 3],
    /// The next joint (or, for the last link, the foot tip), in this link's frame.
    pub tip: [Quantity; 3],
    /// The centre of mass, from this link's joint, in this link's frame.
    pub com: [Quantity; 3],
    /// The mass.
    pub mass: Quantity,
    /// The inertia tensor about the centre of mass, in this link's frame.
    pub inertia: [[Quantity; 3]; 3],
    /// A torsion spring and damper in this joint, if any.
    pub spring: Option<Spring>,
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
    /// 1 for a scalar (passed by value), n for an `&[T; n]` array.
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
}

/// The syntax of a formula (a small subset of Rust expressions).
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number literal.
    Num(f64),
    /// A name: a parameter, input, built-in or definition.
    Var(String),
    /// Unary minus.
    Neg(Box<Ast>),
    /// A binary operation.
    Bin(BinOp, Box<Ast>, Box<Ast>),
    /// A function call (`sin(x)`, `cross(a, b)`; `x.powi(2)` is read as `powi(x, 2)`).
    Call(String, Vec<Ast>),
    /// A bracketed list: a vector, or with nested lists a matrix.
    List(Vec<Ast>),
}

/// The binary operators of the formula language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*` (scalar, scalar × vector or matrix, matrix × vector or matrix)
    Mul,
    /// `/` (by a scalar)
    Div,
}

/// Fully parenthesised Rust syntax that parses back to the same [`Ast`].
impl std::fmt::Display for Ast {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |f: &mut std::fmt::Formatter<'_>, items: &[Ast]| {
            for (i, a) in items.iter().enumerate() {
                if i > 0 {
                    write!(f, ", ")?;
                }
                write!(f, "{a}")?;
            }
            Ok(())
        };
        match self {
            // `{:?}` is the shortest text that reads back as the same f64.
            Ast::Num(v) if *v < 0.0 => write!(f, "(-{:?})", -v),
            Ast::Num(v) => write!(f, "{v:?}"),
            Ast::Var(n) => write!(f, "{n}"),
            Ast::Neg(a) => write!(f, "(-{a})"),
            Ast::Bin(op, a, b) => {
                let sym = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                };
                write!(f, "({a} {sym} {b})")
            }
            Ast::Call(name, args) => {
                write!(f, "{name}(")?;
                list(f, args)?;
                write!(f, ")")
            }
            Ast::List(items) => {
                write!(f, "[")?;
                list(f, items)?;
                write!(f, "]")
            }
        }
    }
}

impl Quantity {
    /// Its value, given the spec's parameters.
    pub fn value(&self, parameters: &[Parameter]) -> f64 {
        match *self {
            Quantity::Number(v) => v,
            Quantity::Param { index, negate } => {
                let v = parameters[index].value;
                if negate { -v } else { v }
            }
        }
    }
}

impl Spec {
    /// The numeric value of a kinematic quantity.
    pub fn value(&self, q: &Quantity) -> f64 {
        q.value(&self.parameters)
    }

    /// The values of a 3-vector of quantities.
    pub fn vector(&self, v: &[Quantity; 3]) -> [f64; 3] {
        [self.value(&v[0]), self.value(&v[1]), self.value(&v[2])]
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// A copy with the formula of definition or output `name` replaced by `text` (for design
    /// studies, and to measure a printed formula of the paper against the corrected one).
    pub fn with_formula(&self, name: &str, text: &str) -> Result<Spec, String> {
        let mut s = self.clone();
        let d = s
            .definitions
            .iter_mut()
            .chain(s.outputs.iter_mut())
            .find(|d| d.name == name)
            .ok_or_else(|| format!("no definition or output `{name}`"))?;
        let ast = crate::spec::read::parse_formula(text)?;
        d.value = FormulaValue::Expr(Formula { text: text.to_string(), loc: d.loc, ast });
        Ok(s)
    }

    /// A copy with one parameter changed (for design studies and tests).
    pub fn with_parameter(&self, name: &str, value: f64) -> Option<Spec> {
        let mut s = self.clone();
        s.parameters.iter_mut().find(|p| p.name == name)?.value = value;
        Some(s)
    }
}
