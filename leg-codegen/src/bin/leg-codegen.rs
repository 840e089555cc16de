//! The `leg-codegen` command line: a thin layer over the library.

use clap::{Parser, Subcommand};
use leg_codegen::{Error, Options, Params};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "leg-codegen",
    version,
    about = "Generate and validate leg dynamics kernels from a YAML spec"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print (or write) the generated, formatted kernel source.
    Generate {
        /// The spec file.
        spec: PathBuf,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Read link parameters from a `Params` argument at run time instead of baking them.
        #[arg(long)]
        runtime: bool,
    },
    /// Validate the spec and compare every formula output with the Newton–Euler reference.
    Check {
        /// The spec file.
        spec: PathBuf,
        /// Number of random states.
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        /// Seed of the random states.
        #[arg(long, default_value_t = 1999)]
        seed: u64,
    },
    /// Evaluate JSON lines of states from standard input with the interpreter.
    Eval {
        /// The spec file.
        spec: PathBuf,
    },
}

fn run(cli: Cli) -> Result<bool, Error> {
    match cli.command {
        Command::Generate { spec, output, runtime } => {
            let spec = leg_codegen::load_spec(&spec)?;
            let opts = Options {
                params: if runtime { Params::Runtime } else { Params::Baked },
                ..Options::default()
            };
            let text = leg_codegen::generate_file(&spec, &opts)?;
            match output {
                Some(path) => std::fs::write(&path, text).map_err(|source| Error::Io { path, source })?,
                None => print!("{text}"),
            }
            Ok(true)
        }
        Command::Check { spec, samples, seed } => {
            let t0 = Instant::now();
            let spec = leg_codegen::load_spec(&spec)?;
            for params in [Params::Baked, Params::Runtime] {
                leg_codegen::generate(&spec, &Options { params, ..Options::default() })?;
            }
            let gen_time = t0.elapsed();
            let t1 = Instant::now();
            let results = leg_codegen::check::check(&spec, samples, seed)?;
            println!(
                "spec `{}` ({} joints): parsed and generated (baked and runtime) in {:.1} ms; {samples} random states (seed {seed})",
                spec.name,
                spec.dof(),
                gen_time.as_secs_f64() * 1e3
            );
            println!(
                "{:<26} {:>6} {:>5} {:>5} {:>5} {:>12} {:>8}  status",
                "output", "ops", "add", "mul", "trig", "max error", "tol"
            );
            let mut failed = Vec::new();
            for r in &results {
                let err = r.error.map_or("no reference".to_string(), |e| format!("{e:.2e}"));
                let status = match (r.error, r.passed()) {
                    (None, _) => "-",
                    (Some(_), true) => "ok",
                    (Some(_), false) => "MISMATCH",
                };
                println!(
                    "{:<26} {:>6} {:>5} {:>5} {:>5} {:>12} {:>8.0e}  {status}",
                    r.name,
                    r.ops.total(),
                    r.ops.add,
                    r.ops.mul,
                    r.ops.trig,
                    err,
                    r.tolerance.0
                );
                if !r.passed() {
                    failed.push(r.name.clone());
                    println!(
                        "    worst at entry {} of state {} (scale {:.3e})",
                        r.worst.0, r.worst.1, r.scale
                    );
                }
            }
            println!("checked in {:.1} ms", t1.elapsed().as_secs_f64() * 1e3);
            if failed.is_empty() { Ok(true) } else { Err(Error::Mismatch { outputs: failed }) }
        }
        Command::Eval { spec } => {
            let spec = leg_codegen::load_spec(&spec)?;
            let stdin = std::io::stdin();
            let bad = leg_codegen::eval::eval_stream(&spec, stdin.lock(), std::io::stdout().lock())?;
            if bad > 0 {
                eprintln!("{bad} malformed line(s)");
            }
            Ok(bad == 0)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
