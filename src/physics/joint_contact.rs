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
//! * normal: F_n = m_i m_j (p_i⁺/ρ_i² + p_j⁺/ρ_j² + Π_n) |f(r)| (r_ij·n), along n: the
//!   existing compressive SPH contact (the pressure part of Eq. 7, p⁺ = max(p, 0)),
//!   *projected on the joint normal*, so it resists interpenetration through the
//!   particles' compression and never pulls. Π_n is Monaghan's viscosity evaluated with
//!   the normal relative velocity only, so sliding is not viscously braked.
//! * tangential: an incremental spring with a Coulomb cap (the Itasca smooth-joint
//!   model; Cundall & Strack 1979), F_s ← clamp(F_s − k_s (v_i − v_j)·t dt, ±F_max),
//!   F_max = (c A_ij + F_n tan φ) / F_SR, with the pair's contact area
//!   A_ij = m_i m_j (1/ρ_i² + 1/ρ_j²) |f(r)| (r_ij·n). For a uniform pressure p the
//!   normal forces of the pairs crossing a plane sum to p·L exactly when the areas sum
//!   to L (the kernel's normalisation), so Σ A_ij over a joint is its length and Σ F_max
//!   = c L + N tan φ: the joint's Coulomb strength, whatever its angle to the lattice.
//!   F_SR is the strength-reduction factor (c and tan φ are divided by it).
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
    /// The buffer the next `update_shear` writes the new history into.
    spare_shear: Vec<f64>,
    /// Set by `rest`, cleared by `update_shear`: the history is all zero and stays so
    /// (a rebuild carries zeros over, scaling keeps them), so `rest` need not refill it.
    at_rest: bool,
}

/// Per stored pair of the Verlet list: the shear force and the cutting fissure.
#[derive(Debug, Clone, Default)]
pub struct JointState {
    /// Shear spring force (N/m) along the pair's tangent t_ij: the history.
    pub shear: Vec<f64>,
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
        let (old_off, old_idx, old_shear) = (&self.offsets, &self.indices, &self.shear);
        let rows: Vec<(Vec<f64>, Vec<u32>)> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let new = nl.of(i);
                let old: &[u32] = if old_off.len() == p.len() + 1 { &old_idx[old_off[i]..old_off[i + 1]] } else { &[] };
                let base = if old.is_empty() { 0 } else { old_off[i] };
                let mut shear = Vec::with_capacity(new.len());
                let mut a = 0;
                for &j in new {
                    while a < old.len() && old[a] < j {
                        a += 1;
                    }
                    shear.push(if a < old.len() && old[a] == j { old_shear[base + a] } else { 0.0 });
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
                (shear, cut)
            })
            .collect();
        self.shear = rows.iter().flat_map(|r| r.0.iter().copied()).collect();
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
        JointContact { joint, residual, state: JointState::default(), spare_shear: Vec::new(), at_rest: false }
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

    /// The normal term p_i⁺/ρ_i² + p_j⁺/ρ_j² + Π_n of a pair: the compressive pressures
    /// and Monaghan's viscosity on the normal relative velocity (`sound_speed` per
    /// particle, empty without viscosity).
    #[inline]
    pub fn normal_term(
        p: &Particles,
        viscosity: Option<&MonaghanViscosity>,
        h: f64,
        sound_speed: &[f64],
        frame: &PairFrame,
        (i, j): (usize, usize),
        rij: [f64; 3],
    ) -> f64 {
        let pressure = p.p[i].max(0.0) / (p.rho[i] * p.rho[i]) + p.p[j].max(0.0) / (p.rho[j] * p.rho[j]);
        let pi = viscosity.map_or(0.0, |v| {
            let vn = (p.vx[i] - p.vx[j]) * frame.n[0] + (p.vy[i] - p.vy[j]) * frame.n[1];
            let rn = rij[0] * frame.n[0] + rij[1] * frame.n[1];
            let r2 = rij[2] * rij[2];
            v.pi(h, vn * rn, r2, 0.5 * (sound_speed[i] + sound_speed[j]), 0.5 * (p.rho[i] + p.rho[j]))
        });
        pressure + pi
    }

    /// The acceleration of i from contact pair k = (i, j): F_n n + F_s t over m_i, with
    /// `normal_term` = p_i⁺/ρ_i² + p_j⁺/ρ_j² + Π_n.
    #[inline]
    pub fn acceleration(
        &self,
        p: &Particles,
        frame: &PairFrame,
        k: usize,
        j: usize,
        i: usize,
        normal_term: f64,
    ) -> [f64; 2] {
        let an = p.mass[j] * normal_term * frame.weight;
        let at = self.state.force.get(k).copied().unwrap_or(0.0) / p.mass[i];
        [an * frame.n[0] + at * frame.t[0], an * frame.n[1] + at * frame.t[1]]
    }

    /// The new shear force of a contact pair after a step dt: the spring increment, then
    /// the Coulomb cap (c A + F_n tan φ)/F_SR, F_n the whole normal force (pressure and
    /// viscous parts, `normal_term`).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn updated_shear(
        &self,
        p: &Particles,
        frame: &PairFrame,
        k: usize,
        i: usize,
        j: usize,
        normal_term: f64,
        h: f64,
        dt: f64,
        strength_factor: f64,
    ) -> (f64, f64) {
        let law = self.law(p, k, i, j);
        let f_n = p.mass[i] * p.mass[j] * normal_term * frame.weight;
        // An opening pair (f_n < 0, the normal viscosity can pull) carries no shear.
        let cap = ((law.cohesion * frame.area + f_n * law.tan_phi) / strength_factor).max(0.0);
        let vt = (p.vx[i] - p.vx[j]) * frame.t[0] + (p.vy[i] - p.vy[j]) * frame.t[1];
        let stiffness = 0.5 * (p.shear[i] + p.shear[j]) / h * frame.area;
        let old = self.state.shear.get(k).copied().unwrap_or(0.0);
        let spring = (old - stiffness * vt * dt).clamp(-cap, cap);
        // Critical shear dashpot of the pair (reduced mass m_i m_j/(m_i + m_j)).
        let dashpot = 2.0 * (stiffness * p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])).sqrt();
        (spring, (spring - dashpot * vt).clamp(-cap, cap))
    }
}

/// What the shear update reads besides the particles.
pub struct StepInputs<'a> {
    pub fissures: &'a [Fissure],
    pub kernel: Kernel,
    pub viscosity: Option<&'a MonaghanViscosity>,
    pub sound_speed: &'a [f64],
    pub dt: f64,
    pub strength_factor: f64,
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
    let mut force = std::mem::take(&mut jc.state.force);
    shear.resize(nl.indices.len(), 0.0);
    force.resize(nl.indices.len(), 0.0);
    let this = &*jc;
    let rows = rows_mut(&mut shear, &nl.offsets).into_par_iter().zip(rows_mut(&mut force, &nl.offsets));
    rows.enumerate().for_each(|(i, (shear_row, force_row))| {
        let first = nl.offsets[i];
        for (a, (shear_k, force_k)) in shear_row.iter_mut().zip(force_row.iter_mut()).enumerate() {
            let k = first + a;
            let j = nl.indices[k] as usize;
            let (dx, dy) = (p.x[i] - p.x[j], p.y[i] - p.y[j]);
            let r2 = dx * dx + dy * dy;
            (*shear_k, *force_k) = if r2 >= support2 || r2 == 0.0 || !contact(k, i, j) {
                (0.0, 0.0)
            } else {
                let r = r2.sqrt();
                let frame = this.frame(s.fissures, p, k, i, j, [dx, dy, r], kernel.grad_factor(r));
                let normal =
                    JointContact::normal_term(p, s.viscosity, kernel.h, s.sound_speed, &frame, (i, j), [dx, dy, r]);
                this.updated_shear(p, &frame, k, i, j, normal, kernel.h, s.dt, s.strength_factor)
            };
        }
    });
    jc.spare_shear = std::mem::replace(&mut jc.state.shear, shear);
    jc.state.force = force;
    jc.at_rest = false;
}

impl JointContact {
    /// Scales every pair's shear history by r (a level's scaled start,
    /// `stability::start`); the applied forces follow at the next `update_shear`.
    pub fn scale_history(&mut self, r: f64) {
        self.state.shear.iter_mut().for_each(|s| *s *= r);
    }
}

/// No pair is a contact pair (no fissure cuts a pair, no particle is broken): every
/// history is zero, as `update_shear` would find, without visiting the pairs (and,
/// when it was already at rest, without touching them: an intact brittle run's steps).
pub fn rest(jc: &mut JointContact) {
    if !jc.at_rest {
        jc.state.shear.fill(0.0);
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

    /// A rebuild carries each pair's shear over by (i, j): pairs that stay keep their
    /// value, a new pair starts at zero, a pair that left is forgotten.
    #[test]
    fn shear_history_follows_the_pairs_over_a_rebuild() {
        let mut p = row(&[0.0, 1.0, 2.5]);
        let nl = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        assert_eq!(nl.of(0), &[1]);
        let mut s = JointState::default();
        s.follow(&nl, &p, &[], &[]);
        // Mark each stored pair (i, j) with 10 i + j.
        for i in 0..3 {
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                s.shear[k] = (10 * i) as f64 + nl.indices[k] as f64;
            }
        }
        // Particle 2 moves next to 0 (pair 0–2 appears), 1 moves away from 2.
        p.x = vec![0.0, -1.0, 0.9];
        let nl2 = NeighbourList::build(&p.x, &p.y, 1.6, 0.1);
        s.follow(&nl2, &p, &[], &[]);
        let value = |i: usize, j: u32| {
            let k = nl2.offsets[i] + nl2.of(i).iter().position(|&n| n == j).unwrap();
            s.shear[k]
        };
        assert_eq!((value(0, 1), value(1, 0)), (1.0, 10.0));
        assert_eq!((value(0, 2), value(2, 0)), (0.0, 0.0));
        assert!(nl2.of(1).iter().all(|&j| j != 2));
        assert_eq!(s.fissure, vec![NO_FISSURE; nl2.pairs()]);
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
