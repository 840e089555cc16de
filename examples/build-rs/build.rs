//! Generates this crate's kernel from its own spec, as a firmware crate would.

fn main() {
    // Runtime parameters: this example tunes link lengths at run time.
    let path = leg_codegen::Builder::new("leg.yaml").params(leg_codegen::ParamMode::Runtime).write();
    if let Err(e) = path {
        // Print every spec error with its line and column, then fail the build.
        eprintln!("{e}");
        std::process::exit(1);
    }
}
