//! Lowering formulas: names resolved against the built-ins, parameters, declared inputs and
//! definitions; operators and functions applied with shape checks; every error recorded at the
//! offending node, and lowering carried on so that one run reports all of a spec's mistakes.

use super::Value;
use super::functions::{self, Lowering, function};
use super::names::Binding;
use crate::error::{Ctxt, Diagnostic, nearest};
use crate::formula::{Ast, AstKind, BinOp, DimOp, FormulaError, ListError, Shape};
use crate::interface::Group;
use crate::ir::Graph;
use crate::spec::{Base, Definition, Formula, FormulaValue};
use std::collections::{BTreeSet, HashMap};

/// The state of lowering one spec's formulas.
pub(crate) struct Lowerer<'s> {
    /// The graph everything is built in.
    pub g: Graph,
    /// The kernel's base (for `ddt`).
    pub base: Base,
    /// Built-ins, parameters and declared inputs.
    pub env: HashMap<String, Binding>,
    /// Built-in names this kernel lacks, with the reason.
    pub unavailable: HashMap<String, String>,
    defs: HashMap<&'s str, &'s Definition>,
    done: HashMap<String, Option<Value>>,
    stack: Vec<String>,
    groups: HashMap<String, BTreeSet<Group>>,
    /// Uses of names this kernel lacks, by the definition or output whose formula has them:
    /// errors only where a kept output needs that definition (see [`super::lower`]).
    pub unavailable_uses: Vec<(String, Diagnostic)>,
}

impl<'s> Lowerer<'s> {
    /// A lowerer over `defs` (the spec's definitions and outputs, which may refer to each other).
    pub fn new(
        g: Graph,
        base: Base,
        env: HashMap<String, Binding>,
        unavailable: HashMap<String, String>,
        defs: impl IntoIterator<Item = &'s Definition>,
    ) -> Self {
        let defs = defs.into_iter().map(|d| (d.name.as_str(), d)).collect();
        Lowerer {
            g,
            base,
            env,
            unavailable,
            defs,
            done: HashMap::new(),
            stack: Vec::new(),
            groups: HashMap::new(),
            unavailable_uses: Vec::new(),
        }
    }

    /// The value of a definition or output, lowered once.
    pub fn definition(&mut self, cx: &mut Ctxt, d: &'s Definition) -> Option<Value> {
        if let Some(v) = self.done.get(&d.name) {
            return v.clone();
        }
        self.stack.push(d.name.clone());
        let v = self.formula_value(cx, &d.value);
        self.stack.pop();
        self.done.insert(d.name.clone(), v.clone());
        v
    }

    fn formula_value(&mut self, cx: &mut Ctxt, fv: &'s FormulaValue) -> Option<Value> {
        match fv {
            FormulaValue::Expr(f) => self.expr(cx, f, &f.ast),
            FormulaValue::List(items, loc) => {
                let vals: Vec<Option<Value>> = items.iter().map(|i| self.formula_value(cx, i)).collect();
                match stack_values(vals.into_iter().collect::<Option<Vec<_>>>()?) {
                    Ok(v) => Some(v),
                    Err(e) => {
                        cx.push(Diagnostic::new(*loc, e.to_string()));
                        None
                    }
                }
            }
        }
    }

    fn fail(cx: &mut Ctxt, f: &Formula, at: &Ast, e: FormulaError) -> Option<Value> {
        cx.push(Diagnostic::formula(f.loc_of(at.span), e, &f.text));
        None
    }

    /// Lowers one expression. An error is recorded where it is found and gives `None`, as does
    /// a sub-expression that failed; every sub-expression is still visited, so one formula
    /// reports all of its mistakes, and a failed definition is reported once, not at each use.
    fn expr(&mut self, cx: &mut Ctxt, f: &'s Formula, ast: &'s Ast) -> Option<Value> {
        let result = match &ast.kind {
            AstKind::Num(v) => Ok(Value::scalar(self.g.constant(*v))),
            AstKind::Var(name) => {
                if let Some(b) = self.env.get(name) {
                    return Some(b.value.clone());
                }
                let Some(&d) = self.defs.get(name.as_str()) else {
                    if let Some(reason) = self.unavailable.get(name) {
                        let e = FormulaError::Unavailable { name: name.clone(), reason: reason.clone() };
                        let owner = self.stack.last().cloned().unwrap_or_default();
                        self.unavailable_uses
                            .push((owner, Diagnostic::formula(f.loc_of(ast.span), e, &f.text)));
                        return None;
                    }
                    let names = self.env.keys().map(String::as_str).chain(self.defs.keys().copied());
                    let suggestion = nearest(name, names).map(String::from);
                    return Self::fail(
                        cx,
                        f,
                        ast,
                        FormulaError::UnknownName { name: name.clone(), suggestion },
                    );
                };
                if let Some(pos) = self.stack.iter().position(|n| n == name) {
                    let mut cycle = self.stack[pos..].to_vec();
                    cycle.push(name.clone());
                    return Self::fail(cx, f, ast, FormulaError::Cycle(cycle));
                }
                return self.definition(cx, d);
            }
            AstKind::Neg(a) => {
                let v = self.expr(cx, f, a)?;
                Ok(self.map(&v, |g, x| g.neg(x)))
            }
            AstKind::Bin(op, a, b) => {
                let (x, y) = (self.expr(cx, f, a), self.expr(cx, f, b));
                self.binary(*op, x?, y?)
            }
            AstKind::List(items) => {
                let vals: Vec<Option<Value>> = items.iter().map(|i| self.expr(cx, f, i)).collect();
                stack_values(vals.into_iter().collect::<Option<Vec<_>>>()?)
            }
            AstKind::Call(name, args) => {
                let Some(func) = function(name) else {
                    for a in args {
                        self.expr(cx, f, a);
                    }
                    let suggestion =
                        nearest(name, functions::FUNCTIONS.iter().map(|f| f.name)).map(String::from);
                    return Self::fail(
                        cx,
                        f,
                        ast,
                        FormulaError::UnknownFunction { name: name.clone(), suggestion },
                    );
                };
                let vals: Vec<Option<Value>> = match func.lowering {
                    // powi's exponent is syntax, not a value.
                    Lowering::Powi => args.iter().take(1).map(|a| self.expr(cx, f, a)).collect(),
                    Lowering::Values(_) => args.iter().map(|a| self.expr(cx, f, a)).collect(),
                };
                if args.len() != func.arity {
                    let e = FormulaError::Arity {
                        function: func.name,
                        expected: func.arity,
                        found: args.len(),
                        usage: func.usage,
                    };
                    return Self::fail(cx, f, ast, e);
                }
                let vals = vals.into_iter().collect::<Option<Vec<_>>>()?;
                match func.lowering {
                    Lowering::Values(lower) => lower(&mut self.g, self.base, &vals),
                    Lowering::Powi => powi(&mut self.g, &vals[0], &args[1]),
                }
            }
        };
        match result {
            Ok(v) => Some(v),
            Err(e) => Self::fail(cx, f, ast, e),
        }
    }

    fn map(&mut self, v: &Value, f: impl Fn(&mut Graph, crate::ir::NodeId) -> crate::ir::NodeId) -> Value {
        Value { shape: v.shape, nodes: v.nodes.iter().map(|&n| f(&mut self.g, n)).collect() }
    }

    fn binary(&mut self, op: BinOp, x: Value, y: Value) -> Result<Value, FormulaError> {
        use Shape::*;
        let mismatch = || FormulaError::Dimension { op: DimOp::Bin(op), left: x.shape, right: y.shape };
        match op {
            BinOp::Add | BinOp::Sub => {
                if x.shape != y.shape {
                    return Err(mismatch());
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
                let Scalar = y.shape else { return Err(mismatch()) };
                let d = y.nodes[0];
                Ok(self.map(&x, |g, a| g.div(a, d)))
            }
            BinOp::Mul => {
                match (x.shape, y.shape) {
                    (Scalar, _) => {
                        let k = x.nodes[0];
                        Ok(self.map(&y, |g, a| g.mul(k, a)))
                    }
                    (_, Scalar) => {
                        let k = y.nodes[0];
                        Ok(self.map(&x, |g, a| g.mul(a, k)))
                    }
                    (Matrix(r, k), Vector(n)) if k == n => Ok(Value::vector(
                        crate::mechanics::linalg::matmul(&mut self.g, &x.nodes, (r, k), &y.nodes, 1),
                    )),
                    (Matrix(r, k), Matrix(n, c)) if k == n => Ok(Value::matrix(
                        r,
                        c,
                        crate::mechanics::linalg::matmul(&mut self.g, &x.nodes, (r, k), &y.nodes, c),
                    )),
                    _ => Err(mismatch()),
                }
            }
        }
    }

    /// The definitions and outputs `name`'s formula refers to, directly or through others,
    /// `name` included.
    pub fn needs(&self, name: &str, out: &mut BTreeSet<String>) {
        let Some(&d) = self.defs.get(name) else { return };
        if !out.insert(name.to_string()) {
            return;
        }
        let mut names = Vec::new();
        names_in(&d.value, &mut names);
        for n in names {
            self.needs(&n, out);
        }
    }

    /// The input groups a definition's formula mentions, through the names it uses: what its
    /// value can depend on whatever the simplifier later cancels (parameters' values included).
    pub fn groups(&mut self, name: &str) -> BTreeSet<Group> {
        if let Some(b) = self.env.get(name) {
            return b.groups.clone();
        }
        if let Some(g) = self.groups.get(name) {
            return g.clone();
        }
        let Some(&d) = self.defs.get(name) else {
            return BTreeSet::new();
        };
        // A cycle (already reported) contributes nothing the second time round.
        self.groups.insert(name.to_string(), BTreeSet::new());
        let mut out = BTreeSet::new();
        self.value_groups(&d.value, &mut out);
        self.groups.insert(name.to_string(), out.clone());
        out
    }

    fn value_groups(&mut self, fv: &FormulaValue, out: &mut BTreeSet<Group>) {
        match fv {
            FormulaValue::Expr(f) => self.ast_groups(&f.ast, out),
            FormulaValue::List(items, _) => items.iter().for_each(|i| self.value_groups(i, out)),
        }
    }

    fn ast_groups(&mut self, ast: &Ast, out: &mut BTreeSet<Group>) {
        match &ast.kind {
            AstKind::Num(_) => {}
            AstKind::Var(name) => out.extend(self.groups(name)),
            AstKind::Neg(a) => self.ast_groups(a, out),
            AstKind::Bin(_, a, b) => {
                self.ast_groups(a, out);
                self.ast_groups(b, out);
            }
            AstKind::List(items) => items.iter().for_each(|i| self.ast_groups(i, out)),
            AstKind::Call(name, args) => {
                let mut inner = BTreeSet::new();
                args.iter().for_each(|a| self.ast_groups(a, &mut inner));
                if name == "ddt" {
                    let rates: Vec<Group> =
                        inner.iter().filter_map(|&g| crate::interface::rate(g, self.base)).collect();
                    inner.extend(rates);
                }
                out.extend(inner);
            }
        }
    }
}

fn powi(g: &mut Graph, base: &Value, exp: &Ast) -> Result<Value, FormulaError> {
    let literal = |a: &Ast| match a.kind {
        AstKind::Num(v) if v.fract() == 0.0 && v.abs() <= 64.0 => Some(v as i32),
        _ => None,
    };
    let n = match &exp.kind {
        AstKind::Neg(inner) => literal(inner).map(|n| -n),
        _ => literal(exp),
    };
    let Some(n) = n else { return Err(FormulaError::PowiExponent) };
    let x = functions::scalar("powi", base)?;
    Ok(Value::scalar(g.powi(x, n)))
}

/// `[a, b, c]` of scalars is a vector; a list of equal-length vectors is a matrix (its rows).
fn stack_values(vals: Vec<Value>) -> Result<Value, FormulaError> {
    let Some(first) = vals.first() else {
        return Err(FormulaError::List(ListError::Empty));
    };
    match first.shape {
        Shape::Scalar => {
            if let Some(bad) = vals.iter().find(|v| v.shape != Shape::Scalar) {
                return Err(FormulaError::List(ListError::NonScalarEntry(bad.shape)));
            }
            Ok(Value::vector(vals.into_iter().map(|v| v.nodes[0]).collect()))
        }
        Shape::Vector(n) => {
            if let Some((i, bad)) = vals.iter().enumerate().find(|(_, v)| v.shape != Shape::Vector(n)) {
                return Err(FormulaError::List(ListError::Ragged(Shape::Vector(n), i + 1, bad.shape)));
            }
            let rows = vals.len();
            Ok(Value::matrix(rows, n, vals.into_iter().flat_map(|v| v.nodes).collect()))
        }
        Shape::Matrix(..) => Err(FormulaError::List(ListError::OfMatrices)),
    }
}

/// Every name a formula value mentions.
fn names_in(fv: &FormulaValue, out: &mut Vec<String>) {
    fn walk(a: &Ast, out: &mut Vec<String>) {
        match &a.kind {
            AstKind::Num(_) => {}
            AstKind::Var(n) => out.push(n.clone()),
            AstKind::Neg(x) => walk(x, out),
            AstKind::Bin(_, x, y) => {
                walk(x, out);
                walk(y, out);
            }
            AstKind::Call(_, items) | AstKind::List(items) => items.iter().for_each(|i| walk(i, out)),
        }
    }
    match fv {
        FormulaValue::Expr(f) => walk(&f.ast, out),
        FormulaValue::List(items, _) => items.iter().for_each(|i| names_in(i, out)),
    }
}
