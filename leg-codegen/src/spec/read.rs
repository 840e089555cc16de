//! Reading a spec: the marked YAML tree into [`Spec`], with the physics rules of
//! [`super::validate`] applied to each entry and every formula parsed.
//!
//! Every problem is recorded in the error collector and reading goes on, so that one run reports all of
//! a spec's errors, each with its line and column.

use super::validate::{self, limits};
use super::yaml::{self, Kind, Node, Style};
use super::*;
use crate::error::{Ctxt, Diagnostic, Error, Loc, nearest};
use crate::formula::{f32_range, parse_formula};
use crate::problem::{Physics, Schema};
use std::collections::HashMap;
use std::path::Path;

/// Reads and parses a spec file.
pub fn load_spec(path: &Path) -> Result<Spec, Error> {
    parse_spec(&read_source(path)?, path)
}

/// A spec file's text (within the size limit, UTF-8, errors located).
pub fn read_source(path: &Path) -> Result<String, Error> {
    crate::source::read(path).map_err(|e| match e {
        crate::source::TextError::Io(source) => Error::Io { path: path.to_path_buf(), source },
        crate::source::TextError::Bad(d) => Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] },
    })
}

/// Parses spec text; `path` is used in messages only.
pub fn parse_spec(source: &str, path: &Path) -> Result<Spec, Error> {
    let source = crate::source::without_bom(source);
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    if let Kind::Map(items) = &root.kind
        && let Some((key, _)) = items.iter().find(|(k, _)| k.as_scalar() == Some("vehicle"))
    {
        let d = Diagnostic::new(key.loc, crate::problem::Vehicle::NotALeg);
        return Err(Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] });
    }
    let mut cx = Ctxt::default();
    let lines: Vec<Vec<char>> = source.lines().map(|l| l.chars().collect()).collect();
    let spec = read_spec(&mut cx, &root, path, &lines);
    cx.finish(path)?;
    Ok(spec)
}

const TOP_KEYS: &[&str] =
    &["name", "description", "parameters", "body", "links", "inputs", "definitions", "outputs"];
const INPUT_KEYS: &[&str] = &["size", "doc"];
const PARAM_KEYS: &[&str] = &["value", "unit", "doc"];
const BODY_KEYS: &[&str] = &["gravity", "shoulder", "base", "attitude"];
const LINK_KEYS: &[&str] = &[
    "name",
    "origin",
    "rotation",
    "axis",
    "tip",
    "com",
    "mass",
    "inertia",
    "inertia_accepted",
    "spring",
    "actuator",
    "limits",
];
const ORIGIN_KEYS: &[&str] = &["xyz", "rpy"];
const SPRING_KEYS: &[&str] = &["stiffness", "rest_angle", "damping"];
const ACTUATOR_KEYS: &[&str] = &[
    "gear_ratio",
    "rotor_inertia",
    "armature",
    "rotor_axis",
    "rotor_model",
    "viscous",
    "coulomb",
    "coulomb_law",
    "coulomb_epsilon",
    "torque_constant",
];
const FORMULA_KEYS: &[&str] = &["value", "eq", "doc", "unchecked"];

/// The entries of a mapping node, checking keys against `known` and for duplicates.
pub(crate) fn entries<'n>(
    cx: &mut Ctxt,
    node: &'n Node,
    what: &str,
    known: &[&str],
) -> HashMap<&'n str, &'n Node> {
    let mut out = HashMap::new();
    let Kind::Map(items) = &node.kind else {
        cx.error(
            node.loc,
            Schema::Kind { what: what.into(), expected: "a mapping".into(), found: node.shape() },
        );
        return out;
    };
    for (k, v) in items {
        let Some(key) = k.as_scalar() else {
            cx.error(k.loc, Schema::KeyNotPlain { what: what.into() });
            continue;
        };
        if !known.contains(&key) {
            let suggestion = nearest(key, known.iter().copied()).map(String::from);
            cx.error(k.loc, Schema::Unknown { what: what.into(), key: key.into(), suggestion });
            continue;
        }
        if out.insert(key, v).is_some() {
            cx.error(k.loc, Schema::Duplicate { what: what.into(), key: key.into(), first: None });
        }
    }
    out
}

/// The entries of a mapping whose keys are user-chosen names, with duplicates reported.
fn named_entries<'n>(cx: &mut Ctxt, node: &'n Node, what: &str) -> Vec<(&'n str, &'n Node, &'n Node)> {
    let Kind::Map(items) = &node.kind else {
        cx.error(
            node.loc,
            Schema::Kind { what: what.into(), expected: "a mapping of names".into(), found: node.shape() },
        );
        return Vec::new();
    };
    let mut seen: HashMap<&str, Loc> = HashMap::new();
    let mut out = Vec::new();
    for (k, v) in items {
        let Some(name) = k.as_scalar() else {
            cx.error(k.loc, Schema::KeyNotPlain { what: what.into() });
            continue;
        };
        if !is_identifier(name) {
            cx.error(k.loc, Schema::Name { what: what.into(), name: name.into() });
            continue;
        }
        if let Some(first) = seen.insert(name, k.loc) {
            cx.error(
                k.loc,
                Schema::Duplicate { what: what.into(), key: name.into(), first: Some(first.line) },
            );
            continue;
        }
        out.push((name, k, v));
    }
    out
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

pub(crate) fn scalar_text<'n>(cx: &mut Ctxt, node: &'n Node, what: &str) -> Option<&'n str> {
    match node.as_scalar() {
        Some(t) => Some(t),
        None => {
            cx.error(
                node.loc,
                Schema::Kind { what: what.into(), expected: "a scalar".into(), found: node.shape() },
            );
            None
        }
    }
}

/// Where a scalar's text starts (after the quote of a quoted one).
fn scalar_start(node: &Node) -> Loc {
    match &node.kind {
        Kind::Scalar { style: Style::SingleQuoted | Style::DoubleQuoted, .. } => {
            Loc { col: node.loc.col + 1, ..node.loc }
        }
        _ => node.loc,
    }
}

pub(crate) fn number(cx: &mut Ctxt, node: &Node, what: &str) -> Option<f64> {
    let text = scalar_text(cx, node, what)?;
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && !f32_range(v) => {
            cx.error(node.loc, Schema::OutsideF32 { what: what.into(), text: text.into() });
            None
        }
        Ok(v) if v.is_finite() => Some(v),
        Ok(_) => {
            cx.error(node.loc, Schema::NotFinite { what: what.into(), text: text.into() });
            None
        }
        Err(_) => {
            cx.error(node.loc, Schema::Number { what: what.into(), text: text.into() });
            None
        }
    }
}

pub(crate) fn list<'n>(cx: &mut Ctxt, node: &'n Node, what: &str, len: usize) -> Option<&'n [Node]> {
    match &node.kind {
        Kind::Seq(items) if items.len() == len => Some(items),
        Kind::Seq(items) => {
            cx.error(node.loc, Schema::Length { what: what.into(), expected: len, found: items.len() });
            None
        }
        _ => {
            cx.error(
                node.loc,
                Schema::Kind { what: what.into(), expected: format!("a list of {len}"), found: node.shape() },
            );
            None
        }
    }
}

/// The stand-in for a quantity that is already reported as wrong: NaN, so that no rule fires on
/// it a second time (a spec with errors is never lowered).
const UNRESOLVED: Quantity = Quantity::Number(f64::NAN);

struct Reader<'a> {
    params: &'a [Parameter],
    /// The formulas quantities are written as, in the order read ([`Quantity::Expr`]).
    exprs: std::cell::RefCell<Vec<crate::formula::Ast>>,
}

impl Reader<'_> {
    /// How a quantity reads in a message: `m2 = -1.5` or `-1.5`.
    fn describe(&self, node: &Node, q: &Quantity) -> String {
        let text = node.as_scalar().unwrap_or("").trim();
        let v = self.value(q);
        if matches!(q, Quantity::Param { .. } | Quantity::Expr(_)) {
            format!("`{text}` = {v}")
        } else {
            format!("{v}")
        }
    }

    /// At most `max` in magnitude (one of [`validate::limits`]).
    fn within(&self, cx: &mut Ctxt, node: &Node, q: &Quantity, what: &str, max: f64, unit: &'static str) {
        let value = self.value(q);
        if !validate::within(value, max) {
            let text = node.as_scalar().unwrap_or("").trim();
            let named = if matches!(q, Quantity::Number(_)) { String::new() } else { format!(" (`{text}`)") };
            cx.error(node.loc, Physics::Magnitude { what: format!("{what}{named}"), value, max, unit });
        }
    }

    /// A 3-vector of quantities, each within `max`.
    fn bounded_vector(
        &self,
        cx: &mut Ctxt,
        node: &Node,
        what: &str,
        max: f64,
        unit: &'static str,
    ) -> [Quantity; 3] {
        let v = self.vector(cx, node, what);
        if let Kind::Seq(items) = &node.kind {
            for (item, q) in items.iter().zip(&v) {
                self.within(cx, item, q, what, max, unit);
            }
        }
        v
    }

    fn non_negative(&self, cx: &mut Ctxt, node: &Node, q: &Quantity, what: &str, rule: &'static str) {
        if self.value(q) < 0.0 {
            cx.error(node.loc, Physics::Negative { what: what.into(), value: self.describe(node, q), rule });
        }
    }

    fn value(&self, q: &Quantity) -> f64 {
        q.value(self.params, &self.exprs.borrow())
    }

    fn quantity(&self, cx: &mut Ctxt, node: &Node, what: &str) -> Quantity {
        let Some(text) = scalar_text(cx, node, what) else {
            return UNRESOLVED;
        };
        let t = text.trim();
        if let Ok(v) = t.parse::<f64>() {
            if v.is_finite() && f32_range(v) {
                return Quantity::Number(v);
            }
            if v.is_finite() {
                cx.error(node.loc, Schema::OutsideF32 { what: what.into(), text: t.into() });
            } else {
                cx.error(node.loc, Schema::NotFinite { what: what.into(), text: t.into() });
            }
            return UNRESOLVED;
        }
        let (negate, name) = match t.strip_prefix('-') {
            Some(rest) => (true, rest.trim()),
            None => (false, t),
        };
        if let Some(index) = self.params.iter().position(|p| p.name == name) {
            return Quantity::Param { index, negate };
        }
        // A formula of parameters (`pi / 2`, `2 * L1`): a plain name that is not a parameter
        // is a typo, and said so with the nearest parameter.
        let simple_name = name.chars().all(|c| c.is_alphanumeric() || c == '_');
        let formula = if simple_name { None } else { parse_formula(t).ok() };
        match formula.map(|ast| (super::constant(&ast, self.params), ast)) {
            Some((Ok(v), ast)) if v.is_finite() => {
                let mut exprs = self.exprs.borrow_mut();
                exprs.push(ast);
                Quantity::Expr(exprs.len() as u32 - 1)
            }
            Some((Ok(v), _)) => {
                cx.error(node.loc, Schema::QuantityValue { what: what.into(), text: t.into(), value: v });
                UNRESOLVED
            }
            Some((Err(e), _)) => {
                cx.error(
                    node.loc,
                    Schema::QuantityFormula { what: what.into(), text: t.into(), why: e.to_string() },
                );
                UNRESOLVED
            }
            None => {
                let suggestion = nearest(name, self.params.iter().map(|p| p.name.as_str())).map(String::from);
                cx.error(node.loc, Schema::Quantity { what: what.into(), text: t.into(), suggestion });
                UNRESOLVED
            }
        }
    }

    fn vector(&self, cx: &mut Ctxt, node: &Node, what: &str) -> [Quantity; 3] {
        let zero = || Quantity::Number(0.0);
        let Some(items) = list(cx, node, what, 3) else {
            return [zero(), zero(), zero()];
        };
        [
            self.quantity(cx, &items[0], what),
            self.quantity(cx, &items[1], what),
            self.quantity(cx, &items[2], what),
        ]
    }

    fn inertia(&self, cx: &mut Ctxt, node: &Node, what: &str) -> [[Quantity; 3]; 3] {
        let z = || Quantity::Number(0.0);
        let mut m = [[z(), z(), z()], [z(), z(), z()], [z(), z(), z()]];
        let Some(items) = list(cx, node, what, 3) else {
            return m;
        };
        if items.iter().all(|i| i.as_scalar().is_some()) {
            for (k, item) in items.iter().enumerate() {
                m[k][k] = self.quantity(cx, item, what);
                self.within(cx, item, &m[k][k], what, limits::INERTIA, "kg·m²");
            }
        } else {
            for (r, row) in items.iter().enumerate() {
                if let Some(cells) = list(cx, row, what, 3) {
                    for (c, cell) in cells.iter().enumerate() {
                        m[r][c] = self.quantity(cx, cell, what);
                        self.within(cx, cell, &m[r][c], what, limits::INERTIA, "kg·m²");
                    }
                }
            }
        }
        m
    }
}

pub(crate) fn numbers3(cx: &mut Ctxt, node: &Node, what: &str) -> [f64; 3] {
    let mut v = [0.0; 3];
    if let Some(items) = list(cx, node, what, 3) {
        for (k, item) in items.iter().enumerate() {
            v[k] = number(cx, item, what).unwrap_or(0.0);
        }
    }
    v
}

pub(crate) fn read_spec(cx: &mut Ctxt, root: &Node, path: &Path, lines: &[Vec<char>]) -> Spec {
    let top = entries(cx, root, "the spec", TOP_KEYS);
    let name = match top.get("name") {
        Some(n) => match scalar_text(cx, n, "`name`") {
            Some(t) if is_identifier(t) => t.to_string(),
            Some(t) => {
                cx.error(n.loc, Schema::SpecName { name: t.into() });
                String::new()
            }
            None => String::new(),
        },
        None => {
            cx.error(root.loc, Schema::Missing { what: "the spec".into(), key: "name" });
            String::new()
        }
    };
    let description = top.get("description").and_then(|n| n.as_scalar()).map(str::to_string);
    let parameters = top.get("parameters").map(|n| read_parameters(cx, n)).unwrap_or_default();
    let reader = Reader { params: &parameters, exprs: Default::default() };
    let (mut body, body_loc) = match top.get("body") {
        Some(n) => (read_body(cx, &reader, n), n.loc),
        None => {
            cx.error(root.loc, Schema::Missing { what: "the spec".into(), key: "body" });
            let base = Base::default();
            let body = WrittenBody { gravity: Gravity::Down(Quantity::Number(0.0)), shoulder: None, base };
            (body, root.loc)
        }
    };
    let (links, shoulder) = match top.get("links") {
        Some(n) => {
            let written = read_links(cx, &reader, n);
            place_joints(cx, written, body.shoulder.take(), body_loc)
        }
        None => {
            cx.error(root.loc, Schema::Missing { what: "the spec".into(), key: "links" });
            (Vec::new(), [Quantity::Number(0.0); 3])
        }
    };
    let body = super::Body { gravity: body.gravity, shoulder, base: body.base };
    let inputs = top.get("inputs").map(|n| read_inputs(cx, n)).unwrap_or_default();
    let definitions =
        top.get("definitions").map(|n| read_formulas(cx, n, "`definitions`", lines)).unwrap_or_default();
    let outputs = top.get("outputs").map(|n| read_formulas(cx, n, "`outputs`", lines)).unwrap_or_default();
    let mut first: HashMap<&str, Loc> = HashMap::new();
    let names = parameters.iter().map(|p| (p.name.as_str(), p.loc));
    let names = names.chain(inputs.iter().map(|i| (i.name.as_str(), i.loc)));
    let names = names.chain(definitions.iter().chain(&outputs).map(|d| (d.name.as_str(), d.loc)));
    for (n, loc) in names {
        if let Some(at) = first.insert(n, loc) {
            cx.error(loc, Schema::DefinedTwice { name: n.into(), first: at.line });
        }
    }
    let expressions = reader.exprs.into_inner();
    Spec {
        path: path.to_path_buf(),
        name,
        description,
        parameters,
        expressions,
        body,
        links,
        inputs,
        definitions,
        outputs,
    }
}

fn read_parameters(cx: &mut Ctxt, node: &Node) -> Vec<Parameter> {
    let mut out = Vec::new();
    for (name, key, v) in named_entries(cx, node, "`parameters`") {
        let what = format!("parameter `{name}`");
        let (value, unit, doc) = match &v.kind {
            Kind::Map(_) => {
                let e = entries(cx, v, &what, PARAM_KEYS);
                let value = match e.get("value") {
                    Some(n) => number(cx, n, &what).map(|x| (x, scalar_start(n))),
                    None => {
                        cx.error(v.loc, Schema::Missing { what: what.clone(), key: "value" });
                        None
                    }
                };
                let text = |k: &str| e.get(k).and_then(|n| n.as_scalar()).map(str::to_string);
                (value, text("unit"), text("doc"))
            }
            _ => (number(cx, v, &what).map(|x| (x, scalar_start(v))), None, None),
        };
        if let Some((value, value_loc)) = value {
            out.push(Parameter { name: name.to_string(), value, unit, doc, loc: key.loc, value_loc });
        }
    }
    out
}

fn read_inputs(cx: &mut Ctxt, node: &Node) -> Vec<InputDecl> {
    let mut out = Vec::new();
    for (name, key, v) in named_entries(cx, node, "`inputs`") {
        let what = format!("input `{name}`");
        let (size, doc) = match &v.kind {
            Kind::Map(_) => {
                let e = entries(cx, v, &what, INPUT_KEYS);
                let size = e.get("size").map_or(Some(1.0), |n| number(cx, n, &format!("{what} `size`")));
                (size, e.get("doc").and_then(|n| n.as_scalar()).map(str::to_string))
            }
            _ => (number(cx, v, &format!("{what} size")), None),
        };
        match size {
            Some(s) if (1.0..=64.0).contains(&s) && s.fract() == 0.0 => {
                out.push(InputDecl { name: name.to_string(), size: s as usize, doc, loc: key.loc });
            }
            Some(s) => cx.error(v.loc, Schema::InputSize { what: what.clone(), found: s }),
            None => {}
        }
    }
    out
}

/// A link as written, with the two ways of placing joints still apart.
struct Written {
    link: Link,
    /// `tip`, with where it is.
    tip: Option<([Quantity; 3], Loc)>,
    /// `origin.xyz`, with where it is.
    origin: Option<([Quantity; 3], Loc)>,
}

/// Where each joint sits: the previous link's `tip` (or, for the first, `body.shoulder`), or the
/// link's own `origin.xyz` (URDF's convention), never both; the last link's `tip` is the foot.
fn place_joints(
    cx: &mut Ctxt,
    written: Vec<Written>,
    shoulder: Option<([Quantity; 3], Loc)>,
    body_loc: Loc,
) -> (Vec<Link>, [Quantity; 3]) {
    let zero = [Quantity::Number(0.0); 3];
    let n = written.len();
    let mut tips: Vec<Option<[Quantity; 3]>> = written.iter().map(|w| w.tip.map(|t| t.0)).collect();
    let mut x0 = shoulder.map(|s| s.0);
    for (i, w) in written.iter().enumerate() {
        let (before, before_loc) = match i {
            0 => (shoulder, "`body.shoulder`".to_string()),
            _ => (written[i - 1].tip, format!("link {}'s `tip`", i)),
        };
        match (w.origin, before) {
            (Some((xyz, _)), None) if i == 0 => x0 = Some(xyz),
            (Some((xyz, _)), None) => tips[i - 1] = Some(xyz),
            (Some((_, at)), Some(_)) => cx.error(at, Schema::PlacedTwice { link: i + 1, other: before_loc }),
            (None, None) if i == 0 => cx.error(body_loc, Schema::NoShoulder),
            (None, None) => cx.error(written[i - 1].link.loc, Schema::Unplaced { link: i }),
            (None, Some(_)) => {}
        }
    }
    if let Some(last) = written.last().filter(|w| w.tip.is_none()) {
        cx.error(last.link.loc, Schema::NoFoot { link: n });
    }
    let links =
        written.into_iter().zip(tips).map(|(w, tip)| Link { tip: tip.unwrap_or(zero), ..w.link }).collect();
    (links, x0.unwrap_or(zero))
}

fn read_links(cx: &mut Ctxt, reader: &Reader, node: &Node) -> Vec<Written> {
    let Kind::Seq(items) = &node.kind else {
        cx.error(
            node.loc,
            Schema::Kind { what: "`links`".into(), expected: "a list".into(), found: node.shape() },
        );
        return Vec::new();
    };
    if items.is_empty() {
        cx.error(node.loc, Schema::NoLinks);
    }
    if items.len() > limits::JOINTS {
        cx.error(node.loc, Schema::TooManyLinks { count: items.len(), limit: limits::JOINTS });
        return Vec::new();
    }
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let what = format!("link {}", i + 1);
        let e = entries(cx, item, &what, LINK_KEYS);
        let mut need = |key: &'static str| {
            let n = e.get(key).copied();
            if n.is_none() {
                cx.error(item.loc, Schema::Missing { what: what.clone(), key });
            }
            n
        };
        let (axis_n, com_n, mass_n, inertia_n) = (need("axis"), need("com"), need("mass"), need("inertia"));
        let name = e.get("name").and_then(|n| n.as_scalar()).unwrap_or("").to_string();
        let origin = e.get("origin").map(|n| {
            let what = format!("{what} `origin`");
            let o = entries(cx, n, &what, ORIGIN_KEYS);
            let v = |cx: &mut Ctxt, key: &str| {
                o.get(key)
                    .map(|n| {
                        let (max, unit) =
                            if key == "xyz" { (limits::LENGTH, "m") } else { (limits::ANGLE, "rad") };
                        reader.bounded_vector(cx, n, &format!("{what} `{key}`"), max, unit)
                    })
                    .unwrap_or([Quantity::Number(0.0); 3])
            };
            if !o.contains_key("xyz") {
                cx.error(n.loc, Schema::Missing { what: what.clone(), key: "xyz" });
            }
            (v(cx, "xyz"), o.contains_key("rpy").then(|| v(cx, "rpy")), n.loc)
        });
        let rotation = match (e.get("rotation"), &origin) {
            (Some(n), Some((_, Some(_), _))) => {
                cx.error(n.loc, Schema::RotatedTwice { what: what.clone() });
                Rotation::Matrix([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
            }
            (Some(n), _) => Rotation::Matrix(read_rotation(cx, n, &format!("{what} `rotation`"))),
            (None, Some((_, rpy, _))) => Rotation::Rpy(rpy.unwrap_or([Quantity::Number(0.0); 3])),
            (None, None) => Rotation::Matrix([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        };
        let axis = axis_n.map(|n| read_axis(cx, n, &format!("{what} `axis`"))).unwrap_or([1.0, 0.0, 0.0]);
        let z = || Quantity::Number(0.0);
        let v3 = |cx: &mut Ctxt, n: Option<&Node>, key: &str| match n {
            Some(n) => reader.bounded_vector(cx, n, &format!("{what} `{key}`"), limits::LENGTH, "m"),
            None => [z(), z(), z()],
        };
        let tip = e
            .get("tip")
            .map(|n| (reader.bounded_vector(cx, n, &format!("{what} `tip`"), limits::LENGTH, "m"), n.loc));
        let com = v3(cx, com_n, "com");
        let mass = mass_n.map(|n| reader.quantity(cx, n, &format!("{what} `mass`"))).unwrap_or(z());
        let inertia = match inertia_n {
            Some(n) => reader.inertia(cx, n, &format!("{what} `inertia`")),
            None => [[z(), z(), z()], [z(), z(), z()], [z(), z(), z()]],
        };
        if let Some(n) = mass_n {
            let rule = "a mass is not negative (0 for a massless link, such as a URDF's between two joints)";
            reader.non_negative(cx, n, &mass, &format!("{what} `mass`"), rule);
            reader.within(cx, n, &mass, &format!("{what} `mass`"), limits::MASS, "kg");
        }
        let accepted = e.get("inertia_accepted").and_then(|n| Some((scalar_text(cx, n, &what)?, n.loc)));
        if let Some(n) = inertia_n {
            let values = inertia.map(|row| row.map(|q| reader.value(&q)));
            let (m, c) = (reader.value(&mass), com.map(|q| reader.value(&q)));
            match (validate::inertia(values, m, c), accepted) {
                (Err(v @ validate::InertiaViolation::Asymmetric { .. }), _) | (Err(v), None) => {
                    cx.error(n.loc, Physics::Inertia { what: format!("{what} `inertia`"), violation: v })
                }
                (Err(_), Some(_)) => {}
                (Ok(()), Some((_, at))) => cx.error(at, Physics::NeedlessAcceptance { what: what.clone() }),
                (Ok(()), None) => {}
            }
        }
        let inertia_accepted = accepted.map(|(text, _)| text.to_string());
        let spring = e.get("spring").map(|n| {
            let what = format!("{what} `spring`");
            let s = entries(cx, n, &what, SPRING_KEYS);
            let mut q = |key: &'static str| match s.get(key) {
                Some(v) => reader.quantity(cx, v, &format!("{what} `{key}`")),
                None => {
                    cx.error(n.loc, Schema::Missing { what: what.clone(), key });
                    z()
                }
            };
            let spring =
                Spring { stiffness: q("stiffness"), rest_angle: q("rest_angle"), damping: q("damping") };
            for (key, value, max, unit) in [
                ("stiffness", &spring.stiffness, limits::GAIN, "N·m/rad"),
                ("rest_angle", &spring.rest_angle, limits::ANGLE, "rad"),
                ("damping", &spring.damping, limits::GAIN, "N·m·s/rad"),
            ] {
                if let Some(node) = s.get(key) {
                    reader.within(cx, node, value, &format!("{what} `{key}`"), max, unit);
                }
            }
            for (key, value) in [("stiffness", &spring.stiffness), ("damping", &spring.damping)] {
                if let Some(node) = s.get(key) {
                    reader.non_negative(
                        cx,
                        node,
                        value,
                        &format!("{what} `{key}`"),
                        "a spring or damper cannot add energy",
                    );
                }
            }
            spring
        });
        let actuator = e.get("actuator").map(|n| read_actuator(cx, reader, n, &format!("{what} `actuator`")));
        let limits = e.get("limits").map(|n| {
            let what = format!("{what} `limits`");
            let z = Quantity::Number(0.0);
            let Some(items) = list(cx, n, &what, 2) else { return [z, z] };
            let lim = [reader.quantity(cx, &items[0], &what), reader.quantity(cx, &items[1], &what)];
            for (item, q) in items.iter().zip(&lim) {
                reader.within(cx, item, q, &what, limits::ANGLE, "rad");
            }
            let (lo, hi) = (reader.value(&lim[0]), reader.value(&lim[1]));
            if lo >= hi {
                cx.error(n.loc, Physics::Limits { what: what.clone(), lower: lo, upper: hi });
            }
            lim
        });
        let link = Link {
            name,
            rotation,
            axis,
            tip: [z(); 3],
            com,
            mass,
            inertia,
            inertia_accepted,
            spring,
            actuator,
            limits,
            loc: item.loc,
        };
        out.push(Written { link, tip, origin: origin.map(|(xyz, _, at)| (xyz, at)) });
    }
    out
}

/// A link's `actuator` section: every value bounded, the physical ones not negative, and the
/// keys consistent (one rotor inertia; the full model needs the rotor's own; ε exactly with
/// the tanh law).
fn read_actuator(cx: &mut Ctxt, reader: &Reader, n: &Node, what: &str) -> Actuator {
    let a = entries(cx, n, what, ACTUATOR_KEYS);
    let value = |cx: &mut Ctxt, key: &str, max: f64, unit: &'static str, default: f64| match a.get(key) {
        Some(v) => {
            let w = format!("{what} `{key}`");
            let q = reader.quantity(cx, v, &w);
            reader.within(cx, v, &q, &w, max, unit);
            (q, Some(*v))
        }
        None => (Quantity::Number(default), None),
    };
    let (gear_ratio, gear_node) = value(cx, "gear_ratio", limits::GEAR, "", 1.0);
    let (rotor, rotor_node) = value(cx, "rotor_inertia", limits::INERTIA, "kg·m²", 0.0);
    let (armature, armature_node) = value(cx, "armature", limits::INERTIA, "kg·m²", 0.0);
    let (viscous, viscous_node) = value(cx, "viscous", limits::GAIN, "N·m·s/rad", 0.0);
    let (coulomb, coulomb_node) = value(cx, "coulomb", limits::GAIN, "N·m", 0.0);
    let (epsilon, epsilon_node) = value(cx, "coulomb_epsilon", limits::ANGLE, "rad/s", 0.0);
    let (kt, kt_node) = value(cx, "torque_constant", limits::GAIN, "N·m/A", 0.0);
    let rule = "an inertia or a friction is not negative: friction takes energy out of the joint";
    for (key, q, node) in [
        ("rotor_inertia", &rotor, rotor_node),
        ("armature", &armature, armature_node),
        ("viscous", &viscous, viscous_node),
        ("coulomb", &coulomb, coulomb_node),
    ] {
        if let Some(node) = node {
            reader.non_negative(cx, node, q, &format!("{what} `{key}`"), rule);
        }
    }
    let positive = |cx: &mut Ctxt, key: &str, q: &Quantity, node: Option<&Node>, zero_only: bool, rule| {
        let v = reader.value(q);
        let bad = if zero_only { v == 0.0 } else { v <= 0.0 };
        if let (Some(node), true) = (node, bad) {
            let value = reader.describe(node, q);
            cx.error(node.loc, Physics::NotPositive { what: format!("{what} `{key}`"), value, rule });
        }
    };
    positive(cx, "gear_ratio", &gear_ratio, gear_node, true, "a gear ratio is not 0: the motor turns N q");
    positive(
        cx,
        "coulomb_epsilon",
        &epsilon,
        epsilon_node,
        false,
        "ε > 0: the rate at which tanh(q̇/ε) reaches 0.76",
    );
    positive(cx, "torque_constant", &kt, kt_node, false, "a torque constant is greater than 0, N·m/A");
    let word = |cx: &mut Ctxt, key: &str, known: &[&'static str]| {
        let node = a.get(key)?;
        let text = scalar_text(cx, node, &format!("{what} `{key}`"))?;
        if known.contains(&text) {
            return Some(text.to_string());
        }
        let suggestion = nearest(text, known.iter().copied()).map(String::from);
        let (w, found) = (format!("{what} `{key}`"), text.to_string());
        cx.error(node.loc, Schema::Choice { what: w, options: known.to_vec(), found, suggestion });
        None
    };
    let rotor_model = match word(cx, "rotor_model", &["reflected", "full"]).as_deref() {
        Some("full") => RotorModel::Full,
        _ => RotorModel::Reflected,
    };
    let tanh = word(cx, "coulomb_law", &["sign", "tanh"]).as_deref() == Some("tanh");
    let inertia = match (rotor_node, armature_node) {
        (Some(_), Some(at)) => {
            let why = "an armature is the rotor's inertia already multiplied by N²";
            cx.error(
                at.loc,
                Schema::Exclusive { what: what.into(), first: "rotor_inertia", second: "armature", why },
            );
            RotorInertia::Rotor(rotor)
        }
        (Some(_), None) => RotorInertia::Rotor(rotor),
        (None, Some(at)) => {
            if rotor_model == RotorModel::Full {
                let needs = "needs `rotor_inertia` (the full model spins the rotor itself; an armature is already reflected)";
                cx.error(at.loc, Schema::Requires { what: what.into(), given: "`rotor_model: full`", needs });
            }
            RotorInertia::Armature(armature)
        }
        (None, None) => RotorInertia::None,
    };
    let coulomb_law = match (tanh, epsilon_node) {
        (true, Some(_)) => CoulombLaw::Tanh(epsilon),
        (true, None) => {
            let needs = "needs `coulomb_epsilon`, the rate ε (rad/s) of f_c tanh(q̇/ε)";
            cx.error(n.loc, Schema::Requires { what: what.into(), given: "`coulomb_law: tanh`", needs });
            CoulombLaw::Sign
        }
        (false, Some(at)) => {
            let needs = "applies to `coulomb_law: tanh` only (the default law is sign)";
            cx.error(at.loc, Schema::Requires { what: what.into(), given: "`coulomb_epsilon`", needs });
            CoulombLaw::Sign
        }
        (false, None) => CoulombLaw::Sign,
    };
    let rotor_axis = a.get("rotor_axis").map(|v| read_axis(cx, v, &format!("{what} `rotor_axis`")));
    Actuator {
        gear_ratio,
        inertia,
        rotor_axis,
        rotor_model,
        viscous,
        coulomb,
        coulomb_law,
        torque_constant: kt_node.map(|_| kt),
    }
}

fn read_rotation(cx: &mut Ctxt, node: &Node, what: &str) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    if let Some(rows) = list(cx, node, what, 3) {
        for (r, row) in rows.iter().enumerate() {
            m[r] = numbers3(cx, row, what);
        }
    }
    if let Err((orthonormality, det)) = validate::rotation(m) {
        cx.error(node.loc, Physics::Rotation { what: what.into(), orthonormality, det });
    }
    m
}

fn read_axis(cx: &mut Ctxt, node: &Node, what: &str) -> [f64; 3] {
    let a = numbers3(cx, node, what);
    if let Err(length) = validate::unit_axis(a) {
        cx.error(node.loc, Physics::Axis { what: what.into(), length });
    }
    a
}

/// The body as written: the shoulder may come from the first link's `origin` instead.
struct WrittenBody {
    gravity: Gravity,
    shoulder: Option<([Quantity; 3], Loc)>,
    base: Base,
}

fn read_body(cx: &mut Ctxt, reader: &Reader, n: &Node) -> WrittenBody {
    let b = entries(cx, n, "`body`", BODY_KEYS);
    let gravity = match b.get("gravity") {
        Some(g) if matches!(g.kind, Kind::Seq(_)) => {
            Gravity::Vector(reader.bounded_vector(cx, g, "`body.gravity`", limits::GRAVITY, "m/s²"))
        }
        Some(g) => {
            let q = reader.quantity(cx, g, "`body.gravity`");
            let rule = "a single number is g along E3, which points down: g is not negative (write a vector such as [0, 0, -9.81] for another direction)";
            reader.non_negative(cx, g, &q, "`body.gravity`", rule);
            reader.within(cx, g, &q, "`body.gravity`", limits::GRAVITY, "m/s²");
            Gravity::Down(q)
        }
        None => {
            cx.error(n.loc, Schema::Missing { what: "`body`".into(), key: "gravity" });
            Gravity::Down(Quantity::Number(0.0))
        }
    };
    let shoulder = b
        .get("shoulder")
        .map(|s| (reader.bounded_vector(cx, s, "`body.shoulder`", limits::LENGTH, "m"), s.loc));
    let word = |cx: &mut Ctxt, key: &str, known: &[&'static str]| {
        let node = b.get(key)?;
        let text = scalar_text(cx, node, &format!("`body.{key}`"))?;
        if known.contains(&text) {
            Some((text.to_string(), node.loc))
        } else {
            let suggestion = nearest(text, known.iter().copied()).map(String::from);
            let (what, found) = (format!("`body.{key}`"), text.to_string());
            cx.error(node.loc, Schema::Choice { what, options: known.to_vec(), found, suggestion });
            None
        }
    };
    let forms: Vec<&str> = Attitude::ALL.iter().map(|a| a.name()).collect();
    let attitude = word(cx, "attitude", &forms);
    let base = match word(cx, "base", &["moving", "fixed"]) {
        Some((w, _)) if w == "fixed" => {
            if let Some((_, at)) = attitude {
                cx.error(at, Schema::FixedAttitude);
            }
            Base::Fixed
        }
        _ => Base::Moving(attitude.and_then(|(w, _)| Attitude::from_name(&w)).unwrap_or_default()),
    };
    WrittenBody { gravity, shoulder, base }
}

fn read_formulas(cx: &mut Ctxt, node: &Node, what: &str, lines: &[Vec<char>]) -> Vec<Definition> {
    let mut out = Vec::new();
    for (name, key, v) in named_entries(cx, node, what) {
        let (value_node, eq, doc, unchecked) = match &v.kind {
            Kind::Map(_) => {
                let e = entries(cx, v, &format!("`{name}`"), FORMULA_KEYS);
                let text = |k: &str| e.get(k).and_then(|n| n.as_scalar()).map(str::to_string);
                if let Some(u) = e.get("unchecked").filter(|_| what == "`definitions`") {
                    cx.error(u.loc, Schema::UncheckedDefinition { name: name.into() });
                }
                match e.get("value") {
                    Some(n) => (*n, text("eq"), text("doc"), text("unchecked")),
                    None => {
                        cx.error(v.loc, Schema::Missing { what: format!("`{name}`"), key: "value" });
                        continue;
                    }
                }
            }
            _ => (v, None, None, None),
        };
        let value = read_formula_value(cx, value_node, lines);
        out.push(Definition { name: name.to_string(), eq, doc, value, unchecked, loc: key.loc });
    }
    out
}

fn read_formula_value(cx: &mut Ctxt, node: &Node, lines: &[Vec<char>]) -> FormulaValue {
    match &node.kind {
        Kind::Seq(items) => {
            FormulaValue::List(items.iter().map(|i| read_formula_value(cx, i, lines)).collect(), node.loc)
        }
        Kind::Map(_) => {
            cx.error(node.loc, Schema::FormulaMapping);
            FormulaValue::List(Vec::new(), node.loc)
        }
        Kind::Scalar { text, style } => {
            let runs = runs(lines, node.loc, *style, text);
            let placeholder = crate::formula::AstKind::Num(0.0).into();
            let mut formula = Formula { text: text.clone(), loc: node.loc, ast: placeholder, runs };
            match parse_formula(text) {
                Ok(ast) => formula.ast = ast,
                Err(e) => {
                    let at = match e {
                        crate::formula::FormulaError::TooDeep { at, .. } => {
                            formula.loc_of(crate::formula::Span { start: at, end: at + 1 })
                        }
                        _ => node.loc,
                    };
                    cx.push(Diagnostic::formula(at, e, text));
                }
            }
            FormulaValue::Expr(formula)
        }
    }
}

/// Where the runs of non-blank text of a scalar stand in the file, found by walking the file
/// from the scalar's start alongside its text (YAML folds line breaks and indentation into
/// spaces, so any blank run of one matches any blank run of the other). The walk stops at the
/// first character that differs (an escape sequence): later runs fall back to the scalar's start.
fn runs(lines: &[Vec<char>], start: Loc, style: Style, text: &str) -> Vec<(u32, u32, Loc)> {
    let (mut line, mut col) = (start.line as usize - 1, start.col as usize - 1);
    // yaml-rust2 marks a quoted scalar at its quote, a plain or block scalar at its text.
    if matches!(style, Style::SingleQuoted | Style::DoubleQuoted) {
        col += 1;
    }
    let at = |line: usize, col: usize| lines.get(line).map(|l| l.get(col).copied());
    let text: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    loop {
        while i < text.len() && text[i].is_whitespace() {
            i += 1;
        }
        // Blanks, line ends and the next line's indentation in the file.
        loop {
            match at(line, col) {
                Some(Some(c)) if c.is_whitespace() => col += 1,
                Some(None) if line + 1 < lines.len() => (line, col) = (line + 1, 0),
                _ => break,
            }
        }
        if i >= text.len() {
            return out;
        }
        let (first, loc) = (i, Loc { line: line as u32 + 1, col: col as u32 + 1 });
        while i < text.len() && !text[i].is_whitespace() {
            if at(line, col) != Some(Some(text[i])) {
                return out;
            }
            i += 1;
            col += 1;
        }
        out.push((first as u32, i as u32, loc));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs_of(source: &str) -> (Vec<(u32, u32, Loc)>, String) {
        let root = yaml::parse(source).unwrap();
        let Kind::Map(entries) = &root.kind else { panic!() };
        let (_, v) = &entries[0];
        let Kind::Scalar { text, style } = &v.kind else { panic!() };
        let lines: Vec<Vec<char>> = source.lines().map(|l| l.chars().collect()).collect();
        (runs(&lines, v.loc, *style, text), text.clone())
    }

    #[test]
    fn formula_positions_survive_quotes_and_folding() {
        let (r, _) = runs_of("f: \"a + lenght\"\n");
        assert_eq!(r.last(), Some(&(4, 10, Loc { line: 1, col: 9 })));
        let (r, text) = runs_of("f: >-\n  a +\n  lenght * b\n");
        assert_eq!(text, "a + lenght * b");
        assert_eq!(r[2], (4, 10, Loc { line: 3, col: 3 }));
        // A more indented line keeps its line break (YAML's folding rule): still found.
        let (r, text) = runs_of("f: >-\n  a +\n    lenght * b\n");
        assert_eq!(text, "a +\n  lenght * b");
        assert_eq!(r[2], (6, 12, Loc { line: 3, col: 5 }));
        let (r, _) = runs_of("f: a +\n  lenght\n");
        assert_eq!(r[2], (4, 10, Loc { line: 2, col: 3 }));
        // An escape stops the walk: what follows maps to the scalar's start.
        let (r, _) = runs_of("f: \"a\\u0020 b\"\n");
        assert!(r.len() <= 1);
    }
}

/// One joint's drive in an actuator overlay file: its name as the URDF writes it, the drive,
/// and where the name is.
#[derive(Debug, Clone)]
pub struct OverlayDrive {
    /// The joint's name.
    pub joint: String,
    /// Its drive, every value a number (a formula of numbers is evaluated).
    pub actuator: Actuator,
    /// Where the joint is named.
    pub loc: Loc,
}

/// Reads an actuator overlay (`leg-codegen import --actuators FILE.yaml`): a mapping from joint
/// names to `actuator` sections with the keys a spec's has (docs/spec.md, "Actuators"), for a
/// robot whose URDF carries no drives. Every problem is reported with its line and column.
pub fn parse_actuator_overlay(source: &str, path: &Path) -> Result<Vec<OverlayDrive>, Error> {
    let source = crate::source::without_bom(source);
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    let mut cx = Ctxt::default();
    let reader = Reader { params: &[], exprs: Default::default() };
    let mut out: Vec<OverlayDrive> = Vec::new();
    match &root.kind {
        Kind::Map(items) => {
            for (k, v) in items {
                let Some(joint) = k.as_scalar() else {
                    cx.error(k.loc, Schema::KeyNotPlain { what: "an actuator overlay".into() });
                    continue;
                };
                if let Some(first) = out.iter().find(|d| d.joint == joint) {
                    let (what, key, first) =
                        ("an actuator overlay".into(), joint.into(), Some(first.loc.line));
                    cx.error(k.loc, Schema::Duplicate { what, key, first });
                    continue;
                }
                let mut actuator = read_actuator(&mut cx, &reader, v, &format!("joint `{joint}`"));
                let number = |q: Quantity| Quantity::Number(q.value(&[], &reader.exprs.borrow()));
                actuator.gear_ratio = number(actuator.gear_ratio);
                (actuator.viscous, actuator.coulomb) = (number(actuator.viscous), number(actuator.coulomb));
                actuator.torque_constant = actuator.torque_constant.map(number);
                actuator.inertia = match actuator.inertia {
                    RotorInertia::None => RotorInertia::None,
                    RotorInertia::Rotor(q) => RotorInertia::Rotor(number(q)),
                    RotorInertia::Armature(q) => RotorInertia::Armature(number(q)),
                };
                if let CoulombLaw::Tanh(e) = actuator.coulomb_law {
                    actuator.coulomb_law = CoulombLaw::Tanh(number(e));
                }
                out.push(OverlayDrive { joint: joint.to_string(), actuator, loc: k.loc });
            }
        }
        _ => cx.error(
            root.loc,
            Schema::Kind {
                what: "an actuator overlay".into(),
                expected: "a mapping from joint names to actuator sections".into(),
                found: root.shape(),
            },
        ),
    }
    cx.finish(path)?;
    Ok(out)
}
