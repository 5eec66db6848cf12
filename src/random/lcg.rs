//! The paper's linear congruential generator (Eq. 10) and its normal draws (Eq. 11).
//!
//! Eq. 10 is `x_n = (a·x_{n−1} + c) mod M`, `r_n = x_n / M`, but the paper gives no
//! constants. We use MINSTD (Park & Miller 1988, "Random number generators: good ones
//! are hard to find", CACM 31(10)): **a = 16807 (7⁵), c = 0, M = 2³¹ − 1**, a
//! full-period multiplicative generator with period M − 1 on the states 1..M−1. Because
//! c = 0 and x ≠ 0, `r_n` lies strictly inside (0, 1), so `ln r_n` is always finite.
//!
//! It is offered for faithful reproduction of the paper's method (`generator: lcg`);
//! the default fissure generator is ChaCha8 (see `streams.rs`): MINSTD's 31-bit
//! resolution and lattice structure are poor by modern standards.
//!
//! **Erratum Eq. 11:** the paper writes `μ + σ·√(−2 ln r_n · cos(2π r_n))` with one
//! uniform and the cosine under the root, which is not normal (and is NaN whenever the
//! cosine is negative). The Box–Muller transform needs two independent uniforms:
//! `z = √(−2 ln r1)·cos(2π r2)`, see [`super::dist::box_muller`].

use super::dist::UniformSource;
#[cfg(test)]
use super::dist::box_muller;

/// MINSTD multiplier a = 7⁵ (Eq. 10).
pub const MINSTD_A: u64 = 16_807;
/// MINSTD increment c = 0 (Eq. 10).
pub const MINSTD_C: u64 = 0;
/// MINSTD modulus M = 2³¹ − 1, a Mersenne prime (Eq. 10).
pub const MINSTD_M: u64 = (1 << 31) - 1;

/// Eq. 10 with the MINSTD constants. The state is always in 1..M−1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Minstd {
    x: u64,
}

impl Minstd {
    /// Start from the initial value x0 of Eq. 10. `x0` must be in 1..M−1 (0 is the
    /// fixed point of a multiplicative generator; M ≡ 0).
    pub fn new(x0: u64) -> Result<Self, String> {
        if x0 == 0 || x0 >= MINSTD_M {
            return Err(format!("MINSTD initial value x0 = {x0} must be in 1..{}", MINSTD_M - 1));
        }
        Ok(Minstd { x: x0 })
    }

    /// x0 from the run seed: `x0 = ((seed − 1) mod (M − 1)) + 1` (wrapping subtraction),
    /// so seeds 1..M−1 are used as x0 unchanged (seed 1 gives the classic sequence) and
    /// every seed maps into 1..M−1. Seeds congruent modulo M − 1 give the same sequence.
    pub fn from_run_seed(seed: u64) -> Self {
        Minstd { x: seed.wrapping_sub(1) % (MINSTD_M - 1) + 1 }
    }

    /// The current state x_n.
    pub fn state(&self) -> u64 {
        self.x
    }

    /// Advance one step of Eq. 10 and return the new state x_n. a·x < 2⁴⁶ fits in u64,
    /// so the product is exact.
    pub fn next_state(&mut self) -> u64 {
        self.x = (MINSTD_A * self.x + MINSTD_C) % MINSTD_M;
        self.x
    }
}

impl UniformSource for Minstd {
    /// r_n = x_n / M (Eq. 10), in (0, 1).
    fn next_uniform(&mut self) -> f64 {
        self.next_state() as f64 / MINSTD_M as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_value_from_one() {
        let mut g = Minstd::new(1).unwrap();
        assert_eq!(g.next_state(), 16_807);
        assert_eq!(g.next_state(), 282_475_249);
        assert_eq!(g.next_state(), 1_622_650_073);
    }

    /// Park & Miller's published check: from x0 = 1, x_10000 = 1043618065.
    #[test]
    fn park_miller_ten_thousandth_value() {
        let mut g = Minstd::new(1).unwrap();
        let mut x = 0;
        for _ in 0..10_000 {
            x = g.next_state();
        }
        assert_eq!(x, 1_043_618_065);
    }

    #[test]
    fn run_seed_mapping() {
        assert_eq!(Minstd::from_run_seed(1).state(), 1);
        assert_eq!(Minstd::from_run_seed(12_345).state(), 12_345);
        assert_eq!(Minstd::from_run_seed(MINSTD_M - 1).state(), MINSTD_M - 1);
        assert_eq!(Minstd::from_run_seed(MINSTD_M).state(), 1);
        let x0 = Minstd::from_run_seed(0).state();
        assert!((1..MINSTD_M).contains(&x0));
        assert!(Minstd::new(0).is_err());
        assert!(Minstd::new(MINSTD_M).is_err());
    }

    #[test]
    fn uniforms_are_open_interval() {
        let mut g = Minstd::new(1).unwrap();
        assert_eq!(g.next_uniform(), 16_807.0 / MINSTD_M as f64);
        for _ in 0..100_000 {
            let r = g.next_uniform();
            assert!(r > 0.0 && r < 1.0);
        }
    }

    /// Box–Muller on the LCG: mean 0 and variance 1. n = 100 000 normals: the standard
    /// error of the mean is 1/√n = 0.0032 and of the variance √(2/n) = 0.0045; the
    /// tolerances 0.02 and 0.03 are > 6 standard errors, and the erratum's formula
    /// (cosine under the root) fails them (its values are NaN half of the time).
    #[test]
    fn box_muller_is_standard_normal() {
        let mut g = Minstd::new(2024).unwrap();
        let n = 100_000;
        let z: Vec<f64> = (0..n)
            .map(|_| {
                let r1 = g.next_uniform();
                let r2 = g.next_uniform();
                box_muller(r1, r2)
            })
            .collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var - 1.0).abs() < 0.03, "variance {var}");
        let within_1sd = z.iter().filter(|v| v.abs() < 1.0).count() as f64 / n as f64;
        assert!((within_1sd - 0.682_689).abs() < 0.01, "P(|z|<1) {within_1sd}");
    }
}
