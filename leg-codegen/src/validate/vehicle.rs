//! The numeric reference for a whole vehicle: Featherstone's spatial-vector algorithms (RNEA
//! for inverse dynamics, CRBA for the mass matrix) over the tree of the body and its legs, with
//! nalgebra.
//!
//! It shares nothing with the generator's derivation but the spec's numbers (each leg's links
//! as [`Chain::from_spec`] reads them): 6-D motion and force vectors, Plücker transforms and
//! spatial inertias, where the generator works with 3-vectors leg by leg. Conventions are the
//! generated kernels' (docs/spec.md, "Vehicles"): ν = [v, ω, q̇] with the body-frame spatial
//! velocity, a unit quaternion (w, x, y, z) body → world, contact forces in world components.

use super::reference::{Chain, ChainLink, Drive};
use crate::interface::{Id, InputGroup, InputKey};
use crate::rng::Rng;
use crate::spec::vehicle::Vehicle;
use crate::{Error, OpCounts};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};

/// A state of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleState {
    /// The attitude, a unit quaternion (w, x, y, z), body → world.
    pub quaternion: [f64; 4],
    /// ν = [v, ω, q̇].
    pub nu: DVector<f64>,
    /// ν̇ = [v̇, ω̇, q̈].
    pub nu_dot: DVector<f64>,
    /// The joint angles.
    pub q: DVector<f64>,
    /// The joint torques (forward dynamics' input).
    pub tau: DVector<f64>,
    /// The ground's force on each foot tip, world components.
    pub contacts: Vec<Vector3<f64>>,
    /// Which feet are held (1) or free (0), for contact-constrained dynamics.
    pub stance: Vec<f64>,
}

impl VehicleState {
    /// A random state of `v`: a uniformly random attitude, body velocities of up to 2 (m/s,
    /// rad/s) and accelerations of up to 5, joint angles over the circle, torques of up to
    /// 10 N·m, contact forces of up to 50 N per component, each foot held or free at even odds.
    pub fn random(v: &Vehicle, rng: &mut Rng) -> VehicleState {
        let n = v.dof();
        // Four normal deviates make a uniformly random unit quaternion (Box–Muller).
        let mut normal = || {
            let (u1, u2) = (rng.unit().max(f64::MIN_POSITIVE), rng.unit());
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        let q4: [f64; 4] = std::array::from_fn(|_| normal());
        let norm = q4.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut vec = |len: usize, r: f64| DVector::from_fn(len, |_, _| rng.sym(r));
        VehicleState {
            quaternion: q4.map(|x| x / norm),
            nu: vec(6 + n, 2.0),
            nu_dot: vec(6 + n, 5.0),
            q: vec(n, std::f64::consts::PI),
            tau: vec(n, 10.0),
            contacts: (0..v.legs.len()).map(|_| Vector3::from(rng.sym3(50.0))).collect(),
            stance: (0..v.legs.len()).map(|_| if rng.unit() < 0.5 { 0.0 } else { 1.0 }).collect(),
        }
    }

    /// The value of a vehicle kernel's input in this state; `None` for what a vehicle does
    /// not take (parameters, a leg's inputs).
    pub fn input(&self, key: InputKey) -> Option<f64> {
        let InputKey::State(group, i) = key else { return None };
        let i = i as usize;
        Some(match group {
            InputGroup::Q => self.q[i],
            InputGroup::Qd => self.nu[6 + i],
            InputGroup::Qdd => self.nu_dot[6 + i],
            InputGroup::Tau => self.tau[i],
            InputGroup::Attitude => self.quaternion[i],
            InputGroup::V0 => self.nu[i],
            InputGroup::Omega0 => self.nu[3 + i],
            InputGroup::V0d => self.nu_dot[i],
            InputGroup::Alpha0 => self.nu_dot[3 + i],
            InputGroup::Contact(k) => self.contacts.get(k as usize)?[i],
            InputGroup::Stance(k) => *self.stance.get(k as usize)?,
            _ => return None,
        })
    }
}

/// How one whole-body output compared with the reference.
#[derive(Debug, Clone)]
pub struct OutputCheck {
    /// The output.
    pub name: &'static str,
    /// Its operations.
    pub ops: OpCounts,
    /// The largest error relative to the output's largest reference entry (at least 1e-3).
    pub max: f64,
    /// The state it is at.
    pub at: usize,
    /// The table's tolerance.
    pub tolerance: f64,
}

impl OutputCheck {
    /// Whether it is within its tolerance.
    pub fn passes(&self) -> bool {
        self.max <= self.tolerance
    }
}

/// Each whole-body output of `vehicle`'s kernel (its compiled model, the graph the kernel is
/// emitted from) against the tree's reference at `samples` random states.
pub fn check_vehicle(vehicle: &Vehicle, samples: usize, seed: u64) -> Result<Vec<OutputCheck>, Error> {
    let model = crate::compile_vehicle(vehicle)?;
    let tree = Tree::new(vehicle);
    let mut rng = Rng::new(seed);
    let mut out: Vec<OutputCheck> = model
        .outputs
        .iter()
        .map(|o| OutputCheck {
            name: o.standard.map_or("", |s| s.name),
            ops: model.graph.op_counts(&o.value.nodes),
            max: 0.0,
            at: 0,
            tolerance: o.standard.map_or(0.0, |s| s.tolerance.0),
        })
        .collect();
    for k in 0..samples {
        let s = VehicleState::random(vehicle, &mut rng);
        for (o, c) in model.outputs.iter().zip(&mut out) {
            let got = model.graph.eval(&o.value.nodes, &|key| s.input(key).unwrap_or(f64::NAN));
            let want = o.standard.map_or_else(Vec::new, |st| tree.value(st.id, &s));
            let scale = want.iter().fold(1e-3f64, |m, x| m.max(x.abs()));
            let err = got.iter().zip(&want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale));
            let err = if err.is_nan() || got.len() != want.len() { f64::INFINITY } else { err };
            if err > c.max {
                (c.max, c.at) = (err, k);
            }
        }
    }
    Ok(out)
}

/// One body of the tree.
#[derive(Debug, Clone)]
struct Body {
    /// The parent: `None` for the floating base.
    parent: Option<usize>,
    /// The joint's coordinate among the joints.
    joint: usize,
    /// The parent's coordinates → the joint frame at q = 0: rotation and origin (parent
    /// coordinates).
    rotation: Matrix3<f64>,
    origin: Vector3<f64>,
    /// The joint axis, this body's coordinates.
    axis: Vector3<f64>,
    /// Spatial inertia about this body's origin.
    inertia: Matrix6<f64>,
    /// Mass, centre of mass and inertia about it (this body's frame).
    mass: f64,
    com: Vector3<f64>,
    inertia_c: Matrix3<f64>,
    drive: Option<Drive>,
}

/// A vehicle as a tree of rigid bodies: the floating base first, then every leg's links.
#[derive(Debug, Clone)]
pub struct Tree {
    base: Matrix6<f64>,
    body: (f64, Vector3<f64>, Matrix3<f64>),
    bodies: Vec<Body>,
    /// Per leg, its last body and the foot tip in that body's coordinates.
    feet: Vec<(usize, Vector3<f64>)>,
    gravity: Vector3<f64>,
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The spatial inertia about a frame's origin of mass `m` at `c` with inertia `ic` about it,
/// in [ω; v] order: [Ic + m c× c×ᵀ, m c×; m c×ᵀ, m 1].
fn spatial_inertia(m: f64, c: Vector3<f64>, ic: Matrix3<f64>) -> Matrix6<f64> {
    let cx = skew(&c);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(ic + m * cx * cx.transpose()));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(m * cx));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * cx.transpose()));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(m * Matrix3::identity()));
    out
}

/// The motion transform from A to B, where B's axes are `e` (A components → B components) and
/// its origin is at `r` (A components): [E, 0; −E r×, E].
fn transform(e: Matrix3<f64>, r: Vector3<f64>) -> Matrix6<f64> {
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&e);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-e * skew(&r)));
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
    x
}

/// m × (motion cross product) as a matrix: [ω×, 0; v×, ω×].
fn crm(m: &Vector6<f64>) -> Matrix6<f64> {
    let (w, v) = (Vector3::new(m[0], m[1], m[2]), Vector3::new(m[3], m[4], m[5]));
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&w));
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&v));
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&skew(&w));
    x
}

/// The passive rotation about unit `u` by `q`: cos 1 − sin u× + (1 − cos) u uᵀ.
fn passive(u: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    Matrix3::identity() * q.cos() - skew(u) * q.sin() + u * u.transpose() * (1.0 - q.cos())
}

/// The rotation of a unit quaternion (w, x, y, z), body → world (its norm divided out).
pub fn quaternion_rotation(q: [f64; 4]) -> Matrix3<f64> {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|c| c / n);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// [ω; v] ↔ [v; ω] (Featherstone's order ↔ the free-flyer's).
fn swap_halves(m: &Vector6<f64>) -> Vector6<f64> {
    Vector6::new(m[3], m[4], m[5], m[0], m[1], m[2])
}

/// Per body: the motion transform from its parent, its velocity and acceleration.
struct Forward {
    x: Vec<Matrix6<f64>>,
    v: Vec<Vector6<f64>>,
    a: Vec<Vector6<f64>>,
    /// Each body's axes in base coordinates (columns).
    to_base: Vec<Matrix3<f64>>,
    /// Each body's origin in base coordinates.
    at: Vec<Vector3<f64>>,
}

impl Tree {
    /// The tree of `vehicle`: the body, then each leg's links in declared order.
    pub fn new(vehicle: &Vehicle) -> Tree {
        let b = &vehicle.body;
        let m3 = |m: [[f64; 3]; 3]| Matrix3::from_fn(|r, c| m[r][c]);
        let base = spatial_inertia(b.mass, Vector3::from(b.com), m3(b.inertia));
        let mut bodies: Vec<Body> = Vec::new();
        let mut feet = Vec::new();
        for (leg, first) in vehicle.legs.iter().zip(vehicle.offsets()) {
            let chain = Chain::from_spec(&leg.spec);
            let mount = m3(leg.rotation);
            let links: &[ChainLink] = &chain.links;
            for (i, l) in links.iter().enumerate() {
                let (parent, rotation, origin) = if i == 0 {
                    // Body coordinates → leg coordinates → joint 1's frame.
                    let at = Vector3::from(leg.xyz) + mount * chain.shoulder;
                    (None, l.rotation * mount.transpose(), at)
                } else {
                    (Some(bodies.len() - 1), l.rotation, links[i - 1].tip)
                };
                bodies.push(Body {
                    parent,
                    joint: first + i,
                    rotation,
                    origin,
                    axis: l.axis,
                    inertia: spatial_inertia(l.mass, l.com, l.inertia),
                    mass: l.mass,
                    com: l.com,
                    inertia_c: l.inertia,
                    drive: l.drive.clone(),
                });
            }
            let tip = links.last().map_or(Vector3::zeros(), |l| l.tip);
            feet.push((bodies.len() - 1, tip));
        }
        let body = (b.mass, Vector3::from(b.com), m3(b.inertia));
        Tree { base, body, bodies, feet, gravity: Vector3::from(vehicle.gravity) }
    }

    fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Velocities and accelerations outwards; the base's acceleration is `a0` ([ω̇; v̇] order,
    /// gravity already subtracted when wanted).
    fn forward(
        &self,
        q: &DVector<f64>,
        nu: &DVector<f64>,
        nu_dot: &DVector<f64>,
        a0: Vector6<f64>,
    ) -> Forward {
        let v0 = Vector6::new(nu[3], nu[4], nu[5], nu[0], nu[1], nu[2]);
        let mut f =
            Forward { x: Vec::new(), v: Vec::new(), a: Vec::new(), to_base: Vec::new(), at: Vec::new() };
        for b in &self.bodies {
            let (vp, ap, rp, pp) = match b.parent {
                None => (v0, a0, Matrix3::identity(), Vector3::zeros()),
                Some(p) => (f.v[p], f.a[p], f.to_base[p], f.at[p]),
            };
            f.at.push(pp + rp * b.origin);
            let e = passive(&b.axis, q[b.joint]) * b.rotation;
            let x = transform(e, b.origin);
            let s = Vector6::new(b.axis.x, b.axis.y, b.axis.z, 0.0, 0.0, 0.0);
            let (qd, qdd) = (nu[6 + b.joint], nu_dot[6 + b.joint]);
            let v = x * vp + s * qd;
            let a = x * ap + s * qdd + crm(&v) * s * qd;
            f.x.push(x);
            f.v.push(v);
            f.a.push(a);
            f.to_base.push(rp * e.transpose());
        }
        f
    }

    /// The external spatial force (this body's coordinates, about its origin) of each foot's
    /// contact force, given in base coordinates.
    fn contact_forces(&self, f: &Forward, contacts_base: &[Vector3<f64>]) -> Vec<Vector6<f64>> {
        let mut out = vec![Vector6::zeros(); self.dof()];
        for (&(body, tip), force) in self.feet.iter().zip(contacts_base) {
            let local = f.to_base[body].transpose() * force;
            let n = tip.cross(&local);
            out[body] += Vector6::new(n.x, n.y, n.z, local.x, local.y, local.z);
        }
        out
    }

    /// RNEA: the generalized force [base wrench [f; n] (body components, about its origin);
    /// joint torques] of the motion, with the contact forces (world components) on the feet
    /// if `contacts`, gravity if `gravity`; no friction.
    pub fn rnea(
        &self,
        s: &VehicleState,
        nu_dot: &DVector<f64>,
        gravity: bool,
        contacts: bool,
    ) -> DVector<f64> {
        let r = quaternion_rotation(s.quaternion);
        let g_body = if gravity { r.transpose() * self.gravity } else { Vector3::zeros() };
        let a0 = Vector6::new(nu_dot[3], nu_dot[4], nu_dot[5], nu_dot[0], nu_dot[1], nu_dot[2])
            - Vector6::new(0.0, 0.0, 0.0, g_body.x, g_body.y, g_body.z);
        let fw = self.forward(&s.q, &s.nu, nu_dot, a0);
        let base_contacts: Vec<Vector3<f64>> = if contacts {
            s.contacts.iter().map(|c| r.transpose() * c).collect()
        } else {
            vec![Vector3::zeros(); self.feet.len()]
        };
        let ext = self.contact_forces(&fw, &base_contacts);
        let mut f: Vec<Vector6<f64>> = (0..self.dof())
            .map(|i| {
                let inertia = self.bodies[i].inertia;
                inertia * fw.a[i] - crm(&fw.v[i]).transpose() * inertia * fw.v[i] - ext[i]
            })
            .collect();
        let v0 = Vector6::new(s.nu[3], s.nu[4], s.nu[5], s.nu[0], s.nu[1], s.nu[2]);
        let mut f0 = self.base * a0 - crm(&v0).transpose() * self.base * v0;
        let n = self.dof();
        let mut out = DVector::zeros(6 + n);
        for i in (0..n).rev() {
            let b = &self.bodies[i];
            let sv = Vector6::new(b.axis.x, b.axis.y, b.axis.z, 0.0, 0.0, 0.0);
            let armature = b.drive.as_ref().map_or(0.0, |d| d.armature);
            out[6 + b.joint] = sv.dot(&f[i]) + armature * nu_dot[6 + b.joint];
            let up = fw.x[i].transpose() * f[i];
            match b.parent {
                Some(p) => f[p] += up,
                None => f0 += up,
            }
        }
        out.rows_mut(0, 6).copy_from(&swap_halves(&f0));
        out
    }

    /// Each joint's friction torque at the state's rates (zero without a drive).
    fn friction(&self, s: &VehicleState) -> DVector<f64> {
        let mut out = DVector::zeros(6 + self.dof());
        for b in &self.bodies {
            out[6 + b.joint] = b.drive.as_ref().map_or(0.0, |d| d.friction(s.nu[6 + b.joint]));
        }
        out
    }

    /// The inverse dynamics: M ν̇ + b − Σ Jᵀ f, and the friction the drives overcome.
    pub fn inverse_dynamics(&self, s: &VehicleState) -> DVector<f64> {
        self.rnea(s, &s.nu_dot, true, true) + self.friction(s)
    }

    /// The bias forces b: the RNEA at ν̇ = 0, no contact.
    pub fn bias_forces(&self, s: &VehicleState) -> DVector<f64> {
        self.rnea(s, &DVector::zeros(s.nu.len()), true, false)
    }

    /// CRBA: the composite inertias inwards, then each joint's column (free-flyer order).
    pub fn mass_matrix(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let n = self.dof();
        let zeros = DVector::zeros(6 + n);
        let fw = self.forward(q, &zeros, &zeros, Vector6::zeros());
        let mut ic: Vec<Matrix6<f64>> = self.bodies.iter().map(|b| b.inertia).collect();
        let mut ic0 = self.base;
        for i in (0..n).rev() {
            let up = fw.x[i].transpose() * ic[i] * fw.x[i];
            match self.bodies[i].parent {
                Some(p) => ic[p] += up,
                None => ic0 += up,
            }
        }
        // Featherstone's order [ω; v] → the free-flyer's [v; ω]: P swaps the halves.
        let mut p = Matrix6::<f64>::zeros();
        p.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
        p.fixed_view_mut::<3, 3>(3, 0).copy_from(&Matrix3::identity());
        let mut h = DMatrix::<f64>::zeros(6 + n, 6 + n);
        h.view_mut((0, 0), (6, 6)).copy_from(&(p * ic0 * p));
        for (i, (b, ic)) in self.bodies.iter().zip(&ic).enumerate() {
            let s = Vector6::new(b.axis.x, b.axis.y, b.axis.z, 0.0, 0.0, 0.0);
            let mut force = ic * s;
            let armature = b.drive.as_ref().map_or(0.0, |d| d.armature);
            h[(6 + b.joint, 6 + b.joint)] = s.dot(&force) + armature;
            let mut j = i;
            loop {
                force = fw.x[j].transpose() * force;
                match self.bodies[j].parent {
                    Some(p) => {
                        j = p;
                        let sj = Vector6::new(
                            self.bodies[j].axis.x,
                            self.bodies[j].axis.y,
                            self.bodies[j].axis.z,
                            0.0,
                            0.0,
                            0.0,
                        );
                        let (r, c) = (6 + b.joint, 6 + self.bodies[j].joint);
                        h[(r, c)] = sj.dot(&force);
                        h[(c, r)] = h[(r, c)];
                    }
                    None => {
                        let col = swap_halves(&force);
                        for k in 0..6 {
                            h[(6 + b.joint, k)] = col[k];
                            h[(k, 6 + b.joint)] = col[k];
                        }
                        break;
                    }
                }
            }
        }
        h
    }

    /// Forward dynamics: M ν̇ = [0; τ] − (b − Σ Jᵀ f), by Cholesky.
    pub fn forward_dynamics(&self, s: &VehicleState) -> Option<DVector<f64>> {
        let mut rhs = -self.rnea(s, &DVector::zeros(s.nu.len()), true, true) - self.friction(s);
        for i in 0..self.dof() {
            rhs[6 + i] += s.tau[i];
        }
        Some(self.mass_matrix(&s.q).cholesky()?.solve(&rhs))
    }

    /// Each foot tip's Jacobian, world components, stacked (3·legs × (6 + n)): the tip's
    /// velocity for each unit generalized velocity.
    pub fn contact_jacobians(&self, s: &VehicleState) -> DMatrix<f64> {
        let size = 6 + self.dof();
        let r = quaternion_rotation(s.quaternion);
        let mut j = DMatrix::zeros(3 * self.feet.len(), size);
        for c in 0..size {
            let mut nu = DVector::zeros(size);
            nu[c] = 1.0;
            let fw = self.forward(&s.q, &nu, &DVector::zeros(size), Vector6::zeros());
            for (k, &(body, tip)) in self.feet.iter().enumerate() {
                let v = fw.v[body];
                let (w, vo) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
                let world = r * fw.to_base[body] * (vo + w.cross(&tip));
                j.view_mut((3 * k, c), (3, 1)).copy_from(&world);
            }
        }
        j
    }

    /// The reference value of whole-body output `id` at `s`, row-major (empty for an output
    /// that is not a vehicle's, or a singular M).
    pub fn value(&self, id: Id, s: &VehicleState) -> Vec<f64> {
        let rows = |m: DMatrix<f64>| m.transpose().as_slice().to_vec();
        match id {
            Id::VehicleMassMatrix => rows(self.mass_matrix(&s.q)),
            Id::VehicleBiasForces => self.bias_forces(s).as_slice().to_vec(),
            Id::VehicleInverseDynamics => self.inverse_dynamics(s).as_slice().to_vec(),
            Id::VehicleForwardDynamics => {
                self.forward_dynamics(s).map_or_else(Vec::new, |a| a.as_slice().to_vec())
            }
            Id::ContactJacobians => rows(self.contact_jacobians(s)),
            Id::ContactJacobiansDotV => self.contact_jacobians_dot_v(s).as_slice().to_vec(),
            Id::VehicleCentreOfMass => {
                let r = quaternion_rotation(s.quaternion);
                (r * self.centre_of_mass(&s.q)).as_slice().to_vec()
            }
            Id::CentroidalMomentumMatrix => rows(self.centroidal_momentum_matrix(s)),
            Id::ContactForwardDynamics => {
                self.contact_forward_dynamics(s).map_or_else(Vec::new, |a| a.as_slice().to_vec())
            }
            _ => Vec::new(),
        }
    }

    /// The centre of mass from the base's origin, base coordinates: Σ m p / Σ m over the body
    /// and every link, each link's centre placed by the forward kinematics.
    pub fn centre_of_mass(&self, q: &DVector<f64>) -> Vector3<f64> {
        let zeros = DVector::zeros(6 + self.dof());
        let fw = self.forward(q, &zeros, &zeros, Vector6::zeros());
        let (mut m, mut first) = (self.body.0, self.body.0 * self.body.1);
        for (i, b) in self.bodies.iter().enumerate() {
            m += b.mass;
            first += b.mass * (fw.at[i] + fw.to_base[i] * b.com);
        }
        first / m
    }

    /// A_G: column j is the momentum [linear; angular about the centre of mass], world
    /// components, of every body moving with the unit generalized velocity e_j, summed body by
    /// body (m v_C and I_C ω + (p_C − c) × m v_C).
    pub fn centroidal_momentum_matrix(&self, s: &VehicleState) -> DMatrix<f64> {
        let size = 6 + self.dof();
        let r = quaternion_rotation(s.quaternion);
        let c = self.centre_of_mass(&s.q);
        let mut out = DMatrix::zeros(6, size);
        for j in 0..size {
            let mut nu = DVector::zeros(size);
            nu[j] = 1.0;
            let fw = self.forward(&s.q, &nu, &DVector::zeros(size), Vector6::zeros());
            let (mut lin, mut ang) = (Vector3::zeros(), Vector3::zeros());
            // The body: its origin moves at v, its axes turn at ω (base coordinates).
            let (v, w) = (Vector3::new(nu[0], nu[1], nu[2]), Vector3::new(nu[3], nu[4], nu[5]));
            let mut add =
                |mass: f64, p_c: Vector3<f64>, v_c: Vector3<f64>, i_c: Matrix3<f64>, w: Vector3<f64>| {
                    lin += mass * v_c;
                    ang += i_c * w + (p_c - c).cross(&(mass * v_c));
                };
            let (bm, bc, bi) = self.body;
            add(bm, bc, v + w.cross(&bc), bi, w);
            for (i, b) in self.bodies.iter().enumerate() {
                let rb = fw.to_base[i];
                let sv = fw.v[i];
                let (wl, vl) = (Vector3::new(sv[0], sv[1], sv[2]), Vector3::new(sv[3], sv[4], sv[5]));
                let v_c = rb * (vl + wl.cross(&b.com));
                add(b.mass, fw.at[i] + rb * b.com, v_c, rb * b.inertia_c * rb.transpose(), rb * wl);
            }
            out.view_mut((0, j), (3, 1)).copy_from(&(r * lin));
            out.view_mut((3, j), (3, 1)).copy_from(&(r * ang));
        }
        out
    }

    /// Contact-constrained forward dynamics by the KKT system [M, −Jₕᵀ; Jₕ, 0] [ν̇; λₕ] =
    /// [[0; τ] − b; −J̇ₕ ν] over the held feet's rows, solved by LU; ν̇ then every foot's
    /// force (zero for a free one). `None` for a singular system.
    pub fn contact_forward_dynamics(&self, s: &VehicleState) -> Option<DVector<f64>> {
        let size = 6 + self.dof();
        let held: Vec<usize> = (0..self.feet.len()).filter(|&k| s.stance[k] == 1.0).collect();
        let rows = 3 * held.len();
        let (m, j, jdot) =
            (self.mass_matrix(&s.q), self.contact_jacobians(s), self.contact_jacobians_dot_v(s));
        let mut rhs = -self.bias_forces(s) - self.friction(s);
        for i in 0..self.dof() {
            rhs[6 + i] += s.tau[i];
        }
        let mut kkt = DMatrix::zeros(size + rows, size + rows);
        let mut b = DVector::zeros(size + rows);
        kkt.view_mut((0, 0), (size, size)).copy_from(&m);
        b.rows_mut(0, size).copy_from(&rhs);
        for (h, &k) in held.iter().enumerate() {
            let jk = j.rows(3 * k, 3);
            kkt.view_mut((size + 3 * h, 0), (3, size)).copy_from(&jk);
            kkt.view_mut((0, size + 3 * h), (size, 3)).copy_from(&(-jk.transpose()));
            b.rows_mut(size + 3 * h, 3).copy_from(&(-jdot.rows(3 * k, 3)));
        }
        let x = kkt.lu().solve(&b)?;
        let mut out = DVector::zeros(size + 3 * self.feet.len());
        out.rows_mut(0, size).copy_from(&x.rows(0, size));
        for (h, &k) in held.iter().enumerate() {
            out.rows_mut(size + 3 * k, 3).copy_from(&x.rows(size + 3 * h, 3));
        }
        Some(out)
    }

    /// Each foot tip's classical acceleration at ν̇ = 0 (J̇ ν), world components, stacked.
    pub fn contact_jacobians_dot_v(&self, s: &VehicleState) -> DVector<f64> {
        let size = 6 + self.dof();
        let r = quaternion_rotation(s.quaternion);
        let fw = self.forward(&s.q, &s.nu, &DVector::zeros(size), Vector6::zeros());
        let mut out = DVector::zeros(3 * self.feet.len());
        for (k, &(body, tip)) in self.feet.iter().enumerate() {
            let (v, a) = (fw.v[body], fw.a[body]);
            let (w, vo) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
            let (wd, ao) = (Vector3::new(a[0], a[1], a[2]), Vector3::new(a[3], a[4], a[5]));
            let point = ao + wd.cross(&tip) + w.cross(&(vo + w.cross(&tip)));
            out.rows_mut(3 * k, 3).copy_from(&(r * fw.to_base[body] * point));
        }
        out
    }
}
