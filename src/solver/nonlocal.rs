//! The solver's side of the nonlocal strength (`physics::nonlocal_strength`): who
//! each particle averages over, and the failures judged on the averaged stress.
//!
//! Two forms, as `fracture.nonlocal_block` (s) asks: s = 1, the exact average over a
//! second Verlet list of radius R = κℓ that keeps only the pairs no fissure hides; s > 1,
//! the coarse-grained average over s × s blocks (`solver::nonlocal_blocks`), for fine
//! spacings where the exact one visits π(R/dx)² neighbours per particle (about 1,500 at
//! the paper's resolution, most of a step: `iksph bench --slope`). Either exists only
//! when `fracture.nonlocal_length` is given and is rebuilt whenever the kernel's list is
//! (same skin, so it stays complete between rebuilds).

use super::nonlocal_blocks::Blocks;
use super::{Model, constitutive, cuts};
use crate::physics::fracture::Failure;
use crate::physics::nonlocal_strength::{self, Sample};
use crate::sph::{Kind, NeighbourList, Particles, State};
use rayon::prelude::*;

#[derive(Clone)]
pub struct NonlocalNeighbours {
    pub radius: f64,
    averaging: Averaging,
}

#[derive(Clone)]
enum Averaging {
    /// The averaging neighbours within reach that no fissure hides.
    Exact {
        list: NeighbourList,
        near_fissures: Vec<Vec<u32>>,
    },
    Blocks(Blocks),
}

/// Whether particle i's stress enters averages: intact rock, and a fissure band that is
/// rock with a weak plane (ξ = 1).
fn takes_part(p: &Particles, i: usize) -> bool {
    p.kind[i] == Kind::Solid && (p.state[i] == State::Intact || (p.state[i] == State::Fissure && p.xi[i] == 1.0))
}

impl NonlocalNeighbours {
    /// The averaging for the critical distance ℓ = `length` with blocks of `block`
    /// spacings (1: exact), when the solver's effects hold the nonlocal strength
    /// (`None`: nothing is built).
    pub fn of(model: &Model, length: Option<f64>, block: usize, skin: f64) -> Option<NonlocalNeighbours> {
        let radius = nonlocal_strength::radius(length?);
        if block > 1 {
            return Some(NonlocalNeighbours {
                radius,
                averaging: Averaging::Blocks(Blocks::of(
                    &model.particles,
                    &model.fissures,
                    model.dx,
                    block,
                    radius,
                    skin,
                )),
            });
        }
        let p = &model.particles;
        let mut list = NeighbourList::build(&p.x, &p.y, radius, skin);
        let near_fissures =
            if model.fissures.is_empty() { Vec::new() } else { cuts::near_fissures(p, &model.fissures, list.radius) };
        hide(&mut list, model, &near_fissures);
        Some(NonlocalNeighbours { radius, averaging: Averaging::Exact { list, near_fissures } })
    }

    /// Rebuilds at the current positions (called when the kernel's list rebuilds).
    pub fn rebuild(&mut self, model: &Model) {
        match &mut self.averaging {
            Averaging::Exact { list, near_fissures } => {
                let p = &model.particles;
                let builds = list.builds;
                *list = NeighbourList::build(&p.x, &p.y, self.radius, list.skin);
                list.builds = builds + 1;
                hide(list, model, near_fissures);
            }
            Averaging::Blocks(blocks) => blocks.rebuild(&model.particles, &model.fissures),
        }
    }

    /// Samples visited per evaluation of every particle's average (pairs of the exact
    /// list, or particle–block pairs).
    pub fn pairs(&self) -> usize {
        match &self.averaging {
            Averaging::Exact { list, .. } => list.pairs(),
            Averaging::Blocks(blocks) => blocks.seen.pairs(),
        }
    }

    /// Intact solid particles whose averaged stress meets Eq. 8 or 9 at their (reduced)
    /// strength, in index order. Judged on the state after the step's update, before
    /// any of this step's failures is applied (as the local criterion is).
    pub fn failures(&self, model: &Model) -> Vec<(usize, Failure)> {
        if !model.material_limits {
            return Vec::new();
        }
        let p = &model.particles;
        let n = p.len();
        let found: Vec<Option<Failure>> = match &self.averaging {
            Averaging::Exact { list, .. } => {
                let samples: Vec<Sample> = (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let volume = if takes_part(p, i) { p.mass[i] / p.rho[i] } else { 0.0 };
                        Sample { x: p.x[i], y: p.y[i], volume, stress: p.stress(i) }
                    })
                    .collect();
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let s = nonlocal_strength::averaged_stress(i, list.of(i), &samples, self.radius)?;
                        constitutive::brittle_failure(model, i, s)
                    })
                    .collect()
            }
            Averaging::Blocks(blocks) => {
                let samples = blocks.samples(p, |i| takes_part(p, i));
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        if !takes_part(p, i) {
                            return None;
                        }
                        let s =
                            nonlocal_strength::block_average(p.x[i], p.y[i], blocks.seen.of(i), &samples, self.radius)?;
                        constitutive::brittle_failure(model, i, s)
                    })
                    .collect()
            }
        };
        found.into_iter().enumerate().filter_map(|(i, f)| f.map(|f| (i, f))).collect()
    }
}

/// Drops the pairs a fissure hides from the list (their order otherwise kept).
fn hide(list: &mut NeighbourList, model: &Model, near_fissures: &[Vec<u32>]) {
    if model.fissures.is_empty() {
        return;
    }
    let hidden = cuts::pair_cuts(list, &model.particles, near_fissures, &model.fissures);
    let mut offsets = Vec::with_capacity(list.offsets.len());
    offsets.push(0);
    let mut kept = 0;
    for i in 0..list.offsets.len() - 1 {
        let (start, end) = (list.offsets[i], list.offsets[i + 1]);
        for (k, &cut) in (start..end).zip(&hidden[start..end]) {
            if !cut {
                list.indices[kept] = list.indices[k];
                kept += 1;
            }
        }
        offsets.push(kept);
    }
    list.indices.truncate(kept);
    list.indices.shrink_to_fit();
    list.offsets = offsets;
}
