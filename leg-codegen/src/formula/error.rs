//! What can be wrong with a formula: one variant per cause, each printed as a sentence.

use super::{BinOp, Shape};
use std::fmt;

/// A problem in one formula, found while parsing or lowering it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FormulaError {
    /// The formula text is empty.
    Empty,
    /// The text is not a Rust expression; `unbalanced` when its brackets do not pair up (the
    /// usual cause inside a YAML flow collection, where a comma ends the value).
    Syntax {
        /// syn's message.
        message: String,
        /// Whether the brackets are unbalanced.
        unbalanced: bool,
    },
    /// A unary operator other than `-`.
    UnaryOperator,
    /// A binary operator other than `+ - * /`.
    Operator,
    /// A call of something that is not a plain function name.
    NotCallable,
    /// A literal that is not a plain number (a suffix, a string).
    Literal,
    /// A number literal that does not fit an f64.
    NotFinite(String),
    /// A number literal outside f32's range (nonzero and below its smallest normal magnitude,
    /// or above its largest): kernels are generic over f32.
    OutOfRange(String),
    /// A formula nested deeper than the limit (brackets, calls and chained operators).
    TooDeep {
        /// The char offset where the depth passes the limit.
        at: u32,
        /// The limit.
        limit: usize,
    },
    /// An operation whose value, computed at generation time, is not finite (`1 / 0`,
    /// `asin(2)`) or is outside f32's range.
    Constant {
        /// The value.
        value: f64,
    },
    /// Syntax outside the formula language (indexing, closures, blocks, ...).
    Unsupported,
    /// A name that is not a parameter, input, built-in or definition.
    UnknownName {
        /// The name.
        name: String,
        /// The nearest known name, if it is a likely typo.
        suggestion: Option<String>,
    },
    /// A built-in name this kernel does not have (an attitude form or a fixed base without it).
    Unavailable {
        /// The name.
        name: String,
        /// Why it is not there.
        reason: String,
    },
    /// Definitions that refer to each other in a circle.
    Cycle(Vec<String>),
    /// A call of an unknown function.
    UnknownFunction {
        /// The name.
        name: String,
        /// The nearest function name, if it is a likely typo.
        suggestion: Option<String>,
    },
    /// A call with the wrong number of arguments.
    Arity {
        /// The function.
        function: &'static str,
        /// How many it takes.
        expected: usize,
        /// How many it got.
        found: usize,
        /// What the arguments are, for functions whose use is not obvious.
        usage: Option<&'static str>,
    },
    /// `powi` with an exponent that is not an integer literal.
    PowiExponent,
    /// A function given arguments of the wrong shapes.
    Argument {
        /// The function.
        function: &'static str,
        /// What it takes ("a scalar", "3-vectors", ...).
        expected: &'static str,
        /// The shapes it got.
        found: Vec<Shape>,
    },
    /// Operands whose shapes do not fit the operation.
    Dimension {
        /// The operation.
        op: DimOp,
        /// The left operand's shape.
        left: Shape,
        /// The right operand's shape.
        right: Shape,
    },
    /// A bracketed list that is not a vector or matrix.
    List(ListError),
    /// `ddt` of an expression that depends on an input whose rate is not an input.
    NoRate {
        /// The input's name.
        input: String,
    },
    /// A standard output whose formula reads an input outside its declared signature.
    Undeclared {
        /// The output.
        output: String,
        /// Its declared arguments, as written in Rust (`q`, `state`, ...).
        signature: String,
        /// The input read.
        name: String,
    },
    /// A standard output whose formula has another shape than the interface declares.
    OutputShape {
        /// The output.
        output: String,
        /// The declared shape.
        expected: Shape,
        /// The formula's shape.
        found: Shape,
    },
}

/// The operations whose operands must have matching shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DimOp {
    /// `a + b`, `a - b`, `a * b`, `a / b`.
    Bin(BinOp),
    /// `dot(a, b)`.
    Dot,
    /// `solve(M, b)`.
    Solve,
}

/// Why a list is not a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ListError {
    /// `[]`.
    Empty,
    /// A vector whose entries are not all scalars.
    NonScalarEntry(Shape),
    /// Rows of a matrix of different lengths (row 1's shape, the row number, its shape).
    Ragged(Shape, usize, Shape),
    /// A list of matrices.
    OfMatrices,
}

impl fmt::Display for FormulaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use FormulaError as E;
        let did_you_mean = |f: &mut fmt::Formatter<'_>, s: &Option<String>| match s {
            Some(s) => write!(f, " (did you mean `{s}`?)"),
            None => Ok(()),
        };
        match self {
            E::Empty => write!(f, "empty formula"),
            E::Syntax { message, unbalanced } => {
                write!(f, "formula does not parse: {message}")?;
                if *unbalanced {
                    write!(
                        f,
                        " (unbalanced brackets: inside a YAML flow collection, `{{ ... }}` or `[ ... ]`, a comma ends the formula: quote formulas that hold commas)"
                    )?;
                }
                Ok(())
            }
            E::UnaryOperator => write!(f, "only unary minus is allowed"),
            E::Operator => write!(f, "operator not allowed: formulas use + - * /"),
            E::NotCallable => write!(f, "only named functions can be called"),
            E::Literal => write!(f, "only plain number literals are allowed (no suffix, no strings)"),
            E::NotFinite(text) => write!(f, "constant `{text}` is not finite"),
            E::OutOfRange(text) => write!(
                f,
                "constant `{text}` is outside f32's range (0, or magnitudes from 1.2e-38 to 3.4e38): kernels run in f32 as well as f64"
            ),
            E::TooDeep { limit, .. } => write!(
                f,
                "formula nested deeper than {limit} levels (brackets, calls and each operator of a chain count one): split it into definitions"
            ),
            E::Constant { value } if value.is_finite() => write!(
                f,
                "this computes the constant {value:.3e}, outside f32's range (0, or magnitudes from 1.2e-38 to 3.4e38): kernels run in f32 as well as f64"
            ),
            E::Constant { value } => write!(
                f,
                "this computes {value} at generation time (a division by zero, or a function outside its domain): every input would meet it"
            ),
            E::Unsupported => {
                write!(f, "unsupported syntax: formulas use numbers, names, + - * /, calls and [lists]")
            }
            E::UnknownName { name, suggestion } => {
                write!(f, "unknown name `{name}`")?;
                did_you_mean(f, suggestion)
            }
            E::Unavailable { name, reason } => write!(f, "`{name}` is not available: {reason}"),
            E::Cycle(names) if names.len() > 12 => write!(
                f,
                "definition cycle of {} definitions: {} → … → {}",
                names.len() - 1,
                names[..6].join(" → "),
                names[names.len() - 3..].join(" → ")
            ),
            E::Cycle(names) => write!(f, "definition cycle: {}", names.join(" → ")),
            E::UnknownFunction { name, suggestion } => {
                write!(f, "unknown function `{name}`")?;
                did_you_mean(f, suggestion)
            }
            E::Arity { function, expected, found, usage } => {
                let s = if *expected == 1 { "" } else { "s" };
                write!(f, "`{function}` takes {expected} argument{s}")?;
                if let Some(u) = usage {
                    write!(f, " ({u})")?;
                }
                write!(f, ", found {found}")
            }
            E::PowiExponent => write!(f, "the exponent of `powi` must be an integer literal (|n| ≤ 64)"),
            E::Argument { function, expected, found } => {
                write!(f, "`{function}` takes {expected}, found ")?;
                for (i, s) in found.iter().enumerate() {
                    if i > 0 {
                        write!(f, " and ")?;
                    }
                    write!(f, "{s}")?;
                }
                Ok(())
            }
            E::Dimension { op, left, right } => {
                write!(f, "dimension mismatch: ")?;
                match op {
                    DimOp::Bin(BinOp::Div) => write!(f, "division by {right} (divide by scalars only)"),
                    DimOp::Bin(BinOp::Mul)
                        if matches!((left, right), (Shape::Vector(_), Shape::Vector(_))) =>
                    {
                        write!(f, "{left} * {right} (use dot(a, b) or cross(a, b))")
                    }
                    DimOp::Bin(op) => write!(f, "{left} {} {right}", op.symbol()),
                    DimOp::Dot => write!(f, "dot of {left} and {right}"),
                    DimOp::Solve => write!(f, "solve with {left} and {right}"),
                }
            }
            E::List(ListError::Empty) => write!(f, "an empty list is not a value"),
            E::List(ListError::NonScalarEntry(s)) => {
                write!(f, "matrix of the wrong shape: a vector's entries must be scalars, found {s}")
            }
            E::List(ListError::Ragged(first, row, s)) => {
                write!(f, "matrix of the wrong shape: row 1 is {first}, row {row} is {s}")
            }
            E::List(ListError::OfMatrices) => {
                write!(f, "matrix of the wrong shape: a list of matrices is not a value")
            }
            E::NoRate { input } => {
                write!(f, "`ddt`: the expression depends on `{input}`, whose rate is not an input")
            }
            E::Undeclared { output, signature, name } => write!(
                f,
                "`{output}` is a standard output taking ({signature}) (docs/spec.md, \"Standard outputs\"); its formula reads `{name}`, which is not among them"
            ),
            E::OutputShape { output, expected, found } => write!(
                f,
                "`{output}` is a standard output of {expected} (docs/spec.md, \"Standard outputs\"); its formula is {found}"
            ),
        }
    }
}

impl std::error::Error for FormulaError {}
