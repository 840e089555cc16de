//! Shared helpers of the validation harness: the reference leg, seeded random states, and a
//! recorder of the largest residual each test sees (printed with `--nocapture`, so that a
//! closing note can quote them).

use leg_codegen::Spec;
use leg_codegen::check::{self, Rng, Sample};
use leg_codegen::reference::{Chain, Kinematics};
use nalgebra::Vector3;
use std::path::PathBuf;

/// The path of a file under `specs/`.
pub fn spec_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../specs")
        .join(name)
}

/// The project's reference leg, `specs/wright1999.yaml`.
pub fn wright() -> Spec {
    leg_codegen::load_spec(&spec_path("wright1999.yaml")).expect("the reference spec loads")
}

/// `n` seeded random samples over the kernel issue's ranges.
pub fn samples(chain: &Chain, n: usize, seed: u64) -> Vec<Sample> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| check::random_sample(chain, &mut rng))
        .collect()
}

/// Records the largest residual of a test and where it occurred.
#[derive(Debug)]
pub struct Worst {
    name: &'static str,
    tol: f64,
    max: f64,
    at: usize,
    count: usize,
}

impl Worst {
    /// A recorder for a check with tolerance `tol`.
    pub fn new(name: &'static str, tol: f64) -> Self {
        Worst {
            name,
            tol,
            max: 0.0,
            at: 0,
            count: 0,
        }
    }

    /// Records one residual (NaN counts as infinitely bad).
    pub fn see(&mut self, residual: f64, at: usize) {
        let r = if residual.is_nan() {
            f64::INFINITY
        } else {
            residual
        };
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

    /// Prints the result and fails if the largest residual exceeds the tolerance.
    pub fn assert(&self) {
        eprintln!(
            "{:<44} max residual {:.3e} (tol {:.0e}) over {} values, worst at state {}",
            self.name, self.max, self.tol, self.count, self.at
        );
        assert!(self.count > 0, "{}: nothing was checked", self.name);
        assert!(
            self.max <= self.tol,
            "{}: residual {:.3e} exceeds {:.0e} at state {}",
            self.name,
            self.max,
            self.tol,
            self.at
        );
    }
}

/// The largest absolute entry, at least `floor` (the scale of an output).
pub fn scale(values: &[f64], floor: f64) -> f64 {
    values.iter().fold(floor, |m, v| m.max(v.abs()))
}

/// Link velocities from geometry alone: v_c = Σ_k z_k q̇_k × (c − p_k), ω = Σ_k z_k q̇_k
/// (fixed body). Independent of the Newton–Euler recursion.
pub fn link_velocities(k: &Kinematics, qd: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    (0..k.coms.len())
        .map(|j| {
            let mut v = Vector3::zeros();
            let mut w = Vector3::zeros();
            for i in 0..=j {
                let axis = k.axes[i] * qd[i];
                w += axis;
                v += axis.cross(&(k.coms[j] - k.joints[i]));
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
