//! Cell-linked neighbour search producing Verlet lists (compressed rows).
//!
//! Cells have the size of the search radius (2h plus a skin), so a particle's
//! neighbours lie in its own and the 8 surrounding cells. Lists are built with a
//! margin (`skin`) and rebuilt only when some particle has moved more than half of it
//! since the last build, which in quasi-static relaxation is rare.
//!
//! Each particle's list is sorted by index, so every gather loop visits its neighbours
//! in the same order whatever the thread count: sums are bit-identical.

use rayon::prelude::*;

#[derive(Debug, Clone)]
pub struct NeighbourList {
    /// Row i's neighbours are `indices[offsets[i]..offsets[i + 1]]` (never i itself).
    pub offsets: Vec<usize>,
    pub indices: Vec<u32>,
    /// Search radius used for the build (support + skin).
    pub radius: f64,
    pub skin: f64,
    /// Positions at the last build.
    x_built: Vec<f64>,
    y_built: Vec<f64>,
    pub builds: u64,
}

/// A uniform grid of cells holding particle indices, in increasing order per cell.
struct CellGrid {
    x0: f64,
    y0: f64,
    inv: f64,
    nx: usize,
    ny: usize,
    start: Vec<usize>,
    items: Vec<u32>,
}

impl CellGrid {
    fn new(x: &[f64], y: &[f64], cell: f64) -> CellGrid {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for i in 0..x.len() {
            x0 = x0.min(x[i]);
            y0 = y0.min(y[i]);
            x1 = x1.max(x[i]);
            y1 = y1.max(y[i]);
        }
        let inv = 1.0 / cell;
        let nx = (((x1 - x0) * inv) as usize + 1).max(1);
        let ny = (((y1 - y0) * inv) as usize + 1).max(1);
        let cell_of = |i: usize| -> usize {
            let cx = (((x[i] - x0) * inv) as usize).min(nx - 1);
            let cy = (((y[i] - y0) * inv) as usize).min(ny - 1);
            cy * nx + cx
        };
        let mut count = vec![0usize; nx * ny + 1];
        for i in 0..x.len() {
            count[cell_of(i) + 1] += 1;
        }
        for c in 0..nx * ny {
            count[c + 1] += count[c];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; x.len()];
        for i in 0..x.len() {
            let c = cell_of(i);
            items[fill[c]] = i as u32;
            fill[c] += 1;
        }
        CellGrid { x0, y0, inv, nx, ny, start, items }
    }

    /// The points (`x`, `y`) of the cells around (px, py) closer than √`r2` to it, in
    /// increasing index order, `skip` left out.
    fn near(&self, x: &[f64], y: &[f64], px: f64, py: f64, r2: f64, skip: Option<u32>) -> Vec<u32> {
        let (cx, cy) = self.coords(px, py);
        let mut row = Vec::with_capacity(32);
        for ny in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
            for nx in cx.saturating_sub(1)..=(cx + 1).min(self.nx - 1) {
                let c = ny * self.nx + nx;
                for &j in &self.items[self.start[c]..self.start[c + 1]] {
                    if Some(j) == skip {
                        continue;
                    }
                    let (dx, dy) = (px - x[j as usize], py - y[j as usize]);
                    if dx * dx + dy * dy < r2 {
                        row.push(j);
                    }
                }
            }
        }
        row.sort_unstable();
        row
    }

    fn coords(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = (((x - self.x0) * self.inv).max(0.0) as usize).min(self.nx - 1);
        let cy = (((y - self.y0) * self.inv).max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }
}

/// The order that sorts particles by cell (row-major), stable within a cell: used once
/// when a model is built so that neighbours are close in memory.
pub fn cell_order(x: &[f64], y: &[f64], cell: f64) -> Vec<usize> {
    let grid = CellGrid::new(x, y, cell);
    grid.items.iter().map(|&i| i as usize).collect()
}

impl NeighbourList {
    /// Builds lists of all pairs closer than `support + skin`.
    pub fn build(x: &[f64], y: &[f64], support: f64, skin: f64) -> NeighbourList {
        let radius = support + skin;
        let grid = CellGrid::new(x, y, radius);
        let r2 = radius * radius;
        let rows: Vec<Vec<u32>> =
            (0..x.len()).into_par_iter().map(|i| grid.near(x, y, x[i], y[i], r2, Some(i as u32))).collect();
        NeighbourList { x_built: x.to_vec(), y_built: y.to_vec(), radius, skin, ..NeighbourList::from_rows(rows) }
    }

    /// A list with the given rows (row i: `rows[i]`), built once (no positions kept).
    pub fn from_rows(rows: Vec<Vec<u32>>) -> NeighbourList {
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        let mut indices = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for row in rows {
            indices.extend_from_slice(&row);
            offsets.push(indices.len());
        }
        NeighbourList { offsets, indices, radius: 0.0, skin: 0.0, x_built: Vec::new(), y_built: Vec::new(), builds: 1 }
    }

    /// For each query point q, the points (`x`, `y`) closer than `radius` to it, in
    /// increasing index order (a query point is not excluded from its own row: the two
    /// sets are different). Not a Verlet list: `update` does not apply.
    pub fn between(qx: &[f64], qy: &[f64], x: &[f64], y: &[f64], radius: f64) -> NeighbourList {
        let r2 = radius * radius;
        let rows: Vec<Vec<u32>> = if x.is_empty() {
            vec![Vec::new(); qx.len()]
        } else {
            let grid = CellGrid::new(x, y, radius);
            (0..qx.len()).into_par_iter().map(|i| grid.near(x, y, qx[i], qy[i], r2, None)).collect()
        };
        NeighbourList { radius, ..NeighbourList::from_rows(rows) }
    }

    /// Rebuilds when any particle has moved more than half the skin since the last build.
    /// Returns whether it rebuilt.
    pub fn update(&mut self, x: &[f64], y: &[f64]) -> bool {
        let limit2 = (0.5 * self.skin).powi(2);
        let moved = (0..x.len()).into_par_iter().any(|i| {
            let dx = x[i] - self.x_built[i];
            let dy = y[i] - self.y_built[i];
            dx * dx + dy * dy > limit2
        });
        if moved {
            let builds = self.builds;
            *self = NeighbourList::build(x, y, self.radius - self.skin, self.skin);
            self.builds = builds + 1;
        }
        moved
    }

    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Number of stored (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.indices.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_brute_force_pairs() {
        let mut x = Vec::new();
        let mut y = Vec::new();
        let mut s = 12345u64;
        for _ in 0..500 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            x.push((s >> 11) as f64 / (1u64 << 53) as f64 * 3.0);
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            y.push((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0);
        }
        let nl = NeighbourList::build(&x, &y, 0.2, 0.02);
        for i in 0..x.len() {
            let brute: Vec<u32> = (0..x.len())
                .filter(|&j| j != i && (x[i] - x[j]).powi(2) + (y[i] - y[j]).powi(2) < 0.22f64.powi(2))
                .map(|j| j as u32)
                .collect();
            assert_eq!(nl.of(i), &brute[..], "row {i}");
        }
    }
}
