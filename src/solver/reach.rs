//! How far the current state can be scaled before a material limit with a strength of
//! its own is reached: the load factors at which a gravity level has nothing to do.
//!
//! Under gravity F·g every load is proportional to F. Elasticity is linear, and every
//! limit *without* a strength of its own is positively homogeneous in the stress: a
//! cohesionless Coulomb slip (a fissure band's weak plane or a joint with c = 0, broken
//! rock's residual friction), the no-tension contact of damaged particles. So if a
//! state is in equilibrium under F and within those limits, the state scaled by r
//! (displacements and stresses, `stability::start::scale_state`) is in equilibrium under
//! r·F and within them too. What can stop it is a limit with a strength: the rock's
//! cohesion and tensile strength (Eq. 8–9, on the averaged stress under a nonlocal
//! strength), a Mohr–Coulomb particle's yield surface with c > 0 or its tension
//! cut-off, a weak plane or joint with cohesion. Along the ray r·σ each of those is
//! reached at one r (the strength sets are convex and hold σ = 0 inside), found by
//! bisection with the criterion the step uses.
//!
//! `Solver::elastic_reach` is the smallest such r over the body: a gravity level
//! below F·r is the scaled state itself and needs no relaxation (`stability::search`,
//! `analysis.elastic_levels`). It answers 1 (nothing to skip) when the state cannot be
//! scaled: a homogeneous limit not held (the elastic geostatic state before the weak
//! planes act, say), or a joint with cohesion in contact, whose slip this does not
//! follow pair by pair.
//!
//! Not exact in two ways, both small against the search's margin: the moved positions
//! (geometric nonlinearity of the order of the strain) and the averaging volumes m/ρ,
//! which scaling changes by the volumetric strain; and the relaxation tolerance of the
//! state itself.

use super::{Solver, constitutive};
use crate::physics::fracture;
use crate::physics::joint_contact::Coulomb;
use crate::physics::plasticity::DruckerPrager;
use crate::physics::weak_plane;
use crate::solver::constitutive::Constitutive;
use crate::sph::reduce::map_particles;
use crate::sph::{Kind, State};

/// Past this factor a state is taken to reach no limit at all.
pub const MAX_REACH: f64 = 1e3;
/// Halvings of the bracket [r_in, r_out]: 2⁻⁴⁰ of it, far below any margin.
const BISECTIONS: usize = 40;
/// A homogeneous limit holds when it moves the stress by less than this fraction of
/// its magnitude (the state's last return mapping leaves it on the surface to round-off).
const HELD: f64 = 1e-9;

/// The largest r ≥ 1 (to the bisection's resolution) with `within(r)`, given that
/// `within` fails past some r and holds below it; 1 when it fails at r = 1 already;
/// `MAX_REACH` when it holds there.
fn ray(within: impl Fn(f64) -> bool) -> f64 {
    if !within(1.0) {
        return 1.0;
    }
    let (mut r_in, mut r_out) = (1.0, 2.0);
    while within(r_out) {
        if r_out >= MAX_REACH {
            return MAX_REACH;
        }
        (r_in, r_out) = (r_out, (2.0 * r_out).min(MAX_REACH));
    }
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (r_in + r_out);
        if within(mid) { r_in = mid } else { r_out = mid }
    }
    r_in
}

fn scaled(s: [f64; 4], r: f64) -> [f64; 4] {
    s.map(|v| r * v)
}

fn held(before: [f64; 4], after: [f64; 4]) -> bool {
    let size = before.iter().map(|v| v.abs()).fold(0.0, f64::max);
    before.iter().zip(after).all(|(a, b)| (a - b).abs() <= HELD * size)
}

/// Whether a Drucker–Prager surface holds the state (p, τxx, τyy, τxy).
fn dp_holds(dp: &DruckerPrager, state: [f64; 4]) -> bool {
    -state[0] <= dp.tension_cutoff && dp.yield_value(state) <= 0.0
}

/// r for a weak plane `law` on the stress σ (tension positive) with normal `n`.
fn weak_plane_reach(stress: [f64; 4], n: [f64; 2], law: Coulomb) -> f64 {
    if law.cohesion > 0.0 {
        ray(|r| held(scaled(stress, r), weak_plane::hold(scaled(stress, r), n, law)))
    } else if held(stress, weak_plane::hold(stress, n, law)) {
        f64::INFINITY
    } else {
        1.0
    }
}

impl Solver {
    /// The smallest r over the body at which the state scaled by r reaches a limit with
    /// a strength of its own (see the module doc): `f64::INFINITY` when nothing can
    /// (within [`MAX_REACH`]), 1 when the state cannot be scaled.
    pub fn elastic_reach(&self) -> f64 {
        let m = &self.model;
        if m.joints.as_ref().is_some_and(|j| j.joint.cohesion > 0.0) && self.any_cut() {
            return 1.0;
        }
        let p = &m.particles;
        let f = m.strength_factor;
        let averaged = self.nonlocal().map(|n| n.averages(m));
        let per = map_particles(p.len(), |i| {
            if p.kind[i] != Kind::Solid || p.xi[i] == 0.0 {
                // Walls carry no limit; a damaged particle's contact is homogeneous.
                return f64::INFINITY;
            }
            let state = [p.p[i], p.txx[i], p.tyy[i], p.txy[i]];
            let mut reach = f64::INFINITY;
            if let Some(law) = m.fissure_band.filter(|_| p.state[i] == State::Fissure) {
                let law = Coulomb { tan_phi: law.tan_phi / f, cohesion: law.cohesion / f };
                reach = reach.min(weak_plane_reach(p.stress(i), p.joint_normal[i], law));
            }
            if p.is_broken(i) {
                // Broken and holding its residual friction (ξ = 1): cohesionless.
                let held_now = constitutive::held_strength(m, i)
                    .is_none_or(|dp| held(state, dp.return_map(p.bulk[i], p.shear[i], state).0));
                return if held_now { reach } else { 1.0 };
            }
            match m.constitutive {
                Constitutive::Elastic => reach,
                Constitutive::MohrCoulomb => {
                    let (c, phi, psi, st) = constitutive::reduced(p, i, f);
                    let dp = DruckerPrager::matched(c, phi, psi, st);
                    let r = if c > 0.0 || st > 0.0 {
                        ray(|r| dp_holds(&dp, scaled(state, r)))
                    } else if dp_holds(&dp, state) || held(state, dp.return_map(p.bulk[i], p.shear[i], state).0) {
                        f64::INFINITY
                    } else {
                        1.0
                    };
                    reach.min(r)
                }
                Constitutive::Brittle => {
                    // The stress Eq. 8–9 judge: averaged under a nonlocal strength (None
                    // when the particle takes no part in the averages).
                    let Some(stress) = averaged.as_ref().map_or(Some(p.stress(i)), |a| a[i]) else { return reach };
                    let strength = fracture::PreparedStrength::new(constitutive::brittle_strength(m, i));
                    reach.min(ray(|r| strength.criterion(scaled(stress, r)).is_none()))
                }
            }
        });
        per.into_iter().fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ray_finds_where_a_limit_is_first_reached() {
        let r = ray(|r| r * 3.0 < 7.5);
        assert!((r - 2.5).abs() < 1e-9, "{r}");
        assert_eq!(ray(|r| r < 0.5), 1.0);
        assert_eq!(ray(|_| true), MAX_REACH);
    }

    /// A rock particle under uniaxial compression σ reaches Mohr–Coulomb at
    /// σ_c = 2c cos φ/(1 − sin φ) (Eq. 9), so at r = σ_c/|σ|; under uniaxial tension
    /// at r = σt/σ (Eq. 8).
    #[test]
    fn a_brittle_particle_reaches_its_strength_where_eq_8_and_9_say() {
        let strength = fracture::Strength { tensile: 1e6, cohesion: 3e6, friction: 40f64.to_radians() };
        let sigma_c = 2.0 * 3e6 * strength.friction.cos() / (1.0 - strength.friction.sin());
        let compression = [-2e6, 0.0, 0.0, 0.0];
        let r = ray(|r| fracture::criterion(scaled(compression, r), &strength).is_none());
        assert!((r - sigma_c / 2e6).abs() < 1e-6, "{r} against {}", sigma_c / 2e6);
        let tension = [0.25e6, 0.0, 0.0, 0.0];
        let r = ray(|r| fracture::criterion(scaled(tension, r), &strength).is_none());
        assert!((r - 4.0).abs() < 1e-6, "{r}");
    }

    /// A cohesionless weak plane either holds the stress at every scale or at none; with
    /// cohesion c it gives way where τ = c + σ_n tan φ.
    #[test]
    fn a_weak_plane_with_cohesion_is_reached_and_one_without_is_homogeneous() {
        // Plane normal along y: σ_n = σyy, τ = σxy.
        let stress = [-1e6, -1e6, 0.5e6, -1e6];
        let n = [0.0, 1.0];
        let frictional = Coulomb { tan_phi: 0.6, cohesion: 0.0 };
        assert_eq!(weak_plane_reach(stress, n, frictional), f64::INFINITY);
        let slipping = Coulomb { tan_phi: 0.4, cohesion: 0.0 };
        assert_eq!(weak_plane_reach(stress, n, slipping), 1.0);
        // τ = r·0.5e6 against 0.2e6 + r·1e6·0.2: r = 0.2/0.3.
        let cohesive = Coulomb { tan_phi: 0.2, cohesion: 0.2e6 };
        assert_eq!(weak_plane_reach(stress, n, cohesive), 1.0, "already past it at r = 1");
        let stronger = Coulomb { tan_phi: 0.2, cohesion: 0.6e6 };
        let r = weak_plane_reach(stress, n, stronger);
        assert!((r - 0.6 / 0.3).abs() < 1e-6, "{r}");
    }
}
