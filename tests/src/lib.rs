//! Shared helpers of the validation harness: the reference leg, seeded random states, the one
//! conversion of a [`State`] into a kernel's typed arguments, and a recorder of the largest
//! residual each test sees (printed with `--nocapture`, so that a closing note can quote them).

use leg_codegen::interface::{OutputGroup, Standard};
use leg_codegen::state::{AttitudeValue, State};
use leg_codegen::validate::oracle;
use leg_codegen::validate::reference::{Chain, Kinematics};
use leg_codegen::validate::sample::{Ranges, random_states};
use leg_codegen::{Base, Spec};
use leg_kernel::{
    BodyMotion, Down, Euler321, EulerAccelerations, EulerRates, GroundForce, GroundForceFoot, JointState,
    Quaternion, RotationMatrix, Scalar,
};
use nalgebra::Vector3;
use std::path::PathBuf;

/// The path of a file under `specs/`.
pub fn spec_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../specs").join(name)
}

/// The leg specs of `specs/` (its vehicle specs left out), sorted.
pub fn leg_spec_paths() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(spec_path(""))
        .expect("specs/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .filter(|p| !leg_codegen::spec::vehicle::is_vehicle(&std::fs::read_to_string(p).expect("readable")))
        .collect();
    paths.sort();
    paths
}

/// The spec `specs/<name>.yaml`.
pub fn spec(name: &str) -> Spec {
    leg_codegen::load_spec(&spec_path(&format!("{name}.yaml"))).unwrap_or_else(|e| panic!("{e}"))
}

/// The project's reference leg, `specs/wright1999.yaml`.
pub fn wright() -> Spec {
    spec("wright1999")
}

/// `n` seeded random states of `chain` on `base`, in the ranges scaled to the leg.
pub fn states(chain: &Chain, base: Base, n: usize, seed: u64) -> Vec<State> {
    random_states(chain, base, &Ranges::for_leg(chain), n, seed)
}

/// `n` seeded random states for the Euler-attitude kernels of the crate.
pub fn samples(chain: &Chain, n: usize, seed: u64) -> Vec<State> {
    states(chain, Base::default(), n, seed)
}

/// An attitude type of the kernel crate, made from the state's value of that form.
pub trait AttitudeInput<T>: Sized + Copy {
    /// The kernel's attitude from the state's (`None` when the state holds another form).
    fn from_value(v: &AttitudeValue) -> Option<Self>;
}

impl<T: Scalar> AttitudeInput<T> for Euler321<T> {
    fn from_value(v: &AttitudeValue) -> Option<Self> {
        v.euler().map(|e| Euler321(e.map(T::from_f64)))
    }
}

impl<T: Scalar> AttitudeInput<T> for Quaternion<T> {
    fn from_value(v: &AttitudeValue) -> Option<Self> {
        let AttitudeValue::Quaternion(q) = v else { return None };
        let [w, x, y, z] = q.map(T::from_f64);
        Some(Quaternion { w, x, y, z })
    }
}

impl<T: Scalar> AttitudeInput<T> for RotationMatrix<T> {
    fn from_value(v: &AttitudeValue) -> Option<Self> {
        let AttitudeValue::Matrix(m) = v else { return None };
        Some(RotationMatrix(m.map(|r| r.map(T::from_f64))))
    }
}

impl<T: Scalar> AttitudeInput<T> for Down<T> {
    fn from_value(v: &AttitudeValue) -> Option<Self> {
        let AttitudeValue::Down(d) = v else { return None };
        Some(Down(d.map(T::from_f64)))
    }
}

/// A fixed base takes no attitude.
impl<T> AttitudeInput<T> for () {
    fn from_value(v: &AttitudeValue) -> Option<Self> {
        matches!(v, AttitudeValue::Fixed).then_some(())
    }
}

/// A state as a kernel takes it: every typed argument a standard output can have.
#[derive(Debug, Clone, Copy)]
pub struct Typed<T, const N: usize, A> {
    /// The joint angles alone.
    pub q: [T; N],
    /// The joint state.
    pub state: JointState<T, N>,
    /// Joint accelerations.
    pub qdd: [T; N],
    /// Joint torques.
    pub tau: [T; N],
    /// The body's attitude.
    pub attitude: A,
    /// The body's attitude and motion.
    pub body: BodyMotion<T, A>,
    /// The ground force, body components.
    pub force: GroundForce<T>,
    /// The ground force, foot-frame components.
    pub force_foot: GroundForceFoot<T>,
    /// Euler-angle rates.
    pub rates: EulerRates<T>,
    /// Euler-angle accelerations.
    pub accelerations: EulerAccelerations<T>,
}

/// `x` as the typed arguments of an `N`-joint kernel in scalar `T` with attitude type `A`.
pub fn typed<T: Scalar, const N: usize, A: AttitudeInput<T>>(x: &State) -> Typed<T, N, A> {
    let c = T::from_f64;
    let n = |v: &[f64]| -> [T; N] { std::array::from_fn(|i| c(v[i])) };
    let v3 = |v: [f64; 3]| v.map(c);
    let attitude = A::from_value(&x.attitude).expect("the state holds the kernel's attitude form");
    let q = n(&x.q);
    Typed {
        q,
        state: JointState { q, qd: n(&x.qd) },
        qdd: n(&x.qdd),
        tau: n(&x.tau),
        attitude,
        body: BodyMotion { attitude, omega0: v3(x.omega0), alpha0: v3(x.alpha0), r0dd: v3(x.r0dd) },
        force: GroundForce(v3(x.fg)),
        force_foot: GroundForceFoot(v3(x.fg_foot)),
        rates: EulerRates(v3(x.euler_d)),
        accelerations: EulerAccelerations(v3(x.euler_dd)),
    }
}

/// Records the largest residual of a test and where it occurred.
#[derive(Debug)]
pub struct Worst {
    name: String,
    tol: f64,
    max: f64,
    at: usize,
    count: usize,
}

impl Worst {
    /// A recorder for a check with tolerance `tol`.
    pub fn new(name: impl Into<String>, tol: f64) -> Self {
        Worst { name: name.into(), tol, max: 0.0, at: 0, count: 0 }
    }

    /// Records one residual (NaN counts as infinitely bad).
    pub fn see(&mut self, residual: f64, at: usize) {
        let r = if residual.is_nan() { f64::INFINITY } else { residual };
        self.count += 1;
        if r > self.max {
            self.max = r;
            self.at = at;
        }
    }

    /// Records the largest |a − b| / scale over two slices.
    pub fn see_all(&mut self, got: &[f64], want: &[f64], scale: f64, at: usize) {
        assert_eq!(got.len(), want.len(), "{}: lengths differ", self.name);
        for (g, w) in got.iter().zip(want) {
            self.see((g - w).abs() / scale, at);
        }
    }

    /// The largest residual so far.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Prints the result; returns whether the largest residual is within the tolerance.
    pub fn report(&self) -> bool {
        eprintln!(
            "{:<52} max residual {:.3e} (tol {:.0e}) over {} values, worst at state {}",
            self.name, self.max, self.tol, self.count, self.at
        );
        self.count > 0 && self.max <= self.tol
    }

    /// Prints the result and fails if the largest residual exceeds the tolerance.
    pub fn assert(&self) {
        let ok = self.report();
        assert!(ok, "{}: residual {:.3e} exceeds {:.0e} at state {}", self.name, self.max, self.tol, self.at);
    }
}

/// The largest absolute entry, at least `floor` (the scale of an output).
pub fn scale(values: &[f64], floor: f64) -> f64 {
    values.iter().fold(floor, |m, v| m.max(v.abs()))
}

/// Link velocities from geometry alone: v_c = Σ_k z_k q̇_k × (c − p_k), ω = Σ_k z_k q̇_k
/// (fixed body). Independent of the Newton–Euler recursion.
fn link_velocities(k: &Kinematics, qd: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    (0..k.coms.len())
        .map(|j| {
            let mut v = Vector3::zeros();
            let mut w = Vector3::zeros();
            for ((axis, joint), rate) in k.axes.iter().zip(&k.joints).zip(qd).take(j + 1) {
                let omega = axis * *rate;
                w += omega;
                v += omega.cross(&(k.coms[j] - joint));
            }
            (v, w)
        })
        .collect()
}

/// Kinetic energy of the chain on a fixed body, from the link velocities and inertias, and of
/// the drives' rotors: a full rotor's ½ I (a·ω_parent + N q̇)² (it spins about a, fixed in the
/// parent), a reflected armature's ½ I_a q̇².
pub fn kinetic_energy(chain: &Chain, q: &[f64], qd: &[f64]) -> f64 {
    let k = chain.kinematics(q);
    let velocities = link_velocities(&k, qd);
    let links: f64 = velocities
        .iter()
        .zip(&chain.links)
        .zip(&k.frames)
        .map(|(((v, w), link), r)| {
            let inertia = r * link.inertia * r.transpose();
            0.5 * link.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w))
        })
        .sum();
    let rotors: f64 = chain
        .links
        .iter()
        .enumerate()
        .filter_map(|(i, l)| Some((i, l.drive.as_ref()?)))
        .map(|(i, d)| match d.rotor {
            Some((inertia, axis)) => {
                let (frame, parent) = match i {
                    0 => (nalgebra::Matrix3::identity(), Vector3::zeros()),
                    _ => (k.frames[i - 1], velocities[i - 1].1),
                };
                let spin = (frame * axis).dot(&parent) + d.gear * qd[i];
                0.5 * inertia * spin * spin
            }
            None => 0.5 * d.armature * qd[i] * qd[i],
        })
        .sum();
    links + rotors
}

/// The state with every input rounded to f32 (and τ, F_G recomputed from the rounded state),
/// so that an f32 kernel is compared with the reference at the inputs it actually saw.
pub fn rounded_to_f32(chain: &Chain, x: &State) -> State {
    let r = |v: f64| f64::from(v as f32);
    let rv = |v: &[f64]| v.iter().map(|&a| r(a)).collect::<Vec<f64>>();
    let mut s = x.clone();
    s.q = rv(&s.q);
    s.qd = rv(&s.qd);
    s.qdd = rv(&s.qdd);
    s.attitude = match s.attitude {
        AttitudeValue::Euler(e) => AttitudeValue::Euler(e.map(r)),
        AttitudeValue::Quaternion(q) => AttitudeValue::Quaternion(q.map(r)),
        AttitudeValue::Matrix(m) => AttitudeValue::Matrix(m.map(|row| row.map(r))),
        AttitudeValue::Down(d) => AttitudeValue::Down(d.map(r)),
        AttitudeValue::Fixed => AttitudeValue::Fixed,
    };
    for v in [&mut s.omega0, &mut s.alpha0, &mut s.r0dd, &mut s.fg, &mut s.euler_d, &mut s.euler_dd] {
        *v = v.map(r);
    }
    let mut y = s.completed(chain);
    y.tau = rv(&y.tau);
    y.fg_foot = y.fg_foot.map(r);
    y
}

/// Edge states: straight leg, folded leg (q3 = ±π), q2 = 0, all rates zero, everything zero,
/// each with the other inputs of a random state (the first `n` joint angles of each pattern).
pub fn edge_samples(chain: &Chain) -> Vec<State> {
    let pi = std::f64::consts::PI;
    let n = chain.dof();
    let base = samples(chain, 1, 77).remove(0);
    let qs: [[f64; 4]; 7] = [
        [0.0, 0.0, 0.0, 0.0],
        [0.3, 0.0, 0.0, 0.0],
        [0.3, 0.5, pi, 0.0],
        [0.3, 0.5, -pi, 0.2],
        [-1.0, 0.0, 1.2, -0.4],
        [pi, pi, pi, pi],
        [0.0, pi / 2.0, -pi / 2.0, 0.0],
    ];
    let mut out = Vec::new();
    for q in qs {
        for rates in [true, false] {
            let mut s = base.clone();
            s.q = (0..n).map(|i| q.get(i).copied().unwrap_or(0.0)).collect();
            if !rates {
                s.qd = vec![0.0; n];
                s.qdd = vec![0.0; n];
                s.omega0 = [0.0; 3];
                s.alpha0 = [0.0; 3];
                s.euler_d = [0.0; 3];
                s.euler_dd = [0.0; 3];
            }
            out.push(s.completed(chain));
        }
    }
    out.push(State::zero(n, Base::default()).completed(chain));
    out
}

/// Values for the spec's declared inputs (the inverse-kinematics pieces), derived from a
/// state so that compiled code and interpreter see the same numbers: `target`,
/// `target_foot_angle`, `signed_reach`, `wrist`, `knee_solution`, `foothold`, `body_position`,
/// in the spec's order.
pub fn declared_inputs(x: &State) -> Vec<Vec<f64>> {
    vec![
        x.fg.iter().map(|f| f / 1000.0).collect(),
        vec![x.q[0]],
        vec![0.1 * x.q[1]],
        vec![0.1 * x.q[2], 0.1 * x.q[3]],
        vec![x.q[2].cos(), x.q[2].sin()],
        x.r0dd.iter().map(|a| a / 10.0).collect(),
        x.omega0.to_vec(),
    ]
}

/// Named outputs of one kernel call, entries flattened row-major.
pub type Outputs = Vec<(&'static str, Vec<f64>)>;

/// A matrix's entries, row-major, as f64.
pub fn flat<T: Copy + Into<f64>, const R: usize, const C: usize>(m: [[T; C]; R]) -> Vec<f64> {
    m.iter().flatten().map(|&v| v.into()).collect()
}

/// An `inverse_dynamics_wrench` result's entries, in its members' order.
pub fn wrench_entries<T: Copy + Into<f64>, const N: usize>(
    w: &leg_kernel::InverseDynamicsWrench<T, N>,
) -> Vec<f64> {
    [vec_of(w.tau), vec_of(w.shoulder_force), vec_of(w.shoulder_torque)].concat()
}

/// A `control_step` result's entries, in its members' order.
pub fn control_entries<T: Copy + Into<f64>, const N: usize>(c: &leg_kernel::ControlStep<T, N>) -> Vec<f64> {
    [vec_of(c.tau), vec_of(c.foot_position), flat(c.foot_jacobian), vec_of(c.foot_jacobian_dot_qd)].concat()
}

/// A vector's entries as f64.
pub fn vec_of<T: Copy + Into<f64>, const N: usize>(v: [T; N]) -> Vec<f64> {
    v.iter().map(|&a| a.into()).collect()
}

/// The paper's outputs that are not standard, so have no reference here: each is checked by
/// its own test (the foot angle, the IK target and the IK pieces, by round trips through the
/// kinematics in tests/kinematics.rs). Any other name that is neither a standard output nor an
/// output group is a failure, not a skip: a typo in a list of outputs would otherwise drop that
/// output from the comparison unseen.
pub const CHECKED_ELSEWHERE: &[&str] =
    &["foot_angle", "ik_target", "ik_azimuth", "ik_wrist", "ik_hip", "ik_reach"];

/// Compares `call` with the reference over `xs`, one recorder per output; outputs named in
/// [`CHECKED_ELSEWHERE`] are left out, and an output that is neither standard nor listed there
/// fails. Each output is held to `tol` or its own tolerance from the interface table, whichever
/// is larger (the reference's finite differences set the floor for the Euler rates).
pub fn against_reference(
    chain: &Chain,
    xs: &[State],
    tol: f64,
    label: &str,
    call: impl Fn(&State) -> Outputs,
) {
    let first = call(&xs[0]);
    // A group's reference is its members' one after the other, held to their largest tolerance.
    let members = |name: &str| -> Option<Vec<&'static Standard>> {
        match (Standard::get(name), OutputGroup::get(name)) {
            (Some(s), _) => Some(vec![s]),
            (None, Some(g)) => Some(g.standards().collect()),
            (None, None) => None,
        }
    };
    let standard: Vec<Option<Vec<&Standard>>> = first.iter().map(|(name, _)| members(name)).collect();
    let unknown: Vec<&str> = first
        .iter()
        .zip(&standard)
        .filter(|((name, _), s)| s.is_none() && !CHECKED_ELSEWHERE.contains(name))
        .map(|((name, _), _)| *name)
        .collect();
    assert!(unknown.is_empty(), "{label}: {unknown:?} are not standard outputs, nor checked elsewhere");
    let mut scales = vec![1e-300f64; first.len()];
    let mut rows = Vec::with_capacity(xs.len());
    for x in xs {
        let got = call(x);
        let mut row = Vec::new();
        for (j, (_, vals)) in got.into_iter().enumerate() {
            let want = match &standard[j] {
                Some(parts) => parts
                    .iter()
                    .flat_map(|s| {
                        oracle::value(chain, s, x).unwrap_or_else(|| panic!("{}: no reference value", s.name))
                    })
                    .collect(),
                None => vals.clone(),
            };
            scales[j] = want.iter().fold(scales[j], |m, v| m.max(v.abs()));
            row.push((vals, want));
        }
        rows.push(row);
    }
    let mut failed = Vec::new();
    for (j, (name, _)) in first.iter().enumerate() {
        let Some(parts) = &standard[j] else { continue };
        let tol = parts.iter().fold(tol, |t, s| t.max(s.tolerance.0));
        let mut w = Worst::new(format!("{label} {name}"), tol);
        if *name == "forward_dynamics" && tol >= 1e-6 {
            // Backward error (tests/kernel.rs): the torques the kernel's q̈ needs, against τ.
            let mut tau_scale = 1.0f64;
            let mut res = Vec::new();
            for (x, row) in xs.iter().zip(&rows) {
                let s = State { qdd: row[j].0.clone(), ..x.clone() };
                tau_scale = x.tau.iter().fold(tau_scale, |m, t| m.max(t.abs()));
                res.push((chain.inverse_dynamics(&s), x.tau.clone()));
            }
            for (k, (need, tau)) in res.iter().enumerate() {
                w.see_all(need, tau, tau_scale, k);
            }
        } else {
            for (k, row) in rows.iter().enumerate() {
                w.see_all(&row[j].0, &row[j].1, scales[j], k);
            }
        }
        if !w.report() {
            failed.push(*name);
        }
    }
    assert!(failed.is_empty(), "{label}: outputs disagreeing with the reference: {failed:?}");
}

/// Seeded random formulas (the same code the build script uses for its kernel).
pub mod vehicle;

pub mod random {
    include!("random_formulas.rs");
}

/// Each joint's `<dynamics damping friction>` as a URDF writes them (0 when absent), read with
/// roxmltree: the independent libraries the imported kernels are compared with have no
/// friction, the import makes it the joint's viscous and Coulomb friction (sign law), so the
/// comparisons add d q̇ + f sign(q̇) to their torques.
pub struct UrdfFriction(Vec<[f64; 2]>);

impl UrdfFriction {
    /// The joints `names` of the URDF at `path`.
    pub fn read(path: &str, names: &[String]) -> UrdfFriction {
        let text = std::fs::read_to_string(path).expect("the URDF");
        let doc = roxmltree::Document::parse(&text).expect("XML");
        let joint = |name: &str| {
            doc.root_element()
                .children()
                .find(|n| n.has_tag_name("joint") && n.attribute("name") == Some(name))
        };
        UrdfFriction(
            names
                .iter()
                .map(|name| {
                    let dynamics =
                        joint(name).and_then(|j| j.children().find(|c| c.has_tag_name("dynamics")));
                    let value = |a: &str| {
                        dynamics
                            .and_then(|d| d.attribute(a))
                            .and_then(|v| v.trim().parse::<f64>().ok())
                            .unwrap_or(0.0)
                    };
                    [value("damping"), value("friction")]
                })
                .collect(),
        )
    }

    /// The friction torques at rates `qd`.
    pub fn at(&self, qd: &[f64]) -> Vec<f64> {
        self.0
            .iter()
            .zip(qd)
            .map(|(&[d, f], &v)| d * v + if v == 0.0 { 0.0 } else { f * v.signum() })
            .collect()
    }
}
