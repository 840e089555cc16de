/work/main/target-fw/release/deps/leg_codegen-9e8d713dc7c29e9b.d: /tmp/ci/leg-codegen/src/lib.rs /tmp/ci/leg-codegen/src/emit.rs /tmp/ci/leg-codegen/src/error.rs /tmp/ci/leg-codegen/src/formula/mod.rs /tmp/ci/leg-codegen/src/formula/error.rs /tmp/ci/leg-codegen/src/formula/parse.rs /tmp/ci/leg-codegen/src/interface.rs /tmp/ci/leg-codegen/src/ir/mod.rs /tmp/ci/leg-codegen/src/ir/build.rs /tmp/ci/leg-codegen/src/ir/diff.rs /tmp/ci/leg-codegen/src/ir/eval.rs /tmp/ci/leg-codegen/src/ir/metrics.rs /tmp/ci/leg-codegen/src/lower/mod.rs /tmp/ci/leg-codegen/src/lower/formula.rs /tmp/ci/leg-codegen/src/lower/functions.rs /tmp/ci/leg-codegen/src/lower/names.rs /tmp/ci/leg-codegen/src/mechanics/mod.rs /tmp/ci/leg-codegen/src/mechanics/derived.rs /tmp/ci/leg-codegen/src/mechanics/kinematics.rs /tmp/ci/leg-codegen/src/mechanics/linalg.rs /tmp/ci/leg-codegen/src/mechanics/rnea.rs /tmp/ci/leg-codegen/src/rng.rs /tmp/ci/leg-codegen/src/spec/mod.rs /tmp/ci/leg-codegen/src/spec/read.rs /tmp/ci/leg-codegen/src/spec/validate.rs /tmp/ci/leg-codegen/src/spec/yaml.rs /tmp/ci/leg-codegen/src/urdf/mod.rs /tmp/ci/leg-codegen/src/urdf/chain.rs /tmp/ci/leg-codegen/src/urdf/geometry.rs /tmp/ci/leg-codegen/src/urdf/model.rs /tmp/ci/leg-codegen/src/urdf/write.rs

/work/main/target-fw/release/deps/libleg_codegen-9e8d713dc7c29e9b.rlib: /tmp/ci/leg-codegen/src/lib.rs /tmp/ci/leg-codegen/src/emit.rs /tmp/ci/leg-codegen/src/error.rs /tmp/ci/leg-codegen/src/formula/mod.rs /tmp/ci/leg-codegen/src/formula/error.rs /tmp/ci/leg-codegen/src/formula/parse.rs /tmp/ci/leg-codegen/src/interface.rs /tmp/ci/leg-codegen/src/ir/mod.rs /tmp/ci/leg-codegen/src/ir/build.rs /tmp/ci/leg-codegen/src/ir/diff.rs /tmp/ci/leg-codegen/src/ir/eval.rs /tmp/ci/leg-codegen/src/ir/metrics.rs /tmp/ci/leg-codegen/src/lower/mod.rs /tmp/ci/leg-codegen/src/lower/formula.rs /tmp/ci/leg-codegen/src/lower/functions.rs /tmp/ci/leg-codegen/src/lower/names.rs /tmp/ci/leg-codegen/src/mechanics/mod.rs /tmp/ci/leg-codegen/src/mechanics/derived.rs /tmp/ci/leg-codegen/src/mechanics/kinematics.rs /tmp/ci/leg-codegen/src/mechanics/linalg.rs /tmp/ci/leg-codegen/src/mechanics/rnea.rs /tmp/ci/leg-codegen/src/rng.rs /tmp/ci/leg-codegen/src/spec/mod.rs /tmp/ci/leg-codegen/src/spec/read.rs /tmp/ci/leg-codegen/src/spec/validate.rs /tmp/ci/leg-codegen/src/spec/yaml.rs /tmp/ci/leg-codegen/src/urdf/mod.rs /tmp/ci/leg-codegen/src/urdf/chain.rs /tmp/ci/leg-codegen/src/urdf/geometry.rs /tmp/ci/leg-codegen/src/urdf/model.rs /tmp/ci/leg-codegen/src/urdf/write.rs

/work/main/target-fw/release/deps/libleg_codegen-9e8d713dc7c29e9b.rmeta: /tmp/ci/leg-codegen/src/lib.rs /tmp/ci/leg-codegen/src/emit.rs /tmp/ci/leg-codegen/src/error.rs /tmp/ci/leg-codegen/src/formula/mod.rs /tmp/ci/leg-codegen/src/formula/error.rs /tmp/ci/leg-codegen/src/formula/parse.rs /tmp/ci/leg-codegen/src/interface.rs /tmp/ci/leg-codegen/src/ir/mod.rs /tmp/ci/leg-codegen/src/ir/build.rs /tmp/ci/leg-codegen/src/ir/diff.rs /tmp/ci/leg-codegen/src/ir/eval.rs /tmp/ci/leg-codegen/src/ir/metrics.rs /tmp/ci/leg-codegen/src/lower/mod.rs /tmp/ci/leg-codegen/src/lower/formula.rs /tmp/ci/leg-codegen/src/lower/functions.rs /tmp/ci/leg-codegen/src/lower/names.rs /tmp/ci/leg-codegen/src/mechanics/mod.rs /tmp/ci/leg-codegen/src/mechanics/derived.rs /tmp/ci/leg-codegen/src/mechanics/kinematics.rs /tmp/ci/leg-codegen/src/mechanics/linalg.rs /tmp/ci/leg-codegen/src/mechanics/rnea.rs /tmp/ci/leg-codegen/src/rng.rs /tmp/ci/leg-codegen/src/spec/mod.rs /tmp/ci/leg-codegen/src/spec/read.rs /tmp/ci/leg-codegen/src/spec/validate.rs /tmp/ci/leg-codegen/src/spec/yaml.rs /tmp/ci/leg-codegen/src/urdf/mod.rs /tmp/ci/leg-codegen/src/urdf/chain.rs /tmp/ci/leg-codegen/src/urdf/geometry.rs /tmp/ci/leg-codegen/src/urdf/model.rs /tmp/ci/leg-codegen/src/urdf/write.rs

/tmp/ci/leg-codegen/src/lib.rs:
/tmp/ci/leg-codegen/src/emit.rs:
/tmp/ci/leg-codegen/src/error.rs:
/tmp/ci/leg-codegen/src/formula/mod.rs:
/tmp/ci/leg-codegen/src/formula/error.rs:
/tmp/ci/leg-codegen/src/formula/parse.rs:
/tmp/ci/leg-codegen/src/interface.rs:
/tmp/ci/leg-codegen/src/ir/mod.rs:
/tmp/ci/leg-codegen/src/ir/build.rs:
/tmp/ci/leg-codegen/src/ir/diff.rs:
/tmp/ci/leg-codegen/src/ir/eval.rs:
/tmp/ci/leg-codegen/src/ir/metrics.rs:
/tmp/ci/leg-codegen/src/lower/mod.rs:
/tmp/ci/leg-codegen/src/lower/formula.rs:
/tmp/ci/leg-codegen/src/lower/functions.rs:
/tmp/ci/leg-codegen/src/lower/names.rs:
/tmp/ci/leg-codegen/src/mechanics/mod.rs:
/tmp/ci/leg-codegen/src/mechanics/derived.rs:
/tmp/ci/leg-codegen/src/mechanics/kinematics.rs:
/tmp/ci/leg-codegen/src/mechanics/linalg.rs:
/tmp/ci/leg-codegen/src/mechanics/rnea.rs:
/tmp/ci/leg-codegen/src/rng.rs:
/tmp/ci/leg-codegen/src/spec/mod.rs:
/tmp/ci/leg-codegen/src/spec/read.rs:
/tmp/ci/leg-codegen/src/spec/validate.rs:
/tmp/ci/leg-codegen/src/spec/yaml.rs:
/tmp/ci/leg-codegen/src/urdf/mod.rs:
/tmp/ci/leg-codegen/src/urdf/chain.rs:
/tmp/ci/leg-codegen/src/urdf/geometry.rs:
/tmp/ci/leg-codegen/src/urdf/model.rs:
/tmp/ci/leg-codegen/src/urdf/write.rs:
