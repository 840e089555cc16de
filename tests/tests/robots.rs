//! Every robot of example-robot-data 6.0.0 with a leg or an arm of 2–7 revolute joints
//! (tests/urdf/README.md lists them, their chains and licences): each chain imported as the
//! command line imports it (`--lock`: every joint off the chain at 0), its spec read back, `check`
//! passed against the numeric reference, and the kernel's outputs (the interpreter of the very
//! graph the kernel is emitted from) compared with dynibo reading the same URDF itself: its own
//! XML reader, its own fixed-joint handling, the whole tree with the joints off the chain at 0.
//!
//! dynibo holds the URDF's root fixed with gravity 9.80665 m/s² along its −z; the chain's base
//! may sit anywhere in that tree, so the import is given gravity in the base link's frame at
//! the neutral pose. Forward dynamics of the locked model is dynibo's own H and bias restricted
//! to the chain (a locked joint does not move). Tolerance 1e-12 of each state's largest
//! reference value, and for q̈ also times max(1, cond(H)/1e4) as `check` holds solves with H
//! (two f64 recursions on the same numbers: measured below 1e-12, most below 1e-14).

use dynibo::{IndexedLoad, Robot, Wrench};
use leg_codegen::Base;
use leg_codegen::interface::Id;
use leg_codegen::rng::Rng;
use leg_codegen::state::State;
use leg_codegen::urdf::ImportOptions;
use leg_codegen::validate::check::{Settings, check, evaluate};
use leg_tests::Worst;
use nalgebra::{DMatrix, DVector, Vector3};

/// One chain: the URDF under tests/urdf/, its base link, the first moving body's link (the
/// shoulder's frame), the foot link.
struct Limb {
    urdf: &'static str,
    base: &'static str,
    first: &'static str,
    foot: &'static str,
}

const fn limb(urdf: &'static str, base: &'static str, first: &'static str, foot: &'static str) -> Limb {
    Limb { urdf, base, first, foot }
}

/// The chains, by robot (tests/urdf/README.md has the table with the robots' names).
const LIMBS: &[Limb] = &[
    limb("a1.urdf", "trunk", "FR_hip", "FR_foot"),
    limb("alex_nub_hands.urdf", "Torso", "LeftShoulderPitchLink", "leftNub"),
    limb("allegro_right_hand.urdf", "palm_link", "link_0.0", "link_3.0_tip"),
    limb("anymal_b.urdf", "base", "LF_HIP", "LF_FOOT"),
    limb("anymal_b_kinova.urdf", "base", "j2s6s200_link_1", "j2s6s200_end_effector"),
    limb("anymal_c.urdf", "base", "LF_HIP", "LF_FOOT"),
    limb("alexander_lower_body.urdf", "PELVIS_LINK", "LEFT_HIP_X_LINK", "LEFT_FOOT"),
    limb("asr_twodofs.urdf", "world", "Link1", "Tip"),
    limb("b1.urdf", "trunk", "FR_hip", "FR_foot"),
    limb("b1_z1.urdf", "trunk", "link01", "gripperMover"),
    limb("baxter.urdf", "base", "right_upper_shoulder", "right_gripper"),
    limb("bolt.urdf", "base_link", "FL_SHOULDER", "FL_FOOT"),
    limb("borinot_flying_arm_2.urdf", "borinot__base_link", "flying_arm_2__link1", "flying_arm_2__ee"),
    limb("centauro.urdf", "pelvis", "hip1_1", "wheel_1"),
    limb("double_pendulum.urdf", "base_link", "link1", "link2"),
    limb("finger_edu.urdf", "base_link", "finger_upper_link", "finger_tip_link"),
    limb("g1.urdf", "pelvis", "left_hip_pitch_link", "left_ankle_roll_link"),
    limb("g1.urdf", "torso_link", "left_shoulder_pitch_link", "left_rubber_hand"),
    limb("go1.urdf", "trunk", "FR_hip", "FR_foot"),
    limb("go2.urdf", "base", "FL_hip", "FL_foot"),
    limb("hextilt_flying_arm_5.urdf", "hextilt__base_link", "flying_arm_5__link_1", "flying_arm_5__gripper"),
    limb("human.urdf", "middle_pelvis", "left_upperleg_virtual", "left_foot"),
    limb("hyq_no_sensors.urdf", "base_link", "lf_hipassembly", "lf_foot"),
    limb("icub_reduced.urdf", "base_link", "l_hip_1", "l_sole"),
    limb("icub_reduced.urdf", "chest", "l_shoulder_1", "l_gripper"),
    limb("kinova.urdf", "base", "j2s6s200_link_1", "j2s6s200_end_effector"),
    limb("laikago.urdf", "trunk", "FR_hip", "FR_foot"),
    limb("panda.urdf", "panda_link0", "panda_link1", "panda_link8"),
    limb("pr2.urdf", "torso_lift_link", "l_shoulder_pan_link", "l_forearm_cam_optical_frame"),
    limb("quadruped.urdf", "base_link", "FL_upperleg", "FL_contact"),
    limb("romeo_small.urdf", "body", "LHipYawLink", "l_sole"),
    limb("romeo_small.urdf", "torso", "LShoulderPitchLink", "l_gripper"),
    limb("simple_humanoid.urdf", "BODY", "LLEG_LINK1", "l_ankle"),
    limb("so100.urdf", "base", "shoulder", "jaw"),
    limb("so101.urdf", "base_link", "shoulder_link", "gripper_frame_link"),
    limb("solo.urdf", "base_link", "FL_UPPER_LEG", "FL_FOOT"),
    limb("solo12.urdf", "base_link", "FL_SHOULDER", "FL_FOOT"),
    limb("talos_reduced.urdf", "base_link", "leg_left_1_link", "left_sole_link"),
    limb("talos_reduced.urdf", "torso_2_link", "arm_left_1_link", "gripper_left_fingertip_1_link"),
    limb("tiago.urdf", "torso_lift_link", "arm_1_link", "hand_tool_link"),
    limb("tiago_pro.urdf", "torso_lift_link", "arm_left_1_link", "arm_left_tool_link"),
    limb("ur3_robot.urdf", "world", "shoulder_link", "ee_link"),
    limb("ur5_robot.urdf", "world", "shoulder_link", "ee_link"),
    limb("ur10_robot.urdf", "world", "shoulder_link", "ee_link"),
    limb("xarm7.urdf", "world", "link1", "link_eef"),
    limb("z1.urdf", "world", "link01", "gripperMover"),
];

fn path(urdf: &str) -> String {
    format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR"))
}

/// The URDF as dynibo is given it, with what dynibo refuses and the chain does not depend on
/// taken out (the import reads the file as it is): `<visual>` and `<collision>` (geometry; some
/// meshes have no file name), `<mimic>` (its joints are off the chain, locked at 0 with their
/// leaders), the `<inertial>` of links that do not hang below the chain's first moving joint
/// (on a fixed root they never move, whatever joins them to the chain; some of Tiago's and
/// iCub's are not positive semi-definite), and inertia entries of round-off. Written to a
/// temporary file.
fn for_dynibo(l: &Limb) -> String {
    let text = std::fs::read_to_string(path(l.urdf)).expect("the URDF");
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let root = doc.root_element();
    let joints: Vec<roxmltree::Node> = root.children().filter(|n| n.has_tag_name("joint")).collect();
    let end = |j: &roxmltree::Node, tag: &str| {
        j.children()
            .find(|c| c.has_tag_name(tag))
            .and_then(|c| c.attribute("link"))
            .unwrap_or_default()
            .to_string()
    };
    // The links below the first moving joint, through any joints.
    let mut below = vec![l.first.to_string()];
    let mut k = 0;
    while k < below.len() {
        let at = below[k].clone();
        below.extend(joints.iter().filter(|j| end(j, "parent") == at).map(|j| end(j, "child")));
        k += 1;
    }
    // Edits: ranges of the text and what replaces them.
    let mut edits: Vec<(std::ops::Range<usize>, &str)> = Vec::new();
    for n in root.descendants() {
        let drop = n.has_tag_name("visual")
            || n.has_tag_name("collision")
            || n.has_tag_name("mimic")
            || (n.has_tag_name("inertial")
                && n.parent().is_some_and(|p| {
                    p.has_tag_name("link") && !below.iter().any(|b| Some(b.as_str()) == p.attribute("name"))
                }));
        if drop && !edits.iter().any(|(r, _)| r.contains(&n.range().start)) {
            edits.push((n.range(), ""));
        }
        // An inertia entry of round-off (below 1e-15 of the link's mass × (1 cm)², iCub's
        // 1.4e-20 in a zero tensor) makes dynibo refuse the tensor as not positive
        // semi-definite: it is written as 0 for dynibo (a change of at most 1e-19 kg·m²).
        if n.has_tag_name("inertia") {
            let mass = n
                .parent()
                .and_then(|i| i.children().find(|c| c.has_tag_name("mass")))
                .and_then(|m| m.attribute("value"))
                .and_then(|v| v.trim().parse::<f64>().ok())
                .unwrap_or(0.0);
            for a in n.attributes() {
                let v: f64 = a.value().trim().parse().unwrap_or(0.0);
                if v != 0.0 && v.abs() < 1e-15 * mass * 1e-4 {
                    edits.push((a.range_value(), "0"));
                }
            }
        }
    }
    edits.sort_by_key(|(r, _)| r.start);
    let mut kept = String::with_capacity(text.len());
    let mut from = 0;
    for (r, with) in edits {
        if r.start < from {
            continue;
        }
        kept.push_str(&text[from..r.start]);
        kept.push_str(with);
        from = r.end;
    }
    kept.push_str(&text[from..]);
    let out = std::env::temp_dir().join(format!("leg-robots-{}-{}-{}", std::process::id(), l.base, l.urdf));
    std::fs::write(&out, kept).expect("temp dir");
    out.to_string_lossy().into_owned()
}

/// Imports, checks and compares one chain; returns its worst residuals.
fn one(l: &Limb) -> Vec<Worst> {
    let label = format!("{} {}→{}", l.urdf, l.base, l.foot);
    let mut robot =
        Robot::from_urdf(for_dynibo(l)).unwrap_or_else(|e| panic!("{label}: dynibo reads it: {e}"));
    let model = robot.model();
    let g = robot.generalized_count();
    let zero = vec![0.0; g];
    let link =
        |name: &str| model.link_id(name).unwrap_or_else(|_| panic!("{label}: dynibo has link `{name}`"));
    let (base_id, first_id, foot_id) = (link(l.base), link(l.first), link(l.foot));
    // The base link's frame at the neutral pose, in dynibo's world.
    let base_frame = robot.forward_kinematics(&zero, base_id).expect("forward kinematics");
    let r_base = base_frame.rotation;
    let gravity: [f64; 3] = (r_base.inverse() * Vector3::new(0.0, 0.0, -9.80665)).into();
    let mut opts = ImportOptions::new(l.base, l.foot);
    (opts.gravity, opts.fixed_base, opts.lock.branches) = (gravity, true, true);
    let imported =
        leg_codegen::urdf::import(path(l.urdf).as_ref(), &opts).unwrap_or_else(|e| panic!("{label}: {e}"));
    let spec = &imported.spec;
    // The text the command line writes reads back.
    leg_codegen::parse_spec(&imported.yaml, "imported.yaml".as_ref())
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let report = check(spec, &leg_codegen::Options::derived(), &Settings::new(60, 7))
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let failed: Vec<&str> = report.failures(&[]).iter().map(|o| o.name.as_str()).collect();
    assert!(failed.is_empty(), "{label}: check fails on {failed:?}");
    let kernel = leg_codegen::compile(spec, &leg_codegen::Options::derived()).expect("compiles");
    let output = |id: Id| {
        let o = kernel.standard(id).expect("a standard output");
        kernel.outputs.iter().position(|p| std::ptr::eq(p, o)).expect("listed")
    };
    let (tau_o, h_o, fd_o, foot_o) = (
        output(Id::InverseDynamics),
        output(Id::MassMatrix),
        output(Id::ForwardDynamics),
        output(Id::FootPosition),
    );
    // The chain's joints in dynibo's generalized vector, by name (the spec's links carry them).
    let idx: Vec<usize> = spec
        .links
        .iter()
        .map(|lk| {
            (0..g)
                .find(|&i| model.joint_name(i).is_ok_and(|n| n == lk.name))
                .unwrap_or_else(|| panic!("{label}: dynibo has no joint `{}`", lk.name))
        })
        .collect();
    let n = idx.len();
    let names: Vec<String> = spec.links.iter().map(|lk| lk.name.clone()).collect();
    let friction = leg_tests::UrdfFriction::read(&path(l.urdf), &names);
    let mut loads = model.load_buffer();
    let mut rng = Rng::new(0x00e7_da7a);
    let mut w = [
        Worst::new(format!("{label}: τ (with a ground force) vs dynibo RNEA"), 1e-12),
        Worst::new(format!("{label}: H vs dynibo CRBA"), 1e-12),
        Worst::new(format!("{label}: q̈ vs dynibo's H and bias (scaled by cond(H)/1e4 beyond 1e4)"), 1e-12),
        Worst::new(format!("{label}: foot position vs dynibo's transforms"), 1e-12),
    ];
    let pi = std::f64::consts::PI;
    for k in 0..200 {
        let mut x = State::zero(n, Base::Fixed);
        x.q = (0..n).map(|_| rng.sym(pi)).collect();
        x.qd = (0..n).map(|_| rng.sym(20.0)).collect();
        x.qdd = (0..n).map(|_| rng.sym(100.0)).collect();
        x.tau = (0..n).map(|_| rng.sym(50.0)).collect();
        x.fg = rng.sym3(200.0);
        let full = |v: &[f64]| {
            let mut all = vec![0.0; g];
            for (i, &j) in idx.iter().enumerate() {
                all[j] = v[i];
            }
            all
        };
        let (qa, qda, qdda) = (full(&x.q), full(&x.qd), full(&x.qdd));
        // The ground force on the foot link's origin, base components; dynibo takes the load
        // the link resists with, in its own frame.
        let foot_frame = robot.forward_kinematics(&qa, foot_id).expect("forward kinematics");
        let f_world = r_base * Vector3::from(x.fg);
        loads
            .set(
                foot_id,
                Wrench { torque: Vector3::zeros(), force: foot_frame.rotation.inverse() * -f_world },
            )
            .expect("a load");
        let loaded: &[IndexedLoad] = loads.as_slice();
        let (mut tau, mut h, mut bias) = (vec![0.0; g], vec![0.0; g * g], vec![0.0; g]);
        robot.inverse_dynamics(&qa, &qda, &qdda, loaded, &mut tau).expect("rnea");
        robot.mass_matrix(&qa, &mut h).expect("crba");
        robot.inverse_dynamics(&qa, &qda, &zero, loaded, &mut bias).expect("rnea");
        // Column-major in dynibo; symmetric anyway.
        let h_chain = DMatrix::from_fn(n, n, |r, c| h[idx[c] * g + idx[r]]);
        let fr = friction.at(&x.qd);
        let b_chain = DVector::from_fn(n, |r, _| bias[idx[r]] + fr[r]);
        let want_acc =
            h_chain.clone().lu().solve(&(DVector::from_vec(x.tau.clone()) - b_chain)).expect("H regular");
        let eig = h_chain.clone().symmetric_eigen().eigenvalues;
        let conditioning = (eig.max() / eig.min() / 1e4).max(1.0);
        let shoulder = robot.forward_kinematics(&qa, first_id).expect("fk").translation.vector;
        let foot_at = r_base.inverse() * (foot_frame.translation.vector - shoulder);
        let got = evaluate(&kernel, &x);
        let scale = |v: &[f64]| v.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        let want_tau: Vec<f64> = idx.iter().zip(&fr).map(|(&j, f)| tau[j] + f).collect();
        let want_h: Vec<f64> = h_chain.transpose().iter().copied().collect();
        let acc: Vec<f64> = want_acc.iter().copied().collect();
        w[0].see_all(&got[tau_o], &want_tau, scale(&want_tau), k);
        w[1].see_all(&got[h_o], &want_h, scale(&want_h), k);
        w[2].see_all(&got[fd_o], &acc, scale(&acc) * conditioning, k);
        w[3].see_all(&got[foot_o], foot_at.as_slice(), scale(foot_at.as_slice()), k);
    }
    w.into_iter().collect()
}

#[test]
fn every_robot_chain_imports_checks_and_matches_dynibo() {
    // Every chain is tried and every failure reported together; two threads share them.
    let run = |limbs: &[Limb]| -> Vec<Result<Vec<Worst>, String>> {
        limbs
            .iter()
            .map(|l| {
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| one(l))).map_err(|e| {
                    let msg = e
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
                    format!("{} {}→{}: {}", l.urdf, l.base, l.foot, msg.unwrap_or_default())
                })
            })
            .collect()
    };
    let (a, b) = LIMBS.split_at(LIMBS.len() / 2);
    let results = std::thread::scope(|s| {
        let other = s.spawn(|| run(b));
        let mut mine = run(a);
        mine.extend(other.join().expect("the other half"));
        mine
    });
    let mut failed: Vec<String> = Vec::new();
    for r in results {
        match r {
            Ok(worst) => worst.iter().filter(|w| !w.report()).for_each(|w| failed.push(format!("{w:?}"))),
            Err(e) => failed.push(e),
        }
    }
    assert!(failed.is_empty(), "{} of {} chains fail:\n{}", failed.len(), LIMBS.len(), failed.join("\n"));
}
