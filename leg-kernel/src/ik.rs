//! Closed-form inverse kinematics of the paper's leg (eq 43, with `atan2` for its bare tan⁻¹).
//!
//! Only the branch logic is written here: which knee, which azimuth, whether the target can be
//! reached. Every formula (`ik_azimuth`, `ik_wrist`, `ik_hip`, `ik_reach`) is generated from
//! `specs/wright1999.yaml`. Failure is an answer, never a NaN: an unreachable target or
//! orientation comes back as an [`IkError`] that says which and by how much.
//!
//! ```
//! use leg_kernel::ik::{self, Baked, Branch, FootOrientation};
//! use leg_kernel::wright1999 as leg;
//! let target: [f64; 3] = [0.05, 0.25, 0.45]; // from the shoulder: forward, right, down (m)
//! let s = ik::solve(&Baked, &target, FootOrientation::Angle(1.2), Branch::default(), 0.0).unwrap();
//! let x = leg::foot_position(&s.q);
//! assert!((0..3).all(|i| (x[i] - target[i]).abs() < 1e-12));
//! assert!((leg::foot_angle(&s.q) - 1.2).abs() < 1e-12);
//! ```
//!
//! Ranges: q1, q2, q4 in (−π, π]; q3 in [0, π] for [`Knee::Positive`] and [−π, 0] for
//! [`Knee::Negative`].

use crate::finite;
use crate::{Euler321, Scalar, wright1999, wright1999_runtime};

/// The generated formulas the inverse kinematics needs, from a baked or a runtime kernel.
pub trait Formulas<T: Scalar> {
    /// [r_xy, q1 forward, q1 reversed] (`ik_azimuth`).
    fn azimuth(&self, target: &[T; 3]) -> [T; 3];
    /// [L2 + L3, |L2 − L3|] (`ik_reach`).
    fn reach(&self) -> [T; 2];
    /// [ρ1, ρ2, cos q3, sin² q3] (`ik_wrist`).
    fn wrist(&self, target: &[T; 3], foot_angle: T, reach: T) -> [T; 4];
    /// q2 (`ik_hip`).
    fn hip(&self, wrist: &[T; 2], knee: &[T; 2]) -> T;
    /// X_d from an inertial foothold and the body's pose (`ik_target`, eq 40).
    fn target(&self, foothold: &[T; 3], body_position: &[T; 3], attitude: &Euler321<T>) -> [T; 3];
}

/// The baked kernel [`wright1999`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Baked;

impl<T: Scalar> Formulas<T> for Baked {
    fn azimuth(&self, target: &[T; 3]) -> [T; 3] {
        use wright1999 as k;
        k::ik_azimuth(&k::Target(*target))
    }
    fn reach(&self) -> [T; 2] {
        wright1999::ik_reach()
    }
    fn wrist(&self, target: &[T; 3], foot_angle: T, reach: T) -> [T; 4] {
        use wright1999 as k;
        k::ik_wrist(&k::Target(*target), &k::TargetFootAngle(foot_angle), &k::SignedReach(reach))
    }
    fn hip(&self, wrist: &[T; 2], knee: &[T; 2]) -> T {
        use wright1999 as k;
        k::ik_hip(&k::Wrist(*wrist), &k::KneeSolution(*knee))
    }
    fn target(&self, foothold: &[T; 3], body_position: &[T; 3], attitude: &Euler321<T>) -> [T; 3] {
        use wright1999 as k;
        k::ik_target(attitude, &k::Foothold(*foothold), &k::BodyPosition(*body_position))
    }
}

/// The runtime kernel [`wright1999_runtime`], with these link parameters.
impl<T: Scalar> Formulas<T> for wright1999_runtime::Params<T> {
    fn azimuth(&self, target: &[T; 3]) -> [T; 3] {
        use wright1999_runtime as k;
        k::ik_azimuth(self, &k::Target(*target))
    }
    fn reach(&self) -> [T; 2] {
        wright1999_runtime::ik_reach(self)
    }
    fn wrist(&self, target: &[T; 3], foot_angle: T, reach: T) -> [T; 4] {
        use wright1999_runtime as k;
        k::ik_wrist(self, &k::Target(*target), &k::TargetFootAngle(foot_angle), &k::SignedReach(reach))
    }
    fn hip(&self, wrist: &[T; 2], knee: &[T; 2]) -> T {
        use wright1999_runtime as k;
        k::ik_hip(self, &k::Wrist(*wrist), &k::KneeSolution(*knee))
    }
    fn target(&self, foothold: &[T; 3], body_position: &[T; 3], attitude: &Euler321<T>) -> [T; 3] {
        use wright1999_runtime as k;
        k::ik_target(self, attitude, &k::Foothold(*foothold), &k::BodyPosition(*body_position))
    }
}

/// The sign of the knee angle q3: the two solutions of the planar hip–knee pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Knee {
    /// q3 in [0, π] (the default).
    #[default]
    Positive,
    /// q3 in [−π, 0].
    Negative,
}

/// The azimuth solution: q1, with the leg reaching towards the target, or q1 + π with the reach
/// reversed (the leg folded back over the yaw axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reach {
    /// q1 = atan2(−X_d1, X_d2): the target lies along +e12 (the default).
    #[default]
    Forward,
    /// q1 + π: the target lies along −e12.
    Reversed,
}

/// Which of the (up to) four solutions to return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Branch {
    /// The knee solution.
    pub knee: Knee,
    /// The azimuth solution.
    pub reach: Reach,
}

impl Branch {
    /// All four branches.
    pub const ALL: [Branch; 4] = [
        Branch { knee: Knee::Positive, reach: Reach::Forward },
        Branch { knee: Knee::Negative, reach: Reach::Forward },
        Branch { knee: Knee::Positive, reach: Reach::Reversed },
        Branch { knee: Knee::Negative, reach: Reach::Reversed },
    ];
}

/// The foot's orientation to reach: its global angle q2 + q3 + q4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FootOrientation<T> {
    /// The angle itself, rad.
    Angle(T),
    /// The paper's n_d3 = cos(q2 + q3 + q4), with the sign of the angle (a cosine alone does
    /// not give it).
    Cosine {
        /// cos(q2 + q3 + q4), in [−1, 1].
        n_d3: T,
        /// Whether the angle is positive (in [0, π]) rather than negative.
        positive: bool,
    },
}

/// Where q1 came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Azimuth {
    /// From the target.
    FromTarget,
    /// The target is on the yaw axis, where the azimuth is undefined: q1 is the caller's hint
    /// (plus π for [`Reach::Reversed`]).
    FromHint,
}

/// A solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<T> {
    /// The joint angles.
    pub q: [T; 4],
    /// Where q1 came from.
    pub azimuth: Azimuth,
    /// The branch this solution belongs to.
    pub branch: Branch,
}

/// Why a target cannot be reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkError<T> {
    /// The ankle would have to be farther than L2 + L3 from the hip, by `excess` metres.
    BeyondReach {
        /// How far beyond, m.
        excess: T,
    },
    /// The ankle would have to be closer than |L2 − L3| to the hip, by `deficit` metres.
    InsideMinimumReach {
        /// How far inside, m.
        deficit: T,
    },
    /// `n_d3` is not a cosine (|n_d3| > 1).
    UnreachableOrientation {
        /// The value given.
        n_d3: T,
    },
    /// An input is NaN or infinite.
    NotFinite,
}

/// The solution of one branch for target `target` (foot tip from the shoulder, body
/// components) and foot orientation `foot`, with the formulas of kernel `k` ([`Baked`], or a
/// runtime kernel's `Params`). `q1_hint` is used when the target is on the yaw axis (pass the
/// previous q1).
pub fn solve<T: Scalar + PartialOrd>(
    k: &impl Formulas<T>,
    target: &[T; 3],
    foot: FootOrientation<T>,
    branch: Branch,
    q1_hint: T,
) -> Result<Solution<T>, IkError<T>> {
    let zero = T::from_f64(0.0);
    let one = T::from_f64(1.0);
    let angle = match foot {
        FootOrientation::Angle(a) => a,
        FootOrientation::Cosine { n_d3, positive } => {
            if !finite(n_d3) {
                return Err(IkError::NotFinite);
            }
            if n_d3 > one || n_d3 < -one {
                return Err(IkError::UnreachableOrientation { n_d3 });
            }
            let a = n_d3.acos();
            if positive { a } else { -a }
        }
    };
    if !target.iter().chain([&angle, &q1_hint]).all(|&x| finite(x)) {
        return Err(IkError::NotFinite);
    }

    let [r_xy, q1_forward, q1_reversed] = k.azimuth(target);
    let [max_reach, min_reach] = k.reach();
    // Below a few ulps of the leg's size the target is on the yaw axis and atan2 would return
    // the angle of rounding noise.
    let on_axis = r_xy <= T::from_f64(16.0 * T::EPSILON) * (max_reach + one);
    let pi = T::from_f64(core::f64::consts::PI);
    let (q1, azimuth) = match (on_axis, branch.reach) {
        (false, Reach::Forward) => (q1_forward, Azimuth::FromTarget),
        (false, Reach::Reversed) => (q1_reversed, Azimuth::FromTarget),
        (true, Reach::Forward) => (q1_hint, Azimuth::FromHint),
        (true, Reach::Reversed) => (wrap(q1_hint + pi), Azimuth::FromHint),
    };
    let reach = match branch.reach {
        Reach::Forward => r_xy,
        Reach::Reversed => -r_xy,
    };

    let [rho_1, rho_2, c3, sin2] = k.wrist(target, angle, reach);
    // sin² q3 a few ulps below 0 is rounding at the workspace boundary (the stretched or folded
    // knee): clamp it. Farther out the ankle is outside the annulus the thigh and shank reach.
    let slack = T::from_f64(64.0 * T::EPSILON);
    let sin2 = if sin2 < zero {
        if sin2 < -slack {
            let d = (rho_1 * rho_1 + rho_2 * rho_2).sqrt();
            return Err(if c3 > zero {
                IkError::BeyondReach { excess: d - max_reach }
            } else {
                IkError::InsideMinimumReach { deficit: min_reach - d }
            });
        }
        zero
    } else {
        sin2
    };
    // At the boundary cos q3 may exceed ±1 by the same rounding.
    let c3 = if c3 > one {
        one
    } else if c3 < -one {
        -one
    } else {
        c3
    };
    let s3_abs = sin2.sqrt();
    let s3 = match branch.knee {
        Knee::Positive => s3_abs,
        Knee::Negative => -s3_abs,
    };
    let wrist = [rho_1, rho_2];
    let knee = [c3, s3];
    let q2 = k.hip(&wrist, &knee);
    let q3 = s3.atan2(c3);
    let q4 = wrap(angle - q2 - q3);
    if !(finite(q1) && finite(q2) && finite(q3) && finite(q4)) {
        return Err(IkError::NotFinite);
    }
    Ok(Solution { q: [q1, q2, q3, q4], azimuth, branch })
}

/// The branches a request allows: a knee or a reach the caller fixes, or any (`None`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Allowed {
    /// The knee solution, if the caller needs one.
    pub knee: Option<Knee>,
    /// The azimuth solution, if the caller needs one.
    pub reach: Option<Reach>,
}

impl Allowed {
    /// Any branch.
    pub const ANY: Allowed = Allowed { knee: None, reach: None };

    /// Exactly `branch`.
    pub fn only(branch: Branch) -> Allowed {
        Allowed { knee: Some(branch.knee), reach: Some(branch.reach) }
    }

    /// Whether `branch` is allowed.
    pub fn allows(self, branch: Branch) -> bool {
        self.knee.is_none_or(|k| k == branch.knee) && self.reach.is_none_or(|r| r == branch.reach)
    }
}

/// No allowed branch reaches the target: each branch tried, with why it missed (a branch the
/// request did not allow is `None`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unreachable<T> {
    /// In the order of [`Branch::ALL`].
    pub tried: [Option<(Branch, IkError<T>)>; 4],
}

impl<T: Scalar + PartialOrd> Unreachable<T> {
    /// The nearest miss: the allowed branch whose error is smallest in metres (an orientation or
    /// non-finite error is the same for every branch).
    pub fn nearest(&self) -> Option<(Branch, IkError<T>)> {
        let miss = |e: &IkError<T>| match *e {
            IkError::BeyondReach { excess } => excess,
            IkError::InsideMinimumReach { deficit } => deficit,
            IkError::UnreachableOrientation { .. } | IkError::NotFinite => T::from_f64(f64::INFINITY),
        };
        self.tried.iter().flatten().copied().fold(None, |best, (b, e)| match best {
            Some((_, be)) if miss(&be) <= miss(&e) => best,
            _ => Some((b, e)),
        })
    }
}

/// A solution on any allowed branch, so that a reachable target is never reported
/// unreachable: the default branch ([`Branch::default`]) if it is allowed and reaches, else of
/// the allowed branches that reach the one nearest `q_prev` (the previous joint angles, each
/// difference wrapped into (−π, π]). `q_prev[0]` is also the hint for a target on the yaw
/// axis. Fails only when no allowed branch reaches, listing each.
pub fn solve_reachable<T: Scalar + PartialOrd>(
    k: &impl Formulas<T>,
    target: &[T; 3],
    foot: FootOrientation<T>,
    allowed: Allowed,
    q_prev: &[T; 4],
) -> Result<Solution<T>, Unreachable<T>> {
    let mut tried = [None; 4];
    let mut best: Option<(T, Solution<T>)> = None;
    for (slot, &branch) in tried.iter_mut().zip(&Branch::ALL) {
        if !allowed.allows(branch) {
            continue;
        }
        match solve(k, target, foot, branch, q_prev[0]) {
            Ok(s) if branch == Branch::default() => return Ok(s),
            Ok(s) => {
                let d = distance(&s.q, q_prev);
                if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                    best = Some((d, s));
                }
            }
            Err(e) => *slot = Some((branch, e)),
        }
    }
    match best {
        Some((_, s)) => Ok(s),
        None => Err(Unreachable { tried }),
    }
}

/// Inverse kinematics from a foothold in the world (eqs 40–43): the foot tip at `foothold`
/// (R_d, inertial components, m) with the body's centre of mass at `body_position` (R0,
/// inertial, m) and attitude `attitude`; X_d = A01 (R_d − R0) − X0 is the target in body
/// components, then [`solve_reachable`].
pub fn solve_foothold<T: Scalar + PartialOrd>(
    k: &impl Formulas<T>,
    foothold: &[T; 3],
    body_position: &[T; 3],
    attitude: &Euler321<T>,
    foot: FootOrientation<T>,
    allowed: Allowed,
    q_prev: &[T; 4],
) -> Result<Solution<T>, Unreachable<T>> {
    solve_reachable(k, &k.target(foothold, body_position, attitude), foot, allowed, q_prev)
}

/// The joint-space distance² of two sets of angles, each difference wrapped into (−π, π].
fn distance<T: Scalar>(a: &[T; 4], b: &[T; 4]) -> T {
    a.iter().zip(b).fold(T::from_f64(0.0), |acc, (&x, &y)| {
        let d = wrap(x - y);
        acc + d * d
    })
}

/// All four branches at once, for planners; an entry is the branch's error when it has none.
pub fn solve_all<T: Scalar + PartialOrd>(
    k: &impl Formulas<T>,
    target: &[T; 3],
    foot: FootOrientation<T>,
    q1_hint: T,
) -> [Result<Solution<T>, IkError<T>>; 4] {
    Branch::ALL.map(|b| solve(k, target, foot, b, q1_hint))
}

/// Whether every joint angle of `q` lies within joint limits such as the spec's
/// ([`wright1999::JOINT_LIMITS`]); filter [`solve_all`]'s solutions with it.
pub fn within_limits<T: Scalar + PartialOrd>(q: &[T; 4], limits: &[[f64; 2]; 4]) -> bool {
    q.iter().zip(limits).all(|(&a, l)| a >= T::from_f64(l[0]) && a <= T::from_f64(l[1]))
}

/// An angle wrapped into (−π, π].
fn wrap<T: Scalar>(a: T) -> T {
    let (s, c) = a.sin_cos();
    s.atan2(c)
}
