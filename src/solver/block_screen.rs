//! Which particles' block average (`solver::nonlocal_blocks`) need not be formed,
//! because no average the blocks they see could give reaches their strength
//! (`physics::failure_bound::WeightedPeaks`).
//!
//! The groups are the blocks themselves: a block's members lie within a few spacings,
//! so their distances to any block they see differ by at most the group's extent, and
//! the bell weight of that block lies between its values at the nearest and the
//! farthest point of the members' bounding box (the lower value only where every member
//! sees the block; where one of them does not, its weight may be 0). A block's sample
//! stress (its volume mean) enters each member's average with that weight, so the
//! weighted bound holds for every member at once. Against the peaks over everything
//! within reach (`solver::failure_screen`, which the exact average keeps) it lets a
//! stress peak by a fissure tip count with its weight: at high gravity factors, with
//! most of the slope stressed, the peaks admitted nearly every particle.
//!
//! ## Deviation
//! An optimisation, not in the paper: a particle the bound stops could not have failed,
//! one it admits is judged on its full average; the verdicts are the same bit for bit.

use crate::physics::failure_bound::{StressPeaks, WeightedPeaks};
use crate::physics::fracture::Strength;
use crate::physics::nonlocal_strength::{Sample, weight};
use crate::sph::{NeighbourList, Particles};
use rayon::prelude::*;

#[derive(Clone)]
pub struct BlockScreen {
    /// Per particle, its block (`u32::MAX`: in none, it never fails).
    owner: Vec<u32>,
    /// Per block, the blocks any of its members sees (increasing).
    around: NeighbourList,
    /// Parallel to `around.indices`: whether every member sees that block.
    seen_by_all: Vec<bool>,
}

impl BlockScreen {
    /// The screen of blocks `members` whose particles see the blocks `seen` (per
    /// particle, increasing), over `particles` particles.
    pub fn new(members: &NeighbourList, seen: &NeighbourList, particles: usize) -> BlockScreen {
        let blocks = members.offsets.len() - 1;
        let mut owner = vec![u32::MAX; particles];
        for b in 0..blocks {
            for &i in members.of(b) {
                owner[i as usize] = b as u32;
            }
        }
        let rows: Vec<(Vec<u32>, Vec<bool>)> = (0..blocks)
            .into_par_iter()
            .map(|b| {
                let of = members.of(b);
                let mut all: Vec<u32> = of.iter().flat_map(|&i| seen.of(i as usize).iter().copied()).collect();
                all.sort_unstable();
                let (mut union, mut by_all) = (Vec::new(), Vec::new());
                for run in all.chunk_by(|a, b| a == b) {
                    union.push(run[0]);
                    by_all.push(run.len() == of.len());
                }
                (union, by_all)
            })
            .collect();
        let seen_by_all = rows.iter().flat_map(|(_, by_all)| by_all.iter().copied()).collect();
        let around = NeighbourList::from_rows(rows.into_iter().map(|(union, _)| union).collect());
        BlockScreen { owner, around, seen_by_all }
    }

    /// Per block, the bound on its members' averages over the block `samples` at the
    /// current positions (radius `radius` of the bell weight).
    pub fn bounds(&self, members: &NeighbourList, p: &Particles, samples: &[Sample], radius: f64) -> Vec<StressPeaks> {
        let r2 = radius * radius;
        let peaks: Vec<StressPeaks> = samples.par_iter().map(|s| StressPeaks::of(s.stress)).collect();
        (0..members.offsets.len() - 1)
            .into_par_iter()
            .map(|b| {
                let of = members.of(b);
                if of.is_empty() {
                    return StressPeaks::NONE;
                }
                let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
                for &i in of {
                    let i = i as usize;
                    (x0, x1, y0, y1) = (x0.min(p.x[i]), x1.max(p.x[i]), y0.min(p.y[i]), y1.max(p.y[i]));
                }
                let start = self.around.offsets[b];
                let mut bound = WeightedPeaks::NONE;
                for (k, &c) in self.around.of(b).iter().enumerate() {
                    let s = &samples[c as usize];
                    if s.volume <= 0.0 {
                        continue;
                    }
                    // Nearest and farthest offsets of the box from the sample, per axis
                    // (monotone in floating point as the members' own offsets are).
                    let near = |lo: f64, hi: f64, at: f64| {
                        if at < lo {
                            lo - at
                        } else if at > hi {
                            at - hi
                        } else {
                            0.0
                        }
                    };
                    let far = |lo: f64, hi: f64, at: f64| (lo - at).abs().max((hi - at).abs());
                    let (nx, ny) = (near(x0, x1, s.x), near(y0, y1, s.y));
                    let hi = weight(nx * nx + ny * ny, r2) * s.volume;
                    let lo = if self.seen_by_all[start + k] {
                        let (fx, fy) = (far(x0, x1, s.x), far(y0, y1, s.y));
                        weight(fx * fx + fy * fy, r2) * s.volume
                    } else {
                        0.0
                    };
                    bound.add(peaks[c as usize], lo, hi);
                }
                bound.bound()
            })
            .collect()
    }

    /// Whether particle i, of strength `strength`, might fail on its average (false: it
    /// cannot), with `bounds` from [`BlockScreen::bounds`].
    #[inline]
    pub fn may_fail(&self, bounds: &[StressPeaks], i: usize, strength: &Strength) -> bool {
        match self.owner.get(i) {
            Some(&b) if b != u32::MAX => bounds[b as usize].admits_failure(strength),
            _ => false,
        }
    }
}
