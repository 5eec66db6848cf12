//! Elastic–perfectly plastic Drucker–Prager matched to Mohr–Coulomb in plane strain
//! (physics-notes.md "Beyond the paper"; Bui, Fukagawa, Sako & Ohno 2008), with a
//! tension cut-off and a dilation angle ψ for non-associated flow. Not in the paper.
//!
//! Tension positive: I1 = σxx + σyy + σzz, J2 = ½ s:s. Yield f = α_φ I1 + √J2 − k_c;
//! plastic potential g = α_ψ I1 + √J2 with α_ψ = tan ψ/√(9 + 12 tan²ψ) (which gives the
//! plane-strain dilation angle ψ). α_φ and k_c are matched *for that flow rule*
//! (`DruckerPrager::matched`): **deviation from physics-notes.md**, whose
//! α_φ = tan φ/√(9 + 12 tan²φ), k_c = 3c/√(9 + 12 tan²φ) is exact only for associated
//! flow (ψ = φ, where both agree); with ψ = 0 it collapses at c' = 0.98c, φ' = 19.6° for
//! φ = 20° (0.93c, 33.0° for 35°). The return from an elastic trial state is closed-form:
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

/// (c/F, atan(tan φ/F), min(ψ, that φ)): a Mohr–Coulomb strength under the
/// strength-reduction factor F, the dilation capped by the reduced friction.
#[inline]
pub fn reduced_strength(cohesion: f64, friction_rad: f64, dilation_rad: f64, factor: f64) -> (f64, f64, f64) {
    if factor == 1.0 {
        return (cohesion, friction_rad, dilation_rad);
    }
    let phi = (friction_rad.tan() / factor).atan();
    (cohesion / factor, phi, dilation_rad.min(phi))
}

/// α = tan θ/√(9 + 12 tan²θ): the potential's α_ψ for a plane-strain dilation angle θ
/// (and the associated match's α_φ).
pub fn alpha(angle_rad: f64) -> f64 {
    let t = angle_rad.tan();
    t / (9.0 + 12.0 * t * t).sqrt()
}

impl DruckerPrager {
    /// The surface whose plane-strain plastic flow under the potential of ψ is
    /// Mohr–Coulomb's (c, φ). At plastic flow the strain rate is all plastic and
    /// ε̇_zz = 0, so ∂g/∂σ_zz = α_ψ + s_zz/(2√J2) = 0: s_zz = −2α_ψ√J2. With the in-plane
    /// radius t = √(¼(σxx − σyy)² + σxy²) and mean s_m = ½(σxx + σyy), J2 = t² + ¾s_zz²
    /// gives √J2 = t/√(1 − 3α_ψ²) and I1 = 3s_m − 3α_ψ√J2, so f = 0 reads
    /// t = (k_c − 3α_φ s_m)·√(1 − 3α_ψ²)/(1 − 3α_φα_ψ). Equal to t = c cos φ − s_m sin φ:
    /// α_φ = sin φ/(3(√(1 − 3α_ψ²) + α_ψ sin φ)), k_c = c cos φ (1 − 3α_φα_ψ)/√(1 − 3α_ψ²).
    /// ψ = φ gives tan φ/√(9 + 12 tan²φ) and 3c/√(9 + 12 tan²φ) (Bui et al. 2008's
    /// match); ψ = 0 gives sin φ/3 and c cos φ.
    pub fn matched(cohesion: f64, friction_rad: f64, dilation_rad: f64, tension_cutoff: f64) -> DruckerPrager {
        let alpha_psi = alpha(dilation_rad);
        let root = (1.0 - 3.0 * alpha_psi * alpha_psi).sqrt();
        let (sin_phi, cos_phi) = friction_rad.sin_cos();
        let alpha_phi = sin_phi / (3.0 * (root + alpha_psi * sin_phi));
        let k_c = cohesion * cos_phi * (1.0 - 3.0 * alpha_phi * alpha_psi) / root;
        DruckerPrager { alpha_phi, k_c, alpha_psi, tension_cutoff }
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

/// Level ground under gravity: the factor at which its geostatic state first reaches
/// the Drucker–Prager surface at the overburden `weight` = γz (Pa) of its deepest point.
///
/// Not in the paper. Far from the face a slope's elastic state under gravity is the
/// laterally confined one, σ_v = −γz, σ_h = σ_zz = K0 σ_v with K0 = ν/(1 − ν) (plane
/// strain, the side walls rollers), so √J2 = (1 − K0)γz/√3 and I1 = −(1 + 2K0)γz.
/// The surface is the one the flow rule of `dilation_rad` matches (`DruckerPrager::matched`).
/// Under the gravity increase (`reduce_strength` false) the stresses scale with F and
/// the surface stays: F = k_c/(γz((1 − K0)/√3 − α_φ(1 + 2K0))). Under strength reduction
/// the stresses stay and c/F, tan φ/F shrink the surface (found by bisection).
/// `None` when the level ground never yields (the bracket ≤ 0: a K0 near 1 or a
/// friction that the confinement mobilises). With K0 well below 1 and little friction the
/// whole level ground behind a slope yields before the slope collapses (φ = 0,
/// ν = 0.3: at N = γFH/c = 3.03 for the deepest point, below the vertical cut's 3.78);
/// README "What accuracy costs": such slopes' safety factors fall with refinement.
pub fn level_ground_yield_factor(
    cohesion: f64,
    friction_rad: f64,
    dilation_rad: f64,
    poisson_ratio: f64,
    weight: f64,
    reduce_strength: bool,
) -> Option<f64> {
    let k0 = poisson_ratio / (1.0 - poisson_ratio);
    // f of the K0 state per unit overburden, less k_c: (1 − K0)/√3 − α_φ(1 + 2K0).
    let per_weight = |dp: &DruckerPrager| (1.0 - k0) / 3f64.sqrt() - dp.alpha_phi * (1.0 + 2.0 * k0);
    if !reduce_strength {
        let dp = DruckerPrager::matched(cohesion, friction_rad, dilation_rad, f64::INFINITY);
        let w = per_weight(&dp);
        return (w > 0.0).then(|| dp.k_c / (weight * w));
    }
    let at = |f: f64| {
        let (c, phi, psi) = reduced_strength(cohesion, friction_rad, dilation_rad, f);
        let dp = DruckerPrager::matched(c, phi, psi, f64::INFINITY);
        per_weight(&dp) * weight - dp.k_c
    };
    // Yielding grows with F; beyond 1e6 it is "never" for any slope.
    let (mut lo, mut hi) = (1e-6, 1e6);
    if at(hi) < 0.0 {
        return None;
    }
    if at(lo) >= 0.0 {
        return Some(lo);
    }
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if at(mid) >= 0.0 { hi = mid } else { lo = mid }
    }
    Some(hi)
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

    /// The level ground's yield factor worked by hand. φ = 0, c = 100 kPa, ν = 0.3
    /// (K0 = 3/7), γz = 196.2 kPa (the vertical cut's base): F = √3·c/((1 − K0)γz)
    /// = 173205.08/112114.29 = 1.544898; and at that factor the K0 state lies on the
    /// surface. ν = 0.45 (K0 = 9/11) raises it to √3·c/((2/11)γz) = 4.855392. The flat
    /// c–φ slope (c = 9810 Pa, φ = 20°, ψ = 0, ν = 0.3, γz = 196.2 kPa) yields already at
    /// F = 0.397543 (α = sin φ/3 = 0.114007, k_c = c cos φ = 9218.38 Pa, per weight
    /// (1 − K0)/√3 − α(1 + 2K0) = 0.329914 − 0.211727), and not at all at ν = 0.45
    /// (0.104973 − 0.300564 < 0).
    #[test]
    fn level_ground_yields_where_the_k0_state_meets_the_surface() {
        let w = 2000.0 * 9.81 * 10.0;
        let f = level_ground_yield_factor(1.0e5, 0.0, 0.0, 0.3, w, false).unwrap();
        assert!((f - 1.544898).abs() < 1e-6, "F = {f}");
        let (k0, sv) = (0.3 / 0.7, -f * w);
        let mean = (1.0 + 2.0 * k0) * sv / 3.0;
        let state = [-mean, sv - mean, k0 * sv - mean, 0.0];
        let dp = DruckerPrager::matched(1.0e5, 0.0, 0.0, f64::INFINITY);
        assert!(dp.yield_value(state).abs() < 1e-6 * dp.k_c, "f = {}", dp.yield_value(state));
        let f45 = level_ground_yield_factor(1.0e5, 0.0, 0.0, 0.45, w, false).unwrap();
        assert!((f45 - 4.855392).abs() < 1e-6, "F = {f45}");
        let phi = 20f64.to_radians();
        let fc = level_ground_yield_factor(9810.0, phi, 0.0, 0.3, w, false).unwrap();
        assert!((fc - 0.397543).abs() < 1e-6, "F = {fc}");
        assert_eq!(level_ground_yield_factor(9810.0, phi, 0.0, 0.45, w, false), None);
        // Strength reduction: at φ = 0 dividing c by F is multiplying the weight by F.
        let sr = level_ground_yield_factor(1.0e5, 0.0, 0.0, 0.3, w, true).unwrap();
        assert!((sr - f).abs() < 1e-9 * f, "SR {sr} against GI {f}");
        // With friction it is not: tan φ shrinks too, so the ground yields sooner than
        // under a gravity increase of the same factor, but not for K0 near 1.
        let src = level_ground_yield_factor(9810.0, phi, 0.0, 0.3, w, true).unwrap();
        assert!(src < 1.0 && src > 0.0, "SR {src}");
        assert_eq!(level_ground_yield_factor(9810.0, phi, 0.0, 0.499, w, true).map(|f| f > 1.0), Some(true));
    }

    /// Drives one plane-strain material point (ε_zz = 0, K = 100 MPa, G = 60 MPa) in
    /// simple shear at a constant pressure p0 (the in-plane volume follows the dilation)
    /// until its stress stops changing, and returns
    /// (t, s_m): the in-plane Mohr circle's radius and centre (tension positive).
    fn plane_strain_flow(dp: &DruckerPrager, p0: f64) -> (f64, f64) {
        let (bulk, shear) = (1.0e8, 6.0e7);
        let (mut s, mut e) = ([p0, 0.0, 0.0, 0.0], 0.0);
        for _ in 0..200_000 {
            // Hooke for dε_xy = 2e-6 and an in-plane expansion dε_xx = dε_yy = e (ε_zz = 0:
            // dp = −2Ke, dτ_xx = dτ_yy = 2G(e − 2e/3)), then the return. e follows the
            // dilation: it grows by what brings the last pressure back to p0.
            e += (s[0] - p0) / (2.0 * bulk);
            s[0] -= 2.0 * bulk * e;
            s[1] += 2.0 * shear * e / 3.0;
            s[2] += 2.0 * shear * e / 3.0;
            s[3] += 2.0 * shear * 2.0e-6;
            s = dp.return_map(bulk, shear, s).0;
        }
        let [p, txx, tyy, txy] = s;
        (((0.5 * (txx - tyy)).powi(2) + txy * txy).sqrt(), -p + 0.5 * (txx + tyy))
    }

    /// The match is Mohr–Coulomb's at plane-strain plastic flow for every flow rule: the
    /// in-plane circle ends on t = c cos φ − s_m sin φ to 1e-4, with ψ = 0, 10°, φ, and
    /// with c = 0. The associated match used with ψ = 0 (what this code did before) ends
    /// 4% low at φ = 30° (c' = 0.949c, φ' = 28.7°): checked too, so the test can fail.
    #[test]
    fn plane_strain_flow_follows_mohr_coulomb_for_any_dilation() {
        let (c, p0) = (1.0e5, 1.0e5);
        for (phi_deg, psi_deg, coh) in
            [(20.0, 0.0, c), (30.0, 0.0, c), (30.0, 10.0, c), (30.0, 30.0, c), (0.0, 0.0, c), (40.0, 0.0, 0.0)]
        {
            let (phi, psi): (f64, f64) = (f64::to_radians(phi_deg), f64::to_radians(psi_deg));
            let dp = DruckerPrager::matched(coh, phi, psi, f64::INFINITY);
            let (t, s_m) = plane_strain_flow(&dp, p0);
            let mc = coh * phi.cos() - s_m * phi.sin();
            assert!((t - mc).abs() < 1e-4 * mc, "φ = {phi_deg}, ψ = {psi_deg}: t = {t:.2} against {mc:.2}");
        }
        let phi = 30f64.to_radians();
        let associated = DruckerPrager {
            alpha_phi: alpha(phi),
            k_c: 3.0 * c / (9.0 + 12.0 * phi.tan().powi(2)).sqrt(),
            alpha_psi: 0.0,
            tension_cutoff: f64::INFINITY,
        };
        let (t, s_m) = plane_strain_flow(&associated, p0);
        let mc = c * phi.cos() - s_m * phi.sin();
        assert!(t < 0.97 * mc, "the associated match with ψ = 0: t = {t:.2} against {mc:.2}");
    }
}
