//! Elastic constants from the study's (E, ν): K = E/(3(1−2ν)), G = E/(2(1+ν)).

use crate::random::fissures::{Fissure, mark};
use crate::random::weibull::{Positions, heterogeneous_fields};
use crate::sph::{Kind, Particles, State};
use crate::study::schema::Material;
use crate::study::schema::{Heterogeneity, HeterogeneousProperty};
use std::collections::BTreeMap;
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    pub density: f64,
    pub bulk: f64,
    pub shear: f64,
}

impl Elastic {
    pub fn new(density: f64, youngs_modulus: f64, poisson_ratio: f64) -> Elastic {
        Elastic {
            density,
            bulk: youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)),
            shear: youngs_modulus / (2.0 * (1.0 + poisson_ratio)),
        }
    }

    pub fn from_material(m: &Material) -> Elastic {
        Elastic::new(m.density, m.youngs_modulus, m.poisson_ratio)
    }

    /// Bulk sound speed √(K/ρ0), the c0 of Gray et al.
    pub fn bulk_sound_speed(&self) -> f64 {
        (self.bulk / self.density).sqrt()
    }
}

/// Copies the material's strength onto every solid particle (angles to radians).
/// Missing keys (elastic material) leave the particle unbreakable.
pub fn assign_strength(p: &mut Particles, m: &Material) {
    for i in 0..p.len() {
        if p.kind[i] != Kind::Solid {
            continue;
        }
        if let Some(c) = m.cohesion {
            p.cohesion[i] = c;
        }
        if let Some(phi) = m.friction_angle {
            p.friction[i] = phi.to_radians();
        }
        if let Some(psi) = m.dilation_angle {
            p.dilation[i] = psi.to_radians();
        }
        if let Some(t) = m.tensile_strength {
            p.tensile[i] = t;
        }
    }
}

/// Eq. 14: each listed property of each solid particle drawn from its Weibull
/// distribution (random::weibull), in particle order, from the run seed's sub-streams;
/// with a correlation length, as a Weibull field in space over `bbox`, the body's box as
/// the study draws it (`Scene::extent`), which does not depend on the spacing: the same
/// seed gives a particle at the same place the same value at any spacing.
pub fn apply_heterogeneity(
    p: &mut Particles,
    spec: &Heterogeneity,
    m: &Material,
    bbox: [[f64; 2]; 2],
    seed: u64,
) -> anyhow::Result<()> {
    let solids: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let xs: Vec<f64> = solids.iter().map(|&i| p.x[i]).collect();
    let ys: Vec<f64> = solids.iter().map(|&i| p.y[i]).collect();
    let positions = Positions { x: &xs, y: &ys, bbox };
    let mut base = BTreeMap::new();
    for &prop in &spec.properties {
        let value = match prop {
            HeterogeneousProperty::YoungsModulus => m.youngs_modulus,
            HeterogeneousProperty::Cohesion => m.cohesion.unwrap_or(0.0),
            HeterogeneousProperty::TensileStrength => m.tensile_strength.unwrap_or(0.0),
            HeterogeneousProperty::FrictionAngle => m.friction_angle.unwrap_or(0.0),
        };
        base.insert(prop, vec![value; solids.len()]);
    }
    let fields =
        heterogeneous_fields(spec, &base, Some(positions), seed).map_err(|e| anyhow::anyhow!("heterogeneity: {e}"))?;
    for (prop, values) in fields {
        for (k, &i) in solids.iter().enumerate() {
            let v = values[k];
            match prop {
                HeterogeneousProperty::YoungsModulus => {
                    let e = Elastic::new(m.density, v, m.poisson_ratio);
                    p.bulk[i] = e.bulk;
                    p.shear[i] = e.shear;
                }
                HeterogeneousProperty::Cohesion => p.cohesion[i] = v,
                HeterogeneousProperty::TensileStrength => p.tensile[i] = v,
                HeterogeneousProperty::FrictionAngle => p.friction[i] = v.min(89.0).to_radians(),
            }
        }
    }
    Ok(())
}

/// RFGM step (3): solid particles within 1.1·dx of a fissure become fissure particles
/// with mark `xi`: 0 as in the paper (`fissures.band: void`), or 1 for rock with the
/// fissure as its weak plane (`joint`, physics::weak_plane), whose normal (that of the
/// nearest fissure) each keeps.
pub fn mark_fissures(p: &mut Particles, fissures: &[Fissure], dx: f64, xi: f64) {
    let marked = mark(fissures, &p.x, &p.y, dx);
    for (i, &m) in marked.iter().enumerate() {
        if m && p.kind[i] == Kind::Solid {
            p.xi[i] = xi;
            p.state[i] = State::Fissure;
            let (x, y) = (p.x[i], p.y[i]);
            let nearest = fissures
                .iter()
                .min_by(|a, b| a.distance_to(x, y).total_cmp(&b.distance_to(x, y)))
                .expect("a marked particle has a fissure");
            p.joint_normal[i] = nearest.normal();
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn moduli_from_youngs_and_poisson() {
        let e = super::Elastic::new(2000.0, 1.0e8, 0.25);
        assert!((e.bulk - 1.0e8 / 1.5).abs() < 1e-6);
        assert!((e.shear - 4.0e7).abs() < 1e-6);
    }
}
