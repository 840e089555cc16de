//! A URDF read into typed links and joints, each with where it is in the file. roxmltree parses
//! the XML; this module reads URDF's elements from its tree, collecting every problem.

use super::geometry::{M3, Pose, V3};
use crate::error::{Ctxt, Loc};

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
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// The inertial frame in the link's frame (its origin is the centre of mass).
    pub origin: Pose,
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
    pub origin: Pose,
    /// The axis in the child's frame (`<axis>`, default x), as written.
    pub axis: V3,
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

/// A whole URDF.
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
    /// Where `<robot>` is.
    pub loc: Loc,
}

fn loc(doc: &roxmltree::Document, node: roxmltree::Node) -> Loc {
    let p = doc.text_pos_at(node.range().start);
    Loc { line: p.row, col: p.col }
}

struct Reader<'a, 'd> {
    doc: &'a roxmltree::Document<'d>,
}

impl<'d> Reader<'_, 'd> {
    fn at(&self, node: roxmltree::Node) -> Loc {
        loc(self.doc, node)
    }

    fn child<'a>(&self, node: roxmltree::Node<'a, 'd>, tag: &str) -> Option<roxmltree::Node<'a, 'd>> {
        node.children().find(|c| c.has_tag_name(tag))
    }

    /// An attribute's numbers (`n` of them, separated by blanks).
    fn numbers<const N: usize>(&self, cx: &mut Ctxt, node: roxmltree::Node, attr: &str) -> Option<[f64; N]> {
        let text = node.attribute(attr)?;
        let values: Vec<f64> = text.split_whitespace().filter_map(|t| t.parse().ok()).collect();
        let count = text.split_whitespace().count();
        if values.len() != N || count != N || values.iter().any(|v| !v.is_finite()) {
            let what = if N == 1 { "a number".to_string() } else { format!("{N} numbers") };
            cx.error(
                self.at(node),
                format!("<{}> `{attr}` must be {what}, found \"{text}\"", node.tag_name().name()),
            );
            return None;
        }
        values.try_into().ok()
    }

    fn number(&self, cx: &mut Ctxt, node: roxmltree::Node, attr: &str) -> Option<f64> {
        self.numbers::<1>(cx, node, attr).map(|[v]| v)
    }

    fn pose(&self, cx: &mut Ctxt, node: Option<roxmltree::Node>) -> Pose {
        match node {
            Some(o) => Pose::from_xyz_rpy(
                self.numbers(cx, o, "xyz").unwrap_or([0.0; 3]),
                self.numbers(cx, o, "rpy").unwrap_or([0.0; 3]),
            ),
            None => Pose::IDENTITY,
        }
    }

    fn link(&self, cx: &mut Ctxt, node: roxmltree::Node, name: &str) -> Link {
        let inertial = self.child(node, "inertial").map(|i| {
            let origin = self.pose(cx, self.child(i, "origin"));
            let mass = match self.child(i, "mass") {
                Some(m) => self.number(cx, m, "value").unwrap_or(0.0),
                None => {
                    cx.error(self.at(i), format!("<inertial> of link `{name}` has no <mass>"));
                    0.0
                }
            };
            let inertia = match self.child(i, "inertia") {
                Some(t) => {
                    let mut v = |a: &str| self.number(cx, t, a).unwrap_or(0.0);
                    let (xx, xy, xz, yy, yz, zz) =
                        (v("ixx"), v("ixy"), v("ixz"), v("iyy"), v("iyz"), v("izz"));
                    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
                }
                None => [[0.0; 3]; 3],
            };
            Inertial { origin, mass, inertia, loc: self.at(i) }
        });
        Link { name: name.to_string(), inertial }
    }

    fn joint(&self, cx: &mut Ctxt, node: roxmltree::Node, name: &str) -> Option<Joint> {
        let at = self.at(node);
        let kind = match node.attribute("type") {
            Some(t) => match JointKind::from_name(t) {
                Some(k) => k,
                None => {
                    let kinds = ["revolute", "continuous", "fixed", "prismatic", "planar", "floating"];
                    let hint = crate::error::suggestion(t, kinds);
                    cx.error(at, format!("joint `{name}` has an unknown type `{t}`{hint}"));
                    return None;
                }
            },
            None => {
                cx.error(at, format!("joint `{name}` has no `type`"));
                return None;
            }
        };
        let mut end = |tag: &str| match self.child(node, tag).and_then(|c| c.attribute("link")) {
            Some(l) => Some(l.to_string()),
            None => {
                cx.error(at, format!("joint `{name}` has no <{tag} link=\"...\">"));
                None
            }
        };
        let (parent, child) = (end("parent"), end("child"));
        let origin = self.pose(cx, self.child(node, "origin"));
        let axis =
            self.child(node, "axis").and_then(|a| self.numbers(cx, a, "xyz")).unwrap_or([1.0, 0.0, 0.0]);
        let limit = self.child(node, "limit");
        let limits = limit.and_then(|l| Some([self.number(cx, l, "lower")?, self.number(cx, l, "upper")?]));
        let effort_velocity =
            limit.and_then(|l| Some([self.number(cx, l, "effort")?, self.number(cx, l, "velocity")?]));
        let dynamics = self.child(node, "dynamics").map(|d| {
            let v = |a: &str| d.attribute(a).and_then(|t| t.trim().parse().ok()).unwrap_or(0.0);
            [v("damping"), v("friction")]
        });
        let mimic = self.child(node, "mimic").and_then(|m| m.attribute("joint")).map(str::to_string);
        Some(Joint {
            name: name.to_string(),
            kind,
            parent: parent?,
            child: child?,
            origin,
            axis,
            limits,
            effort_velocity,
            dynamics,
            mimic,
            loc: at,
        })
    }
}

/// Reads a URDF; every problem is recorded in `cx`. `None` when the XML itself is malformed.
pub fn read(cx: &mut Ctxt, text: &str) -> Option<Robot> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        Err(e) => {
            let p = e.pos();
            cx.error(Loc { line: p.row, col: p.col }, format!("malformed XML: {e}"));
            return None;
        }
    };
    let r = Reader { doc: &doc };
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        cx.error(r.at(root), format!("a URDF's root element is <robot>, found <{}>", root.tag_name().name()));
        return None;
    }
    let mut robot = Robot {
        name: root.attribute("name").unwrap_or("robot").to_string(),
        links: Vec::new(),
        joints: Vec::new(),
        ignored: Vec::new(),
        loc: r.at(root),
    };
    for node in root.children().filter(|n| n.is_element()) {
        let name = node.attribute("name").unwrap_or_default();
        match node.tag_name().name() {
            tag @ ("link" | "joint") if name.is_empty() => {
                cx.error(r.at(node), format!("a <{tag}> has no `name`"))
            }
            "link" => {
                if robot.links.iter().any(|l| l.name == name) {
                    cx.error(r.at(node), format!("link `{name}` is defined twice"));
                }
                let link = r.link(cx, node, name);
                robot.links.push(link);
            }
            "joint" => {
                if robot.joints.iter().any(|j| j.name == name) {
                    cx.error(r.at(node), format!("joint `{name}` is defined twice"));
                }
                if let Some(j) = r.joint(cx, node, name) {
                    robot.joints.push(j);
                }
            }
            tag @ ("transmission" | "gazebo") => robot.ignored.push((tag.to_string(), r.at(node))),
            _ => {}
        }
    }
    for j in &robot.joints {
        for (end, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !robot.links.iter().any(|l| &l.name == link) {
                let hint = crate::error::suggestion(link, robot.links.iter().map(|l| l.name.as_str()));
                cx.error(
                    j.loc,
                    format!("joint `{}`'s {end} `{link}` is not a link of the URDF{hint}", j.name),
                );
            }
        }
    }
    for (i, j) in robot.joints.iter().enumerate() {
        if let Some(first) = robot.joints[..i].iter().find(|k| k.child == j.child) {
            cx.error(
                j.loc,
                format!(
                    "link `{}` is the child of joints `{}` and `{}`: a URDF is a tree",
                    j.child, first.name, j.name
                ),
            );
        }
    }
    Some(robot)
}
