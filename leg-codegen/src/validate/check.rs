//! `check`: every output of a kernel against the numeric reference, at random states scaled to
//! the leg, and the spec's formulas against the derivation entry by entry.
//!
//! A standard output is compared with [`super::oracle`]; any other output has no reference and
//! is reported as unchecked, which fails the check unless the spec says why (`unchecked:`) or
//! the caller allows it.

use super::oracle;
use super::reference::Chain;
use super::sample::{Ranges, random_states};
use crate::error::nearest;
use crate::interface::{Id, STANDARD};
use crate::lower::Model;
use crate::state::State;
use crate::{Error, OpCounts, Options, Spec};
use crate::{Form, ParamMode};

/// How many states, from which seed, in which ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Number of random states.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Their ranges (`None`: [`Ranges::for_leg`]).
    pub ranges: Option<Ranges>,
}

impl Settings {
    /// `samples` states from `seed`, in the ranges scaled to the leg.
    pub fn new(samples: usize, seed: u64) -> Self {
        Settings { samples, seed, ranges: None }
    }
}

/// What checking one output found.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Compared with the reference.
    Checked {
        /// The largest |kernel − reference| over states and entries, divided by the scale.
        error: f64,
        /// The scale: the largest |reference| over states and entries, at least
        /// [`scale_floor`] of the output's unit.
        scale: f64,
        /// The entry (row-major index) and the state where the largest error occurred.
        worst: (usize, usize),
        /// The tolerance and its reason.
        tolerance: (f64, &'static str),
    },
    /// Not a standard output: nothing to compare with.
    Unchecked {
        /// The spec's reason (`unchecked:`), if it gives one.
        reason: Option<String>,
        /// The nearest standard name, for a likely misspelling.
        suggestion: Option<&'static str>,
    },
}

/// The result of checking one output.
#[derive(Debug, Clone)]
pub struct OutputCheck {
    /// The output's name.
    pub name: String,
    /// Its operation count.
    pub ops: OpCounts,
    /// Its critical path: the longest chain of dependent operations (a sin or cos counts one).
    pub depth: usize,
    /// Its critical path in cycles, weighted by the latency of each operation (multiply-adds
    /// fused; `ir::latency`).
    pub cycles: u32,
    /// What the check found.
    pub verdict: Verdict,
}

impl OutputCheck {
    /// The relative error, for a checked output.
    pub fn error(&self) -> Option<f64> {
        match self.verdict {
            Verdict::Checked { error, .. } => Some(error),
            Verdict::Unchecked { .. } => None,
        }
    }

    /// Whether the output agrees with the reference, or has none and that is allowed: by the
    /// spec's `unchecked` reason or by name in `allowed`.
    pub fn passed(&self, allowed: &[String]) -> bool {
        match &self.verdict {
            Verdict::Checked { error, tolerance, .. } => *error <= tolerance.0,
            Verdict::Unchecked { reason, .. } => reason.is_some() || allowed.contains(&self.name),
        }
    }
}

/// The result of checking one kernel.
#[derive(Debug, Clone)]
pub struct Report {
    /// The form checked.
    pub form: Form,
    /// The ranges the states were drawn from.
    pub ranges: Ranges,
    /// How many states.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Every output, in the kernel's order.
    pub outputs: Vec<OutputCheck>,
}

impl Report {
    /// The outputs that failed, given the names allowed to go unchecked.
    pub fn failures(&self, allowed: &[String]) -> Vec<&OutputCheck> {
        self.outputs.iter().filter(|o| !o.passed(allowed)).collect()
    }
}

/// Evaluates every output of `model` at `x` (inputs the state lacks at zero), entries
/// flattened per output.
pub fn evaluate(model: &Model, x: &State) -> Vec<Vec<f64>> {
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

/// How much of a leg's natural scale an output's errors are measured against at least: an
/// output that vanishes (the velocity torques of a one-joint leg, ∂τ/∂q̇ where q̇ enters
/// nowhere) is exactly 0 in a kernel and a few ulps of its terms in the reference, and the
/// ratio of two round-offs says nothing. A thousandth keeps the floor below every output that
/// does not vanish, and the reference's round-off (~1e-16 of the terms it sums, 1e-13 for
/// differences) far below the tolerances.
pub const SCALE_FLOOR: f64 = 1e-3;

/// The scale an output's errors are relative to: its largest reference value, or
/// [`SCALE_FLOOR`] of its unit's natural size for this leg, whichever is larger (the leg's mass,
/// its reach, and the time a joint takes to turn a radian at the states' largest rate).
pub fn scale_floor(unit: Option<crate::interface::Unit>, chain: &Chain, ranges: &Ranges) -> f64 {
    let mass: f64 = chain.links.iter().map(|l| l.mass).sum();
    let reach: f64 = chain.shoulder.norm() + chain.links.iter().map(|l| l.tip.norm()).sum::<f64>();
    let time = 1.0 / ranges.joint_rate.max(f64::MIN_POSITIVE);
    unit.and_then(|u| u.natural(mass, reach.max(1e-3), time))
        .map_or(1e-300, |n| (SCALE_FLOOR * n).max(1e-300))
}

/// The condition number of H up to which a solve with it is held to its output's tolerance
/// as it stands: an LDLᵀ solve in f64 is exact to about 1e-15 cond(H) of its scale (on both
/// sides, the kernel's and the reference's), so beyond 1e4 the tolerance grows with cond(H).
/// A leg whose neck or wrist moves point masses on its axes has cond(H) of 1e9 and more.
pub const FREE_CONDITION: f64 = 1e4;

/// How much a solve with H at `x` is allowed beyond its tolerance: cond(H) / [`FREE_CONDITION`],
/// at least 1 (∞ when H is singular there).
pub fn conditioning(chain: &Chain, x: &State) -> f64 {
    let Some(s) = STANDARD.iter().find(|s| s.id == Id::MassMatrix) else { return 1.0 };
    let Some(h) = oracle::value(chain, s, x) else { return 1.0 };
    let n = chain.dof();
    let m = nalgebra::DMatrix::from_row_slice(n, n, &h);
    if m.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    match m.try_symmetric_eigen(f64::EPSILON, 10_000) {
        Some(e) if e.eigenvalues.min() > 0.0 => {
            (e.eigenvalues.max() / e.eigenvalues.min() / FREE_CONDITION).max(1.0)
        }
        _ => f64::INFINITY,
    }
}

/// An output's largest error so far: (error, entry, state).
type Worst = Option<(f64, usize, usize)>;

/// Keeps `candidate` when it is larger than the error held: on a tie the earlier state stays.
fn keep_larger(worst: &mut Worst, candidate: (f64, usize, usize)) {
    if worst.is_none_or(|(m, _, _)| candidate.0 > m) {
        *worst = Some(candidate);
    }
}

/// Checks every output of the kernel of `spec` that `kernel` describes (its form and base;
/// interpreted, with baked parameters) against the reference.
pub fn check(spec: &Spec, kernel: &Options, settings: &Settings) -> Result<Report, Error> {
    let form = kernel.form;
    let model = crate::compile(spec, &Options { params: ParamMode::Baked, ..kernel.clone() })?;
    let chain = Chain::from_spec(spec);
    let ranges = settings.ranges.unwrap_or_else(|| Ranges::for_leg(&chain));
    let states = random_states(&chain, kernel.base_of(spec), &ranges, settings.samples, settings.seed);
    // The largest |reference| of each output (at least the floor of its unit); below, with the
    // largest |kernel − reference| and its entry and state.
    let mut scale: Vec<f64> = model
        .outputs
        .iter()
        .map(|o| {
            let unit = match (o.standard, o.group) {
                (Some(s), _) => Some(s.unit),
                // A group's entries have its members' units: the smallest floor of them.
                (None, Some(g)) => g.standards().map(|s| s.unit).min_by(|a, b| {
                    scale_floor(Some(*a), &chain, &ranges).total_cmp(&scale_floor(Some(*b), &chain, &ranges))
                }),
                (None, None) => None,
            };
            scale_floor(unit, &chain, &ranges)
        })
        .collect();
    let solving = model.outputs.iter().any(|o| o.standard.is_some_and(|s| s.solves_h()));
    // The states in one contiguous chunk per core, merged in order: a later chunk's error
    // replaces an earlier one only when larger, as one pass over all states would have it, so
    // the report does not depend on the number of cores.
    let scan = |first: usize, states: &[State]| {
        let (mut worst, mut scale): (Vec<Worst>, _) = (vec![None; model.outputs.len()], scale.clone());
        for (k, x) in states.iter().enumerate() {
            let k = first + k;
            let vals = evaluate(&model, x);
            let conditioning = if solving { conditioning(&chain, x) } else { 1.0 };
            for (j, o) in model.outputs.iter().enumerate() {
                let factor = if o.standard.is_some_and(|s| s.solves_h()) { conditioning } else { 1.0 };
                let want = match (o.standard, &model.kernel.base_parameters, o.group) {
                    (Some(s), Some(b), _) if s.id == Id::BaseRegressor => {
                        Some(oracle::base_regressor(&chain, x, &b.columns))
                    }
                    (Some(s), _, _) => oracle::value(&chain, s, x),
                    // A group is its members one after the other.
                    (None, _, Some(grp)) => grp
                        .standards()
                        .map(|s| oracle::value(&chain, s, x))
                        .collect::<Option<Vec<_>>>()
                        .map(|parts| parts.concat()),
                    (None, _, None) => None,
                };
                let Some(want) = want else {
                    continue;
                };
                let mut see = |d: f64, e: usize| {
                    keep_larger(&mut worst[j], (if d.is_nan() { f64::INFINITY } else { d }, e, k));
                };
                for (e, (g, w)) in vals[j].iter().zip(&want).enumerate() {
                    scale[j] = scale[j].max(w.abs());
                    see((g - w).abs() / factor, e);
                }
                if want.len() != vals[j].len() {
                    see(f64::INFINITY, 0);
                }
            }
        }
        (worst, scale)
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = states.len().div_ceil(cores).max(1);
    let parts: Vec<_> = std::thread::scope(|s| {
        let scan = &scan;
        let handles: Vec<_> = states
            .chunks(chunk)
            .enumerate()
            .map(|(i, part)| s.spawn(move || scan(i * chunk, part)))
            .collect();
        // A panic in a chunk is the panic a single pass would have raised.
        handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    let mut worst: Vec<Worst> = vec![None; model.outputs.len()];
    for (part_worst, part_scale) in parts {
        for (j, w) in part_worst.into_iter().enumerate() {
            if let Some(w) = w {
                keep_larger(&mut worst[j], w);
            }
            scale[j] = scale[j].max(part_scale[j]);
        }
    }
    let outputs = model
        .outputs
        .iter()
        .zip(worst)
        .zip(scale)
        .map(|((o, w), scale)| {
            // A group is held to its members' largest tolerance.
            let tolerance = o.standard.map(|s| s.tolerance).or_else(|| {
                o.group.and_then(|g| g.standards().map(|s| s.tolerance).max_by(|a, b| a.0.total_cmp(&b.0)))
            });
            let verdict = match (tolerance, w) {
                (Some(tolerance), Some((d, e, k))) => {
                    Verdict::Checked { error: d / scale, scale, worst: (e, k), tolerance }
                }
                // A standard output the reference never answered (no states, or H singular
                // at every one): an infinite error, not a pass.
                (Some(tolerance), None) => {
                    Verdict::Checked { error: f64::INFINITY, scale, worst: (0, 0), tolerance }
                }
                (None, _) => Verdict::Unchecked {
                    reason: o.unchecked.clone(),
                    suggestion: nearest(&o.name, STANDARD.iter().map(|s| s.name)),
                },
            };
            OutputCheck {
                name: o.name.clone(),
                ops: model.graph.op_counts(&o.value.nodes),
                depth: model.graph.depth(&o.value.nodes),
                cycles: model.graph.critical_path(&o.value.nodes),
                verdict,
            }
        })
        .collect();
    Ok(Report { form, ranges, samples: settings.samples, seed: settings.seed, outputs })
}

/// One output that the spec writes by hand and the derivation also provides, compared.
#[derive(Debug, Clone)]
pub struct FormDiff {
    /// The output's name.
    pub name: String,
    /// Operation counts of the paper form and of the derived form.
    pub ops: (OpCounts, OpCounts),
    /// Per entry (row-major): the largest |paper − derived| divided by the output's scale, and
    /// the state where it occurred.
    pub entries: Vec<(f64, usize)>,
    /// The output's scale: its largest |derived value| (at least [`scale_floor`]).
    pub scale: f64,
}

/// What the paper form and the derived form of one output must agree to, relative to its
/// scale: both are exact symbolic expressions evaluated in f64 (no finite differences), so a
/// few hundred ulps.
pub const FORMS_AGREE: f64 = 1e-10;

impl FormDiff {
    /// Whether the two forms agree to [`FORMS_AGREE`].
    pub fn agrees(&self) -> bool {
        self.worst().1 <= FORMS_AGREE
    }

    /// The worst entry: (index, relative difference, state).
    pub fn worst(&self) -> (usize, f64, usize) {
        self.entries
            .iter()
            .enumerate()
            .map(|(i, &(d, k))| (i, d, k))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0, 0))
    }
}

/// Compares, entry by entry, every standard output the spec writes by hand with the derived one,
/// on the base `kernel` asks for (its form and parameter mode play no part).
/// None for a spec with actuators: the paper form, a rigid leg's formulas, is not generated.
pub fn compare_forms(spec: &Spec, kernel: &Options, settings: &Settings) -> Result<Vec<FormDiff>, Error> {
    if spec.has_actuators() {
        return Ok(Vec::new());
    }
    let on = |form| Options { params: ParamMode::Baked, form, ..kernel.clone() };
    let paper = crate::compile(spec, &on(Form::Paper))?;
    let derived = crate::compile(spec, &on(Form::Derived))?;
    let chain = Chain::from_spec(spec);
    let ranges = settings.ranges.unwrap_or_else(|| Ranges::for_leg(&chain));
    let pairs: Vec<(usize, usize)> = paper
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| o.standard.is_some_and(|s| s.derived))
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
            scale: scale_floor(paper.outputs[i].standard.map(|s| s.unit), &chain, &ranges),
        })
        .collect();
    for (k, x) in random_states(&chain, kernel.base_of(spec), &ranges, settings.samples, settings.seed)
        .iter()
        .enumerate()
    {
        let (p, d) = (evaluate(&paper, x), evaluate(&derived, x));
        for (diff, &(i, j)) in diffs.iter_mut().zip(&pairs) {
            for (e, (a, b)) in p[i].iter().zip(&d[j]).enumerate() {
                diff.scale = diff.scale.max(b.abs());
                let delta = if (a - b).is_nan() { f64::INFINITY } else { (a - b).abs() };
                if delta > diff.entries[e].0 {
                    diff.entries[e] = (delta, k);
                }
            }
        }
    }
    for d in &mut diffs {
        let scale = d.scale;
        d.entries.iter_mut().for_each(|(v, _)| *v /= scale);
    }
    Ok(diffs)
}
