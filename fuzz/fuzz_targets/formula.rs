//! The formula parser on arbitrary text: it may reject it, never panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = leg_codegen::formula::parse_formula(text);
    }
});
