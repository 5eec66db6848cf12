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
