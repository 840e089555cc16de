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
    /// A spring's stiffness (N·m/rad) or damping (N·m·s/rad).
    pub const GAIN: f64 = 1e12;
    /// A joint limit or a spring's rest angle, rad.
    pub const ANGLE: f64 = 1e6;
    /// Joints (links) in a chain: a derived 12-joint kernel takes about 1.3 s and 0.4 GB to
    /// generate, and the cost grows with the square of the joint count.
    pub const JOINTS: usize = 12;
}

/// A quantity's magnitude must not exceed `max` (one of [`limits`]).
pub fn magnitude(v: f64, max: f64, unit: &str) -> Result<(), String> {
    if v.abs() > max {
        return Err(format!(
            "{v:e} {unit} is beyond the largest magnitude a spec may hold, {max:e} {unit} (docs/contract.md, \"Limits\"): check the units"
        ));
    }
    Ok(())
}

/// The eigenvalues of a symmetric 3×3 matrix, ascending (the trigonometric method).
pub fn symmetric_eigenvalues(a: [[f64; 3]; 3]) -> [f64; 3] {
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

/// An inertia tensor must be symmetric, positive semi-definite, and its principal moments must
/// satisfy the triangle inequality (no moment exceeds the sum of the other two). NaN entries
/// (already reported as unreadable) pass.
pub fn inertia(m: [[f64; 3]; 3]) -> Result<(), String> {
    if m.iter().flatten().any(|v| v.is_nan()) {
        return Ok(());
    }
    let scale = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if (m[i][j] - m[j][i]).abs() > tol {
            let (a, b) = (m[i][j], m[j][i]);
            return Err(format!("is not symmetric: I{}{} = {a} but I{}{} = {b}", i + 1, j + 1, j + 1, i + 1));
        }
    }
    let [l1, l2, l3] = symmetric_eigenvalues(m);
    if l1 < -tol {
        return Err(format!(
            "is not positive semi-definite: its principal moments are {l1:e}, {l2:e}, {l3:e} kg·m²"
        ));
    }
    if l3 > l1 + l2 + tol {
        return Err(format!(
            "violates the triangle inequality: the principal moment {l3:e} exceeds the sum of the others, {l1:e} + {l2:e} (no rigid body has such an inertia)"
        ));
    }
    Ok(())
}

/// A_{i,i-1}(0) must be a proper rotation: orthonormal rows, determinant +1.
pub fn rotation(m: [[f64; 3]; 3]) -> Result<(), String> {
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
        return Err(format!(
            "is not a rotation matrix (orthonormality error {worst:.3e}, determinant {det})"
        ));
    }
    Ok(())
}

/// A joint axis must be a unit vector.
pub fn unit_axis(a: [f64; 3]) -> Result<(), String> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if (n - 1.0).abs() > 1e-12 {
        return Err(format!("must be a unit vector, its length is {n}"));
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
        assert!(inertia(m).is_ok());
        assert!(inertia([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]).is_err());
    }
}
