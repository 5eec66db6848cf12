//! Momentum with stress, Eq. 1 (second row) and Eq. 7:
//! dv_i/dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I + R_ij f_ij^n)·∇_i W_ij + g.
//!
//! σ is tension positive, so the artificial viscosity Π_ij (≥ 0 for approaching pairs)
//! enters with a minus sign: it acts as an extra pressure. The paper writes "+ T_ij"
//! with T left undefined; with tension-positive stress the dissipative sign is minus.

use super::stress_rate::VelocityGradient;

/// σ/ρ² as (xx, yy, xy) for one particle.
#[inline]
pub fn stress_over_rho2(stress: [f64; 4], rho: f64) -> [f64; 3] {
    let inv = 1.0 / (rho * rho);
    [stress[0] * inv, stress[1] * inv, stress[2] * inv]
}

/// m_j·T·∇_i W for the symmetric pair tensor T = (xx, yy, xy).
#[inline]
pub fn pair_acceleration(m_j: f64, t: [f64; 3], gx: f64, gy: f64) -> [f64; 2] {
    [m_j * (t[0] * gx + t[2] * gy), m_j * (t[2] * gx + t[1] * gy)]
}

/// The stress part of Eq. 7 with the corrected kernel gradient (Bonet & Lok 1999):
/// m_j [(σ_i/ρ_i²)·C_i∇_iW_ij + (σ_j/ρ_j²)·C_j∇_iW_ij], `s_*` = σ/ρ² and `c_*` the
/// correction matrices C = M⁻ᵀ. Antisymmetric in (i, j) (∇_jW_ji = −∇_iW_ij), so linear
/// momentum is conserved; and Σ_i m_i v_i·a_i = −Σ_i V_i σ_i : L̃_i for the corrected
/// velocity gradient L̃_i = Σ_j (m_j/ρ_i)(v_j − v_i) ⊗ C_i∇_iW_ij, so the stress does
/// exactly the work of the strain rate the stress is integrated with.
#[inline]
pub fn corrected_stress_acceleration(
    m_j: f64,
    (s_i, c_i): ([f64; 3], &VelocityGradient),
    (s_j, c_j): ([f64; 3], &VelocityGradient),
    gx: f64,
    gy: f64,
) -> [f64; 2] {
    let (gix, giy) = c_i.apply(gx, gy);
    let (gjx, gjy) = c_j.apply(gx, gy);
    let a = pair_acceleration(m_j, s_i, gix, giy);
    let b = pair_acceleration(m_j, s_j, gjx, gjy);
    [a[0] + b[0], a[1] + b[1]]
}

#[cfg(test)]
mod tests {
    use crate::sph::Kernel;
    use crate::sph::kernel::KernelKind;

    /// A uniform stress exerts no net force on an interior particle, and a linear
    /// stress σyy = s·y gives dv/dt = (∂σyy/∂y)/ρ = s/ρ upward (catches a sign).
    #[test]
    fn stress_divergence_on_a_lattice() {
        let dx = 0.1;
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let rho = 1000.0;
        let m = rho * dx * dx;
        let s = 5.0e3; // Pa/m
        let (mut ax_u, mut ay_u, mut ay_lin) = (0.0, 0.0, 0.0);
        for a in -4i32..=4 {
            for b in -4i32..=4 {
                if a == 0 && b == 0 {
                    continue;
                }
                let (xj, yj) = (a as f64 * dx, b as f64 * dx);
                let r = (xj * xj + yj * yj).sqrt();
                let f = k.grad_factor(r);
                let (gx, gy) = (-xj * f, -yj * f);
                let uniform = [-2.0e5 / rho / rho * 2.0, -2.0e5 / rho / rho * 2.0, 0.0];
                let u = super::pair_acceleration(m, uniform, gx, gy);
                ax_u += u[0];
                ay_u += u[1];
                let t = [0.0, (s * 0.0 + s * yj) / rho / rho, 0.0];
                ay_lin += super::pair_acceleration(m, t, gx, gy)[1];
            }
        }
        assert!(ax_u.abs() < 1e-9 && ay_u.abs() < 1e-9);
        assert!((ay_lin - s / rho).abs() < 0.02 * s / rho, "{ay_lin} vs {}", s / rho);
    }
}
