/work/main/target-fw/release/deps/roxmltree-f1741b2c9cb4325e.d: /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/lib.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/parse.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/tokenizer.rs

/work/main/target-fw/release/deps/libroxmltree-f1741b2c9cb4325e.rlib: /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/lib.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/parse.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/tokenizer.rs

/work/main/target-fw/release/deps/libroxmltree-f1741b2c9cb4325e.rmeta: /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/lib.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/parse.rs /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/tokenizer.rs

/root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/lib.rs:
/root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/parse.rs:
/root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/roxmltree-0.21.3/src/tokenizer.rs:
