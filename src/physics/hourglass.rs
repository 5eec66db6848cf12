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
//!
//! The viscous variant (`viscosity` β; ours, not Ganzenmüller's) is the same pair
//! force on the rate of δ: δ̇_ij = ((Ḟ_i + Ḟ_j) X_ij − 2 v_ij)·x̂_ij with v_ij = v_j − v_i
//! and Ḟ_i the SPH estimate of ∂v/∂X (the same reference sums as F_i, with velocities
//! for the current separations), and the pair force
//!   f_ij = −(β/2) V_i V_j W(|X_ij|) √(E ρ0) / |X_ij| · δ̇_ij · x̂_ij   (on i):
//! a dashpot along the pair against the part of the relative velocity that a linear
//! velocity field does not explain. It vanishes at rest, so unlike the spring it cannot
//! carry load: a converged state and the load at which a mechanism runs away are those
//! of the material (the springs stay elastic past the yield surface and raise a
//! collapse load, README "What accuracy costs"). √(E ρ0) makes β dimensionless: a
//! checkerboard velocity pattern decays at about 2β c/dx (c = √(E/ρ0)), which the
//! explicit step keeps stable for β ≤ 1 at the default CFL number.

use super::stress_rate::VelocityGradient;
use crate::sph::{Kernel, NeighbourList, Particles};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HourglassControl {
    /// The spring's dimensionless coefficient α (≥ 0).
    pub alpha: f64,
    /// The dashpot's dimensionless coefficient β (≥ 0).
    pub viscosity: f64,
}

/// A pair's reference coefficients (`HourglassControl::reference_pairs`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairCoefficients {
    /// −(α/2) V_i V_j W(|X_ij|) E / |X_ij|².
    pub spring: f64,
    /// −(β/2) V_i V_j W(|X_ij|) √(E ρ0) / |X_ij|.
    pub dashpot: f64,
}

/// Young's modulus from bulk and shear modulus (plane strain uses the same E).
#[inline]
pub fn youngs_modulus(bulk: f64, shear: f64) -> f64 {
    9.0 * bulk * shear / (3.0 * bulk + shear)
}

/// One particle's side of a pair.
#[derive(Debug, Clone, Copy)]
pub struct Side<'a> {
    /// Deformation gradient F and its rate Ḟ.
    pub f: &'a Gradients,
    /// Reference volume m/ρ0.
    pub volume: f64,
    /// Young's modulus.
    pub youngs: f64,
    /// Reference density ρ0.
    pub rho0: f64,
}

/// A particle's deformation gradient F = ∂x/∂X and its rate Ḟ = ∂v/∂X.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradients {
    pub f: VelocityGradient,
    pub rate: VelocityGradient,
}

/// The relative motion of a pair: x_ij = x_j − x_i, v_ij = v_j − v_i and the reference
/// X_ij = X_j − X_i.
#[derive(Debug, Clone, Copy)]
pub struct PairMotion {
    pub x_ij: [f64; 2],
    pub v_ij: [f64; 2],
    pub big_x_ij: [f64; 2],
}

impl HourglassControl {
    /// The hourglass force on i from j (per unit thickness), `w0` = W(|X_ij|). Divide by
    /// m_i for the acceleration.
    #[inline]
    pub fn pair_force(&self, i: Side, j: Side, motion: PairMotion, w0: f64) -> [f64; 2] {
        let big = motion.big_x_ij;
        let big2 = big[0] * big[0] + big[1] * big[1];
        let (e, rho0) = (0.5 * (i.youngs + j.youngs), 0.5 * (i.rho0 + j.rho0));
        let coefficients = self.coefficients(i.volume * j.volume, e, rho0, w0, big2);
        pair_force_with(coefficients, (i.f, j.f), motion)
    }

    /// The reference configuration's part of the pair force (0 outside the support):
    /// constant while the pair exists.
    #[inline]
    fn coefficients(&self, volumes: f64, e: f64, rho0: f64, w0: f64, big2: f64) -> PairCoefficients {
        if w0 <= 0.0 || big2 <= 0.0 {
            return PairCoefficients::default();
        }
        let common = -0.5 * volumes * w0;
        PairCoefficients {
            spring: common * self.alpha * e / big2,
            dashpot: common * self.viscosity * (e * rho0).sqrt() / big2.sqrt(),
        }
    }

    /// The reference part of every stored pair of `nl` (parallel to `nl.indices`),
    /// computed once per neighbour-list build: the kernel at the reference separation,
    /// the volumes and moduli do not change during a run, and were a fifth of a plate
    /// step recomputed per pair.
    pub fn reference_pairs(&self, p: &Particles, kernel: &Kernel, nl: &NeighbourList) -> Vec<PairCoefficients> {
        let support = kernel.support();
        crate::sph::reduce::map_particles(p.len(), |i| {
            (nl.offsets[i]..nl.offsets[i + 1])
                .map(|k| {
                    let j = nl.indices[k] as usize;
                    let big = [p.x_ref[j] - p.x_ref[i], p.y_ref[j] - p.y_ref[i]];
                    let big2 = big[0] * big[0] + big[1] * big[1];
                    let r0 = big2.sqrt();
                    if r0 >= support {
                        return PairCoefficients::default();
                    }
                    let (vi, vj) = (p.mass[i] / p.rho0[i], p.mass[j] / p.rho0[j]);
                    let e = 0.5 * (youngs_modulus(p.bulk[i], p.shear[i]) + youngs_modulus(p.bulk[j], p.shear[j]));
                    self.coefficients(vi * vj, e, 0.5 * (p.rho0[i] + p.rho0[j]), kernel.w(r0), big2)
                })
                .collect::<Vec<PairCoefficients>>()
        })
        .concat()
    }
}

/// The pair force from its reference coefficients (`HourglassControl::reference_pairs`)
/// and the two particles' gradients: spring on δ_ij, dashpot on δ̇_ij.
#[inline]
pub fn pair_force_with(c: PairCoefficients, (gi, gj): (&Gradients, &Gradients), m: PairMotion) -> [f64; 2] {
    let x_ij = m.x_ij;
    let r = (x_ij[0] * x_ij[0] + x_ij[1] * x_ij[1]).sqrt();
    if (c.spring == 0.0 && c.dashpot == 0.0) || r <= 0.0 {
        return [0.0; 2];
    }
    let (nx, ny) = (x_ij[0] / r, x_ij[1] / r);
    let mut scale = 0.0;
    if c.spring != 0.0 {
        scale += c.spring * prediction_error(&gi.f, &gj.f, m.big_x_ij, x_ij, (nx, ny));
    }
    if c.dashpot != 0.0 {
        scale += c.dashpot * prediction_error(&gi.rate, &gj.rate, m.big_x_ij, m.v_ij, (nx, ny));
    }
    [scale * nx, scale * ny]
}

/// ((G_i + G_j) X_ij − 2 y_ij)·n: twice the mean error of the separation (or relative
/// velocity) y_ij that the two gradients predict, along the pair.
#[inline(always)]
fn prediction_error(gi: &VelocityGradient, gj: &VelocityGradient, big: [f64; 2], y: [f64; 2], n: (f64, f64)) -> f64 {
    let ex = (gi.xx + gj.xx) * big[0] + (gi.xy + gj.xy) * big[1] - 2.0 * y[0];
    let ey = (gi.yx + gj.yx) * big[0] + (gi.yy + gj.yy) * big[1] - 2.0 * y[1];
    ex * n.0 + ey * n.1
}

/// Accumulates F_i = A·M⁻¹ and, when asked for (the dashpot), Ḟ_i = B·M⁻¹: `add` one
/// neighbour with the current x_i − x_j and v_i − v_j, the reference X_i − X_j, the
/// reference kernel gradient ∇₀W_ij and volume V_j.
#[derive(Debug, Clone, Copy)]
pub struct DeformationGradient {
    a: VelocityGradient,
    b: VelocityGradient,
    m: VelocityGradient,
    with_rate: bool,
}

/// One neighbour's differences (i minus j) for `DeformationGradient::add`.
#[derive(Debug, Clone, Copy)]
pub struct Differences {
    pub x: [f64; 2],
    pub v: [f64; 2],
    pub big_x: [f64; 2],
}

impl DeformationGradient {
    /// Empty sums; `with_rate`: also Ḟ (else `finish` gives Ḟ = 0).
    pub fn new(with_rate: bool) -> DeformationGradient {
        let zero = VelocityGradient::default();
        DeformationGradient { a: zero, b: zero, m: zero, with_rate }
    }

    #[inline]
    pub fn add(&mut self, volume_j: f64, d: Differences, g0: [f64; 2]) {
        self.a.add(volume_j, d.x[0], d.x[1], g0[0], g0[1]);
        if self.with_rate {
            self.b.add(volume_j, d.v[0], d.v[1], g0[0], g0[1]);
        }
        self.m.add(volume_j, d.big_x[0], d.big_x[1], g0[0], g0[1]);
    }

    /// F and Ḟ (A and B themselves where M is near singular, as
    /// `VelocityGradient::corrected`).
    pub fn finish(&self) -> Gradients {
        let rate = if self.with_rate { self.b.corrected(&self.m) } else { self.b };
        Gradients { f: self.a.corrected(&self.m), rate }
    }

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
        let d = Differences {
            x: [p.x[i] - p.x[j], p.y[i] - p.y[j]],
            v: [p.vx[i] - p.vx[j], p.vy[i] - p.vy[j]],
            big_x: big,
        };
        self.add(vol, d, [f * big[0], f * big[1]]);
    }
}

impl HourglassControl {
    /// The acceleration of solid i from solid j: `gs` are the gradients of
    /// `deformation_gradient`, one per particle, `coefficients` the pair's entry of
    /// `reference_pairs`.
    #[inline]
    pub fn pair_acceleration(
        p: &Particles,
        gs: &[Gradients],
        coefficients: PairCoefficients,
        i: usize,
        j: usize,
    ) -> [f64; 2] {
        let motion = PairMotion {
            x_ij: [p.x[j] - p.x[i], p.y[j] - p.y[i]],
            v_ij: [p.vx[j] - p.vx[i], p.vy[j] - p.vy[i]],
            big_x_ij: [p.x_ref[j] - p.x_ref[i], p.y_ref[j] - p.y_ref[i]],
        };
        let f = pair_force_with(coefficients, (&gs[i], &gs[j]), motion);
        [f[0] / p.mass[i], f[1] / p.mass[i]]
    }
}

/// The gradients of a particle that has none of its own (walls): F = identity, Ḟ = 0.
pub const IDENTITY: Gradients = Gradients {
    f: VelocityGradient { xx: 1.0, xy: 0.0, yx: 0.0, yy: 1.0 },
    rate: VelocityGradient { xx: 0.0, xy: 0.0, yx: 0.0, yy: 0.0 },
};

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

    const YOUNGS: f64 = 2.0e6;
    const RHO0: f64 = 1000.0;

    /// Forces on every particle of a patch moved to `x` from reference `big_x` with
    /// velocities `v` (`None`: at rest).
    fn forces_with(
        hg: HourglassControl,
        big_x: &[[f64; 2]],
        x: &[[f64; 2]],
        v: Option<&[[f64; 2]]>,
        dx: f64,
    ) -> Vec<[f64; 2]> {
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let s2 = k.support() * k.support();
        let vol = dx * dx;
        let n = big_x.len();
        let vel = |i: usize| v.map_or([0.0; 2], |v| v[i]);
        let near = |i: usize, j: usize| {
            let (a, b) = (big_x[i][0] - big_x[j][0], big_x[i][1] - big_x[j][1]);
            i != j && a * a + b * b < s2
        };
        let g: Vec<Gradients> = (0..n)
            .map(|i| {
                let mut d = DeformationGradient::new(true);
                for j in (0..n).filter(|&j| near(i, j)) {
                    let bx = [big_x[i][0] - big_x[j][0], big_x[i][1] - big_x[j][1]];
                    let gf = k.grad_factor((bx[0] * bx[0] + bx[1] * bx[1]).sqrt());
                    let (vi, vj) = (vel(i), vel(j));
                    let diff = Differences {
                        x: [x[i][0] - x[j][0], x[i][1] - x[j][1]],
                        v: [vi[0] - vj[0], vi[1] - vj[1]],
                        big_x: bx,
                    };
                    d.add(vol, diff, [gf * bx[0], gf * bx[1]]);
                }
                d.finish()
            })
            .collect();
        (0..n)
            .map(|i| {
                let mut acc = [0.0; 2];
                for j in (0..n).filter(|&j| near(i, j)) {
                    let bx = [big_x[j][0] - big_x[i][0], big_x[j][1] - big_x[i][1]];
                    let w0 = k.w((bx[0] * bx[0] + bx[1] * bx[1]).sqrt());
                    let side = |f| Side { f, volume: vol, youngs: YOUNGS, rho0: RHO0 };
                    let (vi, vj) = (vel(i), vel(j));
                    let motion = PairMotion {
                        x_ij: [x[j][0] - x[i][0], x[j][1] - x[i][1]],
                        v_ij: [vj[0] - vi[0], vj[1] - vi[1]],
                        big_x_ij: bx,
                    };
                    let fo = hg.pair_force(side(&g[i]), side(&g[j]), motion, w0);
                    acc[0] += fo[0];
                    acc[1] += fo[1];
                }
                acc
            })
            .collect()
    }

    fn forces(big_x: &[[f64; 2]], x: &[[f64; 2]], dx: f64) -> Vec<[f64; 2]> {
        forces_with(HourglassControl { alpha: 10.0, viscosity: 0.0 }, big_x, x, None, dx)
    }

    /// A linear map of the patch (stretch, shear, rotation and a shift).
    fn linear(big_x: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        big_x
            .iter()
            .map(|p| {
                let (u, v) = (1.05 * p[0] + 0.1 * p[1], -0.04 * p[0] + 0.97 * p[1]);
                [c * u - s * v + 0.3, s * u + c * v - 0.1]
            })
            .collect()
    }

    /// The dashpot (β, no spring) vanishes at rest whatever the displacement, and for a
    /// linear velocity field (velocity gradient, rigid rotation and translation) in any
    /// configuration; a checkerboard of velocities is resisted, with Σ f = 0 and
    /// negative power.
    #[test]
    fn dashpot_vanishes_at_rest_and_for_linear_velocities_and_opposes_a_checkerboard() {
        let dx = 0.01;
        let hg = HourglassControl { alpha: 0.0, viscosity: 0.7 };
        let big_x = patch(8, dx);
        let sign = |k: usize| if (k / 8 + k % 8).is_multiple_of(2) { 1.0 } else { -1.0 };
        let kicked: Vec<[f64; 2]> =
            big_x.iter().enumerate().map(|(k, p)| [p[0] + 0.02 * dx * sign(k), p[1] - 0.01 * dx * sign(k)]).collect();
        for f in forces_with(hg, &big_x, &kicked, None, dx) {
            assert_eq!(f, [0.0, 0.0], "at rest");
        }
        let checker: Vec<[f64; 2]> = (0..big_x.len()).map(|k| [0.02 * sign(k), -0.01 * sign(k)]).collect();
        let f = forces_with(hg, &big_x, &kicked, Some(&checker), dx);
        let (mut sx, mut sy, mut scale, mut power) = (0.0, 0.0, 0.0, 0.0);
        for (k, fo) in f.iter().enumerate() {
            sx += fo[0];
            sy += fo[1];
            scale += fo[0].abs() + fo[1].abs();
            power += fo[0] * checker[k][0] + fo[1] * checker[k][1];
        }
        assert!(scale > 0.0);
        assert!(sx.abs() < 1e-12 * scale && sy.abs() < 1e-12 * scale, "Σ f = ({sx}, {sy}) of {scale}");
        assert!(power < 0.0, "the dashpot dissipates: {power}");
        // Linear velocities: v = A X + ω × X + b on the deformed patch.
        let x = linear(&big_x);
        let v: Vec<[f64; 2]> =
            big_x.iter().map(|p| [0.3 * p[0] - 0.2 * p[1] + 0.05, 0.1 * p[0] + 0.4 * p[1] - 0.02]).collect();
        let scale = f.iter().map(|fo| fo[0].abs().max(fo[1].abs())).fold(0.0, f64::max);
        for (i, fo) in forces_with(hg, &big_x, &x, Some(&v), dx).iter().enumerate() {
            assert!(fo[0].abs() < 1e-9 * scale && fo[1].abs() < 1e-9 * scale, "particle {i}: {fo:?}");
        }
    }

    /// On a regular lattice at rest in its reference state, a checkerboard velocity
    /// u·(−1)^(a+b) along x has Ḟ = 0 at every interior particle (its differences
    /// cancel in pairs), so each pair to a neighbour of the other colour has δ̇ =
    /// 4u s_i n_x, and the force on i is −2β V² √(E ρ0) u s_i Σ W(r) n_x² / r over those
    /// neighbours: computed here by hand from the kernel (a wrong factor 2 in δ̇ or in
    /// β/2 fails).
    #[test]
    fn dashpot_on_a_lattice_checkerboard_matches_the_hand_sum() {
        let dx = 0.01;
        let beta = 0.5;
        let n = 11usize;
        let big_x: Vec<[f64; 2]> = (0..n * n).map(|k| [(k / n) as f64 * dx, (k % n) as f64 * dx]).collect();
        let s = |k: usize| if (k / n + k % n).is_multiple_of(2) { 1.0 } else { -1.0 };
        let u = 0.01;
        let v: Vec<[f64; 2]> = (0..n * n).map(|k| [u * s(k), 0.0]).collect();
        let f = forces_with(HourglassControl { alpha: 0.0, viscosity: beta }, &big_x, &big_x, Some(&v), dx);
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let centre = (n / 2) * n + n / 2;
        let mut sum = 0.0;
        for a in -3i32..=3 {
            for b in -3i32..=3 {
                let r = ((a * a + b * b) as f64).sqrt() * dx;
                if (a + b) % 2 != 0 && r < k.support() {
                    let nx = a as f64 * dx / r;
                    sum += k.w(r) * nx * nx / r;
                }
            }
        }
        let vol = dx * dx;
        let expected = -2.0 * beta * vol * vol * (YOUNGS * RHO0).sqrt() * u * s(centre) * sum;
        let got = f[centre][0];
        assert!((got - expected).abs() < 1e-9 * expected.abs(), "force {got} against the hand sum {expected}");
        assert!(f[centre][1].abs() < 1e-12 * expected.abs());
    }

    /// A linear displacement field (stretch, shear and rotation) gives no hourglass
    /// force on any particle, free-surface ones included.
    #[test]
    fn zero_for_a_linear_field() {
        let dx = 0.01;
        let big_x = patch(8, dx);
        let x = linear(&big_x);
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
