//! Forward and inverse kinematics of the paper's leg: round trips over 100,000 seeded
//! reachable targets in f64 and f32, every branch; the workspace boundary, the yaw axis and
//! the folded knee; the Jacobian and J̇ q̇ against finite differences.
//!
//! Tolerances: the round trip |fk(ik(x)) − x| < 1e-12 m in f64 and < 1e-5 m in f32 (the
//! issue's), ~50 ulps of the 0.78 m leg in f64; f32 carries 6e-8 relative, so ~5e-8 m per
//! rounding, and the angles pass through acos, atan2 and the forward kinematics.

use leg_codegen::rng::Rng;
use leg_kernel::ik::{
    self, Allowed, Azimuth, Baked, Branch, FootOrientation, IkError, Knee, Reach, solve, solve_all,
    solve_reachable,
};
use leg_kernel::{wright1999 as k, wright1999_runtime as kr};
use leg_tests::Worst;
use std::f64::consts::PI;

const TARGETS: usize = 100_000;

/// The difference of two angles, wrapped into (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI { d - 2.0 * PI } else { d }
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn random_q(rng: &mut Rng) -> [f64; 4] {
    [rng.sym(PI), rng.sym(PI), rng.sym(PI), rng.sym(PI)]
}

#[test]
fn f64_round_trip_over_reachable_targets() {
    let mut rng = Rng::new(2024);
    let mut pos = Worst::new("f64 |fk(ik(x)) − x| (m), every branch", 1e-12);
    let mut ori = Worst::new("f64 foot angle of the solution − requested (rad)", 1e-12);
    let (mut solved, mut own) = (0usize, 0usize);
    for n in 0..TARGETS {
        let q = random_q(&mut rng);
        let x = k::foot_position(&q);
        let phi = k::foot_angle(&q);
        for (b, r) in Branch::ALL.iter().zip(solve_all(&Baked, &x, FootOrientation::Angle(phi), 0.0)) {
            let Ok(s) = r else { continue };
            solved += 1;
            pos.see(dist(k::foot_position(&s.q), x), n);
            ori.see(angle_diff(k::foot_angle(&s.q), phi).abs(), n);
            assert_eq!(s.branch, *b);
            assert!(s.q.iter().all(|a| *a > -PI - 1e-15 && *a <= PI + 1e-15), "range {:?}", s.q);
            match b.knee {
                Knee::Positive => assert!(s.q[2] >= 0.0),
                Knee::Negative => assert!(s.q[2] <= 0.0),
            }
        }
        // The branch the target came from always has a solution.
        let knee = if q[2] >= 0.0 { Knee::Positive } else { Knee::Negative };
        let r = k::ik_azimuth(&k::Target(x));
        let reach = if angle_diff(r[1], q[0]).abs() < 1e-6 { Reach::Forward } else { Reach::Reversed };
        if solve(&Baked, &x, FootOrientation::Angle(phi), Branch { knee, reach }, 0.0).is_ok() {
            own += 1;
        }
    }
    eprintln!("{TARGETS} targets: {solved} branch solutions checked; own branch solved for {own}");
    assert_eq!(own, TARGETS);
    pos.assert();
    ori.assert();
}

#[test]
fn no_reachable_target_is_called_unreachable() {
    // Targets made by forward kinematics are all reachable: with no branch forced, every one
    // gets a solution (the default branch when it reaches, else the one nearest q_prev), and
    // the solution reaches the target.
    let mut rng = Rng::new(2026);
    let mut pos = Worst::new("f64 |fk(solve_reachable(x)) − x| (m)", 1e-12);
    let (mut default, mut other, mut nearest_ok) = (0usize, 0usize, 0usize);
    for n in 0..TARGETS {
        let q = random_q(&mut rng);
        let (x, phi) = (k::foot_position(&q), k::foot_angle(&q));
        let q_prev = [0, 1, 2, 3].map(|i| q[i] + rng.sym(0.05));
        let foot = FootOrientation::Angle(phi);
        let s = solve_reachable(&Baked, &x, foot, Allowed::ANY, &q_prev)
            .unwrap_or_else(|u| panic!("target {n} ({x:?}, φ = {phi}) reported unreachable: {u:?}"));
        pos.see(dist(k::foot_position(&s.q), x), n);
        if s.branch == Branch::default() {
            default += 1;
        } else {
            other += 1;
            // The default branch missed; of the others that reach, this is the nearest q_prev.
            assert!(solve(&Baked, &x, foot, Branch::default(), q_prev[0]).is_err());
            let d = |a: &[f64; 4]| (0..4).map(|i| angle_diff(a[i], q_prev[i]).powi(2)).sum::<f64>();
            let best = solve_all(&Baked, &x, foot, q_prev[0])
                .iter()
                .flatten()
                .map(|t| d(&t.q))
                .fold(f64::INFINITY, f64::min);
            if d(&s.q) <= best * (1.0 + 1e-12) {
                nearest_ok += 1;
            }
        }
    }
    eprintln!(
        "{TARGETS} reachable targets, no branch forced: {default} on the default branch, {other} on another ({nearest_ok} of them the nearest to q_prev)"
    );
    assert_eq!(default + other, TARGETS);
    assert_eq!(nearest_ok, other);
    pos.assert();
}

#[test]
fn an_unreachable_target_lists_every_branch() {
    let miss =
        solve_reachable(&Baked, &[0.0, 0.9, 0.3], FootOrientation::Angle(0.0), Allowed::ANY, &[0.0; 4])
            .expect_err("0.95 m from the shoulder, beyond the leg's 0.78 m");
    assert!(miss.tried.iter().all(Option::is_some), "{miss:?}");
    let Some((_, IkError::BeyondReach { excess })) = miss.nearest() else { panic!("{miss:?}") };
    for (_, e) in miss.tried.iter().flatten() {
        let IkError::BeyondReach { excess: e } = *e else { panic!("{miss:?}") };
        assert!(e >= excess && excess > 0.0);
    }
    // A forced part narrows the branches tried.
    let knee = Allowed { knee: Some(Knee::Negative), reach: None };
    let miss = solve_reachable(&Baked, &[0.0, 0.9, 0.3], FootOrientation::Angle(0.0), knee, &[0.0; 4])
        .expect_err("still beyond reach");
    let tried: Vec<Branch> = miss.tried.iter().flatten().map(|(b, _)| *b).collect();
    assert!(tried.len() == 2 && tried.iter().all(|b| b.knee == Knee::Negative), "{tried:?}");
    // Forcing the branch gives that branch's answer, as `solve` does.
    let x = k::foot_position(&[0.3, 0.6, 1.0, -0.5]);
    let b = Branch { knee: Knee::Negative, reach: Reach::Reversed };
    let foot = FootOrientation::Angle(1.1);
    assert_eq!(
        solve_reachable(&Baked, &x, foot, Allowed::only(b), &[0.0; 4]).map(|s| s.q).ok(),
        solve(&Baked, &x, foot, b, 0.0).map(|s| s.q).ok()
    );
}

#[test]
fn footholds_round_trip_through_the_body_pose() {
    // Eq 40: a foothold R_d in the world, the body's centre of mass at R0 with attitude
    // (φ, θ, ψ). Forward: R_d = R0 + A01ᵀ (X0 + foot(q)). Inverse: solve_foothold. The answer's
    // foot, carried through the same pose, must land on R_d.
    let mut rng = Rng::new(40);
    let mut pos = Worst::new("f64 foothold round trip |R(ik) − R_d| (m)", 1e-12);
    let shoulder = leg_codegen::validate::reference::Chain::from_spec(&leg_tests::wright()).shoulder;
    let x0 = [shoulder.x, shoulder.y, shoulder.z];
    for n in 0..10_000 {
        let q = random_q(&mut rng);
        let euler = [rng.sym(PI), rng.sym(1.4), rng.sym(PI)];
        let r0 = [rng.sym(5.0), rng.sym(5.0), rng.sym(1.0)];
        let a01 = k::body_rotation(&leg_kernel::Euler321(euler));
        let world = |q: &[f64; 4]| {
            let b = k::foot_position(q);
            let body = [0, 1, 2].map(|i| x0[i] + b[i]);
            [0, 1, 2].map(|i| r0[i] + (0..3).map(|r| a01[r][i] * body[r]).sum::<f64>())
        };
        let rd = world(&q);
        let s = ik::solve_foothold(
            &Baked,
            &rd,
            &r0,
            &leg_kernel::Euler321(euler),
            FootOrientation::Angle(k::foot_angle(&q)),
            Allowed::ANY,
            &q,
        )
        .unwrap_or_else(|u| panic!("foothold {n} reported unreachable: {u:?}"));
        pos.see(dist(world(&s.q), rd), n);
    }
    pos.assert();
}

#[test]
fn f32_round_trip_over_reachable_targets() {
    let mut rng = Rng::new(2025);
    let mut pos = Worst::new("f32 |fk(ik(x)) − x| (m), every branch", 1e-5);
    let mut ori = Worst::new("f32 foot angle of the solution − requested (rad)", 1e-4);
    let mut solved = 0usize;
    for n in 0..TARGETS {
        let q = random_q(&mut rng).map(|a| a as f32);
        let x = k::foot_position(&q);
        let phi = k::foot_angle(&q);
        for r in solve_all(&Baked, &x, FootOrientation::Angle(phi), 0.0f32) {
            let Ok(s) = r else { continue };
            solved += 1;
            let got = k::foot_position(&s.q).map(f64::from);
            pos.see(dist(got, x.map(f64::from)), n);
            ori.see(angle_diff(f64::from(k::foot_angle(&s.q)), f64::from(phi)).abs(), n);
        }
    }
    eprintln!("{TARGETS} f32 targets: {solved} branch solutions checked");
    pos.assert();
    ori.assert();
}

#[test]
fn boundary_of_the_workspace() {
    // Stretched knee: the ankle exactly at L2 + L3 from the hip is reached (cos q3 = 1 up to
    // rounding, clamped); 1 µm farther is BeyondReach by 1 µm.
    let phi = 0.4;
    let x = k::foot_position(&[0.2, 0.7, 0.0, phi - 0.7]);
    let s = solve(&Baked, &x, FootOrientation::Angle(phi), Branch::default(), 0.0).expect("reachable");
    assert!(dist(k::foot_position(&s.q), x) < 1e-12);
    assert!(s.q[2].abs() < 1e-7, "knee straight: {:?}", s.q);
    // Move the target 1 µm outwards along the hip–ankle line (the hip is L1 below the
    // shoulder; the ankle is L4 back along the foot's axis e41).
    let e41 = k::foot_frame(&s.q).map(|row| row[0]);
    let l4 = k::ik_reach::<f64>()[0] - 0.6 + 0.1;
    let ankle = [0, 1, 2].map(|i| x[i] - l4 * e41[i]);
    let hip = [0.0, 0.0, 0.08];
    let d = dist(ankle, hip);
    let far = [0, 1, 2].map(|i| x[i] + 1e-6 * (ankle[i] - hip[i]) / d);
    match solve(&Baked, &far, FootOrientation::Angle(phi), Branch::default(), 0.0) {
        Err(IkError::BeyondReach { excess }) => assert!((excess - 1e-6).abs() < 1e-12, "excess {excess}"),
        other => panic!("expected BeyondReach, got {other:?}"),
    }
    // Far away: the excess is the distance beyond the reach of hip and knee.
    match solve(&Baked, &[0.0, 2.0, 0.0], FootOrientation::Angle(0.0), Branch::default(), 0.0) {
        Err(IkError::BeyondReach { excess }) => assert!(excess > 1.0),
        other => panic!("expected BeyondReach, got {other:?}"),
    }
}

#[test]
fn folded_knee_and_minimum_reach() {
    // L2 = L3: the ankle can come back to the hip (q3 = ±π). The foot points outwards
    // (sin(q2 + q3 + q4) > 0), so the target is on the forward-reach branch.
    let q = [0.3, -0.5, PI, 0.2];
    let x = k::foot_position(&q);
    let phi = k::foot_angle(&q);
    for knee in [Knee::Positive, Knee::Negative] {
        let s = solve(&Baked, &x, FootOrientation::Angle(phi), Branch { knee, reach: Reach::Forward }, 0.0)
            .expect("folded is reachable");
        assert!(dist(k::foot_position(&s.q), x) < 1e-12);
        assert!((s.q[2].abs() - PI).abs() < 1e-6, "folded knee: {:?}", s.q);
    }
    // A shorter shank (runtime parameters): the ankle cannot come closer than L2 − L3 = 0.1 m.
    let p = kr::Params { L3: 0.2, ..kr::Params::<f64>::nominal() };
    let x = kr::foot_position(&p, &[0.0, 0.5, 2.9, 0.0]);
    let err = solve(&p, &x, FootOrientation::Angle(0.5 + 2.9), Branch::default(), 0.0);
    assert!(err.is_ok(), "{err:?}");
    let hip_to_ankle = 0.1 - 1e-3;
    let target = [0.0, hip_to_ankle * 0.5f64.sin(), p.L1 + hip_to_ankle * 0.5f64.cos() + p.L4];
    match solve(&p, &target, FootOrientation::Angle(0.0), Branch::default(), 0.0) {
        Err(IkError::InsideMinimumReach { deficit }) => {
            assert!((deficit - 1e-3).abs() < 1e-12, "deficit {deficit}")
        }
        other => panic!("expected InsideMinimumReach, got {other:?}"),
    }
}

#[test]
fn target_on_the_yaw_axis_uses_the_hint() {
    let x = [0.0, 0.0, 0.5];
    for (reach, q1) in [(Reach::Forward, 0.7), (Reach::Reversed, 0.7 - PI)] {
        let s = solve(&Baked, &x, FootOrientation::Angle(0.0), Branch { knee: Knee::Positive, reach }, 0.7)
            .expect("on the axis is reachable");
        assert_eq!(s.azimuth, Azimuth::FromHint);
        assert!(angle_diff(s.q[0], q1).abs() < 1e-15, "{:?}", s.q);
        assert!(dist(k::foot_position(&s.q), x) < 1e-12);
    }
    let near = [1e-3, 0.0, 0.5];
    let s = solve(&Baked, &near, FootOrientation::Angle(0.0), Branch::default(), 0.7).expect("reachable");
    assert_eq!(s.azimuth, Azimuth::FromTarget);
    assert!(dist(k::foot_position(&s.q), near) < 1e-12);
}

#[test]
fn orientation_errors_and_non_finite_inputs() {
    let x: [f64; 3] = [0.05, 0.25, 0.45];
    let cos = |n_d3, positive| FootOrientation::Cosine { n_d3, positive };
    assert_eq!(
        solve(&Baked, &x, cos(1.5, true), Branch::default(), 0.0),
        Err(IkError::UnreachableOrientation { n_d3: 1.5 })
    );
    let s = solve(&Baked, &x, cos(0.3, false), Branch::default(), 0.0).expect("reachable");
    assert!(
        (k::foot_angle(&s.q).cos() - 0.3).abs() < 1e-12
            && angle_diff(k::foot_angle(&s.q), -0.3f64.acos()).abs() < 1e-12
    );
    assert_eq!(
        solve(&Baked, &[f64::NAN, 0.0, 0.4], FootOrientation::Angle(0.0), Branch::default(), 0.0),
        Err(IkError::NotFinite)
    );
    assert_eq!(
        solve(&Baked, &x, FootOrientation::Angle(f64::INFINITY), Branch::default(), 0.0),
        Err(IkError::NotFinite)
    );
    assert_eq!(solve(&Baked, &x, cos(f64::NAN, true), Branch::default(), 0.0), Err(IkError::NotFinite));
}

#[test]
fn solutions_filter_by_joint_limits() {
    let q = [0.3, 0.6, 1.0, -0.5];
    let x = k::foot_position(&q);
    let all = solve_all(&Baked, &x, FootOrientation::Angle(k::foot_angle(&q)), 0.0);
    let within = |lim: &[[f64; 2]; 4]| {
        all.iter().filter(|r| r.as_ref().is_ok_and(|s| ik::within_limits(&s.q, lim))).count()
    };
    assert_eq!(k::JOINT_LIMITS, [[-PI, PI]; 4]);
    assert_eq!(within(&k::JOINT_LIMITS), all.iter().filter(|r| r.is_ok()).count());
    // Knee only bending positively: the negative-knee solutions go.
    let knee_positive = [[-PI, PI], [-PI, PI], [0.0, PI], [-PI, PI]];
    let kept: Vec<_> = all.iter().flatten().filter(|s| ik::within_limits(&s.q, &knee_positive)).collect();
    assert!(!kept.is_empty() && kept.iter().all(|s| s.branch.knee == Knee::Positive));
}

#[test]
fn jacobian_and_its_rate_match_finite_differences() {
    // J against central differences of the kernel's own foot position (h = 1e-6:
    // error ~h² + ε/h ≈ 1e-10); J̇ q̇ against differences of J q̇ along q(t) = q + q̇ t.
    let mut rng = Rng::new(77);
    let mut jw = Worst::new("J vs differences of foot_position (m/rad)", 1e-9);
    let mut jdw = Worst::new("J̇q̇ vs differences of J q̇ (relative)", 1e-8);
    for n in 0..2000 {
        let q = random_q(&mut rng);
        let qd = [rng.sym(20.0), rng.sym(20.0), rng.sym(20.0), rng.sym(20.0)];
        let j = k::foot_jacobian(&q);
        let h = 1e-6;
        for c in 0..4 {
            let (mut a, mut b) = (q, q);
            a[c] += h;
            b[c] -= h;
            let (fa, fb) = (k::foot_position(&a), k::foot_position(&b));
            for r in 0..3 {
                jw.see(((fa[r] - fb[r]) / (2.0 * h) - j[r][c]).abs(), n);
            }
        }
        // Fourth-order central difference, h = 1e-4: truncation ~(h |q̇|)⁴ / 30 ≈ 4e-11 with
        // the foot link turning at up to 60 rad/s; rounding ~ε |J q̇| / h ≈ 3e-11.
        let h = 1e-4;
        let at = |t: f64| {
            let qq = [0, 1, 2, 3].map(|i| q[i] + qd[i] * t);
            let jj = k::foot_jacobian(&qq);
            [0, 1, 2].map(|r| (0..4).map(|c| jj[r][c] * qd[c]).sum::<f64>())
        };
        let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        let want = [0, 1, 2].map(|r| (8.0 * (p1[r] - m1[r]) - (p2[r] - m2[r])) / (12.0 * h));
        let got = k::foot_jacobian_dot_qd(&k::JointState { q, qd });
        let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for r in 0..3 {
            jdw.see((got[r] - want[r]).abs() / scale, n);
        }
    }
    jw.assert();
    jdw.assert();
}
