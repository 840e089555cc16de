//! The declared kernel interface: the standard outputs, their typed arguments and shapes.
//!
//! One table ([`STANDARD`]) says, for every standard output, its name, what it is (with its
//! equation), the arguments it takes and the shape it returns. The emitter writes signatures
//! from it, `check` and `eval` read it, the numeric reference answers by it, and the tests and
//! benchmarks call kernels through it. A signature is a function of the output, the joint count
//! and the spec's declared base (fixed, or moving with an attitude form) only: what the
//! simplifier keeps or drops never changes it.

use crate::formula::Shape;
use crate::spec::{Attitude, Base};

/// A group of kernel inputs: the IR's inputs are entries of these.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InputGroup {
    /// Joint angles q.
    Q,
    /// Joint rates q̇.
    Qd,
    /// Joint accelerations q̈.
    Qdd,
    /// Joint torques τ (input of forward dynamics).
    Tau,
    /// The body's attitude, in the kernel's form (Euler angles, quaternion, matrix or down).
    Attitude,
    /// Euler-angle rates (Euler attitude only).
    EulerD,
    /// Euler-angle accelerations (Euler attitude only).
    EulerDd,
    /// Body angular velocity ω0, body components.
    Omega0,
    /// Body angular acceleration α0, body components.
    Alpha0,
    /// Inertial acceleration of the body frame's origin R̈0, body components.
    R0dd,
    /// Ground force on the foot tip, body components.
    Fg,
    /// Ground force on the foot tip, foot-frame components (the paper's F_G).
    FgFoot,
    /// A vehicle's body velocity v: the body frame origin's velocity, body components
    /// (Pinocchio's free-flyer: the linear part of the body-frame spatial velocity).
    V0,
    /// A vehicle's v̇: the time derivative of v (body components; the origin's classical
    /// acceleration is v̇ + ω × v).
    V0d,
    /// A vehicle's contact force on the tip of leg `k`'s foot (legs in declared order), world
    /// components.
    Contact(u8),
    /// Whether leg `k`'s foot is held (1) or free (0), for contact-constrained dynamics.
    Stance(u8),
    /// An input the spec declares, by index into `Spec::inputs`.
    Declared(u16),
}

impl InputGroup {
    /// The built-in groups, in argument order.
    pub const BUILT_IN: [InputGroup; 12] = [
        InputGroup::Q,
        InputGroup::Qd,
        InputGroup::Qdd,
        InputGroup::Tau,
        InputGroup::Attitude,
        InputGroup::EulerD,
        InputGroup::EulerDd,
        InputGroup::Omega0,
        InputGroup::Alpha0,
        InputGroup::R0dd,
        InputGroup::Fg,
        InputGroup::FgFoot,
    ];

    /// Whether the group has one entry per joint.
    pub fn per_joint(self) -> bool {
        matches!(self, InputGroup::Q | InputGroup::Qd | InputGroup::Qdd | InputGroup::Tau)
    }

    /// Whether the kernel has this group at all (Euler rates need Euler angles; a fixed base has
    /// no body inputs).
    pub fn exists(self, base: Base) -> bool {
        match self {
            InputGroup::Attitude | InputGroup::Omega0 | InputGroup::Alpha0 | InputGroup::R0dd => {
                matches!(base, Base::Moving(_))
            }
            InputGroup::EulerD | InputGroup::EulerDd => base == Base::Moving(Attitude::Euler321),
            _ => true,
        }
    }
}

/// What an input of a kernel's graph stands for: the IR stores these keys without knowing
/// them; the interface, the lowering and the evaluators give them their meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InputKey {
    /// Entry `index` of an input group.
    State(InputGroup, u8),
    /// A link parameter (runtime-parameter kernels), by index into the spec's parameters.
    Param(u32),
}

/// The group whose entries are the time derivatives of `group`'s on `base` (q → q̇ → q̈,
/// Euler angles → rates → accelerations, ω0 → α0); `None` where the rate is not an input.
pub fn rate(group: InputGroup, base: Base) -> Option<InputGroup> {
    match group {
        InputGroup::Q => Some(InputGroup::Qd),
        InputGroup::Qd => Some(InputGroup::Qdd),
        InputGroup::Attitude if base == Base::Moving(Attitude::Euler321) => Some(InputGroup::EulerD),
        InputGroup::EulerD => Some(InputGroup::EulerDd),
        InputGroup::Omega0 => Some(InputGroup::Alpha0),
        _ => None,
    }
}

/// The name of a built-in group as a formula vector and a JSON field; `None` for a declared
/// input (named by its declaration) and for the attitude of a fixed base.
pub fn group_name(group: InputGroup, base: Base) -> Option<&'static str> {
    Some(match group {
        InputGroup::Q => "q",
        InputGroup::Qd => "qd",
        InputGroup::Qdd => "qdd",
        InputGroup::Tau => "tau",
        InputGroup::Attitude => match base {
            Base::Moving(Attitude::Euler321) => "euler",
            Base::Moving(Attitude::Quaternion) => "quaternion",
            Base::Moving(Attitude::RotationMatrix) => "rotation",
            Base::Moving(Attitude::Down) => "down",
            Base::Fixed => return None,
        },
        InputGroup::EulerD => "euler_d",
        InputGroup::EulerDd => "euler_dd",
        InputGroup::Omega0 => "omega0",
        InputGroup::Alpha0 => "alpha0",
        InputGroup::R0dd => "r0dd",
        InputGroup::Fg => "fg",
        InputGroup::FgFoot => "fg_foot",
        InputGroup::V0 => "v0",
        InputGroup::V0d => "v0d",
        // Numbered by their leg (`contact1_1`, `stance1`).
        InputGroup::Contact(_) | InputGroup::Stance(_) | InputGroup::Declared(_) => return None,
    })
}

/// The number of entries of a built-in group for `n` joints.
pub fn group_len(group: InputGroup, n: usize, base: Base) -> usize {
    match (group, base) {
        (g, _) if g.per_joint() => n,
        (InputGroup::Attitude, Base::Moving(Attitude::Quaternion)) => 4,
        (InputGroup::Attitude, Base::Moving(Attitude::RotationMatrix)) => 9,
        (InputGroup::Stance(_), _) => 1,
        _ => 3,
    }
}

/// The names of a built-in group's entries, as formulas and the generated code know them.
pub fn entry_names(group: InputGroup, n: usize, base: Base) -> Vec<String> {
    let fixed = |names: &[&str]| names.iter().map(|s| s.to_string()).collect();
    match (group, base) {
        (InputGroup::Attitude, Base::Moving(Attitude::Euler321)) => fixed(&["phi", "theta", "psi"]),
        (InputGroup::Attitude, Base::Moving(Attitude::Quaternion)) => {
            fixed(&["quat_w", "quat_x", "quat_y", "quat_z"])
        }
        (InputGroup::Attitude, Base::Moving(Attitude::RotationMatrix)) => {
            (1..=3).flat_map(|r| (1..=3).map(move |c| format!("rot_{r}{c}"))).collect()
        }
        (InputGroup::Contact(k), _) => (1..=3).map(|i| format!("contact{}_{i}", k + 1)).collect(),
        (InputGroup::Stance(k), _) => vec![format!("stance{}", k + 1)],
        (InputGroup::EulerD, _) => fixed(&["phi_d", "theta_d", "psi_d"]),
        (InputGroup::EulerDd, _) => fixed(&["phi_dd", "theta_dd", "psi_dd"]),
        (g, _) if g.per_joint() => {
            let name = group_name(g, base).unwrap_or_default();
            (1..=n).map(|i| format!("{name}{i}")).collect()
        }
        (g, _) => {
            let name = group_name(g, base).unwrap_or_default();
            (1..=group_len(g, n, base)).map(|i| format!("{name}_{i}")).collect()
        }
    }
}

/// What a built-in group is, with its unit, for generated docs and the JSON documentation.
pub fn group_doc(group: InputGroup, base: Base) -> &'static str {
    match group {
        InputGroup::Q => "joint angles q, rad",
        InputGroup::Qd => "joint rates q̇, rad/s",
        InputGroup::Qdd => "joint accelerations q̈, rad/s²",
        InputGroup::Tau => "joint torques τ, N·m",
        InputGroup::Attitude => match base {
            Base::Moving(Attitude::Euler321) => "body Euler angles [φ, θ, ψ] of eq 11 (3-2-1), rad",
            Base::Moving(Attitude::Quaternion) => {
                "body orientation as a unit quaternion (w, x, y, z), body → world"
            }
            Base::Moving(Attitude::RotationMatrix) => {
                "body orientation as a rotation matrix, body → world components (rows)"
            }
            Base::Moving(Attitude::Down) => "the direction of gravity, a unit vector in body components",
            Base::Fixed => "",
        },
        InputGroup::EulerD => "Euler-angle rates [φ̇, θ̇, ψ̇], rad/s",
        InputGroup::EulerDd => "Euler-angle accelerations [φ̈, θ̈, ψ̈], rad/s²",
        InputGroup::Omega0 => "body angular velocity ω0, body components, rad/s",
        InputGroup::Alpha0 => "body angular acceleration α0, body components, rad/s²",
        InputGroup::R0dd => "inertial acceleration of the body frame's origin R̈0, body components, m/s²",
        InputGroup::Fg => "ground force on the foot tip, body components, N",
        InputGroup::FgFoot => "ground force on the foot tip F_G, foot-frame components (e41, e42, e43), N",
        InputGroup::V0 => "body velocity v: the body frame origin's velocity, body components, m/s",
        InputGroup::V0d => "v̇, the time derivative of the body velocity v (body components), m/s²",
        InputGroup::Contact(_) => "the ground's force on the foot tip, world components, N",
        InputGroup::Stance(_) => {
            "1 where the foot is held on the ground, 0 where it is free (exactly 0 or 1)"
        }
        InputGroup::Declared(_) => "",
    }
}

/// One argument of a generated function: a typed value that carries one or more input groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Arg {
    /// `q: &[T; N]`: the joint angles alone.
    Positions,
    /// `state: &JointState<T>`: the joint angles and rates.
    State,
    /// `qdd: &[T; N]`: the joint accelerations.
    Accelerations,
    /// `tau: &[T; N]`: the joint torques.
    Torques,
    /// `attitude: &Attitude<T>`: the body's attitude, in the kernel's form.
    Attitude,
    /// `body: &Body<T>`: the body's attitude and motion.
    Body,
    /// `force: &GroundForce<T>`: the ground force on the foot tip, body components.
    GroundForce,
    /// `force: &GroundForceFoot<T>`: the same force in foot-frame components.
    GroundForceFoot,
    /// `rates: &EulerRates<T>`.
    EulerRates,
    /// `accelerations: &EulerAccelerations<T>`.
    EulerAccelerations,
    /// A spec-declared input, by index into `Spec::inputs` (its own generated newtype).
    Declared(u16),
    /// `base: &FreeFlyer<T>`: a vehicle's attitude and body-frame velocity [v, ω].
    FreeFlyer,
    /// `base_acceleration: &BaseAcceleration<T>`: a vehicle's [v̇, ω̇].
    BaseAcceleration,
    /// `contacts: &Contacts<T>`: the ground's force on each of a vehicle's feet (their count).
    Contacts(u8),
    /// `stance: &Stance<T>`: which of a vehicle's feet (their count) are held.
    Stance(u8),
}

impl Arg {
    /// The input groups the argument carries, in the order of its fields.
    pub fn groups(self) -> Vec<InputGroup> {
        match self {
            Arg::Positions => vec![InputGroup::Q],
            Arg::State => vec![InputGroup::Q, InputGroup::Qd],
            Arg::Accelerations => vec![InputGroup::Qdd],
            Arg::Torques => vec![InputGroup::Tau],
            Arg::Attitude => vec![InputGroup::Attitude],
            Arg::Body => vec![InputGroup::Attitude, InputGroup::Omega0, InputGroup::Alpha0, InputGroup::R0dd],
            Arg::GroundForce => vec![InputGroup::Fg],
            Arg::GroundForceFoot => vec![InputGroup::FgFoot],
            Arg::EulerRates => vec![InputGroup::EulerD],
            Arg::EulerAccelerations => vec![InputGroup::EulerDd],
            Arg::Declared(i) => vec![InputGroup::Declared(i)],
            Arg::FreeFlyer => vec![InputGroup::Attitude, InputGroup::V0, InputGroup::Omega0],
            Arg::BaseAcceleration => vec![InputGroup::V0d, InputGroup::Alpha0],
            Arg::Contacts(feet) => (0..feet).map(InputGroup::Contact).collect(),
            Arg::Stance(feet) => (0..feet).map(InputGroup::Stance).collect(),
        }
    }

    /// The parameter's name in generated code (a declared input is named by its declaration).
    pub fn param(self) -> &'static str {
        match self {
            Arg::Positions => "q",
            Arg::State => "state",
            Arg::Accelerations => "qdd",
            Arg::Torques => "tau",
            Arg::Attitude => "attitude",
            Arg::Body => "body",
            Arg::GroundForce | Arg::GroundForceFoot => "force",
            Arg::EulerRates => "rates",
            Arg::EulerAccelerations => "accelerations",
            Arg::Declared(_) => "",
            Arg::FreeFlyer => "base",
            Arg::BaseAcceleration => "base_acceleration",
            Arg::Contacts(_) => "contacts",
            Arg::Stance(_) => "stance",
        }
    }

    /// The C writer's struct for the argument (`PREFIX_<this>_f64_t`), or `None` for the
    /// joint arrays (`const double q[N]`) and a declared input (its struct is named after it).
    pub fn c_struct(self) -> Option<&'static str> {
        match self {
            Arg::Positions | Arg::Accelerations | Arg::Torques | Arg::Declared(_) => None,
            Arg::State => Some("joint_state"),
            Arg::Attitude => Some("attitude"),
            Arg::Body => Some("body"),
            Arg::GroundForce => Some("ground_force"),
            Arg::GroundForceFoot => Some("ground_force_foot"),
            Arg::EulerRates => Some("euler_rates"),
            Arg::EulerAccelerations => Some("euler_accelerations"),
            Arg::FreeFlyer => Some("free_flyer"),
            Arg::BaseAcceleration => Some("base_acceleration"),
            Arg::Contacts(_) => Some("contacts"),
            Arg::Stance(_) => Some("stance"),
        }
    }

    /// The argument's Rust type, with `joints` for the joint count (a declared input's type is
    /// its own newtype, named after the input).
    pub fn rust_type(self, joints: &str) -> String {
        match self {
            Arg::Positions | Arg::Accelerations | Arg::Torques => format!("&[T; {joints}]"),
            Arg::State => "&JointState<T>".into(),
            Arg::Attitude => "&Attitude<T>".into(),
            Arg::Body => "&Body<T>".into(),
            Arg::GroundForce => "&GroundForce<T>".into(),
            Arg::GroundForceFoot => "&GroundForceFoot<T>".into(),
            Arg::EulerRates => "&EulerRates<T>".into(),
            Arg::EulerAccelerations => "&EulerAccelerations<T>".into(),
            Arg::Declared(_) => "&Input<T>".into(),
            Arg::FreeFlyer => "&FreeFlyer<T>".into(),
            Arg::BaseAcceleration => "&BaseAcceleration<T>".into(),
            Arg::Contacts(_) => "&Contacts<T>".into(),
            Arg::Stance(_) => "&Stance<T>".into(),
        }
    }

    /// The arguments a function reading `groups` takes, in argument order: the smallest typed
    /// values that carry them (q alone, or the joint state when rates are read; the attitude
    /// alone, or the whole body motion when ω0, α0 or R̈0 are read). Used for spec outputs
    /// outside the standard table, from the names their formulas mention.
    pub fn covering(groups: &[InputGroup]) -> Vec<Arg> {
        let has = |g: InputGroup| groups.contains(&g);
        let mut args = Vec::new();
        if has(InputGroup::Qd) {
            args.push(Arg::State);
        } else if has(InputGroup::Q) {
            args.push(Arg::Positions);
        }
        if has(InputGroup::Qdd) {
            args.push(Arg::Accelerations);
        }
        if has(InputGroup::Tau) {
            args.push(Arg::Torques);
        }
        if has(InputGroup::Omega0) || has(InputGroup::Alpha0) || has(InputGroup::R0dd) {
            args.push(Arg::Body);
        } else if has(InputGroup::Attitude) {
            args.push(Arg::Attitude);
        }
        if has(InputGroup::Fg) {
            args.push(Arg::GroundForce);
        }
        if has(InputGroup::FgFoot) {
            args.push(Arg::GroundForceFoot);
        }
        if has(InputGroup::EulerD) {
            args.push(Arg::EulerRates);
        }
        if has(InputGroup::EulerDd) {
            args.push(Arg::EulerAccelerations);
        }
        let mut declared: Vec<u16> = groups
            .iter()
            .filter_map(|g| if let InputGroup::Declared(i) = g { Some(*i) } else { None })
            .collect();
        declared.sort_unstable();
        declared.dedup();
        args.extend(declared.into_iter().map(Arg::Declared));
        args
    }
}

/// The shape of a standard output as a function of the joint count n.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShapeRule {
    /// n entries.
    Joints,
    /// 3 entries.
    Three,
    /// n × n.
    JointsByJoints,
    /// n × 3.
    JointsByThree,
    /// n × 6: one row of [force, moment] per joint.
    JointsBySix,
    /// n × 12: a derivative by the body's motion and the ground force, three columns each.
    JointsByTwelve,
    /// n × 10n: the inertial-parameter regressor, ten columns per link.
    JointsByParameters,
    /// n × b: the base regressor, b the kernel's `BASE_PARAMETERS` (the chain's structure
    /// fixes it, not the parameters' values).
    JointsByBaseParameters,
    /// 3 × n.
    ThreeByJoints,
    /// 3 × 3.
    ThreeByThree,
    /// n(n + 1)/2 entries: the products q̇a q̇b, a ≤ b.
    Products,
    /// n × n(n + 1)/2.
    JointsByProducts,
    /// A vehicle's 6 + n generalized coordinates.
    Coordinates,
    /// (6 + n) × (6 + n).
    CoordinatesSquared,
    /// 3 per foot × (6 + n) (the foot count is the vehicle's).
    FeetByCoordinates,
    /// 3 per foot.
    Feet,
    /// 6 × (6 + n).
    SixByCoordinates,
    /// 6 + n, then 3 per foot.
    CoordinatesAndFeet,
}

impl ShapeRule {
    /// The Rust type of the result, with `n` for the joint count and `p` for n(n + 1)/2.
    pub fn rust_type(self) -> &'static str {
        match self {
            ShapeRule::Joints => "[T; N]",
            ShapeRule::Three => "[T; 3]",
            ShapeRule::JointsByJoints => "[[T; N]; N]",
            ShapeRule::JointsByThree => "[[T; 3]; N]",
            ShapeRule::JointsBySix => "[[T; 6]; N]",
            ShapeRule::JointsByTwelve => "[[T; 12]; N]",
            ShapeRule::JointsByParameters => "[[T; 10N]; N]",
            ShapeRule::JointsByBaseParameters => "[[T; BASE_PARAMETERS]; N]",
            ShapeRule::ThreeByJoints => "[[T; N]; 3]",
            ShapeRule::ThreeByThree => "[[T; 3]; 3]",
            ShapeRule::Products => "[T; N(N+1)/2]",
            ShapeRule::JointsByProducts => "[[T; N(N+1)/2]; N]",
            ShapeRule::Coordinates => "[T; 6+N]",
            ShapeRule::CoordinatesSquared => "[[T; 6+N]; 6+N]",
            ShapeRule::FeetByCoordinates => "[[T; 6+N]; 3F]",
            ShapeRule::Feet => "[T; 3F]",
            ShapeRule::SixByCoordinates => "[[T; 6+N]; 6]",
            ShapeRule::CoordinatesAndFeet => "[T; 6+N+3F]",
        }
    }

    /// The shape for n joints; `None` for the base regressor, whose width the derivation finds,
    /// and for a vehicle's per-foot shapes, which the vehicle's foot count gives.
    pub fn shape(self, n: usize) -> Option<Shape> {
        let p = n * (n + 1) / 2;
        Some(match self {
            ShapeRule::Joints => Shape::Vector(n),
            ShapeRule::Three => Shape::Vector(3),
            ShapeRule::JointsByJoints => Shape::Matrix(n, n),
            ShapeRule::JointsByThree => Shape::Matrix(n, 3),
            ShapeRule::JointsBySix => Shape::Matrix(n, 6),
            ShapeRule::JointsByTwelve => Shape::Matrix(n, 12),
            ShapeRule::JointsByParameters => Shape::Matrix(n, 10 * n),
            ShapeRule::JointsByBaseParameters => return None,
            ShapeRule::ThreeByJoints => Shape::Matrix(3, n),
            ShapeRule::ThreeByThree => Shape::Matrix(3, 3),
            ShapeRule::Products => Shape::Vector(p),
            ShapeRule::JointsByProducts => Shape::Matrix(n, p),
            ShapeRule::Coordinates => Shape::Vector(6 + n),
            ShapeRule::CoordinatesSquared => Shape::Matrix(6 + n, 6 + n),
            ShapeRule::SixByCoordinates => Shape::Matrix(6, 6 + n),
            ShapeRule::FeetByCoordinates | ShapeRule::Feet | ShapeRule::CoordinatesAndFeet => return None,
        })
    }
}

/// The physical unit of an output's entries, as powers of mass, length and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// N·m (a torque; also N·m/rad).
    Torque,
    /// N·m·s/rad (∂τ/∂q̇).
    TorquePerRate,
    /// kg·m² (the mass matrix).
    Inertia,
    /// 1/(kg·m²) (∂q̈/∂τ).
    PerInertia,
    /// N.
    Force,
    /// m (also m/rad, a Jacobian).
    Length,
    /// kg·m (the gravity matrix).
    MassLength,
    /// m/s².
    LinearAcceleration,
    /// rad/s² (also 1/s², ∂q̈/∂q).
    Acceleration,
    /// rad/s (also 1/s, ∂q̈/∂q̇).
    Rate,
    /// A pure number (rotations, directions).
    Ratio,
    /// Entries of several units (wrenches, regressors): no common scale.
    Mixed,
}

impl Unit {
    /// The powers of mass, length and time, `None` for mixed units.
    pub fn dimensions(self) -> Option<[i32; 3]> {
        Some(match self {
            Unit::Torque => [1, 2, -2],
            Unit::TorquePerRate => [1, 2, -1],
            Unit::Inertia => [1, 2, 0],
            Unit::PerInertia => [-1, -2, 0],
            Unit::Force => [1, 1, -2],
            Unit::Length => [0, 1, 0],
            Unit::MassLength => [1, 1, 0],
            Unit::LinearAcceleration => [0, 1, -2],
            Unit::Acceleration => [0, 0, -2],
            Unit::Rate => [0, 0, -1],
            Unit::Ratio => [0, 0, 0],
            Unit::Mixed => return None,
        })
    }

    /// The unit's natural size for a leg of mass `mass`, size `length`, moving on the time
    /// scale `time`: m^a l^b t^c.
    pub fn natural(self, mass: f64, length: f64, time: f64) -> Option<f64> {
        self.dimensions().map(|[a, b, c]| mass.powi(a) * length.powi(b) * time.powi(c))
    }
}

/// Which kernels have an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// Every kernel.
    Any,
    /// A moving base.
    Moving,
    /// The world's vertical E3 in body components: any base but the `down` attitude form.
    Vertical,
    /// The whole body rotation: a moving base whose attitude is not only `down`.
    Rotation,
    /// Euler angles (eq 12).
    Euler,
}

/// The standard outputs, by identity (what the derivation and the reference match on).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Id {
    MassMatrix,
    VelocityTerms,
    GravityTerms,
    GroundForceMap,
    GroundTorques,
    GroundTorquesBody,
    BodyMotionTerms,
    InverseDynamics,
    ForwardDynamics,
    MassMatrixPivots,
    ShoulderForce,
    ShoulderTorque,
    JointWrenches,
    InverseDynamicsDq,
    InverseDynamicsDqd,
    InverseDynamicsDbody,
    ForwardDynamicsDq,
    ForwardDynamicsDqd,
    ForwardDynamicsDtau,
    Regressor,
    KnownTorques,
    BaseRegressor,
    SpringTorque,
    FrictionTorques,
    MotorTorques,
    MotorCurrents,
    ShoulderPosition,
    FootPosition,
    FootFrame,
    FootJacobian,
    FootJacobianDotQd,
    BodyRotation,
    Omega0FromEulerRates,
    Alpha0FromEuler,
    VelocityProducts,
    VelocityMatrix,
    GravityDirection,
    GravityMatrix,
    EulerRatesFromOmega0,
    VehicleMassMatrix,
    VehicleBiasForces,
    VehicleInverseDynamics,
    VehicleForwardDynamics,
    ContactJacobians,
    ContactJacobiansDotV,
    VehicleCentreOfMass,
    CentroidalMomentumMatrix,
    ContactForwardDynamics,
}

/// One standard output.
#[derive(Debug, Clone, Copy)]
pub struct Standard {
    /// What it is.
    pub id: Id,
    /// Its function name.
    pub name: &'static str,
    /// What it is, with its equation (the generated function's doc).
    pub doc: &'static str,
    /// Its arguments for a moving base; a fixed base drops the attitude and body arguments.
    pub args: &'static [Arg],
    /// Its shape.
    pub shape: ShapeRule,
    /// Its unit, which gives the scale its errors are measured against when its values vanish.
    pub unit: Unit,
    /// Which kernels have it.
    pub needs: Needs,
    /// Whether the derived form provides it (otherwise only a spec's formula can).
    pub derived: bool,
    /// The tolerance `check` and the tests hold it to, relative to its scale, with the reason.
    pub tolerance: (f64, &'static str),
}

const EXACT: (f64, &str) = (1e-10, "both sides are exact to a few hundred ulps of the output's scale (f64)");

const DIFFERENCED: (f64, &str) =
    (1e-7, "the reference differentiates by five-point central differences (h = 1e-3): error ~h⁴ + ε/h");

macro_rules! standard {
    ($id:ident $name:literal, $shape:ident, $unit:ident, [$($arg:ident $(($count:literal))?),*], $needs:ident, $derived:literal, $doc:literal $(, $tol:expr)?) => {
        Standard {
            id: Id::$id,
            name: $name,
            doc: $doc,
            args: &[$(Arg::$arg $(($count))?),*],
            shape: ShapeRule::$shape,
            unit: Unit::$unit,
            needs: Needs::$needs,
            derived: $derived,
            tolerance: standard!(@tol $($tol)?),
        }
    };
    (@tol) => { EXACT };
    (@tol $tol:expr) => { $tol };
}

/// The standard outputs, in the order kernels list them.
pub const STANDARD: &[Standard] = &[
    standard!(MassMatrix "mass_matrix", JointsByJoints, Inertia, [Positions], Any, true,
        "The joint-space mass matrix H of τ = H q̈ + B v + g G n − A F_G − d (eq 18; its entries are eq 21): symmetric positive definite."),
    standard!(VelocityTerms "velocity_terms", Joints, Torque, [State], Any, true,
        "The velocity torques B v of eq 18 (eq 22): Coriolis and centrifugal torques on a body at rest."),
    standard!(GravityTerms "gravity_terms", Joints, Torque, [Positions, Attitude], Any, true,
        "The gravity torques g G n of eq 18 (eq 24): the joint torques that hold the leg still against gravity."),
    standard!(GroundForceMap "ground_force_map", JointsByThree, Length, [Positions], Any, true,
        "The ground-force map A of eq 23, acting on F_G in foot-frame components: A F_G = Jᵀ F."),
    standard!(GroundTorques "ground_torques", Joints, Torque, [Positions, GroundForceFoot], Any, true,
        "The generalised ground force A F_G of eq 18, the force given in foot-frame components."),
    standard!(GroundTorquesBody "ground_torques_body", Joints, Torque, [Positions, GroundForce], Any, true,
        "The generalised ground force A F_G of eq 18, the force given in body components."),
    standard!(BodyMotionTerms "body_motion_terms", Joints, Torque, [State, Body], Moving, true,
        "The body-motion torques d of eq 18 (eqs 25–39): what the body's rotation and acceleration add to the torques of q̇ alone."),
    standard!(InverseDynamics "inverse_dynamics", Joints, Torque, [State, Accelerations, Body, GroundForce], Any, true,
        "Inverse dynamics: the joint torques τ = H q̈ + B v + g G n − A F_G − d of eq 18 (the ground force in body components)."),
    standard!(ForwardDynamics "forward_dynamics", Joints, Acceleration, [State, Torques, Body, GroundForce], Any, true,
        "Forward dynamics: q̈ = H⁻¹ (τ − B v − g G n + A F_G + d) from eq 18, by an unrolled LDLᵀ solve."),
    standard!(MassMatrixPivots "mass_matrix_pivots", Joints, Inertia, [Positions], Any, true,
        "The pivots D of H = L D Lᵀ (the factorisation forward_dynamics uses): all positive exactly when H is positive definite."),
    standard!(ShoulderForce "shoulder_force", Three, Force, [State, Accelerations, Body, GroundForce], Any, true,
        "The force the leg applies to the body at the shoulder, −F1 of eqs 1 and 3, body components."),
    standard!(ShoulderTorque "shoulder_torque", Three, Torque, [State, Accelerations, Body, GroundForce], Any, true,
        "The torque the leg applies to the body about the shoulder point, −τ1 of eq 8 (joint 1's motor reaction included), body components."),
    standard!(JointWrenches "joint_wrenches", JointsBySix, Mixed, [State, Accelerations, Body, GroundForce], Any, true,
        "The wrench in every joint (eqs 1–8): row i is the force and the moment, about joint i's origin, that link i−1 (the body for i = 1) exerts on link i, both in link i's frame, [f1, f2, f3, m1, m2, m3]. The moment along the joint axis is τ_i of inverse_dynamics; the rest are the constraint forces and torques the joint's bearings and structure carry."),
    standard!(InverseDynamicsDq "inverse_dynamics_dq", JointsByJoints, Torque, [State, Accelerations, Body, GroundForce], Any, true,
        "∂τ/∂q of inverse_dynamics (row i, column j: ∂τ_i/∂q_j), every other argument held as given (the ground force in body components, the attitude, ω0, α0, R̈0).",
        DIFFERENCED),
    standard!(InverseDynamicsDqd "inverse_dynamics_dqd", JointsByJoints, TorquePerRate, [State, Accelerations, Body, GroundForce], Any, true,
        "∂τ/∂q̇ of inverse_dynamics (row i, column j: ∂τ_i/∂q̇_j), every other argument held as given.",
        DIFFERENCED),
    standard!(InverseDynamicsDbody "inverse_dynamics_dbody", JointsByTwelve, Mixed, [State, Accelerations, Body, GroundForce], Moving, true,
        "∂τ/∂(ω0, α0, R̈0, F) of inverse_dynamics: columns 1–3 by ω0, 4–6 by α0, 7–9 by R̈0, 10–12 by the ground force (body components), every other argument held as given.",
        DIFFERENCED),
    standard!(ForwardDynamicsDq "forward_dynamics_dq", JointsByJoints, Acceleration, [State, Torques, Body, GroundForce], Any, true,
        "∂q̈/∂q of forward_dynamics (row i, column j: ∂q̈_i/∂q_j) = −H⁻¹ ∂τ/∂q at q̈ = forward_dynamics, every other argument held as given.",
        DIFFERENCED),
    standard!(ForwardDynamicsDqd "forward_dynamics_dqd", JointsByJoints, Rate, [State, Torques, Body, GroundForce], Any, true,
        "∂q̈/∂q̇ of forward_dynamics = −H⁻¹ ∂τ/∂q̇ at q̈ = forward_dynamics, every other argument held as given.",
        DIFFERENCED),
    standard!(ForwardDynamicsDtau "forward_dynamics_dtau", JointsByJoints, PerInertia, [State, Torques, Body, GroundForce], Any, true,
        "∂q̈/∂τ of forward_dynamics: H⁻¹ (the arguments are forward_dynamics' so that a linearisation calls all three alike).",
        DIFFERENCED),
    standard!(Regressor "regressor", JointsByParameters, Mixed, [State, Accelerations, Body], Any, true,
        "The inertial-parameter regressor Y: inverse_dynamics = Y π + known_torques. Column block k (links 1..n) holds link k's parameters m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz: the centre of mass c and the inertia I about the link's joint (I = I_C + m S(c)ᵀS(c)), in the link's frame."),
    standard!(KnownTorques "known_torques", Joints, Torque, [Positions, GroundForce], Any, true,
        "The torques no inertial parameter scales, inverse_dynamics − Y π: the ground force's −Jᵀ F (body components)."),
    standard!(BaseRegressor "base_regressor", JointsByBaseParameters, Mixed, [State, Accelerations, Body], Any, true,
        "The base regressor Y_b: the columns of regressor that the torques determine independently, inverse_dynamics = Y_b β + known_torques with the base parameters β = P π that the kernel's `BASE_PARAMETERS` lists."),
    standard!(SpringTorque "spring_torque", Joints, Torque, [State], Any, true,
        "The torque of each joint's spring and damper, −k (q − q_rest) − c q̇ (zero where a joint has none)."),
    standard!(FrictionTorques "friction_torques", Joints, Torque, [State], Any, true,
        "The part of inverse_dynamics that overcomes each joint's friction, b q̇ + f_c sign(q̇) (or f_c tanh(q̇/ε)): the friction on the joint is its negative. Only in kernels of specs that declare an `actuator`."),
    standard!(MotorTorques "motor_torques", Joints, Torque, [State, Accelerations, Body, GroundForce], Any, true,
        "The motors' torques, inverse_dynamics / N (motor side). Only when every joint declares an `actuator`."),
    standard!(MotorCurrents "motor_currents", Joints, Mixed, [State, Accelerations, Body, GroundForce], Any, true,
        "The motors' currents, A: inverse_dynamics / (N k_t). Only when every joint declares an `actuator` with a `torque_constant`."),
    standard!(ShoulderPosition "shoulder_position", Three, Length, [], Any, true,
        "X0: the shoulder (joint 1) from the body frame's origin, body components; the body-frame foot tip is X0 + foot_position."),
    standard!(FootPosition "foot_position", Three, Length, [Positions], Any, true,
        "The foot tip relative to the shoulder, x1 + … + xn (eq 42), body components."),
    standard!(FootFrame "foot_frame", ThreeByThree, Ratio, [Positions], Any, true,
        "The foot frame: columns are the last link's unit vectors (eq 15), body components."),
    standard!(FootJacobian "foot_jacobian", ThreeByJoints, Length, [Positions], Any, true,
        "The foot Jacobian J = ∂(foot tip)/∂q, body components."),
    standard!(FootJacobianDotQd "foot_jacobian_dot_qd", Three, LinearAcceleration, [State], Any, true,
        "J̇ q̇: the foot tip's acceleration at q̈ = 0 on a body at rest, body components."),
    standard!(BodyRotation "body_rotation", ThreeByThree, Ratio, [Attitude], Rotation, true,
        "A01 of eq 11: maps world (inertial) components to body components."),
    standard!(Omega0FromEulerRates "omega0_from_euler_rates", Three, Rate, [Attitude, EulerRates], Euler, true,
        "The body angular velocity ω0 (body components) from the Euler angles and their rates (eq 12).",
        (1e-8, "the reference differentiates A01 by central differences, h = 1e-6: error ~h² + ε/h")),
    standard!(Alpha0FromEuler "alpha0_from_euler", Three, Acceleration, [Attitude, EulerRates, EulerAccelerations], Euler, true,
        "The body angular acceleration α0 = dω0/dt from the Euler angles, rates and accelerations (eq 12 differentiated).",
        (1e-5, "the reference differentiates twice by central differences (h = 1e-4, 1e-6)")),
    standard!(VelocityProducts "velocity_products", Products, Acceleration, [State], Any, false,
        "The velocity-product vector v of eq 22: (q̇1², q̇1q̇2, …, q̇1q̇n, q̇2², …, q̇n²)."),
    standard!(VelocityMatrix "velocity_matrix", JointsByProducts, Inertia, [Positions], Any, false,
        "The velocity matrix B of eq 22, columns in the order of velocity_products.",
        (1e-10, "polarisation of the reference's quadratic terms loses a few ulps of the scale")),
    standard!(GravityDirection "gravity_direction", Three, Ratio, [Positions, Attitude], Vertical, false,
        "n of eq 18: the components of the world's E3 along e13, e11, e12."),
    standard!(GravityMatrix "gravity_matrix", JointsByThree, MassLength, [Positions], Any, false,
        "The gravity matrix G of eq 24, acting on n: G's columns are the torques of a unit gravity along e13, e11, e12."),
    standard!(EulerRatesFromOmega0 "euler_rates_from_omega0", Three, Rate, [Body], Euler, false,
        "Eq 12 inverted: the Euler-angle rates from ω0 (singular at θ = ±π/2).",
        (1e-8, "the reference differentiates A01 by central differences, h = 1e-6: error ~h² + ε/h")),
];

const WHOLE_BODY: (f64, &str) = (
    1e-12,
    "both sides are exact to a few hundred ulps of the output's scale (f64): the tree sums a few hundred products per entry",
);

/// A vehicle's whole-body outputs (docs/spec.md, "Vehicles"), in the order its kernels list
/// them: ν = [v, ω, q̇] in the conventions of Pinocchio's free-flyer joint, the coordinates the
/// body's six and then each leg's joints in declared order. `Contacts(0)` stands for the
/// vehicle's feet, whose count a vehicle's lowering puts in ([`Standard::vehicle_args`]).
pub const VEHICLE: &[Standard] = &[
    standard!(VehicleMassMatrix "mass_matrix", CoordinatesSquared, Mixed, [Positions], Any, true,
        "The whole-body mass matrix M(q) of M ν̇ + b = [0; τ] + Σ Jᵀ f (Pinocchio's crba): symmetric positive definite, the body's 6 × 6 block first.",
        WHOLE_BODY),
    standard!(VehicleBiasForces "bias_forces", Coordinates, Mixed, [FreeFlyer, State], Any, true,
        "The bias forces b(q, ν): Coriolis, centrifugal and gravity forces, the body's wrench [force, moment] (body components, about the body frame's origin) then the joints' torques (Pinocchio's nonLinearEffects).",
        WHOLE_BODY),
    standard!(VehicleInverseDynamics "inverse_dynamics", Coordinates, Mixed, [FreeFlyer, State, BaseAcceleration, Accelerations, Contacts(0)], Any, true,
        "Inverse dynamics M ν̇ + b − Σ Jᵀ f: the wrench [force, moment] the body would need from outside (body components, about its origin; zero for a motion the legs and contacts produce) and every joint torque (Pinocchio's rnea with the contact forces as external forces).",
        WHOLE_BODY),
    standard!(VehicleForwardDynamics "forward_dynamics", Coordinates, Mixed, [FreeFlyer, State, Torques, Contacts(0)], Any, true,
        "Forward dynamics of the floating vehicle: ν̇ = [v̇, ω̇, q̈] = M⁻¹ ([0; τ] − b + Σ Jᵀ f), by an unrolled LDLᵀ solve that eliminates each leg before the body (no fill-in: one Schur complement of 6 × 6).",
        WHOLE_BODY),
    standard!(ContactJacobians "contact_jacobians", FeetByCoordinates, Mixed, [Attitude, Positions], Any, true,
        "Each foot tip's Jacobian, world components, stacked three rows per leg: ẋ_foot = J ν (Pinocchio's LOCAL_WORLD_ALIGNED frame Jacobian at the foot tip).",
        WHOLE_BODY),
    standard!(ContactJacobiansDotV "contact_jacobians_dot_v", Feet, LinearAcceleration, [FreeFlyer, State], Any, true,
        "J̇ ν: each foot tip's classical acceleration at ν̇ = 0, world components, three per leg (so that ẍ_foot = J ν̇ + J̇ ν).",
        WHOLE_BODY),
    standard!(VehicleCentreOfMass "centre_of_mass", Three, Length, [Attitude, Positions], Any, true,
        "The whole vehicle's centre of mass from the body frame's origin, world components (add the body's position for Pinocchio's centerOfMass).",
        WHOLE_BODY),
    standard!(CentroidalMomentumMatrix "centroidal_momentum_matrix", SixByCoordinates, Mixed, [Attitude, Positions], Any, true,
        "The centroidal momentum matrix A_G: h_G = A_G ν, the linear momentum and the angular momentum about the centre of mass, world components (Pinocchio's computeCentroidalMap).",
        WHOLE_BODY),
    standard!(ContactForwardDynamics "contact_forward_dynamics", CoordinatesAndFeet, Mixed, [FreeFlyer, State, Torques, Stance(0)], Any, true,
        "Contact-constrained forward dynamics: ν̇ (the first 6 + n entries) and the contact forces λ (world components, three per leg, zero for a free foot) of M ν̇ = [0; τ] − b + Σ Jᵀ λ with every held foot's J ν̇ + J̇ ν = 0: λ from the operational-space system (J M⁻¹ Jᵀ on the held feet, the identity on the free ones), solved in the generated code.",
        (1e-10, "the reference solves the KKT system by LU: both are the condition number of J M⁻¹ Jᵀ times f64's")),
];

impl Standard {
    /// The standard output called `name`.
    pub fn get(name: &str) -> Option<&'static Standard> {
        STANDARD.iter().find(|s| s.name == name)
    }

    /// Whether a kernel on `base` has this output.
    pub fn available(&self, base: Base) -> bool {
        match self.needs {
            Needs::Any => true,
            Needs::Moving => matches!(base, Base::Moving(_)),
            Needs::Vertical => base != Base::Moving(Attitude::Down),
            Needs::Rotation => matches!(base, Base::Moving(a) if a != Attitude::Down),
            Needs::Euler => base == Base::Moving(Attitude::Euler321),
        }
    }

    /// Why a kernel on `base` does not have this output.
    pub fn unavailable_because(&self) -> &'static str {
        match self.needs {
            Needs::Any => "",
            Needs::Moving => "it needs a moving base",
            Needs::Vertical => "it needs the world's vertical, which the `down` attitude form does not give",
            Needs::Rotation => {
                "it needs the whole body rotation, which the `down` attitude form does not give"
            }
            Needs::Euler => "it needs Euler angles (attitude: euler_321)",
        }
    }

    /// Whether a drive changes it: the dynamics (not the kinematics, gravity or the ground
    /// force alone).
    pub fn dynamic(&self) -> bool {
        !matches!(
            self.id,
            Id::GravityTerms
                | Id::GroundForceMap
                | Id::GroundTorques
                | Id::GroundTorquesBody
                | Id::KnownTorques
                | Id::SpringTorque
                | Id::FrictionTorques
                | Id::ShoulderPosition
                | Id::FootPosition
                | Id::FootFrame
                | Id::FootJacobian
                | Id::FootJacobianDotQd
                | Id::BodyRotation
                | Id::Omega0FromEulerRates
                | Id::Alpha0FromEuler
                | Id::VelocityProducts
                | Id::VelocityMatrix
                | Id::GravityDirection
                | Id::GravityMatrix
                | Id::EulerRatesFromOmega0
        )
    }

    /// Whether only kernels of specs with actuators have it (docs/spec.md, "Actuators").
    pub fn actuators_only(&self) -> bool {
        matches!(self.id, Id::FrictionTorques | Id::MotorTorques | Id::MotorCurrents)
    }

    /// Whether its value is a solve with the mass matrix (forward dynamics and its
    /// derivatives): its accuracy is H's condition number times f64's.
    pub fn solves_h(&self) -> bool {
        matches!(
            self.id,
            Id::ForwardDynamics | Id::ForwardDynamicsDq | Id::ForwardDynamicsDqd | Id::ForwardDynamicsDtau
        )
    }

    /// Its arguments in a vehicle of `feet` feet.
    pub fn vehicle_args(&self, feet: usize) -> Vec<Arg> {
        let feet = feet as u8;
        self.args
            .iter()
            .map(|&a| match a {
                Arg::Contacts(_) => Arg::Contacts(feet),
                Arg::Stance(_) => Arg::Stance(feet),
                a => a,
            })
            .collect()
    }

    /// Its arguments on `base`.
    pub fn args(&self, base: Base) -> Vec<Arg> {
        self.args
            .iter()
            .copied()
            .filter(|a| base != Base::Fixed || !matches!(a, Arg::Attitude | Arg::Body))
            .collect()
    }
}

/// Several standard outputs computed by one generated function from their shared work (one
/// recursion instead of one per output), returned as a struct of the kernel crate.
#[derive(Debug, Clone, Copy)]
pub struct OutputGroup {
    /// The function's name.
    pub name: &'static str,
    /// What it is for (the generated function's doc).
    pub doc: &'static str,
    /// Its members, in the struct's field order.
    pub members: &'static [Id],
    /// The struct's name in the kernel crate (generic over the scalar and the joint count).
    pub kernel_type: &'static str,
    /// The struct's fields, one per member.
    pub fields: &'static [&'static str],
}

/// The output groups, in the order kernels list them (after the single outputs).
pub const GROUPS: &[OutputGroup] = &[
    OutputGroup {
        name: "inverse_dynamics_wrench",
        doc: "Inverse dynamics and the wrench the leg applies to the body, from one Newton–Euler pass: a free-floating RNEA's whole answer (inverse_dynamics, shoulder_force, shoulder_torque).",
        members: &[Id::InverseDynamics, Id::ShoulderForce, Id::ShoulderTorque],
        kernel_type: "InverseDynamicsWrench",
        fields: &["tau", "shoulder_force", "shoulder_torque"],
    },
    OutputGroup {
        name: "control_step",
        doc: "One controller step's worth of the leg from shared work: the joint torques of the desired motion, and the foot's position, Jacobian and J̇ q̇ (inverse_dynamics, foot_position, foot_jacobian, foot_jacobian_dot_qd).",
        members: &[Id::InverseDynamics, Id::FootPosition, Id::FootJacobian, Id::FootJacobianDotQd],
        kernel_type: "ControlStep",
        fields: &["tau", "foot_position", "foot_jacobian", "foot_jacobian_dot_qd"],
    },
    OutputGroup {
        name: "inverse_dynamics_derivatives",
        doc: "The derivatives of inverse dynamics by the joint state and accelerations from shared work: ∂τ/∂q, ∂τ/∂q̇ and ∂τ/∂q̈ = H, what Pinocchio's computeRNEADerivatives gives (inverse_dynamics_dq, inverse_dynamics_dqd, mass_matrix).",
        members: &[Id::InverseDynamicsDq, Id::InverseDynamicsDqd, Id::MassMatrix],
        kernel_type: "InverseDynamicsPartials",
        fields: &["dq", "dqd", "mass_matrix"],
    },
    OutputGroup {
        name: "forward_dynamics_derivatives",
        doc: "The derivatives of forward dynamics from shared work: ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = H⁻¹, what Pinocchio's computeABADerivatives gives (forward_dynamics_dq, forward_dynamics_dqd, forward_dynamics_dtau).",
        members: &[Id::ForwardDynamicsDq, Id::ForwardDynamicsDqd, Id::ForwardDynamicsDtau],
        kernel_type: "ForwardDynamicsPartials",
        fields: &["dq", "dqd", "dtau"],
    },
];

impl OutputGroup {
    /// The members' table entries.
    pub fn standards(&self) -> impl Iterator<Item = &'static Standard> + '_ {
        self.members.iter().filter_map(|id| STANDARD.iter().find(|s| s.id == *id))
    }

    /// Its arguments on `base`: those of its members, in argument order, each once.
    pub fn args(&self, base: Base) -> Vec<Arg> {
        let groups: Vec<InputGroup> =
            self.standards().flat_map(|s| s.args(base)).flat_map(|a| a.groups()).collect();
        Arg::covering(&groups)
    }

    /// The group called `name`.
    pub fn get(name: &str) -> Option<&'static OutputGroup> {
        GROUPS.iter().find(|g| g.name == name)
    }
}

/// A trait of `leg_kernel::model` that a kernel's `Kernel` type implements when the kernel has
/// every one of its members (each a method with the member's name and declared arguments).
#[derive(Debug, Clone, Copy)]
pub struct KernelTrait {
    /// The trait's name in `leg_kernel::model`.
    pub name: &'static str,
    /// Its methods, in declaration order.
    pub members: &'static [Id],
}

/// The traits of a kernel as a value, for generic code (the simulator, a linearisation).
pub const KERNEL_TRAITS: &[KernelTrait] = &[
    KernelTrait { name: "MassMatrix", members: &[Id::MassMatrix, Id::MassMatrixPivots] },
    KernelTrait { name: "InverseDynamics", members: &[Id::InverseDynamics] },
    KernelTrait { name: "ForwardDynamics", members: &[Id::ForwardDynamics] },
    KernelTrait { name: "GravityTerms", members: &[Id::GravityTerms] },
    KernelTrait { name: "SpringTorque", members: &[Id::SpringTorque] },
    KernelTrait {
        name: "FootKinematics",
        members: &[Id::ShoulderPosition, Id::FootPosition, Id::FootJacobian, Id::FootJacobianDotQd],
    },
    KernelTrait {
        name: "InverseDynamicsDerivatives",
        members: &[Id::InverseDynamicsDq, Id::InverseDynamicsDqd],
    },
    KernelTrait {
        name: "ForwardDynamicsDerivatives",
        members: &[Id::ForwardDynamicsDq, Id::ForwardDynamicsDqd, Id::ForwardDynamicsDtau],
    },
];

/// The standard outputs of `base` that the derived form provides, in table order.
pub fn derived_outputs(base: Base) -> impl Iterator<Item = &'static Standard> {
    STANDARD.iter().filter(move |s| s.derived && s.available(base))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_fixed_bases_take_no_body() {
        for (i, s) in STANDARD.iter().enumerate() {
            assert!(STANDARD[..i].iter().all(|t| t.name != s.name), "{} twice", s.name);
            assert!(s.args(Base::Fixed).iter().all(|a| !matches!(a, Arg::Body | Arg::Attitude)));
        }
        let id = Standard::get("inverse_dynamics").expect("standard");
        assert_eq!(id.args(Base::Fixed), [Arg::State, Arg::Accelerations, Arg::GroundForce]);
        assert_eq!(id.args(Base::default()), [Arg::State, Arg::Accelerations, Arg::Body, Arg::GroundForce]);
    }

    #[test]
    fn covering_arguments_are_the_smallest_typed_values() {
        assert_eq!(Arg::covering(&[InputGroup::Q]), [Arg::Positions]);
        assert_eq!(Arg::covering(&[InputGroup::Qd]), [Arg::State]);
        assert_eq!(Arg::covering(&[InputGroup::Attitude, InputGroup::Q]), [Arg::Positions, Arg::Attitude]);
        assert_eq!(Arg::covering(&[InputGroup::Attitude, InputGroup::Omega0]), [Arg::Body]);
        assert_eq!(
            Arg::covering(&[InputGroup::Declared(2), InputGroup::Declared(0)]),
            [Arg::Declared(0), Arg::Declared(2)]
        );
    }
}
