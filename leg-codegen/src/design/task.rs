//! Reading a design task (docs/design.md, "The task file"), every problem collected and located.

use crate::Spec;
use crate::error::{Ctxt, Error};
use crate::problem::{Physics, Scenario as Problem, Schema};
use crate::simulate::scenario::{
    BodyPath, GaitPath, Leg, Neutral, PATH_KEYS, choice, per_joint, read_gait_path, required,
};
use crate::spec::read::{entries, list, number, numbers3, read_source};
use crate::spec::yaml::{self, Kind, Node};
use std::path::Path;

/// What `design` minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// √(mean of τᵢ² over the samples and the moving joints), N·m.
    RmsTorque,
    /// max |τᵢ| over the samples and the moving joints, N·m (not smooth where the peak moves
    /// from one sample or joint to another).
    PeakTorque,
    /// Σᵢ ∫ max(τᵢ q̇ᵢ, 0) dt over one stride, the moving joints' positive work, J.
    PositiveWork,
}

impl Objective {
    /// The names a task writes.
    pub const NAMES: &'static [&'static str] = &["rms_torque", "peak_torque", "positive_work"];

    /// What it is, with its unit.
    pub fn describe(self) -> &'static str {
        match self {
            Objective::RmsTorque => "RMS motor torque, N·m",
            Objective::PeakTorque => "peak motor torque, N·m",
            Objective::PositiveWork => "positive mechanical work per stride, J",
        }
    }
}

/// A parameter the design may change, within bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Free {
    /// Its index in the spec's parameters.
    pub index: usize,
    /// [lower, upper], the spec's value inside.
    pub bounds: [f64; 2],
}

/// A design task.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The foot's path over a stride, body components, for a body moving at a constant velocity
    /// with a constant attitude.
    pub gait: GaitPath,
    /// The body's attitude (body → world); identity unless written.
    pub rotation: [[f64; 3]; 3],
    /// Samples over one stride.
    pub samples: usize,
    /// The ground's force on the foot tip in stance, body components, N.
    pub stance_force: [f64; 3],
    /// The joints the inverse kinematics moves (0-based); the others are held at the posture.
    pub moving: Vec<usize>,
    /// The posture the held joints keep, and where the inverse kinematics starts.
    pub posture: Vec<f64>,
    /// The free parameters, in the task's order.
    pub free: Vec<Free>,
    /// What is minimised.
    pub objective: Objective,
}

const TOP_KEYS: &[&str] =
    &["gait", "body_rpy", "samples", "stance_force", "moving", "posture", "free", "objective"];

/// The most samples per stride a task may ask for.
pub const MAX_SAMPLES: f64 = 10_000.0;

/// Reads the design task at `path` for `spec`'s leg.
pub fn load(path: &Path, spec: &Spec) -> Result<Task, Error> {
    let source = read_source(path)?;
    let source = crate::source::without_bom(&source);
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    let mut cx = Ctxt::default();
    let leg = crate::simulate::leg_of(spec);
    let task = read(&mut cx, &root, spec, leg);
    cx.finish(path)?;
    Ok(task)
}

fn read(cx: &mut Ctxt, root: &Node, spec: &Spec, leg: Leg) -> Task {
    let n = leg.joints;
    let top = entries(cx, root, "the task", TOP_KEYS);
    let at = root.loc;
    let rpy = top.get("body_rpy").map_or([0.0; 3], |v| numbers3(cx, v, "body_rpy"));
    if leg.fixed && top.contains_key("body_rpy") {
        cx.error(top["body_rpy"].loc, Problem::FixedBase { what: "`body_rpy`".into() });
    }
    let rotation = crate::spec::rpy_matrix(rpy);
    let body = BodyPath { position: [0.0; 3], rotation, velocity: [0.0; 3] };
    let gait = match required(cx, &top, at, "the task", "gait") {
        Some(g) => {
            let m = entries(cx, g, "`gait`", PATH_KEYS);
            if !m.contains_key("speed") {
                cx.error(g.loc, Schema::Missing { what: "`gait`".into(), key: "speed" });
            }
            read_gait_path(cx, &m, g.loc, "`gait`", leg, Some(&body))
        }
        None => read_gait_path(cx, &Default::default(), at, "`gait`", leg, Some(&body)),
    };
    let samples = match top.get("samples") {
        Some(v) => match number(cx, v, "samples") {
            Some(k) if k >= 4.0 && k.fract() == 0.0 && k <= MAX_SAMPLES => k as usize,
            Some(k) => {
                let rule = "a whole number of samples per stride, 4 to 10000";
                cx.error(v.loc, Physics::NotPositive { what: "samples".into(), value: k.to_string(), rule });
                4
            }
            None => 4,
        },
        None => 200,
    };
    let stance_force = required(cx, &top, at, "the task", "stance_force")
        .map_or([0.0; 3], |v| numbers3(cx, v, "stance_force"));
    let posture = match (&gait.neutral, top.get("posture")) {
        (_, Some(v)) => per_joint(cx, v, "posture", n),
        (Neutral::Posture(q), None) => q.clone(),
        (Neutral::Point(_), None) => {
            let why = "the held joints keep its angles and the inverse kinematics starts there (or give the gait's mid-stance point as a `posture`)";
            cx.error(at, Problem::Needs { what: "`posture`".into(), why });
            vec![0.0; n]
        }
    };
    let moving = match required(cx, &top, at, "the task", "moving") {
        Some(v) => read_moving(cx, v, n),
        None => Vec::new(),
    };
    let free = match required(cx, &top, at, "the task", "free") {
        Some(v) => read_free(cx, v, spec),
        None => Vec::new(),
    };
    let objective = match required(cx, &top, at, "the task", "objective")
        .and_then(|v| choice(cx, v, "objective", Objective::NAMES))
    {
        Some("peak_torque") => Objective::PeakTorque,
        Some("positive_work") => Objective::PositiveWork,
        _ => Objective::RmsTorque,
    };
    Task { gait, rotation, samples, stance_force, moving, posture, free, objective }
}

/// The joints the inverse kinematics moves: 1 to 3 distinct joint numbers, 1-based as written.
fn read_moving(cx: &mut Ctxt, node: &Node, n: usize) -> Vec<usize> {
    let Kind::Seq(items) = &node.kind else {
        cx.error(
            node.loc,
            Schema::Kind {
                what: "moving".into(),
                expected: "a list of joint numbers".into(),
                found: node.shape(),
            },
        );
        return Vec::new();
    };
    if items.is_empty() || items.len() > 3 {
        let why = "the foot's position has three coordinates: 1 to 3 joints move it (the others are held)";
        cx.error(node.loc, Problem::Needs { what: "moving: 1 to 3 joints".into(), why });
    }
    let mut out = Vec::new();
    for i in items {
        match number(cx, i, "moving") {
            Some(j) if j >= 1.0 && j.fract() == 0.0 && j <= n as f64 && !out.contains(&(j as usize - 1)) => {
                out.push(j as usize - 1)
            }
            Some(j) => {
                let rule = "a joint number from 1 to the joint count, each once";
                cx.error(i.loc, Physics::NotPositive { what: "moving".into(), value: j.to_string(), rule });
            }
            None => {}
        }
    }
    out
}

/// `free`: a mapping from parameter names to [lower, upper] bounds holding the spec's value.
fn read_free(cx: &mut Ctxt, node: &Node, spec: &Spec) -> Vec<Free> {
    let Kind::Map(items) = &node.kind else {
        cx.error(
            node.loc,
            Schema::Kind {
                what: "free".into(),
                expected: "a mapping of parameter names to [lower, upper]".into(),
                found: node.shape(),
            },
        );
        return Vec::new();
    };
    let names: Vec<&str> = spec.parameters.iter().map(|p| p.name.as_str()).collect();
    let mut out: Vec<Free> = Vec::new();
    for (k, v) in items {
        let Some(name) = k.as_scalar() else {
            cx.error(k.loc, Schema::KeyNotPlain { what: "free".into() });
            continue;
        };
        let Some(index) = names.iter().position(|n| *n == name) else {
            let suggestion = crate::error::nearest(name, names.iter().copied()).map(String::from);
            cx.error(
                k.loc,
                Schema::Unknown { what: "free (the spec's parameters)".into(), key: name.into(), suggestion },
            );
            continue;
        };
        if out.iter().any(|f| f.index == index) {
            cx.error(k.loc, Schema::Duplicate { what: "free".into(), key: name.into(), first: None });
            continue;
        }
        let what = format!("free {name}");
        let Some(b) = list(cx, v, &what, 2) else { continue };
        let (Some(lo), Some(hi)) = (number(cx, &b[0], &what), number(cx, &b[1], &what)) else { continue };
        let value = spec.parameters[index].value;
        if !(lo < hi && lo <= value && value <= hi) {
            cx.error(
                v.loc,
                Physics::Limits {
                    what: format!("{what} (the spec's value {value} inside)"),
                    lower: lo,
                    upper: hi,
                },
            );
            continue;
        }
        out.push(Free { index, bounds: [lo, hi] });
    }
    if out.is_empty() && matches!(&node.kind, Kind::Map(m) if m.is_empty()) {
        let why = "the design changes these parameters and nothing else";
        cx.error(node.loc, Problem::Needs { what: "free: at least one parameter".into(), why });
    }
    out
}
