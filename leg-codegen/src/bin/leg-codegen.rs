//! The `leg-codegen` command line: a thin layer over the library.

use clap::{Args, Parser, Subcommand};
use leg_codegen::validate::check::{Report, Settings, Verdict};
use leg_codegen::validate::reference::Chain;
use leg_codegen::validate::sample::Ranges;
use leg_codegen::{Attitude, Base, Error, Form, Options, ParamMode, Spec};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "leg-codegen",
    version,
    about = "Generate, validate and identify leg dynamics kernels from a YAML spec or a URDF"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The kernel to build from a spec.
#[derive(Args)]
struct Kernel {
    /// The spec file.
    spec: PathBuf,
    /// Derive the dynamics from the kinematics instead of using the spec's formulas.
    #[arg(long)]
    derived: bool,
    /// Mount the leg on a fixed base instead of the spec's (no body inputs).
    #[arg(long)]
    fixed_base: bool,
    /// Take the body's attitude in another form than the spec's: euler_321, quaternion,
    /// rotation_matrix or down.
    #[arg(long, value_parser = parse_attitude)]
    attitude: Option<Attitude>,
}

fn parse_vector(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> =
        s.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    v.try_into().map_err(|v: Vec<f64>| format!("three numbers X,Y,Z, found {}", v.len()))
}

fn parse_attitude(s: &str) -> Result<Attitude, String> {
    Attitude::from_name(s).ok_or_else(|| {
        let forms: Vec<&str> = Attitude::ALL.iter().map(|a| a.name()).collect();
        format!("one of {}", forms.join(", "))
    })
}

impl Kernel {
    /// The spec, on the base the options ask for.
    fn load(&self) -> Result<Spec, Error> {
        let spec = leg_codegen::load_spec(&self.spec)?;
        Ok(match (self.fixed_base, self.attitude) {
            (true, _) => spec.with_base(Base::Fixed),
            (false, Some(a)) => spec.with_base(Base::Moving(a)),
            (false, None) => spec,
        })
    }

    fn form(&self) -> Form {
        if self.derived { Form::Derived } else { Form::Paper }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Print (or write) the generated, formatted kernel source.
    Generate {
        #[command(flatten)]
        kernel: Kernel,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Read link parameters from a `Params` argument at run time instead of baking them.
        #[arg(long)]
        runtime: bool,
    },
    /// Validate the spec and compare every output of both forms with the Newton–Euler reference.
    Check {
        #[command(flatten)]
        kernel: Kernel,
        /// Number of random states.
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        /// Seed of the random states.
        #[arg(long, default_value_t = 1999)]
        seed: u64,
        /// Outputs (comma-separated) that may pass without a reference.
        #[arg(long, value_delimiter = ',')]
        allow_unchecked: Vec<String>,
        /// Largest ground force per component, N (default: 10 times the leg's weight).
        #[arg(long)]
        ground_force: Option<f64>,
        /// Largest body acceleration per component, m/s² (default: 5 g).
        #[arg(long)]
        body_acceleration: Option<f64>,
        /// Largest body angular acceleration per component, rad/s² (default 100).
        #[arg(long)]
        body_angular_acceleration: Option<f64>,
        /// Largest body rate per component, rad/s (default 5).
        #[arg(long)]
        body_rate: Option<f64>,
        /// Largest joint rate, rad/s (default 20).
        #[arg(long)]
        joint_rate: Option<f64>,
        /// Largest joint acceleration, rad/s² (default 100).
        #[arg(long)]
        joint_acceleration: Option<f64>,
    },
    /// Import the chain from a base link to a foot link of a URDF as a spec.
    Import {
        /// The URDF file.
        urdf: PathBuf,
        /// The link whose frame is the body frame (where the leg is mounted).
        #[arg(long)]
        base: String,
        /// The link at the end of the leg.
        #[arg(long)]
        foot: String,
        /// The foot point from the foot link's origin, in its frame, m: X,Y,Z.
        #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
        foot_offset: Option<[f64; 3]>,
        /// Gravity in the base frame at identity attitude, m/s²: X,Y,Z (default 0,0,-9.81).
        #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
        gravity: Option<[f64; 3]>,
        /// Write a fixed-base spec (a rig) instead of a moving body.
        #[arg(long)]
        fixed_base: bool,
        /// The attitude form of the moving body: euler_321, quaternion, rotation_matrix or down.
        #[arg(long, value_parser = parse_attitude)]
        attitude: Option<Attitude>,
        /// The spec's name (default: the robot's and the foot link's).
        #[arg(long)]
        name: Option<String>,
        /// Write the spec to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Identify the leg's inertial parameters from logged torques and write a spec with them.
    Identify {
        /// The spec (its kinematics are trusted; its inertials are the starting point).
        spec: PathBuf,
        /// JSON lines of samples: `tau` (the total joint torques) and the state fields `eval` takes.
        data: PathBuf,
        /// The spec to write.
        #[arg(short, long)]
        output: PathBuf,
        /// A picture of measured against predicted torques (SVG).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// The data come from a rig (the body at rest, level): identify the fixed-base leg's
        /// base parameters, and let lines leave the body out.
        #[arg(long)]
        fixed_base: bool,
    },
    /// Design an exciting trajectory for identification on a rig and write it as JSON lines.
    Excite {
        /// The spec.
        spec: PathBuf,
        /// The file to write (`t`, `q`, `qd`, `qdd` per line).
        #[arg(short, long)]
        output: PathBuf,
        /// The trajectory's period, s.
        #[arg(long, default_value_t = 10.0)]
        period: f64,
        /// Fourier harmonics per joint.
        #[arg(long, default_value_t = 5)]
        harmonics: usize,
        /// Samples per second.
        #[arg(long, default_value_t = 100.0)]
        rate: f64,
        /// Candidates the search tries.
        #[arg(long, default_value_t = 400)]
        iterations: usize,
        /// The search's seed.
        #[arg(long, default_value_t = 1997)]
        seed: u64,
    },
    /// Evaluate JSON lines of states from standard input with the interpreter.
    Eval {
        #[command(flatten)]
        kernel: Kernel,
        /// Only these outputs (comma-separated); a line then needs only the fields they read.
        #[arg(long, value_delimiter = ',')]
        outputs: Option<Vec<String>>,
    },
}

fn run(cli: Cli) -> Result<bool, Error> {
    match cli.command {
        Command::Generate { kernel, output, runtime } => {
            let spec = kernel.load()?;
            let params = if runtime { ParamMode::Runtime } else { ParamMode::Baked };
            let opts = Options { params, form: kernel.form(), ..Options::default() };
            if kernel.form() == Form::Paper && spec.outputs.is_empty() {
                eprintln!(
                    "note: `{}` writes no formula outputs: its standard outputs come from --derived",
                    spec.name
                );
            }
            let text = leg_codegen::generate_file(&spec, &opts)?;
            match output {
                Some(path) => std::fs::write(&path, text).map_err(|source| Error::Io { path, source })?,
                None => print!("{text}"),
            }
            Ok(true)
        }
        Command::Check {
            kernel,
            samples,
            seed,
            allow_unchecked,
            ground_force,
            body_acceleration,
            body_angular_acceleration,
            body_rate,
            joint_rate,
            joint_acceleration,
        } => {
            let t0 = Instant::now();
            let spec = kernel.load()?;
            for form in [Form::Paper, Form::Derived] {
                for params in [ParamMode::Baked, ParamMode::Runtime] {
                    leg_codegen::generate(&spec, &Options { params, form, ..Options::default() })?;
                }
            }
            let gen_time = t0.elapsed();
            let t1 = Instant::now();
            let base = match spec.body.base {
                Base::Fixed => "fixed base".to_string(),
                Base::Moving(a) => format!("moving base, attitude `{}`", a.name()),
            };
            println!(
                "spec `{}` ({} joints, {base}, {:.4} kg): parsed, derived and generated (paper and derived form, baked and runtime) in {:.1} ms",
                spec.name,
                spec.dof(),
                spec.leg_mass(),
                gen_time.as_secs_f64() * 1e3
            );
            let mut ranges = Ranges::for_leg(&Chain::from_spec(&spec));
            let set = |slot: &mut f64, v: Option<f64>| *slot = v.unwrap_or(*slot);
            set(&mut ranges.ground_force, ground_force);
            set(&mut ranges.body_acceleration, body_acceleration);
            set(&mut ranges.body_angular_acceleration, body_angular_acceleration);
            set(&mut ranges.body_rate, body_rate);
            set(&mut ranges.joint_rate, joint_rate);
            set(&mut ranges.joint_acceleration, joint_acceleration);
            let settings = Settings { samples, seed, ranges: Some(ranges) };
            println!("{samples} random states (seed {seed}): {ranges}");
            println!("errors relative to each output's scale");
            let mut failed = Vec::new();
            for (form, title) in
                [(Form::Paper, "paper form (the spec's formulas)"), (Form::Derived, "derived form")]
            {
                if form == Form::Paper && spec.outputs.is_empty() {
                    println!("\n{title}: the spec writes no formula outputs");
                    continue;
                }
                let report = leg_codegen::validate::check::check(&spec, form, &settings)?;
                println!("\n{title} against the Newton–Euler reference");
                table(
                    &report,
                    &allow_unchecked,
                    &mut failed,
                    if form == Form::Derived { "derived " } else { "" },
                );
            }
            let diffs = leg_codegen::validate::check::compare_forms(&spec, &settings)?;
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
            if failed.is_empty() {
                Ok(true)
            } else {
                eprintln!("error: outputs that fail the check: {}", failed.join(", "));
                Ok(false)
            }
        }
        Command::Import { urdf, base, foot, foot_offset, gravity, fixed_base, attitude, name, output } => {
            let mut opts = leg_codegen::urdf::ImportOptions::new(base, foot);
            opts.foot_offset = foot_offset.unwrap_or(opts.foot_offset);
            opts.gravity = gravity.unwrap_or(opts.gravity);
            (opts.fixed_base, opts.attitude, opts.name) = (fixed_base, attitude, name);
            let imported = leg_codegen::urdf::import(&urdf, &opts)?;
            let spec = &imported.spec;
            eprintln!(
                "imported `{}`: {} joints ({}), moving mass {:.6} kg",
                spec.name,
                spec.dof(),
                spec.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", "),
                imported.moving_mass
            );
            for note in &imported.notes {
                eprintln!("note: {note}");
            }
            match output {
                Some(path) => {
                    std::fs::write(&path, &imported.yaml).map_err(|source| Error::Io { path, source })?
                }
                None => print!("{}", imported.yaml),
            }
            Ok(true)
        }
        Command::Identify { spec: path, data, output, plot, fixed_base } => {
            let read = |p: &PathBuf| {
                std::fs::read_to_string(p).map_err(|source| Error::Io { path: p.clone(), source })
            };
            let (source, text) = (read(&path)?, read(&data)?);
            let spec = leg_codegen::parse_spec(&source, &path)?;
            let base = if fixed_base { Base::Fixed } else { spec.body.base };
            let samples = leg_codegen::identify::read_samples(&spec, base, &text)?;
            let name = data.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let found = leg_codegen::identify::identify(&spec, base, &samples, &source, &name)?;
            let fit = &found.fit;
            println!(
                "{} samples, {} base parameters, condition number {:.1} (column-scaled, weighted)",
                samples.len(),
                fit.beta.len(),
                fit.condition
            );
            println!("per joint: torque residual RMS / RMS measured");
            for (i, (r, m)) in fit.rms.iter().zip(&fit.rms_measured).enumerate() {
                println!("  q{}: {r:.4e} / {m:.4e} N·m", i + 1);
            }
            println!("base parameters (β = P π): estimate ± standard error");
            let problem = leg_codegen::identify::Problem::new(&spec, base)?;
            for (line, (b, se)) in
                problem.base_parameters.describe().iter().zip(fit.beta.iter().zip(&fit.std_error))
            {
                println!("  {line}: {b:.6e} ± {se:.2e}");
            }
            println!(
                "full set: physically consistent, nearest the spec's values among the best consistent fits (χ² {:.3e} for {} base parameters)",
                found.full.chi2,
                fit.beta.len()
            );
            if found.spec.kept_formulas {
                println!(
                    "wrote {}: the spec with new parameter values (its structure holds)",
                    output.display()
                );
            } else {
                println!("wrote {} in the derived form, because:", output.display());
                for r in &found.spec.reasons {
                    println!("  - {r}");
                }
            }
            std::fs::write(&output, &found.spec.text)
                .map_err(|source| Error::Io { path: output.clone(), source })?;
            if let Some(p) = plot {
                let svg = leg_codegen::identify::plot::svg(
                    fit,
                    &format!("{}: measured and predicted torques", spec.name),
                )?;
                std::fs::write(&p, svg).map_err(|source| Error::Io { path: p.clone(), source })?;
                println!("plotted {}", p.display());
            }
            Ok(true)
        }
        Command::Excite { spec, output, period, harmonics, rate, iterations, seed } => {
            let spec = leg_codegen::load_spec(&spec)?;
            let settings =
                leg_codegen::identify::excite::Settings { period, harmonics, rate, iterations, seed };
            let t = leg_codegen::identify::excite::design(&spec, &settings)?;
            std::fs::write(&output, t.json_lines(rate))
                .map_err(|source| Error::Io { path: output.clone(), source })?;
            println!(
                "wrote {}: {} samples of one {period} s period, {harmonics} harmonics per joint, within the joint limits; base-regressor condition number {:.1} (column-scaled, on a rig)",
                output.display(),
                (period * rate).round(),
                t.condition
            );
            println!(
                "run it on the rig, log `tau`, then: leg-codegen identify SPEC LOG --fixed-base -o IDENTIFIED.yaml"
            );
            Ok(true)
        }
        Command::Eval { kernel, outputs } => {
            let spec = kernel.load()?;
            let form = if kernel.form() == Form::Paper && spec.outputs.is_empty() {
                eprintln!("note: `{}` writes no formula outputs: evaluating its derived form", spec.name);
                Form::Derived
            } else {
                kernel.form()
            };
            let evaluator = leg_codegen::eval::Evaluator::new(&spec, form, outputs.as_deref())?;
            let stdin = std::io::stdin();
            let bad = leg_codegen::eval::eval_stream(&evaluator, stdin.lock(), std::io::stdout().lock())?;
            if bad > 0 {
                eprintln!("{bad} malformed line(s)");
            }
            Ok(bad == 0)
        }
    }
}

/// Prints one form's results against the reference and records the failures.
fn table(report: &Report, allowed: &[String], failed: &mut Vec<String>, prefix: &str) {
    println!(
        "{:<26} {:>6} {:>5} {:>5} {:>5} {:>6} {:>12} {:>8}  status",
        "output", "ops", "add", "mul", "trig", "depth", "max error", "tol"
    );
    for r in &report.outputs {
        let (err, tol, status) = match &r.verdict {
            Verdict::Checked { error, tolerance, .. } => {
                let status = if r.passed(allowed) { "ok" } else { "MISMATCH" };
                (format!("{error:.2e}"), format!("{:.0e}", tolerance.0), status.to_string())
            }
            Verdict::Unchecked { reason: Some(reason), .. } => {
                ("-".into(), "-".into(), format!("unchecked (the spec: {reason})"))
            }
            Verdict::Unchecked { .. } if allowed.contains(&r.name) => {
                ("-".into(), "-".into(), "unchecked (allowed by --allow-unchecked)".into())
            }
            Verdict::Unchecked { suggestion, .. } => {
                let hint = suggestion.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
                (
                    "-".into(),
                    "-".into(),
                    format!(
                        "UNCHECKED: not a standard output, so nothing to compare with{hint}; give it `unchecked: \"why\"` in the spec or pass --allow-unchecked {}",
                        r.name
                    ),
                )
            }
        };
        println!(
            "{:<26} {:>6} {:>5} {:>5} {:>5} {:>6} {:>12} {:>8}  {status}",
            r.name,
            r.ops.total(),
            r.ops.add,
            r.ops.mul,
            r.ops.trig,
            r.depth,
            err,
            tol
        );
        if !r.passed(allowed) {
            failed.push(format!("{prefix}{}", r.name));
            if let Verdict::Checked { scale, worst, .. } = &r.verdict {
                println!("    worst at entry {} of state {} (scale {scale:.3e})", worst.0, worst.1);
            }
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
