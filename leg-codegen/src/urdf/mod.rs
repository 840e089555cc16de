//! Importing a robot's URDF: the chain from a base link to a foot link becomes a spec, in the
//! URDF's own frames.
//!
//! Revolute and continuous joints become the spec's links; fixed joints are merged (every link
//! reached through them joins the body before it: mass, centre of mass, inertia by the
//! parallel-axis theorem, inertial frames turned); placements are written as the URDF's
//! `origin: { xyz, rpy }`; limits are kept, axes normalised, `<dynamics>` recorded as comments.
//! The body frame is the base link's and gravity is written in it (`[0, 0, -9.81]` unless told
//! otherwise). docs/spec.md, "From URDF", has the conventions.

mod chain;
pub mod geometry;
mod model;
mod write;

use crate::error::{Ctxt, Error};
use crate::spec::{Attitude, Spec};
use std::path::Path;

/// What to import.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The link whose frame is the body frame.
    pub base: String,
    /// The link at the end of the leg.
    pub foot: String,
    /// The foot point from the foot link's origin, in its frame, m.
    pub foot_offset: [f64; 3],
    /// Gravity in the base frame at identity attitude, m/s².
    pub gravity: [f64; 3],
    /// A fixed-base spec (a rig) instead of a moving body.
    pub fixed_base: bool,
    /// The attitude form of a moving base (default Euler angles).
    pub attitude: Option<Attitude>,
    /// The spec's name (default: the robot's and the foot link's).
    pub name: Option<String>,
}

impl ImportOptions {
    /// The chain from `base` to `foot`, with the defaults: the foot link's origin, gravity
    /// `[0, 0, -9.81]`, a moving base with Euler angles.
    pub fn new(base: impl Into<String>, foot: impl Into<String>) -> Self {
        ImportOptions {
            base: base.into(),
            foot: foot.into(),
            foot_offset: [0.0; 3],
            gravity: [0.0, 0.0, -9.81],
            fixed_base: false,
            attitude: None,
            name: None,
        }
    }

    /// The command that imports the same way (written into the spec's header).
    pub fn command(&self, file: &str) -> String {
        let mut c = format!("leg-codegen import {file} --base {} --foot {}", self.base, self.foot);
        if self.foot_offset != [0.0; 3] {
            let [x, y, z] = self.foot_offset;
            c.push_str(&format!(" --foot-offset {x},{y},{z}"));
        }
        if self.gravity != [0.0, 0.0, -9.81] {
            let [x, y, z] = self.gravity;
            c.push_str(&format!(" --gravity {x},{y},{z}"));
        }
        if self.fixed_base {
            c.push_str(" --fixed-base");
        }
        if let Some(a) = self.attitude {
            c.push_str(&format!(" --attitude {}", a.name()));
        }
        if let Some(n) = &self.name {
            c.push_str(&format!(" --name {n}"));
        }
        c
    }
}

/// An imported chain.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The spec, as read back from `yaml` (its path is the URDF's).
    pub spec: Spec,
    /// The spec as YAML text, every entry commented with its URDF origin.
    pub yaml: String,
    /// What the import left out or only recorded (ignored elements, damping, mimic joints).
    pub notes: Vec<String>,
    /// The mass of the chain's moving bodies, kg.
    pub moving_mass: f64,
}

/// Imports the chain from `opts.base` to `opts.foot` of the URDF at `path`.
pub fn import(path: &Path, opts: &ImportOptions) -> Result<Imported, Error> {
    let text =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    import_str(&text, path, opts)
}

/// Imports from URDF text; `path` names it in messages and in the spec.
pub fn import_str(text: &str, path: &Path, opts: &ImportOptions) -> Result<Imported, Error> {
    let urdf_error = |cx: Ctxt| match cx.finish(path) {
        Err(Error::Spec { path, diagnostics }) => Error::Urdf { path, diagnostics },
        Err(e) => e,
        Ok(()) => Error::Format { message: "a URDF problem without a diagnostic".into() },
    };
    let mut cx = Ctxt::default();
    let Some(robot) = model::read(&mut cx, text) else {
        return Err(urdf_error(cx));
    };
    if !cx.is_empty() {
        return Err(urdf_error(cx));
    }
    let chain = chain::chain(&mut cx, &robot, &opts.base, &opts.foot, opts.foot_offset);
    let Some(chain) = chain.filter(|_| cx.is_empty()) else {
        return Err(urdf_error(cx));
    };
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let (mut yaml, notes) = write::spec(&robot, &chain, opts, &file, &opts.command(&file));
    if let Some(a) = opts.attitude.filter(|_| !opts.fixed_base) {
        yaml = yaml.replace("  base: moving\n", &format!("  base: moving\n  attitude: {}\n", a.name()));
    }
    // The spec is read back as any spec is: one reader, one set of rules. The URDF's own
    // problems were reported above; what the spec's rules find here is the importer's.
    let spec = crate::parse_spec(&yaml, path)?;
    let moving_mass = chain.joints.iter().map(|m| m.mass).sum();
    Ok(Imported { spec, yaml, notes, moving_mass })
}
