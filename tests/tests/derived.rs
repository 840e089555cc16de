//! The derived kernels (dynamics derived by the generator from each spec's kinematics) against
//! the numeric reference, at 10,000 random states and the edge states, in f64 and f32, for every
//! leg in `specs/`. Tolerances as in `tests/kernel.rs`: 1e-10 (f64) and 1e-4 (f32) of each
//! output's scale, forward dynamics in f32 by its backward error.

use leg_codegen::check::Sample;
use leg_codegen::reference::Chain;
use leg_codegen::{Form, Params, Spec};
use leg_kernel::{Scalar, planar3, quadruped, wright1999_derived, wright1999_offaxis};
use leg_tests::{Outputs, against_reference, edge_samples, flat, rounded_to_f32, samples, spec_path, vec_of};

const STATES: usize = 10_000;

/// Calls every derived function of a kernel with `$n` joints; `$spring` is the call of
/// `spring_torque`, whose arguments depend on whether the leg has springs.
macro_rules! call_derived {
    ($k:path, $t:ty, $n:literal, $x:expr, |$q:ident, $qd:ident| $spring:expr) => {{
        use $k as k;
        let x: &Sample = $x;
        let c = |v: f64| <$t>::from_f64(v);
        let an = |v: &[f64]| -> [$t; $n] { core::array::from_fn(|i| c(v[i])) };
        let a3 = |v: &[f64]| [c(v[0]), c(v[1]), c(v[2])];
        let s = &x.state;
        let ($q, $qd, qdd, tau) = (an(&s.q), an(&s.qd), an(&s.qdd), an(&x.tau));
        let (q, qd) = (&$q, &$qd);
        let (eu, w0, al0, r0) =
            (a3(&s.euler), a3(s.omega0.as_slice()), a3(s.alpha0.as_slice()), a3(s.r0dd.as_slice()));
        let (fg, fgf, ed, edd) =
            (a3(s.fg.as_slice()), a3(x.fg_foot.as_slice()), a3(&x.euler_d), a3(&x.euler_dd));
        let out: Outputs = vec![
            ("mass_matrix", flat(k::mass_matrix(q))),
            ("velocity_terms", vec_of(k::velocity_terms(q, qd))),
            ("gravity_terms", vec_of(k::gravity_terms(q, &eu))),
            ("ground_force_map", flat(k::ground_force_map(q))),
            ("ground_torques", vec_of(k::ground_torques(q, &fgf))),
            ("ground_torques_body", vec_of(k::ground_torques_body(q, &fg))),
            ("body_motion_terms", vec_of(k::body_motion_terms(q, qd, &w0, &al0, &r0))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics(q, qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("forward_dynamics", vec_of(k::forward_dynamics(q, qd, &tau, &eu, &w0, &al0, &r0, &fg))),
            ("mass_matrix_pivots", vec_of(k::mass_matrix_pivots(q))),
            ("shoulder_force", vec_of(k::shoulder_force(q, qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("shoulder_torque", vec_of(k::shoulder_torque(q, qd, &qdd, &eu, &w0, &al0, &r0, &fg))),
            ("spring_torque", vec_of::<$t, $n>($spring)),
            ("foot_position", vec_of(k::foot_position(q))),
            ("foot_frame", flat(k::foot_frame(q))),
            ("foot_jacobian", flat(k::foot_jacobian(q))),
            ("foot_jacobian_dot_qd", vec_of(k::foot_jacobian_dot_qd(q, qd))),
            ("body_rotation", flat(k::body_rotation(&eu))),
            ("omega0_from_euler_rates", vec_of(k::omega0_from_euler_rates(&eu, &ed))),
            ("alpha0_from_euler", vec_of(k::alpha0_from_euler(&eu, &ed, &edd))),
        ];
        out
    }};
}

fn leg(name: &str) -> (Spec, Chain, Vec<Sample>, Vec<Sample>) {
    let spec = leg_codegen::load_spec(&spec_path(&format!("{name}.yaml"))).expect("spec loads");
    let chain = Chain::from_spec(&spec);
    let mut xs = samples(&chain, STATES, 21);
    xs.extend(edge_samples(&chain));
    let xs32 = xs.iter().map(|x| rounded_to_f32(&chain, x)).collect();
    (spec, chain, xs, xs32)
}

#[test]
fn wright1999_derived_matches_the_reference() {
    let (spec, chain, xs, xs32) = leg("wright1999");
    against_reference(&spec, &chain, &xs, 1e-10, "wright1999 derived f64", |x| {
        call_derived!(wright1999_derived, f64, 4, x, |q, qd| k::spring_torque(&q, &qd))
    });
    against_reference(&spec, &chain, &xs32, 1e-4, "wright1999 derived f32", |x| {
        call_derived!(wright1999_derived, f32, 4, x, |q, qd| k::spring_torque(&q, &qd))
    });
}

#[test]
fn offaxis_leg_matches_the_reference() {
    let (spec, chain, xs, xs32) = leg("wright1999_offaxis");
    against_reference(&spec, &chain, &xs, 1e-10, "wright1999_offaxis f64", |x| {
        call_derived!(wright1999_offaxis, f64, 4, x, |q, qd| k::spring_torque(&q, &qd))
    });
    against_reference(&spec, &chain, &xs32, 1e-4, "wright1999_offaxis f32", |x| {
        call_derived!(wright1999_offaxis, f32, 4, x, |q, qd| k::spring_torque(&q, &qd))
    });
}

#[test]
fn planar_three_link_leg_matches_the_reference() {
    let (spec, chain, xs, xs32) = leg("planar3");
    against_reference(&spec, &chain, &xs, 1e-10, "planar3 f64", |x| {
        call_derived!(planar3, f64, 3, x, |q, qd| k::spring_torque())
    });
    against_reference(&spec, &chain, &xs32, 1e-4, "planar3 f32", |x| {
        call_derived!(planar3, f32, 3, x, |q, qd| k::spring_torque())
    });
}

#[test]
fn quadruped_leg_matches_the_reference() {
    let (spec, chain, xs, xs32) = leg("quadruped");
    against_reference(&spec, &chain, &xs, 1e-10, "quadruped f64", |x| {
        call_derived!(quadruped, f64, 3, x, |q, qd| k::spring_torque())
    });
    against_reference(&spec, &chain, &xs32, 1e-4, "quadruped f32", |x| {
        call_derived!(quadruped, f32, 3, x, |q, qd| k::spring_torque())
    });
}

#[test]
fn the_papers_block_structure_emerges_in_the_derived_mass_matrix() {
    // Nothing in the derivation knows the paper's leg: h12 = h13 = h14 = 0 must come out of the
    // constant folding as exact zeros (entries 1, 2, 3 and their mirrors 4, 8, 12), and only
    // where the physics makes them zero for the off-axis leg.
    let zero_block = |name: &str| {
        let spec = leg_codegen::load_spec(&spec_path(name)).expect("spec loads");
        let model = leg_codegen::compile(&spec, Params::Baked, Form::Derived).expect("derives");
        let h = &model.outputs.iter().find(|o| o.name == "mass_matrix").expect("derived H").value.nodes;
        [1, 2, 3, 4, 8, 12].map(|i| model.graph.as_const(h[i]) == Some(0.0))
    };
    assert_eq!(zero_block("wright1999.yaml"), [true; 6]);
    // Off-axis links 2 and 3 couple the yaw to the hip and knee; link 4 keeps its centre of
    // mass on its axis and only an in-plane product of inertia (I4,12), so h14 stays exactly 0.
    assert_eq!(zero_block("wright1999_offaxis.yaml"), [false, false, true, false, false, true]);
}
