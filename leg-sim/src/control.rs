//! Controllers: the motor torques at each step from the measured state (a digital controller,
//! its torques held over the step).

use leg_interface::model::{GravityTerms, InverseDynamics, Leg};
use leg_interface::{GroundForce, JointState};

/// What a controller sees at the start of a step.
#[derive(Debug, Clone, Copy)]
pub struct Measured<'a, K: Leg<f64, N>, const N: usize> {
    /// The time, s.
    pub t: f64,
    /// The joint state.
    pub state: &'a JointState<f64, N>,
    /// The body's attitude and motion, as the kernel takes them.
    pub body: &'a K::Body,
    /// The ground force on the foot tip, body components, N (a foot force sensor).
    pub contact: &'a GroundForce<f64>,
}

/// A controller of a leg kernel `K`.
pub trait Controller<K: Leg<f64, N>, const N: usize> {
    /// The motor torques for the step starting at `m.t`, N·m (the joints' springs act besides).
    fn torque(&mut self, kernel: &K, m: &Measured<'_, K, N>) -> [f64; N];

    /// The joint angles it aims at for the step starting at `t` (after `torque` for that step),
    /// for the log and its plot; `None` for a controller without one.
    fn reference(&mut self, t: f64) -> Option<[f64; N]> {
        let _ = t;
        None
    }
}

/// No motor torque: the passive leg (only its springs and dampers act).
#[derive(Debug, Clone, Copy, Default)]
pub struct Passive;

impl<K: Leg<f64, N>, const N: usize> Controller<K, N> for Passive {
    fn torque(&mut self, _: &K, _: &Measured<'_, K, N>) -> [f64; N] {
        [0.0; N]
    }
}

/// A joint reference over time: angles, rates and accelerations.
pub trait Reference<const N: usize> {
    /// (q, q̇, q̈) wanted at `t`.
    fn at(&mut self, t: f64) -> ([f64; N], [f64; N], [f64; N]);
}

/// A posture held still.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold<const N: usize>(pub [f64; N]);

impl<const N: usize> Reference<N> for Hold<N> {
    fn at(&mut self, _: f64) -> ([f64; N], [f64; N], [f64; N]) {
        (self.0, [0.0; N], [0.0; N])
    }
}

impl<const N: usize, F: FnMut(f64) -> ([f64; N], [f64; N], [f64; N])> Reference<N> for F {
    fn at(&mut self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        self(t)
    }
}

/// What a PD controller adds to its feedback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feedforward {
    /// Nothing: τ = Kp (q_ref − q) + Kd (q̇_ref − q̇).
    None,
    /// The gravity torques at the measured q: τ = PD + g G n.
    Gravity,
    /// Computed torque: τ = inverse_dynamics(q, q̇, q̈_ref + Kp e + Kd ė, body, measured contact),
    /// which makes the error dynamics ë + Kd ė + Kp e = 0 where the joints are all driven.
    InverseDynamics,
}

/// Joint PD to a reference, with a feed-forward; joints not `driven` get no torque (a passive
/// joint such as the paper's spring foot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd<R, const N: usize> {
    /// The reference.
    pub reference: R,
    /// Proportional gains, N·m/rad (with `InverseDynamics`: 1/s²).
    pub kp: [f64; N],
    /// Derivative gains, N·m·s/rad (with `InverseDynamics`: 1/s).
    pub kd: [f64; N],
    /// The feed-forward.
    pub feedforward: Feedforward,
    /// Which joints have a motor.
    pub driven: [bool; N],
}

impl<K, R, const N: usize> Controller<K, N> for Pd<R, N>
where
    K: GravityTerms<f64, N> + InverseDynamics<f64, N>,
    R: Reference<N>,
{
    fn torque(&mut self, kernel: &K, m: &Measured<'_, K, N>) -> [f64; N] {
        let (q, qd, qdd) = self.reference.at(m.t);
        let feedback: [f64; N] = core::array::from_fn(|i| {
            self.kp[i] * (q[i] - m.state.q[i]) + self.kd[i] * (qd[i] - m.state.qd[i])
        });
        let tau = match self.feedforward {
            Feedforward::None => feedback,
            Feedforward::Gravity => {
                let g = kernel.gravity_terms(&m.state.q, &K::attitude(m.body));
                core::array::from_fn(|i| feedback[i] + g[i])
            }
            Feedforward::InverseDynamics => {
                let wanted: [f64; N] = core::array::from_fn(|i| qdd[i] + feedback[i]);
                kernel.inverse_dynamics(m.state, &wanted, m.body, m.contact)
            }
        };
        core::array::from_fn(|i| if self.driven[i] { tau[i] } else { 0.0 })
    }

    fn reference(&mut self, t: f64) -> Option<[f64; N]> {
        Some(self.reference.at(t).0)
    }
}

/// Linear state feedback about an operating point, τ = u₀ − K_q (q − q₀) − K_q̇ (q̇ − q̇₀): an
/// LQR's gain K = [K_q K_q̇] in blocks (rows of joints without a motor are zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateFeedback<const N: usize> {
    /// The operating point's joint state.
    pub point: JointState<f64, N>,
    /// The torques that hold it, N·m.
    pub u0: [f64; N],
    /// ∂τ/∂q of the feedback (with the minus sign above), N·m/rad.
    pub kq: [[f64; N]; N],
    /// ∂τ/∂q̇ likewise, N·m·s/rad.
    pub kqd: [[f64; N]; N],
}

impl<K: Leg<f64, N>, const N: usize> Controller<K, N> for StateFeedback<N> {
    fn torque(&mut self, _: &K, m: &Measured<'_, K, N>) -> [f64; N] {
        core::array::from_fn(|i| {
            let mut t = self.u0[i];
            for j in 0..N {
                t -= self.kq[i][j] * (m.state.q[j] - self.point.q[j])
                    + self.kqd[i][j] * (m.state.qd[j] - self.point.qd[j]);
            }
            t
        })
    }

    fn reference(&mut self, _: f64) -> Option<[f64; N]> {
        Some(self.point.q)
    }
}
