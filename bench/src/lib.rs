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
