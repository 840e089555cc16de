//! Hostile input, one test per class of failure (issue 20): the project's own reproducers,
//! the large ones generated here. The binary must answer every one with a clear, located error
//! or a valid result: never a crash (a panic exits 101, a stack overflow aborts with 134), never
//! a hang (each run has a watchdog that fails the test instead), never exit 0 with a wrong or
//! invalid result.

use std::io::{Read, Write};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_leg-codegen"))
}

/// A fresh temporary directory for one test.
fn dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("leg-codegen-hostile-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write(tag: &str, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir(tag).join(name);
    std::fs::write(&p, bytes).expect("writes");
    p.to_string_lossy().into_owned()
}

/// Runs `args` with `input` on standard input; a run that has not ended after `limit` is
/// killed and fails the test (a hang is a failure, not a slow pass).
fn run_with(args: &[&str], input: &[u8], limit: Duration) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut stdin = child.stdin.take().expect("stdin");
    let input = input.to_vec();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let (mut out, mut err) = (child.stdout.take().expect("stdout"), child.stderr.take().expect("stderr"));
    let readers = (
        std::thread::spawn(move || {
            let mut b = Vec::new();
            let _ = out.read_to_end(&mut b);
            b
        }),
        std::thread::spawn(move || {
            let mut b = Vec::new();
            let _ = err.read_to_end(&mut b);
            b
        }),
    );
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waits") {
            break s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("`leg-codegen {}` ran past {limit:?}: a hang", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = feeder.join();
    Output { status, stdout: readers.0.join().expect("stdout"), stderr: readers.1.join().expect("stderr") }
}

fn run(args: &[&str]) -> Output {
    run_with(args, b"", Duration::from_secs(120))
}

/// The run failed cleanly: exit status 1, an error on standard error, no panic or abort.
fn refused(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "exit status {:?}; stderr: {err}", out.status);
    assert!(!err.contains("panicked") && !err.contains("overflow"), "{err}");
    assert!(err.contains("error"), "{err}");
    err
}

/// The run refused a command-line value (clap's usage error, status 2) naming the flag.
fn flag_refused(out: &Output, flag: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(flag), "{err}");
    err
}

const ONE_LINK: &str = "name: one
parameters:
  L: { value: 0.3, unit: m }
  m: { value: 1.0, unit: kg }
body:
  gravity: 9.81
  shoulder: [0, 0, 0]
links:
  - axis: [0, 0, 1]
    tip: [L, 0, 0]
    com: [0.1, 0, 0]
    mass: m
    inertia: [0.001, 0.01, 0.01]
";

fn spec_with(tag: &str, extra: &str) -> String {
    write(tag, "spec.yaml", format!("{ONE_LINK}{extra}"))
}

#[test]
fn class_1_deep_formulas_are_located_errors_not_stack_overflows() {
    let n = 9000;
    let cases = [
        ("parens", format!("outputs:\n  o: \"{}q1{}\"\n", "(".repeat(3700), ")".repeat(3700))),
        ("sum", format!("outputs:\n  o: \"{}\"\n", vec!["q1"; n].join(" + "))),
        ("minus", format!("outputs:\n  o: \"{}q1\"\n", "-".repeat(n))),
        ("calls", format!("outputs:\n  o: \"{}q1{}\"\n", "sin(".repeat(3000), ")".repeat(3000))),
    ];
    for (tag, extra) in cases {
        let err = refused(&run(&["generate", &spec_with(tag, &extra)]));
        assert!(
            err.contains("spec.yaml:15:") && err.contains("nested deeper than 200 levels"),
            "{tag}: {err}"
        );
        // The formula is quoted by its start, not in full.
        assert!(err.len() < 2000, "{tag}: {} bytes of message", err.len());
    }
    // A chain of 12,000 definitions is a valid spec: lowered in order, without recursion.
    let chain: String = (1..12_000).map(|i| format!("  d{i}: d{} + q1 * q1\n", i - 1)).collect();
    let out = run(&[
        "generate",
        &spec_with("chain", &format!("definitions:\n  d0: q1\n{chain}outputs:\n  o: sin(d11999)\n")),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // A cycle of 7,000 definitions is one located error, its names elided.
    let cycle: String = (0..7000).map(|i| format!("  d{i}: d{} + 1\n", (i + 1) % 7000)).collect();
    let err = refused(&run(&[
        "generate",
        &spec_with("cycle", &format!("definitions:\n{cycle}outputs:\n  o: d0\n")),
    ]));
    assert!(err.contains("definition cycle of 7000 definitions: d0 → d1") && err.contains("→ … →"), "{err}");
}

#[test]
fn class_1_extreme_values_and_closed_outputs_do_not_panic() {
    // Gravity of 1e154: refused where it is written, not a panic in emission.
    let g = write("g154", "spec.yaml", ONE_LINK.replace("gravity: 9.81", "gravity: 1e154"));
    let err = refused(&run(&["generate", "--derived", &g]));
    assert!(err.contains("spec.yaml:6:12: `body.gravity`"), "{err}");
    let g = write("g1e4", "spec.yaml", ONE_LINK.replace("gravity: 9.81", "gravity: 1e4"));
    assert!(refused(&run(&["generate", "--derived", &g])).contains("largest magnitude a spec may hold"));
    // A reader that stops reading: the command ends quietly.
    let spec = write("pipe", "spec.yaml", ONE_LINK);
    let mut child = bin()
        .args(["generate", "--derived", &spec])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut first = [0u8; 10];
    child.stdout.take().expect("stdout").read_exact(&mut first).expect("ten bytes");
    let out = child.wait_with_output().expect("ends");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    // A full device: an error naming standard output.
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let out = bin().args(["generate", &spec]).stdout(full).output().expect("runs");
        let err = refused(&out);
        assert!(err.contains("cannot write standard output: No space left"), "{err}");
    }
}

/// Joint-space trajectory lines on a rig for the paper's leg, with torques from its kernel.
fn rig_log(tag: &str, tau: impl Fn(f64) -> f64) -> (String, String) {
    let paper = format!("{}/../specs/wright1999.yaml", env!("CARGO_MANIFEST_DIR"));
    let traj = write(tag, "traj.jsonl", "");
    let out = run(&["excite", &paper, "-o", &traj, "--period", "4", "--rate", "25", "--iterations", "30"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines = std::fs::read_to_string(&traj).expect("written");
    let air: String = lines.lines().map(|l| format!("{},\"fg\":[0,0,0]}}\n", &l[..l.len() - 1])).collect();
    let out = run_with(
        &["eval", "--derived", "--fixed-base", "--outputs", "inverse_dynamics", &paper],
        air.as_bytes(),
        Duration::from_secs(60),
    );
    let torques = String::from_utf8_lossy(&out.stdout).into_owned();
    let log: String = lines
        .lines()
        .zip(torques.lines())
        .map(|(l, t)| {
            let mut v: serde_json::Value = serde_json::from_str(l).expect("json");
            let t: serde_json::Value = serde_json::from_str(t).expect("json");
            let scaled: Vec<f64> = t["inverse_dynamics"]
                .as_array()
                .expect("τ")
                .iter()
                .map(|x| tau(x.as_f64().expect("n")))
                .collect();
            v["tau"] = serde_json::json!(scaled);
            format!("{v}\n")
        })
        .collect();
    (paper, write(tag, "log.jsonl", log))
}

#[test]
fn class_2_identification_on_degenerate_data_ends_with_a_reason() {
    let identify = |paper: &str, log: &str| run(&["identify", paper, log, "--fixed-base", "-o", "/dev/null"]);
    let (paper, zero) = rig_log("zero", |_| 0.0);
    assert!(refused(&identify(&paper, &zero)).contains("no information on the inertials"));
    let (paper, flipped) = rig_log("flip", |t| -t);
    assert!(
        refused(&identify(&paper, &flipped))
            .contains("no physically consistent leg reproduces these torques")
    );
    let (paper, huge) = rig_log("huge", |t| t * 1e20);
    assert!(refused(&identify(&paper, &huge)).contains("beyond the largest a log may hold"));
    // One sample with q̇ = 1e300: refused at its line, quickly.
    let one = "{\"q\":[0,0,0,0],\"qd\":[1e300,0,0,0],\"qdd\":[0,0,0,0],\"tau\":[0,0,0,0]}\n";
    let err = refused(&identify(&paper, &write("qd300", "log.jsonl", one)));
    assert!(err.contains("line 1: `qd` entry 1 is 1e300"), "{err}");
    // Duplicate fields and a time stamp that is not a number are bad lines.
    let dup = "{\"t\":\"noon\",\"q\":[0,0,0,0],\"qd\":[0,0,0,0],\"qdd\":[0,0,0,0],\"tau\":[0,0,0,0]}\n{\"q\":[0,0,0,0],\"q\":[1,1,1,1],\"qd\":[0,0,0,0],\"qdd\":[0,0,0,0],\"tau\":[0,0,0,0]}\n";
    let err = refused(&identify(&paper, &write("dup", "log.jsonl", dup)));
    assert!(err.contains("line 1: field `t`") && err.contains("line 2: field `q` is given twice"), "{err}");
    // A log that is not UTF-8: the bad line is named.
    let bytes = b"{\"q\":[0,0,0,0]}\n\xff\xfe\n".to_vec();
    assert!(refused(&identify(&paper, &write("utf8", "log.jsonl", bytes))).contains("line 2: not UTF-8"));
}

#[test]
fn class_2_excite_settings_are_bounded() {
    let paper = format!("{}/../specs/wright1999.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = write("excite", "t.jsonl", "");
    flag_refused(&run(&["excite", &paper, "-o", &out, "--period", "0"]), "--period");
    flag_refused(&run(&["excite", &paper, "-o", &out, "--rate", "nan"]), "--rate");
    let err = refused(&run(&["excite", &paper, "-o", &out, "--period", "1e6"]));
    assert!(err.contains("the period must be above 0 and at most"), "{err}");
    let err = refused(&run(&["excite", &paper, "-o", &out, "--harmonics", "0"]));
    assert!(err.contains("harmonics per joint must be from 1"), "{err}");
}

/// A URDF of `n` links on a chain: `base`, then `n − 2` massless links on fixed joints, then a
/// hip and a knee.
fn long_urdf(n: usize) -> String {
    let mut s = String::from("<robot name=\"long\">\n<link name=\"base\"/>\n");
    let inertial = "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>";
    let mut parent = "base".to_string();
    for i in 0..n.saturating_sub(3) {
        s.push_str(&format!("<link name=\"d{i}\"/>\n<joint name=\"f{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"d{i}\"/><origin xyz=\"0 0 0.0001\"/></joint>\n"));
        parent = format!("d{i}");
    }
    for (j, l) in [("hip", "thigh"), ("knee", "shank")] {
        s.push_str(&format!("<link name=\"{l}\">{inertial}</link>\n<joint name=\"{j}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{l}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"));
        parent = l.to_string();
    }
    s.push_str("</robot>\n");
    s
}

#[test]
fn class_2_sizes_are_linear_or_limited() {
    // 100,000 links (an 11 MB URDF): a quadratic import did not finish in minutes.
    let urdf = write("long", "long.urdf", long_urdf(100_000));
    let out = run_with(
        &["import", &urdf, "--base", "base", "--foot", "shank", "-o", "/dev/null"],
        b"",
        Duration::from_secs(60),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // 13 joints: over the stated limit, refused where the links are.
    let links: String = (0..13)
        .map(|_| "  - axis: [0, 0, 1]\n    tip: [0.1, 0, 0]\n    com: [0.05, 0, 0]\n    mass: 1\n    inertia: [0.001, 0.01, 0.01]\n")
        .collect();
    let spec = write(
        "joints",
        "spec.yaml",
        format!("name: long\nbody:\n  gravity: 9.81\n  shoulder: [0, 0, 0]\nlinks:\n{links}"),
    );
    let err = refused(&run(&["generate", "--derived", &spec]));
    assert!(err.contains("spec.yaml:6:3: `links` has 13 links: at most 12 are supported"), "{err}");
    // A 5 MB line is answered with an error (the rest of it never held), and the next line
    // still gets its answer.
    let paper = format!("{}/../specs/wright1999.yaml", env!("CARGO_MANIFEST_DIR"));
    let mut input = format!("{{\"q\":[{}1]}}\n", "1,".repeat(2_500_000)).into_bytes();
    input.extend_from_slice(b"{\"q\":[0,0,0,0]}\n");
    let out =
        run_with(&["eval", "--derived", "--outputs", "mass_matrix", &paper], &input, Duration::from_secs(60));
    let answers: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(answers.len(), 2);
    assert!(
        answers[0]["error"].as_str().is_some_and(|e| e.contains("over the limit of 1048576")),
        "{answers:?}"
    );
    assert!(answers[1]["mass_matrix"].is_array(), "{answers:?}");
}

/// A URDF of a two-joint leg, with `hip_link` and `thigh_inertial` as given.
fn leg_urdf(hip_name: &str, thigh_inertial: &str) -> String {
    format!(
        "<robot name=\"leg\">
<link name=\"base\"/>
<link name=\"thigh\">{thigh_inertial}</link>
<link name=\"shank\"><inertial><mass value=\"0.5\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>
<joint name=\"{hip_name}\" type=\"revolute\"><parent link=\"base\"/><child link=\"thigh\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>
<joint name=\"knee\" type=\"revolute\"><parent link=\"thigh\"/><child link=\"shank\"/><origin xyz=\"0 0 -0.3\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>
</robot>
"
    )
}

const THIGH: &str = "<inertial><mass value=\"1\"/><inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.01\"/></inertial>";

fn import(tag: &str, urdf: &str, extra: &[&str]) -> Output {
    let path = write(tag, "leg.urdf", urdf);
    let mut args = vec!["import", path.as_str(), "--base", "base", "--foot", "shank"];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn class_3_urdf_values_are_never_silently_wrong() {
    // A name with a line break cannot inject a key: it is quoted, and its comment escaped.
    let out = import(
        "newline",
        &leg_urdf("hip&#10;    spring: { stiffness: 1, rest_angle: 0, damping: 0 }", THIGH),
        &[],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let yaml = String::from_utf8_lossy(&out.stdout);
    assert!(!yaml.lines().any(|l| l.trim_start().starts_with("spring:")), "{yaml}");
    let spec = leg_codegen::parse_spec(&yaml, "imported.yaml".as_ref()).expect("reads back");
    assert!(spec.links[0].name.contains('\n') && spec.links[0].spring.is_none());
    // Missing or misspelt inertial values are errors where they are.
    let cases = [
        (
            "no-inertia",
            "<inertial><mass value=\"1\"/></inertial>",
            "leg.urdf:3:20: link `thigh`'s <inertial> has no <inertia>",
        ),
        (
            "no-value",
            "<inertial><mass/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>",
            "<mass> has no `value`",
        ),
        (
            "misspelt",
            "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izx=\"1\"/></inertial>",
            "<inertia> has no `izz` (is `izx` a misspelling of it?)",
        ),
        (
            "no-iyz",
            "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" izz=\"1\"/></inertial>",
            "<inertia> has no `iyz`",
        ),
        (
            "mass-1e39",
            "<inertial><mass value=\"1e39\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>",
            "link `thigh`'s mass: 1e39 kg is beyond the largest magnitude",
        ),
    ];
    for (tag, inertial, want) in cases {
        let err = refused(&import(tag, &leg_urdf("hip", inertial), &[]));
        assert!(err.contains(want), "{tag}: {err}");
    }
}

#[test]
fn class_3_generated_code_is_rust_and_fits_f32() {
    // Literals are refused as the spec is read; constants the formulas compute, as they are
    // lowered (a spec with errors of the first kind is not lowered).
    let literals = "outputs:\n  d: 1e39 * q1\n  e: 1e-300 * q1\n";
    let err = refused(&run(&["generate", &spec_with("literals", literals)]));
    for (line, what) in
        [(15, "constant `1e39` is outside f32's range"), (16, "constant `1e-300` is outside f32's range")]
    {
        assert!(err.contains(&format!("spec.yaml:{line}:6: {what}")), "{line} {what}: {err}");
    }
    let computed =
        "outputs:\n  a: q1 / 0\n  b: asin(2) + q1\n  c: 1e30 * 1e30 * q1\n  f: \"[q1, sqrt(-1)]\"\n";
    let err = refused(&run(&["generate", &spec_with("computed", computed)]));
    for (at, what) in [
        ("15:6", "computes inf at generation time"),
        ("16:6", "computes NaN at generation time"),
        ("17:6", "computes the constant 1.000e60, outside f32's range"),
        ("18:12", "computes NaN at generation time"),
    ] {
        assert!(err.contains(&format!("spec.yaml:{at}: this {what}")), "{at} {what}: {err}");
    }
}

#[test]
fn class_3_and_4_eval_answers_every_line_in_order() {
    let paper = format!("{}/../specs/wright1999.yaml", env!("CARGO_MANIFEST_DIR"));
    let body = "\"qd\":[0,0,0,0],\"qdd\":[0,0,0,0],\"omega0\":[0,0,0],\"alpha0\":[0,0,0],\"r0dd\":[0,0,0],\"fg\":[0,0,0]";
    let good = format!("{{\"q\":[0.1,0.2,0.3,0.4],\"euler\":[0,0,0],{body}}}");
    let mut input = Vec::new();
    input.extend_from_slice(format!("\u{feff}{good}\n").as_bytes()); // 1: a BOM on the first line
    input.extend_from_slice(b"\n"); // 2: blank
    input.extend_from_slice(b"{\"q\":[0,0,0,0],\"q\":[1,1,1,1]}\n"); // 3: a duplicate key
    input.extend_from_slice(b"\xff\xfe\n"); // 4: not UTF-8
    let overflow = "{\"q\":[0.1,0.2,0.3,0.4],\"euler\":[0,0,0],\"qd\":[1e200,1e200,0,0],\"qdd\":[0,0,0,0],\"omega0\":[0,0,0],\"alpha0\":[0,0,0],\"r0dd\":[0,0,0],\"fg\":[0,0,0]}\n";
    input.extend_from_slice(overflow.as_bytes()); // 5: overflow
    input.extend_from_slice(format!("{good}\n").as_bytes()); // 6
    let out = run_with(
        &["eval", "--derived", "--outputs", "inverse_dynamics", &paper],
        &input,
        Duration::from_secs(60),
    );
    assert!(!out.status.success());
    let answers: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(answers.len(), 6, "{answers:?}");
    let error = |i: usize| answers[i]["error"].as_str().unwrap_or_default().to_string();
    assert!(answers[0]["tau"].is_array() && answers[5]["tau"].is_array(), "{answers:?}");
    assert!(error(1).contains("blank") && answers[1]["line"] == 2, "{answers:?}");
    assert!(error(2).contains("field `q` is given twice"), "{answers:?}");
    assert!(error(3).contains("not UTF-8"), "{answers:?}");
    assert!(
        error(4).contains("is inf at this state") || error(4).contains("is NaN at this state"),
        "{answers:?}"
    );
    // Attitudes that are not rotations.
    let quaternion = |q: &str| format!("{{\"q\":[0,0,0,0],\"quaternion\":{q},{body}}}\n");
    let input = format!("{}{}", quaternion("[0,0,0,0]"), quaternion("[1,0,0,0]"));
    let out = run_with(
        &["eval", "--derived", "--attitude", "quaternion", "--outputs", "inverse_dynamics", &paper],
        input.as_bytes(),
        Duration::from_secs(60),
    );
    let answers: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert!(
        answers[0]["error"].as_str().is_some_and(|e| e.contains("its length is 0e0, not 1")),
        "{answers:?}"
    );
    assert!(answers[1]["tau"].is_array(), "{answers:?}");
}

#[test]
fn class_4_errors_are_where_the_problem_is() {
    // A problem of the URDF is reported at its line of the URDF, not of the spec made from it.
    let zero_axis = leg_urdf("hip", THIGH).replace(
        "<child link=\"thigh\"/><axis xyz=\"0 1 0\"/>",
        "<child link=\"thigh\"/><axis xyz=\"0 0 0\"/>",
    );
    let err = refused(&import("axis", &zero_axis, &[]));
    assert!(err.contains("leg.urdf:5:") && err.contains("joint `hip` has a zero axis"), "{err}");
    // A bad flag is the flag's error.
    flag_refused(&import("gravity", &leg_urdf("hip", THIGH), &["--gravity", "nan,0,0"]), "--gravity");
    flag_refused(&import("offset", &leg_urdf("hip", THIGH), &["--foot-offset", "inf,0,0"]), "--foot-offset");
    let err = refused(&import("gravity-big", &leg_urdf("hip", THIGH), &["--gravity", "0,0,-1e5"]));
    assert!(err.contains("option `gravity`"), "{err}");
    flag_refused(&run(&["check", &spec_with("samples", ""), "--samples", "0"]), "--samples");
    // Files that are not UTF-8 are located at their first bad byte.
    let spec = write("utf8", "spec.yaml", [ONE_LINK.as_bytes(), b"description: \xff\n"].concat());
    assert!(refused(&run(&["generate", &spec])).contains("spec.yaml:14:14: not UTF-8 text: byte 0xff"));
    let urdf = write(
        "utf8-urdf",
        "leg.urdf",
        [b"<robot name=\"x\">\n<link name=\"\xc3\x28\"/>".as_slice(), b"</robot>"].concat(),
    );
    assert!(
        refused(&run(&["import", &urdf, "--base", "a", "--foot", "b"])).contains("leg.urdf:2:13: not UTF-8")
    );
    // A byte-order mark is not part of the first key.
    let bom = write("bom", "spec.yaml", format!("\u{feff}{ONE_LINK}"));
    assert!(run(&["generate", "--derived", &bom]).status.success());
}

#[test]
fn class_5_a_vanishing_output_is_judged_on_the_legs_scale() {
    // One joint about z: its velocity torques are exactly zero in the kernel and a few ulps in
    // the reference; measured against the leg's torque scale, not their own.
    let out = run(&["check", &spec_with("one-link", ""), "--samples", "300"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    let line = text.lines().find(|l| l.starts_with("velocity_terms")).expect("listed");
    assert!(line.ends_with(" ok"), "{line}");
}

#[test]
fn genuine_inertia_violations_warn_and_repair() {
    let romeo = format!("{}/../tests/urdf/romeo_laas_small.urdf", env!("CARGO_MANIFEST_DIR"));
    let args = [
        "import",
        romeo.as_str(),
        "--base",
        "body",
        "--foot",
        "LAnkleRollCollision_shape",
        "--lock",
        "--fixed-base",
    ];
    let kept = run(&args);
    let err = String::from_utf8_lossy(&kept.stderr);
    assert!(kept.status.success(), "{err}");
    assert!(
        err.contains("warning: link `LHipPitch_link` (line 359): its inertia is not positive semi-definite"),
        "{err}"
    );
    let yaml = String::from_utf8_lossy(&kept.stdout);
    assert!(yaml.contains("inertia_accepted: \"imported as it is from romeo_laas_small.urdf: it breaks positive semi-definiteness by 2.720e-3 kg·m²\""), "{yaml}");
    let repaired = run(&[&args[..], &["--repair-inertia"]].concat());
    let err = String::from_utf8_lossy(&repaired.stderr);
    assert!(err.contains("repaired (--repair-inertia) to the nearest consistent one, entries changed by up to 5.746e-3 kg·m²"), "{err}");
    assert!(!String::from_utf8_lossy(&repaired.stdout).contains("inertia_accepted"));
    for (tag, out) in [("kept", kept), ("repaired", repaired)] {
        let spec = write(tag, "romeo.yaml", &out.stdout);
        let checked = run(&["check", &spec, "--samples", "100"]);
        assert!(checked.status.success(), "{tag}: {}", String::from_utf8_lossy(&checked.stdout));
    }
    // By hand, an inertia no rigid body has is an error, and `inertia_accepted` on a
    // consistent one is too.
    let bad = ONE_LINK.replace("inertia: [0.001, 0.01, 0.01]", "inertia: [0.001, 0.001, 0.01]");
    assert!(
        refused(&run(&["generate", &write("hand", "spec.yaml", &bad)]))
            .contains("violates the triangle inequality")
    );
    let needless = format!("{ONE_LINK}    inertia_accepted: \"why\"\n");
    assert!(refused(&run(&["generate", &write("needless", "spec.yaml", needless)])).contains("drop the key"));
}
