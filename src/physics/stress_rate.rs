//! Velocity gradient and the Jaumann Hooke deviatoric stress rate, Eq. 4–5.
//!
//! ∇v_i = Σ_j (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij, ε̇ = ½(∇v + ∇vᵀ), Ω = ½(∇v − ∇vᵀ) (Eq. 5),
//! dτ/dt = 2G(ε̇ − ⅓ tr(ε̇) I) + τ·Ωᵀ + Ω·τ (Eq. 4).
//!
//! **Erratum** (physics-notes.md): Eq. 4 writes B for the factor in front of the
//! deviatoric strain rate and calls it the shear modulus; the factor is 2G.
//! Plane strain: ε̇zz = 0, so tr(ε̇) = ε̇xx + ε̇yy and τzz = −τxx − τyy follows.

/// ∂v_a/∂x_b as [[Lxx, Lxy], [Lyx, Lyy]].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VelocityGradient {
    pub xx: f64,
    pub xy: f64,
    pub yx: f64,
    pub yy: f64,
}

impl VelocityGradient {
    /// Adds one neighbour: (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij, with v_ij = v_i − v_j.
    #[inline]
    pub fn add(&mut self, volume_j: f64, vx_ij: f64, vy_ij: f64, gx: f64, gy: f64) {
        let (ux, uy) = (-vx_ij * volume_j, -vy_ij * volume_j);
        self.xx += ux * gx;
        self.xy += ux * gy;
        self.yx += uy * gx;
        self.yy += uy * gy;
    }

    /// Bonet & Lok (1999) correction: L ← L·M⁻¹ with M = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij,
    /// which makes the gradient exact for linear velocity fields even where the kernel
    /// support is cut by a free surface. Left as is when M is (near) singular.
    pub fn corrected(&self, m: &VelocityGradient) -> VelocityGradient {
        let det = m.xx * m.yy - m.xy * m.yx;
        if det.abs() < 1e-3 {
            return *self;
        }
        let inv = VelocityGradient { xx: m.yy / det, xy: -m.xy / det, yx: -m.yx / det, yy: m.xx / det };
        VelocityGradient {
            xx: self.xx * inv.xx + self.xy * inv.yx,
            xy: self.xx * inv.xy + self.xy * inv.yy,
            yx: self.yx * inv.xx + self.yy * inv.yx,
            yy: self.yx * inv.xy + self.yy * inv.yy,
        }
    }

    /// The Bonet & Lok (1999) correction matrix C = M⁻ᵀ from the moment matrix M (as
    /// passed to `corrected`): the corrected kernel gradient is ∇̃W = C·∇W, so that
    /// Σ_j V_j (v_j − v_i) ⊗ ∇̃W_ij = L·M⁻¹ = `corrected`. The momentum equation uses the
    /// same ∇̃W (`momentum::corrected_stress_acceleration`), so that the stress does the
    /// work of the corrected strain rate. Identity when M is (near) singular, as in
    /// `corrected`.
    pub fn correction_matrix(m: &VelocityGradient) -> VelocityGradient {
        let det = m.xx * m.yy - m.xy * m.yx;
        if det.abs() < 1e-3 {
            return VelocityGradient { xx: 1.0, yy: 1.0, ..Default::default() };
        }
        VelocityGradient { xx: m.yy / det, xy: -m.yx / det, yx: -m.xy / det, yy: m.xx / det }
    }

    /// C·g for a kernel gradient g (self as the matrix C).
    #[inline]
    pub fn apply(&self, gx: f64, gy: f64) -> (f64, f64) {
        (self.xx * gx + self.xy * gy, self.yx * gx + self.yy * gy)
    }

    pub fn divergence(&self) -> f64 {
        self.xx + self.yy
    }

    /// Strain rate (ε̇xx, ε̇yy, ε̇xy).
    pub fn strain_rate(&self) -> [f64; 3] {
        [self.xx, self.yy, 0.5 * (self.xy + self.yx)]
    }

    /// Spin Ω_xy = ½(∂vx/∂y − ∂vy/∂x) (Eq. 5).
    pub fn spin(&self) -> f64 {
        0.5 * (self.xy - self.yx)
    }
}

/// Eq. 4 (with 2G): rates of (τxx, τyy, τxy).
#[inline]
pub fn jaumann_rate(shear_modulus: f64, grad: &VelocityGradient, txx: f64, tyy: f64, txy: f64) -> [f64; 3] {
    let [exx, eyy, exy] = grad.strain_rate();
    let third_trace = (exx + eyy) / 3.0;
    let w = grad.spin();
    let g2 = 2.0 * shear_modulus;
    [g2 * (exx - third_trace) + 2.0 * w * txy, g2 * (eyy - third_trace) - 2.0 * w * txy, g2 * exy + w * (tyy - txx)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simple shear γ̇ = ∂vx/∂y from rest: dτxy/dt = G·γ̇ (a factor B = G instead of 2G,
    /// the paper's wording, would give half).
    #[test]
    fn simple_shear_rate_is_g_times_shear_rate() {
        let g = 3.0e7;
        let grad = VelocityGradient { xy: 0.01, ..Default::default() };
        let r = jaumann_rate(g, &grad, 0.0, 0.0, 0.0);
        assert!((r[2] - g * 0.01).abs() < 1e-9 * g);
        assert_eq!(r[0], 0.0);
    }

    /// A rigid counter-clockwise rotation ω carries a uniaxial deviatoric stress round:
    /// dτxy/dt = ω(τxx − τyy) at θ = 0, and no strain-rate term.
    #[test]
    fn rigid_rotation_rotates_stress_objectively() {
        let omega = 0.2;
        // v = (−ωy, ωx): ∂vx/∂y = −ω, ∂vy/∂x = ω.
        let grad = VelocityGradient { xy: -omega, yx: omega, ..Default::default() };
        let s = 1.0e6;
        let r = jaumann_rate(1.0e9, &grad, s, -s, 0.0);
        assert!((r[2] - omega * 2.0 * s).abs() < 1e-6, "{:?}", r);
        assert!(r[0].abs() < 1e-6 && r[1].abs() < 1e-6);
    }

    /// At a free surface (neighbours on one side only) the raw gradient of a linear
    /// field is wrong; the corrected one is exact.
    #[test]
    fn correction_is_exact_for_linear_fields_at_a_free_surface() {
        use crate::sph::Kernel;
        use crate::sph::kernel::KernelKind;
        let dx = 0.1;
        let k = Kernel::new(KernelKind::CubicSpline, 1.3 * dx);
        let (mut raw, mut m) = (VelocityGradient::default(), VelocityGradient::default());
        let a = [[0.3, -0.2], [0.5, 0.1]];
        for i in -4i32..=4 {
            for j in -4i32..=0 {
                if i == 0 && j == 0 {
                    continue;
                }
                let (x, y) = (i as f64 * dx, j as f64 * dx);
                let f = k.grad_factor((x * x + y * y).sqrt());
                let (gx, gy) = (-x * f, -y * f);
                let vol = dx * dx;
                // v_ij = v_i − v_j = −A·x_j (v_i = 0 at the origin).
                raw.add(vol, -(a[0][0] * x + a[0][1] * y), -(a[1][0] * x + a[1][1] * y), gx, gy);
                m.add(vol, -x, -y, gx, gy);
            }
        }
        let c = raw.corrected(&m);
        for (got, want) in [(c.xx, a[0][0]), (c.xy, a[0][1]), (c.yx, a[1][0]), (c.yy, a[1][1])] {
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        assert!((raw.yy - a[1][1]).abs() > 0.01, "the raw gradient should be off at the surface");
    }

    /// Uniaxial strain rate ε̇xx in plane strain: dτxx = 2G·(2/3)ε̇, dτyy = −2G/3·ε̇.
    #[test]
    fn uniaxial_strain_rate_deviator() {
        let g = 1.0e6;
        let grad = VelocityGradient { xx: 0.3, ..Default::default() };
        let r = jaumann_rate(g, &grad, 0.0, 0.0, 0.0);
        assert!((r[0] - 2.0 * g * 0.2).abs() < 1e-6);
        assert!((r[1] + 2.0 * g * 0.1).abs() < 1e-6);
    }
}
