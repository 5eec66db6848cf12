//! The solver's side of the nonlocal strength (`physics::nonlocal_strength`): who
//! each particle averages over, and the failures judged on the averaged stress.
//!
//! Two forms, as `fracture.nonlocal_block` (s) asks: s = 1, the exact average over a
//! second Verlet list of radius R = κℓ that keeps only the pairs no fissure hides; s > 1,
//! the coarse-grained average over s × s blocks (`solver::nonlocal_blocks`), for fine
//! spacings where the exact one visits π(R/dx)² neighbours per particle (about 1,500 at
//! the paper's resolution, most of a step: `iksph bench --slope`). Either exists only
//! when `fracture.nonlocal_length` is given and is rebuilt whenever the kernel's list is
//! (same skin, so it stays complete between rebuilds). In either form a particle whose
//! neighbourhood's stress peaks are below its strength is not averaged at all: it cannot
//! fail (`physics::failure_bound`, `solver::failure_screen`; the same verdicts, bit for
//! bit).

use super::failure_screen::{FailureScreen, grid_groups};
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
    /// Whether the blocks' bound skips the particles that cannot fail (always, but for
    /// `iksph bench --slope --relaxed`, which times the averaging without it).
    pub bounded: bool,
}

#[derive(Clone)]
enum Averaging {
    /// The averaging neighbours within reach that no fissure hides.
    Exact {
        list: NeighbourList,
        near_fissures: Vec<Vec<u32>>,
        /// Groups of particles whose stress peaks bound their members' averages.
        screen: FailureScreen,
    },
    Blocks(Blocks),
}

/// Whether particle i's stress enters averages: intact rock, and a fissure band that is
/// rock with a weak plane (ξ = 1).
fn takes_part(p: &Particles, i: usize) -> bool {
    p.kind[i] == Kind::Solid && (p.state[i] == State::Intact || (p.state[i] == State::Fissure && p.xi[i] == 1.0))
}

/// The exact average's screen: the solid particles in squares of about R/2 (at least
/// 2 × 2 spacings: smaller ones would cost as much as the averages they save),
/// gathering the groups of their averaging neighbours.
fn exact_screen(p: &Particles, list: &NeighbourList, radius: f64, dx: f64) -> FailureScreen {
    let size = ((radius / (2.0 * dx)).round() as usize).max(2);
    FailureScreen::over(grid_groups(p, dx, size, |i| p.kind[i] == Kind::Solid), list)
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
                bounded: true,
            });
        }
        let p = &model.particles;
        let mut list = NeighbourList::build(&p.x, &p.y, radius, skin);
        let near_fissures =
            if model.fissures.is_empty() { Vec::new() } else { cuts::near_fissures(p, &model.fissures, list.radius) };
        hide(&mut list, model, &near_fissures);
        let screen = exact_screen(p, &list, radius, model.dx);
        Some(NonlocalNeighbours { radius, averaging: Averaging::Exact { list, near_fissures, screen }, bounded: true })
    }

    /// Rebuilds at the current positions (called when the kernel's list rebuilds).
    pub fn rebuild(&mut self, model: &Model) {
        match &mut self.averaging {
            Averaging::Exact { list, near_fissures, screen } => {
                let p = &model.particles;
                let builds = list.builds;
                *list = NeighbourList::build(&p.x, &p.y, self.radius, list.skin);
                list.builds = builds + 1;
                hide(list, model, near_fissures);
                *screen = exact_screen(p, list, self.radius, model.dx);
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

    /// Whether particle i's average must be formed: it takes part and, with the bound
    /// on, its neighbourhood's stress peaks reach its strength (most of a slope is far
    /// from failure: no average needed there). The peaks are found only when bounded.
    fn needs_average<'a>(&self, model: &'a Model, screen: &'a FailureScreen) -> impl Fn(usize) -> bool + Sync + 'a {
        let p = &model.particles;
        let bounds = if self.bounded { Some(screen.bounds(p, |i| takes_part(p, i))) } else { None };
        move |i| {
            takes_part(p, i)
                && bounds.as_ref().is_none_or(|b| screen.may_fail(b, i, &constitutive::brittle_strength(model, i)))
        }
    }

    /// Every particle's averaged stress σ̄ (the form the failures are judged on, without
    /// the bound); `None` for those that take no part.
    pub fn averages(&self, model: &Model) -> Vec<Option<[f64; 4]>> {
        let p = &model.particles;
        let n = p.len();
        match &self.averaging {
            Averaging::Exact { list, .. } => {
                let samples = exact_samples(p);
                (0..n)
                    .into_par_iter()
                    .map(|i| nonlocal_strength::averaged_stress(i, list.of(i), &samples, self.radius))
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
                        nonlocal_strength::block_average(p.x[i], p.y[i], blocks.seen.of(i), &samples, self.radius)
                    })
                    .collect()
            }
        }
    }

    /// Intact solid particles whose averaged stress meets Eq. 8 or 9 at their (reduced)
    /// strength, in index order, and how many averages were formed to find them.
    /// Judged on the state after the step's update, before any of this step's failures
    /// is applied (as the local criterion is).
    pub fn failures(&self, model: &Model) -> (Vec<(usize, Failure)>, u64) {
        if !model.material_limits {
            return (Vec::new(), 0);
        }
        let p = &model.particles;
        let n = p.len();
        // Per particle: whether its average was formed, and its verdict.
        let found: Vec<(bool, Option<Failure>)> = match &self.averaging {
            Averaging::Exact { list, screen, .. } => {
                let samples = exact_samples(p);
                let needs_average = self.needs_average(model, screen);
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        if !needs_average(i) {
                            return (false, None);
                        }
                        let s = nonlocal_strength::averaged_stress(i, list.of(i), &samples, self.radius);
                        (true, s.and_then(|s| constitutive::brittle_failure(model, i, s)))
                    })
                    .collect()
            }
            Averaging::Blocks(blocks) => {
                let samples = blocks.samples(p, |i| takes_part(p, i));
                let needs_average = self.needs_average(model, &blocks.screen);
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        if !needs_average(i) {
                            return (false, None);
                        }
                        let s =
                            nonlocal_strength::block_average(p.x[i], p.y[i], blocks.seen.of(i), &samples, self.radius);
                        (true, s.and_then(|s| constitutive::brittle_failure(model, i, s)))
                    })
                    .collect()
            }
        };
        let formed = found.iter().filter(|(formed, _)| *formed).count() as u64;
        (found.into_iter().enumerate().filter_map(|(i, (_, f))| f.map(|f| (i, f))).collect(), formed)
    }
}

/// The exact average's samples: every particle at its position with its stress and,
/// when it takes part, its volume.
fn exact_samples(p: &Particles) -> Vec<Sample> {
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let volume = if takes_part(p, i) { p.mass[i] / p.rho[i] } else { 0.0 };
            Sample { x: p.x[i], y: p.y[i], volume, stress: p.stress(i) }
        })
        .collect()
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
