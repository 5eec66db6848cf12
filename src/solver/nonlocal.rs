//! The solver's side of the nonlocal strength (`physics::nonlocal_strength`): the
//! averaging neighbours (a second Verlet list of radius R = κℓ, with the pairs a
//! fissure hides) and the failures judged on the averaged stress.
//!
//! The list exists only when `fracture.nonlocal_length` is given and is rebuilt
//! whenever the kernel's list is (same skin, so it stays complete between rebuilds).
//! It keeps only the pairs a fissure does not hide: at the paper's resolution each
//! particle averages over ~1,500 neighbours, and this walk is most of a step
//! (`iksph bench --slope`).

use super::{Model, constitutive, cuts};
use crate::physics::fracture::Failure;
use crate::physics::nonlocal_strength::{self, Sample};
use crate::sph::{Kind, NeighbourList, State};
use rayon::prelude::*;

#[derive(Clone)]
pub struct NonlocalNeighbours {
    pub radius: f64,
    /// The averaging neighbours within reach that no fissure hides.
    pub list: NeighbourList,
    near_fissures: Vec<Vec<u32>>,
}

impl NonlocalNeighbours {
    /// The averaging list for the critical distance ℓ = `length`, when the solver's
    /// effects hold the nonlocal strength (`None`: nothing is built).
    pub fn of(model: &Model, length: Option<f64>, skin: f64) -> Option<NonlocalNeighbours> {
        let radius = nonlocal_strength::radius(length?);
        let p = &model.particles;
        let list = NeighbourList::build(&p.x, &p.y, radius, skin);
        let near_fissures =
            if model.fissures.is_empty() { Vec::new() } else { cuts::near_fissures(p, &model.fissures, list.radius) };
        let mut n = NonlocalNeighbours { radius, list, near_fissures };
        n.hide(model);
        Some(n)
    }

    /// Drops the pairs a fissure hides from the list (their order otherwise kept).
    fn hide(&mut self, model: &Model) {
        if model.fissures.is_empty() {
            return;
        }
        let hidden = cuts::pair_cuts(&self.list, &model.particles, &self.near_fissures, &model.fissures);
        let list = &mut self.list;
        let mut offsets = Vec::with_capacity(list.offsets.len());
        offsets.push(0);
        let mut kept = 0;
        for i in 0..list.offsets.len() - 1 {
            for k in list.offsets[i]..list.offsets[i + 1] {
                if !hidden[k] {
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

    /// Rebuilds at the current positions (called when the kernel's list rebuilds).
    pub fn rebuild(&mut self, model: &Model) {
        let p = &model.particles;
        let builds = self.list.builds;
        self.list = NeighbourList::build(&p.x, &p.y, self.radius, self.list.skin);
        self.list.builds = builds + 1;
        self.hide(model);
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
        // Intact rock, and a fissure band that is rock with a weak plane (ξ = 1).
        let samples: Vec<Sample> = (0..n)
            .into_par_iter()
            .map(|i| {
                let takes_part = p.kind[i] == Kind::Solid
                    && (p.state[i] == State::Intact || (p.state[i] == State::Fissure && p.xi[i] == 1.0));
                let volume = if takes_part { p.mass[i] / p.rho[i] } else { 0.0 };
                Sample { x: p.x[i], y: p.y[i], volume, stress: p.stress(i) }
            })
            .collect();
        let found: Vec<Option<Failure>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let s = nonlocal_strength::averaged_stress(i, self.list.of(i), &samples, self.radius)?;
                constitutive::brittle_failure(model, i, s)
            })
            .collect();
        found.into_iter().enumerate().filter_map(|(i, f)| f.map(|f| (i, f))).collect()
    }
}
