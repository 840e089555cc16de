//! A `no_std`, `no_main` image that links every f32 kernel function of the paper's leg, as a
//! Cortex-M4F firmware would, each in its smaller form (paper or derived). Each function is exported under a C name so that its code size
//! can be read from the ELF symbol table (`.ci/elf_report.py`); `_start` calls them all.
//! The panic handler is never reached: the report checks that no panic machinery is linked.
#![no_std]
#![no_main]

use core::hint::black_box;
use leg_kernel::ik::{self, Baked, Branch, FootOrientation};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived};

type V3 = [f32; 3];
type V4 = [f32; 4];

/// The inputs of one control step.
#[repr(C)]
pub struct Inputs {
    /// Joint angles.
    pub q: V4,
    /// Joint rates.
    pub qd: V4,
    /// Joint accelerations.
    pub qdd: V4,
    /// Joint torques.
    pub tau: V4,
    /// Euler angles.
    pub euler: V3,
    /// Euler-angle rates.
    pub euler_d: V3,
    /// Euler-angle accelerations.
    pub euler_dd: V3,
    /// Body angular velocity.
    pub omega0: V3,
    /// Body angular acceleration.
    pub alpha0: V3,
    /// Body centre-of-mass acceleration.
    pub r0dd: V3,
    /// Ground force, body components.
    pub fg: V3,
    /// Ground force, foot components.
    pub fg_foot: V3,
    /// Foot-tip target for the inverse kinematics, from the shoulder.
    pub target: V3,
    /// Foot angle q2 + q3 + q4 to reach.
    pub target_foot_angle: f32,
}

/// The inverse kinematics of one target (default branch, q1 hint from `q`); `false` when the
/// target cannot be reached.
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn inverse_kinematics(i: &Inputs, out: &mut V4) -> bool {
    let foot = FootOrientation::Angle(i.target_foot_angle);
    match ik::solve(&Baked, &i.target, foot, Branch::default(), i.q[0]) {
        Ok(s) => {
            *out = s.q;
            true
        }
        Err(_) => false,
    }
}

macro_rules! export {
    ($($form:ident::$name:ident($($arg:ident),*) -> $ty:ty;)*) => {
        $(
            // Kept out of line so that each function's size shows in the symbol table.
            #[unsafe(no_mangle)]
            #[inline(never)]
            pub extern "C" fn $name(i: &Inputs, out: &mut $ty) {
                *out = $form::$name($(&i.$arg),*);
            }
        )*

        #[unsafe(no_mangle)]
        pub extern "C" fn _start() -> ! {
            let i: Inputs = black_box(Inputs {
                q: [0.1, 0.4, -0.8, 0.3], qd: [0.0; 4], qdd: [0.0; 4], tau: [0.0; 4],
                euler: [0.0; 3], euler_d: [0.0; 3], euler_dd: [0.0; 3], omega0: [0.0; 3],
                alpha0: [0.0; 3], r0dd: [0.0; 3], fg: [0.0; 3], fg_foot: [0.0; 3],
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
// 1,201 operations, forward dynamics 533 against 1,220, body-motion terms 541 against 950.
export! {
    paper::mass_matrix(q) -> [V4; 4];
    paper::velocity_products(qd) -> [f32; 10];
    paper::velocity_matrix(q) -> [[f32; 10]; 4];
    paper::velocity_terms(q, qd) -> V4;
    paper::gravity_direction(q, euler) -> V3;
    paper::gravity_matrix(q) -> [V3; 4];
    paper::gravity_terms(q, euler) -> V4;
    paper::ground_force_map(q) -> [V3; 4];
    derived::ground_torques(q, fg_foot) -> V4;
    paper::ground_torques_body(q, fg) -> V4;
    derived::body_motion_terms(q, qd, omega0, alpha0, r0dd) -> V4;
    derived::inverse_dynamics(q, qd, qdd, euler, omega0, alpha0, r0dd, fg) -> V4;
    derived::forward_dynamics(q, qd, tau, euler, omega0, alpha0, r0dd, fg) -> V4;
    paper::mass_matrix_pivots(q) -> V4;
    derived::shoulder_force(q, qd, qdd, euler, omega0, alpha0, r0dd, fg) -> V3;
    derived::shoulder_torque(q, qd, qdd, euler, omega0, alpha0, r0dd, fg) -> V3;
    paper::spring_torque(q, qd) -> V4;
    paper::foot_position(q) -> V3;
    paper::foot_frame(q) -> [V3; 3];
    derived::foot_jacobian(q) -> [V4; 3];
    paper::body_rotation(euler) -> [V3; 3];
    paper::omega0_from_euler_rates(euler, euler_d) -> V3;
    paper::alpha0_from_euler(euler, euler_d, euler_dd) -> V3;
    paper::euler_rates_from_omega0(euler, omega0) -> V3;
    paper::foot_angle(q) -> f32;
    derived::foot_jacobian_dot_qd(q, qd) -> V3;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
