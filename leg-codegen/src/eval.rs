//! JSON-lines evaluation: one state per input line, one object of outputs per output line.
//!
//! The fields a line may carry are the kernel's declared inputs (README, "JSON-lines
//! evaluation"): `q`, `qd`, `qdd`, `tau` (one number per joint); the attitude in the kernel's
//! form (`euler` [φ, θ, ψ], `quaternion` [w, x, y, z], `rotation` (3 rows, body → world) or
//! `down`), `euler_d`, `euler_dd`, `omega0`, `alpha0`, `r0dd`, `fg`, `fg_foot` (3 numbers each,
//! body components but `fg_foot`); the spec's declared inputs by name. A line must give the
//! fields the selected outputs read, except `tau`, `euler_d`, `euler_dd` (zero when absent) and
//! `fg_foot` (from `fg` in foot-frame components). The answer holds every selected output by
//! name, plus `tau` (inverse dynamics), `H` (the mass matrix) and `foot` (the foot position)
//! when selected. Every input line is answered by one output line, in order: a malformed line
//! (not UTF-8, longer than [`MAX_LINE`], blank, not a JSON object, a duplicate or unknown
//! field, a value of the wrong kind, an attitude that is not a rotation) or a state whose
//! outputs are not finite is answered with `{"line": N, "error": "..."}` naming the field, and
//! evaluation goes on.

use crate::error::nearest;
use crate::interface::{InputGroup, group_len, group_name};
use crate::lower::{Model, Shape};
use crate::problem::{Data, DataProblem};
use crate::state::{AttitudeValue, State};
use crate::validate::check::evaluate;
use crate::validate::reference::Chain;
use crate::{Base, Error, Form, Options, ParamMode, Spec};
use nalgebra::{Matrix3, Vector3};
use serde_json::{Map, Value, json};
use std::collections::BTreeSet;
use std::io::{BufRead, Write};

/// A kernel ready to answer JSON lines: its outputs, the ones selected, and the fields they read.
#[derive(Debug, Clone)]
pub struct Evaluator {
    model: Model,
    /// In the paper form, the derived kernel for the standard outputs the spec does not write
    /// (the derivatives, the regressor), with its selected outputs.
    derived: Option<(Model, Vec<usize>)>,
    chain: Chain,
    /// Indices of the selected outputs.
    selected: Vec<usize>,
    /// The groups the selected outputs read.
    required: BTreeSet<InputGroup>,
}

/// The groups a line may leave out, with their default.
fn defaulted(g: InputGroup) -> bool {
    matches!(g, InputGroup::Tau | InputGroup::EulerD | InputGroup::EulerDd | InputGroup::FgFoot)
}

/// Whether `eval` answers `o` unasked: not a group (it repeats its members), not an output
/// that needs a declared input.
fn answered_by_default(o: &crate::lower::Output) -> bool {
    o.group.is_none() && !o.args.iter().any(|a| matches!(a, crate::interface::Arg::Declared(_)))
}

impl Evaluator {
    /// The interpreter of the kernel of `spec` that `kernel` describes (its form and base; with
    /// baked parameters), answering `outputs` (all outputs that need no declared input when
    /// `None`). In the paper form, the standard outputs the spec does not write come from the
    /// derived form.
    pub fn new(spec: &Spec, kernel: &Options, outputs: Option<&[String]>) -> Result<Evaluator, Error> {
        let on = |form| Options { params: ParamMode::Baked, form, ..kernel.clone() };
        let model = crate::compile(spec, &on(kernel.form))?;
        let derived = match kernel.form {
            Form::Paper => Some(crate::compile(spec, &on(Form::Derived))?),
            Form::Derived => None,
        };
        // The derived kernel's standard outputs the paper form lacks.
        let extra: Vec<usize> = derived.as_ref().map_or_else(Vec::new, |d| {
            (0..d.outputs.len())
                .filter(|&j| d.outputs[j].standard.is_some() && model.output(&d.outputs[j].name).is_none())
                .collect()
        });
        let extra_named = |n: &str| {
            let d = derived.as_ref()?;
            extra.iter().copied().find(|&j| d.outputs[j].name == n)
        };
        let (selected, more): (Vec<usize>, Vec<usize>) = match outputs {
            Some(names) => {
                let (mut own, mut more) = (Vec::new(), Vec::new());
                for n in names {
                    if let Some(i) = model.outputs.iter().position(|o| &o.name == n) {
                        own.push(i);
                    } else if let Some(j) = extra_named(n) {
                        more.push(j);
                    } else {
                        let own_names = model.outputs.iter().map(|o| o.name.clone());
                        let extra_names =
                            derived.iter().flat_map(|d| extra.iter().map(|&j| d.outputs[j].name.clone()));
                        let available = own_names.chain(extra_names).collect();
                        return Err(Error::UnknownOutput { name: n.clone(), available });
                    }
                }
                (own, more)
            }
            None => {
                let own =
                    (0..model.outputs.len()).filter(|&i| answered_by_default(&model.outputs[i])).collect();
                let more = match &derived {
                    Some(d) => {
                        extra.iter().copied().filter(|&j| answered_by_default(&d.outputs[j])).collect()
                    }
                    None => Vec::new(),
                };
                (own, more)
            }
        };
        let derived = derived.map(|d| (d, more));
        let mut required: BTreeSet<InputGroup> =
            selected.iter().flat_map(|&i| model.outputs[i].args.iter().flat_map(|a| a.groups())).collect();
        if let Some((d, more)) = &derived {
            required.extend(more.iter().flat_map(|&j| d.outputs[j].args.iter().flat_map(|a| a.groups())));
        }
        if required.contains(&InputGroup::FgFoot) {
            // The default F_G turns `fg` into foot components at `q`.
            required.insert(InputGroup::Q);
        }
        Ok(Evaluator { chain: Chain::from_spec(spec), model, derived, selected, required })
    }

    /// The compiled kernel it evaluates.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The kernel's base.
    fn base(&self) -> Base {
        self.model.kernel.base
    }

    /// The JSON field of a group.
    fn field(&self, g: InputGroup) -> String {
        match g {
            InputGroup::Declared(i) => self.model.kernel.inputs[i as usize].name.clone(),
            g => group_name(g, self.base()).unwrap_or_default().to_string(),
        }
    }

    /// Every field this kernel knows.
    fn groups(&self) -> Vec<InputGroup> {
        let declared = (0..self.model.kernel.inputs.len()).map(|i| InputGroup::Declared(i as u16));
        InputGroup::BUILT_IN.into_iter().filter(|g| g.exists(self.base())).chain(declared).collect()
    }

    /// Parses one line into a state.
    pub fn parse(&self, line: &str) -> Result<State, DataProblem> {
        let obj = object(line)?;
        self.state(&obj)
    }

    /// The state a line's fields give.
    pub fn state(&self, obj: &Map<String, Value>) -> Result<State, DataProblem> {
        let groups = self.groups();
        let fields: Vec<String> = groups.iter().map(|&g| self.field(g)).collect();
        // `t`, a log's time stamp, is not an input of any kernel.
        if let Some(t) = obj.get("t").filter(|t| !t.as_f64().is_some_and(f64::is_finite)) {
            return Err(Data::TimeStamp { found: brief(t) }.of("t"));
        }
        if let Some(k) = obj.keys().find(|k| !fields.contains(k) && k.as_str() != "t") {
            let forms = crate::Attitude::ALL
                .map(|a| group_name(InputGroup::Attitude, Base::Moving(a)).unwrap_or_default());
            let kind = match self.base() {
                Base::Moving(_) if forms.contains(&k.as_str()) => {
                    Data::OtherAttitude { takes: self.field(InputGroup::Attitude) }
                }
                Base::Fixed
                    if forms.contains(&k.as_str())
                        || ["omega0", "alpha0", "r0dd", "euler_d", "euler_dd"].contains(&k.as_str()) =>
                {
                    Data::FixedBody
                }
                _ => Data::Unknown {
                    suggestion: nearest(k, fields.iter().map(String::as_str)).map(str::to_string),
                },
            };
            return Err(kind.of(k.as_str()));
        }
        let n = self.model.kernel.dof;
        let mut s = State::zero(n, self.base());
        let mut fg_foot_given = false;
        for (&g, field) in groups.iter().zip(&fields) {
            let len = match g {
                InputGroup::Declared(i) => self.model.kernel.inputs[i as usize].size,
                g => group_len(g, n, self.base()),
            };
            let values = match obj.get(field) {
                Some(v) => numbers(field, v, g, len, self.base())?,
                None if self.required.contains(&g) && !defaulted(g) => {
                    return Err(Data::Missing.of(field.as_str()));
                }
                None => continue,
            };
            let three = || [values[0], values[1], values[2]];
            match g {
                InputGroup::Q => s.q = values,
                InputGroup::Qd => s.qd = values,
                InputGroup::Qdd => s.qdd = values,
                InputGroup::Tau => s.tau = values,
                InputGroup::Attitude => {
                    attitude_valid(&values, self.base()).map_err(|e| e.of(field.as_str()))?;
                    s.attitude = match self.base() {
                        Base::Moving(crate::Attitude::Euler321) => AttitudeValue::Euler(three()),
                        Base::Moving(crate::Attitude::Quaternion) => {
                            AttitudeValue::Quaternion([values[0], values[1], values[2], values[3]])
                        }
                        Base::Moving(crate::Attitude::RotationMatrix) => {
                            AttitudeValue::Matrix(std::array::from_fn(|r| {
                                std::array::from_fn(|c| values[r * 3 + c])
                            }))
                        }
                        Base::Moving(crate::Attitude::Down) => AttitudeValue::Down(three()),
                        Base::Fixed => AttitudeValue::Fixed,
                    }
                }
                InputGroup::EulerD => s.euler_d = three(),
                InputGroup::EulerDd => s.euler_dd = three(),
                InputGroup::Omega0 => s.omega0 = three(),
                InputGroup::Alpha0 => s.alpha0 = three(),
                InputGroup::R0dd => s.r0dd = three(),
                InputGroup::Fg => s.fg = three(),
                InputGroup::FgFoot => {
                    s.fg_foot = three();
                    fg_foot_given = true;
                }
                InputGroup::Declared(i) => {
                    s.declared.resize(i as usize + 1, Vec::new());
                    s.declared[i as usize] = values;
                }
                // A leg kernel's arguments carry no vehicle input.
                InputGroup::V0 | InputGroup::V0d | InputGroup::Contact(_) | InputGroup::Stance(_) => {}
            }
        }
        if !fg_foot_given {
            let foot = self.chain.kinematics(&s.q).frames.last().copied().unwrap_or_else(Matrix3::identity);
            s.fg_foot = (foot.transpose() * Vector3::from(s.fg)).into();
        }
        Ok(s)
    }

    /// The answer to one state: every selected output by name, and the aliases; an error
    /// naming the first output that is not finite (JSON has no ∞ or NaN, and such a value
    /// means the state is outside what f64 can compute, not an answer).
    pub fn answer(&self, s: &State) -> Result<Map<String, Value>, DataProblem> {
        let mut out = Map::new();
        let vals = evaluate(&self.model, s);
        let own = self.selected.iter().map(|&i| (&self.model.outputs[i], &vals[i]));
        let extra_vals;
        let extra: Vec<(&crate::lower::Output, &Vec<f64>)> = match &self.derived {
            Some((d, more)) if !more.is_empty() => {
                extra_vals = evaluate(d, s);
                more.iter().map(|&j| (&d.outputs[j], &extra_vals[j])).collect()
            }
            _ => Vec::new(),
        };
        for (o, v) in own.chain(extra) {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(Data::NotFinite { output: o.name.clone(), value }.into());
            }
            out.insert(o.name.clone(), shaped(o.value.shape, v));
        }
        add_aliases(&mut out);
        Ok(out)
    }
}

/// A JSON value in a message, cut short.
fn brief(v: &Value) -> String {
    let text = v.to_string();
    if text.chars().count() > 60 { format!("{}…", text.chars().take(60).collect::<String>()) } else { text }
}

/// The largest departure from a rotation `eval` and `identify` accept in an attitude: far above
/// the rounding of a normalised f64 quaternion or matrix, far below a real error.
pub const ATTITUDE_TOLERANCE: f64 = 1e-6;

/// A quaternion must have unit length, a matrix be a proper rotation, a gravity direction be a
/// unit vector (to [`ATTITUDE_TOLERANCE`]): the kernels take them as they are.
fn attitude_valid(v: &[f64], base: Base) -> Result<(), Data> {
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let tolerance = ATTITUDE_TOLERANCE;
    match base {
        Base::Moving(crate::Attitude::Quaternion) | Base::Moving(crate::Attitude::Down)
            if (norm(v) - 1.0).abs() > tolerance =>
        {
            Err(Data::NotUnit { length: norm(v), tolerance })
        }
        Base::Moving(crate::Attitude::RotationMatrix) => {
            let m = Matrix3::from_row_slice(v);
            let worst = (m * m.transpose() - Matrix3::identity()).amax();
            if worst > tolerance || m.determinant() < 0.0 {
                return Err(Data::NotRotation { worst, det: m.determinant(), tolerance });
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// A line's JSON object; a key given twice is an error (JSON leaves it to the reader, and
/// taking either value silently would answer for a state the line may not mean).
pub fn object(line: &str) -> Result<Map<String, Value>, DataProblem> {
    use serde::de::{Deserializer as _, Error as _, MapAccess, Visitor};
    /// Records the key given twice, which ends the parse.
    struct Strict<'a>(&'a mut Option<String>);
    impl<'de> Visitor<'de> for Strict<'_> {
        type Value = Map<String, Value>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a JSON object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = Map::new();
            while let Some(key) = map.next_key::<String>()? {
                if out.contains_key(&key) {
                    *self.0 = Some(key);
                    return Err(A::Error::custom("a field given twice"));
                }
                let value: Value = map.next_value()?;
                out.insert(key, value);
            }
            Ok(out)
        }
    }
    // serde_json places errors "at line 1 column N" of the one line it was given.
    let not_json =
        |e: serde_json::Error| Data::NotJson(e.to_string().replace(" at line 1 column ", " at column "));
    let mut twice = None;
    let mut de = serde_json::Deserializer::from_str(line);
    let obj = de.deserialize_any(Strict(&mut twice)).map_err(|e| match twice.take() {
        Some(key) => Data::Twice.of(key),
        None => not_json(e).into(),
    })?;
    de.end().map_err(|e| DataProblem::from(not_json(e)))?;
    Ok(obj)
}

/// The longest input line `eval` reads, bytes (a line of a 64-joint state is under 10 KiB):
/// longer lines are answered with an error, and never held in memory whole.
pub const MAX_LINE: usize = 1 << 20;

/// One line of input as read: its bytes (without the line end), or its length if it was longer
/// than [`MAX_LINE`] (the rest skipped).
pub enum Line {
    /// The line's bytes.
    Bytes(Vec<u8>),
    /// A line longer than the limit, with its length.
    TooLong(usize),
}

/// The next line of `input`, holding at most [`MAX_LINE`] bytes; `None` at the end.
pub fn next_line(input: &mut impl BufRead) -> std::io::Result<Option<Line>> {
    let (mut bytes, mut len, mut any) = (Vec::new(), 0usize, false);
    loop {
        let buf = input.fill_buf()?;
        if buf.is_empty() {
            break;
        }
        any = true;
        let (chunk, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (&buf[..i], Some(i + 1)),
            None => (buf, None),
        };
        len += chunk.len();
        if len <= MAX_LINE {
            bytes.extend_from_slice(chunk);
        }
        let used = done.unwrap_or(buf.len());
        input.consume(used);
        if done.is_some() {
            break;
        }
    }
    if !any {
        return Ok(None);
    }
    if len > MAX_LINE {
        return Ok(Some(Line::TooLong(len)));
    }
    if bytes.last() == Some(&b'\r') {
        bytes.pop();
    }
    Ok(Some(Line::Bytes(bytes)))
}

/// A line's text, or what is wrong with it as a line (too long, not UTF-8, blank).
pub fn line_text(line: Line, first: bool) -> Result<String, Data> {
    let bytes = match line {
        Line::TooLong(bytes) => return Err(Data::TooLong { bytes, limit: MAX_LINE }),
        Line::Bytes(b) => b,
    };
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            return Err(Data::NotUtf8 { at: at + 1, byte: e.as_bytes()[at] });
        }
    };
    let text = if first { crate::source::without_bom(&text).to_string() } else { text };
    if text.trim().is_empty() {
        return Err(Data::Blank);
    }
    Ok(text)
}

fn numbers(field: &str, v: &Value, g: InputGroup, len: usize, base: Base) -> Result<Vec<f64>, DataProblem> {
    numbers_of(v, g, len, base).map_err(|kind| kind.of(field))
}

fn numbers_of(v: &Value, g: InputGroup, len: usize, base: Base) -> Result<Vec<f64>, Data> {
    let number = |x: &Value| {
        x.as_f64().filter(|v| v.is_finite()).ok_or_else(|| Data::NotNumber { found: x.to_string() })
    };
    if g == InputGroup::Attitude && base == Base::Moving(crate::Attitude::RotationMatrix) {
        let rows = v.as_array().filter(|r| r.len() == 3).ok_or(Data::Rows)?;
        let mut out = Vec::with_capacity(9);
        for r in rows {
            for x in r.as_array().filter(|r| r.len() == 3).ok_or(Data::Rows)? {
                out.push(number(x)?);
            }
        }
        return Ok(out);
    }
    if len == 1 && !v.is_array() {
        return Ok(vec![number(v)?]);
    }
    let items = v.as_array().ok_or(Data::NotArray { len })?;
    if items.len() != len {
        return Err(Data::Length { expected: len, found: items.len() });
    }
    items.iter().map(number).collect()
}

/// The JSON form of an output's entries.
pub fn shaped(shape: Shape, vals: &[f64]) -> Value {
    match shape {
        Shape::Scalar => json!(vals[0]),
        Shape::Vector(_) => json!(vals),
        Shape::Matrix(..) => Value::Array(shape.rows(vals).map(|r| json!(r)).collect()),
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

/// The answer to a line that has a problem: `{"line": N, "error": "..."}`, and `"field"` when
/// one field is to blame.
pub fn error_line(line: usize, p: &DataProblem) -> Value {
    let mut out = json!({ "line": line, "error": p.message() });
    if let Some(field) = &p.field {
        out["field"] = json!(field);
    }
    out
}

/// What answers one line of JSON: a leg's [`Evaluator`] or a vehicle's [`VehicleEvaluator`].
pub trait Answers {
    /// The answer to one line's text, or what is wrong with it.
    fn reply(&self, text: &str) -> Result<Map<String, Value>, DataProblem>;
}

impl Answers for Evaluator {
    fn reply(&self, text: &str) -> Result<Map<String, Value>, DataProblem> {
        self.parse(text).and_then(|s| self.answer(&s))
    }
}

/// A vehicle's kernel ready to answer JSON lines (docs/spec.md, "Vehicles"). A line's fields
/// are the arguments' fields: `attitude` [w, x, y, z] (a unit quaternion, body → world), `v`,
/// `omega`, `v_dot`, `omega_dot` (3 each, body components), `q`, `qd`, `qdd`, `tau` (one per
/// joint), `contacts` (one [x, y, z] per leg, world components) and `stance` (one 0 or 1 per
/// leg); a line must give every field the selected outputs read, and none is defaulted.
#[derive(Debug, Clone)]
pub struct VehicleEvaluator {
    model: Model,
    selected: Vec<usize>,
    required: BTreeSet<&'static str>,
}

/// A vehicle line's fields, in argument order.
const VEHICLE_FIELDS: [&str; 11] =
    ["attitude", "v", "omega", "q", "qd", "v_dot", "omega_dot", "qdd", "tau", "contacts", "stance"];

/// The field that carries a vehicle input group.
fn vehicle_field(g: InputGroup) -> &'static str {
    match g {
        InputGroup::Attitude => "attitude",
        InputGroup::V0 => "v",
        InputGroup::Omega0 => "omega",
        InputGroup::Q => "q",
        InputGroup::Qd => "qd",
        InputGroup::V0d => "v_dot",
        InputGroup::Alpha0 => "omega_dot",
        InputGroup::Qdd => "qdd",
        InputGroup::Tau => "tau",
        InputGroup::Contact(_) => "contacts",
        _ => "stance",
    }
}

impl VehicleEvaluator {
    /// The interpreter of `vehicle`'s kernel, answering `outputs` (every one when `None`).
    pub fn new(vehicle: &crate::Vehicle, outputs: Option<&[String]>) -> Result<VehicleEvaluator, Error> {
        let model = crate::compile_vehicle(vehicle)?;
        let selected: Vec<usize> = match outputs {
            None => (0..model.outputs.len()).collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    model.outputs.iter().position(|o| &o.name == n).ok_or_else(|| {
                        let near = nearest(n, model.outputs.iter().map(|o| o.name.as_str()));
                        Error::Option {
                            option: "outputs",
                            message: format!(
                                "`{n}` is not an output of vehicle `{}`{}",
                                vehicle.name,
                                near.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
                            ),
                        }
                    })
                })
                .collect::<Result<_, _>>()?,
        };
        let roots: Vec<crate::ir::NodeId> =
            selected.iter().flat_map(|&i| model.outputs[i].value.nodes.iter().copied()).collect();
        let required = model
            .graph
            .used_inputs(&roots)
            .into_iter()
            .filter_map(|k| match k {
                crate::interface::InputKey::State(g, _) => Some(vehicle_field(g)),
                crate::interface::InputKey::Param(_) => None,
            })
            .collect();
        Ok(VehicleEvaluator { model, selected, required })
    }

    /// The state a line's fields give (the fields not read stay NaN: no selected output reads
    /// them).
    pub fn state(
        &self,
        obj: &Map<String, Value>,
    ) -> Result<crate::validate::vehicle::VehicleState, DataProblem> {
        if let Some(k) = obj.keys().find(|k| !VEHICLE_FIELDS.contains(&k.as_str())) {
            let suggestion = nearest(k, VEHICLE_FIELDS).map(str::to_string);
            return Err(Data::Unknown { suggestion }.of(k.as_str()));
        }
        let k = &self.model.kernel;
        let (n, feet) = (k.dof, k.vehicle.as_ref().map_or(0, |v| v.names.len()));
        let get = |field: &str, len: usize| -> Result<Option<Vec<f64>>, DataProblem> {
            match obj.get(field) {
                Some(v) => numbers_of(v, InputGroup::Q, len, Base::Fixed).map(Some).map_err(|e| e.of(field)),
                None if self.required.contains(field) => Err(Data::Missing.of(field)),
                None => Ok(None),
            }
        };
        let nan = |len: usize| vec![f64::NAN; len];
        let attitude = get("attitude", 4)?.unwrap_or_else(|| nan(4));
        if obj.contains_key("attitude") {
            attitude_valid(&attitude, Base::Moving(crate::Attitude::Quaternion))
                .map_err(|e| e.of("attitude"))?;
        }
        let mut nu = Vec::with_capacity(6 + n);
        for (field, len) in [("v", 3), ("omega", 3), ("qd", n)] {
            nu.extend(get(field, len)?.unwrap_or_else(|| nan(len)));
        }
        let mut nu_dot = Vec::with_capacity(6 + n);
        for (field, len) in [("v_dot", 3), ("omega_dot", 3), ("qdd", n)] {
            nu_dot.extend(get(field, len)?.unwrap_or_else(|| nan(len)));
        }
        let contacts = match obj.get("contacts") {
            Some(v) => {
                let rows = v.as_array().filter(|r| r.len() == feet).ok_or(
                    Data::Length { expected: feet, found: v.as_array().map_or(0, Vec::len) }.of("contacts"),
                )?;
                rows.iter()
                    .map(|r| {
                        numbers_of(r, InputGroup::Q, 3, Base::Fixed).map(|x| Vector3::new(x[0], x[1], x[2]))
                    })
                    .collect::<Result<Vec<_>, Data>>()
                    .map_err(|e| e.of("contacts"))?
            }
            None if self.required.contains("contacts") => return Err(Data::Missing.of("contacts")),
            None => vec![Vector3::from_element(f64::NAN); feet],
        };
        let stance = get("stance", feet)?.unwrap_or_else(|| nan(feet));
        if let Some((i, &value)) =
            stance.iter().enumerate().find(|(_, v)| !v.is_nan() && **v != 0.0 && **v != 1.0)
        {
            return Err(Data::Stance { entry: i + 1, value }.of("stance"));
        }
        Ok(crate::validate::vehicle::VehicleState {
            quaternion: [attitude[0], attitude[1], attitude[2], attitude[3]],
            nu: nalgebra::DVector::from_vec(nu),
            nu_dot: nalgebra::DVector::from_vec(nu_dot),
            q: nalgebra::DVector::from_vec(get("q", n)?.unwrap_or_else(|| nan(n))),
            tau: nalgebra::DVector::from_vec(get("tau", n)?.unwrap_or_else(|| nan(n))),
            contacts,
            stance,
        })
    }
}

impl Answers for VehicleEvaluator {
    fn reply(&self, text: &str) -> Result<Map<String, Value>, DataProblem> {
        let s = self.state(&object(text)?)?;
        let mut out = Map::new();
        for &i in &self.selected {
            let o = &self.model.outputs[i];
            let v = self.model.graph.eval(&o.value.nodes, &|k| s.input(k).unwrap_or(f64::NAN));
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(Data::NotFinite { output: o.name.clone(), value }.into());
            }
            out.insert(o.name.clone(), shaped(o.value.shape, &v));
        }
        Ok(out)
    }
}

/// Answers every line of `input` with `evaluator`, one output line per input line in order;
/// returns the number of lines answered with an error.
pub fn eval_stream(
    evaluator: &impl Answers,
    mut input: impl BufRead,
    mut output: impl Write,
) -> Result<usize, Error> {
    let read = |source| Error::Stream { stream: crate::Stream::Input, source };
    let write = |source| Error::Stream { stream: crate::Stream::Output, source };
    let mut bad = 0;
    let mut k = 0;
    while let Some(line) = next_line(&mut input).map_err(read)? {
        k += 1;
        let reply =
            line_text(line, k == 1).map_err(DataProblem::from).and_then(|text| evaluator.reply(&text));
        let reply = match reply {
            Ok(obj) => Value::Object(obj),
            Err(p) => {
                bad += 1;
                error_line(k, &p)
            }
        };
        writeln!(output, "{reply}").map_err(write)?;
    }
    output.flush().map_err(write)?;
    Ok(bad)
}
