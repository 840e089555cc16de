//! Identification of a leg's inertial parameters from logged motion.
//!
//! The torques are linear in the base parameters, τ = Y_b(q, q̇, q̈, body) β + known (the
//! generator's `base_regressor` and `known_torques`), so logged torques give β by weighted least
//! squares ([`fit`]). The full set π is then chosen physically consistent by construction (the
//! log-Cholesky parametrisation of each link's pseudo-inertia) and nearest the spec's current
//! values among those that reproduce β ([`consistent`]). [`write`](mod@write) turns it into a spec that
//! regenerates a kernel; [`excite`] designs a trajectory that excites every base parameter,
//! and [`plot`] draws measured against predicted torques.

pub mod consistent;
pub mod excite;
pub mod fit;
pub mod plot;
pub mod write;

use crate::eval::Evaluator;
use crate::interface::Id;
use crate::mechanics::regressor::{BaseParameters, PER_LINK, inertial_parameters};
use crate::problem::{Data, DataProblem};
use crate::state::State;
use crate::{Base, Error, Options, Spec};

/// One logged sample: the state (its `tau` the measured total joint torque, as
/// `inverse_dynamics` defines it).
pub type Sample = State;

/// What identifying one spec's leg on one base needs, compiled once: the base regressor and
/// the known torques of the derived kernel, and the reader of logged lines.
pub struct Setup {
    parser: Evaluator,
    base_regressor: Vec<crate::ir::NodeId>,
    known: Vec<crate::ir::NodeId>,
    /// The chain's base parameters on that base.
    pub base_parameters: BaseParameters,
    /// The joint count.
    pub dof: usize,
}

impl Setup {
    /// The set-up of `spec` on `base` (a rig's data: [`Base::Fixed`]).
    pub fn new(spec: &Spec, base: Base) -> Result<Setup, Error> {
        // Lines need the regressor's fields; `fg` (of the known torques) may be left out.
        let parser =
            Evaluator::new(spec, &Options::derived().on(base), Some(&["base_regressor".to_string()]))?;
        let model = parser.model();
        let nodes = |id: Id| {
            model
                .standard(id)
                .map(|o| o.value.nodes.clone())
                .ok_or_else(|| Error::Internal { message: format!("the derived form has no {id:?}") })
        };
        let (base_regressor, known) = (nodes(Id::BaseRegressor)?, nodes(Id::KnownTorques)?);
        let base_parameters =
            model.kernel.base_parameters.clone().ok_or_else(|| Error::Internal {
                message: "the derived form found no base parameters".into(),
            })?;
        let dof = model.kernel.dof;
        Ok(Setup { parser, base_regressor, known, base_parameters, dof })
    }

    /// The base the data come from.
    pub fn base(&self) -> Base {
        self.parser.model().kernel.base
    }

    /// Y_b (n × b, row-major) and the known torques at `x`.
    pub fn rows(&self, x: &State) -> (Vec<f64>, Vec<f64>) {
        let roots: Vec<_> = self.base_regressor.iter().chain(&self.known).copied().collect();
        let v = self.parser.model().graph.eval(&roots, &|key| x.input(key).unwrap_or(0.0));
        let (y, k) = v.split_at(self.base_regressor.len());
        (y.to_vec(), k.to_vec())
    }

    /// Reads JSON lines of logged samples: the fields `leg-codegen eval` takes for the
    /// regressor on this base (q, qd, qdd and, on a moving base, the body's), `tau` required,
    /// `fg` optional (zero: the foot in the air), a time stamp `t` ignored, every value within
    /// [`limits`]. Every bad line is reported, with its number (the first hundred).
    pub fn read_samples(&self, text: &str) -> Result<Vec<Sample>, Error> {
        let mut samples = Vec::new();
        let mut bad = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let read = crate::eval::object(line).and_then(|obj| {
                let s = self.parser.state(&obj)?;
                if !obj.contains_key("tau") {
                    return Err(Data::NoTorque.of("tau"));
                }
                within_limits(&s)?;
                Ok(s)
            });
            match read {
                Ok(s) => samples.push(s),
                Err(e) => bad.push(e.at(n + 1)),
            }
            if bad.len() >= 100 {
                return Err(Error::Data { problems: bad, stopped_at: Some(n + 1) });
            }
        }
        if !bad.is_empty() {
            return Err(Error::Data { problems: bad, stopped_at: None });
        }
        Ok(samples)
    }
}

/// A log file's text: within the size limit, every line UTF-8 (each one that is not is
/// reported with its number).
pub fn read_log(path: &std::path::Path) -> Result<String, Error> {
    use std::io::Read;
    let io = |source| Error::Io { path: path.to_path_buf(), source };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(crate::source::MAX_FILE + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > crate::source::MAX_FILE {
        let limit = crate::source::MAX_FILE >> 20;
        return Err(Error::Data {
            problems: vec![Data::TooLarge { limit_mib: limit }.into()],
            stopped_at: None,
        });
    }
    let bad: Vec<DataProblem> = bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter_map(|(i, line)| {
            std::str::from_utf8(line).err().map(|e| {
                let at = e.valid_up_to();
                DataProblem::from(Data::NotUtf8 { at: at + 1, byte: line[at] }).at(i + 1)
            })
        })
        .collect();
    if !bad.is_empty() {
        return Err(Error::Data { problems: bad, stopped_at: None });
    }
    let text = String::from_utf8(bytes).unwrap_or_default();
    Ok(crate::source::without_bom(&text).to_string())
}

/// The largest magnitudes a logged sample may hold, SI units: beyond any robot's, small enough
/// that the regressor's products stay far inside f64.
pub mod limits {
    /// A joint angle, rad (a continuous joint may wind up).
    pub const ANGLE: f64 = 1e4;
    /// A joint or body rate, rad/s.
    pub const RATE: f64 = 1e4;
    /// A joint or body (angular) acceleration, rad/s² or m/s².
    pub const ACCELERATION: f64 = 1e7;
    /// A joint torque, N·m.
    pub const TORQUE: f64 = 1e9;
    /// A ground force, N.
    pub const FORCE: f64 = 1e9;
}

/// A sample's values within [`limits`].
fn within_limits(s: &Sample) -> Result<(), DataProblem> {
    let fields: [(&str, &[f64], f64, &str); 11] = [
        ("q", &s.q, limits::ANGLE, "rad"),
        ("qd", &s.qd, limits::RATE, "rad/s"),
        ("qdd", &s.qdd, limits::ACCELERATION, "rad/s²"),
        ("tau", &s.tau, limits::TORQUE, "N·m"),
        ("omega0", &s.omega0, limits::RATE, "rad/s"),
        ("alpha0", &s.alpha0, limits::ACCELERATION, "rad/s²"),
        ("r0dd", &s.r0dd, limits::ACCELERATION, "m/s²"),
        ("fg", &s.fg, limits::FORCE, "N"),
        ("fg_foot", &s.fg_foot, limits::FORCE, "N"),
        ("euler_d", &s.euler_d, limits::RATE, "rad/s"),
        ("euler_dd", &s.euler_dd, limits::ACCELERATION, "rad/s²"),
    ];
    for (field, values, max, unit) in fields {
        if let Some((i, &value)) = values.iter().enumerate().find(|(_, v)| v.abs() > max) {
            return Err(Data::Magnitude { entry: i + 1, value, max, unit }.of(field));
        }
    }
    Ok(())
}

/// The spec's own parameters π, in the regressor's order: 10 per link, then for each joint
/// with a drive its reflected armature N² I_rotor, viscous and Coulomb friction.
pub fn spec_parameters(spec: &Spec) -> Vec<f64> {
    let links = spec.links.iter().flat_map(|l| {
        let com = spec.vector(&l.com);
        let inertia = std::array::from_fn(|r| std::array::from_fn(|c| spec.value(&l.inertia[r][c])));
        inertial_parameters(spec.value(&l.mass), com, inertia)
    });
    let drives = spec
        .links
        .iter()
        .filter_map(|l| l.actuator.as_ref())
        .flat_map(|a| [armature(spec, a), spec.value(&a.viscous), spec.value(&a.coulomb)]);
    links.chain(drives).collect()
}

/// A drive's reflected armature N² I_rotor (or its `armature`), kg·m².
pub fn armature(spec: &Spec, a: &crate::spec::Actuator) -> f64 {
    use crate::spec::RotorInertia;
    match a.inertia {
        RotorInertia::None => 0.0,
        RotorInertia::Armature(v) => spec.value(&v),
        RotorInertia::Rotor(v) => spec.value(&a.gear_ratio).powi(2) * spec.value(&v),
    }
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
    /// The chain's base parameters the fit is of.
    pub base_parameters: BaseParameters,
}

/// Identifies `spec`'s leg on `setup`'s base from `samples`: the base parameters, a physically
/// consistent full set, and the spec that carries it (`data` names the log in its header).
pub fn identify(
    spec: &Spec,
    setup: &Setup,
    samples: &[Sample],
    source: &str,
    data: &str,
) -> Result<Identified, Error> {
    let fit = fit::fit(setup, samples)?;
    let prior = spec_parameters(spec);
    let full = consistent::nearest(&setup.base_parameters, &fit, &prior, spec)?;
    let count = setup.base_parameters.count();
    if full.chi2.is_nan() || full.chi2 > CHI2_LIMIT * count as f64 {
        return Err(Error::Identification {
            message: format!(
                "no physically consistent leg reproduces these torques (χ² {:.3e} for {count} base parameters, where a real leg's data give about {count}): check the sign of `tau` (inverse_dynamics' convention: the torque the joint applies), its units (N·m) and that the log is of this leg",
                full.chi2
            ),
        });
    }
    let written = write::spec(spec, source, data, setup, &fit, &full);
    verify(spec, &written, setup, &fit, &full)?;
    Ok(Identified { fit, full, spec: written, base_parameters: setup.base_parameters.clone() })
}

/// The largest χ² per base parameter of the consistent set nearest the fit that identification
/// accepts. Data of a real leg put it near 1 (the fit's own noise); torques of the wrong sign or
/// scale put it at 1e15 and beyond, where no leg's inertials explain them.
pub const CHI2_LIMIT: f64 = 1e6;

/// The written spec must read back as any spec does, and its inertials must be the ones the
/// fit found (to 1e-6 of each link's scales, the written digits' precision).
fn verify(
    spec: &Spec,
    written: &write::Written,
    setup: &Setup,
    fit: &fit::Fit,
    full: &consistent::Consistent,
) -> Result<(), Error> {
    // Values a spec cannot hold (beyond its limits, inertias on the edge of consistency) come
    // from the data: said so, not written.
    let back = crate::parse_spec(&written.text, &spec.path).map_err(|e| Error::Identification {
        message: format!("the identified values make no valid spec (check the units of `tau`): {e}"),
    })?;
    let pi = spec_parameters(&back);
    let scales = consistent::beta_scales(&setup.base_parameters, spec, &spec_parameters(spec));
    let weight = consistent::chi2_weights(fit, &scales);
    let (want, got) = (setup.base_parameters.of(&full.pi), setup.base_parameters.of(&pi));
    let off = want.iter().zip(&got).zip(&scales).map(|((a, b), s)| (a - b).abs() / s).fold(0.0f64, f64::max);
    let chi2: f64 = got.iter().zip(&fit.beta).zip(&weight).map(|((b, t), w)| ((b - t) / w).powi(2)).sum();
    let count = setup.base_parameters.count() as f64;
    if off > 1e-6 && chi2 > full.chi2 + count + 3.0 * (2.0 * count).sqrt() {
        return Err(Error::Internal {
            message: format!(
                "identification wrote a spec whose base parameters differ from the fit's by {off:.1e} of their scale (χ² {chi2:.3e} against {:.3e})",
                full.chi2
            ),
        });
    }
    Ok(())
}

/// Link k's ten parameters of a full set.
pub fn link(pi: &[f64], k: usize) -> [f64; PER_LINK] {
    std::array::from_fn(|p| pi[k * PER_LINK + p])
}
