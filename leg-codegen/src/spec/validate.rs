//! The physics a spec must obey, as rules on numbers: each returns the sentence that says what
//! is wrong, and [`super::read`] attaches it to the line and column of the offending entry.

/// The largest magnitudes a spec's quantities may have, SI units. They bound what a kernel's
/// constants can reach (the derivation multiplies masses, lengths and inertias), so that every
/// kernel fits f32; each is orders of magnitude beyond any leg or arm.
pub mod limits {
    /// A length or position (shoulder, origins, tips, centres of mass), m.
    pub const LENGTH: f64 = 1e3;
    /// A link's mass, kg.
    pub const MASS: f64 = 1e6;
    /// An entry of an inertia tensor, kg·m².
    pub const INERTIA: f64 = 1e12;
    /// Gravity, m/s² (a hundred times the Earth's).
    pub const GRAVITY: f64 = 1e3;
    /// A spring's stiffness (N·m/rad) or damping (N·m·s/rad); friction (N·m·s/rad, N·m) and a
    /// torque constant (N·m/A).
    pub const GAIN: f64 = 1e12;
    /// A joint limit or a spring's rest angle, rad; a friction law's ε, rad/s.
    pub const ANGLE: f64 = 1e6;
    /// A gear ratio's magnitude (the reflected inertia N² I_rotor stays within f32).
    pub const GEAR: f64 = 1e3;
    /// Joints (links) in a chain: a derived 12-joint kernel takes about 1.3 s and 0.4 GB to
    /// generate, and the cost grows with the square of the joint count.
    pub const JOINTS: usize = 12;
}

/// A quantity's magnitude must not exceed `max` (one of [`limits`]). NaN passes: it stands
/// for a value already reported as unreadable, which needs no second error.
pub fn within(v: f64, max: f64) -> bool {
    v.is_nan() || v.abs() <= max
}

/// The eigenvalues of a symmetric 3×3 matrix, ascending (the trigonometric method).
pub(crate) fn symmetric_eigenvalues(a: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let mut e = if p1 == 0.0 {
        [a[0][0], a[1][1], a[2][2]]
    } else {
        let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (a[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let big = q + 2.0 * p * phi.cos();
        let small = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [big, 3.0 * q - big - small, small]
    };
    e.sort_by(f64::total_cmp);
    e
}

/// What is wrong with an inertia tensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InertiaViolation {
    /// I_ij ≠ I_ji.
    Asymmetric {
        /// Row and column (1-based) of the upper entry.
        at: (usize, usize),
        /// The two entries.
        values: (f64, f64),
    },
    /// A negative principal moment.
    Negative {
        /// The principal moments, ascending.
        moments: [f64; 3],
    },
    /// The largest principal moment exceeds the sum of the others.
    Triangle {
        /// The principal moments, ascending.
        moments: [f64; 3],
    },
}

impl InertiaViolation {
    /// The size of the violation, kg·m²: how far the tensor is from a rigid body's.
    pub fn size(&self) -> f64 {
        match *self {
            InertiaViolation::Asymmetric { values: (a, b), .. } => (a - b).abs(),
            InertiaViolation::Negative { moments } => -moments[0],
            InertiaViolation::Triangle { moments: [a, b, c] } => c - a - b,
        }
    }

    /// The rule broken, in a few words.
    pub fn rule(&self) -> &'static str {
        match self {
            InertiaViolation::Asymmetric { .. } => "symmetry",
            InertiaViolation::Negative { .. } => "positive semi-definiteness",
            InertiaViolation::Triangle { .. } => "the triangle inequality",
        }
    }
}

impl std::fmt::Display for InertiaViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            InertiaViolation::Asymmetric { at: (i, j), values: (a, b) } => {
                write!(f, "is not symmetric: I{i}{j} = {a} but I{j}{i} = {b}")
            }
            InertiaViolation::Negative { moments: [l1, l2, l3] } => {
                write!(
                    f,
                    "is not positive semi-definite: its principal moments are {l1:e}, {l2:e}, {l3:e} kg·m²"
                )
            }
            InertiaViolation::Triangle { moments: [l1, l2, l3] } => write!(
                f,
                "violates the triangle inequality: the principal moment {l3:e} exceeds the sum of the others, {l1:e} + {l2:e}, by {:e} kg·m² (no rigid body has such an inertia)",
                l3 - l1 - l2
            ),
        }
    }
}

/// The size below which no link of a robot is, m: the length that, with a link's mass, sets
/// the smallest scale its inertia is judged on.
pub const SMALLEST_LINK: f64 = 0.01;

/// The scale an inertia's violations are judged against: its largest entry, or the link's
/// mass times the larger of its centre of mass's distance and [`SMALLEST_LINK`], squared,
/// whichever is larger. Round-off (1e-20 in a tensor that is zero, 1e-22 beside moments of
/// 1e-6) is a fraction of it far below 1e-12; a real violation is not.
pub fn inertia_scale(m: &[[f64; 3]; 3], mass: f64, com: [f64; 3]) -> f64 {
    let largest = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let reach = com.iter().map(|c| c * c).sum::<f64>().sqrt().max(SMALLEST_LINK);
    largest.max(mass.abs() * reach * reach).max(f64::MIN_POSITIVE)
}

/// An inertia tensor must be symmetric, positive semi-definite, and its principal moments must
/// satisfy the triangle inequality (no moment exceeds the sum of the other two), each to 1e-12
/// of [`inertia_scale`]. NaN entries (already reported as unreadable) pass.
pub fn inertia(m: [[f64; 3]; 3], mass: f64, com: [f64; 3]) -> Result<(), InertiaViolation> {
    if m.iter().flatten().chain(&com).chain([&mass]).any(|v| v.is_nan()) {
        return Ok(());
    }
    let tol = 1e-12 * inertia_scale(&m, mass, com);
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if (m[i][j] - m[j][i]).abs() > tol {
            return Err(InertiaViolation::Asymmetric { at: (i + 1, j + 1), values: (m[i][j], m[j][i]) });
        }
    }
    let moments = symmetric_eigenvalues(m);
    let [l1, l2, l3] = moments;
    if l1 < -tol {
        return Err(InertiaViolation::Negative { moments });
    }
    if l3 > l1 + l2 + tol {
        return Err(InertiaViolation::Triangle { moments });
    }
    Ok(())
}

/// The physically consistent inertia nearest `m` (in the Frobenius norm): the same principal
/// axes, the principal moments projected onto the cone of the triangle inequality (which
/// implies that none is negative). `m` is symmetrised first.
pub fn nearest_consistent(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let sym: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| 0.5 * (m[i][j] + m[j][i])));
    let (l, v) = jacobi(sym);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let dist = |a: [f64; 3]| ((a[0] - l[0]).powi(2) + (a[1] - l[1]).powi(2) + (a[2] - l[2]).powi(2)).sqrt();
    let largest = l.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let feasible = |x: &[f64; 3]| (0..3).all(|i| x[i] <= x[(i + 1) % 3] + x[(i + 2) % 3] + 1e-15 * largest);
    // The cone's faces (λi = λj + λk), its edges (the rays (0, 1, 1) and its turns) and apex.
    let mut candidates = vec![l, [0.0; 3]];
    for i in 0..3 {
        let mut n = [-1.0 / 3f64.sqrt(); 3];
        n[i] = 1.0 / 3f64.sqrt();
        let k = dot(n, l);
        candidates.push(std::array::from_fn(|j| l[j] - k * n[j]));
        let mut ray = [1.0 / 2f64.sqrt(); 3];
        ray[i] = 0.0;
        let k = dot(ray, l).max(0.0);
        candidates.push(ray.map(|r| r * k));
    }
    let best =
        candidates.into_iter().filter(feasible).min_by(|a, b| dist(*a).total_cmp(&dist(*b))).unwrap_or(l);
    // V diag(λ) Vᵀ, the eigenvectors as V's columns.
    let r: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| v[i][k] * best[k] * v[j][k]).sum()));
    std::array::from_fn(|i| std::array::from_fn(|j| 0.5 * (r[i][j] + r[j][i])))
}

/// The eigenvalues and eigenvectors (columns) of a symmetric 3×3 matrix, by cyclic Jacobi
/// rotations (at most 64 sweeps; it converges in a handful).
fn jacobi(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..64 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if !(off > 1e-300 && off > f64::EPSILON * 1e-3 * diag) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            // A ← Jᵀ A J, V ← V J for the rotation J in the (p, q) plane.
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            a[p] = std::array::from_fn(|k| c * rp[k] - s * rq[k]);
            a[q] = std::array::from_fn(|k| s * rp[k] + c * rq[k]);
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// A_{i,i-1}(0) must be a proper rotation: orthonormal rows, determinant +1.
/// On failure, the orthonormality error and the determinant.
pub fn rotation(m: [[f64; 3]; 3]) -> Result<(), (f64, f64)> {
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
            worst = worst.max((dot - f64::from(u8::from(i == j))).abs());
        }
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if worst > 1e-9 || (det - 1.0).abs() > 1e-9 {
        return Err((worst, det));
    }
    Ok(())
}

/// A joint axis must be a unit vector.
/// On failure, its length.
pub fn unit_axis(a: [f64; 3]) -> Result<(), f64> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if (n - 1.0).abs() > 1e-12 {
        return Err(n);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_tensor() {
        // diag(1, 2, 3) turned by 30° about z.
        let (s, c) = (0.5f64, 0.75f64.sqrt());
        let m = [
            [c * c + 2.0 * s * s, (1.0 - 2.0) * c * s, 0.0],
            [(1.0 - 2.0) * c * s, s * s + 2.0 * c * c, 0.0],
            [0.0, 0.0, 3.0],
        ];
        let e = symmetric_eigenvalues(m);
        assert!(e.iter().zip([1.0, 2.0, 3.0]).all(|(a, b)| (a - b).abs() < 1e-14), "{e:?}");
        assert!(inertia(m, 1.0, [0.0; 3]).is_ok());
        assert!(inertia([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]], 1.0, [0.0; 3]).is_err());
    }

    #[test]
    fn round_off_passes_and_real_violations_are_repaired() {
        // iCub's l_ankle_2: a zero tensor with one entry of round-off, on a 0.27 kg link.
        let icub = [[0.0, 0.0, 1.35525e-20], [0.0, 0.0, 0.0], [1.35525e-20, 0.0, 0.0]];
        assert!(inertia(icub, 0.2675, [0.008, 0.0, 0.0553]).is_ok());
        // HyQ's foot: every entry 1e-6, a rank-one tensor: moments 0, 0, 3e-6.
        let hyq = [[1e-6; 3]; 3];
        let v = inertia(hyq, 1e-6, [0.0; 3]).unwrap_err();
        assert!(matches!(v, InertiaViolation::Triangle { .. }) && (v.size() - 3e-6).abs() < 1e-12, "{v}");
        let fixed = nearest_consistent(hyq);
        assert!(inertia(fixed, 1e-6, [0.0; 3]).is_ok(), "{fixed:?}");
        // The nearest consistent tensor of moments (0, 0, 3): (1, 1, 2), on the same axes.
        let e =
            symmetric_eigenvalues(nearest_consistent([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 3.0]]));
        assert!(e.iter().zip([1.0, 1.0, 2.0]).all(|(a, b)| (a - b).abs() < 1e-12), "{e:?}");
        // A consistent tensor is its own nearest.
        let ok = [[2.0, 0.1, 0.0], [0.1, 3.0, 0.0], [0.0, 0.0, 4.0]];
        let same = nearest_consistent(ok);
        assert!(ok.iter().flatten().zip(same.iter().flatten()).all(|(a, b)| (a - b).abs() < 1e-14));
    }
}
