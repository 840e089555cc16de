//! `instructions <kernel> <calls>`: calls one kernel `calls` times on the seeded states, for
//! `bench/callgrind.py`, which runs this under `valgrind --tool=callgrind` counting only inside
//! the loop (`repeat`).
//! `instructions --list` prints the kernels' names.

use leg_bench::{Args, KSolver, args, dynibo_robot, fixed_base_states, full_states, ik_targets, k_leg};
use leg_kernel::batch;
use leg_kernel::ik::{self, Baked, FootOrientation};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived};
use std::hint::black_box;

/// The kernels this binary can run, by the names `callgrind.py` reports.
const KERNELS: &[&str] = &[
    "inverse_dynamics_derived",
    "inverse_dynamics_derived_matrix",
    "inverse_dynamics_wrench_derived",
    "inverse_dynamics_and_wrench_singles",
    "control_step_derived",
    "control_step_singles",
    "inverse_dynamics_paper",
    "inverse_dynamics_fixed",
    "inverse_derivatives_group",
    "forward_derivatives_group",
    "forward_dynamics_derived",
    "forward_dynamics_paper",
    "mass_matrix_paper",
    "mass_matrix_derived",
    "foot_position_paper",
    "foot_jacobian_derived",
    "inverse_kinematics",
    "reference_rnea",
    "dynibo_rnea",
    "dynibo_crba",
    "dynibo_aba",
    "k_inverse_kinematics",
    "batch_64_states_f64",
    "batch_64_states_f64x4",
    "batch_64_states_f32",
    "batch_64_states_f32x8",
    "vehicle_mass_matrix",
    "vehicle_inverse_dynamics",
    "vehicle_forward_dynamics",
    "dynibo_vehicle_crba",
    "dynibo_vehicle_rnea",
    "dynibo_vehicle_aba",
];

fn main() {
    let mut argv = std::env::args().skip(1);
    let kernel = argv.next();
    if kernel.as_deref() == Some("--list") {
        KERNELS.iter().for_each(|k| println!("{k}"));
        return;
    }
    let (Some(kernel), Some(calls)) = (kernel, argv.next().and_then(|n| n.parse::<usize>().ok())) else {
        eprintln!("usage: instructions <kernel> <calls>; kernels: {}", KERNELS.join(", "));
        std::process::exit(2);
    };
    let states = full_states(64, 1);
    let args: Vec<Args<f64>> = states.iter().map(args).collect();
    let chain = leg_bench::reference_chain();
    let targets = ik_targets(64, 1);
    let fixed = fixed_base_states(64, 1);
    let mut robot = dynibo_robot();
    let (arm, k_solver) = (k_leg(), KSolver::default());
    let (mut out4, mut out16) = (vec![0.0; 4], vec![0.0; 16]);
    let arg = |i: usize| black_box(&args[i % args.len()]);
    if kernel.starts_with("vehicle_") || kernel.starts_with("dynibo_vehicle_") {
        vehicle(&kernel, calls);
        return;
    }
    match kernel.as_str() {
        "inverse_dynamics_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "inverse_dynamics_derived_matrix" => {
            let bodies: Vec<_> = args.iter().map(leg_bench::matrix_body).collect();
            repeat(calls, |i| {
                let (a, body) = (arg(i), black_box(&bodies[i % bodies.len()]));
                black_box(leg_bench::derived_matrix::inverse_dynamics(&a.state, &a.qdd, body, &a.force));
            })
        }
        "inverse_dynamics_wrench_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::inverse_dynamics_wrench(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "inverse_dynamics_and_wrench_singles" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::shoulder_force(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "control_step_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::control_step(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "control_step_singles" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::foot_position(&a.q));
            black_box(derived::foot_jacobian(&a.q));
            black_box(derived::foot_jacobian_dot_qd(&a.state));
        }),
        "inverse_dynamics_paper" => repeat(calls, |i| {
            let a = arg(i);
            black_box(paper::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "inverse_dynamics_fixed" => repeat(calls, |i| {
            let a = arg(i);
            black_box(leg_bench::derived_fixed::inverse_dynamics(&a.state, &a.qdd, &a.force));
        }),
        "inverse_derivatives_group" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::inverse_dynamics_derivatives(&a.state, &a.qdd, &a.body, &a.force));
        }),
        "forward_derivatives_group" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::forward_dynamics_derivatives(&a.state, &a.tau, &a.body, &a.force));
        }),
        "forward_dynamics_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
        }),
        "forward_dynamics_paper" => repeat(calls, |i| {
            let a = arg(i);
            black_box(paper::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
        }),
        "mass_matrix_paper" => repeat(calls, |i| {
            let a = arg(i);
            black_box(paper::mass_matrix(&a.q));
        }),
        "mass_matrix_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::mass_matrix(&a.q));
        }),
        "foot_position_paper" => repeat(calls, |i| {
            let a = arg(i);
            black_box(paper::foot_position(&a.q));
        }),
        "foot_jacobian_derived" => repeat(calls, |i| {
            let a = arg(i);
            black_box(derived::foot_jacobian(&a.q));
        }),
        "inverse_kinematics" => repeat(calls, |i| {
            let t = black_box(&targets[i % targets.len()]);
            let _ =
                black_box(ik::solve(&Baked, &t.foot, FootOrientation::Angle(t.foot_angle), t.branch, t.q[0]));
        }),
        // Inverse dynamics (derived) over the 64 states per call: scalar calls against lanes.
        "batch_64_states_f64" => {
            let x: Vec<_> = args.iter().map(|a| (a.state, a.qdd, a.body, a.force)).collect();
            let mut y = vec![[0.0f64; 4]; x.len()];
            repeat(calls, |_| batch::map(black_box(&x), &mut y, id).expect("as many outputs as inputs"))
        }
        "batch_64_states_f64x4" => {
            let x: Vec<_> = args.iter().map(|a| (a.state, a.qdd, a.body, a.force)).collect();
            let mut y = vec![[0.0f64; 4]; x.len()];
            repeat(calls, |_| {
                batch::map_lanes(black_box(&x), &mut y, |w| id(&w)).expect("as many outputs as inputs")
            })
        }
        "batch_64_states_f32" => {
            let x: Vec<_> = states
                .iter()
                .map(leg_bench::args::<f32>)
                .map(|a| (a.state, a.qdd, a.body, a.force))
                .collect();
            let mut y = vec![[0.0f32; 4]; x.len()];
            repeat(calls, |_| batch::map(black_box(&x), &mut y, id).expect("as many outputs as inputs"))
        }
        "batch_64_states_f32x8" => {
            let x: Vec<_> = states
                .iter()
                .map(leg_bench::args::<f32>)
                .map(|a| (a.state, a.qdd, a.body, a.force))
                .collect();
            let mut y = vec![[0.0f32; 4]; x.len()];
            repeat(calls, |_| {
                batch::map_lanes(black_box(&x), &mut y, |w| id(&w)).expect("as many outputs as inputs")
            })
        }
        "k_inverse_kinematics" => repeat(calls, |i| {
            black_box(k_solver.solve(&arm, black_box(&targets[i % targets.len()])));
        }),
        "dynibo_rnea" => repeat(calls, |i| {
            let s = black_box(&fixed[i % fixed.len()]);
            robot.inverse_dynamics(&s.q, &s.qd, &s.qdd, &[], &mut out4).expect("rnea");
            black_box(&out4);
        }),
        "dynibo_crba" => repeat(calls, |i| {
            let s = black_box(&fixed[i % fixed.len()]);
            robot.mass_matrix(&s.q, &mut out16).expect("crba");
            black_box(&out16);
        }),
        "dynibo_aba" => repeat(calls, |i| {
            let x = black_box(&fixed[i % fixed.len()]);
            robot.forward_dynamics(&x.q, &x.qd, &x.tau, &[], &mut out4).expect("aba");
            black_box(&out4);
        }),
        "reference_rnea" => repeat(calls, |i| {
            black_box(chain.rnea(black_box(&states[i % states.len()])));
        }),
        other => {
            eprintln!("unknown kernel `{other}`; kernels: {}", KERNELS.join(", "));
            std::process::exit(2);
        }
    }
}

/// One state's arguments of inverse dynamics, as a tuple for `batch`.
type IdInputs<T> = (derived::JointState<T>, [T; 4], derived::Body<T>, derived::GroundForce<T>);

fn id<T: leg_kernel::Scalar>(x: &IdInputs<T>) -> [T; 4] {
    derived::inverse_dynamics(&x.0, &x.1, &x.2, &x.3)
}

/// Calls `f(0)`, …, `f(calls − 1)`. Out of line, one instance per kernel, so each kernel is
/// compiled in a loop of its own, whatever else `main` holds, and the kernel is chosen once,
/// not on every call.
#[inline(never)]
fn repeat(calls: usize, mut f: impl FnMut(usize)) {
    for i in 0..calls {
        f(i);
    }
}

/// The vehicle rows: Solo-12 whole, the generated kernels and dynibo's floating robot.
fn vehicle(kernel: &str, calls: usize) {
    use leg_bench::{SoloCase, solo};
    let (mut peer, cases) = leg_bench::solo_cases(64, 25);
    let case = |i: usize| black_box(&cases[i % cases.len()]);
    let g = 6 + solo::DOF;
    let (mut m, mut v) = (vec![0.0; g * g], vec![0.0; g]);
    match kernel {
        "vehicle_mass_matrix" => repeat(calls, |i| {
            black_box(solo::mass_matrix(&case(i).args.1.q));
        }),
        "vehicle_inverse_dynamics" => repeat(calls, |i| {
            let a = &case(i).args;
            black_box(solo::inverse_dynamics(&a.0, &a.1, &a.2, &a.3, &a.5));
        }),
        "vehicle_forward_dynamics" => repeat(calls, |i| {
            let a = &case(i).args;
            black_box(solo::forward_dynamics(&a.0, &a.1, &a.4, &a.5));
        }),
        "dynibo_vehicle_crba" => repeat(calls, |i| {
            let d = &case(i).dynibo;
            peer.robot.mass_matrix(&d.base, &d.q, &mut m).expect("crba");
            black_box(&m);
        }),
        "dynibo_vehicle_rnea" => repeat(calls, |i| {
            let SoloCase { dynibo: d, loads, .. } = case(i);
            peer.robot.inverse_dynamics(&d.base, &d.q, &d.qd, &d.qdd, loads, &mut v).expect("rnea");
            black_box(&v);
        }),
        "dynibo_vehicle_aba" => repeat(calls, |i| {
            let SoloCase { dynibo: d, loads, .. } = case(i);
            peer.robot.forward_dynamics(&d.base, &d.q, &d.qd, &d.forces, loads, &mut v).expect("aba");
            black_box(&v);
        }),
        _ => unreachable!("the caller dispatched a vehicle kernel"),
    }
}
