/work/main/target-fw/release/deps/leg_derive-a1a21a165d72a10c.d: /tmp/ci/leg-derive/src/lib.rs

/work/main/target-fw/release/deps/libleg_derive-a1a21a165d72a10c.so: /tmp/ci/leg-derive/src/lib.rs

/tmp/ci/leg-derive/src/lib.rs:
