//! The `leg-codegen` binary: exit codes and output of `generate`, `check` and `eval`.

use std::io::Write;
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_leg-codegen"))
}

fn spec() -> String {
    format!("{}/../specs/wright1999.yaml", env!("CARGO_MANIFEST_DIR"))
}

fn spec_named(path: &str) -> String {
    format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))
}

/// A copy of the paper's spec with `from` replaced by `to`, in a fresh temporary directory.
fn edited(tag: &str, from: &str, to: &str) -> String {
    edited_all(tag, &[(from, to)])
}

/// A copy of the paper's spec with each `from` replaced by its `to`.
fn edited_all(tag: &str, changes: &[(&str, &str)]) -> String {
    let dir = std::env::temp_dir().join(format!("leg-codegen-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut text = std::fs::read_to_string(spec()).expect("spec");
    for (from, to) in changes {
        assert!(text.contains(from), "the spec has `{from}`");
        text = text.replace(from, to);
    }
    let path = dir.join("edited.yaml");
    std::fs::write(&path, text).expect("writes");
    path.to_string_lossy().into_owned()
}

/// Runs `args` with `input` on standard input: (success, stdout lines as JSON, stderr).
fn eval(args: &[&str], input: &str) -> (bool, Vec<serde_json::Value>, String) {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    child.stdin.take().expect("stdin").write_all(input.as_bytes()).expect("writes");
    let out = child.wait_with_output().expect("finishes");
    let lines = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    (out.status.success(), lines, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn check_passes_on_the_paper_and_prints_op_counts() {
    let out = bin().args(["check", &spec(), "--samples", "100"]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("inverse_dynamics") && text.contains(" ok"), "{text}");
    assert!(!text.contains("MISMATCH"), "{text}");
}

#[test]
fn check_derived_on_a_fixed_base_checks_that_form_alone() {
    // The paper's formulas read the body's motion, so on a fixed base only the derived form
    // exists: `--derived` must check it instead of failing on the paper form.
    let out = bin()
        .args(["check", &spec(), "--derived", "--fixed-base", "--samples", "50"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        text.contains("fixed base") && text.contains("derived form against the Newton–Euler reference"),
        "{text}"
    );
    assert!(!text.contains("paper form"), "{text}");
    // Without `--derived` the error names the way out.
    let out = bin().args(["check", &spec(), "--fixed-base", "--samples", "50"]).output().expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--derived"));
}

#[test]
fn check_fails_on_a_wrong_formula_and_names_it() {
    let path = edited(
        "wrong",
        "a_1: { value: beta_11 + beta_12 + beta_13",
        "a_1: { value: -beta_11 - beta_12 - beta_13",
    );
    let out = bin().args(["check", &path, "--samples", "50"]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success());
    assert!(text.contains("ground_force_map") && text.contains("MISMATCH"), "{text}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("ground_force_map"));
}

#[test]
fn bad_spec_reports_every_error_with_file_line_column() {
    let dir = std::env::temp_dir().join(format!("leg-codegen-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let text = std::fs::read_to_string(spec()).expect("spec");
    let line_of = |needle: &str| text.lines().position(|l| l.contains(needle)).expect("present") + 1;
    let (s2, c2) = (line_of("S2: { value: sin(q2)"), line_of("C2: { value: cos(q2)"));
    let bad = text
        .replace("S2: { value: sin(q2)", "S2: { value: sin(q22)")
        .replace("C2: { value: cos(q2)", "C2: { value: cos(x1)");
    let path = dir.join("bad.yaml");
    std::fs::write(&path, bad).expect("writes");
    let out = bin().args(["generate", path.to_str().expect("utf-8")]).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("2 errors in"), "{err}");
    // Each at its offending token: the name `q22`, the call of `cos`.
    assert!(err.contains(&format!("bad.yaml:{s2}:20: unknown name `q22` (did you mean `q2`?)")), "{err}");
    assert!(err.contains(&format!("bad.yaml:{c2}:16: `cos` takes a scalar, found a 3-vector")), "{err}");
}

#[test]
fn generate_prints_formatted_code_with_the_header() {
    let out = bin().args(["generate", &spec(), "--runtime"]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.starts_with("// @generated by leg-codegen"));
    assert!(text.contains("pub struct Params<T>") && text.contains("pub fn inverse_dynamics<T"));
}

#[test]
fn eval_answers_each_line_and_reports_bad_ones() {
    let good = r#"{"q":[0,0,0,0],"qd":[0,0,0,0],"qdd":[0,0,0,0],"euler":[0,0,0],"omega0":[0,0,0],"alpha0":[0,0,0],"r0dd":[0,0,0],"fg":[0,0,0]}"#;
    let input = format!("{good}\n{{\"q\": [0, 0]}}\n{}\n", good.replace("\"fg\"", "\"fgg\""));
    let (ok, lines, _) = eval(&["eval", &spec()], &input);
    assert!(!ok, "bad lines make the exit status non-zero");
    assert_eq!(lines.len(), 3);
    // Hanging straight down at rest, level body: the leg's foot is L1 + L2 + L3 + L4 below.
    let foot = lines[0]["foot"].as_array().expect("foot");
    assert!((foot[2].as_f64().expect("number") - 0.78).abs() < 1e-12, "{foot:?}");
    assert!(lines[0]["tau"].as_array().is_some_and(|t| t.len() == 4));
    assert_eq!(lines[1]["line"], 2);
    assert_eq!(lines[1]["error"], "field `q` must have 4 numbers, found 2");
    assert_eq!(lines[2]["line"], 3);
    assert_eq!(lines[2]["error"], "unknown field `fgg` (did you mean `fg`?)");
}

#[test]
fn check_scales_its_states_to_the_leg_and_prints_them() {
    // Joint bodies of 1 g each, as in a URDF before its fixed links are merged.
    let light = spec_named("tests/specs/light_links.yaml");
    let out = bin().args(["check", &light]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("|F| ≤ 0.2943 N per component") && text.contains("|R̈0| ≤ 49.050 m/s²"), "{text}");
    // With the fixed 500 N and 50 m/s² that check used before, the ground force's torques bury
    // H q̈ under rounding and forward dynamics misses the tolerance.
    let out = bin()
        .args(["check", &light, "--ground-force", "500", "--body-acceleration", "50"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success());
    assert!(text.lines().any(|l| l.starts_with("forward_dynamics") && l.ends_with("MISMATCH")), "{text}");
}

#[test]
fn an_output_without_a_reference_fails_check_with_a_suggestion() {
    // A misspelt standard name is an output like any other, but nothing checks it.
    let path =
        edited("misspelt", "  inverse_dynamics:\n    eq: \"18\"", "  inverse_dynamic:\n    eq: \"18\"");
    let out = bin().args(["check", &path, "--samples", "20"]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "{text}");
    let line = text.lines().find(|l| l.starts_with("inverse_dynamic ")).expect("reported");
    assert!(line.contains("UNCHECKED") && line.contains("did you mean `inverse_dynamics`?"), "{line}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("inverse_dynamic"));
    // Allowed explicitly, it passes.
    let out =
        bin().args(["check", &path, "--samples", "20", "--allow-unchecked", "inverse_dynamic"]).output();
    assert!(out.expect("runs").status.success());
}

#[test]
fn eval_serves_the_derived_form_with_the_usual_fields() {
    let quadruped = spec_named("specs/quadruped.yaml");
    let line = r#"{"q":[0.1,0.5,-1.2],"qd":[0.3,-0.2,1.0],"qdd":[1,2,3],"euler":[0.1,-0.2,0.3],"omega0":[0.1,0.2,0.3],"alpha0":[1,0,0],"r0dd":[0,0,1],"fg":[5,-3,40]}"#;
    let (ok, derived, _) = eval(&["eval", "--derived", &quadruped], line);
    assert!(ok);
    for name in ["inverse_dynamics", "mass_matrix", "gravity_terms", "foot_position", "tau", "H", "foot"] {
        assert!(derived[0].get(name).is_some(), "{name} in {}", derived[0]);
    }
    assert_eq!(derived[0]["mass_matrix"].as_array().map(|r| r.len()), Some(3));
    // Without --derived a spec without formula outputs is evaluated in its derived form too,
    // and says so.
    let (ok, plain, stderr) = eval(&["eval", &quadruped], line);
    assert!(ok && stderr.contains("evaluating its derived form"), "{stderr}");
    assert_eq!(plain, derived);
}

#[test]
fn eval_outputs_need_only_the_fields_they_read() {
    let quadruped = spec_named("specs/quadruped.yaml");
    let (ok, lines, _) =
        eval(&["eval", "--outputs", "mass_matrix,foot_position", &quadruped], r#"{"q":[0.1,0.5,-1.2]}"#);
    assert!(ok);
    let keys: Vec<&String> = lines[0].as_object().expect("object").keys().collect();
    assert_eq!(keys, ["H", "foot", "foot_position", "mass_matrix"]);
    // Inverse dynamics reads the whole state: a line with `q` alone names what is missing.
    let (ok, lines, _) =
        eval(&["eval", "--outputs", "inverse_dynamics", &quadruped], r#"{"q":[0.1,0.5,-1.2]}"#);
    assert!(!ok);
    assert_eq!(lines[0]["error"], "field `qd` is missing");
    // An output the kernel does not have is an error with a suggestion.
    let (ok, _, stderr) = eval(&["eval", "--outputs", "mass_matrx", &quadruped], "");
    assert!(!ok && stderr.contains("no output `mass_matrx` (did you mean `mass_matrix`?)"), "{stderr}");
}

#[test]
fn eval_takes_the_attitude_in_the_kernels_form() {
    // The same state with the attitude as Euler angles and as the matching quaternion: the
    // same torques. Roll 0.3 alone: q = (cos 0.15, sin 0.15, 0, 0).
    let quadruped = spec_named("specs/quadruped.yaml");
    let state = r#""q":[0.1,0.5,-1.2],"qd":[0.3,-0.2,1.0],"qdd":[1,2,3],"omega0":[0.1,0.2,0.3],"alpha0":[1,0,0],"r0dd":[0,0,1],"fg":[5,-3,40]"#;
    let euler = format!(r#"{{{state},"euler":[0.3,0,0]}}"#);
    let (c, s) = (0.15f64.cos(), 0.15f64.sin());
    let quaternion = format!(r#"{{{state},"quaternion":[{c},{s},0,0]}}"#);
    let (_, a, _) = eval(&["eval", "--outputs", "inverse_dynamics", &quadruped], &euler);
    let (ok, b, _) =
        eval(&["eval", "--outputs", "inverse_dynamics", "--attitude", "quaternion", &quadruped], &quaternion);
    assert!(ok, "{b:?}");
    let (ta, tb) = (a[0]["tau"].as_array().expect("tau"), b[0]["tau"].as_array().expect("tau"));
    for (x, y) in ta.iter().zip(tb) {
        let (x, y) = (x.as_f64().expect("number"), y.as_f64().expect("number"));
        assert!((x - y).abs() <= 1e-13 * x.abs().max(1.0), "{x} {y}");
    }
    // An Euler field on a quaternion kernel names the field it takes; a fixed base takes none.
    let (ok, lines, _) = eval(&["eval", "--attitude", "quaternion", &quadruped], &euler);
    assert!(!ok);
    assert_eq!(lines[0]["error"], "field `euler` is another attitude form: this kernel takes `quaternion`");
    let (_, lines, _) = eval(&["eval", "--fixed-base", &quadruped], &euler);
    assert_eq!(lines[0]["error"], "field `alpha0`: a fixed-base kernel takes no body attitude or motion");
}

/// A temporary file with `text`.
fn temp_file(tag: &str, name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("leg-codegen-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writes");
    path.to_string_lossy().into_owned()
}

fn robot(name: &str) -> String {
    spec_named(&format!("tests/urdf/{name}"))
}

#[test]
fn import_and_check_pass_on_every_test_robot() {
    for (urdf, base, foot, joints) in [
        ("solo12.urdf", "base_link", "FL_FOOT", 3),
        ("anymal_c.urdf", "base", "LF_FOOT", 3),
        ("alexander_lower_body.urdf", "PELVIS_LINK", "LEFT_FOOT", 6),
    ] {
        let out =
            bin().args(["import", &robot(urdf), "--base", base, "--foot", foot]).output().expect("runs");
        let (yaml, notes) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert!(out.status.success(), "{notes}");
        assert!(notes.contains(&format!("{joints} joints")) && notes.contains("moving mass"), "{notes}");
        assert!(yaml.contains("gravity: [0.0, 0.0, -9.81]") && yaml.contains("origin: { xyz:"), "{yaml}");
        let spec = temp_file("import", &format!("{foot}.yaml"), &yaml);
        let out = bin().args(["check", &spec, "--samples", "300"]).output().expect("runs");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{urdf}: {text}");
        assert!(
            !text.contains("MISMATCH") && text.contains(&format!("({joints} joints, moving base")),
            "{text}"
        );
    }
}

#[test]
fn import_merges_fixed_links_and_notes_what_it_ignores() {
    // ANYmal C: 1 g after each revolute joint, the 2.04 kg housings on fixed joints.
    let out = bin().args(["import", &robot("anymal_c.urdf"), "--base", "base", "--foot", "LF_FOOT"]).output();
    let out = out.expect("runs");
    let (yaml, notes) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(notes.contains("moving mass 6.440420 kg"), "{notes}");
    assert!(
        yaml.contains("# the body it moves: `LF_HIP` 0.001 kg, `LF_hip_fixed` 0.74 kg, `LF_HFE` 2.04 kg"),
        "{yaml}"
    );
    assert!(yaml.contains("through joint(s) `base_LF_HAA`"), "{yaml}");
    // Alexander: <gazebo> elements are noted and skipped; a fixed base writes `base: fixed`.
    let out = bin()
        .args([
            "import",
            &robot("alexander_lower_body.urdf"),
            "--base",
            "PELVIS_LINK",
            "--foot",
            "LEFT_FOOT",
            "--fixed-base",
        ])
        .output()
        .expect("runs");
    let (yaml, notes) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(notes.contains("<gazebo> element(s) ignored"), "{notes}");
    assert!(yaml.contains("base: fixed"), "{yaml}");
}

#[test]
fn imported_spec_evaluates_in_the_urdfs_frame() {
    // Identity attitude and a body at rest: the fixed-base URDF model, gravity along −z. Solo's
    // leg hanging straight (q = 0) under gravity: the hip flexion carries the lower leg's
    // weight times its lever; every joint torque is finite and the foot is below the hip.
    let out =
        bin().args(["import", &robot("solo12.urdf"), "--base", "base_link", "--foot", "FL_FOOT"]).output();
    let spec = temp_file("eval-import", "solo.yaml", &String::from_utf8_lossy(&out.expect("runs").stdout));
    let line = r#"{"q":[0,0.5,-1.0],"qd":[0,0,0],"qdd":[0,0,0],"euler":[0,0,0],"omega0":[0,0,0],"alpha0":[0,0,0],"r0dd":[0,0,0],"fg":[0,0,0]}"#;
    let (ok, lines, stderr) = eval(&["eval", "--derived", &spec], line);
    assert!(ok, "{stderr}");
    let foot = lines[0]["foot_position"].as_array().expect("foot");
    assert!(foot[2].as_f64().expect("z") < -0.2, "the foot hangs below the shoulder (z up): {foot:?}");
    let tau = lines[0]["tau"].as_array().expect("tau");
    assert!(
        tau.iter().all(|t| t.as_f64().is_some_and(f64::is_finite))
            && tau[1].as_f64().unwrap_or(0.0).abs() > 0.05
    );
}

#[test]
fn every_import_error_says_what_and_where() {
    let import = |urdf: &str, base: &str, foot: &str| {
        let out = bin().args(["import", urdf, "--base", base, "--foot", foot]).output().expect("runs");
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let solo = robot("solo12.urdf");
    let err = import(&solo, "base_link", "FL_FOT");
    assert!(
        err.contains("the foot link `FL_FOT` is not a link of the URDF (did you mean `FL_FOOT`?)"),
        "{err}"
    );
    let err = import(&solo, "FR_FOOT", "FL_FOOT");
    assert!(err.contains("no path from the base link `FR_FOOT` down to the foot link `FL_FOOT`"), "{err}");
    let link = |name: &str, mass: &str| {
        format!(
            "<link name=\"{name}\">{mass}</link>\n",
            mass = if mass.is_empty() {
                String::new()
            } else {
                format!(
                    "<inertial><mass value=\"{mass}\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>"
                )
            }
        )
    };
    let joint = |name: &str, kind: &str, parent: &str, child: &str| {
        format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
        )
    };
    let slider = format!(
        "<robot name=\"r\">\n{}{}{}{}{}</robot>\n",
        link("base", "1"),
        link("a", "1"),
        link("b", "1"),
        joint("hip", "revolute", "base", "a"),
        joint("slide", "prismatic", "a", "b")
    );
    let err = import(&temp_file("urdf-prismatic", "r.urdf", &slider), "base", "b");
    assert!(err.contains("r.urdf:6:1: joint `slide` between `base` and `b` is prismatic"), "{err}");
    let massless = format!(
        "<robot name=\"r\">\n{}{}{}{}</robot>\n",
        link("base", "1"),
        link("a", ""),
        link("b", ""),
        joint("hip", "revolute", "base", "a") + &joint("knee", "continuous", "a", "b")
    );
    let err = import(&temp_file("urdf-massless", "r.urdf", &massless), "base", "b");
    assert!(err.contains("the chain from `base` to `b` has no mass"), "{err}");
    let err = import(
        &temp_file("urdf-malformed", "r.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n"),
        "a",
        "a",
    );
    assert!(err.contains("r.urdf:3:1: malformed XML: expected 'link' tag, not 'robot'"), "{err}");
}

#[test]
fn a_seven_joint_leg_checks_and_evaluates() {
    let seven = spec_named("tests/specs/seven_joints.yaml");
    let out = bin().args(["check", "--derived", &seven]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("7 joints"), "{text}");
    assert!(!text.contains("MISMATCH"), "{text}");
    // At rest with no ground force the joint torques are the gravity terms, and H is a
    // symmetric 7×7 matrix with a positive diagonal.
    let line = r#"{"q":[0.1,-0.2,-0.4,0.8,-0.4,0.1,0.2],"qd":[0,0,0,0,0,0,0],"qdd":[0,0,0,0,0,0,0],"euler":[0,0,0],"omega0":[0,0,0],"alpha0":[0,0,0],"r0dd":[0,0,0],"fg":[0,0,0]}"#;
    let (ok, lines, stderr) = eval(&["eval", "--derived", &seven], line);
    assert!(ok, "{stderr}");
    let vector = |name: &str| -> Vec<f64> {
        lines[0][name].as_array().expect(name).iter().map(|v| v.as_f64().expect("number")).collect()
    };
    let (tau, g) = (vector("inverse_dynamics"), vector("gravity_terms"));
    assert_eq!(tau.len(), 7);
    for (t, g) in tau.iter().zip(&g) {
        assert!((t - g).abs() <= 1e-12 * g.abs().max(1.0), "{tau:?} vs {g:?}");
    }
    let h: Vec<Vec<f64>> = lines[0]["mass_matrix"]
        .as_array()
        .expect("H")
        .iter()
        .map(|r| r.as_array().expect("row").iter().map(|v| v.as_f64().expect("number")).collect())
        .collect();
    assert_eq!(h.len(), 7);
    for (i, row) in h.iter().enumerate() {
        assert!(row.len() == 7 && row[i] > 0.0, "{row:?}");
        for (j, hij) in row.iter().enumerate() {
            assert!((hij - h[j][i]).abs() <= 1e-15, "H[{i}][{j}]");
        }
    }
}

#[test]
fn excite_then_identify_on_a_rig_from_the_command_line() {
    // The workflow of docs/identification.md: design a trajectory, let a "robot" (the paper's
    // leg with heavier links, its torques from its own kernel) run it, identify from the log.
    let traj = temp_file("excite", "trajectory.jsonl", "");
    let out = bin()
        .args(["excite", &spec(), "-o", &traj, "--period", "6", "--rate", "25", "--iterations", "60"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("condition number"));
    let trajectory = std::fs::read_to_string(&traj).expect("written");
    assert_eq!(trajectory.lines().count(), 150);
    let robot = edited_all(
        "robot",
        &[
            ("m2: { value: 1.5,", "m2: { value: 1.8,"),
            ("m3: { value: 0.9,", "m3: { value: 1.05,"),
            ("x_C3: { value: 0.14,", "x_C3: { value: 0.16,"),
        ],
    );
    // The foot is in the air on the rig: no ground force.
    let in_air = trajectory.replace('}', ",\"fg\":[0,0,0]}");
    let (ok, torques, stderr) =
        eval(&["eval", "--derived", "--fixed-base", "--outputs", "inverse_dynamics", &robot], &in_air);
    assert!(ok, "{stderr}");
    let log: String = trajectory
        .lines()
        .zip(&torques)
        .map(|(line, t)| {
            let mut v: serde_json::Value = serde_json::from_str(line).expect("json");
            v["tau"] = t["inverse_dynamics"].clone();
            format!("{v}\n")
        })
        .collect();
    let log_path = temp_file("identify", "log.jsonl", &log);
    let identified = temp_file("identify", "identified.yaml", "");
    let plot = temp_file("identify", "fit.svg", "");
    let out = bin()
        .args(["identify", &spec(), &log_path, "--fixed-base", "-o", &identified, "--plot", &plot])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("base parameters") && text.contains("its structure holds"), "{text}");
    let written = std::fs::read_to_string(&identified).expect("written");
    assert!(written.starts_with("# Identified by `leg-codegen identify`"), "{written}");
    // Masses alone are not identifiable (only the base parameters are), so the values need not
    // be the robot's; the torques must be.
    let (ok, predicted, stderr) =
        eval(&["eval", "--derived", "--fixed-base", "--outputs", "inverse_dynamics", &identified], &in_air);
    assert!(ok, "{stderr}");
    let mut worst = 0.0f64;
    for (p, t) in predicted.iter().zip(&torques) {
        let (p, t) =
            (p["inverse_dynamics"].as_array().expect("τ"), t["inverse_dynamics"].as_array().expect("τ"));
        let scale = t.iter().fold(1.0f64, |m, v| m.max(v.as_f64().unwrap_or(0.0).abs()));
        for (a, b) in p.iter().zip(t) {
            worst = worst.max((a.as_f64().unwrap_or(f64::NAN) - b.as_f64().unwrap_or(0.0)).abs() / scale);
        }
    }
    assert!(worst < 1e-9, "identified torques off the robot's by {worst:e}");
    assert!(std::fs::read_to_string(&plot).expect("plotted").contains("<svg"));
    // The written spec checks like any spec.
    let out = bin().args(["check", &identified, "--samples", "50"]).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn identify_reports_bad_data_by_line() {
    let log = temp_file(
        "bad-data",
        "log.jsonl",
        "{\"q\":[0,0,0,0],\"qd\":[0,0,0,0],\"qdd\":[0,0,0,0]}\nnot json\n",
    );
    let out =
        bin().args(["identify", &spec(), &log, "--fixed-base", "-o", "/dev/null"]).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("line 1: no `tau`") && err.contains("line 2: not a JSON object"), "{err}");
    // Too little data for the base parameters.
    let few = temp_file(
        "few",
        "log.jsonl",
        "{\"q\":[0,0,0,0],\"qd\":[0,0,0,0],\"qdd\":[0,0,0,0],\"tau\":[0,0,0,0]}\n",
    );
    let out =
        bin().args(["identify", &spec(), &few, "--fixed-base", "-o", "/dev/null"]).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("log at least"), "{err}");
}

#[test]
fn simulate_from_flags_runs_the_passive_leg_and_logs_every_step() {
    let log = temp_file("simulate", "run.jsonl", "");
    let svg = temp_file("simulate", "run.svg", "");
    let args = ["simulate", &spec(), "--q0", "0,0.3,-0.6,0.3", "--qd0", "1,-0.5,0.8,2", "--duration", "0.05"];
    let out = bin().args(args).args(["--dt", "1e-4", "-o", &log, "--plot", &svg]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("500 steps of 0.0001 s (RK4)") && text.contains("wrote 501 samples"), "{text}");
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&log)
        .expect("log")
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(lines.len(), 501);
    assert_eq!(lines[0]["q"], serde_json::json!([0.0, 0.3, -0.6, 0.3]));
    assert!((lines[500]["t"].as_f64().expect("t") - 0.05).abs() < 1e-12);
    // No motor, no ground: the torques and the ground force stay zero; the springs act.
    assert!(lines.iter().all(|l| l["tau"] == serde_json::json!([0.0, 0.0, 0.0, 0.0])));
    assert!(lines.iter().all(|l| l["ground_force"] == serde_json::json!([0.0, 0.0, 0.0])));
    assert!(std::fs::read_to_string(&svg).expect("picture").contains("<svg"));
    // Every 10th step and the last.
    let out =
        bin().args(args).args(["--dt", "1e-4", "-o", &log, "--log-every", "10"]).output().expect("runs");
    assert!(out.status.success());
    assert_eq!(std::fs::read_to_string(&log).expect("log").lines().count(), 51);
}

#[test]
fn simulate_refuses_what_it_cannot_run_and_says_where() {
    let log = temp_file("simulate-bad", "run.jsonl", "");
    let run = |args: &[&str]| {
        let out = bin().args(["simulate", &spec(), "-o", &log]).args(args).output().expect("runs");
        (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (ok, err) = run(&["--duration", "1", "--dt", "1e-3"]);
    assert!(!ok && err.contains("option `q0`"), "{err}");
    let (ok, err) = run(&["--q0", "0,0.3,-0.6", "--duration", "1", "--dt", "1e-3"]);
    assert!(!ok && err.contains("3 numbers given, the spec has 4 joints"), "{err}");
    let scenario = temp_file(
        "simulate-bad",
        "scenario.yaml",
        "duration: 1\ndt: -1e-3\nintegrator: rk5\nstart: {q: [0, 0.3, -0.6]}\nground: {stifness: 1}\ncontroller: {pd: {kp: 1}, gait: {}}\n",
    );
    let (ok, err) = run(&[&scenario]);
    assert!(!ok, "{err}");
    for wanted in [
        "scenario.yaml:2:5: dt: -0.001 is not allowed",
        "scenario.yaml:3:13: integrator: `rk5` is not one of rk4, semi_implicit_euler",
        "scenario.yaml:4:12: start q must have 4 entries, found 3",
        "scenario.yaml:5:10: unknown key `stifness` in `ground` (did you mean `stiffness`?)",
        "give exactly one of `pd` and `gait` (both are)",
    ] {
        assert!(err.contains(wanted), "missing `{wanted}` in\n{err}");
    }
    // The paper's leg has a moving base; a fixed-base leg's scenario has no body motion.
    let rig = temp_file(
        "simulate-bad",
        "rig.yaml",
        &std::fs::read_to_string(spec()).expect("spec").replacen("body:\n", "body:\n  base: fixed\n", 1),
    );
    let scenario = temp_file(
        "simulate-bad",
        "moving.yaml",
        "duration: 1\ndt: 1e-3\nstart: {q: [0, 0, 0, 0]}\nbody: {velocity: [1, 0, 0]}\n",
    );
    let out = bin().args(["simulate", &rig, &scenario, "-o", &log]).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("moving.yaml:4:7: `body`: the spec's leg is on a fixed base"),
        "{err}"
    );
}

#[test]
fn design_lowers_the_objective_and_writes_a_spec_that_checks() {
    let best = temp_file("design", "best.yaml", "");
    let svg = temp_file("design", "design.svg", "");
    let task = spec_named("specs/tasks/wright1999_walk.yaml");
    let out = bin().args(["design", &spec(), &task, "-o", &best, "--plot", &svg]).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    // The sensitivity of the objective to every parameter, then the optimum.
    assert!(
        text.contains("its sensitivity to each parameter")
            && text.contains("x_C2")
            && text.contains("(converged)"),
        "{text}"
    );
    let objective =
        text.lines().find(|l| l.starts_with("objective: ") && l.contains('→')).expect("before and after");
    let numbers: Vec<f64> = objective
        .trim_start_matches("objective: ")
        .split(['→', '('])
        .take(2)
        .map(|v| v.trim().parse().expect("a number"))
        .collect();
    assert!(numbers[1] < numbers[0], "{objective}");
    let out = bin().args(["check", &best, "--samples", "200"]).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(std::fs::read_to_string(&svg).expect("picture").contains("the design"));
}

/// A vehicle spec in a fresh temporary directory beside a copy of the quadruped leg.
fn vehicle_file(tag: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("leg-codegen-cli-vehicle-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::copy(spec_named("specs/quadruped.yaml"), dir.join("quadruped.yaml")).expect("copies");
    let path = dir.join("vehicle.yaml");
    std::fs::write(&path, text).expect("writes");
    path.to_string_lossy().into_owned()
}

#[test]
fn check_and_generate_take_a_vehicle() {
    let out = bin()
        .args(["check", &spec_named("specs/quadruped_vehicle.yaml"), "--samples", "50"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    for o in ["mass_matrix", "contact_forward_dynamics", "centroidal_momentum_matrix"] {
        assert!(text.lines().any(|l| l.starts_with(o) && l.contains(" ok")), "{o}: {text}");
    }
    let out = bin().args(["generate", &spec_named("specs/quadruped_vehicle.yaml")]).output().expect("runs");
    let code = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && code.starts_with("// @generated"), "{code}");
    assert!(code.contains("pub fn contact_forward_dynamics<T: ::leg_kernel::Scalar>("), "{code}");
    // What a vehicle cannot be is refused, naming the option.
    let out = bin()
        .args(["generate", &spec_named("specs/quadruped_vehicle.yaml"), "--lang", "c"])
        .output()
        .expect("runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("lang"));
}

#[test]
fn a_vehicles_errors_are_located() {
    let text = "vehicle:\n  name: v\n  body: { mass: 5.0, inertia: [0.1, 0.1, 0.1] }\n  gravity: [0, 0, -9.81]\n  legs:\n    - { name: RF, spec: quadruped.yaml }\n    - { name: LF, mirror: RX }\n    - { name: LH, spec: nowhere.yaml }\n    - { name: RH }\n";
    let path = vehicle_file("errors", text);
    let out = bin().args(["check", &path]).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains(":7:") && err.contains("`mirror: RX`") && err.contains("`RF`"), "{err}");
    assert!(err.contains(":8:") && err.contains("nowhere.yaml"), "{err}");
    assert!(err.contains(":9:") && err.contains("exactly one of `spec`"), "{err}");
}

#[test]
fn a_robot_imports_as_a_vehicle_that_checks_and_evaluates() {
    let out = bin()
        .args([
            "import",
            &robot("solo12.urdf"),
            "--vehicle",
            "--base",
            "base_link",
            "--feet",
            "FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT",
        ])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let path = temp_file("solo-vehicle", "solo.yaml", &String::from_utf8_lossy(&out.stdout));
    let check = bin().args(["check", &path, "--samples", "30"]).output().expect("runs");
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stdout));
    // At rest in the air with the motors off: the body falls at g and the joints stay.
    let q = "[0,0.8,-1.6,0,0.8,-1.6,0,-0.8,1.6,0,-0.8,1.6]";
    let zeros = "[0,0,0,0,0,0,0,0,0,0,0,0]";
    let line = format!(
        "{{\"attitude\":[1,0,0,0],\"v\":[0,0,0],\"omega\":[0,0,0],\"q\":{q},\"qd\":{zeros},\"tau\":{zeros},\"contacts\":[[0,0,0],[0,0,0],[0,0,0],[0,0,0]]}}\n{{\"q\":{q}}}\n"
    );
    let (ok, lines, _) = eval(&["eval", &path, "--outputs", "forward_dynamics"], &line);
    assert!(!ok, "the second line lacks fields");
    let acc = lines[0]["forward_dynamics"].as_array().expect("an answer");
    assert!((acc[2].as_f64().expect("a number") + 9.81).abs() < 1e-12, "{acc:?}");
    assert!(acc[6..].iter().all(|a| a.as_f64().expect("a number").abs() < 1e-10), "{acc:?}");
    assert_eq!(lines[1]["field"], "attitude", "{:?}", lines[1]);
    // A leg's option is refused with `--vehicle`.
    let out = bin()
        .args([
            "import",
            &robot("solo12.urdf"),
            "--vehicle",
            "--base",
            "base_link",
            "--feet",
            "FL_FOOT",
            "--fixed-base",
        ])
        .output()
        .expect("runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("fixed-base"));
}
