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
use super::passes::{self, Rate};
use super::{Effects, Model, timestep};
use crate::physics::{damping, joint_contact};
use crate::sph::{Kind, NeighbourList, neighbours, reduce};
use crate::study::schema::Damping;
use rayon::prelude::*;

#[derive(Clone)]
pub struct Solver {
    pub model: Model,
    pub effects: Effects,
    pub nl: NeighbourList,
    /// Pair flags parallel to `nl.indices`: cut by a fissure (empty without fissures).
    cuts: Vec<bool>,
    near_fissures: Vec<Vec<u32>>,
    pub time: f64,
    pub step: u64,
    pub dt: f64,
    /// Net acceleration (internal + gravity) of each particle at the current state.
    pub acc: Vec<[f64; 2]>,
    rates: Vec<Rate>,
    /// Pass B's per-particle inputs at the current positions and stresses (they do not
    /// depend on velocities), kept for `wall_force`.
    inputs: passes::PairInputs,
    sound_speed: Vec<f64>,
    /// Current damping coefficient c (1/s).
    pub damping_coefficient: f64,
    relax_ref: Option<RelaxReference>,
    ke_prev: f64,
    /// Neighbour pairs visited so far (both passes), for the cost figures.
    pub pair_visits: u64,
    dt_first: f64,
}

/// One particle's new state from `update_state`.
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

/// State at the start of a relaxation, for the Rayleigh-quotient frequency estimate.
#[derive(Clone)]
struct RelaxReference {
    x: Vec<f64>,
    y: Vec<f64>,
    acc: Vec<[f64; 2]>,
}

impl Solver {
    /// Sorts the particles by cell (for memory locality), builds the neighbour lists and
    /// evaluates the initial accelerations.
    pub fn new(mut model: Model) -> Solver {
        let order = neighbours::cell_order(&model.particles.x, &model.particles.y, model.kernel.support());
        model.particles.permute(&order);
        for m in &mut model.monitors {
            m.particle = order.iter().position(|&o| o == m.particle).expect("monitor particle exists");
        }
        let skin = 0.25 * model.dx;
        let nl = NeighbourList::build(&model.particles.x, &model.particles.y, model.kernel.support(), skin);
        let n = model.particles.len();
        let p = &model.particles;
        let sound_speed = (0..n).map(|i| ((p.bulk[i] + 4.0 * p.shear[i] / 3.0) / p.rho0[i]).sqrt()).collect();
        let effects = Effects::of(&model);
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
        if let Some(jc) = &mut model.joints {
            // The particles were just reordered: no earlier history applies.
            jc.state = Default::default();
            jc.state.follow(&nl, &model.particles, &near_fissures, &model.fissures);
        }
        let mut solver = Solver {
            model,
            effects,
            nl,
            cuts,
            near_fissures,
            time: 0.0,
            step: 0,
            dt: 0.0,
            acc: vec![[0.0; 2]; n],
            rates: vec![[0.0; 7]; n],
            inputs: passes::PairInputs::default(),
            sound_speed,
            damping_coefficient: 0.0,
            relax_ref: None,
            ke_prev: 0.0,
            pair_visits: 0,
            dt_first: 0.0,
        };
        solver.evaluate_forces();
        solver.dt = solver.stable_dt();
        solver.dt_first = solver.dt;
        solver
    }

    fn stable_dt(&self) -> f64 {
        let p = &self.model.particles;
        timestep::stable_dt(self.model.cfl, self.model.kernel.h, self.model.wave_speed, &p.vx, &p.vy, &self.acc)
    }

    /// Wall stress, then pass B.
    pub fn evaluate_forces(&mut self) {
        if self.effects.walls {
            passes::wall_stress(&mut self.model, &self.nl);
        }
        self.inputs = passes::pair_inputs(&self.model, &self.nl, &self.cuts);
        passes::accelerations(&self.model, &self.nl, &self.cuts, &self.inputs, &self.sound_speed, &mut self.acc);
        self.pair_visits += self.nl.pairs() as u64;
    }

    /// Marks the current state as the start of a relaxation (adaptive damping measures
    /// the lowest frequency from the displacement since here).
    pub fn begin_relaxation(&mut self) {
        let p = &self.model.particles;
        self.relax_ref = Some(RelaxReference { x: p.x.clone(), y: p.y.clone(), acc: self.acc.clone() });
        self.ke_prev = 0.0;
        let m = &self.model;
        self.damping_coefficient = match m.damping {
            Damping::None => 0.0,
            Damping::Viscous { coefficient } => coefficient,
            Damping::Kinetic => 0.0,
            // First guess: a quarter wave across the body, fixed–free.
            Damping::Adaptive => 2.0 * std::f64::consts::PI * m.wave_speed / (4.0 * m.body_length),
        };
    }

    /// Ends quasi-static damping (dynamic runs).
    pub fn end_relaxation(&mut self) {
        self.relax_ref = None;
        self.damping_coefficient = match self.model.damping {
            Damping::Viscous { coefficient } => coefficient,
            _ => 0.0,
        };
    }

    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.model.particles;
        reduce::sum(p.len(), |i| {
            if p.kind[i] == Kind::Solid { 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) } else { 0.0 }
        })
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

    /// RMS net acceleration over the solid, relative to the acting gravity: the
    /// unbalanced-force ratio used as the equilibrium criterion.
    pub fn unbalanced_force_ratio(&self) -> f64 {
        let p = &self.model.particles;
        let (acc, kind, mass) = (&self.acc, &p.kind, &p.mass);
        let num = reduce::sum(p.len(), |i| {
            if kind[i] == Kind::Solid { mass[i] * (acc[i][0] * acc[i][0] + acc[i][1] * acc[i][1]) } else { 0.0 }
        });
        let den = reduce::sum(p.len(), |i| if kind[i] == Kind::Solid { mass[i] } else { 0.0 });
        let g = self.model.gravity * self.model.gravity_factor;
        (num / den).sqrt() / if g > 0.0 { g } else { 1.0 }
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

        passes::rates(&self.model, &self.nl, &self.cuts, &mut self.rates);
        self.pair_visits += self.nl.pairs() as u64;
        self.update_state(dt);

        self.drift(dt);
        let rebuilt = self.nl.update(&self.model.particles.x, &self.model.particles.y);
        if rebuilt && !self.model.fissures.is_empty() {
            self.cuts = cuts::pair_cuts(&self.nl, &self.model.particles, &self.near_fissures, &self.model.fissures);
        }
        self.update_joints(rebuilt, dt);
        self.evaluate_forces();
        self.kick(half);

        self.after_step();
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
        let cuts = &self.cuts;
        let contact = |k: usize, i: usize, j: usize| {
            m.particles.kind[i] == Kind::Solid
                && m.particles.kind[j] == Kind::Solid
                && passes::pair_mode(m, cuts, k, i, j) == passes::PairMode::Contact
        };
        let inputs = joint_contact::StepInputs {
            fissures: &m.fissures,
            kernel: m.kernel,
            viscosity: m.viscosity.as_ref(),
            sound_speed: &self.sound_speed,
            dt,
            strength_factor: m.strength_factor,
        };
        joint_contact::update_shear(&mut jc, &m.particles, &self.nl, &inputs, contact);
        self.model.joints = Some(jc);
    }

    fn kick(&mut self, half: f64) {
        let c = self.damping_coefficient;
        let p = &mut self.model.particles;
        let acc = &self.acc;
        (p.vx.par_iter_mut(), p.vy.par_iter_mut(), p.kind.par_iter()).into_par_iter().enumerate().for_each(
            |(i, (vx, vy, kind))| {
                if *kind == Kind::Solid {
                    *vx = damping::damped_kick(*vx, acc[i][0], half, c);
                    *vy = damping::damped_kick(*vy, acc[i][1], half, c);
                }
            },
        );
    }

    /// ρ, τ, e from the pass-A rates, the equation of state, then the material's
    /// correction (plastic return or fracture check). Failures found in parallel are
    /// applied afterwards in index order.
    fn update_state(&mut self, dt: f64) {
        let eos = self.model.eos;
        let energy = self.effects.energy;
        let model = &self.model;
        let rates = &self.rates;
        let p = &model.particles;
        let updated: Vec<Option<Updated>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let fixed_wall = passes::is_fixed_wall(model, i);
                if p.kind[i] != Kind::Solid && !fixed_wall {
                    return None;
                }
                let r = rates[i];
                let rho = p.rho[i] + dt * r[0];
                let (mut txx, mut tyy, mut txy) = (p.txx[i] + dt * r[1], p.tyy[i] + dt * r[2], p.txy[i] + dt * r[3]);
                let e = if energy { p.e[i] + dt * r[4] } else { p.e[i] };
                let mut shift = p.p_shift[i];
                let mut pressure = [eos.pressure(p.bulk[i], rho, p.rho0[i], e) + shift];
                let failure = if fixed_wall {
                    None
                } else {
                    constitutive::correct(model, i, &mut pressure, &mut txx, &mut tyy, &mut txy, &mut shift, p.xi[i])
                };
                Some(Updated { rho, p: pressure[0], txx, tyy, txy, e, shift, failure })
            })
            .collect();
        let (time, factor) = (self.time + dt, self.model.gravity_factor * self.model.strength_factor);
        let p = &mut self.model.particles;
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
                constitutive::mark_failed(p, i, f, time, factor);
            }
        }
    }

    /// Positions move with v½ plus the XSPH correction from pass A (solids only).
    fn drift(&mut self, dt: f64) {
        let p = &mut self.model.particles;
        let (vx, vy, rates) = (&p.vx, &p.vy, &self.rates);
        p.x.par_iter_mut().enumerate().for_each(|(i, x)| *x += dt * (vx[i] + rates[i][5]));
        p.y.par_iter_mut().enumerate().for_each(|(i, y)| *y += dt * (vy[i] + rates[i][6]));
    }

    /// Damping bookkeeping after the step: kinetic-energy peaks, the adaptive frequency.
    fn after_step(&mut self) {
        match self.model.damping {
            Damping::Kinetic if self.relax_ref.is_some() => {
                let ke = self.kinetic_energy();
                if ke < self.ke_prev {
                    let p = &mut self.model.particles;
                    for i in 0..p.len() {
                        if p.kind[i] == Kind::Solid {
                            p.vx[i] = 0.0;
                            p.vy[i] = 0.0;
                        }
                    }
                    self.ke_prev = 0.0;
                } else {
                    self.ke_prev = ke;
                }
            }
            Damping::Adaptive => {
                if let Some(r) = &self.relax_ref {
                    let p = &self.model.particles;
                    let acc = &self.acc;
                    let solid = |i: usize| p.kind[i] == Kind::Solid;
                    let num = reduce::sum(p.len(), |i| {
                        if !solid(i) {
                            return 0.0;
                        }
                        let (ux, uy) = (p.x[i] - r.x[i], p.y[i] - r.y[i]);
                        -p.mass[i] * (ux * (acc[i][0] - r.acc[i][0]) + uy * (acc[i][1] - r.acc[i][1]))
                    });
                    let den = reduce::sum(p.len(), |i| {
                        if !solid(i) {
                            return 0.0;
                        }
                        let (ux, uy) = (p.x[i] - r.x[i], p.y[i] - r.y[i]);
                        p.mass[i] * (ux * ux + uy * uy)
                    });
                    let omega_max = 0.5 / self.dt;
                    let omega_min = 1e-3 * self.model.wave_speed / self.model.body_length;
                    if let Some(w) = damping::rayleigh_omega(num, den, omega_min, omega_max) {
                        self.damping_coefficient = 2.0 * w;
                    }
                }
            }
            _ => {}
        }
    }

    /// Force (per unit thickness) that the walls selected by `select` exert on the solid.
    pub fn wall_force(&self, select: impl Fn(usize) -> bool + Sync) -> [f64; 2] {
        passes::wall_force(&self.model, &self.nl, &self.cuts, &self.inputs, &self.sound_speed, select)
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
                if i < j && r2 < support2 && passes::pair_is_intact(&self.model, &self.cuts, k, i, j) {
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
