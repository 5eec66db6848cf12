//! The solver's side of the nonlocal strength (`physics::nonlocal_strength`): the
//! averaging neighbours (a second Verlet list of radius R = κℓ, with the pairs a
//! fissure hides) and the failures judged on the averaged stress.
//!
//! The list exists only when `fracture.nonlocal_length` is given and is rebuilt
//! whenever the kernel's list is (same skin, so it stays complete between rebuilds).

use super::{Model, constitutive, cuts};
use crate::physics::fracture::Failure;
use crate::physics::nonlocal_strength::{self, Field};
use crate::sph::{Kind, NeighbourList, State};
use rayon::prelude::*;

#[derive(Clone)]
pub struct NonlocalNeighbours {
    pub radius: f64,
    pub list: NeighbourList,
    /// Per stored pair: hidden by a fissure (empty without fissures).
    hidden: Vec<bool>,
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
        let mut n = NonlocalNeighbours { radius, list, hidden: Vec::new(), near_fissures };
        n.hide(model);
        Some(n)
    }

    fn hide(&mut self, model: &Model) {
        if !model.fissures.is_empty() {
            self.hidden = cuts::pair_cuts(&self.list, &model.particles, &self.near_fissures, &model.fissures);
        }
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
        let stress: Vec<[f64; 4]> = (0..n).into_par_iter().map(|i| p.stress(i)).collect();
        let volume: Vec<f64> = (0..n).into_par_iter().map(|i| p.mass[i] / p.rho[i]).collect();
        // Intact rock, and a fissure band that is rock with a weak plane (ξ = 1).
        let takes_part: Vec<bool> = (0..n)
            .map(|i| {
                p.kind[i] == Kind::Solid
                    && (p.state[i] == State::Intact || (p.state[i] == State::Fissure && p.xi[i] == 1.0))
            })
            .collect();
        let field = Field { x: &p.x, y: &p.y, volume: &volume, stress: &stress, takes_part: &takes_part };
        let found: Vec<Option<Failure>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let s = nonlocal_strength::averaged_stress(i, &self.list, &self.hidden, &field, self.radius)?;
                constitutive::brittle_failure(model, i, s)
            })
            .collect();
        found.into_iter().enumerate().filter_map(|(i, f)| f.map(|f| (i, f))).collect()
    }
}
