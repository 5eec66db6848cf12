//! Weibull heterogeneity (Eq. 14) and the Γ function it needs.
//!
//! **Erratum Eq. 14:** the paper's exponential has exponent (x/x0)^(m−1); the two-
//! parameter Weibull density is f(x) = (m/x0)(x/x0)^(m−1)·exp[−(x/x0)^m], with CDF
//! F(x) = 1 − exp[−(x/x0)^m]. Draws are by inversion: x = x0·(−ln u)^(1/m), u ∈ (0, 1).
//!
//! The paper calls x0 "the mean value"; a Weibull with scale x0 has mean x0·Γ(1 + 1/m)
//! (Γ(1.1) = 0.951 for m = 10). The study chooses ([`WeibullMeanIs`]): `scale` takes
//! the material value as x0 (the paper's symbol), `mean` takes it as the mean, so
//! x0 = value/Γ(1 + 1/m).
//!
//! **Correlation length** (`heterogeneity.correlation_length` ℓ, not in the paper; the
//! study must give it): 0, every particle draws independently (the paper's model), so
//! the field's correlation length is the particle spacing and refining the spacing
//! changes the rock mass (finer means more, smaller weak spots). With ℓ > 0 each property
//! is a stationary standard Gaussian field Z with correlation exp(−2τ/ℓ)
//! ([`super::gaussian_field`]) on a grid fixed by ℓ and the body's box, not by the
//! particles, mapped to the same Weibull marginal through the normal CDF:
//! x = x0·(−ln(1 − Φ(Z)))^(1/m), i.e. inversion with the uniform Φ(Z), so each particle's
//! value is exactly Weibull(m, x0), and a particle at the same place takes the same value
//! at any spacing. ℓ is the Gaussian field's correlation length; the Weibull values' own
//! (Pearson) correlation is slightly lower (for m = 10, 0.363 instead of e⁻¹ = 0.368 at
//! τ = ℓ/2), the usual price of a translation field.
//!
//! Determinism: each property's field comes from its own ChaCha sub-stream
//! (`Stream::Heterogeneity(property)`). Per particle, particle i gets the i-th draw of
//! that stream; with ℓ > 0 the grid field takes the stream's normals in node order.
//! Fields are generated sequentially, so they depend only on the seed and the particles
//! (their order, per particle; their positions, with ℓ > 0), never on the thread
//! count; listing another property does not change this one's field.
//! `correlation_length` absent is treated as 0 here; the study validation requires it.

use super::dist::UniformSource;
use super::gaussian_field::{FieldBox, PointField, exponential_of_normal};
use super::heterogeneity::{Heterogeneity, HeterogeneousProperty, WeibullMeanIs};
use super::streams::{Stream, rng_for};
use std::collections::BTreeMap;

/// Lanczos coefficients, g = 7, n = 9 (Numerical Recipes / Godfrey); relative error
/// ≲ 1e-15 for x > 0.
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// ln Γ(x) for x > 0 (Lanczos; reflection Γ(x)Γ(1 − x) = π/sin(πx) below ½). NaN for
/// x ≤ 0.
pub fn ln_gamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    let t = x + LANCZOS_G + 0.5;
    0.5 * std::f64::consts::TAU.ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Γ(x) for x > 0.
pub fn gamma(x: f64) -> f64 {
    ln_gamma(x).exp()
}

/// The Weibull scale x0 of Eq. 14 for a material value: `value` itself (`Scale`) or
/// `value/Γ(1 + 1/m)` (`Mean`).
pub fn weibull_scale(value: f64, m: f64, mean_is: WeibullMeanIs) -> f64 {
    match mean_is {
        WeibullMeanIs::Scale => value,
        WeibullMeanIs::Mean => value / gamma(1.0 + 1.0 / m),
    }
}

/// One unit-scale Weibull draw (−ln u)^(1/m) by inversion; consumes one uniform.
fn unit_draw(m: f64, rng: &mut impl UniformSource) -> f64 {
    (-rng.next_uniform().ln()).powf(1.0 / m)
}

/// `n` Weibull draws (Eq. 14 corrected) of shape `m` for material value `value`, the
/// i-th from the i-th uniform of `rng`. Requires m > 0 and value ≥ 0.
pub fn weibull_field(n: usize, value: f64, m: f64, mean_is: WeibullMeanIs, rng: &mut impl UniformSource) -> Vec<f64> {
    let x0 = weibull_scale(value, m, mean_is);
    (0..n).map(|_| x0 * unit_draw(m, rng)).collect()
}

/// Where the particles are, for a field with a correlation length: their positions
/// (in the order of the base values) and the box the field covers, which must not
/// depend on the particle spacing (the scene's body as drawn) and hold every position.
#[derive(Debug, Clone, Copy)]
pub struct Positions<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub bbox: FieldBox,
}

/// Per-particle heterogeneous fields for every property listed in `spec`.
///
/// `base[p]` holds property p's per-particle material value (the Weibull x0 or mean
/// of each particle, per `spec.mean_is`); every listed property must be present, all
/// arrays must have the same length, and values must be finite and ≥ 0. Without a
/// correlation length, particle i of property p gets
/// `weibull_scale(base[p][i])·(−ln u_i)^(1/m)` with u_i the i-th uniform of
/// `Stream::Heterogeneity(p)` under `seed` (with a constant base this equals
/// [`weibull_field`] on that stream). With ℓ > 0, u_i = 1 − Φ(Z_i) instead, Z the
/// correlated Gaussian field at `positions` (required then) drawn from that stream on
/// the grid of ℓ and `positions.bbox`.
pub fn heterogeneous_fields(
    spec: &Heterogeneity,
    base: &BTreeMap<HeterogeneousProperty, Vec<f64>>,
    positions: Option<Positions>,
    seed: u64,
) -> Result<BTreeMap<HeterogeneousProperty, Vec<f64>>, String> {
    let m = spec.weibull_m;
    if !(m.is_finite() && m > 0.0) {
        return Err(format!("heterogeneity: weibull_m = {m} must be finite and > 0"));
    }
    let ell = spec.correlation_length.unwrap_or(0.0);
    if !(ell.is_finite() && ell >= 0.0) {
        return Err(format!("heterogeneity: correlation_length = {ell} must be finite and ≥ 0"));
    }
    let mut out = BTreeMap::new();
    let mut n_particles: Option<usize> = None;
    for &p in &spec.properties {
        let values = base.get(&p).ok_or_else(|| format!("heterogeneity: no base values for {p:?}"))?;
        if *n_particles.get_or_insert(values.len()) != values.len() {
            return Err(format!(
                "heterogeneity: {p:?} has {} values, another property {}",
                values.len(),
                n_particles.unwrap_or(0)
            ));
        }
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(format!("heterogeneity: {p:?} base value {v} must be finite and ≥ 0"));
        }
    }
    let n = n_particles.unwrap_or(0);
    let field = match (ell > 0.0 && n > 0, positions) {
        (false, _) => None,
        (true, None) => return Err("heterogeneity: a correlation length needs the particle positions".into()),
        (true, Some(pos)) => {
            if pos.x.len() != n || pos.y.len() != n {
                return Err(format!("heterogeneity: {n} values but {} positions", pos.x.len()));
            }
            Some(PointField::new(pos.x, pos.y, pos.bbox, ell).map_err(|e| format!("heterogeneity: {e}"))?)
        }
    };
    for &p in &spec.properties {
        let values = &base[&p];
        let mut rng = rng_for(seed, Stream::Heterogeneity(p));
        let unit: Vec<f64> = match &field {
            None => values.iter().map(|_| unit_draw(m, &mut rng)).collect(),
            Some(f) => f.sample(&mut rng).into_iter().map(|z| exponential_of_normal(z).powf(1.0 / m)).collect(),
        };
        let field: Vec<f64> = values.iter().zip(unit).map(|(&v, u)| weibull_scale(v, m, spec.mean_is) * u).collect();
        if out.insert(p, field).is_some() {
            return Err(format!("heterogeneity: {p:?} listed twice"));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::streams::rng_for;

    #[test]
    fn gamma_values() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(gamma(1.1), 0.951_350_769_866_873_2));
        assert!((gamma(1.1) - 0.95135).abs() < 1e-5);
        assert!(close(gamma(1.0), 1.0));
        assert!(close(gamma(5.0), 24.0));
        assert!(close(gamma(0.5), std::f64::consts::PI.sqrt()));
        assert!(close(gamma(0.25), 3.625_609_908_221_908));
        assert!(close(ln_gamma(100.0), 359.134_205_369_575_4));
        assert!(ln_gamma(0.0).is_nan() && ln_gamma(-1.0).is_nan());
    }

    /// Coefficient of variation of a Weibull of shape m: √(Γ(1+2/m)/Γ(1+1/m)² − 1).
    fn weibull_cv(m: f64) -> f64 {
        (gamma(1.0 + 2.0 / m) / gamma(1.0 + 1.0 / m).powi(2) - 1.0).sqrt()
    }

    /// m from a CV by bisection (the CV decreases monotonically with m).
    fn shape_from_cv(cv: f64) -> f64 {
        let (mut lo, mut hi) = (0.1_f64, 1000.0_f64);
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if weibull_cv(mid) > cv { lo = mid } else { hi = mid }
        }
        (lo * hi).sqrt()
    }

    fn mean_cv(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, var.sqrt() / mean)
    }

    /// Tolerances, n = 200 000. Relative standard error of the sample mean = CV/√n:
    /// 0.027% for m = 10 (CV = 0.120), 0.081% for m = 3 (CV = 0.363); the 0.5% bound
    /// is > 6 standard errors, yet 10× tighter than the 4.9% gap between `scale` and
    /// `mean` at m = 10. The sample CV has relative standard error ≈ √((κ − 1)/(4n))
    /// ≈ 0.15–0.18% (kurtosis κ ≈ 2.7–3.6 for m = 3–10), and m ∝ CV^(−1.08) near these
    /// m, so m̂ has ≈ 0.2% error: the 3% bound is > 15 standard errors. The
    /// Kolmogorov–Smirnov distance against the corrected CDF must be < 0.005 (the
    /// 0.1% critical value is 1.95/√n = 0.0044), which the paper's typo (exponent m − 1)
    /// fails by far.
    #[test]
    fn mean_and_shape_recovered() {
        let n = 200_000;
        for (m, mean_is) in [(10.0, WeibullMeanIs::Mean), (10.0, WeibullMeanIs::Scale), (3.0, WeibullMeanIs::Mean)] {
            let value = 2.5e6;
            let mut rng = rng_for(11, Stream::Sampling);
            let v = weibull_field(n, value, m, mean_is, &mut rng);
            let expected_mean = match mean_is {
                WeibullMeanIs::Mean => value,
                WeibullMeanIs::Scale => value * gamma(1.0 + 1.0 / m),
            };
            let (mean, cv) = mean_cv(&v);
            assert!((mean / expected_mean - 1.0).abs() < 0.005, "m {m}: mean {mean}");
            let m_hat = shape_from_cv(cv);
            assert!((m_hat / m - 1.0).abs() < 0.03, "m {m}: m̂ {m_hat}");

            let x0 = weibull_scale(value, m, mean_is);
            let mut s = v.clone();
            s.sort_by(f64::total_cmp);
            let ks = s
                .iter()
                .enumerate()
                .map(|(i, &x)| {
                    let f = 1.0 - (-(x / x0).powf(m)).exp();
                    (f - i as f64 / n as f64).abs().max((f - (i + 1) as f64 / n as f64).abs())
                })
                .fold(0.0, f64::max);
            assert!(ks < 0.005, "m {m}: KS {ks}");
        }
    }

    fn spec(properties: Vec<HeterogeneousProperty>) -> Heterogeneity {
        Heterogeneity { weibull_m: 10.0, properties, mean_is: WeibullMeanIs::Mean, correlation_length: None }
    }

    fn base(n: usize) -> BTreeMap<HeterogeneousProperty, Vec<f64>> {
        use HeterogeneousProperty::*;
        BTreeMap::from([
            (YoungsModulus, vec![1e8; n]),
            (Cohesion, vec![2.5e6; n]),
            (TensileStrength, vec![8e6; n]),
            (FrictionAngle, vec![35.0; n]),
        ])
    }

    #[test]
    fn same_seed_same_field_different_seed_different() {
        use HeterogeneousProperty::*;
        let s = spec(vec![YoungsModulus, Cohesion]);
        let a = heterogeneous_fields(&s, &base(5000), None, 1).unwrap();
        let b = heterogeneous_fields(&s, &base(5000), None, 1).unwrap();
        let c = heterogeneous_fields(&s, &base(5000), None, 2).unwrap();
        assert_eq!(a, b);
        assert_ne!(a[&YoungsModulus], c[&YoungsModulus]);
        assert_ne!(a[&Cohesion], c[&Cohesion]);
        // Different properties are independent draws, not one field rescaled.
        let ratio: Vec<f64> = a[&YoungsModulus].iter().map(|e| e / 1e8).collect();
        let ratio_c: Vec<f64> = a[&Cohesion].iter().map(|e| e / 2.5e6).collect();
        assert_ne!(ratio, ratio_c);
    }

    #[test]
    fn adding_or_reordering_properties_does_not_shift_others() {
        use HeterogeneousProperty::*;
        let one = heterogeneous_fields(&spec(vec![Cohesion]), &base(1000), None, 9).unwrap();
        let all = spec(vec![FrictionAngle, TensileStrength, Cohesion, YoungsModulus]);
        let four = heterogeneous_fields(&all, &base(1000), None, 9).unwrap();
        assert_eq!(one[&Cohesion], four[&Cohesion]);
        assert_eq!(four.len(), 4);
        // A constant base reproduces weibull_field on the property's stream.
        let mut rng = rng_for(9, Stream::Heterogeneity(Cohesion));
        let direct = weibull_field(1000, 2.5e6, 10.0, WeibullMeanIs::Mean, &mut rng);
        assert_eq!(one[&Cohesion], direct);
    }

    #[test]
    fn per_particle_base_scales_each_particle() {
        use HeterogeneousProperty::*;
        let mut b = base(4);
        b.insert(Cohesion, vec![1.0, 2.0, 0.0, 4.0]);
        let f = heterogeneous_fields(&spec(vec![Cohesion]), &b, None, 3).unwrap();
        let unit = heterogeneous_fields(&spec(vec![Cohesion]), &base(4), None, 3).unwrap();
        for (i, bi) in [1.0, 2.0, 0.0, 4.0].iter().enumerate() {
            let expected = unit[&Cohesion][i] / 2.5e6 * bi;
            assert!((f[&Cohesion][i] - expected).abs() <= 1e-12 * expected.abs());
        }
    }

    #[test]
    fn invalid_specs_are_errors() {
        use HeterogeneousProperty::*;
        let b = base(10);
        assert!(heterogeneous_fields(&spec(vec![Cohesion, Cohesion]), &b, None, 1).is_err());
        let mut bad_m = spec(vec![Cohesion]);
        bad_m.weibull_m = 0.0;
        assert!(heterogeneous_fields(&bad_m, &b, None, 1).is_err());
        let mut missing = b.clone();
        missing.remove(&Cohesion);
        assert!(heterogeneous_fields(&spec(vec![Cohesion]), &missing, None, 1).is_err());
        let mut short = b.clone();
        short.insert(Cohesion, vec![1.0; 3]);
        assert!(heterogeneous_fields(&spec(vec![YoungsModulus, Cohesion]), &short, None, 1).is_err());
        let mut negative = b;
        negative.insert(Cohesion, vec![-1.0; 10]);
        assert!(heterogeneous_fields(&spec(vec![Cohesion]), &negative, None, 1).is_err());
    }
}
