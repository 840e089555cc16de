//! The one spec writer: a [`Spec`] as YAML text that [`super::read`] reads back to the same
//! spec, with comments a caller attaches (the URDF import's record of where each value came
//! from). Every number is written as the shortest text that reads back as the same f64, every
//! name and text as a quoted YAML string, every comment on lines of its own with line breaks
//! and control characters escaped: nothing a name or comment holds can become a key.

use super::*;
use std::fmt::Write as _;

/// How the joints are placed in the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// `body.shoulder` and each link's `tip` (the paper's way).
    Tips,
    /// Each link's `origin: { xyz, rpy }` in the previous link's frame, the last link's `tip` the
    /// foot (URDF's way).
    Origins,
}

/// Comments to write beside a spec's entries, each a line of text.
#[derive(Debug, Clone, Default)]
pub struct Notes {
    /// Before everything.
    pub header: Vec<String>,
    /// Per link: before the link's entry.
    pub links: Vec<Vec<String>>,
    /// Per link: before a key of the link's entry (`mass`, `tip`, ...), by key.
    pub keys: Vec<Vec<(&'static str, Vec<String>)>>,
}

/// A comment line: `# text`, with line breaks and other control characters escaped.
fn comment(out: &mut String, indent: &str, text: &str) {
    let _ = writeln!(out, "{indent}# {}", escape_controls(text));
}

fn escape_controls(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect()
}

/// A YAML double-quoted string of `s`, which the reader reads back as `s`.
pub fn quoted(s: &str) -> String {
    let mut q = String::with_capacity(s.len() + 2);
    q.push('"');
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            '\n' => q.push_str("\\n"),
            '\t' => q.push_str("\\t"),
            '\r' => q.push_str("\\r"),
            c if c.is_control() || c == '\u{feff}' => {
                let _ = write!(q, "\\u{:04x}", c as u32);
            }
            c => q.push(c),
        }
    }
    q.push('"');
    q
}

/// The shortest text that reads back as the same f64 (`{:?}`), without a sign on zero.
pub fn number(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v:?}")
}

impl Spec {
    /// A quantity as the reader takes it: a number, a (negated) parameter, or a quoted formula.
    fn quantity_text(&self, q: &Quantity) -> String {
        match *q {
            Quantity::Number(v) => number(v),
            Quantity::Param { index, negate } => {
                let name = self.parameters.get(index).map_or("", |p| p.name.as_str());
                if negate { format!("-{name}") } else { name.to_string() }
            }
            Quantity::Expr(i) => {
                quoted(&self.expressions.get(i as usize).map(|a| a.to_string()).unwrap_or_default())
            }
        }
    }

    /// An `actuator` section's entries, each written only where it is not the default.
    fn actuator_text(&self, a: &Actuator) -> String {
        let mut e: Vec<String> = Vec::new();
        let q = |key: &str, v: &Quantity| format!("{key}: {}", self.quantity_text(v));
        if a.gear_ratio != Quantity::Number(1.0) {
            e.push(q("gear_ratio", &a.gear_ratio));
        }
        match &a.inertia {
            RotorInertia::None => {}
            RotorInertia::Rotor(v) => e.push(q("rotor_inertia", v)),
            RotorInertia::Armature(v) => e.push(q("armature", v)),
        }
        if let Some([x, y, z]) = a.rotor_axis {
            e.push(format!("rotor_axis: [{}, {}, {}]", number(x), number(y), number(z)));
        }
        if a.rotor_model == RotorModel::Full {
            e.push("rotor_model: full".into());
        }
        for (key, v) in [("viscous", &a.viscous), ("coulomb", &a.coulomb)] {
            if *v != Quantity::Number(0.0) {
                e.push(q(key, v));
            }
        }
        if let CoulombLaw::Tanh(eps) = &a.coulomb_law {
            e.push("coulomb_law: tanh".into());
            e.push(q("coulomb_epsilon", eps));
        }
        if let Some(kt) = &a.torque_constant {
            e.push(q("torque_constant", kt));
        }
        e.join(", ")
    }

    fn vector_text(&self, v: &[Quantity; 3]) -> String {
        format!(
            "[{}, {}, {}]",
            self.quantity_text(&v[0]),
            self.quantity_text(&v[1]),
            self.quantity_text(&v[2])
        )
    }

    /// The spec as YAML, joints placed as `placement` says, with `notes` as comments.
    pub fn to_yaml(&self, placement: Placement, notes: &Notes) -> String {
        let mut o = String::new();
        for line in &notes.header {
            comment(&mut o, "", line);
        }
        let _ = writeln!(o, "name: {}", self.name);
        if let Some(d) = &self.description {
            let _ = writeln!(o, "description: {}", quoted(d));
        }
        if !self.parameters.is_empty() {
            let _ = writeln!(o, "\nparameters:");
            for p in &self.parameters {
                let _ = write!(o, "  {}: {{ value: {}", p.name, number(p.value));
                if let Some(u) = &p.unit {
                    let _ = write!(o, ", unit: {}", quoted(u));
                }
                if let Some(d) = &p.doc {
                    let _ = write!(o, ", doc: {}", quoted(d));
                }
                let _ = writeln!(o, " }}");
            }
        }
        let _ = writeln!(o, "\nbody:");
        match &self.body.gravity {
            Gravity::Down(g) => {
                let _ = writeln!(o, "  gravity: {}", self.quantity_text(g));
            }
            Gravity::Vector(v) => {
                let _ = writeln!(o, "  gravity: {}", self.vector_text(v));
            }
        }
        // A link whose rotation is an `rpy` is placed by its origin (the reader takes `rpy` there
        // only); the others as `placement` prefers.
        let by_origin: Vec<bool> = self
            .links
            .iter()
            .map(|l| placement == Placement::Origins || matches!(l.rotation, Rotation::Rpy(_)))
            .collect();
        if !by_origin.first().copied().unwrap_or(false) {
            let _ = writeln!(o, "  shoulder: {}", self.vector_text(&self.body.shoulder));
        }
        match self.body.base {
            Base::Fixed => {
                let _ = writeln!(o, "  base: fixed");
            }
            Base::Moving(a) => {
                let _ = writeln!(o, "  base: moving");
                if a != Attitude::default() {
                    let _ = writeln!(o, "  attitude: {}", a.name());
                }
            }
        }
        let _ = writeln!(o, "\nlinks:");
        let empty = Vec::new();
        for (i, l) in self.links.iter().enumerate() {
            let keys = notes.keys.get(i).unwrap_or(&empty);
            let before = |o: &mut String, key: &str| {
                for (_, lines) in keys.iter().filter(|(k, _)| *k == key) {
                    lines.iter().for_each(|line| comment(o, "    ", line));
                }
            };
            for line in notes.links.get(i).into_iter().flatten() {
                comment(&mut o, "  ", line);
            }
            let _ = writeln!(o, "  - name: {}", quoted(&l.name));
            let placed_by = if i == 0 { &self.body.shoulder } else { &self.links[i - 1].tip };
            let matrix = |o: &mut String, m: &[[f64; 3]; 3]| {
                let _ = writeln!(o, "    rotation:");
                for row in m {
                    let _ =
                        writeln!(o, "      - [{}, {}, {}]", number(row[0]), number(row[1]), number(row[2]));
                }
            };
            before(&mut o, "origin");
            match (by_origin[i], &l.rotation) {
                (_, Rotation::Rpy(rpy)) => {
                    let (xyz, rpy) = (self.vector_text(placed_by), self.vector_text(rpy));
                    let _ = writeln!(o, "    origin: {{ xyz: {xyz}, rpy: {rpy} }}");
                }
                (true, Rotation::Matrix(m)) => {
                    let _ = writeln!(o, "    origin: {{ xyz: {} }}", self.vector_text(placed_by));
                    matrix(&mut o, m);
                }
                (false, Rotation::Matrix(m)) => matrix(&mut o, m),
            }
            before(&mut o, "axis");
            let _ = writeln!(
                o,
                "    axis: [{}, {}, {}]",
                number(l.axis[0]),
                number(l.axis[1]),
                number(l.axis[2])
            );
            if !by_origin.get(i + 1).copied().unwrap_or(false) {
                before(&mut o, "tip");
                let _ = writeln!(o, "    tip: {}", self.vector_text(&l.tip));
            }
            before(&mut o, "mass");
            let _ = writeln!(o, "    mass: {}", self.quantity_text(&l.mass));
            before(&mut o, "com");
            let _ = writeln!(o, "    com: {}", self.vector_text(&l.com));
            before(&mut o, "inertia");
            let _ = writeln!(o, "    inertia:");
            for row in &l.inertia {
                let _ = writeln!(o, "      - {}", self.vector_text(row));
            }
            if let Some(why) = &l.inertia_accepted {
                let _ = writeln!(o, "    inertia_accepted: {}", quoted(why));
            }
            if let Some(s) = &l.spring {
                let _ = writeln!(
                    o,
                    "    spring: {{ stiffness: {}, rest_angle: {}, damping: {} }}",
                    self.quantity_text(&s.stiffness),
                    self.quantity_text(&s.rest_angle),
                    self.quantity_text(&s.damping)
                );
            }
            if let Some(a) = &l.actuator {
                let _ = writeln!(o, "    actuator: {{ {} }}", self.actuator_text(a));
            }
            if let Some([lo, hi]) = &l.limits {
                before(&mut o, "limits");
                let _ = writeln!(o, "    limits: [{}, {}]", self.quantity_text(lo), self.quantity_text(hi));
            }
            before(&mut o, "end");
        }
        if !self.inputs.is_empty() {
            let _ = writeln!(o, "\ninputs:");
            for d in &self.inputs {
                let _ = write!(o, "  {}: {{ size: {}", d.name, d.size);
                if let Some(doc) = &d.doc {
                    let _ = write!(o, ", doc: {}", quoted(doc));
                }
                let _ = writeln!(o, " }}");
            }
        }
        for (title, list) in [("definitions", &self.definitions), ("outputs", &self.outputs)] {
            if list.is_empty() {
                continue;
            }
            let _ = writeln!(o, "\n{title}:");
            for d in list {
                let _ = write!(o, "  {}: {{ value: {}", d.name, formula_value(&d.value));
                for (key, text) in [("eq", &d.eq), ("doc", &d.doc), ("unchecked", &d.unchecked)] {
                    if let Some(t) = text {
                        let _ = write!(o, ", {key}: {}", quoted(t));
                    }
                }
                let _ = writeln!(o, " }}");
            }
        }
        o
    }
}

/// `source` with each scalar that starts at an edit's place replaced by its text: the one
/// located edit of a spec's own file (identification writes new parameter values into the
/// user's spec this way, keeping everything else, comments included). A scalar ends at a
/// blank, a `,`, a `}`, a `]`, a `#` or the line's end.
pub fn edit_scalars(source: &str, edits: &[(crate::error::Loc, String)]) -> String {
    let mut lines: Vec<String> = source.lines().map(String::from).collect();
    let mut sorted: Vec<&(crate::error::Loc, String)> = edits.iter().collect();
    // Right to left within a line, so that earlier columns stay where they are.
    sorted.sort_by_key(|e| std::cmp::Reverse(e.0));
    for (at, text) in sorted {
        let Some(line) = lines.get_mut((at.line as usize).wrapping_sub(1)) else { continue };
        let Some((from, _)) = line.char_indices().nth((at.col as usize).saturating_sub(1)) else { continue };
        let len = line[from..].find([' ', ',', '}', ']', '#', '"', '\'']).unwrap_or(line.len() - from);
        line.replace_range(from..from + len, text);
    }
    let mut text = lines.join("\n");
    text.push('\n');
    text
}

/// A formula value in flow style: a quoted formula, or a list of them.
fn formula_value(v: &FormulaValue) -> String {
    match v {
        FormulaValue::Expr(f) => quoted(&f.text),
        FormulaValue::List(items, _) => {
            format!("[{}]", items.iter().map(formula_value).collect::<Vec<_>>().join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_comments_cannot_inject_keys() {
        assert_eq!(quoted("a\"b\\c\nspring: {}"), "\"a\\\"b\\\\c\\nspring: {}\"");
        let mut o = String::new();
        comment(&mut o, "  ", "joint `x\nspring: { stiffness: 1 }`");
        assert_eq!(o.lines().count(), 1, "{o}");
        assert_eq!(number(-0.0), "0.0");
        // UR5's rpy is a rounding of π/2, not π/2: it is written as it is.
        #[allow(clippy::approx_constant)]
        let ur5 = 1.57079632679;
        assert_eq!(number(ur5), "1.57079632679");
    }
}
