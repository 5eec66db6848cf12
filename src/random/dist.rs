//! Sampling a study [`Dist`] from any uniform source (the LCG of Eq. 10 or ChaCha8).
//!
//! Draw counts, per attempt (fixed, so sequences are reproducible and documented):
//! constant 0 uniforms; uniform 1; normal 2 (Box–Muller, Eq. 11 corrected, for both
//! sources, which keeps the LCG and ChaCha paths comparable); lognormal 2.
//!
//! Lognormal `{mean, sd}` are the mean and standard deviation of the value itself: with
//! σ² = ln(1 + sd²/mean²) and μ = ln(mean) − σ²/2, the value is exp(μ + σ·z).
//!
//! Truncation (lengths, where a value must be > 0): [`sample_positive`] rejects and
//! redraws non-positive values, up to [`MAX_TRUNCATION_TRIES`] attempts, then errors.
//! Rejection gives the exact truncated distribution, whose mean is above the requested
//! mean when sd is comparable to the mean (for sd ≤ mean/3, P(x ≤ 0) < 0.14% and the
//! shift is negligible). The bound makes a distribution that is almost never positive
//! an error instead of a hang.

use rand::Rng;
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A source of uniform numbers in the open interval (0, 1).
pub trait UniformSource {
    /// The next uniform, strictly inside (0, 1).
    fn next_uniform(&mut self) -> f64;

    /// A standard normal by Box–Muller (Eq. 11 corrected); consumes two uniforms.
    fn next_standard_normal(&mut self) -> f64 {
        let r1 = self.next_uniform();
        let r2 = self.next_uniform();
        box_muller(r1, r2)
    }
}

impl UniformSource for ChaCha8Rng {
    /// (k + ½)·2⁻⁵³ with k the top 53 bits of one `u64`: strictly inside (0, 1), equally
    /// spaced, and independent of `rand`'s float conversion (so fixed by this file).
    fn next_uniform(&mut self) -> f64 {
        const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
        ((self.next_u64() >> 11) as f64 + 0.5) * SCALE
    }
}

/// Maximum attempts of [`sample_positive`] before it gives up.
pub const MAX_TRUNCATION_TRIES: usize = 1000;

/// Check a distribution's parameters: finite, sd ≥ 0, min ≤ max, lognormal mean > 0.
pub fn check(dist: &Dist, what: &str) -> Result<(), String> {
    let ok = |v: f64, name: &str| {
        if v.is_finite() { Ok(()) } else { Err(format!("{what}: {name} = {v} is not finite")) }
    };
    match *dist {
        Dist::Constant(v) => ok(v, "value"),
        Dist::Random(RandomDist::Normal { mean, sd }) => {
            ok(mean, "mean")?;
            ok(sd, "sd")?;
            if sd < 0.0 {
                return Err(format!("{what}: normal sd = {sd} must be ≥ 0"));
            }
            Ok(())
        }
        Dist::Random(RandomDist::Uniform { min, max }) => {
            ok(min, "min")?;
            ok(max, "max")?;
            if min > max {
                return Err(format!("{what}: uniform min = {min} > max = {max}"));
            }
            Ok(())
        }
        Dist::Random(RandomDist::Lognormal { mean, sd }) => {
            ok(mean, "mean")?;
            ok(sd, "sd")?;
            if mean <= 0.0 || sd < 0.0 {
                return Err(format!("{what}: lognormal needs mean > 0 and sd ≥ 0 (got mean = {mean}, sd = {sd})"));
            }
            Ok(())
        }
    }
}

/// One draw of `dist`. Parameters are assumed valid (see [`check`]).
pub fn sample(dist: &Dist, src: &mut impl UniformSource) -> f64 {
    match *dist {
        Dist::Constant(v) => v,
        Dist::Random(RandomDist::Normal { mean, sd }) => mean + sd * src.next_standard_normal(),
        Dist::Random(RandomDist::Uniform { min, max }) => min + (max - min) * src.next_uniform(),
        Dist::Random(RandomDist::Lognormal { mean, sd }) => {
            let (mu, sigma) = lognormal_params(mean, sd);
            (mu + sigma * src.next_standard_normal()).exp()
        }
    }
}

/// μ and σ of ln x for a lognormal whose value has mean `mean` and sd `sd`.
pub fn lognormal_params(mean: f64, sd: f64) -> (f64, f64) {
    let s2 = (1.0 + (sd / mean).powi(2)).ln();
    (mean.ln() - 0.5 * s2, s2.sqrt())
}

/// One draw of `dist` truncated to > 0 by rejection (see the module doc).
pub fn sample_positive(dist: &Dist, src: &mut impl UniformSource) -> Result<f64, String> {
    for _ in 0..MAX_TRUNCATION_TRIES {
        let v = sample(dist, src);
        if v > 0.0 {
            return Ok(v);
        }
        if matches!(dist, Dist::Constant(_)) {
            break;
        }
    }
    Err(format!(
        "distribution {dist:?} gave no positive value in {MAX_TRUNCATION_TRIES} draws; \
         a length must be > 0"
    ))
}

/// A value or a distribution: `20.0`, `{normal: {mean, sd}}`, `{uniform: {min, max}}`,
/// `{lognormal: {mean, sd}}` (mean and sd of the value itself, not of its log).
///
/// Serialized untagged; deserialized by hand (below) because serde's untagged enums
/// only say "did not match any variant", which tells a user nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Dist {
    Constant(f64),
    Random(RandomDist),
}

/// The forms a `Dist` accepts, quoted in its error messages.
pub const DIST_FORMS: &str = "a number (e.g. 20.0), {normal: {mean: .., sd: ..}}, \
{uniform: {min: .., max: ..}} or {lognormal: {mean: .., sd: ..}}";

impl<'de> Deserialize<'de> for Dist {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        match &value {
            serde_json::Value::Number(n) => {
                n.as_f64().map(Dist::Constant).ok_or_else(|| D::Error::custom(format!("{n} is not a finite number")))
            }
            serde_json::Value::Object(_) => match serde_path_to_error::deserialize(&value) {
                Ok(r) => Ok(Dist::Random(r)),
                Err(e) => Err(D::Error::custom(format!(
                    "invalid distribution ({}{}); accepted: {DIST_FORMS}",
                    describe_inner_path(e.path()),
                    e.inner()
                ))),
            },
            other => Err(D::Error::custom(format!("invalid distribution {other}; accepted: {DIST_FORMS}"))),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RandomDist {
    Normal { mean: f64, sd: f64 },
    Uniform { min: f64, max: f64 },
    Lognormal { mean: f64, sd: f64 },
}

/// `normal.sdd: ` for an error inside a distribution or point, so that the user sees
/// where inside the flow mapping it is.
pub(crate) fn describe_inner_path(path: &serde_path_to_error::Path) -> String {
    let p = path.to_string();
    if p == "." || p == "?" { String::new() } else { format!("{p}: ") }
}

/// Box–Muller, Eq. 11 corrected: a standard normal from two uniforms in (0, 1),
/// `z = √(−2 ln r1)·cos(2π r2)`. Only the cosine branch is used (the sine partner is
/// discarded), so every normal draw consumes exactly two uniforms: a fixed, documented
/// draw count.
pub fn box_muller(r1: f64, r2: f64) -> f64 {
    (-2.0 * r1.ln()).sqrt() * (std::f64::consts::TAU * r2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::lcg::Minstd;
    use crate::random::streams::{Stream, rng_for};

    fn stats(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, var.sqrt())
    }

    fn draws(dist: &Dist, src: &mut impl UniformSource, n: usize) -> Vec<f64> {
        (0..n).map(|_| sample(dist, src)).collect()
    }

    /// n = 100 000 draws. The standard error of the sample mean is sd/√n = 0.32% of sd
    /// and of the sample sd ≈ sd·√((κ − 1)/(4n)) ≤ 0.5% of sd for these kurtoses κ (the
    /// lognormal with sd/mean = 0.5 has κ ≈ 8.0: 0.42%). The tolerances, 2% of sd for
    /// the mean and 3% of sd for the sd, are > 6 standard errors.
    #[test]
    fn moments_for_both_sources() {
        let n = 100_000;
        let cases = [
            (RandomDist::Normal { mean: 20.0, sd: 5.0 }, 20.0, 5.0),
            (RandomDist::Uniform { min: 15.0, max: 60.0 }, 37.5, 45.0 / 12f64.sqrt()),
            (RandomDist::Lognormal { mean: 10.0, sd: 5.0 }, 10.0, 5.0),
        ];
        for (d, mean, sd) in cases {
            let d = Dist::Random(d);
            check(&d, "test").unwrap();
            let mut lcg = Minstd::new(99).unwrap();
            let mut cha = rng_for(99, Stream::Sampling);
            for v in [draws(&d, &mut lcg, n), draws(&d, &mut cha, n)] {
                let (m, s) = stats(&v);
                assert!((m - mean).abs() < 0.02 * sd, "{d:?}: mean {m}");
                assert!((s - sd).abs() < 0.03 * sd, "{d:?}: sd {s}");
            }
        }
    }

    #[test]
    fn chacha_uniforms_are_open_and_fair() {
        let mut r = rng_for(5, Stream::Sampling);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = r.next_uniform();
            assert!(u > 0.0 && u < 1.0);
            sum += u;
        }
        // SE of the mean = 1/√(12n) = 0.0009.
        assert!((sum / n as f64 - 0.5).abs() < 0.005);
    }

    #[test]
    fn constant_uses_no_draws() {
        let mut g = Minstd::new(1).unwrap();
        assert_eq!(sample(&Dist::Constant(3.0), &mut g), 3.0);
        assert_eq!(g.state(), 1);
    }

    #[test]
    fn truncation_rejects_non_positive() {
        let d = Dist::Random(RandomDist::Normal { mean: 1.0, sd: 2.0 });
        let mut g = rng_for(1, Stream::Sampling);
        for _ in 0..10_000 {
            assert!(sample_positive(&d, &mut g).unwrap() > 0.0);
        }
        let never = Dist::Random(RandomDist::Normal { mean: -100.0, sd: 1.0 });
        assert!(sample_positive(&never, &mut g).is_err());
        assert!(sample_positive(&Dist::Constant(0.0), &mut g).is_err());
        assert_eq!(sample_positive(&Dist::Constant(2.0), &mut g).unwrap(), 2.0);
    }

    #[test]
    fn check_rejects_bad_parameters() {
        let bad = [
            Dist::Constant(f64::NAN),
            Dist::Random(RandomDist::Normal { mean: 1.0, sd: -1.0 }),
            Dist::Random(RandomDist::Uniform { min: 2.0, max: 1.0 }),
            Dist::Random(RandomDist::Lognormal { mean: 0.0, sd: 1.0 }),
        ];
        for d in bad {
            assert!(check(&d, "x").is_err(), "{d:?}");
        }
    }
}
