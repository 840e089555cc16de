//! Random states for `check` and the tests: the ranges they are drawn from, scaled to the leg,
//! and the draw.

use super::reference::Chain;
use crate::rng::Rng;
use crate::spec::{Attitude, Base};
use crate::state::{AttitudeValue, State};
use nalgebra::{Matrix3, Vector3};

impl State {
    /// The state with τ from the reference (so that forward dynamics must give back `qdd`) and
    /// the ground force in foot-frame components from `fg`.
    pub fn completed(mut self, chain: &Chain) -> State {
        self.tau = chain.rnea(&self).tau;
        let foot = chain.kinematics(&self.q).frames.last().copied().unwrap_or_else(Matrix3::identity);
        self.fg_foot = (foot.transpose() * Vector3::from(self.fg)).into();
        self
    }
}

/// The ranges of random states, scaled to the leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranges {
    /// |q̇_i| ≤, rad/s.
    pub joint_rate: f64,
    /// |q̈_i| ≤, rad/s².
    pub joint_acceleration: f64,
    /// |ω0_k| ≤, rad/s.
    pub body_rate: f64,
    /// |α0_k| ≤, rad/s².
    pub body_angular_acceleration: f64,
    /// |R̈0_k| ≤, m/s².
    pub body_acceleration: f64,
    /// |F_k| ≤, N.
    pub ground_force: f64,
}

impl Ranges {
    /// Ranges for `chain`: body accelerations up to 5 g, ground forces up to 10 times the leg's
    /// weight (what a leg carrying a body several times its mass meets at touchdown), the
    /// joints and the body's rotation as fast as a running robot's (20 rad/s, 100 rad/s²;
    /// 5 rad/s, 100 rad/s²). Scaling to the leg keeps every term of τ comparable whatever the
    /// leg weighs: a fixed 500 N on a leg of 1 g bodies buries H q̈ under rounding.
    pub fn for_leg(chain: &Chain) -> Ranges {
        // A weightless spec (g = 0) is still a leg on Earth for the sizes of its loads.
        let g = if chain.gravity.norm() > 0.0 { chain.gravity.norm() } else { 9.80665 };
        let mass: f64 = chain.links.iter().map(|l| l.mass).sum();
        Ranges {
            joint_rate: 20.0,
            joint_acceleration: 100.0,
            body_rate: 5.0,
            body_angular_acceleration: 100.0,
            body_acceleration: 5.0 * g,
            ground_force: 10.0 * mass * g,
        }
    }
}

impl std::fmt::Display for Ranges {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "|q̇| ≤ {} rad/s, |q̈| ≤ {} rad/s², |ω0| ≤ {} rad/s, |α0| ≤ {} rad/s², |R̈0| ≤ {:.3} m/s², |F| ≤ {:.4} N per component; angles over the whole circle, pitch within ±1.4 rad",
            self.joint_rate,
            self.joint_acceleration,
            self.body_rate,
            self.body_angular_acceleration,
            self.body_acceleration,
            self.ground_force
        )
    }
}

/// A random state for `chain` on `base` within `ranges`: joint angles over the whole circle,
/// the body's pitch within ±1.4 rad (away from the Euler singularity), τ from the reference.
pub fn random_state(chain: &Chain, base: Base, ranges: &Ranges, rng: &mut Rng) -> State {
    let n = chain.dof();
    let pi = std::f64::consts::PI;
    let mut s = State::zero(n, base);
    s.q = (0..n).map(|_| rng.sym(pi)).collect();
    s.qd = (0..n).map(|_| rng.sym(ranges.joint_rate)).collect();
    s.qdd = (0..n).map(|_| rng.sym(ranges.joint_acceleration)).collect();
    let euler = [rng.sym(pi), rng.sym(1.4), rng.sym(pi)];
    s.attitude = AttitudeValue::from_euler(euler, base, chain.gravity);
    let omega0 = rng.sym3(ranges.body_rate);
    let alpha0 = rng.sym3(ranges.body_angular_acceleration);
    let r0dd = rng.sym3(ranges.body_acceleration);
    if let Base::Moving(_) = base {
        (s.omega0, s.alpha0, s.r0dd) = (omega0, alpha0, r0dd);
    }
    s.fg = rng.sym3(ranges.ground_force);
    let (euler_d, euler_dd) = (rng.sym3(5.0), rng.sym3(100.0));
    if base == Base::Moving(Attitude::Euler321) {
        (s.euler_d, s.euler_dd) = (euler_d, euler_dd);
    }
    s.completed(chain)
}

/// `count` seeded random states.
pub fn random_states(chain: &Chain, base: Base, ranges: &Ranges, count: usize, seed: u64) -> Vec<State> {
    let mut rng = Rng::new(seed);
    (0..count).map(|_| random_state(chain, base, ranges, &mut rng)).collect()
}
