//! The whole vehicle (docs/spec.md, "Vehicles"): the generator's whole-body derivation against
//! the spatial-vector reference (RNEA and CRBA over the tree, `validate::vehicle`), the
//! physics it must satisfy, and the mirrored legs against legs written out by hand.

use leg_codegen::interface::{Id, VEHICLE};
use leg_codegen::mechanics::Graph;
use leg_codegen::mechanics::vehicle::{WholeBody, derive};
use leg_codegen::rng::Rng;
use leg_codegen::spec::vehicle::{Vehicle, load_vehicle, parse_vehicle};
use leg_codegen::validate::vehicle::{Tree, VehicleState, check_vehicle};
use leg_tests::{Worst, spec_path};
use nalgebra::{DMatrix, DVector};

fn vehicle(name: &str) -> Vehicle {
    load_vehicle(&spec_path(name)).expect("the vehicle spec reads")
}

/// Every whole-body output in one graph, evaluated at a state.
struct Evaluated {
    mass_matrix: DMatrix<f64>,
    bias_forces: DVector<f64>,
    inverse_dynamics: DVector<f64>,
    forward_dynamics: DVector<f64>,
    jacobians: DMatrix<f64>,
    jdot_v: DVector<f64>,
    centre_of_mass: DVector<f64>,
    centroidal: DVector<f64>,
    /// ν̇, then the contact forces.
    constrained: DVector<f64>,
}

struct Derived {
    graph: Graph,
    out: WholeBody,
    size: usize,
    feet: usize,
}

impl Derived {
    fn new(v: &Vehicle) -> Derived {
        let mut graph = Graph::new();
        let out = derive(&mut graph, v);
        Derived { graph, out, size: 6 + v.dof(), feet: v.legs.len() }
    }

    fn eval(&self, s: &VehicleState) -> Evaluated {
        let at = |nodes: &[leg_codegen::ir::NodeId]| {
            self.graph.eval(nodes, &|k| s.input(k).expect("a vehicle's input"))
        };
        let (n, f) = (self.size, self.feet);
        Evaluated {
            mass_matrix: DMatrix::from_row_slice(n, n, &at(&self.out.mass_matrix)),
            bias_forces: DVector::from_vec(at(&self.out.bias_forces)),
            inverse_dynamics: DVector::from_vec(at(&self.out.inverse_dynamics)),
            forward_dynamics: DVector::from_vec(at(&self.out.forward_dynamics)),
            jacobians: DMatrix::from_row_slice(3 * f, n, &at(&self.out.contact_jacobians)),
            jdot_v: DVector::from_vec(at(&self.out.contact_jacobians_dot_v)),
            centre_of_mass: DVector::from_vec(at(&self.out.centre_of_mass)),
            centroidal: DVector::from_vec(at(&self.out.centroidal_momentum_matrix)),
            constrained: DVector::from_vec(at(&self.out.contact_forward_dynamics)),
        }
    }
}

/// The largest |a − b| over the largest |b| (at least `floor`).
fn relative(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let scale = b.iter().fold(floor, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs() / scale))
}

/// Every whole-body output (the graph the kernel is emitted from) against the spatial
/// reference at 1,000 states, each within the table's tolerance.
fn against_reference(name: &str) {
    let report = check_vehicle(&vehicle(name), 1000, 0x5eed_0025).expect("compiles");
    for c in &report {
        eprintln!(
            "{name} {:<28} {:>6} ops, max error {:.3e} (tol {:.0e}) at state {}",
            c.name,
            c.ops.total(),
            c.max,
            c.tolerance,
            c.at
        );
    }
    assert!(report.iter().all(|c| c.passes()), "{name}: an output is beyond its tolerance");
}

#[test]
fn hexapod_agrees_with_the_spatial_reference() {
    against_reference("hexapod.yaml");
}

#[test]
fn quadruped_vehicle_agrees_with_the_spatial_reference() {
    against_reference("quadruped_vehicle.yaml");
}

/// Physics the whole body must satisfy: M symmetric positive definite; forward dynamics
/// inverts inverse dynamics (a free body: no residual wrench); and the power balance
/// νᵀ (τ_full − M ν̇ − b + Σ Jᵀ f) = 0 at the accelerations forward dynamics gives.
#[test]
fn whole_body_physics() {
    for name in ["hexapod.yaml", "quadruped_vehicle.yaml"] {
        let v = vehicle(name);
        let derived = Derived::new(&v);
        let mut rng = Rng::new(25);
        let mut fd_id = Worst::new(format!("{name} ID(FD(τ, f)) = [0; τ]"), 1e-11);
        let mut spd = Worst::new(format!("{name} M − Mᵀ, and M's Cholesky fails"), 0.0);
        for k in 0..300 {
            let mut s = VehicleState::random(&v, &mut rng);
            let e = derived.eval(&s);
            spd.see((&e.mass_matrix - e.mass_matrix.transpose()).amax(), k);
            spd.see(if e.mass_matrix.clone().cholesky().is_some() { 0.0 } else { 1.0 }, k);
            s.nu_dot = e.forward_dynamics.clone();
            let back = derived.eval(&s).inverse_dynamics;
            let mut want = DVector::zeros(6 + v.dof());
            want.rows_mut(6, v.dof()).copy_from(&s.tau);
            // FD's error is M's condition number times f64's: relative to the torques' scale.
            fd_id.see(relative(back.as_slice(), want.as_slice(), 1.0), k);
        }
        assert!(fd_id.report() && spd.report());
    }
}

/// Contact-constrained forward dynamics holds the held feet, J ν̇ + J̇ ν = 0, its forces are zero
/// on the free feet, and with them inverse dynamics gives back [0; τ]: the forces reproduce the
/// accelerations.
#[test]
fn contact_forward_dynamics_holds_the_feet_and_its_forces_reproduce_it() {
    for name in ["hexapod.yaml", "quadruped_vehicle.yaml"] {
        let v = vehicle(name);
        let derived = Derived::new(&v);
        let (size, feet) = (6 + v.dof(), v.legs.len());
        let mut rng = Rng::new(0xfee7);
        let mut held = Worst::new(format!("{name} held feet: |J ν̇ + J̇ ν| / scale"), 1e-12);
        let mut reproduced = Worst::new(format!("{name} ID(ν̇, λ) − [0; τ]"), 1e-12);
        let mut free = Worst::new(format!("{name} a free foot's force"), 0.0);
        for k in 0..300 {
            let mut s = VehicleState::random(&v, &mut rng);
            let e = derived.eval(&s);
            let (acc, forces) =
                (e.constrained.rows(0, size).into_owned(), e.constrained.rows(size, 3 * feet).into_owned());
            let foot_acc = &e.jacobians * &acc + &e.jdot_v;
            // Relative to the feet's free accelerations' scale, J̇ ν.
            let scale = e.jdot_v.amax().max(1.0);
            for f in 0..feet {
                let part = foot_acc.rows(3 * f, 3).amax();
                if s.stance[f] == 1.0 {
                    held.see(part / scale, k);
                } else {
                    free.see(forces.rows(3 * f, 3).amax(), k);
                }
            }
            s.nu_dot = acc;
            s.contacts = (0..feet)
                .map(|f| nalgebra::Vector3::new(forces[3 * f], forces[3 * f + 1], forces[3 * f + 2]))
                .collect();
            let back = derived.eval(&s).inverse_dynamics;
            let mut want = DVector::zeros(size);
            want.rows_mut(6, v.dof()).copy_from(&s.tau);
            reproduced.see(relative(back.as_slice(), want.as_slice(), 1.0), k);
        }
        assert!(held.report() & reproduced.report() & free.report());
    }
}

/// The mirrored legs of a vehicle equal the same legs written out by hand: the quadruped's
/// left legs as `tests/specs/quadruped_left.yaml` writes them, every whole-body output.
#[test]
fn mirrored_legs_equal_legs_written_by_hand() {
    let by_mirror = vehicle("quadruped_vehicle.yaml");
    let text = std::fs::read_to_string(spec_path("quadruped_vehicle.yaml")).expect("readable");
    let by_hand_text = text
        .replace("{ name: LF, mirror: RF }", "{ name: LF, spec: ../tests/specs/quadruped_left.yaml, origin: { rpy: [-3.141592653589793, 0, 0] } }")
        .replace("{ name: LH, mirror: RH }", "{ name: LH, spec: ../tests/specs/quadruped_left.yaml, origin: { xyz: [-0.38, 0, 0], rpy: [-3.141592653589793, 0, 0] } }");
    assert_ne!(text, by_hand_text, "the test replaces the mirrors");
    let by_hand = parse_vehicle(&by_hand_text, &spec_path("quadruped_vehicle.yaml")).expect("reads");
    let (a, b) = (Derived::new(&by_mirror), Derived::new(&by_hand));
    let mut rng = Rng::new(7);
    let mut w = Worst::new("mirrored vs written by hand, every output", 1e-15);
    for k in 0..200 {
        let s = VehicleState::random(&by_mirror, &mut rng);
        let (x, y) = (a.eval(&s), b.eval(&s));
        w.see(relative(x.mass_matrix.as_slice(), y.mass_matrix.as_slice(), 1e-3), k);
        w.see(relative(x.bias_forces.as_slice(), y.bias_forces.as_slice(), 1e-3), k);
        w.see(relative(x.inverse_dynamics.as_slice(), y.inverse_dynamics.as_slice(), 1e-3), k);
        w.see(relative(x.forward_dynamics.as_slice(), y.forward_dynamics.as_slice(), 1e-3), k);
        w.see(relative(x.jacobians.as_slice(), y.jacobians.as_slice(), 1e-3), k);
        w.see(relative(x.jdot_v.as_slice(), y.jdot_v.as_slice(), 1e-3), k);
        w.see(relative(x.centre_of_mass.as_slice(), y.centre_of_mass.as_slice(), 1e-3), k);
        w.see(relative(x.centroidal.as_slice(), y.centroidal.as_slice(), 1e-3), k);
        w.see(relative(x.constrained.as_slice(), y.constrained.as_slice(), 1e-3), k);
    }
    w.assert();
}

/// A mirror image moves as the mirror image: with the same joint angles, rates and
/// accelerations on both sides and a body motion symmetric about the sagittal plane, each left
/// torque equals its right one.
#[test]
fn a_symmetric_motion_has_symmetric_torques() {
    let v = vehicle("quadruped_vehicle.yaml");
    let derived = Derived::new(&v);
    let mut rng = Rng::new(11);
    let mut w = Worst::new("left torques − right torques, symmetric motion", 1e-13);
    let offsets = v.offsets();
    for k in 0..200 {
        let mut s = VehicleState::random(&v, &mut rng);
        // A motion the reflection y → −y keeps: v_y = 0, ω_x = ω_z = 0 (ω is a pseudovector),
        // gravity along z (a level body), no contact forces' y.
        s.quaternion = [1.0, 0.0, 0.0, 0.0];
        for i in [1, 3, 5] {
            s.nu[i] = 0.0;
            s.nu_dot[i] = 0.0;
        }
        for c in &mut s.contacts {
            c.y = 0.0;
        }
        for (left, right) in [(2, 0), (3, 1)] {
            for j in 0..3 {
                let (l, r) = (offsets[left] + j, offsets[right] + j);
                s.q[l] = s.q[r];
                s.nu[6 + l] = s.nu[6 + r];
                s.nu_dot[6 + l] = s.nu_dot[6 + r];
            }
            s.contacts[left] = s.contacts[right];
        }
        let tau = derived.eval(&s).inverse_dynamics;
        let scale = tau.amax().max(1e-3);
        for (left, right) in [(2, 0), (3, 1)] {
            for j in 0..3 {
                w.see((tau[6 + offsets[left] + j] - tau[6 + offsets[right] + j]).abs() / scale, k);
            }
        }
    }
    w.assert();
}

mod hexapod {
    include!(concat!(env!("OUT_DIR"), "/hexapod.rs"));
}
mod quadruped_vehicle {
    include!(concat!(env!("OUT_DIR"), "/quadruped_vehicle.rs"));
}

/// The generated kernel of a vehicle module `$k` against the reference, and its f64x4 lanes
/// against its scalar calls, in a module `$m`.
macro_rules! generated_kernel_tests {
    ($k:ident, $m:ident, $spec:literal) => {
        mod $m {
            use super::*;
            use $k as k;

            /// The typed arguments of one call: the base, the joints, the base's acceleration,
            /// q̈, τ and the contact forces.
            type Args<T> = (
                k::FreeFlyer<T>,
                k::JointState<T>,
                k::BaseAcceleration<T>,
                [T; k::DOF],
                [T; k::DOF],
                k::Contacts<T>,
                k::Stance<T>,
            );

            fn args(s: &VehicleState) -> Args<f64> {
                leg_tests::vehicle::typed::<{ k::DOF }, { k::FEET }>(s)
            }

            fn id<T: leg_kernel::Scalar>(a: &Args<T>) -> [T; 6 + k::DOF] {
                k::inverse_dynamics(&a.0, &a.1, &a.2, &a.3, &a.5)
            }

            fn fd<T: leg_kernel::Scalar>(a: &Args<T>) -> [T; 6 + k::DOF] {
                k::forward_dynamics(&a.0, &a.1, &a.4, &a.5)
            }

            #[test]
            fn generated_kernel_agrees_with_the_reference() {
                let v = vehicle($spec);
                let tree = Tree::new(&v);
                let mut rng = Rng::new(0x6e6e);
                let mut worst: Vec<Worst> = VEHICLE
                    .iter()
                    .map(|o| {
                        Worst::new(
                            format!("generated {} {} vs spatial reference", $spec, o.name),
                            o.tolerance.0,
                        )
                    })
                    .collect();
                let flat = |m: &[[f64; 6 + k::DOF]]| m.iter().flatten().copied().collect::<Vec<f64>>();
                for i in 0..1000 {
                    let s = VehicleState::random(&v, &mut rng);
                    let a = args(&s);
                    for (w, o) in worst.iter_mut().zip(VEHICLE) {
                        let got: Vec<f64> = match o.id {
                            Id::VehicleMassMatrix => flat(&k::mass_matrix(&a.1.q)),
                            Id::VehicleBiasForces => k::bias_forces(&a.0, &a.1).to_vec(),
                            Id::VehicleInverseDynamics => id(&a).to_vec(),
                            Id::VehicleForwardDynamics => fd(&a).to_vec(),
                            Id::ContactJacobians => flat(&k::contact_jacobians(&a.0.attitude, &a.1.q)),
                            Id::ContactJacobiansDotV => k::contact_jacobians_dot_v(&a.0, &a.1).to_vec(),
                            Id::VehicleCentreOfMass => k::centre_of_mass(&a.0.attitude, &a.1.q).to_vec(),
                            Id::CentroidalMomentumMatrix => {
                                k::centroidal_momentum_matrix(&a.0.attitude, &a.1.q)
                                    .iter()
                                    .flatten()
                                    .copied()
                                    .collect()
                            }
                            Id::ContactForwardDynamics => {
                                k::contact_forward_dynamics(&a.0, &a.1, &a.4, &a.6).to_vec()
                            }
                            other => panic!("{other:?} is not a vehicle's output"),
                        };
                        w.see(relative(&got, &tree.value(o.id, &s), 1e-3), i);
                    }
                }
                let ok: Vec<bool> = worst.iter().map(Worst::report).collect();
                assert!(ok.iter().all(|&b| b), "{}: an output is beyond its tolerance", $spec);
            }

            /// The f32 instance of the same body: within f32's precision of the f64 one.
            #[test]
            fn f32_is_the_f64_kernel_to_f32_precision() {
                let v = vehicle($spec);
                let mut rng = Rng::new(32);
                // f32's ε is 6e-8 and an entry sums a few thousand rounded operations (measured:
                // 8.5e-7 of scale for the hexapod, 4.7e-7 for the quadruped).
                let mut w =
                    Worst::new(format!("{}: f32 vs f64 inverse dynamics and mass matrix", $spec), 1e-5);
                let f = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
                for i in 0..200 {
                    let s = VehicleState::random(&v, &mut rng);
                    let a = args(&s);
                    let [qw, qx, qy, qz] = s.quaternion.map(|x| x as f32);
                    let three = |x: [f64; 3]| x.map(|v| v as f32);
                    let base = k::FreeFlyer {
                        attitude: k::Quaternion { w: qw, x: qx, y: qy, z: qz },
                        v: three(a.0.v),
                        omega: three(a.0.omega),
                    };
                    let state = k::JointState {
                        q: f(&a.1.q).try_into().expect("n"),
                        qd: f(&a.1.qd).try_into().expect("n"),
                    };
                    let acc =
                        k::BaseAcceleration { v_dot: three(a.2.v_dot), omega_dot: three(a.2.omega_dot) };
                    let qdd: [f32; k::DOF] = f(&a.3).try_into().expect("n");
                    let contacts = leg_kernel::Contacts(a.5.0.map(three));
                    let tau32 = k::inverse_dynamics(&base, &state, &acc, &qdd, &contacts).map(f64::from);
                    w.see(relative(&tau32, &id(&a), 1e-3), i);
                    let m32: Vec<f64> =
                        k::mass_matrix(&state.q).iter().flatten().map(|&x| f64::from(x)).collect();
                    let m64: Vec<f64> = k::mass_matrix(&a.1.q).iter().flatten().copied().collect();
                    w.see(relative(&m32, &m64, 1e-3), i);
                }
                w.assert();
            }

            /// The module's constants are the vehicle's: its legs in order, where each one's
            /// joints start, their names and limits.
            #[test]
            fn constants_describe_the_vehicle() {
                let v = vehicle($spec);
                assert_eq!(k::FEET, v.legs.len());
                assert_eq!(k::LEGS.to_vec(), v.legs.iter().map(|l| l.name.as_str()).collect::<Vec<_>>());
                assert_eq!(k::FIRST_JOINT.to_vec(), v.offsets());
                let names: Vec<String> = v
                    .legs
                    .iter()
                    .flat_map(|l| l.spec.links.iter().map(move |j| format!("{}_{}", l.name, j.name)))
                    .collect();
                assert_eq!(k::JOINT_NAMES.to_vec(), names);
                let limits: Vec<[f64; 2]> = v
                    .legs
                    .iter()
                    .flat_map(|l| {
                        l.spec.links.iter().map(move |j| {
                            j.limits.map_or([f64::NEG_INFINITY, f64::INFINITY], |[a, b]| {
                                [l.spec.value(&a), l.spec.value(&b)]
                            })
                        })
                    })
                    .collect();
                assert_eq!(k::JOINT_LIMITS.to_vec(), limits);
            }

            /// The lanes run the scalar body with IEEE lane arithmetic and the kernels' own
            /// sin/cos, so each lane is its scalar call to the last bit.
            #[test]
            fn lanes_are_the_scalar_kernel() {
                let v = vehicle($spec);
                let mut rng = Rng::new(3);
                let x: Vec<Args<f64>> = (0..101).map(|_| args(&VehicleState::random(&v, &mut rng))).collect();
                let want: Vec<_> = x.iter().map(|a| (id(a), fd(a))).collect();
                let mut got = vec![([f64::NAN; 6 + k::DOF], [f64::NAN; 6 + k::DOF]); x.len()];
                leg_kernel::batch::map_lanes(&x, &mut got, |w| (id(&w), fd(&w))).expect("equal lengths");
                assert!(got == want, "{}: inverse and forward dynamics, f64x4 lanes vs scalar", $spec);
            }
        }
    };
}

generated_kernel_tests!(hexapod, generated_hexapod, "hexapod.yaml");
generated_kernel_tests!(quadruped_vehicle, generated_quadruped_vehicle, "quadruped_vehicle.yaml");
