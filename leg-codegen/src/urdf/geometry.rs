//! Rigid transforms in plain arrays: what merging a URDF's fixed joints needs, without pulling
//! a linear-algebra crate into build scripts.

/// A 3-vector.
pub type V3 = [f64; 3];
/// A 3×3 matrix, rows.
pub type M3 = [[f64; 3]; 3];

/// The identity matrix.
pub const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A frame's pose in another: its axes (columns of `rotation`) and origin, in that frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The frame's axes as columns, in the other frame.
    pub rotation: M3,
    /// The frame's origin, in the other frame.
    pub position: V3,
}

impl Pose {
    /// The frame itself.
    pub const IDENTITY: Pose = Pose { rotation: IDENTITY, position: [0.0; 3] };

    /// URDF's `<origin xyz rpy>`: turned by Rz(yaw)·Ry(pitch)·Rx(roll), then moved by xyz.
    pub fn from_xyz_rpy(xyz: V3, rpy: V3) -> Pose {
        Pose { rotation: crate::spec::rpy_matrix(rpy), position: xyz }
    }

    /// This pose followed by `inner`, a pose given in this pose's frame.
    pub fn then(&self, inner: &Pose) -> Pose {
        Pose {
            rotation: mul(&self.rotation, &inner.rotation),
            position: add(self.position, apply(&self.rotation, inner.position)),
        }
    }

    /// A point given in this frame, in the outer frame.
    pub fn point(&self, p: V3) -> V3 {
        add(self.position, apply(&self.rotation, p))
    }
}

/// A B
pub fn mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Aᵀ
pub fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// A v
pub fn apply(a: &M3, v: V3) -> V3 {
    std::array::from_fn(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

/// a + b
pub fn add(a: V3, b: V3) -> V3 {
    std::array::from_fn(|i| a[i] + b[i])
}

/// k a
pub fn scale(k: f64, a: V3) -> V3 {
    a.map(|x| k * x)
}

/// The rotation by `angle` about the unit vector `axis` (Rodrigues), its axes as columns.
pub fn axis_angle(axis: V3, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

/// The roll, pitch and yaw whose `Rz(yaw)·Ry(pitch)·Rx(roll)` is `r` (a proper rotation). At
/// pitch ±π/2 only roll ∓ yaw is determined: roll is taken as 0 there.
pub fn rpy(r: &M3) -> V3 {
    let pitch = (-r[2][0]).clamp(-1.0, 1.0).asin();
    if r[2][0].abs() < 1.0 - 1e-12 {
        [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
    } else {
        // cos(pitch) = 0: r = [[0, -sin(y - r s), ..]]; with roll 0 the yaw is read off row 0..1.
        [0.0, pitch, (-r[0][1]).atan2(r[1][1])]
    }
}

/// The inertia about the centre of mass of two or more bodies' inertias (each about its own
/// centre of mass at `c`, in one frame), by the parallel-axis theorem; with the total mass and
/// centre of mass.
pub fn merge(parts: &[(f64, V3, M3)]) -> (f64, V3, M3) {
    // Parts with neither mass nor inertia add nothing; one part alone is itself, exactly (the
    // sums below would round its centre of mass).
    let parts: Vec<&(f64, V3, M3)> =
        parts.iter().filter(|(m, _, i)| *m != 0.0 || i.iter().flatten().any(|v| *v != 0.0)).collect();
    if let [only] = parts.as_slice() {
        return **only;
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let com = if mass > 0.0 {
        scale(1.0 / mass, parts.iter().fold([0.0; 3], |acc, (m, c, _)| add(acc, scale(*m, *c))))
    } else {
        [0.0; 3]
    };
    let mut inertia = [[0.0; 3]; 3];
    for &&(m, c, i) in &parts {
        let d: V3 = std::array::from_fn(|k| c[k] - com[k]);
        let dd: f64 = d.iter().map(|x| x * x).sum();
        for r in 0..3 {
            for s in 0..3 {
                let delta = if r == s { 1.0 } else { 0.0 };
                inertia[r][s] += i[r][s] + m * (dd * delta - d[r] * d[s]);
            }
        }
    }
    (mass, com, inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips_and_poses_compose() {
        for rpy0 in [[0.3, -0.7, 2.1], [2.61799387799, 0.0, 0.0], [0.0, -std::f64::consts::FRAC_PI_2, 1.0]] {
            let m = crate::spec::rpy_matrix(rpy0);
            let back = crate::spec::rpy_matrix(rpy(&m));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((m[i][j] - back[i][j]).abs() < 1e-15, "{rpy0:?}");
                }
            }
        }
        let a = Pose::from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let b = Pose::from_xyz_rpy([1.0, 0.0, 0.0], [0.0; 3]);
        let p = a.then(&b).point([0.0; 3]);
        assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn parallel_axes() {
        // Two point masses of 1 kg at ±1 m on x: 2 kg at 0, I_yy = I_zz = 2.
        let (m, c, i) =
            merge(&[(1.0, [1.0, 0.0, 0.0], [[0.0; 3]; 3]), (1.0, [-1.0, 0.0, 0.0], [[0.0; 3]; 3])]);
        assert_eq!((m, c), (2.0, [0.0; 3]));
        assert_eq!(i, [[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]);
    }
}
