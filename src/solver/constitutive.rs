//! The per-particle state update after the elastic rates: the material's correction
//! (plastic return, fracture check) and the damaged-particle rules.

use super::Model;
use crate::physics::fracture::{self, Failure, Strength};
use crate::physics::plasticity::DruckerPrager;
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
    if factor == 1.0 {
        return (p.cohesion[i], p.friction[i], p.dilation[i], p.tensile[i]);
    }
    let phi = (p.friction[i].tan() / factor).atan();
    (p.cohesion[i] / factor, phi, p.dilation[i].min(phi), p.tensile[i] / factor)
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
    match model.constitutive {
        Constitutive::Elastic => None,
        Constitutive::MohrCoulomb => {
            let part = &model.particles;
            let (c, phi, psi, st) = reduced(part, i, model.strength_factor);
            let dp = DruckerPrager::matched(c, phi, psi, st);
            let (s, dl) = dp.return_map(part.bulk[i], part.shear[i], [p[0], *txx, *tyy, *txy]);
            if dl > 0.0 || s[0] != p[0] {
                *p_shift += s[0] - p[0];
                p[0] = s[0];
                *txx = s[1];
                *tyy = s[2];
                *txy = s[3];
            }
            None
        }
        // A nonlocal strength judges the averaged stress once every particle is
        // updated (solver::nonlocal).
        Constitutive::Brittle if model.nonlocal_length.is_some() => None,
        Constitutive::Brittle => brittle_failure(model, i, [*txx - p[0], *tyy - p[0], *txy, -*txx - *tyy - p[0]]),
    }
}

/// Eq. 8–9 for particle i's (reduced) strength on `stress` (its own, or averaged).
#[inline]
pub fn brittle_failure(model: &Model, i: usize, stress: [f64; 4]) -> Option<Failure> {
    let (c, phi, _, st) = reduced(&model.particles, i, model.strength_factor);
    fracture::criterion(stress, &Strength { tensile: st, cohesion: c, friction: phi })
}

/// Marks particle i as failed.
pub fn mark_failed(p: &mut Particles, i: usize, failure: Failure, time: f64, factor: f64) {
    p.xi[i] = 0.0;
    p.state[i] = match failure {
        Failure::Tensile => State::Tensile,
        Failure::Shear => State::Shear,
    };
    p.failed_at[i] = time;
    p.failed_at_factor[i] = factor;
    p.txx[i] = 0.0;
    p.tyy[i] = 0.0;
    p.txy[i] = 0.0;
    if p.p[i] < 0.0 {
        p.p_shift[i] -= p.p[i];
        p.p[i] = 0.0;
    }
}
