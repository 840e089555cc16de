//! The whole pipeline, spec text to formatted kernel source in Rust and C, in both forms: errors are fine,
//! panics are not.
#![no_main]

use leg_codegen::{Form, Options, ParamMode};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(spec) = leg_codegen::parse_spec(text, std::path::Path::new("fuzz.yaml")) else { return };
    // Bound the work per input: huge chains or formula sections only slow the fuzzer down.
    if spec.dof() > 6 || text.len() > 64 * 1024 {
        return;
    }
    for form in [Form::Paper, Form::Derived] {
        for params in [ParamMode::Baked, ParamMode::Runtime] {
            let opts = Options { params, form, ..Options::default() };
            let _ = leg_codegen::generate_file(&spec, &opts);
            let _ = leg_codegen::generate_c(&spec, &opts);
        }
    }
});
