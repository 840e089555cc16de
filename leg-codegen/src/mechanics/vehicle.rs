//! The whole vehicle on the IR: a floating body and its legs, in the conventions of
//! Pinocchio's free-flyer joint (docs/spec.md, "Vehicles").
//!
//! The generalized velocity is ν = [v, ω, q̇]: the body-frame spatial velocity (v the body
//! frame origin's velocity and ω the angular velocity, both in body components), then the
//! legs' joint rates in declared order; its derivative is [v̇, ω̇, q̈], and the origin's
//! classical acceleration is v̇ + ω × v. The attitude is a unit quaternion (body → world) and
//! the world's gravity a vector; the feet's contact forces are in world components.
//!
//! The legs couple only through the body. One Newton–Euler pass per leg, each with the body's
//! motion carried into its mount frame, gives the leg's joint torques and the wrench its
//! shoulder needs; the body's own Newton–Euler equations close the system. Every output is
//! that pass with only its inputs switched on (those off fold to zeros, as for a leg).

use super::kinematics::{Kinematics, inputs, quaternion_matrix};
use super::linalg::{Algebra, M3, V3, solve_symmetric};
use super::rnea::{Geometry, Motion};
use crate::ParamMode;
use crate::interface::{InputGroup, InputKey};
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::spec::Base;
use crate::spec::vehicle::Vehicle;

/// The whole-body outputs of a vehicle, each row-major.
#[derive(Debug, Clone)]
pub struct WholeBody {
    /// M(q), (6 + n) × (6 + n).
    pub mass_matrix: Vec<NodeId>,
    /// b(q, ν): Coriolis, centrifugal and gravity forces, 6 + n.
    pub bias_forces: Vec<NodeId>,
    /// M ν̇ + b − Σ Jᵀ f: the body wrench residual [force, moment] (body components, about the
    /// body frame's origin) and every joint torque, 6 + n.
    pub inverse_dynamics: Vec<NodeId>,
    /// ν̇ = [v̇, ω̇, q̈] from the joint torques and the contact forces, 6 + n.
    pub forward_dynamics: Vec<NodeId>,
    /// Each foot tip's Jacobian, world components, stacked: 3·legs × (6 + n).
    pub contact_jacobians: Vec<NodeId>,
    /// Each foot tip's J̇ ν: its classical acceleration at ν̇ = 0, world components, 3·legs.
    pub contact_jacobians_dot_v: Vec<NodeId>,
    /// The centre of mass from the body frame's origin, world components.
    pub centre_of_mass: Vec<NodeId>,
    /// A_G, 6 × (6 + n): the momentum [linear, angular about the centre of mass], world
    /// components, of a unit generalized velocity.
    pub centroidal_momentum_matrix: Vec<NodeId>,
    /// ν̇ with the held feet's accelerations zero, then the contact forces (3·legs).
    pub contact_forward_dynamics: Vec<NodeId>,
}

/// One leg as the whole-body recursion reads it.
struct Leg {
    kin: Kinematics,
    /// Joint 1 from the body frame's origin, leg components.
    shoulder: V3,
    /// Leg components → body components.
    mount: M3,
    /// The leg frame's origin, body components.
    origin: V3,
    /// Its first joint among the vehicle's.
    first: usize,
}

impl Leg {
    fn dof(&self) -> usize {
        self.kin.links.len()
    }

    fn chain(&self) -> Geometry<'_> {
        Geometry { links: &self.kin.links, shoulder: self.shoulder }
    }
}

/// The body's motion for one pass, body components; the legs' rates and accelerations, and
/// the contact forces (body components), all vehicle-wide.
struct Pass {
    w: V3,
    wd: V3,
    /// The body frame origin's classical acceleration minus gravity.
    a_minus_g: V3,
    qd: Vec<NodeId>,
    qdd: Vec<NodeId>,
    /// Per leg, the ground's force on its foot tip, body components.
    contacts: Vec<V3>,
}

struct Model<'v> {
    vehicle: &'v Vehicle,
    legs: Vec<Leg>,
    mass: NodeId,
    com: V3,
    inertia: M3,
}

impl Model<'_> {
    fn dof(&self) -> usize {
        self.vehicle.dof()
    }

    /// One Newton–Euler pass: the wrench the body needs from outside ([force, moment] about its
    /// origin, body components) and every joint torque (friction not included).
    fn rnea(&self, g: &mut Graph, p: &Pass) -> Vec<NodeId> {
        let mut al = Algebra { g };
        // The body's own: f = m (a_C − g), n = I_C ω̇ + ω × I_C ω + c × f about the origin.
        let ac = al.carried(p.a_minus_g, p.w, p.wd, self.com);
        let mut force = al.scale(self.mass, ac);
        let iwd = al.mul(&self.inertia, p.wd);
        let gyro = al.gyroscopic(&self.inertia, p.w);
        let about_com = al.add(iwd, gyro);
        let lever = al.cross(self.com, force);
        let mut moment = al.add(about_com, lever);
        let mut tau = Vec::with_capacity(self.dof());
        for (k, leg) in self.legs.iter().enumerate() {
            let mut al = Algebra { g: &mut *al.g };
            let to_leg = |al: &mut Algebra, v: V3| al.mul_t(&leg.mount, v);
            let tip_force =
                leg.kin.links.iter().fold(to_leg(&mut al, p.contacts[k]), |v, l| al.mul(&l.rotation, v));
            let motion = Motion {
                qd: p.qd[leg.first..leg.first + leg.dof()].to_vec(),
                qdd: p.qdd[leg.first..leg.first + leg.dof()].to_vec(),
                omega0: to_leg(&mut al, p.w),
                alpha0: to_leg(&mut al, p.wd),
                r0dd_minus_g: to_leg(&mut al, p.a_minus_g),
                tip_force,
            };
            let pass = leg.chain().rnea(al.g, &motion);
            tau.extend(pass.tau);
            // What the body applies to link 1, about the body's origin, in body components.
            let mut al = Algebra { g: &mut *al.g };
            let (f, n) = pass.root;
            let arm = al.cross(leg.shoulder, f);
            let n = al.add(n, arm);
            let (f, n) = (al.mul(&leg.mount, f), al.mul(&leg.mount, n));
            force = al.add(force, f);
            moment = al.add(moment, n);
        }
        force.into_iter().chain(moment).chain(tau).collect()
    }
}

/// The whole-body outputs of `vehicle` (baked parameters).
pub fn derive(g: &mut Graph, vehicle: &Vehicle) -> WholeBody {
    let n = vehicle.dof();
    let legs: Vec<Leg> = vehicle
        .legs
        .iter()
        .zip(vehicle.offsets())
        .map(|(m, first)| {
            let kin = Kinematics::build_at(g, &m.spec, ParamMode::Baked, Base::Fixed, first);
            let mut al = Algebra { g: &mut *g };
            let mount = al.constants(&m.rotation);
            let origin = m.xyz.map(|x| al.g.constant(x));
            let in_leg = al.mul_t(&mount, origin);
            let shoulder = al.add(in_leg, kin.body.shoulder);
            Leg { kin, shoulder, mount, origin, first }
        })
        .collect();
    let b = &vehicle.body;
    let mut al = Algebra { g: &mut *g };
    let model = Model {
        vehicle,
        legs,
        mass: al.g.constant(b.mass),
        com: b.com.map(|x| al.g.constant(x)),
        inertia: al.constants(&b.inertia),
    };
    let three = |g: &mut Graph, grp: InputGroup| -> V3 {
        let v = inputs(g, grp, 3);
        [v[0], v[1], v[2]]
    };
    let [v, w, vd, wd] =
        [InputGroup::V0, InputGroup::Omega0, InputGroup::V0d, InputGroup::Alpha0].map(|grp| three(g, grp));
    let (qd, qdd, tau) =
        (inputs(g, InputGroup::Qd, n), inputs(g, InputGroup::Qdd, n), inputs(g, InputGroup::Tau, n));
    let quat = [0, 1, 2, 3].map(|i| g.input(InputKey::State(InputGroup::Attitude, i)));
    // Body → world; its transpose takes world components into the body's.
    let r = quaternion_matrix(g, quat);
    let mut al = Algebra { g: &mut *g };
    let gravity = vehicle.gravity.map(|x| al.g.constant(x));
    let g_body = al.mul_t(&r, gravity);
    let contacts: Vec<V3> = (0..vehicle.legs.len())
        .map(|k| {
            let f = three(al.g, InputGroup::Contact(k as u8));
            al.mul_t(&r, f)
        })
        .collect();
    let zero = al.g.constant(0.0);
    let (z3, zn) = ([zero; 3], vec![zero; n]);
    let no_contacts = vec![z3; vehicle.legs.len()];
    let wv = al.cross(w, v);
    let a0 = al.add(vd, wv);
    let a_minus_g = al.sub(a0, g_body);
    let wv_minus_g = al.sub(wv, g_body);
    // Friction is in the torque the drives deliver, as in a leg's inverse dynamics.
    let friction: Vec<NodeId> = model
        .legs
        .iter()
        .flat_map(|l| l.kin.links.iter().zip(&qd[l.first..l.first + l.dof()]))
        .map(|(link, &rate)| link.actuator.map_or(zero, |a| a.friction(g, rate)))
        .collect();
    let with_friction = |g: &mut Graph, mut out: Vec<NodeId>| {
        for (t, &f) in out[6..].iter_mut().zip(&friction) {
            *t = g.add(*t, f);
        }
        out
    };
    let full = Pass { w, wd, a_minus_g, qd: qd.clone(), qdd: qdd.clone(), contacts: contacts.clone() };
    let inverse_dynamics = model.rnea(g, &full);
    let inverse_dynamics = with_friction(g, inverse_dynamics);
    let bias = Pass {
        w,
        wd: z3,
        a_minus_g: wv_minus_g,
        qd: qd.clone(),
        qdd: zn.clone(),
        contacts: no_contacts.clone(),
    };
    // Coriolis, centrifugal and gravity forces only, as Pinocchio's nonLinearEffects.
    let bias_forces = model.rnea(g, &bias);
    let size = 6 + n;
    let mass_matrix = model.crba(g);
    // M ν̇ = [0; τ] − (b − Σ Jᵀ f): the right-hand side is minus the inverse dynamics at ν̇ = 0.
    let at_rest = Pass { qdd: zn.clone(), wd: z3, a_minus_g: wv_minus_g, ..full };
    let residual = model.rnea(g, &at_rest);
    let residual = with_friction(g, residual);
    // [0; τ] less the forces that are not the drives'.
    let drive_less = |g: &mut Graph, other: &[NodeId]| -> Vec<NodeId> {
        (0..size).map(|i| if i < 6 { g.neg(other[i]) } else { g.sub(tau[i - 6], other[i]) }).collect()
    };
    let rhs = drive_less(g, &residual);
    let forward_dynamics = arrowhead_solve(g, &mass_matrix, &rhs, size);
    let (contact_jacobians, contact_jacobians_dot_v) = contact_kinematics(g, &model, &r, v, w, &qd);
    let (centre_of_mass, centroidal_momentum_matrix) = centroidal(g, &mass_matrix, &r, size);
    // The free vehicle's accelerations without contact forces, then the held feet's forces.
    let free = with_friction(g, bias_forces.clone());
    let free_rhs = drive_less(g, &free);
    let stance: Vec<NodeId> =
        (0..vehicle.legs.len()).map(|k| g.input(InputKey::State(InputGroup::Stance(k as u8), 0))).collect();
    let contact_forward_dynamics =
        constrained(g, &mass_matrix, &free_rhs, &contact_jacobians, &contact_jacobians_dot_v, &stance);
    WholeBody {
        mass_matrix,
        bias_forces,
        inverse_dynamics,
        forward_dynamics,
        contact_jacobians,
        contact_jacobians_dot_v,
        centre_of_mass,
        centroidal_momentum_matrix,
        contact_forward_dynamics,
    }
}

/// The centre of mass and the centroidal momentum matrix from M's body rows, which are the
/// whole vehicle's momentum about the body frame's origin in body components: L = M_v ν and
/// K_O = M_ω ν; with c = h/m (h read from M's [h]× block), K_G = K_O − c × L, both turned into
/// world components.
fn centroidal(g: &mut Graph, m: &[NodeId], r: &M3, size: usize) -> (Vec<NodeId>, Vec<NodeId>) {
    let mass = m[0];
    let h = [m[5 * size + 1], m[3 * size + 2], m[4 * size]];
    let mut al = Algebra { g };
    let one = al.g.constant(1.0);
    let inv = al.g.div(one, mass);
    let c = al.scale(inv, h);
    let com = al.mul(r, c).to_vec();
    let mut rows = vec![Vec::new(); 6];
    for col in 0..size {
        let lin = [0, 1, 2].map(|i| m[i * size + col]);
        let ang = [3, 4, 5].map(|i| m[i * size + col]);
        let arm = al.cross(c, lin);
        let about_com = al.sub(ang, arm);
        let (lw, aw) = (al.mul(r, lin), al.mul(r, about_com));
        for i in 0..3 {
            rows[i].push(lw[i]);
            rows[3 + i].push(aw[i]);
        }
    }
    (com, rows.concat())
}

/// Contact-constrained forward dynamics: ν̇ = a₀ + M⁻¹ Jᵀ λ with a₀ = M⁻¹ r₀, the held feet's
/// J ν̇ + J̇ ν = 0 giving (J M⁻¹ Jᵀ) λ = −(J a₀ + J̇ ν) on their rows; a free foot's rows are
/// λ = 0 (its stance entry s = 0 turns the row into the identity's), so the system stays
/// symmetric positive definite for every stance and is solved by the unrolled LDLᵀ. Returns ν̇
/// then λ.
fn constrained(
    g: &mut Graph,
    m: &[NodeId],
    r0: &[NodeId],
    jac: &[NodeId],
    jdot_v: &[NodeId],
    stance: &[NodeId],
) -> Vec<NodeId> {
    let size = r0.len();
    let rows = jdot_v.len();
    let a0 = arrowhead_solve(g, m, r0, size);
    // M⁻¹ Jᵀ column by column: the factorisation is shared (the same nodes), only the
    // substitutions are per column.
    let y: Vec<Vec<NodeId>> =
        (0..rows).map(|c| arrowhead_solve(g, m, &jac[c * size..(c + 1) * size], size)).collect();
    let dot = |g: &mut Graph, a: &[NodeId], b: &[NodeId]| {
        let mut s = g.constant(0.0);
        for (&x, &z) in a.iter().zip(b) {
            let p = g.mul(x, z);
            s = g.add(s, p);
        }
        s
    };
    let one = g.constant(1.0);
    let mut a = vec![g.constant(0.0); rows * rows];
    let mut b = Vec::with_capacity(rows);
    for c in 0..rows {
        let sc = stance[c / 3];
        for d in 0..=c {
            let e = dot(g, &jac[c * size..(c + 1) * size], &y[d]);
            let sd = stance[d / 3];
            let ss = g.mul(sc, sd);
            let mut v = g.mul(ss, e);
            if c == d {
                let free = g.sub(one, sc);
                v = g.add(v, free);
            }
            a[c * rows + d] = v;
            a[d * rows + c] = v;
        }
        let ja = dot(g, &jac[c * size..(c + 1) * size], &a0);
        let want = g.add(ja, jdot_v[c]);
        let held = g.mul(sc, want);
        b.push(g.neg(held));
    }
    let lambda = solve_symmetric(g, &a, &b, rows);
    let mut out: Vec<NodeId> = (0..size)
        .map(|i| {
            let mut v = a0[i];
            for (yc, &l) in y.iter().zip(&lambda) {
                let t = g.mul(yc[i], l);
                v = g.add(v, t);
            }
            v
        })
        .collect();
    out.extend(lambda);
    out
}

/// A rigid body (or a subtree of them) as the composite-rigid-body algorithm carries it: its
/// mass, first moment h = m c and inertia J about a frame's origin, in that frame's components
/// (J full, symmetric).
#[derive(Debug, Clone, Copy)]
struct Composite {
    m: NodeId,
    h: V3,
    j: M3,
}

impl Composite {
    /// A body of mass `m`, centre of mass `c` and inertia `ic` about it: J = I_C + m (|c|² 1 − c cᵀ).
    fn of(al: &mut Algebra, m: NodeId, c: V3, ic: &M3) -> Composite {
        let h = al.scale(m, c);
        let shift = parallel_axes(al, m, c);
        Composite { m, h, j: std::array::from_fn(|k| al.g.add(ic[k], shift[k])) }
    }

    /// The same body in a parent frame whose components are `a`ᵀ times this one's and where
    /// this frame's origin sits at `o`: h' = Aᵀh + m o, and, with h̃ = Aᵀh, J' = Aᵀ J A +
    /// m (|o|² 1 − o oᵀ) + 2 (o·h̃) 1 − o h̃ᵀ − h̃ oᵀ.
    fn in_parent(&self, al: &mut Algebra, a: &M3, o: V3) -> Composite {
        let ht = al.mul_t(a, self.h);
        let mo = al.scale(self.m, o);
        let h = al.add(ht, mo);
        let ja = super::linalg::matmul(al.g, &self.j, (3, 3), a, 3);
        let at = super::linalg::transpose(a, 3, 3);
        let rot = super::linalg::matmul(al.g, &at, (3, 3), &ja, 3);
        let shift = parallel_axes(al, self.m, o);
        let oh = al.dot(o, ht);
        let two_oh = al.g.add(oh, oh);
        let j = std::array::from_fn(|k| {
            let (r, c) = (k / 3, k % 3);
            // Symmetric: the upper triangle mirrored.
            let (r, c) = (r.min(c), r.max(c));
            let mut e = al.g.add(rot[3 * r + c], shift[3 * r + c]);
            if r == c {
                e = al.g.add(e, two_oh);
            }
            let (p, q) = (al.g.mul(o[r], ht[c]), al.g.mul(ht[r], o[c]));
            let pq = al.g.add(p, q);
            al.g.sub(e, pq)
        });
        Composite { m: self.m, h, j }
    }

    /// This body turned by the constant rotation `r` (this frame's components → `r` times
    /// them), about the same origin.
    fn turned(&self, al: &mut Algebra, r: &M3) -> Composite {
        let h = al.mul(r, self.h);
        let jr = super::linalg::matmul(al.g, &self.j, (3, 3), &super::linalg::transpose(r, 3, 3), 3);
        let j = super::linalg::matmul(al.g, r, (3, 3), &jr, 3);
        Composite { m: self.m, h, j: std::array::from_fn(|k| j[k]) }
    }

    fn add(&self, al: &mut Algebra, o: &Composite) -> Composite {
        Composite {
            m: al.g.add(self.m, o.m),
            h: al.add(self.h, o.h),
            j: std::array::from_fn(|k| al.g.add(self.j[k], o.j[k])),
        }
    }
}

/// m (|c|² 1 − c cᵀ): a point mass's inertia about the origin.
fn parallel_axes(al: &mut Algebra, m: NodeId, c: V3) -> M3 {
    let cc = al.dot(c, c);
    std::array::from_fn(|k| {
        let (r, col) = (k / 3, k % 3);
        let p = al.g.mul(c[r], c[col]);
        let e = if r == col { al.g.sub(cc, p) } else { al.g.neg(p) };
        al.g.mul(m, e)
    })
}

impl Model<'_> {
    /// The mass matrix by the composite-rigid-body algorithm: each leg's subtrees' composite
    /// inertias inwards, link by link through the sparse joint rotations; the body's 6 × 6
    /// block is the whole vehicle's composite at the body frame; a joint's column is the
    /// momentum of its subtree turning at unit rate, carried inwards (each joint it passes
    /// takes its row from it) and into the body. The lower triangle is mirrored, so that M is
    /// symmetric to the last bit.
    fn crba(&self, g: &mut Graph) -> Vec<NodeId> {
        let size = 6 + self.dof();
        let zero = g.constant(0.0);
        let mut out = vec![zero; size * size];
        let mut al = Algebra { g };
        let mut total = Composite::of(&mut al, self.mass, self.com, &self.inertia);
        let mut set = |r: usize, c: usize, v: NodeId| {
            out[r * size + c] = v;
            out[c * size + r] = v;
        };
        for leg in &self.legs {
            let links = &leg.kin.links;
            let chain = leg.chain();
            // Each link's subtree, about its joint, in its frame: outermost first.
            let mut composites: Vec<Composite> = Vec::with_capacity(links.len());
            for (i, l) in links.iter().enumerate().rev() {
                let own = Composite::of(&mut al, l.mass, l.com, &l.inertia);
                let c = match composites.last() {
                    Some(child) => child
                        .in_parent(&mut al, &links[i + 1].rotation, chain.origin(i + 1))
                        .add(&mut al, &own),
                    None => own,
                };
                composites.push(c);
            }
            composites.reverse();
            let armature: Vec<NodeId> =
                links.iter().map(|l| l.actuator.map_or(zero, |a| a.inertia)).collect();
            for (j, (l, c)) in links.iter().zip(&composites).enumerate() {
                // The momentum of subtree j turning at unit rate about its axis, about joint j.
                let mut lin = al.cross(l.axis, c.h);
                let mut ang = al.mul(&c.j, l.axis);
                let diag = al.dot(l.axis, ang);
                set(6 + leg.first + j, 6 + leg.first + j, al.g.add(diag, armature[j]));
                for i in (0..=j).rev() {
                    // Into frame i − 1 (the leg's frame, about the body's origin, for i = 0).
                    lin = al.mul_t(&links[i].rotation, lin);
                    let turned = al.mul_t(&links[i].rotation, ang);
                    let arm = al.cross(chain.origin(i), lin);
                    ang = al.add(turned, arm);
                    if i > 0 {
                        set(6 + leg.first + j, 6 + leg.first + i - 1, al.dot(links[i - 1].axis, ang));
                    }
                }
                let (lin, ang) = (al.mul(&leg.mount, lin), al.mul(&leg.mount, ang));
                for k in 0..3 {
                    set(6 + leg.first + j, k, lin[k]);
                    set(6 + leg.first + j, 3 + k, ang[k]);
                }
            }
            let first = &links[0];
            let in_leg = composites[0].in_parent(&mut al, &first.rotation, leg.shoulder);
            let in_body = in_leg.turned(&mut al, &leg.mount);
            total = total.add(&mut al, &in_body);
        }
        // [m 1, −[h]×; [h]×, J] in the free-flyer's [v, ω] order.
        let Composite { m, h, j } = total;
        for k in 0..3 {
            set(k, k, m);
            for c in 0..3 {
                set(3 + k, 3 + c, j[3 * k + c]);
            }
        }
        let (h1, h2, h3) = (h[0], h[1], h[2]);
        let (n1, n2, n3) = (al.g.neg(h1), al.g.neg(h2), al.g.neg(h3));
        // Rows v, columns ω: −[h]× = [[0, h3, −h2], [−h3, 0, h1], [h2, −h1, 0]].
        for (r, c, v) in [(0, 4, h3), (0, 5, n2), (1, 3, n3), (1, 5, h1), (2, 3, h2), (2, 4, n1)] {
            set(r, c, v);
        }
        out
    }
}

/// Solves M x = b with the legs' coordinates eliminated before the body's: M is an arrowhead
/// (the legs couple only through the body), and factoring it legs first makes no fill-in, so
/// the unrolled LDLᵀ is each leg's own block solve and one 6 × 6 Schur complement of the body.
/// (Body first, the 6 body columns would fill every leg-leg block.)
fn arrowhead_solve(g: &mut Graph, m: &[NodeId], b: &[NodeId], size: usize) -> Vec<NodeId> {
    // Position in the elimination order → coordinate: the joints, then the body's six.
    let order: Vec<usize> = (6..size).chain(0..6).collect();
    let permuted: Vec<NodeId> =
        order.iter().flat_map(|&i| order.iter().map(move |&j| m[i * size + j])).collect();
    let rhs: Vec<NodeId> = order.iter().map(|&i| b[i]).collect();
    let x = solve_symmetric(g, &permuted, &rhs, size);
    let mut out = vec![x[0]; size];
    for (k, &i) in order.iter().enumerate() {
        out[i] = x[k];
    }
    out
}

/// Each foot tip's Jacobian and J̇ ν, world components. With p the tip in body components and
/// ṗ = M J_leg q̇ its velocity relative to the body: ẋ = R (v + ω × p + ṗ), and
/// J̇ ν = R (ω × v + ω × (ω × p) + 2 ω × ṗ + M J̇_leg q̇).
fn contact_kinematics(
    g: &mut Graph,
    model: &Model,
    r: &M3,
    v: V3,
    w: V3,
    qd: &[NodeId],
) -> (Vec<NodeId>, Vec<NodeId>) {
    let n = model.dof();
    let size = 6 + n;
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let mut jac = Vec::with_capacity(3 * model.legs.len() * size);
    let mut jdot_v = Vec::with_capacity(3 * model.legs.len());
    for leg in &model.legs {
        let mut al = Algebra { g: &mut *g };
        let links = &leg.kin.links;
        // The tip from each joint, outermost first, leg components.
        let mut from = vec![al.zero(); links.len()];
        let mut acc = al.zero();
        for i in (0..links.len()).rev() {
            acc = al.add(acc, links[i].x);
            from[i] = acc;
        }
        let tip_leg = al.add(leg.kin.body.shoulder, acc);
        let tip_in_mount = al.mul(&leg.mount, tip_leg);
        let p = al.add(leg.origin, tip_in_mount);
        // Body-component columns: v, ω, then this leg's joints.
        let mut cols: Vec<V3> = Vec::with_capacity(size);
        for k in 0..3 {
            let mut e = [zero; 3];
            e[k] = one;
            cols.push(e);
        }
        for k in 0..3 {
            let mut e = [zero; 3];
            e[k] = one;
            cols.push(al.cross(e, p));
        }
        let mut rate = al.zero();
        for (c, &rate_c) in qd.iter().enumerate() {
            let local = c.checked_sub(leg.first).filter(|&i| i < links.len());
            let col = match local {
                Some(i) => {
                    let c_leg = al.cross(links[i].z, from[i]);
                    al.mul(&leg.mount, c_leg)
                }
                None => [zero; 3],
            };
            let t = al.scale(rate_c, col);
            rate = al.add(rate, t);
            cols.push(col);
        }
        let world: Vec<V3> = cols.iter().map(|&c| al.mul(r, c)).collect();
        jac.extend((0..3).flat_map(|row| world.iter().map(move |c| c[row])));
        // M J̇_leg q̇: the time derivative of the joint columns, by q → q̇.
        let mut jdot_qd = al.zero();
        for (c, col) in cols[6..].iter().enumerate() {
            let d: V3 = col
                .map(|e| al.g.time_derivative(e, &super::rate_on(Base::Fixed)).expect("J depends on q only"));
            let t = al.scale(qd[c], d);
            jdot_qd = al.add(jdot_qd, t);
        }
        let wv = al.cross(w, v);
        let wp = al.cross(w, p);
        let wwp = al.cross(w, wp);
        let wr = al.cross(w, rate);
        let two_wr = al.add(wr, wr);
        let s = al.add(wv, wwp);
        let s = al.add(s, two_wr);
        let s = al.add(s, jdot_qd);
        jdot_v.extend(al.mul(r, s));
    }
    (jac, jdot_v)
}
