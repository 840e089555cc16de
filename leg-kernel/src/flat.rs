//! The flat entry of a kernel generated with it (`Builder::flat`, `generate --flat`): every
//! function by index, its inputs and its result as plain runs of scalars. Bindings to other
//! languages (Python's ctypes, MATLAB, a test harness) call one entry instead of one typed
//! signature per function; the C writer's `PREFIX_call_f32`/`_f64` has the same layout.
//!
//! A function's input is the runtime parameters (when the kernel reads them at run time, in
//! the order of `Params`' fields), then its arguments in order, each as its `repr(C)` layout
//! lays it out (`JointState`: q then qd; `BodyMotion`: the attitude, ω0, α0, R̈0); its result
//! is the value's entries, matrices by rows, a group's fields in order.

use core::fmt;

/// One function of a kernel's flat entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Function {
    /// The function's name (the typed function of the kernel module).
    pub name: &'static str,
    /// How many of its input's first scalars are the runtime parameters (none when they are
    /// baked).
    pub parameters: usize,
    /// How many scalars its input holds, the parameters included.
    pub inputs: usize,
    /// How many scalars its result holds.
    pub outputs: usize,
}

/// Why a flat call computed nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CallError {
    /// No function has this index (the kernel's `FUNCTIONS` lists them).
    UnknownFunction(usize),
    /// The input is not as long as the function's.
    InputLength {
        /// The function's input length.
        expected: usize,
        /// The slice's.
        got: usize,
    },
    /// The result slice is not as long as the function's result.
    OutputLength {
        /// The function's result length.
        expected: usize,
        /// The slice's.
        got: usize,
    },
}

impl fmt::Display for CallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CallError::UnknownFunction(i) => write!(f, "the kernel has no function {i}"),
            CallError::InputLength { expected, got } => {
                write!(f, "the function's input holds {expected} scalars, not {got}")
            }
            CallError::OutputLength { expected, got } => {
                write!(f, "the function's result holds {expected} scalars, not {got}")
            }
        }
    }
}

impl core::error::Error for CallError {}

/// A flat call's input and result as the arrays of one function, or why they are not.
///
/// # Errors
/// [`CallError::InputLength`] or [`CallError::OutputLength`] when a slice's length is not
/// the function's.
#[allow(clippy::type_complexity)]
pub fn arrays<'a, T, const I: usize, const O: usize>(
    input: &'a [T],
    output: &'a mut [T],
) -> Result<(&'a [T; I], &'a mut [T; O]), CallError> {
    let got = (input.len(), output.len());
    let x = <&[T; I]>::try_from(input).map_err(|_| CallError::InputLength { expected: I, got: got.0 })?;
    let y =
        <&mut [T; O]>::try_from(output).map_err(|_| CallError::OutputLength { expected: O, got: got.1 })?;
    Ok((x, y))
}
