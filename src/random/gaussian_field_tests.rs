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

/// Points on a grid node take that node's value exactly, the value of a point does not
/// depend on the order of the points or on which other points there are, and the same
/// seed gives the same field.
#[test]
fn points_on_and_off_the_nodes() {
    let (ell, bbox) = (3.0, [[2.0, -1.0], [22.0, 14.0]]);
    let g = ell / NODES_PER_LENGTH;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..30 {
        for i in 0..40 {
            x.push(2.0 + (i as f64 + 0.5) * 0.5);
            y.push(-1.0 + (j as f64 + 0.5) * 0.5);
        }
    }
    // Two points on nodes (3, 5) and (7, 0) of the grid, last.
    x.extend([2.0 + 3.0 * g, 2.0 + 7.0 * g]);
    y.extend([-1.0 + 5.0 * g, -1.0]);
    let field = PointField::new(&x, &y, bbox, ell).unwrap();
    let frame = field.frame();
    assert_eq!((frame.x0, frame.y0, frame.spacing), (2.0, -1.0, g));
    assert_eq!((frame.nx, frame.ny), ((20.0 / g) as usize + 2, (15.0 / g) as usize + 2));
    let a = field.sample(&mut rng(5));
    assert_eq!(a, field.sample(&mut rng(5)));
    assert_ne!(a, field.sample(&mut rng(6)));
    let nodes = field.grid().sample(&mut rng(5));
    let nx = frame.nx;
    assert_eq!(a[1200], nodes[5 * nx + 3], "a point on a node is that node");
    assert_eq!(a[1201], nodes[7]);
    // Reversed order: the same value at the same place.
    let (xr, yr): (Vec<f64>, Vec<f64>) = (x.iter().rev().copied().collect(), y.iter().rev().copied().collect());
    let r = PointField::new(&xr, &yr, bbox, ell).unwrap().sample(&mut rng(5));
    assert!(a.iter().rev().zip(&r).all(|(p, q)| p == q));
    // Other points in the same box: the same values where they coincide.
    let some = PointField::new(&x[100..200], &y[100..200], bbox, ell).unwrap().sample(&mut rng(5));
    assert_eq!(some, a[100..200]);
    // Points outside the box are refused, not extrapolated.
    let e = PointField::new(&[1.0], &[0.0], bbox, ell).err().unwrap();
    assert!(e.contains("outside the field's box"), "{e}");
}

/// Vertex lattices of spacing `dx` from (0.1, 0.2) filling [0, w] × [0, h].
fn vertex_lattice(dx: f64, w: f64, h: f64) -> (Vec<f64>, Vec<f64>) {
    let (nx, ny) = (((w - 0.1) / dx) as usize, ((h - 0.2) / dx) as usize);
    (0..=ny).flat_map(|j| (0..=nx).map(move |i| (0.1 + i as f64 * dx, 0.2 + j as f64 * dx))).unzip()
}

/// One seed, one body, particles at spacing dx and dx/2: the field is one realisation
/// in space, so every point the two lattices share (every coarse one) takes the same
/// value, bit for bit, and the grids are the same. (With the grid at the particle
/// spacing, as before, each spacing drew another realisation.)
#[test]
fn one_seed_is_one_field_at_any_spacing() {
    let (w, h, ell) = (24.0, 16.0, 4.0);
    let bbox = [[0.0, 0.0], [w, h]];
    let dx = 0.5;
    let (xc, yc) = vertex_lattice(dx, w, h);
    let (xf, yf) = vertex_lattice(dx / 2.0, w, h);
    let coarse = PointField::new(&xc, &yc, bbox, ell).unwrap();
    let fine = PointField::new(&xf, &yf, bbox, ell).unwrap();
    assert_eq!(coarse.frame(), fine.frame());
    for seed in [3, 4] {
        let (c, f) = (coarse.sample(&mut rng(seed)), fine.sample(&mut rng(seed)));
        let at: std::collections::HashMap<(u64, u64), f64> =
            xf.iter().zip(&yf).zip(&f).map(|((x, y), v)| ((x.to_bits(), y.to_bits()), *v)).collect();
        let mut shared = 0;
        for ((x, y), v) in xc.iter().zip(&yc).zip(&c) {
            let fine_value = at.get(&(x.to_bits(), y.to_bits())).expect("every coarse point is a fine one");
            assert_eq!(v.to_bits(), fine_value.to_bits(), "seed {seed} at ({x}, {y})");
            shared += 1;
        }
        assert_eq!(shared, xc.len());
        assert!(c.iter().any(|&v| v > 1.0) && c.iter().any(|&v| v < -1.0), "a field, not a constant");
    }
}

/// Off-node points (uniform in their cell), `per_field` pairs a distance `lag` apart in a
/// random direction, each pair 2ℓ from the next (ρ ≤ e⁻⁴): returns (first, second) values
/// over `seeds` fields of a 32ℓ × 32ℓ body.
fn off_node_pairs(ell: f64, lag: f64, seeds: std::ops::Range<u64>) -> (Vec<f64>, Vec<f64>) {
    use crate::random::dist::UniformSource;
    let size = 32.0 * ell;
    let bbox = [[0.0, 0.0], [size, size]];
    let mut place = rng_for(77, Stream::Sampling);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let cells = (size / (2.0 * ell)) as usize;
    for j in 0..cells {
        for i in 0..cells {
            let (px, py) = (
                (i as f64 + 0.25 + 0.5 * place.next_uniform()) * 2.0 * ell,
                (j as f64 + 0.25 + 0.5 * place.next_uniform()) * 2.0 * ell,
            );
            let theta = std::f64::consts::TAU * place.next_uniform();
            x.extend([px, px + lag * theta.cos()]);
            y.extend([py, py + lag * theta.sin()]);
        }
    }
    let field = PointField::new(&x, &y, bbox, ell).unwrap();
    let g = field.frame().spacing;
    let off = |v: f64| ((v / g) - (v / g).round()).abs() > 1e-6;
    assert!(x.iter().zip(&y).all(|(&a, &b)| off(a) || off(b)), "no point on a node");
    let (mut first, mut second) = (Vec::new(), Vec::new());
    for s in seeds {
        let f = field.sample(&mut rng(s));
        first.extend(f.iter().step_by(2));
        second.extend(f.iter().skip(1).step_by(2));
    }
    (first, second)
}

/// Between the nodes the marginal is still N(0, 1), and through Φ the requested Weibull:
/// 10 240 off-node points 2ℓ apart (ρ ≤ e⁻⁴ = 0.018: as good as independent), so
/// the KS 0.1% critical value 1.95/√n = 0.019 holds (bound 0.025 for the small
/// dependence); the variance within 0.05 (its standard error is 0.014). The bilinear
/// value without its normalisation has variance 0.77–1 (0.89 on average), which the
/// variance bound catches.
#[test]
fn marginal_between_nodes_is_normal_and_weibull() {
    let (z, _) = off_node_pairs(1.0, 0.5, 0..40);
    let n = z.len();
    assert_eq!(n, 10_240);
    let var = z.iter().map(|v| v * v).sum::<f64>() / n as f64;
    assert!((var - 1.0).abs() < 0.05, "variance {var}");
    let d = ks(&mut z.clone(), |x| normal_cdf_pair(x).0);
    assert!(d < 0.025, "KS normal {d}");
    let (m, value) = (10.0, 2.5e6);
    let x0 = weibull_scale(value, m, WeibullMeanIs::Mean);
    let mut w: Vec<f64> = z.iter().map(|&z| x0 * exponential_of_normal(z).powf(1.0 / m)).collect();
    let d = ks(&mut w, |x| 1.0 - (-(x / x0).powf(m)).exp());
    assert!(d < 0.025, "KS Weibull {d}");
}

/// The correlation at τ = ℓ/2 between off-node points in random directions is e⁻¹ =
/// 0.368, plus the interpolant's smoothing (+0.028 on average at ℓ/16, module doc): over
/// 10 240 pairs the standard error is ≈ √((1 + ρ²)/n) = 0.011, so the bound 0.07 is
/// ≥ 3.8 of them beyond the bias, while ℓ off by a factor 2 gives e⁻² = 0.135 or
/// e⁻⁰·⁵ = 0.607 (and a grid spacing of ℓ/8 or ℓ/4 instead of ℓ/16 gives 0.424 or 0.48,
/// the last one outside too).
#[test]
fn correlation_at_half_a_length_between_nodes() {
    for ell in [1.0, 2.5] {
        let (a, b) = off_node_pairs(ell, 0.5 * ell, 100..140);
        let r = a.iter().zip(&b).map(|(p, q)| p * q).sum::<f64>() / a.len() as f64;
        let expected = (-1f64).exp();
        assert!((r - expected).abs() < 0.07, "ℓ = {ell}: ρ(ℓ/2) = {r}, e⁻¹ = {expected}");
    }
}

/// A correlation length too short for the body is a clear error with the grid it needs
/// and the shortest length that fits; that length fits, and a slightly shorter one not.
#[test]
fn too_short_a_correlation_length_names_the_shortest_that_fits() {
    let bbox = [[0.0, 0.0], [509.0, 486.0]];
    assert!(check_fits(bbox, 30.0).is_ok());
    let e = check_fits(bbox, 2.0).unwrap_err();
    assert!(e.contains("field grid") && e.contains(&format!("the limit of {MAX_TORUS}")), "{e}");
    let shortest: f64 = e.rsplit("fits this body is ").next().unwrap().trim_end_matches(" m").parse().unwrap();
    assert!(shortest > 2.0 && shortest < 10.0, "{e}");
    assert!(check_fits(bbox, shortest).is_ok(), "{e}");
    assert!(check_fits(bbox, shortest - 0.01).is_err(), "{e}");
    assert!(PointField::new(&[1.0], &[1.0], bbox, 2.0).is_err());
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
/// neighbours (at τ = 0.1ℓ the field's exp(−0.2) = 0.819, 0.815 for the Weibull values
/// of m = 10, and the interpolant between nodes ℓ/16 apart a little more, 0.87 on
/// average: between 0.80 and 0.91) while each property keeps its own independent field
/// and its mean.
#[test]
fn weibull_fields_with_a_correlation_length() {
    use HeterogeneousProperty::*;
    let (nx, ny, dx) = (120usize, 120usize, 0.1);
    let x: Vec<f64> = (0..nx * ny).map(|k| (k % nx) as f64 * dx).collect();
    let y: Vec<f64> = (0..nx * ny).map(|k| (k / nx) as f64 * dx).collect();
    let base = BTreeMap::from([(YoungsModulus, vec![1e9; nx * ny]), (Cohesion, vec![2e5; nx * ny])]);
    let pos = Positions { x: &x, y: &y, bbox: [[0.0, 0.0], [12.0, 12.0]] };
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
    assert!(r > 0.80 && r < 0.91, "neighbour correlation {r}");
    // E and c are independent fields.
    let e: Vec<f64> = red[&YoungsModulus].iter().map(|v| v / 1e9 - 1.0).collect();
    let cc: Vec<f64> = c.iter().map(|v| v / 2e5 - 1.0).collect();
    let cross = e.iter().zip(&cc).map(|(a, b)| a * b).sum::<f64>() / e.len() as f64 / 0.12f64.powi(2);
    assert!(cross.abs() < 0.3, "E–c correlation {cross}");
    assert!(heterogeneous_fields(&spec(Some(1.0)), &base, None, 4).is_err(), "positions are needed");
}
