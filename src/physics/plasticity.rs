//! Elastic–perfectly plastic Drucker–Prager matched to Mohr–Coulomb in plane strain
//! (physics-notes.md "Beyond the paper"; Bui, Fukagawa, Sako & Ohno 2008), with a
//! tension cut-off and a dilation angle ψ for non-associated flow. Not in the paper.
//!
//! Tension positive: I1 = σxx + σyy + σzz, J2 = ½ s:s. Yield f = α_φ I1 + √J2 − k_c with
//! α_φ = tan φ/√(9 + 12 tan²φ), k_c = 3c/√(9 + 12 tan²φ); plastic potential
//! g = α_ψ I1 + √J2. The return from an elastic trial state is closed-form:
//! Δλ = f_trial/(9Kα_φα_ψ + G), I1 ← I1 − 9Kα_ψΔλ, √J2 ← √J2 − GΔλ; when that would
//! pass the apex the state goes to the apex (s = 0, I1 = k_c/α_φ). The cut-off keeps the
//! mean stress at or below σt.

/// Drucker–Prager constants of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DruckerPrager {
    pub alpha_phi: f64,
    pub k_c: f64,
    pub alpha_psi: f64,
    /// Tension cut-off on the mean stress (Pa); infinite for none.
    pub tension_cutoff: f64,
}

/// α = tan θ/√(9 + 12 tan²θ).
pub fn alpha(angle_rad: f64) -> f64 {
    let t = angle_rad.tan();
    t / (9.0 + 12.0 * t * t).sqrt()
}

impl DruckerPrager {
    pub fn matched(cohesion: f64, friction_rad: f64, dilation_rad: f64, tension_cutoff: f64) -> DruckerPrager {
        let t = friction_rad.tan();
        DruckerPrager {
            alpha_phi: alpha(friction_rad),
            k_c: 3.0 * cohesion / (9.0 + 12.0 * t * t).sqrt(),
            alpha_psi: alpha(dilation_rad),
            tension_cutoff,
        }
    }

    /// Returns the trial stress (p, τxx, τyy, τxy; τzz = −τxx − τyy) to the yield
    /// surface. Returns the corrected state and the plastic multiplier (0 if elastic).
    pub fn return_map(&self, bulk: f64, shear: f64, state: [f64; 4]) -> ([f64; 4], f64) {
        let [mut p, mut txx, mut tyy, mut txy] = state;
        // Tension cut-off on the mean stress −p.
        if -p > self.tension_cutoff {
            p = -self.tension_cutoff;
        }
        let i1 = -3.0 * p;
        let tzz = -txx - tyy;
        let j2 = 0.5 * (txx * txx + tyy * tyy + tzz * tzz) + txy * txy;
        let sqrt_j2 = j2.sqrt();
        let f = self.alpha_phi * i1 + sqrt_j2 - self.k_c;
        if f <= 0.0 {
            return ([p, txx, tyy, txy], 0.0);
        }
        let dlambda = f / (9.0 * bulk * self.alpha_phi * self.alpha_psi + shear);
        let new_sqrt_j2 = sqrt_j2 - shear * dlambda;
        if new_sqrt_j2 <= 0.0 || sqrt_j2 == 0.0 {
            // Apex: only reachable with α_φ > 0 (for φ = 0, √J2 − GΔλ = k_c > 0).
            let i1_apex = self.k_c / self.alpha_phi;
            return ([-i1_apex / 3.0, 0.0, 0.0, 0.0], dlambda);
        }
        let scale = new_sqrt_j2 / sqrt_j2;
        txx *= scale;
        tyy *= scale;
        txy *= scale;
        let i1_new = i1 - 9.0 * bulk * self.alpha_psi * dlambda;
        ([-i1_new / 3.0, txx, tyy, txy], dlambda)
    }

    pub fn yield_value(&self, state: [f64; 4]) -> f64 {
        let [p, txx, tyy, txy] = state;
        let tzz = -txx - tyy;
        let j2 = 0.5 * (txx * txx + tyy * tyy + tzz * tzz) + txy * txy;
        self.alpha_phi * (-3.0 * p) + j2.sqrt() - self.k_c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For φ = 0 the surface is √J2 = c (Tresca matched in plane strain): a pure shear
    /// τxy = 2c returns to τxy = c.
    #[test]
    fn undrained_surface_is_sqrt_j2_equal_c() {
        let dp = DruckerPrager::matched(1.0e4, 0.0, 0.0, f64::INFINITY);
        assert!((dp.k_c - 1.0e4).abs() < 1e-9 && dp.alpha_phi == 0.0);
        let (s, dl) = dp.return_map(1.0e7, 1.0e6, [0.0, 0.0, 0.0, 2.0e4]);
        assert!(dl > 0.0);
        assert!((s[3] - 1.0e4).abs() < 1e-6, "{s:?}");
    }

    /// After a return the state is on the surface (f = 0), associated or not, and the
    /// dilation raises the pressure only when ψ > 0.
    #[test]
    fn returned_state_lies_on_the_surface() {
        for psi in [0.0, 20f64.to_radians(), 30f64.to_radians()] {
            let dp = DruckerPrager::matched(2.5e6, 30f64.to_radians(), psi, f64::INFINITY);
            let trial = [1.0e6, 4.0e6, -3.0e6, 2.0e6];
            let (s, dl) = dp.return_map(5.0e9, 3.0e9, trial);
            assert!(dl > 0.0);
            assert!(dp.yield_value(s).abs() < 1e-6 * dp.k_c, "ψ = {psi}: f = {}", dp.yield_value(s));
            if psi == 0.0 {
                assert!((s[0] - trial[0]).abs() < 1e-9);
            } else {
                assert!(s[0] > trial[0]);
            }
        }
    }

    /// Beyond the apex in tension the state goes to the apex.
    #[test]
    fn apex_return() {
        let dp = DruckerPrager::matched(1.0e5, 30f64.to_radians(), 30f64.to_radians(), f64::INFINITY);
        let (s, _) = dp.return_map(1.0e8, 1.0e7, [-1.0e6, 1.0e3, -1.0e3, 0.0]);
        assert!(s[1] == 0.0 && s[3] == 0.0);
        assert!((-3.0 * s[0] - dp.k_c / dp.alpha_phi).abs() < 1e-6);
    }

    /// A return worked by hand for φ = ψ = 30° (associated), where the plane-strain
    /// matching gives α = tan φ/√(9 + 12 tan²φ) = 1/√39 = 0.1601282 and
    /// k_c = 3c/√13: c = 100 kPa, K = 100 MPa, G = 60 MPa, trial pure shear τxy = 200 kPa
    /// at p = 0 (√J2 = 200 kPa). f = 200000 − 83205.03 = 116794.97 Pa;
    /// Δλ = f/(9Kα² + G) = 116794.97/(23076923 + 60000000) = 1.405865e-3;
    /// √J2 ← 200000 − GΔλ = 115648.08 Pa; I1 ← −9KαΔλ, so p = 3KαΔλ = 67535.59 Pa.
    #[test]
    fn associated_return_worked_by_hand() {
        let phi = 30f64.to_radians();
        let dp = DruckerPrager::matched(1.0e5, phi, phi, f64::INFINITY);
        assert!((dp.alpha_phi - 0.1601282).abs() < 1e-7 && (dp.k_c - 83205.03).abs() < 0.01, "{dp:?}");
        let (s, dl) = dp.return_map(1.0e8, 6.0e7, [0.0, 0.0, 0.0, 2.0e5]);
        assert!((dl - 1.405865e-3).abs() < 1e-9, "Δλ = {dl}");
        assert!((s[3] - 115648.08).abs() < 0.1, "τxy = {}", s[3]);
        assert!((s[0] - 67535.59).abs() < 0.1, "p = {}", s[0]);
        assert!(s[1] == 0.0 && s[2] == 0.0);
    }

    #[test]
    fn tension_cutoff_caps_the_mean_stress() {
        let dp = DruckerPrager::matched(1.0e9, 0.0, 0.0, 1.0e5);
        let (s, _) = dp.return_map(1.0e8, 1.0e7, [-5.0e5, 0.0, 0.0, 0.0]);
        assert!((s[0] + 1.0e5).abs() < 1e-9);
    }
}
