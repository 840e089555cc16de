//! The derived kernels (dynamics derived by the generator from each spec's kinematics) against
//! the numeric reference, at 10,000 random states and the edge states, in f64 and f32, for every
//! leg in `specs/`. Tolerances as in `tests/kernel.rs`: 1e-10 (f64) and 1e-4 (f32) of each
//! output's scale, forward dynamics in f32 by its backward error. The spring torque of a leg
//! without springs is a function like any other (`spring_torque(&state)`, all zeros): the
//! signature is the interface's, not what the simplifier left.

use leg_codegen::Form;
use leg_codegen::state::State;
use leg_codegen::validate::reference::Chain;
use leg_kernel::{Euler321, planar3, quadruped, wright1999_derived, wright1999_offaxis};
use leg_tests::{
    Outputs, against_reference, edge_samples, flat, rounded_to_f32, samples, spec_path, typed, vec_of,
};

const STATES: usize = 10_000;

/// Calls every derived function of a kernel with `$n` joints.
macro_rules! call_derived {
    ($k:path, $t:ty, $n:literal, $x:expr) => {{
        use $k as k;
        let a = typed::<$t, $n, Euler321<$t>>($x);
        let out: Outputs = vec![
            ("mass_matrix", flat(k::mass_matrix(&a.q))),
            ("velocity_terms", vec_of(k::velocity_terms(&a.state))),
            ("gravity_terms", vec_of(k::gravity_terms(&a.q, &a.attitude))),
            ("ground_force_map", flat(k::ground_force_map(&a.q))),
            ("ground_torques", vec_of(k::ground_torques(&a.q, &a.force_foot))),
            ("ground_torques_body", vec_of(k::ground_torques_body(&a.q, &a.force))),
            ("body_motion_terms", vec_of(k::body_motion_terms(&a.state, &a.body))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force))),
            ("forward_dynamics", vec_of(k::forward_dynamics(&a.state, &a.tau, &a.body, &a.force))),
            ("mass_matrix_pivots", vec_of(k::mass_matrix_pivots(&a.q))),
            ("shoulder_force", vec_of(k::shoulder_force(&a.state, &a.qdd, &a.body, &a.force))),
            ("shoulder_torque", vec_of(k::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force))),
            ("joint_wrenches", flat(k::joint_wrenches(&a.state, &a.qdd, &a.body, &a.force))),
            ("spring_torque", vec_of(k::spring_torque(&a.state))),
            ("foot_position", vec_of(k::foot_position(&a.q))),
            ("foot_frame", flat(k::foot_frame(&a.q))),
            ("foot_jacobian", flat(k::foot_jacobian(&a.q))),
            ("foot_jacobian_dot_qd", vec_of(k::foot_jacobian_dot_qd(&a.state))),
            ("body_rotation", flat(k::body_rotation(&a.attitude))),
            ("omega0_from_euler_rates", vec_of(k::omega0_from_euler_rates(&a.attitude, &a.rates))),
            ("alpha0_from_euler", vec_of(k::alpha0_from_euler(&a.attitude, &a.rates, &a.accelerations))),
        ];
        out
    }};
}

fn leg(name: &str) -> (Chain, Vec<State>, Vec<State>) {
    let chain = Chain::from_spec(&leg_tests::spec(name));
    let mut xs = samples(&chain, STATES, 21);
    xs.extend(edge_samples(&chain));
    let xs32 = xs.iter().map(|x| rounded_to_f32(&chain, x)).collect();
    (chain, xs, xs32)
}

#[test]
fn wright1999_derived_matches_the_reference() {
    let (chain, xs, xs32) = leg("wright1999");
    against_reference(&chain, &xs, 1e-10, "wright1999 derived f64", |x| {
        call_derived!(wright1999_derived, f64, 4, x)
    });
    against_reference(&chain, &xs32, 1e-4, "wright1999 derived f32", |x| {
        call_derived!(wright1999_derived, f32, 4, x)
    });
}

#[test]
fn offaxis_leg_matches_the_reference() {
    let (chain, xs, xs32) = leg("wright1999_offaxis");
    against_reference(&chain, &xs, 1e-10, "wright1999_offaxis f64", |x| {
        call_derived!(wright1999_offaxis, f64, 4, x)
    });
    against_reference(&chain, &xs32, 1e-4, "wright1999_offaxis f32", |x| {
        call_derived!(wright1999_offaxis, f32, 4, x)
    });
}

#[test]
fn planar_three_link_leg_matches_the_reference() {
    let (chain, xs, xs32) = leg("planar3");
    against_reference(&chain, &xs, 1e-10, "planar3 f64", |x| call_derived!(planar3, f64, 3, x));
    against_reference(&chain, &xs32, 1e-4, "planar3 f32", |x| call_derived!(planar3, f32, 3, x));
}

#[test]
fn quadruped_leg_matches_the_reference() {
    let (chain, xs, xs32) = leg("quadruped");
    against_reference(&chain, &xs, 1e-10, "quadruped f64", |x| call_derived!(quadruped, f64, 3, x));
    against_reference(&chain, &xs32, 1e-4, "quadruped f32", |x| call_derived!(quadruped, f32, 3, x));
}

#[test]
fn the_papers_block_structure_emerges_in_the_derived_mass_matrix() {
    // Nothing in the derivation knows the paper's leg: h12 = h13 = h14 = 0 must come out of the
    // constant folding as exact zeros (entries 1, 2, 3 and their mirrors 4, 8, 12), and only
    // where the physics makes them zero for the off-axis leg.
    let zero_block = |name: &str| {
        let spec = leg_codegen::load_spec(&spec_path(name)).expect("spec loads");
        let model =
            leg_codegen::compile(&spec, &leg_codegen::Options { form: Form::Derived, ..Default::default() })
                .expect("derives");
        let h = &model.outputs.iter().find(|o| o.name == "mass_matrix").expect("derived H").value.nodes;
        [1, 2, 3, 4, 8, 12].map(|i| model.graph.as_const(h[i]) == Some(0.0))
    };
    assert_eq!(zero_block("wright1999.yaml"), [true; 6]);
    // Off-axis links 2 and 3 couple the yaw to the hip and knee; link 4 keeps its centre of
    // mass on its axis and only an in-plane product of inertia (I4,12), so h14 stays exactly 0.
    assert_eq!(zero_block("wright1999_offaxis.yaml"), [false, false, true, false, false, true]);
}
