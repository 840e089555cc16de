//! JSON-lines evaluation: one state per input line, one object of outputs per output line.
//!
//! Input fields (README, "JSON-lines evaluation"): `q`, `qd`, `qdd` (one number per joint),
//! `euler` ([φ, θ, ψ]), `omega0`, `alpha0`, `r0dd`, `fg` (body components); optional `tau`,
//! `euler_d`, `euler_dd` (default zero) and `fg_foot` (default: `fg` turned into foot-frame
//! components). Output: every output of the spec by name, plus `tau` (inverse dynamics), `H`
//! (mass matrix, nested rows) and `foot` (foot position) when the spec has them. A malformed
//! line is answered with `{"line": N, "error": "..."}` naming the field, and evaluation goes on.
//! Outputs that need a spec-declared input (such as the inverse-kinematics pieces) are left out:
//! a state line does not carry them.

use crate::ir::{Group, InputKey};
use crate::lower::{Params, Shape};
use crate::validate::check::Sample;
use crate::validate::reference::{Chain, State};
use crate::{Error, Spec};
use nalgebra::Vector3;
use serde_json::{Map, Value, json};
use std::io::{BufRead, Write};

/// One parsed request line.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Joint angles.
    pub q: Vec<f64>,
    /// Joint rates.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Joint torques (forward dynamics).
    pub tau: Vec<f64>,
    /// Euler angles.
    pub euler: [f64; 3],
    /// Euler-angle rates.
    pub euler_d: [f64; 3],
    /// Euler-angle accelerations.
    pub euler_dd: [f64; 3],
    /// Body angular velocity.
    pub omega0: [f64; 3],
    /// Body angular acceleration.
    pub alpha0: [f64; 3],
    /// Body centre-of-mass acceleration.
    pub r0dd: [f64; 3],
    /// Ground force, body components.
    pub fg: [f64; 3],
    /// Ground force, foot-frame components, if given.
    pub fg_foot: Option<[f64; 3]>,
}

fn numbers(obj: &Map<String, Value>, field: &str, len: usize, required: bool) -> Result<Vec<f64>, String> {
    let Some(v) = obj.get(field) else {
        return if required { Err(format!("field `{field}` is missing")) } else { Ok(vec![0.0; len]) };
    };
    let items = v.as_array().ok_or_else(|| format!("field `{field}` must be an array of {len} numbers"))?;
    if items.len() != len {
        return Err(format!("field `{field}` must have {len} numbers, found {}", items.len()));
    }
    items
        .iter()
        .map(|x| {
            x.as_f64()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("field `{field}` holds a non-number: {x}"))
        })
        .collect()
}

fn arr3(v: Vec<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// Parses one line for a leg with `dof` joints.
pub fn parse_request(line: &str, dof: usize) -> Result<Request, String> {
    let v: Value = serde_json::from_str(line).map_err(|e| format!("not JSON: {e}"))?;
    let obj = v.as_object().ok_or("a line must be a JSON object")?;
    const KNOWN: &[&str] = &[
        "q", "qd", "qdd", "tau", "euler", "euler_d", "euler_dd", "omega0", "alpha0", "r0dd", "fg", "fg_foot",
    ];
    if let Some(k) = obj.keys().find(|k| !KNOWN.contains(&k.as_str())) {
        return Err(format!(
            "unknown field `{k}`{}",
            crate::spec::read::suggestion(k, KNOWN.iter().copied())
        ));
    }
    Ok(Request {
        q: numbers(obj, "q", dof, true)?,
        qd: numbers(obj, "qd", dof, true)?,
        qdd: numbers(obj, "qdd", dof, true)?,
        tau: numbers(obj, "tau", dof, false)?,
        euler: arr3(numbers(obj, "euler", 3, true)?),
        euler_d: arr3(numbers(obj, "euler_d", 3, false)?),
        euler_dd: arr3(numbers(obj, "euler_dd", 3, false)?),
        omega0: arr3(numbers(obj, "omega0", 3, true)?),
        alpha0: arr3(numbers(obj, "alpha0", 3, true)?),
        r0dd: arr3(numbers(obj, "r0dd", 3, true)?),
        fg: arr3(numbers(obj, "fg", 3, true)?),
        fg_foot: if obj.contains_key("fg_foot") {
            Some(arr3(numbers(obj, "fg_foot", 3, true)?))
        } else {
            None
        },
    })
}

impl Request {
    /// The request as a [`Sample`], with F_G in foot components from the chain's foot frame.
    pub fn sample(&self, chain: &Chain) -> Sample {
        let state = State {
            q: self.q.clone(),
            qd: self.qd.clone(),
            qdd: self.qdd.clone(),
            euler: self.euler,
            omega0: self.omega0.into(),
            alpha0: self.alpha0.into(),
            r0dd: self.r0dd.into(),
            fg: self.fg.into(),
        };
        let foot = chain.kinematics(&self.q).frames.last().map(|f| f.transpose() * state.fg);
        let fg_foot = self.fg_foot.map(Vector3::from).or(foot).unwrap_or_else(Vector3::zeros);
        Sample { state, tau: self.tau.clone(), fg_foot, euler_d: self.euler_d, euler_dd: self.euler_dd }
    }
}

/// The JSON form of an output's entries.
pub fn shaped(shape: Shape, vals: &[f64]) -> Value {
    match shape {
        Shape::Scalar => json!(vals[0]),
        Shape::Vector(_) => json!(vals),
        Shape::Matrix(_, c) => Value::Array(vals.chunks(c).map(|r| json!(r)).collect()),
    }
}

/// Adds the short aliases `tau`, `H` and `foot` of the standard outputs.
pub fn add_aliases(out: &mut Map<String, Value>) {
    for (alias, name) in [("tau", "inverse_dynamics"), ("H", "mass_matrix"), ("foot", "foot_position")] {
        if let Some(v) = out.get(name).cloned() {
            out.insert(alias.into(), v);
        }
    }
}

/// Evaluates every line of `input` with the interpreter; returns the number of bad lines.
pub fn eval_stream(spec: &Spec, input: impl BufRead, mut output: impl Write) -> Result<usize, Error> {
    let mut model = crate::compile(spec, Params::Baked, crate::Form::Paper)?;
    let graph = &model.graph;
    let declared = |o: &crate::lower::Output| {
        graph.used_inputs(&o.value.nodes).iter().any(|k| matches!(k, InputKey::State(Group::Custom(_), _)))
    };
    let outputs: Vec<_> = model.outputs.iter().filter(|o| !declared(o)).cloned().collect();
    model.outputs = outputs;
    let chain = Chain::from_spec(spec);
    let roots: Vec<_> = model.outputs.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
    let io = |e: std::io::Error| Error::Io { path: "<stdin/stdout>".into(), source: e };
    let mut bad = 0;
    for (k, line) in input.lines().enumerate() {
        let line = line.map_err(io)?;
        if line.trim().is_empty() {
            continue;
        }
        let reply = match parse_request(&line, spec.dof()) {
            Ok(req) => {
                let x = req.sample(&chain);
                let vals = model.graph.eval(&roots, &|key| x.input(key).unwrap_or(0.0));
                let mut out = Map::new();
                let mut at = 0;
                for o in &model.outputs {
                    let n = o.value.nodes.len();
                    out.insert(o.name.clone(), shaped(o.value.shape, &vals[at..at + n]));
                    at += n;
                }
                add_aliases(&mut out);
                Value::Object(out)
            }
            Err(msg) => {
                bad += 1;
                json!({ "line": k + 1, "error": msg })
            }
        };
        writeln!(output, "{reply}").map_err(io)?;
    }
    Ok(bad)
}
