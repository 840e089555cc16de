//! The numeric reference: recursive Newton–Euler for a serial chain of revolute joints on a
//! moving body, with nalgebra.
//!
//! It is built from the numbers of a spec's kinematic section and nothing else: no formula of
//! the paper and no symbolic code of this crate, so that it can judge both.
//!
//! Conventions (docs/spec.md): all vectors are in body components; the body frame rotates with
//! ω0 and its origin accelerates at R̈0 (inertial). Gravity is the spec's world vector turned
//! into the body by the attitude. The torque τ_i is what joint i must apply to satisfy the
//! motion: τ = H q̈ + (velocity terms) + (gravity terms) + (ground-force torques) + (body-motion
//! torques), each part being the recursion with only its input switched on; in the paper's
//! notation the last two are −A F_G and −d.

use crate::spec::Spec;
use crate::state::State;
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3};

/// One link of a chain, with the joint at its proximal end.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLink {
    /// A_{i,i-1} at q_i = 0: maps the previous frame's components to this frame's.
    pub rotation: Matrix3<f64>,
    /// The joint axis, this link's frame (unit).
    pub axis: Vector3<f64>,
    /// The next joint or the foot tip, this link's frame.
    pub tip: Vector3<f64>,
    /// The centre of mass from this link's joint, this link's frame.
    pub com: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Inertia about the centre of mass, this link's frame, kg·m².
    pub inertia: Matrix3<f64>,
    /// The joint's spring and damper: stiffness (N·m/rad), rest angle (rad), damping
    /// (N·m·s/rad).
    pub spring: Option<[f64; 3]>,
}

/// A serial chain on a moving body.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The links from the shoulder outwards.
    pub links: Vec<ChainLink>,
    /// X0: the shoulder from the body frame's origin, body components.
    pub shoulder: Vector3<f64>,
    /// Gravity in world components (the body frame at identity attitude), m/s².
    pub gravity: Vector3<f64>,
}

/// Positions and frames of a chain at some q.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Each joint's position from the body frame's origin, body components.
    pub joints: Vec<Vector3<f64>>,
    /// Each link's frame: columns are its unit vectors e_i1, e_i2, e_i3 in body components.
    pub frames: Vec<Matrix3<f64>>,
    /// Each joint's axis, body components.
    pub axes: Vec<Vector3<f64>>,
    /// Each link's centre of mass from the body frame's origin, body components.
    pub coms: Vec<Vector3<f64>>,
    /// The foot tip from the body frame's origin, body components.
    pub tip: Vector3<f64>,
}

/// The result of one Newton–Euler pass.
#[derive(Debug, Clone, PartialEq)]
pub struct Rnea {
    /// Joint torques about the joint axes.
    pub tau: Vec<f64>,
    /// The force the leg applies to the body at the shoulder, body components.
    pub shoulder_force: Vector3<f64>,
    /// The torque the leg applies to the body, about the shoulder point, body components
    /// (the reaction of joint 1's motor torque included).
    pub shoulder_torque: Vector3<f64>,
    /// For each joint i, the force and the moment about its origin that link i−1 (the body for
    /// i = 1) applies to link i, in link i's frame.
    pub wrenches: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// A link's angular velocity, angular acceleration and centre-of-mass acceleration (inertial,
/// body components).
type LinkMotion = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

/// The passive rotation about unit axis `u`: maps components in the old frame to the new one.
fn passive(u: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*u), angle).matrix().transpose()
}

impl Chain {
    /// The chain a spec's kinematic section describes.
    pub fn from_spec(spec: &Spec) -> Chain {
        let v = |q: &[crate::spec::Quantity; 3]| Vector3::from(spec.vector(q));
        let links = spec
            .links
            .iter()
            .map(|l| ChainLink {
                rotation: {
                    let m = spec.rotation(l);
                    Matrix3::from_fn(|r, c| m[r][c])
                },
                axis: Vector3::from(l.axis),
                tip: v(&l.tip),
                com: v(&l.com),
                mass: spec.value(&l.mass),
                inertia: Matrix3::from_fn(|r, c| spec.value(&l.inertia[r][c])),
                spring: l
                    .spring
                    .as_ref()
                    .map(|s| [s.stiffness, s.rest_angle, s.damping].map(|x| spec.value(&x))),
            })
            .collect();
        Chain { links, shoulder: v(&spec.body.shoulder), gravity: Vector3::from(spec.gravity()) }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Positions, frames and axes at `q`.
    pub fn kinematics(&self, q: &[f64]) -> Kinematics {
        let mut frame = Matrix3::identity();
        let mut p = self.shoulder;
        let mut k = Kinematics { joints: vec![], frames: vec![], axes: vec![], coms: vec![], tip: p };
        for (link, &qi) in self.links.iter().zip(q) {
            let a = passive(&link.axis, qi) * link.rotation;
            frame *= a.transpose();
            k.joints.push(p);
            k.frames.push(frame);
            k.axes.push(frame * link.axis);
            k.coms.push(p + frame * link.com);
            p += frame * link.tip;
        }
        k.tip = p;
        k
    }

    /// The foot tip relative to the shoulder, body components.
    pub fn foot(&self, q: &[f64]) -> Vector3<f64> {
        self.kinematics(q).tip - self.shoulder
    }

    /// The foot Jacobian ∂(foot tip)/∂q, body components (3 × dof).
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let k = self.kinematics(q);
        let mut j = DMatrix::zeros(3, self.dof());
        for i in 0..self.dof() {
            j.set_column(i, &k.axes[i].cross(&(k.tip - k.joints[i])));
        }
        j
    }

    /// Gravity in body components at the state's attitude.
    pub fn g_body(&self, s: &State) -> Vector3<f64> {
        s.attitude.g_body(self.gravity)
    }

    /// The recursion with gravity at the state's attitude.
    pub fn rnea(&self, s: &State) -> Rnea {
        self.rnea_with_gravity(s, self.g_body(s))
    }

    /// The forward pass: each link's motion, and the foot tip's acceleration.
    fn forward(&self, k: &Kinematics, s: &State) -> (Vec<LinkMotion>, Vector3<f64>) {
        let n = self.dof();
        let (omega0, alpha0) = (Vector3::from(s.omega0), Vector3::from(s.alpha0));
        let (mut w, mut wd) = (omega0, alpha0);
        let mut a = Vector3::from(s.r0dd)
            + alpha0.cross(&self.shoulder)
            + omega0.cross(&omega0.cross(&self.shoulder));
        let mut fwd = Vec::with_capacity(n);
        for i in 0..n {
            let z = k.axes[i];
            let w_prev = w;
            w = w_prev + z * s.qd[i];
            wd += z * s.qdd[i] + w_prev.cross(&(z * s.qd[i]));
            let cc = k.coms[i] - k.joints[i];
            let ac = a + wd.cross(&cc) + w.cross(&w.cross(&cc));
            fwd.push((w, wd, ac));
            let d = if i + 1 < n { k.joints[i + 1] } else { k.tip } - k.joints[i];
            a += wd.cross(&d) + w.cross(&w.cross(&d));
        }
        (fwd, a)
    }

    /// The foot tip's inertial acceleration, body components. With q̈ = 0 and the body at rest
    /// it is J̇ q̇.
    pub fn foot_acceleration(&self, s: &State) -> Vector3<f64> {
        self.forward(&self.kinematics(&s.q), s).1
    }

    /// The recursion with an explicit gravity vector (body components).
    pub fn rnea_with_gravity(&self, s: &State, gravity: Vector3<f64>) -> Rnea {
        let k = self.kinematics(&s.q);
        let n = self.dof();
        let (fwd, _) = self.forward(&k, s);
        // Backward: f, m are the force and moment (about joint i) that link i-1 applies to link
        // i; the ground force acts at the tip like a child link applying fg.
        let mut f_next = -Vector3::from(s.fg);
        let mut m_next = Vector3::zeros();
        let mut tau = vec![0.0; n];
        let mut wrenches = vec![(Vector3::zeros(), Vector3::zeros()); n];
        for i in (0..n).rev() {
            let link = &self.links[i];
            let (w, wd, ac) = fwd[i];
            let inertia = k.frames[i] * link.inertia * k.frames[i].transpose();
            let cc = k.coms[i] - k.joints[i];
            let d = if i + 1 < n { k.joints[i + 1] } else { k.tip } - k.joints[i];
            let inertial = link.mass * (ac - gravity);
            let f = inertial + f_next;
            let m = inertia * wd + w.cross(&(inertia * w)) + cc.cross(&inertial) + m_next + d.cross(&f_next);
            tau[i] = m.dot(&k.axes[i]);
            wrenches[i] = (k.frames[i].transpose() * f, k.frames[i].transpose() * m);
            f_next = f;
            m_next = m;
        }
        Rnea { tau, shoulder_force: -f_next, shoulder_torque: -m_next, wrenches }
    }

    /// A state of this chain with only the joint angles (and then what `with` sets) on.
    fn at(&self, q: &[f64], with: impl FnOnce(&mut State)) -> State {
        let mut s = State::zero(self.dof(), crate::spec::Base::Fixed);
        s.q = q.to_vec();
        with(&mut s);
        s
    }

    /// H: column j is the torque of a unit q̈_j alone.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let n = self.dof();
        let mut h = DMatrix::zeros(n, n);
        for j in 0..n {
            let s = self.at(q, |s| s.qdd[j] = 1.0);
            h.set_column(j, &DVector::from(self.rnea_with_gravity(&s, Vector3::zeros()).tau));
        }
        h
    }

    /// The velocity terms B v: the torques of q̇ alone (fixed body, no gravity, no force).
    pub fn velocity_terms(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.rnea_with_gravity(&self.at(q, |s| s.qd = qd.to_vec()), Vector3::zeros()).tau
    }

    /// The gravity terms g G n: the torques of gravity `g_body` (body components) alone.
    pub fn gravity_terms(&self, q: &[f64], g_body: Vector3<f64>) -> Vec<f64> {
        self.rnea_with_gravity(&self.at(q, |_| {}), g_body).tau
    }

    /// The ground-force torques −A F_G = −Jᵀ F: the torques of the ground force alone.
    pub fn ground_torques(&self, q: &[f64], fg: Vector3<f64>) -> Vec<f64> {
        self.rnea_with_gravity(&self.at(q, |s| s.fg = fg.into()), Vector3::zeros()).tau
    }

    /// The body-motion torques −d: the torques the body's motion adds to those of q̇ alone.
    pub fn body_motion_torques(&self, s: &State) -> Vec<f64> {
        let without = self.velocity_terms(&s.q, &s.qd);
        let moving = self.at(&s.q, |m| {
            m.qd = s.qd.clone();
            (m.omega0, m.alpha0, m.r0dd) = (s.omega0, s.alpha0, s.r0dd);
        });
        let full = self.rnea_with_gravity(&moving, Vector3::zeros()).tau;
        full.iter().zip(&without).map(|(a, b)| a - b).collect()
    }
}
