//! The formula language's functions, each written once: name, arity, what its arguments must
//! be, and how it lowers.

use super::Value;
use crate::formula::{DimOp, FormulaError, Shape};
use crate::interface::InputKey;
use crate::interface::group_name;
use crate::mechanics::Graph;
use crate::mechanics::linalg::{Algebra, ldl, solve_symmetric, transpose};
use crate::spec::Base;

/// How a function lowers.
pub(crate) enum Lowering {
    /// From its arguments' values.
    Values(fn(&mut Graph, Base, &[Value]) -> Result<Value, FormulaError>),
    /// `powi(x, n)`: the exponent is an integer literal, read from the syntax.
    Powi,
}

/// One function of the formula language.
pub(crate) struct Function {
    /// Its name.
    pub name: &'static str,
    /// How many arguments it takes.
    pub arity: usize,
    /// What they are, where the name does not say.
    pub usage: Option<&'static str>,
    /// How it lowers.
    pub lowering: Lowering,
}

macro_rules! scalar_fn {
    ($name:literal, $method:ident) => {
        Function {
            name: $name,
            arity: 1,
            usage: None,
            lowering: Lowering::Values(|g, _, a| Ok(Value::scalar(g.$method(scalar($name, &a[0])?)))),
        }
    };
}

/// Every function, in the order docs/spec.md lists them.
pub(crate) const FUNCTIONS: &[Function] = &[
    scalar_fn!("sin", sin),
    scalar_fn!("cos", cos),
    scalar_fn!("tan", tan),
    scalar_fn!("asin", asin),
    scalar_fn!("acos", acos),
    Function {
        name: "atan2",
        arity: 2,
        usage: Some("y, x"),
        lowering: Lowering::Values(|g, _, a| {
            let (y, x) = (scalar("atan2", &a[0])?, scalar("atan2", &a[1])?);
            Ok(Value::scalar(g.atan2(y, x)))
        }),
    },
    scalar_fn!("sqrt", sqrt),
    scalar_fn!("abs", abs),
    scalar_fn!("tanh", tanh),
    scalar_fn!("sign", sign),
    Function { name: "powi", arity: 2, usage: Some("base, integer exponent"), lowering: Lowering::Powi },
    Function { name: "cross", arity: 2, usage: None, lowering: Lowering::Values(cross) },
    Function { name: "dot", arity: 2, usage: None, lowering: Lowering::Values(dot) },
    Function { name: "concat", arity: 2, usage: Some("two vectors"), lowering: Lowering::Values(concat) },
    Function { name: "transpose", arity: 1, usage: None, lowering: Lowering::Values(transpose_fn) },
    Function { name: "solve", arity: 2, usage: Some("M, b"), lowering: Lowering::Values(solve) },
    Function { name: "ldl_pivots", arity: 1, usage: None, lowering: Lowering::Values(ldl_pivots) },
    Function { name: "ddt", arity: 1, usage: None, lowering: Lowering::Values(ddt) },
    Function {
        name: "jacobian",
        arity: 2,
        usage: Some("f, a vector of inputs such as q"),
        lowering: Lowering::Values(jacobian),
    },
];

/// The function called `name`.
pub(crate) fn function(name: &str) -> Option<&'static Function> {
    FUNCTIONS.iter().find(|f| f.name == name)
}

/// The single node of a scalar argument.
pub(crate) fn scalar(function: &'static str, v: &Value) -> Result<crate::ir::NodeId, FormulaError> {
    match v.shape {
        Shape::Scalar => Ok(v.nodes[0]),
        s => Err(FormulaError::Argument { function, expected: "a scalar", found: vec![s] }),
    }
}

fn cross(g: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    let v3 = |v: &Value| match v.shape {
        Shape::Vector(3) => Ok([v.nodes[0], v.nodes[1], v.nodes[2]]),
        s => Err(FormulaError::Argument { function: "cross", expected: "3-vectors", found: vec![s] }),
    };
    let (x, y) = (v3(&a[0])?, v3(&a[1])?);
    Ok(Value::vector(Algebra { g }.cross(x, y).to_vec()))
}

fn dot(g: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    let (Shape::Vector(n), Shape::Vector(m)) = (a[0].shape, a[1].shape) else {
        return Err(FormulaError::Argument {
            function: "dot",
            expected: "two vectors",
            found: vec![a[0].shape, a[1].shape],
        });
    };
    if n != m {
        return Err(FormulaError::Dimension { op: DimOp::Dot, left: a[0].shape, right: a[1].shape });
    }
    let mut acc = g.constant(0.0);
    for (&x, &y) in a[0].nodes.iter().zip(&a[1].nodes) {
        let p = g.mul(x, y);
        acc = g.add(acc, p);
    }
    Ok(Value::scalar(acc))
}

/// `concat(a, b)`: the vector of a's entries then b's (a wrench from a force and a moment).
fn concat(_: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    match (a[0].shape, a[1].shape) {
        (Shape::Vector(_), Shape::Vector(_)) => {
            Ok(Value::vector(a[0].nodes.iter().chain(&a[1].nodes).copied().collect()))
        }
        (x, y) => {
            Err(FormulaError::Argument { function: "concat", expected: "two vectors", found: vec![x, y] })
        }
    }
}

fn transpose_fn(_: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    match a[0].shape {
        Shape::Matrix(r, c) => Ok(Value::matrix(c, r, transpose(&a[0].nodes, r, c))),
        s => Err(FormulaError::Argument { function: "transpose", expected: "a matrix", found: vec![s] }),
    }
}

fn solve(g: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    let (Shape::Matrix(r, c), Shape::Vector(n)) = (a[0].shape, a[1].shape) else {
        return Err(FormulaError::Argument {
            function: "solve",
            expected: "a square matrix and a vector",
            found: vec![a[0].shape, a[1].shape],
        });
    };
    if r != c || c != n {
        return Err(FormulaError::Dimension { op: DimOp::Solve, left: a[0].shape, right: a[1].shape });
    }
    Ok(Value::vector(solve_symmetric(g, &a[0].nodes, &a[1].nodes, n)))
}

fn ldl_pivots(g: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    match a[0].shape {
        Shape::Matrix(r, c) if r == c => Ok(Value::vector(ldl(g, &a[0].nodes, r).2)),
        s => Err(FormulaError::Argument {
            function: "ldl_pivots",
            expected: "a square matrix",
            found: vec![s],
        }),
    }
}

/// `jacobian(f, x)`: ∂f/∂x, every other input held; row i, column j is ∂f_i/∂x_j (a gradient
/// for a scalar f). Each entry of x must be an input (`q`, `concat(omega0, alpha0)`, …).
fn jacobian(g: &mut Graph, _: Base, a: &[Value]) -> Result<Value, FormulaError> {
    let bad = || FormulaError::Argument {
        function: "jacobian",
        expected: "a scalar or vector and a vector of inputs",
        found: vec![a[0].shape, a[1].shape],
    };
    let (Shape::Vector(m), Shape::Scalar | Shape::Vector(_)) = (a[1].shape, a[0].shape) else {
        return Err(bad());
    };
    let mut keys = Vec::with_capacity(m);
    for &x in &a[1].nodes {
        let crate::ir::Node::Input(k) = g.node(x) else { return Err(bad()) };
        keys.push(g.inputs()[k as usize]);
    }
    let cols: Vec<Vec<crate::ir::NodeId>> = keys.iter().map(|&k| g.partial(&a[0].nodes, k)).collect();
    let rows = a[0].nodes.len();
    let nodes = (0..rows).flat_map(|i| cols.iter().map(move |c| c[i])).collect();
    Ok(match a[0].shape {
        Shape::Scalar => Value::vector(nodes),
        _ => Value::matrix(rows, m, nodes),
    })
}

fn ddt(g: &mut Graph, base: Base, a: &[Value]) -> Result<Value, FormulaError> {
    let mut nodes = Vec::with_capacity(a[0].nodes.len());
    for &n in &a[0].nodes {
        nodes.push(g.time_derivative(n, &crate::mechanics::rate_on(base)).map_err(|key| {
            let input = match key {
                InputKey::State(grp, _) => group_name(grp, base).unwrap_or("a declared input"),
                InputKey::Param(_) => "a parameter",
            };
            FormulaError::NoRate { input: input.to_string() }
        })?);
    }
    Ok(Value { shape: a[0].shape, nodes })
}
