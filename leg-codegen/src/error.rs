//! Errors of the generator: every problem of a spec is collected and reported at once.

use std::fmt;
use std::path::PathBuf;

/// A position in a spec file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Loc {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub col: u32,
}

/// One problem found in a spec, with where it is and the formula it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Where in the YAML file.
    pub loc: Loc,
    /// What is wrong, in a sentence.
    pub message: String,
    /// The formula text concerned, if any.
    pub formula: Option<String>,
}

impl Diagnostic {
    /// A diagnostic without a formula.
    pub fn new(loc: Loc, message: String) -> Self {
        Diagnostic { loc, message, formula: None }
    }

    /// Attaches the formula text the problem was found in.
    pub fn in_formula(mut self, text: &str) -> Self {
        self.formula = Some(text.to_string());
        self
    }
}

/// Everything that can go wrong in `leg-codegen`.
#[derive(Debug)]
pub enum Error {
    /// The spec file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The spec has one or more problems; all of them are listed, in file order.
    Spec {
        /// The spec file.
        path: PathBuf,
        /// Every problem found, in file order.
        diagnostics: Vec<Diagnostic>,
    },
    /// Generated source could not be formatted (a generator bug, not a spec problem).
    Format {
        /// The parser's message.
        message: String,
    },
    /// `check` found formula outputs that disagree with the numeric reference.
    Mismatch {
        /// The names of the disagreeing outputs.
        outputs: Vec<String>,
    },
}

impl Error {
    /// The spec diagnostics, if this is a spec error.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            Error::Spec { diagnostics, .. } => diagnostics,
            _ => &[],
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            Error::Spec { path, diagnostics } => {
                let n = diagnostics.len();
                write!(f, "{n} error{} in {}", if n == 1 { "" } else { "s" }, path.display())?;
                for d in diagnostics {
                    write!(f, "\n{}:{}:{}: {}", path.display(), d.loc.line, d.loc.col, d.message)?;
                    if let Some(text) = &d.formula {
                        write!(f, "\n    in formula `{text}`")?;
                    }
                }
                Ok(())
            }
            Error::Format { message } => write!(f, "generated code does not parse: {message}"),
            Error::Mismatch { outputs } => {
                write!(f, "outputs disagreeing with the reference: {}", outputs.join(", "))
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Collects diagnostics while a spec is read, as serde's `Ctxt` does.
#[derive(Debug, Default)]
pub struct Ctxt {
    diagnostics: Vec<Diagnostic>,
}

impl Ctxt {
    /// Records a problem.
    pub fn error(&mut self, loc: Loc, message: impl Into<String>) {
        self.diagnostics.push(Diagnostic::new(loc, message.into()));
    }

    /// Records a prepared diagnostic.
    pub fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// Ends collection: the diagnostics in file order, or `Ok(())`.
    pub fn finish(mut self, path: &std::path::Path) -> Result<(), Error> {
        if self.diagnostics.is_empty() {
            return Ok(());
        }
        self.diagnostics.sort_by_key(|d| d.loc);
        self.diagnostics.dedup();
        Err(Error::Spec { path: path.to_path_buf(), diagnostics: self.diagnostics })
    }
}
