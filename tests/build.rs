//! Generates kernels for the tests: the paper's leg with other link parameters, as a design
//! study would (`changing_a_parameter_changes_the_kernel`), a kernel of seeded random
//! formulas, which `tests/properties.rs` compares with the interpreter (both from specs held in
//! memory), and the vehicles' whole-body kernels, all through the `Builder` a user's build
//! script calls.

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

    // The vehicles' whole-body kernels (tests/vehicle.rs calls them).
    for vehicle in ["hexapod", "quadruped_vehicle"] {
        leg_codegen::Builder::from_vehicle(format!("../specs/{vehicle}.yaml"))
            .write()
            .unwrap_or_else(|e| panic!("{e}"));
    }

    c_kernels(&out);
}

/// The kernels `tests/c.rs` compares in C and Rust: each as a Rust module with the flat entry
/// and as C (prefix `c_<name>`), compiled as the bit-for-bit build (C99, every warning an
/// error, no contraction; at -O0, as C's IEEE arithmetic gives the same bits at every level
/// and GCC takes 34 s at -O2 on the TALOS leg's 2.8 MB against 7 s) and, for three of them, as
/// `<name>_native` with `-O3 -march=native` (FMA allowed).
/// The sources are also compiled, not linked, as C++17. tests/c.rs runs when they were built
/// (cfg `c_kernels`): in the test profile, given a C compiler (without one it says so). A
/// release build of this crate, as the benchmarks' dependency, has no use for them.
fn c_kernels(out: &std::path::Path) {
    use leg_codegen::{Attitude, Base, Builder, Form, Lang, ParamMode, urdf::ImportOptions};
    println!("cargo:rustc-check-cfg=cfg(c_kernels)");
    if std::env::var("PROFILE").is_ok_and(|p| p == "release") {
        return;
    }
    let compiler = cc::Build::new().get_compiler();
    if std::process::Command::new(compiler.path()).arg("--version").output().is_err() {
        println!(
            "cargo:warning=no C compiler ({}): tests/c.rs skips the C kernels",
            compiler.path().display()
        );
        return;
    }
    let math = out.join("math.yaml");
    std::fs::write(&math, MATH_SPEC).expect("OUT_DIR is writable");
    let math = leg_codegen::parse_spec(MATH_SPEC, &math).unwrap_or_else(|e| panic!("{e}"));
    let paper = || Builder::new("../specs/wright1999.yaml");
    let talos = ImportOptions::new("base_link", "left_sole_link");
    println!("cargo:rerun-if-changed=urdf/talos_reduced.urdf");
    let kernels: [(&str, Builder); 7] = [
        ("math", Builder::from_spec(math)),
        ("paper", paper()),
        ("paper_runtime", paper().params(ParamMode::Runtime)),
        ("derived", paper().form(Form::Derived)),
        ("fixed", paper().form(Form::Derived).base(Base::Fixed)),
        (
            "quadruped_quaternion",
            Builder::new("../specs/quadruped.yaml")
                .form(Form::Derived)
                .base(Base::Moving(Attitude::Quaternion)),
        ),
        ("talos_leg", Builder::from_urdf("urdf/talos_reduced.urdf", talos).form(Form::Derived)),
    ];
    println!("cargo:rustc-link-search=native={}", out.display());
    // (source, library, flags, optimisation level): compiled two at a time below.
    let mut jobs: Vec<(std::path::PathBuf, String, &[&str], u32)> = Vec::new();
    for (name, builder) in kernels {
        let builder = builder.out_dir(out).flat(true);
        builder.clone().file_name(format!("c_{name}.rs")).write().unwrap_or_else(|e| panic!("{e}"));
        let c = |prefix: &str| {
            builder.clone().lang(Lang::C).c_prefix(prefix).write().unwrap_or_else(|e| panic!("{e}"))
        };
        let exact = format!("c_{name}");
        jobs.push((c(&exact), exact, &["-ffp-contract=off"], 0));
        if NATIVE.contains(&name) {
            let native = format!("c_{name}_native");
            jobs.push((c(&native), native, &["-march=native", "-ffp-contract=fast"], 3));
        }
        if name == "math" {
            // The software square root of targets without one in hardware.
            jobs.push((c("c_math_soft"), "c_math_soft".into(), &["-ffp-contract=off", "-DLEG_SOFT_MATH"], 0));
        }
    }
    println!("cargo:rustc-cfg=c_kernels");
    let next = std::sync::Mutex::new(jobs.iter());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                while let Some((source, lib, flags, opt)) = { next.lock().expect("no job panicked").next() } {
                    compile_c(source, lib, flags, *opt);
                    if !lib.ends_with("_native") && lib != "c_math_soft" {
                        compile_cxx(source);
                    }
                }
            });
        }
    });
}

/// The kernels also built with `-O3 -march=native` (contraction on), compared with a tolerance:
/// the math functions, the derived paper leg, and a quaternion attitude.
const NATIVE: [&str; 3] = ["math", "derived", "quadruped_quaternion"];

/// Compiles one C kernel as C99 with every warning an error, into a static library that
/// tests/c.rs's `#[link]` names (not linked into every test through the library).
fn compile_c(source: &std::path::Path, lib: &str, flags: &[&str], opt: u32) {
    let mut b = cc::Build::new();
    b.cargo_metadata(false).opt_level(opt).file(source);
    for f in ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"].iter().chain(flags) {
        b.flag(f);
    }
    b.compile(lib);
}

/// Checks that a C kernel compiles as C++17, every warning an error (not linked: its
/// functions have C linkage, as the C build's).
fn compile_cxx(source: &std::path::Path) {
    let cxx = cc::Build::new().cpp(true).get_compiler();
    let status = std::process::Command::new(cxx.path())
        .args(["-x", "c++", "-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fsyntax-only"])
        .arg(source)
        .status()
        .unwrap_or_else(|e| panic!("runs {}: {e}", cxx.path().display()));
    assert!(status.success(), "{} does not compile as C++17", source.display());
}

/// Every math function the C writer brings, on the joint angles alone, for tests/c.rs's
/// hostile arguments (huge, tiny, subnormal, infinite, NaN).
const MATH_SPEC: &str = "name: math
body:
  gravity: 9.81
  shoulder: [0, 0, 0]
links:
  - {axis: [0, 0, 1], tip: [0.1, 0, 0], com: [0.05, 0, 0], mass: 1, inertia: [0.001, 0.01, 0.01]}
  - {axis: [0, 0, 1], tip: [0.1, 0, 0], com: [0.05, 0, 0], mass: 1, inertia: [0.001, 0.01, 0.01]}
outputs:
  functions:
    doc: Each function of one argument, then atan2 and the sine and cosine of one angle together.
    value: [\"sin(q1)\", \"cos(q1)\", \"tan(q1)\", \"asin(q1)\", \"acos(q1)\", \"sqrt(q1)\", \"abs(q1)\", \"tanh(q1)\", \"sign(q1)\", \"atan2(q1, q2)\", \"sin(q2) * cos(q2)\"]
";

const RANDOM_SEED: u64 = 0x1e9_c0de;
const RANDOM_COUNT: usize = 400;

include!("src/random_formulas.rs");
