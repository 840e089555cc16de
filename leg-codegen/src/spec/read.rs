//! Reading a spec: the marked YAML tree into [`Spec`], formula text into [`Ast`].
//!
//! Every problem is recorded in a [`Ctxt`] and reading goes on, so that one run reports all of
//! a spec's errors, each with its line and column.

use crate::error::{Ctxt, Diagnostic, Error, Loc};
use crate::spec::yaml::{self, Kind, Node};
use crate::spec::*;
use std::collections::HashMap;
use std::path::Path;

/// Reads and parses a spec file.
pub fn load_spec(path: &Path) -> Result<Spec, Error> {
    let source =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    parse_spec(&source, path)
}

/// Parses spec text; `path` is used in messages only.
pub fn parse_spec(source: &str, path: &Path) -> Result<Spec, Error> {
    let root =
        yaml::parse(source).map_err(|d| Error::Spec { path: path.to_path_buf(), diagnostics: vec![d] })?;
    let mut cx = Ctxt::default();
    let spec = read_spec(&mut cx, &root, path);
    cx.finish(path)?;
    Ok(spec)
}

const TOP_KEYS: &[&str] =
    &["name", "description", "parameters", "body", "links", "inputs", "definitions", "outputs"];
const INPUT_KEYS: &[&str] = &["size", "doc"];
const PARAM_KEYS: &[&str] = &["value", "unit", "doc"];
const BODY_KEYS: &[&str] = &["gravity", "shoulder"];
const LINK_KEYS: &[&str] = &["name", "rotation", "axis", "tip", "com", "mass", "inertia", "spring", "limits"];
const SPRING_KEYS: &[&str] = &["stiffness", "rest_angle", "damping"];
const FORMULA_KEYS: &[&str] = &["value", "eq", "doc"];

/// The levenshtein distance, for "did you mean" suggestions.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The nearest candidate to `name`, if it is near enough to be a likely typo.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| {
            // Ties go to the longer common prefix: typos rarely hit the first letters.
            let prefix = name.chars().zip(c.chars()).take_while(|(a, b)| a == b).count();
            (distance(name, c), std::cmp::Reverse(prefix), c)
        })
        .filter(|(d, _, _)| *d <= limit)
        .min()
        .map(|(_, _, c)| c)
}

/// " (did you mean `x`?)" or nothing.
pub fn suggestion<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    nearest(name, candidates).map(|c| format!(" (did you mean `{c}`?)")).unwrap_or_default()
}

/// The entries of a mapping node, checking keys against `known` and for duplicates.
fn entries<'n>(cx: &mut Ctxt, node: &'n Node, what: &str, known: &[&str]) -> HashMap<&'n str, &'n Node> {
    let mut out = HashMap::new();
    let Kind::Map(items) = &node.kind else {
        cx.error(node.loc, format!("{what} must be a mapping, found a {}", node.shape()));
        return out;
    };
    for (k, v) in items {
        let Some(key) = k.as_scalar() else {
            cx.error(k.loc, format!("keys of {what} must be plain names"));
            continue;
        };
        if !known.contains(&key) {
            cx.error(
                k.loc,
                format!("unknown key `{key}` in {what}{}", suggestion(key, known.iter().copied())),
            );
            continue;
        }
        if out.insert(key, v).is_some() {
            cx.error(k.loc, format!("duplicate key `{key}` in {what}"));
        }
    }
    out
}

/// The entries of a mapping whose keys are user-chosen names, with duplicates reported.
fn named_entries<'n>(cx: &mut Ctxt, node: &'n Node, what: &str) -> Vec<(&'n str, &'n Node, &'n Node)> {
    let Kind::Map(items) = &node.kind else {
        cx.error(node.loc, format!("{what} must be a mapping of names, found a {}", node.shape()));
        return Vec::new();
    };
    let mut seen: HashMap<&str, Loc> = HashMap::new();
    let mut out = Vec::new();
    for (k, v) in items {
        let Some(name) = k.as_scalar() else {
            cx.error(k.loc, format!("names in {what} must be plain scalars"));
            continue;
        };
        if !is_identifier(name) {
            cx.error(k.loc, format!("`{name}` in {what} is not a valid name (letters, digits, `_`)"));
            continue;
        }
        if let Some(first) = seen.insert(name, k.loc) {
            cx.error(k.loc, format!("duplicate key `{name}` in {what} (first at line {})", first.line));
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

fn scalar_text<'n>(cx: &mut Ctxt, node: &'n Node, what: &str) -> Option<&'n str> {
    match node.as_scalar() {
        Some(t) => Some(t),
        None => {
            cx.error(node.loc, format!("{what} must be a scalar, found a {}", node.shape()));
            None
        }
    }
}

fn number(cx: &mut Ctxt, node: &Node, what: &str) -> Option<f64> {
    let text = scalar_text(cx, node, what)?;
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Some(v),
        Ok(_) => {
            cx.error(node.loc, format!("{what} is not finite: `{text}`"));
            None
        }
        Err(_) => {
            cx.error(node.loc, format!("{what} must be a number, found `{text}`"));
            None
        }
    }
}

fn list<'n>(cx: &mut Ctxt, node: &'n Node, what: &str, len: usize) -> Option<&'n [Node]> {
    match &node.kind {
        Kind::Seq(items) if items.len() == len => Some(items),
        Kind::Seq(items) => {
            cx.error(node.loc, format!("{what} must have {len} entries, found {}", items.len()));
            None
        }
        _ => {
            cx.error(node.loc, format!("{what} must be a list of {len}, found a {}", node.shape()));
            None
        }
    }
}

/// The stand-in for a quantity that is already reported as wrong: NaN, so that no rule fires on
/// it a second time (a spec with errors is never lowered).
const UNRESOLVED: Quantity = Quantity::Number(f64::NAN);

struct Reader<'a> {
    params: &'a [Parameter],
}

impl Reader<'_> {
    /// How a quantity reads in a message: `m2 = -1.5` or `-1.5`.
    fn describe(&self, node: &Node, q: &Quantity) -> String {
        let text = node.as_scalar().unwrap_or("").trim();
        let v = self.value(q);
        if matches!(q, Quantity::Param { .. }) { format!("`{text}` = {v}") } else { format!("{v}") }
    }

    fn positive(&self, cx: &mut Ctxt, node: &Node, q: &Quantity, what: &str, rule: &str) {
        if self.value(q) <= 0.0 {
            cx.error(node.loc, format!("{what}: {} is not positive ({rule})", self.describe(node, q)));
        }
    }

    fn non_negative(&self, cx: &mut Ctxt, node: &Node, q: &Quantity, what: &str, rule: &str) {
        if self.value(q) < 0.0 {
            cx.error(node.loc, format!("{what}: {} is negative ({rule})", self.describe(node, q)));
        }
    }

    fn value(&self, q: &Quantity) -> f64 {
        q.value(self.params)
    }

    fn quantity(&self, cx: &mut Ctxt, node: &Node, what: &str) -> Quantity {
        let Some(text) = scalar_text(cx, node, what) else {
            return UNRESOLVED;
        };
        let t = text.trim();
        if let Ok(v) = t.parse::<f64>() {
            if v.is_finite() {
                return Quantity::Number(v);
            }
            cx.error(node.loc, format!("{what} is not finite: `{t}`"));
            return UNRESOLVED;
        }
        let (negate, name) = match t.strip_prefix('-') {
            Some(rest) => (true, rest.trim()),
            None => (false, t),
        };
        match self.params.iter().position(|p| p.name == name) {
            Some(index) => Quantity::Param { index, negate },
            None => {
                let hint = suggestion(name, self.params.iter().map(|p| p.name.as_str()));
                cx.error(node.loc, format!("{what}: `{t}` is neither a number nor a parameter{hint}"));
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
            }
        } else {
            for (r, row) in items.iter().enumerate() {
                if let Some(cells) = list(cx, row, what, 3) {
                    for (c, cell) in cells.iter().enumerate() {
                        m[r][c] = self.quantity(cx, cell, what);
                    }
                }
            }
        }
        m
    }
}

/// The eigenvalues of a symmetric 3×3 matrix, ascending (the trigonometric method).
pub fn symmetric_eigenvalues(a: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let mut e = if p1 == 0.0 {
        [a[0][0], a[1][1], a[2][2]]
    } else {
        let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (a[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let big = q + 2.0 * p * phi.cos();
        let small = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [big, 3.0 * q - big - small, small]
    };
    e.sort_by(f64::total_cmp);
    e
}

/// An inertia tensor must be symmetric, positive semi-definite, and its principal moments must
/// satisfy the triangle inequality (no moment exceeds the sum of the other two).
fn check_inertia(cx: &mut Ctxt, node: &Node, reader: &Reader, inertia: &[[Quantity; 3]; 3], what: &str) {
    let m = inertia.map(|row| row.map(|q| reader.value(&q)));
    if m.iter().flatten().any(|v| v.is_nan()) {
        return;
    }
    let scale = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if (m[i][j] - m[j][i]).abs() > tol {
            let (a, b) = (m[i][j], m[j][i]);
            cx.error(
                node.loc,
                format!("{what} is not symmetric: I{}{} = {a} but I{}{} = {b}", i + 1, j + 1, j + 1, i + 1),
            );
            return;
        }
    }
    let [l1, l2, l3] = symmetric_eigenvalues(m);
    if l1 < -tol {
        cx.error(
            node.loc,
            format!(
                "{what} is not positive semi-definite: its principal moments are {l1:e}, {l2:e}, {l3:e} kg·m²"
            ),
        );
    } else if l3 > l1 + l2 + tol {
        cx.error(
            node.loc,
            format!("{what} violates the triangle inequality: the principal moment {l3:e} exceeds the sum of the others, {l1:e} + {l2:e} (no rigid body has such an inertia)"),
        );
    }
}

fn numbers3(cx: &mut Ctxt, node: &Node, what: &str) -> [f64; 3] {
    let mut v = [0.0; 3];
    if let Some(items) = list(cx, node, what, 3) {
        for (k, item) in items.iter().enumerate() {
            v[k] = number(cx, item, what).unwrap_or(0.0);
        }
    }
    v
}

fn read_spec(cx: &mut Ctxt, root: &Node, path: &Path) -> Spec {
    let top = entries(cx, root, "the spec", TOP_KEYS);
    let name = match top.get("name") {
        Some(n) => match scalar_text(cx, n, "`name`") {
            Some(t) if is_identifier(t) => t.to_string(),
            Some(t) => {
                cx.error(n.loc, format!("`name` must be a Rust identifier, found `{t}`"));
                String::new()
            }
            None => String::new(),
        },
        None => {
            cx.error(root.loc, "the spec has no `name`");
            String::new()
        }
    };
    let description = top.get("description").and_then(|n| n.as_scalar()).map(str::to_string);
    let parameters = top.get("parameters").map(|n| read_parameters(cx, n)).unwrap_or_default();
    let reader = Reader { params: &parameters };
    let body = match top.get("body") {
        Some(n) => {
            let b = entries(cx, n, "`body`", BODY_KEYS);
            let gravity = match b.get("gravity") {
                Some(g) => {
                    let q = reader.quantity(cx, g, "`body.gravity`");
                    let rule = "gravity acts along E3, which points down: g is not negative";
                    reader.non_negative(cx, g, &q, "`body.gravity`", rule);
                    q
                }
                None => {
                    cx.error(n.loc, "`body` has no `gravity`");
                    Quantity::Number(0.0)
                }
            };
            let shoulder = match b.get("shoulder") {
                Some(s) => reader.vector(cx, s, "`body.shoulder`"),
                None => {
                    cx.error(n.loc, "`body` has no `shoulder`");
                    [Quantity::Number(0.0), Quantity::Number(0.0), Quantity::Number(0.0)]
                }
            };
            Body { gravity, shoulder }
        }
        None => {
            cx.error(root.loc, "the spec has no `body`");
            Body {
                gravity: Quantity::Number(0.0),
                shoulder: [Quantity::Number(0.0), Quantity::Number(0.0), Quantity::Number(0.0)],
            }
        }
    };
    let links = match top.get("links") {
        Some(n) => read_links(cx, &reader, n),
        None => {
            cx.error(root.loc, "the spec has no `links`");
            Vec::new()
        }
    };
    let inputs = top.get("inputs").map(|n| read_inputs(cx, n)).unwrap_or_default();
    let definitions =
        top.get("definitions").map(|n| read_formulas(cx, n, "`definitions`")).unwrap_or_default();
    let outputs = top.get("outputs").map(|n| read_formulas(cx, n, "`outputs`")).unwrap_or_default();
    let mut first: HashMap<&str, Loc> = HashMap::new();
    let names = parameters.iter().map(|p| (p.name.as_str(), p.loc));
    let names = names.chain(inputs.iter().map(|i| (i.name.as_str(), i.loc)));
    let names = names.chain(definitions.iter().chain(&outputs).map(|d| (d.name.as_str(), d.loc)));
    for (n, loc) in names {
        if let Some(at) = first.insert(n, loc) {
            cx.error(loc, format!("`{n}` is defined twice (first at line {})", at.line));
        }
    }
    Spec {
        path: path.to_path_buf(),
        name,
        description,
        parameters,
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
                    Some(n) => number(cx, n, &what),
                    None => {
                        cx.error(v.loc, format!("{what} has no `value`"));
                        None
                    }
                };
                let text = |k: &str| e.get(k).and_then(|n| n.as_scalar()).map(str::to_string);
                (value, text("unit"), text("doc"))
            }
            _ => (number(cx, v, &what), None, None),
        };
        if let Some(value) = value {
            out.push(Parameter { name: name.to_string(), value, unit, doc, loc: key.loc });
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
            Some(s) => {
                cx.error(v.loc, format!("{what}: the size must be a whole number from 1 to 64, found {s}"))
            }
            None => {}
        }
    }
    out
}

fn read_links(cx: &mut Ctxt, reader: &Reader, node: &Node) -> Vec<Link> {
    let Kind::Seq(items) = &node.kind else {
        cx.error(node.loc, format!("`links` must be a list, found a {}", node.shape()));
        return Vec::new();
    };
    if items.is_empty() {
        cx.error(node.loc, "`links` is empty: a leg needs at least one joint");
    }
    if items.len() > 64 {
        cx.error(node.loc, format!("`links` has {} links: at most 64 are supported", items.len()));
        return Vec::new();
    }
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let what = format!("link {}", i + 1);
        let e = entries(cx, item, &what, LINK_KEYS);
        let mut need = |key: &str| {
            let n = e.get(key).copied();
            if n.is_none() {
                cx.error(item.loc, format!("{what} has no `{key}`"));
            }
            n
        };
        let (axis_n, tip_n, com_n, mass_n, inertia_n) =
            (need("axis"), need("tip"), need("com"), need("mass"), need("inertia"));
        let name = e.get("name").and_then(|n| n.as_scalar()).unwrap_or("").to_string();
        let rotation = match e.get("rotation") {
            Some(n) => read_rotation(cx, n, &format!("{what} `rotation`")),
            None => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        };
        let axis = axis_n.map(|n| read_axis(cx, n, &format!("{what} `axis`"))).unwrap_or([1.0, 0.0, 0.0]);
        let z = || Quantity::Number(0.0);
        let v3 = |cx: &mut Ctxt, n: Option<&Node>, key: &str| match n {
            Some(n) => reader.vector(cx, n, &format!("{what} `{key}`")),
            None => [z(), z(), z()],
        };
        let tip = v3(cx, tip_n, "tip");
        let com = v3(cx, com_n, "com");
        let mass = mass_n.map(|n| reader.quantity(cx, n, &format!("{what} `mass`"))).unwrap_or(z());
        let inertia = match inertia_n {
            Some(n) => reader.inertia(cx, n, &format!("{what} `inertia`")),
            None => [[z(), z(), z()], [z(), z(), z()], [z(), z(), z()]],
        };
        if let Some(n) = mass_n {
            reader.positive(cx, n, &mass, &format!("{what} `mass`"), "a mass must be positive");
        }
        if let Some(n) = inertia_n {
            check_inertia(cx, n, reader, &inertia, &format!("{what} `inertia`"));
        }
        let spring = e.get("spring").map(|n| {
            let what = format!("{what} `spring`");
            let s = entries(cx, n, &what, SPRING_KEYS);
            let mut q = |key: &str| match s.get(key) {
                Some(v) => reader.quantity(cx, v, &format!("{what} `{key}`")),
                None => {
                    cx.error(n.loc, format!("{what} has no `{key}`"));
                    z()
                }
            };
            let spring =
                Spring { stiffness: q("stiffness"), rest_angle: q("rest_angle"), damping: q("damping") };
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
        let limits = e.get("limits").map(|n| {
            let what = format!("{what} `limits`");
            let z = Quantity::Number(0.0);
            let Some(items) = list(cx, n, &what, 2) else { return [z, z] };
            let lim = [reader.quantity(cx, &items[0], &what), reader.quantity(cx, &items[1], &what)];
            let (lo, hi) = (reader.value(&lim[0]), reader.value(&lim[1]));
            if lo >= hi {
                cx.error(n.loc, format!("{what}: the lower limit {lo} must be below the upper limit {hi}"));
            }
            lim
        });
        out.push(Link { name, rotation, axis, tip, com, mass, inertia, spring, limits, loc: item.loc });
    }
    out
}

fn read_rotation(cx: &mut Ctxt, node: &Node, what: &str) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    if let Some(rows) = list(cx, node, what, 3) {
        for (r, row) in rows.iter().enumerate() {
            m[r] = numbers3(cx, row, what);
        }
    }
    // A_{i,i-1}(0) must be a proper rotation: orthonormal rows, determinant +1.
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
            worst = worst.max((dot - f64::from(u8::from(i == j))).abs());
        }
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if worst > 1e-9 || (det - 1.0).abs() > 1e-9 {
        cx.error(
            node.loc,
            format!("{what} is not a rotation matrix (orthonormality error {worst:.3e}, determinant {det})"),
        );
    }
    m
}

fn read_axis(cx: &mut Ctxt, node: &Node, what: &str) -> [f64; 3] {
    let a = numbers3(cx, node, what);
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if (n - 1.0).abs() > 1e-12 {
        cx.error(node.loc, format!("{what} must be a unit vector, its length is {n}"));
    }
    a
}

fn read_formulas(cx: &mut Ctxt, node: &Node, what: &str) -> Vec<Definition> {
    let mut out = Vec::new();
    for (name, key, v) in named_entries(cx, node, what) {
        let (value_node, eq, doc) = match &v.kind {
            Kind::Map(_) => {
                let e = entries(cx, v, &format!("`{name}`"), FORMULA_KEYS);
                let text = |k: &str| e.get(k).and_then(|n| n.as_scalar()).map(str::to_string);
                match e.get("value") {
                    Some(n) => (*n, text("eq"), text("doc")),
                    None => {
                        cx.error(v.loc, format!("`{name}` has no `value`"));
                        continue;
                    }
                }
            }
            _ => (v, None, None),
        };
        let value = read_formula_value(cx, value_node);
        out.push(Definition { name: name.to_string(), eq, doc, value, loc: key.loc });
    }
    out
}

fn read_formula_value(cx: &mut Ctxt, node: &Node) -> FormulaValue {
    match &node.kind {
        Kind::Seq(items) => {
            FormulaValue::List(items.iter().map(|i| read_formula_value(cx, i)).collect(), node.loc)
        }
        Kind::Map(_) => {
            cx.error(node.loc, "a formula must be a string or a list, found a mapping");
            FormulaValue::List(Vec::new(), node.loc)
        }
        Kind::Scalar { text, .. } => {
            let ast = match parse_formula(text) {
                Ok(ast) => ast,
                Err(msg) => {
                    cx.push(Diagnostic::new(node.loc, msg).in_formula(text));
                    Ast::Num(0.0)
                }
            };
            FormulaValue::Expr(Formula { text: text.clone(), loc: node.loc, ast })
        }
    }
}

/// Parses formula text (Rust expression syntax, through `syn`) into an [`Ast`].
pub fn parse_formula(text: &str) -> Result<Ast, String> {
    if text.trim().is_empty() {
        return Err("empty formula".into());
    }
    let expr: syn::Expr = syn::parse_str(text).map_err(|e| {
        let open = text.matches(['(', '[']).count();
        let close = text.matches([')', ']']).count();
        let hint = if open != close {
            " (unbalanced brackets: inside a YAML flow collection, `{ ... }` or `[ ... ]`, a comma ends the formula: quote formulas that hold commas)"
        } else {
            ""
        };
        format!("formula does not parse: {e}{hint}")
    })?;
    to_ast(&expr)
}

fn to_ast(e: &syn::Expr) -> Result<Ast, String> {
    use syn::Expr as E;
    Ok(match e {
        E::Lit(l) => Ast::Num(literal(&l.lit)?),
        E::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
            Ast::Var(p.path.get_ident().map(|i| i.to_string()).unwrap_or_default())
        }
        E::Paren(p) => to_ast(&p.expr)?,
        E::Group(g) => to_ast(&g.expr)?,
        E::Unary(u) => match u.op {
            syn::UnOp::Neg(_) => Ast::Neg(Box::new(to_ast(&u.expr)?)),
            _ => return Err("only unary minus is allowed".into()),
        },
        E::Binary(b) => {
            let op = match b.op {
                syn::BinOp::Add(_) => BinOp::Add,
                syn::BinOp::Sub(_) => BinOp::Sub,
                syn::BinOp::Mul(_) => BinOp::Mul,
                syn::BinOp::Div(_) => BinOp::Div,
                _ => return Err("operator not allowed: formulas use + - * /".into()),
            };
            Ast::Bin(op, Box::new(to_ast(&b.left)?), Box::new(to_ast(&b.right)?))
        }
        E::Call(c) => {
            let E::Path(p) = &*c.func else {
                return Err("only named functions can be called".into());
            };
            let Some(name) = p.path.get_ident() else {
                return Err("only named functions can be called".into());
            };
            let args = c.args.iter().map(to_ast).collect::<Result<_, _>>()?;
            Ast::Call(name.to_string(), args)
        }
        E::MethodCall(m) => {
            let mut args = vec![to_ast(&m.receiver)?];
            for a in &m.args {
                args.push(to_ast(a)?);
            }
            Ast::Call(m.method.to_string(), args)
        }
        E::Array(a) => Ast::List(a.elems.iter().map(to_ast).collect::<Result<_, _>>()?),
        _ => {
            return Err("unsupported syntax: formulas use numbers, names, + - * /, calls and [lists]".into());
        }
    })
}

fn literal(l: &syn::Lit) -> Result<f64, String> {
    let v = match l {
        syn::Lit::Int(i) if i.suffix().is_empty() => {
            i.base10_digits().parse::<f64>().map_err(|e| e.to_string())?
        }
        syn::Lit::Float(f) if f.suffix().is_empty() => {
            f.base10_digits().parse::<f64>().map_err(|e| e.to_string())?
        }
        _ => return Err("only plain number literals are allowed (no suffix, no strings)".into()),
    };
    if !v.is_finite() {
        return Err(format!("constant `{}` is not finite", quote::quote!(#l)));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formulas_parse_as_rust_expressions() {
        let a = parse_formula("-(x_C2 * S2).powi(2) + cross(a, [1, 2.5, 0])").unwrap();
        let Ast::Bin(BinOp::Add, l, r) = a else { panic!() };
        assert!(matches!(*l, Ast::Neg(_)));
        assert!(matches!(*r, Ast::Call(ref n, ref args) if n == "cross" && args.len() == 2));
    }

    #[test]
    fn bad_formulas_are_errors() {
        assert!(parse_formula("a +").is_err());
        assert!(parse_formula("a % b").unwrap_err().contains("not allowed"));
        assert!(parse_formula("1e999").unwrap_err().contains("not finite"));
        assert!(parse_formula("x[0]").unwrap_err().contains("unsupported"));
    }

    #[test]
    fn suggestions_find_typos() {
        assert_eq!(nearest("inertai", LINK_KEYS.iter().copied()), Some("inertia"));
        assert_eq!(nearest("zzzzzz", LINK_KEYS.iter().copied()), None);
    }
}
