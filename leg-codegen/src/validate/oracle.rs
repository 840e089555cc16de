//! The reference value of every standard output, computed by the numeric reference from the
//! state alone, with the sign conventions of docs/spec.md ("Standard outputs").

use super::reference::{Chain, Drive};
use crate::interface::{Id, Standard};
use crate::state::{State, body_rotation};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The ten products of joint rates of B's velocity vector for a 4-joint leg, and in general
/// all q̇_a q̇_b with a ≤ b in row-major order: (q̇1², q̇1q̇2, …, q̇1q̇n, q̇2², …, q̇n²).
pub fn velocity_products(qd: &[f64]) -> Vec<f64> {
    let n = qd.len();
    (0..n).flat_map(|a| (a..n).map(move |b| qd[a] * qd[b])).collect()
}

/// ω0 from Euler angles and rates, by differentiating A01 numerically: Ȧ01 = −[ω0]× A01.
fn omega_numeric(euler: [f64; 3], rates: [f64; 3], h: f64) -> Vector3<f64> {
    let at = |t: f64| body_rotation([0, 1, 2].map(|k| euler[k] + rates[k] * t));
    let adot = (at(h) - at(-h)) / (2.0 * h);
    let w = -adot * at(0.0).transpose();
    Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)])
}

fn flat(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)])).collect()
}

fn flat3(m: &Matrix3<f64>) -> Vec<f64> {
    (0..3).flat_map(|r| (0..3).map(move |c| m[(r, c)])).collect()
}

fn neg(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(|a| -a).collect()
}

/// Forward dynamics: H q̈ = τ − (the torques at q̈ = 0) with the state's τ, whatever its
/// rounding; `None` for a singular H.
fn forward_dynamics(chain: &Chain, x: &State) -> Option<Vec<f64>> {
    let n = chain.dof();
    let bias = chain.inverse_dynamics(&State { qdd: vec![0.0; n], ..x.clone() });
    let rhs = DVector::from_iterator(n, x.tau.iter().zip(&bias).map(|(t, b)| t - b));
    Some(chain.mass_matrix(&x.q).cholesky()?.solve(&rhs).as_slice().to_vec())
}

/// The inputs a derivative is taken by.
#[derive(Clone, Copy)]
enum Input {
    Q,
    Qd,
    Tau,
    /// ω0, α0, R̈0 and the ground force (body components), three each.
    Body,
}

impl Input {
    /// Entry `j` of these inputs in `s`.
    fn entry(self, s: &mut State, j: usize) -> &mut f64 {
        match self {
            Input::Q => &mut s.q[j],
            Input::Qd => &mut s.qd[j],
            Input::Tau => &mut s.tau[j],
            Input::Body => match j / 3 {
                0 => &mut s.omega0[j % 3],
                1 => &mut s.alpha0[j % 3],
                2 => &mut s.r0dd[j % 3],
                _ => &mut s.fg[j % 3],
            },
        }
    }
}

/// The Jacobian of `f` by `count` entries of `by` at `x`, row-major (row i, column j:
/// ∂f_i/∂x_j), by the five-point central difference with steps of 1e-3 relative to each entry
/// (at least 1e-3 absolute): error about h⁴ f⁽⁵⁾/30 + ε f / h.
fn differenced(
    x: &State,
    count: usize,
    f: &dyn Fn(&State) -> Option<Vec<f64>>,
    by: Input,
) -> Option<Vec<f64>> {
    let mut cols = Vec::with_capacity(count);
    for j in 0..count {
        let mut s = x.clone();
        let v = *by.entry(&mut s, j);
        let h = 1e-3 * v.abs().max(1.0);
        let mut at = |k: f64| {
            *by.entry(&mut s, j) = v + k * h;
            f(&s)
        };
        let (p1, m1, p2, m2) = (at(1.0)?, at(-1.0)?, at(2.0)?, at(-2.0)?);
        let d = (0..p1.len()).map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h)).collect();
        cols.push(d);
    }
    let rows = cols.first().map_or(0, Vec::len);
    Some((0..rows).flat_map(|i| cols.iter().map(move |c| c[i])).collect())
}

/// ∂q̈/∂x of forward dynamics as −H⁻¹ ∂τ/∂x at q̈ = forward dynamics, the torques'
/// derivative differenced: near a singular H, q̈'s own higher derivatives are too large for
/// differences of forward dynamics itself to be accurate.
fn forward_dynamics_by(chain: &Chain, x: &State, by: Input) -> Option<Vec<f64>> {
    let n = chain.dof();
    let at = State { qdd: forward_dynamics(chain, x)?, ..x.clone() };
    let d = DMatrix::from_row_slice(n, n, &inverse_dynamics_by(chain, &at, by)?);
    let solved = chain.mass_matrix(&x.q).cholesky()?.solve(&(-d));
    Some(flat(&solved))
}

/// ∂(inverse dynamics)/∂x, row-major: the recursion's torques differenced, friction's
/// derivative by q̇ added in closed form (a Coulomb law is too steep near q̇ = 0, or not
/// differentiable at all, for differences with steps of 1e-3).
fn inverse_dynamics_by(chain: &Chain, x: &State, by: Input) -> Option<Vec<f64>> {
    let n = chain.dof();
    let count = if matches!(by, Input::Body) { 12 } else { n };
    let mut d = differenced(x, count, &|s| Some(chain.rnea(s).tau), by)?;
    if matches!(by, Input::Qd) {
        for (i, slope) in chain.friction_slopes(&x.qd).into_iter().enumerate() {
            d[i * n + i] += slope;
        }
    }
    Some(d)
}

/// The inertial-parameter regressor, n × 10n: column (k, p) is the change of the torques when
/// link k's parameter p (mass, first moments, inertia about the joint) grows by one, which is
/// exact as the torques are affine in the parameters.
fn regressor(chain: &Chain, x: &State) -> Vec<f64> {
    use crate::mechanics::regressor::{PER_LINK, inertial_parameters, link_inertials};
    let n = chain.dof();
    let still = State { fg: [0.0; 3], ..x.clone() };
    let with = |chain: &Chain, k: usize, p: &[f64; PER_LINK]| {
        let (m, c, i) = link_inertials(p);
        let mut changed = chain.clone();
        let link = &mut changed.links[k];
        (link.mass, link.com) = (m, Vector3::from(c));
        link.inertia = Matrix3::from_fn(|r, k| i[r][k]);
        changed
    };
    let mut cols = Vec::with_capacity(n * PER_LINK + 3 * n);
    for k in 0..n {
        let l = &chain.links[k];
        let ic = std::array::from_fn(|r| std::array::from_fn(|c| l.inertia[(r, c)]));
        // τ is affine in π, so a column is the same difference from any set: a massless link
        // (whose first moments cannot change without a mass) is measured from a unit body.
        let pi = if l.mass == 0.0 {
            inertial_parameters(1.0, [0.0; 3], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        } else {
            inertial_parameters(l.mass, l.com.into(), ic)
        };
        let base_chain = with(chain, k, &pi);
        let base = base_chain.rnea(&still).tau;
        for p in 0..PER_LINK {
            let mut more = pi;
            more[p] += 1.0;
            let tau = with(&base_chain, k, &more).rnea(&still).tau;
            cols.push(tau.iter().zip(&base).map(|(a, b)| a - b).collect::<Vec<f64>>());
        }
    }
    // Each drive: the torques of its rotor alone per unit of reflected armature (a chain of
    // massless links with that drive only), then unit viscous and Coulomb friction.
    for (j, link) in chain.links.iter().enumerate() {
        let Some(drive) = &link.drive else { continue };
        let mut alone = chain.clone();
        for (i, l) in alone.links.iter_mut().enumerate() {
            (l.mass, l.inertia) = (0.0, Matrix3::zeros());
            l.drive = (i == j).then(|| {
                let rotor = drive.rotor.map(|(_, axis)| (1.0 / (drive.gear * drive.gear), axis));
                Drive { rotor, armature: 1.0, ..drive.clone() }
            });
        }
        cols.push(alone.rnea_with_gravity(&still, Vector3::zeros()).tau);
        let unit = |v: f64| (0..n).map(|i| if i == j { v } else { 0.0 }).collect::<Vec<f64>>();
        let coulomb = Drive { viscous: 0.0, coulomb: 1.0, ..drive.clone() };
        cols.extend([unit(x.qd[j]), unit(coulomb.friction(x.qd[j]))]);
    }
    (0..n).flat_map(|i| cols.iter().map(move |c| c[i])).collect()
}

/// The base regressor: the reference regressor's `columns` (a kernel's base parameters).
pub fn base_regressor(chain: &Chain, x: &State, columns: &[usize]) -> Vec<f64> {
    let full = regressor(chain, x);
    let width = full.len() / chain.dof().max(1);
    let full = &full;
    (0..chain.dof()).flat_map(|i| columns.iter().map(move |&c| full[i * width + c])).collect()
}

/// The reference value of standard output `s` at `x`, flattened row-major; `None` where the
/// state does not determine it (Euler outputs without Euler angles, a singular H).
pub fn value(chain: &Chain, s: &Standard, x: &State) -> Option<Vec<f64>> {
    let n = chain.dof();
    let kin = chain.kinematics(&x.q);
    let foot = kin.frames.last().copied().unwrap_or_else(Matrix3::identity);
    let euler = x.attitude.euler();
    Some(match s.id {
        // A vehicle's: its own reference is the tree's (`validate::vehicle`).
        Id::VehicleMassMatrix
        | Id::VehicleBiasForces
        | Id::VehicleInverseDynamics
        | Id::VehicleForwardDynamics
        | Id::ContactJacobians
        | Id::ContactJacobiansDotV
        | Id::VehicleCentreOfMass
        | Id::CentroidalMomentumMatrix
        | Id::ContactForwardDynamics => return None,
        Id::MassMatrix => flat(&chain.mass_matrix(&x.q)),
        Id::VelocityTerms => chain.velocity_terms(&x.q, &x.qd),
        Id::VelocityProducts => velocity_products(&x.qd),
        Id::VelocityMatrix => {
            // Polarisation of the quadratic velocity terms V(q̇): the coefficient of q̇a² is
            // V(e_a), that of q̇a q̇b (a < b) is V(e_a + e_b) − V(e_a) − V(e_b).
            let terms = |a: usize, b: Option<usize>| {
                let mut v = vec![0.0; n];
                v[a] = 1.0;
                if let Some(b) = b {
                    v[b] = 1.0;
                }
                chain.velocity_terms(&x.q, &v)
            };
            let single: Vec<Vec<f64>> = (0..n).map(|a| terms(a, None)).collect();
            let mut m = DMatrix::zeros(n, n * (n + 1) / 2);
            let mut col = 0;
            for a in 0..n {
                for b in a..n {
                    let c: Vec<f64> = if a == b {
                        single[a].clone()
                    } else {
                        let both = terms(a, Some(b));
                        (0..n).map(|i| both[i] - single[a][i] - single[b][i]).collect()
                    };
                    m.set_column(col, &DVector::from(c));
                    col += 1;
                }
            }
            flat(&m)
        }
        Id::GravityTerms => chain.gravity_terms(&x.q, chain.g_body(x)),
        Id::GravityDirection => {
            let e3: Vector3<f64> = x.attitude.rotation()?.column(2).into();
            let f1 = kin.frames[0];
            vec![e3.dot(&f1.column(2)), e3.dot(&f1.column(0)), e3.dot(&f1.column(1))]
        }
        Id::GravityMatrix => {
            let f1 = kin.frames[0];
            let mut m = DMatrix::zeros(n, 3);
            for (k, col) in [2, 0, 1].into_iter().enumerate() {
                m.set_column(k, &DVector::from(chain.gravity_terms(&x.q, f1.column(col).into())));
            }
            flat(&m)
        }
        Id::GroundForceMap => {
            let mut m = DMatrix::zeros(n, 3);
            for k in 0..3 {
                let f = foot * Vector3::ith(k, 1.0);
                m.set_column(k, &DVector::from(neg(chain.ground_torques(&x.q, f))));
            }
            flat(&m)
        }
        Id::GroundTorques => neg(chain.ground_torques(&x.q, foot * Vector3::from(x.fg_foot))),
        Id::GroundTorquesBody => neg(chain.ground_torques(&x.q, x.fg.into())),
        Id::BodyMotionTerms => neg(chain.body_motion_torques(x)),
        Id::InverseDynamics => chain.inverse_dynamics(x),
        Id::ForwardDynamics => forward_dynamics(chain, x)?,
        Id::MassMatrixPivots => {
            // D of H = L D Lᵀ, numerically.
            let h = chain.mass_matrix(&x.q);
            let mut l = DMatrix::<f64>::identity(n, n);
            let mut d = vec![0.0; n];
            for j in 0..n {
                d[j] = h[(j, j)] - (0..j).map(|k| l[(j, k)] * l[(j, k)] * d[k]).sum::<f64>();
                for i in j + 1..n {
                    l[(i, j)] =
                        (h[(i, j)] - (0..j).map(|k| l[(i, k)] * l[(j, k)] * d[k]).sum::<f64>()) / d[j];
                }
            }
            d
        }
        Id::ShoulderForce => chain.rnea(x).shoulder_force.as_slice().to_vec(),
        Id::ShoulderTorque => chain.rnea(x).shoulder_torque.as_slice().to_vec(),
        Id::JointWrenches => {
            chain.rnea(x).wrenches.iter().flat_map(|(f, m)| f.iter().chain(m.iter()).copied()).collect()
        }
        Id::InverseDynamicsDq => inverse_dynamics_by(chain, x, Input::Q)?,
        Id::InverseDynamicsDqd => inverse_dynamics_by(chain, x, Input::Qd)?,
        Id::InverseDynamicsDbody => inverse_dynamics_by(chain, x, Input::Body)?,
        Id::ForwardDynamicsDq => forward_dynamics_by(chain, x, Input::Q)?,
        Id::ForwardDynamicsDqd => forward_dynamics_by(chain, x, Input::Qd)?,
        Id::ForwardDynamicsDtau => differenced(x, n, &|s| forward_dynamics(chain, s), Input::Tau)?,
        Id::Regressor => regressor(chain, x),
        Id::KnownTorques => chain.ground_torques(&x.q, x.fg.into()),
        // Its columns depend on the kernel's base parameters: `base_regressor` answers it.
        Id::BaseRegressor => return None,
        Id::SpringTorque => chain
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| match l.spring {
                Some([k, rest, c]) => -k * (x.q[i] - rest) - c * x.qd[i],
                None => 0.0,
            })
            .collect(),
        Id::FrictionTorques => chain.friction(&x.qd),
        Id::MotorTorques | Id::MotorCurrents => {
            let current = s.id == Id::MotorCurrents;
            let tau = chain.inverse_dynamics(x);
            let drives = chain.links.iter().map(|l| l.drive.as_ref());
            tau.iter()
                .zip(drives)
                .map(|(t, d)| {
                    let d = d?;
                    Some(if current { t / d.gear / d.torque_constant? } else { t / d.gear })
                })
                .collect::<Option<Vec<f64>>>()?
        }
        Id::ShoulderPosition => chain.shoulder.as_slice().to_vec(),
        Id::FootPosition => (kin.tip - chain.shoulder).as_slice().to_vec(),
        Id::FootFrame => flat3(&foot),
        Id::FootJacobian => flat(&chain.jacobian(&x.q)),
        Id::FootJacobianDotQd => {
            let fixed =
                State { qdd: vec![0.0; n], omega0: [0.0; 3], alpha0: [0.0; 3], r0dd: [0.0; 3], ..x.clone() };
            chain.foot_acceleration(&fixed).as_slice().to_vec()
        }
        Id::BodyRotation => flat3(&x.attitude.rotation()?),
        Id::Omega0FromEulerRates => omega_numeric(euler?, x.euler_d, 1e-6).as_slice().to_vec(),
        Id::EulerRatesFromOmega0 => {
            // The Euler rates whose ω0 is the state's: ω0 is linear in the rates, so solve
            // with the numeric map's columns.
            let e = euler?;
            let cols: Vec<Vector3<f64>> = (0..3)
                .map(|k| omega_numeric(e, [0, 1, 2].map(|j| if j == k { 1.0 } else { 0.0 }), 1e-6))
                .collect();
            let m = Matrix3::from_columns(&cols);
            m.lu().solve(&Vector3::from(x.omega0))?.as_slice().to_vec()
        }
        Id::Alpha0FromEuler => {
            let (e, h) = (euler?, 1e-4);
            let at = |t: f64| {
                let angles = [0, 1, 2].map(|k| e[k] + x.euler_d[k] * t + 0.5 * x.euler_dd[k] * t * t);
                let rates = [0, 1, 2].map(|k| x.euler_d[k] + x.euler_dd[k] * t);
                omega_numeric(angles, rates, 1e-6)
            };
            ((at(h) - at(-h)) / (2.0 * h)).as_slice().to_vec()
        }
    })
}
