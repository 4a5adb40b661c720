//! The tests' and benches' pseudo-random numbers: Knuth's 64-bit linear
//! congruential generator, seeded per test so that every run draws the
//! same cases. Public (hidden from the docs) for tests/ and benches/.

pub struct Lcg(pub u64);

impl Lcg {
    fn step(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0
    }

    /// Uniform in [0, 1), from the state's top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.step() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Each coordinate uniform in [lo, hi).
    pub fn vec(&mut self, lo: f64, hi: f64) -> glam::DVec3 {
        glam::DVec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// A uniform unit vector (rejection from the cube's ball shell).
    pub fn direction(&mut self) -> glam::DVec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            if (0.01..1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }

    /// Uniform in 0..n, from the state's top 31 bits.
    pub fn below(&mut self, n: u64) -> u64 {
        (self.step() >> 33) % n
    }
}
