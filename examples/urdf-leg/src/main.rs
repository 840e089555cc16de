//! The torques that hold the front-left leg of `robot.urdf` standing, and the motion that
//! follows when its motors go limp.

use leg_kernel::GroundForce;
use leg_urdf_example::{leg, standing};

fn main() {
    let (state, body) = standing();
    let foot = leg::foot_position(&state.q);
    println!("foot from the hip abduction joint, trunk frame: {foot:.4?} m");
    // A quarter of a 10 kg robot on this foot: the ground pushes up (+z) on it.
    let ground = GroundForce([0.0, 0.0, 10.0 * 9.81 / 4.0]);
    let tau = leg::inverse_dynamics(&state, &[0.0; 3], &body, &ground);
    println!("torques that hold the pose: {tau:.4?} N·m");
    // Motors off, foot in the air: the joints accelerate under gravity alone.
    let qdd = leg::forward_dynamics(&state, &[0.0; 3], &body, &GroundForce([0.0; 3]));
    println!("joint accelerations with the motors limp, foot in the air: {qdd:.3?} rad/s²");
}
