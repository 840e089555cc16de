//! The benchmark peers of the generated kernels, set up on the paper's leg: the numeric
//! reference (`leg_codegen::reference`) and dynibo (from `wright1999.urdf`).

use dynibo::{Frame, Robot};
use leg_codegen::check::{Rng, Sample, random_sample};
use leg_codegen::reference::Chain;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The standard gravity dynibo uses (it has no setting for it).
pub const DYNIBO_GRAVITY: f64 = 9.80665;

/// The paper's leg for the reference, with dynibo's gravity so that both compute alike.
pub fn reference_chain() -> Chain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml");
    let spec = leg_codegen::load_spec(path.as_ref()).expect("the spec loads");
    Chain { gravity: DYNIBO_GRAVITY, ..Chain::from_spec(&spec) }
}

/// dynibo's model of the paper's leg, the body frame (z down) rolled by π in its world (z up).
pub fn dynibo_robot() -> Robot {
    let mut robot =
        Robot::from_urdf(concat!(env!("CARGO_MANIFEST_DIR"), "/wright1999.urdf")).expect("the URDF loads");
    let roll = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let frame: Frame = Isometry3::from_parts(Translation3::identity(), roll);
    robot.set_base_frame(frame).expect("a valid frame");
    robot
}

/// `n` seeded states, level body at rest (a fixed base: the setting dynibo's fixed-base
/// algorithms compute), no ground force.
pub fn fixed_base_states(n: usize, seed: u64) -> Vec<Sample> {
    let chain = reference_chain();
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut s = random_sample(&chain, &mut rng).state;
            s.euler = [0.0; 3];
            s.omega0 = Vector3::zeros();
            s.alpha0 = Vector3::zeros();
            s.r0dd = Vector3::zeros();
            s.fg = Vector3::zeros();
            leg_codegen::check::complete(&chain, s, [0.0; 3], [0.0; 3])
        })
        .collect()
}

/// `n` seeded states with every input on (body motion, gravity from the Euler angles, ground
/// force), for the kernels and the reference.
pub fn full_states(n: usize, seed: u64) -> Vec<Sample> {
    let chain = reference_chain();
    let mut rng = Rng::new(seed);
    (0..n).map(|_| random_sample(&chain, &mut rng)).collect()
}

/// The kernels' arguments of one sample, in f64 and f32.
pub struct Args<T> {
    /// Joint angles.
    pub q: [T; 4],
    /// Joint rates.
    pub qd: [T; 4],
    /// Joint accelerations.
    pub qdd: [T; 4],
    /// Joint torques (the reference's, for forward dynamics).
    pub tau: [T; 4],
    /// Body Euler angles.
    pub euler: [T; 3],
    /// Body angular velocity.
    pub omega0: [T; 3],
    /// Body angular acceleration.
    pub alpha0: [T; 3],
    /// Body centre-of-mass acceleration.
    pub r0dd: [T; 3],
    /// Ground force on the foot tip, body components.
    pub fg: [T; 3],
}

impl<T: leg_kernel::Scalar> Args<T> {
    /// The arguments of `x` in `T`.
    pub fn new(x: &Sample) -> Self {
        let c = |v: f64| T::from_f64(v);
        let a4 = |v: &[f64]| [c(v[0]), c(v[1]), c(v[2]), c(v[3])];
        let a3 = |v: &[f64]| [c(v[0]), c(v[1]), c(v[2])];
        let s = &x.state;
        Self {
            q: a4(&s.q),
            qd: a4(&s.qd),
            qdd: a4(&s.qdd),
            tau: a4(&x.tau),
            euler: a3(&s.euler),
            omega0: a3(s.omega0.as_slice()),
            alpha0: a3(s.alpha0.as_slice()),
            r0dd: a3(s.r0dd.as_slice()),
            fg: a3(s.fg.as_slice()),
        }
    }
}
