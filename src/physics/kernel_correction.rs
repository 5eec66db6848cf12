//! Bonet & Lok (1999) kernel-gradient correction. Not in the paper; off by default
//! (`numerics.kernel_correction`).
//!
//! With the moment matrix M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij and V_j = m_j/ρ_i, the
//! corrected velocity gradient is L̃_i = L_i·M_i⁻¹ (exact for linear velocity fields,
//! also where a free surface cuts the kernel support), continuity becomes
//! dρ_i/dt = −ρ_i tr L̃_i, and the momentum equation's stress term uses the same
//! corrected kernel gradient C_i∇W with C_i = M_i⁻ᵀ
//! (`momentum::corrected_stress_acceleration`), so that the stress power of the momentum
//! equation is exactly Σ_i V_i σ_i : L̃_i (tested in `solver::passes`).

use super::stress_rate::VelocityGradient;

/// The rate-pass sums of particle i: L and M, both with the volume m_j/ρ_i.
#[derive(Debug, Clone, Copy, Default)]
pub struct CorrectedSums {
    pub grad: VelocityGradient,
    pub moment: VelocityGradient,
}

impl CorrectedSums {
    /// Adds neighbour j: `volume` = m_j/ρ_i, v_ij, x_ij = x_i − x_j and ∇_i W_ij.
    #[inline]
    pub fn add(&mut self, volume: f64, v_ij: (f64, f64), x_ij: (f64, f64), g: (f64, f64)) {
        self.grad.add(volume, v_ij.0, v_ij.1, g.0, g.1);
        // x_ij plays the role of v_ij: M = Σ V_j (x_j − x_i) ⊗ ∇W.
        self.moment.add(volume, x_ij.0, x_ij.1, g.0, g.1);
    }

    /// (L̃, dρ/dt = −ρ_i tr L̃).
    #[inline]
    pub fn finish(&self, rho_i: f64) -> (VelocityGradient, f64) {
        let grad = self.grad.corrected(&self.moment);
        (grad, -rho_i * grad.divergence())
    }
}

/// Accumulates M_i alone (for the correction matrix C_i of the momentum pass).
#[derive(Debug, Clone, Copy, Default)]
pub struct Moment(VelocityGradient);

impl Moment {
    #[inline]
    pub fn add(&mut self, volume: f64, x_ij: (f64, f64), g: (f64, f64)) {
        self.0.add(volume, x_ij.0, x_ij.1, g.0, g.1);
    }

    /// C_i = M_i⁻ᵀ (identity where M is near singular).
    pub fn correction_matrix(&self) -> VelocityGradient {
        VelocityGradient::correction_matrix(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::CorrectedSums;
    use crate::physics::stress_rate::VelocityGradient;
    use crate::sph::Kernel;
    use crate::sph::kernel::KernelKind;

    /// (plain, corrected) divergence at an interior particle of a square lattice
    /// (spacing 1, h = 1.3) already sheared by `gamma` along x, under the further simple
    /// shear v = (y, 0), which is isochoric.
    fn divergences_of_shear(gamma: f64) -> (f64, f64) {
        let k = Kernel::new(KernelKind::CubicSpline, 1.3);
        let (mut plain, mut sums) = (VelocityGradient::default(), CorrectedSums::default());
        for a in -4i32..=4 {
            for b in -4i32..=4 {
                if a == 0 && b == 0 {
                    continue;
                }
                // x_ij = x_i − x_j with particle i at the origin.
                let (xj, yj) = (a as f64 + gamma * b as f64, b as f64);
                let f = k.grad_factor((xj * xj + yj * yj).sqrt());
                let (gx, gy) = (-xj * f, -yj * f);
                let v_ij = (-yj, 0.0);
                plain.add(1.0, v_ij.0, v_ij.1, gx, gy);
                sums.add(1.0, v_ij, (-xj, -yj), (gx, gy));
            }
        }
        (plain.divergence(), sums.finish(1.0).0.divergence())
    }

    /// Why a frictional slope's SF sits high at coarse spacing (README "What accuracy
    /// costs", the flat c–φ slope): once the lattice is sheared, the plain SPH divergence
    /// of a further isochoric shear is a *compression*, about −0.066 γ per unit shear
    /// rate at γ = 0.1 (worked out independently in numpy: −0.00656), so a slip band's
    /// density and pressure rise with the square of its shear and a Drucker–Prager
    /// material gains strength there; the Bonet–Lok corrected divergence is exact. A
    /// wrong sign (a dilation) or a correction that missed it fails.
    #[test]
    fn a_sheared_lattice_turns_isochoric_shear_into_compression_unless_corrected() {
        let (plain0, _) = divergences_of_shear(0.0);
        assert!(plain0.abs() < 1e-12, "the unsheared lattice is symmetric: {plain0}");
        let (plain, corrected) = divergences_of_shear(0.1);
        assert!((-0.0072..=-0.0059).contains(&plain), "plain divergence {plain}");
        assert!(corrected.abs() < 1e-12, "corrected divergence {corrected}");
        let (plain2, _) = divergences_of_shear(0.2);
        assert!(plain2 < plain, "more shear, more compression: {plain2} vs {plain}");
    }
}
