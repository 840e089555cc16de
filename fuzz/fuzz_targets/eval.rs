//! `eval` on arbitrary bytes as its standard input, for the paper's leg in the derived form: it
//! answers every line, each with a state's outputs or an error, never panics.
#![no_main]

use std::sync::OnceLock;

fn evaluator() -> &'static leg_codegen::eval::Evaluator {
    static E: OnceLock<leg_codegen::eval::Evaluator> = OnceLock::new();
    E.get_or_init(|| {
        let spec = leg_codegen::parse_spec(include_str!("../../specs/wright1999.yaml"), "wright1999.yaml".as_ref())
            .expect("the paper's spec");
        let outputs = ["inverse_dynamics", "mass_matrix", "forward_dynamics", "foot_position"].map(String::from);
        leg_codegen::eval::Evaluator::new(&spec, &leg_codegen::Options::derived(), Some(&outputs)).expect("an evaluator")
    })
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let mut out = Vec::new();
    let _ = leg_codegen::eval::eval_stream(evaluator(), data, &mut out);
    // One answer per line read.
    let lines = data.split(|&b| b == b'\n').count() - usize::from(data.ends_with(b"\n") || data.is_empty());
    assert_eq!(out.iter().filter(|&&b| b == b'\n').count(), lines);
});
