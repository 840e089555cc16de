//! The derived form: every standard output the table marks derivable, from the spec's
//! kinematics alone, by the symbolic Newton–Euler pass.
//!
//! Each part of the dynamics is the same recursion with only its inputs switched on (the
//! inputs that are off are constant zeros, which fold away): H column by column from unit
//! accelerations, B v from the rates alone, the gravity torques from gravity alone, and so on.

use super::kinematics::ActuatorNodes;
use super::kinematics::{Kinematics, inputs};
use super::linalg::{Algebra, M3, V3, ldl, solve_symmetric, transpose};
use super::regressor::{BaseParameters, DRIVE_NAMES, base_parameters, parameter_name};
use super::rnea::Motion;
use crate::formula::Shape;
use crate::interface::InputKey;
use crate::interface::{Id, InputGroup, Standard, derived_outputs};
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::spec::Base;

/// The derived standard outputs of a kernel, and what the derivation found of the chain.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The outputs in table order: each with its shape and its entries, row-major.
    pub outputs: Vec<(&'static Standard, Shape, Vec<NodeId>)>,
    /// The chain's base parameters (those of the kernel's base: a fixed base shows fewer).
    pub base_parameters: BaseParameters,
}

/// Row-major n × k entries from k columns of n.
fn from_columns(cols: &[Vec<NodeId>], n: usize) -> Vec<NodeId> {
    (0..n).flat_map(|i| cols.iter().map(move |c| c[i])).collect()
}

/// The derived standard outputs of a kernel on `base`; `params` are the spec's parameter
/// values (a runtime kernel's base parameters are found at them).
pub fn derive(g: &mut Graph, kin: &Kinematics, base: Base, params: &[f64]) -> Derived {
    let n = kin.links.len();
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let (zn, z3) = (vec![zero; n], [zero; 3]);
    let (qd, qdd, tau) =
        (inputs(g, InputGroup::Qd, n), inputs(g, InputGroup::Qdd, n), inputs(g, InputGroup::Tau, n));
    let mut three = |grp: InputGroup| {
        if grp.exists(base) {
            let v = inputs(g, grp, 3);
            [v[0], v[1], v[2]]
        } else {
            z3
        }
    };
    let [omega0, alpha0, r0dd, fg, fg_foot] =
        [InputGroup::Omega0, InputGroup::Alpha0, InputGroup::R0dd, InputGroup::Fg, InputGroup::FgFoot]
            .map(&mut three);
    let chain = kin.chain();
    let mut al = Algebra { g };
    let base_acc = al.sub(r0dd, kin.body.g_body);
    let no_gravity = al.neg(kin.body.g_body);
    // The ground force into the foot frame one joint's rotation at a time, A_{i,i-1} ⋯ A_{1,0} F:
    // n rotations of a vector cost fewer operations than the composed A_{n,0} (n − 1 products of
    // matrices, which inverse dynamics needs for nothing else).
    let fg_tip = kin.links.iter().fold(fg, |v, l| al.mul(&l.rotation, v));
    let (fg_tip_push, fg_foot_push) = (al.neg(fg_tip), al.neg(fg_foot));
    let motion = |qd: &[NodeId], qdd: &[NodeId], w: V3, wd: V3, r0dd_minus_g: V3, f: V3| Motion {
        qd: qd.to_vec(),
        qdd: qdd.to_vec(),
        omega0: w,
        alpha0: wd,
        r0dd_minus_g,
        tip_force: f,
    };
    let mut full = chain.rnea(g, &motion(&qd, &qdd, omega0, alpha0, base_acc, fg_tip));
    // Friction is in the torque the drives deliver (inverse dynamics, and so forward dynamics),
    // not in the parts of eq 18, which stay the rigid leg's (and its rotors').
    let actuated = kin.links.iter().any(|l| l.actuator.is_some());
    let friction: Vec<NodeId> = kin
        .links
        .iter()
        .zip(&qd)
        .map(|(l, &rate)| l.actuator.map_or(zero, |a| a.friction(g, rate)))
        .collect();
    for (t, &f) in full.tau.iter_mut().zip(&friction) {
        *t = g.add(*t, f);
    }
    let mut h = vec![zero; n * n];
    for j in 0..n {
        let mut unit = zn.clone();
        unit[j] = one;
        let col = chain.rnea(g, &motion(&zn, &unit, z3, z3, z3, z3)).tau;
        // The lower triangle, mirrored: H is symmetric to the last bit.
        for i in j..n {
            h[i * n + j] = col[i];
            h[j * n + i] = col[i];
        }
    }
    let velocity = chain.rnea(g, &motion(&qd, &zn, z3, z3, z3, z3)).tau;
    let gravity_terms = chain.rnea(g, &motion(&zn, &zn, z3, z3, no_gravity, z3)).tau;
    // A F_G = Jᵀ F: the pass with the tip force reversed gives it with the sign of eq 18.
    let ground_body = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, fg_tip_push)).tau;
    let ground_foot = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, fg_foot_push)).tau;
    let mut map = vec![zero; n * 3];
    for k in 0..3 {
        let mut e = [zero; 3];
        e[k] = g.constant(-1.0);
        let col = chain.rnea(g, &motion(&zn, &zn, z3, z3, z3, e)).tau;
        for i in 0..n {
            map[i * 3 + k] = col[i];
        }
    }
    // d: what the body's motion adds to the torques of q̇ alone, with the sign of eq 18.
    let moving = chain.rnea(g, &motion(&qd, &zn, omega0, alpha0, r0dd, z3)).tau;
    let body_terms: Vec<NodeId> = (0..n).map(|i| g.sub(velocity[i], moving[i])).collect();
    let bias = chain.rnea(g, &motion(&qd, &zn, omega0, alpha0, base_acc, fg_tip)).tau;
    let rhs: Vec<NodeId> = (0..n)
        .map(|i| {
            let b = g.add(bias[i], friction[i]);
            g.sub(tau[i], b)
        })
        .collect();
    let qdd_fd = solve_symmetric(g, &h, &rhs, n);
    let pivots = ldl(g, &h, n).2;
    let mut al = Algebra { g };
    let shoulder_force = al.neg(full.root.0);
    let shoulder_torque = al.neg(full.root.1);
    // Derivatives: forward mode through the torques, every other input held.
    let key = |grp: InputGroup, i: usize| InputKey::State(grp, i as u8);
    let by = |g: &mut Graph, roots: &[NodeId], keys: &[InputKey]| -> Vec<Vec<NodeId>> {
        keys.iter().map(|&k| g.partial(roots, k)).collect()
    };
    let q_keys: Vec<InputKey> = (0..n).map(|i| key(InputGroup::Q, i)).collect();
    let qd_keys: Vec<InputKey> = (0..n).map(|i| key(InputGroup::Qd, i)).collect();
    let id_dq = by(g, &full.tau, &q_keys);
    let id_dqd = by(g, &full.tau, &qd_keys);
    let body_keys: Vec<InputKey> = [InputGroup::Omega0, InputGroup::Alpha0, InputGroup::R0dd, InputGroup::Fg]
        .into_iter()
        .filter(|grp| grp.exists(base))
        .flat_map(|grp| (0..3).map(move |i| key(grp, i)))
        .collect();
    let id_dbody = by(g, &full.tau, &body_keys);
    // q̈ = H⁻¹ (τ − bias): ∂q̈/∂x = −H⁻¹ ∂(inverse dynamics)/∂x at q̈ = forward dynamics.
    let at_fd = |g: &mut Graph, cols: &[Vec<NodeId>]| -> Vec<Vec<NodeId>> {
        cols.iter()
            .map(|c| {
                let d = g.substitute(c, &|k| match k {
                    InputKey::State(InputGroup::Qdd, i) => Some(qdd_fd[i as usize]),
                    _ => None,
                });
                let minus: Vec<NodeId> = d.iter().map(|&x| g.neg(x)).collect();
                solve_symmetric(g, &h, &minus, n)
            })
            .collect()
    };
    let fd_dq = at_fd(g, &id_dq);
    let fd_dqd = at_fd(g, &id_dqd);
    let fd_dtau: Vec<Vec<NodeId>> = (0..n)
        .map(|j| {
            let e: Vec<NodeId> = (0..n).map(|i| g.constant(if i == j { 1.0 } else { 0.0 })).collect();
            solve_symmetric(g, &h, &e, n)
        })
        .collect();
    // The regressor: the same motion, each inertial parameter alone.
    let regressor_motion = motion(&qd, &qdd, omega0, alpha0, base_acc, z3);
    let mut regressor = chain.regressor(g, &regressor_motion);
    let mut names: Vec<String> = (0..regressor.len()).map(parameter_name).collect();
    // Each drive's armature, viscous and Coulomb columns after the links'.
    for (j, l) in kin.links.iter().enumerate() {
        let Some(a) = l.actuator else { continue };
        let unit = |g: &mut Graph, v: NodeId| -> Vec<NodeId> {
            (0..n).map(|i| if i == j { v } else { g.constant(0.0) }).collect()
        };
        let rotor = chain.rotor_column(g, &regressor_motion, j);
        let law = ActuatorNodes { viscous: zero, coulomb: one, ..a }.friction(g, qd[j]);
        regressor.extend([rotor, unit(g, qd[j]), unit(g, law)]);
        names.extend(DRIVE_NAMES.iter().map(|d| format!("{d}_{}", j + 1)));
    }
    let known: Vec<NodeId> = ground_body.iter().map(|&t| g.neg(t)).collect();
    let base_params = base_parameters(g, &regressor, names, base, params);
    let base_columns: Vec<Vec<NodeId>> = base_params.columns.iter().map(|&c| regressor[c].clone()).collect();
    let k = kinematic(g, kin, &qd, base);
    // Motor side: the drive's torque τ/N and current τ/(N k_t), where declared.
    let motor = |g: &mut Graph, current: bool| -> Option<Vec<NodeId>> {
        let drives: Vec<_> = kin.links.iter().map(|l| l.actuator).collect::<Option<_>>()?;
        drives
            .iter()
            .zip(&full.tau)
            .map(|(a, &t)| {
                let m = g.div(t, a.gear);
                if current { Some(g.div(m, a.torque_constant?)) } else { Some(m) }
            })
            .collect()
    };
    let (motor_torques, motor_currents) = (motor(g, false), motor(g, true));
    let outputs = derived_outputs(base)
        .filter_map(|s| {
            let value = match s.id {
                Id::FrictionTorques if actuated => friction.clone(),
                Id::MotorTorques => motor_torques.clone()?,
                Id::MotorCurrents => motor_currents.clone()?,
                // Without a drive they would be zeros, or the rigid torques: left out, so that
                // a kernel without actuators is what it was.
                Id::FrictionTorques => return None,
                Id::MassMatrix => h.clone(),
                Id::VelocityTerms => velocity.clone(),
                Id::GravityTerms => gravity_terms.clone(),
                Id::GroundForceMap => map.clone(),
                Id::GroundTorques => ground_foot.clone(),
                Id::GroundTorquesBody => ground_body.clone(),
                Id::BodyMotionTerms => body_terms.clone(),
                Id::InverseDynamics => full.tau.clone(),
                Id::ForwardDynamics => qdd_fd.clone(),
                Id::MassMatrixPivots => pivots.clone(),
                Id::ShoulderForce => shoulder_force.to_vec(),
                Id::ShoulderTorque => shoulder_torque.to_vec(),
                Id::JointWrenches => {
                    full.wrenches.iter().flat_map(|(f, m)| f.iter().chain(m)).copied().collect()
                }
                Id::InverseDynamicsDq => from_columns(&id_dq, n),
                Id::InverseDynamicsDqd => from_columns(&id_dqd, n),
                Id::InverseDynamicsDbody => from_columns(&id_dbody, n),
                Id::ForwardDynamicsDq => from_columns(&fd_dq, n),
                Id::ForwardDynamicsDqd => from_columns(&fd_dqd, n),
                Id::ForwardDynamicsDtau => from_columns(&fd_dtau, n),
                Id::Regressor => from_columns(&regressor, n),
                Id::KnownTorques => known.clone(),
                Id::BaseRegressor => from_columns(&base_columns, n),
                Id::SpringTorque => k.springs.clone(),
                Id::ShoulderPosition => kin.body.shoulder.to_vec(),
                Id::FootPosition => k.foot_position.clone(),
                Id::FootFrame => k.foot_frame.clone(),
                Id::FootJacobian => k.jacobian.clone(),
                Id::FootJacobianDotQd => k.jdot_qd.clone(),
                // Present exactly where the table's `needs` makes them available (a test checks).
                Id::BodyRotation => k.body_rotation.clone()?,
                Id::Omega0FromEulerRates => k.euler.as_ref()?.0.clone(),
                Id::Alpha0FromEuler => k.euler.as_ref()?.1.clone(),
                // Not derivable: only a spec's formula gives them (the table says so).
                Id::VelocityProducts
                | Id::VelocityMatrix
                | Id::GravityDirection
                | Id::GravityMatrix
                | Id::EulerRatesFromOmega0 => return None,
                // A vehicle's (`VEHICLE`, `mechanics::vehicle`), never a leg's.
                Id::VehicleMassMatrix
                | Id::VehicleBiasForces
                | Id::VehicleInverseDynamics
                | Id::VehicleForwardDynamics
                | Id::ContactJacobians
                | Id::ContactJacobiansDotV
                | Id::VehicleCentreOfMass
                | Id::CentroidalMomentumMatrix
                | Id::ContactForwardDynamics => return None,
            };
            let shape = match s.id {
                // 10 per link, and 3 per drive.
                Id::Regressor => Shape::Matrix(n, regressor.len()),
                _ => s.shape.shape(n).unwrap_or(Shape::Matrix(n, base_params.count())),
            };
            Some((s, shape, value))
        })
        .collect();
    Derived { outputs, base_parameters: base_params }
}

/// The kinematic outputs of the derivation.
struct KinematicOutputs {
    springs: Vec<NodeId>,
    foot_position: Vec<NodeId>,
    foot_frame: Vec<NodeId>,
    jacobian: Vec<NodeId>,
    jdot_qd: Vec<NodeId>,
    body_rotation: Option<Vec<NodeId>>,
    /// ω0 and α0 from Euler angles, rates and accelerations.
    euler: Option<(Vec<NodeId>, Vec<NodeId>)>,
}

/// The kinematic standard outputs: springs, the foot's position, frame, Jacobian and J̇ q̇, and
/// the body's rotation and Euler rates where the attitude form has them.
fn kinematic(g: &mut Graph, kin: &Kinematics, qd: &[NodeId], base: Base) -> KinematicOutputs {
    let n = kin.links.len();
    let zero = g.constant(0.0);
    let springs: Vec<NodeId> = kin
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| match l.spring {
            Some([k, rest, c]) => {
                let q = g.input(InputKey::State(InputGroup::Q, i as u8));
                let stretch = g.sub(q, rest);
                let (ks, cv) = (g.mul(k, stretch), g.mul(c, qd[i]));
                let t = g.add(ks, cv);
                g.neg(t)
            }
            None => zero,
        })
        .collect();
    let foot: M3 = kin.foot_rotation();
    let mut al = Algebra { g };
    // The tip from each joint, outermost first.
    let mut from = vec![al.zero(); n];
    let mut acc = al.zero();
    for i in (0..n).rev() {
        acc = al.add(acc, kin.links[i].x);
        from[i] = acc;
    }
    let cols: Vec<V3> = (0..n).map(|i| al.cross(kin.links[i].z, from[i])).collect();
    let jac: Vec<NodeId> = (0..3).flat_map(|r| cols.iter().map(move |c| c[r])).collect();
    let mut jdot_qd = Vec::with_capacity(3);
    for r in 0..3 {
        let mut sum = g.constant(0.0);
        for (c, &rate) in qd.iter().enumerate() {
            let d = g.time_derivative(jac[r * n + c], &super::rate_on(base)).expect("J depends on q only");
            let t = g.mul(d, rate);
            sum = g.add(sum, t);
        }
        jdot_qd.push(sum);
    }
    let mut out = KinematicOutputs {
        springs,
        foot_position: from[0].to_vec(),
        foot_frame: transpose(&foot, 3, 3),
        jacobian: jac,
        jdot_qd,
        body_rotation: None,
        euler: None,
    };
    let Some(a01) = kin.body.a01.filter(|_| matches!(base, Base::Moving(_))) else {
        return out;
    };
    out.body_rotation = Some(a01.to_vec());
    if base != Base::Moving(crate::spec::Attitude::Euler321) {
        return out;
    }
    // ω0 from Euler rates: [ω0]× = −Ȧ01 A01ᵀ, differentiated symbolically; α0 = dω0/dt.
    let a01dot: Vec<NodeId> = a01
        .iter()
        .map(|&e| g.time_derivative(e, &super::rate_on(base)).expect("A01 depends on the Euler angles only"))
        .collect();
    let mut entry = |r: usize, c: usize| {
        let mut s = g.constant(0.0);
        for k in 0..3 {
            let p = g.mul(a01dot[r * 3 + k], a01[c * 3 + k]);
            s = g.sub(s, p);
        }
        s
    };
    let omega = [entry(2, 1), entry(0, 2), entry(1, 0)];
    let alpha: Vec<NodeId> = omega
        .iter()
        .map(|&w| {
            g.time_derivative(w, &super::rate_on(base)).expect("ω0 depends on the Euler angles and rates")
        })
        .collect();
    out.euler = Some((omega.to_vec(), alpha));
    out
}
