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

use leg_codegen::Params;
use leg_codegen::check::{Sample, reference_value};
use leg_codegen::reference::Chain;
use leg_kernel::{Scalar, wright1999, wright1999_runtime};
use leg_tests::{
    Outputs, Worst, against_reference, edge_samples, flat, rounded_to_f32, samples, vec_of, wright,
};

const STATES: usize = 10_000;

/// Generated only for this test by `tests/build.rs`: the paper's leg with L3 = 0.42 m. The
/// test uses two of its functions.
#[allow(dead_code)]
mod long_shank {
    include!(concat!(env!("OUT_DIR"), "/wright1999_long_shank.rs"));
}

/// Calls every kernel function of a module on one sample, in scalar type `$t`; `$p` is the
/// parameters argument of runtime kernels.
macro_rules! call_all {
    ($k:path, $t:ty, $x:expr $(, $p:expr)?) => {{
        use $k as k;
        let x: &Sample = $x;
        let c = |v: f64| <$t>::from_f64(v);
        let a4 = |v: &[f64]| [c(v[0]), c(v[1]), c(v[2]), c(v[3])];
        let a3 = |v: &[f64]| [c(v[0]), c(v[1]), c(v[2])];
        let s = &x.state;
        let (q, qd, qdd, tau) = (a4(&s.q), a4(&s.qd), a4(&s.qdd), a4(&x.tau));
        let (eu, w0, al0, r0) = (a3(&s.euler), a3(s.omega0.as_slice()), a3(s.alpha0.as_slice()), a3(s.r0dd.as_slice()));
        let (fg, fgf) = (a3(s.fg.as_slice()), a3(x.fg_foot.as_slice()));
        let (ed, edd) = (a3(&x.euler_d), a3(&x.euler_dd));
        let [target, angle, reach, wrist, knee] = leg_tests::declared_inputs(x);
        let (target, angle, reach) = (a3(&target), c(angle[0]), c(reach[0]));
        let (wrist, knee) = ([c(wrist[0]), c(wrist[1])], [c(knee[0]), c(knee[1])]);
        let out: Outputs = vec![
            ("mass_matrix", flat(k::mass_matrix($($p,)? &q))),
            ("velocity_products", vec_of(k::velocity_products($($p,)? &qd))),
            ("velocity_matrix", flat(k::velocity_matrix($($p,)? &q))),
            ("velocity_terms", vec_of(k::velocity_terms($($p,)? &q, &qd))),
            ("gravity_direction", vec_of(k::gravity_direction($($p,)? &q, &eu))),
            ("gravity_matrix", flat(k::gravity_matrix($($p,)? &q))),
            ("gravity_terms", vec_of(k::gravity_terms($($p,)? &q, &eu))),
            ("ground_force_map", flat(k::ground_force_map($($p,)? &q))),
            ("ground_torques", vec_of(k::ground_torques($($p,)? &q, &fgf))),
            ("ground_torques_body", vec_of(k::ground_torques_body($($p,)? &q, &fg))),
            ("body_motion_terms", vec_of(k::body_motion_terms($($p,)? &q, &qd, &w0, &al0, &r0))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics($($p,)? &q, &qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("forward_dynamics", vec_of(k::forward_dynamics($($p,)? &q, &qd, &tau, &eu, &w0, &al0, &r0, &fg))),
            ("mass_matrix_pivots", vec_of(k::mass_matrix_pivots($($p,)? &q))),
            ("shoulder_force", vec_of(k::shoulder_force($($p,)? &q, &qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("shoulder_torque", vec_of(k::shoulder_torque($($p,)? &q, &qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("spring_torque", vec_of(k::spring_torque($($p,)? &q, &qd))),
            ("foot_position", vec_of(k::foot_position($($p,)? &q))),
            ("foot_frame", flat(k::foot_frame($($p,)? &q))),
            ("foot_jacobian", flat(k::foot_jacobian($($p,)? &q))),
            ("body_rotation", flat(k::body_rotation($($p,)? &eu))),
            ("omega0_from_euler_rates", vec_of(k::omega0_from_euler_rates($($p,)? &eu, &ed))),
            ("alpha0_from_euler", vec_of(k::alpha0_from_euler($($p,)? &eu, &ed, &edd))),
            ("euler_rates_from_omega0", vec_of(k::euler_rates_from_omega0($($p,)? &eu, &w0))),
            ("foot_angle", vec![k::foot_angle($($p,)? &q).into()]),
            ("foot_jacobian_dot_qd", vec_of(k::foot_jacobian_dot_qd($($p,)? &q, &qd))),
            ("ik_azimuth", vec_of(k::ik_azimuth($($p,)? &target))),
            ("ik_wrist", vec_of(k::ik_wrist($($p,)? &target, angle, reach))),
            ("ik_hip", vec![k::ik_hip($($p,)? &wrist, &knee).into()]),
            ("ik_reach", vec_of(k::ik_reach::<$t>($($p)?))),
        ];
        out
    }};
}

#[test]
fn f64_kernels_match_the_reference() {
    let spec = wright();
    let chain = Chain::from_spec(&spec);
    let mut xs = samples(&chain, STATES, 11);
    xs.extend(edge_samples(&chain));
    against_reference(&spec, &chain, &xs, 1e-10, "f64 baked", |x| call_all!(wright1999, f64, x));
    let p = wright1999_runtime::Params::<f64>::nominal();
    against_reference(&spec, &chain, &xs, 1e-10, "f64 runtime", |x| {
        call_all!(wright1999_runtime, f64, x, &p)
    });
}

#[test]
fn f32_kernels_match_the_reference() {
    let spec = wright();
    let chain = Chain::from_spec(&spec);
    let mut xs: Vec<Sample> = samples(&chain, STATES, 12).iter().map(|x| rounded_to_f32(&chain, x)).collect();
    xs.extend(edge_samples(&chain).iter().map(|x| rounded_to_f32(&chain, x)));
    against_reference(&spec, &chain, &xs, 1e-4, "f32 baked", |x| call_all!(wright1999, f32, x));
    let p = wright1999_runtime::Params::<f32>::nominal();
    against_reference(&spec, &chain, &xs, 1e-4, "f32 runtime", |x| call_all!(wright1999_runtime, f32, x, &p));
}

#[test]
fn compiled_code_matches_the_interpreter() {
    let spec = wright();
    let chain = Chain::from_spec(&spec);
    let model =
        leg_codegen::compile(&spec, Params::Baked, leg_codegen::Form::Paper).expect("the spec compiles");
    let roots: Vec<_> = model.outputs.iter().flat_map(|o| o.value.nodes.iter().copied()).collect();
    let mut w = Worst::new("compiled f64 vs interpreter (relative)", 1e-14);
    for (k, x) in samples(&chain, 1000, 13).iter().enumerate() {
        let declared = leg_tests::declared_inputs(x);
        let interp = model.graph.eval(&roots, &|key| match key {
            leg_codegen::ir::InputKey::State(leg_codegen::ir::Group::Custom(i), k) => {
                declared[i as usize][k as usize]
            }
            _ => x.input(key).expect("a state input"),
        });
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
fn forward_dynamics_inverts_inverse_dynamics() {
    let chain = Chain::from_spec(&wright());
    // f64: the kernel issue's bound, 1e-10 of the scale (|q̈| ≤ 100 rad/s²).
    let mut f64s = Worst::new("f64: fd(id(q̈)) − q̈, relative to max |q̈|", 1e-10);
    // f32: the backward error, as in the module doc: id(fd(τ)) − τ relative to the torque scale.
    let mut f32s = Worst::new("f32: id(fd(id(q̈))) − id(q̈), relative to max |τ|", 1e-4);
    for (k, x) in samples(&chain, STATES, 14).iter().enumerate() {
        let s = &x.state;
        let a4 = |v: &[f64]| [v[0], v[1], v[2], v[3]];
        let a3 = |v: &[f64]| [v[0], v[1], v[2]];
        let (q, qd, qdd) = (a4(&s.q), a4(&s.qd), a4(&s.qdd));
        let (eu, w0, al, r0, fg) = (
            s.euler,
            a3(s.omega0.as_slice()),
            a3(s.alpha0.as_slice()),
            a3(s.r0dd.as_slice()),
            a3(s.fg.as_slice()),
        );
        let tau = wright1999::inverse_dynamics(&q, &qd, &qdd, &eu, &w0, &al, &r0, &fg);
        let back = wright1999::forward_dynamics(&q, &qd, &tau, &eu, &w0, &al, &r0, &fg);
        f64s.see_all(&back, &qdd, 100.0, k);
        let f = |v: &[f64]| v.iter().map(|&a| a as f32).collect::<Vec<f32>>();
        let (q, qd, qdd) = (f(&q), f(&qd), f(&qdd));
        let (q, qd, qdd4) =
            ([q[0], q[1], q[2], q[3]], [qd[0], qd[1], qd[2], qd[3]], [qdd[0], qdd[1], qdd[2], qdd[3]]);
        let g3 = |v: [f64; 3]| v.map(|a| a as f32);
        let (eu, w0, al, r0, fg) = (g3(eu), g3(w0), g3(al), g3(r0), g3(fg));
        let tau = wright1999::inverse_dynamics(&q, &qd, &qdd4, &eu, &w0, &al, &r0, &fg);
        let back = wright1999::forward_dynamics(&q, &qd, &tau, &eu, &w0, &al, &r0, &fg);
        let again = wright1999::inverse_dynamics(&q, &qd, &back, &eu, &w0, &al, &r0, &fg);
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
        let s = &x.state;
        let a4 = |v: &[f64]| [v[0], v[1], v[2], v[3]];
        let q = a4(&s.q);
        let h_long = flat(long_shank::mass_matrix(&q));
        let h = flat(wright1999::mass_matrix(&q));
        let want_long = reference_value(&long, &long_chain, "mass_matrix", x).expect("standard output");
        let want = reference_value(&spec, &chain, "mass_matrix", x).expect("standard output");
        let sc = leg_tests::scale(&want_long, 1e-3);
        w.see_all(&h_long, &want_long, sc, k);
        w.see_all(&h, &want, sc, k);
        differs = differs.max(h_long.iter().zip(&h).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
        let foot = long_shank::foot_position(&q);
        let want = reference_value(&long, &long_chain, "foot_position", x).expect("standard output");
        w.see_all(&vec_of(foot), &want, 1.0, k);
    }
    w.assert();
    eprintln!("largest change of an H entry between the two kernels: {differs:.3e} kg·m²");
    assert!(differs > 1e-3, "the longer shank must change H");
}
