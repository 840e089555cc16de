//! The body's motion in the world, and its conversion into a kernel's body input.

use leg_interface::model::Fixed;
use leg_interface::{BodyMotion, Euler321, Quaternion, RotationMatrix};

/// The body's pose and motion at one instant, in the world frame of the kernel's spec (the body
/// frame at identity attitude; z up or down as the spec's gravity says).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The body frame's origin, world components, m.
    pub position: [f64; 3],
    /// Body → world: `v_world = rotation · v_body` (rows are the world axes in body components).
    pub rotation: [[f64; 3]; 3],
    /// The origin's velocity, world components, m/s.
    pub velocity: [f64; 3],
    /// The origin's acceleration, world components, m/s² (zero for a body at rest: gravity is
    /// not an acceleration here, the kernels add it through the attitude).
    pub acceleration: [f64; 3],
    /// Angular velocity ω0, body components, rad/s.
    pub omega: [f64; 3],
    /// Angular acceleration α0, body components, rad/s².
    pub alpha: [f64; 3],
}

impl Default for Pose {
    /// At rest at the world's origin, level: the pose of a fixed base.
    fn default() -> Self {
        Pose {
            position: [0.0; 3],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            velocity: [0.0; 3],
            acceleration: [0.0; 3],
            omega: [0.0; 3],
            alpha: [0.0; 3],
        }
    }
}

impl Pose {
    /// `v` (body components) in world components.
    pub fn to_world(&self, v: &[f64; 3]) -> [f64; 3] {
        self.rotation.map(|row| dot(&row, v))
    }

    /// `v` (world components) in body components.
    pub fn to_body(&self, v: &[f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        [0, 1, 2].map(|c| r[0][c] * v[0] + r[1][c] * v[1] + r[2][c] * v[2])
    }

    /// Whether every entry is finite and the rotation is one (orthonormal within 1e-9, det +1).
    pub fn valid(&self) -> bool {
        let finite = [self.position, self.velocity, self.acceleration, self.omega, self.alpha]
            .iter()
            .chain(&self.rotation)
            .flatten()
            .all(|v| v.is_finite());
        let r = &self.rotation;
        let orthonormal = (0..3).all(|i| {
            (0..3).all(|j| {
                let d: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                (d - if i == j { 1.0 } else { 0.0 }).abs() <= 1e-9
            })
        });
        let det = dot(&r[0], &cross(&r[1], &r[2]));
        finite && orthonormal && det > 0.0
    }
}

/// The body's motion over time: prescribed, not simulated (the leg on a walking vehicle whose
/// body follows its own plan).
pub trait BodyPath {
    /// The pose at time `t`, s.
    fn pose(&self, t: f64) -> Pose;
}

impl BodyPath for Pose {
    /// A body that stays where it is (its velocity must then be zero to be consistent).
    fn pose(&self, _: f64) -> Pose {
        *self
    }
}

/// A body moving at a constant world velocity from `start`, its attitude constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steady {
    /// The pose at t = 0 (its velocity is the one kept; acceleration and rates are ignored).
    pub start: Pose,
}

impl BodyPath for Steady {
    fn pose(&self, t: f64) -> Pose {
        let s = &self.start;
        Pose {
            position: [0, 1, 2].map(|i| s.position[i] + s.velocity[i] * t),
            acceleration: [0.0; 3],
            omega: [0.0; 3],
            alpha: [0.0; 3],
            ..*s
        }
    }
}

/// Why a pose cannot be a kernel's body input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseError {
    /// A fixed-base kernel's body is the world: only [`Pose::default`] fits it.
    FixedBaseMoves,
    /// An entry is not finite, or the rotation is not one.
    Invalid,
}

impl core::fmt::Display for PoseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PoseError::FixedBaseMoves => {
                "a fixed-base kernel's base is the world: its path must be the default pose (at rest at the origin, level)"
            }
            PoseError::Invalid => "the pose has a non-finite entry or its rotation is not a rotation",
        })
    }
}

/// A kernel's body input made from a pose: the moving-base forms with Euler angles, a quaternion
/// or a rotation matrix, and [`Fixed`]. (The `down` form carries no heading, and the ground's
/// friction needs one: it is not simulated.)
pub trait FromPose: Sized {
    /// The input for `pose`.
    fn from_pose(pose: &Pose) -> Result<Self, PoseError>;
}

impl FromPose for Fixed {
    fn from_pose(pose: &Pose) -> Result<Self, PoseError> {
        if *pose == Pose::default() { Ok(Fixed) } else { Err(PoseError::FixedBaseMoves) }
    }
}

fn motion<A>(pose: &Pose, attitude: A) -> Result<BodyMotion<f64, A>, PoseError> {
    if !pose.valid() {
        return Err(PoseError::Invalid);
    }
    Ok(BodyMotion {
        attitude,
        omega0: pose.omega,
        alpha0: pose.alpha,
        r0dd: pose.to_body(&pose.acceleration),
    })
}

impl FromPose for BodyMotion<f64, RotationMatrix<f64>> {
    fn from_pose(pose: &Pose) -> Result<Self, PoseError> {
        motion(pose, RotationMatrix(pose.rotation))
    }
}

impl FromPose for BodyMotion<f64, Euler321<f64>> {
    /// Body → world is Rz(ψ) Ry(θ) Rx(φ) (docs/spec.md, "Conventions").
    fn from_pose(pose: &Pose) -> Result<Self, PoseError> {
        let r = &pose.rotation;
        // θ from atan2, not asin(−r₃₁): asin loses digits near ±π/2, where its slope grows without bound.
        let theta = (-r[2][0]).atan2(r[0][0].hypot(r[1][0]));
        let (phi, psi) = (r[2][1].atan2(r[2][2]), r[1][0].atan2(r[0][0]));
        motion(pose, Euler321([phi, theta, psi]))
    }
}

impl FromPose for BodyMotion<f64, Quaternion<f64>> {
    /// Shepperd's method: the largest of the four squares first, so no division is by a small
    /// number; w ≥ 0.
    fn from_pose(pose: &Pose) -> Result<Self, PoseError> {
        let r = &pose.rotation;
        let (tr, a, b, c) = (r[0][0] + r[1][1] + r[2][2], r[0][0], r[1][1], r[2][2]);
        let [w, x, y, z] = if tr >= a.max(b).max(c) {
            let s = 2.0 * (1.0 + tr).sqrt();
            [s / 4.0, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s]
        } else if a >= b && a >= c {
            let s = 2.0 * (1.0 + a - b - c).sqrt();
            [(r[2][1] - r[1][2]) / s, s / 4.0, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s]
        } else if b >= c {
            let s = 2.0 * (1.0 + b - a - c).sqrt();
            [(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, s / 4.0, (r[1][2] + r[2][1]) / s]
        } else {
            let s = 2.0 * (1.0 + c - a - b).sqrt();
            [(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, s / 4.0]
        };
        let q = if w < 0.0 { Quaternion { w: -w, x: -x, y: -y, z: -z } } else { Quaternion { w, x, y, z } };
        motion(pose, q)
    }
}

pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
