//! A compliant ground: a plane that pushes the foot tip out along its normal (a spring and a
//! damper, never pulling) and resists sliding with regularised Coulomb friction.

use crate::pose::dot;

/// A flat compliant ground, world components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// A point of the ground's surface, m.
    pub point: [f64; 3],
    /// The surface's unit normal, pointing out of the ground (up: against gravity).
    pub normal: [f64; 3],
    /// Normal stiffness, N/m.
    pub stiffness: f64,
    /// Normal damping, N·s/m.
    pub damping: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// The sliding speed at which friction reaches tanh(1) ≈ 76% of μ F_n, m/s: friction is
    /// μ F_n tanh(|v_t| / slip) against the sliding velocity, smooth through zero (so that a
    /// fixed step can integrate it).
    pub slip: f64,
}

/// Why a ground cannot be simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GroundError {
    /// The normal is not a unit vector (within 1e-9).
    Normal,
    /// A stiffness, damping or friction coefficient is negative or not finite, or the slip
    /// speed is not positive.
    Coefficient,
}

impl core::fmt::Display for GroundError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            GroundError::Normal => "the ground's normal must be a unit vector",
            GroundError::Coefficient => {
                "the ground's stiffness, damping and friction must be finite and ≥ 0, its slip speed > 0"
            }
        })
    }
}

impl Ground {
    /// A level ground whose surface holds `point`, its normal `normal`, with `stiffness` and
    /// `damping`, friction μ and slip speed 1 mm/s.
    pub fn new(point: [f64; 3], normal: [f64; 3], stiffness: f64, damping: f64, friction: f64) -> Ground {
        Ground { point, normal, stiffness, damping, friction, slip: 1e-3 }
    }

    /// Whether the ground is one.
    pub fn check(&self) -> Result<(), GroundError> {
        let n = &self.normal;
        if !(n.iter().all(|v| v.is_finite()) && (dot(n, n) - 1.0).abs() <= 1e-9) {
            return Err(GroundError::Normal);
        }
        let nonnegative = |v: f64| v.is_finite() && v >= 0.0;
        let ok = nonnegative(self.stiffness)
            && nonnegative(self.damping)
            && nonnegative(self.friction)
            && self.slip.is_finite()
            && self.slip > 0.0
            && self.point.iter().all(|v| v.is_finite());
        if ok { Ok(()) } else { Err(GroundError::Coefficient) }
    }

    /// How far `p` is below the surface, m (negative above it).
    pub fn penetration(&self, p: &[f64; 3]) -> f64 {
        dot(&self.normal, &[0, 1, 2].map(|i| self.point[i] - p[i]))
    }

    /// The force of the ground on a foot tip at `p` moving at `v` (world components): zero above
    /// the surface; below it, k δ − c δ̇ along the normal (never pulling) and friction
    /// −μ F_n tanh(|v_t| / slip) v_t / |v_t| along the surface.
    pub fn force(&self, p: &[f64; 3], v: &[f64; 3]) -> [f64; 3] {
        let depth = self.penetration(p);
        if depth <= 0.0 {
            return [0.0; 3];
        }
        let n = &self.normal;
        let vn = dot(n, v);
        let normal = (self.stiffness * depth - self.damping * vn).max(0.0);
        let vt = [0, 1, 2].map(|i| v[i] - vn * n[i]);
        let speed = dot(&vt, &vt).sqrt();
        // tanh(s / slip) / s → 1 / slip as s → 0: the friction is linear in v_t there.
        let per_speed =
            if speed > 1e-12 * self.slip { (speed / self.slip).tanh() / speed } else { 1.0 / self.slip };
        [0, 1, 2].map(|i| normal * n[i] - self.friction * normal * per_speed * vt[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ground() -> Ground {
        Ground { slip: 0.01, ..Ground::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 1e4, 100.0, 0.7) }
    }

    #[test]
    fn the_ground_pushes_never_pulls_and_friction_opposes_sliding_within_the_cone() {
        let g = ground();
        assert_eq!(g.force(&[0.0, 0.0, 0.01], &[0.3, 0.0, -1.0]), [0.0; 3], "above the surface");
        // 1 mm in, at rest: k δ along the normal.
        assert_eq!(g.force(&[0.0, 0.0, -1e-3], &[0.0; 3]), [0.0, 0.0, 10.0]);
        // Leaving fast: the damper would pull; the ground lets go instead.
        assert_eq!(g.force(&[0.0, 0.0, -1e-3], &[0.0, 0.0, 1.0]), [0.0; 3]);
        let mut seed = 3u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let (p, v) = ([next(), next(), -0.01 * next().abs()], [next(), next(), next()]);
            let f = g.force(&p, &v);
            let (fn_, ft) = (f[2], [f[0], f[1]]);
            let tangential = ft[0].hypot(ft[1]);
            assert!(fn_ >= 0.0, "never pulling: {f:?}");
            assert!(tangential <= g.friction * fn_ * (1.0 + 1e-12), "inside the friction cone: {f:?}");
            // Against the sliding velocity: F_t · v_t ≤ 0, parallel to it.
            assert!(ft[0] * v[0] + ft[1] * v[1] <= 0.0, "friction does work against sliding: {f:?} at {v:?}");
            assert!((ft[0] * v[1] - ft[1] * v[0]).abs() <= 1e-9 * tangential.max(1.0), "along v_t");
        }
    }

    #[test]
    fn invalid_grounds_are_refused() {
        assert_eq!(Ground { normal: [0.0, 0.0, 2.0], ..ground() }.check(), Err(GroundError::Normal));
        assert_eq!(Ground { friction: -0.1, ..ground() }.check(), Err(GroundError::Coefficient));
        assert_eq!(Ground { slip: 0.0, ..ground() }.check(), Err(GroundError::Coefficient));
        assert_eq!(Ground { stiffness: f64::NAN, ..ground() }.check(), Err(GroundError::Coefficient));
        assert_eq!(ground().check(), Ok(()));
    }
}
