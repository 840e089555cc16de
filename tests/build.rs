//! Regenerates the paper's kernel with other link parameters, as a design study would: the
//! test `changing_a_parameter_changes_the_kernel` compares it with the reference.

use std::path::PathBuf;

fn main() {
    let spec_path = PathBuf::from("../specs/wright1999.yaml");
    println!("cargo:rerun-if-changed={}", spec_path.display());
    let spec = leg_codegen::load_spec(&spec_path).unwrap_or_else(|e| panic!("{e}"));
    let long = spec.with_parameter("L3", 0.42).expect("the spec has L3");
    let text =
        leg_codegen::generate_file(&long, &leg_codegen::Options::default()).unwrap_or_else(|e| panic!("{e}"));
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("wright1999_long_shank.rs");
    std::fs::write(out, text).expect("OUT_DIR is writable");
}
