//! Exciting trajectories for identification: per joint a finite Fourier series (Swevers et al.,
//! 1997), periodic so that a robot can repeat it and average,
//!
//! q_j(t) = q_j0 + Σ_{l=1..L} (a_jl / (l ω)) sin(l ω t) − (b_jl / (l ω)) cos(l ω t),
//!
//! centred in the joint's range and scaled to stay inside it, with the coefficients chosen to
//! minimise the condition number of the base regressor sampled along one period (the body at
//! rest on a rig: the fixed base). The search is a seeded random search that narrows around the
//! best so far: deterministic, and good enough for a condition number (a smooth, cheap and
//! non-convex objective).

use super::Setup;
use crate::rng::Rng;
use crate::state::State;
use crate::{Base, Error, Spec};
use nalgebra::DMatrix;

/// How to design the trajectory.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// The period, s.
    pub period: f64,
    /// Harmonics per joint.
    pub harmonics: usize,
    /// Samples written per second.
    pub rate: f64,
    /// Candidates tried.
    pub iterations: usize,
    /// The random search's seed.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { period: 10.0, harmonics: 5, rate: 100.0, iterations: 400, seed: 1997 }
    }
}

/// The largest settings [`design`] accepts: a day-long period, 10 kHz sampling, ten million
/// samples written, 50 harmonics and a million candidates (each candidate evaluates the base
/// regressor along the period, so the search's time grows with the product).
pub mod limits {
    /// The period, s.
    pub const PERIOD: f64 = 86_400.0;
    /// Samples per second.
    pub const RATE: f64 = 1e4;
    /// Samples written (period × rate).
    pub const SAMPLES: f64 = 1e7;
    /// Harmonics per joint.
    pub const HARMONICS: usize = 50;
    /// Candidates tried.
    pub const ITERATIONS: usize = 1_000_000;
}

impl Settings {
    /// Every setting finite and within [`limits`], with what is wrong.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |message: String| Err(Error::Identification { message });
        let range = |v: f64, max: f64| v.is_finite() && v > 0.0 && v <= max;
        if !range(self.period, limits::PERIOD) {
            return bad(format!(
                "the period must be above 0 and at most {} s, found {}",
                limits::PERIOD,
                self.period
            ));
        }
        if !range(self.rate, limits::RATE) {
            return bad(format!(
                "the rate must be above 0 and at most {} per second, found {}",
                limits::RATE,
                self.rate
            ));
        }
        if self.period * self.rate > limits::SAMPLES || (self.period * self.rate).round() < 1.0 {
            return bad(format!(
                "a period of {} s at {} per second is {} samples: write from 1 to {:e}",
                self.period,
                self.rate,
                (self.period * self.rate).round(),
                limits::SAMPLES
            ));
        }
        if !(1..=limits::HARMONICS).contains(&self.harmonics) {
            return bad(format!(
                "harmonics per joint must be from 1 to {}, found {}",
                limits::HARMONICS,
                self.harmonics
            ));
        }
        if !(1..=limits::ITERATIONS).contains(&self.iterations) {
            return bad(format!(
                "iterations must be from 1 to {}, found {}",
                limits::ITERATIONS,
                self.iterations
            ));
        }
        Ok(())
    }
}

/// A designed trajectory.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// The period, s.
    pub period: f64,
    /// Per joint the centre q_j0 and the coefficients (a_jl, b_jl).
    pub joints: Vec<(f64, Vec<(f64, f64)>)>,
    /// The condition number of the column-scaled base regressor along one period.
    pub condition: f64,
}

impl Trajectory {
    /// q, q̇, q̈ at time t.
    pub fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let mut out = (Vec::new(), Vec::new(), Vec::new());
        for (q0, c) in &self.joints {
            let (mut q, mut qd, mut qdd) = (*q0, 0.0, 0.0);
            for (l, &(a, b)) in c.iter().enumerate() {
                let lw = (l + 1) as f64 * w;
                let (s, co) = (lw * t).sin_cos();
                q += a / lw * s - b / lw * co;
                qd += a * co + b * s;
                qdd += lw * (b * co - a * s);
            }
            out.0.push(q);
            out.1.push(qd);
            out.2.push(qdd);
        }
        out
    }

    /// How many samples one period at `rate` per second has.
    pub fn samples(&self, rate: f64) -> usize {
        (self.period * rate).round().max(1.0) as usize
    }

    /// The samples of one period at `rate` per second, as JSON lines (`t`, `q`, `qd`, `qdd`).
    pub fn json_lines(&self, rate: f64) -> String {
        let count = self.samples(rate);
        let mut text = String::new();
        for k in 0..count {
            let t = k as f64 / rate;
            let (q, qd, qdd) = self.at(t);
            let line = serde_json::json!({ "t": t, "q": q, "qd": qd, "qdd": qdd });
            text.push_str(&line.to_string());
            text.push('\n');
        }
        text
    }
}

/// The joints' ranges: the spec's limits, the circle where there are none.
fn ranges(spec: &Spec) -> Vec<(f64, f64)> {
    spec.links
        .iter()
        .map(|l| match l.limits {
            Some([lo, hi]) => (spec.value(&lo), spec.value(&hi)),
            None => (-std::f64::consts::PI, std::f64::consts::PI),
        })
        .collect()
}

/// Scales `c` so that the joint stays within ±`half` of its centre: Σ (|a| + |b|)/(l ω) ≤ half.
fn fit_range(c: &mut [(f64, f64)], w: f64, half: f64) {
    let reach: f64 = c.iter().enumerate().map(|(l, (a, b))| (a.abs() + b.abs()) / ((l + 1) as f64 * w)).sum();
    if reach > half {
        let k = half / reach;
        c.iter_mut().for_each(|(a, b)| (*a, *b) = (*a * k, *b * k));
    }
}

/// The condition number of the column-scaled base regressor along `t`.
fn condition(setup: &Setup, t: &Trajectory, points: usize) -> f64 {
    let (n, b) = (setup.dof, setup.base_parameters.count());
    let mut w = DMatrix::zeros(points * n, b);
    for k in 0..points {
        let (q, qd, qdd) = t.at(k as f64 * t.period / points as f64);
        let mut x = State::zero(n, Base::Fixed);
        (x.q, x.qd, x.qdd) = (q, qd, qdd);
        let (yb, _) = setup.rows(&x);
        for i in 0..n {
            for c in 0..b {
                w[(k * n + i, c)] = yb[i * b + c];
            }
        }
    }
    for c in 0..b {
        let norm = w.column(c).norm();
        if norm > 0.0 {
            w.column_mut(c).scale_mut(1.0 / norm);
        }
    }
    super::fit::condition(w)
}

/// Designs an exciting trajectory for `spec` on a rig.
pub fn design(spec: &Spec, settings: &Settings) -> Result<Trajectory, Error> {
    settings.validate()?;
    let setup = Setup::new(spec, Base::Fixed)?;
    let w = 2.0 * std::f64::consts::PI / settings.period;
    let ranges = ranges(spec);
    let points = (4 * setup.base_parameters.count()).div_ceil(setup.dof).max(60);
    let mut rng = Rng::new(settings.seed);
    let build = |coefficients: &[Vec<(f64, f64)>]| Trajectory {
        period: settings.period,
        joints: ranges
            .iter()
            .zip(coefficients)
            .map(|(&(lo, hi), c)| {
                let mut c = c.clone();
                fit_range(&mut c, w, 0.9 * 0.5 * (hi - lo).min(2.0 * std::f64::consts::PI));
                (0.5 * (lo + hi), c)
            })
            .collect(),
        condition: f64::INFINITY,
    };
    let random = |rng: &mut Rng| -> Vec<Vec<(f64, f64)>> {
        ranges
            .iter()
            .map(|_| (0..settings.harmonics).map(|_| (rng.sym(1.0), rng.sym(1.0))).collect())
            .collect()
    };
    let mut best = build(&random(&mut rng));
    best.condition = condition(&setup, &best, points);
    let mut best_raw: Vec<Vec<(f64, f64)>> = best.joints.iter().map(|(_, c)| c.clone()).collect();
    let mut step = 0.5;
    for it in 0..settings.iterations {
        // A third of fresh draws, then refinement around the best.
        let raw: Vec<Vec<(f64, f64)>> = if it < settings.iterations / 3 {
            random(&mut rng)
        } else {
            best_raw
                .iter()
                .map(|c| c.iter().map(|&(a, b)| (a + step * rng.sym(1.0), b + step * rng.sym(1.0))).collect())
                .collect()
        };
        let mut t = build(&raw);
        t.condition = condition(&setup, &t, points);
        if t.condition < best.condition {
            best_raw = t.joints.iter().map(|(_, c)| c.clone()).collect();
            best = t;
        } else if it >= settings.iterations / 3 {
            step *= 0.995;
        }
    }
    if !best.condition.is_finite() {
        return Err(Error::Identification {
            message: "no trajectory excites every base parameter of this leg on a rig".into(),
        });
    }
    Ok(best)
}
