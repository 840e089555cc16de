//! `cargo bench -p leg-bench --bench vehicle`: Solo-12 whole as a vehicle — its generated
//! whole-body kernels (from its URDF, `build.rs`) against dynibo's floating robot reading the
//! same URDF, on the same seeded states (cycled through 256; tests/vehicle_robots.rs checks
//! that both give the same numbers). dynibo is given its contact loads in the foot frames,
//! computed outside the timed calls (its share of the work, not counted). Then every
//! whole-body output of Solo-12 and the quadruped vehicle, alone.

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

/// Every whole-body output of vehicle module `$k`, on seeded random states of the vehicle
/// `$vehicle` (cycled through 256).
macro_rules! outputs {
    ($c:expr, $k:ident, $vehicle:expr) => {{
        use leg_bench::$k as k;
        use leg_codegen::validate::vehicle::VehicleState;
        let mut rng = leg_codegen::rng::Rng::new(25);
        let states: Vec<_> = (0..STATES)
            .map(|_| {
                leg_tests::vehicle::typed::<{ k::DOF }, { k::FEET }>(&VehicleState::random(
                    &$vehicle, &mut rng,
                ))
            })
            .collect();
        let mut group = $c.benchmark_group(concat!("vehicle_outputs_", stringify!($k)));
        let mut i = 0;
        let mut next = || {
            let at = i;
            i = (i + 1) % states.len();
            black_box(&states[at])
        };
        group.bench_function("mass_matrix", |b| b.iter(|| black_box(k::mass_matrix(&next().1.q))));
        group.bench_function("bias_forces", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::bias_forces(&a.0, &a.1))
            })
        });
        group.bench_function("inverse_dynamics", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::inverse_dynamics(&a.0, &a.1, &a.2, &a.3, &a.5))
            })
        });
        group.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::forward_dynamics(&a.0, &a.1, &a.4, &a.5))
            })
        });
        group.bench_function("contact_jacobians", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::contact_jacobians(&a.0.attitude, &a.1.q))
            })
        });
        group.bench_function("contact_jacobians_dot_v", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::contact_jacobians_dot_v(&a.0, &a.1))
            })
        });
        group.bench_function("centre_of_mass", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::centre_of_mass(&a.0.attitude, &a.1.q))
            })
        });
        group.bench_function("centroidal_momentum_matrix", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::centroidal_momentum_matrix(&a.0.attitude, &a.1.q))
            })
        });
        group.bench_function("contact_forward_dynamics", |b| {
            b.iter(|| {
                let a = next();
                black_box(k::contact_forward_dynamics(&a.0, &a.1, &a.4, &a.6))
            })
        });
        group.finish();
    }};
}

fn per_output(c: &mut Criterion) {
    let spec = |name: &str| leg_codegen::load_vehicle(&leg_tests::spec_path(name)).expect("reads");
    let feet = leg_bench::SOLO_FEET.map(String::from).to_vec();
    let mut opts = leg_codegen::urdf::VehicleOptions::new("base_link", feet);
    (opts.legs.gravity, opts.legs.no_friction) = (leg_tests::vehicle::DYNIBO_GRAVITY, true);
    let solo =
        leg_codegen::urdf::import_vehicle(leg_bench::SOLO_URDF.as_ref(), &opts).expect("imports").vehicle;
    outputs!(c, solo, solo);
    outputs!(c, quadruped_vehicle, spec("quadruped_vehicle.yaml"));
}

criterion_group!(vehicle, benches, per_output);
criterion_main!(vehicle);
