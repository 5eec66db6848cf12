//! Pairs cut by a pre-existing fissure (RFGM, Sec. 2.5.2).
//!
//! The paper marks every particle within d = 1.1·dx of a fissure (ξ = 0). That band
//! (≈ 2.2·dx wide) is narrower than the kernel support 2h (2.6·dx at h = 1.3·dx), so
//! intact particles on opposite faces would still interact through it. We therefore also
//! cut every pair whose segment between reference positions crosses a fissure: a
//! fissure is a real discontinuity, not a thin soft layer. (Deviation from the paper,
//! which does not discuss it.)

use crate::random::fissures::{Fissure, segment_crosses};
use crate::sph::{NeighbourList, Particles};
use rayon::prelude::*;

/// For each particle, the fissures passing within `reach` of its reference position.
pub fn near_fissures(p: &Particles, fissures: &[Fissure], reach: f64) -> Vec<Vec<u32>> {
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let (x, y) = (p.x_ref[i], p.y_ref[i]);
            fissures.iter().enumerate().filter(|(_, f)| f.distance_to(x, y) <= reach).map(|(k, _)| k as u32).collect()
        })
        .collect()
}

/// One flag per stored pair of `nl`: true when the pair crosses a fissure.
pub fn pair_cuts(nl: &NeighbourList, p: &Particles, near: &[Vec<u32>], fissures: &[Fissure]) -> Vec<bool> {
    let rows: Vec<Vec<bool>> = (0..p.len())
        .into_par_iter()
        .map(|i| {
            let a = (p.x_ref[i], p.y_ref[i]);
            nl.of(i)
                .iter()
                .map(|&j| {
                    let b = (p.x_ref[j as usize], p.y_ref[j as usize]);
                    near[i].iter().any(|&k| segment_crosses(&fissures[k as usize], a, b))
                })
                .collect()
        })
        .collect();
    rows.concat()
}
