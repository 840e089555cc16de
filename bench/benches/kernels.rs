//! `cargo bench -p leg-bench`: the generated kernels of the paper's leg against the numeric
//! reference, dynibo and k, per operation, on the same seeded states (cycled through 256); and
//! the same kernels written in C (`build.rs`) beside the Rust ones.
//!
//! Peers: the reference evaluates every term (body motion, gravity, ground force) like the
//! kernels; dynibo runs its fixed-base algorithms (no body motion, no ground force) on the same
//! leg, which `tests/urdf.rs` checks against the reference, so its work is a subset of ours.
//! k's iterative inverse kinematics solves the targets the closed form solves, checked in
//! `tests/k_ik.rs` (both reach them: k to 1e-12 m, the closed form to 3e-16 m).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use leg_bench::{
    Args, KSolver, args, c, dynibo_robot, fixed_base_states, full_states, ik_targets, k_leg, reference_chain,
};
use leg_kernel::batch;
use leg_kernel::ik::{self, Baked, FootOrientation};
use leg_kernel::{wright1999 as paper, wright1999_derived as derived, wright1999_runtime as runtime};
use std::hint::black_box;

const STATES: usize = 256;

/// Runs `f` on the states in turn.
fn cycle<T>(states: &[T], mut f: impl FnMut(&T)) -> impl FnMut() {
    let mut i = 0;
    move || {
        f(black_box(&states[i]));
        i = (i + 1) % states.len();
    }
}

fn benches(c: &mut Criterion) {
    let full = full_states(STATES, 1);
    let fixed = fixed_base_states(STATES, 1);
    let (a64, a32): (Vec<Args<f64>>, Vec<Args<f32>>) =
        (full.iter().map(args).collect(), full.iter().map(args).collect());
    let chain = reference_chain();
    let p64 = runtime::Params::<f64>::nominal();
    let mut robot = dynibo_robot();
    let mut out4 = vec![0.0; 4];
    let mut out16 = vec![0.0; 16];

    let bodies: Vec<_> = a64.iter().map(leg_bench::matrix_body).collect();
    let mut g = c.benchmark_group("inverse_dynamics");
    g.bench_function("derived f64, attitude as a rotation matrix", |b| {
        let mut i = 0;
        b.iter(|| {
            let (a, body) = (black_box(&a64[i]), black_box(&bodies[i]));
            black_box(leg_bench::derived_matrix::inverse_dynamics(&a.state, &a.qdd, body, &a.force));
            i = (i + 1) % a64.len();
        })
    });
    g.bench_function("derived f64 with the shoulder wrench (group)", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::inverse_dynamics_wrench(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("derived f64 with the shoulder wrench (three functions)", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::shoulder_force(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("control step derived f64 (group)", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::control_step(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("control step derived f64 (four functions)", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            black_box(derived::foot_position(&a.q));
            black_box(derived::foot_jacobian(&a.q));
            black_box(derived::foot_jacobian_dot_qd(&a.state));
        }))
    });
    g.bench_function("paper f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(paper::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("derived f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("paper runtime f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(runtime::inverse_dynamics(&p64, &a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("paper f32", |b| {
        b.iter(cycle(&a32, |a| {
            black_box(paper::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    g.bench_function("derived f32", |b| {
        b.iter(cycle(&a32, |a| {
            black_box(derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
        }))
    });
    for (name, c) in [("C paper f64", &c::PAPER), ("C derived f64", &c::DERIVED)] {
        g.bench_function(name, |b| {
            b.iter(cycle(&a64, |a| {
                black_box(c.inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            }))
        });
    }
    g.bench_function("reference (nalgebra)", |b| {
        b.iter(cycle(&full, |x| {
            black_box(chain.rnea(x));
        }))
    });
    g.bench_function("dynibo rnea (fixed base)", |b| {
        b.iter(cycle(&fixed, |x| {
            robot.inverse_dynamics(&x.q, &x.qd, &x.qdd, &[], &mut out4).expect("rnea");
            black_box(&out4);
        }))
    });
    g.finish();

    let mut g = c.benchmark_group("mass_matrix");
    g.bench_function("paper f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(paper::mass_matrix(&a.q));
        }))
    });
    g.bench_function("derived f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::mass_matrix(&a.q));
        }))
    });
    g.bench_function("paper runtime f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(runtime::mass_matrix(&p64, &a.q));
        }))
    });
    g.bench_function("paper f32", |b| {
        b.iter(cycle(&a32, |a| {
            black_box(paper::mass_matrix(&a.q));
        }))
    });
    for (name, c) in [("C paper f64", &c::PAPER), ("C derived f64", &c::DERIVED)] {
        g.bench_function(name, |b| {
            b.iter(cycle(&a64, |a| {
                black_box(c.mass_matrix(&a.q));
            }))
        });
    }
    g.bench_function("reference (nalgebra)", |b| {
        b.iter(cycle(&full, |x| {
            black_box(chain.mass_matrix(&x.q));
        }))
    });
    g.bench_function("dynibo crba", |b| {
        b.iter(cycle(&fixed, |x| {
            robot.mass_matrix(&x.q, &mut out16).expect("crba");
            black_box(&out16);
        }))
    });
    g.finish();

    let mut g = c.benchmark_group("forward_dynamics");
    g.bench_function("paper f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(paper::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
        }))
    });
    g.bench_function("derived f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
        }))
    });
    g.bench_function("derived f32", |b| {
        b.iter(cycle(&a32, |a| {
            black_box(derived::forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
        }))
    });
    for (name, c) in [("C paper f64", &c::PAPER), ("C derived f64", &c::DERIVED)] {
        g.bench_function(name, |b| {
            b.iter(cycle(&a64, |a| {
                black_box(c.forward_dynamics(&a.state, &a.tau, &a.body, &a.force));
            }))
        });
    }
    g.bench_function("reference (nalgebra, H and bias, Cholesky)", |b| {
        b.iter(cycle(&full, |x| {
            let bias = chain.rnea(&leg_codegen::state::State { qdd: vec![0.0; 4], ..x.clone() }).tau;
            let rhs = nalgebra::DVector::from_iterator(4, x.tau.iter().zip(&bias).map(|(t, b)| t - b));
            black_box(chain.mass_matrix(&x.q).cholesky().map(|c| c.solve(&rhs)));
        }))
    });
    g.bench_function("dynibo aba (fixed base)", |b| {
        b.iter(cycle(&fixed, |x| {
            robot.forward_dynamics(&x.q, &x.qd, &x.tau, &[], &mut out4).expect("aba");
            black_box(&out4);
        }))
    });
    g.finish();

    let targets = ik_targets(STATES, 1);
    let (arm, k_solver) = (k_leg(), KSolver::default());
    let mut g = c.benchmark_group("kinematics");
    g.bench_function("foot_position paper f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(paper::foot_position(&a.q));
        }))
    });
    g.bench_function("foot_jacobian derived f64", |b| {
        b.iter(cycle(&a64, |a| {
            black_box(derived::foot_jacobian(&a.q));
        }))
    });
    g.bench_function("foot_position reference", |b| {
        b.iter(cycle(&full, |x| {
            black_box(chain.foot(&x.q));
        }))
    });
    g.bench_function("inverse_kinematics f64 (closed form, the target's branch)", |b| {
        b.iter(cycle(&targets, |t| {
            let _ =
                black_box(ik::solve(&Baked, &t.foot, FootOrientation::Angle(t.foot_angle), t.branch, t.q[0]));
        }))
    });
    g.bench_function("inverse_kinematics f64 (closed form, all four branches)", |b| {
        b.iter(cycle(&targets, |t| {
            let _ = black_box(ik::solve_all(&Baked, &t.foot, FootOrientation::Angle(t.foot_angle), t.q[0]));
        }))
    });
    g.bench_function("inverse_kinematics k (iterative, warm start)", |b| {
        b.iter(cycle(&targets, |t| {
            black_box(k_solver.solve(&arm, t));
        }))
    });
    g.finish();
}

/// One state's arguments of inverse dynamics, as a tuple for `batch`.
type IdInputs<T> = (derived::JointState<T>, [T; 4], derived::Body<T>, derived::GroundForce<T>);

fn id_inputs<T: Copy>(a: &Args<T>) -> IdInputs<T> {
    (a.state, a.qdd, a.body, a.force)
}

fn id<T: leg_kernel::Scalar>(x: &IdInputs<T>) -> [T; 4] {
    derived::inverse_dynamics(&x.0, &x.1, &x.2, &x.3)
}

/// Throughput of inverse dynamics (derived form) over a batch of states: scalar calls against
/// the same generated body on SIMD lanes.
fn batches(c: &mut Criterion) {
    let full = full_states(STATES, 1);
    let x64: Vec<IdInputs<f64>> = full.iter().map(|x| id_inputs(&args(x))).collect();
    let x32: Vec<IdInputs<f32>> = full.iter().map(|x| id_inputs(&args(x))).collect();
    let (mut y64, mut y32) = (vec![[0.0f64; 4]; STATES], vec![[0.0f32; 4]; STATES]);
    let mut g = c.benchmark_group("batch_inverse_dynamics");
    g.throughput(Throughput::Elements(STATES as u64));
    g.bench_function("f64 scalar", |b| b.iter(|| batch::map(black_box(&x64), &mut y64, id)));
    g.bench_function("f64x4 lanes", |b| b.iter(|| batch::map_lanes(black_box(&x64), &mut y64, |w| id(&w))));
    g.bench_function("f32 scalar", |b| b.iter(|| batch::map(black_box(&x32), &mut y32, id)));
    g.bench_function("f32x8 lanes", |b| b.iter(|| batch::map_lanes(black_box(&x32), &mut y32, |w| id(&w))));
    g.finish();
}

criterion_group!(kernels, benches, batches);
criterion_main!(kernels);
