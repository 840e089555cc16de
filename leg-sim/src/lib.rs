//! Simulation of a generated leg kernel, to test its controller before the hardware exists (the
//! paper's first use of its equations): fixed-step integration of the kernel's forward dynamics
//! with the body fixed or moving on a prescribed path, a compliant ground under the foot, a
//! controller, and a log of every step.
//!
//! Generic over any kernel through the traits of `leg_interface::model` (re-exported by
//! `leg_kernel::model`), generated or interpreted: the leg's springs act
//! always (`spring_torque`), the controller's torques are held over each step, and the ground
//! force is evaluated at every stage of the integrator from the foot tip's position and velocity
//! in the world.
//!
//! ```
//! use leg_kernel::wright1999_derived as leg;
//! use leg_sim::{Integrator, Simulation, control::Passive, pose::Pose};
//! // The paper's leg on a level body at rest, falling passively from a posture for 0.1 s.
//! let mut sim = Simulation::new(&leg::Kernel, Pose::default(), None, Passive, 1e-4, Integrator::Rk4);
//! let start = leg::JointState { q: [0.0, 0.3, -0.6, 0.3], qd: [0.0; 4] };
//! let mut samples = 0;
//! let end = sim.run(&start, 0.1, |_| samples += 1).expect("a valid simulation");
//! assert_eq!(samples, 1001); // t = 0, 1e-4, …, 0.1
//! assert!(end.qd.iter().any(|v| v.abs() > 1e-3)); // gravity moved it
//! ```

pub mod control;
pub mod gait;
pub mod ground;
pub mod plot;
pub mod pose;

use control::{Controller, Measured};
use ground::{Ground, GroundError};
use leg_interface::model::{FootKinematics, ForwardDynamics, Leg, MassMatrix, SpringTorque};
use leg_interface::{GroundForce, JointState};
use pose::{BodyPath, FromPose, Pose, PoseError};

/// The most steps one run may take (10⁹: 28 hours at 0.1 ms).
pub const MAX_STEPS: f64 = 1e9;

/// How a step advances the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta: error per unit time ∝ dt⁴.
    Rk4,
    /// Semi-implicit (symplectic) Euler: q̇ from q̈ first, then q from the new q̇; first order,
    /// but its energy error stays bounded on a passive leg.
    SemiImplicitEuler,
}

/// One logged instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time, s.
    pub t: f64,
    /// The joint state.
    pub state: JointState<f64, N>,
    /// The motor torques applied over the step that starts here, N·m.
    pub tau: [f64; N],
    /// The joint angles the controller aims at over that step (`None`: it has none), rad.
    pub reference: Option<[f64; N]>,
    /// The springs' and dampers' torques, N·m.
    pub spring: [f64; N],
    /// The ground force on the foot tip, world components, N.
    pub ground_force: [f64; 3],
    /// The foot tip, world components, m.
    pub foot: [f64; 3],
    /// The leg's kinetic energy relative to the body, ½ q̇ᵀ H q̇, J.
    pub kinetic_energy: f64,
}

impl<const N: usize> Sample<N> {
    /// The sample as one JSON object (numbers as Rust prints them: the shortest that reads back
    /// exactly), for a JSON-lines log.
    pub fn json(&self) -> String {
        fn list(v: &[f64]) -> String {
            let items: Vec<String> =
                v.iter().map(|x| if x.is_finite() { format!("{x:?}") } else { "null".into() }).collect();
            format!("[{}]", items.join(","))
        }
        let reference = self.reference.map_or(String::new(), |r| format!(",\"reference\":{}", list(&r)));
        format!(
            "{{\"t\":{:?},\"q\":{},\"qd\":{},\"tau\":{}{reference},\"spring\":{},\"ground_force\":{},\"foot\":{},\"kinetic_energy\":{:?}}}",
            self.t,
            list(&self.state.q),
            list(&self.state.qd),
            list(&self.tau),
            list(&self.spring),
            list(&self.ground_force),
            list(&self.foot),
            self.kinetic_energy
        )
    }
}

/// Why a simulation stopped or could not start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimError {
    /// The time step is not positive and finite.
    Step,
    /// The duration is negative or not finite, or needs more than [`MAX_STEPS`] steps.
    Duration,
    /// The body's pose at time `t` is not an input of the kernel.
    Pose {
        /// When.
        t: f64,
        /// Why.
        why: PoseError,
    },
    /// The ground is not one.
    Ground(GroundError),
    /// The state, a torque or a force became NaN or infinite at time `t` (an unstable
    /// controller, a step too long for a stiff ground, a singular mass matrix).
    NotFinite {
        /// When.
        t: f64,
    },
}

impl core::fmt::Display for SimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SimError::Step => f.write_str("the time step must be positive and finite"),
            SimError::Duration => {
                write!(f, "the duration must be finite, ≥ 0 and at most {MAX_STEPS:e} steps")
            }
            SimError::Pose { t, why } => write!(f, "the body's pose at t = {t} s: {why}"),
            SimError::Ground(e) => write!(f, "{e}"),
            SimError::NotFinite { t } => write!(
                f,
                "the simulation diverged at t = {t} s (a NaN or infinite state, torque or force): a shorter step, softer ground or gentler gains may help"
            ),
        }
    }
}

impl std::error::Error for SimError {}

/// A leg kernel, a body path, an optional ground and a controller, stepped at `dt`.
#[derive(Debug, Clone)]
pub struct Simulation<'k, K, P, C> {
    /// The kernel.
    pub kernel: &'k K,
    /// The body's motion (a [`Pose`] for a body that does not move; [`Pose::default`] for a
    /// fixed base).
    pub path: P,
    /// The ground under the foot, or none.
    pub ground: Option<Ground>,
    /// The controller.
    pub controller: C,
    /// The time step, s.
    pub dt: f64,
    /// The integrator.
    pub integrator: Integrator,
}

/// What the dynamics at one instant need beside the state.
struct Inputs<B> {
    pose: Pose,
    body: B,
}

impl<'k, K, P, C> Simulation<'k, K, P, C> {
    /// A simulation of `kernel` with these parts.
    pub fn new(
        kernel: &'k K,
        path: P,
        ground: Option<Ground>,
        controller: C,
        dt: f64,
        integrator: Integrator,
    ) -> Self {
        Simulation { kernel, path, ground, controller, dt, integrator }
    }

    /// Runs from `start` for `duration` seconds (rounded to whole steps), calling `each` with
    /// the start and every step's end; returns the final state.
    pub fn run<const N: usize>(
        &mut self,
        start: &JointState<f64, N>,
        duration: f64,
        mut each: impl FnMut(&Sample<N>),
    ) -> Result<JointState<f64, N>, SimError>
    where
        K: ForwardDynamics<f64, N> + MassMatrix<f64, N> + FootKinematics<f64, N> + SpringTorque<f64, N>,
        K::Body: FromPose,
        P: BodyPath,
        C: Controller<K, N>,
    {
        let dt = self.dt;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::Step);
        }
        let steps = (duration / dt).round();
        if !(duration.is_finite() && duration >= 0.0 && steps <= MAX_STEPS) {
            return Err(SimError::Duration);
        }
        if let Some(g) = &self.ground {
            g.check().map_err(SimError::Ground)?;
        }
        let mut x = *start;
        let mut t = 0.0;
        for k in 0..=steps as u64 {
            let now = self.inputs(t)?;
            let (contact, foot) = self.contact(&x, &now);
            let measured =
                Measured { t, state: &x, body: &now.body, contact: &GroundForce(now.pose.to_body(&contact)) };
            let tau = self.controller.torque(self.kernel, &measured);
            let reference = self.controller.reference(t);
            let spring = self.kernel.spring_torque(&x);
            let sample = Sample {
                t,
                state: x,
                tau,
                reference,
                spring,
                ground_force: contact,
                foot,
                kinetic_energy: kinetic(self.kernel, &x),
            };
            let finite = x.q.iter().chain(&x.qd).chain(&tau).chain(&contact).all(|v| v.is_finite());
            if !finite {
                return Err(SimError::NotFinite { t });
            }
            each(&sample);
            if k == steps as u64 {
                break;
            }
            x = self.step(&x, &tau, t, &now)?;
            t = (k + 1) as f64 * dt;
        }
        Ok(x)
    }

    fn inputs<const N: usize>(&self, t: f64) -> Result<Inputs<K::Body>, SimError>
    where
        K: Leg<f64, N>,
        K::Body: FromPose,
        P: BodyPath,
    {
        let pose = self.path.pose(t);
        let body = K::Body::from_pose(&pose).map_err(|why| SimError::Pose { t, why })?;
        Ok(Inputs { pose, body })
    }

    /// The ground force on the foot tip and the tip itself, world components.
    // Not inlined, nor `rate`: the kernels' functions inline into them, and copies in every
    // stage of every integrator made one test binary take 166 s of optimised compilation.
    #[inline(never)]
    fn contact<const N: usize>(&self, x: &JointState<f64, N>, at: &Inputs<K::Body>) -> ([f64; 3], [f64; 3])
    where
        K: FootKinematics<f64, N>,
    {
        let k = self.kernel;
        let (x0, tip, jac) = (k.shoulder_position(), k.foot_position(&x.q), k.foot_jacobian(&x.q));
        let r: [f64; 3] = [0, 1, 2].map(|i| x0[i] + tip[i]);
        let p = at.pose.to_world(&r);
        let foot = [0, 1, 2].map(|i| at.pose.position[i] + p[i]);
        let Some(ground) = &self.ground else { return ([0.0; 3], foot) };
        // ṗ = v0 + R (ω × r + J q̇).
        let w = pose::cross(&at.pose.omega, &r);
        let rel: [f64; 3] =
            [0, 1, 2].map(|i| w[i] + jac[i].iter().zip(&x.qd).map(|(a, b)| a * b).sum::<f64>());
        let v = at.pose.to_world(&rel);
        let velocity = [0, 1, 2].map(|i| at.pose.velocity[i] + v[i]);
        (ground.force(&foot, &velocity), foot)
    }

    /// (q̇, q̈) at `x` under the motor torques `tau`, the springs and the ground.
    #[inline(never)]
    fn rate<const N: usize>(
        &self,
        x: &JointState<f64, N>,
        tau: &[f64; N],
        at: &Inputs<K::Body>,
    ) -> ([f64; N], [f64; N])
    where
        K: ForwardDynamics<f64, N> + FootKinematics<f64, N> + SpringTorque<f64, N>,
    {
        let (contact, _) = self.contact(x, at);
        let spring = self.kernel.spring_torque(x);
        let total: [f64; N] = core::array::from_fn(|i| tau[i] + spring[i]);
        let force = GroundForce(at.pose.to_body(&contact));
        (x.qd, self.kernel.forward_dynamics(x, &total, &at.body, &force))
    }

    fn step<const N: usize>(
        &self,
        x: &JointState<f64, N>,
        tau: &[f64; N],
        t: f64,
        now: &Inputs<K::Body>,
    ) -> Result<JointState<f64, N>, SimError>
    where
        K: ForwardDynamics<f64, N> + FootKinematics<f64, N> + SpringTorque<f64, N>,
        K::Body: FromPose,
        P: BodyPath,
    {
        let dt = self.dt;
        let add = |x: &JointState<f64, N>, (dq, dqd): &([f64; N], [f64; N]), h: f64| JointState {
            q: core::array::from_fn(|i| x.q[i] + h * dq[i]),
            qd: core::array::from_fn(|i| x.qd[i] + h * dqd[i]),
        };
        Ok(match self.integrator {
            Integrator::SemiImplicitEuler => {
                let (_, qdd) = self.rate(x, tau, now);
                let qd: [f64; N] = core::array::from_fn(|i| x.qd[i] + dt * qdd[i]);
                JointState { q: core::array::from_fn(|i| x.q[i] + dt * qd[i]), qd }
            }
            Integrator::Rk4 => {
                let mid = self.inputs(t + dt / 2.0)?;
                let end = self.inputs(t + dt)?;
                let k1 = self.rate(x, tau, now);
                let k2 = self.rate(&add(x, &k1, dt / 2.0), tau, &mid);
                let k3 = self.rate(&add(x, &k2, dt / 2.0), tau, &mid);
                let k4 = self.rate(&add(x, &k3, dt), tau, &end);
                let sum = |a: &[f64; N], b: &[f64; N], c: &[f64; N], d: &[f64; N]| -> [f64; N] {
                    core::array::from_fn(|i| (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]) / 6.0)
                };
                add(x, &(sum(&k1.0, &k2.0, &k3.0, &k4.0), sum(&k1.1, &k2.1, &k3.1, &k4.1)), dt)
            }
        })
    }
}

/// ½ q̇ᵀ H q̇.
fn kinetic<K: MassMatrix<f64, N>, const N: usize>(k: &K, x: &JointState<f64, N>) -> f64 {
    let h = k.mass_matrix(&x.q);
    let quad: f64 =
        h.iter().zip(&x.qd).map(|(row, a)| a * row.iter().zip(&x.qd).map(|(h, b)| h * b).sum::<f64>()).sum();
    0.5 * quad
}
