//! The per-particle state update after the elastic rates: the material's correction
//! (plastic return, fracture check) and the damaged-particle rules.

use super::Model;
use crate::physics::fracture::{self, Failure, Strength};
use crate::physics::joint_contact::Coulomb;
use crate::physics::plasticity::{DruckerPrager, reduced_strength};
use crate::physics::weak_plane;
use crate::sph::{Particles, State};

/// What the material does beyond elasticity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constitutive {
    Elastic,
    /// IKSPH brittle: ξ → 0 at the tensile or Mohr–Coulomb criterion (Eq. 8–9).
    Brittle,
    /// Drucker–Prager matched to Mohr–Coulomb, perfectly plastic.
    MohrCoulomb,
}

impl Constitutive {
    pub fn name(self) -> Option<&'static str> {
        match self {
            Constitutive::Elastic => None,
            Constitutive::Brittle => Some("fracture"),
            Constitutive::MohrCoulomb => Some("plasticity_drucker_prager"),
        }
    }
}

/// Strength of particle i under the strength-reduction factor F: c/F, tan φ/F, σt/F.
#[inline]
pub fn reduced(p: &Particles, i: usize, factor: f64) -> (f64, f64, f64, f64) {
    let (c, phi, psi) = reduced_strength(p.cohesion[i], p.friction[i], p.dilation[i], factor);
    (c, phi, psi, p.tensile[i] / factor)
}

/// Applies the material correction to solid particle i whose ρ, τ and elastic pressure
/// have just been updated; returns the failure if it broke this step.
#[inline]
#[allow(clippy::too_many_arguments)] // the particle's state fields, borrowed separately
pub fn correct(
    model: &Model,
    i: usize,
    p: &mut [f64],
    txx: &mut f64,
    tyy: &mut f64,
    txy: &mut f64,
    p_shift: &mut f64,
    xi: f64,
) -> Option<Failure> {
    if xi == 0.0 {
        // Damaged: no deviator, no tension (see physics::fracture, "What a damaged particle keeps").
        *txx = 0.0;
        *tyy = 0.0;
        *txy = 0.0;
        if p[0] < 0.0 {
            *p_shift -= p[0];
            p[0] = 0.0;
        }
        return None;
    }
    if !model.material_limits {
        return None;
    }
    if let Some(law) = model.fissure_band.filter(|_| model.particles.state[i] == State::Fissure) {
        // Rock with the fissure as its weak plane: the plane first, then the rock's own
        // strength below.
        let f = model.strength_factor;
        let law = Coulomb { tan_phi: law.tan_phi / f, cohesion: law.cohesion / f };
        let pressure = p[0];
        let stress = [*txx - pressure, *tyy - pressure, *txy, -*txx - *tyy - pressure];
        let s = weak_plane::hold(stress, model.particles.joint_normal[i], law);
        if s != stress {
            let mean = -(s[0] + s[1] + s[3]) / 3.0;
            apply_return([mean, s[0] + mean, s[1] + mean, s[2]], p, txx, tyy, txy, p_shift);
        }
    } else if let Some(held) = held_strength(model, i) {
        // Broken rock under `fracture.damaged: residual` (ξ stays 1).
        let (s, _) = held.return_map(model.particles.bulk[i], model.particles.shear[i], [p[0], *txx, *tyy, *txy]);
        apply_return(s, p, txx, tyy, txy, p_shift);
        return None;
    }
    match model.constitutive {
        Constitutive::Elastic => None,
        Constitutive::MohrCoulomb => {
            let part = &model.particles;
            let (c, phi, psi, st) = reduced(part, i, model.strength_factor);
            let dp = DruckerPrager::matched(c, phi, psi, st);
            let (s, _) = dp.return_map(part.bulk[i], part.shear[i], [p[0], *txx, *tyy, *txy]);
            apply_return(s, p, txx, tyy, txy, p_shift);
            None
        }
        // A nonlocal strength judges the averaged stress once every particle is
        // updated (solver::nonlocal).
        Constitutive::Brittle if model.nonlocal_length.is_some() => None,
        Constitutive::Brittle => brittle_failure(model, i, [*txx - p[0], *tyy - p[0], *txy, -*txx - *tyy - p[0]]),
    }
}

/// The returned state s = (p, τxx, τyy, τxy) replaces the particle's; the pressure's
/// change goes into its shift so the EOS keeps answering from the returned state.
#[inline]
fn apply_return(s: [f64; 4], p: &mut [f64], txx: &mut f64, tyy: &mut f64, txy: &mut f64, p_shift: &mut f64) {
    if s != [p[0], *txx, *tyy, *txy] {
        *p_shift += s[0] - p[0];
        p[0] = s[0];
        *txx = s[1];
        *tyy = s[2];
        *txy = s[3];
    }
}

/// The strength broken rock holds under `fracture.damaged: residual` (physics::fracture,
/// "What a damaged particle keeps"): ξ = 1 and Drucker–Prager matched to c = 0, φ_r
/// (reduced by the strength-reduction factor), ψ = 0, no tension. `None` for any other
/// particle.
#[inline]
pub fn held_strength(model: &Model, i: usize) -> Option<DruckerPrager> {
    let p = &model.particles;
    if !p.is_broken(i) || !model.fracture.is_some_and(|f| f.keeps_residual_strength()) {
        return None;
    }
    let tan_phi = model.joints.as_ref().map_or(p.friction[i].tan(), |j| j.residual.tan_phi);
    let f = model.strength_factor;
    Some(DruckerPrager::matched(0.0, (tan_phi / f).atan(), 0.0, 0.0))
}

/// Eq. 8–9 for particle i's (reduced) strength on `stress` (its own, or averaged).
#[inline]
pub fn brittle_failure(model: &Model, i: usize, stress: [f64; 4]) -> Option<Failure> {
    fracture::criterion(stress, &brittle_strength(model, i))
}

/// Particle i's strength in Eq. 8–9 under the model's strength-reduction factor.
#[inline]
pub fn brittle_strength(model: &Model, i: usize) -> Strength {
    let (c, phi, _, st) = reduced(&model.particles, i, model.strength_factor);
    Strength { tensile: st, cohesion: c, friction: phi }
}

/// Marks particle i as failed: ξ = 0 and no deviator (Eq. 6), or, under `fracture.damaged:
/// residual`, ξ = 1 and its stress returned to the residual surface.
pub fn mark_failed(model: &mut Model, i: usize, failure: Failure, time: f64, factor: f64) {
    model.particles.state[i] = match failure {
        Failure::Tensile => State::Tensile,
        Failure::Shear => State::Shear,
    };
    let residual = held_strength(model, i);
    let p = &mut model.particles;
    p.failed_at[i] = time;
    p.failed_at_factor[i] = factor;
    if let Some(dp) = residual {
        let (s, _) = dp.return_map(p.bulk[i], p.shear[i], [p.p[i], p.txx[i], p.tyy[i], p.txy[i]]);
        let pressure = std::slice::from_mut(&mut p.p[i]);
        apply_return(s, pressure, &mut p.txx[i], &mut p.tyy[i], &mut p.txy[i], &mut p.p_shift[i]);
        return;
    }
    p.xi[i] = 0.0;
    p.txx[i] = 0.0;
    p.tyy[i] = 0.0;
    p.txy[i] = 0.0;
    if p.p[i] < 0.0 {
        p.p_shift[i] -= p.p[i];
        p.p[i] = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fracture::{Coupling, DamagedContact, FractureCoupling};
    use crate::physics::joint_contact::{Coulomb, JointContact};
    use crate::physics::walls;

    fn brittle_model(damaged: DamagedContact) -> (Model, usize) {
        let study = crate::run::bench::plate_study(400);
        let mut m = crate::scene::build(&study, 1).unwrap().model;
        m.constitutive = Constitutive::Brittle;
        m.fracture = Some(FractureCoupling { coupling: Coupling::Pairwise, damaged });
        m.joints = Some(JointContact::new(Coulomb::new(30.0, 0.0), Coulomb::new(35.0, 0.0)));
        let i = (0..m.particles.len()).find(|&i| walls::integrates_stress(&m.particles, i)).unwrap();
        (m, i)
    }

    fn load(m: &mut Model, i: usize, state: [f64; 4]) {
        let p = &mut m.particles;
        [p.p[i], p.txx[i], p.tyy[i], p.txy[i]] = state;
        p.p_shift[i] = 0.0;
    }

    fn state(m: &Model, i: usize) -> [f64; 4] {
        let p = &m.particles;
        [p.p[i], p.txx[i], p.tyy[i], p.txy[i]]
    }

    /// `residual`: a particle that fails in shear under pressure p keeps ξ = 1 and the
    /// shear its pressure holds by friction, τ = p sin φ_r (c = 0, Mohr–Coulomb in plane
    /// strain: `DruckerPrager::matched` with ψ = 0, α = sin φ_r/3); the `contact` mode
    /// zeroes it (Eq. 6). Under strength reduction F the friction is tan φ_r/F.
    #[test]
    fn broken_rock_keeps_the_shear_its_friction_holds() {
        let (p0, shear) = (1.0e6, 2.0e6);
        let (mut m, i) = brittle_model(DamagedContact::Residual);
        load(&mut m, i, [p0, 0.0, 0.0, shear]);
        mark_failed(&mut m, i, Failure::Shear, 0.0, 1.0);
        assert_eq!((m.particles.xi[i], m.particles.state[i]), (1.0, State::Shear));
        let kept = 35f64.to_radians().sin() * p0;
        let s = state(&m, i);
        assert!((s[0] - p0).abs() < 1e-6 && (s[3] - kept).abs() < 1e-6 * kept, "{s:?} vs τ = {kept:.4e}");
        // The next steps hold it there: a larger trial shear returns to the same surface.
        let (mut p, mut txx, mut tyy, mut txy, mut shift) = ([p0], 0.0, 0.0, 3.0 * shear, 0.0);
        assert_eq!(correct(&m, i, &mut p, &mut txx, &mut tyy, &mut txy, &mut shift, 1.0), None);
        assert!((txy - kept).abs() < 1e-6 * kept, "{txy:.4e}");
        // Strength reduction F = 2: tan φ_r / 2.
        m.strength_factor = 2.0;
        let (mut p, mut txx, mut tyy, mut txy, mut shift) = ([p0], 0.0, 0.0, shear, 0.0);
        correct(&m, i, &mut p, &mut txx, &mut tyy, &mut txy, &mut shift, 1.0);
        let reduced = (35f64.to_radians().tan() / 2.0).atan().sin() * p0;
        assert!((txy - reduced).abs() < 1e-6 * reduced && reduced < 0.6 * kept, "{txy:.4e} vs {reduced:.4e}");

        let (mut c, j) = brittle_model(DamagedContact::Contact);
        load(&mut c, j, [p0, 0.0, 0.0, shear]);
        mark_failed(&mut c, j, Failure::Shear, 0.0, 1.0);
        assert_eq!((c.particles.xi[j], state(&c, j)), (0.0, [p0, 0.0, 0.0, 0.0]));
    }

    /// `fissures.band: joint`: a fissure-band particle (ξ = 1) is rock with the fissure
    /// as its weak plane (physics::weak_plane), under either `fracture.damaged`, in a
    /// Mohr–Coulomb rock as in a brittle one: under pressure p0 and shear τxy on a
    /// horizontal joint, |τxy| is capped at c_j + p0·tan φ_j (φ_j = 30°, not broken
    /// rock's 35°); the same shear on a 45° joint is a normal stress difference on that
    /// plane's axes, and holds.
    #[test]
    fn fissure_band_holds_the_joint_strength_on_its_plane() {
        let (p0, shear) = (1.0e6, 4.0e6);
        for (damaged, constitutive) in [
            (DamagedContact::Residual, Constitutive::Brittle),
            (DamagedContact::Contact, Constitutive::Brittle),
            (DamagedContact::Contact, Constitutive::MohrCoulomb),
        ] {
            let (mut m, i) = brittle_model(damaged);
            m.constitutive = constitutive;
            m.particles.state[i] = State::Fissure;
            for c_j in [0.0, 2.0e5] {
                m.fissure_band = Some(Coulomb::new(30.0, c_j));
                m.particles.joint_normal[i] = [0.0, 1.0];
                let (mut p, mut txx, mut tyy, mut txy, mut shift) = ([p0], 0.0, 0.0, shear, 0.0);
                assert_eq!(correct(&m, i, &mut p, &mut txx, &mut tyy, &mut txy, &mut shift, 1.0), None);
                let cap = c_j + p0 * 30f64.to_radians().tan();
                assert!((txy - cap).abs() < 1e-6 * cap, "{damaged:?} {c_j}: {txy:.4e} vs {cap:.4e}");
                assert!((p[0] - p0).abs() < 1e-6 && txx.abs() < 1e-6 && tyy.abs() < 1e-6);
                assert_eq!(m.particles.state[i], State::Fissure);
                // On a 45° joint the pure shear τxy is normal stress: σ_n = −p0 ± τxy.
                let h = std::f64::consts::FRAC_1_SQRT_2;
                m.particles.joint_normal[i] = [-h, h];
                let (mut p, mut txx, mut tyy, mut txy) = ([p0], 0.0, 0.0, 0.5 * p0);
                correct(&m, i, &mut p, &mut txx, &mut tyy, &mut txy, &mut shift, 1.0);
                assert_eq!((p[0], txx, tyy, txy), (p0, 0.0, 0.0, 0.5 * p0));
            }
        }
    }

    /// The residual strength is named in the run's `active_effects`, and only under
    /// `residual`.
    #[test]
    fn residual_strength_is_a_named_effect() {
        let name = "residual_strength_mohr_coulomb".to_string();
        let (m, _) = brittle_model(DamagedContact::Residual);
        assert!(crate::solver::Effects::of(&m).names(&m).contains(&name));
        let (c, _) = brittle_model(DamagedContact::Contact);
        assert!(!crate::solver::Effects::of(&c).names(&c).contains(&name));
    }

    /// Broken rock never pulls: a residual particle in tension returns to zero stress,
    /// the pressure's change kept in its shift.
    #[test]
    fn broken_rock_carries_no_tension() {
        let (mut m, i) = brittle_model(DamagedContact::Residual);
        load(&mut m, i, [-2.0e5, 1.0e5, -1.0e5, 5.0e4]);
        mark_failed(&mut m, i, Failure::Tensile, 0.0, 1.0);
        assert_eq!(state(&m, i), [0.0, 0.0, 0.0, 0.0]);
        assert_eq!(m.particles.p_shift[i], 2.0e5);
        assert_eq!(m.particles.state[i], State::Tensile);
    }
}
