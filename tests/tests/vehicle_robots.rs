//! Real quadrupeds as vehicles: each URDF imported whole (`import --vehicle`), its spec read
//! back, `check` passed, and its whole-body outputs (the interpreter of the very graph the kernel
//! is emitted from) compared at 1,000 states with dynibo's floating robot reading the same URDF
//! itself (its own XML reader, its own fixed-joint handling, ABA for forward dynamics).
//!
//! dynibo's generalized coordinates are the root's world-frame angular then linear velocity
//! (classical, at the root's origin) and its joints in its own order; the kernels' are
//! Pinocchio's free-flyer ν = [v, ω] in body components, then the legs' joints. With R the
//! body's rotation and P the joints' permutation, ν_dynibo = T ν for T = [[0, R, 0], [R, 0, 0],
//! [0, 0, P]], so M = Tᵀ M_dynibo T and the inverse dynamics Tᵀ τ_dynibo; dynibo's base
//! acceleration is [R ω̇, R (v̇ + ω × v)]. Gravity is dynibo's, 9.80665 m/s² along −z.
//! Friction is left out of the import (`no_friction`): dynibo has none. Tolerance 1e-12 of each
//! state's largest reference value, and for forward dynamics also times max(1, cond(M)/1e4),
//! as `check` holds solves with the mass matrix.

use dynibo::{BaseState, Frame, RobotModel, Twist, Wrench};
use leg_codegen::rng::Rng;
use leg_codegen::urdf::{VehicleOptions, import_vehicle};
use leg_codegen::validate::vehicle::{VehicleState, check_vehicle};
use leg_tests::Worst;
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};

/// The URDF under tests/urdf/, its base and its feet.
const ROBOTS: &[(&str, &str, &[&str])] = &[
    ("solo12.urdf", "base_link", &["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]),
    ("go2.urdf", "base", &["FL_foot", "FR_foot", "RL_foot", "RR_foot"]),
    ("hyq_no_sensors.urdf", "base_link", &["lf_foot", "rf_foot", "lh_foot", "rh_foot"]),
    ("laikago.urdf", "trunk", &["FR_foot", "FL_foot", "RR_foot", "RL_foot"]),
];

fn path(urdf: &str) -> String {
    format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR"))
}

/// The URDF without `<visual>` and `<collision>` (geometry, whose meshes dynibo need not
/// find), written to a temporary file for dynibo.
fn for_dynibo(urdf: &str) -> String {
    let text = std::fs::read_to_string(path(urdf)).expect("the URDF");
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let mut drop: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("visual") || n.has_tag_name("collision"))
        .map(|n| n.range())
        .collect();
    drop.sort_by_key(|r| r.start);
    let (mut kept, mut from) = (String::new(), 0);
    for r in drop {
        if r.start >= from {
            kept.push_str(&text[from..r.start]);
            from = r.end;
        }
    }
    kept.push_str(&text[from..]);
    let out = std::env::temp_dir().join(format!("leg-vehicle-{}-{urdf}", std::process::id()));
    std::fs::write(&out, kept).expect("temp dir");
    out.to_string_lossy().into_owned()
}

fn one(urdf: &str, base: &str, feet: &[&str]) -> Vec<Worst> {
    let mut opts = VehicleOptions::new(base, feet.iter().map(|f| f.to_string()).collect());
    (opts.legs.gravity, opts.legs.no_friction) = ([0.0, 0.0, -9.80665], true);
    let imported = import_vehicle(path(urdf).as_ref(), &opts).unwrap_or_else(|e| panic!("{urdf}: {e}"));
    let v = &imported.vehicle;
    let report = check_vehicle(v, 100, 3).expect("compiles");
    assert!(report.iter().all(|c| c.passes()), "{urdf}: check fails: {report:?}");
    let model = leg_codegen::compile_vehicle(v).expect("compiles");
    let out = |name: &str| model.outputs.iter().find(|o| o.name == name).expect("an output");
    let (m_o, id_o, fd_o) = (out("mass_matrix"), out("inverse_dynamics"), out("forward_dynamics"));
    let mut robot = RobotModel::from_urdf(for_dynibo(urdf))
        .and_then(|m| m.floating_robot())
        .unwrap_or_else(|e| panic!("{urdf}: dynibo reads it: {e}"));
    let dm = robot.model();
    let g = robot.generalized_count();
    let n = v.dof();
    assert_eq!(g, 6 + n, "{urdf}: dynibo has the vehicle's joints");
    // The vehicle's joints in dynibo's generalized vector, by name.
    let joints: Vec<&str> =
        v.legs.iter().flat_map(|l| l.spec.links.iter().map(|k| k.name.as_str())).collect();
    let idx: Vec<usize> = joints
        .iter()
        .map(|j| (0..n).find(|&i| dm.joint_name(i).is_ok_and(|d| d == *j)).expect("dynibo has the joint") + 6)
        .collect();
    let foot_ids: Vec<_> = feet.iter().map(|f| dm.link_id(f).expect("dynibo has the foot")).collect();
    let mut loads = dm.load_buffer();
    let mut rng = Rng::new(0x0025_d1b0);
    let mut w = [
        Worst::new(format!("{urdf}: whole-body M vs dynibo"), 1e-12),
        Worst::new(format!("{urdf}: inverse dynamics (contact forces) vs dynibo RNEA"), 1e-12),
        Worst::new(format!("{urdf}: forward dynamics (contact forces) vs dynibo ABA"), 1e-12),
    ];
    for k in 0..1000 {
        let s = VehicleState::random(v, &mut rng);
        let [qw, qx, qy, qz] = s.quaternion;
        let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz));
        let r: Matrix3<f64> = rot.to_rotation_matrix().into_inner();
        // T: ν (ours) → ν (dynibo's).
        let mut t = DMatrix::<f64>::zeros(g, g);
        t.view_mut((0, 3), (3, 3)).copy_from(&r);
        t.view_mut((3, 0), (3, 3)).copy_from(&r);
        for (i, &j) in idx.iter().enumerate() {
            t[(j, 6 + i)] = 1.0;
        }
        let joint_vector = |x: &[f64]| {
            let mut all = vec![0.0; n];
            for (i, &j) in idx.iter().enumerate() {
                all[j - 6] = x[i];
            }
            all
        };
        let three = |x: &DVector<f64>, at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        let (vb, wb, vdb, wdb) = (three(&s.nu, 0), three(&s.nu, 3), three(&s.nu_dot, 0), three(&s.nu_dot, 3));
        let frame = Frame::from_parts(nalgebra::Translation3::new(0.3, -0.2, 0.5), rot);
        let base =
            BaseState::new(frame, Twist::new(r * wb, r * vb), Twist::new(r * wdb, r * (vdb + wb.cross(&vb))))
                .expect("a base state");
        let q = joint_vector(s.q.as_slice());
        let qd = joint_vector(&s.nu.as_slice()[6..]);
        let qdd = joint_vector(&s.nu_dot.as_slice()[6..]);
        for (f, &id) in s.contacts.iter().zip(&foot_ids) {
            let foot = robot.forward_kinematics(&base, &q, id).expect("forward kinematics");
            // dynibo takes the load the link resists with, in its own frame.
            loads
                .set(id, Wrench { torque: Vector3::zeros(), force: foot.rotation.inverse() * -f })
                .expect("a load");
        }
        let (mut md, mut tau_d, mut acc_d) = (vec![0.0; g * g], vec![0.0; g], vec![0.0; g]);
        robot.mass_matrix(&base, &q, &mut md).expect("crba");
        robot.inverse_dynamics(&base, &q, &qd, &qdd, loads.as_slice(), &mut tau_d).expect("rnea");
        let mut forces = vec![0.0; g];
        for (i, &j) in idx.iter().enumerate() {
            forces[j] = s.tau[i];
        }
        robot.forward_dynamics(&base, &q, &qd, &forces, loads.as_slice(), &mut acc_d).expect("aba");
        let md = DMatrix::from_column_slice(g, g, &md);
        let want_m = t.transpose() * &md * &t;
        let want_tau = t.transpose() * DVector::from_vec(tau_d);
        // ν̇ (ours) from dynibo's: ω̇ = Rᵀ ω̇_w, v̇ = Rᵀ a_w − ω × v, q̈ by name.
        let acc_d = DVector::from_vec(acc_d);
        let (wd_w, a_w) = (three(&acc_d, 0), three(&acc_d, 3));
        let (wd, vd) = (r.transpose() * wd_w, r.transpose() * a_w - wb.cross(&vb));
        let mut want_acc = vec![vd.x, vd.y, vd.z, wd.x, wd.y, wd.z];
        want_acc.extend(idx.iter().map(|&j| acc_d[j]));
        let eig = want_m.clone().symmetric_eigen().eigenvalues;
        let conditioning = (eig.max() / eig.min() / 1e4).max(1.0);
        let eval = |o: &leg_codegen::lower::Output| {
            model.graph.eval(&o.value.nodes, &|key| s.input(key).expect("a vehicle's input"))
        };
        let scale = |x: &[f64]| x.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        let want_m: Vec<f64> = want_m.transpose().as_slice().to_vec();
        w[0].see_all(&eval(m_o), &want_m, scale(&want_m), k);
        w[1].see_all(&eval(id_o), want_tau.as_slice(), scale(want_tau.as_slice()), k);
        w[2].see_all(&eval(fd_o), &want_acc, scale(&want_acc) * conditioning, k);
    }
    w.into_iter().collect()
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
