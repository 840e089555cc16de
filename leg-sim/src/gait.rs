//! A walking gait for one leg: the foot tip's path in the body frame (stance: back along the
//! ground as fast as the body moves forward; swing: forward through the air), turned into joint
//! references by inverse kinematics on the driven joints and tracked by computed torque.

use crate::control::{Controller, Measured};
use crate::pose::dot;
use leg_interface::JointState;
use leg_interface::model::{FootKinematics, InverseDynamics};

/// A periodic stance-and-swing foot path, body components, for a body moving along `forward`
/// at a constant speed over a flat ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    /// The stride's period, s.
    pub period: f64,
    /// The fraction of the period in stance (0 < duty < 1).
    pub duty: f64,
    /// The body's speed, m/s: the stance foot sweeps backwards at it, so it stays put on the
    /// ground; the stride length is speed × duty × period.
    pub speed: f64,
    /// How high the swing foot lifts, m.
    pub height: f64,
    /// The foot tip at mid-stance, from the body frame's origin, body components, m (on the
    /// ground).
    pub neutral: [f64; 3],
    /// The walking direction, a unit vector in body components.
    pub forward: [f64; 3],
    /// Up (away from the ground), a unit vector in body components.
    pub up: [f64; 3],
}

impl Gait {
    /// The stride length, m.
    pub fn stride(&self) -> f64 {
        self.speed * self.duty * self.period
    }

    /// Whether the foot is in stance at `t` (the period starts at mid-stance).
    pub fn in_stance(&self, t: f64) -> bool {
        let phase = (t / self.period + self.duty / 2.0).rem_euclid(1.0);
        phase < self.duty
    }

    /// The foot tip's position, velocity and acceleration at `t`, body components.
    pub fn at(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (ts, tw) = (self.duty * self.period, (1.0 - self.duty) * self.period);
        let stride = self.stride();
        // Time since the stance began; the period's origin is mid-stance.
        let since = (t + ts / 2.0).rem_euclid(self.period);
        let (along, along_d, along_dd, lift, lift_d, lift_dd) = if since < ts {
            (stride / 2.0 - self.speed * since, -self.speed, 0.0, 0.0, 0.0, 0.0)
        } else {
            // Forward from −S/2 to S/2 by a quintic leaving and rejoining the stance's velocity
            // (−speed) with zero acceleration; up and down by h sin²(π u).
            let u = (since - ts) / tw;
            let (s, sd, sdd) = swing_blend(u, stride, -self.speed * tw);
            let (l, ld, ldd) = (
                self.height * (std::f64::consts::PI * u).sin().powi(2),
                self.height * std::f64::consts::PI * (2.0 * std::f64::consts::PI * u).sin(),
                self.height * 2.0 * std::f64::consts::PI.powi(2) * (2.0 * std::f64::consts::PI * u).cos(),
            );
            (s, sd / tw, sdd / (tw * tw), l, ld / tw, ldd / (tw * tw))
        };
        let f = |a: f64, l: f64| [0, 1, 2].map(|i| a * self.forward[i] + l * self.up[i]);
        let p = f(along, lift);
        ([0, 1, 2].map(|i| self.neutral[i] + p[i]), f(along_d, lift_d), f(along_dd, lift_dd))
    }
}

/// The swing's forward coordinate over u ∈ [0, 1] and its first two derivatives by u: from
/// −S/2 to S/2, its derivative `v` (the stance's speed × swing time, negative) at both ends
/// and zero second derivative there (a quintic: continuous acceleration into stance).
fn swing_blend(u: f64, stride: f64, v: f64) -> (f64, f64, f64) {
    // s(u) = −S/2 + v u + (S − v) (10u³ − 15u⁴ + 6u⁵): s(0) = −S/2, s(1) = S/2, s'(0) = s'(1) = v,
    // s''(0) = s''(1) = 0.
    let d = stride - v;
    let (u2, u3) = (u * u, u * u * u);
    let shape = 10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2;
    let shape_d = 30.0 * u2 - 60.0 * u3 + 30.0 * u3 * u;
    let shape_dd = 60.0 * u - 180.0 * u2 + 120.0 * u3;
    (-stride / 2.0 + v * u + d * shape, v + d * shape_d, d * shape_dd)
}

/// A gait tracked by computed torque: at each step the gait's foot target (position, velocity,
/// acceleration) becomes joint references for the driven joints (Newton's method on the foot
/// position, the passive joints at their measured values and still), and
/// τ = inverse_dynamics(q, q̇, q̈_ref + Kp e + Kd ė, body, measured contact) on the driven joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitController<const N: usize> {
    /// The foot's path.
    pub gait: Gait,
    /// Error dynamics ë + Kd ė + Kp e = 0: Kp, 1/s².
    pub kp: f64,
    /// Kd, 1/s.
    pub kd: f64,
    /// Which joints have a motor (the others are left to their springs).
    pub driven: [bool; N],
    /// The last joint reference (the next solve starts from it).
    pub reference: [f64; N],
    /// Steps whose foot target the inverse kinematics did not reach within 1e-9 m (their
    /// reference is the nearest point found).
    pub misses: usize,
}

impl<const N: usize> GaitController<N> {
    /// The controller, starting its inverse kinematics from `q`.
    pub fn new(gait: Gait, kp: f64, kd: f64, driven: [bool; N], q: [f64; N]) -> Self {
        GaitController { gait, kp, kd, driven, reference: q, misses: 0 }
    }
}

/// Solves the N × N system `a x = b` by Gaussian elimination with partial pivoting; `None` if
/// `a` is singular to working precision.
fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for c in 0..N {
        let p = (c..N).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-14 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let (pivot_row, pivot_b) = (a[c], b[c]);
        for (row, rb) in a.iter_mut().zip(b.iter_mut()).skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * p;
            }
            *rb -= f * pivot_b;
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let s: f64 = (r + 1..N).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

/// The driven joints' changes `dq` that move the foot by `dx` to first order, least squares
/// with a small damping (Jᵀ J + λ I) dq = Jᵀ dx over the driven columns of `jac`.
fn step<const N: usize>(jac: &[[f64; N]; 3], dx: &[f64; 3], driven: &[bool; N]) -> Option<[f64; N]> {
    let mut a = [[0.0; N]; N];
    let mut b = [0.0; N];
    for i in 0..N {
        for j in 0..N {
            a[i][j] = if driven[i] && driven[j] { (0..3).map(|r| jac[r][i] * jac[r][j]).sum() } else { 0.0 };
        }
        // λ = 1e-10 m²: negligible beside a leg's J ᵀ J (~1e-2 m²), it keeps a stretched leg
        // solvable; an undriven joint's row is the identity and its change zero.
        a[i][i] += if driven[i] { 1e-10 } else { 1.0 };
        b[i] = if driven[i] { (0..3).map(|r| jac[r][i] * dx[r]).sum() } else { 0.0 };
    }
    solve(a, b)
}

impl<K, const N: usize> Controller<K, N> for GaitController<N>
where
    K: FootKinematics<f64, N> + InverseDynamics<f64, N>,
{
    fn torque(&mut self, kernel: &K, m: &Measured<'_, K, N>) -> [f64; N] {
        let (target, target_d, target_dd) = self.gait.at(m.t);
        let x0 = kernel.shoulder_position();
        let tip = |q: &[f64; N]| {
            let f = kernel.foot_position(q);
            [0, 1, 2].map(|i| x0[i] + f[i])
        };
        // The passive joints where they are; the driven ones from the last reference.
        let mut q: [f64; N] =
            core::array::from_fn(|i| if self.driven[i] { self.reference[i] } else { m.state.q[i] });
        let mut reached = false;
        for _ in 0..30 {
            let p = tip(&q);
            let dx = [0, 1, 2].map(|i| target[i] - p[i]);
            if dot(&dx, &dx).sqrt() < 1e-9 {
                reached = true;
                break;
            }
            let Some(dq) = step(&kernel.foot_jacobian(&q), &dx, &self.driven) else { break };
            for i in 0..N {
                q[i] += dq[i];
            }
        }
        if !reached {
            self.misses += 1;
        }
        self.reference = q;
        // q̇_ref from J q̇ = ṗ and q̈_ref from J q̈ = p̈ − J̇ q̇ (the passive joints still).
        let jac = kernel.foot_jacobian(&q);
        let qd = step(&jac, &target_d, &self.driven).unwrap_or([0.0; N]);
        let jdot_qd = kernel.foot_jacobian_dot_qd(&JointState { q, qd });
        let rhs = [0, 1, 2].map(|i| target_dd[i] - jdot_qd[i]);
        let qdd = step(&jac, &rhs, &self.driven).unwrap_or([0.0; N]);
        let wanted: [f64; N] = core::array::from_fn(|i| {
            qdd[i] + self.kp * (q[i] - m.state.q[i]) + self.kd * (qd[i] - m.state.qd[i])
        });
        let tau = kernel.inverse_dynamics(m.state, &wanted, m.body, m.contact);
        core::array::from_fn(|i| if self.driven[i] { tau[i] } else { 0.0 })
    }

    fn reference(&mut self, _: f64) -> Option<[f64; N]> {
        Some(self.reference)
    }
}
