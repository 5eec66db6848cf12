//! A rectangular specimen (`width` × `height`) between rigid platens (Sec. 3.4).
//!
//! The platens are wall blocks above and below that move towards each other at
//! ε̇·H/2 each, so the axial strain rate is ε̇. They are frictionless (roller walls with
//! vertical normals): the specimen's ends may spread, so the stress is uniaxial and a
//! homogeneous specimen fails at the Mohr–Coulomb UCS rather than at a higher,
//! end-constrained load. An optional confining pressure acts on the free sides as a
//! traction on the outermost particle columns, with the specimen pre-stressed to it.

use super::lattice::fill_rect;
use super::material::Elastic;
use super::{Body, Geometry, wall_layers};
use crate::solver::model::MonitorPoint;
use crate::sph::{Kind, Particles, WallKind};
use crate::study::schema::SpecimenScene;

/// The platens' wall particles: frictionless (roller) walls, told apart by their normal.
pub const TOP_PLATEN: WallKind = WallKind::Roller { normal: [0.0, -1.0] };
pub const BOTTOM_PLATEN: WallKind = WallKind::Roller { normal: [0.0, 1.0] };

pub fn build(s: &SpecimenScene, material: &Elastic, support: f64) -> Geometry {
    let dx = s.spacing;
    let t = wall_layers(dx, support) as f64 * dx;
    let (w, h) = (super::lattice::snap(0.0, s.width, dx), super::lattice::snap(0.0, s.height, dx));
    let mut p = Particles::default();
    fill_rect(&mut p, None, (0.0, w), (0.0, h), dx, material, |_, _| true);
    // Platens wider than the specimen so that it can spread under them.
    // Platens exactly as wide as the specimen: wall particles beyond its edge would push
    // on the corner particles as if material continued there (a stress concentration
    // that fails the corners first). The lateral spreading at peak is far below dx.
    let over = 0.0;
    let n_bottom = fill_rect(&mut p, Some(BOTTOM_PLATEN), (-over, w + over), (-t, 0.0), dx, material, |_, _| true);
    let n_top = fill_rect(&mut p, Some(TOP_PLATEN), (-over, w + over), (h, h + t), dx, material, |_, _| true);
    let v = 0.5 * s.strain_rate * h;
    let n = p.len();
    for i in n - n_top - n_bottom..n {
        p.vy[i] = if p.wall[i] == Some(TOP_PLATEN) { -v } else { v };
    }
    if s.confining_pressure > 0.0 {
        for i in 0..p.len() {
            if p.kind[i] == Kind::Solid {
                // Isotropic pre-stress σ = −p_c I: p = p_c at ρ = ρ0.
                p.p[i] = s.confining_pressure;
                p.p_shift[i] = s.confining_pressure;
            }
        }
    }
    let top = super::lattice::nearest_solid(&p, 0.5 * w, h);
    Geometry {
        particles: p,
        body: Body { x0: 0.0, y0: 0.0, x1: w, y1: h },
        monitors: vec![MonitorPoint { name: "top".into(), particle: top }],
        body_length: h,
    }
}

/// Inward traction accelerations for the side columns: p_c·dx/m on the particles of the
/// first and last column (per unit thickness).
pub fn confining_accelerations(s: &SpecimenScene, p: &Particles) -> Vec<[f64; 2]> {
    let dx = s.spacing;
    (0..p.len())
        .map(|i| {
            if p.kind[i] != Kind::Solid || s.confining_pressure <= 0.0 {
                return [0.0, 0.0];
            }
            let a = s.confining_pressure * dx / p.mass[i];
            if p.x[i] < dx {
                [a, 0.0]
            } else if p.x[i] > s.width - dx {
                [-a, 0.0]
            } else {
                [0.0, 0.0]
            }
        })
        .collect()
}
