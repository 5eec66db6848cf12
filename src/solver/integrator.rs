//! Kick–drift–kick leapfrog with one force evaluation per step.
//!
//! ```text
//! v½   = v + ½dt·a                  (damped semi-implicitly, physics::damping)
//! ρ, τ, e += dt · rates(x, v½)      (pass A), then p = EOS(ρ, e)
//! x   += dt·v½                      (solids and walls, walls at their prescribed v)
//! walls take the extrapolated stress; a = forces(x, σ, v½)  (pass B)
//! v    = v½ + ½dt·a
//! ```

use super::checks::{self, Divergence};
use super::constitutive;
use super::cuts;
use super::nonlocal::NonlocalNeighbours;
use super::passes::{self, Pass};
use super::terms::{PairInputs, Rate};
use super::{Effects, Model, timestep};
use crate::physics::damping::{self, BodyScale, Damper};
use crate::physics::fracture::PairMode;
use crate::physics::{joint_contact, walls};
use crate::sph::reduce::{self, for_each_particle, map_particles};
use crate::sph::{Kind, NeighbourList, neighbours, shepard};
use rayon::prelude::*;

#[derive(Clone)]
pub struct Solver {
    pub model: Model,
    pub effects: Effects,
    pub nl: NeighbourList,
    /// Pair flags parallel to `nl.indices`: cut by a fissure (empty without fissures).
    cuts: Vec<bool>,
    /// Whether any of `cuts` is set (kept with them).
    any_cut: bool,
    /// The hourglass control's reference coefficient of every stored pair (empty
    /// without it), rebuilt with the neighbour list.
    hourglass: Vec<crate::physics::hourglass::PairCoefficients>,
    near_fissures: Vec<Vec<u32>>,
    /// The nonlocal strength's averaging neighbours (only when asked for).
    nonlocal: Option<NonlocalNeighbours>,
    pub time: f64,
    pub step: u64,
    pub dt: f64,
    /// Net acceleration (internal + gravity) of each particle at the current state.
    pub acc: Vec<[f64; 2]>,
    /// The viscous hourglass control's acceleration (empty without it): a damping,
    /// applied in the kick and left out of `acc` and so of the unbalanced force.
    dashpot: Vec<[f64; 2]>,
    rates: Vec<Rate>,
    /// Pass B's per-particle inputs at the current positions and stresses (and, for the
    /// hourglass dashpot, velocities), kept for `wall_force`.
    inputs: PairInputs,
    sound_speed: Vec<f64>,
    damper: Damper,
    /// Neighbour pairs visited so far (both passes), for the cost figures.
    pub pair_visits: u64,
    /// Nonlocal averages formed so far (the rest were bounded away), for the cost figures.
    pub averages_formed: u64,
    dt_first: f64,
}

/// The unbalanced force at rest ([`Solver::unbalanced_force_at_rest`]), as ratios to
/// the acting gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtRest {
    /// RMS of the kernel-averaged acceleration: the load-carrying field.
    pub field: f64,
    /// RMS of the particles' own accelerations (zero-energy modes included).
    pub particles: f64,
}

/// One particle's new state from `update_state`.
#[derive(Clone, Default)]
struct Updated {
    rho: f64,
    p: f64,
    txx: f64,
    tyy: f64,
    txy: f64,
    e: f64,
    shift: f64,
    failure: Option<crate::physics::fracture::Failure>,
}

impl Solver {
    /// Sorts the particles by cell (for memory locality), builds the neighbour lists and
    /// evaluates the initial accelerations.
    pub fn new(mut model: Model) -> Solver {
        let order = neighbours::cell_order(&model.particles.x, &model.particles.y, model.kernel.support());
        model.permute(&order);
        let skin = 0.25 * model.dx;
        let nl = NeighbourList::build(&model.particles.x, &model.particles.y, model.kernel.support(), skin);
        let n = model.particles.len();
        let p = &model.particles;
        let sound_speed = (0..n).map(|i| ((p.bulk[i] + 4.0 * p.shear[i] / 3.0) / p.rho0[i]).sqrt()).collect();
        let effects = Effects::of(&model);
        let model_damping = model.damping;
        let near_fissures = if model.fissures.is_empty() {
            Vec::new()
        } else {
            cuts::near_fissures(&model.particles, &model.fissures, nl.radius)
        };
        let cuts = if model.fissures.is_empty() {
            Vec::new()
        } else {
            cuts::pair_cuts(&nl, &model.particles, &near_fissures, &model.fissures)
        };
        let nonlocal =
            NonlocalNeighbours::of(&model, effects.nonlocal_length(), effects.nonlocal_block().unwrap_or(1), skin);
        let hourglass = model.hourglass.map_or(Vec::new(), |h| h.reference_pairs(&model.particles, &model.kernel, &nl));
        if let Some(jc) = &mut model.joints {
            // The particles were just reordered: no earlier history applies.
            jc.state = Default::default();
            jc.state.follow(&nl, &model.particles, &near_fissures, &model.fissures);
        }
        let any_cut = cuts.iter().any(|&c| c);
        let mut solver = Solver {
            model,
            nonlocal,
            effects,
            nl,
            cuts,
            any_cut,
            hourglass,
            near_fissures,
            time: 0.0,
            step: 0,
            dt: 0.0,
            acc: vec![[0.0; 2]; n],
            dashpot: Vec::new(),
            rates: vec![Rate::default(); n],
            inputs: PairInputs::default(),
            sound_speed,
            damper: Damper::new(model_damping),
            pair_visits: 0,
            averages_formed: 0,
            dt_first: 0.0,
        };
        solver.evaluate_forces();
        solver.dt = solver.stable_dt();
        solver.dt_first = solver.dt;
        solver
    }

    /// Pairs in the nonlocal strength's averaging list (0 without one).
    pub fn averaging_pairs(&self) -> usize {
        self.nonlocal.as_ref().map_or(0, |n| n.pairs())
    }

    /// Averages every particle over blocks even where the bound shows it cannot fail
    /// (`physics::failure_bound`): the same verdicts at the cost of before, for the bench.
    pub fn average_without_bound(&mut self) {
        if let Some(n) = &mut self.nonlocal {
            n.bounded = false;
        }
    }

    fn stable_dt(&self) -> f64 {
        let p = &self.model.particles;
        // The joint contact's normal spring is stiffer than the pressure it adds to.
        let cfl = if self.model.joints.is_some() { self.model.cfl.min(joint_contact::MAX_CFL) } else { self.model.cfl };
        timestep::stable_dt(cfl, self.model.kernel.h, self.model.wave_speed, &p.vx, &p.vy, &self.acc)
    }

    /// The loops' view of the current state.
    fn pass(&self) -> Pass<'_> {
        let (cuts, hourglass, intact) = (&self.cuts, &self.hourglass, self.intact());
        Pass { model: &self.model, effects: &self.effects, nl: &self.nl, cuts, hourglass, dt: self.dt, intact }
    }

    /// The nonlocal strength's averaging (`None` without one).
    pub(super) fn nonlocal(&self) -> Option<&NonlocalNeighbours> {
        self.nonlocal.as_ref()
    }

    /// Whether the k-th stored pair (i, j) interacts as intact rock (no fissure cuts it,
    /// no crack breaks it: `PairMode::Full`).
    pub fn pair_is_intact(&self, k: usize, i: usize, j: usize) -> bool {
        self.pass().mode(k, i, j) == crate::physics::fracture::PairMode::Full
    }

    /// Whether a fissure cuts any stored pair.
    pub(super) fn any_cut(&self) -> bool {
        self.any_cut
    }

    /// Every pair interacts as intact material (`PairMode::Full`): no fracture model,
    /// or no fissure cuts a pair and no particle is broken (ξ = 1 everywhere).
    fn intact(&self) -> bool {
        self.model.fracture.is_none() || (!self.any_cut && self.model.particles.xi.iter().all(|&xi| xi == 1.0))
    }

    /// Wall stress and pass B's inputs, then pass B.
    pub fn evaluate_forces(&mut self) {
        let intact = self.intact();
        self.inputs = passes::prepare(&mut self.model, &self.effects, &self.nl, &self.cuts, intact);
        let mut acc = std::mem::take(&mut self.acc);
        self.pass().accelerations(&self.inputs, &self.sound_speed, &mut acc);
        self.acc = acc;
        if self.effects.hourglass_dashpot() {
            let mut dashpot = std::mem::take(&mut self.dashpot);
            dashpot.resize(self.acc.len(), [0.0; 2]);
            self.pass().hourglass_dashpot(&self.inputs, &mut dashpot);
            self.dashpot = dashpot;
        }
        self.pair_visits += self.nl.pairs() as u64;
    }

    /// After positions or stresses were changed from outside the step (the scaled start
    /// of a gravity level, `stability::start`): neighbour lists, fissure cuts, forces and
    /// the time step follow the new state.
    pub fn state_changed(&mut self) {
        let rebuilt = self.update_neighbours();
        // The joints' applied forces from the history as it now is (capped, and the
        // dashpot from the current velocities): no slip over a step of length 0.
        self.update_joints(rebuilt, 0.0);
        self.evaluate_forces();
        self.dt = self.stable_dt();
    }

    /// Updates the Verlet list and, after a rebuild, everything indexed by it (the
    /// fissure cuts, the nonlocal averaging list); true when it was rebuilt. The joint
    /// history follows the list in `update_joints` / `state_changed`: a rebuild it
    /// missed would leave it indexed by the old list.
    fn update_neighbours(&mut self) -> bool {
        let rebuilt = self.nl.update(&self.model.particles.x, &self.model.particles.y);
        if rebuilt {
            if !self.model.fissures.is_empty() {
                self.cuts = cuts::pair_cuts(&self.nl, &self.model.particles, &self.near_fissures, &self.model.fissures);
                self.any_cut = self.cuts.iter().any(|&c| c);
            }
            if let Some(n) = &mut self.nonlocal {
                n.rebuild(&self.model);
            }
            if let Some(h) = self.model.hourglass {
                self.hourglass = h.reference_pairs(&self.model.particles, &self.model.kernel, &self.nl);
            }
        }
        rebuilt
    }

    fn body_scale(&self) -> BodyScale {
        BodyScale { wave_speed: self.model.wave_speed, length: self.model.body_length }
    }

    /// Marks the current state as the start of a relaxation (adaptive damping measures
    /// the lowest frequency from the displacement since here), damped as
    /// `model.damping` now says (a stability analysis damps its elastic geostatic step
    /// apart, `analysis.geostatic_damping`).
    pub fn begin_relaxation(&mut self) {
        self.damper.policy = self.model.damping;
        let body = self.body_scale();
        self.damper.begin(&self.model.particles, &self.acc, body);
    }

    /// Ends quasi-static damping (dynamic runs).
    pub fn end_relaxation(&mut self) {
        self.damper.end();
    }

    /// Current damping coefficient c (1/s).
    pub fn damping_coefficient(&self) -> f64 {
        self.damper.coefficient
    }

    /// Sets the current damping coefficient c (1/s) by hand (tests driving a relaxation
    /// themselves; the damping policy may change it again after a step).
    pub fn set_damping_coefficient(&mut self, c: f64) {
        self.damper.coefficient = c;
    }

    pub fn kinetic_energy(&self) -> f64 {
        damping::kinetic_energy(&self.model.particles)
    }

    /// Elastic strain energy Σ V_i [p²/(2K) + τ:τ/(4G)] over the solid.
    pub fn strain_energy(&self) -> f64 {
        let p = &self.model.particles;
        reduce::sum(p.len(), |i| {
            if p.kind[i] != Kind::Solid {
                return 0.0;
            }
            let (txx, tyy, txy) = (p.txx[i], p.tyy[i], p.txy[i]);
            let tzz = -txx - tyy;
            let tt = txx * txx + tyy * tyy + 2.0 * txy * txy + tzz * tzz;
            p.mass[i] / p.rho[i] * (p.p[i] * p.p[i] / (2.0 * p.bulk[i]) + tt / (4.0 * p.shear[i]))
        })
    }

    /// RMS net acceleration over the body (the solid particles that are not
    /// [`debris`](Self::debris)), relative to the acting gravity: the unbalanced-force
    /// ratio used as the equilibrium criterion.
    pub fn unbalanced_force_ratio(&self) -> f64 {
        let p = &self.model.particles;
        let debris = self.debris();
        let in_body = |i: usize| p.kind[i] == Kind::Solid && !debris[i];
        let (acc, mass) = (&self.acc, &p.mass);
        let num = reduce::sum(p.len(), |i| {
            if in_body(i) { mass[i] * (acc[i][0] * acc[i][0] + acc[i][1] * acc[i][1]) } else { 0.0 }
        });
        let den = reduce::sum(p.len(), |i| if in_body(i) { mass[i] } else { 0.0 });
        let g = self.model.gravity * self.model.gravity_factor;
        if den == 0.0 {
            return 0.0;
        }
        (num / den).sqrt() / if g > 0.0 { g } else { 1.0 }
    }

    /// The unbalanced force of the current positions and stresses *at rest*: with every
    /// solid velocity set to zero, so without the forces that vanish at rest (the
    /// artificial viscosity; the damping and the hourglass dashpot are never counted).
    /// [`unbalanced_force_ratio`](Self::unbalanced_force_ratio) counts the viscosity, so
    /// a body that still creeps can pass it with the viscosity holding part of its load.
    ///
    /// Two figures, as ratios to the acting gravity: `field`, the RMS of the at-rest
    /// acceleration averaged over each particle's kernel (Shepard, over its solid
    /// neighbours), and `particles`, the RMS of the particles' own. Most of the
    /// difference is the zero-energy (checkerboard) modes of particle integration,
    /// which the average removes (a (−1)^(i+j) pattern on the lattice to 0.1% with the
    /// cubic spline at h = 1.3 dx) and which carry no load: 59–86% of a converged
    /// vertical cut's at-rest force is that pattern, the smooth part 2–5% (README "What
    /// converged means"). One force evaluation; the state (velocities, forces, wall
    /// fields) is restored bit for bit.
    pub fn unbalanced_force_at_rest(&mut self) -> AtRest {
        let (vx, vy) = (self.model.particles.vx.clone(), self.model.particles.vy.clone());
        let (acc, slip, dashpot, visits) =
            (self.acc.clone(), self.model.slip_velocity.clone(), self.dashpot.clone(), self.pair_visits);
        let inputs = std::mem::take(&mut self.inputs);
        for i in 0..vx.len() {
            if self.model.particles.kind[i] == Kind::Solid {
                self.model.particles.vx[i] = 0.0;
                self.model.particles.vy[i] = 0.0;
            }
        }
        self.evaluate_forces();
        let r = AtRest { field: self.averaged_force_ratio(), particles: self.unbalanced_force_ratio() };
        self.model.particles.vx = vx;
        self.model.particles.vy = vy;
        self.acc = acc;
        self.model.slip_velocity = slip;
        self.dashpot = dashpot;
        self.inputs = inputs;
        self.pair_visits = visits;
        r
    }

    /// RMS over the body of the Shepard average of `acc` over each particle's solid
    /// neighbours (itself included), relative to the acting gravity.
    fn averaged_force_ratio(&self) -> f64 {
        let p = &self.model.particles;
        let debris = self.debris();
        let (kernel, acc, nl) = (&self.model.kernel, &self.acc, &self.nl);
        let averaged = map_particles(p.len(), |i| {
            if p.kind[i] != Kind::Solid || debris[i] {
                return [0.0; 2];
            }
            shepard::solid_average(p, kernel, nl, i, |j| acc[j])
        });
        let in_body = |i: usize| p.kind[i] == Kind::Solid && !debris[i];
        let num = reduce::sum(p.len(), |i| {
            if in_body(i) { p.mass[i] * (averaged[i][0].powi(2) + averaged[i][1].powi(2)) } else { 0.0 }
        });
        let den = reduce::sum(p.len(), |i| if in_body(i) { p.mass[i] } else { 0.0 });
        let g = self.model.gravity * self.model.gravity_factor;
        if den == 0.0 {
            return 0.0;
        }
        (num / den).sqrt() / if g > 0.0 { g } else { 1.0 }
    }

    /// Kinetic energy of the body (debris left out), for the equilibrium criterion.
    pub fn body_kinetic_energy(&self) -> f64 {
        let p = &self.model.particles;
        let debris = self.debris();
        reduce::sum(p.len(), |i| {
            if p.kind[i] == Kind::Solid && !debris[i] {
                0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i])
            } else {
                0.0
            }
        })
    }

    /// Solid particles that the body does not hold: debris in free flight, with no other
    /// particle within the kernel support (rock that came off the face, or fell past the
    /// end of the section and falls for ever), and loose blocks of one particle, ξ = 1
    /// but every pair within the support cut by a fissure (a sliver between a fissure
    /// and the face, or between two fissures, that ravels down the face on the joint
    /// contact alone). Counted in the equilibrium criterion, either keeps a body that is
    /// at rest from ever converging: the first falls with g for ever, the second rolls
    /// down a 60° face (the quickstart's levels ran to `run.max_steps` that way with
    /// one such particle 6 m below where it started). Debris is back in the body as soon
    /// as it lands on something; a loose block when it rests on a wall, or holds to one
    /// of its first neighbours by an uncut pair. Broken particles (ξ = 0) touch by
    /// contact alone by design and are never loose: a broken mass that still flows is
    /// the body failing.
    pub fn debris(&self) -> Vec<bool> {
        let p = &self.model.particles;
        let support2 = self.model.kernel.support().powi(2);
        let fc = self.model.fracture;
        let (nl, cuts) = (&self.nl, &self.cuts);
        map_particles(p.len(), |i| {
            if p.kind[i] != Kind::Solid {
                return false;
            }
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                let j = nl.indices[k] as usize;
                if j == i || (p.x[i] - p.x[j]).powi(2) + (p.y[i] - p.y[j]).powi(2) >= support2 {
                    continue;
                }
                // A bond is an uncut pair of particles that were neighbours to begin with;
                // a loose particle that rolls against new ones interacts with them fully
                // (SPH), but the body does not hold it by that.
                let was_neighbour = (p.x_ref[i] - p.x_ref[j]).powi(2) + (p.y_ref[i] - p.y_ref[j]).powi(2) < support2;
                let cut = !cuts.is_empty() && cuts[k];
                let held = fc.is_none_or(|f| {
                    f.pair_mode(cut, p.xi[i], p.xi[j]) == PairMode::Full && (was_neighbour || p.kind[j] != Kind::Solid)
                });
                if held || p.xi[i] == 0.0 {
                    return false;
                }
            }
            true
        })
    }

    /// One step. On divergence the state is left as it was found broken.
    pub fn advance(&mut self) -> Result<(), Divergence> {
        let dt = self.stable_dt();
        if !(dt.is_finite() && dt > 1e-3 * self.dt_first) {
            return Err(Divergence {
                step: self.step,
                time: self.time,
                message: format!(
                    "step {}: time step collapsed to {dt:.3e} s (first step {:.3e} s)",
                    self.step, self.dt_first
                ),
            });
        }
        self.dt = dt;
        let half = 0.5 * dt;
        self.kick(half);

        let mut rates = std::mem::take(&mut self.rates);
        self.pass().rates(&mut rates);
        self.rates = rates;
        self.pair_visits += self.nl.pairs() as u64;
        self.update_state(dt);

        self.drift(dt);
        let rebuilt = self.update_neighbours();
        self.update_joints(rebuilt, dt);
        self.evaluate_forces();
        self.kick(half);

        let body = self.body_scale();
        self.damper.after_step(&mut self.model.particles, &self.acc, self.dt, body);
        self.time += dt;
        self.step += 1;
        checks::check_particles(&self.model.particles, self.step, self.time)
    }

    /// The joint contact's shear history (physics::joint_contact): carried over a
    /// neighbour-list rebuild, then advanced by the step's relative velocities v½.
    fn update_joints(&mut self, rebuilt: bool, dt: f64) {
        let Some(mut jc) = self.model.joints.take() else { return };
        let m = &self.model;
        if rebuilt {
            jc.state.follow(&self.nl, &m.particles, &self.near_fissures, &m.fissures);
        }
        // Intact rock that no fissure cuts has no contact pair: skip the pair walk
        // (most of a brittle run's steps before the first crack).
        if self.intact() {
            joint_contact::rest(&mut jc);
            self.model.joints = Some(jc);
            return;
        }
        let pass = self.pass();
        let contact = |k: usize, i: usize, j: usize| {
            m.particles.kind[i] == Kind::Solid
                && m.particles.kind[j] == Kind::Solid
                && pass.mode(k, i, j) == PairMode::Contact
        };
        let inputs = joint_contact::StepInputs {
            fissures: &m.fissures,
            kernel: m.kernel,
            viscosity: m.viscosity.as_ref(),
            sound_speed: &self.sound_speed,
            dt,
            strength_factor: m.material_limits.then_some(m.strength_factor),
        };
        joint_contact::update_shear(&mut jc, &m.particles, &self.nl, &inputs, contact);
        self.model.joints = Some(jc);
    }

    fn kick(&mut self, half: f64) {
        let c = self.damper.coefficient;
        let local = self.damper.local_fraction();
        let p = &mut self.model.particles;
        let (acc, dashpot) = (&self.acc, &self.dashpot);
        (p.vx.par_iter_mut(), p.vy.par_iter_mut(), p.kind.par_iter()).into_par_iter().enumerate().for_each(
            |(i, (vx, vy, kind))| {
                if *kind == Kind::Solid {
                    let [ax, ay] = if dashpot.is_empty() {
                        acc[i]
                    } else {
                        [acc[i][0] + dashpot[i][0], acc[i][1] + dashpot[i][1]]
                    };
                    if let Some(alpha) = local {
                        *vx = damping::local_kick(*vx, ax, half, alpha);
                        *vy = damping::local_kick(*vy, ay, half, alpha);
                    } else {
                        *vx = damping::damped_kick(*vx, ax, half, c);
                        *vy = damping::damped_kick(*vy, ay, half, c);
                    }
                }
            },
        );
    }

    /// ρ, τ, e from the pass-A rates, the equation of state, then the material's
    /// correction (plastic return or fracture check; a nonlocal strength is judged after
    /// the loop, on the averaged stress of the updated state). Failures found in parallel are
    /// applied afterwards in index order.
    fn update_state(&mut self, dt: f64) {
        let eos = self.model.eos;
        let energy = self.effects.energy();
        let model = &self.model;
        let rates = &self.rates;
        let p = &model.particles;
        let updated: Vec<Option<Updated>> = map_particles(p.len(), |i| {
            if !walls::integrates_stress(p, i) {
                return None;
            }
            let r = rates[i];
            let rho = p.rho[i] + dt * r.density;
            let [dtxx, dtyy, dtxy] = r.stress;
            let (mut txx, mut tyy, mut txy) = (p.txx[i] + dt * dtxx, p.tyy[i] + dt * dtyy, p.txy[i] + dt * dtxy);
            let e = if energy { p.e[i] + dt * r.energy } else { p.e[i] };
            let mut shift = p.p_shift[i];
            let mut pressure = [eos.pressure(p.bulk[i], rho, p.rho0[i], e) + shift];
            let failure = if p.is_fixed_wall(i) {
                None
            } else {
                constitutive::correct(model, i, &mut pressure, &mut txx, &mut tyy, &mut txy, &mut shift, p.xi[i])
            };
            Some(Updated { rho, p: pressure[0], txx, tyy, txy, e, shift, failure })
        });
        let (time, factor) = (self.time + dt, self.model.gravity_factor * self.model.strength_factor);
        let p = &mut self.model.particles;
        let mut failed = Vec::new();
        for (i, u) in updated.into_iter().enumerate() {
            let Some(u) = u else { continue };
            p.rho[i] = u.rho;
            p.p[i] = u.p;
            p.txx[i] = u.txx;
            p.tyy[i] = u.tyy;
            p.txy[i] = u.txy;
            p.e[i] = u.e;
            p.p_shift[i] = u.shift;
            if let Some(f) = u.failure {
                failed.push((i, f));
            }
        }
        if let Some(n) = &self.nonlocal {
            let (found, formed) = n.failures(&self.model);
            failed.extend(found);
            self.averages_formed += formed;
        }
        for (i, f) in failed {
            constitutive::mark_failed(&mut self.model, i, f, time, factor);
        }
    }

    /// Positions move with v½ plus the XSPH correction from pass A (solids only).
    fn drift(&mut self, dt: f64) {
        let p = &mut self.model.particles;
        let (vx, vy, rates) = (&p.vx, &p.vy, &self.rates);
        for_each_particle(&mut p.x, |i, x| *x += dt * (vx[i] + rates[i].shift[0]));
        for_each_particle(&mut p.y, |i, y| *y += dt * (vy[i] + rates[i].shift[1]));
    }

    /// Force (per unit thickness) that the walls selected by `select` exert on the solid.
    pub fn wall_force(&self, select: impl Fn(usize) -> bool + Sync) -> [f64; 2] {
        self.pass().wall_force(&self.inputs, &self.sound_speed, select)
    }

    /// The pairs (i, j), i < j, within the kernel support that interact as intact
    /// material: not cut by a fissure and not broken by ξ (for checks and tests).
    pub fn intact_pairs(&self) -> Vec<(usize, usize)> {
        let p = &self.model.particles;
        let support2 = self.model.kernel.support().powi(2);
        let mut pairs = Vec::new();
        for i in 0..p.len() {
            for k in self.nl.offsets[i]..self.nl.offsets[i + 1] {
                let j = self.nl.indices[k] as usize;
                let r2 = (p.x[i] - p.x[j]).powi(2) + (p.y[i] - p.y[j]).powi(2);
                if i < j && r2 < support2 && self.pass().mode(k, i, j) == PairMode::Full {
                    pairs.push((i, j));
                }
            }
        }
        pairs
    }

    /// Displacement of a monitor since the start.
    pub fn monitor_displacement(&self, k: usize) -> [f64; 2] {
        let i = self.model.monitors[k].particle;
        let p = &self.model.particles;
        [p.x[i] - p.x_ref[i], p.y[i] - p.y_ref[i]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fracture::{Coupling, DamagedContact, FractureCoupling};
    use crate::random::fissures::Fissure;

    /// A plate whose free-end bottom corner particle a fissure cuts off: that particle
    /// (and only it) is debris; broken (ξ = 0) particles touching the body never are.
    #[test]
    fn a_particle_that_fissures_cut_off_is_debris_and_a_broken_one_is_not() {
        let study = crate::run::bench::plate_study(400);
        let mut m = crate::scene::build(&study, 1).unwrap().model;
        m.fracture = Some(FractureCoupling { coupling: Coupling::Pairwise, damaged: DamagedContact::Contact });
        let p = &m.particles;
        let solid = |i: &usize| p.kind[*i] == Kind::Solid;
        let x_max = (0..p.len()).filter(solid).map(|i| p.x[i]).fold(f64::MIN, f64::max);
        let y_min = (0..p.len()).filter(solid).map(|i| p.y[i]).fold(f64::MAX, f64::min);
        let corner = (0..p.len()).find(|&i| solid(&i) && p.x[i] == x_max && p.y[i] == y_min).unwrap();
        let (cx, cy) = (p.x[corner], p.y[corner]);
        let before = Solver::new(m.clone()).debris();
        assert!(before.iter().all(|&d| !d), "nothing is loose without the fissure");
        // The line (x − x_max) − (y − y_min) = −0.6 dx separates the corner from every
        // other lattice point (all at ≤ −dx in that measure).
        let d = 0.6 * m.dx;
        let (x0, y0, x1, y1) = (cx - d - 1.0, cy - 1.0, cx - d + 1.0, cy + 1.0);
        m.fissures = vec![Fissure { x0, y0, x1, y1, length: (x1 - x0).hypot(y1 - y0), dip: 45.0 }];
        let mut solver = Solver::new(m);
        let debris = solver.debris();
        let p = &solver.model.particles;
        let loose: Vec<usize> = (0..p.len()).filter(|&i| debris[i]).collect();
        assert_eq!(loose.len(), 1, "{loose:?}");
        assert!(p.x[loose[0]] == cx && p.y[loose[0]] == cy);
        // A broken particle in the body touches it by contact alone, and is not loose.
        let inner =
            (0..p.len()).find(|&i| p.kind[i] == Kind::Solid && p.x[i] < cx - 0.05 && p.y[i] > cy + 0.005).unwrap();
        solver.model.particles.xi[inner] = 0.0;
        assert!(!solver.debris()[inner]);
    }

    /// The kernel average of the at-rest force removes a checkerboard (−1)^(i+j) on the
    /// lattice (the zero-energy modes) and keeps a smooth field: on a plate 45 particles
    /// thick, a checkerboard under a smooth envelope that vanishes at the edges (where
    /// the pattern cannot balance) averages to under 1% of its RMS, a uniform force to
    /// itself exactly.
    #[test]
    fn the_kernel_average_removes_a_checkerboard_and_keeps_a_uniform_force() {
        let study = crate::run::bench::plate_study(20_000);
        let mut solver = Solver::new(crate::scene::build(&study, 1).unwrap().model);
        solver.model.gravity = 9.81;
        solver.model.gravity_factor = 1.0;
        let (p, dx) = (&solver.model.particles, solver.model.dx);
        let solid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
        let range = |v: &[f64]| solid.iter().fold((f64::MAX, f64::MIN), |(a, b), &i| (a.min(v[i]), b.max(v[i])));
        let ((x0, x1), (y0, y1)) = (range(&p.x_ref), range(&p.y_ref));
        let envelope = |i: usize| {
            let pi = std::f64::consts::PI;
            ((pi * (p.x_ref[i] - x0) / (x1 - x0)).sin() * (pi * (p.y_ref[i] - y0) / (y1 - y0)).sin()).max(0.0)
        };
        let sign = |i: usize| {
            let (a, b) = (((p.x_ref[i] - x0) / dx).round() as i64, ((p.y_ref[i] - y0) / dx).round() as i64);
            if (a + b).rem_euclid(2) == 0 { 1.0 } else { -1.0 }
        };
        let checker: Vec<[f64; 2]> = (0..p.len()).map(|i| [0.0, 9.81 * sign(i) * envelope(i)]).collect();
        solver.acc = checker;
        let (raw, averaged) = (solver.unbalanced_force_ratio(), solver.averaged_force_ratio());
        assert!(raw > 0.2 && averaged < 0.01 * raw, "checkerboard of RMS {raw} g averaged to {averaged} g");
        solver.acc = vec![[9.81 * 0.6, 9.81 * 0.8]; solver.acc.len()];
        assert!((solver.averaged_force_ratio() - 1.0).abs() < 1e-9);
    }
}
