//! The coarse-grained nonlocal average: the particles grouped into s × s blocks of the
//! lattice, each block one sample of the average (at its centroid, with its volume and
//! its volume-mean stress).
//!
//! ## Why
//! The exact average visits every particle within R = 1.172 ℓ: π(R/dx)² neighbours,
//! about 1,500 at the paper's resolution with ℓ = 20 m, which is ~85% of a step
//! (`iksph bench --slope 1.07`). The averaged field is smooth on the scale R, so a
//! quadrature with a sample every s·dx ≪ R is as good, at 1/s² of the cost. Blocks sum
//! their members' V·σ (nothing is dropped: a singular stress next to a fissure tip
//! enters with its own volume, as in the exact average) and only the weight is taken
//! at the block's centroid instead of at each member.
//!
//! ## Fissures
//! A particle closer than s·dx to a fissure is a block of its own, so a block never
//! straddles a fissure and the visibility rule (the segment between reference
//! positions crosses no fissure) is applied to the block's reference centroid, exactly
//! as the exact average applies it to a particle near a fissure.
//!
//! ## Deviation
//! Not in the paper (nor is the nonlocal strength). With s = 1 the exact average is
//! used instead; s is `fracture.nonlocal_block`, by default ⌊R/(6 dx)⌋, so that
//! every disc holds at least ~100 samples.

use super::failure_screen::FailureScreen;
use crate::physics::nonlocal_strength::{self, Sample};
use crate::random::fissures::{Fissure, segment_crosses};
use crate::sph::{Kind, NeighbourList, Particles};
use rayon::prelude::*;
use std::collections::HashMap;

#[derive(Clone)]
pub struct Blocks {
    /// Block b's members (solid particles, increasing index): `members.of(b)`.
    members: NeighbourList,
    /// Each block's reference centroid (visibility is judged from it).
    ref_x: Vec<f64>,
    ref_y: Vec<f64>,
    /// Per particle, the blocks it averages over (within reach, visible), increasing.
    pub seen: NeighbourList,
    /// The blocks as groups of the failure bound, each gathering the blocks its
    /// members see (`solver::failure_screen`).
    pub screen: FailureScreen,
    /// How far a block's centroid may be and still count: R plus the distance a
    /// centroid can move between rebuilds (its members' movement and a shift within
    /// the block as members stop taking part).
    reach: f64,
}

/// The automatic block size ⌊R/(6 dx)⌋ (at least 1), or the one asked for.
pub fn block_size(asked: Option<u32>, length: f64, dx: f64) -> usize {
    match asked {
        Some(s) => s.max(1) as usize,
        None => ((nonlocal_strength::radius(length) / (6.0 * dx)).floor() as usize).max(1),
    }
}

impl Blocks {
    /// Blocks of `size` × `size` lattice spacings `dx` over the solid particles, for an
    /// average of radius `radius` whose lists are rebuilt when particles have moved up
    /// to half of `skin`.
    pub fn of(p: &Particles, fissures: &[Fissure], dx: f64, size: usize, radius: f64, skin: f64) -> Blocks {
        let near_fissure =
            |i: usize| fissures.iter().any(|f| f.distance_to(p.x_ref[i], p.y_ref[i]) <= size as f64 * dx);
        let solid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
        let (x0, y0) = solid.iter().fold((f64::MAX, f64::MAX), |(a, b), &i| (a.min(p.x_ref[i]), b.min(p.y_ref[i])));
        // Blocks numbered as their first member is met in index order.
        let mut id_of: HashMap<(i64, i64), usize> = HashMap::new();
        let mut rows: Vec<Vec<u32>> = Vec::new();
        for &i in &solid {
            let b = if near_fissure(i) {
                rows.len()
            } else {
                let ix = ((p.x_ref[i] - x0) / dx).round() as i64;
                let iy = ((p.y_ref[i] - y0) / dx).round() as i64;
                let key = (ix.div_euclid(size as i64), iy.div_euclid(size as i64));
                *id_of.entry(key).or_insert(rows.len())
            };
            if b == rows.len() {
                rows.push(Vec::new());
            }
            rows[b].push(i as u32);
        }
        let reach = radius + 2.0 * skin + size as f64 * dx;
        let mut blocks = Blocks {
            members: NeighbourList::from_rows(rows),
            ref_x: Vec::new(),
            ref_y: Vec::new(),
            seen: NeighbourList::from_rows(Vec::new()),
            screen: FailureScreen::new(NeighbourList::from_rows(Vec::new()), 0, |_, _| Vec::new()),
            reach,
        };
        (blocks.ref_x, blocks.ref_y) = blocks.centroids(&p.x_ref, &p.y_ref);
        blocks.rebuild(p, fissures);
        blocks
    }

    /// The blocks each particle sees, at the current positions.
    pub fn rebuild(&mut self, p: &Particles, fissures: &[Fissure]) {
        let (bx, by) = self.centroids(&p.x, &p.y);
        let within = NeighbourList::between(&p.x, &p.y, &bx, &by, self.reach);
        let rows: Vec<Vec<u32>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                if p.kind[i] != Kind::Solid {
                    return Vec::new();
                }
                let a = (p.x_ref[i], p.y_ref[i]);
                let near: Vec<_> = fissures.iter().filter(|f| f.distance_to(a.0, a.1) <= self.reach).collect();
                within
                    .of(i)
                    .iter()
                    .copied()
                    .filter(|&b| {
                        let c = (self.ref_x[b as usize], self.ref_y[b as usize]);
                        !near.iter().any(|f| segment_crosses(f, a, c))
                    })
                    .collect()
            })
            .collect();
        self.seen = NeighbourList::from_rows(rows);
        self.screen = FailureScreen::new(self.members.clone(), p.len(), |i, _| self.seen.of(i).to_vec());
    }

    /// Each block's sample from the particles that take part (a block with none has
    /// volume 0 and no weight).
    pub fn samples(&self, p: &Particles, takes_part: impl Fn(usize) -> bool + Sync) -> Vec<Sample> {
        (0..self.count())
            .into_par_iter()
            .map(|b| {
                let (mut v, mut vx, mut vy, mut vs) = (0.0, 0.0, 0.0, [0.0; 4]);
                for &j in self.members.of(b) {
                    let j = j as usize;
                    if !takes_part(j) {
                        continue;
                    }
                    let vol = p.mass[j] / p.rho[j];
                    v += vol;
                    vx += vol * p.x[j];
                    vy += vol * p.y[j];
                    for (s, c) in vs.iter_mut().zip(p.stress(j)) {
                        *s += vol * c;
                    }
                }
                if v > 0.0 {
                    Sample { x: vx / v, y: vy / v, volume: v, stress: vs.map(|s| s / v) }
                } else {
                    Sample::default()
                }
            })
            .collect()
    }

    /// Every block's centroid of all its members at the positions (`x`, `y`).
    fn centroids(&self, x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mean = |v: &[f64], b: usize| {
            let m = self.members.of(b);
            m.iter().map(|&i| v[i as usize]).sum::<f64>() / m.len() as f64
        };
        (0..self.count()).map(|b| (mean(x, b), mean(y, b))).unzip()
    }

    pub fn count(&self) -> usize {
        self.members.offsets.len() - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fracture::principal_extremes;
    use crate::solver::cuts;

    /// A 100 × 100 lattice (dx = 1) carrying the plane-strain mode-I field of a crack
    /// along y = 0 from x = −40 to its tip at the origin, the crack a fissure.
    fn cracked_lattice() -> (Particles, Vec<Fissure>) {
        let mut p = Particles::default();
        for a in 0..100 {
            for b in 0..100 {
                let (x, y) = (a as f64 - 49.5, b as f64 - 49.5);
                p.push(None, x, y, 1.0, 1.0, 1.0, 1.0);
                let (r, t) = ((x * x + y * y).sqrt(), y.atan2(x));
                let k = 1.0 / (2.0 * std::f64::consts::PI * r).sqrt();
                let (s, c) = (0.5 * t).sin_cos();
                let (s3, c3) = (1.5 * t).sin_cos();
                let (sxx, syy, sxy) = (k * c * (1.0 - s * s3), k * c * (1.0 + s * s3), k * c * s * c3);
                let szz = 0.2 * (sxx + syy);
                let pressure = -(sxx + syy + szz) / 3.0;
                let i = p.len() - 1;
                (p.p[i], p.txx[i], p.tyy[i], p.txy[i]) = (pressure, sxx + pressure, syy + pressure, sxy);
            }
        }
        (p, vec![Fissure { x0: -40.0, y0: 0.0, x1: 0.0, y1: 0.0, length: 40.0, dip: 0.0 }])
    }

    fn exact_sigma1(p: &Particles, fissures: &[Fissure], radius: f64) -> Vec<f64> {
        let list = NeighbourList::build(&p.x, &p.y, radius, 0.25);
        let near = cuts::near_fissures(p, fissures, list.radius);
        let hidden = cuts::pair_cuts(&list, p, &near, fissures);
        let samples: Vec<Sample> =
            (0..p.len()).map(|i| Sample { x: p.x[i], y: p.y[i], volume: 1.0, stress: p.stress(i) }).collect();
        (0..p.len())
            .map(|i| {
                let visible: Vec<u32> =
                    (list.offsets[i]..list.offsets[i + 1]).filter(|&k| !hidden[k]).map(|k| list.indices[k]).collect();
                principal_extremes(nonlocal_strength::averaged_stress(i, &visible, &samples, radius).unwrap()).0
            })
            .collect()
    }

    /// Blocks of 3 × 3 at R = 22 dx (the paper's resolution with ℓ = 20 m) give the
    /// averaged largest principal stress that decides failure within 2% of the exact
    /// average ahead of a crack tip, where it peaks, and the peak itself within 1%.
    /// Blocks that straddled the crack, or a lost volume, would miss by far more: the
    /// field is singular at the tip and zero-traction on the faces.
    #[test]
    fn blocks_average_a_crack_tip_field_like_the_exact_average() {
        let (p, fissures) = cracked_lattice();
        let radius = 22.0;
        let exact = exact_sigma1(&p, &fissures, radius);
        let blocks = Blocks::of(&p, &fissures, 1.0, 3, radius, 0.25);
        let samples = blocks.samples(&p, |_| true);
        let coarse: Vec<f64> = (0..p.len())
            .map(|i| {
                let s = nonlocal_strength::block_average(p.x[i], p.y[i], blocks.seen.of(i), &samples, radius).unwrap();
                principal_extremes(s).0
            })
            .collect();
        // Within 20 dx of the tip, a full disc inside the lattice.
        let ahead: Vec<usize> = (0..p.len()).filter(|&i| p.x[i].hypot(p.y[i]) < 20.0 && p.x[i] > -20.0).collect();
        let peak = |v: &[f64]| ahead.iter().map(|&i| v[i]).fold(f64::MIN, f64::max);
        let (pe, pc) = (peak(&exact), peak(&coarse));
        assert!((pc - pe).abs() < 0.01 * pe, "peak {pc} vs exact {pe}");
        let worst = ahead
            .iter()
            .filter(|&&i| exact[i] > 0.5 * pe)
            .map(|&i| (coarse[i] - exact[i]).abs() / exact[i])
            .fold(0.0, f64::max);
        assert!(worst < 0.02, "worst relative error {worst}");
        // 1/9 of the samples, give or take the singletons along the crack.
        assert!(blocks.count() < p.len() / 6, "{} blocks", blocks.count());
    }

    /// The blocks' bound stops the particles far from the crack tip and lets through
    /// every particle whose average fails: the same verdicts as averaging everyone.
    #[test]
    fn the_bound_skips_only_particles_that_cannot_fail() {
        use crate::physics::fracture::{Strength, criterion};
        let (p, fissures) = cracked_lattice();
        let radius = 10.0;
        let blocks = Blocks::of(&p, &fissures, 1.0, 3, radius, 0.25);
        let samples = blocks.samples(&p, |_| true);
        let bounds = blocks.screen.bounds(&p, |_| true);
        let strength = Strength { tensile: 0.12, cohesion: 0.15, friction: 30f64.to_radians() };
        let (mut failing, mut skipped) = (0, 0);
        for i in 0..p.len() {
            let s = nonlocal_strength::block_average(p.x[i], p.y[i], blocks.seen.of(i), &samples, radius).unwrap();
            let admitted = blocks.screen.may_fail(&bounds, i, &strength);
            if criterion(s, &strength).is_some() {
                failing += 1;
                assert!(admitted, "particle {i} at ({}, {}) fails but was skipped", p.x[i], p.y[i]);
            } else if !admitted {
                skipped += 1;
            }
        }
        assert!(failing > 20, "{failing} failing");
        assert!(skipped > p.len() / 2, "only {skipped} of {} skipped", p.len());
    }

    /// A particle that stops taking part leaves its block's sums, not the others'.
    #[test]
    fn a_block_sums_only_the_particles_that_take_part() {
        let (p, _) = cracked_lattice();
        let blocks = Blocks::of(&p, &[], 1.0, 4, 10.0, 0.25);
        let all = blocks.samples(&p, |_| true);
        let some = blocks.samples(&p, |i| i != 0);
        let b = (0..blocks.count()).find(|&b| blocks.members.of(b).contains(&0)).unwrap();
        assert_eq!(blocks.members.of(b).len(), 16);
        assert!((all[b].volume - 16.0).abs() < 1e-12 && (some[b].volume - 15.0).abs() < 1e-12);
        assert!((0..blocks.count()).filter(|&c| c != b).all(|c| all[c] == some[c]));
        let none = blocks.samples(&p, |_| false);
        assert!(none.iter().all(|s| s.volume == 0.0));
    }
}
