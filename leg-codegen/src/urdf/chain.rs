//! The chain from a base link to a foot link: its moving joints, each with the rigid body it
//! moves (every link reached from the joint's child through fixed joints, merged), placed in the
//! previous body's frame.

use super::geometry::{self, M3, Pose, V3};
use super::model::{Joint, JointKind, Robot};
use crate::error::{Ctxt, nearest};

/// One moving joint of the chain and the body it moves.
#[derive(Debug, Clone)]
pub struct Moving<'r> {
    /// The URDF joint.
    pub joint: &'r Joint,
    /// The joint's frame (its child link's) in the previous body's frame (the base link's for
    /// the first), through the fixed joints between them.
    pub placement: Pose,
    /// The fixed joints composed into the placement, in order.
    pub fixed_before: Vec<&'r Joint>,
    /// The axis in the joint's frame, unit length.
    pub axis: V3,
    /// The links the body is made of, with each one's mass.
    pub links: Vec<(String, f64)>,
    /// The merged mass, kg.
    pub mass: f64,
    /// The merged centre of mass, in the joint's frame.
    pub com: V3,
    /// The merged inertia about the centre of mass, in the joint's frame.
    pub inertia: M3,
}

/// The chain.
#[derive(Debug, Clone)]
pub struct Chain<'r> {
    /// The moving joints from the base out.
    pub joints: Vec<Moving<'r>>,
    /// The foot point in the last body's frame.
    pub foot: V3,
    /// The fixed joints between the last moving joint and the foot link.
    pub fixed_after: Vec<&'r Joint>,
    /// Mimic joints in the chain (imported as independent joints).
    pub mimics: Vec<&'r Joint>,
}

/// The joint whose child is `link`.
fn parent_joint<'r>(robot: &'r Robot, link: &str) -> Option<&'r Joint> {
    robot.joints.iter().find(|j| j.child == link)
}

/// `link`'s frame and every link hanging from it through fixed joints only, with each one's
/// pose in `link`'s frame; and the non-fixed joints that leave that rigid set.
fn rigid_set<'r>(robot: &'r Robot, link: &str) -> (Vec<(&'r str, Pose)>, Vec<&'r Joint>) {
    let mut set: Vec<(&str, Pose)> =
        vec![(robot.links.iter().find(|l| l.name == link).map_or("", |l| &l.name), Pose::IDENTITY)];
    let mut moving = Vec::new();
    let mut k = 0;
    while k < set.len() {
        let (name, pose) = set[k];
        for j in robot.joints.iter().filter(|j| j.parent == name) {
            match j.kind {
                JointKind::Fixed => set.push((j.child.as_str(), pose.then(&j.origin))),
                _ => moving.push(j),
            }
        }
        k += 1;
    }
    (set, moving)
}

/// The chain from `base` to `foot`, the foot point `offset` from the foot link's origin in its
/// frame. Every problem is recorded in `cx`.
pub fn chain<'r>(cx: &mut Ctxt, robot: &'r Robot, base: &str, foot: &str, offset: V3) -> Option<Chain<'r>> {
    let names = || robot.links.iter().map(|l| l.name.as_str());
    let mut known = true;
    for (what, name) in [("base", base), ("foot", foot)] {
        if !robot.links.iter().any(|l| l.name == name) {
            let hint = nearest(name, names()).map(|n| format!(" (did you mean `{n}`?)")).unwrap_or_default();
            cx.error(robot.loc, format!("the {what} link `{name}` is not a link of the URDF{hint}"));
            known = false;
        }
    }
    if !known {
        return None;
    }
    // Up from the foot to the base: the path's joints, then reversed.
    let mut path = Vec::new();
    let mut at = foot;
    while at != base {
        match parent_joint(robot, at) {
            Some(j) if path.len() <= robot.joints.len() => {
                path.push(j);
                at = &j.parent;
            }
            _ => {
                let root = at;
                cx.error(
                    robot.loc,
                    format!(
                        "no path from the base link `{base}` down to the foot link `{foot}`: going up from the foot ends at `{root}`, the URDF's root, without passing `{base}` (the base must be an ancestor of the foot)"
                    ),
                );
                return None;
            }
        }
    }
    path.reverse();
    for j in &path {
        if matches!(j.kind, JointKind::Prismatic | JointKind::Planar | JointKind::Floating) {
            cx.error(
                j.loc,
                format!(
                    "joint `{}` between `{base}` and `{foot}` is {}: a leg's kernels take revolute and continuous joints (fixed ones are merged)",
                    j.name,
                    match j.kind {
                        JointKind::Prismatic => "prismatic",
                        JointKind::Planar => "planar",
                        _ => "floating",
                    }
                ),
            );
        }
    }
    let moving_indices: Vec<usize> = path
        .iter()
        .enumerate()
        .filter(|(_, j)| matches!(j.kind, JointKind::Revolute | JointKind::Continuous))
        .map(|(i, _)| i)
        .collect();
    if moving_indices.is_empty() {
        cx.error(
            robot.loc,
            format!("the path from `{base}` to `{foot}` has no revolute or continuous joint"),
        );
        return None;
    }
    let mut joints: Vec<Moving> = Vec::new();
    let mut mimics = Vec::new();
    let mut start = 0;
    for (k, &i) in moving_indices.iter().enumerate() {
        let j = path[i];
        let fixed_before: Vec<&Joint> = path[start..i].to_vec();
        let placement = fixed_before.iter().fold(Pose::IDENTITY, |p, f| p.then(&f.origin)).then(&j.origin);
        let norm = j.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        // A NaN norm fails `> 0.0` too, so it takes the error branch.
        let axis = if norm > 0.0 {
            j.axis.map(|v| v / norm)
        } else {
            cx.error(j.loc, format!("joint `{}` has a zero axis", j.name));
            [1.0, 0.0, 0.0]
        };
        if j.mimic.is_some() {
            mimics.push(j);
        }
        // The body: the child's rigid set. A moving joint leaving it is the chain's next joint,
        // or a branch a serial chain cannot hold.
        let (set, leaving) = rigid_set(robot, &j.child);
        let next = moving_indices.get(k + 1).map(|&n| path[n].name.as_str());
        for b in leaving.iter().filter(|b| Some(b.name.as_str()) != next) {
            cx.error(
                b.loc,
                format!(
                    "joint `{}` ({}) branches off the chain at link `{}`, on the body that joint `{}` moves: a leg's kernels model one serial chain (make it fixed in the URDF if it is locked, or choose a foot beyond it)",
                    b.name,
                    b.kind.name(),
                    b.parent,
                    j.name
                ),
            );
        }
        let mut parts = Vec::new();
        let mut links = Vec::new();
        for (name, pose) in &set {
            let Some(link) = robot.links.iter().find(|l| l.name == *name) else { continue };
            let mass = link.inertial.map_or(0.0, |i| i.mass);
            links.push((link.name.clone(), mass));
            if let Some(inertial) = link.inertial {
                if inertial.mass < 0.0 {
                    cx.error(inertial.loc, format!("link `{name}` has a negative mass {}", inertial.mass));
                }
                let frame = pose.then(&inertial.origin);
                let r = frame.rotation;
                let turned = geometry::mul(&geometry::mul(&r, &inertial.inertia), &geometry::transpose(&r));
                if let Err(msg) = crate::spec::validate::inertia(inertial.inertia) {
                    cx.error(inertial.loc, format!("the inertia of link `{name}` {msg}"));
                }
                parts.push((inertial.mass, frame.position, turned));
            }
        }
        let (mass, com, inertia) = geometry::merge(&parts);
        joints.push(Moving { joint: j, placement, fixed_before, axis, links, mass, com, inertia });
        start = i + 1;
    }
    let fixed_after: Vec<&Joint> = path[start..].to_vec();
    let foot_pose = fixed_after.iter().fold(Pose::IDENTITY, |p, f| p.then(&f.origin));
    if joints.iter().all(|m| m.mass <= 0.0) {
        cx.error(
            robot.loc,
            format!(
                "the chain from `{base}` to `{foot}` has no mass: none of its links ({}) has an <inertial> with a mass",
                joints.iter().flat_map(|m| m.links.iter().map(|(n, _)| format!("`{n}`"))).collect::<Vec<_>>().join(", ")
            ),
        );
    }
    Some(Chain { joints, foot: foot_pose.point(offset), fixed_after, mimics })
}
