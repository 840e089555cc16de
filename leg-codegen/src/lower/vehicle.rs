//! Lowering a vehicle: its whole-body outputs ([`crate::mechanics::vehicle`]) as one model,
//! each with the signature the interface's [`VEHICLE`] table declares.

use super::{Kernel, Model, Origin, Output, Value, VehicleLegs, fnv1a};
use crate::interface::VEHICLE;
use crate::mechanics::Graph;
use crate::mechanics::vehicle::derive;
use crate::spec::vehicle::{Mount, Vehicle};
use crate::spec::{Attitude, Base};
use crate::{Form, ParamMode};

/// The model of `vehicle`'s whole-body kernel (baked parameters, the derived form, a
/// quaternion attitude).
pub fn lower_vehicle(vehicle: &Vehicle) -> Model {
    let mut g = Graph::new();
    let w = derive(&mut g, vehicle);
    let (size, feet) = (6 + vehicle.dof(), vehicle.legs.len());
    let values = [
        Value::matrix(size, size, w.mass_matrix),
        Value::vector(w.bias_forces),
        Value::vector(w.inverse_dynamics),
        Value::vector(w.forward_dynamics),
        Value::matrix(3 * feet, size, w.contact_jacobians),
        Value::vector(w.contact_jacobians_dot_v),
        Value::vector(w.centre_of_mass),
        Value::matrix(6, size, w.centroidal_momentum_matrix),
        Value::vector(w.contact_forward_dynamics),
    ];
    let outputs = VEHICLE
        .iter()
        .zip(values)
        .map(|(s, value)| Output {
            name: s.name.to_string(),
            standard: Some(s),
            args: s.vehicle_args(feet),
            eq: None,
            doc: None,
            unchecked: None,
            origin: Origin::Derived,
            value,
            group: None,
            loc: None,
        })
        .collect();
    let legs = &vehicle.legs;
    let kernel = Kernel {
        name: vehicle.name.clone(),
        file: vehicle.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default(),
        description: vehicle.description.clone(),
        dof: vehicle.dof(),
        base: Base::Moving(Attitude::Quaternion),
        params: ParamMode::Baked,
        form: Form::Derived,
        parameters: Vec::new(),
        inputs: Vec::new(),
        joint_limits: legs
            .iter()
            .flat_map(joint)
            .map(|(l, k)| k.limits.map(|[lo, hi]| [l.spec.value(&lo), l.spec.value(&hi)]))
            .collect(),
        base_parameters: None,
        drives: legs
            .iter()
            .flat_map(joint)
            .enumerate()
            .filter(|(_, (_, k))| k.actuator.is_some())
            .map(|(j, _)| j + 1)
            .collect(),
        joint_names: legs.iter().flat_map(joint).map(|(l, k)| format!("{}_{}", l.name, k.name)).collect(),
        vehicle: Some(VehicleLegs {
            names: legs.iter().map(|l| l.name.clone()).collect(),
            offsets: vehicle.offsets(),
        }),
        spec_hash: fnv1a(written(vehicle).as_bytes()),
    };
    Model { graph: g, outputs, kernel }
}

/// Each joint with its leg.
fn joint(l: &Mount) -> impl Iterator<Item = (&Mount, &crate::spec::Link)> {
    l.spec.links.iter().map(move |k| (l, k))
}

/// The vehicle as numbers and its legs as the spec writer writes them: the same for the same
/// vehicle, whatever its files' comments, layout and paths.
fn written(v: &Vehicle) -> String {
    let mut text = format!("{:?} {:?} {:?}\n", v.name, v.body, v.gravity);
    for l in &v.legs {
        let leg = l.spec.to_yaml(crate::spec::write::Placement::Origins, &Default::default());
        text.push_str(&format!("{} {:?} {:?}\n{leg}\n", l.name, l.xyz, l.rotation));
    }
    text
}
