//! Property tests on stable, in the normal suite: bad input never panics, formulas survive a
//! print → parse round trip, and compiled code agrees with the interpreter on random formulas.

use leg_codegen::formula::{Ast, AstKind, BinOp, parse_formula};
use leg_codegen::{Form, Options, ParamMode, parse_spec};
use proptest::prelude::*;
use std::path::Path;

/// The kernel `tests/build.rs` compiled from seeded random formulas (only `random` is used).
#[allow(dead_code)]
mod random_formulas {
    include!(concat!(env!("OUT_DIR"), "/random_formulas.rs"));
}

const SPEC: &str = include_str!("../../specs/wright1999.yaml");

fn ast() -> impl Strategy<Value = Ast> {
    let node = |k: AstKind| Ast::from(k);
    let leaf = prop_oneof![
        (0u32..100_000).prop_map(move |n| node(AstKind::Num(f64::from(n) / 64.0))),
        prop::sample::select(vec!["q1", "q2", "L3", "x_C2", "alpha_11", "omega0", "I3"])
            .prop_map(move |n| node(AstKind::Var(n.into()))),
    ];
    leaf.prop_recursive(5, 64, 3, move |inner| {
        prop_oneof![
            inner.clone().prop_map(move |a| node(AstKind::Neg(Box::new(a)))),
            (
                prop::sample::select(vec![BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(move |(op, a, b)| node(AstKind::Bin(op, Box::new(a), Box::new(b)))),
            (prop::sample::select(vec!["sin", "cos", "sqrt", "abs"]), inner.clone())
                .prop_map(move |(f, a)| node(AstKind::Call(f.into(), vec![a]))),
            (inner.clone(), inner.clone())
                .prop_map(move |(a, b)| node(AstKind::Call("cross".into(), vec![a, b]))),
            prop::collection::vec(inner, 1..4).prop_map(move |v| node(AstKind::List(v))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn formulas_print_and_parse_back(a in ast()) {
        let text = a.to_string();
        prop_assert_eq!(parse_formula(&text), Ok(a), "text: {}", text);
    }

    #[test]
    fn any_text_is_a_formula_or_an_error(text in "\\PC{0,80}") {
        let _ = parse_formula(&text);
    }

    #[test]
    fn any_text_is_a_spec_or_an_error(text in "\\PC{0,300}") {
        let _ = parse_spec(&text, Path::new("fuzz.yaml"));
    }

}

proptest! {
    // Each case generates two whole kernels: fewer cases (the fuzz target goes further).
    #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_specs_give_errors_or_kernels_never_panics(
        at in 0usize..SPEC.len(),
        cut in 0usize..40,
        insert in "[-+*/()\\[\\]{}:,#0-9a-zA-Z_ \\n]{0,12}",
    ) {
        // Splice random text into the paper's spec and run everything on it.
        let at = (0..=at).rev().find(|&i| SPEC.is_char_boundary(i)).unwrap_or(0);
        let end = (at + cut..=SPEC.len()).find(|&i| SPEC.is_char_boundary(i)).unwrap_or(SPEC.len());
        let text = format!("{}{}{}", &SPEC[..at], insert, &SPEC[end..]);
        if let Ok(spec) = parse_spec(&text, Path::new("mutated.yaml")) {
            for form in [Form::Paper, Form::Derived] {
                let _ = leg_codegen::generate(&spec, &Options { params: ParamMode::Runtime, form, ..Options::default() });
            }
        }
    }
}

#[test]
fn compiled_random_formulas_match_the_interpreter() {
    // 400 seeded random formulas (tests/src/random_formulas.rs), compiled by the build script
    // and interpreted here, at 200 random points: the same operations in the same order, so
    // they agree to the last bit but for sin_cos against separate sin and cos (an ulp).
    let path = Path::new(concat!(env!("OUT_DIR"), "/random_formulas.yaml"));
    let spec = leg_codegen::load_spec(path).expect("the build script wrote it");
    let model =
        leg_codegen::compile(&spec, &leg_codegen::Options { form: Form::Paper, ..Default::default() })
            .expect("compiles");
    let roots = &model.outputs[0].value.nodes;
    let mut rng = leg_codegen::rng::Rng::new(5);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = [rng.sym(3.0), rng.sym(3.0), rng.sym(3.0), rng.sym(3.0)];
        let compiled = random_formulas::random(&q);
        let interpreted = model.graph.eval(roots, &|key| match key {
            leg_codegen::interface::InputKey::State(_, i) => q[i as usize],
            leg_codegen::interface::InputKey::Param(_) => unreachable!("baked"),
        });
        assert_eq!(compiled.len(), interpreted.len());
        for (c, i) in compiled.iter().zip(&interpreted) {
            assert!(c.is_finite() && i.is_finite(), "the formulas stay in their domains: {c} {i}");
            worst = worst.max((c - i).abs() / i.abs().max(1.0));
        }
    }
    eprintln!(
        "400 random formulas at 200 points: largest relative difference compiled vs interpreter {worst:.3e}"
    );
    assert!(worst <= 1e-14);
}
