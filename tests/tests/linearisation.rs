//! Linearisation and identification outputs: the exact derivatives of the dynamics, the
//! inertial-parameter regressor and the base parameters.
//!
//! - Derivatives against the reference (five-point differences of its torques; forward
//!   dynamics' as −H⁻¹ ∂τ/∂x at its q̈) at 10,000 states for the paper's leg (both forms), the
//!   quadruped and the planar leg: within the interface's 1e-7 of scale (the differences' own
//!   error is ~1e-11).
//! - The kernels' own central differences against their exact derivatives, over step sizes:
//!   the error falls as h² until rounding (ε/h) takes over, with its floor near h = 1e-5.
//! - Y π + known = inverse dynamics on every spec, and Y_b β = Y π with β = P π: 1e-12 of scale
//!   (two f64 evaluations of the same torques by different sums).

use leg_codegen::mechanics::regressor::{PER_LINK, inertial_parameters};
use leg_codegen::state::State;
use leg_codegen::validate::reference::Chain;
use leg_codegen::{Form, Spec};
use leg_kernel::{Euler321, planar3, quadruped, wright1999_derived};
use leg_tests::{Outputs, Worst, against_reference, flat, samples, typed};

const STATES: usize = 10_000;

macro_rules! derivatives {
    ($k:path, $n:literal, $x:expr) => {{
        use $k as k;
        let a = typed::<f64, $n, Euler321<f64>>($x);
        let out: Outputs = vec![
            ("inverse_dynamics_dq", flat(k::inverse_dynamics_dq(&a.state, &a.qdd, &a.body, &a.force))),
            ("inverse_dynamics_dqd", flat(k::inverse_dynamics_dqd(&a.state, &a.qdd, &a.body, &a.force))),
            ("inverse_dynamics_dbody", flat(k::inverse_dynamics_dbody(&a.state, &a.qdd, &a.body, &a.force))),
            ("forward_dynamics_dq", flat(k::forward_dynamics_dq(&a.state, &a.tau, &a.body, &a.force))),
            ("forward_dynamics_dqd", flat(k::forward_dynamics_dqd(&a.state, &a.tau, &a.body, &a.force))),
            ("forward_dynamics_dtau", flat(k::forward_dynamics_dtau(&a.state, &a.tau, &a.body, &a.force))),
        ];
        out
    }};
}

fn chain_of(name: &str) -> Chain {
    Chain::from_spec(&leg_tests::spec(name))
}

#[test]
fn derivatives_match_the_reference() {
    // The paper form's are checked with the other kernels in tests/kernel.rs.
    let chain = chain_of("wright1999");
    against_reference(&chain, &samples(&chain, STATES, 61), 1e-7, "wright1999 derived", |x| {
        derivatives!(wright1999_derived, 4, x)
    });
    let chain = chain_of("quadruped");
    against_reference(&chain, &samples(&chain, STATES, 62), 1e-7, "quadruped", |x| {
        derivatives!(quadruped, 3, x)
    });
    let chain = chain_of("planar3");
    against_reference(&chain, &samples(&chain, STATES, 63), 1e-7, "planar3", |x| derivatives!(planar3, 3, x));
}

#[test]
fn central_differences_of_the_kernels_converge_to_the_exact_derivatives() {
    use wright1999_derived as k;
    let chain = chain_of("wright1999");
    let xs = samples(&chain, 200, 64);
    eprintln!("h        ∂τ/∂q    ∂τ/∂q̇    ∂q̈/∂q    ∂q̈/∂τ   (largest |difference − exact| / scale)");
    let mut errors = Vec::new();
    for e in 1..=9 {
        let h = 10f64.powi(-e);
        let mut worst = [0.0f64; 4];
        for x in &xs {
            let a = typed::<f64, 4, Euler321<f64>>(x);
            let exact = [
                flat(k::inverse_dynamics_dq(&a.state, &a.qdd, &a.body, &a.force)),
                flat(k::inverse_dynamics_dqd(&a.state, &a.qdd, &a.body, &a.force)),
                flat(k::forward_dynamics_dq(&a.state, &a.tau, &a.body, &a.force)),
                flat(k::forward_dynamics_dtau(&a.state, &a.tau, &a.body, &a.force)),
            ];
            for (w, (which, exact)) in worst.iter_mut().zip(exact.iter().enumerate()) {
                let f = |s: &k::JointState<f64>, tau: &[f64; 4]| -> [f64; 4] {
                    if which < 2 {
                        k::inverse_dynamics(s, &a.qdd, &a.body, &a.force)
                    } else {
                        k::forward_dynamics(s, tau, &a.body, &a.force)
                    }
                };
                let scale = exact.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
                for j in 0..4 {
                    let (mut up, mut down) = ((a.state, a.tau), (a.state, a.tau));
                    match which {
                        0 | 2 => (up.0.q[j], down.0.q[j]) = (up.0.q[j] + h, down.0.q[j] - h),
                        1 => (up.0.qd[j], down.0.qd[j]) = (up.0.qd[j] + h, down.0.qd[j] - h),
                        _ => (up.1[j], down.1[j]) = (up.1[j] + h, down.1[j] - h),
                    }
                    let (fu, fd) = (f(&up.0, &up.1), f(&down.0, &down.1));
                    for i in 0..4 {
                        let d = (fu[i] - fd[i]) / (2.0 * h);
                        *w = w.max((d - exact[i * 4 + j]).abs() / scale);
                    }
                }
            }
        }
        eprintln!("1e-{e}    {:.1e}  {:.1e}  {:.1e}  {:.1e}", worst[0], worst[1], worst[2], worst[3]);
        errors.push(worst);
    }
    // The V of a consistent derivative: truncation (h²) on the left, rounding (ε/h) on the
    // right, the floor in between within 1e-8 of scale. ∂τ/∂q̇ (τ quadratic in q̇) and ∂q̈/∂τ
    // (q̈ affine in τ) have no truncation error at all.
    for k in 0..4 {
        let floor = errors.iter().map(|w| w[k]).fold(f64::INFINITY, f64::min);
        assert!(floor < 1e-8, "derivative {k}: best central difference {floor:e}");
        assert!(errors[8][k] > floor, "rounding grows at h = 1e-9");
    }
    for k in [0, 2] {
        assert!(errors[0][k] > 100.0 * errors[3][k], "truncation falls as h²: {:?}", errors);
    }
}

/// π of a chain: each link's ten parameters from its numbers.
fn full_parameters(chain: &Chain) -> Vec<f64> {
    chain
        .links
        .iter()
        .flat_map(|l| {
            let ic = std::array::from_fn(|r| std::array::from_fn(|c| l.inertia[(r, c)]));
            inertial_parameters(l.mass, l.com.into(), ic)
        })
        .collect()
}

fn every_spec() -> Vec<Spec> {
    let mut specs: Vec<Spec> = ["wright1999", "wright1999_offaxis", "planar3", "quadruped"]
        .iter()
        .map(|n| leg_tests::spec(n))
        .collect();
    for name in ["light_links", "quadruped_urdf_style", "seven_joints"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("specs/{name}.yaml"));
        specs.push(leg_codegen::load_spec(&path).unwrap_or_else(|e| panic!("{e}")));
    }
    specs
}

#[test]
fn the_regressor_times_the_parameters_is_inverse_dynamics_on_every_spec() {
    for spec in every_spec() {
        let model =
            leg_codegen::compile(&spec, &leg_codegen::Options { form: Form::Derived, ..Default::default() })
                .expect("derives");
        let chain = Chain::from_spec(&spec);
        let n = chain.dof();
        let pi = full_parameters(&chain);
        let base = model.kernel.base_parameters.clone().expect("the derived form finds them");
        let beta = base.of(&pi);
        let node = |name: &str| model.output(name).unwrap_or_else(|| panic!("{name}")).value.nodes.clone();
        let (y, known, tau, yb) =
            (node("regressor"), node("known_torques"), node("inverse_dynamics"), node("base_regressor"));
        let roots: Vec<_> = [&y, &known, &tau, &yb].into_iter().flatten().copied().collect();
        let mut full = Worst::new(format!("{}: Y π + known − τ", spec.name), 1e-12);
        let mut reduced = Worst::new(format!("{}: Y_b β − Y π", spec.name), 1e-12);
        let b = base.count();
        for (k, x) in samples(&chain, STATES, 65).iter().enumerate() {
            let v = model.graph.eval(&roots, &|key| x.input(key).unwrap_or(0.0));
            let (vy, rest) = v.split_at(n * PER_LINK * n);
            let (vk, rest) = rest.split_at(n);
            let (vt, vyb) = rest.split_at(n);
            let scale = vt.iter().fold(1.0f64, |m, t| m.max(t.abs()));
            for i in 0..n {
                let ypi: f64 = (0..n * PER_LINK).map(|c| vy[i * n * PER_LINK + c] * pi[c]).sum();
                let ybb: f64 = (0..b).map(|c| vyb[i * b + c] * beta[c]).sum();
                full.see((ypi + vk[i] - vt[i]).abs() / scale, k);
                reduced.see((ybb - ypi).abs() / scale, k);
            }
        }
        eprintln!("{}: {} joints, {} inertial parameters, {} base parameters", spec.name, n, n * PER_LINK, b);
        full.assert();
        reduced.assert();
    }
}

#[test]
fn base_parameters_of_the_papers_leg() {
    // Link 1 turns about a fixed axis of the body, but the body moves: more of its parameters
    // show than on a rig. On a fixed base the count drops.
    let spec = leg_tests::wright();
    let moving =
        leg_codegen::compile(&spec, &leg_codegen::Options { form: Form::Derived, ..Default::default() })
            .expect("derives");
    let fixed = leg_codegen::compile(
        &spec,
        &leg_codegen::Options { form: Form::Derived, ..Default::default() }.on(leg_codegen::Base::Fixed),
    )
    .expect("derives");
    let (m, f) = (
        moving.kernel.base_parameters.clone().expect("moving"),
        fixed.kernel.base_parameters.expect("fixed"),
    );
    eprintln!("paper's leg: {} base parameters on a moving body, {} on a rig", m.count(), f.count());
    for line in m.describe() {
        eprintln!("  {line}");
    }
    assert!(f.count() < m.count() && m.count() < 40);
    // Every full-set column is either a base column or folded into some base parameter's map,
    // or does not show in the torques at all (its regressor column is zero).
    let x: State = samples(&Chain::from_spec(&spec), 1, 66).remove(0);
    let y = &moving.standard(leg_codegen::interface::Id::Regressor).expect("regressor").value.nodes;
    let v = moving.graph.eval(y, &|key| x.input(key).unwrap_or(0.0));
    for c in 0..40 {
        let mapped = m.map.iter().any(|terms| terms.iter().any(|&(col, _)| col == c));
        let zero = (0..4).all(|i| v[i * 40 + c] == 0.0);
        assert!(mapped || zero, "column {c} is neither mapped nor zero");
    }
}
