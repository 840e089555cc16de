//! A vehicle spec: a floating body and the legs mounted on it (docs/spec.md, "Vehicles").
//!
//! Each leg is a leg spec (a file, or written inline) placed at a pose on the body, or the
//! mirror image of a leg declared before it, reflected in the body's sagittal (x–z) plane.
//! The legs' own `body` sections give their shoulders; their gravity and base are the
//! vehicle's, not theirs.

use super::read::{entries, list, number, numbers3, read_spec, scalar_text};
use super::validate;
use super::yaml::{self, Kind, Node};
use super::{Link, Quantity, Rotation, Spec, rpy_matrix};
use crate::error::{Ctxt, Error, nearest};
use crate::problem::{Physics, Schema, Vehicle as Problem};
use std::path::{Path, PathBuf};

/// The most legs a vehicle may have.
pub const MAX_LEGS: usize = 8;
/// The most joints a vehicle may have in all (its mass matrix is (6 + joints)²).
pub const MAX_JOINTS: usize = 48;

/// A vehicle: the body's inertia, gravity, and the legs in declared order (the generalized
/// coordinates' order after the body's six).
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// The file it was read from (for messages).
    pub path: PathBuf,
    /// Its name: the generated module's.
    pub name: String,
    /// What it is.
    pub description: Option<String>,
    /// The body alone, without any leg.
    pub body: RigidBody,
    /// Gravity's acceleration in world components, m/s² (URDF's world: z up).
    pub gravity: [f64; 3],
    /// The legs.
    pub legs: Vec<Mount>,
}

/// A rigid body's inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass from the body frame's origin, body components, m.
    pub com: [f64; 3],
    /// Inertia about the centre of mass, body components, kg·m².
    pub inertia: [[f64; 3]; 3],
}

/// One leg on the body.
#[derive(Debug, Clone)]
pub struct Mount {
    /// Its name (LF, RH, …): the prefix of its joints' names.
    pub name: String,
    /// The leg as mounted (a mirror's spec is the reflected one).
    pub spec: Spec,
    /// The leg frame's origin from the body frame's origin, body components, m.
    pub xyz: [f64; 3],
    /// The leg frame's axes in body components (columns): leg components → body components.
    pub rotation: [[f64; 3]; 3],
    /// The leg this one reflects, by index, if it is a mirror.
    pub mirror_of: Option<usize>,
}

impl Vehicle {
    /// The number of joints in all.
    pub fn dof(&self) -> usize {
        self.legs.iter().map(|l| l.spec.dof()).sum()
    }

    /// The index of each leg's first joint among the vehicle's joints.
    pub fn offsets(&self) -> Vec<usize> {
        self.legs.iter().scan(0, |at, l| Some(std::mem::replace(at, *at + l.spec.dof()))).collect()
    }
}

const TOP_KEYS: &[&str] = &["vehicle"];
const VEHICLE_KEYS: &[&str] = &["name", "description", "body", "gravity", "legs"];
const BODY_KEYS: &[&str] = &["mass", "com", "inertia"];
const LEG_KEYS: &[&str] = &["name", "spec", "origin", "mirror"];
const ORIGIN_KEYS: &[&str] = &["xyz", "rpy"];

/// Whether a spec file's text is a vehicle's (its top-level key is `vehicle`).
pub fn is_vehicle(source: &str) -> bool {
    yaml::parse(crate::source::without_bom(source)).is_ok_and(|root| match &root.kind {
        Kind::Map(items) => items.iter().any(|(k, _)| k.as_scalar() == Some("vehicle")),
        _ => false,
    })
}

/// Reads and parses a vehicle spec; the legs' spec files are found relative to its directory.
pub fn load_vehicle(path: &Path) -> Result<Vehicle, Error> {
    parse_vehicle(&super::read::read_source(path)?, path)
}

/// Parses vehicle spec text; `path` places its legs' files and names it in messages.
pub fn parse_vehicle(source: &str, path: &Path) -> Result<Vehicle, Error> {
    let source = crate::source::without_bom(source);
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    let lines: Vec<Vec<char>> = source.lines().map(|l| l.chars().collect()).collect();
    let mut cx = Ctxt::default();
    let top = entries(&mut cx, &root, "the vehicle spec", TOP_KEYS);
    let vehicle = match top.get("vehicle") {
        Some(v) => read_vehicle(&mut cx, v, path, &lines),
        None => {
            cx.error(root.loc, Schema::Missing { what: "the vehicle spec".into(), key: "vehicle" });
            None
        }
    };
    cx.finish(path)?;
    Ok(vehicle.expect("a vehicle read without errors"))
}

fn read_vehicle(cx: &mut Ctxt, node: &Node, path: &Path, lines: &[Vec<char>]) -> Option<Vehicle> {
    let v = entries(cx, node, "`vehicle`", VEHICLE_KEYS);
    let name = match v.get("name") {
        Some(n) => match scalar_text(cx, n, "`vehicle.name`") {
            Some(t) if is_identifier(t) => Some(t.to_string()),
            Some(t) => {
                cx.error(n.loc, Schema::SpecName { name: t.into() });
                None
            }
            None => None,
        },
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle`".into(), key: "name" });
            None
        }
    };
    let description = v.get("description").and_then(|n| n.as_scalar()).map(str::to_string);
    let body = match v.get("body") {
        Some(b) => read_body(cx, b),
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle`".into(), key: "body" });
            None
        }
    };
    let gravity = match v.get("gravity") {
        Some(g) => {
            let g3 = numbers3(cx, g, "`vehicle.gravity`");
            let size = g3.iter().map(|x| x * x).sum::<f64>().sqrt();
            if size > validate::limits::GRAVITY {
                let (what, max) = ("`vehicle.gravity`".to_string(), validate::limits::GRAVITY);
                cx.error(g.loc, Physics::Magnitude { what, value: size, max, unit: "m/s²" });
            }
            Some(g3)
        }
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle`".into(), key: "gravity" });
            None
        }
    };
    let legs = match v.get("legs") {
        Some(l) => read_legs(cx, l, path, lines),
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle`".into(), key: "legs" });
            None
        }
    };
    let legs = legs?;
    let joints: usize = legs.iter().map(|l| l.spec.dof()).sum();
    if joints > MAX_JOINTS {
        let count = joints;
        cx.error(node.loc, Problem::TooLarge { what: "joints", count, max: MAX_JOINTS });
    }
    Some(Vehicle { path: path.to_path_buf(), name: name?, description, body: body?, gravity: gravity?, legs })
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn read_body(cx: &mut Ctxt, node: &Node) -> Option<RigidBody> {
    let b = entries(cx, node, "`vehicle.body`", BODY_KEYS);
    let mass = match b.get("mass") {
        Some(m) => number(cx, m, "`vehicle.body.mass`").inspect(|&v| {
            if v <= 0.0 || v > validate::limits::MASS {
                let rule = "a floating body needs a mass greater than zero (and at most 1e6 kg)";
                let what = "`vehicle.body.mass`".to_string();
                cx.error(m.loc, Physics::NotPositive { what, value: format!("{v}"), rule });
            }
        }),
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle.body`".into(), key: "mass" });
            None
        }
    };
    let com = b.get("com").map_or([0.0; 3], |c| numbers3(cx, c, "`vehicle.body.com`"));
    let inertia = match b.get("inertia") {
        Some(i) => read_inertia(cx, i),
        None => {
            cx.error(node.loc, Schema::Missing { what: "`vehicle.body`".into(), key: "inertia" });
            None
        }
    };
    let (mass, inertia) = (mass?, inertia?);
    if let Err(violation) = validate::inertia(inertia, mass, com) {
        let at = b.get("inertia").map_or(node.loc, |n| n.loc);
        cx.error(at, Physics::Inertia { what: "`vehicle.body.inertia`".into(), violation });
    }
    Some(RigidBody { mass, com, inertia })
}

/// An inertia as a full 3×3 matrix or its diagonal.
fn read_inertia(cx: &mut Ctxt, node: &Node) -> Option<[[f64; 3]; 3]> {
    let what = "`vehicle.body.inertia`";
    let items = list(cx, node, what, 3)?;
    let mut m = [[0.0; 3]; 3];
    if items.iter().all(|i| i.as_scalar().is_some()) {
        for (k, item) in items.iter().enumerate() {
            m[k][k] = number(cx, item, what)?;
        }
    } else {
        for (r, row) in items.iter().enumerate() {
            m[r] = numbers3(cx, row, what);
        }
    }
    Some(m)
}

fn read_legs(cx: &mut Ctxt, node: &Node, path: &Path, lines: &[Vec<char>]) -> Option<Vec<Mount>> {
    let Kind::Seq(items) = &node.kind else {
        let found = node.shape();
        cx.error(
            node.loc,
            Schema::Kind { what: "`vehicle.legs`".into(), expected: "a list of legs".into(), found },
        );
        return None;
    };
    if items.is_empty() {
        cx.error(node.loc, Schema::Length { what: "`vehicle.legs`".into(), expected: 1, found: 0 });
    }
    if items.len() > MAX_LEGS {
        cx.error(node.loc, Problem::TooLarge { what: "legs", count: items.len(), max: MAX_LEGS });
    }
    let mut legs: Vec<Mount> = Vec::new();
    let mut ok = true;
    for item in items {
        match read_leg(cx, item, path, lines, &legs) {
            Some(leg) => legs.push(leg),
            None => ok = false,
        }
    }
    ok.then_some(legs)
}

fn read_leg(cx: &mut Ctxt, node: &Node, path: &Path, lines: &[Vec<char>], before: &[Mount]) -> Option<Mount> {
    let l = entries(cx, node, "a leg of `vehicle.legs`", LEG_KEYS);
    let name = match l.get("name") {
        Some(n) => match scalar_text(cx, n, "a leg's `name`") {
            Some(t) if !is_identifier(t) => {
                cx.error(n.loc, Schema::Name { what: "a leg".into(), name: t.into() });
                None
            }
            Some(t) if before.iter().any(|b| b.name == t) => {
                let first = None;
                cx.error(n.loc, Schema::Duplicate { what: "`vehicle.legs`".into(), key: t.into(), first });
                None
            }
            t => t.map(str::to_string),
        },
        None => {
            cx.error(node.loc, Schema::Missing { what: "a leg of `vehicle.legs`".into(), key: "name" });
            None
        }
    }?;
    match (l.get("spec"), l.get("mirror")) {
        (Some(s), None) => {
            let spec = leg_spec(cx, s, &name, path, lines)?;
            let (xyz, rotation) = match l.get("origin") {
                Some(o) => read_origin(cx, o),
                None => ([0.0; 3], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            };
            Some(Mount { name, spec, xyz, rotation, mirror_of: None })
        }
        (None, Some(m)) => {
            if let Some(o) = l.get("origin") {
                cx.error(o.loc, Problem::Source { leg: name });
                return None;
            }
            let of = scalar_text(cx, m, "`mirror`")?;
            let Some(index) = before.iter().position(|b| b.name == of) else {
                let suggestion = nearest(of, before.iter().map(|b| b.name.as_str())).map(String::from);
                cx.error(m.loc, Problem::MirrorOf { name: of.into(), suggestion });
                return None;
            };
            Some(mirrored(&before[index], name, index))
        }
        _ => {
            cx.error(node.loc, Problem::Source { leg: name });
            None
        }
    }
}

/// A leg's spec: a file relative to the vehicle's, or a mapping written inline.
fn leg_spec(cx: &mut Ctxt, node: &Node, leg: &str, path: &Path, lines: &[Vec<char>]) -> Option<Spec> {
    let spec = if let Kind::Map(_) = node.kind {
        let before = cx.len();
        let spec = read_spec(cx, node, path, lines);
        (cx.len() == before).then_some(spec)?
    } else {
        let file = scalar_text(cx, node, "a leg's `spec`")?;
        let at = path.parent().unwrap_or(Path::new("")).join(file);
        match super::read::load_spec(&at) {
            Ok(spec) => spec,
            Err(e) => {
                let (leg, file, message) = (leg.to_string(), file.to_string(), e.to_string());
                cx.error(node.loc, Problem::LegSpec { leg, file, message });
                return None;
            }
        }
    };
    if spec
        .links
        .iter()
        .any(|l| l.actuator.as_ref().is_some_and(|a| a.rotor_model == super::RotorModel::Full))
    {
        let because = "a full rotor model (rotor_model: full) is not supported on a vehicle yet; use the reflected model";
        cx.error(node.loc, Problem::LegUnsupported { leg: leg.to_string(), because });
        return None;
    }
    Some(spec)
}

/// xyz and rpy (URDF's: R = Rz(y) Ry(p) Rx(r)), the leg frame's axes in body components.
fn read_origin(cx: &mut Ctxt, node: &Node) -> ([f64; 3], [[f64; 3]; 3]) {
    let o = entries(cx, node, "a leg's `origin`", ORIGIN_KEYS);
    let xyz = o.get("xyz").map_or([0.0; 3], |n| numbers3(cx, n, "`origin.xyz`"));
    let rpy = o.get("rpy").map_or([0.0; 3], |n| numbers3(cx, n, "`origin.rpy`"));
    (xyz, rpy_matrix(rpy))
}

/// The reflection in the x–z plane, S = diag(1, −1, 1).
fn reflect(v: [f64; 3]) -> [f64; 3] {
    [v[0], -v[1], v[2]]
}

/// S M S for a matrix M: a rotation stays a rotation, an inertia tensor the reflected body's.
fn conjugate(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let s = [1.0, -1.0, 1.0];
    std::array::from_fn(|i| std::array::from_fn(|j| s[i] * m[i][j] * s[j]))
}

/// An axis of rotation is a pseudovector: its mirror image is −S a, so that the same angle
/// turns the reflected leg in the reflected sense (q of a mirrored leg means the mirror image
/// of the original's motion).
fn reflect_axis(a: [f64; 3]) -> [f64; 3] {
    [-a[0], a[1], -a[2]]
}

/// `leg` reflected in the body's sagittal plane, named `name`: the mount (S p, S M S) and the
/// leg's geometry reflected in its own frame, y → −y for every point, S A S for every fixed
/// rotation, S I S for every inertia and −S a for every axis; the same joint angles give the
/// mirror image of the original's posture.
fn mirrored(leg: &Mount, name: String, index: usize) -> Mount {
    let spec = &leg.spec;
    let num = |q: &Quantity| Quantity::Number(spec.value(q));
    let neg = |q: &Quantity| Quantity::Number(-spec.value(q));
    let point = |v: &[Quantity; 3]| [num(&v[0]), neg(&v[1]), num(&v[2])];
    let links: Vec<Link> = spec
        .links
        .iter()
        .map(|l| {
            let s = [1.0, -1.0, 1.0];
            let inertia = std::array::from_fn(|i| {
                std::array::from_fn(|j| Quantity::Number(s[i] * s[j] * spec.value(&l.inertia[i][j])))
            });
            let rotation = match &l.rotation {
                Rotation::Matrix(m) => Rotation::Matrix(conjugate(*m)),
                // S Rx(r) S = Rx(−r), S Ry(p) S = Ry(p), S Rz(y) S = Rz(−y).
                Rotation::Rpy([r, p, y]) => Rotation::Rpy([neg(r), num(p), neg(y)]),
            };
            let actuator = l.actuator.clone().map(|mut a| {
                a.rotor_axis = a.rotor_axis.map(reflect_axis);
                a
            });
            Link {
                rotation,
                axis: reflect_axis(l.axis),
                tip: point(&l.tip),
                com: point(&l.com),
                mass: num(&l.mass),
                inertia,
                actuator,
                ..l.clone()
            }
        })
        .collect();
    let mut body = spec.body.clone();
    body.shoulder = point(&spec.body.shoulder);
    let spec = Spec { links, body, ..spec.clone() };
    Mount { name, spec, xyz: reflect(leg.xyz), rotation: conjugate(leg.rotation), mirror_of: Some(index) }
}
