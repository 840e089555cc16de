//! A deterministic random number generator (SplitMix64), so that every run of `check`, the
//! tests and the benchmarks sees the same states. The one copy: the build script of the test
//! crate and the fuzz seeds use it too.
//!
//! Not part of the stable API (see the crate docs): the project's own tests and benchmarks
//! read it, and it changes without notice.

/// SplitMix64.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform number in [-r, r].
    pub fn sym(&mut self, r: f64) -> f64 {
        (2.0 * self.unit() - 1.0) * r
    }

    /// Three numbers uniform in [-r, r].
    pub fn sym3(&mut self, r: f64) -> [f64; 3] {
        [self.sym(r), self.sym(r), self.sym(r)]
    }
}
