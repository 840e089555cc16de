//! The compiled kernels of `leg-kernel` (and a regenerated one) against the numeric reference
//! and against the generator's interpreter.
//!
//! Tolerances, relative to each output's scale (its largest |reference| over the states):
//! - f64: 1e-10. Both sides are exact to some hundred ulps; forward dynamics loses
//!   cond(H) ≈ 300 more, still far inside.
//! - f32: 1e-4. f32 carries 6e-8 relative; the long sums of the body-motion terms bring that
//!   to ~1e-6. Forward dynamics is judged by its backward error instead (the torque residual
//!   H q̈ − (τ − bias) relative to the torque scale): torques reach 350 N·m while ‖H⁻¹‖ ≈ 2700
//!   kg⁻¹m⁻², so rounding τ alone to f32 moves q̈ by ~5e-4 of its scale, for any f32 solver.
//! - compiled vs interpreter (f64): 1e-14. The same operations in the same order; only
//!   `sin_cos` against separate `sin` and `cos` may differ by an ulp.

use leg_codegen::state::State;
use leg_codegen::validate::oracle;
use leg_codegen::validate::reference::Chain;
use leg_kernel::{Euler321, wright1999, wright1999_runtime};
use leg_tests::{
    Outputs, Worst, against_reference, control_entries, edge_samples, flat, rounded_to_f32, samples, typed,
    vec_of, wrench_entries, wright,
};

const STATES: usize = 10_000;

/// Generated only for this test by `tests/build.rs`: the paper's leg with L3 = 0.42 m. The
/// test uses two of its functions.
#[allow(dead_code)]
mod long_shank {
    include!(concat!(env!("OUT_DIR"), "/wright1999_long_shank.rs"));
}

/// Calls every kernel function of a module on one state, in scalar type `$t`; `$p` is the
/// parameters argument of runtime kernels.
macro_rules! call_all {
    ($k:path, $t:ty, $x:expr $(, $p:expr)?) => {{
        use $k as k;
        let x: &State = $x;
        let a = typed::<$t, 4, Euler321<$t>>(x);
        let c = |v: f64| v as $t;
        let d = leg_tests::declared_inputs(x);
        let target = k::Target([c(d[0][0]), c(d[0][1]), c(d[0][2])]);
        let (angle, reach) = (k::TargetFootAngle(c(d[1][0])), k::SignedReach(c(d[2][0])));
        let (wrist, knee) = (k::Wrist([c(d[3][0]), c(d[3][1])]), k::KneeSolution([c(d[4][0]), c(d[4][1])]));
        let foothold = k::Foothold([c(d[5][0]), c(d[5][1]), c(d[5][2])]);
        let body_position = k::BodyPosition([c(d[6][0]), c(d[6][1]), c(d[6][2])]);
        let out: Outputs = vec![
            ("mass_matrix", flat(k::mass_matrix($($p,)? &a.q))),
            ("velocity_products", vec_of(k::velocity_products($($p,)? &a.state))),
            ("velocity_matrix", flat(k::velocity_matrix($($p,)? &a.q))),
            ("velocity_terms", vec_of(k::velocity_terms($($p,)? &a.state))),
            ("gravity_direction", vec_of(k::gravity_direction($($p,)? &a.q, &a.attitude))),
            ("gravity_matrix", flat(k::gravity_matrix($($p,)? &a.q))),
            ("gravity_terms", vec_of(k::gravity_terms($($p,)? &a.q, &a.attitude))),
            ("ground_force_map", flat(k::ground_force_map($($p,)? &a.q))),
            ("ground_torques", vec_of(k::ground_torques($($p,)? &a.q, &a.force_foot))),
            ("ground_torques_body", vec_of(k::ground_torques_body($($p,)? &a.q, &a.force))),
            ("body_motion_terms", vec_of(k::body_motion_terms($($p,)? &a.state, &a.body))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
            ("forward_dynamics", vec_of(k::forward_dynamics($($p,)? &a.state, &a.tau, &a.body, &a.force))),
            ("mass_matrix_pivots", vec_of(k::mass_matrix_pivots($($p,)? &a.q))),
            ("shoulder_force", vec_of(k::shoulder_force($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
            ("shoulder_torque", vec_of(k::shoulder_torque($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
            ("joint_wrenches", flat(k::joint_wrenches($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
            ("spring_torque", vec_of(k::spring_torque($($p,)? &a.state))),
            ("shoulder_position", vec_of(k::shoulder_position::<$t>($($p)?))),
            ("foot_position", vec_of(k::foot_position($($p,)? &a.q))),
            ("foot_frame", flat(k::foot_frame($($p,)? &a.q))),
            ("foot_jacobian", flat(k::foot_jacobian($($p,)? &a.q))),
            ("body_rotation", flat(k::body_rotation($($p,)? &a.attitude))),
            ("omega0_from_euler_rates", vec_of(k::omega0_from_euler_rates($($p,)? &a.attitude, &a.rates))),
            ("alpha0_from_euler", vec_of(k::alpha0_from_euler($($p,)? &a.attitude, &a.rates, &a.accelerations))),
            ("euler_rates_from_omega0", vec_of(k::euler_rates_from_omega0($($p,)? &a.body))),
            ("foot_angle", vec![k::foot_angle($($p,)? &a.q).into()]),
            ("foot_jacobian_dot_qd", vec_of(k::foot_jacobian_dot_qd($($p,)? &a.state))),
            ("ik_target", vec_of(k::ik_target($($p,)? &a.attitude, &foothold, &body_position))),
            ("ik_azimuth", vec_of(k::ik_azimuth($($p,)? &target))),
            ("ik_wrist", vec_of(k::ik_wrist($($p,)? &target, &angle, &reach))),
            ("ik_hip", vec![k::ik_hip($($p,)? &wrist, &knee).into()]),
            ("ik_reach", vec_of(k::ik_reach::<$t>($($p)?))),
            ("inverse_dynamics_wrench", wrench_entries(&k::inverse_dynamics_wrench($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
            ("control_step", control_entries(&k::control_step($($p,)? &a.state, &a.qdd, &a.body, &a.force))),
        ];
        out
    }};
}

#[test]
fn f64_kernels_match_the_reference() {
    let chain = Chain::from_spec(&wright());
    let mut xs = samples(&chain, STATES, 11);
    xs.extend(edge_samples(&chain));
    against_reference(&chain, &xs, 1e-10, "f64 baked", |x| call_all!(wright1999, f64, x));
    let p = wright1999_runtime::Params::<f64>::nominal();
    against_reference(&chain, &xs, 1e-10, "f64 runtime", |x| call_all!(wright1999_runtime, f64, x, &p));
}

#[test]
fn f32_kernels_match_the_reference() {
    let chain = Chain::from_spec(&wright());
    let mut xs: Vec<State> = samples(&chain, STATES, 12).iter().map(|x| rounded_to_f32(&chain, x)).collect();
    xs.extend(edge_samples(&chain).iter().map(|x| rounded_to_f32(&chain, x)));
    against_reference(&chain, &xs, 1e-4, "f32 baked", |x| call_all!(wright1999, f32, x));
    let p = wright1999_runtime::Params::<f32>::nominal();
    against_reference(&chain, &xs, 1e-4, "f32 runtime", |x| call_all!(wright1999_runtime, f32, x, &p));
}

#[test]
fn compiled_code_matches_the_interpreter() {
    let spec = wright();
    let chain = Chain::from_spec(&spec);
    let model = leg_codegen::compile(
        &spec,
        &leg_codegen::Options { form: leg_codegen::Form::Paper, ..Default::default() },
    )
    .expect("the spec compiles");
    let roots: Vec<_> = model.outputs.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
    let mut w = Worst::new("compiled f64 vs interpreter (relative)", 1e-14);
    for (k, x) in samples(&chain, 1000, 13).iter().enumerate() {
        let x = State { declared: leg_tests::declared_inputs(x), ..x.clone() };
        let interp = model.graph.eval(&roots, &|key| x.input(key).expect("every input has a value"));
        let x = &x;
        let compiled: Vec<f64> = call_all!(wright1999, f64, x).into_iter().flat_map(|(_, v)| v).collect();
        assert_eq!(interp.len(), compiled.len(), "the kernel exposes every output, in spec order");
        let sc = interp.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (a, b) in interp.iter().zip(&compiled) {
            w.see((a - b).abs() / a.abs().max(sc * 1e-3), k);
        }
    }
    w.assert();
}

#[test]
fn joint_wrench_moments_about_the_axes_are_the_joint_torques() {
    // The moment of row i along joint i's axis (link i's frame) is τ_i: the paper's form (eqs
    // 5-8 rotated into link i) and the derived form, against inverse dynamics at the same state.
    // 1e-13 of the largest torque: the paper form reaches τ by other sums than eq 18's (measured
    // 3.9e-15); the derived form's on-axis moment is the very node inverse dynamics returns.
    let chain = Chain::from_spec(&wright());
    let mut paper = Worst::new("paper form: joint_wrenches · axis − inverse_dynamics, of max |τ|", 1e-13);
    let mut derived = Worst::new("derived form: joint_wrenches · axis − inverse_dynamics, of max |τ|", 1e-13);
    for (k, x) in samples(&chain, STATES, 15).iter().enumerate() {
        let a = typed::<f64, 4, Euler321<f64>>(x);
        let along = |w: [[f64; 6]; 4]| -> Vec<f64> {
            w.iter().zip(&chain.links).map(|(row, l)| (0..3).map(|j| row[3 + j] * l.axis[j]).sum()).collect()
        };
        let tau = wright1999::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force);
        let scale = tau.iter().fold(1.0f64, |m, t| m.max(t.abs()));
        paper.see_all(
            &along(wright1999::joint_wrenches(&a.state, &a.qdd, &a.body, &a.force)),
            &tau,
            scale,
            k,
        );
        use leg_kernel::wright1999_derived as d;
        let tau = d::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force);
        derived.see_all(&along(d::joint_wrenches(&a.state, &a.qdd, &a.body, &a.force)), &tau, scale, k);
    }
    paper.assert();
    derived.assert();
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let chain = Chain::from_spec(&wright());
    // f64: the kernel issue's bound, 1e-10 of the scale (|q̈| ≤ 100 rad/s²).
    let mut f64s = Worst::new("f64: fd(id(q̈)) − q̈, relative to max |q̈|", 1e-10);
    // f32: the backward error, as in the module doc: id(fd(τ)) − τ relative to the torque scale.
    let mut f32s = Worst::new("f32: id(fd(id(q̈))) − id(q̈), relative to max |τ|", 1e-4);
    for (k, x) in samples(&chain, STATES, 14).iter().enumerate() {
        use wright1999 as leg;
        let a = typed::<f64, 4, Euler321<f64>>(x);
        let tau = leg::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force);
        let back = leg::forward_dynamics(&a.state, &tau, &a.body, &a.force);
        f64s.see_all(&back, &a.qdd, 100.0, k);
        let a = typed::<f32, 4, Euler321<f32>>(x);
        let tau = leg::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force);
        let back = leg::forward_dynamics(&a.state, &tau, &a.body, &a.force);
        let again = leg::inverse_dynamics(&a.state, &back, &a.body, &a.force);
        let tau_scale = tau.iter().fold(1.0f32, |m, t| m.max(t.abs()));
        f32s.see_all(&vec_of(again), &vec_of(tau), f64::from(tau_scale), k);
    }
    f64s.assert();
    f32s.assert();
}

#[test]
fn changing_a_parameter_changes_the_kernel() {
    // Two kernels from two specs (L3 = 0.30 m and 0.42 m), each against its own reference.
    let spec = wright();
    let long = spec.with_parameter("L3", 0.42).expect("L3 exists");
    let (chain, long_chain) = (Chain::from_spec(&spec), Chain::from_spec(&long));
    let mut differs = 0.0f64;
    let mut w = Worst::new("regenerated kernel (L3 = 0.42) vs its reference", 1e-10);
    for (k, x) in samples(&chain, 1000, 15).iter().enumerate() {
        let q = [x.q[0], x.q[1], x.q[2], x.q[3]];
        let h_long = flat(long_shank::mass_matrix(&q));
        let h = flat(wright1999::mass_matrix(&q));
        let standard = |name| leg_codegen::interface::Standard::get(name).expect("standard output");
        let want_long = oracle::value(&long_chain, standard("mass_matrix"), x).expect("a reference");
        let want = oracle::value(&chain, standard("mass_matrix"), x).expect("a reference");
        let sc = leg_tests::scale(&want_long, 1e-3);
        w.see_all(&h_long, &want_long, sc, k);
        w.see_all(&h, &want, sc, k);
        differs = differs.max(h_long.iter().zip(&h).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
        let foot = long_shank::foot_position(&q);
        let want = oracle::value(&long_chain, standard("foot_position"), x).expect("a reference");
        w.see_all(&vec_of(foot), &want, 1.0, k);
    }
    w.assert();
    eprintln!("largest change of an H entry between the two kernels: {differs:.3e} kg·m²");
    assert!(differs > 1e-3, "the longer shank must change H");
}
