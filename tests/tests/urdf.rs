//! Real robots' URDFs (tests/urdf/README.md has their sources and licences): each leg imported
//! by `leg_kernel!(urdf = ...)` and compared with dynibo, an independent rigid-body library that
//! reads the same URDF file itself (its own XML reader, its own fixed-joint handling, the whole
//! tree), at 1,000 states: joint torques with a ground force on the foot, the mass matrix, the
//! accelerations of forward dynamics, and the foot position from dynibo's own transforms.
//!
//! The kernels run at identity attitude with the body at rest, which is dynibo's fixed base;
//! gravity is imported as dynibo's, 9.80665 m/s² along −z. Tolerance 1e-12 of each state's
//! largest reference value: two f64 recursions on the same numbers (measured below 1e-14).

use dynibo::{IndexedLoad, Robot, Wrench};
use leg_codegen::rng::Rng;
use leg_kernel::{BodyMotion, Euler321, GroundForce, JointState};
use leg_tests::Worst;
use nalgebra::Vector3;

leg_derive::leg_kernel!(
    urdf = "urdf/solo12.urdf",
    base_link = "base_link",
    foot_link = "FL_FOOT",
    gravity = [0.0, 0.0, -9.80665],
    module = solo_fl
);
leg_derive::leg_kernel!(
    urdf = "urdf/solo12.urdf",
    base_link = "base_link",
    foot_link = "HR_FOOT",
    gravity = [0.0, 0.0, -9.80665],
    module = solo_hr
);
leg_derive::leg_kernel!(
    urdf = "urdf/anymal_c.urdf",
    base_link = "base",
    foot_link = "LF_FOOT",
    gravity = [0.0, 0.0, -9.80665],
    module = anymal_lf
);
leg_derive::leg_kernel!(
    urdf = "urdf/anymal_c.urdf",
    base_link = "base",
    foot_link = "RH_FOOT",
    gravity = [0.0, 0.0, -9.80665],
    module = anymal_rh
);
leg_derive::leg_kernel!(
    urdf = "urdf/alexander_lower_body.urdf",
    base_link = "PELVIS_LINK",
    foot_link = "LEFT_FOOT",
    gravity = [0.0, 0.0, -9.80665],
    module = alexander_left
);

/// One leg's kernel outputs at a state: τ, H (row-major), q̈ from the given τ, the foot.
type Answer = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The leg's joints in dynibo's generalized vector, by name.
fn dof_indices(robot: &Robot, joints: &[&str]) -> Vec<usize> {
    let model = robot.model();
    joints
        .iter()
        .map(|name| {
            (0..robot.generalized_count())
                .find(|&i| model.joint_name(i).is_ok_and(|n| n == *name))
                .unwrap_or_else(|| panic!("dynibo has no joint `{name}`"))
        })
        .collect()
}

/// Compares a leg's kernel with dynibo on `urdf` at 1,000 seeded states.
fn compare(
    urdf: &str,
    joints: &[&str],
    first_link: &str,
    foot: &str,
    kernel: impl Fn(&[f64], &[f64], &[f64], &[f64], [f64; 3]) -> Answer,
) {
    let mut robot = Robot::from_urdf(format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR")))
        .expect("dynibo reads the URDF");
    let model = robot.model();
    let (foot_id, first_id) =
        (model.link_id(foot).expect("foot link"), model.link_id(first_link).expect("first link"));
    let idx = dof_indices(&robot, joints);
    let names: Vec<String> = joints.iter().map(|j| j.to_string()).collect();
    let friction =
        leg_tests::UrdfFriction::read(&format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR")), &names);
    let (n, g) = (joints.len(), robot.generalized_count());
    let mut loads = model.load_buffer();
    let mut rng = Rng::new(0x0d_f1b0);
    let label = format!("{urdf} `{foot}`");
    let mut w = [
        Worst::new(format!("{label}: τ (with a ground force) vs dynibo RNEA"), 1e-12),
        Worst::new(format!("{label}: H vs dynibo CRBA"), 1e-12),
        Worst::new(format!("{label}: q̈ vs dynibo ABA"), 1e-12),
        Worst::new(format!("{label}: foot position vs dynibo's transforms"), 1e-12),
    ];
    let pi = std::f64::consts::PI;
    for k in 0..1000 {
        let q: Vec<f64> = (0..n).map(|_| rng.sym(pi)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.sym(20.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.sym(100.0)).collect();
        let tau_in: Vec<f64> = (0..n).map(|_| rng.sym(50.0)).collect();
        let fg = rng.sym3(200.0);
        let full = |v: &[f64]| {
            let mut all = vec![0.0; g];
            for (i, &j) in idx.iter().enumerate() {
                all[j] = v[i];
            }
            all
        };
        // dynibo's torques have no friction: the kernel's τ is theirs plus it, and its q̈ from
        // τ is theirs from τ less it.
        let fr = friction.at(&qd);
        let rigid_tau: Vec<f64> = tau_in.iter().zip(&fr).map(|(t, f)| t - f).collect();
        let (qa, qda, qdda, taua) = (full(&q), full(&qd), full(&qdd), full(&rigid_tau));
        // The ground force at the foot link's origin, as dynibo's resisting wrench in that
        // link's frame: the link pushes back with −F.
        let foot_frame = robot.forward_kinematics(&qa, foot_id).expect("forward kinematics");
        let force = foot_frame.rotation.inverse() * -Vector3::from(fg);
        loads.set(foot_id, Wrench { torque: Vector3::zeros(), force }).expect("a load");
        let loaded: &[IndexedLoad] = loads.as_slice();
        let (mut tau, mut h, mut acc) = (vec![0.0; g], vec![0.0; g * g], vec![0.0; g]);
        robot.inverse_dynamics(&qa, &qda, &qdda, loaded, &mut tau).expect("rnea");
        robot.mass_matrix(&qa, &mut h).expect("crba");
        robot.forward_dynamics(&qa, &qda, &taua, loaded, &mut acc).expect("aba");
        let shoulder = robot.forward_kinematics(&qa, first_id).expect("fk").translation.vector;
        let foot_at = foot_frame.translation.vector - shoulder;
        let want_tau: Vec<f64> = idx.iter().zip(&fr).map(|(&j, f)| tau[j] + f).collect();
        // Column-major in dynibo; symmetric anyway, read as (row, column).
        let want_h: Vec<f64> =
            idx.iter().flat_map(|&r| idx.iter().map(move |&c| (r, c))).map(|(r, c)| h[c * g + r]).collect();
        let want_acc: Vec<f64> = idx.iter().map(|&j| acc[j]).collect();
        let (got_tau, got_h, got_acc, got_foot) = kernel(&q, &qd, &qdd, &tau_in, fg);
        let scale = |v: &[f64]| v.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        for (worst, (got, want)) in w.iter_mut().zip([
            (&got_tau, &want_tau),
            (&got_h, &want_h),
            (&got_acc, &want_acc),
            (&got_foot, &foot_at.as_slice().to_vec()),
        ]) {
            worst.see_all(got, want, scale(want), k);
        }
    }
    w.iter().for_each(Worst::assert);
}

/// The kernel of module `$k` (`$n` joints) at identity attitude, body at rest.
macro_rules! kernel {
    ($k:ident, $n:literal) => {
        |q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64], fg: [f64; 3]| -> Answer {
            let a = |v: &[f64]| -> [f64; $n] { core::array::from_fn(|i| v[i]) };
            let state = JointState { q: a(q), qd: a(qd) };
            let body: BodyMotion<f64, Euler321<f64>> = BodyMotion::at_rest(Euler321([0.0; 3]));
            let f = GroundForce(fg);
            (
                $k::inverse_dynamics(&state, &a(qdd), &body, &f).to_vec(),
                $k::mass_matrix(&state.q).iter().flatten().copied().collect(),
                $k::forward_dynamics(&state, &a(tau), &body, &f).to_vec(),
                $k::foot_position(&state.q).to_vec(),
            )
        }
    };
}

#[test]
fn solo12_legs_match_dynibo() {
    compare("solo12.urdf", &["FL_HAA", "FL_HFE", "FL_KFE"], "FL_SHOULDER", "FL_FOOT", kernel!(solo_fl, 3));
    compare("solo12.urdf", &["HR_HAA", "HR_HFE", "HR_KFE"], "HR_SHOULDER", "HR_FOOT", kernel!(solo_hr, 3));
}

#[test]
fn anymal_c_legs_match_dynibo() {
    compare("anymal_c.urdf", &["LF_HAA", "LF_HFE", "LF_KFE"], "LF_HIP", "LF_FOOT", kernel!(anymal_lf, 3));
    compare("anymal_c.urdf", &["RH_HAA", "RH_HFE", "RH_KFE"], "RH_HIP", "RH_FOOT", kernel!(anymal_rh, 3));
}

#[test]
fn alexander_leg_of_six_joints_matches_dynibo() {
    let joints = ["LEFT_HIP_X", "LEFT_HIP_Z", "LEFT_HIP_Y", "LEFT_KNEE_Y", "LEFT_ANKLE_Y", "LEFT_ANKLE_X"];
    compare("alexander_lower_body.urdf", &joints, "LEFT_HIP_X_LINK", "LEFT_FOOT", kernel!(alexander_left, 6));
}
