//! The `leg-codegen` command line: a thin layer over the library, one function per subcommand.
//!
//! Its contract (docs/contract.md): exit status 0 only for a valid result; results on standard
//! output, notes and errors on standard error; a closed standard output (`… | head`) ends the
//! command quietly.

use clap::{Args, Parser, Subcommand};
use leg_codegen::validate::check::{FORMS_AGREE, Report, Settings, Verdict};
use leg_codegen::validate::reference::Chain;
use leg_codegen::validate::sample::Ranges;
use leg_codegen::{Attitude, Base, Error, Form, Lang, Options, ParamMode, Spec};
use std::io::Write;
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

/// A finite number.
fn parse_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{v} is not a finite number")),
        Err(e) => Err(e.to_string()),
    }
}

/// A finite number above zero.
fn parse_positive(s: &str) -> Result<f64, String> {
    let v = parse_finite(s)?;
    if v > 0.0 { Ok(v) } else { Err(format!("{v} is not above zero")) }
}

/// Three finite numbers X,Y,Z.
fn parse_vector(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s.split(',').map(parse_finite).collect::<Result<_, _>>()?;
    v.try_into().map_err(|v: Vec<f64>| format!("three numbers X,Y,Z, found {}", v.len()))
}

fn parse_attitude(s: &str) -> Result<Attitude, String> {
    Attitude::from_name(s).ok_or_else(|| {
        let forms: Vec<&str> = Attitude::ALL.iter().map(|a| a.name()).collect();
        format!("one of {}", forms.join(", "))
    })
}

impl Kernel {
    fn load(&self) -> Result<Spec, Error> {
        leg_codegen::load_spec(&self.spec)
    }

    /// The vehicle, if the file is a vehicle spec (its top-level key is `vehicle`); the flags
    /// that choose a leg's kernel are refused for it.
    fn vehicle(&self) -> Result<Option<leg_codegen::Vehicle>, Error> {
        let text = leg_codegen::spec::read::read_source(&self.spec)?;
        if !leg_codegen::spec::vehicle::is_vehicle(&text) {
            return Ok(None);
        }
        if self.fixed_base || self.attitude.is_some() {
            return Err(Error::Option {
                option: if self.fixed_base { "fixed-base" } else { "attitude" },
                message: "a vehicle floats, its attitude a quaternion: the flag is for a leg's kernel".into(),
            });
        }
        leg_codegen::spec::vehicle::parse_vehicle(&text, &self.spec).map(Some)
    }

    fn form(&self) -> Form {
        if self.derived { Form::Derived } else { Form::Paper }
    }

    /// The kernel the flags ask for, in `form` with `params`.
    fn options(&self, form: Form, params: ParamMode) -> Options {
        let base = leg_codegen::requested_base(self.fixed_base, self.attitude);
        Options { params, form, base, ..Options::default() }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Print (or write) the generated, formatted kernel source.
    Generate(GenerateArgs),
    /// Validate the spec and compare every output of both forms with the Newton–Euler reference.
    Check(CheckArgs),
    /// Import the chain from a base link to a foot link of a URDF as a spec.
    Import(ImportArgs),
    /// Identify the leg's inertial parameters from logged torques and write a spec with them.
    Identify(IdentifyArgs),
    /// Design an exciting trajectory for identification on a rig and write it as JSON lines.
    Excite(ExciteArgs),
    /// Evaluate JSON lines of states from standard input with the interpreter.
    Eval(EvalArgs),
    /// Simulate the leg (its derived form, interpreted) through a scenario, or passively from
    /// flags, and log every step as JSON lines.
    Simulate(SimulateArgs),
    /// Optimise the spec's free parameters for a walking task (docs/design.md) and write the
    /// improved spec.
    Design(DesignArgs),
}

#[derive(Args)]
struct GenerateArgs {
    #[command(flatten)]
    kernel: Kernel,
    /// Rust: write to this file instead of standard output. C: the directory to write
    /// PREFIX.h and PREFIX.c into (created if absent).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Read link parameters from a `Params` argument at run time instead of baking them.
    #[arg(long)]
    runtime: bool,
    /// The language: rust (a module over leg-kernel) or c (C99, freestanding, f32 and f64).
    #[arg(long, default_value = "rust", value_parser = parse_lang)]
    lang: Lang,
    /// The prefix of the C names and files (default: the spec's name).
    #[arg(long, value_parser = parse_identifier)]
    prefix: Option<String>,
    /// Also write the flat entry: every function by index on runs of scalars (Rust `call`,
    /// C `PREFIX_call_f32`/`_f64`), for bindings to other languages.
    #[arg(long)]
    flat: bool,
}

fn parse_lang(s: &str) -> Result<Lang, String> {
    match s {
        "rust" => Ok(Lang::Rust),
        "c" => Ok(Lang::C),
        _ => Err("one of rust, c".into()),
    }
}

/// A C identifier.
fn parse_identifier(s: &str) -> Result<String, String> {
    let mut chars = s.chars();
    let first_ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if first_ok && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(s.to_string())
    } else {
        Err("a C identifier: letters, digits and `_`, not starting with a digit".into())
    }
}

#[derive(Args)]
struct CheckArgs {
    #[command(flatten)]
    kernel: Kernel,
    /// Number of random states (1 to 1,000,000).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    samples: u32,
    /// Seed of the random states.
    #[arg(long, default_value_t = 1999)]
    seed: u64,
    /// Outputs (comma-separated) that may pass without a reference.
    #[arg(long, value_delimiter = ',')]
    allow_unchecked: Vec<String>,
    /// Largest ground force per component, N (default: 10 times the leg's weight).
    #[arg(long, value_parser = parse_positive)]
    ground_force: Option<f64>,
    /// Largest body acceleration per component, m/s² (default: 5 g).
    #[arg(long, value_parser = parse_positive)]
    body_acceleration: Option<f64>,
    /// Largest body angular acceleration per component, rad/s² (default 100).
    #[arg(long, value_parser = parse_positive)]
    body_angular_acceleration: Option<f64>,
    /// Largest body rate per component, rad/s (default 5).
    #[arg(long, value_parser = parse_positive)]
    body_rate: Option<f64>,
    /// Largest joint rate, rad/s (default 20).
    #[arg(long, value_parser = parse_positive)]
    joint_rate: Option<f64>,
    /// Largest joint acceleration, rad/s² (default 100).
    #[arg(long, value_parser = parse_positive)]
    joint_acceleration: Option<f64>,
}

#[derive(Args)]
struct ImportArgs {
    /// The URDF file.
    urdf: PathBuf,
    /// The link whose frame is the body frame (where the leg is mounted).
    #[arg(long)]
    base: String,
    /// The link at the end of the leg.
    #[arg(long)]
    foot: Option<String>,
    /// Import the whole robot as a vehicle: the body on `--base` (everything fixed to it
    /// merged) and one leg to each of `--feet`.
    #[arg(long)]
    vehicle: bool,
    /// A vehicle's feet, one leg each, in this order: LINK,LINK,…
    #[arg(long, value_delimiter = ',')]
    feet: Vec<String>,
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
    /// Lock joints, taken as fixed at a value (rad or m, default 0), their bodies merged, as
    /// Pinocchio's reduced model does: JOINT[=VALUE],…; alone, every joint that branches off
    /// the chain at 0.
    #[arg(long, num_args = 0..=1, default_missing_value = "", value_name = "JOINT[=VALUE],…", value_parser = parse_locks)]
    lock: Vec<Vec<(String, f64)>>,
    /// Replace an inertia no rigid body has (a URDF's) by the nearest physically consistent one,
    /// printing the change; by default it is imported as it is, with a warning.
    #[arg(long)]
    repair_inertia: bool,
    /// Leave each joint's <dynamics damping friction> out (a comment), instead of importing it
    /// as the joint's viscous and Coulomb friction (an `actuator` section).
    #[arg(long)]
    no_friction: bool,
    /// An SRDF whose <rotor_params> give the joints' rotor inertia and gear ratio (Pinocchio's
    /// convention; the reflected rotor model).
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// A YAML file mapping joint names to `actuator` sections (gear, rotor, friction;
    /// docs/spec.md, "Actuators"), for a robot whose URDF carries none.
    #[arg(long)]
    actuators: Option<PathBuf>,
    /// Write the spec to this file instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// `JOINT[=VALUE],…` (empty: every branch).
fn parse_locks(s: &str) -> Result<Vec<(String, f64)>, String> {
    s.split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| match t.split_once('=') {
            Some((j, v)) => Ok((j.trim().to_string(), parse_finite(v)?)),
            None => Ok((t.to_string(), 0.0)),
        })
        .collect()
}

#[derive(Args)]
struct IdentifyArgs {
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
}

#[derive(Args)]
struct ExciteArgs {
    /// The spec.
    spec: PathBuf,
    /// The file to write (`t`, `q`, `qd`, `qdd` per line).
    #[arg(short, long)]
    output: PathBuf,
    /// The trajectory's period, s.
    #[arg(long, default_value_t = 10.0, value_parser = parse_positive)]
    period: f64,
    /// Fourier harmonics per joint.
    #[arg(long, default_value_t = 5)]
    harmonics: usize,
    /// Samples per second.
    #[arg(long, default_value_t = 100.0, value_parser = parse_positive)]
    rate: f64,
    /// Candidates the search tries.
    #[arg(long, default_value_t = 400)]
    iterations: usize,
    /// The search's seed.
    #[arg(long, default_value_t = 1997)]
    seed: u64,
}

#[derive(Args)]
struct EvalArgs {
    #[command(flatten)]
    kernel: Kernel,
    /// Only these outputs (comma-separated); a line then needs only the fields they read.
    #[arg(long, value_delimiter = ',')]
    outputs: Option<Vec<String>>,
}

#[derive(Args)]
struct SimulateArgs {
    /// The spec.
    spec: PathBuf,
    /// The scenario (docs/simulation.md, "From the command line"); without one, the passive leg
    /// (no torque, no ground, the body at rest) from --q0, --qd0, --duration and --dt.
    scenario: Option<PathBuf>,
    /// The log to write: one JSON line per logged step.
    #[arg(short, long)]
    output: PathBuf,
    /// A picture of the run (SVG): joint angles and references, torques, ground force, foot
    /// path, kinetic energy.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Without a scenario: the joint angles at the start, rad (comma-separated, one per joint).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = parse_finite, conflicts_with = "scenario")]
    q0: Option<Vec<f64>>,
    /// Without a scenario: the joint rates at the start, rad/s (default zero).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = parse_finite, conflicts_with = "scenario")]
    qd0: Option<Vec<f64>>,
    /// Without a scenario: how long, s.
    #[arg(long, value_parser = parse_finite, conflicts_with = "scenario")]
    duration: Option<f64>,
    /// Without a scenario: the time step, s.
    #[arg(long, value_parser = parse_positive, conflicts_with = "scenario")]
    dt: Option<f64>,
    /// Without a scenario: rk4 or semi_implicit_euler.
    #[arg(long, value_parser = parse_integrator, conflicts_with = "scenario")]
    integrator: Option<leg_sim::Integrator>,
    /// Without a scenario: log every k-th step (and the last).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000), conflicts_with = "scenario")]
    log_every: Option<u64>,
}

#[derive(Args)]
struct DesignArgs {
    /// The spec.
    spec: PathBuf,
    /// The task: the gait, the stance force, the moving joints, the free parameters with their
    /// bounds, the objective (docs/design.md, "The task file").
    task: PathBuf,
    /// The spec to write: the same text with the optimum's parameter values.
    #[arg(short, long)]
    output: PathBuf,
    /// A picture of the moving joints' torques over the stride, before and after (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
}

fn parse_integrator(s: &str) -> Result<leg_sim::Integrator, String> {
    match s {
        "rk4" => Ok(leg_sim::Integrator::Rk4),
        "semi_implicit_euler" => Ok(leg_sim::Integrator::SemiImplicitEuler),
        _ => Err("one of rk4, semi_implicit_euler".into()),
    }
}

/// Standard output, each failure to write it an error naming it (a closed pipe is told apart
/// in `main`).
struct Out(std::io::BufWriter<std::io::Stdout>);

impl Out {
    fn text(&mut self, text: &str) -> Result<(), Error> {
        self.0.write_all(text.as_bytes()).map_err(stdout_error)
    }

    fn line(&mut self, text: impl std::fmt::Display) -> Result<(), Error> {
        writeln!(self.0, "{text}").map_err(stdout_error)
    }
}

fn stdout_error(source: std::io::Error) -> Error {
    Error::Stream { stream: leg_codegen::Stream::Output, source }
}

/// A note on standard error; a closed standard error loses the note, nothing else.
fn note(text: impl std::fmt::Display) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

fn write_file(path: &PathBuf, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|source| Error::Io { path: path.clone(), source })
}

fn generate(a: GenerateArgs, out: &mut Out) -> Result<bool, Error> {
    if let Some(vehicle) = a.kernel.vehicle()? {
        let refused = [(a.runtime, "runtime"), (a.lang == Lang::C, "lang"), (a.prefix.is_some(), "prefix")];
        if let Some((_, option)) = refused.into_iter().find(|(on, _)| *on) {
            return Err(Error::Option {
                option,
                message: "a vehicle's kernel is Rust with its parameters baked (runtime parameters and C are for legs)".into(),
            });
        }
        let emit = leg_codegen::EmitOptions { flat: a.flat, ..Default::default() };
        let text = leg_codegen::generate_vehicle_file(&vehicle, &emit)?;
        match a.output {
            Some(path) => write_file(&path, &text)?,
            None => out.text(&text)?,
        }
        return Ok(true);
    }
    let spec = a.kernel.load()?;
    let params = if a.runtime { ParamMode::Runtime } else { ParamMode::Baked };
    let opts = a.kernel.options(a.kernel.form(), params);
    if a.kernel.form() == Form::Paper && spec.outputs.is_empty() {
        note(format!(
            "note: `{}` writes no formula outputs: its standard outputs come from --derived",
            spec.name
        ));
    }
    if a.lang == Lang::C {
        let Some(dir) = a.output else {
            return Err(Error::Option {
                option: "output",
                message: "C is two files: give the directory to write them into (`-o DIR`)".into(),
            });
        };
        let opts = leg_codegen::Options {
            emit: leg_codegen::EmitOptions { c_prefix: a.prefix.clone(), flat: a.flat, ..opts.emit },
            ..opts
        };
        let files = leg_codegen::generate_c(&spec, &opts)?;
        std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
        let stem = a.prefix.unwrap_or_else(|| spec.name.clone());
        for (ext, text) in [("h", &files.header), ("c", &files.source)] {
            leg_codegen::write_if_changed(&dir.join(format!("{stem}.{ext}")), text)?;
        }
        return Ok(true);
    }
    if a.prefix.is_some() {
        return Err(Error::Option { option: "prefix", message: "names C kernels only (`--lang c`)".into() });
    }
    let opts = leg_codegen::Options { emit: leg_codegen::EmitOptions { flat: a.flat, ..opts.emit }, ..opts };
    let text = leg_codegen::generate_file(&spec, &opts)?;
    match a.output {
        Some(path) => write_file(&path, &text)?,
        None => out.text(&text)?,
    }
    Ok(true)
}

fn check(a: CheckArgs, out: &mut Out) -> Result<bool, Error> {
    let t0 = Instant::now();
    if let Some(vehicle) = a.kernel.vehicle()? {
        return check_vehicle(&a, &vehicle, out);
    }
    let spec = a.kernel.load()?;
    // `--derived` checks that form alone: a fixed base or an attitude the spec's formulas do not
    // read leaves the paper form ungenerable, and the error says to ask for the derived one.
    let forms: &[Form] = if a.kernel.derived { &[Form::Derived] } else { &[Form::Paper, Form::Derived] };
    for &form in forms {
        if form == Form::Paper && spec.has_actuators() {
            continue;
        }
        for params in [ParamMode::Baked, ParamMode::Runtime] {
            leg_codegen::generate(&spec, &a.kernel.options(form, params))?;
        }
    }
    let gen_time = t0.elapsed();
    let t1 = Instant::now();
    let base = match a.kernel.options(a.kernel.form(), ParamMode::Baked).base_of(&spec) {
        Base::Fixed => "fixed base".to_string(),
        Base::Moving(a) => format!("moving base, attitude `{}`", a.name()),
    };
    out.line(format!(
        "spec `{}` ({} joints, {base}, {:.4} kg): parsed, derived and generated ({}, baked and runtime) in {:.1} ms",
        spec.name,
        spec.dof(),
        spec.leg_mass(),
        if a.kernel.derived || spec.has_actuators() { "derived form" } else { "paper and derived form" },
        gen_time.as_secs_f64() * 1e3
    ))?;
    let mut ranges = Ranges::for_leg(&Chain::from_spec(&spec));
    let set = |slot: &mut f64, v: Option<f64>| *slot = v.unwrap_or(*slot);
    set(&mut ranges.ground_force, a.ground_force);
    set(&mut ranges.body_acceleration, a.body_acceleration);
    set(&mut ranges.body_angular_acceleration, a.body_angular_acceleration);
    set(&mut ranges.body_rate, a.body_rate);
    set(&mut ranges.joint_rate, a.joint_rate);
    set(&mut ranges.joint_acceleration, a.joint_acceleration);
    let samples = a.samples as usize;
    let settings = Settings { samples, seed: a.seed, ranges: Some(ranges) };
    out.line(format!("{samples} random states (seed {}): {ranges}", a.seed))?;
    out.line("errors relative to each output's scale")?;
    let mut failed = Vec::new();
    for (form, title) in [(Form::Paper, "paper form (the spec's formulas)"), (Form::Derived, "derived form")]
    {
        if !forms.contains(&form) {
            continue;
        }
        if form == Form::Paper && spec.outputs.is_empty() {
            out.line(format!("\n{title}: the spec writes no formula outputs"))?;
            continue;
        }
        if form == Form::Paper && spec.has_actuators() {
            out.line(format!(
                "\n{title}: not generated, the spec declares actuators and the paper's formulas are a rigid leg's"
            ))?;
            continue;
        }
        let report =
            leg_codegen::validate::check::check(&spec, &a.kernel.options(form, ParamMode::Baked), &settings)?;
        out.line(format!("\n{title} against the Newton–Euler reference"))?;
        let prefix = if form == Form::Derived { "derived " } else { "" };
        table(out, &report, &a.allow_unchecked, &mut failed, prefix)?;
    }
    let diffs = if a.kernel.derived {
        Vec::new()
    } else {
        leg_codegen::validate::check::compare_forms(
            &spec,
            &a.kernel.options(Form::Paper, ParamMode::Baked),
            &settings,
        )?
    };
    if !diffs.is_empty() {
        out.line("\npaper form against derived form, entry by entry")?;
        out.line(format!(
            "{:<24} {:>10} {:>10} {:>12}  worst entry",
            "output", "paper ops", "derived", "max diff"
        ))?;
        for d in &diffs {
            let (entry, diff, state) = d.worst();
            let verdict = if d.agrees() { "ok" } else { "DISAGREE" };
            out.line(format!(
                "{:<24} {:>10} {:>10} {:>12.2e}  [{entry}] at state {state}  {verdict}",
                d.name,
                d.ops.0.total(),
                d.ops.1.total(),
                diff
            ))?;
            if !d.agrees() {
                for (i, &(e, k)) in d.entries.iter().enumerate().filter(|(_, (e, _))| *e > FORMS_AGREE) {
                    out.line(format!("    entry {i}: {e:.3e} at state {k}"))?;
                }
                failed.push(format!("{} (paper vs derived)", d.name));
            }
        }
    }
    checked(out, t1, &failed)
}

/// The end of a check's report: how long the comparison took, and the outputs that failed it
/// (the command's verdict: `false` when any did).
fn checked(out: &mut Out, started: Instant, failed: &[impl AsRef<str>]) -> Result<bool, Error> {
    out.line(format!("\nchecked in {:.1} ms", started.elapsed().as_secs_f64() * 1e3))?;
    if failed.is_empty() {
        return Ok(true);
    }
    let names: Vec<&str> = failed.iter().map(AsRef::as_ref).collect();
    note(format!("error: outputs that fail the check: {}", names.join(", ")));
    Ok(false)
}

/// `check` of a vehicle: every whole-body output of its kernel against the spatial-vector
/// reference of the whole tree.
fn check_vehicle(a: &CheckArgs, vehicle: &leg_codegen::Vehicle, out: &mut Out) -> Result<bool, Error> {
    let ranges = [
        a.ground_force,
        a.body_acceleration,
        a.body_angular_acceleration,
        a.body_rate,
        a.joint_rate,
        a.joint_acceleration,
    ];
    if ranges.iter().any(Option::is_some) {
        return Err(Error::Option {
            option: "ranges",
            message: "a vehicle's states have fixed ranges (docs/spec.md, \"Vehicles\"); the range flags are for legs".into(),
        });
    }
    let t0 = Instant::now();
    leg_codegen::generate_vehicle(vehicle, &leg_codegen::EmitOptions::default())?;
    let legs: Vec<String> = vehicle.legs.iter().map(|l| format!("{} ({})", l.name, l.spec.dof())).collect();
    out.line(format!(
        "vehicle `{}`: {} legs, {} joints ({}), body {:.4} kg; derived and generated in {:.1} ms",
        vehicle.name,
        vehicle.legs.len(),
        vehicle.dof(),
        legs.join(", "),
        vehicle.body.mass,
        t0.elapsed().as_secs_f64() * 1e3
    ))?;
    let t1 = Instant::now();
    let samples = a.samples as usize;
    let report = leg_codegen::validate::vehicle::check_vehicle(vehicle, samples, a.seed)?;
    out.line(format!(
        "{samples} random states (seed {}), against the spatial-vector reference (RNEA, CRBA over the tree)",
        a.seed
    ))?;
    out.line("errors relative to each output's largest entry")?;
    out.line(format!("{:<26} {:>8} {:>12} {:>8}  verdict", "output", "ops", "max error", "tol"))?;
    let mut failed = Vec::new();
    for c in &report {
        let verdict = if c.passes() { "ok" } else { "FAIL" };
        out.line(format!(
            "{:<26} {:>8} {:>12.2e} {:>8.0e}  {verdict} (worst at state {})",
            c.name,
            c.ops.total(),
            c.max,
            c.tolerance,
            c.at
        ))?;
        if !c.passes() {
            failed.push(c.name);
        }
    }
    checked(out, t1, &failed)
}

fn import(a: ImportArgs, out: &mut Out) -> Result<bool, Error> {
    if a.vehicle {
        return import_vehicle(a, out);
    }
    let Some(foot) = a.foot.clone() else {
        return Err(Error::Option { option: "foot", message: "the leg's foot link is required (`--foot LINK`), or import a whole robot with `--vehicle --feet LINK,…`".into() });
    };
    if !a.feet.is_empty() {
        return Err(Error::Option {
            option: "feet",
            message: "names a vehicle's feet: add `--vehicle`, or give one leg's `--foot`".into(),
        });
    }
    let mut opts = leg_codegen::urdf::ImportOptions::new(a.base.clone(), foot);
    opts.foot_offset = a.foot_offset.unwrap_or(opts.foot_offset);
    (opts.fixed_base, opts.attitude, opts.name) = (a.fixed_base, a.attitude, a.name.clone());
    shared_import_options(&a, &mut opts);
    let imported = leg_codegen::urdf::import(&a.urdf, &opts)?;
    let spec = &imported.spec;
    note(format!(
        "imported `{}`: {} joints ({}), moving mass {:.6} kg",
        spec.name,
        spec.dof(),
        spec.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", "),
        imported.moving_mass
    ));
    imported_to(&a.output, &imported.warnings, &imported.notes, &imported.yaml, out)
}

/// What a leg's and a vehicle's import take alike: gravity, locks, inertia repair, friction,
/// rotors and drives.
fn shared_import_options(a: &ImportArgs, opts: &mut leg_codegen::urdf::ImportOptions) {
    opts.gravity = a.gravity.unwrap_or(opts.gravity);
    opts.lock.branches = a.lock.iter().any(Vec::is_empty);
    opts.lock.joints = a.lock.iter().flatten().cloned().collect();
    (opts.repair_inertia, opts.no_friction) = (a.repair_inertia, a.no_friction);
    (opts.srdf, opts.actuators) = (a.srdf.clone(), a.actuators.clone());
}

/// An import's warnings and notes on standard error, its text to `output` or standard output.
fn imported_to(
    output: &Option<PathBuf>,
    warnings: &[String],
    notes: &[String],
    yaml: &str,
    out: &mut Out,
) -> Result<bool, Error> {
    for w in warnings {
        note(format!("warning: {w}"));
    }
    for n in notes {
        note(format!("note: {n}"));
    }
    match output {
        Some(path) => write_file(path, yaml)?,
        None => out.text(yaml)?,
    }
    Ok(true)
}

/// `import --vehicle`: the body on `--base` and a leg to each of `--feet`.
fn import_vehicle(a: ImportArgs, out: &mut Out) -> Result<bool, Error> {
    let leg_only = [
        (a.foot.is_some(), "foot", "a vehicle has a leg to each of `--feet`"),
        (a.foot_offset.is_some(), "foot-offset", "is for one leg's import"),
        (a.fixed_base, "fixed-base", "a vehicle floats"),
        (a.attitude.is_some(), "attitude", "a vehicle's attitude is a quaternion"),
    ];
    if let Some((_, option, why)) = leg_only.into_iter().find(|(on, ..)| *on) {
        return Err(Error::Option { option, message: format!("not with `--vehicle`: {why}") });
    }
    let mut opts = leg_codegen::urdf::VehicleOptions::new(a.base.clone(), a.feet.clone());
    opts.name = a.name.clone();
    shared_import_options(&a, &mut opts.legs);
    let imported = leg_codegen::urdf::import_vehicle(&a.urdf, &opts)?;
    let v = &imported.vehicle;
    let legs: Vec<String> = v.legs.iter().map(|l| format!("{} ({} joints)", l.name, l.spec.dof())).collect();
    note(format!("imported vehicle `{}`: body {:.6} kg, legs {}", v.name, v.body.mass, legs.join(", ")));
    imported_to(&a.output, &imported.warnings, &imported.notes, &imported.yaml, out)
}

fn identify(a: IdentifyArgs, out: &mut Out) -> Result<bool, Error> {
    let source = leg_codegen::spec::read::read_source(&a.spec)?;
    let text = leg_codegen::identify::read_log(&a.data)?;
    let spec = leg_codegen::parse_spec(&source, &a.spec)?;
    let base = if a.fixed_base { Base::Fixed } else { spec.body.base };
    let setup = leg_codegen::identify::Setup::new(&spec, base)?;
    let samples = setup.read_samples(&text)?;
    let name = a.data.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let found = leg_codegen::identify::identify(&spec, &setup, &samples, &source, &name)?;
    let fit = &found.fit;
    out.line(format!(
        "{} samples, {} base parameters, condition number {:.1} (column-scaled, weighted)",
        samples.len(),
        fit.beta.len(),
        fit.condition
    ))?;
    out.line("per joint: torque residual RMS / RMS measured")?;
    for (i, (r, m)) in fit.rms.iter().zip(&fit.rms_measured).enumerate() {
        out.line(format!("  q{}: {r:.4e} / {m:.4e} N·m", i + 1))?;
    }
    out.line("base parameters (β = P π): estimate ± standard error")?;
    for (line, (b, se)) in found.base_parameters.describe().iter().zip(fit.beta.iter().zip(&fit.std_error)) {
        out.line(format!("  {line}: {b:.6e} ± {se:.2e}"))?;
    }
    out.line(format!(
        "full set: physically consistent, nearest the spec's values among the best consistent fits (χ² {:.3e} for {} base parameters)",
        found.full.chi2,
        fit.beta.len()
    ))?;
    write_file(&a.output, &found.spec.text)?;
    if found.spec.kept_formulas {
        out.line(format!(
            "wrote {}: the spec with new parameter values (its structure holds)",
            a.output.display()
        ))?;
    } else {
        out.line(format!("wrote {} in the derived form, because:", a.output.display()))?;
        for r in &found.spec.reasons {
            out.line(format!("  - {r}"))?;
        }
    }
    if let Some(p) = a.plot {
        let svg =
            leg_codegen::identify::plot::svg(fit, &format!("{}: measured and predicted torques", spec.name))?;
        write_file(&p, &svg)?;
        out.line(format!("plotted {}", p.display()))?;
    }
    Ok(true)
}

fn excite(a: ExciteArgs, out: &mut Out) -> Result<bool, Error> {
    let spec = leg_codegen::load_spec(&a.spec)?;
    let settings = leg_codegen::identify::excite::Settings {
        period: a.period,
        harmonics: a.harmonics,
        rate: a.rate,
        iterations: a.iterations,
        seed: a.seed,
    };
    let t = leg_codegen::identify::excite::design(&spec, &settings)?;
    write_file(&a.output, &t.json_lines(a.rate))?;
    out.line(format!(
        "wrote {}: {} samples of one {} s period, {} harmonics per joint, within the joint limits; base-regressor condition number {:.1} (column-scaled, on a rig)",
        a.output.display(),
        t.samples(a.rate),
        a.period,
        a.harmonics,
        t.condition
    ))?;
    out.line(
        "run it on the rig, log `tau`, then: leg-codegen identify SPEC LOG --fixed-base -o IDENTIFIED.yaml",
    )?;
    Ok(true)
}

fn eval(a: EvalArgs, out: &mut Out) -> Result<bool, Error> {
    if let Some(vehicle) = a.kernel.vehicle()? {
        let evaluator = leg_codegen::eval::VehicleEvaluator::new(&vehicle, a.outputs.as_deref())?;
        let bad = leg_codegen::eval::eval_stream(&evaluator, std::io::stdin().lock(), &mut out.0)?;
        if bad > 0 {
            note(format!("{bad} line(s) answered with an error"));
        }
        return Ok(bad == 0);
    }
    let spec = a.kernel.load()?;
    let form = if a.kernel.form() == Form::Paper && spec.outputs.is_empty() {
        note(format!("note: `{}` writes no formula outputs: evaluating its derived form", spec.name));
        Form::Derived
    } else {
        a.kernel.form()
    };
    let evaluator = leg_codegen::eval::Evaluator::new(
        &spec,
        &a.kernel.options(form, ParamMode::Baked),
        a.outputs.as_deref(),
    )?;
    let stdin = std::io::stdin();
    let bad = leg_codegen::eval::eval_stream(&evaluator, stdin.lock(), &mut out.0)?;
    if bad > 0 {
        note(format!("{bad} line(s) answered with an error"));
    }
    Ok(bad == 0)
}

/// The passive scenario of `simulate`'s flags.
fn passive_scenario(
    a: &SimulateArgs,
    joints: usize,
) -> Result<leg_codegen::simulate::scenario::Scenario, Error> {
    let missing = |option: &'static str| Error::Option {
        option,
        message: "is needed without a scenario file (the passive leg is simulated from the flags)".into(),
    };
    let per_joint = |option: &'static str, v: &[f64]| {
        if v.len() == joints {
            Ok(v.to_vec())
        } else {
            Err(Error::Option {
                option,
                message: format!("{} numbers given, the spec has {joints} joints", v.len()),
            })
        }
    };
    let q = per_joint("q0", a.q0.as_deref().ok_or_else(|| missing("q0"))?)?;
    let qd = match &a.qd0 {
        Some(v) => per_joint("qd0", v)?,
        None => vec![0.0; joints],
    };
    let duration = a.duration.ok_or_else(|| missing("duration"))?;
    let dt = a.dt.ok_or_else(|| missing("dt"))?;
    if duration < 0.0 {
        return Err(Error::Option { option: "duration", message: format!("{duration} is negative") });
    }
    if duration / dt > leg_sim::MAX_STEPS {
        return Err(Error::Option {
            option: "duration",
            message: format!(
                "{:e} steps of {dt} s, more than the {:e} one run may take",
                duration / dt,
                leg_sim::MAX_STEPS
            ),
        });
    }
    Ok(leg_codegen::simulate::scenario::Scenario {
        duration,
        dt,
        integrator: a.integrator.unwrap_or(leg_sim::Integrator::Rk4),
        log_every: a.log_every.unwrap_or(1),
        q,
        qd,
        body: None,
        ground: None,
        controller: leg_codegen::simulate::scenario::ControllerSpec::Passive,
    })
}

fn simulate(a: SimulateArgs, out: &mut Out) -> Result<bool, Error> {
    use std::io::IsTerminal;
    let spec = leg_codegen::load_spec(&a.spec)?;
    let leg = leg_codegen::simulate::leg_of(&spec);
    let scenario = match &a.scenario {
        Some(path) => leg_codegen::simulate::scenario::load(path, leg)?,
        None => passive_scenario(&a, leg.joints)?,
    };
    let io = |source| Error::Io { path: a.output.clone(), source };
    let file = std::fs::File::create(&a.output).map_err(io)?;
    let mut log = std::io::BufWriter::new(file);
    // Progress on a terminal only, at most five times a second.
    let terminal = std::io::stderr().is_terminal();
    let (started, mut shown) = (Instant::now(), 0.0f64);
    let mut progress = |t: f64| {
        let now = started.elapsed().as_secs_f64();
        if terminal && now - shown >= 0.2 {
            shown = now;
            let _ = write!(std::io::stderr(), "\rsimulated {t:.3} of {} s ({now:.1} s)", scenario.duration);
        }
    };
    let title = format!("{}: simulated (derived form, interpreted)", spec.name);
    let run = leg_codegen::simulate::simulate(
        &spec,
        &scenario,
        &mut log,
        a.plot.as_ref().map(|_| title.as_str()),
        &mut progress,
    );
    if terminal && shown > 0.0 {
        let _ = write!(std::io::stderr(), "\r\x1b[K");
    }
    let run = run.map_err(|e| match e {
        Error::Stream { source, .. } => io(source),
        e => e,
    })?;
    log.flush().map_err(io)?;
    let seconds = started.elapsed().as_secs_f64();
    out.line(format!(
        "{} steps of {} s ({}) in {seconds:.2} s; wrote {} samples to {}",
        run.steps,
        scenario.dt,
        match scenario.integrator {
            leg_sim::Integrator::Rk4 => "RK4",
            leg_sim::Integrator::SemiImplicitEuler => "semi-implicit Euler",
        },
        run.logged,
        a.output.display()
    ))?;
    out.line(format!(
        "peak motor torques {:.4?} N·m; peak ground force {:.4} N",
        run.peak_torque, run.peak_ground_force
    ))?;
    out.line(format!("end q {:.6?} rad, qd {:.6?} rad/s", run.end.0, run.end.1))?;
    out.line(format!(
        "kinetic energy relative to the body: {:.6e} J at the start, {:.6e} J at the end",
        run.kinetic_energy[0], run.kinetic_energy[1]
    ))?;
    if run.ik_misses > 0 {
        out.line(format!(
            "{} steps' foot targets were out of the leg's reach (the nearest point was tracked)",
            run.ik_misses
        ))?;
    }
    if let (Some(p), Some(svg)) = (&a.plot, &run.svg) {
        write_file(p, svg)?;
        out.line(format!("plotted {}", p.display()))?;
    }
    Ok(true)
}

fn design(a: DesignArgs, out: &mut Out) -> Result<bool, Error> {
    let source = leg_codegen::spec::read::read_source(&a.spec)?;
    let spec = leg_codegen::parse_spec(&source, &a.spec)?;
    let task = leg_codegen::design::task::load(&a.task, &spec)?;
    let started = Instant::now();
    let what = task.objective.describe();
    let d = leg_codegen::design::Design::new(&spec, task.clone())?;
    let s = d.sensitivities();
    out.line(format!("objective: {what}; the spec's leg: {:.6e}", s.objective))?;
    out.line(
        "its sensitivity to each parameter: ∂f/∂p, and (p/f) ∂f/∂p, the change in % per % (largest first)",
    )?;
    let mut order: Vec<usize> = (0..spec.parameters.len()).collect();
    let relative = |i: usize| spec.parameters[i].value * s.gradient[i] / s.objective;
    order.sort_by(|&i, &j| relative(j).abs().total_cmp(&relative(i).abs()));
    for i in order {
        let p = &spec.parameters[i];
        out.line(format!(
            "  {:<10} {:>12.6e}  ∂f/∂p {:>13.6e}  relative {:>10.6}",
            p.name,
            p.value,
            s.gradient[i],
            relative(i)
        ))?;
    }
    let found = leg_codegen::design::design(&d, &source)?;
    out.line(format!(
        "PANOC: {} iterations ({}), {:.2} s; projected gradient {:.2e} of the objective per parameter range",
        found.iterations,
        if found.converged { "converged" } else { "stopped at its iteration limit" },
        started.elapsed().as_secs_f64(),
        found.projected_gradient
    ))?;
    for (f, (b, v)) in task.free.iter().zip(found.start.iter().zip(&found.best)) {
        let name = &spec.parameters[f.index].name;
        let at = if (*v - f.bounds[0]).abs() < 1e-12 * (f.bounds[1] - f.bounds[0]) {
            " (at its lower bound)"
        } else if (*v - f.bounds[1]).abs() < 1e-12 * (f.bounds[1] - f.bounds[0]) {
            " (at its upper bound)"
        } else {
            ""
        };
        out.line(format!("  {name}: {b} → {v:.6}{at}"))?;
    }
    out.line(format!(
        "objective: {:.6e} → {:.6e} ({:+.2}%)",
        found.before.objective,
        found.after.objective,
        100.0 * (found.after.objective / found.before.objective - 1.0)
    ))?;
    // What is written must read back as a spec.
    leg_codegen::parse_spec(&found.text, &a.output)?;
    write_file(&a.output, &found.text)?;
    out.line(format!("wrote {}", a.output.display()))?;
    if let Some(p) = &a.plot {
        let title = format!(
            "{}: the moving joints' torques over a stride, before and after (minimising the {what})",
            spec.name
        );
        write_file(p, &found.svg(&task, &title)?)?;
        out.line(format!("plotted {}", p.display()))?;
    }
    Ok(true)
}

/// Prints one form's results against the reference and records the failures.
fn table(
    out: &mut Out,
    report: &Report,
    allowed: &[String],
    failed: &mut Vec<String>,
    prefix: &str,
) -> Result<(), Error> {
    out.line(format!(
        "{:<26} {:>6} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>12} {:>8}  status",
        "output", "ops", "add", "mul", "fma", "trig", "depth", "cycles", "max error", "tol"
    ))?;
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
        out.line(format!(
            "{:<26} {:>6} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>12} {:>8}  {status}",
            r.name,
            r.ops.total(),
            r.ops.add,
            r.ops.mul,
            r.ops.fma,
            r.ops.trig,
            r.depth,
            r.cycles,
            err,
            tol
        ))?;
        if !r.passed(allowed) {
            failed.push(format!("{prefix}{}", r.name));
            if let Verdict::Checked { scale, worst, .. } = &r.verdict {
                out.line(format!("    worst at entry {} of state {} (scale {scale:.3e})", worst.0, worst.1))?;
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = Out(std::io::BufWriter::new(std::io::stdout()));
    let result = match cli.command {
        Command::Generate(a) => generate(a, &mut out),
        Command::Check(a) => check(a, &mut out),
        Command::Import(a) => import(a, &mut out),
        Command::Identify(a) => identify(a, &mut out),
        Command::Excite(a) => excite(a, &mut out),
        Command::Eval(a) => eval(a, &mut out),
        Command::Simulate(a) => simulate(a, &mut out),
        Command::Design(a) => design(a, &mut out),
    };
    let result = result.and_then(|ok| out.0.flush().map(|()| ok).map_err(stdout_error));
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        // The reader of standard output stopped reading (`… | head`): what it wanted, it has.
        Err(Error::Stream { stream: leg_codegen::Stream::Output, source })
            if source.kind() == std::io::ErrorKind::BrokenPipe =>
        {
            ExitCode::SUCCESS
        }
        // The command line's streams are standard input and output.
        Err(Error::Stream { stream, source }) => {
            let (verb, name) = match stream {
                leg_codegen::Stream::Input => ("read", "standard input"),
                leg_codegen::Stream::Output => ("write", "standard output"),
            };
            note(format!("error: cannot {verb} {name}: {source}"));
            ExitCode::FAILURE
        }
        Err(e) => {
            note(format!("error: {e}"));
            ExitCode::FAILURE
        }
    }
}
