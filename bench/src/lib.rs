//! The benchmark peers of the generated kernels, set up on the paper's leg: the numeric
//! reference (`leg_codegen::reference`) and dynibo (from `wright1999.urdf`); and Solo-12 whole
//! as a vehicle (its kernel from its URDF, `build.rs`) beside dynibo's floating robot.

use dynibo::{Frame, Robot};
use k::InverseKinematicsSolver;
use leg_codegen::state::State;
use leg_codegen::validate::reference::Chain;
use leg_kernel::ik::{self, Baked, Branch, FootOrientation};
use leg_kernel::{Euler321, wright1999 as paper};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

// The paper's leg in the derived form, its attitude a rotation matrix (no Euler trigonometry).
leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    attitude = rotation_matrix,
    module = derived_matrix
);

// The paper's leg on a fixed base (a rig: the base frame is the world), derived form: the model
// of the Pinocchio anchors' fixed-base rows.
leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    base = fixed,
    module = derived_fixed
);

/// The C kernels of the paper's leg (`build.rs`), through leg-kernel's own `repr(C)` values.
pub mod c {
    use leg_kernel::{BodyMotion, Euler321, GroundForce, JointState};

    type Body = BodyMotion<f64, Euler321<f64>>;

    macro_rules! kernel {
        ($lib:literal, $id:ident, $mm:ident, $fd:ident) => {
            #[link(name = $lib, kind = "static")]
            unsafe extern "C" {
                fn $id(
                    state: *const JointState<f64, 4>,
                    qdd: *const [f64; 4],
                    body: *const Body,
                    force: *const GroundForce<f64>,
                    tau: *mut [f64; 4],
                );
                fn $mm(q: *const [f64; 4], h: *mut [[f64; 4]; 4]);
                fn $fd(
                    state: *const JointState<f64, 4>,
                    tau: *const [f64; 4],
                    body: *const Body,
                    force: *const GroundForce<f64>,
                    qdd: *mut [f64; 4],
                );
            }
        };
    }
    kernel!("c_paper", c_paper_inverse_dynamics_f64, c_paper_mass_matrix_f64, c_paper_forward_dynamics_f64);
    kernel!(
        "c_derived",
        c_derived_inverse_dynamics_f64,
        c_derived_mass_matrix_f64,
        c_derived_forward_dynamics_f64
    );

    /// One form's three kernels as safe functions.
    pub struct Form {
        inverse_dynamics: unsafe extern "C" fn(
            *const JointState<f64, 4>,
            *const [f64; 4],
            *const Body,
            *const GroundForce<f64>,
            *mut [f64; 4],
        ),
        mass_matrix: unsafe extern "C" fn(*const [f64; 4], *mut [[f64; 4]; 4]),
        forward_dynamics: unsafe extern "C" fn(
            *const JointState<f64, 4>,
            *const [f64; 4],
            *const Body,
            *const GroundForce<f64>,
            *mut [f64; 4],
        ),
    }

    /// The paper's formulas, in C.
    pub const PAPER: Form = Form {
        inverse_dynamics: c_paper_inverse_dynamics_f64,
        mass_matrix: c_paper_mass_matrix_f64,
        forward_dynamics: c_paper_forward_dynamics_f64,
    };
    /// The derived form, in C.
    pub const DERIVED: Form = Form {
        inverse_dynamics: c_derived_inverse_dynamics_f64,
        mass_matrix: c_derived_mass_matrix_f64,
        forward_dynamics: c_derived_forward_dynamics_f64,
    };

    impl Form {
        /// Joint torques.
        pub fn inverse_dynamics(
            &self,
            x: &JointState<f64, 4>,
            qdd: &[f64; 4],
            body: &Body,
            f: &GroundForce<f64>,
        ) -> [f64; 4] {
            let mut tau = [0.0; 4];
            // SAFETY: every pointer is a live value of the layout the C function declares.
            unsafe { (self.inverse_dynamics)(x, qdd, body, f, &mut tau) };
            tau
        }

        /// The mass matrix.
        pub fn mass_matrix(&self, q: &[f64; 4]) -> [[f64; 4]; 4] {
            let mut h = [[0.0; 4]; 4];
            // SAFETY: as above.
            unsafe { (self.mass_matrix)(q, &mut h) };
            h
        }

        /// Joint accelerations.
        pub fn forward_dynamics(
            &self,
            x: &JointState<f64, 4>,
            tau: &[f64; 4],
            body: &Body,
            f: &GroundForce<f64>,
        ) -> [f64; 4] {
            let mut qdd = [0.0; 4];
            // SAFETY: as above.
            unsafe { (self.forward_dynamics)(x, tau, body, f, &mut qdd) };
            qdd
        }
    }
}

/// `a`'s body with its attitude as a rotation matrix (body → world, rows): A01ᵀ.
pub fn matrix_body(a: &Args<f64>) -> derived_matrix::Body<f64> {
    let a01 = paper::body_rotation(&a.attitude);
    let m = std::array::from_fn(|r| std::array::from_fn(|c| a01[c][r]));
    derived_matrix::Body {
        attitude: leg_kernel::RotationMatrix(m),
        omega0: a.body.omega0,
        alpha0: a.body.alpha0,
        r0dd: a.body.r0dd,
    }
}

/// A state as the paper's kernels take it.
pub type Args<T> = leg_tests::Typed<T, 4, Euler321<T>>;

/// `x` as the paper's kernels take it, in `T`.
pub fn args<T: leg_kernel::Scalar>(x: &State) -> Args<T> {
    leg_tests::typed(x)
}

/// The standard gravity dynibo uses (it has no setting for it).
pub const DYNIBO_GRAVITY: f64 = 9.80665;

/// The paper's leg for the reference, with dynibo's gravity so that both compute alike.
pub fn reference_chain() -> Chain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml");
    let spec = leg_codegen::load_spec(path.as_ref()).expect("the spec loads");
    Chain { gravity: Vector3::new(0.0, 0.0, DYNIBO_GRAVITY), ..Chain::from_spec(&spec) }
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

/// The paper's leg for `k`'s iterative inverse kinematics: `wright1999.urdf` (the body frame
/// as its root, not rolled: k has no gravity) with the foot tip added as a fixed frame, so that
/// the chain's end is the point the closed form places.
pub fn k_leg() -> k::SerialChain<f64> {
    let chain = k::Chain::<f64>::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/wright1999.urdf"))
        .expect("the URDF loads");
    let tip = reference_chain().links[3].tip;
    let foot: k::Node<f64> = k::NodeBuilder::new()
        .name("foot_tip")
        .translation(k::Translation3::new(tip.x, tip.y, tip.z))
        .joint_type(k::JointType::Fixed)
        .finalize()
        .into();
    let ankle = chain.find("ankle").expect("the URDF has the ankle joint");
    foot.set_parent(ankle);
    k::SerialChain::from_end(&foot)
}

/// How `k` is asked to solve: Newton steps (multiplier 1), at most 100 of them, stopping at
/// 1e-12 m and 1e-12 rad, warm-started 0.05 rad from the answer in every joint, as a control
/// loop starts from its previous solution. (From one fixed posture for all targets, k's Newton
/// iteration misses half of them: the joints span the whole circle.)
pub struct KSolver {
    solver: k::JacobianIkSolver<f64>,
    offset: [f64; 4],
}

impl Default for KSolver {
    fn default() -> Self {
        Self { solver: k::JacobianIkSolver::new(1e-12, 1e-12, 1.0, 100), offset: [0.05, -0.05, 0.05, -0.05] }
    }
}

impl KSolver {
    /// The joint angles reaching `target`, or `None` when k does not converge.
    pub fn solve(&self, arm: &k::SerialChain<f64>, target: &IkTarget) -> Option<[f64; 4]> {
        let start: Vec<f64> = target.q.iter().zip(&self.offset).map(|(q, d)| q + d).collect();
        arm.set_joint_positions_unchecked(&start);
        self.solver.solve_with_constraints(arm, &target.pose, &target.constraints).ok()?;
        let q = arm.joint_positions();
        Some([q[0], q[1], q[2], q[3]])
    }
}

/// One inverse-kinematics problem, posed to both solvers from the same configuration.
pub struct IkTarget {
    /// The configuration the target was made from.
    pub q: [f64; 4],
    /// For the closed form: the foot tip from the shoulder, body components.
    pub foot: [f64; 3],
    /// For the closed form: the foot angle q2 + q3 + q4.
    pub foot_angle: f64,
    /// For the closed form: the branch `q` lies on (the others are other configurations).
    pub branch: Branch,
    /// For k: the foot frame's pose in the body frame.
    pub pose: k::Isometry3<f64>,
    /// For k: which of the pose's coordinates to reach. Four joints reach four: the position and
    /// the rotation about the body axis (x or y) nearest the foot's pitch axis, the axis the
    /// foot angle turns about (the rest of the orientation follows from q1, fixed by the
    /// position).
    pub constraints: k::Constraints,
}

/// `n` seeded targets, each made from the joint angles of a random state.
pub fn ik_targets(n: usize, seed: u64) -> Vec<IkTarget> {
    let arm = k_leg();
    full_states(n, seed)
        .iter()
        .map(|x| {
            let q = [x.q[0], x.q[1], x.q[2], x.q[3]];
            let (foot, foot_angle) = (paper::foot_position(&q), paper::foot_angle(&q));
            // The branch whose solution is q itself (angles compared modulo 2π).
            let gap =
                |s: &[f64; 4]| s.iter().zip(&q).map(|(a, b)| wrap_angle(a - b).abs()).fold(0.0, f64::max);
            let branch = ik::solve_all(&Baked, &foot, FootOrientation::Angle(foot_angle), q[0])
                .into_iter()
                .flatten()
                .min_by(|a, b| gap(&a.q).total_cmp(&gap(&b.q)))
                .expect("a configuration's own foot is reachable")
                .branch;
            arm.set_joint_positions_unchecked(&q);
            let pose = arm.end_transform();
            let pitch_axis = pose.rotation * k::Vector3::z();
            let about_x = pitch_axis.x.abs() >= pitch_axis.y.abs();
            let constraints = k::Constraints {
                rotation_x: about_x,
                rotation_y: !about_x,
                rotation_z: false,
                ..Default::default()
            };
            IkTarget { q, foot, foot_angle, branch, pose, constraints }
        })
        .collect()
}

/// `a` wrapped into [−π, π].
fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// `n` seeded states, level body at rest (a fixed base: the setting dynibo's fixed-base
/// algorithms compute), no ground force.
pub fn fixed_base_states(n: usize, seed: u64) -> Vec<State> {
    let chain = reference_chain();
    full_states(n, seed)
        .into_iter()
        .map(|s| {
            let level = State::zero(4, leg_codegen::Base::default());
            State { q: s.q, qd: s.qd, qdd: s.qdd, ..level }.completed(&chain)
        })
        .collect()
}

/// `n` seeded states with every input on (body motion, gravity from the Euler angles, ground
/// force), for the kernels and the reference.
pub fn full_states(n: usize, seed: u64) -> Vec<State> {
    leg_tests::samples(&reference_chain(), n, seed)
}

/// Solo-12 whole (`build.rs`): its whole-body kernel.
pub mod solo {
    include!(concat!(env!("OUT_DIR"), "/solo.rs"));
}

/// Four quadruped legs on a trunk (`specs/quadruped_vehicle.yaml`).
pub mod quadruped_vehicle {
    include!(concat!(env!("OUT_DIR"), "/quadruped_vehicle.rs"));
}

/// Solo-12's URDF.
pub const SOLO_URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/urdf/solo12.urdf");

/// Solo-12's feet, in the order of its legs.
pub const SOLO_FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

/// The typed arguments of one vehicle call: the base, the joints, the base's acceleration, q̈,
/// τ and the contact forces.
pub type SoloArgs = (
    solo::FreeFlyer<f64>,
    solo::JointState<f64>,
    solo::BaseAcceleration<f64>,
    [f64; solo::DOF],
    [f64; solo::DOF],
    solo::Contacts<f64>,
);

/// One state for the vehicle rows: the kernel's arguments, and dynibo's inputs with its loads.
pub struct SoloCase {
    /// The kernel's arguments.
    pub args: SoloArgs,
    /// dynibo's state.
    pub dynibo: leg_tests::vehicle::DyniboState,
    /// dynibo's contact loads (the foot frames computed outside the timed calls).
    pub loads: Vec<dynibo::IndexedLoad>,
}

/// dynibo's Solo-12 and `n` seeded random states of it.
pub fn solo_cases(n: usize, seed: u64) -> (leg_tests::vehicle::DyniboVehicle, Vec<SoloCase>) {
    use leg_codegen::validate::vehicle::VehicleState;
    let feet = SOLO_FEET.map(String::from).to_vec();
    let mut opts = leg_codegen::urdf::VehicleOptions::new("base_link", feet);
    (opts.legs.gravity, opts.legs.no_friction) = (leg_tests::vehicle::DYNIBO_GRAVITY, true);
    let vehicle =
        leg_codegen::urdf::import_vehicle(SOLO_URDF.as_ref(), &opts).expect("Solo-12 imports").vehicle;
    let mut peer = leg_tests::vehicle::DyniboVehicle::new(SOLO_URDF, &vehicle, &SOLO_FEET);
    let mut rng = leg_codegen::rng::Rng::new(seed);
    let cases = (0..n)
        .map(|_| {
            let s = VehicleState::random(&vehicle, &mut rng);
            let d = peer.state(&s);
            let loads = peer.set_loads(&s, &d).to_vec();
            let (base, state, acc, qdd, tau, contacts, _) =
                leg_tests::vehicle::typed::<{ solo::DOF }, { solo::FEET }>(&s);
            let args = (base, state, acc, qdd, tau, contacts);
            SoloCase { args, dynibo: d, loads }
        })
        .collect();
    (peer, cases)
}
