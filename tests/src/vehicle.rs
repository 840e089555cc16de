//! dynibo's floating robot as the peer of a vehicle's whole-body kernels: the URDF as dynibo
//! reads it, and its answers in the kernels' coordinates.
//!
//! dynibo's generalized coordinates are the root's world-frame angular then linear velocity
//! (classical, at the root's origin) and its joints in its own order; the kernels' are
//! Pinocchio's free-flyer ν = [v, ω] in body components, then the legs' joints. With R the
//! body's rotation and P the joints' permutation, ν_dynibo = T ν for T = [[0, R, 0], [R, 0, 0],
//! [0, 0, P]], so M = Tᵀ M_dynibo T and the inverse dynamics Tᵀ τ_dynibo; dynibo's base
//! acceleration is [R ω̇, R (v̇ + ω × v)]. dynibo's gravity is 9.80665 m/s² along −z.

use dynibo::{BaseState, FloatingRobot, Frame, IndexedLoad, LinkId, LoadBuffer, RobotModel, Twist, Wrench};
use leg_codegen::Vehicle;
use leg_codegen::validate::vehicle::VehicleState;
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};

/// The gravity dynibo applies, world components.
pub const DYNIBO_GRAVITY: [f64; 3] = [0.0, 0.0, -9.80665];

/// The URDF at `path` without `<visual>` and `<collision>` (geometry, whose meshes dynibo need
/// not find), written to a temporary file named after `tag`.
pub fn for_dynibo(path: &str, tag: &str) -> String {
    let text = std::fs::read_to_string(path).expect("the URDF");
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let mut drop: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("visual") || n.has_tag_name("collision"))
        .map(|n| n.range())
        .collect();
    drop.sort_by_key(|r| r.start);
    let (mut kept, mut from) = (String::new(), 0);
    for r in drop {
        if r.start >= from {
            kept.push_str(&text[from..r.start]);
            from = r.end;
        }
    }
    kept.push_str(&text[from..]);
    let out = std::env::temp_dir().join(format!("leg-vehicle-{}-{tag}.urdf", std::process::id()));
    std::fs::write(&out, kept).expect("temp dir");
    out.to_string_lossy().into_owned()
}

/// dynibo's floating robot with the map from a vehicle's coordinates to its own.
pub struct DyniboVehicle {
    /// The robot.
    pub robot: FloatingRobot,
    /// Each of the vehicle's joints' index in dynibo's generalized vector.
    pub idx: Vec<usize>,
    /// The feet, in the vehicle's legs' order.
    pub feet: Vec<LinkId>,
    /// Reusable loads.
    pub loads: LoadBuffer,
}

/// One state in dynibo's terms, and the map T back.
pub struct DyniboState {
    /// The base's pose and motion.
    pub base: BaseState,
    /// The joints' angles, rates and accelerations, dynibo's order.
    pub q: Vec<f64>,
    /// Rates.
    pub qd: Vec<f64>,
    /// Accelerations.
    pub qdd: Vec<f64>,
    /// The generalized forces of forward dynamics: zero on the base, τ on the joints.
    pub forces: Vec<f64>,
    /// The body's rotation.
    pub r: Matrix3<f64>,
    /// T: ν (the vehicle's) → ν (dynibo's).
    pub t: DMatrix<f64>,
}

impl DyniboVehicle {
    /// dynibo reading the URDF at `urdf` (cleaned by [`for_dynibo`]), for `vehicle`, whose legs
    /// end at the links `feet`; its joints are named as the vehicle's links are (an import's).
    pub fn new(urdf: &str, vehicle: &Vehicle, feet: &[&str]) -> DyniboVehicle {
        let tag = std::path::Path::new(urdf)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let joints: Vec<String> =
            vehicle.legs.iter().flat_map(|l| l.spec.links.iter().map(|k| k.name.clone())).collect();
        DyniboVehicle::named(&for_dynibo(urdf, &tag), &joints, feet)
    }

    /// dynibo reading the URDF at `path` as it is, whose joints `joints` are the vehicle's in
    /// order and whose links `feet` its feet.
    pub fn named(path: &str, joints: &[String], feet: &[&str]) -> DyniboVehicle {
        let robot = RobotModel::from_urdf(path)
            .and_then(|m| m.floating_robot())
            .unwrap_or_else(|e| panic!("{path}: dynibo reads it: {e}"));
        let dm = robot.model();
        let n = joints.len();
        assert_eq!(robot.generalized_count(), 6 + n, "{path}: dynibo has the vehicle's joints");
        let idx = joints
            .iter()
            .map(|j| {
                (0..n).find(|&i| dm.joint_name(i).is_ok_and(|d| d == j)).expect("dynibo has the joint") + 6
            })
            .collect();
        let feet = feet.iter().map(|f| dm.link_id(f).expect("dynibo has the foot")).collect();
        DyniboVehicle { loads: dm.load_buffer(), robot, idx, feet }
    }

    /// `s` in dynibo's terms (the base at an arbitrary position: nothing depends on it).
    pub fn state(&self, s: &VehicleState) -> DyniboState {
        let g = 6 + self.idx.len();
        let [qw, qx, qy, qz] = s.quaternion;
        let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz));
        let r: Matrix3<f64> = rot.to_rotation_matrix().into_inner();
        let mut t = DMatrix::<f64>::zeros(g, g);
        t.view_mut((0, 3), (3, 3)).copy_from(&r);
        t.view_mut((3, 0), (3, 3)).copy_from(&r);
        for (i, &j) in self.idx.iter().enumerate() {
            t[(j, 6 + i)] = 1.0;
        }
        let joints = |x: &[f64]| {
            let mut all = vec![0.0; g - 6];
            for (i, &j) in self.idx.iter().enumerate() {
                all[j - 6] = x[i];
            }
            all
        };
        let three = |x: &DVector<f64>, at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        let (v, w, vd, wd) = (three(&s.nu, 0), three(&s.nu, 3), three(&s.nu_dot, 0), three(&s.nu_dot, 3));
        let frame = Frame::from_parts(nalgebra::Translation3::new(0.3, -0.2, 0.5), rot);
        let base =
            BaseState::new(frame, Twist::new(r * w, r * v), Twist::new(r * wd, r * (vd + w.cross(&v))))
                .expect("a base state");
        let mut forces = vec![0.0; 6];
        forces.extend(joints(s.tau.as_slice()));
        DyniboState {
            base,
            q: joints(s.q.as_slice()),
            qd: joints(&s.nu.as_slice()[6..]),
            qdd: joints(&s.nu_dot.as_slice()[6..]),
            forces,
            r,
            t,
        }
    }

    /// The contact forces of `s` as dynibo's loads: each the load its foot resists with, in
    /// the foot's frame at its origin (the foot tip).
    pub fn set_loads(&mut self, s: &VehicleState, d: &DyniboState) -> &[IndexedLoad] {
        for (f, &id) in s.contacts.iter().zip(&self.feet) {
            let foot = self.robot.forward_kinematics(&d.base, &d.q, id).expect("forward kinematics");
            let force = foot.rotation.inverse() * -f;
            self.loads.set(id, Wrench { torque: Vector3::zeros(), force }).expect("a load");
        }
        self.loads.as_slice()
    }

    /// M in the vehicle's coordinates.
    pub fn mass_matrix(&mut self, d: &DyniboState) -> DMatrix<f64> {
        let g = d.t.nrows();
        let mut m = vec![0.0; g * g];
        self.robot.mass_matrix(&d.base, &d.q, &mut m).expect("crba");
        d.t.transpose() * DMatrix::from_column_slice(g, g, &m) * &d.t
    }

    /// The inverse dynamics (with the contact forces) in the vehicle's coordinates.
    pub fn inverse_dynamics(&mut self, s: &VehicleState, d: &DyniboState) -> DVector<f64> {
        let mut tau = vec![0.0; d.t.nrows()];
        let loads = self.set_loads(s, d).to_vec();
        self.robot.inverse_dynamics(&d.base, &d.q, &d.qd, &d.qdd, &loads, &mut tau).expect("rnea");
        d.t.transpose() * DVector::from_vec(tau)
    }

    /// ν̇ = [v̇, ω̇, q̈] of forward dynamics (with the contact forces): ω̇ = Rᵀ ω̇_world,
    /// v̇ = Rᵀ a_world − ω × v, q̈ by name.
    pub fn forward_dynamics(&mut self, s: &VehicleState, d: &DyniboState) -> DVector<f64> {
        let mut acc = vec![0.0; d.t.nrows()];
        let loads = self.set_loads(s, d).to_vec();
        self.robot.forward_dynamics(&d.base, &d.q, &d.qd, &d.forces, &loads, &mut acc).expect("aba");
        let three = |x: &[f64], at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        let (v, w) = (three(s.nu.as_slice(), 0), three(s.nu.as_slice(), 3));
        let (wd, vd) = (d.r.transpose() * three(&acc, 0), d.r.transpose() * three(&acc, 3) - w.cross(&v));
        let mut out = vec![vd.x, vd.y, vd.z, wd.x, wd.y, wd.z];
        out.extend(self.idx.iter().map(|&j| acc[j]));
        DVector::from_vec(out)
    }
}

/// A vehicle written as a URDF, for dynibo to read on its own: the body as link `body`, each
/// leg's links `LEG_link` on revolute joints of the same names (the joint's origin its place in
/// the parent, its rpy the fixed rotation's, its axis the link's), each foot a massless link
/// `LEG_tip` fixed at the last tip. Returns the text, the joints in the vehicle's order and
/// the feet.
pub fn urdf_of(v: &Vehicle) -> (String, Vec<String>, Vec<String>) {
    use leg_codegen::urdf::geometry::rpy;
    let n = |x: f64| format!("{x:?}");
    let v3 = |x: [f64; 3]| x.map(n).join(" ");
    let inertial = |m: f64, c: [f64; 3], i: [[f64; 3]; 3]| {
        format!(
            "<inertial><origin xyz=\"{}\" rpy=\"0 0 0\"/><mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
            v3(c),
            n(m),
            n(i[0][0]),
            n(i[0][1]),
            n(i[0][2]),
            n(i[1][1]),
            n(i[1][2]),
            n(i[2][2])
        )
    };
    let b = &v.body;
    let mut text = format!(
        "<robot name=\"{}\"><link name=\"body\">{}</link>",
        v.name,
        inertial(b.mass, b.com, b.inertia)
    );
    let (mut joints, mut feet) = (Vec::new(), Vec::new());
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
    };
    let t = |a: [[f64; 3]; 3]| -> [[f64; 3]; 3] { std::array::from_fn(|r| std::array::from_fn(|c| a[c][r])) };
    for leg in &v.legs {
        let s = &leg.spec;
        let mut parent = "body".to_string();
        let mut origin: [f64; 3] = std::array::from_fn(|k| {
            leg.xyz[k] + (0..3).map(|j| leg.rotation[k][j] * s.value(&s.body.shoulder[j])).sum::<f64>()
        });
        for (i, l) in s.links.iter().enumerate() {
            let name = format!("{}_{}", leg.name, l.name);
            // The child's axes in the parent's components: A(0)ᵀ (and the mount's for the first).
            let a = t(s.rotation(l));
            let r = if i == 0 { mul(leg.rotation, a) } else { a };
            let inertia: [[f64; 3]; 3] =
                std::array::from_fn(|p| std::array::from_fn(|q| s.value(&l.inertia[p][q])));
            text.push_str(&format!(
                "<link name=\"{name}\">{}</link><joint name=\"{name}\" type=\"continuous\"><parent link=\"{parent}\"/><child link=\"{name}\"/><origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/></joint>",
                inertial(s.value(&l.mass), s.vector(&l.com), inertia),
                v3(origin),
                v3(rpy(&r)),
                v3(l.axis)
            ));
            joints.push(name.clone());
            origin = s.vector(&l.tip);
            parent = name;
        }
        let foot = format!("{}_tip", leg.name);
        text.push_str(&format!(
            "<link name=\"{foot}\"/><joint name=\"{foot}_joint\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{foot}\"/><origin xyz=\"{}\" rpy=\"0 0 0\"/></joint>",
            v3(origin)
        ));
        feet.push(foot);
    }
    text.push_str("</robot>");
    (text, joints, feet)
}

/// A vehicle kernel's typed arguments at `s`: the base, the joints, the base's acceleration,
/// q̈, τ, the contact forces and the stance (the module's aliases are these types with its
/// joint count `N` and foot count `F`).
#[allow(clippy::type_complexity)]
pub fn typed<const N: usize, const F: usize>(
    s: &VehicleState,
) -> (
    leg_kernel::FreeFlyer<f64>,
    leg_kernel::JointState<f64, N>,
    leg_kernel::BaseAcceleration<f64>,
    [f64; N],
    [f64; N],
    leg_kernel::Contacts<f64, F>,
    leg_kernel::Stance<f64, F>,
) {
    let [w, x, y, z] = s.quaternion;
    let three = |v: &DVector<f64>, at: usize| [v[at], v[at + 1], v[at + 2]];
    let base = leg_kernel::FreeFlyer {
        attitude: leg_kernel::Quaternion { w, x, y, z },
        v: three(&s.nu, 0),
        omega: three(&s.nu, 3),
    };
    let state = leg_kernel::JointState {
        q: std::array::from_fn(|i| s.q[i]),
        qd: std::array::from_fn(|i| s.nu[6 + i]),
    };
    let acc = leg_kernel::BaseAcceleration { v_dot: three(&s.nu_dot, 0), omega_dot: three(&s.nu_dot, 3) };
    let contacts = leg_kernel::Contacts(std::array::from_fn(|f| {
        let c = s.contacts[f];
        [c.x, c.y, c.z]
    }));
    let stance = leg_kernel::Stance(std::array::from_fn(|f| s.stance[f]));
    (
        base,
        state,
        acc,
        std::array::from_fn(|i| s.nu_dot[6 + i]),
        std::array::from_fn(|i| s.tau[i]),
        contacts,
        stance,
    )
}
