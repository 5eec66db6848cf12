//! Coulomb joint contact: fissure faces and broken rock keep their friction.
//!
//! Which pairs: every *contact* pair of two solid particles (`fracture.damaged:
//! contact`): pairs whose segment crosses a fissure (`solver/cuts.rs`), pairs with a
//! particle that has failed (Eq. 8–9) and, under `fissures.band: void`, pairs with a
//! particle of a fissure band (ξ = 0 from the start, Sec. 2.5.2; by default the band is
//! rock with a weak plane, physics::weak_plane, and its uncut pairs are intact). Pairs with walls keep the plain compressive
//! contact (walls stay frictionless).
//!
//! ## The law (per pair, forces per unit thickness)
//! With the pair's unit normal n (oriented from j to i, r_ij·n ≥ 0), tangent
//! t = (−n_y, n_x), F_ij the force on i:
//!
//! * normal: F_n = m_i m_j (p_i⁺/ρ_i² + p_j⁺/ρ_j² + Π_n) |f(r)| (r_ij·n) + F_n^s, along n,
//!   never pulling: the existing compressive SPH contact (the pressure part of Eq. 7,
//!   p⁺ = max(p, 0)) *projected on the joint normal*, Π_n Monaghan's viscosity on the
//!   normal relative velocity only (so sliding is not viscously braked), and F_n^s an
//!   incremental **normal spring** on the closure of a fissure's faces (pairs a fissure
//!   cuts; broken rock's central contacts interlock with it and keep F_n^s = 0),
//!   F_n^s ← F_n^s − k_n A_ij
//!   (v_i − v_j)·n dt with k_n = 3 M/h (M = K + 4G/3, the P-wave modulus), held at or
//!   above minus the pressure part (an opening pair's spring remembers no more than
//!   what undoes its pressure). **Why the spring**: pairs across a joint do not enter
//!   the continuity equation (ξ: they are not intact), so without it nothing in the
//!   normal force depends on how far the joint has closed: a block sank slowly into
//!   its joint, half its weight carried by Π_n, and that fluctuating half in the
//!   Coulomb cap let a block at 63% of its friction creep at ~0.003 dx per 1000 steps
//!   for ever (the planar wedge failed at 81% of its limit-equilibrium strength). With
//!   it the block stops (< 1e-8 dx per 1000 steps, `tests/all/joints.rs`). Softer
//!   springs let a sliding block ride up on its pairs' vibrations and feel too much
//!   friction (measured on the block sliding at 17° to the lattice, its ξ = 0 band
//!   with the spring too: k_n = G/h −11%, M/h −7.5%, 2 M/h −5.9%, 3 M/h −4.8% in
//!   acceleration; −1.7% with the spring on the cut pairs only); stiffer ones need a shorter
//!   step: with the spring the Courant number is at most `MAX_CFL`.
//! * tangential: an incremental spring with a Coulomb cap (the Itasca smooth-joint
//!   model; Cundall & Strack 1979), F_s ← clamp(F_s − k_s (v_i − v_j)·t dt, ±F_max),
//!   F_max = (c A_ij + F_n tan φ) / F_SR, with the pair's contact area
//!   A_ij = m_i m_j (1/ρ_i² + 1/ρ_j²) |f(r)| (r_ij·n). For a uniform pressure p the
//!   normal forces of the pairs crossing a plane sum to p·L exactly when the areas sum
//!   to L (the kernel's normalisation), so Σ A_ij over a joint is its length and Σ F_max
//!   = c L + N tan φ: the joint's Coulomb strength, whatever its angle to the lattice.
//!   F_SR is the strength-reduction factor (c and tan φ are divided by it). While the
//!   material limits are off (the elastic geostatic state) there is no cap: the joint
//!   sticks as the rock around it does not yield (`StepInputs::strength_factor`).
//!   The applied tangential force adds a critical shear dashpot of the pair,
//!   2√(k_s m_ij)·(v_i − v_j)·t (m_ij the reduced mass), within the same cap (Cundall &
//!   Strack's contact damping): without it the particles' vibration reverses the
//!   relative sliding of single pairs back and forth and a sliding block feels ~25% less
//!   friction than its joint has (measured, viscosity off).
//! * shear stiffness per unit area κ = G_ij / h (G_ij the pair's mean shear modulus,
//!   h the smoothing length), k_s = κ A_ij: a sticking joint is as compliant as a rock
//!   layer one smoothing length thick. Summed over a particle's contacts the stiffness
//!   is ≈ 2.5 G (per unit thickness), so ω dt ≈ 0.5 c_s/c_p at the Courant step: the
//!   existing time-step bound covers it (tested on a stiff, sticking joint).
//!
//! Why this formulation: a static block needs a *spring-like* tangential force (a
//! velocity-based friction lets it creep at any slope), and the spring's history is a
//! single scalar per pair in 2D. Wang & Chan (2014)'s penalty contact needs a normal
//! stiffness on top of the SPH pressure, which already resists interpenetration; the
//! velocity projection of Bardenhagen et al. (2000) has no stiffness parameter but needs
//! Gauss–Seidel sweeps over a particle's many contacts, which breaks the gather
//! structure (and with it bit-identical results for any thread count).
//!
//! ## The normal
//! A pair cut by a fissure uses the fissure's normal (not e_ij: seen through the pair
//! directions, an inclined joint on a square lattice interlocks and shows friction that
//! is not there). Every other contact pair (inside a fissure band, or with a broken
//! particle) uses its own direction e_ij: broken rock is treated as a granular aggregate
//! with central contacts, as in DEM, so its apparent friction is that of the aggregate
//! (interlocking included), at least φ_r.
//!
//! ## Which strength
//! A pair cut by a fissure, or with a fissure-band particle and no broken one: the
//! joint's `fissures.friction_angle`, `fissures.cohesion`. A pair with a particle broken
//! by fracture: `fracture.residual_friction_angle`, no cohesion.
//!
//! ## Conservation and determinism
//! Every quantity of a pair is computed with commutative operations from symmetric
//! inputs, so the stored (i, j) and (j, i) entries evolve bit-identically and their
//! forces are exactly opposite: momentum is conserved to round-off. The shear history is
//! stored per stored pair, parallel to the Verlet list, and carried over a rebuild by
//! (i, j) (both lists are sorted per particle); a pair that leaves the kernel support
//! or stops being a contact pair forgets its history.

use super::viscosity::MonaghanViscosity;
use crate::random::fissures::{Fissure, segment_crosses};
use crate::sph::{Kernel, NeighbourList, Particles, State};
use rayon::prelude::*;

/// The joint's normal stiffness per unit area, in P-wave moduli per smoothing length:
/// k_n = 3 M / h (README, Joints: softer springs let a sliding block ride up on its
/// pairs' vibrations and feel too much friction).
pub const NORMAL_STIFFNESS: f64 = 3.0;

/// The largest Courant number of a model with joint contact: the normal spring's
/// bound (the stiffest case, a joint whose band is ξ = 0 particles hit at 1 m/s, is
/// stable at 0.3 and not at 0.4; 0.25 is the default `numerics.cfl`).
pub const MAX_CFL: f64 = 0.25;

/// A pair not cut by any fissure.
pub const NO_FISSURE: u32 = u32::MAX;

/// Coulomb strength of one kind of contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coulomb {
    pub tan_phi: f64,
    /// Cohesion c (Pa).
    pub cohesion: f64,
}

impl Coulomb {
    /// From a friction angle in degrees and a cohesion in Pa.
    pub fn new(friction_deg: f64, cohesion: f64) -> Coulomb {
        Coulomb { tan_phi: friction_deg.to_radians().tan(), cohesion }
    }
}

/// The joint contact of a model: its laws and its per-pair state.
#[derive(Debug, Clone)]
pub struct JointContact {
    /// Fissure faces (and the fissure band).
    pub joint: Coulomb,
    /// Broken rock (residual friction, no cohesion).
    pub residual: Coulomb,
    pub state: JointState,
    /// The buffers the next `update_shear` writes the new histories into.
    spare_shear: Vec<f64>,
    spare_normal: Vec<f64>,
    /// Set by `rest`, cleared by `update_shear`: the history is all zero and stays so
    /// (a rebuild carries zeros over, scaling keeps them), so `rest` need not refill it.
    at_rest: bool,
}

/// Per stored pair of the Verlet list: the shear force and the cutting fissure.
#[derive(Debug, Clone, Default)]
pub struct JointState {
    /// Shear spring force (N/m) along the pair's tangent t_ij: the history.
    pub shear: Vec<f64>,
    /// Normal spring force (N/m, ≥ 0) along n_ij: the joint's closure since the pair
    /// became a contact, the history.
    pub normal: Vec<f64>,
    /// The tangential force applied this step (spring plus dashpot, capped).
    pub force: Vec<f64>,
    /// Index of the first fissure (in fissure order) the pair's reference segment
    /// crosses, or `NO_FISSURE`.
    pub fissure: Vec<u32>,
    /// The list `shear` is indexed by (a copy, taken at each rebuild).
    offsets: Vec<usize>,
    indices: Vec<u32>,
}

impl JointState {
    /// Follows the Verlet list `nl` after a (re)build: carries each pair's shear over by
    /// (i, j), zero for new pairs, and finds the cutting fissure of every pair.
    pub fn follow(&mut self, nl: &NeighbourList, p: &Particles, near: &[Vec<u32>], fissures: &[Fissure]) {
        let (old_off, old_idx, old_shear, old_normal) = (&self.offsets, &self.indices, &self.shear, &self.normal);
        let rows: Vec<(Vec<[f64; 2]>, Vec<u32>)> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let new = nl.of(i);
                let old: &[u32] = if old_off.len() == p.len() + 1 { &old_idx[old_off[i]..old_off[i + 1]] } else { &[] };
                let base = if old.is_empty() { 0 } else { old_off[i] };
                let mut history = Vec::with_capacity(new.len());
                let mut a = 0;
                for &j in new {
                    while a < old.len() && old[a] < j {
                        a += 1;
                    }
                    let kept = a < old.len() && old[a] == j;
                    history.push(if kept { [old_shear[base + a], old_normal[base + a]] } else { [0.0; 2] });
                }
                let a = (p.x_ref[i], p.y_ref[i]);
                let cut = new
                    .iter()
                    .map(|&j| {
                        let b = (p.x_ref[j as usize], p.y_ref[j as usize]);
                        let near_i = near.get(i).map(Vec::as_slice).unwrap_or(&[]);
                        near_i
                            .iter()
                            .copied()
                            .find(|&k| segment_crosses(&fissures[k as usize], a, b))
                            .unwrap_or(NO_FISSURE)
                    })
                    .collect();
                (history, cut)
            })
            .collect();
        self.shear = rows.iter().flat_map(|r| r.0.iter().map(|h| h[0])).collect();
        self.normal = rows.iter().flat_map(|r| r.0.iter().map(|h| h[1])).collect();
        self.force.clear();
        self.fissure = rows.iter().flat_map(|r| r.1.iter().copied()).collect();
        self.offsets = nl.offsets.clone();
        self.indices = nl.indices.clone();
    }
}

/// The geometry of one contact pair.
#[derive(Debug, Clone, Copy)]
pub struct PairFrame {
    /// Normal, oriented from j to i.
    pub n: [f64; 2],
    pub t: [f64; 2],
    /// |f(r)|·(r_ij·n) ≥ 0, with ∇_iW = f(r) r_ij.
    pub weight: f64,
    /// Contact area A_ij (m per unit thickness).
    pub area: f64,
}

impl JointContact {
    /// Fissure faces of strength `joint`, broken rock of `residual`; no history yet.
    pub fn new(joint: Coulomb, residual: Coulomb) -> JointContact {
        JointContact {
            joint,
            residual,
            state: JointState::default(),
            spare_shear: Vec::new(),
            spare_normal: Vec::new(),
            at_rest: false,
        }
    }

    /// The frame of the `k`-th stored pair (i, j) at separation r_ij = (dx, dy), |r| = r,
    /// kernel gradient factor `f`.
    #[inline]
    #[allow(clippy::too_many_arguments)] // a pair's indices and geometry, as pass B has them
    pub fn frame(
        &self,
        fissures: &[Fissure],
        p: &Particles,
        k: usize,
        i: usize,
        j: usize,
        rij: [f64; 3],
        f: f64,
    ) -> PairFrame {
        let [dx, dy, r] = rij;
        let cut = self.state.fissure.get(k).copied().unwrap_or(NO_FISSURE);
        let (n, rn) = if cut != NO_FISSURE {
            let n0 = fissures[cut as usize].normal();
            let d = dx * n0[0] + dy * n0[1];
            if d < 0.0 { ([-n0[0], -n0[1]], -d) } else { (n0, d) }
        } else {
            ([dx / r, dy / r], r)
        };
        let weight = f.abs() * rn;
        let area = p.mass[i] * p.mass[j] * (1.0 / (p.rho[i] * p.rho[i]) + 1.0 / (p.rho[j] * p.rho[j])) * weight;
        PairFrame { n, t: [-n[1], n[0]], weight, area }
    }

    /// The Coulomb strength of pair (i, j): residual if either particle broke by fracture.
    #[inline]
    pub fn law(&self, p: &Particles, k: usize, i: usize, j: usize) -> Coulomb {
        let cut = self.state.fissure.get(k).is_some_and(|&c| c != NO_FISSURE);
        let broken = |s: State| matches!(s, State::Tensile | State::Shear);
        if !cut && (broken(p.state[i]) || broken(p.state[j])) { self.residual } else { self.joint }
    }

    /// The normal terms of a pair per m_i m_j |f| (r·n): the compressive pressures
    /// p_i⁺/ρ_i² + p_j⁺/ρ_j², and Monaghan's viscosity Π_n on the normal relative
    /// velocity (`sound_speed` per particle, empty without viscosity).
    #[inline]
    pub fn normal_terms(
        p: &Particles,
        viscosity: Option<&MonaghanViscosity>,
        h: f64,
        sound_speed: &[f64],
        frame: &PairFrame,
        (i, j): (usize, usize),
        rij: [f64; 3],
    ) -> NormalTerms {
        let pressure = p.p[i].max(0.0) / (p.rho[i] * p.rho[i]) + p.p[j].max(0.0) / (p.rho[j] * p.rho[j]);
        let viscous = viscosity.map_or(0.0, |v| {
            let vn = (p.vx[i] - p.vx[j]) * frame.n[0] + (p.vy[i] - p.vy[j]) * frame.n[1];
            let rn = rij[0] * frame.n[0] + rij[1] * frame.n[1];
            let r2 = rij[2] * rij[2];
            v.pi(h, vn * rn, r2, 0.5 * (sound_speed[i] + sound_speed[j]), 0.5 * (p.rho[i] + p.rho[j]))
        });
        NormalTerms { pressure, viscous }
    }

    /// The normal force on i of contact pair k = (i, j): m_i m_j (p_i⁺/ρ_i² + p_j⁺/ρ_j² +
    /// Π_n)|f|(r·n) plus the normal spring, never pulling.
    #[inline]
    fn normal_force(p: &Particles, frame: &PairFrame, (i, j): (usize, usize), terms: NormalTerms, spring: f64) -> f64 {
        let per_term = p.mass[i] * p.mass[j] * frame.weight;
        (per_term * (terms.pressure + terms.viscous) + spring).max(0.0)
    }

    /// The acceleration of i from contact pair k = (i, j): F_n n + F_s t over m_i.
    #[inline]
    pub fn acceleration(
        &self,
        p: &Particles,
        frame: &PairFrame,
        k: usize,
        (i, j): (usize, usize),
        terms: NormalTerms,
    ) -> [f64; 2] {
        let spring = self.state.normal.get(k).copied().unwrap_or(0.0);
        let an = Self::normal_force(p, frame, (i, j), terms, spring) / p.mass[i];
        let at = self.state.force.get(k).copied().unwrap_or(0.0) / p.mass[i];
        [an * frame.n[0] + at * frame.t[0], an * frame.n[1] + at * frame.t[1]]
    }

    /// A contact pair's step dt, (shear spring, normal spring, applied tangential force):
    /// the normal spring follows the closure, F_n^s ← max(F_n^s − k_n A (v_i − v_j)·n dt,
    /// −pressure part); the shear spring its increment, then the Coulomb cap
    /// (c A + F_n tan φ)/F_SR with F_n the whole normal force (its viscous part
    /// included: left out, a sliding block felt 12% too little friction); the applied
    /// force adds the shear dashpot within the same cap. `strength_factor` `None`: the
    /// joint sticks (no cap), as in the elastic geostatic state (`StepInputs::strength_factor`).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn updated_springs(
        &self,
        p: &Particles,
        frame: &PairFrame,
        k: usize,
        (i, j): (usize, usize),
        terms: NormalTerms,
        h: f64,
        dt: f64,
        strength_factor: Option<f64>,
    ) -> [f64; 3] {
        let law = self.law(p, k, i, j);
        let dv = [p.vx[i] - p.vx[j], p.vy[i] - p.vy[j]];
        let (vn, vt) = (dv[0] * frame.n[0] + dv[1] * frame.n[1], dv[0] * frame.t[0] + dv[1] * frame.t[1]);
        let shear_modulus = 0.5 * (p.shear[i] + p.shear[j]);
        let p_wave_modulus = 0.5 * (p.bulk[i] + p.bulk[j]) + 4.0 / 3.0 * shear_modulus;
        let old_normal = self.state.normal.get(k).copied().unwrap_or(0.0);
        let pressure_force = p.mass[i] * p.mass[j] * frame.weight * terms.pressure;
        // Only a fissure's faces have the normal spring: broken rock's central contacts
        // on the lattice would interlock with it (the simple slope with `damaged:
        // contact` stood to F = 9.75 with 745 of 762 particles broken).
        let cut = self.state.fissure.get(k).is_some_and(|&c| c != NO_FISSURE);
        let normal = if cut {
            (old_normal - NORMAL_STIFFNESS * p_wave_modulus / h * frame.area * vn * dt).max(-pressure_force)
        } else {
            0.0
        };
        let total = Self::normal_force(p, frame, (i, j), terms, normal);
        // An opening pair (no normal force) carries no shear.
        let cap =
            strength_factor.map_or(f64::INFINITY, |f| ((law.cohesion * frame.area + total * law.tan_phi) / f).max(0.0));
        let stiffness = shear_modulus / h * frame.area;
        let old = self.state.shear.get(k).copied().unwrap_or(0.0);
        let spring = (old - stiffness * vt * dt).clamp(-cap, cap);
        // Critical shear dashpot of the pair (reduced mass m_i m_j/(m_i + m_j)).
        let dashpot = 2.0 * (stiffness * p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])).sqrt();
        [spring, normal, (spring - dashpot * vt).clamp(-cap, cap)]
    }
}

/// A contact pair's normal terms per m_i m_j |f| (r·n) (`JointContact::normal_terms`).
#[derive(Debug, Clone, Copy)]
pub struct NormalTerms {
    /// p_i⁺/ρ_i² + p_j⁺/ρ_j².
    pub pressure: f64,
    /// Π_n ≥ 0.
    pub viscous: f64,
}

/// What the shear update reads besides the particles.
pub struct StepInputs<'a> {
    pub fissures: &'a [Fissure],
    pub kernel: Kernel,
    pub viscosity: Option<&'a MonaghanViscosity>,
    pub sound_speed: &'a [f64],
    pub dt: f64,
    /// The strength-reduction factor F_SR the Coulomb cap is divided by; `None` while the
    /// material limits are off (the elastic geostatic state): the joint then sticks like
    /// the rock around it, so that a block the joint cuts out is not already sliding in
    /// the state every level is measured against, and sudden gravity's dynamic overshoot
    /// slips no joint (a block on a cohesionless joint steeper than φ_j slid 2.6 m while
    /// the geostatic state formed, and every level then took that slide for elastic).
    pub strength_factor: Option<f64>,
}

/// New shear forces of every stored pair: `contact(k, i, j)` says whether the pair is a
/// solid–solid contact pair; others (and pairs beyond the support) get 0.
pub fn update_shear(
    jc: &mut JointContact,
    p: &Particles,
    nl: &NeighbourList,
    s: &StepInputs,
    contact: impl Fn(usize, usize, usize) -> bool + Sync,
) {
    let kernel = s.kernel;
    let support2 = kernel.support() * kernel.support();
    // The new values go to spare buffers (the step reads the old history), one
    // disjoint row per particle, so the parallel gather allocates nothing per step.
    let mut shear = std::mem::take(&mut jc.spare_shear);
    let mut normal = std::mem::take(&mut jc.spare_normal);
    let mut force = std::mem::take(&mut jc.state.force);
    for buf in [&mut shear, &mut normal, &mut force] {
        buf.resize(nl.indices.len(), 0.0);
    }
    let this = &*jc;
    let rows = rows_mut(&mut shear, &nl.offsets)
        .into_par_iter()
        .zip(rows_mut(&mut normal, &nl.offsets))
        .zip(rows_mut(&mut force, &nl.offsets));
    rows.enumerate().for_each(|(i, ((shear_row, normal_row), force_row))| {
        let first = nl.offsets[i];
        for (a, force_k) in force_row.iter_mut().enumerate() {
            let k = first + a;
            let j = nl.indices[k] as usize;
            let (dx, dy) = (p.x[i] - p.x[j], p.y[i] - p.y[j]);
            let r2 = dx * dx + dy * dy;
            [shear_row[a], normal_row[a], *force_k] = if r2 >= support2 || r2 == 0.0 || !contact(k, i, j) {
                [0.0; 3]
            } else {
                let r = r2.sqrt();
                let frame = this.frame(s.fissures, p, k, i, j, [dx, dy, r], kernel.grad_factor(r));
                let terms =
                    JointContact::normal_terms(p, s.viscosity, kernel.h, s.sound_speed, &frame, (i, j), [dx, dy, r]);
                this.updated_springs(p, &frame, k, (i, j), terms, kernel.h, s.dt, s.strength_factor)
            };
        }
    });
    jc.spare_shear = std::mem::replace(&mut jc.state.shear, shear);
    jc.spare_normal = std::mem::replace(&mut jc.state.normal, normal);
    jc.state.force = force;
    jc.at_rest = false;
}

impl JointContact {
    /// Scales every pair's shear and normal history by r (a level's scaled start,
    /// `stability::start`); the applied forces follow at the next `update_shear`.
    pub fn scale_history(&mut self, r: f64) {
        self.state.shear.iter_mut().chain(self.state.normal.iter_mut()).for_each(|s| *s *= r);
    }
}

/// No pair is a contact pair (no fissure cuts a pair, no particle is broken): every
/// history is zero, as `update_shear` would find, without visiting the pairs (and,
/// when it was already at rest, without touching them: an intact brittle run's steps).
pub fn rest(jc: &mut JointContact) {
    if !jc.at_rest {
        jc.state.shear.fill(0.0);
        jc.state.normal.fill(0.0);
        jc.state.force.clear();
        jc.at_rest = true;
    }
}

/// `buf` split into one row per particle, as the Verlet list's `offsets` split its pairs.
fn rows_mut<'a>(buf: &'a mut [f64], offsets: &[usize]) -> Vec<&'a mut [f64]> {
    let mut rest = buf;
    let mut rows = Vec::with_capacity(offsets.len().saturating_sub(1));
    for w in offsets.windows(2) {
        let (row, tail) = std::mem::take(&mut rest).split_at_mut(w[1] - w[0]);
        rows.push(row);
        rest = tail;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(xs: &[f64]) -> Particles {
        let mut p = Particles::default();
        for &x in xs {
            p.push(None, x, 0.0, 1.0, 1.0, 1.0, 1.0);
        }
        p
    }

    /// A rebuild carries each pair's shear and normal history over by (i, j): pairs that stay keep their
    /// value, a new pair starts at zero, a pair that left is forgotten.
    #[test]
    fn shear_history_follows_the_pairs_over_a_rebuild() {
        let mut p = row(&[0.0, 1.0, 2.5]);
        let nl = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        assert_eq!(nl.of(0), &[1]);
        let mut s = JointState::default();
        s.follow(&nl, &p, &[], &[]);
        // Mark each stored pair (i, j) with 10 i + j (shear) and 100 i + j (normal).
        for i in 0..3 {
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                s.shear[k] = (10 * i) as f64 + nl.indices[k] as f64;
                s.normal[k] = (100 * i) as f64 + nl.indices[k] as f64;
            }
        }
        // Particle 2 moves next to 0 (pair 0–2 appears), 1 moves away from 2.
        p.x = vec![0.0, -1.0, 0.9];
        let nl2 = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        s.follow(&nl2, &p, &[], &[]);
        let value = |i: usize, j: u32| {
            let k = nl2.offsets[i] + nl2.of(i).iter().position(|&n| n == j).unwrap();
            (s.shear[k], s.normal[k])
        };
        assert_eq!((value(0, 1), value(1, 0)), ((1.0, 1.0), (10.0, 100.0)));
        assert_eq!((value(0, 2), value(2, 0)), ((0.0, 0.0), (0.0, 0.0)));
        assert!(nl2.of(1).iter().all(|&j| j != 2));
        assert_eq!(s.fissure, vec![NO_FISSURE; nl2.pairs()]);
    }

    /// The normal spring of a cut pair by hand: closing at 1 m/s for dt = 0.01 s with
    /// k_n = 3 M/h (M = K + 4G/3 = 7/3, h = 1) and A = 4 gives 3·(7/3)·4·0.01 = 0.28;
    /// opening undoes it and stops at minus the pressure part (0 without pressure,
    /// −0.2 with p/ρ² terms of 0.1); an uncut (broken-rock) pair has no spring.
    #[test]
    fn the_normal_spring_resists_closure_and_never_pulls() {
        let mut p = row(&[0.0, 1.0]);
        let fissure = Fissure::from_centre(0.5, 0.0, 4.0, 90.0);
        let nl = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        let mut jc = JointContact::new(Coulomb::new(30.0, 0.0), Coulomb::new(30.0, 0.0));
        jc.state.follow(&nl, &p, &[vec![0u32], vec![0u32]], &[fissure]);
        let frame = jc.frame(&[fissure], &p, 0, 0, 1, [-1.0, 0.0, 1.0], -2.0);
        assert!((frame.n[0] + 1.0).abs() < 1e-12 && frame.n[1].abs() < 1e-12 && (frame.area - 4.0).abs() < 1e-12);
        let none = NormalTerms { pressure: 0.0, viscous: 0.0 };
        (p.vx[0], p.vx[1]) = (0.5, -0.5);
        let [_, closed, _] = jc.updated_springs(&p, &frame, 0, (0, 1), none, 1.0, 0.01, Some(1.0));
        assert!((closed - 0.28).abs() < 1e-12, "{closed}");
        jc.state.normal[0] = closed;
        (p.vx[0], p.vx[1]) = (-0.5, 0.5);
        let [_, open, _] = jc.updated_springs(&p, &frame, 0, (0, 1), none, 1.0, 0.02, Some(1.0));
        assert!(open.abs() < 1e-12, "{open}");
        let pressed = NormalTerms { pressure: 0.1, viscous: 0.0 };
        let [_, open, _] = jc.updated_springs(&p, &frame, 0, (0, 1), pressed, 1.0, 0.02, Some(1.0));
        assert!((open + 0.2).abs() < 1e-12, "{open}");
        jc.state.follow(&nl, &p, &[vec![], vec![]], &[]);
        let uncut = jc.frame(&[], &p, 0, 0, 1, [-1.0, 0.0, 1.0], -2.0);
        (p.vx[0], p.vx[1]) = (0.5, -0.5);
        assert_eq!(jc.updated_springs(&p, &uncut, 0, (0, 1), none, 1.0, 0.01, Some(1.0))[1], 0.0);
    }

    /// A pair cut by a fissure uses the fissure's normal, oriented from j to i, and its
    /// (i, j) and (j, i) frames are exact opposites; an uncut pair uses e_ij.
    #[test]
    fn frames_are_antisymmetric() {
        let mut p = row(&[0.0, 1.0]);
        p.y[1] = -0.3;
        p.y_ref[1] = -0.3;
        let f = Fissure::from_centre(0.5, 0.1, 4.0, 20.0);
        let nl = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        let mut jc = JointContact::new(Coulomb::new(30.0, 0.0), Coulomb::new(30.0, 0.0));
        for cut in [true, false] {
            let fissures = if cut { vec![f] } else { vec![] };
            let near = if cut { vec![vec![0u32], vec![0u32]] } else { vec![vec![], vec![]] };
            jc.state.follow(&nl, &p, &near, &fissures);
            let (dx, dy) = (p.x[0] - p.x[1], p.y[0] - p.y[1]);
            let r = dx.hypot(dy);
            let a = jc.frame(&fissures, &p, 0, 0, 1, [dx, dy, r], -2.0);
            let b = jc.frame(&fissures, &p, 1, 1, 0, [-dx, -dy, r], -2.0);
            assert_eq!((a.n, a.t), ([-b.n[0], -b.n[1]], [-b.t[0], -b.t[1]]));
            assert_eq!((a.weight, a.area), (b.weight, b.area));
            assert!(a.n[0] * dx + a.n[1] * dy >= 0.0);
            let expected = if cut { [-(20f64.to_radians().sin()), 20f64.to_radians().cos()] } else { [dx / r, dy / r] };
            assert!((a.n[0] - expected[0]).abs() < 1e-12 && (a.n[1] - expected[1]).abs() < 1e-12, "{:?}", a.n);
        }
    }
}
