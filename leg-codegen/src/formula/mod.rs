//! The formula language: its syntax tree (with the position of every node in the formula's
//! text), its parser, and the typed errors a formula can have.
//!
//! The language is a small subset of Rust expressions (docs/spec.md, "The formula language").
//! Nothing here knows the spec or the IR: [`crate::lower`] gives formulas their meaning.

mod error;
mod parameters;
mod parse;

pub use error::{DimOp, FormulaError, ListError};
pub use parameters::{Scalars, fold};
pub use parse::{MAX_DEPTH, f32_range, parse_formula};

/// Where a node is in its formula's text: char offsets, `start..end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Span {
    /// The first char.
    pub start: u32,
    /// One past the last char.
    pub end: u32,
}

impl Span {
    /// The span from the start of `self` to the end of `other`.
    pub fn to(self, other: Span) -> Span {
        Span { start: self.start.min(other.start), end: self.end.max(other.end) }
    }
}

/// A node of a formula's syntax tree and where it stands in the text.
///
/// Equality compares the trees only, not the positions: `a+b` and `a + b` are the same formula.
#[derive(Debug, Clone)]
pub struct Ast {
    /// What the node is.
    pub kind: AstKind,
    /// Where it is.
    pub span: Span,
}

impl PartialEq for Ast {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind
    }
}

impl From<AstKind> for Ast {
    /// A node without a position (for trees built in code rather than parsed).
    fn from(kind: AstKind) -> Self {
        Ast { kind, span: Span::default() }
    }
}

/// The syntax of a formula.
#[derive(Debug, Clone, PartialEq)]
pub enum AstKind {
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

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> char {
        match self {
            BinOp::Add => '+',
            BinOp::Sub => '-',
            BinOp::Mul => '*',
            BinOp::Div => '/',
        }
    }
}

/// The shape of a formula's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape {
    /// One number.
    Scalar,
    /// A vector of n numbers.
    Vector(usize),
    /// A matrix, rows × columns.
    Matrix(usize, usize),
}

impl Shape {
    /// The number of entries.
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector(n) => n,
            Shape::Matrix(r, c) => r * c,
        }
    }

    /// Whether the shape has no entries (an empty vector).
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// The rows of a value's entries (row-major): one for a scalar or a vector, r for an r × c
    /// matrix, each c long (empty ones too: a matrix may have no columns).
    pub fn rows<T>(self, entries: &[T]) -> impl Iterator<Item = &[T]> {
        let (r, c) = match self {
            Shape::Scalar => (1, 1),
            Shape::Vector(n) => (1, n),
            Shape::Matrix(r, c) => (r, c),
        };
        (0..r).map(move |i| entries.get(i * c..(i + 1) * c).unwrap_or(&[]))
    }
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
        match &self.kind {
            // `{:?}` is the shortest text that reads back as the same f64.
            AstKind::Num(v) if *v < 0.0 => write!(f, "(-{:?})", -v),
            AstKind::Num(v) => write!(f, "{v:?}"),
            AstKind::Var(n) => write!(f, "{n}"),
            AstKind::Neg(a) => write!(f, "(-{a})"),
            AstKind::Bin(op, a, b) => write!(f, "({a} {} {b})", op.symbol()),
            AstKind::Call(name, args) => {
                write!(f, "{name}(")?;
                list(f, args)?;
                write!(f, ")")
            }
            AstKind::List(items) => {
                write!(f, "[")?;
                list(f, items)?;
                write!(f, "]")
            }
        }
    }
}
