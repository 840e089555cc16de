//! `anchor_timing [N] [R]`: the kernels timed as `../shared/anchors/pin_cg_bench` times
//! Pinocchio and its generated code, so that the two print comparable figures: N calls per
//! repetition over 1,000 cycling seeded states, R repetitions, median / min / max ns per call.
//! Each call's whole result goes through `black_box` (the anchor's generated functions write
//! every output to memory). Build it for the anchor's target: `RUSTFLAGS="-C target-cpu=native"
//! cargo run --release -p leg-bench --bin anchor_timing`, and run both on one core
//! (`taskset -c 1`), one after the other. docs/performance.md has a run.

use leg_bench::{Args, args, derived_fixed as fixed, fixed_base_states, full_states};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived};
use std::hint::black_box;
use std::time::Instant;

const STATES: usize = 1000;

fn main() {
    let mut argv = std::env::args().skip(1).map(|a| a.parse::<usize>());
    let (calls, reps) = match (argv.next(), argv.next()) {
        (None, None) => (200_000, 15),
        (Some(Ok(n)), None) => (n, 15),
        (Some(Ok(n)), Some(Ok(r))) if n > 0 && r > 0 => (n, r),
        _ => {
            eprintln!("usage: anchor_timing [calls per repetition] [repetitions]");
            std::process::exit(2);
        }
    };
    let moving: Vec<Args<f64>> = full_states(STATES, 1).iter().map(args).collect();
    let matrix: Vec<_> = moving.iter().map(leg_bench::matrix_body).collect();
    let rig: Vec<Args<f64>> = fixed_base_states(STATES, 1).iter().map(args).collect();
    // The rig's states with a foot force, as the anchor's fixed-base states have one.
    let rig: Vec<Args<f64>> =
        rig.into_iter().zip(&moving).map(|(r, m)| Args { force: m.force, ..r }).collect();
    println!("leg-kernel, {calls} calls/rep x {reps} reps, {STATES} cycling states");
    println!("{:<6} {:<34} {:>10} {:>10} {:>10}", "model", "kernel", "median_ns", "min_ns", "max_ns");
    let time = |model: &str, name: &str, states: &[Args<f64>], f: &dyn Fn(usize, &Args<f64>)| {
        let mut ns: Vec<f64> = (0..reps)
            .map(|_| {
                let start = Instant::now();
                // The next state as the anchor's loop takes it: a compare, not a division.
                let mut k = 0;
                for _ in 0..calls {
                    f(k, black_box(&states[k]));
                    k = if k + 1 == states.len() { 0 } else { k + 1 };
                }
                start.elapsed().as_nanos() as f64 / calls as f64
            })
            .collect();
        ns.sort_by(f64::total_cmp);
        println!(
            "{model:<6} {name:<34} {:>10.1} {:>10.1} {:>10.1}",
            ns[ns.len() / 2],
            ns[0],
            ns[ns.len() - 1]
        );
    };
    let m = moving.as_slice();
    time("ff", "inverse_dynamics (Euler)", m, &|_, a| {
        black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
    });
    time("ff", "inverse_dynamics (rotation matrix)", m, &|k, a| {
        let body = black_box(&matrix[k]);
        black_box(leg_bench::derived_matrix::inverse_dynamics(&a.state, &a.qdd, body, &a.force));
    });
    time("ff", "inverse_dynamics_wrench (group)", m, &|_, a| {
        black_box(derived::inverse_dynamics_wrench(&a.state, &a.qdd, &a.body, &a.force));
    });
    time("ff", "mass_matrix (paper)", m, &|_, a| {
        black_box(paper::mass_matrix(&a.q));
    });
    time("ff", "mass_matrix (derived)", m, &|_, a| {
        black_box(derived::mass_matrix(&a.q));
    });
    time("ff", "forward_dynamics", m, &|_, a| {
        black_box(derived::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
    });
    time("ff", "id derivatives: dq, dqd, dbody, H", m, &|_, a| {
        black_box(derived::inverse_dynamics_dq(&a.state, &a.qdd, &a.body, &a.force));
        black_box(derived::inverse_dynamics_dqd(&a.state, &a.qdd, &a.body, &a.force));
        black_box(derived::inverse_dynamics_dbody(&a.state, &a.qdd, &a.body, &a.force));
        black_box(derived::mass_matrix(&a.q));
    });
    time("ff", "id derivatives (group) and dbody", m, &|_, a| {
        black_box(derived::inverse_dynamics_derivatives(&a.state, &a.qdd, &a.body, &a.force));
        black_box(derived::inverse_dynamics_dbody(&a.state, &a.qdd, &a.body, &a.force));
    });
    time("ff", "fd derivatives (group)", m, &|_, a| {
        black_box(derived::forward_dynamics_derivatives(&a.state, &a.tau, &a.body, &a.force));
    });
    time("ff", "fd derivatives: dq, dqd, dtau", m, &|_, a| {
        black_box(derived::forward_dynamics_dq(&a.state, &a.tau, &a.body, &a.force));
        black_box(derived::forward_dynamics_dqd(&a.state, &a.tau, &a.body, &a.force));
        black_box(derived::forward_dynamics_dtau(&a.state, &a.tau, &a.body, &a.force));
    });
    let r = rig.as_slice();
    time("fixed", "inverse_dynamics", r, &|_, a| {
        black_box(fixed::inverse_dynamics(&a.state, &a.qdd, &a.force));
    });
    time("fixed", "mass_matrix", r, &|_, a| {
        black_box(fixed::mass_matrix(&a.q));
    });
    time("fixed", "forward_dynamics", r, &|_, a| {
        black_box(fixed::forward_dynamics(&a.state, &a.tau, &a.force));
    });
    time("fixed", "id derivatives: dq, dqd, H", r, &|_, a| {
        black_box(fixed::inverse_dynamics_dq(&a.state, &a.qdd, &a.force));
        black_box(fixed::inverse_dynamics_dqd(&a.state, &a.qdd, &a.force));
        black_box(fixed::mass_matrix(&a.q));
    });
    time("fixed", "id derivatives (group)", r, &|_, a| {
        black_box(fixed::inverse_dynamics_derivatives(&a.state, &a.qdd, &a.force));
    });
    time("fixed", "fd derivatives (group)", r, &|_, a| {
        black_box(fixed::forward_dynamics_derivatives(&a.state, &a.tau, &a.force));
    });
    time("fixed", "fd derivatives: dq, dqd, dtau", r, &|_, a| {
        black_box(fixed::forward_dynamics_dq(&a.state, &a.tau, &a.force));
        black_box(fixed::forward_dynamics_dqd(&a.state, &a.tau, &a.force));
        black_box(fixed::forward_dynamics_dtau(&a.state, &a.tau, &a.force));
    });
    time("-", "loop_overhead", m, &|_, a| {
        black_box(a);
    });
}
