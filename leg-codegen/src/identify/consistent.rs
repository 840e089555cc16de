//! The physically consistent full parameter set nearest the spec's values that reproduces the
//! identified base parameters.
//!
//! The plain nearest set (a least-norm correction of π) can come out with negative inertia
//! eigenvalues even from noise-free data of a real leg. Here each link is parametrised by the
//! log-Cholesky factor of its pseudo-inertia J = [[½ tr(I) 1 − I, h], [hᵀ, m]] (Rucker and
//! Wensing, 2022): J = U Uᵀ, U = e^α [[e^d1, s12, s13, t1], [0, e^d2, s23, t2], [0, 0, e^d3,
//! t3], [0, 0, 0, 1]]. Every θ gives a positive-definite J, which is a positive mass and an
//! inertia that a positive density can have (positive definite, triangle inequality). Two
//! problems, both by Levenberg–Marquardt (the `levenberg-marquardt` crate): the consistent β*
//! = P π(θ) closest to β̂ in χ² (noisy data may put β̂ where no real body is), then π(θ)
//! nearest the spec's π, in each parameter's natural scale, subject to P π(θ) = β*, by an
//! augmented Lagrangian until the constraint holds to 1e-12 of each β's scale.
//!
//! A joint's drive adds its armature, viscous and Coulomb friction after the links' parameters,
//! each the square of a coordinate: never negative, and able to reach 0.

use super::fit::Fit;
use crate::Error;
use crate::mechanics::regressor::{BaseParameters, PER_LINK};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Matrix4, Owned};

/// A link's parameters from its log-Cholesky coordinates (α, d1, d2, d3, s12, s23, s13, t1, t2,
/// t3).
pub fn parameters(theta: &[f64]) -> [f64; PER_LINK] {
    let [a, d1, d2, d3, s12, s23, s13, t1, t2, t3] = std::array::from_fn(|i| theta[i]);
    let e = a.exp();
    #[rustfmt::skip]
    let u = Matrix4::new(
        d1.exp(), s12, s13, t1,
        0.0, d2.exp(), s23, t2,
        0.0, 0.0, d3.exp(), t3,
        0.0, 0.0, 0.0, 1.0,
    ) * e;
    let j = u * u.transpose();
    let sigma_trace = j[(0, 0)] + j[(1, 1)] + j[(2, 2)];
    let i = |r: usize, c: usize| if r == c { sigma_trace - j[(r, c)] } else { -j[(r, c)] };
    [j[(3, 3)], j[(0, 3)], j[(1, 3)], j[(2, 3)], i(0, 0), i(0, 1), i(1, 1), i(0, 2), i(1, 2), i(2, 2)]
}

/// A link's pseudo-inertia J = [[½ tr(I) 1 − I, h], [hᵀ, m]] from its parameters.
fn pseudo_inertia(p: &[f64; PER_LINK]) -> Matrix4<f64> {
    let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = *p;
    let half = 0.5 * (ixx + iyy + izz);
    #[rustfmt::skip]
    let j = Matrix4::new(
        half - ixx, -ixy, -ixz, hx,
        -ixy, half - iyy, -iyz, hy,
        -ixz, -iyz, half - izz, hz,
        hx, hy, hz, m,
    );
    j
}

/// A link's log-Cholesky coordinates from its parameters; `None` unless its pseudo-inertia is
/// positive definite.
pub fn coordinates(p: &[f64; PER_LINK]) -> Option<[f64; PER_LINK]> {
    let j = pseudo_inertia(p);
    // J = U Uᵀ with U upper triangular: the Cholesky factor of J with rows and columns reversed.
    let flip = Matrix4::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let l = (flip * j * flip).cholesky()?.l();
    let u = flip * l * flip;
    let e = u[(3, 3)];
    let r = |a: usize, b: usize| u[(a, b)] / e;
    Some([
        e.ln(),
        r(0, 0).ln(),
        r(1, 1).ln(),
        r(2, 2).ln(),
        r(0, 1),
        r(1, 2),
        r(0, 2),
        r(0, 3),
        r(1, 3),
        r(2, 3),
    ])
}

/// Whether a link's parameters are physically consistent to within `tol` of their size: its
/// pseudo-inertia's smallest eigenvalue is at least −tol × its trace (0 is a body on the edge of
/// the consistent set, a rod or a point mass).
pub fn is_consistent(p: &[f64; PER_LINK], tol: f64) -> bool {
    let j = pseudo_inertia(p);
    // A bounded eigen-solve: an entry that is not finite is not consistent (and never converges).
    if j.iter().any(|v| !v.is_finite()) {
        return false;
    }
    j.try_symmetric_eigen(f64::EPSILON, 10_000).is_some_and(|e| e.eigenvalues.min() >= -tol * j.trace().abs())
}

/// The full set found, and how well it reproduces the fit.
#[derive(Debug, Clone)]
pub struct Consistent {
    /// π: ten per link, then three per drive (armature, viscous, Coulomb).
    pub pi: Vec<f64>,
    /// χ² of P π against β̂ with its standard errors (floored at 1e-9 of each β's scale): the
    /// price of consistency, about the base-parameter count for noisy data of a real leg.
    pub chi2: f64,
    /// The largest |P π − β*| over each base parameter's scale, β* the best consistent β (0
    /// when the nearest set found is stage 1's own).
    pub reproduction: f64,
}

/// π(θ) against a target β, the residual rows weighted, and the distance to the spec's set.
struct Nearest<'a> {
    base: &'a BaseParameters,
    /// The links: θ holds their coordinates, then the drives'.
    links: usize,
    target: Vec<f64>,
    /// Each β row's divisor.
    weight: Vec<f64>,
    prior: &'a [f64],
    scale: Vec<f64>,
    /// The weight of the distance to the spec's set.
    mu: f64,
    rho: f64,
    lambda: Vec<f64>,
    theta: DVector<f64>,
}

impl Nearest<'_> {
    fn pi(&self, theta: &DVector<f64>) -> Vec<f64> {
        let (links, drives) = theta.as_slice().split_at(self.links * PER_LINK);
        links.chunks(PER_LINK).flat_map(parameters).chain(drives.iter().map(|t| t * t)).collect()
    }

    /// (P π − target) over each row's divisor.
    fn constraint(&self, pi: &[f64]) -> Vec<f64> {
        self.base.of(pi).iter().zip(&self.target).zip(&self.weight).map(|((b, t), w)| (b - t) / w).collect()
    }

    fn residuals_at(&self, theta: &DVector<f64>) -> DVector<f64> {
        let pi = self.pi(theta);
        let c = self.constraint(&pi);
        let (root, mu) = (self.rho.sqrt(), self.mu.sqrt());
        let cons = c.iter().zip(&self.lambda).map(|(c, l)| root * (c + l / self.rho));
        let near = pi.iter().zip(self.prior).zip(&self.scale).map(|((p, q), s)| mu * (p - q) / s);
        DVector::from_iterator(c.len() + pi.len(), cons.chain(near))
    }

    /// One Levenberg–Marquardt run. Its budget is bounded: where the best set has a moment
    /// tending to zero the coordinates run off towards −∞ and only creep.
    fn solve(self) -> Self {
        let solver =
            LevenbergMarquardt::new().with_ftol(1e-15).with_xtol(1e-15).with_gtol(1e-15).with_patience(50);
        solver.minimize(self).0
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Nearest<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residuals_at(&self.theta))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        // Central differences: θ enters only through exponentials and products.
        let r0 = self.residuals_at(&self.theta);
        let mut j = DMatrix::zeros(r0.len(), self.theta.len());
        for c in 0..self.theta.len() {
            let h = 1e-7 * self.theta[c].abs().max(1.0);
            let (mut up, mut down) = (self.theta.clone(), self.theta.clone());
            up[c] += h;
            down[c] -= h;
            j.set_column(c, &((self.residuals_at(&up) - self.residuals_at(&down)) / (2.0 * h)));
        }
        Some(j)
    }
}

/// Each link's mass scale M and size ℓ: the spec's mass (at least 1e-3 of the leg's) and the
/// larger of its tip's and centre of mass's distances from its joint (at least 1 cm).
pub fn link_scales(spec: &crate::Spec, prior: &[f64]) -> Vec<(f64, f64)> {
    let total: f64 = spec.links.iter().map(|l| spec.value(&l.mass)).sum();
    let norm = |v: [f64; 3]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    spec.links
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let size = norm(spec.vector(&l.tip)).max(norm(spec.vector(&l.com))).max(0.01);
            (prior[k * PER_LINK].max(1e-3 * total), size)
        })
        .collect()
}

/// Each parameter's natural scale: M for the mass, M ℓ for a first moment, M ℓ² for an inertia;
/// for a drive on link k, its link's M ℓ² for the armature, M ℓ² per second for viscous friction
/// and M ℓ g (g = 9.81 m/s²) for Coulomb friction.
pub fn scales(spec: &crate::Spec, prior: &[f64]) -> Vec<f64> {
    let links = link_scales(spec, prior);
    let inertial = links.iter().flat_map(|&(mass, size)| {
        let [m, h, i] = [mass, mass * size, mass * size * size];
        [m, h, h, h, i, i, i, i, i, i]
    });
    let drives = spec
        .links
        .iter()
        .zip(&links)
        .filter(|(l, _)| l.actuator.is_some())
        .flat_map(|(_, &(m, s))| [m * s * s, m * s * s, 9.81 * m * s]);
    inertial.chain(drives).collect()
}

/// Each base parameter's natural scale: its terms' coefficients times their parameters' scales.
pub fn beta_scales(base: &BaseParameters, spec: &crate::Spec, prior: &[f64]) -> Vec<f64> {
    let scale = scales(spec, prior);
    base.map.iter().map(|terms| terms.iter().map(|&(c, k)| k.abs() * scale[c]).sum::<f64>()).collect()
}

/// The divisors of the χ² of β: the standard errors, floored at 1e-9 of each β's scale (noise-free
/// data have none to speak of).
pub fn chi2_weights(fit: &Fit, beta_scale: &[f64]) -> Vec<f64> {
    fit.std_error.iter().zip(beta_scale).map(|(se, s)| se.max(1e-9 * s)).collect()
}

/// The consistent set nearest `prior` (the spec's π) among those that fit `fit` best. Two
/// stages: the consistent β* closest to β̂ in χ² (with the data's noise β̂ itself may lie
/// outside what a real body can have), then, with P π = β* as the constraint, the set nearest
/// the spec's.
pub fn nearest(
    base: &BaseParameters,
    fit: &Fit,
    prior: &[f64],
    spec: &crate::Spec,
) -> Result<Consistent, Error> {
    let scale = scales(spec, prior);
    let beta_scale = beta_scales(base, spec, prior);
    // Start from the spec's set, nudged inside the consistent cone where it sits on its edge
    // (a thin rod's zero moment).
    let links = spec.links.len();
    let mut theta0 = Vec::with_capacity(prior.len());
    for (k, chunk) in prior[..links * PER_LINK].chunks(PER_LINK).enumerate() {
        let mut p: [f64; PER_LINK] = std::array::from_fn(|i| chunk[i]);
        let mut nudge = 1e-9;
        let t = loop {
            if let Some(t) = coordinates(&p) {
                break t;
            }
            if nudge > 1e-2 {
                return Err(Error::Identification {
                    message: format!("link {}'s spec inertials are not physically consistent", k + 1),
                });
            }
            // A massless link (a URDF's dummy between two joints) is given a little mass too.
            for i in [0, 4, 6, 9] {
                p[i] += nudge * scale[k * PER_LINK + i];
            }
            nudge *= 10.0;
        };
        theta0.extend(t);
    }
    // A drive's parameter is its coordinate squared: started off 0 (where its derivative
    // vanishes) by 1e-3 of its scale.
    for (p, s) in prior.iter().zip(&scale).skip(links * PER_LINK) {
        theta0.push(p.max(1e-3 * s).sqrt());
    }
    let theta0 = DVector::from_vec(theta0);
    // Stage 1: the best consistent fit, the spec's set only breaking ties.
    let weight = chi2_weights(fit, &beta_scale);
    let best = Nearest {
        base,
        links,
        target: fit.beta.clone(),
        weight: weight.clone(),
        prior,
        scale: scale.clone(),
        mu: 1e-8,
        rho: 1.0,
        lambda: vec![0.0; base.count()],
        theta: theta0.clone(),
    }
    .solve()
    .solve();
    let beta_star = base.of(&best.pi(&best.theta));
    // Stage 2: nearest the spec's set with P π = β*, by an augmented Lagrangian, from stage 1's
    // set and from the spec's own. Stage 1's set already meets the constraint, but its
    // unidentifiable parameters go where the fit left them (a link's mass near zero, where the
    // coordinates' exponentials stall the search); from the spec's set they stay home.
    let distance = |pi: &[f64]| -> f64 {
        pi.iter().zip(prior).zip(&scale).map(|((a, b), s)| ((a - b) / s).powi(2)).sum()
    };
    let start = best.pi(&best.theta);
    let mut kept = (distance(&start), start, 0.0);
    for theta in [best.theta.clone(), theta0] {
        let mut problem = Nearest {
            base,
            links,
            target: beta_star.clone(),
            weight: beta_scale.clone(),
            prior,
            scale: scale.clone(),
            mu: 1.0,
            rho: 1e4,
            lambda: vec![0.0; base.count()],
            theta,
        };
        let mut reproduction = f64::INFINITY;
        for _ in 0..20 {
            let before = reproduction;
            problem = problem.solve();
            let pi = problem.pi(&problem.theta);
            let c = problem.constraint(&pi);
            reproduction = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let d = distance(&pi);
            if reproduction <= 1e-12 && d < kept.0 {
                kept = (d, pi, reproduction);
            }
            if reproduction <= 1e-12 {
                break;
            }
            for (l, c) in problem.lambda.iter_mut().zip(&c) {
                *l += problem.rho * c;
            }
            // Slow progress: weigh the constraint more.
            if reproduction > 0.1 * before {
                problem.rho = (problem.rho * 10.0).min(1e12);
            }
        }
    }
    let (_, pi, reproduction) = kept;
    let chi2 = base.of(&pi).iter().zip(&fit.beta).zip(&weight).map(|((b, t), w)| ((b - t) / w).powi(2)).sum();
    Ok(Consistent { pi, chi2, reproduction })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_cholesky_round_trips_and_is_consistent_everywhere() {
        let ic = [[0.02, 0.001, -0.002], [0.001, 0.03, 0.003], [-0.002, 0.003, 0.04]];
        let p = crate::mechanics::regressor::inertial_parameters(1.2, [0.1, -0.02, 0.03], ic);
        let t = coordinates(&p).expect("consistent");
        let back = parameters(&t);
        assert!(p.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-14), "{back:?}");
        // Any coordinates: a positive mass and an inertia about the centre of mass that is
        // positive definite with the triangle inequality.
        let mut rng = crate::rng::Rng::new(7);
        for _ in 0..1000 {
            let t: Vec<f64> = (0..10).map(|_| rng.sym(3.0)).collect();
            let p = parameters(&t);
            let (m, _, ic) = crate::mechanics::regressor::link_inertials(&p);
            assert!(m > 0.0);
            let ev = nalgebra::Matrix3::from_fn(|r, c| ic[r][c]).symmetric_eigenvalues();
            let scale = ev.amax();
            assert!(ev.iter().all(|&e| e > -1e-9 * scale), "{ev:?}");
            let (a, b, c) = (ev[0], ev[1], ev[2]);
            assert!(a + b >= c - 1e-9 * scale && b + c >= a - 1e-9 * scale && a + c >= b - 1e-9 * scale);
        }
    }
}
