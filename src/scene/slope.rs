//! A slope section on a fixed base between roller sides.
//!
//! Parametric form (all lengths in m, the angle in degrees from horizontal):
//!
//! ```text
//!  y = base + height      ┌────── crest ──────┐  ← crest edge (the `crest` monitor)
//!                        /                    │
//!                 slope /  angle              │
//!  y = base  ──── toe ─┘                      │  roller sides
//!  y = 0     └────────────────────────────────┘  fixed base
//! ```
//!
//! or any closed `polygon`; its lowest points rest on the fixed base, and its
//! leftmost and rightmost edges get roller walls up to the polygon's height there.

use super::lattice::{self, fill_rect};
use super::material::Elastic;
use super::{Body, Geometry, wall_layers};
use crate::random::fissures::segment_distance;
use crate::solver::model::MonitorPoint;
use crate::sph::{Particles, WallKind};
use crate::study::schema::SlopeScene;

/// The section as a polygon, and the crest edge.
pub fn outline(s: &SlopeScene) -> (Vec<[f64; 2]>, [f64; 2]) {
    if let Some(poly) = &s.polygon {
        // Crest edge: the highest vertex; on ties the leftmost (the slope faces left).
        let top = poly.iter().fold(f64::MIN, |a, v| a.max(v[1]));
        let crest = poly
            .iter()
            .filter(|v| (v[1] - top).abs() < 1e-9)
            .fold([f64::MAX, top], |a, v| if v[0] < a[0] { *v } else { a });
        return (poly.clone(), crest);
    }
    let (h, beta, crest, toe, base) = (
        s.height.unwrap_or(0.0),
        s.angle.unwrap_or(90.0),
        s.crest.unwrap_or(0.0),
        s.toe.unwrap_or(0.0),
        s.base.unwrap_or(0.0),
    );
    let run = if beta >= 90.0 { 0.0 } else { h / beta.to_radians().tan() };
    let x_crest = toe + run;
    let x_end = x_crest + crest;
    let mut poly = vec![[0.0, 0.0], [x_end, 0.0], [x_end, base + h], [x_crest, base + h], [toe, base]];
    if toe > 0.0 || base > 0.0 {
        poly.push([0.0, base]);
    }
    poly.dedup();
    (poly, [x_crest, base + h])
}

/// The outline's ((x min, x max), (y min, y max)).
fn extents(poly: &[[f64; 2]]) -> ((f64, f64), (f64, f64)) {
    let range = |k: usize| poly.iter().fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v[k]), a.1.max(v[k])));
    (range(0), range(1))
}

/// Even–odd point-in-polygon test.
pub fn inside(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut c = false;
    let n = poly.len();
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + n - 1) % n]);
        if (a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0] {
            c = !c;
        }
    }
    c
}

pub fn build(s: &SlopeScene, material: &Elastic, support: f64) -> Geometry {
    let dx = s.spacing;
    let t = wall_layers(dx, support) as f64 * dx;
    let (poly, crest) = outline(s);
    let ((x0, x1), (y0, y1)) = extents(&poly);
    // Walls start where the lattice ends, not where the outline does: a lattice cell
    // that overhangs the outline would otherwise sit a fraction of dx from the wall.
    let (x1, y1) = (lattice::snap(x0, x1, dx), lattice::snap(y0, y1, dx));
    let mut p = Particles::default();
    fill_rect(&mut p, None, (x0, x1), (y0, y1), dx, material, |x, y| inside(&poly, x, y));
    // The right wall goes where the last column of particles ends: when the width is an
    // odd number of half spacings the snapped lattice's last cell centre lies on the
    // outline, outside it, and a wall at the snapped end would stand a spacing away
    // from the body and over no column at all (at 2 m the paper slope, 509 m wide, had
    // no right wall and spread out through it).
    let last_column = (0..p.len()).map(|i| p.x[i]).fold(x0, f64::max);
    let x1 = lattice::snap(x0, last_column + 0.5 * dx, dx);
    let height_at = |x: f64| -> f64 {
        (0..p.len()).filter(|&i| (p.x[i] - x).abs() < 0.6 * dx).map(|i| p.y[i] + 0.5 * dx).fold(y0, f64::max)
    };
    // The slope faces left: the left side is walled only up to the toe flat (a face
    // starting at the base corner is free), the right side over its full height.
    let h_left = left_wall_height(s, &poly, x0, y0, y1);
    let h_right = height_at(x1 - 0.5 * dx);
    fill_rect(&mut p, Some(WallKind::Fixed), (x0 - t, x1 + t), (y0 - t, y0), dx, material, |_, _| true);
    if h_left > y0 {
        fill_rect(
            &mut p,
            Some(WallKind::Roller { normal: [1.0, 0.0] }),
            (x0 - t, x0),
            (y0, snap(h_left, y0, dx)),
            dx,
            material,
            |_, _| true,
        );
    }
    fill_rect(
        &mut p,
        Some(WallKind::Roller { normal: [-1.0, 0.0] }),
        (x1, x1 + t),
        (y0, snap(h_right, y0, dx)),
        dx,
        material,
        |_, _| true,
    );
    let crest_particle = super::lattice::nearest_solid(&p, crest[0], crest[1]);
    Geometry {
        particles: p,
        body: Body { x0, y0, x1, y1 },
        monitors: vec![MonitorPoint { name: "crest".into(), particle: crest_particle }],
        body_length: (x1 - x0).max(y1 - y0),
    }
}

/// How high the left side wall reaches: to the toe flat of a parametric section, else
/// [`toe_height`].
fn left_wall_height(s: &SlopeScene, poly: &[[f64; 2]], x0: f64, y0: f64, top: f64) -> f64 {
    match (s.polygon.is_some(), s.base) {
        (false, Some(base)) => y0 + base,
        _ => toe_height(poly, x0, y0, top),
    }
}

/// The free surface: the outline's edges that no wall holds (the face, the crest and
/// the ground in front of the toe), as segments. The fixed base, the right side and
/// the walled part of the left side are not surface.
pub fn free_surface(s: &SlopeScene) -> Vec<[[f64; 2]; 2]> {
    let (poly, _) = outline(s);
    let ((x0, x1), (y0, y1)) = extents(&poly);
    let h_left = left_wall_height(s, &poly, x0, y0, y1);
    let on = |a: f64, b: f64| (a - b).abs() < 1e-9;
    let n = poly.len();
    (0..n)
        .map(|k| [poly[k], poly[(k + 1) % n]])
        .filter(|[a, b]| {
            let base = on(a[1], y0) && on(b[1], y0);
            let right = on(a[0], x1) && on(b[0], x1);
            let left = on(a[0], x0) && on(b[0], x0) && a[1].max(b[1]) <= h_left + 1e-9;
            !(base || right || left)
        })
        .collect()
}

/// Distance from (x, y) to the nearest of `segments` (∞ without any).
pub fn distance_to(segments: &[[[f64; 2]; 2]], x: f64, y: f64) -> f64 {
    segments.iter().map(|&[a, b]| segment_distance(a, b, x, y)).fold(f64::INFINITY, f64::min)
}

/// For a polygon, the height of the left side wall: up to the lowest vertex on x = x0
/// above the base (the toe level), unless that vertex is the top of the section, in
/// which case the whole left edge is the free face and gets no wall.
fn toe_height(poly: &[[f64; 2]], x0: f64, y0: f64, top: f64) -> f64 {
    let lowest = poly
        .iter()
        .filter(|v| (v[0] - x0).abs() < 1e-9 && v[1] > y0 + 1e-9)
        .map(|v| v[1])
        .fold(f64::INFINITY, f64::min);
    if lowest.is_finite() && lowest < top - 1e-9 { lowest } else { y0 }
}

/// Rounds a height to whole layers above `y0`.
fn snap(y: f64, y0: f64, dx: f64) -> f64 {
    y0 + ((y - y0) / dx).round() * dx
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::Kind;

    fn scene(angle: f64) -> SlopeScene {
        SlopeScene {
            spacing: 0.5,
            smoothing_ratio: 1.3,
            height: Some(10.0),
            angle: Some(angle),
            crest: Some(15.0),
            toe: Some(10.0),
            base: Some(5.0),
            polygon: None,
        }
    }

    #[test]
    fn parametric_outline_has_the_right_crest_and_area() {
        let (poly, crest) = outline(&scene(45.0));
        assert!((crest[0] - 20.0).abs() < 1e-9 && (crest[1] - 15.0).abs() < 1e-9);
        // Area: 35 × 15 minus the triangle in front of the slope (10 × 10 / 2) and the
        // rectangle above the toe (10 × 10).
        let area: f64 = (0..poly.len())
            .map(|k| {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            .abs()
            / 2.0;
        assert!((area - (35.0 * 15.0 - 50.0 - 100.0)).abs() < 1e-9, "{area}");
    }

    /// The right roller stands one spacing from the last column of particles and over
    /// the whole right side, whatever the spacing: at 2 m the paper's section (509 m
    /// wide, 254.5 spacings) had no right wall at all.
    #[test]
    fn the_right_wall_holds_the_whole_right_side_at_every_spacing() {
        let poly = vec![[0.0, 0.0], [509.0, 0.0], [509.0, 486.0], [310.0, 486.0], [60.0, 40.0], [0.0, 40.0]];
        for dx in [6.0, 3.0, 2.0, 1.07] {
            let s = SlopeScene { spacing: dx, polygon: Some(poly.clone()), ..scene(45.0) };
            let p = build(&s, &Elastic::new(2600.0, 1e10, 0.25), 1.3).particles;
            let solid = |i: &usize| p.kind[*i] == Kind::Solid;
            let last = (0..p.len()).filter(solid).map(|i| p.x[i]).fold(f64::MIN, f64::max);
            let right_wall: Vec<usize> =
                (0..p.len()).filter(|&i| p.kind[i] == Kind::Wall && p.x[i] > last && p.y[i] > 0.0).collect();
            let nearest = right_wall.iter().map(|&i| p.x[i]).fold(f64::MAX, f64::min);
            assert!((nearest - last - dx).abs() < 1e-9, "dx {dx}: wall at {nearest}, last column at {last}");
            let top = right_wall.iter().map(|&i| p.y[i]).fold(f64::MIN, f64::max);
            assert!(top > 486.0 - 1.5 * dx, "dx {dx}: the right wall reaches {top} of 486 m");
        }
    }

    #[test]
    fn the_free_face_is_never_walled() {
        let vertical = SlopeScene { toe: Some(0.0), base: Some(0.0), angle: Some(90.0), ..scene(90.0) };
        let (poly, _) = outline(&vertical);
        assert_eq!(toe_height(&poly, 0.0, 0.0, 10.0), 0.0);
        let (poly, _) = outline(&scene(45.0));
        assert_eq!(toe_height(&poly, 0.0, 0.0, 15.0), 5.0);
        let g = build(&vertical, &Elastic::new(2000.0, 1e8, 0.3), 1.3);
        let p = &g.particles;
        assert!(
            (0..p.len()).all(|i| !(p.kind[i] == Kind::Wall && p.x[i] < 0.0 && p.y[i] > 0.0)),
            "wall on the free face"
        );
    }

    #[test]
    fn the_free_surface_is_the_face_the_crest_and_the_toe_flat() {
        // Parametric 45° slope: toe flat y = 5 (x 0–10), face to the crest edge (20, 15),
        // crest to x = 35; base, right side and the left side below y = 5 are walled.
        let surface = free_surface(&scene(45.0));
        assert_eq!(surface.len(), 3, "{surface:?}");
        // Below the middle of the face, 1 m in along its normal.
        let (nx, ny) = (std::f64::consts::FRAC_1_SQRT_2, -std::f64::consts::FRAC_1_SQRT_2);
        let d = distance_to(&surface, 15.0 + nx, 10.0 + ny);
        assert!((d - 1.0).abs() < 1e-12, "{d}");
        // Near the fixed base and the right roller: the depth is to the crest, 14.5 m up.
        assert!((distance_to(&surface, 34.5, 0.5) - 14.5).abs() < 1e-12);
        // Near the walled left side under the toe flat: 1 m below the flat.
        assert!((distance_to(&surface, 0.2, 4.0) - 1.0).abs() < 1e-12);
        // A vertical cut: the whole left edge is the face.
        let vertical = SlopeScene { toe: Some(0.0), base: Some(0.0), angle: Some(90.0), ..scene(90.0) };
        let surface = free_surface(&vertical);
        assert_eq!(surface.len(), 2, "{surface:?}");
        assert!((distance_to(&surface, 0.3, 2.0) - 0.3).abs() < 1e-12);
        // A polygon (the paper's condition A section): the 40 m foundation's top is surface,
        // the left side below it is not.
        let paper = SlopeScene {
            polygon: Some(vec![
                [0.0, 0.0],
                [509.0, 0.0],
                [509.0, 486.0],
                [310.0, 486.0],
                [280.0, 420.0],
                [220.0, 300.0],
                [140.0, 160.0],
                [60.0, 40.0],
                [0.0, 40.0],
            ]),
            ..scene(45.0)
        };
        let surface = free_surface(&paper);
        assert_eq!(surface.len(), 6, "{surface:?}");
        assert!((distance_to(&surface, 1.0, 30.0) - 10.0).abs() < 1e-12);
        assert!((distance_to(&surface, 500.0, 480.0) - 6.0).abs() < 1e-9);
    }

    #[test]
    fn particles_fill_the_section_area() {
        let g = build(&scene(60.0), &Elastic::new(2000.0, 1e8, 0.3), 1.3);
        let solid = g.particles.count(Kind::Solid) as f64 * 0.25;
        let run = 10.0 / 60f64.to_radians().tan();
        let area = (10.0 + run + 15.0) * 15.0 - 10.0 * 10.0 - 0.5 * run * 10.0;
        assert!((solid - area).abs() / area < 0.02, "{solid} vs {area}");
        assert_eq!(g.monitors[0].name, "crest");
    }
}
