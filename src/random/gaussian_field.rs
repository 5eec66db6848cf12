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
//! **On the particles** ([`PointField`]): the grid does not depend on the particles. Its
//! spacing is ℓ/[`NODES_PER_LENGTH`] and its first node is the lower-left corner of a
//! box the caller gives (the scene's body as drawn, before its lattice is snapped to the
//! spacing), with one node beyond the box's far edges; so one seed gives one grid
//! field, and one value at a given point, whatever the particle spacing, and a refined
//! replicate is the same rock. A point takes the bilinear interpolation of its four
//! nodes divided by the interpolant's exact standard deviation, so its marginal stays
//! N(0, 1) (a point on a node takes that node's value). The normalisation makes the
//! interpolant a little smoother than the field: at ℓ/16 its correlation at τ = ℓ/2 is
//! 0.396 on average instead of e⁻¹ = 0.368 (an effective ℓ 8% longer; 0.424, +16%, at
//! ℓ/8; 0.48, +36%, at ℓ/4), which is well inside how well a rock mass's ℓ is ever
//! known; a finer grid costs (ℓ/spacing)² nodes per ℓ² of body. The ratio does not
//! depend on the particle spacing: the paper's slope (509 × 486 m) at ℓ = 30 m is a
//! 273 × 261 grid at every spacing.
//!
//! **Size limit**: the torus has at most [`MAX_TORUS`] nodes (≈ 200 MB while a field is
//! drawn); a correlation length too short for the box is an error that gives the grid
//! it would need and the shortest ℓ that fits ([`check_fits`]).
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

/// The largest torus (nodes) an embedding may use: 2²² complex values, 64 MiB each for
/// the eigenvalues' transform, the draw and its transposition buffer.
pub const MAX_TORUS: usize = 1 << 22;

/// Grid nodes per correlation length: a [`PointField`]'s grid spacing is ℓ/16 (see the
/// module doc for why), whatever the particle spacing.
pub const NODES_PER_LENGTH: f64 = 16.0;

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

/// The first circulant torus (mx, my) of an `nx × ny` grid (before any enlargement).
fn first_torus(nx: usize, ny: usize) -> (usize, usize) {
    (fast_length(2 * (nx.max(1) - 1)), fast_length(2 * (ny.max(1) - 1)))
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
        let (mut mx, mut my) = first_torus(nx, ny);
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

/// The box a field covers, [[x0, y0], [x1, y1]] (either corner order is accepted).
pub type FieldBox = [[f64; 2]; 2];

/// The grid of a [`PointField`] over `bbox` for correlation length `ell`: its lower-left
/// node (x0, y0), spacing ℓ/[`NODES_PER_LENGTH`] and node counts, which reach one node
/// beyond the box's far edges. It depends on the box and ℓ alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGrid {
    pub x0: f64,
    pub y0: f64,
    pub spacing: f64,
    pub nx: usize,
    pub ny: usize,
}

impl FieldGrid {
    pub fn new(bbox: FieldBox, ell: f64) -> Result<FieldGrid, String> {
        if !(ell.is_finite() && ell > 0.0) {
            return Err(format!("correlation length {ell} must be finite and > 0"));
        }
        if bbox.iter().flatten().any(|v| !v.is_finite()) {
            return Err(format!("the field's box {bbox:?} is not finite"));
        }
        let (x0, x1) = (bbox[0][0].min(bbox[1][0]), bbox[0][0].max(bbox[1][0]));
        let (y0, y1) = (bbox[0][1].min(bbox[1][1]), bbox[0][1].max(bbox[1][1]));
        let spacing = ell / NODES_PER_LENGTH;
        let nodes = |lo: f64, hi: f64| ((hi - lo) / spacing + ON_NODE).floor() as usize + 2;
        Ok(FieldGrid { x0, y0, spacing, nx: nodes(x0, x1), ny: nodes(y0, y1) })
    }

    /// The number of nodes of this grid's first circulant torus; a lower bound
    /// 2(nx − 1)·2(ny − 1) when that alone exceeds [`MAX_TORUS`] (the exact FFT lengths
    /// of huge grids are not worth finding).
    pub fn torus_nodes(&self) -> f64 {
        let bound = 4.0 * (self.nx as f64 - 1.0).max(1.0) * (self.ny as f64 - 1.0).max(1.0);
        if bound > MAX_TORUS as f64 {
            return bound;
        }
        let (mx, my) = first_torus(self.nx, self.ny);
        (mx * my) as f64
    }
}

/// Whether a field of correlation length `ell` over `bbox` fits in [`MAX_TORUS`] nodes;
/// if not, a message with the grid it would need and the shortest ℓ that fits (to the
/// mm above). Callers prefix the key that holds ℓ.
pub fn check_fits(bbox: FieldBox, ell: f64) -> Result<(), String> {
    let grid = FieldGrid::new(bbox, ell)?;
    let nodes = grid.torus_nodes();
    if nodes <= MAX_TORUS as f64 {
        return Ok(());
    }
    let fits = |l: f64| FieldGrid::new(bbox, l).is_ok_and(|g| g.torus_nodes() <= MAX_TORUS as f64);
    // The torus shrinks as ℓ grows: bisect between ℓ (too short) and a length that fits.
    let (mut lo, mut hi) = (ell, ell.max(1e-3));
    while !fits(hi) {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) { hi = mid } else { lo = mid }
    }
    let mut shortest = (hi * 1000.0).ceil() / 1000.0;
    while !fits(shortest) {
        shortest += 1e-3;
    }
    Err(format!(
        "correlation length {ell} m over the body's {} × {} m box needs a {} × {} field grid \
         (spacing ℓ/{NODES_PER_LENGTH} = {} m) whose circulant embedding has {nodes:.3e} nodes, more than \
         the limit of {MAX_TORUS}; the shortest correlation length that fits this body is {shortest:.3} m",
        (bbox[1][0] - bbox[0][0]).abs(),
        (bbox[1][1] - bbox[0][1]).abs(),
        grid.nx,
        grid.ny,
        grid.spacing,
    ))
}

/// A standard normal field with correlation exp(−2τ/ℓ) at fixed points (x[k], y[k]) of
/// a box, on the [`FieldGrid`] of that box and ℓ (see the module doc): the value of a
/// point depends on its position, the box and ℓ, not on the other points or their order.
pub struct PointField {
    grid: GridField,
    frame: FieldGrid,
    sites: Vec<Site>,
}

impl PointField {
    /// Errors when the points are empty or lie outside `bbox` (by more than a
    /// millionth of the grid spacing), or the field does not fit ([`check_fits`]).
    pub fn new(x: &[f64], y: &[f64], bbox: FieldBox, ell: f64) -> Result<PointField, String> {
        if x.len() != y.len() || x.is_empty() {
            return Err(format!("a field needs points: {} x and {} y coordinates", x.len(), y.len()));
        }
        check_fits(bbox, ell)?;
        let frame = FieldGrid::new(bbox, ell)?;
        let FieldGrid { x0, y0, spacing, nx, ny } = frame;
        let grid = GridField::new(nx, ny, spacing, ell)?;
        let slack = 1e-6 * spacing;
        let (bx1, by1) = (bbox[0][0].max(bbox[1][0]), bbox[0][1].max(bbox[1][1]));
        if let Some(k) = (0..x.len())
            .find(|&k| !(x[k] >= x0 - slack && x[k] <= bx1 + slack && y[k] >= y0 - slack && y[k] <= by1 + slack))
        {
            return Err(format!(
                "point ({}, {}) lies outside the field's box [{x0}, {bx1}] × [{y0}, {by1}]",
                x[k], y[k]
            ));
        }
        let locate = |v: f64, lo: f64, n: usize| {
            let f = ((v - lo) / spacing).max(0.0);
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
        Ok(PointField { grid, frame, sites })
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

    /// Where that grid lies.
    pub fn frame(&self) -> FieldGrid {
        self.frame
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
