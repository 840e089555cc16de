// Two inputs of a kernel swapped: each argument has its own type, so neither call compiles.
use leg_kernel::{planar3, wright1999 as leg};

fn main() {
    let x = leg::JointState { q: [0.1f64, 0.4, -0.8, 0.3], qd: [0.0; 4] };
    let body = leg::Body::at_rest(leg::Euler321([0.0; 3]));
    let force = leg::GroundForce([0.0, 0.0, -50.0]);
    // The body's motion and the ground force, swapped.
    let _ = leg::inverse_dynamics(&x, &[0.0; 4], &force, &body);
    // A 3-joint leg: its angles and a force are both three numbers, and still not swappable.
    let q = [0.2f64, -0.5, 0.9];
    let _ = planar3::ground_torques_body(&planar3::GroundForce(q), &q);
}
