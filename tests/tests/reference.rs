//! The numeric Newton–Euler reference, proved right without trusting it: each test compares
//! the recursion with something computed another way, over 1,000 seeded random states.

use leg_codegen::Base;
use leg_codegen::state::State;
use leg_codegen::validate::reference::{Chain, ChainLink};
use leg_tests::{Worst, kinetic_energy, samples, scale, wright};
use nalgebra::{DMatrix, Matrix3, Vector3};

const STATES: usize = 1000;

fn chain() -> Chain {
    Chain::from_spec(&wright())
}

/// Every leg in `specs/`: the paper's, and legs with full inertia tensors, off-axis centres of
/// mass and non-parallel axes, which the paper's leg does not exercise.
fn every_leg() -> Vec<(String, Chain)> {
    let mut legs: Vec<(String, Chain)> = leg_tests::leg_spec_paths()
        .into_iter()
        .map(|p| {
            let spec = leg_codegen::load_spec(&p).expect("spec loads");
            (spec.name.clone(), Chain::from_spec(&spec))
        })
        .collect();
    legs.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(legs.len() >= 4, "the legs of specs/");
    legs
}

/// Torque of a static load g_eff on every link, by summing moments directly.
fn static_torques(chain: &Chain, q: &[f64], g_eff: Vector3<f64>) -> Vec<f64> {
    let k = chain.kinematics(q);
    (0..chain.dof())
        .map(|i| {
            let m: Vector3<f64> = (i..chain.dof())
                .map(|j| (k.coms[j] - k.joints[i]).cross(&(-chain.links[j].mass * g_eff)))
                .sum();
            k.axes[i].dot(&m)
        })
        .collect()
}

#[test]
fn free_fall_gives_zero_torque() {
    // Body, leg and all falling at g: no joint torque, no force on the body. Tolerance: gravity
    // torques are ~20 N·m and cancel to rounding, 1e-12 N·m is ~50 ulps of that scale.
    for (name, chain) in every_leg() {
        let mut tau = Worst::new(format!("{name}: free fall |τ| (N·m)"), 1e-12);
        let mut force = Worst::new(format!("{name}: free fall |shoulder force| (N)"), 1e-12);
        for (k, x) in samples(&chain, STATES, 1).iter().enumerate() {
            let mut s = State::zero(chain.dof(), Base::default());
            s.q = x.q.clone();
            s.attitude = x.attitude;
            s.r0dd = chain.g_body(&s).into();
            let r = chain.rnea(&s);
            tau.see_all(&r.tau, &vec![0.0; chain.dof()], 1.0, k);
            force.see(r.shoulder_force.norm(), k);
        }
        tau.assert();
        force.assert();
    }
}

#[test]
fn locked_leg_on_accelerating_body_feels_effective_gravity() {
    // τ with body acceleration a equals the static torques of g − a, summed directly.
    // Tolerance relative to the torque scale: both are sums of a few products, 1e-13.
    let chain = chain();
    let mut w = Worst::new("locked leg, accelerating body vs g − a", 1e-13);
    for (k, x) in samples(&chain, STATES, 2).iter().enumerate() {
        let mut s = State::zero(4, Base::default());
        s.q = x.q.clone();
        s.attitude = x.attitude;
        s.r0dd = x.r0dd;
        let got = chain.rnea(&s).tau;
        let want = static_torques(&chain, &s.q, chain.g_body(&s) - Vector3::from(s.r0dd));
        w.see_all(&got, &want, scale(&want, 1.0), k);
    }
    w.assert();
}

fn pendulum_link(len: f64, com: f64, mass: f64, iyy: f64) -> ChainLink {
    ChainLink {
        rotation: Matrix3::identity(),
        axis: Vector3::y(),
        tip: Vector3::new(0.0, 0.0, len),
        com: Vector3::new(0.0, 0.0, com),
        mass,
        inertia: Matrix3::from_diagonal(&Vector3::new(0.7 * iyy, iyy, 0.3 * iyy)),
        spring: None,
        drive: None,
    }
}

#[test]
fn single_pendulum_matches_its_closed_form() {
    // A link hanging along E3 about a horizontal axis: τ = (I + m l²) q̈ + m g l sin q.
    let (l, m, i, g) = (0.4, 1.3, 0.02, 9.81);
    let chain = Chain {
        links: vec![pendulum_link(0.5, l, m, i)],
        shoulder: Vector3::zeros(),
        gravity: Vector3::new(0.0, 0.0, g),
    };
    let mut rng = leg_codegen::rng::Rng::new(3);
    let mut w = Worst::new("pendulum vs (I + m l²) q̈ + m g l sin q", 1e-14);
    for k in 0..STATES {
        let mut s = State::zero(1, Base::default());
        s.q = vec![rng.sym(std::f64::consts::PI)];
        s.qd = vec![rng.sym(20.0)];
        s.qdd = vec![rng.sym(100.0)];
        let want = (i + m * l * l) * s.qdd[0] + m * g * l * s.q[0].sin();
        let got = chain.rnea(&s).tau[0];
        w.see((got - want).abs() / want.abs().max(1.0), k);
    }
    w.assert();
}

#[test]
fn planar_two_link_arm_matches_its_closed_form() {
    // The textbook two-link arm (angles from the downward vertical, same axis):
    // M11 = I1 + I2 + m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 c2), M12 = I2 + m2 (lc2² + l1 lc2 c2),
    // M22 = I2 + m2 lc2², h = m2 l1 lc2 s2, gravity from the heights of the two centres.
    let (l1, lc1, lc2, m1, m2, i1, i2, g) = (0.5, 0.2, 0.3, 2.0, 1.0, 0.05, 0.03, 9.81);
    let chain = Chain {
        links: vec![pendulum_link(l1, lc1, m1, i1), pendulum_link(0.6, lc2, m2, i2)],
        shoulder: Vector3::zeros(),
        gravity: Vector3::new(0.0, 0.0, g),
    };
    let mut rng = leg_codegen::rng::Rng::new(4);
    let mut w = Worst::new("two-link arm vs textbook closed form", 1e-13);
    for k in 0..STATES {
        let mut s = State::zero(2, Base::default());
        s.q = vec![rng.sym(std::f64::consts::PI), rng.sym(std::f64::consts::PI)];
        s.qd = vec![rng.sym(20.0), rng.sym(20.0)];
        s.qdd = vec![rng.sym(100.0), rng.sym(100.0)];
        let (q, qd, qdd) = (&s.q, &s.qd, &s.qdd);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2);
        let m12 = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
        let m22 = i2 + m2 * lc2 * lc2;
        let h = m2 * l1 * lc2 * s2;
        let g1 = g * (m1 * lc1 + m2 * l1) * q[0].sin() + m2 * g * lc2 * (q[0] + q[1]).sin();
        let g2 = m2 * g * lc2 * (q[0] + q[1]).sin();
        let want = [
            m11 * qdd[0] + m12 * qdd[1] - h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g1,
            m12 * qdd[0] + m22 * qdd[1] + h * qd[0] * qd[0] + g2,
        ];
        w.see_all(&chain.rnea(&s).tau, &want, scale(&want, 1.0), k);
    }
    w.assert();
}

#[test]
fn power_balance_on_a_fixed_body() {
    // q̇ᵀτ = dT/dt (no gravity, fixed body, no force), with T from link velocities computed
    // from geometry and differentiated along q(t) = q + q̇ t + q̈ t²/2 by a fourth-order central
    // difference (dt = 1e-4: truncation ~dt⁴ T⁽⁵⁾, rounding ~ε T / dt, both < 1e-9 of q̇ᵀτ).
    for (name, chain) in every_leg() {
        let n = chain.dof();
        let mut w = Worst::new(format!("{name}: power balance q̇ᵀτ vs dT/dt"), 1e-8);
        for (k, x) in samples(&chain, STATES, 5).iter().enumerate() {
            let s = x;
            let energy = |t: f64| {
                let q: Vec<f64> = (0..n).map(|i| s.q[i] + s.qd[i] * t + 0.5 * s.qdd[i] * t * t).collect();
                let qd: Vec<f64> = (0..n).map(|i| s.qd[i] + s.qdd[i] * t).collect();
                kinetic_energy(&chain, &q, &qd)
            };
            let dt = 1e-4;
            let dtdt =
                (8.0 * (energy(dt) - energy(-dt)) - (energy(2.0 * dt) - energy(-2.0 * dt))) / (12.0 * dt);
            let mut fixed = State::zero(n, Base::default());
            fixed.q = s.q.clone();
            fixed.qd = s.qd.clone();
            fixed.qdd = s.qdd.clone();
            let tau = chain.rnea_with_gravity(&fixed, Vector3::zeros()).tau;
            let power: f64 = tau.iter().zip(&s.qd).map(|(t, v)| t * v).sum();
            let power_scale: f64 = tau.iter().zip(&s.qd).map(|(t, v)| (t * v).abs()).sum::<f64>().max(1.0);
            w.see((power - dtdt).abs() / power_scale, k);
        }
        w.assert();
    }
}

#[test]
fn mass_matrix_is_the_hessian_of_kinetic_energy_and_spd() {
    // T is quadratic in q̇, so polarisation gives its Hessian exactly (to rounding):
    // H_ab = T(e_a + e_b) − T(e_a) − T(e_b), H_aa = 2 T(e_a).
    for (name, chain) in every_leg() {
        let n = chain.dof();
        let mut hess = Worst::new(format!("{name}: H vs Hessian of T (relative to max |H|)"), 1e-13);
        let mut sym = Worst::new(format!("{name}: H symmetry |h_ab − h_ba| / max |H|"), 1e-15);
        // h12, h13, h14 vanish exactly for the paper's leg; the recursion's rounding leaves a
        // few ulps of |H| (~1e-17 kg·m² with |H| ~ 0.1).
        let mut block = Worst::new(format!("{name}: h12, h13, h14 / max |H|"), 1e-15);
        let mut min_eig = f64::INFINITY;
        for (k, x) in samples(&chain, STATES, 6).iter().enumerate() {
            let q = &x.q;
            let h = chain.mass_matrix(q);
            let t = |a: usize, b: usize| {
                let mut v = vec![0.0; n];
                v[a] += 1.0;
                if b != a {
                    v[b] += 1.0;
                }
                kinetic_energy(&chain, q, &v)
            };
            let want =
                DMatrix::from_fn(
                    n,
                    n,
                    |a, b| if a == b { 2.0 * t(a, a) } else { t(a, b) - t(a, a) - t(b, b) },
                );
            let sc = h.amax();
            hess.see_all(h.as_slice(), want.as_slice(), sc, k);
            sym.see_all(h.as_slice(), h.transpose().as_slice(), sc, k);
            if name == "wright1999" {
                block.see_all(&[h[(0, 1)], h[(0, 2)], h[(0, 3)]], &[0.0; 3], sc, k);
            }
            assert!(h.clone().cholesky().is_some(), "{name}: H is not positive definite at state {k}");
            min_eig = min_eig.min(h.symmetric_eigenvalues().min());
        }
        hess.assert();
        sym.assert();
        if name == "wright1999" {
            block.assert();
        }
        eprintln!("{name}: smallest eigenvalue of H seen: {min_eig:.3e} kg·m²");
        assert!(min_eig > 0.0);
    }
}

#[test]
fn ground_force_torques_are_minus_jacobian_transpose_and_jacobian_matches_differences() {
    // τ(F alone) = −Jᵀ F exactly; J against central differences of the foot position
    // (h = 1e-6 rad: truncation ~h² |x'''| ≈ 1e-13 m, rounding ~ε |x| / h ≈ 1e-10).
    let chain = chain();
    let mut jt = Worst::new("ground torques vs −Jᵀ F (relative)", 1e-13);
    let mut fd = Worst::new("J vs finite differences (m/rad)", 1e-9);
    for (k, x) in samples(&chain, STATES, 7).iter().enumerate() {
        let (s, fg) = (x, Vector3::from(x.fg));
        let j = chain.jacobian(&s.q);
        let want: Vec<f64> = (-(j.transpose() * fg)).iter().copied().collect();
        jt.see_all(&chain.ground_torques(&s.q, fg), &want, scale(&want, 1.0), k);
        let h = 1e-6;
        for i in 0..4 {
            let mut a = s.q.clone();
            let mut b = s.q.clone();
            a[i] += h;
            b[i] -= h;
            let col = (chain.foot(&a) - chain.foot(&b)) / (2.0 * h);
            fd.see_all(col.as_slice(), j.column(i).as_slice(), 1.0, k);
        }
    }
    jt.assert();
    fd.assert();
}

#[test]
fn spinning_body_gives_the_centrifugal_torques_of_circular_motion() {
    // Constant ω0, locked joints, body centre fixed: every centre of mass moves on a circle,
    // a = ω0 × (ω0 × c), and each link's angular momentum turns: dL/dt = ω0 × (I ω0).
    let chain = chain();
    let mut w = Worst::new("spinning body vs circular-motion torques", 1e-13);
    for (k, x) in samples(&chain, STATES, 8).iter().enumerate() {
        let mut s = State::zero(4, Base::default());
        s.q = x.q.clone();
        s.omega0 = x.omega0;
        let got = chain.rnea_with_gravity(&s, Vector3::zeros()).tau;
        let kin = chain.kinematics(&s.q);
        let w0 = Vector3::from(s.omega0);
        let want: Vec<f64> = (0..4)
            .map(|i| {
                let m: Vector3<f64> = (i..4)
                    .map(|j| {
                        let c = kin.coms[j];
                        let inertia = kin.frames[j] * chain.links[j].inertia * kin.frames[j].transpose();
                        (c - kin.joints[i]).cross(&(chain.links[j].mass * w0.cross(&w0.cross(&c))))
                            + w0.cross(&(inertia * w0))
                    })
                    .sum();
                kin.axes[i].dot(&m)
            })
            .collect();
        w.see_all(&got, &want, scale(&want, 1e-3), k);
    }
    w.assert();
}

#[test]
fn parts_sum_to_the_whole_recursion() {
    // τ = H q̈ + velocity + gravity + ground + body motion, each from its own recursion.
    let chain = chain();
    let mut w = Worst::new("sum of parts vs full recursion", 1e-13);
    for (k, x) in samples(&chain, STATES, 9).iter().enumerate() {
        let s = x;
        let hq = chain.mass_matrix(&s.q) * nalgebra::DVector::from(s.qdd.clone());
        let v = chain.velocity_terms(&s.q, &s.qd);
        let g = chain.gravity_terms(&s.q, chain.g_body(s));
        let f = chain.ground_torques(&s.q, Vector3::from(s.fg));
        let d = chain.body_motion_torques(s);
        let sum: Vec<f64> = (0..4).map(|i| hq[i] + v[i] + g[i] + f[i] + d[i]).collect();
        let full = chain.rnea(s).tau;
        w.see_all(&sum, &full, scale(&full, 1.0), k);
    }
    w.assert();
}
