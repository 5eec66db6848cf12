//! Tests of the Gaussian and Weibull fields with a correlation length: marginal,
//! correlation function, independence of the spacing, determinism.

use super::*;
use crate::random::heterogeneity::{Heterogeneity, HeterogeneousProperty, WeibullMeanIs};
use crate::random::streams::{Stream, rng_for};
use crate::random::weibull::{Positions, heterogeneous_fields, weibull_scale};
use std::collections::BTreeMap;

fn rng(seed: u64) -> rand::rngs::ChaCha8Rng {
    rng_for(seed, Stream::Heterogeneity(HeterogeneousProperty::Cohesion))
}

/// Kolmogorov–Smirnov distance of `v` from the CDF `cdf`.
fn ks(v: &mut [f64], cdf: impl Fn(f64) -> f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    v.iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).abs().max((f - (i + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max)
}

/// Every `step`-th node of a row-major nx × ny field.
fn thinned(f: &[f64], nx: usize, ny: usize, step: usize) -> Vec<f64> {
    (0..ny).step_by(step).flat_map(|j| (0..nx).step_by(step).map(move |i| f[j * nx + i])).collect()
}

/// mean of z(i, j)·z(i + di, j + dj) over the grid (known mean 0, variance 1).
fn lag_product(f: &[f64], nx: usize, ny: usize, di: usize, dj: usize) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for j in 0..ny - dj {
        for i in 0..nx - di {
            sum += f[j * nx + i] * f[(j + dj) * nx + i + di];
            n += 1;
        }
    }
    sum / n as f64
}

/// The marginal is N(0, 1) and, through Φ, the requested Weibull. Nodes three
/// spacings apart (ℓ = 1 spacing: ρ = e⁻⁶ = 0.0025) are as good as independent, so
/// the classical KS bound holds: n = 4 × 128² = 65 536, the 0.1% critical value is
/// 1.95/√n = 0.0076. A Weibull of the wrong scale (`scale` for `mean`, 4.9%) is at KS
/// ≈ 0.18, the paper's typo (exponent m − 1) farther still.
#[test]
fn marginal_is_normal_and_weibull() {
    let (nx, ny) = (384, 384);
    let grid = GridField::new(nx, ny, 1.0, 1.0).unwrap();
    assert_eq!(grid.clipped, 0.0);
    let mut z = Vec::new();
    for seed in 0..4 {
        z.extend(thinned(&grid.sample(&mut rng(seed)), nx, ny, 3));
    }
    let n = z.len();
    assert_eq!(n, 65_536);
    let d = ks(&mut z.clone(), |x| normal_cdf_pair(x).0);
    assert!(d < 0.0076, "KS normal {d}");
    let (m, value) = (10.0, 2.5e6);
    let x0 = weibull_scale(value, m, WeibullMeanIs::Mean);
    let mut w: Vec<f64> = z.iter().map(|&z| x0 * exponential_of_normal(z).powf(1.0 / m)).collect();
    let mean = w.iter().sum::<f64>() / n as f64;
    assert!((mean / value - 1.0).abs() < 0.002, "mean {mean}");
    let d = ks(&mut w, |x| 1.0 - (-(x / x0).powf(m)).exp());
    assert!(d < 0.0076, "KS Weibull {d}");
}

/// The empirical correlation at lags ℓ/2, ℓ, 2ℓ along x, y and the diagonal matches
/// exp(−2τ/ℓ). ℓ = 8 spacings on 512² nodes, 4 fields: the standard error of a lag
/// product is ≤ √(2Σρ²/N) ≈ 0.014 per field (Σρ² ≈ πℓ²/8 nodes), 0.007 for four; the
/// bound 0.035 is five of those, while ℓ off by a factor 2 moves ρ(ℓ/2) from 0.37 to
/// 0.14 or 0.61.
#[test]
fn correlation_matches_the_markov_function() {
    let (nx, ny, ell) = (512, 512, 8.0);
    let grid = GridField::new(nx, ny, 1.0, ell).unwrap();
    let fields: Vec<Vec<f64>> = (10..14).map(|s| grid.sample(&mut rng(s))).collect();
    let lag = |di: usize, dj: usize| fields.iter().map(|f| lag_product(f, nx, ny, di, dj)).sum::<f64>() / 4.0;
    let var = lag(0, 0);
    assert!((var - 1.0).abs() < 0.05, "variance {var}");
    for k in [4usize, 8, 16] {
        let expected = markov_correlation(k as f64, ell);
        for (name, got) in [("x", lag(k, 0)), ("y", lag(0, k))] {
            assert!((got - expected).abs() < 0.035, "lag {k} along {name}: {got} vs {expected}");
        }
    }
    // Isotropy: the diagonal lag (6, 6), τ = 8.49, is exp(−2τ/ℓ) = 0.120 (a separable
    // exp(−2(|τx| + |τy|)/ℓ) would give 0.050).
    let diagonal = markov_correlation(72f64.sqrt(), ell);
    assert!((lag(6, 6) - diagonal).abs() < 0.035, "diagonal {} vs {diagonal}", lag(6, 6));
}

/// Mean, variance, correlation at τ = ℓ and the variance of ℓ × ℓ block averages agree
/// at spacings ℓ/4 and ℓ/8 (the field is point-sampled, so refining the spacing does
/// not change the rock mass), while the per-particle field's block variance falls by 4.
#[test]
fn statistics_do_not_depend_on_the_spacing() {
    let (size, ell) = (128.0, 4.0);
    let stats = |spacing: f64, seeds: std::ops::Range<u64>| {
        let n = (size / spacing) as usize;
        let grid = GridField::new(n, n, spacing, ell).unwrap();
        let per_block = (ell / spacing) as usize;
        let lag = per_block;
        let (mut mean, mut var, mut corr, mut block_var) = (0.0, 0.0, 0.0, 0.0);
        let k = seeds.end - seeds.start;
        for s in seeds {
            let f = grid.sample(&mut rng(s));
            mean += f.iter().sum::<f64>() / f.len() as f64;
            var += lag_product(&f, n, n, 0, 0);
            corr += 0.5 * (lag_product(&f, n, n, lag, 0) + lag_product(&f, n, n, 0, lag));
            let blocks = n / per_block;
            let mut b2 = 0.0;
            for bj in 0..blocks {
                for bi in 0..blocks {
                    let mut s = 0.0;
                    for j in 0..per_block {
                        for i in 0..per_block {
                            s += f[(bj * per_block + j) * n + bi * per_block + i];
                        }
                    }
                    b2 += (s / (per_block * per_block) as f64).powi(2);
                }
            }
            block_var += b2 / (blocks * blocks) as f64;
        }
        let k = k as f64;
        (mean / k, var / k, corr / k, block_var / k)
    };
    let coarse = stats(ell / 4.0, 0..8);
    let fine = stats(ell / 8.0, 100..108);
    // Exact block variances: (1/n²)ΣΣρ(d) over the block's nodes, 0.413 and 0.400.
    let exact = |spacing: f64| {
        let k = (ell / spacing) as usize;
        let mut s = 0.0;
        for a in 0..k * k {
            for b in 0..k * k {
                let (dx, dy) = ((a % k) as f64 - (b % k) as f64, (a / k) as f64 - (b / k) as f64);
                s += markov_correlation(spacing * dx.hypot(dy), ell);
            }
        }
        s / (k * k * k * k) as f64
    };
    let (ec, ef) = (exact(ell / 4.0), exact(ell / 8.0));
    assert!((ec / ef - 1.0).abs() < 0.08, "exact block variances {ec} {ef}");
    for ((name, c, f), tol) in [
        (("mean", coarse.0, fine.0), 0.05),
        (("variance", coarse.1, fine.1), 0.05),
        (("correlation at ℓ", coarse.2, fine.2), 0.03),
    ] {
        assert!((c - f).abs() < tol, "{name}: {c} at ℓ/4, {f} at ℓ/8");
    }
    assert!((coarse.2 - (-2f64).exp()).abs() < 0.03, "ρ(ℓ) {}", coarse.2);
    for (got, exact) in [(coarse.3, ec), (fine.3, ef)] {
        assert!((got / exact - 1.0).abs() < 0.15, "block variance {got} vs exact {exact}");
    }
    assert!((coarse.3 / fine.3 - 1.0).abs() < 0.2, "block variance {} vs {}", coarse.3, fine.3);
    // Negative control: independent draws per node average out as 1/n per block, so
    // the block variance is 1/16 at ℓ/4 and 1/64 at ℓ/8: a factor 4 apart.
    assert!(coarse.3 > 3.0 * (1.0 / 16.0), "a correlated block varies far more than a white one");
}

/// Points on the lattice take their node's value exactly, the value of a point does not
/// depend on the order of the points, a point between nodes keeps unit variance, and
/// the same seed gives the same field.
#[test]
fn points_on_and_off_the_lattice() {
    let (dx, ell) = (0.5, 3.0);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..30 {
        for i in 0..40 {
            x.push(2.0 + (i as f64 + 0.5) * dx);
            y.push(-1.0 + (j as f64 + 0.5) * dx);
        }
    }
    let field = PointField::new(&x, &y, dx, ell).unwrap();
    let a = field.sample(&mut rng(5));
    assert_eq!(a, field.sample(&mut rng(5)));
    assert_ne!(a, field.sample(&mut rng(6)));
    let g = field.grid().sample(&mut rng(5));
    let nx = field.grid().nx;
    assert_eq!(a[41], g[nx + 1], "a lattice point is its node");
    // Reversed order: the same value at the same place.
    let (xr, yr): (Vec<f64>, Vec<f64>) = (x.iter().rev().copied().collect(), y.iter().rev().copied().collect());
    let r = PointField::new(&xr, &yr, dx, ell).unwrap().sample(&mut rng(5));
    assert!(a.iter().rev().zip(&r).all(|(p, q)| p == q));
    // Points at cell centres between the nodes: still unit variance over many fields.
    let (cx, cy): (Vec<f64>, Vec<f64>) =
        (0..200).map(|k| (2.25 + 0.5 * (k % 20) as f64 + 0.25, -0.75 + 0.5 * (k / 20) as f64 + 0.25)).unzip();
    let mut with_corners = (x.clone(), y.clone());
    with_corners.0.extend(&cx);
    with_corners.1.extend(&cy);
    let between = PointField::new(&with_corners.0, &with_corners.1, dx, ell).unwrap();
    let mut sum2 = 0.0;
    let n = 200;
    for s in 0..n {
        let f = between.sample(&mut rng(1000 + s));
        sum2 += f[1200..].iter().map(|z| z * z).sum::<f64>() / 200.0;
    }
    let var = sum2 / n as f64;
    assert!((var - 1.0).abs() < 0.06, "variance between nodes {var}");
}

/// A correlation length longer than the body still embeds (by padding the torus, or
/// clipping less than MAX_CLIPPED of the variance) and keeps unit variance; a far
/// longer one embeds or is a clear error.
#[test]
fn long_correlation_lengths_embed() {
    let grid = GridField::new(40, 20, 1.0, 100.0).unwrap();
    assert!(grid.clipped <= MAX_CLIPPED, "clipped {}", grid.clipped);
    let var = (0..400).map(|s| grid.sample(&mut rng(500 + s))[0].powi(2)).sum::<f64>() / 400.0;
    assert!((var - 1.0).abs() < 0.2, "variance {var}");
    if let Err(e) = GridField::new(40, 20, 1.0, 4000.0) {
        assert!(e.contains("correlation length 4000"), "{e}");
    }
    assert!(GridField::new(10, 10, 1.0, 0.0).is_err());
    assert!(GridField::new(0, 10, 1.0, 1.0).is_err());
}

fn spec(ell: Option<f64>) -> Heterogeneity {
    use HeterogeneousProperty::*;
    Heterogeneity {
        weibull_m: 10.0,
        properties: vec![YoungsModulus, Cohesion],
        mean_is: WeibullMeanIs::Mean,
        correlation_length: ell,
    }
}

/// Through `heterogeneous_fields`: ℓ = 0 is the per-particle model, ℓ > 0 correlates
/// neighbours (Weibull correlation ≈ 0.815 at τ = 0.1ℓ for m = 10) while each property
/// keeps its own independent field and its mean.
#[test]
fn weibull_fields_with_a_correlation_length() {
    use HeterogeneousProperty::*;
    let (nx, ny, dx) = (120usize, 120usize, 0.1);
    let x: Vec<f64> = (0..nx * ny).map(|k| (k % nx) as f64 * dx).collect();
    let y: Vec<f64> = (0..nx * ny).map(|k| (k / nx) as f64 * dx).collect();
    let base = BTreeMap::from([(YoungsModulus, vec![1e9; nx * ny]), (Cohesion, vec![2e5; nx * ny])]);
    let pos = Positions { x: &x, y: &y, spacing: dx };
    let neighbour_corr = |f: &[f64], mean: f64| {
        let sd = (f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / f.len() as f64).sqrt();
        let z: Vec<f64> = f.iter().map(|v| (v - mean) / sd).collect();
        lag_product(&z, nx, ny, 1, 0)
    };
    let white = heterogeneous_fields(&spec(Some(0.0)), &base, Some(pos), 4).unwrap();
    assert_eq!(white, heterogeneous_fields(&spec(None), &base, None, 4).unwrap(), "ℓ = 0 is the default");
    assert!(neighbour_corr(&white[&Cohesion], 2e5).abs() < 0.03);
    let red = heterogeneous_fields(&spec(Some(1.0)), &base, Some(pos), 4).unwrap();
    let c = &red[&Cohesion];
    let mean = c.iter().sum::<f64>() / c.len() as f64;
    // 144 m² of a field with ℓ = 1 m: ≈ 90 independent patches, CV 0.12: SE 1.3%.
    assert!((mean / 2e5 - 1.0).abs() < 0.05, "mean {mean}");
    let r = neighbour_corr(c, 2e5);
    assert!((r - 0.815).abs() < 0.04, "neighbour correlation {r}");
    // E and c are independent fields.
    let e: Vec<f64> = red[&YoungsModulus].iter().map(|v| v / 1e9 - 1.0).collect();
    let cc: Vec<f64> = c.iter().map(|v| v / 2e5 - 1.0).collect();
    let cross = e.iter().zip(&cc).map(|(a, b)| a * b).sum::<f64>() / e.len() as f64 / 0.12f64.powi(2);
    assert!(cross.abs() < 0.3, "E–c correlation {cross}");
    assert!(heterogeneous_fields(&spec(Some(1.0)), &base, None, 4).is_err(), "positions are needed");
}
