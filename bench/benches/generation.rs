//! `cargo bench -p leg-bench --bench generation`: the generator's own speed on the paper's spec.
//! "every kernel" is what `leg-kernel` expands from `specs/wright1999.yaml`: the paper form
//! baked, the paper form with runtime parameters, and the derived form (the `leg_kernel!`
//! expansions, from reading the file to the token stream handed to rustc); "formatted" adds
//! prettyplease, as the CLI and the build.rs builder write files.

use criterion::{Criterion, criterion_group, criterion_main};
use leg_codegen::{Form, Options, ParamMode};
use std::hint::black_box;
use std::path::Path;

const SPEC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/wright1999.yaml");

/// The three kernels `leg-kernel` generates from the paper's spec.
const KERNELS: [(ParamMode, Form); 3] =
    [(ParamMode::Baked, Form::Paper), (ParamMode::Runtime, Form::Paper), (ParamMode::Baked, Form::Derived)];

fn generation(c: &mut Criterion) {
    let mut g = c.benchmark_group("generation");
    g.sample_size(20);
    let input = leg_codegen::Input::Spec(SPEC.into());
    g.bench_function("every kernel of the paper's spec (macro expansions)", |b| {
        b.iter(|| {
            for (params, form) in KERNELS {
                let opts = Options { params, form, ..Options::default() };
                black_box(leg_codegen::expand(&input, None, &opts).expect("the spec generates"));
            }
        })
    });
    let spec = leg_codegen::load_spec(Path::new(SPEC)).expect("the spec loads");
    g.bench_function("one kernel, derived form, formatted file", |b| {
        b.iter(|| {
            let opts = Options { form: Form::Derived, ..Options::default() };
            black_box(leg_codegen::generate_file(&spec, &opts).expect("the spec generates"))
        })
    });
    g.bench_function("parse and validate the spec", |b| {
        b.iter(|| black_box(leg_codegen::load_spec(Path::new(SPEC)).expect("the spec loads")))
    });
    g.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
