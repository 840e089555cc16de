//! `leg-codegen simulate`: a spec's leg run through a scenario by `leg-sim`, its kernel
//! interpreted ([`kernel`]), so that any spec simulates without being compiled
//! (docs/simulation.md, "From the command line").

pub mod kernel;
pub mod scenario;

use crate::validate::reference::Chain;
use crate::{Error, Spec};
use kernel::{BodyInput, Interpreted, Moving, array};
use leg_interface::JointState;
use leg_interface::model::{Fixed, FootKinematics, GravityTerms, InverseDynamics, Leg};
use leg_sim::control::{Controller, Hold, Measured, Passive, Pd};
use leg_sim::gait::{Gait, GaitController};
use leg_sim::pose::{Pose, Steady};
use leg_sim::{Sample, Simulation};
use scenario::{ControllerSpec, Neutral, Scenario};
use std::io::Write;

/// The most samples a picture draws: a longer run is drawn from every k-th logged sample.
pub const PLOT_SAMPLES: u64 = 20_000;

/// What a run did, for the summary the command prints.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Steps taken.
    pub steps: u64,
    /// Samples written to the log.
    pub logged: u64,
    /// The largest |τ| of each joint's motor over the run, N·m.
    pub peak_torque: Vec<f64>,
    /// The largest ground force's magnitude, N.
    pub peak_ground_force: f64,
    /// The state at the end.
    pub end: (Vec<f64>, Vec<f64>),
    /// The kinetic energy relative to the body at the start and the end, J.
    pub kinetic_energy: [f64; 2],
    /// The gait's steps whose foot target its inverse kinematics did not reach (0 without a gait).
    pub ik_misses: usize,
    /// The picture, when asked for.
    pub svg: Option<String>,
}

/// The scenario reading's view of `spec`'s leg.
pub fn leg_of(spec: &Spec) -> scenario::Leg {
    let g = Chain::from_spec(spec).gravity;
    scenario::Leg {
        joints: spec.links.len(),
        fixed: spec.body.base == crate::Base::Fixed,
        gravity: [g.x, g.y, g.z],
    }
}

/// Simulates `spec`'s leg (its derived form, interpreted) through `scenario`, writing every
/// logged sample to `log` as a JSON line and calling `progress` with the simulated time; with
/// `plot`, the picture of the run titled so.
// `#[inline]` makes this a function the crate that calls it compiles (the command line), not
// this library: its 24 instantiations of the simulation (12 joint counts × 2 bases) were 43% of
// the library's LLVM IR (`cargo llvm-lines`: 1.30 M lines, 0.74 M without), compiled again in
// its unit-test harness.
#[inline]
pub fn simulate(
    spec: &Spec,
    scenario: &Scenario,
    log: &mut dyn Write,
    plot: Option<&str>,
    progress: &mut dyn FnMut(f64),
) -> Result<Outcome, Error> {
    let fixed = spec.body.base == crate::Base::Fixed;
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match spec.links.len() {
                $($n if fixed => run::<$n, Fixed>(spec, scenario, log, plot, progress),)*
                $($n => run::<$n, Moving>(spec, scenario, log, plot, progress),)*
                n => Err(Error::Internal { message: format!("a spec of {n} joints was read") }),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// The controllers a scenario can name, as one type (so that each joint count compiles the
/// simulation once per base).
enum Control<const N: usize> {
    Passive(Passive),
    Pd(Pd<Hold<N>, N>),
    Gait(GaitController<N>),
}

impl<K, const N: usize> Controller<K, N> for Control<N>
where
    K: GravityTerms<f64, N> + InverseDynamics<f64, N> + FootKinematics<f64, N>,
{
    fn torque(&mut self, kernel: &K, m: &Measured<'_, K, N>) -> [f64; N] {
        match self {
            Control::Passive(c) => c.torque(kernel, m),
            Control::Pd(c) => c.torque(kernel, m),
            Control::Gait(c) => c.torque(kernel, m),
        }
    }
    fn reference(&mut self, t: f64) -> Option<[f64; N]> {
        match self {
            Control::Passive(c) => Controller::<K, N>::reference(c, t),
            Control::Pd(c) => Controller::<K, N>::reference(c, t),
            Control::Gait(c) => Controller::<K, N>::reference(c, t),
        }
    }
}

/// The gait of `path`, its mid-stance point from a posture by `foot` (the tip from the body
/// frame's origin at those joint angles).
pub(crate) fn gait_of(path: &scenario::GaitPath, foot: impl FnOnce(&[f64]) -> [f64; 3]) -> Gait {
    let neutral = match &path.neutral {
        Neutral::Point(p) => *p,
        Neutral::Posture(q) => foot(q),
    };
    Gait {
        period: path.period,
        duty: path.duty,
        speed: path.speed,
        height: path.height,
        neutral,
        forward: path.forward,
        up: path.up,
    }
}

fn flags<const N: usize>(v: &Option<Vec<bool>>) -> [bool; N] {
    std::array::from_fn(|i| v.as_ref().is_none_or(|d| d.get(i).copied().unwrap_or(true)))
}

fn run<const N: usize, B: BodyInput>(
    spec: &Spec,
    scenario: &Scenario,
    log: &mut dyn Write,
    plot: Option<&str>,
    progress: &mut dyn FnMut(f64),
) -> Result<Outcome, Error>
where
    Interpreted<N, B>: Leg<f64, N, Body = B, Attitude = B>,
{
    let k = Interpreted::<N, B>::new(spec)?;
    let start = JointState { q: array(&scenario.q), qd: array(&scenario.qd) };
    let controller = match &scenario.controller {
        ControllerSpec::Passive => Control::Passive(Passive),
        ControllerSpec::Pd { reference, kp, kd, feedforward, driven } => Control::Pd(Pd {
            reference: Hold(reference.as_deref().map_or(start.q, array)),
            kp: array(kp),
            kd: array(kd),
            feedforward: *feedforward,
            driven: flags(driven),
        }),
        ControllerSpec::Gait(g) => {
            let gait = gait_of(&g.path, |q| {
                let (x0, tip) = (k.shoulder_position(), k.foot_position(&array(q)));
                [0, 1, 2].map(|i| x0[i] + tip[i])
            });
            Control::Gait(GaitController::new(gait, g.kp, g.kd, flags(&g.driven), start.q))
        }
    };
    let path = Steady {
        start: scenario.body.map_or_else(Pose::default, |b| Pose {
            position: b.position,
            rotation: b.rotation,
            velocity: b.velocity,
            ..Pose::default()
        }),
    };
    let mut sim = Simulation::new(&k, path, scenario.ground, controller, scenario.dt, scenario.integrator);
    let steps = (scenario.duration / scenario.dt).round() as u64;
    let every = scenario.log_every.max(1);
    let logged_count = steps / every + 1;
    let draw_every = logged_count.div_ceil(PLOT_SAMPLES).max(1);
    let mut drawn: Vec<Sample<N>> = Vec::new();
    let mut outcome = Outcome {
        steps,
        logged: 0,
        peak_torque: vec![0.0; N],
        peak_ground_force: 0.0,
        end: (Vec::new(), Vec::new()),
        kinetic_energy: [0.0; 2],
        ik_misses: 0,
        svg: None,
    };
    let mut written: Result<(), std::io::Error> = Ok(());
    let mut index = 0u64;
    let end = sim
        .run(&start, scenario.duration, |s| {
            for (p, t) in outcome.peak_torque.iter_mut().zip(&s.tau) {
                *p = p.max(t.abs());
            }
            let f = s.ground_force.iter().map(|x| x * x).sum::<f64>().sqrt();
            outcome.peak_ground_force = outcome.peak_ground_force.max(f);
            if index == 0 {
                outcome.kinetic_energy[0] = s.kinetic_energy;
            }
            outcome.kinetic_energy[1] = s.kinetic_energy;
            if index % every == 0 || index == steps {
                if written.is_ok() {
                    written = writeln!(log, "{}", s.json());
                }
                outcome.logged += 1;
                if plot.is_some() && (outcome.logged - 1) % draw_every == 0 {
                    drawn.push(*s);
                }
                progress(s.t);
            }
            index += 1;
        })
        .map_err(|e| Error::Simulation { message: e.to_string() })?;
    written.map_err(|source| Error::Stream { stream: crate::Stream::Output, source })?;
    if let Control::Gait(g) = &sim.controller {
        outcome.ik_misses = g.misses;
    }
    outcome.end = (end.q.to_vec(), end.qd.to_vec());
    if let Some(title) = plot {
        outcome.svg = Some(leg_sim::plot::svg(&drawn, title).map_err(|message| Error::Internal { message })?);
    }
    Ok(outcome)
}
