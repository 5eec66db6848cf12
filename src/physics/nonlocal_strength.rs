//! Crack-tip strength that does not depend on the particle spacing: the fracture
//! criteria (Eq. 8–9, `physics::fracture`) judged on the stress averaged over a fixed
//! physical length instead of on the particle's own stress (`fracture.nonlocal_length`).
//!
//! ## Why
//! At a fissure tip the elastic stress grows like K/√(2πr). A particle next to the tip
//! samples it at r ~ h, so its stress grows like K/√h as the spacing shrinks, and a
//! local criterion's failure load falls like √dx: tips crack under self-weight at fine
//! spacing and the answer depends on the grid. A material with a tensile strength σt and
//! a toughness K_Ic has a length of its own, the critical distance of the theory of
//! critical distances (Taylor 2007), ℓ = (1/π)(K_Ic/σt)². Judging the stress averaged
//! over a region of size ~ℓ makes the failure load converge as dx → 0 and gives both
//! limits right: a uniform stress field fails at σt (the average of a uniform field is
//! the field), a long crack fails at K_I = K_Ic.
//!
//! ## What is averaged, and how
//! σ̄_i = Σ_j w(r_ij) V_j σ_j / Σ_j w(r_ij) V_j over particle i itself and every intact
//! (ξ = 1) solid particle j within the averaging radius R that i can *see* (the segment
//! between their reference positions crosses no fissure: the visibility criterion of
//! nonlocal models, so the far face of a fissure does not strengthen the near one).
//! Broken and fissure particles carry no stress to judge and are left out; walls too.
//! The weight is the bell function w = (1 − r²/R²)² (Bažant & Jirásek 2002), smooth
//! at R so that a particle entering the disc does not kick the average. All four
//! components (σxx, σyy, σxy, σzz) are averaged, and the principal stresses of σ̄ go
//! into Eq. 8–9 unchanged (tension and shear both).
//!
//! ## The radius: R = κ·ℓ, κ = π m² = 1.172
//! In the plane-strain mode-I tip field K/√(2πr)·f(θ) the largest principal stress of
//! the bell-weighted, visibility-limited average over a disc of radius R is at most
//! m·K/√R with m = 0.6108, reached 0.3 R ahead of and 0.1 R beside the tip (on the
//! crack's line it is 0.6065; quadrature in the tests below).
//! Failure at K_I = K_Ic = σt√(πℓ) therefore needs R = π m² ℓ. This is the line method's
//! calibration (the stress averaged over 2ℓ ahead of a tip is σt exactly when
//! K_I = σt√(πℓ)) carried over to a disc; ℓ is the TCD's L, not 2L. For a centre crack
//! of half-length a in a wide plate the line method predicts σ_f = σt√(ℓ/(a + ℓ)),
//! tending to LEFM's K_Ic/√(πa) for a ≫ ℓ and to σt for a ≪ ℓ.
//!
//! ## Deviation from the paper
//! The paper applies Eq. 8–9 to each particle's own stress (a local criterion). This
//! effect is off unless `fracture.nonlocal_length` is given; ℓ is a material property
//! and has no default. It must span the kernel (ℓ ≥ 2 dx, checked), so the averaging
//! neighbours are a second Verlet list of radius R, built only when asked for and
//! rebuilt with the kernel's list (`solver::nonlocal`).

/// κ = R/ℓ (see the module doc): m = 0.6108 → κ = π m².
pub const RADIUS_PER_LENGTH: f64 = 1.172;

/// The averaging radius R = κℓ for the critical distance ℓ.
pub fn radius(length: f64) -> f64 {
    RADIUS_PER_LENGTH * length
}

/// The bell weight (1 − r²/R²)² for r < R, else 0.
#[inline]
pub fn weight(r2: f64, radius2: f64) -> f64 {
    let q = 1.0 - r2 / radius2;
    if q > 0.0 { q * q } else { 0.0 }
}

/// One particle as the average reads it: its current position, its volume (0 for a
/// particle that takes no part: broken, a fissure band without a weak plane, a wall)
/// and its stress (σxx, σyy, σxy, σzz, tension positive). Packed into one cache line
/// because the average gathers ~(R/dx)² neighbours per particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
pub struct Sample {
    pub x: f64,
    pub y: f64,
    pub volume: f64,
    pub stress: [f64; 4],
}

/// σ̄_i over i itself and its `visible` neighbours (those it can see, in index order,
/// so the sum is the same on any number of threads); a neighbour of volume 0 takes no
/// part. `None` when i itself does not take part.
pub fn averaged_stress(i: usize, visible: &[u32], samples: &[Sample], radius: f64) -> Option<[f64; 4]> {
    let own = samples[i];
    if own.volume == 0.0 {
        return None;
    }
    let r2max = radius * radius;
    let mut sum = own.stress.map(|s| own.volume * s);
    let mut total = own.volume;
    for &j in visible {
        let other = &samples[j as usize];
        let (dx, dy) = (own.x - other.x, own.y - other.y);
        // A volume of 0 gives w = 0: the neighbour is skipped like one out of reach.
        let w = weight(dx * dx + dy * dy, r2max) * other.volume;
        if w > 0.0 {
            for (s, v) in sum.iter_mut().zip(other.stress) {
                *s += w * v;
            }
            total += w;
        }
    }
    Some(sum.map(|s| s / total))
}

/// The coarse-grained σ̄ at a point: the same bell-weighted mean over `seen` samples
/// that stand for blocks of particles (each at its centroid, with its total volume and
/// its volume-mean stress), the point's own block among them. `None` when no sample
/// has weight.
pub fn block_average(x: f64, y: f64, seen: &[u32], samples: &[Sample], radius: f64) -> Option<[f64; 4]> {
    let r2max = radius * radius;
    let (mut sum, mut total) = ([0.0; 4], 0.0);
    for &b in seen {
        let block = &samples[b as usize];
        let (dx, dy) = (x - block.x, y - block.y);
        // Out of reach or of volume 0, w = 0 adds exactly nothing: summed without a
        // branch (a quarter of the blocks within the list's reach lie beyond R).
        let w = weight(dx * dx + dy * dy, r2max) * block.volume;
        for (s, v) in sum.iter_mut().zip(block.stress) {
            *s += w * v;
        }
        total += w;
    }
    (total > 0.0).then(|| sum.map(|s| s / total))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fracture::principal_extremes;
    use crate::sph::NeighbourList;

    fn samples(x: &[f64], y: &[f64], volume: &[f64], stress: &[[f64; 4]]) -> Vec<Sample> {
        (0..x.len()).map(|i| Sample { x: x[i], y: y[i], volume: volume[i], stress: stress[i] }).collect()
    }

    /// Plane-strain mode-I tip field for K = 1 (tip at the origin, crack along −x).
    fn tip_field(x: f64, y: f64, nu: f64) -> [f64; 4] {
        let (r, t) = ((x * x + y * y).sqrt(), y.atan2(x));
        let k = 1.0 / (2.0 * std::f64::consts::PI * r).sqrt();
        let (s, c) = (0.5 * t).sin_cos();
        let (s3, c3) = (1.5 * t).sin_cos();
        let (sxx, syy) = (k * c * (1.0 - s * s3), k * c * (1.0 + s * s3));
        [sxx, syy, k * c * s * c3, nu * (sxx + syy)]
    }

    /// Bell-weighted average of the tip field over the unit disc centred at (cx, cy),
    /// hiding the points behind the crack (the segment from the centre crosses y = 0 at
    /// x < 0), midpoint rule on an n × n grid.
    fn disc_average(cx: f64, cy: f64, n: usize) -> [f64; 4] {
        let (mut sum, mut total) = ([0.0; 4], 0.0);
        for a in 0..n {
            for b in 0..n {
                let (u, v) = (((a as f64 + 0.5) / n as f64) * 2.0 - 1.0, ((b as f64 + 0.5) / n as f64) * 2.0 - 1.0);
                let (x, y) = (cx + u, cy + v);
                let hidden = cy * y < 0.0 && cx + u * cy / (cy - y) < 0.0;
                let w = weight(u * u + v * v, 1.0);
                // A sample on the tip itself (r = 0) is a point of measure zero.
                if w > 0.0 && !hidden && x * x + y * y > 1e-12 {
                    let s = tip_field(x, y, 0.2);
                    for c in 0..4 {
                        sum[c] += w * s[c];
                    }
                    total += w;
                }
            }
        }
        sum.map(|s| s / total)
    }

    /// The constant κ: the largest σ1 of the disc average is m·K/√R with
    /// m = √(κ/π). A factor 2 in κ (ℓ read as 2L) would move m by 41%.
    #[test]
    fn radius_reproduces_the_toughness_of_the_line_method() {
        let mut m: f64 = 0.0;
        for a in 0..7 {
            for b in 0..9 {
                let s = disc_average(0.25 + 0.025 * a as f64, 0.025 * b as f64, 300);
                m = m.max(principal_extremes(s).0);
            }
        }
        let expected = (RADIUS_PER_LENGTH / std::f64::consts::PI).sqrt();
        assert!((m - expected).abs() < 0.002, "m = {m}, κ gives {expected}");
        // At the tip itself the average is lower: the unloaded field behind it counts.
        let at_tip = principal_extremes(disc_average(0.0, 0.0, 300)).0;
        assert!(at_tip < 0.9 * m, "{at_tip} vs {m}");
    }

    fn lattice(n: usize) -> (Vec<f64>, Vec<f64>) {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for a in 0..n {
            for b in 0..n {
                x.push(a as f64);
                y.push(b as f64);
            }
        }
        (x, y)
    }

    #[test]
    fn a_uniform_field_averages_to_itself_and_excluded_particles_do_not_count() {
        let (x, y) = lattice(9);
        let n = x.len();
        let list = NeighbourList::build(&x, &y, 3.5, 0.25);
        let mut stress = vec![[1.0, -2.0, 0.5, 0.3]; n];
        let mut volume = vec![1.0; n];
        // A broken neighbour of the centre with a wild stress: left out.
        let centre = 4 * 9 + 4;
        stress[centre + 1] = [1e9; 4];
        volume[centre + 1] = 0.0;
        let field = samples(&x, &y, &volume, &stress);
        let s = averaged_stress(centre, list.of(centre), &field, 3.5).unwrap();
        for (a, b) in s.iter().zip([1.0, -2.0, 0.5, 0.3]) {
            assert!((a - b).abs() < 1e-12, "{s:?}");
        }
        assert!(averaged_stress(centre + 1, list.of(centre + 1), &field, 3.5).is_none());
    }

    #[test]
    fn the_average_smooths_a_peak_and_hidden_pairs_do_not_count() {
        let (x, y) = lattice(9);
        let n = x.len();
        let list = NeighbourList::build(&x, &y, 3.5, 0.25);
        let centre = 4 * 9 + 4;
        let mut stress = vec![[0.0; 4]; n];
        stress[centre] = [10.0, 0.0, 0.0, 0.0];
        let field = samples(&x, &y, &vec![1.0; n], &stress);
        let s = averaged_stress(centre, list.of(centre), &field, 3.5).unwrap();
        assert!(s[0] > 0.0 && s[0] < 2.0, "{s:?}");
        // With every neighbour hidden only the particle itself is left.
        let s = averaged_stress(centre, &[], &field, 3.5).unwrap();
        assert_eq!(s[0], 10.0);
    }

    #[test]
    fn bell_weight() {
        assert_eq!(weight(0.0, 4.0), 1.0);
        assert_eq!(weight(4.0, 4.0), 0.0);
        assert_eq!(weight(9.0, 4.0), 0.0);
        assert!((weight(1.0, 4.0) - 0.5625).abs() < 1e-15);
    }
}
