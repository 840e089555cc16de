//! Simulation soundness: the generated forward dynamics integrated by RK4 conserves energy
//! when it should and never creates it.
//!
//! A passive leg: no motor torque but the foot spring's, no gravity (g = 0 through the runtime
//! kernel's parameters), the body fixed, no ground contact. Energy is T + V with
//! T = ½ q̇ᵀ H q̇ (the kernel's H) and V = ½ k (q4 − q4_rest)². 10 s at dt = 0.1 ms.

use leg_kernel::wright1999_runtime as leg;

const DT: f64 = 1e-4;
const STEPS: usize = 100_000;

type State = ([f64; 4], [f64; 4]);

fn accel(p: &leg::Params<f64>, (q, qd): &State) -> [f64; 4] {
    let x = leg::JointState { q: *q, qd: *qd };
    let tau = leg::spring_torque(p, &x);
    leg::forward_dynamics(p, &x, &tau, &at_rest(), &leg::GroundForce([0.0; 3]))
}

/// The body fixed and level.
fn at_rest() -> leg::Body<f64> {
    leg::Body::at_rest(leg::Euler321([0.0; 3]))
}

fn rk4(p: &leg::Params<f64>, s: &State) -> State {
    rk4_dt(p, s, DT)
}

fn rk4_dt(p: &leg::Params<f64>, s: &State, dt: f64) -> State {
    let add = |a: &[f64; 4], b: &[f64; 4], h: f64| [0, 1, 2, 3].map(|i| a[i] + h * b[i]);
    let (q, qd) = s;
    let k1 = (*qd, accel(p, s));
    let s2 = (add(q, &k1.0, dt / 2.0), add(qd, &k1.1, dt / 2.0));
    let k2 = (s2.1, accel(p, &s2));
    let s3 = (add(q, &k2.0, dt / 2.0), add(qd, &k2.1, dt / 2.0));
    let k3 = (s3.1, accel(p, &s3));
    let s4 = (add(q, &k3.0, dt), add(qd, &k3.1, dt));
    let k4 = (s4.1, accel(p, &s4));
    let step = |x: &[f64; 4], a: [f64; 4], b: [f64; 4], c: [f64; 4], d: [f64; 4]| {
        [0, 1, 2, 3].map(|i| x[i] + dt / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]))
    };
    (step(q, k1.0, k2.0, k3.0, k4.0), step(qd, k1.1, k2.1, k3.1, k4.1))
}

fn energy(p: &leg::Params<f64>, (q, qd): &State) -> f64 {
    let h = leg::mass_matrix(p, q);
    let kinetic: f64 =
        (0..4).map(|i| (0..4).map(|j| qd[i] * h[i][j] * qd[j]).sum::<f64>()).sum::<f64>() / 2.0;
    kinetic + 0.5 * p.k_foot * (q[3] - p.q4_rest).powi(2)
}

fn start() -> State {
    ([0.3, 0.5, -0.8, 0.9], [1.0, -0.5, 0.8, 2.0])
}

/// The foot-spring mode's frequency at `q`: ω² = k (H⁻¹)₄₄, (H⁻¹)₄₄ being the ankle's
/// acceleration under a unit ankle torque at rest.
fn spring_frequency(p: &leg::Params<f64>, q: &[f64; 4]) -> f64 {
    let x = leg::JointState { q: *q, qd: [0.0; 4] };
    let a = leg::forward_dynamics(p, &x, &[0.0, 0.0, 0.0, 1.0], &at_rest(), &leg::GroundForce([0.0; 3]));
    (p.k_foot * a[3]).sqrt()
}

/// Over 10 s of the undamped passive leg at time step `dt`: the largest |E(t) − E0| / E0, and
/// the loss RK4 alone would cause if all the energy were in the spring mode, Σ (ω dt)⁶ / 72
/// with ω along the trajectory (RK4 multiplies an oscillator's energy by 1 − (ω dt)⁶/72 + … per
/// step).
fn drift(dt: f64) -> (f64, f64) {
    let p = leg::Params { g: 0.0, c_foot: 0.0, ..leg::Params::nominal() };
    let mut s = start();
    let e0 = energy(&p, &s);
    let (mut worst, mut rk4_loss) = (0.0f64, 0.0);
    for _ in 0..(10.0 / dt).round() as usize {
        rk4_loss += (spring_frequency(&p, &s.0) * dt).powi(6) / 72.0;
        s = rk4_dt(&p, &s, dt);
        worst = worst.max((energy(&p, &s) - e0).abs() / e0);
    }
    assert!(s.0.iter().chain(&s.1).all(|v| v.is_finite()));
    (worst, rk4_loss)
}

#[test]
fn passive_undamped_leg_keeps_its_energy() {
    // The foot spring makes a stiff mode: ω = √(k (H⁻¹)₄₄) runs from 149 to 177 rad/s along
    // this trajectory. RK4's own loss on that mode over 10 s at 0.1 ms is 2.9e-8 of the energy:
    // the 1e-8 at 0.1 ms is below what RK4 can do on this leg, whatever the kernel. So
    // asserted: the drift is RK4's, i.e. within 2× its loss on the spring mode at 0.1 ms (the
    // margin: ω changes along the path, which the linear estimate ignores) and converging at
    // RK4's order (≥ 4 over two halvings; a kernel error would leave a floor); and 1e-8 at
    // 0.05 ms, the step at which RK4 allows it.
    let [(d2, _), (d1, loss1), (d05, _)] = [2e-4, DT, 5e-5].map(drift);
    eprintln!(
        "undamped passive leg, 10 s: drift {d2:.3e} (dt 0.2 ms), {d1:.3e} (0.1 ms; RK4's loss on the \
         spring mode {loss1:.3e}), {d05:.3e} (0.05 ms)"
    );
    assert!(d1 <= 2.0 * loss1, "drift {d1:e} at 0.1 ms is more than RK4's {loss1:e} explains");
    assert!(
        d2 / d1 >= 16.0 && d1 / d05 >= 16.0,
        "drift does not converge at RK4's order: {d2:e}, {d1:e}, {d05:e}"
    );
    assert!(d05 <= 1e-8, "drift {d05:e} at 0.05 ms");
}

#[test]
fn passive_damped_leg_never_gains_energy() {
    // dE/dt = −c q̇4² ≤ 0. Allowed per step: the rounding of E itself (a few ulps of E0).
    let p = leg::Params { g: 0.0, ..leg::Params::nominal() };
    let mut s = start();
    let e0 = energy(&p, &s);
    let mut e = e0;
    let mut worst_rise = 0.0f64;
    for _ in 0..STEPS {
        s = rk4(&p, &s);
        let next = energy(&p, &s);
        worst_rise = worst_rise.max((next - e) / e0);
        e = next;
    }
    eprintln!("damped: E0 = {e0:.6} J, E(10 s) = {e:.6} J, largest rise in one step {worst_rise:.3e} of E0");
    assert!(worst_rise <= 8.0 * f64::EPSILON, "energy rose by {worst_rise:e} of E0 in one step");
    assert!(e < e0);
}
