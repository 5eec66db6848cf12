//! Continuity, Eq. 1 (first row): dρ_i/dt = Σ_j m_j v_ij·∇_i W_ij.

/// One neighbour's contribution to dρ_i/dt.
#[inline]
pub fn density_rate_term(m_j: f64, vx_ij: f64, vy_ij: f64, gx: f64, gy: f64) -> f64 {
    m_j * (vx_ij * gx + vy_ij * gy)
}

#[cfg(test)]
mod tests {
    use crate::sph::Kernel;
    use crate::sph::kernel::KernelKind;

    /// Uniform expansion v = κ·x on a lattice: dρ/dt = −ρ·∇·v = −2κρ at an interior
    /// particle (a wrong sign or factor 2 fails).
    #[test]
    fn uniform_expansion_reduces_density_at_the_divergence_rate() {
        let dx = 0.1;
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let (rho, kappa) = (1000.0, 0.5);
        let m = rho * dx * dx;
        let mut drho = 0.0;
        for a in -4i32..=4 {
            for b in -4i32..=4 {
                if a == 0 && b == 0 {
                    continue;
                }
                let (xj, yj) = (a as f64 * dx, b as f64 * dx);
                let r = (xj * xj + yj * yj).sqrt();
                let f = k.grad_factor(r);
                let (gx, gy) = (-xj * f, -yj * f);
                drho += super::density_rate_term(m, -kappa * xj, -kappa * yj, gx, gy);
            }
        }
        let expected = -2.0 * kappa * rho;
        // The lattice sum is exact to about 1% at h = 1.3 dx; a wrong sign or factor is far off.
        assert!((drho - expected).abs() < 0.02 * expected.abs(), "{drho} vs {expected}");
    }
}
