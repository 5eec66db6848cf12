//! The oscillating cantilever plate of Gray, Monaghan & Swift (2001): a plate of free
//! length L and thickness H along x ∈ [0, L], y ∈ [−H/2, H/2], set moving in its first
//! bending mode. As in PySPH's example (bench/PYSPH_PLATE_NOTES.md) the plate continues
//! over x ∈ [−clamp_length, 0], where it is held between fixed wall blocks above, below
//! and behind (`wall_layers` thick): the clamped part is solid, so the root bends
//! naturally.
//! Expected period: ω² = E H² k⁴/(12ρ(1 − ν²)), kL = 1.875.

use super::lattice::fill_rect;
use super::material::Elastic;
use super::{Body, Geometry, wall_layers};
use crate::solver::model::MonitorPoint;
use crate::sph::{Kind, Particles, WallKind};
use crate::study::schema::PlateScene;

/// kL of the first cantilever mode.
pub const KL: f64 = 1.875;

pub fn build(s: &PlateScene, material: &Elastic, support: f64) -> Geometry {
    let dx = s.spacing;
    let (l, h) = (super::lattice::snap(0.0, s.length, dx), super::lattice::snap(0.0, s.thickness, dx));
    let mut p = Particles::default();
    let clamp = (s.clamp_length / dx).round().max(1.0) * dx;
    let t = wall_layers(dx, support) as f64 * dx;
    fill_rect(&mut p, None, (-clamp, l), (-0.5 * h, 0.5 * h), dx, material, |_, _| true);
    fill_rect(&mut p, Some(WallKind::Fixed), (-clamp, 0.0), (0.5 * h, 0.5 * h + t), dx, material, |_, _| true);
    fill_rect(&mut p, Some(WallKind::Fixed), (-clamp, 0.0), (-0.5 * h - t, -0.5 * h), dx, material, |_, _| true);
    fill_rect(
        &mut p,
        Some(WallKind::Fixed),
        (-clamp - t, -clamp),
        (-0.5 * h - t, 0.5 * h + t),
        dx,
        material,
        |_, _| true,
    );
    let tip = super::lattice::nearest_solid(&p, l, 0.0);
    Geometry {
        particles: p,
        body: Body { x0: 0.0, y0: -0.5 * h, x1: l, y1: 0.5 * h },
        monitors: vec![MonitorPoint { name: "tip".into(), particle: tip }],
        body_length: l,
    }
}

/// The first-mode velocity field v_y(x) = V_f c0 [M(cos kx − cosh kx) − N(sin kx − sinh kx)]/Q
/// with M = sin kL + sinh kL, N = cos kL + cosh kL, Q = 2(cos kL sinh kL − sin kL cosh kL),
/// so that the tip moves at V_f·c0.
pub fn mode_velocity(x: f64, length: f64, tip_velocity: f64) -> f64 {
    let k = KL / length;
    let kl = KL;
    let m = kl.sin() + kl.sinh();
    let n = kl.cos() + kl.cosh();
    let q = 2.0 * (kl.cos() * kl.sinh() - kl.sin() * kl.cosh());
    let kx = k * x;
    tip_velocity * (m * (kx.cos() - kx.cosh()) - n * (kx.sin() - kx.sinh())) / q
}

pub fn set_initial_velocity(s: &PlateScene, p: &mut Particles, material: &Elastic) {
    let tip = s.tip_velocity_ratio * material.bulk_sound_speed();
    for i in 0..p.len() {
        if p.kind[i] == Kind::Solid && p.x[i] > 0.0 {
            p.vy[i] = mode_velocity(p.x[i], s.length, tip);
        }
    }
}

/// The analytic period 2π/ω of the first bending mode (plane strain).
pub fn analytic_period(s: &PlateScene, youngs_modulus: f64, density: f64, poisson_ratio: f64) -> f64 {
    let k = KL / s.length;
    let w2 =
        youngs_modulus * s.thickness.powi(2) * k.powi(4) / (12.0 * density * (1.0 - poisson_ratio * poisson_ratio));
    2.0 * std::f64::consts::PI / w2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_shape_is_clamped_and_tip_moves_at_the_given_speed() {
        assert!(mode_velocity(0.0, 0.2, 1.0).abs() < 1e-12);
        assert!((mode_velocity(0.2, 0.2, 2.5) - 2.5).abs() < 1e-9);
    }

    #[test]
    fn gray_plate_period_is_0254() {
        let s = PlateScene {
            length: 0.2,
            thickness: 0.02,
            spacing: 0.002,
            smoothing_ratio: 1.3,
            clamp_length: 0.05,
            tip_velocity_ratio: 0.05,
        };
        let t = analytic_period(&s, 2.0e6, 1000.0, 0.3975);
        assert!((t - 0.254).abs() < 0.002, "{t}");
    }
}
