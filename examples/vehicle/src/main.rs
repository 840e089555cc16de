//! Solo-12 whole: its size, its centre of mass, what holding a standing pose takes, what
//! happens when its motors go limp with all four feet on the ground, and that it falls at g in
//! the air.

use leg_kernel::{BaseAcceleration, Contacts, Stance};
use leg_vehicle_example::{solo, standing};

fn main() {
    let (base, state) = standing();
    println!(
        "Solo-12: {} legs ({:?}), {} joints, ν of {} entries",
        solo::FEET,
        solo::LEGS,
        solo::DOF,
        6 + solo::DOF
    );
    let m = solo::mass_matrix(&state.q);
    println!(
        "mass {:.4} kg, centre of mass {:.4?} m from the base frame's origin",
        m[0][0],
        solo::centre_of_mass(&base.attitude, &state.q)
    );
    // The weight shared by the four feet, straight up: what the body still needs from outside
    // and what each joint must give to hold the pose.
    let share = m[0][0] * 9.81 / 4.0;
    let contacts = Contacts([[0.0, 0.0, share]; 4]);
    let still = BaseAcceleration { v_dot: [0.0; 3], omega_dot: [0.0; 3] };
    let id = solo::inverse_dynamics(&base, &state, &still, &[0.0; solo::DOF], &contacts);
    println!("body wrench still needed [f, n]: {:.4?}", &id[..6]);
    println!("joint torques that hold the pose: {:.4?} N·m", &id[6..]);
    // Motors limp, four feet held: the legs fold under the weight.
    let out = solo::contact_forward_dynamics(&base, &state, &[0.0; solo::DOF], &Stance::all());
    let n = 6 + solo::DOF;
    println!("motors limp, feet held: body v̇ {:.3?} m/s², joints q̈ {:.2?} rad/s²", &out[..3], &out[6..n]);
    println!("  contact forces (world, N): {:.3?}", out[n..].chunks(3).collect::<Vec<_>>());
    // In the air, motors limp: a free fall.
    let fall = solo::forward_dynamics(&base, &state, &[0.0; solo::DOF], &Contacts([[0.0; 3]; 4]));
    println!(
        "in the air: body v̇ {:.6?} m/s² (g), largest |q̈| {:.1e}",
        &fall[..3],
        fall[6..].iter().fold(0.0f64, |a, b| a.max(b.abs()))
    );
}
