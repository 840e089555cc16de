//! Output groups: one function computing several outputs from shared work must give each member
//! exactly what its own function gives (the same operations on the same inputs: bit for bit, in
//! f64 and f32), on every kernel of the crate and on a fixed base; on SIMD lanes, the scalar
//! group's values bit for bit (tests/batch.rs).

use leg_kernel::{Euler321, batch, planar3, quadruped, wright1999, wright1999_derived};
use leg_tests::{samples, typed, wright};

leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, base = fixed, module = rig);

macro_rules! same_as_singles {
    ($k:path, $t:ty, $n:literal, $chain:expr) => {{
        use $k as k;
        for x in samples(&$chain, 1000, 3) {
            let a = typed::<$t, $n, Euler321<$t>>(&x);
            let w = k::inverse_dynamics_wrench(&a.state, &a.qdd, &a.body, &a.force);
            assert_eq!(w.tau, k::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force));
            assert_eq!(w.shoulder_force, k::shoulder_force(&a.state, &a.qdd, &a.body, &a.force));
            assert_eq!(w.shoulder_torque, k::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force));
            let c = k::control_step(&a.state, &a.qdd, &a.body, &a.force);
            assert_eq!(c.tau, w.tau);
            assert_eq!(c.foot_position, k::foot_position(&a.q));
            assert_eq!(c.foot_jacobian, k::foot_jacobian(&a.q));
            assert_eq!(c.foot_jacobian_dot_qd, k::foot_jacobian_dot_qd(&a.state));
        }
    }};
}

// The derivative groups, on the kernels that derive the derivatives.
macro_rules! derivatives_same_as_singles {
    ($k:path, $t:ty, $n:literal, $chain:expr) => {{
        use $k as k;
        for x in samples(&$chain, 300, 6) {
            let a = typed::<$t, $n, Euler321<$t>>(&x);
            let d = k::inverse_dynamics_derivatives(&a.state, &a.qdd, &a.body, &a.force);
            assert_eq!(d.dq, k::inverse_dynamics_dq(&a.state, &a.qdd, &a.body, &a.force));
            assert_eq!(d.dqd, k::inverse_dynamics_dqd(&a.state, &a.qdd, &a.body, &a.force));
            assert_eq!(d.mass_matrix, k::mass_matrix(&a.q));
            let f = k::forward_dynamics_derivatives(&a.state, &a.tau, &a.body, &a.force);
            assert_eq!(f.dq, k::forward_dynamics_dq(&a.state, &a.tau, &a.body, &a.force));
            assert_eq!(f.dqd, k::forward_dynamics_dqd(&a.state, &a.tau, &a.body, &a.force));
            assert_eq!(f.dtau, k::forward_dynamics_dtau(&a.state, &a.tau, &a.body, &a.force));
        }
    }};
}

#[test]
fn derivative_groups_give_their_members_bit_for_bit() {
    let chain = leg_codegen::validate::reference::Chain::from_spec(&wright());
    derivatives_same_as_singles!(wright1999_derived, f64, 4, chain);
    derivatives_same_as_singles!(wright1999_derived, f32, 4, chain);
    let chain = leg_codegen::validate::reference::Chain::from_spec(&leg_tests::spec("quadruped"));
    derivatives_same_as_singles!(quadruped, f64, 3, chain);
}

#[test]
fn groups_give_their_members_bit_for_bit() {
    let chain = leg_codegen::validate::reference::Chain::from_spec(&wright());
    same_as_singles!(wright1999, f64, 4, chain);
    same_as_singles!(wright1999, f32, 4, chain);
    same_as_singles!(wright1999_derived, f64, 4, chain);
    same_as_singles!(wright1999_derived, f32, 4, chain);
    let chain = leg_codegen::validate::reference::Chain::from_spec(&leg_tests::spec("quadruped"));
    same_as_singles!(quadruped, f64, 3, chain);
    let chain = leg_codegen::validate::reference::Chain::from_spec(&leg_tests::spec("planar3"));
    same_as_singles!(planar3, f64, 3, chain);
}

#[test]
fn a_fixed_base_has_the_groups_without_the_body() {
    let chain = leg_codegen::validate::reference::Chain::from_spec(&wright());
    for x in leg_tests::states(&chain, leg_codegen::Base::Fixed, 200, 4) {
        let a = typed::<f64, 4, ()>(&x);
        let c = rig::control_step(&a.state, &a.qdd, &a.force);
        assert_eq!(c.tau, rig::inverse_dynamics(&a.state, &a.qdd, &a.force));
        assert_eq!(c.foot_jacobian, rig::foot_jacobian(&a.q));
        let w = rig::inverse_dynamics_wrench(&a.state, &a.qdd, &a.force);
        assert_eq!(w.shoulder_torque, rig::shoulder_torque(&a.state, &a.qdd, &a.force));
        let d = rig::inverse_dynamics_derivatives(&a.state, &a.qdd, &a.force);
        assert_eq!(d.dq, rig::inverse_dynamics_dq(&a.state, &a.qdd, &a.force));
        assert_eq!(d.mass_matrix, rig::mass_matrix(&a.q));
        let f = rig::forward_dynamics_derivatives(&a.state, &a.tau, &a.force);
        assert_eq!(f.dq, rig::forward_dynamics_dq(&a.state, &a.tau, &a.force));
        assert_eq!(f.dtau, rig::forward_dynamics_dtau(&a.state, &a.tau, &a.force));
    }
}

#[test]
fn groups_run_on_lanes() {
    use wright1999_derived as k;
    let chain = leg_codegen::validate::reference::Chain::from_spec(&wright());
    type Inputs = (k::JointState<f64>, [f64; 4], k::Body<f64>, k::GroundForce<f64>);
    let xs: Vec<Inputs> = samples(&chain, 1001, 5)
        .iter()
        .map(|x| {
            let a = typed::<f64, 4, Euler321<f64>>(x);
            (a.state, a.qdd, a.body, a.force)
        })
        .collect();
    let mut lanes = vec![k::ControlStep::<f64>::default(); xs.len()];
    batch::map_lanes(&xs, &mut lanes, |w| k::control_step(&w.0, &w.1, &w.2, &w.3)).expect("equal lengths");
    let mut wrench = vec![k::InverseDynamicsWrench::<f64>::default(); xs.len()];
    batch::map_lanes(&xs, &mut wrench, |w| k::inverse_dynamics_wrench(&w.0, &w.1, &w.2, &w.3))
        .expect("equal lengths");
    // Bit for bit: the lanes' sin/cos give each lane the scalar function's bits.
    for (i, x) in xs.iter().enumerate() {
        assert_eq!(lanes[i], k::control_step(&x.0, &x.1, &x.2, &x.3), "control_step lanes, state {i}");
        assert_eq!(wrench[i], k::inverse_dynamics_wrench(&x.0, &x.1, &x.2, &x.3), "wrench lanes, state {i}");
    }
}
