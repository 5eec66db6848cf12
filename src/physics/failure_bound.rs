//! A cheap, exact test that an averaged stress *cannot* meet the fracture criteria
//! (Eq. 8–9, `physics::fracture`), so that the nonlocal average (`nonlocal_strength`)
//! need not be formed for the particles far from failure.
//!
//! ## Why it is exact
//! An average σ̄ = Σ w_k σ_k with w_k ≥ 0, Σ w_k = 1 (the bell-weighted mean, over
//! particles or over blocks that are themselves volume means) is a convex combination
//! of the stresses it gathers. Both criteria are "a convex function of σ reaches a
//! strength":
//! * Eq. 8: σ1, the largest eigenvalue of the stress (in-plane and σzz), is convex.
//! * Eq. 9 with tension positive: (σ1 − σ3)/2 + (σ1 + σ3)/2·sin φ ≥ c·cos φ, whose left
//!   side is (1 + sin φ)/2·σ1 − (1 − sin φ)/2·σ3: convex for 0 ≤ sin φ ≤ 1, since σ1 is
//!   convex and σ3 (the smallest eigenvalue) concave.
//!
//! By Jensen, f(σ̄) ≤ Σ w_k f(σ_k) ≤ max_k f(σ_k). So with the peaks over the gathered
//! stresses, P1 = max σ1, PA = max (σ1 − σ3)/2 and PB = max (σ1 + σ3)/2, a particle whose
//! strength exceeds P1 (tension) and PA + PB·sin φ (shear) cannot fail, whatever the
//! weights. (The shear check's extra condition σ3 < 0 only makes failure rarer.) The
//! peaks over a superset of the stresses gathered are a bound too, which is what lets
//! a whole block of particles share one.
//!
//! ## Not in the paper
//! An optimisation only: a particle that the bound lets through is judged on its full
//! average exactly as before, and one that it stops could not have failed. A relative
//! margin of 1e-9 keeps rounding in the average from ever crossing the bound.

use super::fracture::{Strength, principal_extremes};

/// The peaks over a set of stresses of the convex parts of Eq. 8–9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressPeaks {
    /// max σ1.
    pub sigma1: f64,
    /// max (σ1 − σ3)/2, the largest shear.
    pub shear: f64,
    /// max (σ1 + σ3)/2, the least compressive centre of the Mohr circle.
    pub centre: f64,
}

/// Relative margin on the bound, far above the rounding of an average of a few
/// thousand terms (≈ 1e-13) and far below any strength difference that matters.
const MARGIN: f64 = 1e-9;

impl StressPeaks {
    /// The peaks of no stress at all: nothing can fail.
    pub const NONE: StressPeaks =
        StressPeaks { sigma1: f64::NEG_INFINITY, shear: f64::NEG_INFINITY, centre: f64::NEG_INFINITY };

    /// The peaks of one stress (σxx, σyy, σxy, σzz, tension positive).
    #[inline]
    pub fn of(stress: [f64; 4]) -> StressPeaks {
        let (s1, s3) = principal_extremes(stress);
        StressPeaks { sigma1: s1, shear: 0.5 * (s1 - s3), centre: 0.5 * (s1 + s3) }
    }

    /// The peaks of the union of two sets.
    #[inline]
    pub fn max(self, other: StressPeaks) -> StressPeaks {
        StressPeaks {
            sigma1: self.sigma1.max(other.sigma1),
            shear: self.shear.max(other.shear),
            centre: self.centre.max(other.centre),
        }
    }

    /// Whether some convex combination of stresses with these peaks might meet Eq. 8
    /// or 9 at strength `s` (false: none can).
    #[inline]
    pub fn admits_failure(&self, s: &Strength) -> bool {
        if self.sigma1 == f64::NEG_INFINITY {
            return false;
        }
        let scale = self.sigma1.abs() + self.shear.abs() + self.centre.abs() + s.tensile.abs() + s.cohesion.abs();
        let margin = MARGIN * scale;
        if self.sigma1 + margin >= s.tensile {
            return true;
        }
        let (sin, cos) = s.friction.sin_cos();
        if sin < 0.0 {
            // Outside the validated range (0 ≤ φ < 90°), where the split bound fails.
            return true;
        }
        self.shear + self.centre * sin + margin >= s.cohesion * cos
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fracture::criterion;
    use rand::{RngExt, SeedableRng};

    fn rock() -> Strength {
        Strength { tensile: 8.0e6, cohesion: 2.5e6, friction: 35f64.to_radians() }
    }

    /// Random sets of stresses around the failure surface, averaged with random
    /// weights: whenever the average fails (by either criterion), the bound admits it.
    /// A bound with a wrong sign of sin φ, or the centre dropped, misses some.
    #[test]
    fn every_failing_average_is_admitted_by_its_peaks() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let s = rock();
        let (mut failing, mut stopped) = (0, 0);
        for _ in 0..20_000 {
            let n = rng.random_range(1..6);
            let centre: [f64; 4] = std::array::from_fn(|_| rng.random_range(-12.0e6..6.0e6));
            let set: Vec<[f64; 4]> =
                (0..n).map(|_| std::array::from_fn(|c| centre[c] + rng.random_range(-4.0e6..4.0e6))).collect();
            let w: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..1.0)).collect();
            let total: f64 = w.iter().sum();
            let mut avg = [0.0; 4];
            for (sk, wk) in set.iter().zip(&w) {
                for c in 0..4 {
                    avg[c] += wk / total * sk[c];
                }
            }
            let peaks = set.iter().fold(StressPeaks::NONE, |p, &sk| p.max(StressPeaks::of(sk)));
            if criterion(avg, &s).is_some() {
                failing += 1;
                assert!(peaks.admits_failure(&s), "{set:?} {w:?}: the average fails, the bound says it cannot");
            } else if !peaks.admits_failure(&s) {
                stopped += 1;
            }
        }
        // Both branches are exercised: a bound that always admits would pass the first.
        assert!(failing > 1000 && stopped > 1000, "failing {failing}, stopped {stopped}");
    }

    /// The bound is tight for a single stress: just below either strength it stops,
    /// just above it admits; and an empty set never fails. (Tension is checked on a
    /// rock whose shear strength is far above it: the bound leaves out Eq. 9's σ3 < 0,
    /// so for this `rock()` it admits uniaxial tension well below σt, which is safe.)
    #[test]
    fn the_bound_of_one_stress_is_the_criterion() {
        let strong = Strength { cohesion: 2.5e7, ..rock() };
        assert!(!StressPeaks::of([7.9e6, 0.0, 0.0, 0.0]).admits_failure(&strong));
        assert!(StressPeaks::of([8.0e6, 0.0, 0.0, 0.0]).admits_failure(&strong));
        let s = rock();
        assert!(StressPeaks::of([7.9e6, 0.0, 0.0, 0.0]).admits_failure(&s));
        let ucs = 2.0 * s.cohesion * s.friction.cos() / (1.0 - s.friction.sin());
        assert!(!StressPeaks::of([0.0, -0.99 * ucs, 0.0, 0.0]).admits_failure(&s));
        assert!(StressPeaks::of([0.0, -1.0001 * ucs, 0.0, 0.0]).admits_failure(&s));
        // Deep, confined rock is far from both.
        assert!(!StressPeaks::of([-20.0e6, -30.0e6, 1.0e6, -15.0e6]).admits_failure(&s));
        assert!(!StressPeaks::NONE.admits_failure(&s));
    }
}
