//! Deterministic parallel loops and reductions.
//!
//! Per-particle loops write each particle's own slot, so they are exact in any order.
//! rayon's `sum()` splits work by thread count, so floating-point sums change with the
//! number of threads. These helpers sum fixed-size chunks in parallel and then the
//! chunk totals in order: the result is bit-identical for any thread count.

use rayon::prelude::*;

const CHUNK: usize = 4096;

/// Σ f(i) for i in 0..n, bit-identical for any thread count.
pub fn sum<F: Fn(usize) -> f64 + Sync>(n: usize, f: F) -> f64 {
    let partial: Vec<f64> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut s = 0.0;
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                s += f(i);
            }
            s
        })
        .collect();
    partial.iter().sum()
}

/// max f(i) for i in 0..n (max is order-independent, so a plain parallel max is exact).
pub fn max<F: Fn(usize) -> f64 + Sync + Send>(n: usize, f: F) -> f64 {
    (0..n).into_par_iter().map(f).reduce(|| f64::NEG_INFINITY, f64::max)
}

/// `f(i, &mut out[i])` for every particle: in parallel, or serially on one thread
/// (rayon's scheduling is pure overhead there). The same arithmetic either way.
pub fn for_each_particle<T: Send>(out: &mut [T], f: impl Fn(usize, &mut T) + Sync + Send) {
    if rayon::current_num_threads() == 1 {
        out.iter_mut().enumerate().for_each(|(i, o)| f(i, o));
    } else {
        out.par_iter_mut().enumerate().for_each(|(i, o)| f(i, o));
    }
}

/// `f(i)` for every one of `n` particles, collected in index order (straight into the
/// vector: no default values written first).
pub fn map_particles<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    if rayon::current_num_threads() == 1 { (0..n).map(f).collect() } else { (0..n).into_par_iter().map(f).collect() }
}

#[cfg(test)]
mod tests {
    #[test]
    fn sum_is_independent_of_thread_count() {
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e-3 + 1.0 / (1.0 + i as f64);
        let n = 100_003;
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| super::sum(n, f));
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| super::sum(n, f));
        let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap().install(|| super::sum(n, f));
        assert_eq!(one.to_bits(), two.to_bits());
        assert_eq!(one.to_bits(), three.to_bits());
    }
}
