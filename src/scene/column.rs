//! A laterally confined column under its own weight: solid [0, W] × [0, H] on a fixed
//! base, between roller (free-slip) side walls. The elastic answer is
//! σyy = −ρg(H − y), σxx = σzz = ν/(1 − ν)·σyy (validation-references.md).

use super::lattice::fill_rect;
use super::material::Elastic;
use super::{Body, Geometry, wall_layers};
use crate::solver::model::MonitorPoint;
use crate::sph::{Particles, WallKind};
use crate::study::schema::ColumnScene;

pub fn build(s: &ColumnScene, material: &Elastic, support: f64) -> Geometry {
    let dx = s.spacing;
    let t = wall_layers(dx, support) as f64 * dx;
    let (w, h) = (super::lattice::snap(0.0, s.width, dx), super::lattice::snap(0.0, s.height, dx));
    let mut p = Particles::default();
    fill_rect(&mut p, None, (0.0, w), (0.0, h), dx, material, |_, _| true);
    // Fixed base, wide enough to cover the corners under the side walls.
    fill_rect(&mut p, Some(WallKind::Fixed), (-t, w + t), (-t, 0.0), dx, material, |_, _| true);
    // Roller sides, normals pointing into the body.
    fill_rect(&mut p, Some(WallKind::Roller { normal: [1.0, 0.0] }), (-t, 0.0), (0.0, h), dx, material, |_, _| true);
    fill_rect(&mut p, Some(WallKind::Roller { normal: [-1.0, 0.0] }), (w, w + t), (0.0, h), dx, material, |_, _| true);
    let body = Body { x0: 0.0, y0: 0.0, x1: w, y1: h };
    let top = super::lattice::nearest_solid(&p, 0.5 * w, h);
    Geometry { particles: p, body, monitors: vec![MonitorPoint { name: "top".into(), particle: top }], body_length: h }
}
