//! Square lattices of particles at cell centres, and wall blocks.

use super::material::Elastic;
use crate::sph::{Kind, Particles, WallKind};

/// The end of a lattice of cells of size `dx` starting at `a` that best fills [a, b]:
/// walls and platens are placed there, so that they sit exactly one spacing from the
/// outermost particles whatever the body's size.
pub fn snap(a: f64, b: f64, dx: f64) -> f64 {
    a + ((b - a) / dx).round().max(1.0) * dx
}

/// Adds particles at ((i + ½)dx, (j + ½)dx) + origin for every cell centre inside
/// [x0, x1] × [y0, y1] for which `keep` holds: solid for `wall: None`.
#[allow(clippy::too_many_arguments)]
pub fn fill_rect(
    p: &mut Particles,
    wall: Option<WallKind>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    dx: f64,
    material: &Elastic,
    keep: impl Fn(f64, f64) -> bool,
) -> usize {
    let nx = ((x1 - x0) / dx).round() as i64;
    let ny = ((y1 - y0) / dx).round() as i64;
    let mass = material.density * dx * dx;
    let mut added = 0;
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (x0 + (i as f64 + 0.5) * dx, y0 + (j as f64 + 0.5) * dx);
            if keep(x, y) {
                p.push(wall, x, y, mass, material.density, material.bulk, material.shear);
                added += 1;
            }
        }
    }
    added
}

/// Index of the solid particle nearest to (x, y) (lowest index on ties).
pub fn nearest_solid(p: &Particles, x: f64, y: f64) -> usize {
    let mut best = (f64::INFINITY, 0);
    for i in 0..p.len() {
        if p.kind[i] != Kind::Solid {
            continue;
        }
        let d = (p.x[i] - x).powi(2) + (p.y[i] - y).powi(2);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}
