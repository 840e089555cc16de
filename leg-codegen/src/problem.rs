//! What can be wrong with an input, by cause: one variant per cause (bindgen's way), each
//! printed as the sentence a user reads. A [`crate::Diagnostic`] places one of these at a
//! line and column; formulas have their own ([`crate::formula::FormulaError`]).

use crate::spec::Base;
use crate::spec::validate::InertiaViolation;
use std::fmt;

/// The text cannot be read at all.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Syntax {
    /// Not UTF-8 at this place.
    NotUtf8 {
        /// The first bad byte.
        byte: u8,
    },
    /// Larger than the largest input read.
    TooLarge {
        /// The limit, MiB.
        limit_mib: u64,
    },
    /// The YAML does not parse (the parser's message).
    Yaml(String),
    /// The XML does not parse (the parser's message).
    Xml(String),
    /// A spec file with nothing in it.
    Empty,
    /// A second YAML document.
    SecondDocument,
    /// A YAML alias.
    Alias,
}

impl fmt::Display for Syntax {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Syntax::NotUtf8 { byte } => {
                write!(f, "not UTF-8 text: byte 0x{byte:02x} here is not valid UTF-8")
            }
            Syntax::TooLarge { limit_mib } => {
                write!(f, "the file is larger than {limit_mib} MiB, the largest input read")
            }
            Syntax::Yaml(m) => write!(f, "malformed YAML: {m}"),
            Syntax::Xml(m) => write!(f, "malformed XML: {m}"),
            Syntax::Empty => write!(f, "the spec file is empty"),
            Syntax::SecondDocument => write!(f, "a spec file holds one YAML document; found a second one"),
            Syntax::Alias => {
                write!(f, "YAML aliases (*name) are not supported in specs; write the value out")
            }
        }
    }
}

/// The spec's structure is not what the schema asks for. `what` names the place (`link 2
/// `mass``, `` `body` ``).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Schema {
    /// A required key is absent.
    Missing {
        /// Where.
        what: String,
        /// The key.
        key: &'static str,
    },
    /// A key the schema does not have.
    Unknown {
        /// Where.
        what: String,
        /// The key.
        key: String,
        /// The nearest known key.
        suggestion: Option<String>,
    },
    /// A key given twice.
    Duplicate {
        /// Where.
        what: String,
        /// The key.
        key: String,
        /// The line of the first.
        first: Option<u32>,
    },
    /// A value of the wrong kind.
    Kind {
        /// What it is.
        what: String,
        /// What it must be (`a mapping`, `a list of 3`).
        expected: String,
        /// What it is (`a scalar`).
        found: &'static str,
    },
    /// A list of the wrong length.
    Length {
        /// What it is.
        what: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// Not a number.
    Number {
        /// What it is.
        what: String,
        /// The text.
        text: String,
    },
    /// A number that is not finite.
    NotFinite {
        /// What it is.
        what: String,
        /// The text.
        text: String,
    },
    /// A number outside f32's normal range.
    OutsideF32 {
        /// What it is.
        what: String,
        /// The text.
        text: String,
    },
    /// A quantity that is neither a number, a parameter nor a formula of parameters.
    Quantity {
        /// What it is.
        what: String,
        /// The text.
        text: String,
        /// The nearest parameter.
        suggestion: Option<String>,
    },
    /// A formula of parameters that does not evaluate (its message).
    QuantityFormula {
        /// What it is.
        what: String,
        /// The text.
        text: String,
        /// Why.
        why: String,
    },
    /// A formula of parameters whose value is not finite.
    QuantityValue {
        /// What it is.
        what: String,
        /// The text.
        text: String,
        /// Its value.
        value: f64,
    },
    /// One of a set of words.
    Choice {
        /// What it is.
        what: String,
        /// The words.
        options: Vec<&'static str>,
        /// What is written.
        found: String,
        /// The nearest word.
        suggestion: Option<String>,
    },
    /// A name that is not an identifier where one must be.
    Name {
        /// Where.
        what: String,
        /// The name.
        name: String,
    },
    /// `name` is not a Rust identifier.
    SpecName {
        /// The name.
        name: String,
    },
    /// Keys of a mapping that must be plain names.
    KeyNotPlain {
        /// Where.
        what: String,
    },
    /// A name defined twice (parameters, inputs, definitions and outputs share one space).
    DefinedTwice {
        /// The name.
        name: String,
        /// The line of the first.
        first: u32,
    },
    /// A formula given as a mapping.
    FormulaMapping,
    /// `unchecked` on a definition.
    UncheckedDefinition {
        /// The definition.
        name: String,
    },
    /// An input's size that is not 1 to 64.
    InputSize {
        /// Where.
        what: String,
        /// The size written.
        found: f64,
    },
    /// `links` is empty.
    NoLinks,
    /// More links than supported.
    TooManyLinks {
        /// How many.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A link placed both by its `origin` and by the one before it.
    PlacedTwice {
        /// The link, from 1.
        link: usize,
        /// What else places it.
        other: String,
    },
    /// The first joint placed by nothing.
    NoShoulder,
    /// A joint placed by nothing.
    Unplaced {
        /// The link before it, from 1.
        link: usize,
    },
    /// The last link without a `tip`.
    NoFoot {
        /// The last link, from 1.
        link: usize,
    },
    /// Both `rotation` and `origin.rpy`.
    RotatedTwice {
        /// Where.
        what: String,
    },
    /// An attitude on a fixed base.
    FixedAttitude,
    /// Two keys of which one at most may be given.
    Exclusive {
        /// Where.
        what: String,
        /// The first key.
        first: &'static str,
        /// The second key.
        second: &'static str,
        /// Why.
        why: &'static str,
    },
    /// A key (or a key's value) that needs another, or that the rest makes meaningless.
    Requires {
        /// Where.
        what: String,
        /// What is written (`coulomb_law: tanh`).
        given: &'static str,
        /// What it needs, or why it does not apply.
        needs: &'static str,
    },
}

impl fmt::Display for Schema {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let hint = |f: &mut fmt::Formatter<'_>, s: &Option<String>| match s {
            Some(s) => write!(f, " (did you mean `{s}`?)"),
            None => Ok(()),
        };
        match self {
            Schema::Missing { what, key } => write!(f, "{what} has no `{key}`"),
            Schema::Unknown { what, key, suggestion } => {
                write!(f, "unknown key `{key}` in {what}")?;
                hint(f, suggestion)
            }
            Schema::Duplicate { what, key, first } => {
                write!(f, "duplicate key `{key}` in {what}")?;
                match first {
                    Some(line) => write!(f, " (first at line {line})"),
                    None => Ok(()),
                }
            }
            Schema::Kind { what, expected, found } => write!(f, "{what} must be {expected}, found a {found}"),
            Schema::Length { what, expected, found } => {
                write!(f, "{what} must have {expected} entries, found {found}")
            }
            Schema::Number { what, text } => write!(f, "{what} must be a number, found `{text}`"),
            Schema::NotFinite { what, text } => write!(f, "{what} is not finite: `{text}`"),
            Schema::OutsideF32 { what, text } => write!(
                f,
                "{what}: `{text}` is outside f32's range (0, or magnitudes from 1.2e-38 to 3.4e38): kernels run in f32 as well as f64"
            ),
            Schema::Quantity { what, text, suggestion } => {
                write!(f, "{what}: `{text}` is neither a number nor a parameter")?;
                hint(f, suggestion)
            }
            Schema::QuantityFormula { what, text, why } => {
                write!(f, "{what}: `{text}` is not a formula of parameters: {why}")
            }
            Schema::QuantityValue { what, text, value } => {
                write!(f, "{what}: `{text}` is {value}, not a finite number")
            }
            Schema::Choice { what, options, found, suggestion } => {
                write!(f, "{what} is one of {}, found `{found}`", options.join(", "))?;
                hint(f, suggestion)
            }
            Schema::Name { what, name } => {
                write!(f, "`{name}` in {what} is not a valid name (letters, digits, `_`)")
            }
            Schema::SpecName { name } => write!(f, "`name` must be a Rust identifier, found `{name}`"),
            Schema::KeyNotPlain { what } => write!(f, "keys of {what} must be plain names"),
            Schema::DefinedTwice { name, first } => {
                write!(f, "`{name}` is defined twice (first at line {first})")
            }
            Schema::FormulaMapping => write!(f, "a formula must be a string or a list, found a mapping"),
            Schema::UncheckedDefinition { name } => write!(
                f,
                "`unchecked` is for outputs (`check` validates outputs), not for the definition `{name}`"
            ),
            Schema::InputSize { what, found } => {
                write!(f, "{what}: the size must be a whole number from 1 to 64, found {found}")
            }
            Schema::NoLinks => write!(f, "`links` is empty: a leg needs at least one joint"),
            Schema::TooManyLinks { count, limit } => write!(
                f,
                "`links` has {count} links: at most {limit} are supported (docs/contract.md, \"Limits\": the derivation's cost grows with the square of the joints)"
            ),
            Schema::PlacedTwice { link, other } => {
                write!(f, "link {link}'s `origin` places its joint, and so does {other}: keep one")
            }
            Schema::NoShoulder => {
                write!(f, "`body` has no `shoulder`, and link 1 has no `origin` to place the first joint")
            }
            Schema::Unplaced { link } => {
                write!(
                    f,
                    "link {link} has no `tip`, and link {} has no `origin` to place its joint",
                    link + 1
                )
            }
            Schema::NoFoot { link } => {
                write!(f, "link {link} has no `tip`: the last link's tip is the foot point")
            }
            Schema::RotatedTwice { what } => {
                write!(f, "{what} has both `rotation` and `origin.rpy`: keep one")
            }
            Schema::FixedAttitude => {
                write!(f, "a fixed base has no attitude: its frame is the world (drop `body.attitude`)")
            }
            Schema::Exclusive { what, first, second, why } => {
                write!(f, "{what} has both `{first}` and `{second}`: keep one ({why})")
            }
            Schema::Requires { what, given, needs } => write!(f, "{what}: {given} {needs}"),
        }
    }
}

/// A physical rule a value breaks.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Physics {
    /// A value that must not be negative.
    Negative {
        /// What it is.
        what: String,
        /// How it reads (`m2 = -1.5`).
        value: String,
        /// The rule.
        rule: &'static str,
    },
    /// A value that must be greater than zero (or, for a gear ratio, not zero).
    NotPositive {
        /// What it is.
        what: String,
        /// How it reads.
        value: String,
        /// The rule.
        rule: &'static str,
    },
    /// Beyond the largest magnitude a spec may hold.
    Magnitude {
        /// What it is (with its text, if a formula or parameter).
        what: String,
        /// The value.
        value: f64,
        /// The limit.
        max: f64,
        /// Its unit.
        unit: &'static str,
    },
    /// An inertia no rigid body has.
    Inertia {
        /// Whose.
        what: String,
        /// The rule broken.
        violation: InertiaViolation,
    },
    /// `inertia_accepted` on a consistent inertia.
    NeedlessAcceptance {
        /// The link.
        what: String,
    },
    /// A matrix that is not a rotation.
    Rotation {
        /// What it is.
        what: String,
        /// The largest |A Aᵀ − 1| entry.
        orthonormality: f64,
        /// The determinant.
        det: f64,
    },
    /// An axis that is not a unit vector.
    Axis {
        /// What it is.
        what: String,
        /// Its length.
        length: f64,
    },
    /// Joint limits that are not a range.
    Limits {
        /// What they are.
        what: String,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// A negative mass in a URDF.
    NegativeMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
    },
}

impl fmt::Display for Physics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Physics::Negative { what, value, rule } => write!(f, "{what}: {value} is negative ({rule})"),
            Physics::NotPositive { what, value, rule } => {
                write!(f, "{what}: {value} is not allowed ({rule})")
            }
            Physics::Magnitude { what, value, max, unit } => write!(
                f,
                "{what}: {value:e} {unit} is beyond the largest magnitude a spec may hold, {max:e} {unit} (docs/contract.md, \"Limits\"): check the units"
            ),
            Physics::Inertia { what, violation } => write!(f, "{what} {violation}"),
            Physics::NeedlessAcceptance { what } => write!(
                f,
                "{what} has `inertia_accepted`, but its inertia is physically consistent: drop the key"
            ),
            Physics::Rotation { what, orthonormality, det } => write!(
                f,
                "{what} is not a rotation matrix (orthonormality error {orthonormality:.3e}, determinant {det})"
            ),
            Physics::Axis { what, length } => {
                write!(f, "{what} must be a unit vector, its length is {length}")
            }
            Physics::Limits { what, lower, upper } => {
                write!(f, "{what}: the lower limit {lower} must be below the upper limit {upper}")
            }
            Physics::NegativeMass { link, mass } => write!(f, "link `{link}` has a negative mass {mass}"),
        }
    }
}

/// What a URDF holds, or the chain asked of it, that cannot be imported.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Urdf {
    /// A joint an actuator overlay names that the URDF does not have.
    UnknownJoint {
        /// The name.
        joint: String,
        /// The nearest joint of the URDF.
        suggestion: Option<String>,
    },
    /// The root element is not `<robot>`.
    Root {
        /// The root's tag.
        found: String,
    },
    /// An element without its `name`.
    Nameless {
        /// The tag.
        tag: &'static str,
    },
    /// A link or joint defined twice.
    Twice {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
        /// The line of the first.
        first: u32,
    },
    /// An attribute that is not the numbers it must be.
    Numbers {
        /// The element.
        tag: String,
        /// The attribute.
        attr: String,
        /// `a finite number`, `3 finite numbers`.
        expected: String,
        /// The text.
        found: String,
    },
    /// A required attribute missing.
    MissingAttribute {
        /// The element.
        tag: String,
        /// The attribute.
        attr: &'static str,
        /// A present attribute that may be its misspelling.
        misspelt: Option<String>,
    },
    /// A required child element missing.
    MissingElement {
        /// Where (`link `x`'s <inertial>`).
        what: String,
        /// The element.
        element: &'static str,
    },
    /// A joint without `type`.
    NoType {
        /// The joint.
        joint: String,
    },
    /// A joint type URDF does not have.
    UnknownType {
        /// The joint.
        joint: String,
        /// The type written.
        found: String,
        /// The nearest type.
        suggestion: Option<String>,
    },
    /// A joint without its parent or child link.
    NoEnd {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        end: &'static str,
    },
    /// A joint's link that the URDF does not have.
    NoSuchLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        end: &'static str,
        /// The link.
        link: String,
        /// The nearest link.
        suggestion: Option<String>,
    },
    /// A link that is the child of two joints.
    NotATree {
        /// The link.
        link: String,
        /// The joints.
        joints: (String, String),
    },
    /// The base or foot link asked for is not in the URDF.
    UnknownLink {
        /// `base` or `foot`.
        role: &'static str,
        /// The name.
        name: String,
        /// The nearest link.
        suggestion: Option<String>,
    },
    /// A joint to lock that the URDF does not have.
    UnknownLock {
        /// The name.
        name: String,
        /// The nearest joint.
        suggestion: Option<String>,
    },
    /// No path from base down to foot.
    NoPath {
        /// The base.
        base: String,
        /// The foot.
        foot: String,
        /// Where going up from the foot ends.
        root: String,
    },
    /// A joint on the chain the kernels cannot take.
    JointKind {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
        /// The base.
        base: String,
        /// The foot.
        foot: String,
    },
    /// A joint locked at a value its kind cannot take.
    LockValue {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
    },
    /// No revolute or continuous joint on the path.
    NoJoint {
        /// The base.
        base: String,
        /// The foot.
        foot: String,
    },
    /// A moving joint branching off a body of the chain.
    Branch {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
        /// The link it hangs from.
        parent: String,
        /// The chain joint whose body that is.
        body_of: String,
    },
    /// A chain without mass.
    NoMass {
        /// The base.
        base: String,
        /// The foot.
        foot: String,
        /// The chain's links.
        links: Vec<String>,
    },
    /// A moving joint on a vehicle's body that leads to none of its feet.
    BodyBranch {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: &'static str,
        /// The body link it hangs from.
        parent: String,
    },
    /// A link with mass outside the subtree of a vehicle's base.
    AboveBase {
        /// The link.
        link: String,
        /// Its mass, kg.
        mass: f64,
        /// The base.
        base: String,
    },
    /// A vehicle's foot given twice.
    FootTwice {
        /// The foot link.
        foot: String,
    },
    /// A joint with a zero axis.
    ZeroAxis {
        /// The joint.
        joint: String,
    },
}

impl fmt::Display for Urdf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let hint =
            |s: &Option<String>| s.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
        match self {
            Urdf::UnknownJoint { joint, suggestion } => {
                write!(f, "the URDF has no joint `{joint}`{}", hint(suggestion))
            }
            Urdf::Root { found } => write!(f, "a URDF's root element is <robot>, found <{found}>"),
            Urdf::Nameless { tag } => write!(f, "a <{tag}> has no `name`"),
            Urdf::Twice { what, name, first } => {
                write!(f, "{what} `{name}` is defined twice (first at line {first})")
            }
            Urdf::Numbers { tag, attr, expected, found } => {
                write!(f, "<{tag}> `{attr}` must be {expected}, found \"{found}\"")
            }
            Urdf::MissingAttribute { tag, attr, misspelt } => {
                write!(f, "<{tag}> has no `{attr}`")?;
                match misspelt {
                    Some(m) => write!(f, " (is `{m}` a misspelling of it?)"),
                    None => Ok(()),
                }
            }
            Urdf::MissingElement { what, element } if *element == "inertia" => {
                write!(f, "{what} has no <inertia> (URDF requires one; write zeros for a point mass)")
            }
            Urdf::MissingElement { what, element } => write!(f, "{what} has no <{element}>"),
            Urdf::NoType { joint } => write!(f, "joint `{joint}` has no `type`"),
            Urdf::UnknownType { joint, found, suggestion } => {
                write!(f, "joint `{joint}` has an unknown type `{found}`{}", hint(suggestion))
            }
            Urdf::NoEnd { joint, end } => write!(f, "joint `{joint}` has no <{end} link=\"...\">"),
            Urdf::NoSuchLink { joint, end, link, suggestion } => {
                write!(f, "joint `{joint}`'s {end} `{link}` is not a link of the URDF{}", hint(suggestion))
            }
            Urdf::NotATree { link, joints: (a, b) } => {
                write!(f, "link `{link}` is the child of joints `{a}` and `{b}`: a URDF is a tree")
            }
            Urdf::UnknownLink { role, name, suggestion } => {
                write!(f, "the {role} link `{name}` is not a link of the URDF{}", hint(suggestion))
            }
            Urdf::UnknownLock { name, suggestion } => {
                write!(f, "`--lock {name}`: the URDF has no joint `{name}`{}", hint(suggestion))
            }
            Urdf::NoPath { base, foot, root } => write!(
                f,
                "no path from the base link `{base}` down to the foot link `{foot}`: going up from the foot ends at `{root}`, the URDF's root, without passing `{base}` (the base must be an ancestor of the foot)"
            ),
            Urdf::JointKind { joint, kind, base, foot } => write!(
                f,
                "joint `{joint}` between `{base}` and `{foot}` is {kind}: a leg's kernels take revolute and continuous joints (fixed ones are merged; lock it with `--lock {joint}`)"
            ),
            Urdf::LockValue { joint, kind } => {
                write!(f, "joint `{joint}` is {kind}: it can be locked at 0 only")
            }
            Urdf::NoJoint { base, foot } => {
                write!(f, "the path from `{base}` to `{foot}` has no revolute or continuous joint")
            }
            Urdf::Branch { joint, kind, parent, body_of } => write!(
                f,
                "joint `{joint}` ({kind}) branches off the chain at link `{parent}`, on the body that joint `{body_of}` moves: a leg's kernels model one serial chain; lock it (`--lock {joint}` at 0, `--lock {joint}=VALUE`, or `--lock` alone for every branch), or choose a foot beyond it"
            ),
            Urdf::NoMass { base, foot, links } => write!(
                f,
                "the chain from `{base}` to `{foot}` has no mass: none of its links ({}) has an <inertial> with a mass",
                links.iter().map(|l| format!("`{l}`")).collect::<Vec<_>>().join(", ")
            ),
            Urdf::BodyBranch { joint, kind, parent } => write!(
                f,
                "joint `{joint}` ({kind}) moves on the vehicle's body (at link `{parent}`) but leads to none of the feet: give a foot beyond it (`--feet`), or lock it (`--lock {joint}`, or `--lock` alone for every such joint)"
            ),
            Urdf::AboveBase { link, mass, base } => write!(
                f,
                "link `{link}` ({mass} kg) is not below the base `{base}`: a vehicle is its base's subtree; give the URDF's root as the base"
            ),
            Urdf::FootTwice { foot } => write!(f, "foot `{foot}` is given twice"),
            Urdf::ZeroAxis { joint } => write!(f, "joint `{joint}` has a zero axis"),
        }
    }
}

/// A name formulas or the generated code cannot have.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Naming {
    /// A definition or output named as a built-in.
    Builtin {
        /// The name.
        name: String,
    },
    /// A parameter or input named as a built-in.
    Shadows {
        /// `parameter` or `input`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A name the generated code uses for itself.
    Reserved {
        /// `parameter` or `input`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// An input whose type name every kernel has.
    TypeName {
        /// The input.
        input: String,
        /// Its type's name.
        ty: String,
    },
}

impl fmt::Display for Naming {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Naming::Builtin { name } => write!(f, "`{name}` is a built-in name and cannot be redefined"),
            Naming::Shadows { what, name } => {
                write!(f, "{what} `{name}` has the name of a built-in (docs/spec.md lists them): rename it")
            }
            Naming::Reserved { what, name } => {
                write!(f, "{what} `{name}` has a name the generated code uses for itself: rename it")
            }
            Naming::TypeName { input, ty } => {
                write!(f, "input `{input}` would be the type `{ty}`, which every kernel has: rename it")
            }
        }
    }
}

/// What a kernel asked of a spec cannot have.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Kernel {
    /// A standard output the kernel's base does not have.
    Unavailable {
        /// The output.
        output: String,
        /// Why.
        because: &'static str,
    },
    /// The spec's formulas that the kernel needs read what the kernel's base lacks.
    Lacking {
        /// The names read, each once, in the order first read.
        names: Vec<String>,
        /// How many reads in all.
        uses: usize,
        /// The kernel's base.
        base: Base,
        /// Whether the kernel is of the paper form (the derived form would serve).
        paper: bool,
    },
    /// The paper form of a spec with actuators.
    PaperActuators {
        /// The first link declaring one.
        link: String,
    },
    /// A constant not finite or beyond f32's range, in an output.
    Constant {
        /// The output.
        output: String,
        /// The constant.
        value: f64,
        /// Where it comes from.
        from: &'static str,
    },
}

/// What is wrong with a vehicle spec's legs (docs/spec.md, "Vehicles").
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Vehicle {
    /// A leg's spec file that cannot be read, or that has errors of its own.
    LegSpec {
        /// The leg.
        leg: String,
        /// The file, as the vehicle names it.
        file: String,
        /// What reading it said (its own errors, located in it).
        message: String,
    },
    /// A leg gives neither or both of `spec` and `mirror`.
    Source {
        /// The leg.
        leg: String,
    },
    /// `mirror` names no leg declared before this one.
    MirrorOf {
        /// The name written.
        name: String,
        /// The nearest leg declared before.
        suggestion: Option<String>,
    },
    /// More legs, or joints in all, than a vehicle kernel may have.
    TooLarge {
        /// What is counted.
        what: &'static str,
        /// How many there are.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A vehicle spec given where a leg's is read.
    NotALeg,
    /// A leg spec whose kernel a vehicle cannot take yet.
    LegUnsupported {
        /// The leg.
        leg: String,
        /// Why.
        because: &'static str,
    },
}

impl fmt::Display for Vehicle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Vehicle::LegSpec { leg, file, message } => {
                write!(f, "leg `{leg}`: its spec `{file}` cannot be used: {message}")
            }
            Vehicle::Source { leg } => write!(
                f,
                "leg `{leg}` needs exactly one of `spec` (a leg spec's file, or the spec inline) and `mirror` (the name of a leg declared before it, reflected in the body's sagittal plane)"
            ),
            Vehicle::MirrorOf { name, suggestion } => {
                write!(f, "`mirror: {name}` names no leg declared before this one")?;
                match suggestion {
                    Some(s) => write!(f, "; did you mean `{s}`?"),
                    None => write!(f, "; declare the leg it reflects first"),
                }
            }
            Vehicle::TooLarge { what, count, max } => {
                write!(f, "the vehicle has {count} {what}; a vehicle kernel may have at most {max}")
            }
            Vehicle::LegUnsupported { leg, because } => write!(f, "leg `{leg}`: {because}"),
            Vehicle::NotALeg => write!(
                f,
                "this is a vehicle spec (its top-level key is `vehicle`), and a leg's spec is read here: `check`, `generate` and `eval` take vehicles (docs/spec.md, \"Vehicles\")"
            ),
        }
    }
}

/// What is wrong with a simulation scenario (`leg-codegen simulate`), beyond its schema.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Scenario {
    /// A name that is not one of the choices.
    Choice {
        /// What it is.
        what: String,
        /// The name given.
        value: String,
        /// The names allowed.
        allowed: &'static [&'static str],
    },
    /// Something only a moving base has, given for a leg on a fixed base.
    FixedBase {
        /// What it is.
        what: String,
    },
    /// Exactly one of two keys must be given.
    OneOf {
        /// Where.
        what: String,
        /// The two keys.
        keys: [&'static str; 2],
        /// How many of them are given (0 or 2).
        given: usize,
    },
    /// A value the rest of the scenario does not determine.
    Needs {
        /// What it is.
        what: String,
        /// Why it must be given.
        why: &'static str,
    },
    /// More steps than one run may take.
    Steps {
        /// duration / dt.
        steps: f64,
        /// The limit.
        max: f64,
    },
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scenario::Choice { what, value, allowed } => {
                write!(f, "{what}: `{value}` is not one of {}", allowed.join(", "))
            }
            Scenario::FixedBase { what } => write!(
                f,
                "{what}: the spec's leg is on a fixed base (its body is the world), so its scenario has no body motion; remove it, or simulate a spec with a moving base"
            ),
            Scenario::OneOf { what, keys: [a, b], given } => {
                let found = if *given == 0 { "neither is" } else { "both are" };
                write!(f, "{what}: give exactly one of `{a}` and `{b}` ({found})")
            }
            Scenario::Needs { what, why } => write!(f, "{what} must be given: {why}"),
            Scenario::Steps { steps, max } => write!(
                f,
                "duration / dt is {steps:e} steps, more than the {max:e} one run may take: a longer dt or a shorter duration"
            ),
        }
    }
}

impl fmt::Display for Kernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Kernel::Unavailable { output, because } => {
                write!(f, "`{output}` is a standard output this kernel does not have: {because}")
            }
            Kernel::Lacking { names, uses, base, paper } => {
                let shown = names.iter().take(6).map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
                let more =
                    if names.len() > 6 { format!(" and {} more", names.len() - 6) } else { String::new() };
                write!(f, "the spec's formulas that this kernel needs read ")?;
                match base {
                    Base::Fixed => write!(
                        f,
                        "the body's attitude or motion ({shown}{more}: {uses} uses), which a fixed base does not have"
                    )?,
                    Base::Moving(a) => write!(
                        f,
                        "{shown}{more} ({uses} uses), which the `{}` attitude form does not give",
                        a.name()
                    )?,
                }
                if *paper {
                    write!(
                        f,
                        "; the derived form (`--derived`, `form = derived`) derives every standard output for it from the spec's kinematics"
                    )?;
                }
                Ok(())
            }
            Kernel::PaperActuators { link } => write!(
                f,
                "`{link}` declares an actuator, which the paper form's formulas (a rigid leg's, eqs 18-24) do not model: generate the derived form (`--derived`, `form = derived`, `Options::derived()`), which includes gears, rotors and friction"
            ),
            Kernel::Constant { output, value, from } => write!(
                f,
                "output `{output}` needs the constant {value:e} ({from}), which is not finite or is beyond f32's range (3.4e38): kernels run in f32 as well as f64"
            ),
        }
    }
}

/// What is wrong with data: a line of states for `eval`, a logged sample for `identify`, or
/// the log as a whole. `line` and `field` say where; the kind says what.
#[derive(Debug, Clone, PartialEq)]
pub struct DataProblem {
    /// The line, from 1 (`None` for the data as a whole).
    pub line: Option<usize>,
    /// The JSON field concerned, if one is.
    pub field: Option<String>,
    /// What is wrong.
    pub kind: Data,
}

/// What is wrong with a line (or a log) of data; see [`DataProblem`] for where.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Data {
    /// The log is larger than the largest input read.
    TooLarge {
        /// The limit, MiB.
        limit_mib: u64,
    },
    /// A line longer than the longest read.
    TooLong {
        /// Its length, bytes.
        bytes: usize,
        /// The limit, bytes.
        limit: usize,
    },
    /// Not UTF-8.
    NotUtf8 {
        /// The bad byte's position in the line, from 1.
        at: usize,
        /// The byte.
        byte: u8,
    },
    /// A blank line.
    Blank,
    /// Not a JSON object (the parser's message).
    NotJson(String),
    /// The field given twice.
    Twice,
    /// A field no kernel input has.
    Unknown {
        /// The nearest field the kernel takes.
        suggestion: Option<String>,
    },
    /// Another attitude form than the kernel's.
    OtherAttitude {
        /// The form the kernel takes.
        takes: String,
    },
    /// The body's attitude or motion, given to a fixed-base kernel.
    FixedBody,
    /// A field the selected outputs read, absent.
    Missing,
    /// The time stamp `t` is not a number.
    TimeStamp {
        /// What it is, cut short.
        found: String,
    },
    /// An entry that is not a finite number.
    NotNumber {
        /// What it is.
        found: String,
    },
    /// A rotation matrix not given as 3 rows of 3.
    Rows,
    /// Not an array.
    NotArray {
        /// The numbers it must hold.
        len: usize,
    },
    /// An array of the wrong length.
    Length {
        /// The numbers it must hold.
        expected: usize,
        /// The numbers it holds.
        found: usize,
    },
    /// A quaternion or direction that is not a unit vector.
    NotUnit {
        /// Its length.
        length: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// A matrix that is not a rotation.
    NotRotation {
        /// The largest |M Mᵀ − 1| entry.
        worst: f64,
        /// det M.
        det: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// A logged sample without the measured torques.
    NoTorque,
    /// A stance entry that is neither 0 nor 1.
    Stance {
        /// The entry, from 1.
        entry: usize,
        /// Its value.
        value: f64,
    },
    /// An entry beyond the largest a log may hold.
    Magnitude {
        /// The entry, from 1.
        entry: usize,
        /// Its value.
        value: f64,
        /// The limit.
        max: f64,
        /// The unit.
        unit: &'static str,
    },
    /// An output that is not finite at the line's state.
    NotFinite {
        /// The output.
        output: String,
        /// Its first non-finite entry.
        value: f64,
    },
}

impl Data {
    /// This problem, of `field`.
    pub fn of(self, field: impl Into<String>) -> DataProblem {
        DataProblem { line: None, field: Some(field.into()), kind: self }
    }
}

impl From<Data> for DataProblem {
    fn from(kind: Data) -> DataProblem {
        DataProblem { line: None, field: None, kind }
    }
}

impl DataProblem {
    /// The same problem, at `line`.
    pub fn at(self, line: usize) -> DataProblem {
        DataProblem { line: Some(line), ..self }
    }

    /// What is wrong, without the line (which `eval` gives as its own key).
    pub fn message(&self) -> String {
        let field = self.field.as_deref().unwrap_or("?");
        match &self.kind {
            Data::TooLarge { limit_mib } => {
                format!("the log is larger than {limit_mib} MiB, the largest input read")
            }
            Data::TooLong { bytes, limit } => {
                format!("the line is {bytes} bytes long, over the limit of {limit}")
            }
            Data::NotUtf8 { at, byte } => format!("not UTF-8: byte {at} (0x{byte:02x}) is not valid UTF-8"),
            Data::Blank => "the line is blank: every line is one state".into(),
            Data::NotJson(m) => format!("not a JSON object: {m}"),
            Data::Twice => format!("field `{field}` is given twice"),
            Data::Unknown { suggestion } => {
                let hint = suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
                format!("unknown field `{field}`{hint}")
            }
            Data::OtherAttitude { takes } => {
                format!("field `{field}` is another attitude form: this kernel takes `{takes}`")
            }
            Data::FixedBody => {
                format!("field `{field}`: a fixed-base kernel takes no body attitude or motion")
            }
            Data::Missing => format!("field `{field}` is missing"),
            Data::TimeStamp { found } => {
                format!("field `{field}` (the time stamp) must be a number, found {found}")
            }
            Data::NotNumber { found } => format!("field `{field}` holds a non-number: {found}"),
            Data::Rows => format!("field `{field}` must be 3 rows of 3 numbers"),
            Data::NotArray { len } => format!("field `{field}` must be an array of {len} numbers"),
            Data::Length { expected, found } => {
                format!("field `{field}` must have {expected} numbers, found {found}")
            }
            Data::NotUnit { length, tolerance } => {
                format!(
                    "field `{field}`: its length is {length:e}, not 1 (to {tolerance:e}): give a unit vector"
                )
            }
            Data::NotRotation { worst, det, tolerance } => format!(
                "field `{field}`: not a rotation matrix: M Mᵀ differs from the identity by {worst:e}, det M = {det:e} (to {tolerance:e})"
            ),
            Data::NoTorque => "no `tau` (the measured joint torques)".into(),
            Data::Stance { entry, value } => format!(
                "field `{field}` entry {entry} is {value}: a foot is held (1) or free (0), nothing between"
            ),
            Data::Magnitude { entry, value, max, unit } => format!(
                "`{field}` entry {entry} is {value:e} {unit}, beyond the largest a log may hold ({max:e} {unit}): check the units"
            ),
            Data::NotFinite { output, value } => format!(
                "output `{output}` is {value} at this state: an input is too large for f64 (or, for forward dynamics, the mass matrix is singular there)"
            ),
        }
    }
}

impl fmt::Display for DataProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(n) => write!(f, "line {n}: {}", self.message()),
            None => f.write_str(&self.message()),
        }
    }
}
