//! A URDF read into typed links and joints, each with where it is in the file. roxmltree parses
//! the XML; this module reads URDF's elements from its tree, collecting every problem, in time
//! linear in the file: links and joints are found by name through hash maps.

use super::geometry::{M3, Pose, V3};
use crate::error::{Ctxt, Loc};
use crate::problem::{Physics, Syntax, Urdf};
use crate::spec::validate::{self, limits};
use std::collections::HashMap;

/// A URDF joint's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Turns about its axis within limits.
    Revolute,
    /// Turns about its axis without limits.
    Continuous,
    /// Rigid.
    Fixed,
    /// Slides along its axis.
    Prismatic,
    /// Moves in a plane.
    Planar,
    /// Six degrees of freedom.
    Floating,
}

impl JointKind {
    const NAMES: [&'static str; 6] = ["revolute", "continuous", "fixed", "prismatic", "planar", "floating"];

    fn from_name(s: &str) -> Option<JointKind> {
        Some(match s {
            "revolute" => JointKind::Revolute,
            "continuous" => JointKind::Continuous,
            "fixed" => JointKind::Fixed,
            "prismatic" => JointKind::Prismatic,
            "planar" => JointKind::Planar,
            "floating" => JointKind::Floating,
            _ => return None,
        })
    }

    /// URDF's name of the kind.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Fixed => "fixed",
            JointKind::Prismatic => "prismatic",
            JointKind::Planar => "planar",
            JointKind::Floating => "floating",
        }
    }

    /// Whether a leg's kernels take it as a joint.
    pub fn turns(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }
}

/// An `<origin xyz rpy>` as written, and the pose it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origin {
    /// `xyz`, m.
    pub xyz: V3,
    /// `rpy`, rad.
    pub rpy: V3,
    /// The pose.
    pub pose: Pose,
}

impl Origin {
    /// No `<origin>`: the identity.
    pub const NONE: Origin = Origin { xyz: [0.0; 3], rpy: [0.0; 3], pose: Pose::IDENTITY };

    fn new(xyz: V3, rpy: V3) -> Origin {
        Origin { xyz, rpy, pose: Pose::from_xyz_rpy(xyz, rpy) }
    }
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// The inertial frame in the link's frame (its origin is the centre of mass).
    pub origin: Origin,
    /// kg
    pub mass: f64,
    /// About the centre of mass, in the inertial frame, kg·m².
    pub inertia: M3,
    /// Where `<inertial>` is.
    pub loc: Loc,
}

/// A `<link>`.
#[derive(Debug, Clone)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Its mass properties (a link without `<inertial>` has none).
    pub inertial: Option<Inertial>,
    /// Where it is.
    pub loc: Loc,
}

/// A `<joint>`.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Its name.
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The child link's frame in the parent's at q = 0 (`<origin>`).
    pub origin: Origin,
    /// The axis in the child's frame (`<axis>`, default x), as written.
    pub axis: V3,
    /// Where `<axis>` is (the joint's place if it has none).
    pub axis_loc: Loc,
    /// `<limit lower upper>`, rad.
    pub limits: Option<[f64; 2]>,
    /// `<limit effort velocity>`.
    pub effort_velocity: Option<[f64; 2]>,
    /// `<dynamics damping friction>`.
    pub dynamics: Option<[f64; 2]>,
    /// `<mimic joint>`: the joint this one follows.
    pub mimic: Option<String>,
    /// Where it is.
    pub loc: Loc,
}

/// A whole URDF, with its links and joints indexed by name.
#[derive(Debug, Clone)]
pub struct Robot {
    /// `<robot name>`.
    pub name: String,
    /// The links, in file order.
    pub links: Vec<Link>,
    /// The joints, in file order.
    pub joints: Vec<Joint>,
    /// Elements that describe no rigid-body property (`<transmission>`, `<gazebo>`), by tag,
    /// with where they are.
    pub ignored: Vec<(String, Loc)>,
    /// Values the reader changed (flushed to 0), with their places and sizes.
    pub changed: Vec<String>,
    /// What the reader noticed but accepted (attributes URDF does not define).
    pub notes: Vec<String>,
    /// Where `<robot>` is.
    pub loc: Loc,
    link_index: HashMap<String, usize>,
    joint_of_child: HashMap<String, usize>,
    joints_of_parent: HashMap<String, Vec<usize>>,
}

impl Robot {
    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.link_index.get(name).map(|&i| &self.links[i])
    }

    /// The joint whose child is `link`.
    pub fn parent_joint(&self, link: &str) -> Option<&Joint> {
        self.joint_of_child.get(link).map(|&i| &self.joints[i])
    }

    /// The joints whose parent is `link`, in file order.
    pub fn child_joints<'r>(&'r self, link: &str) -> impl Iterator<Item = &'r Joint> + 'r {
        self.joints_of_parent.get(link).into_iter().flatten().map(|&i| &self.joints[i])
    }
}

/// Line and column of byte offsets, from the offsets where lines start (roxmltree's own
/// `text_pos_at` counts from the start of the text at every call: quadratic over a file).
struct Lines<'t> {
    text: &'t str,
    starts: Vec<usize>,
}

impl<'t> Lines<'t> {
    fn new(text: &'t str) -> Self {
        let starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
        Lines { text, starts }
    }

    fn loc(&self, pos: usize) -> Loc {
        let line = self.starts.partition_point(|&s| s <= pos).max(1);
        let start = self.starts[line - 1];
        let col = self.text.get(start..pos).map_or(0, |t| t.chars().count());
        Loc { line: line as u32, col: col as u32 + 1 }
    }
}

struct Reader<'a, 'd> {
    lines: &'a Lines<'d>,
    /// Values changed on reading (flushed to 0), each with its place and size.
    changed: Vec<String>,
    /// Attributes URDF does not define, by element and name, with the lines they are on.
    unknown: std::collections::BTreeMap<(String, String), Vec<u32>>,
}

impl<'d> Reader<'_, 'd> {
    fn at(&self, node: roxmltree::Node) -> Loc {
        self.lines.loc(node.range().start)
    }

    fn child<'a>(&self, node: roxmltree::Node<'a, 'd>, tag: &str) -> Option<roxmltree::Node<'a, 'd>> {
        node.children().find(|c| c.has_tag_name(tag))
    }

    /// Notes the attributes of `node` outside `known` (URDF readers ignore them, so a misspelt
    /// one would silently leave its value out).
    fn known_attributes(&mut self, node: roxmltree::Node, known: &[&str]) {
        for a in node.attributes() {
            if !known.contains(&a.name()) {
                let hint = crate::error::nearest(a.name(), known.iter().copied())
                    .map(|n| format!(" (did you mean `{n}`?)"))
                    .unwrap_or_default();
                let key = (node.tag_name().name().to_string(), format!("`{}`{hint}", a.name()));
                let line = self.at(node).line;
                self.unknown.entry(key).or_default().push(line);
            }
        }
    }

    /// An attribute's numbers (`N` of them, separated by blanks), finite; 0 and magnitudes from
    /// f32's smallest normal up are kept exactly, smaller ones (which no kernel can hold in f32)
    /// become 0 with a note.
    fn numbers<const N: usize>(
        &mut self,
        cx: &mut Ctxt,
        node: roxmltree::Node,
        attr: &str,
    ) -> Option<[f64; N]> {
        let text = node.attribute(attr)?;
        let values: Vec<f64> = text.split_whitespace().filter_map(|t| t.parse().ok()).collect();
        let count = text.split_whitespace().count();
        if values.len() != N || count != N || values.iter().any(|v| !v.is_finite()) {
            let what = if N == 1 { "a finite number".to_string() } else { format!("{N} finite numbers") };
            cx.error(
                self.at(node),
                Urdf::Numbers {
                    tag: node.tag_name().name().to_string(),
                    attr: attr.to_string(),
                    expected: what,
                    found: brief(text),
                },
            );
            return None;
        }
        let mut out: [f64; N] = values.try_into().ok()?;
        for v in &mut out {
            if *v != 0.0 && !crate::formula::f32_range(*v) && v.abs() < 1.0 {
                let at = self.at(node);
                self.changed.push(format!(
                    "line {}: <{}> `{attr}`: {v:e} is below f32's smallest normal number (1.2e-38) and is imported as 0 (changed by {:e})",
                    at.line,
                    node.tag_name().name(),
                    v.abs()
                ));
                *v = 0.0;
            }
        }
        Some(out)
    }

    /// A required attribute's numbers.
    fn required<const N: usize>(
        &mut self,
        cx: &mut Ctxt,
        node: roxmltree::Node,
        attr: &'static str,
        known: &[&str],
    ) -> Option<[f64; N]> {
        if node.attribute(attr).is_none() {
            let near = node.attributes().map(|a| a.name()).filter(|a| !known.contains(a));
            let misspelt = crate::error::nearest(attr, near).map(str::to_string);
            cx.error(
                self.at(node),
                Urdf::MissingAttribute { tag: node.tag_name().name().to_string(), attr, misspelt },
            );
            return None;
        }
        self.numbers(cx, node, attr)
    }

    /// A value within a spec's limit, else an error at `node`.
    fn bounded(
        &self,
        cx: &mut Ctxt,
        node: roxmltree::Node,
        what: &str,
        v: &[f64],
        max: f64,
        unit: &'static str,
    ) {
        if let Some(&value) = v.iter().find(|&&x| !validate::within(x, max)) {
            cx.error(self.at(node), Physics::Magnitude { what: what.to_string(), value, max, unit });
        }
    }

    fn origin(&mut self, cx: &mut Ctxt, node: Option<roxmltree::Node>, what: &str) -> Origin {
        let Some(o) = node else { return Origin::NONE };
        self.known_attributes(o, &["xyz", "rpy"]);
        let xyz = self.numbers(cx, o, "xyz").unwrap_or([0.0; 3]);
        let rpy = self.numbers(cx, o, "rpy").unwrap_or([0.0; 3]);
        self.bounded(cx, o, &format!("{what} `xyz`"), &xyz, limits::LENGTH, "m");
        self.bounded(cx, o, &format!("{what} `rpy`"), &rpy, limits::ANGLE, "rad");
        Origin::new(xyz, rpy)
    }

    fn link(&mut self, cx: &mut Ctxt, node: roxmltree::Node, name: &str) -> Link {
        let inertial = self.child(node, "inertial").map(|i| {
            let what = format!("link `{name}`'s <inertial>");
            let origin = self.origin(cx, self.child(i, "origin"), &format!("{what} <origin>"));
            let mass = match self.child(i, "mass") {
                Some(m) => {
                    self.known_attributes(m, &["value"]);
                    let v = self.required::<1>(cx, m, "value", &["value"]).map_or(0.0, |[v]| v);
                    if v < 0.0 {
                        cx.error(self.at(m), Physics::NegativeMass { link: name.to_string(), mass: v });
                    }
                    self.bounded(cx, m, &format!("link `{name}`'s mass"), &[v], limits::MASS, "kg");
                    v
                }
                None => {
                    cx.error(self.at(i), Urdf::MissingElement { what: what.clone(), element: "mass" });
                    0.0
                }
            };
            const KEYS: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
            let inertia = match self.child(i, "inertia") {
                Some(t) => {
                    self.known_attributes(t, &KEYS);
                    let [xx, xy, xz, yy, yz, zz] =
                        KEYS.map(|a| self.required::<1>(cx, t, a, &KEYS).map_or(0.0, |[v]| v));
                    let m = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
                    self.bounded(
                        cx,
                        t,
                        &format!("link `{name}`'s inertia"),
                        &[xx, xy, xz, yy, yz, zz],
                        limits::INERTIA,
                        "kg·m²",
                    );
                    m
                }
                None => {
                    cx.error(self.at(i), Urdf::MissingElement { what: what.clone(), element: "inertia" });
                    [[0.0; 3]; 3]
                }
            };
            Inertial { origin, mass, inertia, loc: self.at(i) }
        });
        Link { name: name.to_string(), inertial, loc: self.at(node) }
    }

    fn joint(&mut self, cx: &mut Ctxt, node: roxmltree::Node, name: &str) -> Option<Joint> {
        let at = self.at(node);
        let kind = match node.attribute("type") {
            Some(t) => match JointKind::from_name(t) {
                Some(k) => k,
                None => {
                    let suggestion = crate::error::nearest(t, JointKind::NAMES).map(str::to_string);
                    cx.error(at, Urdf::UnknownType { joint: name.to_string(), found: brief(t), suggestion });
                    return None;
                }
            },
            None => {
                cx.error(at, Urdf::NoType { joint: name.to_string() });
                return None;
            }
        };
        let mut end = |tag: &'static str| match self.child(node, tag).and_then(|c| c.attribute("link")) {
            Some(l) => Some(l.to_string()),
            None => {
                cx.error(at, Urdf::NoEnd { joint: name.to_string(), end: tag });
                None
            }
        };
        let (parent, child) = (end("parent"), end("child"));
        let origin = self.origin(cx, self.child(node, "origin"), &format!("joint `{name}`'s <origin>"));
        let axis_node = self.child(node, "axis");
        let axis = match axis_node {
            Some(a) => {
                self.known_attributes(a, &["xyz"]);
                self.numbers(cx, a, "xyz").unwrap_or([1.0, 0.0, 0.0])
            }
            None => [1.0, 0.0, 0.0],
        };
        let limit = self.child(node, "limit");
        if let Some(l) = limit {
            self.known_attributes(l, &["lower", "upper", "effort", "velocity"]);
        }
        let mut one = |cx: &mut Ctxt, n: roxmltree::Node, a: &str| self.numbers::<1>(cx, n, a).map(|[v]| v);
        let limits = limit.and_then(|l| Some([one(cx, l, "lower")?, one(cx, l, "upper")?]));
        let effort_velocity = limit.and_then(|l| Some([one(cx, l, "effort")?, one(cx, l, "velocity")?]));
        let dynamics = self.child(node, "dynamics").map(|d| {
            self.known_attributes(d, &["damping", "friction"]);
            let mut v = |a: &str| self.numbers::<1>(cx, d, a).map_or(0.0, |[v]| v);
            [v("damping"), v("friction")]
        });
        if let Some(l) = limits {
            self.bounded(cx, limit?, &format!("joint `{name}`'s <limit>"), &l, limits::ANGLE, "rad");
        }
        let mimic = self.child(node, "mimic").and_then(|m| m.attribute("joint")).map(str::to_string);
        Some(Joint {
            name: name.to_string(),
            kind,
            parent: parent?,
            child: child?,
            origin,
            axis,
            axis_loc: axis_node.map_or(at, |a| self.at(a)),
            limits,
            effort_velocity,
            dynamics,
            mimic,
            loc: at,
        })
    }
}

/// Text in a message, cut short.
fn brief(text: &str) -> String {
    let cut: String = text.chars().take(40).collect();
    if cut.len() < text.len() { format!("{cut}…") } else { cut }
}

/// Reads a URDF; every problem is recorded in `cx`. `None` when the XML itself is malformed.
pub fn read(cx: &mut Ctxt, text: &str) -> Option<Robot> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        Err(e) => {
            let p = e.pos();
            cx.error(Loc { line: p.row, col: p.col }, Syntax::Xml(e.to_string()));
            return None;
        }
    };
    let lines = Lines::new(text);
    let mut r = Reader { lines: &lines, changed: Vec::new(), unknown: Default::default() };
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        cx.error(r.at(root), Urdf::Root { found: root.tag_name().name().to_string() });
        return None;
    }
    let mut robot = Robot {
        name: root.attribute("name").unwrap_or("robot").to_string(),
        links: Vec::new(),
        joints: Vec::new(),
        ignored: Vec::new(),
        changed: Vec::new(),
        notes: Vec::new(),
        loc: r.at(root),
        link_index: HashMap::new(),
        joint_of_child: HashMap::new(),
        joints_of_parent: HashMap::new(),
    };
    let mut joint_names: HashMap<String, Loc> = HashMap::new();
    for node in root.children().filter(|n| n.is_element()) {
        let name = node.attribute("name").unwrap_or_default();
        match node.tag_name().name() {
            "link" | "joint" if name.is_empty() => {
                let tag = if node.has_tag_name("link") { "link" } else { "joint" };
                cx.error(r.at(node), Urdf::Nameless { tag })
            }
            "link" => {
                let link = r.link(cx, node, name);
                if let Some(&first) = robot.link_index.get(name) {
                    let line = robot.links[first].loc.line;
                    cx.error(r.at(node), Urdf::Twice { what: "link", name: name.to_string(), first: line });
                } else {
                    robot.link_index.insert(name.to_string(), robot.links.len());
                }
                robot.links.push(link);
            }
            "joint" => {
                if let Some(first) = joint_names.insert(name.to_string(), r.at(node)) {
                    let line = first.line;
                    cx.error(r.at(node), Urdf::Twice { what: "joint", name: name.to_string(), first: line });
                }
                if let Some(j) = r.joint(cx, node, name) {
                    robot.joints.push(j);
                }
            }
            tag @ ("transmission" | "gazebo") => robot.ignored.push((tag.to_string(), r.at(node))),
            _ => {}
        }
    }
    for (i, j) in robot.joints.iter().enumerate() {
        for (end, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !robot.link_index.contains_key(link) {
                let suggestion = crate::error::nearest(link, robot.links.iter().map(|l| l.name.as_str()))
                    .map(str::to_string);
                cx.error(
                    j.loc,
                    Urdf::NoSuchLink { joint: j.name.clone(), end, link: link.clone(), suggestion },
                );
            }
        }
        match robot.joint_of_child.get(&j.child) {
            Some(&first) => cx.error(
                j.loc,
                Urdf::NotATree {
                    link: j.child.clone(),
                    joints: (robot.joints[first].name.clone(), j.name.clone()),
                },
            ),
            None => {
                robot.joint_of_child.insert(j.child.clone(), i);
            }
        }
        robot.joints_of_parent.entry(j.parent.clone()).or_default().push(i);
    }
    robot.changed = r.changed;
    robot.notes = r
        .unknown
        .into_iter()
        .map(|((tag, attr), lines)| {
            let shown: Vec<String> = lines.iter().take(5).map(u32::to_string).collect();
            let more = if lines.len() > 5 { format!(" and {} more", lines.len() - 5) } else { String::new() };
            format!(
                "<{tag}> attribute {attr}, which URDF does not define, is ignored (line(s) {}{more})",
                shown.join(", ")
            )
        })
        .collect();
    Some(robot)
}

/// A joint's motor in an SRDF's `<rotor_params>` (Pinocchio's `loadRotorParameters`): its
/// rotor's inertia about the spin axis and its gear ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorParams {
    /// The joint.
    pub joint: String,
    /// The rotor's inertia, kg·m² (the SRDF's `mass` attribute, which Pinocchio reads as the
    /// rotor inertia; `rotor_inertia` is taken too).
    pub rotor_inertia: f64,
    /// The gear ratio N.
    pub gear_ratio: f64,
    /// Where it is.
    pub loc: Loc,
}

/// Reads an SRDF's `<rotor_params>`; every problem is recorded in `cx`. Other SRDF elements
/// (groups, disabled collisions, reference configurations) describe no dynamics and are not
/// read.
pub fn read_rotor_params(cx: &mut Ctxt, text: &str) -> Vec<RotorParams> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        Err(e) => {
            let p = e.pos();
            cx.error(Loc { line: p.row, col: p.col }, Syntax::Xml(e.to_string()));
            return Vec::new();
        }
    };
    let lines = Lines::new(text);
    let mut r = Reader { lines: &lines, changed: Vec::new(), unknown: Default::default() };
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        cx.error(r.at(root), Urdf::Root { found: root.tag_name().name().to_string() });
        return Vec::new();
    }
    let mut out: Vec<RotorParams> = Vec::new();
    let known = ["name", "mass", "rotor_inertia", "gear_ratio"];
    for params in root.children().filter(|n| n.has_tag_name("rotor_params")) {
        for j in params.children().filter(|n| n.has_tag_name("joint")) {
            let Some(name) = j.attribute("name") else {
                cx.error(r.at(j), Urdf::Nameless { tag: "joint" });
                continue;
            };
            if let Some(first) = out.iter().find(|p| p.joint == name) {
                let first = first.loc.line;
                cx.error(r.at(j), Urdf::Twice { what: "joint", name: name.to_string(), first });
                continue;
            }
            let inertia_attr = if j.attribute("rotor_inertia").is_some() { "rotor_inertia" } else { "mass" };
            let inertia = r.required::<1>(cx, j, inertia_attr, &known);
            let gear = r.required::<1>(cx, j, "gear_ratio", &known);
            let (Some([inertia]), Some([gear])) = (inertia, gear) else { continue };
            let what = format!("<rotor_params> joint `{name}`");
            r.bounded(cx, j, &format!("{what} rotor inertia"), &[inertia], limits::INERTIA, "kg·m²");
            r.bounded(cx, j, &format!("{what} gear ratio"), &[gear], limits::GEAR, "");
            if inertia < 0.0 {
                let rule = "a rotor's inertia is not negative";
                cx.error(
                    r.at(j),
                    Physics::Negative {
                        what: format!("{what} rotor inertia"),
                        value: inertia.to_string(),
                        rule,
                    },
                );
            }
            if gear == 0.0 {
                let rule = "a gear ratio is not 0: the motor turns N q";
                cx.error(
                    r.at(j),
                    Physics::NotPositive { what: format!("{what} gear ratio"), value: "0".into(), rule },
                );
            }
            out.push(RotorParams {
                joint: name.to_string(),
                rotor_inertia: inertia,
                gear_ratio: gear,
                loc: r.at(j),
            });
        }
    }
    out
}
