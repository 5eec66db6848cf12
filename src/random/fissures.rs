//! Random fissure generating method, RFGM (Sec. 2.5, Eq. 10–12).
//!
//! Generation ([`generate`]): N = round(Q·S) fissures over the generation region S
//! (default: the body's box as drawn, the same at every spacing), or `count` fissures,
//! then the `traces` placed by hand (not in the paper, which draws every fissure; its
//! Fig. 14 shows two). For
//! each random fissure, in this fixed order: centre x, centre y (uniform over the
//! region, one uniform each), length
//! (its `Dist`, truncated to > 0 by rejection, see `dist.rs`), dip (its `Dist`, degrees
//! from +x, counter-clockwise). With `generator: lcg` the uniforms come from MINSTD
//! (Eq. 10, seeded by the run seed) and normals from Box–Muller (Eq. 11 corrected);
//! with `chacha` from the `Stream::Fissures` ChaCha8 stream.
//!
//! **Erratum Eq. 12:** the y end points use sin θ: fx = fx0 ± (fl/2)·cos θ,
//! fy = fy0 ± (fl/2)·sin θ (the paper prints cos θ twice). End point 0 is the "−" end.
//!
//! Marking ([`mark`], Sec. 2.5.2): search points along each fissure, both end points
//! included, at a spacing of at most dx/2 (the paper asks for search points without a
//! spacing; ≤ dx/2 keeps the union of search discs within 3% of the full band width
//! 2d: at dx spacing the band narrows to 2·√(d² − dx²/4) = 0.89·2d between points).
//! Every particle within d = 1.1·dx of a search point (distance ≤ d) is a fissure
//! particle. A uniform grid (cell ≥ d) makes it O(particles + search points).

use super::dist::{Dist, UniformSource, check, sample, sample_positive};
use super::lcg::Minstd;
use super::streams::{Stream, rng_for};
use serde::{Deserialize, Serialize};

/// One straight fissure: end points, length fl (m) and dip θ (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fissure {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    pub length: f64,
    pub dip: f64,
}

/// Distance from (x, y) to the segment from `a` to `b`.
pub fn segment_distance(a: [f64; 2], b: [f64; 2], x: f64, y: f64) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((x - a[0]) * dx + (y - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    ((x - a[0] - t * dx).powi(2) + (y - a[1] - t * dy).powi(2)).sqrt()
}

impl Fissure {
    /// End points by Eq. 12 (corrected) from the centre, length and dip (degrees).
    pub fn from_centre(cx: f64, cy: f64, length: f64, dip: f64) -> Self {
        let (s, c) = dip.to_radians().sin_cos();
        let (hx, hy) = (0.5 * length * c, 0.5 * length * s);
        Fissure { x0: cx - hx, y0: cy - hy, x1: cx + hx, y1: cy + hy, length, dip }
    }

    /// Distance from (x, y) to the segment.
    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        segment_distance([self.x0, self.y0], [self.x1, self.y1], x, y)
    }

    /// The unit normal (−t_y, t_x) of the segment's direction t from end 0 to end 1
    /// (un-oriented for the joint's purposes).
    #[inline]
    pub fn normal(&self) -> [f64; 2] {
        let (dx, dy) = (self.x1 - self.x0, self.y1 - self.y0);
        let len = dx.hypot(dy);
        if len > 0.0 { [-dy / len, dx / len] } else { [0.0, 1.0] }
    }
}

/// Upper bound on N, so a mistyped density is an error rather than an allocation.
pub const MAX_FISSURES: usize = 10_000_000;

/// The fissures of a study (see the module doc). `bbox` ([[xmin, ymin], [xmax, ymax]])
/// is used when `spec.region` is None; either corner order is accepted.
pub fn generate(spec: &Fissures, bbox: [[f64; 2]; 2], seed: u64) -> Result<Vec<Fissure>, String> {
    let region = spec.region.unwrap_or(bbox);
    if region.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!("fissures: region {region:?} is not finite"));
    }
    let [xmin, xmax] = minmax(region[0][0], region[1][0]);
    let [ymin, ymax] = minmax(region[0][1], region[1][1]);
    let area = (xmax - xmin) * (ymax - ymin);
    let n = match (spec.density, spec.count) {
        (None, None) if !spec.traces.is_empty() => 0,
        (Some(q), None) => {
            if !(q.is_finite() && q >= 0.0) {
                return Err(format!("fissures: density {q} must be finite and ≥ 0"));
            }
            let n = (q * area).round();
            if n > MAX_FISSURES as f64 {
                return Err(format!("fissures: N = Q·S = {n} exceeds {MAX_FISSURES}"));
            }
            n as usize
        }
        (None, Some(c)) => usize::try_from(c)
            .ok()
            .filter(|&c| c <= MAX_FISSURES)
            .ok_or_else(|| format!("fissures: count {c} exceeds {MAX_FISSURES}"))?,
        _ => return Err("fissures: give exactly one of `density` and `count`, or `traces`".into()),
    };
    let mut out = if n == 0 {
        Vec::new()
    } else {
        let (Some(length), Some(dip)) = (&spec.length, &spec.dip) else {
            return Err("fissures: random fissures need `length` and `dip`".into());
        };
        check(length, "fissures.length")?;
        check(dip, "fissures.dip")?;
        let region = [[xmin, ymin], [xmax, ymax]];
        match spec.generator {
            FissureGenerator::Lcg => draw(length, dip, region, n, &mut Minstd::from_run_seed(seed))?,
            FissureGenerator::Chacha => draw(length, dip, region, n, &mut rng_for(seed, Stream::Fissures))?,
        }
    };
    for (k, t) in spec.traces.iter().enumerate() {
        if !(t.centre.iter().all(|v| v.is_finite()) && t.length.is_finite() && t.length > 0.0 && t.dip.is_finite()) {
            return Err(format!("fissures.traces[{k}]: centre, length > 0 and dip must be finite numbers"));
        }
        out.push(Fissure::from_centre(t.centre[0], t.centre[1], t.length, t.dip));
    }
    Ok(out)
}

fn minmax(a: f64, b: f64) -> [f64; 2] {
    [a.min(b), a.max(b)]
}

/// N fissures in the fixed draw order (cx, cy, length, dip).
fn draw(
    length: &Dist,
    dip: &Dist,
    [[xmin, ymin], [xmax, ymax]]: [[f64; 2]; 2],
    n: usize,
    src: &mut impl UniformSource,
) -> Result<Vec<Fissure>, String> {
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let cx = xmin + (xmax - xmin) * src.next_uniform();
        let cy = ymin + (ymax - ymin) * src.next_uniform();
        let fl = sample_positive(length, src).map_err(|e| format!("fissures.length: {e}"))?;
        let theta = sample(dip, src);
        out.push(Fissure::from_centre(cx, cy, fl, theta));
    }
    Ok(out)
}

/// A uniform bucket grid over the particles (counting sort, cell-major order).
struct Grid {
    xmin: f64,
    ymin: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Particles of cell c are `idx[start[c]..start[c + 1]]`.
    start: Vec<usize>,
    idx: Vec<usize>,
}

impl Grid {
    fn new(x: &[f64], y: &[f64], min_cell: f64) -> Self {
        let fold = |v: &[f64]| v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| (a.min(t), b.max(t)));
        let (xmin, xmax) = fold(x);
        let (ymin, ymax) = fold(y);
        // Cells of at least `min_cell`, enlarged if a sparse cloud would need more than
        // ~4 cells per particle (bounds memory; correctness only needs cell ≥ d).
        let mut cell = min_cell;
        let budget = 4 * x.len() + 1024;
        let dims = |c: f64| {
            (
                (((xmax - xmin) / c).floor() as usize).saturating_add(1),
                (((ymax - ymin) / c).floor() as usize).saturating_add(1),
            )
        };
        while {
            let (nx, ny) = dims(cell);
            nx.saturating_mul(ny) > budget
        } {
            cell *= 2.0;
        }
        let (nx, ny) = dims(cell);
        let cell_of = |i: usize| {
            let cx = (((x[i] - xmin) / cell) as usize).min(nx - 1);
            let cy = (((y[i] - ymin) / cell) as usize).min(ny - 1);
            cy * nx + cx
        };
        let mut start = vec![0usize; nx * ny + 1];
        for i in 0..x.len() {
            start[cell_of(i) + 1] += 1;
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut idx = vec![0usize; x.len()];
        for i in 0..x.len() {
            let c = cell_of(i);
            idx[fill[c]] = i;
            fill[c] += 1;
        }
        Grid { xmin, ymin, cell, nx, ny, start, idx }
    }

    /// Cell index range [lo, hi] along one axis covering [v − r, v + r], clamped.
    fn span(&self, v: f64, origin: f64, r: f64, n: usize) -> Option<(usize, usize)> {
        let lo = ((v - r - origin) / self.cell).floor();
        let hi = ((v + r - origin) / self.cell).floor();
        if hi < 0.0 || lo > (n - 1) as f64 {
            return None;
        }
        Some((lo.max(0.0) as usize, (hi as usize).min(n - 1)))
    }
}

/// Fissure particles (Sec. 2.5.2): `true` for every particle within d = 1.1·`spacing`
/// of a search point of any fissure (see the module doc). `spacing` is the particle
/// spacing dx. Deterministic; O(particles + search points).
///
/// # Panics
/// If `x` and `y` differ in length or `spacing` is not finite and > 0.
pub fn mark(fissures: &[Fissure], x: &[f64], y: &[f64], spacing: f64) -> Vec<bool> {
    assert_eq!(x.len(), y.len(), "mark: x and y differ in length");
    assert!(spacing > 0.0 && spacing.is_finite(), "mark: spacing must be > 0");
    let mut marked = vec![false; x.len()];
    if x.is_empty() || fissures.is_empty() {
        return marked;
    }
    let d = 1.1 * spacing;
    let d2 = d * d;
    let grid = Grid::new(x, y, d);
    let step = 0.5 * spacing;
    for f in fissures {
        let (dx, dy) = (f.x1 - f.x0, f.y1 - f.y0);
        let len = dx.hypot(dy);
        let segments = ((len / step).ceil() as usize).max(1);
        for k in 0..=segments {
            let t = k as f64 / segments as f64;
            let (px, py) = (f.x0 + t * dx, f.y0 + t * dy);
            let (Some((x_lo, x_hi)), Some((y_lo, y_hi))) =
                (grid.span(px, grid.xmin, d, grid.nx), grid.span(py, grid.ymin, d, grid.ny))
            else {
                continue;
            };
            for cy in y_lo..=y_hi {
                for cx in x_lo..=x_hi {
                    let c = cy * grid.nx + cx;
                    for &i in &grid.idx[grid.start[c]..grid.start[c + 1]] {
                        if (x[i] - px).powi(2) + (y[i] - py).powi(2) <= d2 {
                            marked[i] = true;
                        }
                    }
                }
            }
        }
    }
    marked
}

/// Twice the signed area of triangle (a, b, c): > 0 if c is left of a→b.
fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Whether c, known collinear with a–b, lies within the segment's bounding box.
fn on_segment(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> bool {
    c.0 >= a.0.min(b.0) && c.0 <= a.0.max(b.0) && c.1 >= a.1.min(b.1) && c.1 <= a.1.max(b.1)
}

/// Whether the segment between particles a and b crosses the fissure segment (closed
/// segments: touching an end point or a collinear overlap counts as crossing, so the
/// test errs on the side of "separated").
pub fn segment_crosses(fissure: &Fissure, a: (f64, f64), b: (f64, f64)) -> bool {
    let p = (fissure.x0, fissure.y0);
    let q = (fissure.x1, fissure.y1);
    let d1 = orient(a, b, p);
    let d2 = orient(a, b, q);
    let d3 = orient(p, q, a);
    let d4 = orient(p, q, b);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_segment(a, b, p))
        || (d2 == 0.0 && on_segment(a, b, q))
        || (d3 == 0.0 && on_segment(p, q, a))
        || (d4 == 0.0 && on_segment(p, q, b))
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fissures {
    /// Fissures per m² of the generation region (Q); exclusive with `count`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Number of fissures N; exclusive with `density`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    /// Fissure length fl (m) of the random fissures; required with `count` or `density`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<Dist>,
    /// Dip θ (degrees from horizontal, counter-clockwise) of the random fissures;
    /// required with `count` or `density`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dip: Option<Dist>,
    /// Fissures placed by hand, after the random ones (the paper's Fig. 14: two flaws
    /// at a chosen overlap). Without `count` or `density` these are all the fissures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub traces: Vec<Trace>,
    /// Generation region [[x0, y0], [x1, y1]]; default: the body's box as drawn
    /// (`Scene::extent`, the same at every spacing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<[[f64; 2]; 2]>,
    #[serde(default)]
    pub generator: FissureGenerator,
    /// Friction angle φ_j of the fissure faces (degrees), physics::joint_contact.
    /// Required (a property of the rock's joints, no default); `None` only before the
    /// study is checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle: Option<f64>,
    /// Cohesion c_j of the fissure faces (Pa). Required, as `friction_angle`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion: Option<f64>,
    /// What the particles on a fissure's trace are (`FissureBand`).
    #[serde(default)]
    pub band: FissureBand,
}

/// One fissure placed by hand: its centre [x, y] (m), length (m) and dip (degrees from
/// +x, counter-clockwise), the quantities Eq. 12 turns into end points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trace {
    pub centre: [f64; 2],
    pub length: f64,
    pub dip: f64,
}

/// What the band of particles within 1.1·dx of a fissure's trace is (RFGM step 3).
///
/// Either way, pairs whose line crosses the trace are cut and interact only through
/// the joint contact (physics::joint_contact).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FissureBand {
    /// ξ = 1: rock with the fissure as its weak plane (physics::weak_plane): the rock's
    /// own strength, and on the fissure's plane no tension and the joint's Coulomb
    /// strength c_j, φ_j (default). **Deviation from the paper**, which sets ξ = 0: a
    /// band with ξ = 0 keeps only pressure, i.e. it is a frictionless fluid one particle
    /// wide, which drains out where the fissure daylights, never comes to rest (the
    /// quickstart's levels ran into `run.max_steps` with its particles moving at
    /// 1 m/s) and carries no shear along the joint however much it is pressed.
    #[default]
    Joint,
    /// ξ = 0 as in the paper (Sec. 2.4): pressure only.
    Void,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FissureGenerator {
    /// Eq. 10 with MINSTD constants (a = 16807, c = 0, M = 2³¹ − 1): the paper's method.
    Lcg,
    /// ChaCha8 sub-stream of the run seed (default).
    #[default]
    Chacha,
}

#[cfg(test)]
#[path = "fissures_tests.rs"]
mod tests;
