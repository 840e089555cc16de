//! The typed inputs of generated kernels. Each argument of a kernel function is one of these
//! (or a plain `[T; N]` of joint accelerations or torques, never two of those in one call), so
//! no two arguments can be swapped and still compile.
//!
//! Their layouts are C's (`repr(C)` structs, `repr(transparent)` newtypes over arrays), so
//! firmware can share them with C code and DMA buffers.
//!
//! Every kernel module re-exports the ones it takes and names its own instances:
//! `leg::JointState<T>` is `JointState<T, DOF>`, `leg::Body<T>` is `BodyMotion<T, leg::Attitude<T>>`
//! with the attitude form the spec declares.

use crate::Scalar;

/// A leg's joint state: the angles `q` (rad) and rates `qd` (rad/s), shoulder first.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct JointState<T, const N: usize> {
    /// Joint angles, rad.
    pub q: [T; N],
    /// Joint rates, rad/s.
    pub qd: [T; N],
}

impl<T: Copy + Default, const N: usize> Default for JointState<T, N> {
    fn default() -> Self {
        JointState { q: [T::default(); N], qd: [T::default(); N] }
    }
}

/// The body's attitude and motion, for moving-base kernels; `A` is the attitude form the
/// kernel takes ([`Euler321`], [`Quaternion`], [`RotationMatrix`] or [`Down`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct BodyMotion<T, A> {
    /// The body's attitude.
    pub attitude: A,
    /// Angular velocity ω0, body components, rad/s.
    pub omega0: [T; 3],
    /// Angular acceleration α0 = dω0/dt, body components, rad/s².
    pub alpha0: [T; 3],
    /// Inertial acceleration of the body frame's origin R̈0, body components, m/s² (zero for a
    /// body at rest on the ground, which feels gravity through its attitude).
    pub r0dd: [T; 3],
}

impl<T: Scalar, A> BodyMotion<T, A> {
    /// A body at rest in `attitude`.
    pub fn at_rest(attitude: A) -> Self {
        let z = [T::from_f64(0.0); 3];
        BodyMotion { attitude, omega0: z, alpha0: z, r0dd: z }
    }
}

/// Euler 3-2-1 angles [φ, θ, ψ] of eq 11 (roll, pitch, yaw), rad: the world → body rotation is
/// A01 = Rx(φ) Ry(θ) Rz(ψ) with passive rotations, so body → world is Rz(ψ) Ry(θ) Rx(φ).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct Euler321<T>(pub [T; 3]);

/// A unit quaternion: the body's orientation in the world (body → world components), Hamilton
/// convention, as Eigen, ROS and nalgebra store it. The kernel does not normalise it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct Quaternion<T> {
    /// The scalar part.
    pub w: T,
    /// The vector part, x.
    pub x: T,
    /// The vector part, y.
    pub y: T,
    /// The vector part, z.
    pub z: T,
}

impl<T: Scalar> Quaternion<T> {
    /// The identity: the body frame aligned with the world.
    pub fn identity() -> Self {
        let (zero, one) = (T::from_f64(0.0), T::from_f64(1.0));
        Quaternion { w: one, x: zero, y: zero, z: zero }
    }
}

/// A rotation matrix: the body's orientation in the world, mapping body components to world
/// components (its columns are the body's axes in the world; rows here).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct RotationMatrix<T>(pub [[T; 3]; 3]);

impl<T: Scalar> RotationMatrix<T> {
    /// The identity.
    pub fn identity() -> Self {
        let (z, o) = (T::from_f64(0.0), T::from_f64(1.0));
        RotationMatrix([[o, z, z], [z, o, z], [z, z, o]])
    }
}

/// The direction of gravity as a unit vector in body components: all a kernel needs of the
/// attitude for its dynamics (an accelerometer at rest gives minus it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct Down<T>(pub [T; 3]);

/// The ground force on the foot tip, body components, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct GroundForce<T>(pub [T; 3]);

/// The ground force on the foot tip in the foot (last link's) frame, N: the paper's F_G, as a
/// force sensor in the foot measures it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct GroundForceFoot<T>(pub [T; 3]);

/// The Euler angles' rates [φ̇, θ̇, ψ̇], rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct EulerRates<T>(pub [T; 3]);

/// The Euler angles' accelerations [φ̈, θ̈, ψ̈], rad/s².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(transparent)]
pub struct EulerAccelerations<T>(pub [T; 3]);

/// A vehicle's floating base (Pinocchio's free-flyer joint): its attitude, and its body-frame
/// spatial velocity [v, ω].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct FreeFlyer<T> {
    /// The body's orientation in the world, body → world.
    pub attitude: Quaternion<T>,
    /// v: the body frame origin's velocity, body components, m/s.
    pub v: [T; 3],
    /// ω: the body's angular velocity, body components, rad/s.
    pub omega: [T; 3],
}

impl<T: Scalar> FreeFlyer<T> {
    /// A base at rest in `attitude`.
    pub fn at_rest(attitude: Quaternion<T>) -> Self {
        let z = [T::from_f64(0.0); 3];
        FreeFlyer { attitude, v: z, omega: z }
    }
}

/// A vehicle's base acceleration: the time derivative [v̇, ω̇] of the body-frame spatial
/// velocity (the origin's classical acceleration is v̇ + ω × v).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct BaseAcceleration<T> {
    /// v̇, body components, m/s².
    pub v_dot: [T; 3],
    /// ω̇, body components, rad/s².
    pub omega_dot: [T; 3],
}

/// The ground's force on each of a vehicle's F foot tips, world components, N: row k is leg k's
/// (legs in declared order).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Contacts<T, const F: usize>(pub [[T; 3]; F]);

impl<T: Copy + Default, const F: usize> Default for Contacts<T, F> {
    fn default() -> Self {
        Contacts([[T::default(); 3]; F])
    }
}

/// Which of a vehicle's F feet are held on the ground: entry k is 1 where leg k's foot is held
/// and 0 where it is free (exactly 0 or 1: the constrained dynamics blends otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Stance<T, const F: usize>(pub [T; F]);

impl<T: Copy + Default, const F: usize> Default for Stance<T, F> {
    /// Every entry `T::default()` (zero: every foot free).
    fn default() -> Self {
        Stance([T::default(); F])
    }
}

impl<T: Scalar, const F: usize> Stance<T, F> {
    /// Every foot held.
    pub fn all() -> Self {
        Stance([T::from_f64(1.0); F])
    }

    /// The feet of `held` held, the others free.
    pub fn of(held: [bool; F]) -> Self {
        Stance(held.map(|h| T::from_f64(if h { 1.0 } else { 0.0 })))
    }
}
