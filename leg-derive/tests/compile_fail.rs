//! Bad specs through the `leg_kernel!` macro: each error becomes a compile error naming the YAML
//! file, line, column and formula (`tests/ui/*.stderr`). Regenerate the expected output, on
//! purpose only, with `TRYBUILD=overwrite cargo test -p leg-derive --test compile_fail`.
//! The ui crates are built under `target/tests/trybuild/leg-derive`, so their spec paths climb
//! four levels back to the workspace. They live in this crate, whose only dependency beside
//! the macro is leg-kernel, because trybuild builds every dependency of the crate holding them
//! again in its own target directory (under leg-tests: its C kernels too, 6 minutes).

#[test]
fn bad_specs_are_compile_errors_with_locations() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
