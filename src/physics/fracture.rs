//! IKSPH fracture (Sec. 2.3–2.4): the fracture mark ξ (Eq. 6) and the criteria
//! (Eq. 8–9), tension positive.
//!
//! * Tensile failure: σ1 ≥ σt (Eq. 8; σ1 the largest of the in-plane principal
//!   stresses and σzz).
//! * Shear failure, Mohr–Coulomb (Eq. 9 written in principal stresses, tension
//!   positive, σ1 ≥ σ3): (σ1 − σ3)/2 ≥ c·cos φ − (σ1 + σ3)/2·sin φ. The paper's Eq. 9
//!   uses compression-positive σ_f; converted here, not mixed.
//!
//! Tension is checked first, so a particle that meets both fails in tension. The shear
//! envelope (Eq. 9, τ_f = c + σ_f tan φ with compression-positive σ_f) is the
//! compressive-regime criterion: it is checked only when the smallest principal stress
//! is compressive (σ3 < 0). Extended into pure tension the Mohr–Coulomb line would
//! cut off at c·cot φ (3.6 MPa for the paper's rock, below its σt = 8 MPa) and no
//! particle could ever fail in tension, whereas the paper reports mostly tensile cracks.
//!
//! ## The ξ coupling (Eq. 6 and its momentum-conserving variant)
//! `paper`: particle i's sums use ξ_i·∇W (Eq. 6 literally): a damaged particle feels
//! nothing but gravity (and contact, below), while intact neighbours still feel it, so
//! Newton's third law fails. `pairwise`: each pair is weighted by ξ_i·ξ_j, symmetric, so
//! total momentum is conserved.
//!
//! ## What a damaged particle keeps (`fracture.damaged`)
//! `contact` (default): at failure its deviator is zeroed and from then on its pressure
//! is clamped at p ≥ 0, and a broken pair (weight 0) still exchanges the compressive
//! pressure term −(p_i⁺/ρ_i² + p_j⁺/ρ_j²)·∇W, so broken rock rests on intact rock instead
//! of falling through it, but never pulls or shears. `none`: a broken pair does
//! nothing at all (broken rock falls through intact rock).
//!
//! `residual` (not in the paper): a particle that fails keeps ξ = 1 in the sums and
//! becomes a *cohesionless Mohr–Coulomb continuum*: from the step it fails its stress is
//! held on the Drucker–Prager surface matched to c = 0, σt = 0, φ = φ_r
//! (`fracture.residual_friction_angle`, ψ = 0; `physics::plasticity`), so it carries
//! compression and the shear its pressure can hold by friction, never tension. At
//! failure it loses only its cohesion and tensile strength; with `contact` it loses its
//! whole deviator at once (and its contact springs restart from zero shear), and that
//! jump onto the neighbours is what cascades a brittle failure through a whole slope
//! (README, "The paper's simple slope"). This is the residual Mohr–Coulomb strength of
//! issue 11 §3, the continuum form of broken rock's friction. It is still counted and
//! drawn as a crack of its mode. (The fissure band, Sec. 2.5.2, is a separate choice,
//! `fissures.band`: by default rock with the fissure as its weak plane, ξ = 1,
//! physics::weak_plane; `void` is the paper's ξ = 0.)

use serde::{Deserialize, Serialize};

/// The principal stresses (σ1, σ3): the largest and smallest of the in-plane
/// eigenvalues and σzz.
#[inline]
pub fn principal_extremes(stress: [f64; 4]) -> (f64, f64) {
    let (sxx, syy, sxy, szz) = (stress[0], stress[1], stress[2], stress[3]);
    let centre = 0.5 * (sxx + syy);
    let radius = (0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy).sqrt();
    let (a, b) = (centre + radius, centre - radius);
    (a.max(szz), b.min(szz))
}

/// Strength of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strength {
    pub tensile: f64,
    pub cohesion: f64,
    /// Friction angle φ in radians.
    pub friction: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    Tensile,
    Shear,
}

/// Eq. 8, then Eq. 9.
#[inline]
pub fn criterion(stress: [f64; 4], s: &Strength) -> Option<Failure> {
    PreparedStrength::new(*s).criterion(stress)
}

/// A strength with its friction angle's sine and cosine worked out once, for a
/// criterion asked many times of one particle (`solver::reach` bisects along a ray,
/// ~40 questions a particle): the same verdicts as [`criterion`], bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct PreparedStrength {
    strength: Strength,
    sin: f64,
    cos: f64,
}

impl PreparedStrength {
    pub fn new(strength: Strength) -> PreparedStrength {
        let (sin, cos) = strength.friction.sin_cos();
        PreparedStrength { strength, sin, cos }
    }

    /// Eq. 8, then Eq. 9.
    #[inline]
    pub fn criterion(&self, stress: [f64; 4]) -> Option<Failure> {
        let s = &self.strength;
        let (s1, s3) = principal_extremes(stress);
        if s1 >= s.tensile {
            return Some(Failure::Tensile);
        }
        if s3 < 0.0 && 0.5 * (s1 - s3) >= s.cohesion * self.cos - 0.5 * (s1 + s3) * self.sin {
            return Some(Failure::Shear);
        }
        None
    }
}

/// The ξ coupling as the solver applies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FractureCoupling {
    pub coupling: Coupling,
    pub damaged: DamagedContact,
}

impl FractureCoupling {
    /// The weight of pair (i, j) in particle i's sums, from ξ_i and ξ_j.
    #[inline]
    pub fn weight(&self, xi_i: f64, xi_j: f64) -> f64 {
        match self.coupling {
            Coupling::Paper => xi_i,
            Coupling::Pairwise => xi_i * xi_j,
        }
    }

    /// Whether pairs with ξ = 0 (fissure bands, and broken particles under `contact`)
    /// still push.
    pub fn keeps_contact(&self) -> bool {
        matches!(self.damaged, DamagedContact::Contact | DamagedContact::Residual)
    }

    /// Whether a particle that fails keeps ξ = 1 and a residual frictional strength
    /// (`residual`) instead of ξ = 0.
    pub fn keeps_residual_strength(&self) -> bool {
        self.damaged == DamagedContact::Residual
    }

    /// How a pair interacts: `cut` when it crosses a fissure (`solver::cuts`).
    #[inline]
    pub fn pair_mode(&self, cut: bool, xi_i: f64, xi_j: f64) -> PairMode {
        let w = if cut { 0.0 } else { self.weight(xi_i, xi_j) };
        if w > 0.0 {
            PairMode::Full
        } else if self.keeps_contact() {
            PairMode::Contact
        } else {
            PairMode::Nothing
        }
    }

    /// What a particle with mark ξ sums in the rate pass.
    #[inline]
    pub fn particle_rates(&self, xi: f64) -> ParticleRates {
        if xi != 0.0 {
            ParticleRates::Full
        } else if self.keeps_contact() {
            ParticleRates::ContinuityOnly
        } else {
            ParticleRates::None
        }
    }
}

/// How pair (i, j) interacts (see "The ξ coupling").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairMode {
    /// Intact material: every term.
    Full,
    /// Broken (by ξ or a fissure cut), but still pushes: the contact terms only.
    Contact,
    Nothing,
}

/// What a particle sums in the rate pass (see "What a damaged particle keeps").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParticleRates {
    Full,
    /// Damaged, keeping contact: continuity over all its neighbours (so its pressure
    /// answers compression), but no velocity gradient (its deviator stays zero).
    ContinuityOnly,
    /// Damaged without contact: nothing.
    None,
}

/// The contact pair tensor of a broken pair, −(p_i⁺/ρ_i² + p_j⁺/ρ_j²)·I: compressive
/// pressure only (see "What a damaged particle keeps").
#[inline]
pub fn contact_pressure(p_i: f64, rho_i: f64, p_j: f64, rho_j: f64) -> f64 {
    -(p_i.max(0.0) / (rho_i * rho_i) + p_j.max(0.0) / (rho_j * rho_j))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coupling {
    /// Eq. 6 literally: particle i's sums use ξ_i·∇W.
    Paper,
    /// Each pair weighted by ξ_i·ξ_j: momentum-conserving.
    Pairwise,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DamagedContact {
    /// A broken pair still pushes (compressive pressure only), never pulls or shears.
    #[default]
    Contact,
    /// A broken pair does nothing at all.
    None,
    /// A failed particle keeps ξ = 1 and a cohesionless Mohr–Coulomb strength φ_r;
    /// fissures keep the contact (see "What a damaged particle keeps").
    Residual,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rock() -> Strength {
        Strength { tensile: 8.0e6, cohesion: 2.5e6, friction: 35f64.to_radians() }
    }

    #[test]
    fn principal_extremes_include_szz() {
        let (s1, s3) = principal_extremes([-1.0, -3.0, 0.0, 2.0]);
        assert_eq!((s1, s3), (2.0, -3.0));
        let (s1, s3) = principal_extremes([0.0, 0.0, 1.0, 0.0]);
        assert!((s1 - 1.0).abs() < 1e-15 && (s3 + 1.0).abs() < 1e-15);
    }

    #[test]
    fn tension_fails_at_the_tensile_strength() {
        let s = rock();
        assert_eq!(criterion([7.9e6, 0.0, 0.0, 0.0], &s), None);
        assert_eq!(criterion([8.0e6, 0.0, 0.0, 0.0], &s), Some(Failure::Tensile));
        // Tension with a little lateral compression still fails in tension at σt …
        assert_eq!(criterion([8.0e6, -1.0e5, 0.0, 0.0], &s), Some(Failure::Tensile));
        // … and shear governs once the compression is large.
        assert_eq!(criterion([1.0e6, -9.0e6, 0.0, 0.0], &s), Some(Failure::Shear));
    }

    /// Uniaxial compression fails in shear at UCS = 2c·cos φ/(1 − sin φ) = 9.61 MPa for
    /// the paper's rock (validation-references.md); 1% below holds, at it fails. A sign
    /// error (compression positive) would fail at the wrong stress.
    #[test]
    fn uniaxial_compression_fails_in_shear_at_the_ucs() {
        let s = rock();
        let phi = s.friction;
        let ucs = 2.0 * s.cohesion * phi.cos() / (1.0 - phi.sin());
        assert!((ucs - 9.61e6).abs() < 0.01e6, "{ucs}");
        assert_eq!(criterion([0.0, -0.99 * ucs, 0.0, 0.0], &s), None);
        assert_eq!(criterion([0.0, -1.0001 * ucs, 0.0, 0.0], &s), Some(Failure::Shear));
    }

    #[test]
    fn pair_weights() {
        let paper = FractureCoupling { coupling: Coupling::Paper, damaged: DamagedContact::Contact };
        let pair = FractureCoupling { coupling: Coupling::Pairwise, damaged: DamagedContact::None };
        assert_eq!(paper.weight(1.0, 0.0), 1.0);
        assert_eq!(paper.weight(0.0, 1.0), 0.0);
        assert_eq!(pair.weight(1.0, 0.0), 0.0);
        assert_eq!(pair.weight(1.0, 1.0), 1.0);
        assert!(paper.keeps_contact() && !pair.keeps_contact());
        let residual = FractureCoupling { coupling: Coupling::Pairwise, damaged: DamagedContact::Residual };
        assert!(residual.keeps_contact() && residual.keeps_residual_strength() && !paper.keeps_residual_strength());
    }
}
