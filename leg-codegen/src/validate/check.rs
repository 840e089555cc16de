//! `check`: every formula output of a spec against the numeric reference, at random states.
//!
//! Outputs are matched to the reference by their standard names (docs/spec.md lists them, with
//! the sign conventions); an output with another name is evaluated but has no reference.

use crate::ir::{Group, InputKey};
use crate::lower::{Form, Model, Params};
use crate::validate::reference::{self, Chain, State};
use crate::{Error, Spec};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A deterministic random number generator (SplitMix64), so every run sees the same states.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// A uniform number in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform number in [-r, r].
    pub fn sym(&mut self, r: f64) -> f64 {
        (2.0 * self.unit() - 1.0) * r
    }

    /// A vector with entries uniform in [-r, r].
    pub fn vec3(&mut self, r: f64) -> Vector3<f64> {
        Vector3::new(self.sym(r), self.sym(r), self.sym(r))
    }
}

/// Everything a kernel function can take, for one evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The mechanical state and inputs.
    pub state: State,
    /// Joint torques (for forward dynamics): those of the reference at `state`, so that forward
    /// dynamics must give back `state.qdd`.
    pub tau: Vec<f64>,
    /// The ground force in foot-frame components (the same force as `state.fg`).
    pub fg_foot: Vector3<f64>,
    /// Euler-angle rates.
    pub euler_d: [f64; 3],
    /// Euler-angle accelerations.
    pub euler_dd: [f64; 3],
}

/// The ranges of random states (the kernel issue's): angles over the whole circle, joint rates
/// up to 20 rad/s, body rates up to 5 rad/s, body accelerations up to 50 m/s² and 100 rad/s²,
/// ground forces up to 500 N. Pitch stays within ±1.4 rad, away from the Euler singularity.
pub fn random_sample(chain: &Chain, rng: &mut Rng) -> Sample {
    let n = chain.dof();
    let pi = std::f64::consts::PI;
    let mut s = State::zero(n);
    s.q = (0..n).map(|_| rng.sym(pi)).collect();
    s.qd = (0..n).map(|_| rng.sym(20.0)).collect();
    s.qdd = (0..n).map(|_| rng.sym(100.0)).collect();
    s.euler = [rng.sym(pi), rng.sym(1.4), rng.sym(pi)];
    s.omega0 = rng.vec3(5.0);
    s.alpha0 = rng.vec3(100.0);
    s.r0dd = rng.vec3(50.0);
    s.fg = rng.vec3(500.0);
    let euler_d = [rng.sym(5.0), rng.sym(5.0), rng.sym(5.0)];
    let euler_dd = [rng.sym(100.0), rng.sym(100.0), rng.sym(100.0)];
    complete(chain, s, euler_d, euler_dd)
}

/// A sample from a state: τ from the reference, F_G in foot components.
pub fn complete(chain: &Chain, state: State, euler_d: [f64; 3], euler_dd: [f64; 3]) -> Sample {
    let tau = chain.rnea(&state).tau;
    let foot = chain.kinematics(&state.q).frames.last().copied().unwrap_or_else(Matrix3::identity);
    let fg_foot = foot.transpose() * state.fg;
    Sample { state, tau, fg_foot, euler_d, euler_dd }
}

impl Sample {
    /// The value of one kernel input; `None` for a spec-declared input.
    pub fn input(&self, key: InputKey) -> Option<f64> {
        let InputKey::State(group, i) = key else {
            return None;
        };
        let i = i as usize;
        let s = &self.state;
        Some(match group {
            Group::Q => s.q[i],
            Group::Qd => s.qd[i],
            Group::Qdd => s.qdd[i],
            Group::Tau => self.tau[i],
            Group::Euler => s.euler[i],
            Group::EulerD => self.euler_d[i],
            Group::EulerDd => self.euler_dd[i],
            Group::Omega0 => s.omega0[i],
            Group::Alpha0 => s.alpha0[i],
            Group::R0dd => s.r0dd[i],
            Group::Fg => s.fg[i],
            Group::FgFoot => self.fg_foot[i],
            // A sample holds the mechanical state only; declared inputs have no value here.
            Group::Custom(_) => return None,
        })
    }
}

/// The ten products of joint rates of B's velocity vector for a 4-joint leg, and in general
/// all q̇_a q̇_b with a ≤ b in row-major order: (q̇1², q̇1q̇2, …, q̇1q̇n, q̇2², …, q̇n²).
pub fn velocity_products(qd: &[f64]) -> Vec<f64> {
    let n = qd.len();
    (0..n).flat_map(|a| (a..n).map(move |b| qd[a] * qd[b])).collect()
}

/// ω0 from Euler angles and rates, by differentiating A01 numerically: Ȧ01 = −[ω0]× A01.
fn omega_numeric(euler: [f64; 3], rates: [f64; 3], h: f64) -> Vector3<f64> {
    let at = |t: f64| reference::body_rotation([0, 1, 2].map(|k| euler[k] + rates[k] * t));
    let adot = (at(h) - at(-h)) / (2.0 * h);
    let w = -adot * at(0.0).transpose();
    Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)])
}

/// The reference value of a standard output, flattened row-major; `None` if the name is not a
/// standard one.
pub fn reference_value(spec: &Spec, chain: &Chain, name: &str, x: &Sample) -> Option<Vec<f64>> {
    let s = &x.state;
    let n = chain.dof();
    let flat = |m: &DMatrix<f64>| -> Vec<f64> {
        (0..m.nrows()).flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)])).collect()
    };
    let neg = |v: Vec<f64>| -> Vec<f64> { v.into_iter().map(|a| -a).collect() };
    let kin = chain.kinematics(&s.q);
    let foot = kin.frames.last().copied().unwrap_or_else(Matrix3::identity);
    Some(match name {
        "mass_matrix" => flat(&chain.mass_matrix(&s.q)),
        "velocity_terms" => chain.velocity_terms(&s.q, &s.qd),
        "velocity_products" => velocity_products(&s.qd),
        "velocity_matrix" => {
            // Polarisation of the quadratic velocity terms V(q̇): the coefficient of q̇a² is
            // V(e_a), that of q̇a q̇b (a < b) is V(e_a + e_b) − V(e_a) − V(e_b).
            let terms = |a: usize, b: Option<usize>| {
                let mut v = vec![0.0; n];
                v[a] = 1.0;
                if let Some(b) = b {
                    v[b] = 1.0;
                }
                chain.velocity_terms(&s.q, &v)
            };
            let single: Vec<Vec<f64>> = (0..n).map(|a| terms(a, None)).collect();
            let mut m = DMatrix::zeros(n, n * (n + 1) / 2);
            let mut col = 0;
            for a in 0..n {
                for b in a..n {
                    let c: Vec<f64> = if a == b {
                        single[a].clone()
                    } else {
                        let both = terms(a, Some(b));
                        (0..n).map(|i| both[i] - single[a][i] - single[b][i]).collect()
                    };
                    m.set_column(col, &DVector::from(c));
                    col += 1;
                }
            }
            flat(&m)
        }
        "gravity_terms" => chain.gravity_terms(&s.q, s.euler),
        "gravity_direction" => {
            let e = reference::down(s.euler);
            let f1 = kin.frames[0];
            vec![e.dot(&f1.column(2)), e.dot(&f1.column(0)), e.dot(&f1.column(1))]
        }
        "gravity_matrix" => {
            let f1 = kin.frames[0];
            let mut m = DMatrix::zeros(n, 3);
            for (k, col) in [2, 0, 1].into_iter().enumerate() {
                let tau = chain
                    .rnea_with_gravity(&State { q: s.q.clone(), ..State::zero(n) }, f1.column(col).into())
                    .tau;
                m.set_column(k, &DVector::from(tau));
            }
            flat(&m)
        }
        "ground_force_map" => {
            let mut m = DMatrix::zeros(n, 3);
            for k in 0..3 {
                let f = foot * Vector3::ith(k, 1.0);
                m.set_column(k, &DVector::from(neg(chain.ground_torques(&s.q, f))));
            }
            flat(&m)
        }
        "ground_torques" => neg(chain.ground_torques(&s.q, foot * x.fg_foot)),
        "ground_torques_body" => neg(chain.ground_torques(&s.q, s.fg)),
        "body_motion_terms" => neg(chain.body_motion_torques(s)),
        "inverse_dynamics" => chain.rnea(s).tau,
        "forward_dynamics" => {
            // Solve H q̈ = τ − (the torques at q̈ = 0) with the sample's τ, whatever its rounding.
            let bias = chain.rnea(&State { qdd: vec![0.0; n], ..s.clone() }).tau;
            let rhs = DVector::from_iterator(n, x.tau.iter().zip(&bias).map(|(t, b)| t - b));
            chain.mass_matrix(&s.q).cholesky()?.solve(&rhs).as_slice().to_vec()
        }
        "mass_matrix_pivots" => {
            // D of H = L D Lᵀ, numerically.
            let h = chain.mass_matrix(&s.q);
            let mut l = DMatrix::<f64>::identity(n, n);
            let mut d = vec![0.0; n];
            for j in 0..n {
                d[j] = h[(j, j)] - (0..j).map(|k| l[(j, k)] * l[(j, k)] * d[k]).sum::<f64>();
                for i in j + 1..n {
                    l[(i, j)] =
                        (h[(i, j)] - (0..j).map(|k| l[(i, k)] * l[(j, k)] * d[k]).sum::<f64>()) / d[j];
                }
            }
            d
        }
        "shoulder_force" => chain.rnea(s).shoulder_force.as_slice().to_vec(),
        "shoulder_torque" => chain.rnea(s).shoulder_torque.as_slice().to_vec(),
        "foot_position" => (kin.tip - chain.shoulder).as_slice().to_vec(),
        "foot_frame" => (0..3).flat_map(|r| (0..3).map(move |c| foot[(r, c)])).collect(),
        "foot_jacobian" => flat(&chain.jacobian(&s.q)),
        "foot_jacobian_dot_qd" => {
            let fixed = State { q: s.q.clone(), qd: s.qd.clone(), ..State::zero(n) };
            chain.foot_acceleration(&fixed).as_slice().to_vec()
        }
        "spring_torque" => spec
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| match &l.spring {
                Some(sp) => {
                    -spec.value(&sp.stiffness) * (s.q[i] - spec.value(&sp.rest_angle))
                        - spec.value(&sp.damping) * s.qd[i]
                }
                None => 0.0,
            })
            .collect(),
        "body_rotation" => {
            let a = reference::body_rotation(s.euler);
            (0..3).flat_map(|r| (0..3).map(move |c| a[(r, c)])).collect()
        }
        "omega0_from_euler_rates" => omega_numeric(s.euler, x.euler_d, 1e-6).as_slice().to_vec(),
        "euler_rates_from_omega0" => {
            // The Euler rates whose ω0 is the sample's: ω0 is linear in the rates, so solve
            // with the numeric map's columns.
            let cols: Vec<Vector3<f64>> = (0..3)
                .map(|k| omega_numeric(s.euler, [0, 1, 2].map(|j| if j == k { 1.0 } else { 0.0 }), 1e-6))
                .collect();
            let m = Matrix3::from_columns(&cols);
            let r = m.lu().solve(&s.omega0)?;
            r.as_slice().to_vec()
        }
        "alpha0_from_euler" => {
            let h = 1e-4;
            let at = |t: f64| {
                let e = [0, 1, 2].map(|k| s.euler[k] + x.euler_d[k] * t + 0.5 * x.euler_dd[k] * t * t);
                let r = [0, 1, 2].map(|k| x.euler_d[k] + x.euler_dd[k] * t);
                omega_numeric(e, r, 1e-6)
            };
            ((at(h) - at(-h)) / (2.0 * h)).as_slice().to_vec()
        }
        _ => return None,
    })
}

/// The tolerance of an output, relative to its scale, with the reason.
pub fn tolerance(name: &str) -> (f64, &'static str) {
    match name {
        "omega0_from_euler_rates" | "euler_rates_from_omega0" => {
            (1e-8, "the reference differentiates A01 by central differences, h = 1e-6: error ~h² + ε/h")
        }
        "alpha0_from_euler" => {
            (1e-5, "the reference differentiates twice by central differences (h = 1e-4, 1e-6)")
        }
        "velocity_matrix" => {
            (1e-10, "polarisation of the reference's quadratic terms loses a few ulps of the scale")
        }
        _ => (1e-10, "both sides are exact to a few hundred ulps of the output's scale (f64)"),
    }
}

/// The result of checking one output.
#[derive(Debug, Clone)]
pub struct OutputCheck {
    /// The output's name.
    pub name: String,
    /// Its operation count.
    pub ops: crate::OpCounts,
    /// Its critical path: the longest chain of dependent operations (a sin or cos counts one).
    pub depth: usize,
    /// The largest |kernel − reference| over states and entries, divided by the scale; `None`
    /// when the output has no reference.
    pub error: Option<f64>,
    /// The scale: the largest |reference| over states and entries (at least 1e-300).
    pub scale: f64,
    /// The entry (row-major index) and the sample index where the largest error occurred.
    pub worst: (usize, usize),
    /// The tolerance and its reason.
    pub tolerance: (f64, &'static str),
}

impl OutputCheck {
    /// Whether the output agrees with the reference (or has none).
    pub fn passed(&self) -> bool {
        self.error.is_none_or(|e| e <= self.tolerance.0)
    }
}

/// Evaluates every output of `model` at `x` (declared inputs at zero), entries flattened per
/// output.
fn evaluate(model: &Model, x: &Sample) -> Vec<Vec<f64>> {
    let roots: Vec<_> = model.outputs.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
    let vals = model.graph.eval(&roots, &|key| x.input(key).unwrap_or(0.0));
    let mut at = 0;
    model
        .outputs
        .iter()
        .map(|o| {
            at += o.value.nodes.len();
            vals[at - o.value.nodes.len()..at].to_vec()
        })
        .collect()
}

/// Checks every output of `spec` in the given form (interpreted, baked parameters) against the
/// reference at `samples` random states from `seed`.
pub fn check(spec: &Spec, form: Form, samples: usize, seed: u64) -> Result<Vec<OutputCheck>, Error> {
    let model = crate::compile(spec, Params::Baked, form)?;
    let chain = Chain::from_spec(spec);
    let mut rng = Rng::new(seed);
    let mut results: Vec<OutputCheck> = model
        .outputs
        .iter()
        .map(|o| OutputCheck {
            name: o.name.clone(),
            ops: model.graph.op_counts(&o.value.nodes),
            depth: model.graph.depth(&o.value.nodes),
            error: None,
            scale: 1e-300,
            worst: (0, 0),
            tolerance: tolerance(&o.name),
        })
        .collect();
    // The largest |kernel − reference| of each output so far, with its entry and sample.
    let mut worst: Vec<Option<(f64, usize, usize)>> = vec![None; model.outputs.len()];
    for k in 0..samples {
        let x = random_sample(&chain, &mut rng);
        let vals = evaluate(&model, &x);
        for (j, o) in model.outputs.iter().enumerate() {
            let got = &vals[j];
            let Some(want) = reference_value(spec, &chain, &o.name, &x) else {
                continue;
            };
            let r = &mut results[j];
            let mut see = |d: f64, e: usize| {
                let d = if d.is_nan() { f64::INFINITY } else { d };
                if worst[j].is_none_or(|(m, _, _)| d > m) {
                    worst[j] = Some((d, e, k));
                }
            };
            for (e, (g, w)) in got.iter().zip(&want).enumerate() {
                r.scale = r.scale.max(w.abs());
                see((g - w).abs(), e);
            }
            if want.len() != got.len() {
                see(f64::INFINITY, 0);
            }
        }
    }
    for (r, w) in results.iter_mut().zip(worst) {
        if let Some((d, e, k)) = w {
            r.error = Some(d / r.scale);
            r.worst = (e, k);
        }
    }
    Ok(results)
}

/// One output that the spec writes by hand and the derivation also provides, compared.
#[derive(Debug, Clone)]
pub struct FormDiff {
    /// The output's name.
    pub name: String,
    /// Operation counts of the paper form and of the derived form.
    pub ops: (crate::OpCounts, crate::OpCounts),
    /// Per entry (row-major): the largest |paper − derived| divided by the output's scale, and
    /// the sample where it occurred.
    pub entries: Vec<(f64, usize)>,
    /// The output's scale: its largest |derived value|.
    pub scale: f64,
}

impl FormDiff {
    /// The worst entry: (index, relative difference, sample).
    pub fn worst(&self) -> (usize, f64, usize) {
        self.entries
            .iter()
            .enumerate()
            .map(|(i, &(d, k))| (i, d, k))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0, 0))
    }
}

/// Compares, entry by entry, every output the spec writes by hand with the derived one.
pub fn compare_forms(spec: &Spec, samples: usize, seed: u64) -> Result<Vec<FormDiff>, Error> {
    let paper = crate::compile(spec, Params::Baked, Form::Paper)?;
    let derived = crate::compile(spec, Params::Baked, Form::Derived)?;
    let chain = Chain::from_spec(spec);
    let pairs: Vec<(usize, usize)> = paper
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| crate::lower::DERIVED.contains(&o.name.as_str()))
        .filter_map(|(i, o)| derived.outputs.iter().position(|d| d.name == o.name).map(|j| (i, j)))
        .collect();
    let mut diffs: Vec<FormDiff> = pairs
        .iter()
        .map(|&(i, j)| FormDiff {
            name: paper.outputs[i].name.clone(),
            ops: (
                paper.graph.op_counts(&paper.outputs[i].value.nodes),
                derived.graph.op_counts(&derived.outputs[j].value.nodes),
            ),
            entries: vec![(0.0, 0); paper.outputs[i].value.nodes.len()],
            scale: 1e-300,
        })
        .collect();
    let mut raw: Vec<Vec<(f64, usize)>> = diffs.iter().map(|d| d.entries.clone()).collect();
    let mut rng = Rng::new(seed);
    for k in 0..samples {
        let x = random_sample(&chain, &mut rng);
        let (p, d) = (evaluate(&paper, &x), evaluate(&derived, &x));
        for (n, &(i, j)) in pairs.iter().enumerate() {
            for (e, (a, b)) in p[i].iter().zip(&d[j]).enumerate() {
                diffs[n].scale = diffs[n].scale.max(b.abs());
                let diff = if (a - b).is_nan() { f64::INFINITY } else { (a - b).abs() };
                if diff > raw[n][e].0 {
                    raw[n][e] = (diff, k);
                }
            }
        }
    }
    for (d, r) in diffs.iter_mut().zip(raw) {
        d.entries = r.into_iter().map(|(v, k)| (v / d.scale, k)).collect();
    }
    Ok(diffs)
}
