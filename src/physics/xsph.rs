//! XSPH position smoothing (Monaghan 1989). Not in the paper; physics-notes.md
//! "Stabilisation".
//!
//! Particles move with v_i + ε Σ_j m_j (v_j − v_i) W_ij / ρ̄_ij, ρ̄_ij = (ρ_i + ρ_j)/2,
//! summed over solid neighbours only (walls move as prescribed). It suppresses the
//! zero-energy (alternating) displacement modes that otherwise creep during long
//! relaxations; it changes positions only, never velocities, so momentum is untouched.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xsph {
    /// ε (> 0).
    pub epsilon: f64,
}

impl Xsph {
    /// Adds solid neighbour j to the sum Σ_j m_j (v_j − v_i) W_ij / ρ̄_ij, with
    /// v_ij = v_i − v_j.
    #[inline]
    pub fn add(sum: &mut [f64; 2], m_j: f64, w: f64, rho_i: f64, rho_j: f64, vx_ij: f64, vy_ij: f64) {
        let w = m_j * w / (0.5 * (rho_i + rho_j));
        sum[0] -= w * vx_ij;
        sum[1] -= w * vy_ij;
    }

    /// The velocity correction ε·sum.
    #[inline]
    pub fn correction(&self, sum: [f64; 2]) -> [f64; 2] {
        [self.epsilon * sum[0], self.epsilon * sum[1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particle i moving at v among neighbours at rest, equal masses and densities,
    /// Σ m W/ρ = 1 (a partition of unity): the correction is −ε·v, pulling i back to the
    /// neighbours' mean velocity; a uniform velocity field gives none.
    #[test]
    fn pulls_towards_the_neighbours_mean_velocity() {
        let x = Xsph { epsilon: 0.5 };
        let (m, rho, w) = (2.0, 1000.0, 125.0); // m·w/ρ = 0.25 per neighbour
        let mut sum = [0.0; 2];
        for _ in 0..4 {
            Xsph::add(&mut sum, m, w, rho, rho, 0.2, -0.4);
        }
        let c = x.correction(sum);
        assert!((c[0] + 0.5 * 0.2).abs() < 1e-15 && (c[1] - 0.5 * 0.4).abs() < 1e-15, "{c:?}");
        let mut uniform = [0.0; 2];
        Xsph::add(&mut uniform, m, w, rho, rho, 0.0, 0.0);
        assert_eq!(x.correction(uniform), [0.0, 0.0]);
    }
}
