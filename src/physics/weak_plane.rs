//! The fissure band as rock with one weak plane (`fissures.band: joint`).
//!
//! The paper (Sec. 2.4) gives the particles on a fissure's trace ξ = 0: they keep only
//! pressure. In a 2D particle model that band is one or two particles wide, i.e. a
//! frictionless fluid layer metres thick at the spacings sweeps run at, which drains out
//! where a fissure daylights and carries no shear along the joint however hard it is
//! pressed. **Deviation from the paper**: by default a band particle keeps ξ = 1 and the
//! rock's own strength (Mohr–Coulomb or Eq. 8–9), and its stress is also held inside
//! the joint's Coulomb strength on the fissure's plane, the *ubiquitous-joint* model of
//! continuum rock mechanics (Itasca FLAC, "Ubiquitous-Joint Model"; Jaeger's single
//! plane of weakness, Jaeger, Cook & Zimmerman 2007, Sec. 4.4):
//!
//! * with n the fissure's unit normal and t = (−n_y, n_x) its direction, the traction on
//!   the plane is σ_n = n·σ·n (tension positive) and τ = t·σ·n;
//! * the joint carries no tension: σ_n > 0 is removed (Δσ = −σ_n n⊗n), the joint opens;
//! * the shear is capped at τ_max = c_j + max(−σ_n, 0)·tan φ_j: Δσ = (τ_max·sign τ − τ)
//!   (n⊗t + t⊗n), which is traceless, so the pressure and σ_zz are unchanged (ψ = 0: no
//!   dilation on the joint).
//!
//! Strength reduction divides c_j and tan φ_j by F. The pairs across the trace are still
//! cut and interact only through the joint contact (physics::joint_contact): the band's
//! plane and the contact are the same joint seen from inside the band and across it.

use crate::physics::joint_contact::Coulomb;

/// Holds `stress` = (σxx, σyy, σxy, σzz), tension positive, inside the joint's strength
/// `law` on the plane with unit normal `n`; returns the corrected stress (unchanged
/// when the plane holds).
#[inline]
pub fn hold(stress: [f64; 4], n: [f64; 2], law: Coulomb) -> [f64; 4] {
    let [mut sxx, mut syy, mut sxy, szz] = stress;
    let [nx, ny] = n;
    let normal = |sxx: f64, syy: f64, sxy: f64| sxx * nx * nx + syy * ny * ny + 2.0 * sxy * nx * ny;
    let sigma_n = normal(sxx, syy, sxy);
    if sigma_n > 0.0 {
        sxx -= sigma_n * nx * nx;
        syy -= sigma_n * ny * ny;
        sxy -= sigma_n * nx * ny;
    }
    let sigma_n = sigma_n.min(0.0);
    let tau = (syy - sxx) * nx * ny + sxy * (nx * nx - ny * ny);
    let cap = law.cohesion + (-sigma_n) * law.tan_phi;
    if tau.abs() > cap {
        let d = cap * tau.signum() - tau;
        sxx -= 2.0 * d * nx * ny;
        syy += 2.0 * d * nx * ny;
        sxy += d * (nx * nx - ny * ny);
    }
    [sxx, syy, sxy, szz]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit normal of a plane along (dx, dy).
    fn normal_of(dx: f64, dy: f64) -> [f64; 2] {
        let len = dx.hypot(dy);
        [-dy / len, dx / len]
    }

    fn traction(s: [f64; 4], n: [f64; 2]) -> (f64, f64) {
        let [nx, ny] = n;
        let sn = s[0] * nx * nx + s[1] * ny * ny + 2.0 * s[2] * nx * ny;
        let tau = (s[1] - s[0]) * nx * ny + s[2] * (nx * nx - ny * ny);
        (sn, tau)
    }

    /// Uniaxial compression σ along y on a joint dipping 45°: σ_n = −σ/2, |τ| = σ/2 by
    /// Mohr's circle; φ_j = 30°, c_j = 0 caps |τ| at σ/2·tan 30° = 0.2887σ, keeps σ_n,
    /// the mean in-plane stress and σ_zz.
    #[test]
    fn shear_on_the_plane_is_capped_by_coulomb() {
        let sigma = 1.0e6;
        let s = [0.0, -sigma, 0.0, -0.25 * sigma];
        let n = normal_of(1.0, 1.0);
        let (sn0, tau0) = traction(s, n);
        assert!((sn0 + 0.5 * sigma).abs() < 1e-6 && (tau0.abs() - 0.5 * sigma).abs() < 1e-6);
        let held = hold(s, n, Coulomb::new(30.0, 0.0));
        let (sn, tau) = traction(held, n);
        assert!((sn - sn0).abs() < 1e-6, "σ_n kept: {sn}");
        let cap = 0.5 * sigma * 30f64.to_radians().tan();
        assert!((tau.abs() - cap).abs() < 1e-6 * sigma && tau.signum() == tau0.signum(), "{tau} vs {cap}");
        assert!((held[0] + held[1] - s[0] - s[1]).abs() < 1e-6 && held[3] == s[3]);
        // With a cohesion c_j the cap rises by c_j.
        let (_, tau) = traction(hold(s, n, Coulomb::new(30.0, 1.0e5)), n);
        assert!((tau.abs() - cap - 1.0e5).abs() < 1e-6 * sigma);
    }

    /// A plane that holds changes nothing, whatever its orientation: the same
    /// compression on a horizontal joint has no shear on it.
    #[test]
    fn a_plane_that_holds_is_left_alone() {
        let s = [-2.0e5, -1.0e6, 0.0, -3.0e5];
        assert_eq!(hold(s, [0.0, 1.0], Coulomb::new(30.0, 0.0)), s);
        // Steep joint (85°) under the same stress: τ = 0.8e6·sin85·cos85 = 0.0695e6 against
        // a cap of −σ_n·tan 30° = 0.206e6·0.577 = 0.119e6: holds (at 80° it would slip,
        // 0.137e6 against 0.129e6).
        let n = normal_of(85f64.to_radians().cos(), 85f64.to_radians().sin());
        let (sn, tau) = traction(s, n);
        assert!(tau.abs() < -sn * 30f64.to_radians().tan());
        assert_eq!(hold(s, n, Coulomb::new(30.0, 0.0)), s);
    }

    /// Tension across the joint opens it: σ_n → 0 and, without cohesion, τ → 0; the
    /// stress along the joint is kept.
    #[test]
    fn the_joint_carries_no_tension() {
        let n = [0.0, 1.0];
        let held = hold([-3.0e5, 2.0e5, 1.0e5, 0.0], n, Coulomb::new(30.0, 0.0));
        assert_eq!(held, [-3.0e5, 0.0, 0.0, 0.0]);
        // Rotated by 30°: the same physics in another frame.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let n = [-s, c];
        let st = [1.0e5 * c * c, 1.0e5 * s * s, 1.0e5 * c * s, 0.0]; // pure tension along the joint
        let (sn, tau) = traction(hold(st, n, Coulomb::new(30.0, 0.0)), n);
        assert!(sn.abs() < 1e-9 && tau.abs() < 1e-9);
        let full = [st[0] + 2.0e5 * n[0] * n[0], st[1] + 2.0e5 * n[1] * n[1], st[2] + 2.0e5 * n[0] * n[1], 0.0];
        let (sn, tau) = traction(hold(full, n, Coulomb::new(30.0, 0.0)), n);
        assert!(sn.abs() < 1e-9 && tau.abs() < 1e-9, "{sn} {tau}");
    }
}
