//! A small deterministic generator for test states (no dependency): a 64-bit linear
//! congruential generator, uniform in [-1, 1). Included by path by the tests that draw random
//! states, so they do not compile the whole `common` module.

pub struct Lcg(pub u64);

impl Lcg {
    /// The next number, uniform in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
