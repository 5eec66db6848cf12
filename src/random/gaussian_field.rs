//! Stationary Gaussian random fields with a correlation length, for heterogeneity that
//! does not change with the particle spacing.
//!
//! **Correlation function** (isotropic Markov; Fenton & Griffiths, *Risk Assessment in
//! Geotechnical Engineering*, 2008):
//! ρ(τ) = exp(−2τ/ℓ), τ the distance between two points and ℓ the correlation length
//! (the *scale of fluctuation*: ∫ρ dτ over the line = ℓ). The field has mean 0 and
//! variance 1.
//!
//! **Method: circulant embedding** (Dietrich & Newsam 1997; Kroese & Botev 2015,
//! "Spatial process simulation"): exact, not approximate, on a regular grid. The grid's
//! covariance matrix is embedded in a block-circulant one on an `mx × my` torus
//! (`m ≥ 2(n − 1)` per axis, the covariance taken at the minimum-image distance), whose
//! eigenvalues λ are the 2-D DFT of its first row. With ξ complex with independent
//! standard normal parts, the DFT of √(λ/M)·ξ (M = mx·my) has real and imaginary parts
//! that are two independent fields with exactly the covariance ρ on the grid; we use
//! the real part. A negative eigenvalue (an embedding too small for the correlation) is
//! answered by growing the torus; should some remain after two enlargements, they are
//! set to 0 if they carry less than [`MAX_CLIPPED`] of the variance (and the field
//! rescaled to unit variance), else the torus grows on, up to a limit, then it is an
//! error. Correlation lengths many times the body need such clipping.
//!
//! **FFT crate: `rustfft`** (pure Rust, maintained, any length, MIT/Apache). It is built
//! without its SIMD features and used through the scalar planner: the SIMD kernels are
//! chosen at run time from the processor's features, which would make the last bits of a
//! field depend on the machine a shard ran on; the scalar code gives the same bits on
//! every machine, and a slope's field is small (the FFT is milliseconds).
//!
//! **On the particles** ([`PointField`]): the grid has the particle spacing and its
//! origin at the lowest-left solid particle, so every particle of a lattice scene sits
//! on a node and takes that node's value exactly. A point between nodes (none in the
//! shipped scenes) takes the bilinear interpolation of its four nodes divided by the
//! interpolant's exact standard deviation, so its marginal stays N(0, 1).
//!
//! Determinism: the field is a pure function of the generator's state and the grid;
//! the normals are drawn in a fixed order (node k takes normals 2k, 2k + 1 of the
//! stream) and nothing runs in parallel, so the result is the same for any thread count.

use super::dist::UniformSource;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlannerScalar};
use std::sync::Arc;

/// The largest share of the total variance that clipped negative eigenvalues may carry
/// (accepted after two enlargements of the torus; the field is rescaled to unit
/// variance, and its correlation is then off by about this share).
pub const MAX_CLIPPED: f64 = 1e-3;

/// The largest torus (nodes) an embedding may use: 2²² complex values, 64 MiB.
const MAX_TORUS: usize = 1 << 22;

/// The Markov correlation exp(−2τ/ℓ) at distance `tau` for correlation length `ell`.
pub fn markov_correlation(tau: f64, ell: f64) -> f64 {
    (-2.0 * tau / ell).exp()
}

/// The smallest 2ᵃ3ᵇ5ᶜ ≥ n (fast FFT lengths).
fn fast_length(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut k = m;
        for p in [2, 3, 5] {
            while k.is_multiple_of(p) {
                k /= p;
            }
        }
        if k == 1 {
            return m;
        }
        m += 1;
    }
}

/// A generator of fields with correlation ρ on an `nx × ny` grid of spacing `spacing`.
pub struct GridField {
    pub nx: usize,
    pub ny: usize,
    pub spacing: f64,
    pub ell: f64,
    mx: usize,
    my: usize,
    /// √(λ/M) per torus node, row-major (index j·mx + i).
    amplitude: Vec<f64>,
    fft_x: Arc<dyn Fft<f64>>,
    fft_y: Arc<dyn Fft<f64>>,
    /// Share of the variance carried by clipped negative eigenvalues (0 almost always).
    pub clipped: f64,
}

/// In-place 2-D DFT of a row-major `mx × my` array (rows of length mx).
fn fft2(data: &mut [Complex64], mx: usize, my: usize, fft_x: &dyn Fft<f64>, fft_y: &dyn Fft<f64>) {
    fft_x.process(data);
    let mut t = vec![Complex64::new(0.0, 0.0); data.len()];
    for j in 0..my {
        for i in 0..mx {
            t[i * my + j] = data[j * mx + i];
        }
    }
    fft_y.process(&mut t);
    for j in 0..my {
        for i in 0..mx {
            data[j * mx + i] = t[i * my + j];
        }
    }
}

impl GridField {
    /// Sets up the embedding. Errors when `ell` is not > 0 and finite, the grid is empty,
    /// or no torus up to [`MAX_TORUS`] nodes embeds the correlation well enough.
    pub fn new(nx: usize, ny: usize, spacing: f64, ell: f64) -> Result<GridField, String> {
        if !(ell.is_finite() && ell > 0.0) {
            return Err(format!("correlation length {ell} must be finite and > 0"));
        }
        if !(spacing.is_finite() && spacing > 0.0) || nx == 0 || ny == 0 {
            return Err(format!("a field grid needs nodes and a spacing > 0 (got {nx} × {ny}, {spacing})"));
        }
        let mut planner = FftPlannerScalar::<f64>::new();
        let (mut mx, mut my) = (fast_length(2 * (nx - 1)), fast_length(2 * (ny - 1)));
        if mx * my > MAX_TORUS {
            return Err(format!(
                "a {nx} × {ny} field grid needs a circulant embedding larger than {MAX_TORUS} nodes; \
                 use a coarser spacing"
            ));
        }
        let mut attempts = 0;
        loop {
            let (fft_x, fft_y) = (planner.plan_fft_forward(mx), planner.plan_fft_forward(my));
            let mut c: Vec<Complex64> = Vec::with_capacity(mx * my);
            for j in 0..my {
                let dy = j.min(my - j) as f64 * spacing;
                for i in 0..mx {
                    let dx = i.min(mx - i) as f64 * spacing;
                    c.push(Complex64::new(markov_correlation(dx.hypot(dy), ell), 0.0));
                }
            }
            fft2(&mut c, mx, my, fft_x.as_ref(), fft_y.as_ref());
            let total: f64 = c.iter().map(|l| l.re.abs()).sum();
            let negative: f64 = c.iter().map(|l| (-l.re).max(0.0)).sum();
            let clipped = negative / total;
            // Grow the torus along both axes (padding moves the wrap-around away).
            let (nmx, nmy) = (fast_length(mx + mx / 2), fast_length(my + my / 2));
            let last = nmx * nmy > MAX_TORUS;
            attempts += 1;
            if clipped <= 1e-12 || ((last || attempts > 2) && clipped <= MAX_CLIPPED) {
                // Clipping adds variance: rescale so that the variance stays exactly 1.
                let kept: f64 = c.iter().map(|l| l.re.max(0.0)).sum();
                let sum: f64 = c.iter().map(|l| l.re).sum();
                let scale = sum / kept / (mx * my) as f64;
                let amplitude = c.iter().map(|l| (l.re.max(0.0) * scale).sqrt()).collect();
                return Ok(GridField { nx, ny, spacing, ell, mx, my, amplitude, fft_x, fft_y, clipped });
            }
            if last {
                return Err(format!(
                    "correlation length {ell} m on a {nx} × {ny} grid of spacing {spacing} m: no circulant \
                     embedding up to {MAX_TORUS} nodes is positive definite ({clipped:.1e} of the \
                     variance negative); use a coarser spacing or a shorter correlation length"
                ));
            }
            (mx, my) = (nmx, nmy);
        }
    }

    /// One field, row-major (node (i, j) at index j·nx + i), from 2·mx·my standard
    /// normals of `rng`.
    pub fn sample(&self, rng: &mut impl UniformSource) -> Vec<f64> {
        let mut w: Vec<Complex64> = self
            .amplitude
            .iter()
            .map(|&a| {
                let (re, im) = (rng.next_standard_normal(), rng.next_standard_normal());
                Complex64::new(a * re, a * im)
            })
            .collect();
        fft2(&mut w, self.mx, self.my, self.fft_x.as_ref(), self.fft_y.as_ref());
        let mut out = Vec::with_capacity(self.nx * self.ny);
        for j in 0..self.ny {
            out.extend(w[j * self.mx..j * self.mx + self.nx].iter().map(|z| z.re));
        }
        out
    }

    /// The torus size (for tests and messages).
    pub fn torus(&self) -> (usize, usize) {
        (self.mx, self.my)
    }
}

/// Node offset below which a point counts as sitting on the node (fraction of a spacing).
const ON_NODE: f64 = 1e-9;

/// Where a point takes its value: a node, or four nodes with weights normalised so
/// that the interpolant has unit variance.
#[derive(Debug, Clone, PartialEq)]
enum Site {
    Node(usize),
    Between([usize; 4], [f64; 4]),
}

/// A standard normal field with correlation exp(−2τ/ℓ) at fixed points (x[k], y[k]),
/// on a grid of spacing `spacing` anchored at the lowest-left point (see the module
/// doc). The value of a point depends on its position, not on the order of the points.
pub struct PointField {
    grid: GridField,
    sites: Vec<Site>,
}

impl PointField {
    pub fn new(x: &[f64], y: &[f64], spacing: f64, ell: f64) -> Result<PointField, String> {
        if x.len() != y.len() || x.is_empty() {
            return Err(format!("a field needs points: {} x and {} y coordinates", x.len(), y.len()));
        }
        let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (x0, y0) = (min(x), min(y));
        // One node beyond the farthest point, for the interpolation.
        let nodes = |lo: f64, hi: f64| ((hi - lo) / spacing + ON_NODE).floor() as usize + 2;
        let (nx, ny) = (nodes(x0, max(x)), nodes(y0, max(y)));
        let grid = GridField::new(nx, ny, spacing, ell)?;
        let locate = |v: f64, lo: f64, n: usize| {
            let f = (v - lo) / spacing;
            let i = ((f + ON_NODE).floor() as usize).min(n - 2);
            let w = f - i as f64;
            (i, if w.abs() < ON_NODE { 0.0 } else { w })
        };
        let corners = [(0usize, 0usize), (1, 0), (0, 1), (1, 1)];
        let sites = x
            .iter()
            .zip(y)
            .map(|(&px, &py)| {
                let (i, wx) = locate(px, x0, nx);
                let (j, wy) = locate(py, y0, ny);
                if wx == 0.0 && wy == 0.0 {
                    return Site::Node(j * nx + i);
                }
                let weight = |(a, b): (usize, usize)| {
                    (if a == 1 { wx } else { 1.0 - wx }) * (if b == 1 { wy } else { 1.0 - wy })
                };
                // Var(Σ w_k Z_k) = Σ_k Σ_l w_k w_l ρ(d_kl): divide it out.
                let mut var = 0.0;
                for &(a, b) in &corners {
                    for &(c, d) in &corners {
                        let tau = spacing * (a as f64 - c as f64).hypot(b as f64 - d as f64);
                        var += weight((a, b)) * weight((c, d)) * markov_correlation(tau, ell);
                    }
                }
                let sd = var.sqrt();
                Site::Between(corners.map(|(a, b)| (j + b) * nx + i + a), corners.map(|c| weight(c) / sd))
            })
            .collect();
        Ok(PointField { grid, sites })
    }

    /// One field at the points, from the normals of `rng` (see [`GridField::sample`]).
    pub fn sample(&self, rng: &mut impl UniformSource) -> Vec<f64> {
        let g = self.grid.sample(rng);
        self.sites
            .iter()
            .map(|s| match s {
                Site::Node(k) => g[*k],
                Site::Between(k, w) => k.iter().zip(w).map(|(&k, w)| w * g[k]).sum(),
            })
            .collect()
    }

    /// The grid behind the points.
    pub fn grid(&self) -> &GridField {
        &self.grid
    }
}

/// The standard normal CDF Φ(z) and its complement 1 − Φ(z) = Φ(−z), each accurate
/// to a few ulps also in its small tail (through erfc).
pub fn normal_cdf_pair(z: f64) -> (f64, f64) {
    let lower = 0.5 * libm::erfc(-z / std::f64::consts::SQRT_2);
    let upper = 0.5 * libm::erfc(z / std::f64::consts::SQRT_2);
    (lower, upper)
}

/// −ln(1 − Φ(z)): the unit-exponential variate of the Gaussian value z (Φ(Z) is
/// uniform, so this is Exp(1) distributed), accurate at both ends.
pub fn exponential_of_normal(z: f64) -> f64 {
    let (lower, upper) = normal_cdf_pair(z);
    if z >= 0.0 { -upper.ln() } else { -(-lower).ln_1p() }
}

#[cfg(test)]
#[path = "gaussian_field_tests.rs"]
mod tests;
