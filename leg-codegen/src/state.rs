//! The one state type every evaluator reads (the reference, the interpreter, `check`, `eval`,
//! identification, the tests and the benchmarks): every input a kernel function can take, and
//! the body's attitude in each form.

use crate::interface::{InputGroup, InputKey};
use crate::spec::{Attitude, Base};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// The body's attitude, in the form a kernel takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AttitudeValue {
    /// Euler 3-2-1 angles [φ, θ, ψ] (eq 11).
    Euler([f64; 3]),
    /// A unit quaternion [w, x, y, z], body → world.
    Quaternion([f64; 4]),
    /// A rotation matrix, body → world components (rows).
    Matrix([[f64; 3]; 3]),
    /// Gravity's direction, a unit vector in body components.
    Down([f64; 3]),
    /// A fixed base: the base frame is the world.
    Fixed,
}

impl AttitudeValue {
    /// The attitude of Euler angles `euler` in the form of `base` (`down` from gravity's
    /// direction `g_world`).
    pub fn from_euler(euler: [f64; 3], base: Base, g_world: Vector3<f64>) -> AttitudeValue {
        let [phi, theta, psi] = euler;
        // A01 = Rx(φ)ᵀ Ry(θ)ᵀ Rz(ψ)ᵀ (passive, eq 11), so body → world is Rz(ψ) Ry(θ) Rx(φ).
        let body_to_world = Rotation3::from_euler_angles(phi, theta, psi);
        match base {
            Base::Fixed => AttitudeValue::Fixed,
            Base::Moving(Attitude::Euler321) => AttitudeValue::Euler(euler),
            Base::Moving(Attitude::Quaternion) => {
                let q = UnitQuaternion::from_rotation_matrix(&body_to_world);
                AttitudeValue::Quaternion([q.w, q.i, q.j, q.k])
            }
            Base::Moving(Attitude::RotationMatrix) => {
                let m = body_to_world.matrix();
                AttitudeValue::Matrix(std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)])))
            }
            Base::Moving(Attitude::Down) => {
                let dir = if g_world.norm() > 0.0 { g_world.normalize() } else { Vector3::z() };
                AttitudeValue::Down((body_to_world.inverse() * dir).into())
            }
        }
    }

    /// A01 (world → body components), where the form gives it.
    pub fn rotation(&self) -> Option<Matrix3<f64>> {
        match *self {
            AttitudeValue::Euler(e) => Some(body_rotation(e)),
            AttitudeValue::Quaternion([w, x, y, z]) => {
                let q = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, x, y, z));
                Some(q.to_rotation_matrix().matrix().transpose())
            }
            AttitudeValue::Matrix(m) => Some(Matrix3::from_fn(|r, c| m[c][r])),
            AttitudeValue::Down(_) => None,
            AttitudeValue::Fixed => Some(Matrix3::identity()),
        }
    }

    /// Gravity in body components, for gravity `g_world` in world components.
    pub fn g_body(&self, g_world: Vector3<f64>) -> Vector3<f64> {
        match (self, self.rotation()) {
            (AttitudeValue::Down(d), _) => g_world.norm() * Vector3::from(*d),
            (_, Some(a01)) => a01 * g_world,
            (_, None) => Vector3::zeros(),
        }
    }

    /// The Euler angles, for the Euler form.
    pub fn euler(&self) -> Option<[f64; 3]> {
        match *self {
            AttitudeValue::Euler(e) => Some(e),
            _ => None,
        }
    }

    /// The entries a kernel's attitude input holds, in the order of its entry names.
    pub fn entries(&self) -> Vec<f64> {
        match *self {
            AttitudeValue::Euler(e) | AttitudeValue::Down(e) => e.to_vec(),
            AttitudeValue::Quaternion(q) => q.to_vec(),
            AttitudeValue::Matrix(m) => m.iter().flatten().copied().collect(),
            AttitudeValue::Fixed => Vec::new(),
        }
    }
}

/// A01 of eq 11 from Euler angles: maps world components to body components.
pub fn body_rotation(euler: [f64; 3]) -> Matrix3<f64> {
    Rotation3::from_euler_angles(euler[0], euler[1], euler[2]).matrix().transpose()
}

/// Everything a kernel function can take, for one evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Joint angles, rad.
    pub q: Vec<f64>,
    /// Joint rates, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub qdd: Vec<f64>,
    /// Joint torques, N·m (the input of forward dynamics).
    pub tau: Vec<f64>,
    /// The body's attitude.
    pub attitude: AttitudeValue,
    /// Euler-angle rates, rad/s (Euler form).
    pub euler_d: [f64; 3],
    /// Euler-angle accelerations, rad/s² (Euler form).
    pub euler_dd: [f64; 3],
    /// Body angular velocity ω0, body components, rad/s.
    pub omega0: [f64; 3],
    /// Body angular acceleration α0, body components, rad/s².
    pub alpha0: [f64; 3],
    /// Inertial acceleration of the body frame's origin R̈0, body components, m/s².
    pub r0dd: [f64; 3],
    /// Ground force on the foot tip, body components, N.
    pub fg: [f64; 3],
    /// The same force in foot-frame components, N.
    pub fg_foot: [f64; 3],
    /// The spec's declared inputs, in declaration order.
    pub declared: Vec<Vec<f64>>,
}

impl State {
    /// All zero: the joints at q = 0, at rest, the body level and unaccelerated, on `base`.
    pub fn zero(n: usize, base: Base) -> Self {
        State {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            attitude: AttitudeValue::from_euler([0.0; 3], base, Vector3::z()),
            euler_d: [0.0; 3],
            euler_dd: [0.0; 3],
            omega0: [0.0; 3],
            alpha0: [0.0; 3],
            r0dd: [0.0; 3],
            fg: [0.0; 3],
            fg_foot: [0.0; 3],
            declared: Vec::new(),
        }
    }

    /// The value of one kernel input; `None` where the state has none (a declared input not
    /// given, an attitude entry of another form).
    pub fn input(&self, key: InputKey) -> Option<f64> {
        let InputKey::State(group, i) = key else {
            return None;
        };
        let i = i as usize;
        match group {
            InputGroup::Q => self.q.get(i).copied(),
            InputGroup::Qd => self.qd.get(i).copied(),
            InputGroup::Qdd => self.qdd.get(i).copied(),
            InputGroup::Tau => self.tau.get(i).copied(),
            InputGroup::Attitude => self.attitude.entries().get(i).copied(),
            InputGroup::EulerD => self.euler_d.get(i).copied(),
            InputGroup::EulerDd => self.euler_dd.get(i).copied(),
            InputGroup::Omega0 => self.omega0.get(i).copied(),
            InputGroup::Alpha0 => self.alpha0.get(i).copied(),
            InputGroup::R0dd => self.r0dd.get(i).copied(),
            InputGroup::Fg => self.fg.get(i).copied(),
            InputGroup::FgFoot => self.fg_foot.get(i).copied(),
            InputGroup::Declared(d) => self.declared.get(d as usize).and_then(|v| v.get(i)).copied(),
            // A vehicle's inputs: a leg's state has none.
            InputGroup::V0 | InputGroup::V0d | InputGroup::Contact(_) | InputGroup::Stance(_) => None,
        }
    }
}
