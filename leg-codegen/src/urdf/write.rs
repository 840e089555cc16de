//! The spec of an imported chain, as YAML text with every entry's URDF origin in a comment.

use super::ImportOptions;
use super::chain::Chain;
use super::geometry::{M3, V3, rpy};
use super::model::{JointKind, Robot};
use std::fmt::Write;

/// The shortest text that reads back as the same f64 (`{:?}`).
fn num(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v:?}")
}

fn vec3(v: V3) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

/// Entries below 1e-14 of the largest are the rounding of a frame turned by a right angle
/// (cos π/2 = 6e-17), not data: written as 0 so that a reader sees the structure.
fn tidy<const N: usize>(v: [f64; N], largest: f64) -> [f64; N] {
    v.map(|x| if x.abs() < 1e-14 * largest { 0.0 } else { x })
}

/// An inertia tensor as written: exactly symmetric (the mean of its two halves) and tidied.
fn tidy_inertia(m: &M3) -> M3 {
    let largest = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    let sym: M3 = std::array::from_fn(|i| std::array::from_fn(|j| 0.5 * (m[i][j] + m[j][i])));
    sym.map(|r| tidy(r, largest))
}

fn quoted(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

fn rows(out: &mut String, m: &M3, indent: &str) {
    for r in m {
        let _ = writeln!(out, "{indent}- {}", vec3(*r));
    }
}

/// A Rust identifier from `s`: letters, digits and `_`, lower case, not starting with a digit.
pub fn identifier(s: &str) -> String {
    let mut id: String =
        s.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert(0, '_');
    }
    id
}

/// The spec text, and the notes the import has for its user.
pub fn spec(
    robot: &Robot,
    chain: &Chain,
    opts: &ImportOptions,
    file: &str,
    command: &str,
) -> (String, Vec<String>) {
    let mut notes = Vec::new();
    let mut o = String::new();
    let n = chain.joints.len();
    let names: Vec<&str> = chain.joints.iter().map(|m| m.joint.name.as_str()).collect();
    let mass: f64 = chain.joints.iter().map(|m| m.mass).sum();
    let _ = writeln!(
        o,
        "# Imported by leg-codegen from {file} (robot `{}`): the chain from link `{}` to link `{}`.",
        robot.name, opts.base, opts.foot
    );
    let _ = writeln!(o, "# The URDF stays the source: regenerate rather than edit, with");
    let _ = writeln!(o, "#   {command}");
    let _ = writeln!(
        o,
        "# Frames are the URDF's: the body frame is link `{}`'s (R̈0 is the acceleration of its origin),",
        opts.base
    );
    let _ = writeln!(
        o,
        "# gravity is {} in it at identity attitude, and q1..q{n} are the joints",
        vec3(opts.gravity)
    );
    let _ = writeln!(o, "# {} in this order. Moving mass {} kg.", names.join(", "), num(mass));
    let name = opts.name.clone().unwrap_or_else(|| identifier(&format!("{}_{}", robot.name, opts.foot)));
    let _ = writeln!(o, "name: {name}");
    let _ = writeln!(
        o,
        "description: {}",
        quoted(&format!(
            "{}: the chain from `{}` to `{}` ({n} joints), imported from {file}",
            robot.name, opts.base, opts.foot
        ))
    );
    let _ = writeln!(o, "\nbody:");
    let _ = writeln!(o, "  gravity: {}", vec3(opts.gravity));
    if opts.fixed_base {
        let _ = writeln!(o, "  base: fixed                      # the base link is mounted: no body inputs");
    } else {
        let _ = writeln!(o, "  base: moving");
    }
    let _ = writeln!(o, "\nlinks:");
    for (i, m) in chain.joints.iter().enumerate() {
        let j = m.joint;
        let parent = if i == 0 { opts.base.clone() } else { chain.joints[i - 1].joint.child.clone() };
        let _ = writeln!(
            o,
            "  # q{}: joint `{}` ({}), from `{}` to `{}`",
            i + 1,
            j.name,
            j.kind.name(),
            j.parent,
            j.child
        );
        let _ = writeln!(o, "  - name: {}", quoted(&j.name));
        if !m.fixed_before.is_empty() {
            let through: Vec<String> = m.fixed_before.iter().map(|f| format!("`{}`", f.name)).collect();
            let _ = writeln!(
                o,
                "    # placed in `{parent}`'s frame through fixed joint(s) {}",
                through.join(", ")
            );
        }
        let _ = writeln!(
            o,
            "    origin: {{ xyz: {}, rpy: {} }}",
            vec3(m.placement.position),
            vec3(rpy(&m.placement.rotation))
        );
        let _ = writeln!(o, "    axis: {}", vec3(m.axis));
        let parts: Vec<String> = m.links.iter().map(|(l, mass)| format!("`{l}` {} kg", num(*mass))).collect();
        let _ = writeln!(o, "    # the body it moves: {}", parts.join(", "));
        let _ = writeln!(o, "    mass: {}", num(m.mass));
        let com_scale = m.com.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let _ = writeln!(o, "    com: {}", vec3(tidy(m.com, com_scale)));
        let _ = writeln!(o, "    inertia:");
        rows(&mut o, &tidy_inertia(&m.inertia), "      ");
        match (j.kind, j.limits) {
            (JointKind::Revolute, Some([lo, hi])) if lo < hi => {
                let _ = writeln!(o, "    limits: [{}, {}]", num(lo), num(hi));
            }
            (JointKind::Revolute, Some([lo, hi])) => {
                let _ = writeln!(
                    o,
                    "    # <limit lower=\"{}\" upper=\"{}\">: not a range, left out",
                    num(lo),
                    num(hi)
                );
                notes.push(format!(
                    "joint `{}`: its <limit> lower {lo} and upper {hi} are not a range; left out",
                    j.name
                ));
            }
            _ => {}
        }
        if let Some([effort, velocity]) = j.effort_velocity {
            let _ = writeln!(o, "    # <limit effort=\"{}\" velocity=\"{}\">", num(effort), num(velocity));
        }
        if let Some([damping, friction]) = j.dynamics {
            let _ = writeln!(
                o,
                "    # <dynamics damping=\"{}\" friction=\"{}\">: recorded, not in the rigid-body outputs",
                num(damping),
                num(friction)
            );
            if damping != 0.0 || friction != 0.0 {
                notes.push(format!(
                    "joint `{}`: <dynamics damping {damping} friction {friction}> recorded as a comment; it enters no rigid-body output",
                    j.name
                ));
            }
        }
        if let Some(leader) = &j.mimic {
            let _ = writeln!(o, "    # <mimic joint=\"{leader}\">: imported as an independent joint");
        }
        if i + 1 == n {
            let through: Vec<String> = chain.fixed_after.iter().map(|f| format!("`{}`", f.name)).collect();
            let how = if through.is_empty() {
                String::new()
            } else {
                format!(", through fixed joint(s) {}", through.join(", "))
            };
            let offset = if opts.foot_offset == [0.0; 3] {
                String::new()
            } else {
                format!(" plus {} in its frame", vec3(opts.foot_offset))
            };
            let _ = writeln!(o, "    # the foot: link `{}`'s origin{offset}{how}", opts.foot);
            let _ = writeln!(o, "    tip: {}", vec3(chain.foot));
        }
    }
    for j in &chain.mimics {
        notes.push(format!(
            "joint `{}` mimics `{}`: <mimic> is ignored, the kernels take it as an independent joint",
            j.name,
            j.mimic.clone().unwrap_or_default()
        ));
    }
    for tag in ["transmission", "gazebo"] {
        let lines: Vec<String> =
            robot.ignored.iter().filter(|(t, _)| t == tag).map(|(_, at)| at.line.to_string()).collect();
        if !lines.is_empty() {
            notes.push(format!(
                "{} <{tag}> element(s) ignored (they describe no rigid-body property), at line(s) {}",
                lines.len(),
                lines.join(", ")
            ));
        }
    }
    (o, notes)
}
