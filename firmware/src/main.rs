//! A `no_std`, `no_main` image that links every f32 kernel function of the paper's leg, as a
//! Cortex-M4F firmware would, each in its smaller form (paper or derived). Each function is exported under a C name so that its code size
//! can be read from the ELF symbol table (`.ci/elf_report.py`); `_start` calls them all.
//! The panic handler is never reached: the report checks that no panic machinery is linked.
#![no_std]
#![no_main]

use core::hint::black_box;
use leg_kernel::ik::{self, Allowed, Baked, FootOrientation};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived};

type V3 = [f32; 3];
type V4 = [f32; 4];

/// The inputs of one control step, in the kernels' typed form (C layout throughout).
#[repr(C)]
pub struct Inputs {
    /// Joint angles and rates.
    pub state: paper::JointState<f32>,
    /// Joint accelerations.
    pub qdd: V4,
    /// Joint torques.
    pub tau: V4,
    /// The body's attitude (Euler angles) and motion.
    pub body: paper::Body<f32>,
    /// Ground force, body components.
    pub force: paper::GroundForce<f32>,
    /// Ground force, foot components.
    pub force_foot: paper::GroundForceFoot<f32>,
    /// Euler-angle rates.
    pub rates: paper::EulerRates<f32>,
    /// Euler-angle accelerations.
    pub accelerations: paper::EulerAccelerations<f32>,
    /// Foot-tip target for the inverse kinematics, from the shoulder.
    pub target: V3,
    /// Foot angle q2 + q3 + q4 to reach.
    pub target_foot_angle: f32,
}

/// The inverse kinematics of one target on any branch that reaches it (the default, else the
/// nearest to the current `q`); `false` when none does.
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn inverse_kinematics(i: &Inputs, out: &mut V4) -> bool {
    let foot = FootOrientation::Angle(i.target_foot_angle);
    match ik::solve_reachable(&Baked, &i.target, foot, Allowed::ANY, &i.state.q) {
        Ok(s) => {
            *out = s.q;
            true
        }
        Err(_) => false,
    }
}

macro_rules! export {
    ($($form:ident::$name:ident($($($field:ident).+),*) -> $ty:ty;)*) => {
        $(
            // Kept out of line so that each function's size shows in the symbol table.
            #[unsafe(no_mangle)]
            #[inline(never)]
            pub extern "C" fn $name(i: &Inputs, out: &mut $ty) {
                *out = $form::$name($(&i.$($field).+),*);
            }
        )*

        #[unsafe(no_mangle)]
        pub extern "C" fn _start() -> ! {
            let i: Inputs = black_box(Inputs {
                state: paper::JointState { q: [0.1, 0.4, -0.8, 0.3], qd: [0.0; 4] },
                qdd: [0.0; 4], tau: [0.0; 4],
                body: paper::Body::at_rest(paper::Euler321([0.0; 3])),
                force: paper::GroundForce([0.0; 3]), force_foot: paper::GroundForceFoot([0.0; 3]),
                rates: paper::EulerRates([0.0; 3]), accelerations: paper::EulerAccelerations([0.0; 3]),
                target: [0.05, 0.25, 0.45], target_foot_angle: 1.2,
            });
            loop {
                let mut q = black_box([0.0f32; 4]);
                black_box(inverse_kinematics(black_box(&i), &mut q));
                $(
                    let mut out = black_box(<$ty>::default());
                    $name(black_box(&i), &mut out);
                    black_box(out);
                )*
            }
        }
    };
}

// Each function in the form with fewer operations (`leg-codegen check specs/wright1999.yaml`
// prints both); both forms are validated against the reference. The derived form wins where
// the recursion shares work the paper's expanded entries repeat: inverse dynamics 404 against
// 1,208 operations, forward dynamics 533 against 1,227, body-motion terms 541 against 950.
export! {
    paper::mass_matrix(state.q) -> [V4; 4];
    paper::velocity_products(state) -> [f32; 10];
    paper::velocity_matrix(state.q) -> [[f32; 10]; 4];
    paper::velocity_terms(state) -> V4;
    paper::gravity_direction(state.q, body.attitude) -> V3;
    paper::gravity_matrix(state.q) -> [V3; 4];
    paper::gravity_terms(state.q, body.attitude) -> V4;
    paper::ground_force_map(state.q) -> [V3; 4];
    derived::ground_torques(state.q, force_foot) -> V4;
    paper::ground_torques_body(state.q, force) -> V4;
    derived::body_motion_terms(state, body) -> V4;
    derived::inverse_dynamics(state, qdd, body, force) -> V4;
    derived::forward_dynamics(state, tau, body, force) -> V4;
    paper::mass_matrix_pivots(state.q) -> V4;
    derived::shoulder_force(state, qdd, body, force) -> V3;
    derived::shoulder_torque(state, qdd, body, force) -> V3;
    derived::joint_wrenches(state, qdd, body, force) -> [[f32; 6]; 4];
    derived::inverse_dynamics_wrench(state, qdd, body, force) -> derived::InverseDynamicsWrench<f32>;
    derived::control_step(state, qdd, body, force) -> derived::ControlStep<f32>;
    paper::spring_torque(state) -> V4;
    paper::foot_position(state.q) -> V3;
    paper::foot_frame(state.q) -> [V3; 3];
    derived::foot_jacobian(state.q) -> [V4; 3];
    paper::body_rotation(body.attitude) -> [V3; 3];
    paper::omega0_from_euler_rates(body.attitude, rates) -> V3;
    paper::alpha0_from_euler(body.attitude, rates, accelerations) -> V3;
    paper::euler_rates_from_omega0(body) -> V3;
    paper::foot_angle(state.q) -> f32;
    derived::foot_jacobian_dot_qd(state) -> V3;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
