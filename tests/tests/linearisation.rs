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
//! - The state-space form (`leg_kernel::linear`, through the kernels' `model` traits): A and B
//!   against central differences of forward dynamics within 1e-7 of scale, on a moving body and
//!   on a rig; the discrete form's Φ and Γ against RK4 integration of the linear system, and
//!   two steps composed equal to one of their sum.

use leg_codegen::mechanics::regressor::{PER_LINK, inertial_parameters};
use leg_codegen::state::State;
use leg_codegen::validate::reference::Chain;
use leg_codegen::{Form, Spec};
use leg_kernel::linear::{self, Discrete, Linearisation};
use leg_kernel::model::{Fixed, ForwardDynamics, ForwardDynamicsDerivatives};
use leg_kernel::{
    Euler321, GroundForce, JointState, planar3, quadruped, wright1999_derived, wright1999_runtime,
};
use leg_tests::{Outputs, Worst, against_reference, flat, samples, typed};
use nalgebra::SMatrix;

const STATES: usize = 10_000;

leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, base = fixed, module = rig);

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

/// One point of a linearisation: the state, the torques, the body's motion, the ground force.
type Point<B, const N: usize> = (JointState<f64, N>, [f64; N], B, GroundForce<f64>);

/// A and B of `linear::linearise` against central differences of `k`'s forward dynamics at
/// each point, h = 1e-5: truncation ~h² and rounding ~ε/h, both near 1e-10 of scale (the
/// convergence test above), so 1e-7 (the derivatives' own tolerance) leaves room and still
/// fails on any wrong entry. Scale: the largest |entry| of the matrix, at least 1.
fn state_space_matches_differences<K, const N: usize>(k: &K, points: &[Point<K::Body, N>], name: &str)
where
    K: ForwardDynamics<f64, N> + ForwardDynamicsDerivatives<f64, N>,
{
    let h = 1e-5;
    let (mut wa, mut wb) = (Worst::new(format!("{name}: A"), 1e-7), Worst::new(format!("{name}: B"), 1e-7));
    for (at, (x, tau, body, force)) in points.iter().enumerate() {
        let lin = linear::linearise(k, x, tau, body, force);
        // Column j of A: the rate of [q, q̇] under a change of x_j; of B, under a change of τ_j.
        let rate = |x: &JointState<f64, N>, tau: &[f64; N]| -> Vec<f64> {
            x.qd.iter().copied().chain(k.forward_dynamics(x, tau, body, force)).collect()
        };
        let a: Vec<f64> =
            (0..2 * N * 2 * N).map(|e| lin.a(e / (2 * N), e % (2 * N)).expect("in A")).collect();
        let b: Vec<f64> = (0..2 * N * N).map(|e| lin.b(e / N, e % N).expect("in B")).collect();
        let scale = |m: &[f64]| m.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        let (sa, sb) = (scale(&a), scale(&b));
        for j in 0..2 * N {
            let (mut up, mut down) = (*x, *x);
            if j < N {
                (up.q[j], down.q[j]) = (x.q[j] + h, x.q[j] - h);
            } else {
                (up.qd[j - N], down.qd[j - N]) = (x.qd[j - N] + h, x.qd[j - N] - h);
            }
            let (ru, rd) = (rate(&up, tau), rate(&down, tau));
            for i in 0..2 * N {
                wa.see(((ru[i] - rd[i]) / (2.0 * h) - a[i * 2 * N + j]).abs() / sa, at);
            }
        }
        for j in 0..N {
            let (mut up, mut down) = (*tau, *tau);
            (up[j], down[j]) = (tau[j] + h, tau[j] - h);
            let (ru, rd) = (rate(x, &up), rate(x, &down));
            for i in 0..2 * N {
                wb.see(((ru[i] - rd[i]) / (2.0 * h) - b[i * N + j]).abs() / sb, at);
            }
        }
        assert_eq!((lin.a(2 * N, 0), lin.a(0, 2 * N), lin.b(0, N)), (None, None, None));
    }
    wa.assert();
    wb.assert();
}

#[test]
fn the_state_space_form_with_springs_is_the_derivative_of_the_sprung_leg() {
    // Forward dynamics under τ + spring_torque(x): the rate a simulation integrates. Central
    // differences at h = 1e-5 as above (tolerance 1e-7 of scale, the same reasons).
    use wright1999_derived as leg;
    let (k, h) = (leg::Kernel, 1e-5);
    let mut worst = Worst::new("paper's leg with its foot spring: A", 1e-7);
    for (at, x) in samples(&chain_of("wright1999"), 200, 70).iter().enumerate() {
        let a = typed::<f64, 4, Euler321<f64>>(x);
        let lin = linear::linearise_with_springs(&k, &a.state, &a.tau, &a.body, &a.force);
        let rate = |s: &JointState<f64, 4>| -> Vec<f64> {
            let spring = leg::spring_torque(s);
            let total: [f64; 4] = std::array::from_fn(|i| a.tau[i] + spring[i]);
            s.qd.iter().copied().chain(leg::forward_dynamics(s, &total, &a.body, &a.force)).collect()
        };
        let entries: Vec<f64> = (0..64).map(|e| lin.a(e / 8, e % 8).expect("in A")).collect();
        let scale = entries.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for j in 0..8 {
            let (mut up, mut down) = (a.state, a.state);
            if j < 4 {
                (up.q[j], down.q[j]) = (up.q[j] + h, down.q[j] - h);
            } else {
                (up.qd[j - 4], down.qd[j - 4]) = (up.qd[j - 4] + h, down.qd[j - 4] - h);
            }
            let (ru, rd) = (rate(&up), rate(&down));
            for i in 0..8 {
                worst.see(((ru[i] - rd[i]) / (2.0 * h) - entries[i * 8 + j]).abs() / scale, at);
            }
        }
    }
    worst.assert();
}

#[test]
fn the_state_space_form_is_the_derivative_of_forward_dynamics() {
    let chain = chain_of("wright1999");
    let moving: Vec<Point<wright1999_derived::Body<f64>, 4>> = samples(&chain, 500, 67)
        .iter()
        .map(|x| {
            let a = typed::<f64, 4, Euler321<f64>>(x);
            (a.state, a.tau, a.body, a.force)
        })
        .collect();
    state_space_matches_differences(&wright1999_derived::Kernel, &moving, "paper's leg, moving body");
    let fixed: Vec<Point<Fixed, 4>> = moving.iter().map(|&(x, tau, _, f)| (x, tau, Fixed, f)).collect();
    state_space_matches_differences(&rig::Kernel, &fixed, "paper's leg on a rig");
    let chain = chain_of("quadruped");
    let quad: Vec<Point<quadruped::Body<f64>, 3>> = samples(&chain, 500, 68)
        .iter()
        .map(|x| {
            let a = typed::<f64, 3, Euler321<f64>>(x);
            (a.state, a.tau, a.body, a.force)
        })
        .collect();
    state_space_matches_differences(&quadruped::Kernel, &quad, "quadruped");
}

/// [Φ Γ] at `dt` by RK4 on d/dt [Φ Γ] = A [Φ Γ] + [0 B], from [I 0], in `steps` steps.
fn integrated(lin: &Linearisation<f64, 4>, dt: f64, steps: usize) -> SMatrix<f64, 8, 12> {
    let a = SMatrix::<f64, 8, 8>::from_fn(|i, j| lin.a(i, j).expect("in A"));
    let bias =
        SMatrix::<f64, 8, 12>::from_fn(|i, j| if j < 8 { 0.0 } else { lin.b(i, j - 8).expect("in B") });
    let f = |x: &SMatrix<f64, 8, 12>| a * x + bias;
    let mut x = SMatrix::<f64, 8, 12>::identity();
    let h = dt / steps as f64;
    for _ in 0..steps {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

fn phi_gamma(d: &Discrete<f64, 4>) -> SMatrix<f64, 8, 12> {
    SMatrix::from_fn(|i, j| if j < 8 { d.a(i, j) } else { d.b(i, j - 8) }.expect("in Φ Γ"))
}

#[test]
fn the_discrete_form_is_the_linear_system_integrated_over_a_step() {
    use wright1999_derived as leg;
    let body = leg::Body::at_rest(leg::Euler321([0.0, 0.0, 0.0]));
    let chain = chain_of("wright1999");
    // Postures held by their gravity torques (equilibria), and moving states.
    let mut points: Vec<(leg::JointState<f64>, [f64; 4])> = Vec::new();
    for x in samples(&chain, 20, 69) {
        let a = typed::<f64, 4, Euler321<f64>>(&x);
        let still = leg::JointState { q: a.state.q, qd: [0.0; 4] };
        points.push((still, leg::gravity_terms(&a.state.q, &body.attitude)));
        points.push((a.state, a.tau));
    }
    eprintln!("dt      largest |Φ Γ − RK4| / scale    |[Φ₂Φ₁, Φ₂Γ₁ + Γ₂] − [Φ₃ Γ₃]| / scale");
    for dt in [1e-3, 1e-2, 0.1] {
        let (mut rk4, mut semigroup) = (0.0f64, 0.0f64);
        for (x, tau) in &points {
            let lin = linear::linearise(&leg::Kernel, x, tau, &body, &leg::GroundForce([0.0; 3]));
            let d = lin.discretise(dt).expect("a finite model and a positive step");
            let got = phi_gamma(&d);
            let want = integrated(&lin, dt, 4_000);
            let scale = want.amax().max(1.0);
            rk4 = rk4.max((got - want).amax() / scale);
            // Two steps in a row are one step of their sum: [Φ₃ Γ₃] = [Φ₂ Φ₁, Φ₂ Γ₁ + Γ₂] for
            // dt, 2 dt and 3 dt, whose scalings differ (2 dt alone would be dt's squared exactly).
            let step = |t: f64| phi_gamma(&lin.discretise(t).expect("discretises"));
            let (two, three) = (step(2.0 * dt), step(3.0 * dt));
            let phi2 = two.fixed_columns::<8>(0).into_owned();
            let mut composed = phi2 * got;
            let gamma2 = two.fixed_columns::<4>(8).into_owned();
            composed.fixed_columns_mut::<4>(8).zip_apply(&gamma2, |c, g| *c += g);
            semigroup = semigroup.max((composed - three).amax() / three.amax().max(1.0));
        }
        eprintln!("{dt:<7} {rk4:.2e}                         {semigroup:.2e}");
        // A's fastest mode is the foot spring's, a few hundred rad/s: ω h ≤ 0.02 at
        // h = dt / 4,000, and RK4's error (ω h)⁴ per unit of ω t stays near 1e-12 of the result.
        // ‖A‖₁ dt reaches 2e4 at 0.1 s: 16 squarings, each adding its rounding (6e-12 and 9e-12
        // seen). 1e-10 holds both with room and fails on any wrong block or series term.
        assert!(rk4 < 1e-10, "dt = {dt}: Φ Γ differ from the integrated system by {rk4:e}");
        assert!(semigroup < 1e-10, "dt = {dt}: two steps differ from one by {semigroup:e}");
    }
    let lin = linear::linearise(&leg::Kernel, &points[0].0, &points[0].1, &body, &leg::GroundForce([0.0; 3]));
    assert_eq!(lin.discretise(0.0), Err(linear::DiscretiseError::Step));
    assert_eq!(lin.discretise(f64::NAN), Err(linear::DiscretiseError::Step));
    let broken = Linearisation { dq: [[f64::INFINITY; 4]; 4], ..lin };
    assert_eq!(broken.discretise(1e-3), Err(linear::DiscretiseError::NotFinite));
}

leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    params = runtime,
    module = derived_runtime
);

/// `sensitivity`'s ∂/∂p (forward-mode dual numbers through the kernel) against central
/// differences of the f64 kernel, parameter by parameter, at step h = 1e-6 × max(|p|, 1e-2):
/// truncation ~h² and rounding ~ε/h leave ~1e-10 of scale. Each column is compared as
/// ∂out/∂p × max(|p|, 1e-2), the change of the output per relative change of p, against the
/// output's scale; 1e-7, the derivatives' tolerance.
macro_rules! sensitivities_match_differences {
    ($k:ident, $name:literal, $seed:literal) => {{
        use $k as k;
        const P: usize = k::PARAMETERS;
        let nominal = k::Params::<f64>::nominal().to_array();
        let make = |p: [leg_kernel::sensitivity::Dual; P]| k::Kernel { params: k::Params::from_array(p) };
        let chain = chain_of("wright1999");
        let mut worst = [
            Worst::new(concat!($name, ": ∂τ/∂p"), 1e-7),
            Worst::new(concat!($name, ": ∂H/∂p"), 1e-7),
            Worst::new(concat!($name, ": ∂(foot)/∂p"), 1e-7),
        ];
        for (at, x) in samples(&chain, 50, $seed).iter().enumerate() {
            let a = typed::<f64, 4, Euler321<f64>>(x);
            let exact_tau = leg_kernel::sensitivity::inverse_dynamics_dparams(
                make, &nominal, &a.state, &a.qdd, &a.body, &a.force,
            );
            let exact_h = leg_kernel::sensitivity::mass_matrix_dparams(make, &nominal, &a.q);
            let exact_foot = leg_kernel::sensitivity::foot_position_dparams(make, &nominal, &a.q);
            let outputs = |p: &[f64; P]| -> [Vec<f64>; 3] {
                let p = k::Params::from_array(*p);
                [
                    k::inverse_dynamics(&p, &a.state, &a.qdd, &a.body, &a.force).to_vec(),
                    flat(k::mass_matrix(&p, &a.q)),
                    k::foot_position(&p, &a.q).to_vec(),
                ]
            };
            let at_nominal = outputs(&nominal);
            let scales = at_nominal.clone().map(|v| v.iter().fold(1e-3f64, |m, x| m.max(x.abs())));
            for j in 0..P {
                let size = nominal[j].abs().max(1e-2);
                let h = 1e-6 * size;
                let (mut up, mut down) = (nominal, nominal);
                up[j] += h;
                down[j] -= h;
                let (u, d) = (outputs(&up), outputs(&down));
                let exact: [Vec<f64>; 3] = [
                    exact_tau.iter().map(|row| row[j]).collect(),
                    exact_h.iter().flat_map(|row| row.iter().map(|e| e[j])).collect(),
                    exact_foot.iter().map(|row| row[j]).collect(),
                ];
                for m in 0..3 {
                    for e in 0..exact[m].len() {
                        let fd = (u[m][e] - d[m][e]) / (2.0 * h);
                        worst[m].see((fd - exact[m][e]).abs() * size / scales[m], at);
                    }
                }
            }
        }
        for w in &worst {
            w.assert();
        }
    }};
}

#[test]
fn parameter_sensitivities_match_central_differences() {
    sensitivities_match_differences!(wright1999_runtime, "paper form", 71);
    sensitivities_match_differences!(derived_runtime, "derived form", 72);
}
