//! `cargo bench -p leg-bench --bench vehicle`: Solo-12 whole as a vehicle — its generated
//! whole-body kernels (from its URDF, `build.rs`) against dynibo's floating robot reading the
//! same URDF, on the same seeded states (cycled through 256; tests/vehicle_robots.rs checks
//! that both give the same numbers). dynibo is given its contact loads in the foot frames,
//! computed outside the timed calls (its share of the work, not counted).

use criterion::{Criterion, criterion_group, criterion_main};
use leg_bench::{SoloCase, solo, solo_cases};
use std::hint::black_box;

const STATES: usize = 256;

fn benches(c: &mut Criterion) {
    let (mut peer, cases) = solo_cases(STATES, 25);
    let g = 6 + solo::DOF;
    let (mut m, mut v) = (vec![0.0; g * g], vec![0.0; g]);
    let mut i = 0;
    let mut next = || {
        let k = i;
        i = (i + 1) % cases.len();
        black_box(&cases[k])
    };
    let mut group = c.benchmark_group("vehicle_solo12");
    group.bench_function("mass_matrix generated f64", |b| {
        b.iter(|| black_box(solo::mass_matrix(&next().args.1.q)))
    });
    group.bench_function("mass_matrix dynibo crba (floating)", |b| {
        b.iter(|| {
            let d = &next().dynibo;
            peer.robot.mass_matrix(&d.base, &d.q, &mut m).expect("crba");
            black_box(&m);
        })
    });
    group.bench_function("inverse_dynamics generated f64 (contact forces)", |b| {
        b.iter(|| {
            let a = &next().args;
            black_box(solo::inverse_dynamics(&a.0, &a.1, &a.2, &a.3, &a.5))
        })
    });
    group.bench_function("inverse_dynamics dynibo rnea (floating, contact loads)", |b| {
        b.iter(|| {
            let SoloCase { dynibo: d, loads, .. } = next();
            peer.robot.inverse_dynamics(&d.base, &d.q, &d.qd, &d.qdd, loads, &mut v).expect("rnea");
            black_box(&v);
        })
    });
    group.bench_function("forward_dynamics generated f64 (contact forces)", |b| {
        b.iter(|| {
            let a = &next().args;
            black_box(solo::forward_dynamics(&a.0, &a.1, &a.4, &a.5))
        })
    });
    group.bench_function("forward_dynamics dynibo aba (floating, contact loads)", |b| {
        b.iter(|| {
            let SoloCase { dynibo: d, loads, .. } = next();
            peer.robot.forward_dynamics(&d.base, &d.q, &d.qd, &d.forces, loads, &mut v).expect("aba");
            black_box(&v);
        })
    });
    group.finish();
}

criterion_group!(vehicle, benches);
criterion_main!(vehicle);
