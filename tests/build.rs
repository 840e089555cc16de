//! Generates two kernels for the tests: the paper's leg with other link parameters, as a design
//! study would (`changing_a_parameter_changes_the_kernel`), and a kernel of seeded random
//! formulas, which `tests/properties.rs` compares with the interpreter. Both through the
//! `Builder` a user's build script calls, from specs held in memory.

use std::path::PathBuf;

fn main() {
    let spec_path = PathBuf::from("../specs/wright1999.yaml");
    println!("cargo:rerun-if-changed={}", spec_path.display());
    let spec = leg_codegen::load_spec(&spec_path).unwrap_or_else(|e| panic!("{e}"));
    let long = spec.with_parameter("L3", 0.42).expect("the spec has L3");
    leg_codegen::Builder::from_spec(long)
        .file_name("wright1999_long_shank.rs")
        .write()
        .unwrap_or_else(|e| panic!("{e}"));

    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let yaml = random_spec(RANDOM_SEED, RANDOM_COUNT);
    let path = out.join("random_formulas.yaml");
    std::fs::write(&path, &yaml).expect("OUT_DIR is writable");
    let spec = leg_codegen::parse_spec(&yaml, &path).unwrap_or_else(|e| panic!("{e}"));
    leg_codegen::Builder::from_spec(spec).write().unwrap_or_else(|e| panic!("{e}"));
    println!("cargo:rerun-if-changed=src/random_formulas.rs");
}

const RANDOM_SEED: u64 = 0x1e9_c0de;
const RANDOM_COUNT: usize = 400;

include!("src/random_formulas.rs");
