//! Shared helpers of the validation harness.
