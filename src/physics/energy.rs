//! Energy equation (Eq. 1, third row), integrated only with the Mie–Grüneisen EOS.
//!
//! **Deviation:** instead of the pair sum of Eq. 1 we use its continuum equivalent
//! de/dt = (1/ρ) σ:ε̇ with the SPH velocity gradient of the same step (the two agree to
//! the order of the discretisation); the artificial-viscosity heating is left out, which
//! matters only for shocks, which iksph does not target.

/// de/dt for plane strain (ε̇zz = 0): (σxx ε̇xx + σyy ε̇yy + 2σxy ε̇xy)/ρ.
#[inline]
pub fn specific_energy_rate(stress: [f64; 4], strain_rate: [f64; 3], rho: f64) -> f64 {
    (stress[0] * strain_rate[0] + stress[1] * strain_rate[1] + 2.0 * stress[2] * strain_rate[2]) / rho
}

#[cfg(test)]
mod tests {
    /// Compression under pressure p: de/dt = −(p/ρ)·∇·v > 0 for ∇·v < 0.
    #[test]
    fn compression_heats() {
        let p = 1.0e6;
        let rate = super::specific_energy_rate([-p, -p, 0.0, -p], [-0.1, -0.1, 0.0], 2000.0);
        assert!((rate - p * 0.2 / 2000.0).abs() < 1e-9);
    }

    /// Simple shear v = (γ̇ y, 0) under a shear stress τ: ε̇xy = γ̇/2 and the stress
    /// power is τ γ̇ (a factor 2 wrong on the shear term would give τγ̇/2 or 2τγ̇); the
    /// normal stresses do no work without normal strain rates.
    #[test]
    fn simple_shear_power_is_tau_gamma_dot() {
        let (tau, gamma_dot, rho) = (3.0e5, 0.04, 2500.0);
        let rate = super::specific_energy_rate([-1.0e6, -2.0e6, tau, -1.5e6], [0.0, 0.0, 0.5 * gamma_dot], rho);
        assert!((rate - tau * gamma_dot / rho).abs() < 1e-12 * tau * gamma_dot / rho, "{rate}");
    }
}
