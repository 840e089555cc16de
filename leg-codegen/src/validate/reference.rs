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
    /// The joint's drive, if any.
    pub drive: Option<Drive>,
}

/// A joint's drive, as numbers: its rotor is a body of its own, and its friction a torque.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The gear ratio N (the rotor turns N q̇ relative to the parent link).
    pub gear: f64,
    /// The rotor: its inertia about the spin axis and the axis in the parent's frame (the
    /// body's for the first joint); `None` for a reflected armature.
    pub rotor: Option<(f64, Vector3<f64>)>,
    /// The reflected armature, kg·m² (0 with a rotor).
    pub armature: f64,
    /// Viscous friction, N·m·s/rad.
    pub viscous: f64,
    /// Coulomb friction, N·m.
    pub coulomb: f64,
    /// ε of the tanh law; `None` for the sign law.
    pub epsilon: Option<f64>,
    /// The torque constant, N·m/A.
    pub torque_constant: Option<f64>,
}

impl Drive {
    /// The drive of a spec's actuator section.
    fn from_spec(spec: &Spec, link: &crate::spec::Link) -> Option<Drive> {
        use crate::spec::{CoulombLaw, RotorInertia, RotorModel};
        let a = link.actuator.as_ref()?;
        let gear = spec.value(&a.gear_ratio);
        let inertia = match a.inertia {
            RotorInertia::None => 0.0,
            RotorInertia::Rotor(v) | RotorInertia::Armature(v) => spec.value(&v),
        };
        let (rotor, armature) = match (a.rotor_model, a.inertia) {
            (RotorModel::Full, _) => {
                // The joint's axis seen from the parent: A_{i,i-1}(0)ᵀ axis.
                let m = spec.rotation(link);
                let fixed = Matrix3::from_fn(|r, c| m[r][c]);
                let axis = a.rotor_axis.map_or(fixed.transpose() * Vector3::from(link.axis), Vector3::from);
                (Some((inertia, axis)), 0.0)
            }
            (RotorModel::Reflected, RotorInertia::Rotor(_)) => (None, gear * gear * inertia),
            (RotorModel::Reflected, _) => (None, inertia),
        };
        Some(Drive {
            gear,
            rotor,
            armature,
            viscous: spec.value(&a.viscous),
            coulomb: spec.value(&a.coulomb),
            epsilon: match a.coulomb_law {
                CoulombLaw::Sign => None,
                CoulombLaw::Tanh(e) => Some(spec.value(&e)),
            },
            torque_constant: a.torque_constant.map(|k| spec.value(&k)),
        })
    }

    /// ∂(friction)/∂q̇ at `qd`: b + f_c / (ε cosh²(q̇/ε)), or b for the sign law (whose
    /// derivative is 0 away from rest, and taken as 0 there).
    pub fn friction_slope(&self, qd: f64) -> f64 {
        let coulomb = self.epsilon.map_or(0.0, |eps| self.coulomb / (eps * (qd / eps).cosh().powi(2)));
        self.viscous + coulomb
    }

    /// The torque friction takes at rate `qd` (the drive supplies it): std's tanh and a sign
    /// that is 0 at rest.
    pub fn friction(&self, qd: f64) -> f64 {
        let law = match self.epsilon {
            Some(eps) => (qd / eps).tanh(),
            None if qd == 0.0 => 0.0,
            None => qd.signum(),
        };
        self.viscous * qd + self.coulomb * law
    }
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
                drive: Drive::from_spec(spec, l),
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
        let rotors = self.rotors(&k, s, &fwd);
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
            // The rotor of the next joint rides on this link: its moment is this link's load.
            let carried = rotors.get(i + 1).map_or(Vector3::zeros(), |r| r.1);
            let m = inertia * wd
                + w.cross(&(inertia * w))
                + cc.cross(&inertial)
                + m_next
                + d.cross(&f_next)
                + carried;
            tau[i] = m.dot(&k.axes[i]) + rotors[i].0;
            wrenches[i] = (k.frames[i].transpose() * f, k.frames[i].transpose() * m);
            f_next = f;
            m_next = m;
        }
        if let Some(r) = rotors.first() {
            m_next += r.1;
        }
        Rnea { tau, shoulder_force: -f_next, shoulder_torque: -m_next, wrenches }
    }

    /// Each joint's rotor as a rigid body of its own (body components): with the full model,
    /// a body on the parent link with inertia I a aᵀ spinning at ω_p + N q̇ a, whose Euler
    /// equation I ω̇ + ω × I ω gives the moment the parent applies to it, and whose spin
    /// component reaches the joint through the gear, N times; a reflected armature adds its
    /// torque at the joint only. Returns (torque at the joint, moment on the parent).
    fn rotors(&self, k: &Kinematics, s: &State, fwd: &[LinkMotion]) -> Vec<(f64, Vector3<f64>)> {
        let (omega0, alpha0) = (Vector3::from(s.omega0), Vector3::from(s.alpha0));
        (0..self.dof())
            .map(|i| {
                let Some(drive) = &self.links[i].drive else { return (0.0, Vector3::zeros()) };
                let Some((inertia, axis)) = drive.rotor else {
                    return (drive.armature * s.qdd[i], Vector3::zeros());
                };
                let (parent, (wp, wdp)) = match i {
                    0 => (Matrix3::identity(), (omega0, alpha0)),
                    _ => (k.frames[i - 1], (fwd[i - 1].0, fwd[i - 1].1)),
                };
                let a = parent * axis;
                let body = inertia * a * a.transpose();
                let w = wp + a * (drive.gear * s.qd[i]);
                // d/dt of the spin about an axis turning with the parent: ω_p × a.
                let wd = wdp + a * (drive.gear * s.qdd[i]) + wp.cross(&a) * (drive.gear * s.qd[i]);
                let moment = body * wd + w.cross(&(body * w));
                (drive.gear * moment.dot(&a), moment)
            })
            .collect()
    }

    /// The torque each joint's friction takes (0 where a joint has no drive).
    pub fn friction(&self, qd: &[f64]) -> Vec<f64> {
        self.links.iter().zip(qd).map(|(l, &v)| l.drive.as_ref().map_or(0.0, |d| d.friction(v))).collect()
    }

    /// ∂(friction)/∂q̇ of each joint (0 where a joint has no drive).
    pub fn friction_slopes(&self, qd: &[f64]) -> Vec<f64> {
        self.links
            .iter()
            .zip(qd)
            .map(|(l, &v)| l.drive.as_ref().map_or(0.0, |d| d.friction_slope(v)))
            .collect()
    }

    /// Inverse dynamics: the recursion's torques and the drives' friction.
    pub fn inverse_dynamics(&self, s: &State) -> Vec<f64> {
        let rnea = self.rnea(s).tau;
        rnea.iter().zip(self.friction(&s.qd)).map(|(t, f)| t + f).collect()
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
