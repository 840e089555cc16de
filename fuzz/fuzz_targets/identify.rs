//! Identification on an arbitrary log, for the paper's leg on a rig: it may refuse the log,
//! never panic or hang; a spec it writes reads back.
#![no_main]

use leg_codegen::identify::Setup;
use leg_codegen::{Base, Spec};
use std::sync::OnceLock;

fn spec() -> &'static (Spec, &'static str, Setup) {
    static S: OnceLock<(Spec, &'static str, Setup)> = OnceLock::new();
    S.get_or_init(|| {
        let text = include_str!("../../specs/wright1999.yaml");
        let spec = leg_codegen::parse_spec(text, "wright1999.yaml".as_ref()).expect("the paper's spec");
        let setup = Setup::new(&spec, Base::Fixed).expect("a rig");
        (spec, text, setup)
    })
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(log) = std::str::from_utf8(data) else { return };
    let (spec, source, setup) = spec();
    let Ok(samples) = setup.read_samples(log) else { return };
    if let Ok(found) = leg_codegen::identify::identify(spec, setup, &samples, source, "fuzz.jsonl") {
        assert!(leg_codegen::parse_spec(&found.spec.text, "identified.yaml".as_ref()).is_ok());
    }
});
