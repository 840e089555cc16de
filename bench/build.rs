//! Solo-12 as a vehicle, for the whole-body rows; and the paper's leg as C (paper and derived
//! form), for the benchmarks' C rows: written by the
//! generator's builder and compiled with the system's C compiler at the profile's optimisation
//! level (-O3 under `cargo bench`; CI's test-profile build, which only shows that the benchmarks
//! build, takes -O0: 7 s of GCC against 34 s at -O3); no contraction, so it computes the Rust
//! kernels' bits; the baseline x86-64, as the Rust kernels are built.

fn main() {
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // Solo-12 whole, as a vehicle from its URDF (the benchmarks' vehicle rows, against dynibo's
    // floating robot): dynibo's gravity, no friction (dynibo has none).
    let feet = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"].map(String::from).to_vec();
    let mut solo = leg_codegen::urdf::VehicleOptions::new("base_link", feet);
    (solo.legs.gravity, solo.legs.no_friction) = ([0.0, 0.0, -9.80665], true);
    leg_codegen::Builder::from_urdf_vehicle("../tests/urdf/solo12.urdf", solo)
        .out_dir(&out)
        .write()
        .unwrap_or_else(|e| panic!("{e}"));
    // The quadruped vehicle, for the per-output times. (Not the hexapod: its 24 joints'
    // contact-constrained dynamics, 15,811 operations in one function, kept one rustc busy for
    // more than 8 minutes at opt-level 3 with one codegen unit, for every benchmark's build.)
    leg_codegen::Builder::from_vehicle("../specs/quadruped_vehicle.yaml")
        .out_dir(&out)
        .write()
        .unwrap_or_else(|e| panic!("{e}"));
    let spec = "../specs/wright1999.yaml";
    for (prefix, form) in [("c_paper", leg_codegen::Form::Paper), ("c_derived", leg_codegen::Form::Derived)] {
        let source = leg_codegen::Builder::new(spec)
            .form(form)
            .lang(leg_codegen::Lang::C)
            .c_prefix(prefix)
            .out_dir(&out)
            .write()
            .unwrap_or_else(|e| panic!("{e}"));
        cc::Build::new().file(&source).flag("-std=c99").flag("-ffp-contract=off").compile(prefix);
    }
}
