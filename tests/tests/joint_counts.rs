//! Legs of any joint count, 2 to 7: tests/specs/seven_joints.yaml (a humanoid leg with a toe
//! joint, written in a URDF's z-up frames) as a kernel, against the reference and on SIMD lanes,
//! and every shorter leg cut from it through `check`. The 6-joint leg of a real humanoid is in
//! tests/urdf.rs, against dynibo.
//!
//! Tolerances are the interface table's (1e-10 of each output's scale for these outputs), the
//! same as for every other leg: the kernel and the reference are two f64 recursions over the same
//! numbers. Measured at 1,000 states: ≤ 1.5e-15, and 2.0e-12 for forward dynamics, whose 7×7
//! factorisation amplifies rounding by the mass matrix's condition.

use leg_codegen::validate::check::{Settings, check};
use leg_codegen::validate::reference::Chain;
use leg_codegen::{Base, load_spec};
use leg_kernel::{Euler321, batch};
use leg_tests::{Outputs, against_reference, flat, samples, typed, vec_of};

leg_derive::leg_kernel!(spec = "specs/seven_joints.yaml", form = derived, module = seven);

fn seven_joints() -> leg_codegen::Spec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs/seven_joints.yaml");
    load_spec(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn outputs(x: &leg_codegen::state::State) -> Outputs {
    use seven as k;
    let a = typed::<f64, 7, Euler321<f64>>(x);
    vec![
        ("mass_matrix", flat(k::mass_matrix(&a.q))),
        ("velocity_terms", vec_of(k::velocity_terms(&a.state))),
        ("gravity_terms", vec_of(k::gravity_terms(&a.q, &a.attitude))),
        ("ground_torques_body", vec_of(k::ground_torques_body(&a.q, &a.force))),
        ("body_motion_terms", vec_of(k::body_motion_terms(&a.state, &a.body))),
        ("inverse_dynamics", vec_of(k::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force))),
        ("forward_dynamics", vec_of(k::forward_dynamics(&a.state, &a.tau, &a.body, &a.force))),
        ("shoulder_force", vec_of(k::shoulder_force(&a.state, &a.qdd, &a.body, &a.force))),
        ("shoulder_torque", vec_of(k::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force))),
        ("joint_wrenches", flat(k::joint_wrenches(&a.state, &a.qdd, &a.body, &a.force))),
        ("foot_position", vec_of(k::foot_position(&a.q))),
        ("foot_jacobian", flat(k::foot_jacobian(&a.q))),
        ("foot_jacobian_dot_qd", vec_of(k::foot_jacobian_dot_qd(&a.state))),
    ]
}

#[test]
fn a_seven_joint_leg_matches_the_reference() {
    let chain = Chain::from_spec(&seven_joints());
    let xs = samples(&chain, 1000, 77);
    against_reference(&chain, &xs, 0.0, "7 joints", outputs);
}

#[test]
fn a_seven_joint_leg_runs_on_lanes() {
    // Tolerance as tests/batch.rs: lanes differ from the scalar kernel only in sin/cos.
    let chain = Chain::from_spec(&seven_joints());
    type Inputs = (seven::JointState<f64>, [f64; 7], seven::Body<f64>, seven::GroundForce<f64>);
    let xs: Vec<Inputs> = samples(&chain, 1001, 5)
        .iter()
        .map(|x| {
            let a = typed::<f64, 7, Euler321<f64>>(x);
            (a.state, a.qdd, a.body, a.force)
        })
        .collect();
    let id = |x: &Inputs| seven::inverse_dynamics(&x.0, &x.1, &x.2, &x.3);
    let want: Vec<[f64; 7]> = xs.iter().map(id).collect();
    let mut got = vec![[f64::NAN; 7]; xs.len()];
    batch::map_lanes(&xs, &mut got, |w| seven::inverse_dynamics(&w.0, &w.1, &w.2, &w.3))
        .expect("equal lengths");
    // Bit for bit: the lanes' sin/cos give each lane the scalar function's bits.
    assert_eq!(got, want, "7 joints, inverse dynamics, f64x4 lanes vs scalar");
}

#[test]
fn every_joint_count_from_two_to_seven_checks() {
    // The first n links of the seven-joint leg: the foot is where joint n + 1 would be.
    let full = seven_joints();
    for n in 2..=7 {
        let mut spec = full.clone();
        spec.links.truncate(n);
        for base in [Base::default(), Base::Fixed] {
            let report = check(&spec, &leg_codegen::Options::derived().on(base), &Settings::new(300, 9))
                .expect("checks");
            assert!(!report.outputs.is_empty());
            for r in &report.outputs {
                assert!(r.passed(&[]), "{n} joints on {base:?}: {} {:?}", r.name, r.verdict);
            }
        }
    }
}
