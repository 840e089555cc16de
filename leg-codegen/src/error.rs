//! Errors of the generator: every problem of a spec is collected and reported at once, each at
//! its line and column, by one renderer that the CLI, `build.rs` and the macro all use.

use crate::formula::FormulaError;
use crate::problem::{DataProblem, Kernel, Naming, Physics, Scenario, Schema, Syntax, Urdf, Vehicle};
use std::fmt;
use std::path::{Path, PathBuf};

/// A position in a spec file (1-based line and column, columns in chars).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Loc {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub col: u32,
}

/// What is wrong, by cause.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// A formula's problem.
    Formula(FormulaError),
    /// The text cannot be read at all (not UTF-8, too large, malformed YAML or XML).
    Syntax(Syntax),
    /// The spec's structure is not the schema's (a missing key, a value of the wrong kind).
    Schema(Schema),
    /// A value breaks a physical rule (a negative mass, an inertia no rigid body has).
    Physics(Physics),
    /// A URDF's content, or the chain asked of it.
    Urdf(Urdf),
    /// A name formulas or the generated code cannot have.
    Naming(Naming),
    /// What the kernel asked for cannot have.
    Kernel(Kernel),
    /// A simulation scenario's content.
    Scenario(Scenario),
    /// A vehicle spec's legs (docs/spec.md, "Vehicles").
    Vehicle(Vehicle),
}

macro_rules! problem_from {
    ($($t:ident),*) => {$(
        impl From<$t> for Problem {
            fn from(p: $t) -> Problem {
                Problem::$t(p)
            }
        }
    )*};
}
problem_from!(Syntax, Schema, Physics, Urdf, Naming, Kernel, Scenario, Vehicle);

impl From<FormulaError> for Problem {
    fn from(e: FormulaError) -> Problem {
        Problem::Formula(e)
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Formula(e) => e.fmt(f),
            Problem::Syntax(e) => e.fmt(f),
            Problem::Schema(e) => e.fmt(f),
            Problem::Physics(e) => e.fmt(f),
            Problem::Urdf(e) => e.fmt(f),
            Problem::Naming(e) => e.fmt(f),
            Problem::Kernel(e) => e.fmt(f),
            Problem::Scenario(e) => e.fmt(f),
            Problem::Vehicle(e) => e.fmt(f),
        }
    }
}

/// One problem found in a spec, with where it is and the formula it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Where in the file.
    pub loc: Loc,
    /// What is wrong (boxed: diagnostics are rare, and results that carry one stay small).
    pub problem: Box<Problem>,
    /// The formula text concerned, if any.
    pub formula: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at `loc`.
    pub fn new(loc: Loc, problem: impl Into<Problem>) -> Self {
        Diagnostic { loc, problem: Box::new(problem.into()), formula: None }
    }

    /// A formula's diagnostic, at the offending node's position, quoting the formula.
    pub fn formula(loc: Loc, error: FormulaError, text: &str) -> Self {
        Diagnostic { loc, problem: Box::new(Problem::Formula(error)), formula: Some(text.to_string()) }
    }

    /// What is wrong, in a sentence.
    pub fn message(&self) -> String {
        self.problem.to_string()
    }

    /// `file:line:col: message`, and the formula on a second line when there is one.
    pub fn render(&self, path: &Path) -> String {
        let mut s = format!("{}:{}:{}: {}", path.display(), self.loc.line, self.loc.col, self.message());
        if let Some(text) = &self.formula {
            // A formula of thousands of terms is quoted by its start.
            const QUOTED: usize = 160;
            let cut: String = text.chars().take(QUOTED).collect();
            let more = if text.chars().nth(QUOTED).is_some() { " …" } else { "" };
            s.push_str(&format!("\n    in formula `{cut}{more}`"));
        }
        s
    }
}

/// Everything that can go wrong in `leg-codegen`, one variant per cause.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A stream (standard input or output, or the reader and writer given to
    /// [`crate::eval::eval_stream`]) could not be read or written.
    Stream {
        /// Which.
        stream: Stream,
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
    /// The URDF has one or more problems, or the chain asked of it cannot be imported; all of
    /// them are listed, in file order.
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// Every problem found, in file order.
        diagnostics: Vec<Diagnostic>,
    },
    /// Generated source could not be formatted (a generator bug, not a spec problem).
    Format {
        /// The parser's message.
        message: String,
    },
    /// A bug of leg-codegen itself, caught by its own checks (not a problem of the input).
    Internal {
        /// What went wrong.
        message: String,
    },
    /// Logged data that cannot be read: every bad line, with its number and field.
    Data {
        /// What is wrong, line by line (or with the log as a whole).
        problems: Vec<DataProblem>,
        /// The line reading stopped at, when there were too many bad ones to go on.
        stopped_at: Option<usize>,
    },
    /// The data cannot identify the leg (too few samples, too little excitation, no consistent
    /// parameter set), with what to do.
    Identification {
        /// What is wrong and what to do.
        message: String,
    },
    /// An option has a value it cannot take.
    Option {
        /// The option, as the library names it (`gravity`; `--gravity` on the command line).
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A simulation stopped (it diverged) or could not start (a body path the kernel cannot
    /// take).
    Simulation {
        /// Why, with the time.
        message: String,
    },
    /// A design task the spec's leg cannot do, or an optimum that leaves the task's
    /// constraints.
    Design {
        /// What is wrong and what to do.
        message: String,
    },
    /// An output was asked for by a name the kernel does not have.
    UnknownOutput {
        /// The name asked for.
        name: String,
        /// The kernel's outputs.
        available: Vec<String>,
    },
}

impl Error {
    /// The spec diagnostics, if this is a spec error.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            Error::Spec { diagnostics, .. } | Error::Urdf { diagnostics, .. } => diagnostics,
            _ => &[],
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { path, source } => write!(f, "cannot read or write {}: {source}", path.display()),
            Error::Stream { stream: Stream::Input, source } => write!(f, "cannot read the input: {source}"),
            Error::Stream { stream: Stream::Output, source } => {
                write!(f, "cannot write the output: {source}")
            }
            Error::Spec { path, diagnostics } | Error::Urdf { path, diagnostics } => {
                let n = diagnostics.len();
                write!(f, "{n} error{} in {}", if n == 1 { "" } else { "s" }, path.display())?;
                for d in diagnostics {
                    write!(f, "\n{}", d.render(path))?;
                }
                Ok(())
            }
            Error::Format { message } => write!(f, "generated code does not parse: {message}"),
            Error::Internal { message } => {
                write!(f, "internal error (a bug of leg-codegen, please report it with the input): {message}")
            }
            Error::Data { problems, stopped_at } => {
                let lines = problems.iter().filter(|p| p.line.is_some()).count();
                if lines == 0 {
                    write!(f, "the data cannot be read")?;
                } else {
                    let more = if stopped_at.is_some() { " (at least)" } else { "" };
                    write!(f, "{lines} bad line{} of data{more}", if lines == 1 { "" } else { "s" })?;
                }
                for p in problems {
                    write!(f, "\n{p}")?;
                }
                if let Some(n) = stopped_at {
                    write!(f, "\n(reading stopped at line {n}: more lines may be bad)")?;
                }
                Ok(())
            }
            Error::Identification { message } => write!(f, "cannot identify: {message}"),
            Error::Option { option, message } => write!(f, "option `{option}`: {message}"),
            Error::Simulation { message } => write!(f, "simulation: {message}"),
            Error::Design { message } => write!(f, "design: {message}"),
            Error::UnknownOutput { name, available } => {
                write!(f, "the kernel has no output `{name}`")?;
                match nearest(name, available.iter().map(String::as_str)) {
                    Some(s) => write!(f, " (did you mean `{s}`?)"),
                    None => write!(f, "; it has {}", available.join(", ")),
                }
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } | Error::Stream { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A stream of [`Error::Stream`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// What is read: standard input for the command line.
    Input,
    /// What is written: standard output for the command line.
    Output,
}

/// Collects diagnostics while a spec is read, as serde's `Ctxt` does; it must be ended with
/// [`Ctxt::finish`] or [`Ctxt::finish_urdf`] (dropping it unended, and so losing what it
/// holds, fails a debug build's assertion).
#[derive(Debug, Default)]
pub(crate) struct Ctxt {
    diagnostics: Vec<Diagnostic>,
    finished: bool,
}

impl Drop for Ctxt {
    fn drop(&mut self) {
        debug_assert!(
            self.finished || std::thread::panicking(),
            "a Ctxt was dropped without finish: its problems would be lost"
        );
    }
}

impl Ctxt {
    /// Records a problem at `loc`.
    pub fn error(&mut self, loc: Loc, problem: impl Into<Problem>) {
        self.diagnostics.push(Diagnostic::new(loc, problem));
    }

    /// Records a prepared diagnostic.
    pub fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// How many problems were recorded.
    pub fn len(&self) -> usize {
        self.diagnostics.len()
    }

    /// Whether nothing was recorded.
    #[cfg(feature = "urdf")]
    pub fn is_empty(&self) -> bool {
        self.diagnostics.is_empty()
    }

    /// Ends collection: the diagnostics in file order, or `Ok(())`.
    pub fn finish(mut self, path: &Path) -> Result<(), Error> {
        match self.sorted() {
            None => Ok(()),
            Some(diagnostics) => Err(Error::Spec { path: path.to_path_buf(), diagnostics }),
        }
    }

    /// Ends collection of a URDF's problems: the URDF's error with them, in file order, or
    /// `Ok(())`.
    #[cfg(feature = "urdf")]
    pub fn finish_urdf(mut self, path: &Path) -> Result<(), Error> {
        match self.sorted() {
            None => Ok(()),
            Some(diagnostics) => Err(Error::Urdf { path: path.to_path_buf(), diagnostics }),
        }
    }

    /// The diagnostics in file order, once each; `None` if there are none.
    fn sorted(&mut self) -> Option<Vec<Diagnostic>> {
        self.finished = true;
        let mut all = std::mem::take(&mut self.diagnostics);
        all.sort_by_key(|d| d.loc);
        all.dedup();
        (!all.is_empty()).then_some(all)
    }
}

/// The Levenshtein distance, for "did you mean" suggestions.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The nearest candidate to `name`, if it is near enough to be a likely typo.
pub(crate) fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| {
            // Ties go to the longer common prefix: typos rarely hit the first letters.
            let prefix = name.chars().zip(c.chars()).take_while(|(a, b)| a == b).count();
            (distance(name, c), std::cmp::Reverse(prefix), c)
        })
        .filter(|(d, _, _)| *d <= limit)
        .min()
        .map(|(_, _, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_find_typos() {
        let keys = ["name", "rotation", "axis", "tip", "com", "mass", "inertia"];
        assert_eq!(nearest("inertai", keys), Some("inertia"));
        assert_eq!(nearest("zzzzzz", keys), None);
    }
}
