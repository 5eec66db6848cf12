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

/// Bounds on the weighted means Σ w_k f_k / Σ w_k of the convex parts of Eq. 8–9 (σ1,
/// (σ1 − σ3)/2, (σ1 + σ3)/2 of each sample k) when each weight is only known to lie in
/// [lo_k, hi_k], 0 ≤ lo_k ≤ hi_k: the same for every particle of a group whose distances
/// to the samples are known to within the group's extent.
///
/// By Jensen, as for [`StressPeaks`], f(σ̄) ≤ Σ w_k f(σ_k) / Σ w_k for each part, and the
/// shear part's split is linear in them. Each numerator term w_k f_k is at most
/// N_k = max(lo_k f_k, hi_k f_k), and the denominator lies in [Σ lo, Σ hi]; so the mean is
/// at most N/Σlo when N = Σ N_k ≥ 0 (and Σ lo > 0), and at most N/Σhi when N < 0. Where a
/// bell weight falls off across the group, Σ lo is small and the peak (also a bound) is
/// the tighter one: the smaller of the two is kept. A stress peak near a fissure tip
/// enters with its weight, not as the bound of every particle within reach.
#[derive(Debug, Clone, Copy)]
pub struct WeightedPeaks {
    numerator: [f64; 3],
    lo: f64,
    hi: f64,
    peaks: StressPeaks,
}

impl WeightedPeaks {
    pub const NONE: WeightedPeaks = WeightedPeaks { numerator: [0.0; 3], lo: 0.0, hi: 0.0, peaks: StressPeaks::NONE };

    /// Adds a sample with peaks `f` whose weight lies in [lo, hi].
    #[inline]
    pub fn add(&mut self, f: StressPeaks, lo: f64, hi: f64) {
        if hi <= 0.0 {
            return;
        }
        for (n, v) in self.numerator.iter_mut().zip([f.sigma1, f.shear, f.centre]) {
            *n += if v >= 0.0 { hi * v } else { lo * v };
        }
        self.lo += lo;
        self.hi += hi;
        self.peaks = self.peaks.max(f);
    }

    /// The bound on each part's weighted mean, as peaks ([`StressPeaks::admits_failure`]).
    pub fn bound(&self) -> StressPeaks {
        if self.hi <= 0.0 {
            return StressPeaks::NONE;
        }
        let mean = |n: f64, peak: f64| {
            let ratio = if n < 0.0 {
                n / self.hi
            } else if self.lo > 0.0 {
                n / self.lo
            } else {
                f64::INFINITY
            };
            ratio.min(peak)
        };
        let [a, b, c] = self.numerator;
        StressPeaks {
            sigma1: mean(a, self.peaks.sigma1),
            shear: mean(b, self.peaks.shear),
            centre: mean(c, self.peaks.centre),
        }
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
    /// Random samples with random weight intervals and weights drawn inside them: the
    /// bound on every part is at least its true weighted mean, and it is often well
    /// below the peak (a bound that only returned the peaks would fail the count).
    #[test]
    fn the_weighted_bound_holds_for_any_weights_in_their_intervals() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        let mut tighter = 0;
        for _ in 0..20_000 {
            let n = rng.random_range(1..40);
            let mut bound = WeightedPeaks::NONE;
            let (mut sums, mut total) = ([0.0; 3], 0.0);
            for _ in 0..n {
                let stress: [f64; 4] = std::array::from_fn(|_| rng.random_range(-12.0e6..6.0e6));
                let f = StressPeaks::of(stress);
                let hi = if rng.random_range(0.0..1.0) < 0.1 { 0.0 } else { rng.random_range(0.0..2.0) };
                let lo = if rng.random_range(0.0..1.0) < 0.2 { 0.0 } else { hi * rng.random_range(0.0..1.0) };
                let w = lo + (hi - lo) * rng.random_range(0.0..=1.0);
                bound.add(f, lo, hi);
                for (s, v) in sums.iter_mut().zip([f.sigma1, f.shear, f.centre]) {
                    *s += w * v;
                }
                total += w;
            }
            let b = bound.bound();
            if total <= 0.0 {
                continue;
            }
            let means = sums.map(|s| s / total);
            for (m, (bq, peak)) in means.iter().zip([
                (b.sigma1, bound.peaks.sigma1),
                (b.shear, bound.peaks.shear),
                (b.centre, bound.peaks.centre),
            ]) {
                assert!(*m <= bq + 1e-9 * (m.abs() + bq.abs()), "mean {m} above its bound {bq}");
                if bq < peak - 1.0e5 {
                    tighter += 1;
                }
            }
        }
        assert!(tighter > 10_000, "the bound was below the peak only {tighter} times");
    }
}
