//! `instructions <kernel> <calls>`: calls one kernel `calls` times on the seeded states, for
//! `bench/callgrind.py`, which runs this under `valgrind --tool=callgrind` at two call counts
//! and reports the difference per call (so set-up and process start cancel out).

use leg_bench::{Args, full_states};
use leg_kernel::ik::{self, Baked, Branch, FootOrientation};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived};
use std::hint::black_box;

/// The kernels this binary can run, by the names `callgrind.py` reports.
const KERNELS: &[&str] = &[
    "inverse_dynamics_derived",
    "inverse_dynamics_paper",
    "forward_dynamics_derived",
    "forward_dynamics_paper",
    "mass_matrix_paper",
    "mass_matrix_derived",
    "foot_position_paper",
    "foot_jacobian_derived",
    "inverse_kinematics",
    "reference_rnea",
];

fn main() {
    let mut argv = std::env::args().skip(1);
    let (Some(kernel), Some(calls)) = (argv.next(), argv.next().and_then(|n| n.parse::<usize>().ok())) else {
        eprintln!("usage: instructions <kernel> <calls>; kernels: {}", KERNELS.join(", "));
        std::process::exit(2);
    };
    let states = full_states(64, 1);
    let args: Vec<Args<f64>> = states.iter().map(Args::new).collect();
    let chain = leg_bench::reference_chain();
    let targets: Vec<([f64; 3], f64)> =
        args.iter().map(|a| (paper::foot_position(&a.q), paper::foot_angle(&a.q))).collect();
    for i in 0..calls {
        let a = black_box(&args[i % args.len()]);
        match kernel.as_str() {
            "inverse_dynamics_derived" => {
                black_box(derived::inverse_dynamics(
                    &a.q, &a.qd, &a.qdd, &a.euler, &a.omega0, &a.alpha0, &a.r0dd, &a.fg,
                ));
            }
            "inverse_dynamics_paper" => {
                black_box(paper::inverse_dynamics(
                    &a.q, &a.qd, &a.qdd, &a.euler, &a.omega0, &a.alpha0, &a.r0dd, &a.fg,
                ));
            }
            "forward_dynamics_derived" => {
                black_box(derived::forward_dynamics(
                    &a.q, &a.qd, &a.tau, &a.euler, &a.omega0, &a.alpha0, &a.r0dd, &a.fg,
                ));
            }
            "forward_dynamics_paper" => {
                black_box(paper::forward_dynamics(
                    &a.q, &a.qd, &a.tau, &a.euler, &a.omega0, &a.alpha0, &a.r0dd, &a.fg,
                ));
            }
            "mass_matrix_paper" => {
                black_box(paper::mass_matrix(&a.q));
            }
            "mass_matrix_derived" => {
                black_box(derived::mass_matrix(&a.q));
            }
            "foot_position_paper" => {
                black_box(paper::foot_position(&a.q));
            }
            "foot_jacobian_derived" => {
                black_box(derived::foot_jacobian(&a.q));
            }
            "inverse_kinematics" => {
                let (x, phi) = black_box(&targets[i % targets.len()]);
                let _ = black_box(ik::solve(&Baked, x, FootOrientation::Angle(*phi), Branch::default(), 0.0));
            }
            "reference_rnea" => {
                black_box(chain.rnea(&black_box(&states[i % states.len()]).state));
            }
            other => {
                eprintln!("unknown kernel `{other}`; kernels: {}", KERNELS.join(", "));
                std::process::exit(2);
            }
        }
    }
}
