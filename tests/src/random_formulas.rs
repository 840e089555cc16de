// Seeded random formulas, shared by `tests/build.rs` (which compiles them into a kernel) and
// the property tests (which interpret the same text): `include!`d by both, drawn with the
// generator's own SplitMix64.

/// A random well-formed scalar formula over q1..q4 and the parameters `a`, `b`, kept inside
/// every function's domain (a square root of a square plus a constant, a division by a sum of
/// squares plus a constant), so that both evaluators see finite numbers.
pub fn random_formula(state: &mut leg_codegen::rng::Rng, depth: u32) -> String {
    let pick = |state: &mut leg_codegen::rng::Rng, n: u64| state.next_u64() % n;
    if depth == 0 || pick(state, 4) == 0 {
        return match pick(state, 7) {
            0 => "q1".into(),
            1 => "q2".into(),
            2 => "q3".into(),
            3 => "q4".into(),
            4 => "a".into(),
            5 => "b".into(),
            _ => format!("{:?}", (pick(state, 2000) as f64) / 400.0),
        };
    }
    let sub = |state: &mut leg_codegen::rng::Rng| random_formula(state, depth - 1);
    match pick(state, 13) {
        0 => format!("({} + {})", sub(state), sub(state)),
        1 => format!("({} - {})", sub(state), sub(state)),
        2 | 3 => format!("({} * {})", sub(state), sub(state)),
        4 => {
            let d = sub(state);
            format!("({} / ({d} * {d} + 0.5))", sub(state))
        }
        5 => format!("(-{})", sub(state)),
        6 => format!("sin({} + {})", sub(state), sub(state)),
        7 => format!("cos({} - {})", sub(state), sub(state)),
        8 => {
            let x = sub(state);
            format!("sqrt({x} * {x} + 0.25)")
        }
        9 => format!("abs({})", sub(state)),
        10 => {
            let x = sub(state);
            format!("atan2({}, sqrt({x} * {x} + 1.0))", sub(state))
        }
        11 => format!("{}.powi({})", sub(state), pick(state, 4)),
        _ => format!("asin(0.5 * sin({}))", sub(state)),
    }
}

/// The spec the build script compiles: `count` random formulas as one vector output (the last
/// entries name every input, so the function's signature is fixed).
pub fn random_spec(seed: u64, count: usize) -> String {
    let mut state = leg_codegen::rng::Rng::new(seed);
    let mut text = String::from(
        "name: random_formulas\nparameters:\n  a: 0.7\n  b: -1.3\nbody:\n  gravity: 9.81\n  shoulder: [0, 0, 0]\nlinks:\n",
    );
    for _ in 0..4 {
        text.push_str("  - axis: [0, 0, 1]\n    tip: [0.1, 0, 0]\n    com: [0.05, 0, 0]\n    mass: 1\n    inertia: [0.001, 0.01, 0.01]\n");
    }
    text.push_str("outputs:\n  random:\n    value:\n");
    for _ in 0..count {
        text.push_str(&format!("      - \"{}\"\n", random_formula(&mut state, 5)));
    }
    for q in ["q1", "q2", "q3", "q4"] {
        text.push_str(&format!("      - {q}\n"));
    }
    text
}
