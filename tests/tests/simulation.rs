//! Simulation (`leg-sim`) driven by the generated kernels: physics a simulator must keep.
//!
//! - A passive leg (no motor torque but the foot spring's, no gravity through the runtime
//!   kernel's parameters, the body fixed, no ground) keeps its energy T + V, T = ½ q̇ᵀ H q̇ and
//!   V = ½ k (q4 − q4_rest)², within 1e-8 over 10 s at 0.1 ms while the energy is in the slow
//!   modes, to what RK4 allows when the foot spring's stiff mode carries it, and never gains it
//!   when damped.
//! - RK4's trajectories converge at its order: halving dt divides the difference by 16.
//! - A leg standing on the ground under PD + gravity feed-forward settles where its torques are
//!   τ = g G n − A F_G (inverse dynamics at rest with the ground force it feels).
//! - The gait controller walks the paper's leg under a body moving at 0.3 m/s for 10 strides:
//!   the foot follows its plan, carries load in stance and stays put on the ground.
//! - The body's path enters as the kernels' inputs: a body moving at constant velocity leaves a
//!   foot in the air unaffected (Galilean invariance); Euler angles and quaternions made from a
//!   pose's rotation are the attitude the kernels read back.

use leg_kernel::model::{Fixed, FootKinematics, InverseDynamics};
use leg_kernel::{JointState, wright1999_derived, wright1999_runtime as leg};
use leg_sim::control::{Feedforward, Hold, Passive, Pd};
use leg_sim::ground::Ground;
use leg_sim::pose::{FromPose, Pose, Steady};
use leg_sim::{Integrator, Sample, SimError, Simulation};

leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, base = fixed, module = rig);
leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    attitude = quaternion,
    module = leg_q
);

fn start() -> JointState<f64, 4> {
    JointState { q: [0.3, 0.5, -0.8, 0.9], qd: [1.0, -0.5, 0.8, 2.0] }
}

fn energy(p: &leg::Params<f64>, s: &Sample<4>) -> f64 {
    s.kinetic_energy + 0.5 * p.k_foot * (s.state.q[3] - p.q4_rest).powi(2)
}

/// The foot-spring mode's frequency at `q`: ω² = k (H⁻¹)₄₄, (H⁻¹)₄₄ being the ankle's
/// acceleration under a unit ankle torque at rest.
fn spring_frequency(p: &leg::Params<f64>, q: &[f64; 4]) -> f64 {
    let x = leg::JointState { q: *q, qd: [0.0; 4] };
    let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
    let a = leg::forward_dynamics(p, &x, &[0.0, 0.0, 0.0, 1.0], &body, &leg::GroundForce([0.0; 3]));
    (p.k_foot * a[3]).sqrt()
}

/// Over 10 s of the undamped passive leg at time step `dt`: the largest |E(t) − E0| / E0, and
/// the loss RK4 alone would cause if all the energy were in the spring mode, Σ (ω dt)⁶ / 72
/// with ω along the trajectory (RK4 multiplies an oscillator's energy by 1 − (ω dt)⁶/72 + … per
/// step).
fn drift(start: &JointState<f64, 4>, dt: f64) -> (f64, f64) {
    let p = leg::Params { g: 0.0, c_foot: 0.0, ..leg::Params::nominal() };
    let kernel = leg::Kernel { params: p };
    let mut sim = Simulation::new(&kernel, Pose::default(), None, Passive, dt, Integrator::Rk4);
    let (mut e0, mut worst, mut rk4_loss) = (None, 0.0f64, 0.0);
    let end = sim
        .run(start, 10.0, |s| {
            let e = energy(&p, s);
            let e0 = *e0.get_or_insert(e);
            worst = worst.max((e - e0).abs() / e0);
            rk4_loss += (spring_frequency(&p, &s.state.q) * dt).powi(6) / 72.0;
        })
        .expect("simulates");
    assert!(end.q.iter().chain(&end.qd).all(|v| v.is_finite()));
    (worst, rk4_loss)
}

#[test]
fn passive_undamped_leg_keeps_its_energy() {
    // The figure: the leg swinging with its foot spring at rest at the start, so that the
    // energy is in the slow modes of the yaw, hip and knee (the spring only follows them):
    // ≤ 1e-8 of E0 over 10 s at 0.1 ms.
    let swing = JointState { q: [0.3, 0.5, -0.8, 0.3], qd: [1.0, -0.5, 0.8, 0.0] };
    let (d_swing, _) = drift(&swing, 1e-4);
    // With the foot joint set moving at 2 rad/s the stiff mode of the foot spring carries the
    // energy: ω = √(k (H⁻¹)₄₄) runs from 149 to 177 rad/s along this trajectory, and RK4's own
    // loss on that mode over 10 s at 0.1 ms is 2.9e-8 of the energy, above 1e-8 whatever the
    // kernel. Asserted there: the drift is RK4's, i.e. within 2× its loss on the spring mode at
    // 0.1 ms (the margin: ω changes along the path, which the linear estimate ignores) and
    // converging at RK4's order (≥ 4 over two halvings; a kernel error would leave a floor); and
    // 1e-8 at 0.05 ms, the step at which RK4 allows it.
    let [(d2, _), (d1, loss1), (d05, _)] = [2e-4, 1e-4, 5e-5].map(|dt| drift(&start(), dt));
    eprintln!(
        "undamped passive leg, 10 s: drift {d_swing:.3e} at 0.1 ms from a swing with the foot \
         spring at rest; with the foot joint moving {d2:.3e} (dt 0.2 ms), {d1:.3e} (0.1 ms; RK4's \
         loss on the spring mode {loss1:.3e}), {d05:.3e} (0.05 ms)"
    );
    assert!(d_swing <= 1e-8, "drift {d_swing:e} at 0.1 ms with the energy in the slow modes");
    assert!(d1 <= 2.0 * loss1, "drift {d1:e} at 0.1 ms is more than RK4's {loss1:e} explains");
    assert!(
        d2 / d1 >= 16.0 && d1 / d05 >= 16.0,
        "drift does not converge at RK4's order: {d2:e}, {d1:e}, {d05:e}"
    );
    assert!(d05 <= 1e-8, "drift {d05:e} at 0.05 ms");
}

#[test]
fn passive_damped_leg_never_gains_energy() {
    // dE/dt = −c q̇4² ≤ 0. Allowed per step: the rounding of E itself (a few ulps of E0); the
    // semi-implicit Euler step is first order, so it is held to the same sign only where its
    // own error is far below the damping's loss (not asserted for it).
    let p = leg::Params { g: 0.0, ..leg::Params::nominal() };
    let (kernel, dt) = (leg::Kernel { params: p }, 1e-4);
    let mut sim = Simulation::new(&kernel, Pose::default(), None, Passive, dt, Integrator::Rk4);
    let (mut first, mut last, mut worst_rise) = (None, 0.0f64, 0.0f64);
    sim.run(&start(), 10.0, |s| {
        let e = energy(&p, s);
        let e0 = *first.get_or_insert(e);
        if s.t > 0.0 {
            worst_rise = worst_rise.max((e - last) / e0);
        }
        last = e;
    })
    .expect("simulates");
    let e0 = first.expect("samples");
    eprintln!(
        "damped: E0 = {e0:.6} J, E(10 s) = {last:.6} J, largest rise in one step {worst_rise:.3e} of E0"
    );
    assert!(worst_rise <= 8.0 * f64::EPSILON, "energy rose by {worst_rise:e} of E0 in one step");
    assert!(last < e0);
}

/// The state after 0.5 s of the undamped passive leg with gravity at step `dt`.
fn end_state(dt: f64, integrator: Integrator) -> [f64; 8] {
    let p = leg::Params { c_foot: 0.0, ..leg::Params::nominal() };
    let kernel = leg::Kernel { params: p };
    let mut sim = Simulation::new(&kernel, Pose::default(), None, Passive, dt, integrator);
    let x = sim.run(&start(), 0.5, |_| {}).expect("simulates");
    std::array::from_fn(|i| if i < 4 { x.q[i] } else { x.qd[i - 4] })
}

fn distance(a: &[f64; 8], b: &[f64; 8]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn trajectories_converge_at_the_integrators_order() {
    // Differences of successive halvings: e(dt) − e(dt/2) ∝ dt^p, so the ratio of two in a row
    // is 2^p: 16 for RK4, 2 for semi-implicit Euler (within 15%: the next term of the error's
    // expansion at these steps).
    for (integrator, order, steps) in [
        (Integrator::Rk4, 4, [2e-4, 1e-4, 5e-5, 2.5e-5]),
        (Integrator::SemiImplicitEuler, 1, [4e-5, 2e-5, 1e-5, 5e-6]),
    ] {
        let ends = steps.map(|dt| end_state(dt, integrator));
        let d: Vec<f64> = (0..3).map(|i| distance(&ends[i], &ends[i + 1])).collect();
        let ratios = [d[0] / d[1], d[1] / d[2]];
        let shown: Vec<String> = d.iter().map(|v| format!("{v:.3e}")).collect();
        eprintln!(
            "{integrator:?}: differences {shown:?} for dt {steps:?}; ratios {ratios:.2?} (2^{order} = {})",
            1 << order
        );
        let want = f64::from(1 << order);
        assert!(
            ratios.iter().all(|r| (r / want - 1.0).abs() < 0.15),
            "{integrator:?} converges at order {ratios:?}"
        );
    }
}

#[test]
fn a_leg_standing_on_the_ground_settles_to_the_static_torques() {
    let k = rig::Kernel;
    // A posture with the foot below the shoulder; the ground 5 mm above its tip (z is down), so
    // the PD presses the foot in and the ground carries part of the leg's weight.
    let posture = [0.0, 0.6, -1.2, 0.3];
    let tip = {
        let (x0, f): ([f64; 3], [f64; 3]) = (k.shoulder_position(), k.foot_position(&posture));
        [0, 1, 2].map(|i| x0[i] + f[i])
    };
    // Regularised friction has no stiction: the foot creeps to where the PD's push is normal
    // to the ground, at the rate the PD's stiffness at the foot over μ F_n / slip sets. With
    // friction at 76% of μ F_n at 0.1 m/s that takes a few hundredths of a second (at 1 mm/s,
    // seconds: the creep was still 4 mm/s after 3 s at 2 cm/s).
    let ground = Ground {
        slip: 0.1,
        ..Ground::new([tip[0], tip[1], tip[2] - 0.005], [0.0, 0.0, -1.0], 2e4, 300.0, 0.8)
    };
    let pd = Pd {
        reference: Hold(posture),
        kp: [150.0, 150.0, 150.0, 0.0],
        kd: [3.0, 3.0, 3.0, 0.0],
        feedforward: Feedforward::Gravity,
        driven: [true, true, true, false],
    };
    let mut sim = Simulation::new(&k, Pose::default(), Some(ground), pd, 1e-4, Integrator::Rk4);
    let mut last = None;
    let x = JointState { q: posture, qd: [0.0; 4] };
    sim.run(&x, 3.0, |s| last = Some(*s)).expect("simulates");
    let s = last.expect("samples");
    // At rest the torques are inverse dynamics at q̈ = 0 with the ground force felt:
    // τ + spring = g G n − A F_G (eq 18 with q̇ = q̈ = 0 on a fixed base).
    let tau: [f64; 4] = std::array::from_fn(|i| s.tau[i] + s.spring[i]);
    let force = leg_kernel::GroundForce(s.ground_force); // the rig's world is its body frame
    let held = k.inverse_dynamics(&JointState { q: s.state.q, qd: [0.0; 4] }, &[0.0; 4], &Fixed, &force);
    let scale = held.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let residual = tau.iter().zip(&held).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    eprintln!(
        "standing: ground force {:.4?} N, torques {tau:.5?} N·m, |τ − (g G n − A F_G)| = {residual:.2e} of {scale:.3} N·m, |q̇| ≤ {:.1e}",
        s.ground_force,
        s.state.qd.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    );
    assert!(s.ground_force[2] < -1.0, "the ground carries the foot: {:?}", s.ground_force);
    assert!(residual < 1e-6, "not settled to the static torques: {residual:e}");
}

#[test]
fn a_steadily_moving_body_does_not_change_the_legs_motion() {
    let k = wright1999_derived::Kernel;
    let pd = || Pd {
        reference: |t: f64| {
            (
                [0.3 * t.sin(), 0.5, -1.0 + 0.2 * t, 0.3],
                [0.3 * t.cos(), 0.0, 0.2, 0.0],
                [-0.3 * t.sin(), 0.0, 0.0, 0.0],
            )
        },
        kp: [40.0; 4],
        kd: [1.0; 4],
        feedforward: Feedforward::InverseDynamics,
        driven: [true, true, true, false],
    };
    let still = Pose::default();
    let moving = Steady { start: Pose { velocity: [0.3, 0.1, 0.0], ..still } };
    let x = JointState { q: [0.0, 0.5, -1.0, 0.3], qd: [0.0; 4] };
    let mut a = Vec::new();
    Simulation::new(&k, still, None, pd(), 1e-3, Integrator::Rk4).run(&x, 1.0, |s| a.push(*s)).expect("runs");
    let mut b = Vec::new();
    Simulation::new(&k, moving, None, pd(), 1e-3, Integrator::Rk4)
        .run(&x, 1.0, |s| b.push(*s))
        .expect("runs");
    for (s, m) in a.iter().zip(&b) {
        assert_eq!((s.state, s.tau), (m.state, m.tau), "at t = {}", s.t);
        let shifted: [f64; 3] = [0, 1, 2].map(|i| s.foot[i] + moving.start.velocity[i] * m.t);
        assert!(shifted.iter().zip(&m.foot).all(|(p, q)| (p - q).abs() < 1e-12), "the foot rides along");
    }
}

#[test]
fn poses_become_the_attitudes_the_kernels_read() {
    // Body → world rotations of random axes and angles; the kernels' A01 is world → body.
    let mut seed = 7u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..1000 {
        let axis = [next(), next(), next()];
        let n = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (u, angle) = (axis.map(|v| v / n), 3.0 * next());
        let (s, c) = angle.sin_cos();
        let r: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
                (if i == j { c } else { 0.0 }) + (1.0 - c) * u[i] * u[j] + s * skew[i][j]
            })
        });
        let pose = Pose { rotation: r, ..Pose::default() };
        let euler: wright1999_derived::Body<f64> = FromPose::from_pose(&pose).expect("a rotation");
        let quat: leg_q::Body<f64> = FromPose::from_pose(&pose).expect("a rotation");
        // Near θ = ±π/2 Euler angles lose digits as 1 / cos θ (φ and ψ become one angle); a
        // quaternion does not.
        let cos_theta = r[0][0].hypot(r[1][0]);
        let euler_tol = 8.0 * f64::EPSILON / cos_theta;
        let a01s = [
            (wright1999_derived::body_rotation(&euler.attitude), euler_tol.max(1e-15)),
            (leg_q::body_rotation(&quat.attitude), 8.0 * f64::EPSILON),
        ];
        for (a01, tol) in a01s {
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (a01[i][j] - r[j][i]).abs() <= tol,
                        "A01 = Rᵀ within {tol:e}: {a01:?} against {r:?}"
                    );
                }
            }
        }
    }
    let skewed = Pose { rotation: [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], ..Pose::default() };
    assert!(<wright1999_derived::Body<f64> as FromPose>::from_pose(&skewed).is_err());
    // A fixed base's body is the world: a moving path is refused, not ignored.
    let k = rig::Kernel;
    let moving = Steady { start: Pose { velocity: [0.3, 0.0, 0.0], ..Pose::default() } };
    let mut sim = Simulation::new(&k, moving, None, Passive, 1e-3, Integrator::Rk4);
    let err = sim.run(&JointState { q: [0.0; 4], qd: [0.0; 4] }, 0.1, |_| {}).expect_err("refused");
    assert!(matches!(err, SimError::Pose { .. }), "{err}");
    let mut sim = Simulation::new(&k, Pose::default(), None, Passive, 0.0, Integrator::Rk4);
    assert_eq!(sim.run(&JointState { q: [0.0; 4], qd: [0.0; 4] }, 0.1, |_| {}), Err(SimError::Step));
}

/// The walk of docs/simulation.md: the paper's leg under a level body moving forward (E1) at
/// 0.3 m/s; z is down, the ground level with the foot at the neutral posture. At q1 = π/2 the
/// hip and knee swing in the plane of E1, so the stride needs no yaw; at q1 = 0 it would cross
/// that plane with the foot 3 cm from the yaw axis, sweeping past it, where the yaw rate grows
/// without bound (37 rad/s and 86 N·m at the hip were seen). The posture, gait, ground, path.
fn walking(k: &impl FootKinematics<f64, 4>) -> ([f64; 4], leg_sim::gait::Gait, Ground, Steady) {
    let posture = [std::f64::consts::FRAC_PI_2, 0.6, -1.2, 0.3];
    let (x0, f): ([f64; 3], [f64; 3]) = (k.shoulder_position(), k.foot_position(&posture));
    let neutral = [0, 1, 2].map(|i| x0[i] + f[i]);
    let gait = leg_sim::gait::Gait {
        period: 0.8,
        duty: 0.6,
        speed: 0.3,
        height: 0.03,
        neutral,
        forward: [1.0, 0.0, 0.0],
        up: [0.0, 0.0, -1.0],
    };
    // The ground 1 mm above the stance path: the stance foot presses into it and carries load
    // (the body's path is prescribed, so nothing else would make it).
    let surface = [neutral[0], neutral[1], neutral[2] - 1e-3];
    let ground = Ground { slip: 0.01, ..Ground::new(surface, [0.0, 0.0, -1.0], 2e4, 300.0, 0.8) };
    let path = Steady { start: Pose { velocity: [0.3, 0.0, 0.0], ..Pose::default() } };
    (posture, gait, ground, path)
}

#[test]
fn the_gait_controller_walks_the_leg_under_a_moving_body() {
    use leg_sim::gait::GaitController;
    use leg_sim::pose::BodyPath;
    let k = wright1999_derived::Kernel;
    let (posture, gait, ground, path) = walking(&k);
    let controller = GaitController::new(gait, 400.0, 40.0, [true, true, true, false], posture);
    let mut sim = Simulation::new(&k, path, Some(ground), controller, 1e-4, Integrator::Rk4);
    let strides = 10;
    let mut samples = Vec::new();
    let start = JointState { q: posture, qd: [0.0; 4] };
    sim.run(&start, strides as f64 * gait.period, |s| samples.push(*s)).expect("walks");
    // From the second stride on: the foot against its plan in the world, and how far each
    // stance foot slides on the ground.
    let (mut worst, mut sum2, mut n) = (0.0f64, 0.0, 0usize);
    let mut slide = 0.0f64;
    let mut stance_start: Option<[f64; 3]> = None;
    let mut peak = [0.0f64; 4];
    for s in samples.iter().filter(|s| s.t >= gait.period) {
        let pose = path.pose(s.t);
        let (target, _, _) = gait.at(s.t);
        let planned = [0, 1, 2].map(|i| pose.position[i] + target[i]);
        let e = (0..3).map(|i| (s.foot[i] - planned[i]).powi(2)).sum::<f64>().sqrt();
        (worst, sum2, n) = (worst.max(e), sum2 + e * e, n + 1);
        if gait.in_stance(s.t) {
            let at = *stance_start.get_or_insert(s.foot);
            let moved = ((s.foot[0] - at[0]).powi(2) + (s.foot[1] - at[1]).powi(2)).sqrt();
            slide = slide.max(moved);
        } else {
            stance_start = None;
        }
        for (p, t) in peak.iter_mut().zip(&s.tau) {
            *p = p.max(t.abs());
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    // Loaded in mid-stance, in the air in mid-swing (phase 0 is mid-stance).
    let at_phase =
        |phase: f64| samples.iter().filter(move |s| ((s.t / gait.period) - phase).rem_euclid(1.0) < 1e-3);
    let loaded = at_phase(0.0).skip(1).all(|s| s.ground_force[2] < -10.0);
    let airborne = at_phase(0.5).all(|s| s.ground_force == [0.0; 3]);
    let travelled = samples.last().map(|s| s.foot[0] - samples[0].foot[0]).unwrap_or(0.0);
    eprintln!(
        "walking, {strides} strides of {:.3} m at 0.3 m/s: foot tracking error RMS {:.2} mm, largest {:.2} mm; stance slide ≤ {:.3} mm; peak torques {peak:.3?} N·m; mid-stance load ≥ {:.1} N; the foot travelled {travelled:.3} m; {} inverse-kinematics misses",
        gait.stride(),
        rms * 1e3,
        worst * 1e3,
        slide * 1e3,
        at_phase(0.0).skip(1).map(|s| -s.ground_force[2]).fold(f64::INFINITY, f64::min),
        sim.controller.misses
    );
    assert_eq!(sim.controller.misses, 0, "every foot target reached by the inverse kinematics");
    assert!(loaded && airborne, "the foot carries load in stance and is in the air in swing");
    // The plan is followed to a small fraction of the stride (0.144 m): 1.1 mm RMS, the largest
    // (5.5 mm) just after lift-off, where the unloaded foot spring rings (the foot joint has no
    // motor; with the stance path on the surface instead of 1 mm into it, 0.31 and 0.71 mm).
    // The stance foot stays put, and has gone as far as the body: 10 × 0.8 s × 0.3 m/s.
    assert!(rms < 2e-3 && worst < 1e-2, "tracking error RMS {rms:e} m, largest {worst:e} m");
    assert!(slide < 2e-3, "the stance foot slid {slide:e} m");
    assert!((travelled - 2.4).abs() < 2e-3, "the foot travelled {travelled} m");
    // The run's picture has every series (each angle with its reference).
    let svg = leg_sim::plot::svg(&samples, "walking").expect("draws");
    assert!((1..=4).all(|i| svg.contains(&format!("q{i} reference")) && svg.contains(&format!("τ{i}"))));
}

/// The command line's interpreted kernel (`leg-codegen simulate`) steps the same operations in
/// the same order as the generated one: its runs are the compiled kernel's, bit for bit.
#[test]
fn the_interpreted_kernel_simulates_as_the_generated_one_bit_for_bit() {
    use leg_codegen::simulate::kernel::{Interpreted, Moving};
    use leg_sim::gait::GaitController;
    let spec = leg_codegen::load_spec(std::path::Path::new("../specs/wright1999.yaml")).expect("the spec");
    let bits = |s: &Sample<4>| -> Vec<u64> {
        let values = s.state.q.iter().chain(&s.state.qd).chain(&s.tau).chain(&s.ground_force).chain(&s.foot);
        values.map(|v| v.to_bits()).collect()
    };
    // Two strides of the walk: the moving base, the ground, the gait controller's inverse
    // kinematics and computed torque.
    let interpreted = Interpreted::<4, Moving>::new(&spec).expect("interprets");
    let compiled = wright1999_derived::Kernel;
    let (posture, gait, ground, path) = walking(&compiled);
    let standing = JointState { q: posture, qd: [0.0; 4] };
    let controller = GaitController::new(gait, 400.0, 40.0, [true, true, true, false], posture);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    Simulation::new(&compiled, path, Some(ground), controller, 1e-4, Integrator::Rk4)
        .run(&standing, 1.6, |s| a.push(bits(s)))
        .expect("walks");
    Simulation::new(&interpreted, path, Some(ground), controller, 1e-4, Integrator::Rk4)
        .run(&standing, 1.6, |s| b.push(bits(s)))
        .expect("walks");
    assert!(a.len() == 16_001 && a == b, "the interpreted walk differs from the compiled one");
    // A fixed base (the rig kernel), passive and damped, from a moving start.
    let interpreted = Interpreted::<4, Fixed>::new(&spec).expect("interprets");
    let (mut a, mut b) = (Vec::new(), Vec::new());
    Simulation::new(&rig::Kernel, Pose::default(), None, Passive, 1e-4, Integrator::SemiImplicitEuler)
        .run(&start(), 0.5, |s| a.push(bits(s)))
        .expect("runs");
    Simulation::new(&interpreted, Pose::default(), None, Passive, 1e-4, Integrator::SemiImplicitEuler)
        .run(&start(), 0.5, |s| b.push(bits(s)))
        .expect("runs");
    assert!(a.len() == 5_001 && a == b, "the interpreted rig differs from the compiled one");
}

/// `leg-codegen design`'s gradient is the objective's exact derivative (central differences
/// agree), and its optimum on the paper's leg is a first-order optimum on the bounds whose spec
/// passes `check`.
#[test]
fn the_design_gradient_is_exact_and_its_optimum_first_order() {
    use leg_codegen::design::{Design, design, task};
    use leg_codegen::validate::check::{Settings, check};
    let path = std::path::Path::new("../specs/wright1999.yaml");
    let source = std::fs::read_to_string(path).expect("reads");
    let spec = leg_codegen::parse_spec(&source, path).expect("the spec");
    let t = task::load(std::path::Path::new("../specs/tasks/wright1999_walk.yaml"), &spec).expect("the task");
    for objective in [task::Objective::RmsTorque, task::Objective::PositiveWork, task::Objective::PeakTorque]
    {
        let d = Design::new(&spec, task::Task { objective, ..t.clone() }).expect("a design");
        let at = [0.31, 0.28];
        let e = d.evaluate(&at);
        assert!(e.unreached == 0 && e.beyond_limits == 0 && e.penalty == 0.0);
        for i in 0..2 {
            // h = 1e-6 m: truncation h² f‴ / 6 and rounding 1e-16 f / h, both near 1e-10 of f.
            let h = 1e-6;
            let (mut up, mut down) = (at, at);
            up[i] += h;
            down[i] -= h;
            let fd = (d.evaluate(&up).objective - d.evaluate(&down).objective) / (2.0 * h);
            let error = (fd - e.gradient[i]).abs() / e.gradient[i].abs().max(e.objective);
            eprintln!(
                "{objective:?} ∂f/∂p{i}: exact {:.9e}, central {fd:.9e}, relative {error:.1e}",
                e.gradient[i]
            );
            // 1e-7, the tolerance for sensitivities.
            assert!(error < 1e-7, "{objective:?}: ∂f/∂p{i} {} against {fd}", e.gradient[i]);
        }
    }
    let found = design(&Design::new(&spec, t).expect("a design"), &source).expect("designs");
    eprintln!(
        "design: {} → {} N·m RMS; L2, L3 {:?} → {:?}; {} PANOC iterations; projected gradient {:.2e}",
        found.before.objective,
        found.after.objective,
        found.start,
        found.best,
        found.iterations,
        found.projected_gradient
    );
    assert!(found.converged && found.after.objective < 0.9 * found.before.objective);
    assert!(found.projected_gradient <= 1e-6, "projected gradient {:e}", found.projected_gradient);
    let best = leg_codegen::parse_spec(&found.text, path).expect("reads back");
    for form in [leg_codegen::Options::paper(), leg_codegen::Options::derived()] {
        let report = check(&best, &form, &Settings::new(1000, 7)).expect("checks");
        assert!(report.outputs.iter().all(|r| r.passed(&[])), "the designed spec passes check");
    }
}
