/work/main/target-fw/thumbv7em-none-eabihf/release/deps/leg_kernel-d15fabb0ed6d8091.d: /tmp/ci/leg-kernel/src/lib.rs /tmp/ci/leg-kernel/src/batch.rs /tmp/ci/leg-kernel/src/checked.rs /tmp/ci/leg-kernel/src/ik.rs /tmp/ci/leg-kernel/src/input.rs /tmp/ci/leg-kernel/src/scalar.rs /tmp/ci/specs/wright1999.yaml /tmp/ci/specs/planar3.yaml /tmp/ci/specs/quadruped.yaml /tmp/ci/specs/wright1999_offaxis.yaml

/work/main/target-fw/thumbv7em-none-eabihf/release/deps/libleg_kernel-d15fabb0ed6d8091.rlib: /tmp/ci/leg-kernel/src/lib.rs /tmp/ci/leg-kernel/src/batch.rs /tmp/ci/leg-kernel/src/checked.rs /tmp/ci/leg-kernel/src/ik.rs /tmp/ci/leg-kernel/src/input.rs /tmp/ci/leg-kernel/src/scalar.rs /tmp/ci/specs/wright1999.yaml /tmp/ci/specs/planar3.yaml /tmp/ci/specs/quadruped.yaml /tmp/ci/specs/wright1999_offaxis.yaml

/work/main/target-fw/thumbv7em-none-eabihf/release/deps/libleg_kernel-d15fabb0ed6d8091.rmeta: /tmp/ci/leg-kernel/src/lib.rs /tmp/ci/leg-kernel/src/batch.rs /tmp/ci/leg-kernel/src/checked.rs /tmp/ci/leg-kernel/src/ik.rs /tmp/ci/leg-kernel/src/input.rs /tmp/ci/leg-kernel/src/scalar.rs /tmp/ci/specs/wright1999.yaml /tmp/ci/specs/planar3.yaml /tmp/ci/specs/quadruped.yaml /tmp/ci/specs/wright1999_offaxis.yaml

/tmp/ci/leg-kernel/src/lib.rs:
/tmp/ci/leg-kernel/src/batch.rs:
/tmp/ci/leg-kernel/src/checked.rs:
/tmp/ci/leg-kernel/src/ik.rs:
/tmp/ci/leg-kernel/src/input.rs:
/tmp/ci/leg-kernel/src/scalar.rs:
/tmp/ci/specs/wright1999.yaml:
/tmp/ci/specs/planar3.yaml:
/tmp/ci/specs/quadruped.yaml:
/tmp/ci/specs/wright1999_offaxis.yaml:
