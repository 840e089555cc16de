//! The spec loader on arbitrary bytes: it may reject them, never panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = leg_codegen::parse_spec(text, std::path::Path::new("fuzz.yaml"));
    }
});
