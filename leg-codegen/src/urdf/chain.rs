//! The chain from a base link to a foot link: its moving joints, each with the rigid body it
//! moves (every link reached from the joint's child through fixed or locked joints, merged),
//! placed in the previous body's frame. Linear in the URDF: the path is followed up from the
//! foot through the index of joints by child, each rigid set down through the index by parent.

use super::geometry::{self, Pose, V3};
use super::model::{Inertial, Joint, JointKind, Robot};
use crate::error::{Ctxt, nearest};
use crate::problem::Urdf;
use std::collections::{HashMap, HashSet};

/// Which joints are locked (taken as fixed at a value), as Pinocchio's `buildReducedModel`
/// locks them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Locks {
    /// Joints by name, at a value (rad for a revolute joint, m for a prismatic one), 0 when
    /// none is given.
    pub joints: Vec<(String, f64)>,
    /// Every joint that branches off the chain's moving bodies, at 0 (`--lock` alone).
    pub branches: bool,
}

/// A fixed or locked joint between two moving ones: its placement, and which it is.
#[derive(Debug, Clone)]
pub struct Rigid<'r> {
    /// The URDF joint.
    pub joint: &'r Joint,
    /// Its child's frame in its parent's: the origin, turned or moved by the locked value.
    pub pose: Pose,
    /// The value it is locked at, if it moves in the URDF.
    pub locked: Option<f64>,
}

/// One part of a moving body: a URDF link with mass, in the body's frame.
#[derive(Debug, Clone)]
pub struct Part<'r> {
    /// The link's name.
    pub name: &'r str,
    /// Its `<inertial>`.
    pub inertial: &'r Inertial,
    /// The inertial frame in the body's (joint's) frame.
    pub frame: Pose,
}

/// One moving joint of the chain and the body it moves.
#[derive(Debug, Clone)]
pub struct Moving<'r> {
    /// The URDF joint.
    pub joint: &'r Joint,
    /// The joint's frame (its child link's) in the previous body's frame (the base link's for
    /// the first), through the rigid joints between them.
    pub placement: Pose,
    /// The rigid joints composed into the placement, in order.
    pub rigid_before: Vec<Rigid<'r>>,
    /// The links the body is made of, with each one's mass, the child link first.
    pub links: Vec<(&'r str, f64)>,
    /// The links with mass, with their frames in the body's.
    pub parts: Vec<Part<'r>>,
    /// The joints locked inside the body (branches), by name and value.
    pub locked_inside: Vec<(&'r str, f64)>,
}

/// The chain.
#[derive(Debug, Clone)]
pub struct Serial<'r> {
    /// The moving joints from the base out.
    pub joints: Vec<Moving<'r>>,
    /// The foot point in the last body's frame.
    pub foot: V3,
    /// The rigid joints between the last moving joint and the foot link.
    pub rigid_after: Vec<Rigid<'r>>,
    /// Mimic joints in the chain (imported as independent joints).
    pub mimics: Vec<&'r Joint>,
}

/// A joint's pose at `value`: its origin, then turned about (revolute) or moved along
/// (prismatic) its axis.
pub(super) fn locked_pose(j: &Joint, value: f64) -> Pose {
    let norm = j.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    let axis = if norm > 0.0 { j.axis.map(|v| v / norm) } else { [1.0, 0.0, 0.0] };
    let motion = match j.kind {
        JointKind::Revolute | JointKind::Continuous if value != 0.0 => {
            Pose { rotation: geometry::axis_angle(axis, value), position: [0.0; 3] }
        }
        JointKind::Prismatic if value != 0.0 => {
            Pose { rotation: geometry::IDENTITY, position: axis.map(|a| a * value) }
        }
        _ => return j.origin.pose,
    };
    j.origin.pose.then(&motion)
}

/// The chain from `base` to `foot`, the foot point `offset` from the foot link's origin in its
/// frame, with `locks`. Every problem is recorded in `cx`.
pub fn chain<'r>(
    cx: &mut Ctxt,
    robot: &'r Robot,
    base: &str,
    foot: &str,
    offset: V3,
    locks: &Locks,
) -> Option<Serial<'r>> {
    let names = || robot.links.iter().map(|l| l.name.as_str());
    let mut known = true;
    for (what, name) in [("base", base), ("foot", foot)] {
        if robot.link(name).is_none() {
            let suggestion = nearest(name, names()).map(str::to_string);
            cx.error(robot.loc, Urdf::UnknownLink { role: what, name: name.to_string(), suggestion });
            known = false;
        }
    }
    let joint_names: HashSet<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    for (name, _) in &locks.joints {
        if !joint_names.contains(name.as_str()) {
            // The URDF's order, so that the suggestion does not depend on a hash.
            let suggestion = nearest(name, robot.joints.iter().map(|j| j.name.as_str())).map(str::to_string);
            cx.error(robot.loc, Urdf::UnknownLock { name: name.clone(), suggestion });
            known = false;
        }
    }
    if !known {
        return None;
    }
    let locked: HashMap<&str, f64> = locks.joints.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    // Up from the foot to the base: the path's joints, then reversed. A URDF whose joints make
    // a loop (not a tree) would go round for ever: the path is at most every joint once.
    let mut path = Vec::new();
    let mut at = foot;
    while at != base {
        match robot.parent_joint(at) {
            Some(j) if path.len() < robot.joints.len() => {
                path.push(j);
                at = &j.parent;
            }
            _ => {
                cx.error(
                    robot.loc,
                    Urdf::NoPath { base: base.to_string(), foot: foot.to_string(), root: at.to_string() },
                );
                return None;
            }
        }
    }
    path.reverse();
    let on_path: HashSet<&str> = path.iter().map(|j| j.name.as_str()).collect();
    // A joint of the path is rigid when fixed or locked; the others must turn.
    let rigid_value = |j: &Joint| -> Option<Option<f64>> {
        match (j.kind, locked.get(j.name.as_str())) {
            (_, Some(&v)) => Some(Some(v)),
            (JointKind::Fixed, None) => Some(None),
            _ => None,
        }
    };
    for j in &path {
        if rigid_value(j).is_none() && !j.kind.turns() {
            cx.error(
                j.loc,
                Urdf::JointKind {
                    joint: j.name.clone(),
                    kind: j.kind.name(),
                    base: base.to_string(),
                    foot: foot.to_string(),
                },
            );
        }
    }
    for j in path.iter().copied().chain(robot.joints.iter().filter(|j| locked.contains_key(j.name.as_str())))
    {
        let value = locked.get(j.name.as_str()).copied().unwrap_or(0.0);
        if value != 0.0
            && !matches!(j.kind, JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic)
        {
            cx.error(j.loc, Urdf::LockValue { joint: j.name.clone(), kind: j.kind.name() });
        }
    }
    let moving_indices: Vec<usize> = path
        .iter()
        .enumerate()
        .filter(|(_, j)| rigid_value(j).is_none() && j.kind.turns())
        .map(|(i, _)| i)
        .collect();
    if moving_indices.is_empty() {
        cx.error(robot.loc, Urdf::NoJoint { base: base.to_string(), foot: foot.to_string() });
        return None;
    }
    let rigid = |j: &'r Joint| -> Rigid<'r> {
        let value = locked.get(j.name.as_str()).copied();
        let locked = value.or(if j.kind == JointKind::Fixed { None } else { Some(0.0) });
        Rigid { joint: j, pose: locked_pose(j, locked.unwrap_or(0.0)), locked }
    };
    let mut joints: Vec<Moving> = Vec::new();
    let mut mimics = Vec::new();
    let mut start = 0;
    for (k, &i) in moving_indices.iter().enumerate() {
        let j = path[i];
        let rigid_before: Vec<Rigid> = path[start..i].iter().map(|f| rigid(f)).collect();
        let placement = rigid_before.iter().fold(Pose::IDENTITY, |p, f| p.then(&f.pose)).then(&j.origin.pose);
        if j.mimic.is_some() {
            mimics.push(j);
        }
        // The body: the child's rigid set (through fixed joints, locked ones, and the path's
        // rigid joints up to the next moving one). A joint leaving it that is not the chain's
        // next moving joint is a branch a serial chain cannot hold, unless it is locked.
        let next = moving_indices.get(k + 1).map(|&n| path[n].name.as_str());
        let mut set: Vec<(&'r str, Pose)> = vec![(j.child.as_str(), Pose::IDENTITY)];
        let mut locked_inside = Vec::new();
        let mut s = 0;
        while s < set.len() {
            let (name, pose) = set[s];
            s += 1;
            for b in robot.child_joints(name) {
                let value = locked.get(b.name.as_str()).copied();
                let branch = !on_path.contains(b.name.as_str());
                let take = match (b.kind, value) {
                    (_, Some(v)) => Some(v),
                    (JointKind::Fixed, None) => Some(0.0),
                    (_, None) if branch && locks.branches => Some(0.0),
                    _ => None,
                };
                match take {
                    Some(v) => {
                        if b.kind != JointKind::Fixed {
                            locked_inside.push((b.name.as_str(), v));
                        }
                        set.push((b.child.as_str(), pose.then(&locked_pose(b, v))));
                    }
                    None if Some(b.name.as_str()) == next => {}
                    None => cx.error(
                        b.loc,
                        Urdf::Branch {
                            joint: b.name.clone(),
                            kind: b.kind.name(),
                            parent: b.parent.clone(),
                            body_of: j.name.clone(),
                        },
                    ),
                }
            }
        }
        // Links of the path's rigid joints after this body's joint belong to this body and
        // are already in the set (they hang from it through joints taken as rigid); the next
        // moving joint's child starts the next body.
        let mut links = Vec::new();
        let mut parts = Vec::new();
        for (name, pose) in &set {
            let Some(link) = robot.link(name) else { continue };
            let mass = link.inertial.map_or(0.0, |i| i.mass);
            links.push((link.name.as_str(), mass));
            if let Some(inertial) = &link.inertial {
                parts.push(Part { name: &link.name, inertial, frame: pose.then(&inertial.origin.pose) });
            }
        }
        joints.push(Moving { joint: j, placement, rigid_before, links, parts, locked_inside });
        start = i + 1;
    }
    let rigid_after: Vec<Rigid> = path[start..].iter().map(|f| rigid(f)).collect();
    let foot_pose = rigid_after.iter().fold(Pose::IDENTITY, |p, f| p.then(&f.pose));
    if joints.iter().all(|m| m.parts.iter().all(|p| p.inertial.mass <= 0.0)) {
        cx.error(
            robot.loc,
            Urdf::NoMass {
                base: base.to_string(),
                foot: foot.to_string(),
                links: joints.iter().flat_map(|m| m.links.iter().map(|(n, _)| n.to_string())).collect(),
            },
        );
    }
    let foot = if rigid_after.is_empty() { offset } else { foot_pose.point(offset) };
    Some(Serial { joints, foot, rigid_after, mimics })
}
