//! `leg-codegen design`: leg-parameter optimisation over a walking task, the paper's third use
//! of its equations (docs/design.md).
//!
//! A stride of the task's gait is sampled; at each sample the inverse kinematics puts the foot on
//! its path (the task's moving joints; the others held at the posture), the joint rates and
//! accelerations follow from the foot's velocity and acceleration through the Jacobian, and the
//! inverse dynamics gives the torques, with the task's stance force on the foot in stance. The
//! objective's gradient by the free parameters is exact: the whole chain — inverse kinematics,
//! rates, accelerations, torques — is evaluated in dual numbers over the runtime-parameter
//! kernel's tapes (forward-mode differentiation; the converged inverse kinematics' derivative
//! is one Newton step in dual numbers from the f64 solution, the implicit function theorem).
//! The optimiser is PANOC (`optimization_engine`) on the box of the parameters' bounds.

pub mod task;

use crate::interface::Id;
use crate::simulate::kernel::{Functions, Given, Work, joint_limits};
use crate::spec::write::{edit_scalars, number};
use crate::{Error, Options, ParamMode, Spec};
use leg_interface::Scalar;
use leg_interface::dual::{Dual, LANES};
use leg_sim::gait::Gait;
use leg_sim::pose::Pose;
use task::{Objective, Task};

/// The outputs the evaluation reads.
const USED: [Id; 5] =
    [Id::ShoulderPosition, Id::FootPosition, Id::FootJacobian, Id::FootJacobianDotQd, Id::InverseDynamics];

/// How close the inverse kinematics must put the foot for a sample to count as reached, m.
pub const REACH: f64 = 1e-9;

/// A constraint violation's weight relative to the objective at the start, per m² of foot
/// distance or rad² beyond a joint limit: 1 mm or 1 mrad costs as much as the whole objective.
const PENALTY: f64 = 1e6;

/// A task on a spec's runtime-parameter kernel, ready to evaluate.
pub struct Design<'s> {
    spec: &'s Spec,
    task: Task,
    functions: Functions,
    limits: Vec<[f64; 2]>,
    gait: Gait,
    pose: Option<Pose>,
}

/// The objective at one parameter set, with what it is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The objective (without penalties).
    pub objective: f64,
    /// Its derivative by each free parameter (the task's order), without penalties.
    pub gradient: Vec<f64>,
    /// The penalties' sum (0 when every sample is reached within the limits).
    pub penalty: f64,
    /// Its derivative by each free parameter.
    pub penalty_gradient: Vec<f64>,
    /// Samples the inverse kinematics did not reach within [`REACH`].
    pub unreached: usize,
    /// Samples with a joint beyond its limits.
    pub beyond_limits: usize,
    /// The moving joints' torques at each sample, N·m (rows: samples).
    pub torques: Vec<Vec<f64>>,
}

/// What `design` found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The spec's free parameter values and the optimum's, the task's order.
    pub start: Vec<f64>,
    /// The optimum.
    pub best: Vec<f64>,
    /// The evaluations there.
    pub before: Evaluation,
    /// At the optimum.
    pub after: Evaluation,
    /// The projected gradient at the optimum, each entry the objective's change over the
    /// parameter's whole range, relative to the objective: the first-order optimality measure.
    pub projected_gradient: f64,
    /// PANOC's iterations.
    pub iterations: usize,
    /// Whether PANOC met its tolerance or the optimum its first-order condition
    /// (projected gradient ≤ 1e-6).
    pub converged: bool,
    /// The spec's text with the optimum's values written in.
    pub text: String,
}

impl<'s> Design<'s> {
    /// The task on `spec`.
    pub fn new(spec: &'s Spec, task: Task) -> Result<Self, Error> {
        let fixed = spec.body.base == crate::Base::Fixed;
        let base =
            if fixed { crate::Base::Fixed } else { crate::Base::Moving(crate::Attitude::RotationMatrix) };
        let options = Options { params: ParamMode::Runtime, ..Options::derived().on(base) };
        let model = crate::compile(spec, &options)?;
        let functions = Functions::new(&model, &USED)?;
        let limits = joint_limits(&model);
        let pose = (!fixed).then(|| Pose { rotation: task.rotation, ..Pose::default() });
        let nominal: Vec<f64> = spec.parameters.iter().map(|p| p.value).collect();
        let mut work = Work::default();
        let gait = crate::simulate::gait_of(&task.gait, |q| {
            let given = |q| Given { q, params: &nominal, pose: pose.as_ref(), ..Given::default() };
            let x0 = functions.call(Id::ShoulderPosition, &given(&[]), &mut work);
            let tip = functions.call(Id::FootPosition, &given(q), &mut work);
            std::array::from_fn(|i| {
                x0.get(i).copied().unwrap_or(f64::NAN) + tip.get(i).copied().unwrap_or(f64::NAN)
            })
        });
        let design = Design { spec, task, functions, limits, pose, gait };
        Ok(design)
    }

    /// The spec's parameters with the free ones at `free`.
    fn params(&self, free: &[f64]) -> Vec<f64> {
        let mut p: Vec<f64> = self.spec.parameters.iter().map(|p| p.value).collect();
        for (f, v) in self.task.free.iter().zip(free) {
            p[f.index] = *v;
        }
        p
    }

    /// The objective and its exact gradient at the free parameters `free`.
    pub fn evaluate(&self, free: &[f64]) -> Evaluation {
        let by: Vec<usize> = self.task.free.iter().map(|f| f.index).collect();
        self.evaluate_by(&self.params(free), &by)
    }

    /// The objective's derivative by every one of the spec's parameters at its values: which
    /// of the leg's parameters matter to the task, and by how much.
    pub fn sensitivities(&self) -> Evaluation {
        let p = self.params(&[]);
        let by: Vec<usize> = (0..p.len()).collect();
        self.evaluate_by(&p, &by)
    }

    /// The objective at the spec's parameters `p`, differentiated by the parameters `by`.
    fn evaluate_by(&self, p: &[f64], by: &[usize]) -> Evaluation {
        let n_free = by.len();
        let mut eval = Evaluation {
            objective: 0.0,
            gradient: vec![0.0; n_free],
            penalty: 0.0,
            penalty_gradient: vec![0.0; n_free],
            unreached: 0,
            beyond_limits: 0,
            torques: Vec::new(),
        };
        // One pass per LANES free parameters, each seeding its own.
        for pass in 0..n_free.div_ceil(LANES).max(1) {
            let params: Vec<Dual> = p
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let mut d = Dual::constant(v);
                    for k in 0..LANES {
                        if by.get(pass * LANES + k) == Some(&i) {
                            d.d[k] = 1.0;
                        }
                    }
                    d
                })
                .collect();
            let (objective, penalty, stats) = self.stride(p, &params);
            eval.objective = objective.v;
            eval.penalty = penalty.v;
            for k in 0..LANES {
                if let Some(g) = eval.gradient.get_mut(pass * LANES + k) {
                    *g = objective.d[k];
                    eval.penalty_gradient[pass * LANES + k] = penalty.d[k];
                }
            }
            (eval.unreached, eval.beyond_limits, eval.torques) = stats;
        }
        eval
    }

    /// One stride: the objective and the penalty in dual numbers, with the counts and torques.
    fn stride(&self, p: &[f64], params: &[Dual]) -> (Dual, Dual, (usize, usize, Vec<Vec<f64>>)) {
        let t = &self.task;
        let n = self.spec.links.len();
        let (mut work, mut work64) = (Work::<Dual>::default(), Work::<f64>::default());
        let zero = Dual::constant(0.0);
        let x0 = self.functions.call(Id::ShoulderPosition, &self.at(params, &[], &[], &[], &[]), &mut work);
        let x0v: Vec<f64> = x0.iter().map(|d| d.v).collect();
        let mut q = t.posture.clone();
        let (mut objective, mut penalty) = (zero, zero);
        let (mut unreached, mut beyond) = (0, 0);
        let mut torques = Vec::with_capacity(t.samples);
        let dt = t.gait.period / t.samples as f64;
        let mut peak = (f64::NEG_INFINITY, zero);
        for k in 0..t.samples {
            let time = k as f64 * dt;
            let (r, v, a) = self.gait.at(time);
            let target64: [f64; 3] = [0, 1, 2].map(|i| r[i] - x0v[i]);
            let residual = self.solve(p, &mut q, &target64, &mut work64);
            // The solution in dual numbers: one Newton step from the f64 one gives the exact
            // derivatives by the parameters (its dual parts start at zero).
            let qd0: Vec<Dual> = q.iter().map(|&x| Dual::constant(x)).collect();
            let foot =
                self.functions.call(Id::FootPosition, &self.at(params, &qd0, &[], &[], &[]), &mut work);
            let jac = self.functions.call(Id::FootJacobian, &self.at(params, &qd0, &[], &[], &[]), &mut work);
            let e: Vec<Dual> = (0..3).map(|i| Dual::constant(r[i]) - x0[i] - foot[i]).collect();
            let mut qdual = qd0.clone();
            if residual > REACH {
                unreached += 1;
                // The nearest point's distance, differentiated at fixed q (the envelope theorem).
                penalty = penalty + e.iter().fold(zero, |s, &x| s + x * x);
            } else if let Some(step) = least_squares(&jac, n, &t.moving, &e) {
                for (m, s) in t.moving.iter().zip(step) {
                    qdual[*m] = qdual[*m] + s;
                }
            }
            // The Jacobian at the solution in dual numbers: its derivative by the parameters
            // includes the joints' change with them.
            let jac =
                self.functions.call(Id::FootJacobian, &self.at(params, &qdual, &[], &[], &[]), &mut work);
            let vel: Vec<Dual> = v.iter().map(|&x| Dual::constant(x)).collect();
            let mut qd = vec![zero; n];
            if let Some(rates) = least_squares(&jac, n, &t.moving, &vel) {
                for (m, s) in t.moving.iter().zip(rates) {
                    qd[*m] = s;
                }
            }
            let jdqd = self.functions.call(
                Id::FootJacobianDotQd,
                &self.at(params, &qdual, &qd, &[], &[]),
                &mut work,
            );
            let acc: Vec<Dual> = (0..3).map(|i| Dual::constant(a[i]) - jdqd[i]).collect();
            let mut qdd = vec![zero; n];
            if let Some(accs) = least_squares(&jac, n, &t.moving, &acc) {
                for (m, s) in t.moving.iter().zip(accs) {
                    qdd[*m] = s;
                }
            }
            let force: Vec<Dual> = if self.gait.in_stance(time) {
                t.stance_force.map(Dual::constant).to_vec()
            } else {
                vec![zero; 3]
            };
            let tau = self.functions.call(
                Id::InverseDynamics,
                &self.at(params, &qdual, &qd, &qdd, &force),
                &mut work,
            );
            let mut beyond_here = false;
            for (j, [lo, hi]) in self.limits.iter().enumerate() {
                let x = qdual[j];
                let over = if x.v > *hi {
                    x - Dual::constant(*hi)
                } else if x.v < *lo {
                    Dual::constant(*lo) - x
                } else {
                    zero
                };
                if over.v > 0.0 {
                    beyond_here = true;
                    penalty = penalty + over * over;
                }
            }
            beyond += usize::from(beyond_here);
            torques.push(t.moving.iter().map(|&m| tau[m].v).collect());
            for &m in &t.moving {
                let (tm, qm) = (tau[m], qd[m]);
                match t.objective {
                    Objective::RmsTorque => objective = objective + tm * tm,
                    Objective::PeakTorque => {
                        if tm.v.abs() > peak.0 {
                            peak = (tm.v.abs(), tm.abs());
                        }
                    }
                    Objective::PositiveWork => {
                        let power = tm * qm;
                        if power.v > 0.0 {
                            objective = objective + power * Dual::constant(dt);
                        }
                    }
                }
            }
        }
        let objective = match t.objective {
            Objective::RmsTorque => (objective / Dual::constant((t.samples * t.moving.len()) as f64)).sqrt(),
            Objective::PeakTorque => peak.1,
            Objective::PositiveWork => objective,
        };
        (objective, penalty, (unreached, beyond, torques))
    }

    /// The arguments of a call in dual numbers.
    fn at<'a>(
        &'a self,
        params: &'a [Dual],
        q: &'a [Dual],
        qd: &'a [Dual],
        qdd: &'a [Dual],
        force: &'a [Dual],
    ) -> Given<'a, Dual> {
        Given { q, qd, qdd, force, params, pose: self.pose.as_ref(), tau: &[] }
    }

    /// Newton's method (Gauss–Newton for fewer than three moving joints) on the moving joints
    /// of `q` for the foot at `target` (from the shoulder) in f64; the distance left, m.
    fn solve(&self, p: &[f64], q: &mut [f64], target: &[f64; 3], work: &mut Work<f64>) -> f64 {
        let n = q.len();
        let mut distance = f64::INFINITY;
        for _ in 0..50 {
            let given = Given { q, params: p, pose: self.pose.as_ref(), ..Given::default() };
            let foot = self.functions.call(Id::FootPosition, &given, work);
            let e: Vec<f64> = (0..3).map(|i| target[i] - foot[i]).collect();
            let d = e.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(d < distance * 0.999 || d <= REACH * 1e-3) {
                // No progress: the target is out of reach (or this is as close as f64 gets).
                distance = distance.min(d);
                break;
            }
            distance = d;
            if d <= REACH * 1e-3 {
                break;
            }
            let jac = self.functions.call(Id::FootJacobian, &given, work);
            let Some(step) = least_squares(&jac, n, &self.task.moving, &e) else { break };
            for (m, s) in self.task.moving.iter().zip(step) {
                q[*m] += s;
            }
        }
        distance
    }
}

/// The least-squares solution x of J_m x = b, J_m the columns `moving` of the 3 × `n` Jacobian
/// `jac` (by rows): the normal equations, solved by Gaussian elimination with partial pivoting
/// on the values; `None` if J_m has dependent columns.
fn least_squares<T: Scalar + Value>(jac: &[T], n: usize, moving: &[usize], b: &[T]) -> Option<Vec<T>> {
    let m = moving.len();
    let zero = T::from_f64(0.0);
    let col = |c: usize, r: usize| jac.get(r * n + moving[c]).copied().unwrap_or(zero);
    let mut a: Vec<Vec<T>> = (0..m)
        .map(|i| {
            let mut row: Vec<T> =
                (0..m).map(|j| (0..3).fold(zero, |s, r| s + col(i, r) * col(j, r))).collect();
            row.push((0..3).fold(zero, |s, r| s + col(i, r) * b.get(r).copied().unwrap_or(zero)));
            row
        })
        .collect();
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].value().abs().total_cmp(&a[j][c].value().abs()))?;
        // NaN fails this too.
        if a[p][c].value().abs().partial_cmp(&1e-14) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        a.swap(c, p);
        let pivot = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, y) in row.iter_mut().zip(&pivot).skip(c) {
                *x = *x - f * *y;
            }
        }
    }
    let mut x = vec![zero; m];
    for c in (0..m).rev() {
        let mut s = a[c][m];
        for j in c + 1..m {
            s = s - a[c][j] * x[j];
        }
        x[c] = s / a[c][c];
    }
    Some(x)
}

/// The f64 value of a scalar (for pivoting and comparisons).
pub(crate) trait Value {
    /// The value.
    fn value(&self) -> f64;
}

impl Value for f64 {
    fn value(&self) -> f64 {
        *self
    }
}

impl Value for Dual {
    fn value(&self) -> f64 {
        self.v
    }
}

/// A point in scaled coordinates with its cost and gradient there.
type Scaled = (Vec<f64>, f64, Vec<f64>);

/// First-order optimality on the box that counts as converged: the projected gradient
/// |P(u − ∇f) − u|, the objective relative to its start per parameter range. PANOC's own
/// tolerance (1e-9 on its fixed-point residual) is below what the objective's rounding lets it
/// meet at some optima (on the paper's task its line search stalls with the gradient at 3.5e-8,
/// the step changing the objective by less than its last bit); it then runs to its iteration
/// limit at a point this criterion accepts.
const OPTIMALITY: f64 = 1e-6;

/// How many times PANOC may start (from the lowest point so far) before the design stops.
const RESTARTS: usize = 3;

/// Optimises the task of `d` on its spec (whose text is `source`): PANOC on the box of the free
/// parameters' bounds, in coordinates scaled to [0, 1] and the objective relative to its
/// starting value.
pub fn design(d: &Design<'_>, source: &str) -> Result<Outcome, Error> {
    use optimization_engine::constraints::Rectangle;
    use optimization_engine::panoc::{PANOCCache, PANOCOptimizer};
    use optimization_engine::{Problem, SolverError};
    let (spec, free) = (d.spec, &d.task.free);
    let start: Vec<f64> = free.iter().map(|f| spec.parameters[f.index].value).collect();
    let before = d.evaluate(&start);
    if before.unreached > 0 || before.beyond_limits > 0 {
        return Err(Error::Design {
            message: format!(
                "the spec's own leg does not do the task: {} of {} samples out of reach, {} beyond a joint limit (move the gait's mid-stance point, or its stride and height, into the leg's workspace)",
                before.unreached, d.task.samples, before.beyond_limits
            ),
        });
    }
    let scale = before.objective.abs().max(f64::MIN_POSITIVE);
    let range: Vec<f64> = free.iter().map(|f| f.bounds[1] - f.bounds[0]).collect();
    let to_p = |u: &[f64]| -> Vec<f64> {
        free.iter().zip(u).map(|(f, u)| f.bounds[0] + u * (f.bounds[1] - f.bounds[0])).collect()
    };
    // PANOC asks for the cost and the gradient at a point separately: one evaluation gives both.
    let last: std::cell::RefCell<Option<Scaled>> = std::cell::RefCell::new(None);
    // The lowest cost PANOC met inside the box with every constraint held: what it returns
    // (its best half step by residual) is not always as good when it stops at its limit.
    let lowest: std::cell::RefCell<Option<(Vec<f64>, f64)>> = std::cell::RefCell::new(None);
    let cost_and_gradient = |u: &[f64]| {
        if let Some((at, cost, g)) = &*last.borrow() {
            if at.as_slice() == u {
                return (*cost, g.clone());
            }
        }
        let e = d.evaluate(&to_p(u));
        let cost = e.objective / scale + PENALTY * e.penalty;
        let g: Vec<f64> = (0..u.len())
            .map(|i| (e.gradient[i] / scale + PENALTY * e.penalty_gradient[i]) * range[i])
            .collect();
        *last.borrow_mut() = Some((u.to_vec(), cost, g.clone()));
        let inside = u.iter().all(|u| (0.0..=1.0).contains(u));
        let held = e.penalty == 0.0 && e.unreached == 0 && e.beyond_limits == 0;
        if inside && held && lowest.borrow().as_ref().is_none_or(|(_, c)| cost < *c) {
            *lowest.borrow_mut() = Some((u.to_vec(), cost));
        }
        (cost, g)
    };
    let finite =
        |x: f64| if x.is_finite() { Ok(x) } else { Err(SolverError::NotFiniteComputation("the objective")) };
    let gradient = |u: &[f64], grad: &mut [f64]| -> Result<(), SolverError> {
        let (_, g) = cost_and_gradient(u);
        for (o, v) in grad.iter_mut().zip(g) {
            *o = finite(v)?;
        }
        Ok(())
    };
    let cost = |u: &[f64], c: &mut f64| -> Result<(), SolverError> {
        *c = finite(cost_and_gradient(u).0)?;
        Ok(())
    };
    let (lo, hi) = (vec![0.0; free.len()], vec![1.0; free.len()]);
    let bounds = Rectangle::new(Some(&lo), Some(&hi));
    let mut u: Vec<f64> =
        start.iter().zip(free).map(|(v, f)| (v - f.bounds[0]) / (f.bounds[1] - f.bounds[0])).collect();
    // First-order optimality on the box: |P(u − ∇f) − u|, ∇f in scaled coordinates.
    let projected = |u: &[f64]| {
        let (_, g) = cost_and_gradient(u);
        u.iter().zip(&g).map(|(u, g)| ((u - g).clamp(0.0, 1.0) - u).abs()).fold(0.0f64, f64::max)
    };
    let (mut iterations, mut converged) = (0, false);
    // A probe beyond the reachable region costs the penalty's cliff, which can leave PANOC's
    // quasi-Newton memory pointing away from the optimum until its iteration limit: then it
    // starts again, with a fresh memory, from the lowest point it met.
    for _ in 0..RESTARTS {
        let mut cache = PANOCCache::new(free.len(), 1e-9, 10);
        let status = PANOCOptimizer::new(Problem::new(&bounds, gradient, cost), &mut cache)
            .with_max_iter(500)
            .solve(&mut u)
            .map_err(|e| Error::Design { message: format!("the optimiser stopped: {e:?}") })?;
        iterations += status.iterations();
        let lowest = lowest.borrow().clone();
        let replaced = match lowest {
            Some((v, c)) if c < cost_and_gradient(&u).0 => {
                u = v;
                true
            }
            _ => false,
        };
        converged = (status.has_converged() && !replaced) || projected(&u) <= OPTIMALITY;
        if converged {
            break;
        }
    }
    let best = to_p(&u);
    let after = d.evaluate(&best);
    if after.unreached > 0 || after.beyond_limits > 0 {
        return Err(Error::Design {
            message: format!(
                "the optimum leaves the task's constraints: {} samples out of reach, {} beyond a joint limit (narrow the free parameters' bounds)",
                after.unreached, after.beyond_limits
            ),
        });
    }
    let projected_gradient = projected(&u);
    let edits: Vec<(crate::Loc, String)> =
        free.iter().zip(&best).map(|(f, v)| (spec.parameters[f.index].value_loc, number(*v))).collect();
    let text = edit_scalars(source, &edits);
    Ok(Outcome { start, best, before, after, projected_gradient, iterations, converged, text })
}

impl Outcome {
    /// The picture: each moving joint's torque over the stride, before and after.
    pub fn svg(&self, task: &Task, title: &str) -> Result<String, Error> {
        use crate::identify::plot::{Panel, panels};
        let dt = 1.0 / task.samples as f64;
        let series = |e: &Evaluation, j: usize| -> Vec<(f64, f64)> {
            e.torques
                .iter()
                .enumerate()
                .map(|(k, t)| (k as f64 * dt, t.get(j).copied().unwrap_or(f64::NAN)))
                .collect()
        };
        let list: Vec<Panel> = task
            .moving
            .iter()
            .enumerate()
            .map(|(j, m)| Panel {
                caption: format!("joint {}", m + 1),
                a: ("the spec's leg", series(&self.before, j)),
                b: ("the design", series(&self.after, j)),
            })
            .collect();
        panels(title, "phase of the stride (0: mid-stance)", &list)
            .map_err(|e| Error::Design { message: format!("plot: {e}") })
    }
}
