//! The `leg-codegen` command line: a thin layer over the library.

use clap::{Parser, Subcommand};
use leg_codegen::check::OutputCheck;
use leg_codegen::{Error, Form, Options, Params};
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
        /// Derive the dynamics from the kinematics instead of using the spec's formulas.
        #[arg(long)]
        derived: bool,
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
        Command::Generate { spec, output, runtime, derived } => {
            let spec = leg_codegen::load_spec(&spec)?;
            let params = if runtime { Params::Runtime } else { Params::Baked };
            let form = if derived { Form::Derived } else { Form::Paper };
            let opts = Options { params, form, ..Options::default() };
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
            for form in [Form::Paper, Form::Derived] {
                for params in [Params::Baked, Params::Runtime] {
                    leg_codegen::generate(&spec, &Options { params, form, ..Options::default() })?;
                }
            }
            let gen_time = t0.elapsed();
            let t1 = Instant::now();
            println!(
                "spec `{}` ({} joints): parsed, derived and generated (paper and derived form, baked and runtime) in {:.1} ms",
                spec.name,
                spec.dof(),
                gen_time.as_secs_f64() * 1e3
            );
            println!("{samples} random states (seed {seed}); errors relative to each output's scale");
            let mut failed = Vec::new();
            for (form, title) in
                [(Form::Paper, "paper form (the spec's formulas)"), (Form::Derived, "derived form")]
            {
                let results = leg_codegen::check::check(&spec, form, samples, seed)?;
                if results.is_empty() {
                    println!("\n{title}: the spec writes no formula outputs");
                    continue;
                }
                println!("\n{title} against the Newton–Euler reference");
                table(&results, &mut failed, if form == Form::Derived { "derived " } else { "" });
            }
            let diffs = leg_codegen::check::compare_forms(&spec, samples, seed)?;
            if !diffs.is_empty() {
                println!("\npaper form against derived form, entry by entry");
                println!(
                    "{:<24} {:>10} {:>10} {:>12}  worst entry",
                    "output", "paper ops", "derived", "max diff"
                );
                for d in &diffs {
                    let (entry, diff, state) = d.worst();
                    let verdict = if diff <= 1e-10 { "ok" } else { "DISAGREE" };
                    println!(
                        "{:<24} {:>10} {:>10} {:>12.2e}  [{entry}] at state {state}  {verdict}",
                        d.name,
                        d.ops.0.total(),
                        d.ops.1.total(),
                        diff
                    );
                    if diff > 1e-10 {
                        for (i, &(e, k)) in d.entries.iter().enumerate().filter(|(_, (e, _))| *e > 1e-10) {
                            println!("    entry {i}: {e:.3e} at state {k}");
                        }
                        failed.push(format!("{} (paper vs derived)", d.name));
                    }
                }
            }
            println!("\nchecked in {:.1} ms", t1.elapsed().as_secs_f64() * 1e3);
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

/// Prints one form's results against the reference and records the failures.
fn table(results: &[OutputCheck], failed: &mut Vec<String>, prefix: &str) {
    println!(
        "{:<26} {:>6} {:>5} {:>5} {:>5} {:>6} {:>12} {:>8}  status",
        "output", "ops", "add", "mul", "trig", "depth", "max error", "tol"
    );
    for r in results {
        let err = r.error.map_or("no reference".to_string(), |e| format!("{e:.2e}"));
        let status = match (r.error, r.passed()) {
            (None, _) => "-",
            (Some(_), true) => "ok",
            (Some(_), false) => "MISMATCH",
        };
        println!(
            "{:<26} {:>6} {:>5} {:>5} {:>5} {:>6} {:>12} {:>8.0e}  {status}",
            r.name,
            r.ops.total(),
            r.ops.add,
            r.ops.mul,
            r.ops.trig,
            r.depth,
            err,
            r.tolerance.0
        );
        if !r.passed() {
            failed.push(format!("{prefix}{}", r.name));
            println!("    worst at entry {} of state {} (scale {:.3e})", r.worst.0, r.worst.1, r.scale);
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
