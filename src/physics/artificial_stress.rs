//! Artificial stress against the tensile instability (Monaghan 2000; Gray, Monaghan &
//! Swift 2001). Not in the paper; physics-notes.md "Stabilisation".
//!
//! In the principal axes of σ_i, each tensile principal stress σ' > 0 gets
//! R' = −ε σ'/ρ²; compressive ones get 0. R is rotated back and enters the momentum
//! pair tensor as (R_i + R_j)·f_ij^n with f_ij = W(r_ij)/W(dx).

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialStress {
    pub epsilon: f64,
    pub exponent: f64,
    /// W(dx), the kernel at the initial particle spacing.
    pub w_dx: f64,
}

impl ArtificialStress {
    /// R_i as (xx, yy, xy) from the total stress (tension positive).
    #[inline]
    pub fn tensor(&self, stress: [f64; 4], rho: f64) -> [f64; 3] {
        let (sxx, syy, sxy) = (stress[0], stress[1], stress[2]);
        let centre = 0.5 * (sxx + syy);
        let half_diff = 0.5 * (sxx - syy);
        let radius = (half_diff * half_diff + sxy * sxy).sqrt();
        let (l1, l2) = (centre + radius, centre - radius);
        if l1 <= 0.0 {
            return [0.0; 3];
        }
        // Principal direction θ from cos 2θ = (σxx − σyy)/2r, sin 2θ = σxy/r, without
        // trigonometric calls: c² = (1 + cos 2θ)/2, s² = (1 − cos 2θ)/2, sc = sin 2θ/2.
        let (cos2, sin2) = if radius > 0.0 { (half_diff / radius, sxy / radius) } else { (1.0, 0.0) };
        let (cc, ss, sc) = (0.5 * (1.0 + cos2), 0.5 * (1.0 - cos2), 0.5 * sin2);
        let scale = -self.epsilon / (rho * rho);
        let r1 = scale * l1;
        let r2 = if l2 > 0.0 { scale * l2 } else { 0.0 };
        [r1 * cc + r2 * ss, r1 * ss + r2 * cc, (r1 - r2) * sc]
    }

    /// f_ij^n. The usual n = 4 is two squarings (`powf` was a third of the run time).
    #[inline]
    pub fn pair_weight(&self, w_r: f64) -> f64 {
        let f = w_r / self.w_dx;
        if self.exponent == 4.0 {
            let f2 = f * f;
            f2 * f2
        } else {
            f.powf(self.exponent)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniaxial tension along 30°: R is −ε σ/ρ² along that axis and zero across it.
    #[test]
    fn tension_is_opposed_along_its_own_axis_only() {
        let a = ArtificialStress { epsilon: 0.3, exponent: 4.0, w_dx: 1.0 };
        let (s, rho) = (1.0e6, 1000.0);
        let t = 30f64.to_radians();
        let (sn, cs) = t.sin_cos();
        let stress = [s * cs * cs, s * sn * sn, s * sn * cs, 0.0];
        let r = a.tensor(stress, rho);
        let expect = -0.3 * s / (rho * rho);
        assert!((r[0] - expect * cs * cs).abs() < 1e-12 * expect.abs());
        assert!((r[1] - expect * sn * sn).abs() < 1e-12 * expect.abs());
        assert!((r[2] - expect * sn * cs).abs() < 1e-12 * expect.abs());
        // Pure compression: nothing.
        assert_eq!(a.tensor([-1.0e6, -2.0e6, 0.0, -1.0e6], rho), [0.0; 3]);
        // Weight is 1 at r = dx; n = 4 by squaring agrees with powf.
        assert!((a.pair_weight(1.0) - 1.0).abs() < 1e-15);
        assert!((a.pair_weight(0.7) - 0.7f64.powf(4.0)).abs() < 1e-15);
        let b = ArtificialStress { exponent: 3.5, ..a };
        assert!((b.pair_weight(0.7) - 0.7f64.powf(3.5)).abs() < 1e-15);
        // Biaxial tension with shear: R = −ε σ/ρ² exactly (both principal values tensile).
        let st = [2.0e6, 1.0e6, 0.4e6, 0.0];
        let r = a.tensor(st, rho);
        for (got, want) in r.iter().zip([st[0], st[1], st[2]]) {
            assert!((got - (-0.3 * want / (rho * rho))).abs() < 1e-12 * (0.3 * 2.0e6 / (rho * rho)));
        }
        // Isotropic tension (no principal direction): R = −ε σ/ρ² I.
        let r = a.tensor([1.0e6, 1.0e6, 0.0, 1.0e6], rho);
        assert!((r[0] - expect).abs() < 1e-12 * expect.abs() && (r[1] - expect).abs() < 1e-12 * expect.abs());
        assert_eq!(r[2], 0.0);
    }
}
