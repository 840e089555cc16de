//! Identification end to end on synthetic data: logs made by the numeric reference of a changed
//! leg (masses ±20 %, centres of mass moved, inertias changed; within the paper's structure and
//! off it), identified from the paper's spec, the written spec's kernel compared with the
//! changed leg at fresh states.
//!
//! Tolerances: noise-free, 1e-9 of each state's largest torque (the fit recovers the base
//! parameters to rounding, the consistent set reproduces them to 1e-12 of their scale; the
//! written values are the shortest decimal of each f64). With noise the prediction error must
//! fall as 1/√(samples): a factor 2 per 4× samples, within 1.5–2.7 (three seeds averaged).

use leg_codegen::identify::{self, Sample};
use leg_codegen::rng::Rng;
use leg_codegen::state::State;
use leg_codegen::validate::reference::Chain;
use leg_codegen::validate::sample::{Ranges, random_states};
use leg_codegen::{Base, Form, Spec};
use leg_tests::{Worst, wright};

/// The paper's leg with its masses, centres of mass and inertias changed, in its structure and
/// physical (each link's moments keep the triangle inequality: a real body's data).
fn changed_in_structure() -> Spec {
    let mut s = wright();
    for (name, factor) in [
        ("m1", 1.2),
        ("m2", 0.8),
        ("m3", 1.15),
        ("m4", 0.85),
        ("x_C2", 1.1),
        ("x_C3", 0.9),
        ("x_C4", 1.2),
        ("I2_11", 1.3),
        ("I2_22", 0.9),
        ("I2_33", 0.9),
        ("I3_11", 1.5),
        ("I3_22", 1.1),
        ("I3_33", 1.1),
        ("I4_11", 1.2),
        ("I4_22", 0.8),
        ("I4_33", 0.8),
    ] {
        let v = s.parameters.iter().find(|p| p.name == name).expect("a parameter").value;
        s = s.with_parameter(name, v * factor).expect("a parameter");
    }
    s
}

/// Logged samples of `chain` on `base`: random states, the reference's torques plus noise.
fn log(chain: &Chain, base: Base, n: usize, seed: u64, noise: f64) -> Vec<Sample> {
    let mut rng = Rng::new(seed ^ 0xABCD);
    let mut xs = random_states(chain, base, &Ranges::for_leg(chain), n, seed);
    for x in &mut xs {
        x.tau = chain.rnea(x).tau.iter().map(|t| t + noise * gaussian(&mut rng)).collect();
    }
    xs
}

/// A standard normal draw (Box–Muller).
fn gaussian(rng: &mut Rng) -> f64 {
    let (u, v) = (rng.unit().max(1e-300), rng.unit());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// The largest inverse-dynamics error of the written spec's kernel (in `form`) against `truth`
/// at fresh states, relative to each state's largest torque.
fn prediction_error(written: &str, truth: &Chain, base: Base, form: Form) -> f64 {
    let spec = leg_codegen::parse_spec(written, "identified.yaml".as_ref())
        .unwrap_or_else(|e| panic!("{e}\n{written}"));
    let model = leg_codegen::compile(&spec, &leg_codegen::Options { form, ..Default::default() }.on(base))
        .expect("compiles");
    let tau =
        &model.standard(leg_codegen::interface::Id::InverseDynamics).expect("inverse dynamics").value.nodes;
    let mut worst = 0.0f64;
    for x in random_states(truth, base, &Ranges::for_leg(truth), 1000, 777) {
        let got = model.graph.eval(tau, &|k| x.input(k).unwrap_or(0.0));
        let want = truth.rnea(&x).tau;
        let scale = want.iter().fold(1.0f64, |m, t| m.max(t.abs()));
        for (g, w) in got.iter().zip(&want) {
            worst = worst.max((g - w).abs() / scale);
        }
    }
    worst
}

fn source() -> String {
    std::fs::read_to_string(leg_tests::spec_path("wright1999.yaml")).expect("spec text")
}

#[test]
fn noise_free_data_within_the_papers_structure_give_the_leg_back_with_its_formulas() {
    let truth = Chain::from_spec(&changed_in_structure());
    let spec = wright();
    let base = spec.body.base;
    let found = identify::identify(
        &spec,
        &identify::Setup::new(&spec, base).expect("set-up"),
        &log(&truth, base, 2000, 1, 0.0),
        &source(),
        "synthetic.jsonl",
    )
    .expect("identifies");
    eprintln!(
        "within the structure: condition {:.1}, residual RMS {:?}, reproduction {:.1e}",
        found.fit.condition, found.fit.rms, found.full.reproduction
    );
    assert!(found.spec.kept_formulas, "{:?}", found.spec.reasons);
    let mut w = Worst::new("within the structure: written spec (paper form) vs the changed leg", 1e-9);
    w.see(prediction_error(&found.spec.text, &truth, base, Form::Paper), 0);
    w.assert();
    let mut w = Worst::new("within the structure: written spec (derived form) vs the changed leg", 1e-9);
    w.see(prediction_error(&found.spec.text, &truth, base, Form::Derived), 0);
    w.assert();
    // Every link physically consistent (some may sit on the edge of the consistent set: the
    // nearest set that reproduces the data can be a body with a vanishing principal moment).
    for k in 0..4 {
        assert!(
            identify::consistent::is_consistent(&identify::link(&found.full.pi, k), 1e-9),
            "link {}",
            k + 1
        );
    }
}

#[test]
fn noise_free_data_off_the_structure_give_a_derived_form_spec_that_says_why() {
    // Off-axis centres of mass and products of inertia: the paper's formulas cannot hold them.
    let mut truth = Chain::from_spec(&changed_in_structure());
    truth.links[2].com.y = 0.012;
    truth.links[1].com.z = -0.008;
    truth.links[3].inertia[(0, 1)] = 1e-5;
    truth.links[3].inertia[(1, 0)] = 1e-5;
    truth.links[1].inertia[(1, 2)] = -1e-5;
    truth.links[1].inertia[(2, 1)] = -1e-5;
    let spec = wright();
    let base = spec.body.base;
    let found = identify::identify(
        &spec,
        &identify::Setup::new(&spec, base).expect("set-up"),
        &log(&truth, base, 2000, 2, 0.0),
        &source(),
        "synthetic.jsonl",
    )
    .expect("identifies");
    assert!(!found.spec.kept_formulas);
    eprintln!("off the structure, the written spec says: {:#?}", found.spec.reasons);
    assert!(found.spec.reasons.iter().any(|r| r.contains("centre of mass")), "{:?}", found.spec.reasons);
    assert!(found.spec.text.contains("Derived form"));
    let mut w = Worst::new("off the structure: written spec (derived form) vs the changed leg", 1e-9);
    w.see(prediction_error(&found.spec.text, &truth, base, Form::Derived), 0);
    w.assert();
}

#[test]
fn the_error_falls_as_one_over_the_square_root_of_the_samples() {
    let truth = Chain::from_spec(&changed_in_structure());
    let spec = wright();
    let base = spec.body.base;
    let problem = identify::Setup::new(&spec, base).expect("set-up");
    let beta_true = problem.base_parameters.of(&identify::spec_parameters(&changed_in_structure()));
    let scales =
        identify::consistent::beta_scales(&problem.base_parameters, &spec, &identify::spec_parameters(&spec));
    // 0.5 N·m of torque noise; the β error relative to each β's scale, RMS over β.
    let error = |m: usize, seed: u64| {
        let fit = identify::fit::fit(&problem, &log(&truth, base, m, seed, 0.5)).expect("fits");
        let e: f64 =
            fit.beta.iter().zip(&beta_true).zip(&scales).map(|((b, t), s)| ((b - t) / s).powi(2)).sum();
        (e / beta_true.len() as f64).sqrt()
    };
    let sizes = [500, 2000, 8000];
    let errors: Vec<f64> =
        sizes.iter().map(|&m| (0..3).map(|s| error(m, 10 + s)).sum::<f64>() / 3.0).collect();
    for (m, e) in sizes.iter().zip(&errors) {
        eprintln!(
            "{m:>5} samples, 0.5 N·m noise: RMS β error {e:.3e} of scale (×√M = {:.3})",
            e * (*m as f64).sqrt()
        );
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.5..2.7).contains(&ratio), "error ratio per 4× samples {ratio:.2}: {errors:?}");
    }
}

#[test]
fn a_designed_trajectory_identifies_the_leg_on_a_rig() {
    use identify::excite::{Settings, design};
    let truth = Chain::from_spec(&changed_in_structure());
    let spec = wright();
    let t = design(&spec, &Settings { iterations: 150, ..Settings::default() }).expect("designs");
    eprintln!("excitation: condition number {:.1} over one {} s period", t.condition, t.period);
    let lines = t.json_lines(20.0);
    let samples: Vec<State> = identify::Setup::new(&spec, Base::Fixed)
        .expect("set-up")
        .read_samples(&lines.replace('}', ",\"tau\":[0,0,0,0]}"))
        .expect("the trajectory reads as rig data")
        .into_iter()
        .map(|mut x| {
            x.tau = truth.rnea(&x).tau;
            x
        })
        .collect();
    // Every sample within the joint limits (the whole circle for this leg).
    assert!(samples.iter().all(|x| x.q.iter().all(|q| q.abs() <= std::f64::consts::PI)));
    let found = identify::identify(
        &spec,
        &identify::Setup::new(&spec, Base::Fixed).expect("set-up"),
        &samples,
        &source(),
        "trajectory.jsonl",
    )
    .expect("identifies");
    let mut w = Worst::new("rig: written spec vs the changed leg on the rig", 1e-9);
    w.see(prediction_error(&found.spec.text, &truth, Base::Fixed, Form::Derived), 0);
    w.assert();
}

/// The paper's leg driven through harmonic drives (N = 50 to 80, rotors of 1.5e-5 to 3e-5
/// kg·m², the full rotor model) with viscous and smooth Coulomb friction of a walking robot's
/// gearboxes; `truth` is the same leg with every drive value changed by −30 % to +40 %.
fn geared_wright(truth: bool) -> Spec {
    use leg_codegen::spec::{Actuator, CoulombLaw, Quantity, RotorInertia, RotorModel};
    let mut s = wright();
    for (i, l) in s.links.iter_mut().enumerate() {
        let k = i as f64;
        let f = |up: f64| if truth { up } else { 1.0 };
        l.actuator = Some(Actuator {
            gear_ratio: Quantity::Number(50.0 + 10.0 * k),
            inertia: RotorInertia::Rotor(Quantity::Number(1.5e-5 * (1.0 + 0.3 * k) * f(1.3 - 0.2 * k))),
            rotor_axis: None,
            rotor_model: RotorModel::Full,
            viscous: Quantity::Number((0.4 + 0.1 * k) * f(0.7 + 0.2 * k)),
            coulomb: Quantity::Number((1.5 + 0.5 * k) * f(1.4 - 0.25 * k)),
            coulomb_law: CoulombLaw::Tanh(Quantity::Number(0.05)),
            torque_constant: None,
        });
    }
    s
}

/// A log of a geared leg with friction (noise 0.5 N·m): every base parameter that holds a
/// drive's armature, viscous or Coulomb friction is found within 3 of its standard errors of
/// the true leg's, the written spec's kernel gives the true leg's torques at fresh states to
/// a fraction of the noise, and the rigid leg's model of the same log leaves a residual at least
/// five times larger.
#[test]
fn a_geared_leg_with_friction_is_identified_with_its_drives() {
    let (spec, truth_spec) = (geared_wright(false), geared_wright(true));
    let truth = Chain::from_spec(&truth_spec);
    let base = spec.body.base;
    let mut samples = log(&truth, base, 4000, 41, 0.0);
    let mut rng = Rng::new(0x23);
    for x in &mut samples {
        x.tau = truth.inverse_dynamics(x).iter().map(|t| t + 0.5 * gaussian(&mut rng)).collect();
    }
    let setup = identify::Setup::new(&spec, base).expect("set-up");
    let b = &setup.base_parameters;
    let found = identify::identify(&spec, &setup, &samples, &source(), "geared.jsonl").expect("identifies");
    let want = b.of(&identify::spec_parameters(&truth_spec));
    let mut drives = 0;
    for (i, terms) in b.map.iter().enumerate() {
        if !terms.iter().any(|&(c, _)| c >= 40) {
            continue;
        }
        drives += 1;
        let (got, se) = (found.fit.beta[i], found.fit.std_error[i]);
        eprintln!(
            "{}: {got:.5e} ± {se:.1e}, true {:.5e} ({:+.2} σ)",
            b.describe()[i],
            want[i],
            (got - want[i]) / se
        );
        assert!(
            (got - want[i]).abs() <= 3.0 * se,
            "{}: {got:e} ± {se:e}, true {:e}",
            b.describe()[i],
            want[i]
        );
    }
    assert_eq!(drives, 12, "every drive's three parameters are base parameters or in one");
    // The written spec's kernel against the true leg at fresh states.
    let written = leg_codegen::parse_spec(&found.spec.text, "identified.yaml".as_ref()).expect("reads back");
    let model = leg_codegen::compile(&written, &leg_codegen::Options::derived()).expect("compiles");
    let tau = &model.standard(leg_codegen::interface::Id::InverseDynamics).expect("τ").value.nodes;
    let (mut sq, mut count) = (0.0, 0);
    for x in random_states(&truth, base, &Ranges::for_leg(&truth), 500, 99) {
        let got = model.graph.eval(tau, &|k| x.input(k).unwrap_or(0.0));
        for (g, w) in got.iter().zip(truth.inverse_dynamics(&x)) {
            sq += (g - w) * (g - w);
            count += 1;
        }
    }
    let prediction = (sq / count as f64).sqrt();
    // The rigid leg's model of the same log.
    let rigid = wright();
    let rigid_fit =
        identify::fit::fit(&identify::Setup::new(&rigid, base).expect("set-up"), &samples).expect("fits");
    let rms = |r: &[f64]| (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    let (with, without) = (rms(&found.fit.rms), rms(&rigid_fit.rms));
    eprintln!(
        "geared leg: residual RMS {with:.3} N·m with the drives, {without:.3} without ({:.1}×); prediction RMS error at fresh states {prediction:.3} N·m",
        without / with
    );
    assert!(without >= 5.0 * with, "without the drives' columns {without} against {with}");
    // The noise is 0.5 N·m; the fit's own error at fresh states is a fraction of it.
    assert!(prediction < 0.1, "prediction RMS error {prediction} N·m");
}
