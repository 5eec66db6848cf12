//! Wall particles: the set W of Eq. 7, whose stress σp the paper leaves open.
//!
//! Each wall particle takes the Shepard average of its solid neighbours' stress, with a
//! hydrostatic correction after Adami, Hu & Adams (2012):
//! σ_w = Σ_s W_ws [σ_s − ρ_s (g·(x_w − x_s)) ĝĝᵀ] / Σ_s W_ws, ĝ = g/|g|.
//! Adami corrects the pressure (all normal components alike), which is right for a
//! fluid; in a solid only the stress component along gravity has the gradient ρg (the
//! horizontal stress grows with K0·ρg), and correcting σxx by ρg makes roller side
//! walls push inwards near the base (seen as a creeping K0 in the confined column).
//! With this the wall pushes back exactly as the body would, so no solid particle
//! passes through it. Roller walls transmit only the force component along their
//! normal (free slip), fixed walls all of it.
//!
//! A fixed (no-slip) wall particle instead integrates its own stress from its velocity
//! gradient like the solid (elastically), so that a sliding solid row strains the wall
//! and is held back by the resulting stress gradient. (Extrapolating the solid's stress
//! instead, as for roller walls, leaves a zero-energy sliding mode at the wall: seen as
//! creeping lateral stress in the confined column.)

use super::eos;
use crate::sph::reduce::map_particles;
use crate::sph::{Kernel, Kind, NeighbourList, Particles};

/// Accumulator for one wall particle.
#[derive(Debug, Clone, Copy, Default)]
pub struct WallStress {
    sum_w: f64,
    sum: [f64; 4],
}

impl WallStress {
    /// Adds solid neighbour s with kernel value w, stress σ_s, density ρ_s,
    /// `head` = g·(x_w − x_s) and the unit gravity direction `ghat`.
    #[inline]
    pub fn add(&mut self, w: f64, stress: [f64; 4], rho_s: f64, head: f64, ghat: [f64; 2]) {
        self.sum_w += w;
        let c = rho_s * head;
        self.sum[0] += w * (stress[0] - c * ghat[0] * ghat[0]);
        self.sum[1] += w * (stress[1] - c * ghat[1] * ghat[1]);
        self.sum[2] += w * (stress[2] - c * ghat[0] * ghat[1]);
        self.sum[3] += w * stress[3];
    }

    /// The extrapolated total stress (σxx, σyy, σxy, σzz); zero without solid neighbours.
    pub fn finish(&self) -> [f64; 4] {
        if self.sum_w <= 0.0 {
            return [0.0; 4];
        }
        let inv = 1.0 / self.sum_w;
        [self.sum[0] * inv, self.sum[1] * inv, self.sum[2] * inv, self.sum[3] * inv]
    }
}

/// Splits a total stress into pressure and deviator (p, τxx, τyy, τxy).
pub fn split(stress: [f64; 4]) -> [f64; 4] {
    let p = -(stress[0] + stress[1] + stress[3]) / 3.0;
    [p, stress[0] + p, stress[1] + p, stress[2]]
}

/// The gravity direction ĝ = g/|g| (zero without gravity).
pub fn gravity_direction(g: [f64; 2]) -> [f64; 2] {
    let gnorm = (g[0] * g[0] + g[1] * g[1]).sqrt();
    if gnorm > 0.0 { [g[0] / gnorm, g[1] / gnorm] } else { [0.0, 0.0] }
}

/// What a roller wall particle takes from its solid neighbours: the extrapolated total
/// stress and the Shepard average of their velocity (its free-slip field).
#[derive(Debug, Clone, Copy, Default)]
pub struct Extrapolation {
    stress: WallStress,
    sum_w: f64,
    sum_v: [f64; 2],
}

impl Extrapolation {
    /// Adds solid neighbour s of wall particle w (g the acting gravity, ĝ its direction).
    #[inline]
    pub fn add(&mut self, p: &Particles, kernel: &Kernel, g: [f64; 2], ghat: [f64; 2], w: usize, s: usize) {
        let (dx, dy) = (p.x[w] - p.x[s], p.y[w] - p.y[s]);
        let r2 = dx * dx + dy * dy;
        if r2 >= kernel.support() * kernel.support() {
            return;
        }
        // Walls move at constant prescribed velocity: a_w = 0.
        let head = g[0] * dx + g[1] * dy;
        let wk = kernel.w(r2.sqrt());
        self.stress.add(wk, p.stress(s), p.rho[s], head, ghat);
        self.sum_w += wk;
        self.sum_v[0] += wk * p.vx[s];
        self.sum_v[1] += wk * p.vy[s];
    }

    /// (stress, slip velocity); the wall's own velocity without solid neighbours.
    pub fn finish(&self, p: &Particles, w: usize) -> ([f64; 4], [f64; 2]) {
        let slip = if self.sum_w > 0.0 {
            [self.sum_v[0] / self.sum_w, self.sum_v[1] / self.sum_w]
        } else {
            [p.vx[w], p.vy[w]]
        };
        (self.stress.finish(), slip)
    }
}

/// Extrapolates the solid stress onto every roller wall particle, with its slip
/// velocity (`slip`, resized to one per particle), and sets the wall density from its
/// pressure; `g` is the acting gravity.
pub fn extrapolate(p: &mut Particles, slip: &mut Vec<[f64; 2]>, kernel: &Kernel, g: [f64; 2], nl: &NeighbourList) {
    let ghat = gravity_direction(g);
    let q = &*p;
    let extrapolated = map_particles(q.len(), |w| {
        q.roller_normal(w)?;
        let mut e = Extrapolation::default();
        for &s in nl.of(w) {
            if q.kind[s as usize] == Kind::Solid {
                e.add(q, kernel, g, ghat, w, s as usize);
            }
        }
        Some(e.finish(q, w))
    });
    if slip.len() != p.len() {
        *slip = vec![[0.0; 2]; p.len()];
    }
    for (w, e) in extrapolated.into_iter().enumerate() {
        if let Some((stress, v)) = e {
            slip[w] = v;
            set_stress(p, w, stress);
        }
    }
}

/// Sets wall particle w's stress (and its density from the pressure, linear law).
pub fn set_stress(p: &mut Particles, w: usize, stress: [f64; 4]) {
    let [pw, txx, tyy, txy] = split(stress);
    p.p[w] = pw;
    p.txx[w] = txx;
    p.tyy[w] = tyy;
    p.txy[w] = txy;
    p.rho[w] = eos::density_for_pressure(p.bulk[w], p.rho0[w], pw);
}

/// Relative velocity v_i − v_j as seen by solid particle i; a roller wall only resists
/// motion along its normal (free slip), so only that component counts. `slip`: the
/// roller walls' slip velocities (empty before the first wall pass).
#[inline(always)]
pub fn relative_velocity(p: &Particles, slip: &[[f64; 2]], i: usize, j: usize) -> (f64, f64) {
    let (vx, vy) = (p.vx[i] - p.vx[j], p.vy[i] - p.vy[j]);
    let Some(n) = p.roller_normal(j) else { return (vx, vy) };
    // Normal part against the wall's own motion, tangential part against the solid's
    // velocity extrapolated onto the wall (a mirror-like free-slip field): treating the
    // wall as moving tangentially with particle i itself would under-estimate the
    // tangential gradients (e.g. Poisson spreading under a platen) and put a spurious
    // stress concentration next to the wall.
    let vn = vx * n[0] + vy * n[1];
    let slip = slip.get(j).copied().unwrap_or([p.vx[i], p.vy[i]]);
    let (sx, sy) = (p.vx[i] - slip[0], p.vy[i] - slip[1]);
    let st = -sx * n[1] + sy * n[0];
    (vn * n[0] - st * n[1], vn * n[1] + st * n[0])
}

/// The part of pair force `f` (on a solid from neighbour j) that j transmits: along
/// the normal for a roller wall, all of it otherwise.
#[inline(always)]
pub fn transmitted(p: &Particles, j: usize, f: [f64; 2]) -> [f64; 2] {
    match p.roller_normal(j) {
        Some(n) => {
            let fnorm = f[0] * n[0] + f[1] * n[1];
            [fnorm * n[0], fnorm * n[1]]
        }
        None => f,
    }
}

/// Whether particle i integrates rates (pass A): solids and fixed walls.
#[inline]
pub fn integrates_stress(p: &Particles, i: usize) -> bool {
    p.kind[i] == Kind::Solid || p.is_fixed_wall(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall particle a distance d below a solid under σyy = −q gets σyy = −q − ρgd:
    /// the hydrostatic head makes the wall push harder, as the body below would.
    #[test]
    fn hydrostatic_correction_adds_the_head_below() {
        let (rho, g, d, q) = (2000.0, 9.81, 0.1, 1.0e4);
        let mut w = WallStress::default();
        // g = (0, −g), a_w = 0, x_w − x_s = (0, −d): head = g·d.
        w.add(1.0, [-q * 0.4, -q, 0.0, -q * 0.4], rho, g * d, [0.0, -1.0]);
        let s = w.finish();
        assert!((s[1] - (-q - rho * g * d)).abs() < 1e-9);
        // The horizontal stress is not corrected.
        assert!((s[0] + q * 0.4).abs() < 1e-9);
        let parts = split(s);
        assert!(parts[0] > 0.0);
    }
}
