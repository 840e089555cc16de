//! The spec of an imported chain, built as a [`Spec`] (the one writer turns it into text), with
//! the URDF's numbers kept exactly where a value is the URDF's own: a joint's `xyz` and `rpy`,
//! its axis, a link's mass, centre of mass and inertia. Where the spec needs a value the URDF
//! does not write as one (joints placed through fixed ones, bodies merged, inertias turned
//! into the link frame, an axis made unit), it is computed in f64 as any URDF reader computes
//! it, said so in a comment, and, where it changes a written value, reported with its size.

use super::ImportOptions;
use super::chain::{Moving, Serial};
use super::geometry::{self, M3, V3};
use super::model::{Joint, JointKind, Robot, RotorParams};
use crate::error::Ctxt;
use crate::spec::read::OverlayDrive;
use crate::spec::validate;
use crate::spec::write::{Notes, number};
use crate::spec::{
    Actuator, Attitude, Base, Body, CoulombLaw, Gravity, Link, Quantity, Rotation, RotorInertia, RotorModel,
    Spec,
};
use std::path::Path;

/// The spec of a chain, its comments, and what the import tells its user.
pub struct Built {
    /// The spec; its links are placed at their joints' lines of the URDF.
    pub spec: Spec,
    /// The comments the written spec carries.
    pub notes: Notes,
    /// Values the import changed or could not take as they are (an axis made unit, an
    /// inertia no rigid body has), each with its size.
    pub warnings: Vec<String>,
    /// What the import left out or only recorded.
    pub info: Vec<String>,
    /// The mass of the chain's moving bodies, kg.
    pub moving_mass: f64,
}

fn numbers(v: V3) -> [Quantity; 3] {
    v.map(Quantity::Number)
}

fn vec3(v: V3) -> String {
    format!("[{}, {}, {}]", number(v[0]), number(v[1]), number(v[2]))
}

/// A Rust identifier from `s`: letters, digits and `_`, lower case, not starting with a digit.
pub fn identifier(s: &str) -> String {
    let mut id: String =
        s.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert(0, '_');
    }
    id
}

/// A body's mass, centre of mass and inertia in its joint's frame, with how they were had.
struct Inertials {
    mass: f64,
    com: V3,
    inertia: M3,
    /// The URDF's own numbers (one link, its inertial frame not turned).
    verbatim: bool,
}

fn inertials(m: &Moving) -> Inertials {
    let turned: Vec<(f64, V3, M3)> = m
        .parts
        .iter()
        .map(|p| {
            let r = p.frame.rotation;
            let i = if r == geometry::IDENTITY {
                p.inertial.inertia
            } else {
                geometry::mul(&geometry::mul(&r, &p.inertial.inertia), &geometry::transpose(&r))
            };
            (p.inertial.mass, p.frame.position, i)
        })
        .collect();
    let (mass, com, inertia) = geometry::merge(&turned);
    let nonzero = m.parts.iter().filter(|p| p.inertial.mass != 0.0 || p.inertial.inertia != [[0.0; 3]; 3]);
    let verbatim =
        nonzero.clone().count() <= 1 && nonzero.into_iter().all(|p| p.frame.rotation == geometry::IDENTITY);
    Inertials { mass, com, inertia, verbatim }
}

/// What the import tells its user, gathered as it goes.
#[derive(Default)]
struct Told {
    warnings: Vec<String>,
    info: Vec<String>,
}

/// The spec of `chain`, from the URDF at `path` (file name `file`), imported with `opts`.
pub fn spec(
    cx: &mut Ctxt,
    robot: &Robot,
    chain: &Serial,
    opts: &ImportOptions,
    (path, file): (&Path, &str),
    (rotors, overlay): (&[RotorParams], &[OverlayDrive]),
) -> Built {
    let mut told = Told::default();
    for r in rotors.iter().filter(|r| !robot.joints.iter().any(|j| j.name == r.joint)) {
        told.warnings.push(format!(
            "the SRDF's <rotor_params> (line {}) names joint `{}`, which the URDF does not have: left out",
            r.loc.line, r.joint
        ));
    }
    let mut notes = Notes::default();
    let n = chain.joints.len();
    let names: Vec<&str> = chain.joints.iter().map(|m| m.joint.name.as_str()).collect();
    let bodies: Vec<Inertials> = chain.joints.iter().map(inertials).collect();
    let moving_mass: f64 = bodies.iter().map(|b| b.mass).sum();
    notes.header = header(robot, opts, file, &names, moving_mass);
    let mut links = Vec::new();
    let mut placements: Vec<V3> = Vec::new();
    for (i, (m, body)) in chain.joints.iter().zip(&bodies).enumerate() {
        let j = m.joint;
        let parent = if i == 0 { opts.base.as_str() } else { chain.joints[i - 1].joint.child.as_str() };
        let mut keys: Vec<(&'static str, Vec<String>)> = Vec::new();
        let (xyz, rotation) = placement(m, parent, &mut keys);
        placements.push(xyz);
        let axis = axis(cx, j, &mut told, &mut keys);
        let (inertia, inertia_accepted) = body_inertia(m, body, opts, file, &mut told, &mut keys);
        let limits = limits(j, &mut told, &mut keys);
        if i + 1 == n {
            keys.push(("tip", vec![foot_note(chain, opts)]));
        }
        keys.push(("end", recorded(j, opts.no_friction, &mut told)));
        notes.links.push(vec![format!(
            "q{}: joint `{}` ({}), from `{}` to `{}`, URDF line {}",
            i + 1,
            j.name,
            j.kind.name(),
            j.parent,
            j.child,
            j.loc.line
        )]);
        notes.keys.push(keys);
        links.push(Link {
            name: j.name.clone(),
            rotation,
            axis,
            tip: [Quantity::Number(0.0); 3],
            com: numbers(body.com),
            mass: Quantity::Number(body.mass),
            inertia: inertia.map(|r| r.map(Quantity::Number)),
            inertia_accepted,
            spring: None,
            actuator: match overlay.iter().find(|d| d.joint == j.name) {
                Some(d) => {
                    told.info.push(format!(
                        "joint `{}`: its drive from the actuator overlay (line {}), in place of the URDF's and the SRDF's",
                        j.name, d.loc.line
                    ));
                    Some(d.actuator.clone())
                }
                None => drive(j, rotors.iter().find(|r| r.joint == j.name), opts.no_friction, &mut told),
            },
            limits,
            loc: j.loc,
        });
    }
    // Each joint's place is the previous link's tip; the last link's tip is the foot.
    for (i, link) in links.iter_mut().enumerate() {
        link.tip = numbers(placements.get(i + 1).copied().unwrap_or(chain.foot));
    }
    for i in 0..n {
        if bodies[i..].iter().all(|b| b.mass == 0.0 && b.inertia == [[0.0; 3]; 3]) {
            told.warnings.push(format!(
                "joint `{}` moves neither mass nor inertia: the mass matrix is singular there, and forward dynamics is not defined",
                names[i]
            ));
        }
    }
    ignored(robot, chain, &mut told);
    let name = opts.name.clone().unwrap_or_else(|| identifier(&format!("{}_{}", robot.name, opts.foot)));
    let base = match (opts.fixed_base, opts.attitude) {
        (true, _) => Base::Fixed,
        (false, a) => Base::Moving(a.unwrap_or(Attitude::default())),
    };
    let spec = Spec {
        path: path.to_path_buf(),
        name,
        description: Some(format!(
            "{}: the chain from `{}` to `{}` ({n} joints), imported from {file}",
            robot.name, opts.base, opts.foot
        )),
        parameters: Vec::new(),
        expressions: Vec::new(),
        body: Body {
            gravity: Gravity::Vector(numbers(opts.gravity)),
            shoulder: numbers(placements.first().copied().unwrap_or([0.0; 3])),
            base,
        },
        links,
        inputs: Vec::new(),
        definitions: Vec::new(),
        outputs: Vec::new(),
    };
    Built { spec, notes, warnings: told.warnings, info: told.info, moving_mass }
}

/// The comment at the top of an imported spec.
fn header(robot: &Robot, opts: &ImportOptions, file: &str, names: &[&str], moving_mass: f64) -> Vec<String> {
    let n = names.len();
    vec![
        format!(
            "Imported by leg-codegen from {file} (robot `{}`): the chain from link `{}` to link `{}`.",
            robot.name, opts.base, opts.foot
        ),
        "The URDF stays the source: regenerate rather than edit, with".into(),
        format!("  {}", opts.command(file)),
        format!(
            "Frames are the URDF's: the body frame is link `{}`'s (R̈0 is the acceleration of its origin),",
            opts.base
        ),
        format!("gravity is {} in it at identity attitude, and q1..q{n} are the joints", vec3(opts.gravity)),
        format!("{} in this order. Moving mass {} kg.", names.join(", "), number(moving_mass)),
        "Numbers are the URDF's own; a value computed from several (a placement through fixed joints,".into(),
        "merged bodies, an inertia turned into the link frame) says so.".into(),
    ]
}

/// A joint's placement in the previous body's frame: its own origin, exactly, unless rigid
/// joints before it move or turn it (then xyz is composed, and a turn is the composed matrix,
/// not an rpy recovered from it).
fn placement(m: &Moving, parent: &str, keys: &mut Vec<(&'static str, Vec<String>)>) -> (V3, Rotation) {
    let j = m.joint;
    let turned = m.rigid_before.iter().any(|r| r.pose.rotation != geometry::IDENTITY);
    let placed = match (m.rigid_before.is_empty(), turned) {
        (true, _) => (j.origin.xyz, Rotation::Rpy(numbers(j.origin.rpy))),
        (false, false) => (m.placement.position, Rotation::Rpy(numbers(j.origin.rpy))),
        (false, true) => (m.placement.position, Rotation::Matrix(geometry::transpose(&m.placement.rotation))),
    };
    if !m.rigid_before.is_empty() {
        let through: Vec<String> = m
            .rigid_before
            .iter()
            .map(|r| match r.locked {
                Some(v) => format!("`{}` (locked at {})", r.joint.name, number(v)),
                None => format!("`{}`", r.joint.name),
            })
            .collect();
        let how = if turned {
            "xyz and the rotation composed"
        } else {
            "xyz composed (they do not turn), rpy the joint's own"
        };
        keys.push((
            "origin",
            vec![format!("placed in `{parent}`'s frame through joint(s) {}: {how}", through.join(", "))],
        ));
    }
    placed
}

/// The joint's axis: unit as written, or made unit and said so with the change.
fn axis(cx: &mut Ctxt, j: &Joint, told: &mut Told, keys: &mut Vec<(&'static str, Vec<String>)>) -> V3 {
    let norm = j.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        cx.error(j.axis_loc, crate::problem::Urdf::ZeroAxis { joint: j.name.clone() });
        return [1.0, 0.0, 0.0];
    }
    let a = j.axis.map(|v| v / norm);
    let change = a.iter().zip(&j.axis).fold(0.0f64, |d, (x, y)| d.max((x - y).abs()));
    if change > 0.0 {
        told.warnings.push(format!(
            "joint `{}` (line {}): its axis {} has length {norm}; made unit, {} (entries change by up to {change:.1e})",
            j.name,
            j.axis_loc.line,
            vec3(j.axis),
            vec3(a)
        ));
        keys.push(("axis", vec![format!("the URDF's axis {} made unit", vec3(j.axis))]));
    }
    a
}

/// The body's inertia as the spec holds it, judged on its own scale: consistent, or imported
/// as it is and marked accepted, or repaired; and the comments on how the body was had.
fn body_inertia(
    m: &Moving,
    body: &Inertials,
    opts: &ImportOptions,
    file: &str,
    told: &mut Told,
    keys: &mut Vec<(&'static str, Vec<String>)>,
) -> (M3, Option<String>) {
    let j = m.joint;
    let parts: Vec<String> = m.links.iter().map(|(l, mass)| format!("`{l}` {} kg", number(*mass))).collect();
    let mut body_notes = vec![format!("the body it moves: {}", parts.join(", "))];
    if !m.locked_inside.is_empty() {
        let locked: Vec<String> =
            m.locked_inside.iter().map(|(name, v)| format!("`{name}` at {}", number(*v))).collect();
        body_notes.push(format!("with joint(s) {} locked", locked.join(", ")));
    }
    if !body.verbatim {
        body_notes.push(
            "mass, centre of mass and inertia computed: the parts merged (parallel axes), inertias turned into this frame".into(),
        );
    }
    keys.push(("mass", body_notes));
    let whose = match m.parts.as_slice() {
        [one] => format!("link `{}`", one.name),
        _ => format!("the body of joint `{}`", j.name),
    };
    let at = m.parts.first().map_or(j.loc, |p| p.inertial.loc);
    match validate::inertia(body.inertia, body.mass, body.com) {
        Err(v) if opts.repair_inertia => {
            let fixed = validate::nearest_consistent(body.inertia);
            let change = fixed
                .iter()
                .flatten()
                .zip(body.inertia.iter().flatten())
                .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
            told.warnings.push(format!(
                "{whose} (line {}): its inertia {v}; repaired (--repair-inertia) to the nearest consistent one, entries changed by up to {change:.3e} kg·m²",
                at.line
            ));
            keys.push((
                "inertia",
                vec![format!("repaired: the URDF's inertia broke {} by {:.3e} kg·m²", v.rule(), v.size())],
            ));
            (fixed, None)
        }
        Err(v) => {
            told.warnings.push(format!(
                "{whose} (line {}): its inertia {v}; imported as it is (Pinocchio and MuJoCo take it too), marked `inertia_accepted` in the spec; --repair-inertia writes the nearest consistent one instead",
                at.line
            ));
            let why =
                format!("imported as it is from {file}: it breaks {} by {:.3e} kg·m²", v.rule(), v.size());
            (body.inertia, Some(why))
        }
        Ok(()) => {
            for p in &m.parts {
                if let Err(v) = validate::inertia(p.inertial.inertia, p.inertial.mass, [0.0; 3]) {
                    told.info.push(format!(
                        "link `{}` (line {}): its own inertia {v}; merged into the body of joint `{}`, which is consistent",
                        p.name, p.inertial.loc.line, j.name
                    ));
                }
            }
            (body.inertia, None)
        }
    }
}

/// A revolute joint's `<limit>` as a range, if it is one.
fn limits(j: &Joint, told: &mut Told, keys: &mut Vec<(&'static str, Vec<String>)>) -> Option<[Quantity; 2]> {
    match (j.kind, j.limits) {
        (JointKind::Revolute, Some([lo, hi])) if lo < hi => {
            Some([Quantity::Number(lo), Quantity::Number(hi)])
        }
        (JointKind::Revolute, Some([lo, hi])) => {
            let text =
                format!("<limit lower=\"{}\" upper=\"{}\">: not a range, left out", number(lo), number(hi));
            keys.push(("limits", vec![text]));
            told.info.push(format!(
                "joint `{}`: its <limit> lower {lo} and upper {hi} are not a range; left out",
                j.name
            ));
            None
        }
        _ => None,
    }
}

/// Where the foot point comes from.
fn foot_note(chain: &Serial, opts: &ImportOptions) -> String {
    let through: Vec<String> = chain.rigid_after.iter().map(|f| format!("`{}`", f.joint.name)).collect();
    let how =
        if through.is_empty() { String::new() } else { format!(", through joint(s) {}", through.join(", ")) };
    let offset = if opts.foot_offset == [0.0; 3] {
        String::new()
    } else {
        format!(" plus {} in its frame", vec3(opts.foot_offset))
    };
    format!("the foot: link `{}`'s origin{offset}{how}", opts.foot)
}

/// A joint's drive: its SRDF rotor (gear ratio and rotor inertia, the reflected model) and its
/// URDF friction (unless `no_friction`); `None` when it has neither.
fn drive(j: &Joint, rotor: Option<&RotorParams>, no_friction: bool, told: &mut Told) -> Option<Actuator> {
    let friction = if no_friction { None } else { friction(j, told) };
    let Some(r) = rotor else { return friction };
    told.info.push(format!(
        "joint `{}`: rotor inertia {} kg·m² and gear ratio {} from the SRDF (line {}), the reflected armature N² I = {:e} kg·m²",
        j.name,
        number(r.rotor_inertia),
        number(r.gear_ratio),
        r.loc.line,
        r.gear_ratio * r.gear_ratio * r.rotor_inertia
    ));
    let zero = Quantity::Number(0.0);
    let base = friction.unwrap_or(Actuator {
        gear_ratio: Quantity::Number(1.0),
        inertia: RotorInertia::None,
        rotor_axis: None,
        rotor_model: RotorModel::Reflected,
        viscous: zero,
        coulomb: zero,
        coulomb_law: CoulombLaw::Sign,
        torque_constant: None,
    });
    Some(Actuator {
        gear_ratio: Quantity::Number(r.gear_ratio),
        inertia: RotorInertia::Rotor(Quantity::Number(r.rotor_inertia)),
        ..base
    })
}

/// A joint's `<dynamics damping friction>` as its drive: viscous friction `damping` and
/// Coulomb friction `friction` with the sign law (as Gazebo and Pinocchio read them; a URDF has
/// no gear or rotor). `None` when both are 0; a negative value is left out, with a warning.
fn friction(j: &Joint, told: &mut Told) -> Option<Actuator> {
    let [damping, friction] = j.dynamics?;
    let mut take = |what: &str, v: f64| {
        if v < 0.0 {
            told.warnings.push(format!(
                "joint `{}`: <dynamics {what}=\"{v}\"> is negative, which no friction is: left out",
                j.name
            ));
            return 0.0;
        }
        v
    };
    let (viscous, coulomb) = (take("damping", damping), take("friction", friction));
    (viscous != 0.0 || coulomb != 0.0).then_some(Actuator {
        gear_ratio: Quantity::Number(1.0),
        inertia: RotorInertia::None,
        rotor_axis: None,
        rotor_model: RotorModel::Reflected,
        viscous: Quantity::Number(viscous),
        coulomb: Quantity::Number(coulomb),
        coulomb_law: CoulombLaw::Sign,
        torque_constant: None,
    })
}

/// What a joint's URDF holds that no rigid-body output uses, as comments.
fn recorded(j: &Joint, no_friction: bool, told: &mut Told) -> Vec<String> {
    let mut end = Vec::new();
    if let Some([effort, velocity]) = j.effort_velocity {
        end.push(format!("<limit effort=\"{}\" velocity=\"{}\">", number(effort), number(velocity)));
    }
    if let Some([damping, friction]) = j.dynamics {
        let (d, f) = (number(damping), number(friction));
        if !no_friction {
            end.push(format!(
                "<dynamics damping=\"{d}\" friction=\"{f}\">: the joint's viscous and Coulomb friction (`actuator`)"
            ));
        } else {
            end.push(format!(
                "<dynamics damping=\"{d}\" friction=\"{f}\">: recorded, left out (--no-friction)"
            ));
        }
        if damping != 0.0 || friction != 0.0 {
            let how = if no_friction {
                "recorded as a comment (--no-friction)"
            } else {
                "imported as the joint's viscous and Coulomb friction (sign law)"
            };
            told.info
                .push(format!("joint `{}`: <dynamics damping {damping} friction {friction}> {how}", j.name));
        }
    }
    if let Some(leader) = &j.mimic {
        end.push(format!("<mimic joint=\"{leader}\">: imported as an independent joint"));
    }
    end
}

/// The notes on what the import ignored: mimic constraints, elements and attributes that
/// describe no rigid-body property; and the values the reader changed.
fn ignored(robot: &Robot, chain: &Serial, told: &mut Told) {
    for j in &chain.mimics {
        told.info.push(format!(
            "joint `{}` mimics `{}`: <mimic> is ignored, the kernels take it as an independent joint",
            j.name,
            j.mimic.clone().unwrap_or_default()
        ));
    }
    for tag in ["transmission", "gazebo"] {
        let lines: Vec<String> =
            robot.ignored.iter().filter(|(t, _)| t == tag).map(|(_, at)| at.line.to_string()).collect();
        if !lines.is_empty() {
            told.info.push(format!(
                "{} <{tag}> element(s) ignored (they describe no rigid-body property), at line(s) {}",
                lines.len(),
                lines.join(", ")
            ));
        }
    }
    told.info.extend(robot.notes.iter().cloned());
    told.warnings.extend(robot.changed.iter().cloned());
}
