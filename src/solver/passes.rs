//! The loops of a step, written as gathers: each particle sums over its own neighbour
//! list in index order, so results do not depend on the thread count. They sum the
//! model's term lists (`effects`; each term's code is in `terms`): pass A (`rates`),
//! then `prepare` (wall stress, per-particle inputs), then pass B (`accelerations`).

use super::Model;
use super::effects::{BodyForce, Effects, Prepared};
use super::terms::{ForceContext, ForcePair, PairInputs, Rate, RatePair, RateSums};
use crate::physics::fracture::{PairMode, ParticleRates};
use crate::physics::hourglass::{self, DeformationGradient};
use crate::physics::kernel_correction::Moment;
use crate::physics::{momentum, walls};
use crate::sph::reduce::{for_each_particle, map_particles};
use crate::sph::{Kind, NeighbourList};

/// What every loop of a step reads: the model, its terms, the pairs.
#[derive(Clone, Copy)]
pub struct Pass<'a> {
    pub model: &'a Model,
    pub effects: &'a Effects,
    pub nl: &'a NeighbourList,
    /// Pair flags parallel to `nl.indices`: cut by a fissure (empty without fissures).
    pub cuts: &'a [bool],
    /// The hourglass control's reference coefficients parallel to `nl.indices`
    /// (`HourglassControl::reference_pairs`; empty without it).
    pub hourglass: &'a [crate::physics::hourglass::PairCoefficients],
    /// The current time step.
    pub dt: f64,
    /// Every pair is `Full`: no fracture model, or no particle broken and no pair cut
    /// (`Solver::intact`). Saves the pair-mode test per pair of an intact brittle body.
    pub intact: bool,
}

impl Pass<'_> {
    /// How the k-th stored pair (i, j) interacts (physics::fracture).
    #[inline(always)]
    pub fn mode(&self, k: usize, i: usize, j: usize) -> PairMode {
        let Some(fc) = self.model.fracture.as_ref().filter(|_| !self.intact) else { return PairMode::Full };
        let xi = &self.model.particles.xi;
        fc.pair_mode(!self.cuts.is_empty() && self.cuts[k], xi[i], xi[j])
    }

    /// `f(j, x_i − x_j, |x_i − x_j|²)` for i's pairs in the support that `keep` accepts, in list order.
    #[inline(always)]
    fn neighbours(&self, i: usize, keep: impl Fn(PairMode) -> bool, mut f: impl FnMut(usize, f64, f64, f64)) {
        let p = &self.model.particles;
        let support = self.model.kernel.support();
        for k in self.nl.offsets[i]..self.nl.offsets[i + 1] {
            let j = self.nl.indices[k] as usize;
            let (dx, dy) = (p.x[i] - p.x[j], p.y[i] - p.y[j]);
            let r2 = dx * dx + dy * dy;
            // The distance first: the skin's pairs need no pair-mode test.
            if r2 < support * support && keep(self.mode(k, i, j)) {
                f(j, dx, dy, r2);
            }
        }
    }

    /// Pass A over solid particles and fixed walls; roller walls get zero rates.
    pub fn rates(&self, out: &mut [Rate]) {
        let p = &self.model.particles;
        let uses_vol = self.effects.rates.contains(&super::effects::RateTerm::VelocityGradient);
        let vol = if uses_vol { map_particles(p.len(), |i| p.mass[i] / p.rho[i]) } else { Vec::new() };
        for_each_particle(out, |i, rate| {
            let rates = match &self.model.fracture {
                _ if !walls::integrates_stress(p, i) => ParticleRates::None,
                Some(fc) => fc.particle_rates(p.xi[i]),
                None => ParticleRates::Full,
            };
            *rate = match rates {
                ParticleRates::Full => self.gather_rates(&vol, i, false).1,
                ParticleRates::ContinuityOnly => self.gather_rates(&vol, i, true).1,
                ParticleRates::None => Rate::default(),
            };
        });
    }

    /// Particle i's pass-A sums and rates: over intact pairs with the model's rate
    /// terms, or (`damaged`) over all pairs with the damaged-contact ones.
    pub fn gather_rates(&self, vol: &[f64], i: usize, damaged: bool) -> (RateSums, Rate) {
        let p = &self.model.particles;
        let terms = if damaged { &self.effects.damaged_rate_set } else { &self.effects.rate_set };
        let (kernel, need_w) = (self.model.kernel, self.effects.rates_need_w());
        let inv_rho_i = 1.0 / p.rho[i];
        let mut s = RateSums::default();
        self.neighbours(
            i,
            |m| damaged || m == PairMode::Full,
            |j, dx, dy, r2| {
                let r = r2.sqrt();
                let (w, f) = if need_w { kernel.w_and_grad_factor(r) } else { (0.0, kernel.grad_factor(r)) };
                let (vx, vy) = walls::relative_velocity(p, &self.model.slip_velocity, i, j);
                let q = RatePair { i, j, dx, dy, w, gx: f * dx, gy: f * dy, vx, vy, inv_rho_i };
                terms.add(p, vol, &q, &mut s);
            },
        );
        let mut rate = Rate::default();
        terms.finish(p, i, &mut s, &mut rate);
        rate.density = s.drho;
        (s, rate)
    }

    /// Pass B's per-particle inputs at the current positions and stresses, from the
    /// model's `prepared` list (all but the wall stress, see `prepare`).
    pub fn pair_inputs(&self) -> PairInputs {
        let p = &self.model.particles;
        let (n, kernel) = (p.len(), self.model.kernel);
        let mut inputs = PairInputs::default();
        for prepared in &self.effects.prepared {
            match prepared {
                Prepared::WallStress => {}
                Prepared::StressOverRho2 => {
                    inputs.s_over_rho2 = map_particles(n, |i| momentum::stress_over_rho2(p.stress(i), p.rho[i]))
                }
                Prepared::ArtificialStress(a) => inputs.art = map_particles(n, |i| a.tensor(p.stress(i), p.rho[i])),
                Prepared::CorrectionMatrix => {
                    inputs.correction = map_particles(n, |i| {
                        let (mut m, inv_rho_i) = (Moment::default(), 1.0 / p.rho[i]);
                        self.neighbours(
                            i,
                            |m| m == PairMode::Full,
                            |j, dx, dy, r2| {
                                let f = kernel.grad_factor(r2.sqrt());
                                m.add(p.mass[j] * inv_rho_i, (dx, dy), (f * dx, f * dy));
                            },
                        );
                        m.correction_matrix()
                    })
                }
                Prepared::DeformationGradient => {
                    inputs.deformation = map_particles(n, |i| self.deformation_gradient(i))
                }
            }
        }
        inputs
    }

    /// F_i and Ḟ_i over the intact pairs to solid and fixed-wall neighbours
    /// (physics::hourglass); identity and 0 for walls. The support is that of the
    /// reference separation.
    fn deformation_gradient(&self, i: usize) -> hourglass::Gradients {
        let p = &self.model.particles;
        if p.kind[i] != Kind::Solid {
            return hourglass::IDENTITY;
        }
        let mut d = DeformationGradient::new(self.effects.hourglass_dashpot());
        for k in self.nl.offsets[i]..self.nl.offsets[i + 1] {
            let j = self.nl.indices[k] as usize;
            if walls::integrates_stress(p, j) && self.mode(k, i, j) == PairMode::Full {
                d.add_neighbour(p, &self.model.kernel, i, j);
            }
        }
        d.finish()
    }

    /// Pass B: acceleration of every solid particle (pair terms, then body forces);
    /// walls get zero (their motion is prescribed).
    pub fn accelerations(&self, inputs: &PairInputs, sound_speed: &[f64], out: &mut [[f64; 2]]) {
        let (p, c, g) = (&self.model.particles, self.force_context(inputs, sound_speed), self.model.gravity_vector());
        for_each_particle(out, |i, acc| {
            if p.kind[i] != Kind::Solid {
                *acc = [0.0; 2];
                return;
            }
            let [mut ax, mut ay] = self.pair_sum(&c, i, |_| true, 1.0);
            for b in &self.effects.body {
                let e = if let BodyForce::External = b { self.model.external[i] } else { g };
                ax += e[0];
                ay += e[1];
            }
            *acc = [ax, ay];
        });
    }

    fn force_context<'a>(&'a self, inputs: &'a PairInputs, sound_speed: &'a [f64]) -> ForceContext<'a> {
        let (m, need_w, cuts, hourglass, dt) =
            (self.model, self.effects.pairs_need_w(), self.cuts, self.hourglass, self.dt);
        let (p, kernel, slip, joints, fissures) =
            (&m.particles, m.kernel, &m.slip_velocity[..], m.joints.as_ref(), &m.fissures[..]);
        ForceContext { p, kernel, need_w, inputs, sound_speed, slip, cuts, hourglass, dt, joints, fissures }
    }

    /// The viscous hourglass control's acceleration of every solid particle from its
    /// intact pairs to solid neighbours (physics::hourglass; zero elsewhere), in list
    /// order: apart from pass B, because it is a damping (`ParticleUpdate::HourglassDashpot`).
    pub fn hourglass_dashpot(&self, inputs: &PairInputs, out: &mut [[f64; 2]]) {
        let p = &self.model.particles;
        let support = self.model.kernel.support();
        for_each_particle(out, |i, acc| {
            *acc = [0.0; 2];
            if p.kind[i] != Kind::Solid {
                return;
            }
            for k in self.nl.offsets[i]..self.nl.offsets[i + 1] {
                let j = self.nl.indices[k] as usize;
                let r2 = (p.x[i] - p.x[j]).powi(2) + (p.y[i] - p.y[j]).powi(2);
                if p.kind[j] != Kind::Solid || r2 >= support * support || self.mode(k, i, j) != PairMode::Full {
                    continue;
                }
                let dashpot = hourglass::PairCoefficients { spring: 0.0, ..self.hourglass[k] };
                let a = hourglass::HourglassControl::pair_acceleration(p, &inputs.deformation, dashpot, i, j);
                acc[0] += a[0];
                acc[1] += a[1];
            }
        });
    }

    /// Total force (per unit thickness) that the wall particles selected by `select`
    /// exert on the solid: Σ_i m_i Σ_{j selected} a_ij (platen reactions).
    pub fn wall_force(&self, inputs: &PairInputs, sound: &[f64], select: impl Fn(usize) -> bool + Sync) -> [f64; 2] {
        let p = &self.model.particles;
        let c = self.force_context(inputs, sound);
        let per = map_particles(p.len(), |i| {
            let on = |j: usize| p.kind[j] == Kind::Wall && select(j);
            if p.kind[i] == Kind::Solid { self.pair_sum(&c, i, on, p.mass[i]) } else { [0.0; 2] }
        });
        per.iter().fold([0.0; 2], |a, f| [a[0] + f[0], a[1] + f[1]])
    }

    /// Σ_j scale·a_ij over solid i's stored pairs to the neighbours j that `keep`
    /// accepts, in list order (scale 1 leaves every term as it is).
    #[inline(always)]
    fn pair_sum(&self, c: &ForceContext, i: usize, keep: impl Fn(usize) -> bool, scale: f64) -> [f64; 2] {
        let mut sum = [0.0; 2];
        for k in self.nl.offsets[i]..self.nl.offsets[i + 1] {
            let j = self.nl.indices[k] as usize;
            if keep(j) {
                let a = self.pair_acceleration(c, i, j, k);
                sum[0] += scale * a[0];
                sum[1] += scale * a[1];
            }
        }
        sum
    }

    /// The acceleration of solid i due to neighbour j, the k-th stored pair: the pair
    /// terms' tensor as m_j T·∇W (Eq. 7), their direct forces, and what a wall transmits.
    #[inline(always)]
    fn pair_acceleration(&self, c: &ForceContext, i: usize, j: usize, k: usize) -> [f64; 2] {
        let p = c.p;
        let (dx, dy) = (p.x[i] - p.x[j], p.y[i] - p.y[j]);
        let r2 = dx * dx + dy * dy;
        let support = c.kernel.support();
        if r2 >= support * support {
            return [0.0; 2];
        }
        let mode = self.mode(k, i, j);
        if mode == PairMode::Nothing {
            return [0.0; 2];
        }
        let (w, f) =
            if c.need_w { c.kernel.w_and_grad_factor(r2.sqrt()) } else { (0.0, c.kernel.grad_factor(r2.sqrt())) };
        let q = ForcePair { i, j, k, mode, dx, dy, r2, w, f, gx: f * dx, gy: f * dy };
        let mut t = [0.0; 3];
        self.effects.pair_set.tensor(c, &q, &mut t);
        let mut a = momentum::pair_acceleration(p.mass[j], t, q.gx, q.gy);
        self.effects.pair_set.force(c, &q, &mut a);
        walls::transmitted(p, j, a)
    }
}

/// Everything pass B reads per particle: the wall stress (in the model) and the inputs.
pub fn prepare(model: &mut Model, effects: &Effects, nl: &NeighbourList, cuts: &[bool], intact: bool) -> PairInputs {
    if effects.prepared.contains(&Prepared::WallStress) {
        let g = model.gravity_vector();
        walls::extrapolate(&mut model.particles, &mut model.slip_velocity, &model.kernel, g, nl);
    }
    Pass { model, effects, nl, cuts, hourglass: &[], dt: 0.0, intact }.pair_inputs()
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
#[path = "passes_tests.rs"]
mod tests;
