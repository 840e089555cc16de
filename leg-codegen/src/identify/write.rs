//! The spec that carries an identified parameter set.
//!
//! When the identified set keeps the spec's structure — every inertial quantity the spec writes
//! as a number keeps that number (the paper's centres of mass on the link axes, its diagonal
//! inertias), every parameter gets one value, and the kinematics are untouched — the spec is
//! written again with new parameter values only, its formulas intact. The structure is judged
//! on the data: the identified set with those numbers put back must still reproduce the base
//! parameters within their standard errors (χ² test). Otherwise the spec is written in the
//! derived form: its kinematics as they are, its inertials as numbers, and no formulas, which
//! assumed the structure; the header says why.

use super::consistent::{self, Consistent};
use super::fit::Fit;
use super::{Setup, link};
use crate::formula::{Ast, AstKind};
use crate::mechanics::regressor::{PER_LINK, inertial_parameters, link_inertials};
use crate::spec::write::{Notes, Placement, number};
use crate::spec::{Actuator, Base, CoulombLaw, Gravity, Quantity, Rotation, RotorInertia, RotorModel, Spec};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The spec written.
#[derive(Debug, Clone)]
pub struct Written {
    /// Its text.
    pub text: String,
    /// Whether it keeps the spec's formulas (the structure held) or is in the derived form.
    pub kept_formulas: bool,
    /// Why the structure did not hold, when it did not.
    pub reasons: Vec<String>,
}

/// A quantity as spec text, for messages.
fn quantity(spec: &Spec, q: &Quantity) -> String {
    match q {
        Quantity::Number(v) => number(*v),
        Quantity::Param { index, negate } => {
            format!("{}{}", if *negate { "-" } else { "" }, spec.parameters[*index].name)
        }
        Quantity::Expr(i) => format!("\"{}\"", spec.expressions[*i as usize]),
    }
}

/// The names an expression mentions.
fn names(ast: &Ast, out: &mut Vec<String>) {
    match &ast.kind {
        AstKind::Var(n) => out.push(n.clone()),
        AstKind::Num(_) => {}
        AstKind::Neg(a) => names(a, out),
        AstKind::Bin(_, a, b) => {
            names(a, out);
            names(b, out);
        }
        AstKind::Call(_, args) | AstKind::List(args) => args.iter().for_each(|a| names(a, out)),
    }
}

/// The parameters a quantity reads.
fn reads(spec: &Spec, q: &Quantity, out: &mut Vec<usize>) {
    match q {
        Quantity::Number(_) => {}
        Quantity::Param { index, .. } => out.push(*index),
        Quantity::Expr(i) => {
            let mut n = Vec::new();
            names(&spec.expressions[*i as usize], &mut n);
            out.extend(n.iter().filter_map(|n| spec.parameters.iter().position(|p| &p.name == n)));
        }
    }
}

/// Every kinematic (non-inertial) quantity of the spec.
fn kinematic_quantities(spec: &Spec) -> Vec<Quantity> {
    let mut q: Vec<Quantity> = spec.body.shoulder.to_vec();
    match &spec.body.gravity {
        Gravity::Down(g) => q.push(*g),
        Gravity::Vector(v) => q.extend(v),
    }
    for l in &spec.links {
        q.extend(l.tip);
        if let Rotation::Rpy(r) = &l.rotation {
            q.extend(r);
        }
        if let Some(s) = &l.spring {
            q.extend([s.stiffness, s.rest_angle, s.damping]);
        }
        if let Some(lim) = &l.limits {
            q.extend(lim);
        }
        if let Some(a) = &l.actuator {
            q.push(a.gear_ratio);
            q.extend(a.torque_constant);
            if let CoulombLaw::Tanh(eps) = a.coulomb_law {
                q.push(eps);
            }
        }
    }
    q
}

/// A drive's armature as its spec writes it: the quantity (`None` when it writes none), and the
/// factor from the reflected armature to it (1/N² for a rotor's own inertia).
fn armature_slot(spec: &Spec, a: &Actuator) -> (Option<Quantity>, f64) {
    let per_rotor = 1.0 / spec.value(&a.gear_ratio).powi(2);
    match a.inertia {
        RotorInertia::Rotor(q) => (Some(q), per_rotor),
        RotorInertia::Armature(q) => (Some(q), 1.0),
        RotorInertia::None if a.rotor_model == RotorModel::Full => (None, per_rotor),
        RotorInertia::None => (None, 1.0),
    }
}

/// The written value of one identified quantity `q` (what it is, its identified value `v` and
/// its scale): a number stays (a reason when `v` differs from it), a parameter takes `v`
/// (recorded in `assigned`), a formula keeps its value (a reason when `v` differs).
fn keep(
    spec: &Spec,
    (what, q, v, scale): (String, Quantity, f64, f64),
    reasons: &mut Vec<String>,
    assigned: &mut BTreeMap<usize, Vec<(String, f64)>>,
) -> f64 {
    match q {
        Quantity::Number(x) => {
            if (v - x).abs() > 1e-6 * scale {
                reasons.push(format!(
                    "{what} is identified as {} where the spec writes {}",
                    short(v),
                    number(x)
                ));
            }
            x
        }
        Quantity::Param { index, negate } => {
            assigned.entry(index).or_default().push((what, if negate { -v } else { v }));
            v
        }
        Quantity::Expr(_) => {
            let x = spec.value(&q);
            if (x - v).abs() > 1e-6 * scale {
                reasons.push(format!(
                    "{what} is written as a formula ({}) of value {}, identified {}",
                    quantity(spec, &q),
                    number(x),
                    short(v)
                ));
            }
            x
        }
    }
}

/// The entries of a symmetric 3 × 3 matrix on and above the diagonal, row by row.
const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// The inertial quantities of link k with what the identification gives them: (what, the
/// spec's quantity, the identified value).
fn slots(spec: &Spec, k: usize, m: f64, c: [f64; 3], ic: [[f64; 3]; 3]) -> Vec<(String, Quantity, f64)> {
    let l = &spec.links[k];
    let mut out = vec![(format!("link {}'s mass", k + 1), l.mass, m)];
    for (j, axis) in ["x", "y", "z"].iter().enumerate() {
        out.push((format!("link {}'s centre of mass {axis}", k + 1), l.com[j], c[j]));
    }
    for (r, col) in UPPER {
        out.push((format!("link {}'s inertia I{}{}", k + 1, r + 1, col + 1), l.inertia[r][col], ic[r][col]));
    }
    out
}

/// The spec of `full`, from `spec` (its text `source`), identified from `data`.
pub fn spec(spec: &Spec, source: &str, data: &str, setup: &Setup, fit: &Fit, full: &Consistent) -> Written {
    let n = spec.links.len();
    let mut reasons = Vec::new();
    // The identified inertials, and the same with the spec's numbers put back ("snapped").
    let mut snapped_pi = Vec::with_capacity(n * PER_LINK);
    let mut assigned: BTreeMap<usize, Vec<(String, f64)>> = BTreeMap::new();
    let link_scales = consistent::link_scales(spec, &super::spec_parameters(spec));
    for (k, &(mass, size)) in link_scales.iter().enumerate() {
        let (m, c, ic) = link_inertials(&link(&full.pi, k));
        let mut kept = Vec::new();
        for (slot, (what, q, v)) in slots(spec, k, m, c, ic).into_iter().enumerate() {
            // A slot's own scale: the link's mass, size, or mass × size².
            let scale = [mass, size, mass * size * size][match slot {
                0 => 0,
                1..=3 => 1,
                _ => 2,
            }];
            kept.push(keep(spec, (what, q, v, scale), &mut reasons, &mut assigned));
        }
        let mut is = [[0.0; 3]; 3];
        for (&(r, col), &v) in UPPER.iter().zip(&kept[4..]) {
            (is[r][col], is[col][r]) = (v, v);
        }
        snapped_pi.extend(inertial_parameters(kept[0], [kept[1], kept[2], kept[3]], is));
    }
    // The drives' armature, viscous and Coulomb friction, after the links'.
    let scales = consistent::scales(spec, &super::spec_parameters(spec));
    let drives = spec.links.iter().enumerate().filter_map(|(k, l)| Some((k, l.actuator.as_ref()?)));
    for (d, (k, a)) in drives.enumerate() {
        let at = n * PER_LINK + 3 * d;
        let (slot, factor) = armature_slot(spec, a);
        let what = |name: &str| format!("link {}'s {name}", k + 1);
        let rotor = if factor == 1.0 { "armature" } else { "rotor inertia" };
        let armature = keep(
            spec,
            (what(rotor), slot.unwrap_or(Quantity::Number(0.0)), full.pi[at] * factor, scales[at] * factor),
            &mut reasons,
            &mut assigned,
        ) / factor;
        let viscous = keep(
            spec,
            (what("viscous friction"), a.viscous, full.pi[at + 1], scales[at + 1]),
            &mut reasons,
            &mut assigned,
        );
        let coulomb = keep(
            spec,
            (what("Coulomb friction"), a.coulomb, full.pi[at + 2], scales[at + 2]),
            &mut reasons,
            &mut assigned,
        );
        snapped_pi.extend([armature, viscous, coulomb]);
    }
    // The structure holds when the snapped set is consistent and still fits the data.
    let chi2 = {
        let scales = consistent::beta_scales(&setup.base_parameters, spec, &super::spec_parameters(spec));
        let weight = consistent::chi2_weights(fit, &scales);
        let b = setup.base_parameters.of(&snapped_pi);
        b.iter().zip(&fit.beta).zip(&weight).map(|((b, t), w)| ((b - t) / w).powi(2)).sum::<f64>()
    };
    // Keeping the numbers may cost what noise explains: a χ² of about the count more.
    let count = setup.base_parameters.count() as f64;
    let limit = full.chi2 + count + 3.0 * (2.0 * count).sqrt();
    let consistent_links = (0..n).all(|k| consistent::is_consistent(&link(&snapped_pi, k), 1e-9));
    let structure_fits = chi2 <= limit && consistent_links;
    if structure_fits {
        reasons.clear();
    } else if reasons.is_empty() {
        reasons.push(format!(
            "with the spec's numbers kept the set no longer fits the data (χ² {chi2:.3e} against {:.3e} without them, {count} base parameters)",
            full.chi2
        ));
    }
    // Each parameter gets one value, and the kinematics keep theirs.
    let mut kin = Vec::new();
    for q in kinematic_quantities(spec) {
        reads(spec, &q, &mut kin);
    }
    let mut new_values: BTreeMap<usize, f64> = BTreeMap::new();
    for (index, uses) in &assigned {
        let v = uses[0].1;
        let name = &spec.parameters[*index].name;
        if let Some((what, w)) =
            uses.iter().find(|(_, w)| (w - v).abs() > 1e-9 * v.abs().max(w.abs()).max(1e-12))
        {
            reasons.push(format!(
                "parameter `{name}` would be {} for {} and {} for {what}",
                short(v),
                uses[0].0,
                short(*w)
            ));
        }
        let old = spec.parameters[*index].value;
        if kin.contains(index) && (v - old).abs() > 1e-9 * old.abs().max(1e-12) {
            reasons.push(format!(
                "parameter `{name}` is also a kinematic quantity (it would change from {} to {})",
                number(old),
                short(v)
            ));
        }
        new_values.insert(*index, v);
    }
    let header = header(spec, data, setup, fit, full);
    if reasons.is_empty() {
        let text = with_values(source, spec, &new_values);
        let note = "# The identified values keep the spec's structure: only parameter values changed, formulas kept.\n";
        Written { text: format!("{header}{note}{text}"), kept_formulas: true, reasons }
    } else {
        let why: String = reasons.iter().map(|r| format!("#   - {r}\n")).collect();
        let note = format!(
            "# Derived form: the identified values leave the spec's structure, which its formulas assume:\n{why}# so this spec keeps the kinematics and the identified inertials, without formulas.\n"
        );
        let text = derived_spec(spec, &full.pi);
        Written { text: format!("{header}{note}{text}"), kept_formulas: false, reasons }
    }
}

/// Six significant digits.
fn short(v: f64) -> String {
    format!("{v:.6e}")
}

fn header(spec: &Spec, data: &str, setup: &Setup, fit: &Fit, full: &Consistent) -> String {
    let mut h = String::new();
    let base = match setup.base() {
        Base::Fixed => "a fixed base (a rig)",
        Base::Moving(_) => "the moving base",
    };
    let _ = writeln!(
        h,
        "# Identified by `leg-codegen identify` from {data} ({} samples) on {base}, starting from `{}`.",
        fit.torques.len(),
        spec.name
    );
    let _ = writeln!(
        h,
        "# Base parameters β = P π, estimate ± standard error (regressor condition number {:.1}):",
        fit.condition
    );
    for (line, (b, se)) in setup.base_parameters.describe().iter().zip(fit.beta.iter().zip(&fit.std_error)) {
        let _ = writeln!(h, "#   {line}: {} ± {:.2e}", short(*b), se);
    }
    let rms: Vec<String> = fit
        .rms
        .iter()
        .zip(&fit.rms_measured)
        .enumerate()
        .map(|(i, (r, m))| format!("q{} {r:.3e} of {m:.3e}", i + 1))
        .collect();
    let _ = writeln!(h, "# Torque residual RMS per joint, N·m (of the RMS measured): {}.", rms.join(", "));
    let _ = writeln!(
        h,
        "# The full set is physically consistent (log-Cholesky pseudo-inertia), the nearest to the spec's among the best consistent fits (χ² {:.3e} for {} base parameters).",
        full.chi2,
        setup.base_parameters.count()
    );
    h
}

/// `source` with the values of parameters `values` replaced, on their own lines.
fn with_values(source: &str, spec: &Spec, values: &BTreeMap<usize, f64>) -> String {
    let edits: Vec<(crate::error::Loc, String)> =
        values.iter().map(|(&index, &v)| (spec.parameters[index].value_loc, number(v))).collect();
    crate::spec::write::edit_scalars(source, &edits)
}

/// A derived-form spec: `spec`'s kinematics, the inertials of `pi` as numbers, no formulas,
/// and the parameters the kinematics still read; written by the one spec writer.
fn derived_spec(spec: &Spec, pi: &[f64]) -> String {
    let mut used = Vec::new();
    for q in kinematic_quantities(spec) {
        reads(spec, &q, &mut used);
    }
    used.sort_unstable();
    used.dedup();
    let renumber = |q: Quantity| match q {
        Quantity::Param { index, negate } => {
            Quantity::Param { index: used.iter().position(|&u| u == index).unwrap_or(index), negate }
        }
        q => q,
    };
    let mut out = spec.clone();
    out.description = spec.description.as_ref().map(|d| format!("{d} (identified, derived form)"));
    out.parameters = used.iter().map(|&i| spec.parameters[i].clone()).collect();
    out.body.shoulder = spec.body.shoulder.map(renumber);
    out.body.gravity = match spec.body.gravity {
        Gravity::Down(g) => Gravity::Down(renumber(g)),
        Gravity::Vector(v) => Gravity::Vector(v.map(renumber)),
    };
    for (k, l) in out.links.iter_mut().enumerate() {
        let (m, c, ic) = link_inertials(&link(pi, k));
        l.tip = l.tip.map(renumber);
        if let Rotation::Rpy(r) = &mut l.rotation {
            *r = r.map(renumber);
        }
        if let Some(sp) = &mut l.spring {
            (sp.stiffness, sp.rest_angle, sp.damping) =
                (renumber(sp.stiffness), renumber(sp.rest_angle), renumber(sp.damping));
        }
        l.limits = l.limits.map(|lim| lim.map(renumber));
        (l.mass, l.com) = (Quantity::Number(m), c.map(Quantity::Number));
        l.inertia = ic.map(|r| r.map(Quantity::Number));
        l.inertia_accepted = None;
    }
    // The drives: their identified values as numbers, gears and laws as they are.
    let mut at = spec.links.len() * PER_LINK;
    for l in out.links.iter_mut() {
        let Some(a) = &mut l.actuator else { continue };
        let armature = Quantity::Number(pi[at] * armature_slot(spec, a).1);
        a.inertia = match a.inertia {
            RotorInertia::Rotor(_) => RotorInertia::Rotor(armature),
            RotorInertia::None if a.rotor_model == RotorModel::Full => RotorInertia::Rotor(armature),
            RotorInertia::Armature(_) | RotorInertia::None => RotorInertia::Armature(armature),
        };
        (a.viscous, a.coulomb) = (Quantity::Number(pi[at + 1]), Quantity::Number(pi[at + 2]));
        a.gear_ratio = renumber(a.gear_ratio);
        a.torque_constant = a.torque_constant.map(renumber);
        if let CoulombLaw::Tanh(eps) = a.coulomb_law {
            a.coulomb_law = CoulombLaw::Tanh(renumber(eps));
        }
        at += 3;
    }
    (out.inputs, out.definitions, out.outputs) = (Vec::new(), Vec::new(), Vec::new());
    out.to_yaml(Placement::Tips, &Notes::default())
}
