//! Bad specs through the `leg_kernel!` macro: each error becomes a compile error naming the YAML
//! file, line, column and formula (`tests/ui/*.stderr`). Regenerate the expected output, on
//! purpose only, with `TRYBUILD=overwrite cargo test -p leg-tests --test compile_fail`.
//! The ui crates are built under `target/tests/trybuild/leg-tests`, so their spec paths climb
//! four levels back to the workspace.

#[test]
fn bad_specs_are_compile_errors_with_locations() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
