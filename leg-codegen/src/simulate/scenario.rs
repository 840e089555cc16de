//! Reading a simulation scenario (docs/simulation.md, "The scenario file"): YAML with every
//! problem collected and located, as a spec is read.

use crate::error::{Ctxt, Error, Loc};
use crate::problem::{Physics, Scenario as Problem, Schema};
use crate::spec::read::{entries, list, number, numbers3, read_source, scalar_text};
use crate::spec::yaml::{self, Kind, Node};
use leg_sim::Integrator;
use leg_sim::control::Feedforward;
use leg_sim::ground::Ground;
use std::collections::HashMap;
use std::path::Path;

/// A run to simulate: everything but the leg, which is the spec's.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// How long, s.
    pub duration: f64,
    /// The step, s.
    pub dt: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Every how many steps a sample is logged (1: every step).
    pub log_every: u64,
    /// The joint angles at the start, rad.
    pub q: Vec<f64>,
    /// The joint rates at the start, rad/s.
    pub qd: Vec<f64>,
    /// The body's motion; `None` at rest at the origin, level (a fixed base's only pose).
    pub body: Option<BodyPath>,
    /// The ground, if any (its normal written, or against gravity).
    pub ground: Option<Ground>,
    /// The controller.
    pub controller: ControllerSpec,
}

/// A body moving at a constant world velocity, its attitude constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPath {
    /// Where its frame's origin starts, world components, m.
    pub position: [f64; 3],
    /// Body → world.
    pub rotation: [[f64; 3]; 3],
    /// The velocity, world components, m/s.
    pub velocity: [f64; 3],
}

/// How the torques are made.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerSpec {
    /// None: the springs only.
    Passive,
    /// Joint PD to a held posture, with a feed-forward.
    Pd {
        /// The posture; `None`: the start's q.
        reference: Option<Vec<f64>>,
        /// Per joint.
        kp: Vec<f64>,
        /// Per joint.
        kd: Vec<f64>,
        /// The feed-forward.
        feedforward: Feedforward,
        /// Per joint; `None`: all.
        driven: Option<Vec<bool>>,
    },
    /// The foot-trajectory gait under computed torque.
    Gait(GaitSpec),
}

/// A gait controller as written.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSpec {
    /// The foot's path.
    pub path: GaitPath,
    /// 1/s².
    pub kp: f64,
    /// 1/s.
    pub kd: f64,
    /// Per joint; `None`: all.
    pub driven: Option<Vec<bool>>,
}

/// A gait's foot path as written, completed from the body's motion and gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitPath {
    /// s.
    pub period: f64,
    /// Stance fraction.
    pub duty: f64,
    /// m/s (written, or the body's speed).
    pub speed: f64,
    /// m.
    pub height: f64,
    /// The foot at mid-stance, body components: given, or the foot tip at this posture.
    pub neutral: Neutral,
    /// The walking direction, body components (written, or the body's velocity's direction).
    pub forward: [f64; 3],
    /// Up, body components (written, or against gravity).
    pub up: [f64; 3],
}

/// The gait's mid-stance foot point.
#[derive(Debug, Clone, PartialEq)]
pub enum Neutral {
    /// Body components, m.
    Point([f64; 3]),
    /// The foot tip at these joint angles.
    Posture(Vec<f64>),
}

const TOP_KEYS: &[&str] =
    &["duration", "dt", "integrator", "log_every", "start", "body", "ground", "controller"];
const START_KEYS: &[&str] = &["q", "qd"];
const BODY_KEYS: &[&str] = &["position", "rpy", "velocity"];
const GROUND_KEYS: &[&str] = &["point", "normal", "stiffness", "damping", "friction", "slip"];
const CONTROLLER_KEYS: &[&str] = &["pd", "gait"];
const PD_KEYS: &[&str] = &["reference", "kp", "kd", "feedforward", "driven"];
/// A gait's foot path.
pub(crate) const PATH_KEYS: &[&str] =
    &["period", "duty", "speed", "height", "neutral", "posture", "forward", "up"];
const GAIT_KEYS: &[&str] =
    &["period", "duty", "speed", "height", "neutral", "posture", "forward", "up", "kp", "kd", "driven"];
const INTEGRATORS: &[&str] = &["rk4", "semi_implicit_euler"];
const FEEDFORWARDS: &[&str] = &["none", "gravity", "inverse_dynamics"];

/// What of the leg a scenario's reading needs.
#[derive(Debug, Clone, Copy)]
pub struct Leg {
    /// The joint count.
    pub joints: usize,
    /// Whether its base is fixed.
    pub fixed: bool,
    /// Gravity, world components, m/s².
    pub gravity: [f64; 3],
}

/// Reads the scenario file at `path` for `leg`.
pub fn load(path: &Path, leg: Leg) -> Result<Scenario, Error> {
    let source = read_source(path)?;
    let source = crate::source::without_bom(&source);
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    let mut cx = Ctxt::default();
    let scenario = read(&mut cx, &root, leg);
    cx.finish(path)?;
    Ok(scenario)
}

/// A positive number (`what` must be > 0).
pub(crate) fn positive(cx: &mut Ctxt, node: &Node, what: &str) -> f64 {
    match number(cx, node, what) {
        Some(v) if v > 0.0 => v,
        Some(v) => {
            cx.error(
                node.loc,
                Physics::NotPositive { what: what.into(), value: v.to_string(), rule: "it must be > 0" },
            );
            f64::NAN
        }
        None => f64::NAN,
    }
}

/// A number ≥ 0.
pub(crate) fn nonnegative(cx: &mut Ctxt, node: &Node, what: &str) -> f64 {
    match number(cx, node, what) {
        Some(v) if v >= 0.0 => v,
        Some(v) => {
            cx.error(
                node.loc,
                Physics::Negative { what: what.into(), value: v.to_string(), rule: "it must be ≥ 0" },
            );
            f64::NAN
        }
        None => f64::NAN,
    }
}

/// `n` numbers, one per joint.
pub(crate) fn per_joint(cx: &mut Ctxt, node: &Node, what: &str, n: usize) -> Vec<f64> {
    match list(cx, node, what, n) {
        Some(items) => items.iter().map(|i| number(cx, i, what).unwrap_or(f64::NAN)).collect(),
        None => vec![f64::NAN; n],
    }
}

/// One gain for every joint, or one per joint; ≥ 0.
fn gains(cx: &mut Ctxt, node: &Node, what: &str, n: usize) -> Vec<f64> {
    let values = match node.kind {
        Kind::Seq(_) => per_joint(cx, node, what, n),
        _ => vec![number(cx, node, what).unwrap_or(f64::NAN); n],
    };
    if values.iter().any(|&v| v < 0.0) {
        cx.error(
            node.loc,
            Physics::Negative {
                what: what.into(), value: format!("{values:?}"), rule: "gains must be ≥ 0"
            },
        );
    }
    values
}

/// A unit vector.
fn unit(cx: &mut Ctxt, node: &Node, what: &str) -> [f64; 3] {
    let v = numbers3(cx, node, what);
    let length = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if (length - 1.0).abs() > 1e-9 {
        cx.error(node.loc, Physics::Axis { what: what.into(), length });
    }
    v
}

/// One of `allowed`, by name.
pub(crate) fn choice<'a>(
    cx: &mut Ctxt,
    node: &'a Node,
    what: &str,
    allowed: &'static [&'static str],
) -> Option<&'a str> {
    let text = scalar_text(cx, node, what)?;
    if allowed.contains(&text) {
        Some(text)
    } else {
        cx.error(node.loc, Problem::Choice { what: what.into(), value: text.into(), allowed });
        None
    }
}

pub(crate) fn driven(cx: &mut Ctxt, node: &Node, what: &str, n: usize) -> Vec<bool> {
    let Some(items) = list(cx, node, what, n) else { return vec![true; n] };
    items
        .iter()
        .map(|i| match i.as_scalar() {
            Some("true") => true,
            Some("false") => false,
            _ => {
                cx.error(
                    i.loc,
                    Schema::Kind { what: what.into(), expected: "true or false".into(), found: i.shape() },
                );
                true
            }
        })
        .collect()
}

pub(crate) fn required<'n>(
    cx: &mut Ctxt,
    map: &HashMap<&str, &'n Node>,
    at: Loc,
    what: &str,
    key: &'static str,
) -> Option<&'n Node> {
    let v = map.get(key).copied();
    if v.is_none() {
        cx.error(at, Schema::Missing { what: what.into(), key });
    }
    v
}

fn read(cx: &mut Ctxt, root: &Node, leg: Leg) -> Scenario {
    let n = leg.joints;
    let top = entries(cx, root, "the scenario", TOP_KEYS);
    let at = root.loc;
    let duration = required(cx, &top, at, "the scenario", "duration")
        .map_or(f64::NAN, |v| nonnegative(cx, v, "duration"));
    let dt = required(cx, &top, at, "the scenario", "dt").map_or(f64::NAN, |v| positive(cx, v, "dt"));
    let steps = duration / dt;
    if steps > leg_sim::MAX_STEPS {
        cx.error(
            top.get("duration").map_or(at, |v| v.loc),
            Problem::Steps { steps, max: leg_sim::MAX_STEPS },
        );
    }
    let integrator = match top.get("integrator").and_then(|v| choice(cx, v, "integrator", INTEGRATORS)) {
        Some("semi_implicit_euler") => Integrator::SemiImplicitEuler,
        _ => Integrator::Rk4,
    };
    let log_every = match top.get("log_every") {
        Some(v) => match number(cx, v, "log_every") {
            Some(k) if k >= 1.0 && k.fract() == 0.0 && k <= 1e9 => k as u64,
            Some(k) => {
                cx.error(
                    v.loc,
                    Physics::NotPositive {
                        what: "log_every".into(),
                        value: k.to_string(),
                        rule: "a whole number of steps, 1 to 1e9",
                    },
                );
                1
            }
            None => 1,
        },
        None => 1,
    };
    let (mut q, mut qd) = (vec![f64::NAN; n], vec![0.0; n]);
    if let Some(start) = required(cx, &top, at, "the scenario", "start") {
        let s = entries(cx, start, "`start`", START_KEYS);
        if let Some(v) = required(cx, &s, start.loc, "`start`", "q") {
            q = per_joint(cx, v, "start q", n);
        }
        if let Some(v) = s.get("qd") {
            qd = per_joint(cx, v, "start qd", n);
        }
    }
    let body = top.get("body").map(|b| {
        if leg.fixed {
            cx.error(b.loc, Problem::FixedBase { what: "`body`".into() });
        }
        let m = entries(cx, b, "`body`", BODY_KEYS);
        let v3 = |cx: &mut Ctxt, key: &str| {
            m.get(key).map_or([0.0; 3], |v| numbers3(cx, v, &format!("body {key}")))
        };
        let rpy = v3(cx, "rpy");
        BodyPath {
            position: v3(cx, "position"),
            rotation: crate::spec::rpy_matrix(rpy),
            velocity: v3(cx, "velocity"),
        }
    });
    let ground = top.get("ground").map(|g| {
        let m = entries(cx, g, "`ground`", GROUND_KEYS);
        Ground {
            point: m.get("point").map_or([0.0; 3], |v| numbers3(cx, v, "ground point")),
            normal: match m.get("normal") {
                Some(v) => unit(cx, v, "ground normal"),
                None => against_gravity(cx, g.loc, "ground normal", leg.gravity),
            },
            stiffness: required(cx, &m, g.loc, "`ground`", "stiffness")
                .map_or(f64::NAN, |v| nonnegative(cx, v, "ground stiffness")),
            damping: m.get("damping").map_or(0.0, |v| nonnegative(cx, v, "ground damping")),
            friction: m.get("friction").map_or(0.0, |v| nonnegative(cx, v, "ground friction")),
            slip: m.get("slip").map_or(1e-3, |v| positive(cx, v, "ground slip")),
        }
    });
    let controller = match top.get("controller") {
        None => ControllerSpec::Passive,
        Some(c) => read_controller(cx, c, leg, body.as_ref()),
    };
    Scenario { duration, dt, integrator, log_every, q, qd, body, ground, controller }
}

/// Up: the unit vector against `gravity`, world components (an error at `at` if there is none).
fn against_gravity(cx: &mut Ctxt, at: Loc, what: &str, gravity: [f64; 3]) -> [f64; 3] {
    let g = gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    if g > 0.0 {
        gravity.map(|x| -x / g)
    } else {
        cx.error(
            at,
            Problem::Needs { what: what.into(), why: "the spec has no gravity to point up against" },
        );
        [f64::NAN; 3]
    }
}

/// `v` (world components) in the body's components.
fn to_body(body: Option<&BodyPath>, v: [f64; 3]) -> [f64; 3] {
    match body {
        Some(b) => [0, 1, 2].map(|c| (0..3).map(|r| b.rotation[r][c] * v[r]).sum()),
        None => v,
    }
}

fn read_controller(cx: &mut Ctxt, c: &Node, leg: Leg, body: Option<&BodyPath>) -> ControllerSpec {
    let n = leg.joints;
    let m = entries(cx, c, "`controller`", CONTROLLER_KEYS);
    match (m.get("pd"), m.get("gait")) {
        (Some(pd), None) => {
            let p = entries(cx, pd, "`controller pd`", PD_KEYS);
            let gain = |cx: &mut Ctxt, key: &'static str| {
                required(cx, &p, pd.loc, "`controller pd`", key)
                    .map_or(vec![f64::NAN; n], |v| gains(cx, v, &format!("pd {key}"), n))
            };
            let (kp, kd) = (gain(cx, "kp"), gain(cx, "kd"));
            let feedforward =
                match p.get("feedforward").and_then(|v| choice(cx, v, "pd feedforward", FEEDFORWARDS)) {
                    Some("gravity") => Feedforward::Gravity,
                    Some("inverse_dynamics") => Feedforward::InverseDynamics,
                    _ => Feedforward::None,
                };
            ControllerSpec::Pd {
                reference: p.get("reference").map(|v| per_joint(cx, v, "pd reference", n)),
                kp,
                kd,
                feedforward,
                driven: p.get("driven").map(|v| driven(cx, v, "pd driven", n)),
            }
        }
        (None, Some(gait)) => {
            let what = "`controller gait`";
            let g = entries(cx, gait, what, GAIT_KEYS);
            let path = read_gait_path(cx, &g, gait.loc, what, leg, body);
            let gain = |cx: &mut Ctxt, key: &'static str| {
                required(cx, &g, gait.loc, what, key)
                    .map_or(f64::NAN, |v| nonnegative(cx, v, &format!("gait {key}")))
            };
            ControllerSpec::Gait(GaitSpec {
                path,
                kp: gain(cx, "kp"),
                kd: gain(cx, "kd"),
                driven: g.get("driven").map(|v| driven(cx, v, "gait driven", n)),
            })
        }
        (a, _) => {
            let given = if a.is_some() { 2 } else { 0 };
            cx.error(c.loc, Problem::OneOf { what: "`controller`".into(), keys: ["pd", "gait"], given });
            ControllerSpec::Passive
        }
    }
}

/// The foot path of a gait (the keys of [`PATH_KEYS`] in `g`, the mapping at `at`); what it
/// leaves out follows from the body's motion and gravity.
pub(crate) fn read_gait_path(
    cx: &mut Ctxt,
    g: &HashMap<&str, &Node>,
    at: Loc,
    what: &str,
    leg: Leg,
    body: Option<&BodyPath>,
) -> GaitPath {
    let req = |cx: &mut Ctxt, key: &'static str, f: fn(&mut Ctxt, &Node, &str) -> f64| {
        required(cx, g, at, what, key).map_or(f64::NAN, |v| f(cx, v, &format!("gait {key}")))
    };
    let (period, height) = (req(cx, "period", positive), req(cx, "height", nonnegative));
    let duty = req(cx, "duty", positive);
    if duty >= 1.0 {
        let loc = g.get("duty").map_or(at, |v| v.loc);
        let rule = "the stance's fraction of the period, 0 < duty < 1";
        cx.error(loc, Physics::NotPositive { what: "gait duty".into(), value: duty.to_string(), rule });
    }
    let neutral = match (g.get("neutral"), g.get("posture")) {
        (Some(v), None) => Neutral::Point(numbers3(cx, v, "gait neutral")),
        (None, Some(v)) => Neutral::Posture(per_joint(cx, v, "gait posture", leg.joints)),
        (a, _) => {
            let given = if a.is_some() { 2 } else { 0 };
            cx.error(at, Problem::OneOf { what: what.into(), keys: ["neutral", "posture"], given });
            Neutral::Point([f64::NAN; 3])
        }
    };
    let velocity = body.map_or([0.0; 3], |b| b.velocity);
    let body_speed = velocity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let forward = match g.get("forward") {
        Some(v) => unit(cx, v, "gait forward"),
        None if body_speed > 0.0 => to_body(body, velocity.map(|x| x / body_speed)),
        None => {
            let why = "the body does not move, so no walking direction follows from it";
            cx.error(at, Problem::Needs { what: "gait forward".into(), why });
            [f64::NAN; 3]
        }
    };
    let up = match g.get("up") {
        Some(v) => unit(cx, v, "gait up"),
        None => to_body(body, against_gravity(cx, at, "gait up", leg.gravity)),
    };
    let speed = g.get("speed").map_or(body_speed, |v| nonnegative(cx, v, "gait speed"));
    GaitPath { period, duty, speed, height, neutral, forward, up }
}
