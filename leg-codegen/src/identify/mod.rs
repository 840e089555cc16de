//! Identification of a leg's inertial parameters from logged motion.
//!
//! The torques are linear in the base parameters, τ = Y_b(q, q̇, q̈, body) β + known (the
//! generator's `base_regressor` and `known_torques`), so logged torques give β by weighted least
//! squares ([`fit`]). The full set π is then chosen physically consistent by construction (the
//! log-Cholesky parametrisation of each link's pseudo-inertia) and nearest the spec's current
//! values among those that reproduce β ([`consistent`]). [`write`] turns it into a spec that
//! regenerates a kernel; [`excite`] designs a trajectory that excites every base parameter,
//! and [`plot`] draws measured against predicted torques.

pub mod consistent;
pub mod excite;
pub mod fit;
pub mod plot;
pub mod write;

use crate::eval::Evaluator;
use crate::interface::Form;
use crate::lower::Model;
use crate::mechanics::regressor::{BaseParameters, PER_LINK, inertial_parameters};
use crate::validate::sample::State;
use crate::{Base, Error, ParamMode, Spec};

/// One logged sample: the state (its `tau` the measured total joint torque, as
/// `inverse_dynamics` defines it).
pub type Sample = State;

/// A spec's kernel as identification needs it: the base regressor and the known torques on the
/// data's base.
pub struct Problem {
    model: Model,
    base_regressor: Vec<crate::ir::NodeId>,
    known: Vec<crate::ir::NodeId>,
    /// The chain's base parameters on that base.
    pub base_parameters: BaseParameters,
    /// The joint count.
    pub dof: usize,
}

impl Problem {
    /// The problem of `spec` on `base` (a rig's data: [`Base::Fixed`]).
    pub fn new(spec: &Spec, base: Base) -> Result<Problem, Error> {
        let model = crate::compile(&spec.with_base(base), ParamMode::Baked, Form::Derived)?;
        let nodes = |name: &str| model.output(name).map(|o| o.value.nodes.clone()).unwrap_or_default();
        let (base_regressor, known) = (nodes("base_regressor"), nodes("known_torques"));
        let base_parameters = model.kernel.base_parameters.clone().ok_or_else(|| Error::Format {
            message: "the derived form found no base parameters (a generator bug)".into(),
        })?;
        let dof = model.kernel.dof;
        Ok(Problem { model, base_regressor, known, base_parameters, dof })
    }

    /// The base the data come from.
    pub fn base(&self) -> Base {
        self.model.kernel.base
    }

    /// Y_b (n × b, row-major) and the known torques at `x`.
    pub fn rows(&self, x: &State) -> (Vec<f64>, Vec<f64>) {
        let roots: Vec<_> = self.base_regressor.iter().chain(&self.known).copied().collect();
        let v = self.model.graph.eval(&roots, &|key| x.input(key).unwrap_or(0.0));
        let (y, k) = v.split_at(self.base_regressor.len());
        (y.to_vec(), k.to_vec())
    }
}

/// Reads JSON lines of logged samples: the fields `leg-codegen eval` takes for the regressor on
/// `base` (q, qd, qdd and, on a moving base, the body's), `tau` required, `fg` optional (zero:
/// the foot in the air), a time stamp `t` ignored. Every bad line is reported, with its number.
pub fn read_samples(spec: &Spec, base: Base, text: &str) -> Result<Vec<Sample>, Error> {
    let parser = Evaluator::new(&spec.with_base(base), Form::Derived, Some(&["base_regressor".to_string()]))?;
    let mut samples = Vec::new();
    let mut bad = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let has_tau =
            serde_json::from_str::<serde_json::Value>(line).ok().is_some_and(|v| v.get("tau").is_some());
        match parser.parse(line) {
            Ok(_) if !has_tau => bad.push(format!("line {}: no `tau` (the measured joint torques)", n + 1)),
            Ok(s) => samples.push(s),
            Err(e) => bad.push(format!("line {}: {e}", n + 1)),
        }
    }
    if !bad.is_empty() {
        return Err(Error::Data { problems: bad });
    }
    Ok(samples)
}

/// The spec's own inertial parameters, π (10 per link, in the regressor's order).
pub fn spec_parameters(spec: &Spec) -> Vec<f64> {
    spec.links
        .iter()
        .flat_map(|l| {
            let com = spec.vector(&l.com);
            let inertia = std::array::from_fn(|r| std::array::from_fn(|c| spec.value(&l.inertia[r][c])));
            inertial_parameters(spec.value(&l.mass), com, inertia)
        })
        .collect()
}

/// What identification found.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The fit of the base parameters.
    pub fit: fit::Fit,
    /// The physically consistent full set nearest the spec's values that reproduces the fit.
    pub full: consistent::Consistent,
    /// The spec text written, and why it has the form it has.
    pub spec: write::Written,
}

/// Identifies `spec`'s leg on `base` from `samples`: the base parameters, a physically
/// consistent full set, and the spec that carries it (`data` names the log in its header).
pub fn identify(
    spec: &Spec,
    base: Base,
    samples: &[Sample],
    source: &str,
    data: &str,
) -> Result<Identified, Error> {
    let problem = Problem::new(spec, base)?;
    let fit = fit::fit(&problem, samples)?;
    let prior = spec_parameters(spec);
    let full = consistent::nearest(&problem.base_parameters, &fit, &prior, spec)?;
    let spec_text = write::spec(spec, source, data, &problem, &fit, &full);
    Ok(Identified { fit, full, spec: spec_text })
}

/// Link k's ten parameters of a full set.
pub fn link(pi: &[f64], k: usize) -> [f64; PER_LINK] {
    std::array::from_fn(|p| pi[k * PER_LINK + p])
}
