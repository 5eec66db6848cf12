//! Which particles' nonlocal average need not be formed at all, because no average of
//! the stresses it could gather can meet their strength (`physics::failure_bound`).
//!
//! Particles are put in small groups; per group, `around` lists every group that holds
//! a sample any of its members may average over. The stress peaks over those groups
//! bound each member's average, whatever the weights, so the bound holds by
//! construction, for any grouping: compact groups only make it tighter. Both are
//! rebuilt with the averaging lists, and a step costs one eigen-decomposition per
//! particle and a max over `around` per group, against a full average per particle.

use crate::physics::failure_bound::StressPeaks;
use crate::physics::fracture::Strength;
use crate::sph::{NeighbourList, Particles};
use rayon::prelude::*;

#[derive(Clone)]
pub struct FailureScreen {
    /// Per particle, its group (`u32::MAX`: none, it never fails).
    owner: Vec<u32>,
    /// Per group, its particles.
    members: NeighbourList,
    /// Per group, the groups holding every sample its members gather.
    around: NeighbourList,
}

impl FailureScreen {
    /// A screen for groups `members` (disjoint), where the samples particle i gathers
    /// are those of the groups `gathers(i, owner)` (which must include the group of any
    /// particle whose stress enters i's average; `owner` maps particles to groups).
    pub fn new(
        members: NeighbourList,
        particles: usize,
        gathers: impl Fn(usize, &[u32]) -> Vec<u32> + Sync,
    ) -> FailureScreen {
        let mut owner = vec![u32::MAX; particles];
        for g in 0..members.offsets.len() - 1 {
            for &i in members.of(g) {
                owner[i as usize] = g as u32;
            }
        }
        let around = (0..members.offsets.len() - 1)
            .into_par_iter()
            .map(|g| {
                let mut union: Vec<u32> = members.of(g).iter().flat_map(|&i| gathers(i as usize, &owner)).collect();
                union.sort_unstable();
                union.dedup();
                union
            })
            .collect();
        FailureScreen { owner, members, around: NeighbourList::from_rows(around) }
    }

    /// A screen for groups `members` over a particle average: particle i gathers
    /// itself and its neighbours in `list`.
    pub fn over(members: NeighbourList, list: &NeighbourList) -> FailureScreen {
        FailureScreen::new(members, list.offsets.len() - 1, |i, owner| {
            std::iter::once(i as u32)
                .chain(list.of(i).iter().copied())
                .map(|j| owner[j as usize])
                .filter(|&g| g != u32::MAX)
                .collect()
        })
    }

    /// Per group, the stress peaks over the samples its members gather (each group's
    /// own peaks taken over its members that take part).
    pub fn bounds(&self, p: &Particles, takes_part: impl Fn(usize) -> bool + Sync) -> Vec<StressPeaks> {
        let groups = self.members.offsets.len() - 1;
        let own: Vec<StressPeaks> = (0..groups)
            .into_par_iter()
            .map(|g| {
                self.members
                    .of(g)
                    .iter()
                    .map(|&j| j as usize)
                    .filter(|&j| takes_part(j))
                    .fold(StressPeaks::NONE, |peaks, j| peaks.max(StressPeaks::of(p.stress(j))))
            })
            .collect();
        (0..groups)
            .into_par_iter()
            .map(|g| self.around.of(g).iter().fold(StressPeaks::NONE, |peaks, &c| peaks.max(own[c as usize])))
            .collect()
    }

    /// Whether particle i, of strength `strength`, might fail on its average (false:
    /// it cannot), with `bounds` from [`FailureScreen::bounds`].
    #[inline]
    pub fn may_fail(&self, bounds: &[StressPeaks], i: usize, strength: &Strength) -> bool {
        match self.owner.get(i) {
            Some(&g) if g != u32::MAX => bounds[g as usize].admits_failure(strength),
            _ => false,
        }
    }
}

/// Groups of about `size` × `size` lattice spacings `dx` over the particles `which`
/// admits, by their current positions (numbered in index order of their first member).
pub fn grid_groups(p: &Particles, dx: f64, size: usize, which: impl Fn(usize) -> bool) -> NeighbourList {
    let cell = dx * size.max(1) as f64;
    let mut id_of = std::collections::HashMap::new();
    let mut rows: Vec<Vec<u32>> = Vec::new();
    for i in (0..p.len()).filter(|&i| which(i)) {
        let key = ((p.x[i] / cell).floor() as i64, (p.y[i] / cell).floor() as i64);
        let g = *id_of.entry(key).or_insert_with(|| {
            rows.push(Vec::new());
            rows.len() - 1
        });
        rows[g].push(i as u32);
    }
    NeighbourList::from_rows(rows)
}
