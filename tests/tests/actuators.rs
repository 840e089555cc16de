//! Geared actuators and joint friction (docs/spec.md, "Actuators"): the paper's leg, the
//! quadruped and TALOS's 6-joint leg (imported from its URDF), each with gears, rotors of both
//! models and friction, against the numeric reference (whose rotors are bodies of their own);
//! the reflected model is the rigid one with H + diag(N² I_rotor) to the bit; the full model's
//! kinetic energy is the links' plus the rotors' from the kinematics; forward dynamics inverts
//! inverse dynamics; and a spec's actuator section is refused, located, when it is not one.

use leg_codegen::spec::{Actuator, CoulombLaw, Quantity, RotorInertia, RotorModel, Spec};
use leg_codegen::state::State;
use leg_codegen::urdf::ImportOptions;
use leg_codegen::validate::check::{Settings, check, evaluate};
use leg_codegen::validate::reference::Chain;
use leg_codegen::{Base, Form, Options};
use nalgebra::{DMatrix, DVector};

/// Gears, rotors and friction of the size of a small quadruped's on every joint: gear ratios
/// 6 to 10, rotors of 3e-5 to 6e-5 kg·m², b = 0.02–0.05 N·m·s/rad, f_c = 0.2–0.4 N·m, and
/// for the full model a rotor axis off the joint's (a belt drive) on the second joint.
fn geared(spec: &Spec, model: RotorModel, law: CoulombLaw) -> Spec {
    let mut s = spec.clone();
    for (i, l) in s.links.iter_mut().enumerate() {
        let k = i as f64;
        l.actuator = Some(Actuator {
            gear_ratio: Quantity::Number(6.0 + k),
            inertia: RotorInertia::Rotor(Quantity::Number(3e-5 + 1e-5 * k)),
            rotor_axis: (model == RotorModel::Full && i == 1).then_some([0.6, 0.0, 0.8]),
            rotor_model: model,
            viscous: Quantity::Number(0.02 + 0.01 * k),
            coulomb: Quantity::Number(0.2 + 0.05 * k),
            coulomb_law: law,
            torque_constant: Some(Quantity::Number(0.07)),
        });
    }
    s
}

const SMOOTH: CoulombLaw = CoulombLaw::Tanh(Quantity::Number(0.05));

fn talos_leg() -> Spec {
    let path = std::path::Path::new("urdf/talos_reduced.urdf");
    leg_codegen::urdf::import(path, &ImportOptions::new("base_link", "left_sole_link")).expect("imports").spec
}

fn legs() -> Vec<(&'static str, Spec)> {
    vec![
        ("paper leg", leg_tests::wright()),
        ("quadruped", leg_tests::spec("quadruped")),
        ("TALOS leg", talos_leg()),
    ]
}

fn derived() -> Options {
    Options { form: Form::Derived, ..Options::default() }
}

/// Every output of the derived kernel of a geared leg, both rotor models and both friction
/// laws, against the reference: the outputs the reference computes directly to 1e-12 of their
/// scale (measured: below 3e-13), those it differences to their table tolerance. The full model
/// with the smooth law (the whole physics) at 10,000 states; the reflected model at 2,000 and
/// the sign law at 500, for CI's time.
fn geared_leg_agrees_with_the_reference(label: &str, spec: &Spec) {
    let mut worst = 0.0f64;
    for model in [RotorModel::Reflected, RotorModel::Full] {
        for law in [SMOOTH, CoulombLaw::Sign] {
            let s = geared(spec, model, law);
            let samples = match (model, law == SMOOTH) {
                (RotorModel::Full, true) => 10_000,
                (RotorModel::Reflected, true) => 2_000,
                (_, false) => 500,
            };
            let report =
                check(&s, &derived(), &Settings { samples, seed: 23, ranges: None }).expect("checks");
            assert!(report.failures(&[]).is_empty(), "{label} {model:?} {law:?}: {:?}", report.failures(&[]));
            // The spec's own formulas (the paper leg's foot angle and IK) are the rigid leg's
            // kinematics, checked in tests/kinematics.rs.
            for o in report.outputs.iter().filter(|o| o.error().is_some()) {
                let e = o.error().unwrap_or_default();
                let tol = leg_codegen::interface::Standard::get(&o.name)
                    .or_else(|| {
                        leg_codegen::interface::OutputGroup::get(&o.name).and_then(|g| g.standards().next())
                    })
                    .map_or(1e-12, |st| st.tolerance.0);
                let tol = if tol <= 1e-10 { 1e-12 } else { tol };
                assert!(e <= tol, "{label} {model:?} {law:?}: {} {e:e} > {tol:e}", o.name);
                if tol == 1e-12 {
                    worst = worst.max(e);
                }
            }
            assert!(report.outputs.iter().any(|o| o.name == "friction_torques"));
        }
    }
    eprintln!("{label}: largest error of the directly computed outputs {worst:.2e} of their scale");
}

#[test]
fn geared_paper_leg_agrees_with_the_reference() {
    geared_leg_agrees_with_the_reference("paper leg", &leg_tests::wright());
}

#[test]
fn geared_quadruped_agrees_with_the_reference() {
    geared_leg_agrees_with_the_reference("quadruped", &leg_tests::spec("quadruped"));
}

#[test]
fn geared_talos_leg_agrees_with_the_reference() {
    geared_leg_agrees_with_the_reference("TALOS leg", &talos_leg());
}

/// The reflected model is the rigid leg with N² I_rotor added to H's diagonal: the other
/// entries to the bit.
#[test]
fn reflected_armature_is_the_rigid_mass_matrix_plus_its_diagonal() {
    for (label, spec) in legs() {
        let s = geared(&spec, RotorModel::Reflected, SMOOTH);
        let (rigid, gear) = (
            leg_codegen::compile(&spec, &derived()).expect("compiles"),
            leg_codegen::compile(&s, &derived()).expect("compiles"),
        );
        let at = |m: &leg_codegen::Model| m.outputs.iter().position(|o| o.name == "mass_matrix").expect("H");
        let n = spec.dof();
        let chain = Chain::from_spec(&s);
        for x in leg_tests::samples(&chain, 200, 7) {
            let (h0, h1) = (&evaluate(&rigid, &x)[at(&rigid)], &evaluate(&gear, &x)[at(&gear)]);
            for i in 0..n {
                for j in 0..n {
                    let d = chain.links[i].drive.as_ref().expect("geared").armature;
                    if i != j {
                        assert_eq!(h1[i * n + j].to_bits(), h0[i * n + j].to_bits(), "{label} H[{i}][{j}]");
                        continue;
                    }
                    // The simplifier adds the armature to the constant part of H's diagonal
                    // entry (the inertias about the axis, folded) before the part that varies:
                    // one rounding in another place, at most an ulp or two of the entry.
                    let want = h0[i * n + i] + d;
                    assert!(
                        (h1[i * n + i] - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
                        "{label} H[{i}][{i}]"
                    );
                }
            }
        }
    }
}

/// ½ q̇ᵀ H q̇ of the full model on a resting body is the links' kinetic energy plus each
/// rotor's ½ I (a·ω_r)², ω_r = ω_parent + N q̇ a, from the kinematics alone (one rotor's axis
/// off its joint's).
#[test]
fn full_rotor_kinetic_energy_is_the_links_plus_the_rotors() {
    for (label, spec) in legs() {
        let s = geared(&spec, RotorModel::Full, SMOOTH);
        let model = leg_codegen::compile(&s, &derived()).expect("compiles");
        let at = model.outputs.iter().position(|o| o.name == "mass_matrix").expect("H");
        let chain = Chain::from_spec(&s);
        let n = s.dof();
        let mut worst = 0.0f64;
        for x in leg_tests::samples(&chain, 500, 11) {
            let h = DMatrix::from_row_slice(n, n, &evaluate(&model, &x)[at]);
            let qd = DVector::from(x.qd.clone());
            let from_h = 0.5 * qd.dot(&(&h * &qd));
            // Links' and rotors' energies from their velocities (tests/src/lib.rs).
            let want = leg_tests::kinetic_energy(&chain, &x.q, &x.qd);
            assert!(chain.links.iter().all(|l| l.drive.as_ref().is_some_and(|d| d.rotor.is_some())));
            worst = worst.max((from_h - want).abs() / want.abs().max(1e-12));
        }
        assert!(worst < 1e-13, "{label}: ½ q̇ᵀHq̇ differs from the energies by {worst:e}");
    }
}

/// forward_dynamics(inverse_dynamics(q̈)) = q̈ with friction and rotors (the smooth law), to
/// 1e-10 of |q̈| (H's condition number times a few ulps: the rotors make H better conditioned).
#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    for (label, spec) in legs() {
        for model in [RotorModel::Reflected, RotorModel::Full] {
            let s = geared(&spec, model, SMOOTH);
            let m = leg_codegen::compile(&s, &derived()).expect("compiles");
            let pos = |name: &str| m.outputs.iter().position(|o| o.name == name).expect(name);
            let (id, fd) = (pos("inverse_dynamics"), pos("forward_dynamics"));
            let chain = Chain::from_spec(&s);
            for x in leg_tests::states(&chain, s.body.base, 500, 5) {
                let tau = evaluate(&m, &x)[id].clone();
                let back = &evaluate(&m, &State { tau, ..x.clone() })[fd];
                let scale = x.qdd.iter().fold(1.0f64, |a, v| a.max(v.abs()));
                for (a, b) in back.iter().zip(&x.qdd) {
                    assert!((a - b).abs() <= 1e-10 * scale, "{label} {model:?}: q̈ {a} against {b}");
                }
            }
        }
    }
}

/// The drive's torques are what friction adds: inverse dynamics with friction minus without is
/// friction_torques, and the motor side is τ / N and τ / (N k_t).
#[test]
fn friction_and_motor_outputs_are_what_they_say() {
    let spec = leg_tests::spec("quadruped");
    let s = geared(&spec, RotorModel::Full, CoulombLaw::Sign);
    let mut no_friction = s.clone();
    for l in &mut no_friction.links {
        let a = l.actuator.as_mut().expect("geared");
        (a.viscous, a.coulomb) = (Quantity::Number(0.0), Quantity::Number(0.0));
    }
    let (m, m0) = (
        leg_codegen::compile(&s, &derived()).expect("compiles"),
        leg_codegen::compile(&no_friction, &derived()).expect("compiles"),
    );
    let pos = |m: &leg_codegen::Model, name: &str| m.outputs.iter().position(|o| o.name == name).expect(name);
    let chain = Chain::from_spec(&s);
    for x in leg_tests::states(&chain, s.body.base, 200, 3) {
        let (v, v0) = (evaluate(&m, &x), evaluate(&m0, &x));
        let (tau, tau0, f) = (
            &v[pos(&m, "inverse_dynamics")],
            &v0[pos(&m0, "inverse_dynamics")],
            &v[pos(&m, "friction_torques")],
        );
        for i in 0..3 {
            let d = chain.links[i].drive.as_ref().expect("geared");
            // f_c sign(q̇) + b q̇ on its own.
            let want = d.coulomb * x.qd[i].signum() + d.viscous * x.qd[i];
            assert!((f[i] - want).abs() <= 1e-15 * want.abs().max(1.0), "friction {} against {want}", f[i]);
            assert!((tau[i] - tau0[i] - f[i]).abs() <= 1e-12 * tau[i].abs().max(1.0));
            let motor = v[pos(&m, "motor_torques")][i];
            let current = v[pos(&m, "motor_currents")][i];
            assert!((motor * d.gear - tau[i]).abs() <= 1e-14 * tau[i].abs().max(1.0));
            assert!((current * d.gear * 0.07 - tau[i]).abs() <= 1e-14 * tau[i].abs().max(1.0));
        }
    }
    // A kernel whose joints lack a drive has no motor outputs; one without actuators no
    // friction output either.
    let rigid = leg_codegen::compile(&spec, &derived()).expect("compiles");
    assert!(!rigid.outputs.iter().any(|o| ["friction_torques", "motor_torques"].contains(&o.name.as_str())));
}

/// A fixed base: the first joint's rotor spins on the world, and check passes there too.
#[test]
fn fixed_base_geared_leg_agrees_with_the_reference() {
    let s = geared(&leg_tests::wright(), RotorModel::Full, SMOOTH);
    let opts = Options { base: Some(Base::Fixed), ..derived() };
    let report = check(&s, &opts, &Settings { samples: 2_000, seed: 3, ranges: None }).expect("checks");
    assert!(report.failures(&[]).is_empty(), "{:?}", report.failures(&[]));
}

fn refused(yaml_actuator: &str) -> String {
    let text = format!(
        "name: bad\nbody: {{ gravity: 9.81, shoulder: [0, 0, 0] }}\nlinks:\n  - axis: [0, 0, 1]\n    tip: [0.2, 0, 0]\n    com: [0.1, 0, 0]\n    mass: 1\n    inertia: [0.001, 0.01, 0.01]\n    actuator: {yaml_actuator}\n"
    );
    leg_codegen::parse_spec(&text, "bad.yaml".as_ref()).expect_err("refused").to_string()
}

#[test]
fn bad_actuator_sections_are_refused_where_they_are_written() {
    for (section, message) in [
        (
            "{ rotor_inertia: 1e-5, armature: 0.001 }",
            "bad.yaml:9:48: link 1 `actuator` has both `rotor_inertia` and `armature`",
        ),
        ("{ armature: 0.001, rotor_model: full }", "`rotor_model: full` needs `rotor_inertia`"),
        ("{ coulomb: 0.2, coulomb_law: tanh }", "`coulomb_law: tanh` needs `coulomb_epsilon`"),
        ("{ coulomb: 0.2, coulomb_epsilon: 0.1 }", "`coulomb_epsilon` applies to `coulomb_law: tanh` only"),
        ("{ viscous: -0.1 }", "bad.yaml:9:26: link 1 `actuator` `viscous`: -0.1 is negative"),
        ("{ gear_ratio: 0 }", "link 1 `actuator` `gear_ratio`: 0 is not allowed (a gear ratio is not 0"),
        ("{ coulomb_law: tanh, coulomb_epsilon: 0 }", "`coulomb_epsilon`: 0 is not allowed"),
        ("{ gear_ratoi: 6 }", "unknown key `gear_ratoi` in link 1 `actuator` (did you mean `gear_ratio`?)"),
        ("{ rotor_model: rigid }", "is one of reflected, full, found `rigid`"),
        ("{ rotor_axis: [1, 1, 0] }", "rotor_axis"),
        ("{ gear_ratio: 1e4 }", "beyond the largest magnitude"),
    ] {
        let msg = refused(section);
        assert!(msg.contains(message), "{section}: {msg}");
    }
}

#[test]
fn the_paper_form_refuses_a_geared_spec() {
    let s = geared(&leg_tests::wright(), RotorModel::Reflected, SMOOTH);
    let msg = leg_codegen::compile(&s, &Options::default()).expect_err("refused").to_string();
    assert!(msg.contains("declares an actuator, which the paper form's formulas"), "{msg}");
}

/// The geared quadruped of specs/ passes `check` (tests/spec_writer.rs reads it back as written).
#[test]
fn the_geared_quadruped_spec_checks_and_round_trips() {
    let s = leg_tests::spec("quadruped_geared");
    assert!(s.links.iter().all(|l| l.actuator.as_ref().is_some_and(|a| a.rotor_model == RotorModel::Full)));
    let report = check(&s, &derived(), &Settings { samples: 1_000, seed: 1, ranges: None }).expect("checks");
    assert!(report.failures(&[]).is_empty());
}

/// TALOS's left leg with its SRDF's rotors (Pinocchio's `<rotor_params>`: rotor inertia 1e-5
/// kg·m², gear ratio 100 on every leg joint): each joint's drive has them, H is the URDF's
/// leg's plus diag(N² I) = 0.1 kg·m² on the diagonal, and check passes.
#[test]
fn talos_leg_takes_its_rotors_from_its_srdf() {
    let mut opts = ImportOptions::new("base_link", "left_sole_link");
    opts.srdf = Some("urdf/talos.srdf".into());
    let imported = leg_codegen::urdf::import("urdf/talos_reduced.urdf".as_ref(), &opts).expect("imports");
    assert!(
        imported
            .notes
            .iter()
            .any(|n| n
                .contains("leg_left_4_joint`: rotor inertia 1e-5 kg·m² and gear ratio 100.0 from the SRDF")),
        "{:?}",
        imported.notes
    );
    let (geared, plain) = (&imported.spec, talos_leg());
    for l in &geared.links {
        let a = l.actuator.as_ref().expect("a drive");
        assert_eq!(
            (a.gear_ratio, a.inertia),
            (Quantity::Number(100.0), RotorInertia::Rotor(Quantity::Number(1e-5)))
        );
    }
    let (m0, m1) = (
        leg_codegen::compile(&plain, &derived()).expect("compiles"),
        leg_codegen::compile(geared, &derived()).expect("compiles"),
    );
    let at = |m: &leg_codegen::Model| m.outputs.iter().position(|o| o.name == "mass_matrix").expect("H");
    let chain = Chain::from_spec(geared);
    let n = geared.dof();
    for x in leg_tests::samples(&chain, 100, 13) {
        let (h0, h1) = (&evaluate(&m0, &x)[at(&m0)], &evaluate(&m1, &x)[at(&m1)]);
        for i in 0..n {
            for j in 0..n {
                let want = h0[i * n + j] + if i == j { 100.0 * 100.0 * 1e-5 } else { 0.0 };
                // As in the reflected test above: an ulp or two where the armature joins a constant.
                assert!(
                    (h1[i * n + j] - want).abs() <= 4.0 * f64::EPSILON * want.abs().max(1.0),
                    "H[{i}][{j}]"
                );
            }
        }
    }
    let report =
        check(geared, &derived(), &Settings { samples: 1_000, seed: 5, ranges: None }).expect("checks");
    assert!(report.failures(&[]).is_empty(), "{:?}", report.failures(&[]));
}

#[test]
fn a_bad_srdf_is_refused_where_it_is_wrong() {
    let dir = std::env::temp_dir().join(format!("leg-srdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let srdf = dir.join("bad.srdf");
    std::fs::write(
        &srdf,
        "<robot name=\"talos\">\n  <rotor_params>\n    <joint name=\"leg_left_1_joint\" mass=\"-1e-5\" gear_ratio=\"100\"/>\n    <joint name=\"leg_left_2_joint\" mas=\"1e-5\" gear_ratio=\"0\"/>\n  </rotor_params>\n</robot>\n",
    )
    .expect("writable");
    let mut opts = ImportOptions::new("base_link", "left_sole_link");
    opts.srdf = Some(srdf);
    let msg = leg_codegen::urdf::import("urdf/talos_reduced.urdf".as_ref(), &opts)
        .expect_err("refused")
        .to_string();
    for want in ["bad.srdf:3:5", "rotor inertia: -0.00001 is negative", "bad.srdf:4:5", "no `mass`", "mas"] {
        assert!(msg.contains(want), "{want}: {msg}");
    }
}

/// An actuator overlay gives the joints it names their drives (in place of the URDF's
/// friction); a joint the URDF does not have is refused at its line, with the nearest name.
#[test]
fn an_actuator_overlay_drives_the_joints_it_names() {
    let dir = std::env::temp_dir().join(format!("leg-overlay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let overlay = dir.join("drives.yaml");
    std::fs::write(
        &overlay,
        "# TALOS's left leg, as a datasheet gives it\nleg_left_1_joint: { gear_ratio: 100, rotor_inertia: 1e-5, rotor_model: full, viscous: 0.5, coulomb: 1.0, coulomb_law: tanh, coulomb_epsilon: 0.05 }\nleg_left_4_joint: { gear_ratio: 120, armature: \"120 * 120 * 1.2e-5\" }\n",
    )
    .expect("writable");
    let mut opts = ImportOptions::new("base_link", "left_sole_link");
    opts.actuators = Some(overlay.clone());
    let imported = leg_codegen::urdf::import("urdf/talos_reduced.urdf".as_ref(), &opts).expect("imports");
    let spec = &imported.spec;
    let a1 = spec.links[0].actuator.as_ref().expect("a drive");
    assert_eq!((a1.rotor_model, a1.coulomb_law), (RotorModel::Full, SMOOTH));
    let a4 = spec.links[3].actuator.as_ref().expect("a drive");
    assert_eq!(a4.inertia, RotorInertia::Armature(Quantity::Number(120.0 * 120.0 * 1.2e-5)));
    // The joints it does not name keep what the URDF gives them: TALOS's leg joints have
    // <dynamics damping="0.0" friction="0.0">, no drive.
    assert!(spec.links[1].actuator.is_none());
    let report =
        check(spec, &derived(), &Settings { samples: 1_000, seed: 8, ranges: None }).expect("checks");
    assert!(report.failures(&[]).is_empty(), "{:?}", report.failures(&[]));
    std::fs::write(
        &overlay,
        "leg_left_1_joint: { gear_ratio: 100 }\nleg_left_7_joint: { gear_ratio: 100 }\n",
    )
    .expect("writable");
    let msg = leg_codegen::urdf::import("urdf/talos_reduced.urdf".as_ref(), &opts)
        .expect_err("refused")
        .to_string();
    assert!(
        msg.contains("drives.yaml:2:1") && msg.contains("the URDF has no joint `leg_left_7_joint`"),
        "{msg}"
    );
}

/// A URDF's `<dynamics damping friction>` is the joint's viscous and Coulomb friction (Go1:
/// damping 0.01, friction 0.2 on every joint); `--no-friction` leaves it out.
#[test]
fn urdf_dynamics_become_friction_unless_left_out() {
    let mut opts = ImportOptions::new("trunk", "FR_foot");
    let with = leg_codegen::urdf::import("urdf/go1.urdf".as_ref(), &opts).expect("imports").spec;
    for l in &with.links {
        let a = l.actuator.as_ref().expect("friction");
        assert_eq!(
            (a.viscous, a.coulomb, a.coulomb_law),
            (Quantity::Number(0.01), Quantity::Number(0.2), CoulombLaw::Sign)
        );
        assert_eq!((a.gear_ratio, a.inertia), (Quantity::Number(1.0), RotorInertia::None));
    }
    opts.no_friction = true;
    let without = leg_codegen::urdf::import("urdf/go1.urdf".as_ref(), &opts).expect("imports").spec;
    assert!(without.links.iter().all(|l| l.actuator.is_none()));
}
