//! The small statistics behind the sweep pictures: intervals of a mean, running
//! estimates, rank correlation, histograms.
//!
//! * Mean of n values: x̄ ± t₀.₉₇₅,ₙ₋₁·s/√n (Student t; `None` for n < 2).
//! * Spearman's ρ: Pearson's correlation of the ranks, ties given their average rank;
//!   its 95% interval by Fisher's z with the variance 1.06/(n − 3) of Fieller, Hartley
//!   & Pearson (1957): tanh(atanh ρ ± 1.96·√(1.06/(n − 3))), for n > 3.

use super::summary::{Z95, wilson};

/// t₀.₉₇₅ for 1 to 30 degrees of freedom (two-sided 95%).
const T975: [f64; 30] = [
    12.706_205, 4.302_653, 3.182_446, 2.776_445, 2.570_582, 2.446_912, 2.364_624, 2.306_004, 2.262_157, 2.228_139,
    2.200_985, 2.178_813, 2.160_369, 2.144_787, 2.131_450, 2.119_905, 2.109_816, 2.100_922, 2.093_024, 2.085_963,
    2.079_614, 2.073_873, 2.068_658, 2.063_899, 2.059_539, 2.055_529, 2.051_831, 2.048_407, 2.045_230, 2.042_272,
];

/// The 0.975 quantile of Student's t with `df` ≥ 1 degrees of freedom: the table up to
/// 30, beyond it the Cornish–Fisher expansion (Abramowitz & Stegun 26.7.5), whose
/// error there is below 1e-5.
pub fn t975(df: usize) -> f64 {
    if (1..=30).contains(&df) {
        return T975[df - 1];
    }
    let (z, n) = (Z95, df.max(1) as f64);
    let g1 = (z.powi(3) + z) / 4.0;
    let g2 = (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0;
    let g3 = (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / 384.0;
    z + g1 / n + g2 / (n * n) + g3 / (n * n * n)
}

/// Mean and its 95% t interval; the interval is `None` for fewer than two values.
pub fn mean_ci(v: &[f64]) -> Option<(f64, Option<(f64, f64)>)> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return Some((mean, None));
    }
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let half = t975(v.len() - 1) * sd / n.sqrt();
    Some((mean, Some((mean - half, mean + half))))
}

/// Ranks 1..n of `v`, ties sharing their average rank.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && v[order[end]] == v[order[start]] {
            end += 1;
        }
        let average = (start + end + 1) as f64 / 2.0;
        for &k in &order[start..end] {
            r[k] = average;
        }
        start = end;
    }
    r
}

fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Spearman's rank correlation of paired values; `None` with fewer than 3 pairs or
/// when either side is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    pearson(&ranks(x), &ranks(y))
}

/// The 95% interval of a Spearman ρ from n pairs (Fisher z, Fieller et al.); `None`
/// for n ≤ 3.
pub fn spearman_ci(rho: f64, n: usize) -> Option<(f64, f64)> {
    if n <= 3 {
        return None;
    }
    let z = rho.clamp(-0.999_999, 0.999_999).atanh();
    let half = Z95 * (1.06 / (n as f64 - 3.0)).sqrt();
    Some(((z - half).tanh(), (z + half).tanh()))
}

/// One point of a running estimate: after `k` runs, the estimate and its 95% interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Running {
    pub k: usize,
    pub value: f64,
    pub interval: Option<(f64, f64)>,
}

/// The running mean (with its t interval) of the values seen so far; runs without a
/// value (`None`) count in k but not in the mean.
pub fn running_mean(v: &[Option<f64>]) -> Vec<Running> {
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for (k, x) in v.iter().enumerate() {
        if let Some(x) = x {
            seen.push(*x);
        }
        if let Some((mean, interval)) = mean_ci(&seen) {
            out.push(Running { k: k + 1, value: mean, interval });
        }
    }
    out
}

/// The running proportion of `true` among the answered runs (`None`: no answer),
/// with its Wilson interval.
pub fn running_proportion(v: &[Option<bool>]) -> Vec<Running> {
    let (mut hits, mut n) = (0u64, 0u64);
    let mut out = Vec::new();
    for (k, x) in v.iter().enumerate() {
        if let Some(b) = x {
            n += 1;
            hits += u64::from(*b);
        }
        if n > 0 {
            out.push(Running { k: k + 1, value: hits as f64 / n as f64, interval: wilson(hits, n, Z95) });
        }
    }
    out
}

/// Equal-width histogram bins over the range of `v`: ⌈√n⌉ bins, between 5 and 30.
/// Returns (left edge, width, count) per bin; a constant sample gets one bin of width
/// 10% of its value (or 1).
pub fn histogram(v: &[f64]) -> Vec<(f64, f64, usize)> {
    if v.is_empty() {
        return Vec::new();
    }
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        let w = if lo != 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return vec![(lo - w / 2.0, w, v.len())];
    }
    let bins = ((v.len() as f64).sqrt().ceil() as usize).clamp(5, 30);
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in v {
        counts[(((x - lo) / w) as usize).min(bins - 1)] += 1;
    }
    counts.into_iter().enumerate().map(|(k, c)| (lo + k as f64 * w, w, c)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles() {
        assert_eq!(t975(1), 12.706_205);
        assert!((t975(10) - 2.228_139).abs() < 1e-6);
        // Beyond the table: R's qt(0.975, 31) = 2.039513, qt(0.975, 100) = 1.983972.
        assert!((t975(31) - 2.039_513).abs() < 2e-5, "{}", t975(31));
        assert!((t975(100) - 1.983_972).abs() < 1e-5, "{}", t975(100));
    }

    #[test]
    fn mean_interval_by_hand() {
        // 1, 2, 3, 4: mean 2.5, s = 1.29099, t₃ = 3.182446: half-width 2.05426.
        let (m, ci) = mean_ci(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        let (lo, hi) = ci.unwrap();
        assert_eq!(m, 2.5);
        assert!((hi - 2.5 - 2.054_26).abs() < 1e-4 && (2.5 - lo - 2.054_26).abs() < 1e-4);
        assert_eq!(mean_ci(&[3.0]), Some((3.0, None)));
        assert_eq!(mean_ci(&[]), None);
    }

    #[test]
    fn spearman_by_hand() {
        assert_eq!(ranks(&[10.0, 30.0, 20.0, 20.0]), vec![1.0, 4.0, 2.5, 2.5]);
        // Monotone but not linear: ρ = 1 (Pearson would be < 1).
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| v.powi(3)).collect();
        assert!((spearman(&x, &y).unwrap() - 1.0).abs() < 1e-12);
        let rev: Vec<f64> = y.iter().map(|v| -v).collect();
        assert!((spearman(&x, &rev).unwrap() + 1.0).abs() < 1e-12);
        // scipy.stats.spearmanr([1,2,3,4,5], [2,1,4,3,5]) = 0.8.
        assert!((spearman(&x, &[2.0, 1.0, 4.0, 3.0, 5.0]).unwrap() - 0.8).abs() < 1e-12);
        // With ties: spearmanr([1,2,2,3], [1,2,3,4]) = 0.9486833.
        assert!((spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 2.0, 3.0, 4.0]).unwrap() - 0.948_683_3).abs() < 1e-7);
        assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
        let (lo, hi) = spearman_ci(0.5, 30).unwrap();
        assert!(lo < 0.5 && hi > 0.5 && lo > 0.1 && hi < 0.8, "{lo} {hi}");
        assert_eq!(spearman_ci(0.5, 3), None);
    }

    #[test]
    fn running_estimates_and_bins() {
        let r = running_mean(&[Some(1.0), None, Some(3.0)]);
        assert_eq!((r[0].k, r[0].value, r[0].interval), (1, 1.0, None));
        assert_eq!((r[2].k, r[2].value), (3, 2.0));
        assert!(r[2].interval.is_some());
        let p = running_proportion(&[None, Some(true), Some(false)]);
        assert_eq!((p[0].k, p[0].value), (2, 1.0));
        assert_eq!(p[1].value, 0.5);
        assert_eq!(p[1].interval, wilson(1, 2, Z95));
        let h = histogram(&[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(h.len(), 5);
        assert_eq!(h.iter().map(|b| b.2).sum::<usize>(), 6);
        assert_eq!(h[4].2, 2, "the maximum falls in the last bin");
        assert_eq!(histogram(&[2.0, 2.0]), vec![(1.9, 0.2, 2)]);
    }
}
