//! The built-in names every formula sees (docs/spec.md, "Built-in names"): views of the
//! kernel's inputs and of its [`Kinematics`], each with the input groups it depends on, so
//! that a spec output's signature follows from the names its formula mentions.

use super::Value;
use crate::interface::InputKey;
use crate::interface::{InputGroup, entry_names, group_len, group_name};
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::mechanics::kinematics::Kinematics;
use crate::spec::{Attitude, Base};
use std::collections::{BTreeSet, HashMap};

/// A name's value and the input groups it depends on.
#[derive(Debug, Clone)]
pub(crate) struct Binding {
    /// The value.
    pub value: Value,
    /// The groups it reads.
    pub groups: BTreeSet<InputGroup>,
}

/// The built-in names of a kernel, and the names it does not have with the reason.
#[derive(Debug, Default)]
pub(crate) struct Builtins {
    /// Name → binding.
    pub names: HashMap<String, Binding>,
    /// Names that exist for other bases or attitude forms, and why this kernel lacks them.
    pub unavailable: HashMap<String, String>,
}

impl Builtins {
    fn bind(&mut self, name: impl Into<String>, value: Value, groups: &[InputGroup]) {
        self.names.insert(name.into(), Binding { value, groups: groups.iter().copied().collect() });
    }

    fn missing(&mut self, name: impl Into<String>, reason: &str) {
        self.unavailable.insert(name.into(), reason.to_string());
    }
}

/// The input nodes of a group, in entry order.
fn nodes(g: &mut Graph, group: InputGroup, len: usize) -> Vec<NodeId> {
    (0..len).map(|i| g.input(InputKey::State(group, i as u8))).collect()
}

/// Binds every built-in name of a kernel with `n` joints on `base`.
pub(crate) fn builtins(g: &mut Graph, kin: &Kinematics, base: Base) -> Builtins {
    let n = kin.links.len();
    let mut b = Builtins::default();
    // The inputs of every group, under their vector and entry names.
    let euler = Base::Moving(Attitude::Euler321);
    for group in InputGroup::BUILT_IN {
        if !group.exists(base) {
            let reason = match base {
                Base::Fixed => "a fixed base has no body attitude or motion (body.base: fixed)".to_string(),
                Base::Moving(a) => format!(
                    "Euler-angle rates need body.attitude: euler_321; this kernel's attitude is `{}`",
                    a.name()
                ),
            };
            for name in
                entry_names(group, n, euler).into_iter().chain(group_name(group, euler).map(String::from))
            {
                b.missing(name, &reason);
            }
            continue;
        }
        let len = group_len(group, n, base);
        let v = nodes(g, group, len);
        for (name, &node) in entry_names(group, n, base).into_iter().zip(&v) {
            b.bind(name, Value::scalar(node), &[group]);
        }
        let value = match (group, base) {
            (InputGroup::Attitude, Base::Moving(Attitude::RotationMatrix)) => Value::matrix(3, 3, v),
            _ => Value::vector(v),
        };
        b.bind(group_name(group, base).unwrap_or_default(), value, &[group]);
    }
    // The attitude names of the other forms.
    for other in Attitude::ALL.into_iter().filter(|a| base != Base::Moving(*a)) {
        let reason = match base {
            Base::Moving(form) => {
                format!("this kernel's attitude is `{}`, not `{}` (body.attitude)", form.name(), other.name())
            }
            Base::Fixed => "a fixed base has no body attitude or motion (body.base: fixed)".to_string(),
        };
        {
            let other_base = Base::Moving(other);
            for name in entry_names(InputGroup::Attitude, n, other_base)
                .into_iter()
                .chain(group_name(InputGroup::Attitude, other_base).map(String::from))
            {
                if !b.names.contains_key(&name) {
                    b.missing(name, &reason);
                }
            }
        }
    }
    let attitude: &[InputGroup] = if matches!(base, Base::Moving(_)) { &[InputGroup::Attitude] } else { &[] };
    let body = &kin.body;
    b.bind("pi", Value::scalar(g.constant(std::f64::consts::PI)), &[]);
    b.bind("gravity", Value::scalar(body.gravity), &[]);
    b.bind("g_body", Value::vector(body.g_body.to_vec()), attitude);
    b.bind("X0", Value::vector(body.shoulder.to_vec()), &[]);
    match (body.a01, body.e3) {
        (Some(a01), Some(e3)) => {
            b.bind("A01", Value::matrix(3, 3, a01.to_vec()), attitude);
            b.bind("E3", Value::vector(e3.to_vec()), attitude);
        }
        _ => {
            let reason = "the `down` attitude form gives only gravity's direction (use g_body)";
            b.missing("A01", reason);
            b.missing("E3", reason);
        }
    }
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    for (k, name) in ["e01", "e02", "e03"].into_iter().enumerate() {
        let v = (0..3).map(|i| if i == k { one } else { zero }).collect();
        b.bind(name, Value::vector(v), &[]);
    }
    let q = [InputGroup::Q];
    for (idx, l) in kin.links.iter().enumerate() {
        let i = idx + 1;
        b.bind(format!("A{i}{}", i - 1), Value::matrix(3, 3, l.rotation.to_vec()), &q);
        if i > 1 {
            b.bind(format!("A{i}0"), Value::matrix(3, 3, l.to_link.to_vec()), &q);
        }
        for r in 0..3 {
            b.bind(format!("e{i}{}", r + 1), Value::vector(l.to_link[r * 3..r * 3 + 3].to_vec()), &q);
        }
        b.bind(format!("x{i}"), Value::vector(l.x.to_vec()), &q);
        b.bind(format!("xc{i}"), Value::vector(l.xc.to_vec()), &q);
        b.bind(format!("z{i}"), Value::vector(l.z.to_vec()), &q);
        b.bind(format!("Omega{i}"), Value::vector(l.omega.to_vec()), &[InputGroup::Q, InputGroup::Qd]);
        b.bind(format!("I{i}"), Value::matrix(3, 3, l.inertia.to_vec()), &[]);
        b.bind(format!("mass{i}"), Value::scalar(l.mass), &[]);
    }
    b
}
