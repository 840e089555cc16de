//! `k`'s model of the paper's leg against the numeric reference, and its iterative inverse
//! kinematics against the closed form on the targets the benchmark uses: the comparison is at
//! equal accuracy only if both reach the targets.

use leg_bench::{KSolver, full_states, ik_targets, k_leg, reference_chain};
use leg_kernel::ik::{self, Baked, FootOrientation};
use leg_kernel::wright1999 as paper;

#[test]
fn k_places_the_foot_where_the_reference_does() {
    let chain = reference_chain();
    let arm = k_leg();
    let mut worst = 0.0f64;
    for x in full_states(1000, 5) {
        arm.set_joint_positions_unchecked(&x.q);
        let t = arm.end_transform().translation.vector;
        let want = chain.foot(&x.q) + chain.shoulder;
        worst = worst.max((0..3).map(|i| (t[i] - want[i]).abs()).fold(0.0, f64::max));
    }
    eprintln!("k's foot vs the reference's: {worst:.3e} m");
    // Two f64 forward kinematics of a 0.7 m leg: a few ulps of its length.
    assert!(worst <= 1e-14, "{worst:e} m");
}

#[test]
fn k_and_the_closed_form_reach_the_same_targets() {
    let arm = k_leg();
    let solver = KSolver::default();
    let (mut k_worst, mut closed_worst, mut k_failed) = (0.0f64, 0.0f64, 0);
    let targets = ik_targets(256, 1);
    for t in &targets {
        match solver.solve(&arm, t) {
            Some(q) => {
                arm.set_joint_positions_unchecked(&q);
                let d = (arm.end_transform().translation.vector - t.pose.translation.vector).norm();
                k_worst = k_worst.max(d);
            }
            None => k_failed += 1,
        }
        let s = ik::solve(&Baked, &t.foot, FootOrientation::Angle(t.foot_angle), t.branch, t.q[0])
            .expect("the target's own branch reaches it");
        let back = paper::foot_position(&s.q);
        closed_worst = closed_worst.max((0..3).map(|i| (back[i] - t.foot[i]).powi(2)).sum::<f64>().sqrt());
    }
    eprintln!(
        "{} targets: k {k_failed} not converged, largest miss {k_worst:.3e} m; closed form {closed_worst:.3e} m",
        targets.len(),
    );
    assert!(closed_worst <= 1e-14, "{closed_worst:e} m");
    assert!(k_worst <= 1e-12, "{k_worst:e} m");
    assert!(k_failed * 10 <= targets.len(), "k missed {k_failed} of {} targets", targets.len());
}
