//! Importing a robot's URDF: the chain from a base link to a foot link becomes a spec, in the
//! URDF's own frames and with its own numbers.
//!
//! Revolute and continuous joints become the spec's links; fixed joints, and joints the user
//! locks, are merged (every link reached through them joins the body before it: mass, centre
//! of mass, inertia by the parallel-axis theorem, inertial frames turned); placements are
//! written as the URDF's `origin: { xyz, rpy }`; limits are kept, axes made unit (reported),
//! `<dynamics damping friction>` imported as the joint's friction (`--no-friction`: a comment).
//! An inertia no rigid body has is imported as it is, with a
//! warning, or repaired on request. The body frame is the base link's and gravity is written in
//! it (`[0, 0, -9.81]` unless told otherwise). docs/spec.md, "From URDF", has the conventions.
//!
//! The import builds a [`Spec`] (`build`) that the one spec writer turns into text, and every
//! problem is reported at its line of the URDF.

mod build;
mod chain;
pub mod geometry;
mod model;
mod vehicle;

pub use chain::Locks;
pub use vehicle::{ImportedVehicle, VehicleOptions, import_vehicle};

use crate::error::{Ctxt, Error};
use crate::spec::validate::limits;
use crate::spec::write::Placement;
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
    /// Joints taken as fixed at a value.
    pub lock: Locks,
    /// Replace an inertia no rigid body has by the nearest consistent one (default: import it
    /// as it is, with a warning).
    pub repair_inertia: bool,
    /// Leave each joint's `<dynamics damping friction>` out (recorded as a comment) instead of
    /// importing it as the joint's viscous and Coulomb friction.
    pub no_friction: bool,
    /// An SRDF whose `<rotor_params>` give the chain's joints their rotors' inertia and gear
    /// ratio (Pinocchio's convention; the reflected rotor model).
    pub srdf: Option<std::path::PathBuf>,
    /// An actuator overlay (joint name → `actuator` section, docs/spec.md "Actuators"): each
    /// joint it names gets that drive, in place of what the URDF and the SRDF give it.
    pub actuators: Option<std::path::PathBuf>,
}

impl ImportOptions {
    /// The chain from `base` to `foot`, with the defaults: the foot link's origin, gravity
    /// `[0, 0, -9.81]`, a moving base with Euler angles, nothing locked or repaired.
    pub fn new(base: impl Into<String>, foot: impl Into<String>) -> Self {
        ImportOptions {
            base: base.into(),
            foot: foot.into(),
            foot_offset: [0.0; 3],
            gravity: [0.0, 0.0, -9.81],
            fixed_base: false,
            attitude: None,
            name: None,
            lock: Locks::default(),
            repair_inertia: false,
            no_friction: false,
            srdf: None,
            actuators: None,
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
        let joints: Vec<String> = self
            .lock
            .joints
            .iter()
            .map(|(j, v)| if *v == 0.0 { j.clone() } else { format!("{j}={v}") })
            .collect();
        match (self.lock.branches, joints.is_empty()) {
            (true, true) => c.push_str(" --lock"),
            (true, false) => c.push_str(&format!(" --lock --lock {}", joints.join(","))),
            (false, false) => c.push_str(&format!(" --lock {}", joints.join(","))),
            (false, true) => {}
        }
        if self.repair_inertia {
            c.push_str(" --repair-inertia");
        }
        if self.no_friction {
            c.push_str(" --no-friction");
        }
        if let Some(s) = &self.srdf {
            c.push_str(&format!(" --srdf {}", s.display()));
        }
        if let Some(a) = &self.actuators {
            c.push_str(&format!(" --actuators {}", a.display()));
        }
        c
    }

    /// Every option within what a spec may hold, each problem naming the option.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |option: &'static str, message: String| Err(Error::Option { option, message });
        let within = |v: &[f64; 3], max: f64| v.iter().all(|x| x.is_finite() && x.abs() <= max);
        if !within(&self.gravity, limits::GRAVITY) {
            return bad(
                "gravity",
                format!(
                    "{:?} must be three finite numbers of at most {:e} m/s²",
                    self.gravity,
                    limits::GRAVITY
                ),
            );
        }
        if !within(&self.foot_offset, limits::LENGTH) {
            return bad(
                "foot_offset",
                format!(
                    "{:?} must be three finite numbers of at most {:e} m",
                    self.foot_offset,
                    limits::LENGTH
                ),
            );
        }
        if let Some(n) = &self.name {
            let mut c = n.chars();
            let ident = matches!(c.next(), Some(f) if f.is_ascii_alphabetic() || f == '_')
                && c.all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ident {
                return bad("name", format!("`{n}` must be a Rust identifier (letters, digits, `_`)"));
            }
        }
        if let Some((j, v)) = self.lock.joints.iter().find(|(_, v)| !v.is_finite() || v.abs() > limits::ANGLE)
        {
            return bad(
                "lock",
                format!("joint `{j}` at {v}: a lock value must be finite, at most {:e}", limits::ANGLE),
            );
        }
        Ok(())
    }
}

/// An imported chain.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The spec; its links are placed at their joints' lines of the URDF, so that a problem
    /// found later is reported there.
    pub spec: Spec,
    /// The spec as YAML text, every entry commented with its URDF origin; it reads back to
    /// `spec`.
    pub yaml: String,
    /// Values the import changed or could not take as they are, each with its size.
    pub warnings: Vec<String>,
    /// What the import left out or only recorded (ignored elements, damping, mimic joints).
    pub notes: Vec<String>,
    /// The mass of the chain's moving bodies, kg.
    pub moving_mass: f64,
}

/// Imports the chain from `opts.base` to `opts.foot` of the URDF at `path`.
pub fn import(path: &Path, opts: &ImportOptions) -> Result<Imported, Error> {
    let text = crate::source::read(path).map_err(|e| match e {
        crate::source::TextError::Io(source) => Error::Io { path: path.to_path_buf(), source },
        crate::source::TextError::Bad(d) => Error::Urdf { path: path.to_path_buf(), diagnostics: vec![d] },
    })?;
    import_str(&text, path, opts)
}

/// Imports from URDF text; `path` names it in messages and in the spec.
pub fn import_str(text: &str, path: &Path, opts: &ImportOptions) -> Result<Imported, Error> {
    opts.validate()?;
    // The SRDF first: its errors are its own file's.
    let rotors = match &opts.srdf {
        Some(srdf) => {
            let text = crate::source::read(srdf).map_err(|e| match e {
                crate::source::TextError::Io(source) => Error::Io { path: srdf.to_path_buf(), source },
                crate::source::TextError::Bad(d) => {
                    Error::Urdf { path: srdf.to_path_buf(), diagnostics: vec![d] }
                }
            })?;
            let mut srdf_cx = Ctxt::default();
            let rotors = model::read_rotor_params(&mut srdf_cx, crate::source::without_bom(&text));
            srdf_cx.finish_urdf(srdf)?;
            rotors
        }
        None => Vec::new(),
    };
    let overlay = match &opts.actuators {
        Some(file) => {
            crate::spec::read::parse_actuator_overlay(&crate::spec::read::read_source(file)?, file)?
        }
        None => Vec::new(),
    };
    let mut cx = Ctxt::default();
    let robot = model::read(&mut cx, crate::source::without_bom(text));
    // The overlay's joints must be the URDF's: a misspelt one would silently drive nothing.
    if let (Some(robot), Some(file)) = (&robot, &opts.actuators) {
        let mut overlay_cx = Ctxt::default();
        for d in overlay.iter().filter(|d| !robot.joints.iter().any(|j| j.name == d.joint)) {
            let suggestion = crate::error::nearest(&d.joint, robot.joints.iter().map(|j| j.name.as_str()));
            overlay_cx.error(
                d.loc,
                crate::problem::Urdf::UnknownJoint {
                    joint: d.joint.clone(),
                    suggestion: suggestion.map(str::to_string),
                },
            );
        }
        if let Err(e) = overlay_cx.finish(file) {
            cx.finish_urdf(path)?;
            return Err(e);
        }
    }
    let chain = match &robot {
        Some(robot) if cx.is_empty() => {
            chain::chain(&mut cx, robot, &opts.base, &opts.foot, opts.foot_offset, &opts.lock)
        }
        _ => None,
    };
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let built = match (&robot, chain) {
        (Some(robot), Some(chain)) if cx.is_empty() => {
            Some(build::spec(&mut cx, robot, &chain, opts, (path, &file), (&rotors, &overlay)))
        }
        _ => None,
    };
    cx.finish_urdf(path)?;
    let built =
        built.ok_or_else(|| Error::Internal { message: "a URDF was refused without a reason".into() })?;
    let yaml = built.spec.to_yaml(Placement::Origins, &built.notes);
    // The text must read back as the spec it was written from: one reader, one set of rules.
    let back = crate::parse_spec(&yaml, &path.with_extension("imported.yaml"))
        .map_err(|e| Error::Internal { message: format!("the imported spec does not read back: {e}") })?;
    if back.to_yaml(Placement::Origins, &built.notes) != yaml {
        return Err(Error::Internal {
            message: "the imported spec reads back differently from what was written".into(),
        });
    }
    Ok(Imported {
        spec: built.spec,
        yaml,
        warnings: built.warnings,
        notes: built.info,
        moving_mass: built.moving_mass,
    })
}
