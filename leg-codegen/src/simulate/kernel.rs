//! The interpreted kernel: a spec's derived form evaluated from its IR (each standard output a
//! [`Tape`]) behind the traits of `leg_interface::model`, so that the command line simulates any
//! spec without compiling it. It rounds as the generated f64 kernel does (the same operations in
//! the same order, the same sine and cosine), at a fraction of its speed.
//!
//! A moving base takes the body's attitude as a rotation matrix ([`Moving`], from the
//! simulator's pose); a fixed base takes [`Fixed`], as the generated kernels do.

use crate::interface::{Id, InputGroup, InputKey};
use crate::ir::Tape;
use crate::lower::Model;
use crate::{Attitude, Base, Error, Options, Spec};
use leg_interface::model::Fixed;
use leg_interface::model::{
    FootKinematics, ForwardDynamics, GravityTerms, InverseDynamics, Leg, MassMatrix, SpringTorque,
};
use leg_interface::{GroundForce, JointState, Scalar};
use leg_sim::pose::{FromPose, Pose, PoseError};
use std::cell::RefCell;

/// The body input of an interpreted moving-base kernel: the pose itself (its rotation is the
/// kernel's attitude input, body → world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moving(pub Pose);

impl FromPose for Moving {
    fn from_pose(pose: &Pose) -> Result<Self, PoseError> {
        if pose.valid() { Ok(Moving(*pose)) } else { Err(PoseError::Invalid) }
    }
}

/// What the interpreter's body types give the tapes.
pub trait BodyInput: FromPose + Copy {
    /// The base the kernel is compiled on.
    const BASE: Base;
    /// The pose, if the base moves.
    fn pose(&self) -> Option<&Pose>;
}

impl BodyInput for Moving {
    const BASE: Base = Base::Moving(Attitude::RotationMatrix);
    fn pose(&self) -> Option<&Pose> {
        Some(&self.0)
    }
}

impl BodyInput for Fixed {
    const BASE: Base = Base::Fixed;
    fn pose(&self) -> Option<&Pose> {
        None
    }
}

/// The standard outputs the traits below call.
const USED: [Id; 10] = [
    Id::MassMatrix,
    Id::MassMatrixPivots,
    Id::InverseDynamics,
    Id::ForwardDynamics,
    Id::GravityTerms,
    Id::SpringTorque,
    Id::ShoulderPosition,
    Id::FootPosition,
    Id::FootJacobian,
    Id::FootJacobianDotQd,
];

/// One output's tape and where each of its inputs comes from.
#[derive(Debug, Clone)]
struct Function {
    id: Id,
    tape: Tape<InputKey>,
    slots: Vec<Slot>,
    len: usize,
}

/// Where a tape's input comes from: entry `i` of a state group, or parameter `i`.
#[derive(Debug, Clone, Copy)]
enum Slot {
    State(InputGroup, usize),
    Param(usize),
}

/// Some standard outputs of a model as tapes, called by id.
#[derive(Debug, Clone)]
pub(crate) struct Functions {
    list: Vec<Function>,
}

/// The arguments of one call, as the tapes read them (empty where a function takes none);
/// `params` are a runtime-parameter model's, in the spec's order.
pub(crate) struct Given<'a, T> {
    pub q: &'a [T],
    pub qd: &'a [T],
    pub qdd: &'a [T],
    pub tau: &'a [T],
    pub pose: Option<&'a Pose>,
    pub force: &'a [T],
    pub params: &'a [T],
}

impl<T> Default for Given<'_, T> {
    fn default() -> Self {
        Given { q: &[], qd: &[], qdd: &[], tau: &[], pose: None, force: &[], params: &[] }
    }
}

/// Scratch space of the tapes: their inputs' values and their nodes'.
pub(crate) type Work<T> = (Vec<T>, Vec<T>);

impl Functions {
    /// The tapes of `ids` in `model`, which must have them all and read nothing but the state
    /// groups of [`Given`] and parameters.
    pub(crate) fn new(model: &Model, ids: &[Id]) -> Result<Self, Error> {
        let mut list = Vec::with_capacity(ids.len());
        for &id in ids {
            let o = model.standard(id).ok_or_else(|| Error::Internal {
                message: format!("the derived kernel of {} has no standard output {id:?}", model.kernel.name),
            })?;
            let tape = model.graph.tape(&o.value.nodes);
            let slots = tape
                .keys()
                .iter()
                .map(|key| match *key {
                    InputKey::Param(i) => Ok(Slot::Param(i as usize)),
                    InputKey::State(
                        g @ (InputGroup::Q
                        | InputGroup::Qd
                        | InputGroup::Qdd
                        | InputGroup::Tau
                        | InputGroup::Attitude
                        | InputGroup::Omega0
                        | InputGroup::Alpha0
                        | InputGroup::R0dd
                        | InputGroup::Fg),
                        i,
                    ) => Ok(Slot::State(g, i as usize)),
                    other => Err(Error::Internal {
                        message: format!("{} reads {other:?}, which the interpreter does not give", o.name),
                    }),
                })
                .collect::<Result<_, _>>()?;
            list.push(Function { id, tape, slots, len: o.value.nodes.len() });
        }
        Ok(Functions { list })
    }

    /// Output `id` at `given`, its entries in order (matrices by rows); empty if it is not one
    /// of the tapes.
    pub(crate) fn call<T: Scalar>(&self, id: Id, given: &Given<'_, T>, work: &mut Work<T>) -> Vec<T> {
        let Some(f) = self.list.iter().find(|f| f.id == id) else {
            return Vec::new();
        };
        let nan = T::from_f64(f64::NAN);
        let mut out = vec![nan; f.len];
        let (inputs, scratch) = work;
        inputs.clear();
        inputs.extend(f.slots.iter().map(|&slot| read(slot, given).unwrap_or(nan)));
        f.tape.eval(inputs, scratch, &mut out);
        out
    }
}

/// One input of a call. A missing entry reads as NaN, never as a silent zero (a tape reads
/// only its function's arguments, so none is missing).
fn read<T: Scalar>(slot: Slot, given: &Given<'_, T>) -> Option<T> {
    let pose = |v: &[f64], i: usize| v.get(i).map(|&x| T::from_f64(x));
    match (slot, given.pose) {
        (Slot::Param(i), _) => given.params.get(i).copied(),
        (Slot::State(InputGroup::Q, i), _) => given.q.get(i).copied(),
        (Slot::State(InputGroup::Qd, i), _) => given.qd.get(i).copied(),
        (Slot::State(InputGroup::Qdd, i), _) => given.qdd.get(i).copied(),
        (Slot::State(InputGroup::Tau, i), _) => given.tau.get(i).copied(),
        (Slot::State(InputGroup::Fg, i), _) => given.force.get(i).copied(),
        (Slot::State(InputGroup::Attitude, i), Some(p)) => pose(p.rotation.as_flattened(), i),
        (Slot::State(InputGroup::Omega0, i), Some(p)) => pose(&p.omega, i),
        (Slot::State(InputGroup::Alpha0, i), Some(p)) => pose(&p.alpha, i),
        (Slot::State(InputGroup::R0dd, i), Some(p)) => pose(&p.to_body(&p.acceleration), i),
        _ => None,
    }
}

/// An interpreted kernel of `N` joints on the base of `B` ([`Moving`] or [`Fixed`]).
#[derive(Debug)]
pub struct Interpreted<const N: usize, B> {
    name: String,
    limits: [[f64; 2]; N],
    functions: Functions,
    /// Scratch space of the tapes (the traits take `&self`).
    work: RefCell<Work<f64>>,
    body: core::marker::PhantomData<B>,
}

impl<const N: usize, B: BodyInput> Interpreted<N, B> {
    /// The derived form of `spec` with baked parameters on `B`'s base, interpreted. Fails if the
    /// spec does not compile; `N` must be its joint count.
    pub fn new(spec: &Spec) -> Result<Self, Error> {
        let model = crate::compile(spec, &Options::derived().on(B::BASE))?;
        let k = &model.kernel;
        if k.dof != N {
            let message = format!("the interpreter was built for {N} joints, the spec has {}", k.dof);
            return Err(Error::Internal { message });
        }
        Ok(Interpreted {
            name: k.name.clone(),
            limits: joint_limits(&model).try_into().map_err(|_| Error::Internal {
                message: format!("{} joint limits for {N} joints", model.kernel.joint_limits.len()),
            })?,
            functions: Functions::new(&model, &USED)?,
            work: RefCell::new((Vec::new(), Vec::new())),
            body: core::marker::PhantomData,
        })
    }

    fn call(&self, id: Id, given: &Given<'_, f64>) -> Vec<f64> {
        self.functions.call(id, given, &mut self.work.borrow_mut())
    }
}

/// The joints' ranges of motion, ±∞ where the spec gives none.
pub(crate) fn joint_limits(model: &Model) -> Vec<[f64; 2]> {
    let none = [f64::NEG_INFINITY, f64::INFINITY];
    model.kernel.joint_limits.iter().map(|l| l.unwrap_or(none)).collect()
}

/// The first `N` entries (NaN past the end).
pub(crate) fn array<const N: usize>(flat: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| flat.get(i).copied().unwrap_or(f64::NAN))
}

/// Rows of `N` (NaN past the end).
fn rows<const R: usize, const N: usize>(flat: &[f64]) -> [[f64; N]; R] {
    std::array::from_fn(|r| std::array::from_fn(|c| flat.get(r * N + c).copied().unwrap_or(f64::NAN)))
}

impl<const N: usize, B: BodyInput> Leg<f64, N> for Interpreted<N, B> {
    type Attitude = B;
    type Body = B;
    fn name(&self) -> &str {
        &self.name
    }
    fn joint_limits(&self) -> [[f64; 2]; N] {
        self.limits
    }
    fn attitude(body: &B) -> B {
        *body
    }
}

impl<const N: usize, B: BodyInput> MassMatrix<f64, N> for Interpreted<N, B> {
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        rows(&self.call(Id::MassMatrix, &Given { q, ..Given::default() }))
    }
    fn mass_matrix_pivots(&self, q: &[f64; N]) -> [f64; N] {
        array(&self.call(Id::MassMatrixPivots, &Given { q, ..Given::default() }))
    }
}

impl<const N: usize, B: BodyInput> InverseDynamics<f64, N> for Interpreted<N, B> {
    fn inverse_dynamics(
        &self,
        x: &JointState<f64, N>,
        qdd: &[f64; N],
        body: &B,
        f: &GroundForce<f64>,
    ) -> [f64; N] {
        let given = Given { q: &x.q, qd: &x.qd, qdd, pose: body.pose(), force: &f.0, ..Given::default() };
        array(&self.call(Id::InverseDynamics, &given))
    }
}

impl<const N: usize, B: BodyInput> ForwardDynamics<f64, N> for Interpreted<N, B> {
    fn forward_dynamics(
        &self,
        x: &JointState<f64, N>,
        tau: &[f64; N],
        body: &B,
        f: &GroundForce<f64>,
    ) -> [f64; N] {
        let given = Given { q: &x.q, qd: &x.qd, tau, pose: body.pose(), force: &f.0, ..Given::default() };
        array(&self.call(Id::ForwardDynamics, &given))
    }
}

impl<const N: usize, B: BodyInput> GravityTerms<f64, N> for Interpreted<N, B> {
    fn gravity_terms(&self, q: &[f64; N], attitude: &B) -> [f64; N] {
        array(&self.call(Id::GravityTerms, &Given { q, pose: attitude.pose(), ..Given::default() }))
    }
}

impl<const N: usize, B: BodyInput> SpringTorque<f64, N> for Interpreted<N, B> {
    fn spring_torque(&self, x: &JointState<f64, N>) -> [f64; N] {
        array(&self.call(Id::SpringTorque, &Given { q: &x.q, qd: &x.qd, ..Given::default() }))
    }
}

impl<const N: usize, B: BodyInput> FootKinematics<f64, N> for Interpreted<N, B> {
    fn shoulder_position(&self) -> [f64; 3] {
        array(&self.call(Id::ShoulderPosition, &Given::default()))
    }
    fn foot_position(&self, q: &[f64; N]) -> [f64; 3] {
        array(&self.call(Id::FootPosition, &Given { q, ..Given::default() }))
    }
    fn foot_jacobian(&self, q: &[f64; N]) -> [[f64; N]; 3] {
        rows(&self.call(Id::FootJacobian, &Given { q, ..Given::default() }))
    }
    fn foot_jacobian_dot_qd(&self, x: &JointState<f64, N>) -> [f64; 3] {
        array(&self.call(Id::FootJacobianDotQd, &Given { q: &x.q, qd: &x.qd, ..Given::default() }))
    }
}
