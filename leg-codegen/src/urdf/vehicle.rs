//! Importing a whole robot as a vehicle (docs/spec.md, "Vehicles"): one leg per foot, each the
//! chain from the base to that foot imported as [`super::import`] imports a leg, and the body
//! everything fixed to the base (merged: mass, centre of mass, inertia by the parallel-axis
//! theorem). The URDF's frames are kept: every leg is mounted at the base frame itself.

use super::build::identifier;
use super::chain::locked_pose;
use super::geometry::{self, M3, Pose, V3};
use super::model::{self, JointKind};
use super::{ImportOptions, import_str};
use crate::error::{Ctxt, Error};
use crate::problem::Urdf;
use crate::spec::vehicle::{Vehicle, parse_vehicle};
use crate::spec::write::number;
use std::path::Path;

/// What to import as a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleOptions {
    /// The body's link (the floating base).
    pub base: String,
    /// The feet, one leg each, in this order.
    pub feet: Vec<String>,
    /// The vehicle's name (default: the robot's).
    pub name: Option<String>,
    /// How each leg is imported: gravity, friction, rotors, inertia repair and locks as for a
    /// leg (its base, foot, name and base form are the vehicle's).
    pub legs: ImportOptions,
}

impl VehicleOptions {
    /// The vehicle on `base` with a leg to each of `feet`, with a leg import's defaults.
    pub fn new(base: impl Into<String>, feet: Vec<String>) -> Self {
        let base = base.into();
        VehicleOptions { legs: ImportOptions::new(base.clone(), String::new()), base, feet, name: None }
    }

    /// The command that imports the same way.
    pub fn command(&self, file: &str) -> String {
        let leg = self.legs.command(file);
        // The leg's options after its `--base B --foot F`.
        let rest = leg.split_once(&format!("--foot {}", self.legs.foot)).map_or("", |(_, r)| r);
        let name = self.name.as_ref().map(|n| format!(" --name {n}")).unwrap_or_default();
        format!(
            "leg-codegen import {file} --vehicle --base {} --feet {}{name}{rest}",
            self.base,
            self.feet.join(",")
        )
    }
}

/// An imported vehicle.
#[derive(Debug, Clone)]
pub struct ImportedVehicle {
    /// The vehicle, as its text reads back.
    pub vehicle: Vehicle,
    /// The vehicle spec's text, its legs inline.
    pub yaml: String,
    /// What the legs' imports warned of, each with its leg.
    pub warnings: Vec<String>,
    /// What the import left out or only recorded.
    pub notes: Vec<String>,
}

/// A leg's name from its foot link's: the link's name as an identifier, its case kept.
fn leg_name(foot: &str) -> String {
    let mut id: String = foot.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert(0, '_');
    }
    id
}

/// Imports the vehicle of the URDF at `path`.
pub fn import_vehicle(path: &Path, opts: &VehicleOptions) -> Result<ImportedVehicle, Error> {
    if opts.feet.is_empty() {
        let message = "a vehicle needs at least one foot (`--feet LINK,LINK,…`)".to_string();
        return Err(Error::Option { option: "feet", message });
    }
    let text = crate::source::read(path).map_err(|e| match e {
        crate::source::TextError::Io(source) => Error::Io { path: path.to_path_buf(), source },
        crate::source::TextError::Bad(d) => Error::Urdf { path: path.to_path_buf(), diagnostics: vec![d] },
    })?;
    let text = crate::source::without_bom(&text);
    let mut cx = Ctxt::default();
    let robot = model::read(&mut cx, text);
    let Some(robot) = robot.filter(|_| cx.is_empty()) else {
        cx.finish_urdf(path)?;
        return Err(Error::Internal { message: "a URDF was refused without a reason".into() });
    };
    for (i, f) in opts.feet.iter().enumerate() {
        if opts.feet[..i].contains(f) {
            cx.error(robot.loc, Urdf::FootTwice { foot: f.clone() });
        }
    }
    cx.finish_urdf(path)?;
    let mut legs = Vec::new();
    let (mut warnings, mut notes) = (Vec::new(), Vec::new());
    for foot in &opts.feet {
        let leg_opts = ImportOptions {
            base: opts.base.clone(),
            foot: foot.clone(),
            fixed_base: false,
            attitude: None,
            name: Some(identifier(&format!("{}_{foot}", robot.name))),
            ..opts.legs.clone()
        };
        let imported = import_str(text, path, &leg_opts)?;
        warnings.extend(imported.warnings.iter().map(|w| format!("leg `{}`: {w}", leg_name(foot))));
        notes.extend(imported.notes.iter().map(|w| format!("leg `{}`: {w}", leg_name(foot))));
        legs.push((leg_name(foot), imported));
    }
    let first_joints: Vec<&str> =
        legs.iter().filter_map(|(_, l)| l.spec.links.first().map(|k| k.name.as_str())).collect();
    let mut cx = Ctxt::default();
    // The body: the base link and every link fixed (or locked) to it, in the base's frame.
    let locked = |name: &str| opts.legs.lock.joints.iter().find(|(j, _)| j == name).map(|(_, v)| *v);
    let mut set: Vec<(&str, Pose)> = vec![(opts.base.as_str(), Pose::IDENTITY)];
    let mut s = 0;
    while s < set.len() {
        let (name, pose) = set[s];
        s += 1;
        for j in robot.child_joints(name) {
            if first_joints.contains(&j.name.as_str()) {
                continue;
            }
            let value = match (j.kind, locked(&j.name)) {
                (_, Some(v)) => Some(v),
                (JointKind::Fixed, None) => Some(0.0),
                (_, None) if opts.legs.lock.branches => Some(0.0),
                _ => None,
            };
            match value {
                Some(v) => set.push((j.child.as_str(), pose.then(&locked_pose(j, v)))),
                None => {
                    let (joint, kind, parent) = (j.name.clone(), j.kind.name(), j.parent.clone());
                    cx.error(j.loc, Urdf::BodyBranch { joint, kind, parent });
                }
            }
        }
    }
    // Everything with mass must hang below the base.
    let mut below: Vec<&str> = vec![opts.base.as_str()];
    let mut k = 0;
    while k < below.len() {
        let at = below[k];
        below.extend(robot.child_joints(at).map(|j| j.child.as_str()));
        k += 1;
    }
    for l in robot.links.iter().filter(|l| !below.contains(&l.name.as_str())) {
        if let Some(i) = l.inertial.as_ref().filter(|i| i.mass != 0.0) {
            let (link, mass, base) = (l.name.clone(), i.mass, opts.base.clone());
            cx.error(i.loc, Urdf::AboveBase { link, mass, base });
        }
    }
    cx.finish_urdf(path)?;
    let parts: Vec<(f64, V3, M3)> = set
        .iter()
        .filter_map(|(name, pose)| {
            let i = robot.link(name)?.inertial.as_ref()?;
            let frame = pose.then(&i.origin.pose);
            let r = frame.rotation;
            Some((
                i.mass,
                frame.position,
                geometry::mul(&geometry::mul(&r, &i.inertia), &geometry::transpose(&r)),
            ))
        })
        .collect();
    let (mass, com, inertia) = geometry::merge(&parts);
    let body_links: Vec<String> = set.iter().map(|(n, _)| format!("`{n}`")).collect();
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let name = opts.name.clone().unwrap_or_else(|| identifier(&robot.name));
    let mut y = String::new();
    let line = |y: &mut String, l: &str| {
        y.push_str(l);
        y.push('\n');
    };
    line(
        &mut y,
        &format!(
            "# Imported by leg-codegen from {file} (robot `{}`): the body on link `{}` and a leg to",
            robot.name, opts.base
        ),
    );
    line(
        &mut y,
        &format!(
            "# each of {}. The URDF stays the source: regenerate rather than edit, with",
            opts.feet.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", ")
        ),
    );
    line(&mut y, &format!("#   {}", opts.command(&file)));
    line(&mut y, "# Frames are the URDF's: the body frame is the base link's, every leg is mounted at it.");
    line(&mut y, "vehicle:");
    line(&mut y, &format!("  name: {name}"));
    line(
        &mut y,
        &format!(
            "  description: \"{}: the body on `{}` and {} legs, imported from {file}\"",
            robot.name,
            opts.base,
            legs.len()
        ),
    );
    line(&mut y, "  body:");
    line(&mut y, &format!("    # merged: {}", body_links.join(", ")));
    line(&mut y, &format!("    mass: {}", number(mass)));
    line(&mut y, &format!("    com: [{}]", com.map(number).join(", ")));
    line(&mut y, "    inertia:");
    for row in inertia {
        line(&mut y, &format!("      - [{}]", row.map(number).join(", ")));
    }
    line(&mut y, &format!("  gravity: [{}]", opts.legs.gravity.map(number).join(", ")));
    line(&mut y, "  legs:");
    for (leg, imported) in &legs {
        line(&mut y, &format!("    - name: {leg}"));
        line(&mut y, "      spec:");
        for l in imported.yaml.lines() {
            if l.is_empty() {
                line(&mut y, "");
            } else {
                line(&mut y, &format!("        {l}"));
            }
        }
    }
    let vehicle = parse_vehicle(&y, path)
        .map_err(|e| Error::Internal { message: format!("the imported vehicle does not read back: {e}") })?;
    Ok(ImportedVehicle { vehicle, yaml: y, warnings, notes })
}
