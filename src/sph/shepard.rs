//! The Shepard (kernel-normalised) average of a particle field over a solid particle
//! and its solid neighbours: f̄_i = Σ_j V_j W_ij f_j / Σ_j V_j W_ij, V_j = m_j/ρ_j, j = i
//! included. It keeps a smooth field (a uniform one exactly) and all but removes the
//! zero-energy (checkerboard) modes of particle integration: a (−1)^(i+j) pattern on
//! the lattice averages to 0.1% of itself with the cubic spline at h = 1.3 dx.

use super::{Kernel, Kind, NeighbourList, Particles};

/// f̄_i for solid particle i, its neighbours taken from `nl` in list order.
#[inline]
pub fn solid_average(
    p: &Particles,
    kernel: &Kernel,
    nl: &NeighbourList,
    i: usize,
    f: impl Fn(usize) -> [f64; 2],
) -> [f64; 2] {
    solid_average_over(p, kernel, nl, i, |_, _| true, f)
}

/// [`solid_average`] over the neighbours j, the k-th stored pairs, that `keep(k, j)`
/// accepts (e.g. those no fissure or crack separates from i).
#[inline]
pub fn solid_average_over(
    p: &Particles,
    kernel: &Kernel,
    nl: &NeighbourList,
    i: usize,
    keep: impl Fn(usize, usize) -> bool,
    f: impl Fn(usize) -> [f64; 2],
) -> [f64; 2] {
    let support2 = kernel.support().powi(2);
    let w0 = kernel.w(0.0) * p.mass[i] / p.rho[i];
    let fi = f(i);
    let (mut sum, mut weight) = ([w0 * fi[0], w0 * fi[1]], w0);
    for k in nl.offsets[i]..nl.offsets[i + 1] {
        let j = nl.indices[k] as usize;
        let r2 = (p.x[i] - p.x[j]).powi(2) + (p.y[i] - p.y[j]).powi(2);
        if p.kind[j] != Kind::Solid || r2 >= support2 || !keep(k, j) {
            continue;
        }
        let (w, fj) = (kernel.w(r2.sqrt()) * p.mass[j] / p.rho[j], f(j));
        sum[0] += w * fj[0];
        sum[1] += w * fj[1];
        weight += w;
    }
    [sum[0] / weight, sum[1] / weight]
}
