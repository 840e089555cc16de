//! Formulas of parameters (a kinematic quantity written `pi / 2` or `thigh / 2`), walked once
//! for every target: a number (the spec's value of a quantity, with libm, as the simplifier
//! folds a baked kernel's constants) or a node of a kernel's graph (a runtime parameter's
//! formula).

use super::{Ast, AstKind, BinOp, FormulaError};

/// What a formula of parameters is folded into: numbers, or graph nodes.
pub trait Scalars {
    /// A value of the target.
    type Value: Copy;
    /// A number literal.
    fn number(&mut self, v: f64) -> Self::Value;
    /// A name: a parameter or `pi`.
    fn name(&mut self, name: &str) -> Result<Self::Value, FormulaError>;
    /// `-a`.
    fn neg(&mut self, a: Self::Value) -> Self::Value;
    /// `a op b`.
    fn binary(&mut self, op: BinOp, a: Self::Value, b: Self::Value) -> Self::Value;
    /// A scalar function (`sin`, `cos`, `tan`, `asin`, `acos`, `sqrt`, `abs`, `atan2`) of its
    /// arguments; `None` for any other.
    fn call(&mut self, name: &str, args: &[Self::Value]) -> Option<Self::Value>;
}

/// The value of a formula of parameters in `target`. The formula's depth is bounded by the
/// parser, so the recursion is too.
pub fn fold<S: Scalars>(ast: &Ast, target: &mut S) -> Result<S::Value, FormulaError> {
    Ok(match &ast.kind {
        AstKind::Num(v) => target.number(*v),
        AstKind::Var(n) => target.name(n)?,
        AstKind::Neg(a) => {
            let x = fold(a, target)?;
            target.neg(x)
        }
        AstKind::Bin(op, a, b) => {
            let (x, y) = (fold(a, target)?, fold(b, target)?);
            target.binary(*op, x, y)
        }
        AstKind::Call(name, args) => {
            let vals = args.iter().map(|a| fold(a, target)).collect::<Result<Vec<_>, _>>()?;
            target.call(name, &vals).ok_or(FormulaError::Unsupported)?
        }
        AstKind::List(_) => return Err(FormulaError::Unsupported),
    })
}
