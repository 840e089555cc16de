//! The URDF of the paper's leg against the numeric reference, before dynibo is benchmarked on
//! it: inverse dynamics, the mass matrix and forward dynamics on a fixed, level base with
//! gravity, at 1,000 seeded states. Tolerance 1e-10 of the torque scale: two independent f64
//! recursions on the same model.

use leg_bench::{dynibo_robot, fixed_base_states, reference_chain};

#[test]
fn dynibo_on_the_urdf_computes_what_the_reference_computes() {
    let chain = reference_chain();
    let mut robot = dynibo_robot();
    let (mut tau, mut h, mut qdd) = (vec![0.0; 4], vec![0.0; 16], vec![0.0; 4]);
    let (mut worst_tau, mut worst_h, mut worst_qdd) = (0.0f64, 0.0f64, 0.0f64);
    for x in fixed_base_states(1000, 3) {
        let s = &x;
        robot.inverse_dynamics(&s.q, &s.qd, &s.qdd, &[], &mut tau).expect("rnea");
        let want = chain.rnea(s).tau;
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        worst_tau =
            worst_tau.max(tau.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale);
        robot.mass_matrix(&s.q, &mut h).expect("crba");
        let want = chain.mass_matrix(&s.q);
        worst_h = worst_h
            .max((0..16).map(|i| (h[i] - want[(i / 4, i % 4)]).abs()).fold(0.0, f64::max) / want.amax());
        robot.forward_dynamics(&s.q, &s.qd, &x.tau, &[], &mut qdd).expect("aba");
        worst_qdd =
            worst_qdd.max(qdd.iter().zip(&s.qdd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / 100.0);
    }
    eprintln!("dynibo vs reference: τ {worst_tau:.3e}, H {worst_h:.3e}, q̈ {worst_qdd:.3e} (relative)");
    assert!(worst_tau <= 1e-10 && worst_h <= 1e-10 && worst_qdd <= 1e-10);
}
