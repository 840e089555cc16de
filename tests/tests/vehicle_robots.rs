//! Real quadrupeds as vehicles: each URDF imported whole (`import --vehicle`), its spec read
//! back, `check` passed, and its whole-body outputs (the interpreter of the very graph the kernel
//! is emitted from) compared at 1,000 states with dynibo's floating robot reading the same URDF
//! itself (its own XML reader, its own fixed-joint handling, ABA for forward dynamics).
//!
//! The coordinates are converted as `leg_tests::vehicle` says; gravity is dynibo's, 9.80665
//! m/s² along −z. Friction is left out of the import (`no_friction`): dynibo has none. Tolerance 1e-12 of each
//! state's largest reference value, and for forward dynamics also times max(1, cond(M)/1e4),
//! as `check` holds solves with the mass matrix.

use leg_codegen::Vehicle;
use leg_codegen::rng::Rng;
use leg_codegen::urdf::{VehicleOptions, import_vehicle};
use leg_codegen::validate::vehicle::{VehicleState, check_vehicle};
use leg_tests::Worst;
use leg_tests::vehicle::{DYNIBO_GRAVITY, DyniboVehicle, urdf_of};

/// The URDF under tests/urdf/, its base and its feet.
const ROBOTS: &[(&str, &str, &[&str])] = &[
    ("solo12.urdf", "base_link", &["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]),
    ("go2.urdf", "base", &["FL_foot", "FR_foot", "RL_foot", "RR_foot"]),
    ("hyq_no_sensors.urdf", "base_link", &["lf_foot", "rf_foot", "lh_foot", "rh_foot"]),
    ("laikago.urdf", "trunk", &["FR_foot", "FL_foot", "RR_foot", "RL_foot"]),
];

fn one(urdf: &str, base: &str, feet: &[&str]) -> Vec<Worst> {
    let path = format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR"));
    let mut opts = VehicleOptions::new(base, feet.iter().map(|f| f.to_string()).collect());
    (opts.legs.gravity, opts.legs.no_friction) = (DYNIBO_GRAVITY, true);
    let imported = import_vehicle(path.as_ref(), &opts).unwrap_or_else(|e| panic!("{urdf}: {e}"));
    let v = &imported.vehicle;
    let report = check_vehicle(v, 100, 3).expect("compiles");
    assert!(report.iter().all(|c| c.passes()), "{urdf}: check fails: {report:?}");
    compare(urdf, v, &mut DyniboVehicle::new(&path, v, feet))
}

/// The whole-body mass matrix, inverse dynamics and forward dynamics of `v` against dynibo's.
fn compare(label: &str, v: &Vehicle, peer: &mut DyniboVehicle) -> Vec<Worst> {
    let model = leg_codegen::compile_vehicle(v).expect("compiles");
    let out = |name: &str| model.outputs.iter().find(|o| o.name == name).expect("an output");
    let (m_o, id_o, fd_o) = (out("mass_matrix"), out("inverse_dynamics"), out("forward_dynamics"));
    let mut rng = Rng::new(0x0025_d1b0);
    let mut w = [
        Worst::new(format!("{label}: whole-body M vs dynibo"), 1e-12),
        Worst::new(format!("{label}: inverse dynamics (contact forces) vs dynibo RNEA"), 1e-12),
        Worst::new(format!("{label}: forward dynamics (contact forces) vs dynibo ABA"), 1e-12),
    ];
    for k in 0..1000 {
        let s = VehicleState::random(v, &mut rng);
        let d = peer.state(&s);
        let want_m = peer.mass_matrix(&d);
        let want_tau = peer.inverse_dynamics(&s, &d);
        let want_acc = peer.forward_dynamics(&s, &d);
        let eig = want_m.clone().symmetric_eigen().eigenvalues;
        let conditioning = (eig.max() / eig.min() / 1e4).max(1.0);
        let eval = |o: &leg_codegen::lower::Output| {
            model.graph.eval(&o.value.nodes, &|key| s.input(key).expect("a vehicle's input"))
        };
        let scale = |x: &[f64]| x.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        let want_m: Vec<f64> = want_m.transpose().as_slice().to_vec();
        w[0].see_all(&eval(m_o), &want_m, scale(&want_m), k);
        w[1].see_all(&eval(id_o), want_tau.as_slice(), scale(want_tau.as_slice()), k);
        w[2].see_all(&eval(fd_o), want_acc.as_slice(), scale(want_acc.as_slice()) * conditioning, k);
    }
    w.into_iter().collect()
}

/// The spec vehicles (the hexapod of the paper's legs, the quadruped vehicle), written as URDFs
/// (`leg_tests::vehicle::urdf_of`) for dynibo to read on its own, with dynibo's gravity.
#[test]
fn spec_vehicles_match_dynibo_reading_them_as_urdfs() {
    let mut failed = Vec::new();
    for name in ["hexapod.yaml", "quadruped_vehicle.yaml"] {
        let mut v = leg_codegen::load_vehicle(&leg_tests::spec_path(name)).expect("reads");
        v.gravity = DYNIBO_GRAVITY;
        let (text, joints, feet) = urdf_of(&v);
        let path = std::env::temp_dir().join(format!("leg-vehicle-{}-{name}.urdf", std::process::id()));
        std::fs::write(&path, text).expect("temp dir");
        let feet: Vec<&str> = feet.iter().map(String::as_str).collect();
        let mut peer = DyniboVehicle::named(&path.to_string_lossy(), &joints, &feet);
        for worst in compare(name, &v, &mut peer) {
            if !worst.report() {
                failed.push(format!("{worst:?}"));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn real_quadrupeds_import_check_and_match_dynibo() {
    let mut failed = Vec::new();
    for (urdf, base, feet) in ROBOTS {
        for worst in one(urdf, base, feet) {
            if !worst.report() {
                failed.push(format!("{worst:?}"));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
