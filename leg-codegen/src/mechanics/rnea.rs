//! The recursive Newton–Euler pass over the IR, in link frames (as Featherstone's RNEA: vectors
//! move between frames through the sparse A_{i,i-1}; inertia tensors never need rotating).
//! Gravity enters as an acceleration of the base, R̈0 − g E3. Each part of the dynamics is the
//! same pass with only its inputs switched on; inputs that are off are constant zeros, which
//! the simplifier folds away, so structure (H's zero block, the sparsity of the rotations)
//! emerges in the code without being assumed.

use super::kinematics::LinkNodes;
use super::linalg::{Algebra, V3};
use super::regressor::PER_LINK;
use crate::ir::NodeId;
use crate::mechanics::Graph;

/// The chain as the recursion reads it: the kinematics' links, each joint placed where the
/// previous link's tip (or, for the first, the shoulder) is.
#[derive(Debug, Clone, Copy)]
pub struct Geometry<'k> {
    /// The links from the shoulder out.
    pub links: &'k [LinkNodes],
    /// X0: the first joint in body components.
    pub shoulder: V3,
}

impl Geometry<'_> {
    /// Where joint `i` sits in the previous frame (X0 in body components for the first).
    pub(crate) fn origin(&self, i: usize) -> V3 {
        if i == 0 { self.shoulder } else { self.links[i - 1].tip }
    }

    /// The foot tip in the last link's frame.
    fn tip(&self) -> V3 {
        self.links.last().map_or(self.shoulder, |l| l.tip)
    }
}

/// What moves: every field is a node, constant zero when that input is off.
#[derive(Debug, Clone)]
pub struct Motion {
    /// Joint rates.
    pub qd: Vec<NodeId>,
    /// Joint accelerations.
    pub qdd: Vec<NodeId>,
    /// Body angular velocity, body components.
    pub omega0: V3,
    /// Body angular acceleration, body components.
    pub alpha0: V3,
    /// Acceleration of the body frame's origin minus gravity, body components.
    pub r0dd_minus_g: V3,
    /// External force on the foot tip, in the last link's frame.
    pub tip_force: V3,
}

/// The result of a pass.
#[derive(Debug, Clone)]
pub struct Pass {
    /// Joint torques about the axes.
    pub tau: Vec<NodeId>,
    /// The force and moment (about joint 1) that the body applies to link 1, body components.
    pub root: (V3, V3),
    /// For each joint i, the force and moment (about joint i) that link i−1 applies to link i,
    /// in link i's frame.
    pub wrenches: Vec<(V3, V3)>,
}

/// One link's motion from the forward pass, in its own frame.
#[derive(Debug, Clone, Copy)]
pub struct LinkMotion {
    /// Angular velocity.
    pub w: V3,
    /// Angular acceleration.
    pub wd: V3,
    /// Acceleration of the joint's origin, less gravity.
    pub a: V3,
}

/// The (row, column) of each inertia parameter's entries, Ixx … Izz.
const INERTIA_ENTRIES: [(usize, usize); 6] = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];

impl Geometry<'_> {
    /// The forward pass: each link's motion, from the body out.
    pub fn forward(&self, g: &mut Graph, m: &Motion) -> Vec<LinkMotion> {
        let mut al = Algebra { g };
        // Frame 0 is the body: its angular velocity and acceleration, and the acceleration
        // (minus gravity) of the point where the next joint sits, all before rotating.
        let (mut w, mut wd) = (m.omega0, m.alpha0);
        let mut acc = m.r0dd_minus_g;
        let mut out = Vec::with_capacity(self.links.len());
        for (i, link) in self.links.iter().enumerate() {
            // The previous link's motion carried to this joint's origin.
            let a_prev = al.carried(acc, w, wd, self.origin(i));
            // Rotate into this link's frame.
            let w_in = al.mul(&link.rotation, w);
            let wd_in = al.mul(&link.rotation, wd);
            let a_here = al.mul(&link.rotation, a_prev);
            let spin = al.scale(m.qd[i], link.axis);
            let w_i = al.add(w_in, spin);
            let spin_up = al.scale(m.qdd[i], link.axis);
            let coriolis = al.cross(w_in, spin);
            let wd_i = al.add(wd_in, spin_up);
            let wd_i = al.add(wd_i, coriolis);
            out.push(LinkMotion { w: w_i, wd: wd_i, a: a_here });
            w = w_i;
            wd = wd_i;
            acc = a_here;
        }
        out
    }

    /// What each joint's rotor adds (docs/spec.md, "Actuators"): to its own joint's torque, and
    /// (the full model) the moment its parent must apply to it, in the parent's frame.
    ///
    /// Reflected: N² I_rotor q̈ at the joint, nothing on the parent. Full: the rotor spins on the
    /// parent p about its axis a at ω_r = ω_p + N q̇ a, with its inertia I_rotor a aᵀ (its mass
    /// and transverse inertia are the parent's); it needs the moment M = I_rotor ((a·ω̇_r) a +
    /// (a·ω_r)(ω_p × a)) from the parent, where ω̇_r = ω̇_p + N q̈ a + ω_p × N q̇ a, and the gear
    /// takes N a·M = N I_rotor (a·ω̇_p + N q̈) from the joint.
    fn rotors(&self, g: &mut Graph, m: &Motion, motion: &[LinkMotion]) -> Vec<(NodeId, Option<V3>)> {
        let mut al = Algebra { g };
        let mut out = Vec::with_capacity(self.links.len());
        for (i, link) in self.links.iter().enumerate() {
            let zero = al.g.constant(0.0);
            let Some(act) = link.actuator else {
                out.push((zero, None));
                continue;
            };
            if !act.full {
                out.push((al.g.mul(act.inertia, m.qdd[i]), None));
                continue;
            }
            let (wp, wdp) = if i == 0 { (m.omega0, m.alpha0) } else { (motion[i - 1].w, motion[i - 1].wd) };
            let a = act.rotor_axis;
            let spin_rate = al.g.mul(act.gear, m.qd[i]);
            let spin_acc = al.g.mul(act.gear, m.qdd[i]);
            let spin = al.scale(spin_rate, a);
            let w = al.add(wp, spin);
            let up = al.scale(spin_acc, a);
            let coriolis = al.cross(wp, spin);
            let wd = al.add(wdp, up);
            let wd = al.add(wd, coriolis);
            let (axial, along) = (al.dot(a, wd), al.dot(a, w));
            let turn = al.cross(wp, a);
            let h_dot = al.scale(axial, a);
            let precession = al.scale(along, turn);
            let sum = al.add(h_dot, precession);
            let moment = al.scale(act.inertia, sum);
            let through_gear = al.g.mul(act.gear, act.inertia);
            out.push((al.g.mul(through_gear, axial), Some(moment)));
        }
        out
    }

    /// The torques of joint `j`'s rotor alone in the motion `m`, per unit of its reflected
    /// armature N² I_rotor: the pass over the chain with every link's mass and inertia and every
    /// other drive taken away (their terms fold to zero), gravity and the ground force too.
    pub fn rotor_column(&self, g: &mut Graph, m: &Motion, j: usize) -> Vec<NodeId> {
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        let links: Vec<LinkNodes> = self
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let actuator = l.actuator.filter(|_| i == j).map(|mut a| {
                    // The full model's parameter is I_rotor: per unit N² I_rotor it is 1/N².
                    a.inertia = if a.full {
                        let n2 = g.mul(a.gear, a.gear);
                        g.div(one, n2)
                    } else {
                        one
                    };
                    a
                });
                LinkNodes { mass: zero, inertia: [zero; 9], actuator, ..l.clone() }
            })
            .collect();
        let still = Motion { r0dd_minus_g: [zero; 3], tip_force: [zero; 3], ..m.clone() };
        Geometry { links: &links, shoulder: self.shoulder }.rnea(g, &still).tau
    }

    /// One Newton–Euler pass.
    pub fn rnea(&self, g: &mut Graph, m: &Motion) -> Pass {
        let n = self.links.len();
        let motion = self.forward(g, m);
        let rotors = self.rotors(g, m, &motion);
        let mut al = Algebra { g };
        let forward: Vec<(V3, V3)> = self
            .links
            .iter()
            .zip(&motion)
            .map(|(link, lm)| {
                let ac = al.carried(lm.a, lm.w, lm.wd, link.com);
                let force = al.scale(link.mass, ac);
                let iwd = al.mul(&link.inertia, lm.wd);
                let gyro = al.gyroscopic(&link.inertia, lm.w);
                (force, al.add(iwd, gyro))
            })
            .collect();
        // Backward: f and n are what link i-1 applies to link i (n about joint i). The ground
        // pushes on the tip: the "next link" applies −F there.
        let mut f_next = al.neg(m.tip_force);
        let mut n_next = al.zero();
        let mut next_origin = self.tip();
        let mut tau = vec![al.g.constant(0.0); n];
        let mut wrenches = vec![(al.zero(), al.zero()); n];
        for i in (0..n).rev() {
            let link = &self.links[i];
            let (force, moment) = forward[i];
            let f = al.add(force, f_next);
            let cf = al.cross(link.com, force);
            let rf = al.cross(next_origin, f_next);
            let nn = al.add(moment, n_next);
            let nn = al.add(nn, cf);
            let nn = al.add(nn, rf);
            // The rotor of the next joint spins on this link.
            let nn = match rotors.get(i + 1).and_then(|r| r.1) {
                Some(moment) => al.add(nn, moment),
                None => nn,
            };
            let about_axis = al.dot(link.axis, nn);
            tau[i] = al.g.add(about_axis, rotors[i].0);
            wrenches[i] = (f, nn);
            // Into the previous frame for the next step.
            f_next = al.mul_t(&link.rotation, f);
            n_next = al.mul_t(&link.rotation, nn);
            next_origin = self.origin(i);
        }
        // The first joint's rotor spins on the body.
        if let Some(moment) = rotors.first().and_then(|r| r.1) {
            n_next = al.add(n_next, moment);
        }
        Pass { tau, root: (f_next, n_next), wrenches }
    }

    /// The inertial-parameter regressor: for link k and parameter p
    /// ([`PER_LINK`] per link, in link k's frame), the joint torques of the motion
    /// `m` with that parameter 1 and every other 0, column k·10 + p. In the (m, m·c, I about
    /// the joint) parameters the link's wrench about its joint is linear: f = m a + ω̇ × h +
    /// ω × (ω × h), n = I ω̇ + ω × I ω + h × a. The ground force is not in it (it scales with
    /// no inertial parameter).
    pub fn regressor(&self, g: &mut Graph, m: &Motion) -> Vec<Vec<NodeId>> {
        let n = self.links.len();
        let motion = self.forward(g, m);
        let mut al = Algebra { g };
        let mut columns = Vec::with_capacity(n * PER_LINK);
        for (k, lm) in motion.iter().enumerate() {
            let zero = al.zero();
            let unit = |al: &mut Algebra, j: usize| {
                let (z, o) = (al.g.constant(0.0), al.g.constant(1.0));
                let mut e = [z; 3];
                e[j] = o;
                e
            };
            let mut local: Vec<(V3, V3)> = vec![(lm.a, zero)];
            for j in 0..3 {
                let e = unit(&mut al, j);
                let f = al.carried(zero, lm.w, lm.wd, e);
                local.push((f, al.cross(e, lm.a)));
            }
            for (r, c) in INERTIA_ENTRIES {
                // E: the symmetric matrix with ones at (r, c) and (c, r).
                let (z, o) = (al.g.constant(0.0), al.g.constant(1.0));
                let mut e = [z; 9];
                e[3 * r + c] = o;
                e[3 * c + r] = o;
                let ew = al.mul(&e, lm.w);
                let ewd = al.mul(&e, lm.wd);
                let gyro = al.cross(lm.w, ew);
                local.push((zero, al.add(ewd, gyro)));
            }
            for (mut f, mut nn) in local {
                let mut tau = vec![al.g.constant(0.0); n];
                tau[k] = al.dot(self.links[k].axis, nn);
                for i in (0..k).rev() {
                    let next = &self.links[i + 1];
                    f = al.mul_t(&next.rotation, f);
                    let turned = al.mul_t(&next.rotation, nn);
                    let rf = al.cross(self.origin(i + 1), f);
                    nn = al.add(turned, rf);
                    tau[i] = al.dot(self.links[i].axis, nn);
                }
                columns.push(tau);
            }
        }
        columns
    }
}
