//! The declared interface: signatures that depend on the output, the joint count and the base
//! only; the NaN contract each function states; every attitude form and the fixed base against
//! the reference, and the same physical state through every form.

use leg_codegen::interface::InputKey;
use leg_codegen::interface::{STANDARD, Standard};
use leg_codegen::state::{AttitudeValue, State};
use leg_codegen::validate::check::{Settings, check};
use leg_codegen::validate::reference::Chain;
use leg_codegen::{Attitude, Base, Form, Options, ParamMode, Spec};
use leg_kernel::{Down, Euler321, Quaternion, RotationMatrix};
use leg_tests::{
    AttitudeInput, Outputs, Worst, against_reference, flat, spec, states, typed, vec_of, wright,
};
use quote::ToTokens;
use std::collections::BTreeMap;

leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    attitude = quaternion,
    module = by_quaternion
);
leg_derive::leg_kernel!(
    spec = "../specs/wright1999.yaml",
    form = derived,
    attitude = rotation_matrix,
    module = by_matrix
);
leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, attitude = down, module = by_down);
leg_derive::leg_kernel!(spec = "../specs/wright1999.yaml", form = derived, base = fixed, module = on_a_rig);

/// Every function's signature in the generated source, by name.
fn signatures(spec: &Spec, opts: &Options) -> BTreeMap<String, String> {
    let file: syn::File =
        syn::parse_str(&leg_codegen::generate(spec, opts).expect("generates").source).expect("parses");
    file.items
        .into_iter()
        .filter_map(|item| match item {
            syn::Item::Fn(f) => Some((f.sig.ident.to_string(), f.sig.to_token_stream().to_string())),
            _ => None,
        })
        .collect()
}

/// A 4-joint signature with the joint count `n` in place of 4 (`[T ; 4]`; the 3-vectors and the
/// joint state's alias have none to change).
fn with_joints(sig: &str, n: usize) -> String {
    // The regressor is 10 columns per joint.
    sig.replace("; 40]", &format!("; {}]", 10 * n)).replace("; 4]", &format!("; {n}]"))
}

#[test]
fn signatures_depend_on_the_output_the_joint_count_and_the_base_only() {
    let derived = Options { form: Form::Derived, ..Options::default() };
    let paper = wright();
    // Simplification differs in each: g = 0 folds the gravity terms to zero and frees them of
    // the attitude; the off-axis leg has no zero block in H; planar3 and the quadruped have
    // three joints, the build.rs example two.
    let legs: Vec<(&str, Spec, Options)> = vec![
        ("wright1999 derived", paper.clone(), derived.clone()),
        ("wright1999 paper form", paper.clone(), Options::default()),
        ("wright1999 with g = 0", paper.with_parameter("g", 0.0).expect("g"), derived.clone()),
        (
            "wright1999 with massless foot inertia",
            paper.with_parameter("I4_11", 0.0).expect("I4_11"),
            derived.clone(),
        ),
        ("wright1999_offaxis", spec("wright1999_offaxis"), derived.clone()),
        ("planar3", spec("planar3"), derived.clone()),
        ("quadruped", spec("quadruped"), derived.clone()),
        (
            "two_link (examples/build-rs)",
            leg_codegen::load_spec(
                concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/build-rs/leg.yaml").as_ref(),
            )
            .expect("loads"),
            derived.clone(),
        ),
    ];
    let reference = signatures(&legs[0].1, &legs[0].2);
    // g = 0 makes the derived gravity terms constant: the attitude argument stays.
    assert!(
        reference["gravity_terms"].contains("attitude : & Attitude < T >"),
        "{}",
        reference["gravity_terms"]
    );
    let mut compared = 0;
    for (label, spec, opts) in &legs {
        let sigs = signatures(spec, opts);
        for s in STANDARD.iter().filter(|s| s.derived && !s.actuators_only()) {
            // The paper form has what the spec writes (no regressor: the paper has none).
            if opts.form == Form::Paper && !sigs.contains_key(s.name) {
                continue;
            }
            let (Some(want), Some(got)) = (reference.get(s.name), sigs.get(s.name)) else {
                panic!("{label}: `{}` missing", s.name);
            };
            assert_eq!(got, &with_joints(want, spec.dof()), "{label}: `{}`", s.name);
            compared += 1;
        }
    }
    eprintln!("{compared} signatures of {} legs equal to the paper leg's, up to the joint count", legs.len());
    // Runtime parameters add `p` in front, nothing else.
    let runtime = signatures(&paper, &Options { params: ParamMode::Runtime, ..derived.clone() });
    for (name, sig) in &reference {
        let want = match sig.contains("> ()") {
            true => sig.replace("> ()", "> (p : & Params < T >)"),
            false => sig.replacen(" (", " (p : & Params < T > , ", 1),
        };
        assert_eq!(runtime[name], want, "{name}");
    }
    // A fixed base drops the body arguments and only them.
    let fixed = signatures(&paper, &derived.clone().on(Base::Fixed));
    assert_eq!(
        fixed["inverse_dynamics"],
        reference["inverse_dynamics"].replace("body : & Body < T > , ", ""),
        "{}",
        fixed["inverse_dynamics"]
    );
    assert!(!fixed.contains_key("body_motion_terms") && !fixed.contains_key("body_rotation"));
}

/// For every output of `model` and every input entry of its signature: a NaN in an entry the
/// output reads (its doc's "Inputs read") makes some entry of the output NaN; a NaN in any
/// other entry changes nothing.
fn nan_contract(label: &str, model: &leg_codegen::Model, x: &State) -> (usize, usize) {
    let (mut read, mut unread) = (0, 0);
    for o in &model.outputs {
        let nodes = &o.value.nodes;
        let used = model.graph.used_inputs(nodes);
        let clean = model.graph.eval(nodes, &|k| x.input(k).unwrap_or(0.0));
        let entries: Vec<InputKey> = o
            .args
            .iter()
            .flat_map(|a| a.groups())
            .flat_map(|g| (0..16u8).map(move |i| InputKey::State(g, i)))
            .filter(|&k| x.input(k).is_some())
            .collect();
        for key in entries {
            let poisoned =
                model.graph.eval(nodes, &|k| if k == key { f64::NAN } else { x.input(k).unwrap_or(0.0) });
            if used.contains(&key) {
                assert!(
                    poisoned.iter().any(|v| v.is_nan()),
                    "{label}: `{}` reads {key:?} but NaN there does not show",
                    o.name
                );
                read += 1;
            } else {
                assert_eq!(
                    poisoned, clean,
                    "{label}: `{}` does not read {key:?} yet changes with it",
                    o.name
                );
                unread += 1;
            }
        }
    }
    (read, unread)
}

#[test]
fn a_nan_in_what_a_function_reads_shows_and_nothing_else_matters() {
    let mut total = (0, 0);
    for name in ["wright1999", "wright1999_offaxis", "planar3", "quadruped"] {
        let spec = spec(name);
        let chain = Chain::from_spec(&spec);
        let mut x = states(&chain, spec.body.base, 1, 3).remove(0);
        x.declared = leg_tests::declared_inputs(&leg_tests::samples(&Chain::from_spec(&wright()), 1, 3)[0]);
        for form in [Form::Paper, Form::Derived] {
            let model = leg_codegen::compile(&spec, &leg_codegen::Options { form, ..Default::default() })
                .expect("compiles");
            let (r, u) = nan_contract(&format!("{name} {form:?}"), &model, &x);
            total = (total.0 + r, total.1 + u);
        }
    }
    eprintln!("NaN contract: {} entries read (NaN shows), {} not read (no effect)", total.0, total.1);
    // Both halves of the contract were exercised.
    assert!(total.0 > 0 && total.1 > 0);
    // The compiled code keeps IEEE semantics: NaN in q1 reaches the yaw row of inverse dynamics.
    use leg_kernel::wright1999 as leg;
    let x = leg::JointState { q: [f64::NAN, 0.4, -0.8, 0.3], qd: [0.0; 4] };
    let tau = leg::inverse_dynamics(
        &x,
        &[0.0; 4],
        &leg::Body::at_rest(Euler321([0.0; 3])),
        &leg::GroundForce([0.0; 3]),
    );
    assert!(tau.iter().any(|t| t.is_nan()), "{tau:?}");
    // The mass matrix does not read q1 (H depends on q2..q4 only): NaN there cannot reach it.
    assert!(leg::mass_matrix(&x.q).iter().flatten().all(|h| h.is_finite()));
}

/// Calls every derived function a kernel on a moving base has, with attitude type `$a`.
macro_rules! call_moving {
    ($k:ident, $a:ty, $x:expr, [$($extra:tt)*]) => {{
        use $k as k;
        let a = typed::<f64, 4, $a>($x);
        #[allow(unused_mut)]
        let mut out: Outputs = vec![
            ("mass_matrix", flat(k::mass_matrix(&a.q))),
            ("velocity_terms", vec_of(k::velocity_terms(&a.state))),
            ("gravity_terms", vec_of(k::gravity_terms(&a.q, &a.attitude))),
            ("ground_torques_body", vec_of(k::ground_torques_body(&a.q, &a.force))),
            ("body_motion_terms", vec_of(k::body_motion_terms(&a.state, &a.body))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force))),
            ("forward_dynamics", vec_of(k::forward_dynamics(&a.state, &a.tau, &a.body, &a.force))),
            ("shoulder_force", vec_of(k::shoulder_force(&a.state, &a.qdd, &a.body, &a.force))),
            ("shoulder_torque", vec_of(k::shoulder_torque(&a.state, &a.qdd, &a.body, &a.force))),
            ("joint_wrenches", flat(k::joint_wrenches(&a.state, &a.qdd, &a.body, &a.force))),
        ];
        call_moving!(@extra k, a, out, $($extra)*);
        out
    }};
    (@extra $k:ident, $a:ident, $out:ident, rotation) => {
        $out.push(("body_rotation", flat($k::body_rotation(&$a.attitude))));
    };
    (@extra $k:ident, $a:ident, $out:ident,) => {};
}

fn leg_on(base: Base, n: usize) -> (Chain, Vec<State>) {
    let chain = Chain::from_spec(&wright());
    let xs = states(&chain, base, n, 31);
    (chain, xs)
}

#[test]
fn every_attitude_form_and_the_fixed_base_match_the_reference() {
    let (chain, xs) = leg_on(Base::Moving(Attitude::Quaternion), 2000);
    against_reference(&chain, &xs, 1e-10, "quaternion", |x| {
        call_moving!(by_quaternion, Quaternion<f64>, x, [rotation])
    });
    let (chain, xs) = leg_on(Base::Moving(Attitude::RotationMatrix), 2000);
    against_reference(&chain, &xs, 1e-10, "rotation matrix", |x| {
        call_moving!(by_matrix, RotationMatrix<f64>, x, [rotation])
    });
    let (chain, xs) = leg_on(Base::Moving(Attitude::Down), 2000);
    against_reference(&chain, &xs, 1e-10, "gravity direction", |x| call_moving!(by_down, Down<f64>, x, []));
    let (chain, xs) = leg_on(Base::Fixed, 2000);
    against_reference(&chain, &xs, 1e-10, "fixed base", |x| {
        use on_a_rig as k;
        let a = typed::<f64, 4, ()>(x);
        vec![
            ("mass_matrix", flat(k::mass_matrix(&a.q))),
            ("gravity_terms", vec_of(k::gravity_terms(&a.q))),
            ("inverse_dynamics", vec_of(k::inverse_dynamics(&a.state, &a.qdd, &a.force))),
            ("forward_dynamics", vec_of(k::forward_dynamics(&a.state, &a.tau, &a.force))),
            ("shoulder_force", vec_of(k::shoulder_force(&a.state, &a.qdd, &a.force))),
            ("joint_wrenches", flat(k::joint_wrenches(&a.state, &a.qdd, &a.force))),
        ]
    });
    // And `check`, every standard output, every leg, every base.
    for name in ["wright1999", "wright1999_offaxis", "planar3", "quadruped"] {
        let spec = spec(name);
        for base in Attitude::ALL.map(Base::Moving).into_iter().chain([Base::Fixed]) {
            let report = check(&spec, &leg_codegen::Options::derived().on(base), &Settings::new(200, 5))
                .expect("checks");
            for r in &report.outputs {
                assert!(r.passed(&[]), "{name} on {base:?}: {} {:?}", r.name, r.verdict);
            }
        }
    }
}

/// Inverse dynamics of the paper's leg with attitude type `A`.
type InverseDynamics<A> = fn(
    &leg_kernel::JointState<f64, 4>,
    &[f64; 4],
    &leg_kernel::BodyMotion<f64, A>,
    &leg_kernel::GroundForce<f64>,
) -> [f64; 4];

#[test]
fn one_physical_state_gives_the_same_torques_in_every_attitude_form() {
    // The Euler angles of each state, turned into the quaternion, matrix and gravity direction
    // of the same attitude (nalgebra's conversions, not the generator's): four kernels, one
    // answer. Tolerance: the forms' different rounding of the same rotation, 1e-13 of |τ|.
    let chain = Chain::from_spec(&wright());
    let mut w = Worst::new("τ through quaternion, matrix, down vs Euler (relative)", 1e-13);
    for (k, x) in leg_tests::samples(&chain, 2000, 41).iter().enumerate() {
        let euler = x.attitude.euler().expect("Euler");
        let id = |attitude: AttitudeValue| State { attitude, ..x.clone() };
        let g = chain.gravity;
        let want = {
            let a = typed::<f64, 4, Euler321<f64>>(x);
            leg_kernel::wright1999_derived::inverse_dynamics(&a.state, &a.qdd, &a.body, &a.force)
        };
        let q = id(AttitudeValue::from_euler(euler, Base::Moving(Attitude::Quaternion), g));
        let m = id(AttitudeValue::from_euler(euler, Base::Moving(Attitude::RotationMatrix), g));
        let d = id(AttitudeValue::from_euler(euler, Base::Moving(Attitude::Down), g));
        fn tau<A: AttitudeInput<f64>>(x: &State, f: InverseDynamics<A>) -> [f64; 4] {
            let a = typed::<f64, 4, A>(x);
            f(&a.state, &a.qdd, &a.body, &a.force)
        }
        let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for got in [
            tau::<Quaternion<f64>>(&q, by_quaternion::inverse_dynamics),
            tau::<RotationMatrix<f64>>(&m, by_matrix::inverse_dynamics),
            tau::<Down<f64>>(&d, by_down::inverse_dynamics),
        ] {
            w.see_all(&got, &want, scale, k);
        }
    }
    w.assert();
    // The forms that need no trigonometry do none.
    let ops = |attitude| {
        let opts = Options::derived().on(Base::Moving(attitude));
        let model = leg_codegen::compile(&wright(), &opts).expect("compiles");
        let id = model.standard(leg_codegen::interface::Id::InverseDynamics).expect("inverse dynamics");
        model.graph.op_counts(&id.value.nodes)
    };
    let (e, q, m, d) = (
        ops(Attitude::Euler321),
        ops(Attitude::Quaternion),
        ops(Attitude::RotationMatrix),
        ops(Attitude::Down),
    );
    eprintln!("inverse dynamics: Euler {e}; quaternion {q}; matrix {m}; down {d}");
    assert_eq!((e.trig, q.trig, m.trig, d.trig), (6, 4, 4, 4), "the joint angles' four sin/cos only");
    let standard = Standard::get("gravity_terms").expect("standard");
    assert_eq!(standard.args(Base::Fixed).len(), 1);
}

#[test]
fn urdf_style_origins_and_a_z_up_world_give_the_same_kernel() {
    // The same leg written two ways. Kernels taking the attitude as a rotation matrix: body →
    // world is R in the z-down world and diag(1, −1, −1)·R in the z-up world (the same body,
    // the world rolled by π). Every standard output but the attitude's own must agree, each to
    // its declared tolerance: rpy = (0, −π/2, −π/2) gives 6.1e-17 where the matrix has exact
    // zeros (cos(π/2) in f64), which forward dynamics amplifies by cond(H) (measured 2.2e-13;
    // the other outputs within 6.4e-15).
    let load = |p: &str| {
        leg_codegen::load_spec(format!("{}/{p}", env!("CARGO_MANIFEST_DIR")).as_ref()).expect("loads")
    };
    let by_matrix = Base::Moving(Attitude::RotationMatrix);
    let down = load("../specs/quadruped.yaml");
    let up = load("specs/quadruped_urdf_style.yaml");
    let chain = Chain::from_spec(&down);
    let opts = Options::derived().on(by_matrix);
    let (a, b) = (
        leg_codegen::compile(&down, &opts).expect("compiles"),
        leg_codegen::compile(&up, &opts).expect("compiles"),
    );
    let names: Vec<&str> = a.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, b.outputs.iter().map(|o| o.name.as_str()).collect::<Vec<_>>());
    let mut worst: Vec<Worst> = a
        .outputs
        .iter()
        .map(|o| {
            Worst::new(
                format!("URDF-style vs today's form: {}", o.name),
                o.standard.map_or(1e-10, |s| s.tolerance.0),
            )
        })
        .collect();
    for (k, x) in states(&chain, by_matrix, 2000, 17).iter().enumerate() {
        let AttitudeValue::Matrix(r) = x.attitude else { panic!("matrix attitude") };
        let flipped = State {
            attitude: AttitudeValue::Matrix([r[0], r[1].map(|v| -v), r[2].map(|v| -v)]),
            ..x.clone()
        };
        let (va, vb) = (
            leg_codegen::validate::check::evaluate(&a, x),
            leg_codegen::validate::check::evaluate(&b, &flipped),
        );
        for (j, (ya, yb)) in va.iter().zip(&vb).enumerate() {
            if names[j] != "body_rotation" {
                worst[j].see_all(yb, ya, ya.iter().fold(1e-3f64, |m, v| m.max(v.abs())), k);
            }
        }
    }
    let failed: Vec<&&str> = worst
        .iter()
        .zip(&names)
        .filter(|(w, n)| **n != "body_rotation" && !w.report())
        .map(|(_, n)| n)
        .collect();
    assert!(failed.is_empty(), "outputs that differ: {failed:?}");
}

/// The struct expressions `Type { field: value, … }` in `file` built for `ty`, as field lists.
fn struct_literals(file: &syn::File, ty: &str) -> Vec<Vec<String>> {
    struct Find<'a> {
        ty: &'a str,
        found: Vec<Vec<String>>,
    }
    impl<'ast> syn::visit::Visit<'ast> for Find<'_> {
        fn visit_expr_struct(&mut self, e: &'ast syn::ExprStruct) {
            if e.path.segments.last().is_some_and(|s| s.ident == self.ty) {
                let fields = e
                    .fields
                    .iter()
                    .map(|f| match &f.member {
                        syn::Member::Named(i) => i.to_string(),
                        syn::Member::Unnamed(i) => i.index.to_string(),
                    })
                    .collect();
                self.found.push(fields);
            }
            syn::visit::visit_expr_struct(self, e);
        }
    }
    let mut find = Find { ty, found: Vec::new() };
    syn::visit::visit_file(&mut find, file);
    find.found
}

#[test]
fn output_groups_agree_with_the_kernel_crates_structs_field_by_field() {
    // The interface's table names each group's struct and fields; leg-interface defines the
    // structs (output.rs) and leg-kernel packs them into lanes (batch.rs). Each must have the
    // group's fields in order, each of its member's shape, and every packing must move every
    // field.
    let read = |p: &str| {
        let text =
            std::fs::read_to_string(format!("{}/../{p}", env!("CARGO_MANIFEST_DIR"))).expect("the source");
        syn::parse_file(&text).expect("parses")
    };
    let (output, batch) = (read("leg-interface/src/output.rs"), read("leg-kernel/src/batch.rs"));
    for group in leg_codegen::interface::GROUPS {
        let def = output
            .items
            .iter()
            .find_map(|i| match i {
                syn::Item::Struct(s) if s.ident == group.kernel_type => Some(s),
                _ => None,
            })
            .unwrap_or_else(|| panic!("leg-kernel has no struct `{}`", group.kernel_type));
        let fields: Vec<(String, String)> = def
            .fields
            .iter()
            .map(|f| {
                let name = f.ident.as_ref().map(|i| i.to_string()).unwrap_or_default();
                (name, f.ty.to_token_stream().to_string().replace(' ', ""))
            })
            .collect();
        let want: Vec<(String, String)> = group
            .standards()
            .zip(group.fields)
            .map(|(s, f)| (f.to_string(), s.shape.rust_type().replace(' ', "")))
            .collect();
        assert_eq!(fields, want, "`{}`'s fields and their shapes", group.kernel_type);
        // Every struct literal of the type (Default, gather, lane) names every field, in order.
        let names: Vec<String> = want.iter().map(|(n, _)| n.clone()).collect();
        let literals: Vec<Vec<String>> = struct_literals(&output, group.kernel_type)
            .into_iter()
            .chain(struct_literals(&batch, group.kernel_type))
            .collect();
        assert_eq!(literals.len(), 3, "`{}`: Default, gather and lane", group.kernel_type);
        for l in literals {
            assert_eq!(l, names, "`{}`: a struct literal misses or reorders a field", group.kernel_type);
        }
    }
}
