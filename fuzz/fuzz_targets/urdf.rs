//! URDF import on arbitrary text: the first line names the base link, the second the foot
//! link, the rest is the URDF. It may reject it, never panic; what it imports reads back.
#![no_main]

use leg_codegen::urdf::{ImportOptions, import_str};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut lines = text.splitn(3, '\n');
    let (Some(base), Some(foot), Some(urdf)) = (lines.next(), lines.next(), lines.next()) else { return };
    for lock in [false, true] {
        let mut opts = ImportOptions::new(base, foot);
        opts.lock.branches = lock;
        if let Ok(imported) = import_str(urdf, std::path::Path::new("fuzz.urdf"), &opts) {
            // The import verifies its own read-back; the text must also be a spec.
            assert!(leg_codegen::parse_spec(&imported.yaml, std::path::Path::new("fuzz.yaml")).is_ok());
        }
    }
});
