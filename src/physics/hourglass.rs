//! Hourglass control after Ganzenmüller (2015), "An hourglass control algorithm for
//! Lagrangian Smooth Particle Hydrodynamics", Comput. Methods Appl. Mech. Engrg. 286,
//! 87–106. Not in the paper; off by default (`numerics.hourglass: 0`).
//!
//! Particle (nodal) integration only sees the smoothed deformation gradient F_i, so a
//! displacement pattern that leaves every F_i unchanged (a zero-energy, "hourglass"
//! mode) is resisted by nothing. Ganzenmüller measures, for every pair, the error
//! between the separation that F_i predicts and the actual one,
//!   ε_ij^i = F_i X_ij − x_ij   (X_ij = X_j − X_i reference, x_ij = x_j − x_i current),
//! projects it on the current pair direction, δ_ij = (ε_ij^i − ε_ji^j)·x̂_ij
//! = ((F_i + F_j) X_ij − 2 x_ij)·x̂_ij, and applies the pair force
//!   f_ij = −(α/2) V_i V_j W(|X_ij|) E / |X_ij|² · δ_ij · x̂_ij   (on i),
//! a spring along the pair that vanishes whenever the displacement field is linear
//! (then F_i X_ij = x_ij exactly), with a dimensionless coefficient α. δ_ij is
//! symmetric and x̂_ij antisymmetric in (i, j), so f_ji = −f_ij bit for bit and linear
//! momentum is conserved. F_i = (Σ_j V_j x_ij ⊗ ∇₀W_ij)(Σ_j V_j X_ij ⊗ ∇₀W_ij)⁻¹ is
//! taken with the reference-configuration kernel gradient (Total-Lagrangian, corrected
//! so that it is exact for linear fields also at a free surface); the updated-
//! Lagrangian stress integration is left as it is, so the control only adds the pair
//! spring. Reference positions are the particles' `x_ref`, `y_ref` (the initial ones).

use super::stress_rate::VelocityGradient;
use crate::sph::{Kernel, NeighbourList, Particles};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HourglassControl {
    /// Dimensionless coefficient α (> 0).
    pub alpha: f64,
}

/// Young's modulus from bulk and shear modulus (plane strain uses the same E).
#[inline]
pub fn youngs_modulus(bulk: f64, shear: f64) -> f64 {
    9.0 * bulk * shear / (3.0 * bulk + shear)
}

/// One particle's side of a pair.
#[derive(Debug, Clone, Copy)]
pub struct Side<'a> {
    /// Deformation gradient F.
    pub f: &'a VelocityGradient,
    /// Reference volume m/ρ0.
    pub volume: f64,
    /// Young's modulus.
    pub youngs: f64,
}

impl HourglassControl {
    /// The hourglass force on i from j (per unit thickness): `x_ij` = x_j − x_i and
    /// `big_x_ij` = X_j − X_i, `w0` = W(|X_ij|). Divide by m_i for the acceleration.
    #[inline]
    pub fn pair_force(&self, i: Side, j: Side, x_ij: [f64; 2], big_x_ij: [f64; 2], w0: f64) -> [f64; 2] {
        let big2 = big_x_ij[0] * big_x_ij[0] + big_x_ij[1] * big_x_ij[1];
        let coefficient = self.coefficient(i.volume * j.volume, 0.5 * (i.youngs + j.youngs), w0, big2);
        pair_force_with(coefficient, (i.f, j.f), x_ij, big_x_ij)
    }

    /// The reference configuration's part of the pair force, −(α/2) V_i V_j W(|X_ij|)
    /// E_ij/|X_ij|² (0 outside the support): constant while the pair exists.
    #[inline]
    fn coefficient(&self, volumes: f64, e: f64, w0: f64, big2: f64) -> f64 {
        if w0 <= 0.0 || big2 <= 0.0 { 0.0 } else { -0.5 * self.alpha * volumes * w0 * e / big2 }
    }

    /// The reference part of every stored pair of `nl` (parallel to `nl.indices`),
    /// computed once per neighbour-list build: the kernel at the reference separation,
    /// the volumes and moduli do not change during a run, and were a fifth of a plate
    /// step recomputed per pair.
    pub fn reference_pairs(&self, p: &Particles, kernel: &Kernel, nl: &NeighbourList) -> Vec<f64> {
        let support = kernel.support();
        crate::sph::reduce::map_particles(p.len(), |i| {
            (nl.offsets[i]..nl.offsets[i + 1])
                .map(|k| {
                    let j = nl.indices[k] as usize;
                    let big = [p.x_ref[j] - p.x_ref[i], p.y_ref[j] - p.y_ref[i]];
                    let big2 = big[0] * big[0] + big[1] * big[1];
                    let r0 = big2.sqrt();
                    if r0 >= support {
                        return 0.0;
                    }
                    let (vi, vj) = (p.mass[i] / p.rho0[i], p.mass[j] / p.rho0[j]);
                    let e = 0.5 * (youngs_modulus(p.bulk[i], p.shear[i]) + youngs_modulus(p.bulk[j], p.shear[j]));
                    self.coefficient(vi * vj, e, kernel.w(r0), big2)
                })
                .collect::<Vec<f64>>()
        })
        .concat()
    }
}

/// The pair force from its reference coefficient (`HourglassControl::reference_pairs`),
/// the two deformation gradients, x_ij = x_j − x_i and X_ij = X_j − X_i.
#[inline]
pub fn pair_force_with(
    coefficient: f64,
    (fi, fj): (&VelocityGradient, &VelocityGradient),
    x_ij: [f64; 2],
    big_x_ij: [f64; 2],
) -> [f64; 2] {
    let r = (x_ij[0] * x_ij[0] + x_ij[1] * x_ij[1]).sqrt();
    if coefficient == 0.0 || r <= 0.0 {
        return [0.0; 2];
    }
    let sxx = fi.xx + fj.xx;
    let sxy = fi.xy + fj.xy;
    let syx = fi.yx + fj.yx;
    let syy = fi.yy + fj.yy;
    let ex = sxx * big_x_ij[0] + sxy * big_x_ij[1] - 2.0 * x_ij[0];
    let ey = syx * big_x_ij[0] + syy * big_x_ij[1] - 2.0 * x_ij[1];
    let (nx, ny) = (x_ij[0] / r, x_ij[1] / r);
    let delta = ex * nx + ey * ny;
    let scale = coefficient * delta;
    [scale * nx, scale * ny]
}

/// Accumulates F_i = A·M⁻¹: `add` one neighbour with current x_i − x_j, reference
/// X_i − X_j, the reference kernel gradient ∇₀W_ij and volume V_j.
#[derive(Debug, Clone, Copy, Default)]
pub struct DeformationGradient {
    a: VelocityGradient,
    m: VelocityGradient,
}

impl DeformationGradient {
    #[inline]
    pub fn add(&mut self, volume_j: f64, x_i_minus_j: [f64; 2], big_x_i_minus_j: [f64; 2], g0: [f64; 2]) {
        self.a.add(volume_j, x_i_minus_j[0], x_i_minus_j[1], g0[0], g0[1]);
        self.m.add(volume_j, big_x_i_minus_j[0], big_x_i_minus_j[1], g0[0], g0[1]);
    }

    /// F = A·M⁻¹ (A itself where M is near singular, as `VelocityGradient::corrected`).
    pub fn finish(&self) -> VelocityGradient {
        self.a.corrected(&self.m)
    }
}

impl HourglassControl {
    /// The acceleration of solid i from solid j: `fs` are the deformation gradients of
    /// `deformation_gradient`, one per particle, `coefficient` the pair's entry of
    /// `reference_pairs`.
    #[inline]
    pub fn pair_acceleration(p: &Particles, fs: &[VelocityGradient], coefficient: f64, i: usize, j: usize) -> [f64; 2] {
        let big = [p.x_ref[j] - p.x_ref[i], p.y_ref[j] - p.y_ref[i]];
        let f = pair_force_with(coefficient, (&fs[i], &fs[j]), [p.x[j] - p.x[i], p.y[j] - p.y[i]], big);
        [f[0] / p.mass[i], f[1] / p.mass[i]]
    }
}

impl DeformationGradient {
    /// Adds neighbour j of particle i (an intact pair to a solid or fixed-wall
    /// particle) with the reference kernel gradient at the reference separation.
    #[inline]
    pub fn add_neighbour(&mut self, p: &Particles, kernel: &Kernel, i: usize, j: usize) {
        let big = [p.x_ref[i] - p.x_ref[j], p.y_ref[i] - p.y_ref[j]];
        let r2 = big[0] * big[0] + big[1] * big[1];
        if r2 >= kernel.support() * kernel.support() {
            return;
        }
        let f = kernel.grad_factor(r2.sqrt());
        let vol = p.mass[j] / p.rho0[j];
        self.add(vol, [p.x[i] - p.x[j], p.y[i] - p.y[j]], big, [f * big[0], f * big[1]]);
    }
}

/// The deformation gradient of a particle that has none of its own (walls): identity.
pub const IDENTITY: VelocityGradient = VelocityGradient { xx: 1.0, xy: 0.0, yx: 0.0, yy: 1.0 };

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::Kernel;
    use crate::sph::kernel::KernelKind;

    /// A jittered patch; returns reference positions.
    fn patch(n: i32, dx: f64) -> Vec<[f64; 2]> {
        let mut s = 3u64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut out = Vec::new();
        for a in 0..n {
            for b in 0..n {
                out.push([(a as f64 + 0.2 * rnd()) * dx, (b as f64 + 0.2 * rnd()) * dx]);
            }
        }
        out
    }

    /// Forces on every particle of a patch moved to `x` from reference `big_x`.
    fn forces(big_x: &[[f64; 2]], x: &[[f64; 2]], dx: f64) -> Vec<[f64; 2]> {
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let s2 = k.support() * k.support();
        let vol = dx * dx;
        let n = big_x.len();
        let near = |i: usize, j: usize| {
            let (a, b) = (big_x[i][0] - big_x[j][0], big_x[i][1] - big_x[j][1]);
            i != j && a * a + b * b < s2
        };
        let f: Vec<VelocityGradient> = (0..n)
            .map(|i| {
                let mut d = DeformationGradient::default();
                for j in (0..n).filter(|&j| near(i, j)) {
                    let bx = [big_x[i][0] - big_x[j][0], big_x[i][1] - big_x[j][1]];
                    let g = k.grad_factor((bx[0] * bx[0] + bx[1] * bx[1]).sqrt());
                    d.add(vol, [x[i][0] - x[j][0], x[i][1] - x[j][1]], bx, [g * bx[0], g * bx[1]]);
                }
                d.finish()
            })
            .collect();
        let hg = HourglassControl { alpha: 10.0 };
        (0..n)
            .map(|i| {
                let mut acc = [0.0; 2];
                for j in (0..n).filter(|&j| near(i, j)) {
                    let bx = [big_x[j][0] - big_x[i][0], big_x[j][1] - big_x[i][1]];
                    let w0 = k.w((bx[0] * bx[0] + bx[1] * bx[1]).sqrt());
                    let side = |f| Side { f, volume: vol, youngs: 2.0e6 };
                    let xij = [x[j][0] - x[i][0], x[j][1] - x[i][1]];
                    let fo = hg.pair_force(side(&f[i]), side(&f[j]), xij, bx, w0);
                    acc[0] += fo[0];
                    acc[1] += fo[1];
                }
                acc
            })
            .collect()
    }

    /// A linear displacement field (stretch, shear and rotation) gives no hourglass
    /// force on any particle, free-surface ones included.
    #[test]
    fn zero_for_a_linear_field() {
        let dx = 0.01;
        let big_x = patch(8, dx);
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let x: Vec<[f64; 2]> = big_x
            .iter()
            .map(|p| {
                let (u, v) = (1.05 * p[0] + 0.1 * p[1], -0.04 * p[0] + 0.97 * p[1]);
                [c * u - s * v + 0.3, s * u + c * v - 0.1]
            })
            .collect();
        // Scale: the force of a one-particle displacement of 1% dx.
        let mut kicked = big_x.clone();
        kicked[27][0] += 0.01 * dx;
        let scale = forces(&big_x, &kicked, dx)[27][0].abs();
        assert!(scale > 0.0);
        for (i, f) in forces(&big_x, &x, dx).iter().enumerate() {
            assert!(f[0].abs() < 1e-9 * scale && f[1].abs() < 1e-9 * scale, "particle {i}: {f:?} vs {scale}");
        }
    }

    /// An hourglass pattern (alternating displacements, nearly invisible to F) is
    /// resisted, and the pair forces cancel: Σ f = 0 to round-off.
    #[test]
    fn opposes_a_zero_energy_pattern_and_conserves_momentum() {
        let dx = 0.01;
        let big_x = patch(8, dx);
        let x: Vec<[f64; 2]> = big_x
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let sign = if (k / 8 + k % 8) % 2 == 0 { 1.0 } else { -1.0 };
                [p[0] + 0.02 * dx * sign, p[1] - 0.01 * dx * sign]
            })
            .collect();
        let f = forces(&big_x, &x, dx);
        let (mut sx, mut sy, mut scale, mut work) = (0.0, 0.0, 0.0, 0.0);
        for (k, fo) in f.iter().enumerate() {
            sx += fo[0];
            sy += fo[1];
            scale += fo[0].abs() + fo[1].abs();
            work += fo[0] * (x[k][0] - big_x[k][0]) + fo[1] * (x[k][1] - big_x[k][1]);
        }
        assert!(scale > 0.0);
        assert!(sx.abs() < 1e-12 * scale && sy.abs() < 1e-12 * scale, "Σ f = ({sx}, {sy}) of {scale}");
        assert!(work < 0.0, "the force opposes the pattern: {work}");
    }
}
