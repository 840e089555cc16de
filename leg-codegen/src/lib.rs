//! `leg-codegen` turns a YAML description of a walking robot's leg into straight-line,
//! allocation-free `no_std` dynamics kernels, and checks them against a numeric Newton–Euler
//! reference.
//!
//! The pipeline, one module each: `urdf` (a robot's URDF → a spec, optional) → [`spec`]
//! (YAML → typed spec, with the physics rules) →
//! [`formula`] (the formula language) → [`interface`] (the declared standard outputs and their
//! typed arguments) → `ir` (the expression graph) → `mechanics` (kinematics and the
//! Newton–Euler derivation on the graph) → `lower` (spec → one graph of outputs) → emit
//! (Rust source) → [`validate`] (the numeric reference and `check`).
//!
//! The layers, as in prost-build:
//! - [`load_spec`] / [`parse_spec`] read a spec (all errors at once, each with line:column);
//! - [`generate`] is the pure core: spec in, kernel source out;
//! - [`Builder`] is for `build.rs`: it writes into `OUT_DIR` only when the content changed;
//! - [`expand`] serves the `leg_kernel!` macro of `leg-derive`;
//! - [`identify`] fits a leg's inertial parameters to logged motion and designs exciting
//!   trajectories (feature `identify`);
//! - the `leg-codegen` binary (`generate`, `check`, `eval`, `import`, `identify`, `excite`) is a
//!   thin layer over this library.
//!
//! ```no_run
//! // In the build.rs of a firmware crate (`examples/build-rs` is a complete one):
//! leg_codegen::Builder::new("specs/wright1999.yaml")
//!     .params(leg_codegen::ParamMode::Baked)
//!     .form(leg_codegen::Form::Derived)
//!     .write()
//!     .expect("leg spec");
//! // and in its src/lib.rs:
//! // pub mod leg { include!(concat!(env!("OUT_DIR"), "/wright1999.rs")); }
//! ```
//!
//! # Stable API
//! What a user of the crate may rely on, and what keeps its meaning across releases: the items
//! at the crate root ([`generate`], [`generate_file`], [`compile`], [`expand`], [`Builder`],
//! [`Input`], [`Options`], [`Form`], [`ParamMode`], [`Base`], [`Attitude`], [`Spec`],
//! [`load_spec`], [`parse_spec`], [`Error`], [`Diagnostic`], [`Loc`], [`Problem`], [`Stream`],
//! [`Model`] and its outputs' names and shapes, [`EmitOptions`], [`OpCounts`]); the modules [`problem`] (every cause of an
//! error, matchable), [`spec`] (the spec as read and written), [`interface`] (the table of
//! standard outputs and their typed arguments), [`formula`] (the formula language and its
//! errors), `urdf`, [`validate`] (`check` and the numeric reference), [`state`], `eval` and
//! `identify`. The modules `ir`, `lower`, `mechanics` and `rng` are public only for the
//! project's own tests and benchmarks: they are hidden from these docs and change without
//! notice.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod emit;
mod error;
pub mod formula;
pub mod interface;
#[doc(hidden)]
pub mod ir;
#[doc(hidden)]
pub mod lower;
#[doc(hidden)]
pub mod mechanics;
pub mod problem;
#[doc(hidden)]
pub mod rng;
mod source;
pub mod spec;
#[cfg(feature = "reference")]
pub mod state;
#[cfg(feature = "urdf")]
pub mod urdf;
#[cfg(feature = "reference")]
pub mod validate;

#[cfg(feature = "cli")]
pub mod design;
#[cfg(any(feature = "cli", feature = "identify"))]
pub mod eval;
#[cfg(feature = "identify")]
pub mod identify;
#[cfg(feature = "cli")]
pub mod simulate;

pub use emit::{CFiles, EmitOptions};
pub(crate) use error::Ctxt;
pub use error::{Diagnostic, Error, Loc, Problem, Stream};
pub use ir::OpCounts;
pub use lower::{Model, Shape};
pub use spec::read::{load_spec, parse_spec};
pub use spec::vehicle::{Vehicle, load_vehicle};
pub use spec::{Attitude, Base, Spec};

use std::path::{Path, PathBuf};

/// How link parameters enter a kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum ParamMode {
    /// Folded into constants at generation time (the firmware default).
    #[default]
    Baked,
    /// Read at run time from a generated `Params<T>` struct, the first argument of every
    /// function.
    Runtime,
}

/// Where a kernel's standard outputs come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Form {
    /// The spec's formulas (for the paper's leg: the paper's equations, corrected).
    #[default]
    Paper,
    /// Derived by symbolic Newton–Euler from the spec's kinematics alone
    /// ([`crate::mechanics::derived`]); the spec's other outputs are kept.
    Derived,
}

/// What a kernel is generated as, apart from the spec: how parameters enter, which form, on
/// which base, emitted how. The builder, the macro and the command line all hand one of these
/// to [`compile`] and [`generate`]; a spec is only what was read.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Baked (constants folded; the firmware default) or runtime parameters.
    pub params: ParamMode,
    /// The spec's formulas (paper form) or the derivation from its kinematics.
    pub form: Form,
    /// Another base than the spec declares (a fixed rig, or another attitude form), if any.
    pub base: Option<Base>,
    /// Emission options (the kernel crate's path).
    pub emit: EmitOptions,
}

impl Options {
    /// Baked parameters, the paper form, the spec's base.
    pub fn paper() -> Self {
        Options::default()
    }

    /// Baked parameters, the derived form, the spec's base.
    pub fn derived() -> Self {
        Options { form: Form::Derived, ..Options::default() }
    }

    /// The same on `base` (a fixed rig, or another attitude form).
    pub fn on(self, base: Base) -> Self {
        Options { base: Some(base), ..self }
    }

    /// The same with runtime parameters.
    pub fn runtime(self) -> Self {
        Options { params: ParamMode::Runtime, ..self }
    }

    /// The base a kernel of `spec` is generated for: the one asked for, else the spec's.
    pub fn base_of(&self, spec: &Spec) -> Base {
        self.base.unwrap_or(spec.body.base)
    }
}

/// The base a kernel is to be generated for, from what a user asks: a fixed rig (whatever the
/// attitude), a moving body with another attitude form, or `None` for the spec's own. The
/// command line, the macro and the builder all decide it here.
pub fn requested_base(fixed_base: bool, attitude: Option<Attitude>) -> Option<Base> {
    match (fixed_base, attitude) {
        (true, _) => Some(Base::Fixed),
        (false, Some(a)) => Some(Base::Moving(a)),
        (false, None) => None,
    }
}

/// A generated kernel.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The simplified model: one graph for all outputs, sin/cos of angle sums expanded, sums
    /// re-associated by readiness.
    pub model: Model,
    /// The generated items, as Rust source text (not formatted: see [`generate_file`]).
    pub source: String,
}

/// Lowers a spec as `opts` say and simplifies it (sin/cos of angle sums expanded, then sums
/// re-associated so that their latest terms come last, [`ir::balance`]): the model both the
/// emitter and the interpreter use (`opts.emit` plays no part).
pub fn compile(spec: &Spec, opts: &Options) -> Result<Model, Error> {
    let model = simplified(lower::lower(spec, opts)?);
    constants_fit(&model, &spec.path)?;
    Ok(model)
}

/// The model of a vehicle's whole-body kernel (docs/spec.md, "Vehicles"), simplified as
/// [`compile`] simplifies a leg's.
pub fn compile_vehicle(vehicle: &Vehicle) -> Result<Model, Error> {
    let model = simplified(lower::lower_vehicle(vehicle));
    constants_fit(&model, &vehicle.path)?;
    Ok(model)
}

/// `model` with the sines and cosines of angle sums expanded and its sums re-associated by
/// readiness.
fn simplified(mut model: Model) -> Model {
    let roots: Vec<ir::NodeId> = model.outputs.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
    let (graph, new_roots) = ir::build::expand_angle_sums(&model.graph, &roots);
    let (graph, new_roots) = ir::balance(&graph, &new_roots);
    let mut it = new_roots.into_iter();
    for o in &mut model.outputs {
        o.value.nodes = it.by_ref().take(o.value.nodes.len()).collect();
    }
    model.graph = graph;
    model
}

/// Every constant a kernel holds must be finite and fit f32 (the formulas' own are reported
/// where they are made; this catches the rest, such as a derivation from extreme values).
fn constants_fit(model: &Model, path: &Path) -> Result<(), Error> {
    let mut cx = Ctxt::default();
    for o in model.outputs.iter().filter(|o| o.group.is_none()) {
        let live = model.graph.reachable(&o.value.nodes);
        let bad = model.graph.nodes().iter().zip(&live).find_map(|(n, &l)| match n {
            ir::Node::Const(bits) if l && !lower::fits_f32(f64::from_bits(*bits)) => {
                Some(f64::from_bits(*bits))
            }
            _ => None,
        });
        if let Some(value) = bad {
            let what = match o.origin {
                lower::Origin::Derived => "derived from the spec's values",
                lower::Origin::Formula => "from its formula",
            };
            cx.error(
                o.loc.unwrap_or(Loc { line: 1, col: 1 }),
                problem::Kernel::Constant { output: o.name.clone(), value, from: what },
            );
        }
    }
    cx.finish(path)
}

/// The pure core: a spec in, the kernel's items out.
pub fn generate(spec: &Spec, opts: &Options) -> Result<Generated, Error> {
    let model = compile(spec, opts)?;
    let source = emit::items(&model, &opts.emit);
    Ok(Generated { model, source })
}

/// The pure core for a vehicle: its whole-body kernel's items.
pub fn generate_vehicle(vehicle: &Vehicle, emit: &EmitOptions) -> Result<Generated, Error> {
    let model = compile_vehicle(vehicle)?;
    let source = emit::items(&model, emit);
    Ok(Generated { model, source })
}

/// The formatted source file of a vehicle's whole-body kernel, with the `@generated` header.
pub fn generate_vehicle_file(vehicle: &Vehicle, emit: &EmitOptions) -> Result<String, Error> {
    let g = generate_vehicle(vehicle, emit)?;
    emit::file(&g.model.kernel, &g.source)
}

/// The formatted source file of a kernel, with the `@generated` header.
pub fn generate_file(spec: &Spec, opts: &Options) -> Result<String, Error> {
    let g = generate(spec, opts)?;
    emit::file(&g.model.kernel, &g.source)
}

/// The kernel in C: `NAME.h` and `NAME.c`, C99 and freestanding, every function in f32 and
/// f64, computing the Rust kernel's bits (docs/spec.md, "Kernels in C").
pub fn generate_c(spec: &Spec, opts: &Options) -> Result<CFiles, Error> {
    let model = compile(spec, opts)?;
    Ok(emit::c_files(&model, &opts.emit))
}

/// The language a kernel is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Lang {
    /// A Rust module over `leg-kernel` (`NAME.rs`).
    #[default]
    Rust,
    /// C99 (`NAME.h` and `NAME.c`).
    C,
}

/// Where a kernel's spec comes from.
#[derive(Debug, Clone)]
pub enum Input {
    /// A spec file.
    Spec(PathBuf),
    /// The chain of a URDF (its file, and what to import of it).
    #[cfg(feature = "urdf")]
    Urdf(PathBuf, Box<urdf::ImportOptions>),
}

impl Input {
    /// The file to watch for changes.
    pub fn path(&self) -> &Path {
        match self {
            Input::Spec(p) => p,
            #[cfg(feature = "urdf")]
            Input::Urdf(p, _) => p,
        }
    }

    /// The spec: read, or imported.
    pub fn load(&self) -> Result<Spec, Error> {
        match self {
            Input::Spec(p) => load_spec_cached(p),
            #[cfg(feature = "urdf")]
            Input::Urdf(p, import) => Ok(urdf::import(p, import)?.spec),
        }
    }
}

thread_local! {
    /// The last spec read by [`Input::load`], with its path and text.
    static LAST_SPEC: std::cell::RefCell<Option<(PathBuf, String, Spec)>> = const { std::cell::RefCell::new(None) };
}

/// [`load_spec`], but a file read again with the same text is not parsed again: a crate that
/// expands one spec into several kernels (paper, runtime parameters, derived) parses it once
/// (parsing it three times would be a third of the generator's time for the paper's three).
fn load_spec_cached(path: &Path) -> Result<Spec, Error> {
    let text = spec::read::read_source(path)?;
    let hit = LAST_SPEC.with_borrow(|last| match last {
        Some((p, t, spec)) if p == path && *t == text => Some(spec.clone()),
        _ => None,
    });
    if let Some(spec) = hit {
        return Ok(spec);
    }
    let spec = parse_spec(&text, path)?;
    LAST_SPEC.set(Some((path.to_path_buf(), text, spec.clone())));
    Ok(spec)
}

/// The expansion of `leg_kernel!`, as source text for rustc to lex: a module named `module`
/// (default: the spec's name) holding the kernel, which also includes the input file's bytes so
/// that editing the spec or the URDF rebuilds the crate.
pub fn expand(input: &Input, module: Option<&str>, opts: &Options) -> Result<String, Error> {
    let spec_path = input.path();
    let spec = input.load()?;
    let g = generate(&spec, opts)?;
    let k = &g.model.kernel;
    let name = proc_macro2::Ident::new(module.unwrap_or(&k.name), proc_macro2::Span::call_site());
    let path = spec_path.to_string_lossy().into_owned();
    let params = match k.params {
        ParamMode::Baked => "Link parameters are baked into constants.",
        ParamMode::Runtime => "Link parameters are read from a [`Params`] argument at run time.",
    };
    let form = match k.form {
        Form::Paper => "Paper form: the spec's formulas.",
        Form::Derived => "Derived form: the dynamics derived from the spec's kinematics.",
    };
    let base = match k.base {
        Base::Fixed => "Fixed base: no body inputs.".to_string(),
        Base::Moving(a) => format!("Moving base, attitude as `{}`.", a.name()),
    };
    let doc = format!(
        " Kernel generated by leg-codegen from `{}` (spec `{}`). {params} {form} {base}",
        k.file, k.name
    );
    let description = k.description.clone().map(|d| format!(" {d}")).unwrap_or_default();
    let head = quote::quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #description]
        pub mod #name
    };
    let path = proc_macro2::Literal::string(&path);
    Ok(format!("{head} {{ const _SPEC: &[u8] = include_bytes!({path}); {} }}", g.source))
}

/// Where a [`Builder`]'s spec comes from.
#[derive(Debug, Clone)]
enum Source {
    /// A file (a spec or a URDF), watched with `cargo:rerun-if-changed`.
    File(Input),
    /// A spec built in memory (a design study, a spec with changed parameters).
    Spec(Box<Spec>),
    /// A vehicle spec's file (docs/spec.md, "Vehicles"), watched with its legs' files.
    Vehicle(PathBuf),
    /// A whole robot's URDF imported as a vehicle, watched.
    #[cfg(feature = "urdf")]
    UrdfVehicle(PathBuf, Box<urdf::VehicleOptions>),
}

/// Generates a kernel from `build.rs`, as prost-build does for protobuf.
#[derive(Debug, Clone)]
pub struct Builder {
    source: Source,
    out_dir: Option<PathBuf>,
    file_name: Option<String>,
    opts: Options,
    lang: Lang,
}

impl Builder {
    /// A builder for the spec at `spec` (relative paths are relative to the crate's root, where
    /// cargo runs build scripts).
    pub fn new(spec: impl Into<PathBuf>) -> Self {
        let source = Source::File(Input::Spec(spec.into()));
        Builder::with(source, Options::default())
    }

    /// A builder for the chain of a URDF, so that the URDF stays the single source: its spec is
    /// imported on every build (`leg-codegen import` shows it), in the derived form (a URDF
    /// has kinematics only).
    #[cfg(feature = "urdf")]
    pub fn from_urdf(urdf: impl Into<PathBuf>, import: urdf::ImportOptions) -> Self {
        let source = Source::File(Input::Urdf(urdf.into(), Box::new(import)));
        let opts = Options { form: Form::Derived, ..Options::default() };
        Builder::with(source, opts)
    }

    /// A builder for a vehicle's whole-body kernel (docs/spec.md, "Vehicles"): Rust, its
    /// parameters baked, the derived form; its file and its legs' files are watched.
    pub fn from_vehicle(vehicle: impl Into<PathBuf>) -> Self {
        let opts = Options { form: Form::Derived, ..Options::default() };
        Builder::with(Source::Vehicle(vehicle.into()), opts)
    }

    /// A builder for the whole-body kernel of a robot's URDF imported as a vehicle (`import
    /// --vehicle` shows it), so that the URDF stays the single source.
    #[cfg(feature = "urdf")]
    pub fn from_urdf_vehicle(urdf: impl Into<PathBuf>, import: urdf::VehicleOptions) -> Self {
        let opts = Options { form: Form::Derived, ..Options::default() };
        Builder::with(Source::UrdfVehicle(urdf.into(), Box::new(import)), opts)
    }

    /// A builder for a spec already in memory, such as a loaded spec with other parameters
    /// ([`Spec::with_parameter`]); nothing is watched for changes.
    pub fn from_spec(spec: Spec) -> Self {
        Builder::with(Source::Spec(Box::new(spec)), Options::default())
    }

    fn with(source: Source, opts: Options) -> Self {
        Builder { source, out_dir: None, file_name: None, opts, lang: Lang::Rust }
    }

    /// Baked (default) or runtime parameters.
    pub fn params(mut self, params: ParamMode) -> Self {
        self.opts.params = params;
        self
    }

    /// The paper form (default: the spec's formulas) or the derived form.
    pub fn form(mut self, form: Form) -> Self {
        self.opts.form = form;
        self
    }

    /// Another base than the spec declares: a fixed rig, or another attitude form.
    pub fn base(mut self, base: Base) -> Self {
        self.opts.base = Some(base);
        self
    }

    /// The path of the kernel crate (default `::leg_kernel`).
    pub fn kernel_crate(mut self, path: syn::Path) -> Self {
        self.opts.emit.kernel_crate = path;
        self
    }

    /// Where to write (default: the `OUT_DIR` cargo gives build scripts).
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// The file name (default: `<spec name>.rs`; for C, `<prefix>.h` and `<prefix>.c`, and
    /// this name is not used).
    pub fn file_name(mut self, name: impl Into<String>) -> Self {
        self.file_name = Some(name.into());
        self
    }

    /// The language to write (default Rust).
    pub fn lang(mut self, lang: Lang) -> Self {
        self.lang = lang;
        self
    }

    /// The prefix of a C kernel's names and files (default: the spec's name).
    pub fn c_prefix(mut self, prefix: impl Into<String>) -> Self {
        self.opts.emit.c_prefix = Some(prefix.into());
        self
    }

    /// Whether to write the flat entry too (default not): every function by index on runs of
    /// scalars, for bindings to other languages (`leg_kernel::flat`).
    pub fn flat(mut self, flat: bool) -> Self {
        self.opts.emit.flat = flat;
        self
    }

    /// Generates the kernel, writes it if its content changed, prints `cargo:rerun-if-changed`
    /// for a spec file, and returns the path written (for C, the `.c`; the `.h` is beside it).
    pub fn write(&self) -> Result<PathBuf, Error> {
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or_else(|| Error::Option {
                option: "out_dir",
                message: "not given, and OUT_DIR is not set: call from build.rs or give out_dir".into(),
            })?,
        };
        let loaded;
        let spec = match &self.source {
            Source::File(input) => {
                println!("cargo:rerun-if-changed={}", input.path().display());
                loaded = input.load()?;
                &loaded
            }
            Source::Spec(spec) => spec.as_ref(),
            Source::Vehicle(path) => {
                self.vehicle_options()?;
                println!("cargo:rerun-if-changed={}", path.display());
                return self.write_vehicle(&load_vehicle(path)?, &dir);
            }
            #[cfg(feature = "urdf")]
            Source::UrdfVehicle(path, import) => {
                self.vehicle_options()?;
                println!("cargo:rerun-if-changed={}", path.display());
                return self.write_vehicle(&urdf::import_vehicle(path, import)?.vehicle, &dir);
            }
        };
        match self.lang {
            Lang::Rust => {
                let path = dir.join(self.file_name.clone().unwrap_or_else(|| format!("{}.rs", spec.name)));
                write_if_changed(&path, &generate_file(spec, &self.opts)?)?;
                Ok(path)
            }
            Lang::C => {
                let files = generate_c(spec, &self.opts)?;
                let stem = self.opts.emit.c_prefix.clone().unwrap_or_else(|| spec.name.clone());
                write_if_changed(&dir.join(format!("{stem}.h")), &files.header)?;
                let path = dir.join(format!("{stem}.c"));
                write_if_changed(&path, &files.source)?;
                Ok(path)
            }
        }
    }
}

impl Builder {
    /// What the builder was asked that a vehicle kernel cannot be is an error, not ignored.
    fn vehicle_options(&self) -> Result<(), Error> {
        let refuse =
            |option: &'static str, message: &str| Err(Error::Option { option, message: message.into() });
        if self.lang == Lang::C {
            return refuse("lang", "a vehicle's kernel is written in Rust only (C is generated for legs)");
        }
        if self.opts.params == ParamMode::Runtime {
            return refuse(
                "params",
                "a vehicle's kernel bakes its legs' parameters (runtime parameters are for legs)",
            );
        }
        if self.opts.base.is_some() || self.opts.form != Form::Derived {
            return refuse(
                "base",
                "a vehicle floats, with a quaternion attitude, in the derived form: no base or form to choose",
            );
        }
        Ok(())
    }

    /// [`Builder::write`] for a vehicle, its legs' spec files watched too.
    fn write_vehicle(&self, vehicle: &Vehicle, dir: &Path) -> Result<PathBuf, Error> {
        let mut watched: Vec<&Path> = vehicle.legs.iter().map(|l| l.spec.path.as_path()).collect();
        watched.sort();
        watched.dedup();
        for leg in watched.into_iter().filter(|p| *p != vehicle.path) {
            println!("cargo:rerun-if-changed={}", leg.display());
        }
        let out = dir.join(self.file_name.clone().unwrap_or_else(|| format!("{}.rs", vehicle.name)));
        write_if_changed(&out, &generate_vehicle_file(vehicle, &self.opts.emit)?)?;
        Ok(out)
    }
}

/// Writes `text` to `path` unless the file holds it already (so that cargo and make see no
/// change).
pub fn write_if_changed(path: &Path, text: &str) -> Result<(), Error> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    std::fs::write(path, text).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}
