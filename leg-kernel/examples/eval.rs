//! JSON-lines evaluation with the compiled kernel (f64, baked parameters).
//!
//! `cargo run -p leg-kernel --example eval < states.jsonl`: one state per line in, one object
//! of outputs per line out, the same fields as `leg-codegen eval SPEC` (README, "JSON-lines
//! evaluation"): the paper form's outputs, and from the derived form the standard outputs the
//! paper's spec does not write (the derivatives and the regressor). Lines are read by the
//! generator's parser for this kernel, so both tools read them alike.
//!
//! A line with `target` or `foothold` is an inverse-kinematics request instead: `target` (the
//! foot tip from the shoulder, body components, m), or `foothold` (R_d, inertial components, m)
//! with `body_position` (R0, inertial, m) and `euler` (the body's [φ, θ, ψ], rad) of eq 40;
//! `foot_angle` (q2 + q3 + q4 relative to the body, rad); optional `branch`
//! (`{"knee": "positive" | "negative", "reach": "forward" | "reversed"}`: the parts given are
//! forced, the rest free), `q_prev` (the previous joint angles: of the free branches that reach,
//! the default one, else the nearest to these; default zeros) and `q1_hint` (q1 on the yaw
//! axis, default `q_prev`'s). It is answered with `q`, `azimuth` and `branch`, or, when no
//! allowed branch reaches, with an `error` object: the nearest miss (`kind` and the amount) and
//! `branches`, each allowed branch's miss.

use leg_codegen::eval::{Evaluator, add_aliases};
use leg_codegen::state::State;
use leg_kernel::ik::{self, Allowed, Azimuth, Baked, Branch, FootOrientation, IkError, Knee, Reach};
use leg_kernel::wright1999 as k;
use serde_json::{Map, Value, json};
use std::io::{BufRead, Write};

fn rows<const R: usize, const C: usize>(m: [[f64; C]; R]) -> Value {
    json!(m.iter().map(|r| r.to_vec()).collect::<Vec<_>>())
}

/// Every output of the compiled kernel that needs no declared input.
fn evaluate(s: &State) -> Map<String, Value> {
    let a4 = |v: &[f64]| [v[0], v[1], v[2], v[3]];
    let q = a4(&s.q);
    let x = k::JointState { q, qd: a4(&s.qd) };
    let (qdd, tau) = (a4(&s.qdd), a4(&s.tau));
    let euler = s.attitude.euler().expect("the parser of an Euler-attitude kernel gives Euler angles");
    let attitude = k::Euler321(euler);
    let body = k::Body { attitude, omega0: s.omega0, alpha0: s.alpha0, r0dd: s.r0dd };
    let (f, f_foot) = (k::GroundForce(s.fg), k::GroundForceFoot(s.fg_foot));
    let (rates, accelerations) = (k::EulerRates(s.euler_d), k::EulerAccelerations(s.euler_dd));
    let mut o = Map::new();
    let mut put = |name: &str, v: Value| {
        o.insert(name.to_string(), v);
    };
    put("mass_matrix", rows(k::mass_matrix(&q)));
    put("velocity_products", json!(k::velocity_products(&x)));
    put("velocity_matrix", rows(k::velocity_matrix(&q)));
    put("velocity_terms", json!(k::velocity_terms(&x)));
    put("gravity_direction", json!(k::gravity_direction(&q, &attitude)));
    put("gravity_matrix", rows(k::gravity_matrix(&q)));
    put("gravity_terms", json!(k::gravity_terms(&q, &attitude)));
    put("ground_force_map", rows(k::ground_force_map(&q)));
    put("ground_torques", json!(k::ground_torques(&q, &f_foot)));
    put("ground_torques_body", json!(k::ground_torques_body(&q, &f)));
    put("body_motion_terms", json!(k::body_motion_terms(&x, &body)));
    put("inverse_dynamics", json!(k::inverse_dynamics(&x, &qdd, &body, &f)));
    put("forward_dynamics", json!(k::forward_dynamics(&x, &tau, &body, &f)));
    put("mass_matrix_pivots", json!(k::mass_matrix_pivots(&q)));
    put("shoulder_force", json!(k::shoulder_force(&x, &qdd, &body, &f)));
    put("shoulder_torque", json!(k::shoulder_torque(&x, &qdd, &body, &f)));
    put("joint_wrenches", rows(k::joint_wrenches(&x, &qdd, &body, &f)));
    // What the paper's spec does not write comes from the derived form, as in `leg-codegen eval`.
    {
        use leg_kernel::wright1999_derived as d;
        put("inverse_dynamics_dq", rows(d::inverse_dynamics_dq(&x, &qdd, &body, &f)));
        put("inverse_dynamics_dqd", rows(d::inverse_dynamics_dqd(&x, &qdd, &body, &f)));
        put("inverse_dynamics_dbody", rows(d::inverse_dynamics_dbody(&x, &qdd, &body, &f)));
        put("forward_dynamics_dq", rows(d::forward_dynamics_dq(&x, &tau, &body, &f)));
        put("forward_dynamics_dqd", rows(d::forward_dynamics_dqd(&x, &tau, &body, &f)));
        put("forward_dynamics_dtau", rows(d::forward_dynamics_dtau(&x, &tau, &body, &f)));
        put("regressor", rows(d::regressor(&x, &qdd, &body)));
        put("known_torques", json!(d::known_torques(&q, &f)));
        put("base_regressor", rows(d::base_regressor(&x, &qdd, &body)));
    }
    put("spring_torque", json!(k::spring_torque(&x)));
    put("shoulder_position", json!(k::shoulder_position::<f64>()));
    put("foot_position", json!(k::foot_position(&q)));
    put("foot_frame", rows(k::foot_frame(&q)));
    put("foot_jacobian", rows(k::foot_jacobian(&q)));
    put("body_rotation", rows(k::body_rotation(&attitude)));
    put("omega0_from_euler_rates", json!(k::omega0_from_euler_rates(&attitude, &rates)));
    put("alpha0_from_euler", json!(k::alpha0_from_euler(&attitude, &rates, &accelerations)));
    put("euler_rates_from_omega0", json!(k::euler_rates_from_omega0(&body)));
    put("foot_angle", json!(k::foot_angle(&q)));
    put("foot_jacobian_dot_qd", json!(k::foot_jacobian_dot_qd(&x)));
    put("ik_reach", json!(k::ik_reach::<f64>()));
    add_aliases(&mut o);
    o
}

/// The fields of a JSON error object for one branch's miss.
fn miss(e: &IkError<f64>) -> Map<String, Value> {
    let v = match *e {
        IkError::BeyondReach { excess } => json!({ "kind": "beyond_reach", "excess": excess }),
        IkError::InsideMinimumReach { deficit } => {
            json!({ "kind": "inside_minimum_reach", "deficit": deficit })
        }
        IkError::UnreachableOrientation { n_d3 } => {
            json!({ "kind": "unreachable_orientation", "n_d3": n_d3 })
        }
        IkError::NotFinite => json!({ "kind": "not_finite" }),
    };
    let Value::Object(m) = v else { unreachable!("a JSON object literal") };
    m
}

fn branch_json(b: Branch) -> Value {
    let knee = if b.knee == Knee::Positive { "positive" } else { "negative" };
    let reach = if b.reach == Reach::Forward { "forward" } else { "reversed" };
    json!({ "knee": knee, "reach": reach })
}

/// `n` numbers of field `name`.
fn numbers_of(obj: &Map<String, Value>, name: &str, n: usize) -> Result<Vec<f64>, String> {
    obj.get(name)
        .and_then(Value::as_array)
        .filter(|a| a.len() == n)
        .and_then(|a| a.iter().map(Value::as_f64).collect())
        .ok_or_else(|| format!("field `{name}` must have {n} numbers"))
}

/// Answers an inverse-kinematics line: a `target` (from the shoulder, body components) or a
/// `foothold` with the body's `body_position` and `euler` angles (eq 40).
fn inverse_kinematics(line: &str) -> Result<Value, String> {
    const FIELDS: [&str; 8] =
        ["target", "foothold", "body_position", "euler", "foot_angle", "branch", "q_prev", "q1_hint"];
    let v: Value = serde_json::from_str(line).map_err(|e| format!("not JSON: {e}"))?;
    let obj = v.as_object().ok_or("a line must be a JSON object")?;
    if let Some(key) = obj.keys().find(|k| !FIELDS.contains(&k.as_str())) {
        return Err(format!("unknown field `{key}` in an inverse-kinematics request"));
    }
    let angle = obj.get("foot_angle").and_then(Value::as_f64).ok_or("field `foot_angle` must be a number")?;
    let mut q_prev = match obj.get("q_prev") {
        None => [0.0; 4],
        Some(_) => {
            let q = numbers_of(obj, "q_prev", 4)?;
            [q[0], q[1], q[2], q[3]]
        }
    };
    if let Some(h) = obj.get("q1_hint") {
        q_prev[0] = h.as_f64().ok_or("field `q1_hint` must be a number")?;
    }
    let mut allowed = Allowed::ANY;
    if let Some(b) = obj.get("branch") {
        let b = b.as_object().ok_or("field `branch` must be an object with `knee` and/or `reach`")?;
        for (key, val) in b {
            match (key.as_str(), val.as_str()) {
                ("knee", Some("positive")) => allowed.knee = Some(Knee::Positive),
                ("knee", Some("negative")) => allowed.knee = Some(Knee::Negative),
                ("reach", Some("forward")) => allowed.reach = Some(Reach::Forward),
                ("reach", Some("reversed")) => allowed.reach = Some(Reach::Reversed),
                _ => {
                    return Err(format!(
                        "field `branch`: `{key}: {val}` is not one of knee: positive|negative, reach: forward|reversed"
                    ));
                }
            }
        }
    }
    let foot = FootOrientation::Angle(angle);
    let answer = match (obj.contains_key("target"), obj.contains_key("foothold")) {
        (true, false) => {
            let t = numbers_of(obj, "target", 3)?;
            ik::solve_reachable(&Baked, &[t[0], t[1], t[2]], foot, allowed, &q_prev)
        }
        (false, true) => {
            let (f, r, e) = (
                numbers_of(obj, "foothold", 3)?,
                numbers_of(obj, "body_position", 3)?,
                numbers_of(obj, "euler", 3)?,
            );
            let attitude = k::Euler321([e[0], e[1], e[2]]);
            ik::solve_foothold(
                &Baked,
                &[f[0], f[1], f[2]],
                &[r[0], r[1], r[2]],
                &attitude,
                foot,
                allowed,
                &q_prev,
            )
        }
        _ => return Err("give `target`, or `foothold` with `body_position` and `euler`, not both".into()),
    };
    Ok(match answer {
        Ok(s) => {
            let azimuth = match s.azimuth {
                Azimuth::FromTarget => "from_target",
                Azimuth::FromHint => "from_hint",
            };
            json!({ "q": s.q, "azimuth": azimuth, "branch": branch_json(s.branch) })
        }
        Err(u) => {
            // The nearest miss says what is wrong; `branches` lists every allowed branch's.
            let mut error = u.nearest().map(|(_, e)| miss(&e)).unwrap_or_default();
            let branches: Vec<Value> = u
                .tried
                .iter()
                .flatten()
                .map(|(b, e)| {
                    let mut m = miss(e);
                    m.insert("branch".into(), branch_json(*b));
                    Value::Object(m)
                })
                .collect();
            error.insert("branches".into(), json!(branches));
            json!({ "error": error })
        }
    })
}

/// The parser of the paper's kernel lines (the spec supplies the foot frame that turns `fg`
/// into F_G when `fg_foot` is absent).
fn parser() -> Result<Evaluator, leg_codegen::Error> {
    let spec_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml");
    let spec = leg_codegen::load_spec(spec_path.as_ref())?;
    Evaluator::new(&spec, &leg_codegen::Options::paper(), None)
}

fn main() -> std::io::Result<()> {
    let parser = parser().map_err(std::io::Error::other)?;
    let (stdin, stdout) = (std::io::stdin(), std::io::stdout());
    let mut out = stdout.lock();
    let mut bad = 0;
    for (n, line) in stdin.lock().lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let answer = if line.contains("\"target\"") || line.contains("\"foothold\"") {
            inverse_kinematics(&line)
        } else {
            parser.parse(&line).map(|s| Value::Object(evaluate(&s))).map_err(|p| p.message())
        };
        let reply = answer.unwrap_or_else(|e| {
            bad += 1;
            json!({ "line": n + 1, "error": e })
        });
        writeln!(out, "{reply}")?;
    }
    if bad > 0 {
        eprintln!("{bad} malformed line(s)");
        std::process::exit(1);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use leg_codegen::state::AttitudeValue;
    use leg_codegen::validate::reference::Chain;
    use leg_codegen::validate::sample::{Ranges, random_states};

    fn line(s: &State) -> String {
        let AttitudeValue::Euler(euler) = s.attitude else { panic!("Euler attitude") };
        json!({
            "q": s.q, "qd": s.qd, "qdd": s.qdd, "tau": s.tau, "euler": euler,
            "euler_d": s.euler_d, "euler_dd": s.euler_dd,
            "omega0": s.omega0, "alpha0": s.alpha0, "r0dd": s.r0dd, "fg": s.fg,
        })
        .to_string()
    }

    fn numbers(v: &Value, out: &mut Vec<f64>) {
        match v {
            Value::Array(items) => items.iter().for_each(|i| numbers(i, out)),
            Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN)),
            _ => {}
        }
    }

    #[test]
    fn inverse_kinematics_lines_are_answered() {
        let ok =
            inverse_kinematics(r#"{"target": [0.05, 0.25, 0.45], "foot_angle": 1.2}"#).expect("answered");
        let q: Vec<f64> =
            ok["q"].as_array().expect("q").iter().map(|v| v.as_f64().expect("number")).collect();
        let x = k::foot_position(&[q[0], q[1], q[2], q[3]]);
        assert!((x[0] - 0.05).abs() < 1e-12 && (x[1] - 0.25).abs() < 1e-12 && (x[2] - 0.45).abs() < 1e-12);
        assert_eq!(ok["azimuth"], "from_target");
        let far = inverse_kinematics(
            r#"{"target": [0, 0.9, 0.3], "foot_angle": 0, "branch": {"knee": "negative"}}"#,
        )
        .expect("answered");
        assert_eq!(far["error"]["kind"], "beyond_reach");
        assert!(far["error"]["excess"].as_f64().expect("number") > 0.0);
        // The knee was forced, the reach left free: both reaches tried, each miss listed.
        let branches = far["error"]["branches"].as_array().expect("branches");
        assert_eq!(branches.len(), 2);
        assert!(branches.iter().all(|b| b["branch"]["knee"] == "negative" && b["kind"] == "beyond_reach"));
        assert!(
            inverse_kinematics(r#"{"target": [0, 1], "foot_angle": 0}"#).unwrap_err().contains("`target`")
        );
        assert!(
            inverse_kinematics(r#"{"target": [0, 0, 0.5], "foot_angle": 0, "branch": {"knee": "up"}}"#)
                .unwrap_err()
                .contains("`branch`")
        );
    }

    #[test]
    fn foothold_lines_are_answered_through_the_body_pose() {
        // Forward: the foot of q, from a body at R0 in attitude (φ, θ, ψ), in the world.
        let (q, euler, r0) = ([0.4, 0.9, -1.3, 0.2], [0.1, -0.2, 0.7], [1.0, -2.0, -0.5]);
        let a01 = k::body_rotation(&k::Euler321(euler));
        let shoulder = Chain::from_spec(
            &leg_codegen::load_spec(
                concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml").as_ref(),
            )
            .expect("spec loads"),
        )
        .shoulder;
        let world = |q: &[f64; 4]| {
            let b = k::foot_position(q);
            let body = [shoulder.x + b[0], shoulder.y + b[1], shoulder.z + b[2]];
            [0, 1, 2].map(|i| r0[i] + (0..3).map(|r| a01[r][i] * body[r]).sum::<f64>())
        };
        let rd = world(&q);
        let line = json!({
            "foothold": rd, "body_position": r0, "euler": euler, "foot_angle": k::foot_angle(&q), "q_prev": q,
        });
        let ok = inverse_kinematics(&line.to_string()).expect("answered");
        let got: Vec<f64> =
            ok["q"].as_array().expect("q").iter().map(|v| v.as_f64().expect("number")).collect();
        let back = world(&[got[0], got[1], got[2], got[3]]);
        assert!((0..3).all(|i| (back[i] - rd[i]).abs() < 1e-12), "{back:?} vs {rd:?}");
        assert!(ok["branch"]["knee"].is_string());
        assert!(
            inverse_kinematics(r#"{"foothold": [0, 0, 0], "foot_angle": 0}"#)
                .unwrap_err()
                .contains("body_position")
        );
    }

    #[test]
    fn compiled_kernel_and_interpreter_give_the_same_answers() {
        let spec =
            leg_codegen::load_spec(concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml").as_ref())
                .expect("spec loads");
        let chain = Chain::from_spec(&spec);
        let states = random_states(&chain, spec.body.base, &Ranges::for_leg(&chain), 200, 99);
        let mut input: Vec<String> = states.iter().map(line).collect();
        input.push(r#"{"q": [1, 2, 3]}"#.into());
        let interpreter = parser().expect("the spec compiles");
        let mut interp = Vec::new();
        let bad = leg_codegen::eval::eval_stream(&interpreter, input.join("\n").as_bytes(), &mut interp)
            .expect("evaluates");
        assert_eq!(bad, 1);
        let interp: Vec<Value> = String::from_utf8(interp)
            .expect("utf-8")
            .lines()
            .map(|l| serde_json::from_str(l).expect("json"))
            .collect();
        assert_eq!(interp.len(), input.len());
        let mut worst = 0.0f64;
        for (l, want) in input.iter().zip(&interp) {
            let got = match interpreter.parse(l) {
                Ok(s) => Value::Object(evaluate(&s)),
                Err(e) => json!({ "error": e.message() }),
            };
            let (Some(g), Some(w)) = (got.as_object(), want.as_object()) else { panic!("objects") };
            if w.contains_key("error") {
                assert_eq!(g.get("error"), w.get("error"));
                continue;
            }
            let mut keys: Vec<&String> = w.keys().collect();
            keys.sort();
            let mut got_keys: Vec<&String> = g.keys().collect();
            got_keys.sort();
            assert_eq!(keys, got_keys, "same fields");
            for key in keys {
                let (mut a, mut b) = (Vec::new(), Vec::new());
                numbers(&g[key], &mut a);
                numbers(&w[key], &mut b);
                assert_eq!(a.len(), b.len(), "{key}");
                let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (x, y) in a.iter().zip(&b) {
                    worst = worst.max((x - y).abs() / scale);
                }
            }
        }
        eprintln!("compiled vs interpreter over JSON lines: largest relative difference {worst:.3e}");
        // The same operations in the same order; sin_cos against sin and cos may differ by an ulp.
        assert!(worst <= 1e-14);
    }
}
