//! The two neighbour passes of a step, written as gathers: each particle sums over its
//! own neighbour list in index order, so results do not depend on the thread count.
//!
//! Pass A (`rates`): density rate (continuity), velocity gradient → Jaumann stress rate,
//! energy rate. Pass B (`accelerations`): momentum with stress, artificial viscosity,
//! artificial stress, wall forces and gravity. `wall_stress` runs between them.

use super::Model;
use crate::physics::{
    continuity, energy, eos, momentum,
    stress_rate::{self, VelocityGradient},
    walls::{self, WallStress},
};
use crate::sph::{Kind, NeighbourList};
use rayon::prelude::*;

/// Per-particle rates from pass A: (dρ/dt, dτxx/dt, dτyy/dt, dτxy/dt, de/dt, and the
/// XSPH velocity correction (x, y)).
pub type Rate = [f64; 7];

/// Relative velocity v_i − v_j as seen by solid particle i; a roller wall only resists
/// motion along its normal (free slip), so only that component counts.
#[inline]
fn relative_velocity(model: &Model, i: usize, j: usize) -> (f64, f64) {
    let p = &model.particles;
    let (vx, vy) = (p.vx[i] - p.vx[j], p.vy[i] - p.vy[j]);
    let n = p.normal[j];
    if p.kind[j] == Kind::Wall && (n[0] != 0.0 || n[1] != 0.0) {
        // Normal part against the wall's own motion, tangential part against the
        // solid's velocity extrapolated onto the wall (a mirror-like free-slip field):
        // treating the wall as moving tangentially with particle i itself would
        // under-estimate the tangential gradients (e.g. Poisson spreading under a
        // platen) and put a spurious stress concentration next to the wall.
        let vn = vx * n[0] + vy * n[1];
        let slip = model.slip_velocity.get(j).copied().unwrap_or([p.vx[i], p.vy[i]]);
        let (sx, sy) = (p.vx[i] - slip[0], p.vy[i] - slip[1]);
        let st = -sx * n[1] + sy * n[0];
        (vn * n[0] - st * n[1], vn * n[1] + st * n[0])
    } else {
        (vx, vy)
    }
}

/// How pair (i, j) interacts (physics::fracture, "The ξ coupling").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PairMode {
    Full,
    /// Broken, but still pushes: compressive pressure only.
    Contact,
    Nothing,
}

/// `k` is the pair's position in the neighbour list (for the fissure cuts).
#[inline]
fn pair_mode(model: &Model, cuts: &[bool], k: usize, i: usize, j: usize) -> PairMode {
    let Some(fc) = &model.fracture else { return PairMode::Full };
    let cut = !cuts.is_empty() && cuts[k];
    let w = if cut { 0.0 } else { fc.weight(model.particles.xi[i], model.particles.xi[j]) };
    if w > 0.0 {
        PairMode::Full
    } else if fc.keeps_contact() {
        PairMode::Contact
    } else {
        PairMode::Nothing
    }
}

/// Whether the `k`-th stored pair (i, j) interacts as intact material.
pub fn pair_is_intact(model: &Model, cuts: &[bool], k: usize, i: usize, j: usize) -> bool {
    pair_mode(model, cuts, k, i, j) == PairMode::Full
}

/// A fixed (no-slip) wall particle: it integrates its own stress from its velocity
/// gradient like the solid (elastically), so that a sliding solid row strains the wall
/// and is held back by the resulting stress gradient. (Extrapolating the solid's stress
/// instead, as for roller walls, leaves a zero-energy sliding mode at the wall: seen as
/// creeping lateral stress in the confined column.)
#[inline]
pub fn is_fixed_wall(model: &Model, i: usize) -> bool {
    let p = &model.particles;
    p.kind[i] == Kind::Wall && p.normal[i] == [0.0, 0.0]
}

/// Pass A over solid particles and fixed walls; roller walls get zero rates. A damaged particle keeping
/// contact still sums continuity over all its neighbours (so its pressure answers
/// compression) but has no velocity gradient (its deviator stays zero).
pub fn rates(model: &Model, nl: &NeighbourList, cuts: &[bool], out: &mut [Rate]) {
    let p = &model.particles;
    let kernel = model.kernel;
    let support2 = kernel.support() * kernel.support();
    let energy_on = model.eos.needs_energy();
    let xsph = model.xsph;
    let correct = model.kernel_correction;
    out.par_iter_mut().enumerate().for_each(|(i, rate)| {
        if p.kind[i] != Kind::Solid && !is_fixed_wall(model, i) {
            *rate = [0.0; 7];
            return;
        }
        let damaged = model.fracture.is_some() && p.xi[i] == 0.0;
        let contact_only = damaged && model.fracture.is_some_and(|f| f.keeps_contact());
        if damaged && !contact_only {
            *rate = [0.0; 7];
            return;
        }
        let (xi, yi) = (p.x[i], p.y[i]);
        let mut drho = 0.0;
        let mut grad = VelocityGradient::default();
        let mut moment = VelocityGradient::default();
        let (mut xsx, mut xsy) = (0.0, 0.0);
        for k in nl.offsets[i]..nl.offsets[i + 1] {
            let j = nl.indices[k] as usize;
            if !contact_only && pair_mode(model, cuts, k, i, j) != PairMode::Full {
                continue;
            }
            let (dx, dy) = (xi - p.x[j], yi - p.y[j]);
            let r2 = dx * dx + dy * dy;
            if r2 >= support2 {
                continue;
            }
            let f = kernel.grad_factor(r2.sqrt());
            let (gx, gy) = (f * dx, f * dy);
            let (vx, vy) = relative_velocity(model, i, j);
            drho += continuity::density_rate_term(p.mass[j], vx, vy, gx, gy);
            if !contact_only {
                grad.add(p.mass[j] / p.rho[j], vx, vy, gx, gy);
                if correct {
                    // x_ij plays the role of v_ij: M = Σ V_j (x_j − x_i) ⊗ ∇W.
                    moment.add(p.mass[j] / p.rho[j], dx, dy, gx, gy);
                }
                if xsph > 0.0 && p.kind[j] == Kind::Solid {
                    let w = p.mass[j] * kernel.w(r2.sqrt()) / (0.5 * (p.rho[i] + p.rho[j]));
                    xsx -= w * vx;
                    xsy -= w * vy;
                }
            }
        }
        if correct {
            grad = grad.corrected(&moment);
        }
        let [dtxx, dtyy, dtxy] = stress_rate::jaumann_rate(p.shear[i], &grad, p.txx[i], p.tyy[i], p.txy[i]);
        let de = if energy_on { energy::specific_energy_rate(p.stress(i), grad.strain_rate(), p.rho[i]) } else { 0.0 };
        *rate = [drho, dtxx, dtyy, dtxy, de, xsph * xsx, xsph * xsy];
    });
}

/// Extrapolates the solid stress onto every wall particle (see `physics::walls`), and
/// sets the wall density from its pressure.
pub fn wall_stress(model: &mut Model, nl: &NeighbourList) {
    let g = model.gravity_vector();
    let gnorm = (g[0] * g[0] + g[1] * g[1]).sqrt();
    let ghat = if gnorm > 0.0 { [g[0] / gnorm, g[1] / gnorm] } else { [0.0, 0.0] };
    let kernel = model.kernel;
    let p = &model.particles;
    let support2 = kernel.support() * kernel.support();
    let extrapolated: Vec<Option<([f64; 4], [f64; 2])>> = (0..p.len())
        .into_par_iter()
        .map(|w| {
            if p.kind[w] != Kind::Wall || is_fixed_wall(model, w) {
                return None;
            }
            let mut acc = WallStress::default();
            let (mut sw, mut svx, mut svy) = (0.0, 0.0, 0.0);
            for &s in nl.of(w) {
                let s = s as usize;
                if p.kind[s] != Kind::Solid {
                    continue;
                }
                let (dx, dy) = (p.x[w] - p.x[s], p.y[w] - p.y[s]);
                let r2 = dx * dx + dy * dy;
                if r2 >= support2 {
                    continue;
                }
                // Walls move at constant prescribed velocity: a_w = 0.
                let head = g[0] * dx + g[1] * dy;
                let wk = kernel.w(r2.sqrt());
                acc.add(wk, p.stress(s), p.rho[s], head, ghat);
                sw += wk;
                svx += wk * p.vx[s];
                svy += wk * p.vy[s];
            }
            let slip = if sw > 0.0 { [svx / sw, svy / sw] } else { [p.vx[w], p.vy[w]] };
            Some((acc.finish(), slip))
        })
        .collect();
    if model.slip_velocity.len() != p.len() {
        model.slip_velocity = vec![[0.0; 2]; p.len()];
    }
    let p = &mut model.particles;
    for (w, e) in extrapolated.into_iter().enumerate() {
        if let Some((stress, slip)) = e {
            model.slip_velocity[w] = slip;
            let [pw, txx, tyy, txy] = walls::split(stress);
            p.p[w] = pw;
            p.txx[w] = txx;
            p.tyy[w] = tyy;
            p.txy[w] = txy;
            p.rho[w] = eos::density_for_pressure(p.bulk[w], p.rho0[w], pw);
        }
    }
}

/// Per-particle quantities pass B reads for every neighbour: σ/ρ², the artificial
/// stress tensor R, and the sound speed.
pub struct PairInputs {
    pub s_over_rho2: Vec<[f64; 3]>,
    pub art: Vec<[f64; 3]>,
}

pub fn pair_inputs(model: &Model) -> PairInputs {
    let p = &model.particles;
    let s_over_rho2 = (0..p.len()).into_par_iter().map(|i| momentum::stress_over_rho2(p.stress(i), p.rho[i])).collect();
    let art = match &model.artificial_stress {
        Some(a) => (0..p.len()).into_par_iter().map(|i| a.tensor(p.stress(i), p.rho[i])).collect(),
        None => Vec::new(),
    };
    PairInputs { s_over_rho2, art }
}

/// Pass B: acceleration of every solid particle (internal forces, external tractions
/// and gravity); walls get zero (their motion is prescribed).
pub fn accelerations(
    model: &Model,
    nl: &NeighbourList,
    cuts: &[bool],
    inputs: &PairInputs,
    sound_speed: &[f64],
    out: &mut [[f64; 2]],
) {
    let p = &model.particles;
    let g = model.gravity_vector();
    out.par_iter_mut().enumerate().for_each(|(i, acc)| {
        if p.kind[i] != Kind::Solid {
            *acc = [0.0; 2];
            return;
        }
        let (mut ax, mut ay) = (0.0, 0.0);
        for k in nl.offsets[i]..nl.offsets[i + 1] {
            let [fx, fy] = pair_acceleration(model, cuts, inputs, sound_speed, i, nl.indices[k] as usize, k);
            ax += fx;
            ay += fy;
        }
        if let Some(e) = model.external.get(i) {
            ax += e[0];
            ay += e[1];
        }
        *acc = [ax + g[0], ay + g[1]];
    });
}

/// Total force (per unit thickness) that the wall particles selected by `select` exert
/// on the solid: Σ_i m_i Σ_{j selected} a_ij. Used for platen reactions.
pub fn wall_force(
    model: &Model,
    nl: &NeighbourList,
    cuts: &[bool],
    sound_speed: &[f64],
    select: impl Fn(usize) -> bool + Sync,
) -> [f64; 2] {
    let inputs = pair_inputs(model);
    let p = &model.particles;
    let per: Vec<[f64; 2]> = (0..p.len())
        .into_par_iter()
        .map(|i| {
            let mut f = [0.0; 2];
            if p.kind[i] != Kind::Solid {
                return f;
            }
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                let j = nl.indices[k] as usize;
                if p.kind[j] == Kind::Wall && select(j) {
                    let a = pair_acceleration(model, cuts, &inputs, sound_speed, i, j, k);
                    f[0] += p.mass[i] * a[0];
                    f[1] += p.mass[i] * a[1];
                }
            }
            f
        })
        .collect();
    per.iter().fold([0.0; 2], |a, f| [a[0] + f[0], a[1] + f[1]])
}

/// The acceleration of solid i due to neighbour j, the k-th stored pair: Eq. 7 with the
/// stress term, artificial stress, artificial viscosity, and the roller projection.
#[inline]
fn pair_acceleration(
    model: &Model,
    cuts: &[bool],
    inputs: &PairInputs,
    sound_speed: &[f64],
    i: usize,
    j: usize,
    k: usize,
) -> [f64; 2] {
    let p = &model.particles;
    let kernel = model.kernel;
    let mode = pair_mode(model, cuts, k, i, j);
    if mode == PairMode::Nothing {
        return [0.0; 2];
    }
    let (dx, dy) = (p.x[i] - p.x[j], p.y[i] - p.y[j]);
    let r2 = dx * dx + dy * dy;
    let support = kernel.support();
    if r2 >= support * support {
        return [0.0; 2];
    }
    let r = r2.sqrt();
    let f = kernel.grad_factor(r);
    let (gx, gy) = (f * dx, f * dy);
    let mut t = if mode == PairMode::Contact {
        let q = -(p.p[i].max(0.0) / (p.rho[i] * p.rho[i]) + p.p[j].max(0.0) / (p.rho[j] * p.rho[j]));
        [q, q, 0.0]
    } else {
        let (si, sj) = (inputs.s_over_rho2[i], inputs.s_over_rho2[j]);
        [si[0] + sj[0], si[1] + sj[1], si[2] + sj[2]]
    };
    if let (Some(a), PairMode::Full) = (&model.artificial_stress, mode) {
        let (ri, rj) = (inputs.art[i], inputs.art[j]);
        let fw = a.pair_weight(kernel.w(r));
        t[0] += fw * (ri[0] + rj[0]);
        t[1] += fw * (ri[1] + rj[1]);
        t[2] += fw * (ri[2] + rj[2]);
    }
    if let Some(v) = &model.viscosity {
        let (vx, vy) = relative_velocity(model, i, j);
        let pi =
            v.pi(kernel.h, vx * dx + vy * dy, r2, 0.5 * (sound_speed[i] + sound_speed[j]), 0.5 * (p.rho[i] + p.rho[j]));
        t[0] -= pi;
        t[1] -= pi;
    }
    let [fx, fy] = momentum::pair_acceleration(p.mass[j], t, gx, gy);
    let n = p.normal[j];
    if p.kind[j] == Kind::Wall && (n[0] != 0.0 || n[1] != 0.0) {
        let fnorm = fx * n[0] + fy * n[1];
        [fnorm * n[0], fnorm * n[1]]
    } else {
        [fx, fy]
    }
}
