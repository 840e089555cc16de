/work/main/target-fw/thumbv7em-none-eabihf/release/deps/leg_firmware-f2bd05192782ccad.d: src/main.rs

/work/main/target-fw/thumbv7em-none-eabihf/release/deps/leg_firmware-f2bd05192782ccad: src/main.rs

src/main.rs:
