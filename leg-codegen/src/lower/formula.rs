//! Lowering formulas: names resolved against the built-ins, parameters, declared inputs and
//! definitions; operators and functions applied with shape checks; every error recorded at the
//! offending node, and lowering carried on so that one run reports all of a spec's mistakes.

use super::Value;
use super::functions::{self, Lowering, function};
use super::names::Binding;
use crate::error::{Ctxt, Diagnostic, nearest};
use crate::formula::{Ast, AstKind, BinOp, DimOp, FormulaError, ListError, Shape};
use crate::interface::InputGroup;
use crate::mechanics::Graph;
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
    /// The definitions and outputs in the order they are lowered: each after the ones it
    /// refers to, so that lowering never recurses from one definition into another.
    order: Vec<&'s str>,
    /// For each definition or output, the others its formula names, in order of first mention.
    refs: HashMap<&'s str, Vec<&'s str>>,
    /// The references that close a cycle, (referring, referred), with the cycle's names.
    cycles: HashMap<(&'s str, &'s str), Vec<String>>,
    done: HashMap<&'s str, Option<Value>>,
    /// The definition or output being lowered.
    current: Option<&'s str>,
    groups: HashMap<&'s str, BTreeSet<InputGroup>>,
    /// The graph's nodes up to here have been checked for constants that do not fit f32.
    checked: usize,
    /// Uses of names this kernel lacks, by the definition or output whose formula has them:
    /// errors only where a kept output needs that definition (see [`super::lower`]).
    pub unavailable_uses: Vec<(String, Diagnostic)>,
}

impl<'s> Lowerer<'s> {
    /// A lowerer over `defs` (the spec's definitions and outputs, which may refer to each
    /// other), in the order given.
    pub fn new(
        g: Graph,
        base: Base,
        env: HashMap<String, Binding>,
        unavailable: HashMap<String, String>,
        defs: impl IntoIterator<Item = &'s Definition>,
    ) -> Self {
        let list: Vec<&'s Definition> = defs.into_iter().collect();
        let defs: HashMap<&'s str, &'s Definition> = list.iter().map(|d| (d.name.as_str(), *d)).collect();
        let mut refs: HashMap<&'s str, Vec<&'s str>> = HashMap::new();
        for d in &list {
            let mut names = Vec::new();
            names_in(&d.value, &mut names);
            let mut seen = BTreeSet::new();
            let own: Vec<&'s str> = names
                .into_iter()
                .filter(|n| !env.contains_key(*n) && seen.insert(*n))
                .filter_map(|n| defs.get_key_value(n).map(|(k, _)| *k))
                .collect();
            refs.insert(d.name.as_str(), own);
        }
        let (order, cycles) = lowering_order(&list, &refs);
        let checked = g.nodes().len();
        let mut low = Lowerer {
            g,
            base,
            env,
            unavailable,
            defs,
            order,
            refs,
            cycles,
            done: HashMap::new(),
            current: None,
            groups: HashMap::new(),
            checked,
            unavailable_uses: Vec::new(),
        };
        for i in 0..low.order.len() {
            let name = low.order[i];
            let mut out = BTreeSet::new();
            low.value_groups(&low.defs[name].value, &mut out);
            low.groups.insert(name, out);
        }
        low
    }

    /// Lowers every definition and output, each once, in dependency order.
    pub fn lower_all(&mut self, cx: &mut Ctxt) {
        for i in 0..self.order.len() {
            let name = self.order[i];
            let d = self.defs[name];
            self.current = Some(name);
            let v = self.formula_value(cx, &d.value);
            self.current = None;
            self.done.insert(name, v);
        }
    }

    /// The lowered value of a definition or output (`None` if it failed).
    pub fn value(&self, name: &str) -> Option<Value> {
        self.done.get(name).cloned().flatten()
    }

    fn formula_value(&mut self, cx: &mut Ctxt, fv: &'s FormulaValue) -> Option<Value> {
        match fv {
            FormulaValue::Expr(f) => self.expr(cx, f, &f.ast),
            FormulaValue::List(items, loc) => {
                let vals: Vec<Option<Value>> = items.iter().map(|i| self.formula_value(cx, i)).collect();
                match stack_values(vals.into_iter().collect::<Option<Vec<_>>>()?) {
                    Ok(v) => Some(v),
                    Err(e) => {
                        cx.push(Diagnostic::new(*loc, e));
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
                        let owner = self.current.unwrap_or_default().to_string();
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
                if let Some(v) = self.done.get(d.name.as_str()) {
                    return v.clone();
                }
                // Lowered in dependency order: a definition not lowered yet is one this formula
                // reaches again through its own references.
                let key = (self.current.unwrap_or_default(), d.name.as_str());
                let cycle = self.cycles.get(&key).cloned().unwrap_or_else(|| vec![name.clone()]);
                return Self::fail(cx, f, ast, FormulaError::Cycle(cycle));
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
        match result.and_then(|v| self.constants_fit(&v).map(|()| v)) {
            Ok(v) => Some(v),
            Err(e) => Self::fail(cx, f, ast, e),
        }
    }

    /// An operation's value must not hold a constant that is not finite (`1 / 0`, `asin(2)`)
    /// or too large for f32: among the nodes it created (the first time such a constant is
    /// made) and among its entries and their operands (a constant made before, shared).
    fn constants_fit(&mut self, v: &Value) -> Result<(), FormulaError> {
        let end = self.g.nodes().len();
        let new = (self.checked..end).map(|i| crate::ir::NodeId(i as u32));
        self.checked = end;
        let entries = v.nodes.iter().flat_map(|&n| std::iter::once(n).chain(self.g.node(n).children()));
        for n in new.chain(entries) {
            if let Some(value) = self.g.as_const(n).filter(|c| !fits_f32(*c)) {
                return Err(FormulaError::Constant { value });
            }
        }
        Ok(())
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
        let mut todo: Vec<&str> = self.defs.get_key_value(name).map(|(k, _)| *k).into_iter().collect();
        while let Some(n) = todo.pop() {
            if out.insert(n.to_string()) {
                todo.extend(self.refs.get(n).into_iter().flatten().copied());
            }
        }
    }

    /// The input groups a definition's formula mentions, through the names it uses: what its
    /// value can depend on whatever the simplifier later cancels (parameters' values included).
    pub fn groups(&self, name: &str) -> BTreeSet<InputGroup> {
        match self.env.get(name) {
            Some(b) => b.groups.clone(),
            None => self.groups.get(name).cloned().unwrap_or_default(),
        }
    }

    /// Groups computed in dependency order: a name not computed yet closes a cycle (already
    /// an error) and contributes nothing.
    fn value_groups(&self, fv: &FormulaValue, out: &mut BTreeSet<InputGroup>) {
        match fv {
            FormulaValue::Expr(f) => self.ast_groups(&f.ast, out),
            FormulaValue::List(items, _) => items.iter().for_each(|i| self.value_groups(i, out)),
        }
    }

    fn ast_groups(&self, ast: &Ast, out: &mut BTreeSet<InputGroup>) {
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
                    let rates: Vec<InputGroup> =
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

/// Whether a constant the generator computes can be written into a kernel that may run in
/// f32: finite and no larger than f32's largest number (a smaller one becomes 0 or a subnormal
/// in f32, as f32 arithmetic itself would round the product that gives it).
pub(crate) fn fits_f32(c: f64) -> bool {
    c.is_finite() && c.abs() <= f64::from(f32::MAX)
}

/// The lowering order of `defs` (file order, each after the definitions it refers to, depth
/// first in order of first mention), found with an explicit stack; and the references that
/// close a cycle, with the cycle.
#[allow(clippy::type_complexity)]
fn lowering_order<'s>(
    defs: &[&'s Definition],
    refs: &HashMap<&'s str, Vec<&'s str>>,
) -> (Vec<&'s str>, HashMap<(&'s str, &'s str), Vec<String>>) {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Open,
        Done,
    }
    let mut mark: HashMap<&str, Mark> = HashMap::new();
    let (mut order, mut cycles) = (Vec::new(), HashMap::new());
    for root in defs.iter().map(|d| d.name.as_str()) {
        if mark.contains_key(root) {
            continue;
        }
        mark.insert(root, Mark::Open);
        let mut stack: Vec<(&str, usize)> = vec![(root, 0)];
        while let Some(&(name, i)) = stack.last() {
            let next = refs.get(name).and_then(|r| r.get(i)).copied();
            let Some(next) = next else {
                mark.insert(name, Mark::Done);
                order.push(name);
                stack.pop();
                continue;
            };
            if let Some(top) = stack.last_mut() {
                top.1 += 1;
            }
            match mark.get(next) {
                None => {
                    mark.insert(next, Mark::Open);
                    stack.push((next, 0));
                }
                Some(Mark::Open) => {
                    let from = stack.iter().position(|(n, _)| *n == next).unwrap_or(0);
                    let mut cycle: Vec<String> = stack[from..].iter().map(|(n, _)| n.to_string()).collect();
                    cycle.push(next.to_string());
                    cycles.insert((name, next), cycle);
                }
                Some(Mark::Done) => {}
            }
        }
    }
    (order, cycles)
}

/// Every name a formula value mentions, in order.
fn names_in<'s>(fv: &'s FormulaValue, out: &mut Vec<&'s str>) {
    fn walk<'s>(a: &'s Ast, out: &mut Vec<&'s str>) {
        match &a.kind {
            AstKind::Num(_) => {}
            AstKind::Var(n) => out.push(n),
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
