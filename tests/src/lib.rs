//! Shared helpers of the validation harness: the reference leg, seeded random states, and a
//! recorder of the largest residual each test sees (printed with `--nocapture`, so that a
//! closing note can quote them).

use leg_codegen::Spec;
use leg_codegen::check::{self, Rng, Sample, reference_value};
use leg_codegen::reference::{Chain, Kinematics};
use nalgebra::Vector3;
use std::path::PathBuf;

/// The path of a file under `specs/`.
pub fn spec_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../specs").join(name)
}

/// The project's reference leg, `specs/wright1999.yaml`.
pub fn wright() -> Spec {
    leg_codegen::load_spec(&spec_path("wright1999.yaml")).expect("the reference spec loads")
}

/// `n` seeded random samples over the kernel issue's ranges.
pub fn samples(chain: &Chain, n: usize, seed: u64) -> Vec<Sample> {
    let mut rng = Rng::new(seed);
    (0..n).map(|_| check::random_sample(chain, &mut rng)).collect()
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

/// Kinetic energy of the chain on a fixed body, from the link velocities and inertias.
pub fn kinetic_energy(chain: &Chain, q: &[f64], qd: &[f64]) -> f64 {
    let k = chain.kinematics(q);
    link_velocities(&k, qd)
        .iter()
        .zip(&chain.links)
        .zip(&k.frames)
        .map(|(((v, w), link), r)| {
            let inertia = r * link.inertia * r.transpose();
            0.5 * link.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w))
        })
        .sum()
}

/// The sample with every input rounded to f32 (and τ, F_G recomputed from the rounded state),
/// so that an f32 kernel is compared with the reference at the inputs it actually saw.
pub fn rounded_to_f32(chain: &Chain, x: &Sample) -> Sample {
    let r = |v: f64| f64::from(v as f32);
    let rv = |v: &[f64]| v.iter().map(|&a| r(a)).collect::<Vec<f64>>();
    let r3 = |v: Vector3<f64>| v.map(r);
    let mut s = x.state.clone();
    s.q = rv(&s.q);
    s.qd = rv(&s.qd);
    s.qdd = rv(&s.qdd);
    s.euler = s.euler.map(r);
    s.omega0 = r3(s.omega0);
    s.alpha0 = r3(s.alpha0);
    s.r0dd = r3(s.r0dd);
    s.fg = r3(s.fg);
    let mut y = check::complete(chain, s, x.euler_d.map(r), x.euler_dd.map(r));
    y.tau = rv(&y.tau);
    y.fg_foot = r3(y.fg_foot);
    y
}

/// Edge states: straight leg, folded leg (q3 = ±π), q2 = 0, all rates zero, everything zero,
/// each with the other inputs of a random sample.
pub fn edge_samples(chain: &Chain) -> Vec<Sample> {
    let pi = std::f64::consts::PI;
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
            let mut s = base.state.clone();
            s.q = q.to_vec();
            if !rates {
                s.qd = vec![0.0; 4];
                s.qdd = vec![0.0; 4];
                s.omega0 = Vector3::zeros();
                s.alpha0 = Vector3::zeros();
            }
            let (ed, edd) = if rates { (base.euler_d, base.euler_dd) } else { ([0.0; 3], [0.0; 3]) };
            out.push(check::complete(chain, s, ed, edd));
        }
    }
    let mut zero = leg_codegen::reference::State::zero(4);
    zero.euler = [0.0; 3];
    out.push(check::complete(chain, zero, [0.0; 3], [0.0; 3]));
    out
}

/// Values for the spec's declared inputs (the inverse-kinematics pieces), derived from a
/// sample so that compiled code and interpreter see the same numbers: `target`,
/// `target_foot_angle`, `reach`, `wrist`, `knee`, in the spec's order.
pub fn declared_inputs(x: &Sample) -> [Vec<f64>; 5] {
    let s = &x.state;
    [
        s.fg.iter().map(|f| f / 1000.0).collect(),
        vec![s.q[0]],
        vec![0.1 * s.q[1]],
        vec![0.1 * s.q[2], 0.1 * s.q[3]],
        vec![s.q[2].cos(), s.q[2].sin()],
    ]
}

/// Named outputs of one kernel call, entries flattened row-major.
pub type Outputs = Vec<(&'static str, Vec<f64>)>;

/// A matrix's entries, row-major, as f64.
pub fn flat<T: Copy + Into<f64>, const R: usize, const C: usize>(m: [[T; C]; R]) -> Vec<f64> {
    m.iter().flatten().map(|&v| v.into()).collect()
}

/// A vector's entries as f64.
pub fn vec_of<T: Copy + Into<f64>, const N: usize>(v: [T; N]) -> Vec<f64> {
    v.iter().map(|&a| a.into()).collect()
}

/// Outputs the reference does not know: the foot angle is q2 + q3 + q4 by definition, and the
/// inverse-kinematics pieces are checked by round trips in `tests/kinematics.rs`.
pub const NO_REFERENCE: &[&str] = &["foot_angle", "ik_azimuth", "ik_wrist", "ik_hip", "ik_reach"];

/// Compares `call` with the reference over `xs`, one recorder per output.
pub fn against_reference(
    spec: &Spec,
    chain: &Chain,
    xs: &[Sample],
    tol: f64,
    label: &str,
    call: impl Fn(&Sample) -> Outputs,
) {
    let first = call(&xs[0]);
    let mut scales = vec![1e-300f64; first.len()];
    let mut rows = Vec::with_capacity(xs.len());
    for x in xs {
        let got = call(x);
        let mut row = Vec::new();
        for (j, (name, vals)) in got.into_iter().enumerate() {
            let want = match reference_value(spec, chain, name, x) {
                Some(w) => w,
                None if NO_REFERENCE.contains(&name) => vals.clone(),
                None => panic!("no reference for {name}"),
            };
            scales[j] = want.iter().fold(scales[j], |m, v| m.max(v.abs()));
            row.push((name, vals, want));
        }
        rows.push(row);
    }
    let mut failed = Vec::new();
    for j in 0..first.len() {
        let name = first[j].0;
        if NO_REFERENCE.contains(&name) {
            continue;
        }
        // The reference's finite differences set the floor for the Euler-rate outputs.
        let tol = tol.max(leg_codegen::check::tolerance(name).0);
        let mut w = Worst::new(format!("{label} {name}"), tol);
        if name == "forward_dynamics" && tol >= 1e-6 {
            // Backward error (see the module doc): the torques the kernel's q̈ needs, against τ.
            let mut tau_scale = 1.0f64;
            let mut res = Vec::new();
            for (x, row) in xs.iter().zip(&rows) {
                let s = leg_codegen::reference::State { qdd: row[j].1.clone(), ..x.state.clone() };
                let need = chain.rnea(&s).tau;
                tau_scale = x.tau.iter().fold(tau_scale, |m, t| m.max(t.abs()));
                res.push((need, x.tau.clone()));
            }
            for (k, (need, tau)) in res.iter().enumerate() {
                w.see_all(need, tau, tau_scale, k);
            }
        } else {
            for (k, row) in rows.iter().enumerate() {
                w.see_all(&row[j].1, &row[j].2, scales[j], k);
            }
        }
        if !w.report() {
            failed.push(name);
        }
    }
    assert!(failed.is_empty(), "{label}: outputs disagreeing with the reference: {failed:?}");
}

/// Seeded random formulas (the same code the build script uses for its kernel).
pub mod random {
    include!("random_formulas.rs");
}
