//! The two neighbour passes of a step, written as gathers: each particle sums over its
//! own neighbour list in index order, so results do not depend on the thread count.
//!
//! Pass A (`rates`): density rate (continuity), velocity gradient → Jaumann stress rate,
//! energy rate. Pass B (`accelerations`): momentum with stress, artificial viscosity,
//! artificial stress, wall forces and gravity. `wall_stress` runs between them.

use super::Model;
use crate::physics::{
    continuity, energy, eos,
    hourglass::{self, DeformationGradient},
    joint_contact::JointContact,
    momentum,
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
#[inline(always)]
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
pub(crate) enum PairMode {
    Full,
    /// Broken, but still pushes: compressive pressure only.
    Contact,
    Nothing,
}

/// `k` is the pair's position in the neighbour list (for the fissure cuts).
#[inline]
pub(crate) fn pair_mode(model: &Model, cuts: &[bool], k: usize, i: usize, j: usize) -> PairMode {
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
    let energy_on = model.eos.needs_energy();
    let xsph = model.xsph;
    let vol = volumes(model);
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
        let g = gather_rates(model, nl, cuts, &vol, i, contact_only);
        let [dtxx, dtyy, dtxy] = stress_rate::jaumann_rate(p.shear[i], &g.grad, p.txx[i], p.tyy[i], p.txy[i]);
        let de =
            if energy_on { energy::specific_energy_rate(p.stress(i), g.grad.strain_rate(), p.rho[i]) } else { 0.0 };
        *rate = [g.drho, dtxx, dtyy, dtxy, de, xsph * g.xsph[0], xsph * g.xsph[1]];
    });
}

/// The neighbour sums of pass A for particle i.
pub(crate) struct Gathered {
    pub drho: f64,
    /// The velocity gradient (corrected, L̃, with the kernel correction).
    pub grad: VelocityGradient,
    /// The XSPH sum (before the factor ε).
    pub xsph: [f64; 2],
}

/// Pass A's sums for particle i. Without the kernel correction: continuity
/// Σ m_j v_ij·∇W and L = Σ (m_j/ρ_j)(v_j − v_i) ⊗ ∇W. With it (Bonet & Lok 1999,
/// applied consistently with `pair_acceleration`): L̃ = L·M⁻¹ with both sums taken with
/// the volume m_j/ρ_i, which makes the stress power of the momentum equation
/// (σ_i/ρ_i² + σ_j/ρ_j² form) exactly Σ V_i σ_i : L̃_i, and dρ/dt = −ρ_i tr L̃.
#[inline]
pub(crate) fn gather_rates(
    model: &Model,
    nl: &NeighbourList,
    cuts: &[bool],
    vol: &[f64],
    i: usize,
    contact_only: bool,
) -> Gathered {
    let p = &model.particles;
    let kernel = model.kernel;
    let support2 = kernel.support() * kernel.support();
    let xsph = model.xsph;
    let correct = model.kernel_correction && !contact_only;
    let (xi, yi) = (p.x[i], p.y[i]);
    let inv_rho_i = 1.0 / p.rho[i];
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
        let r = r2.sqrt();
        let (w, f) = if xsph > 0.0 { kernel.w_and_grad_factor(r) } else { (0.0, kernel.grad_factor(r)) };
        let (gx, gy) = (f * dx, f * dy);
        let (vx, vy) = relative_velocity(model, i, j);
        if !correct {
            drho += continuity::density_rate_term(p.mass[j], vx, vy, gx, gy);
        }
        if !contact_only {
            if correct {
                let vol = p.mass[j] * inv_rho_i;
                grad.add(vol, vx, vy, gx, gy);
                // x_ij plays the role of v_ij: M = Σ V_j (x_j − x_i) ⊗ ∇W.
                moment.add(vol, dx, dy, gx, gy);
            } else {
                grad.add(vol[j], vx, vy, gx, gy);
            }
            if xsph > 0.0 && p.kind[j] == Kind::Solid {
                let w = p.mass[j] * w / (0.5 * (p.rho[i] + p.rho[j]));
                xsx -= w * vx;
                xsy -= w * vy;
            }
        }
    }
    if correct {
        grad = grad.corrected(&moment);
        drho = -p.rho[i] * grad.divergence();
    }
    Gathered { drho, grad, xsph: [xsx, xsy] }
}

/// Particle volumes m/ρ (computed once per pass instead of once per pair).
pub(crate) fn volumes(model: &Model) -> Vec<f64> {
    let p = &model.particles;
    (0..p.len()).into_par_iter().map(|i| p.mass[i] / p.rho[i]).collect()
}

/// The kernel-correction matrices C_i = M_i⁻ᵀ at the current positions, from the same
/// pairs, volumes and arithmetic as the moment matrix of `gather_rates` (so pass A's
/// L̃ and pass B's forces use the same corrected gradient).
fn correction_matrices(model: &Model, nl: &NeighbourList, cuts: &[bool]) -> Vec<VelocityGradient> {
    let p = &model.particles;
    let kernel = model.kernel;
    let support2 = kernel.support() * kernel.support();
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let (xi, yi) = (p.x[i], p.y[i]);
            let inv_rho_i = 1.0 / p.rho[i];
            let mut moment = VelocityGradient::default();
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                let j = nl.indices[k] as usize;
                if pair_mode(model, cuts, k, i, j) != PairMode::Full {
                    continue;
                }
                let (dx, dy) = (xi - p.x[j], yi - p.y[j]);
                let r2 = dx * dx + dy * dy;
                if r2 >= support2 {
                    continue;
                }
                let f = kernel.grad_factor(r2.sqrt());
                moment.add(p.mass[j] * inv_rho_i, dx, dy, f * dx, f * dy);
            }
            VelocityGradient::correction_matrix(&moment)
        })
        .collect()
}

/// The deformation gradients F_i of the hourglass control (physics::hourglass), over
/// the intact pairs to solid and fixed-wall neighbours, with the reference kernel
/// gradient at the reference separation; identity for walls.
fn deformation_gradients(model: &Model, nl: &NeighbourList, cuts: &[bool]) -> Vec<VelocityGradient> {
    let p = &model.particles;
    let kernel = model.kernel;
    let support2 = kernel.support() * kernel.support();
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            if p.kind[i] != Kind::Solid {
                return VelocityGradient { xx: 1.0, yy: 1.0, ..Default::default() };
            }
            let mut d = DeformationGradient::default();
            for k in nl.offsets[i]..nl.offsets[i + 1] {
                let j = nl.indices[k] as usize;
                if (p.kind[j] != Kind::Solid && !is_fixed_wall(model, j))
                    || pair_mode(model, cuts, k, i, j) != PairMode::Full
                {
                    continue;
                }
                let big = [p.x_ref[i] - p.x_ref[j], p.y_ref[i] - p.y_ref[j]];
                let r2 = big[0] * big[0] + big[1] * big[1];
                if r2 >= support2 {
                    continue;
                }
                let f = kernel.grad_factor(r2.sqrt());
                let vol = p.mass[j] / p.rho0[j];
                d.add(vol, [p.x[i] - p.x[j], p.y[i] - p.y[j]], big, [f * big[0], f * big[1]]);
            }
            d.finish()
        })
        .collect()
}

/// The hourglass-control acceleration of solid i from solid j (physics::hourglass).
#[inline]
fn hourglass_acceleration(
    model: &Model,
    hg: &hourglass::HourglassControl,
    fs: &[VelocityGradient],
    i: usize,
    j: usize,
) -> [f64; 2] {
    let p = &model.particles;
    let big = [p.x_ref[j] - p.x_ref[i], p.y_ref[j] - p.y_ref[i]];
    let r0 = (big[0] * big[0] + big[1] * big[1]).sqrt();
    if r0 >= model.kernel.support() {
        return [0.0; 2];
    }
    let side = |k: usize| hourglass::Side {
        f: &fs[k],
        volume: p.mass[k] / p.rho0[k],
        youngs: hourglass::youngs_modulus(p.bulk[k], p.shear[k]),
    };
    let f = hg.pair_force(side(i), side(j), [p.x[j] - p.x[i], p.y[j] - p.y[i]], big, model.kernel.w(r0));
    [f[0] / p.mass[i], f[1] / p.mass[i]]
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
/// stress tensor R, the kernel-correction matrices C (empty without correction) and the
/// hourglass control's deformation gradients F (empty without it).
#[derive(Clone, Default)]
pub struct PairInputs {
    pub s_over_rho2: Vec<[f64; 3]>,
    pub art: Vec<[f64; 3]>,
    pub correction: Vec<VelocityGradient>,
    pub deformation: Vec<VelocityGradient>,
}

pub fn pair_inputs(model: &Model, nl: &NeighbourList, cuts: &[bool]) -> PairInputs {
    let p = &model.particles;
    let s_over_rho2 = (0..p.len()).into_par_iter().map(|i| momentum::stress_over_rho2(p.stress(i), p.rho[i])).collect();
    let art = match &model.artificial_stress {
        Some(a) => (0..p.len()).into_par_iter().map(|i| a.tensor(p.stress(i), p.rho[i])).collect(),
        None => Vec::new(),
    };
    let correction = if model.kernel_correction { correction_matrices(model, nl, cuts) } else { Vec::new() };
    let deformation = if model.hourglass.is_some() { deformation_gradients(model, nl, cuts) } else { Vec::new() };
    PairInputs { s_over_rho2, art, correction, deformation }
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
/// on the solid: Σ_i m_i Σ_{j selected} a_ij. Used for platen reactions. `inputs` are
/// those of the current positions and stresses (the solver keeps them from pass B).
pub fn wall_force(
    model: &Model,
    nl: &NeighbourList,
    cuts: &[bool],
    inputs: &PairInputs,
    sound_speed: &[f64],
    select: impl Fn(usize) -> bool + Sync,
) -> [f64; 2] {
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
                    let a = pair_acceleration(model, cuts, inputs, sound_speed, i, j, k);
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
#[inline(always)]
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
    let (w, f) = kernel.w_and_grad_factor(r);
    if let (PairMode::Contact, Kind::Solid, Some(jc)) = (mode, p.kind[j], &model.joints) {
        // Frictional joint contact (physics::joint_contact), viscosity on the normal
        // relative velocity only.
        let frame = jc.frame(&model.fissures, p, k, i, j, [dx, dy, r], f);
        let v = model.viscosity.as_ref();
        let normal = JointContact::normal_term(p, v, kernel.h, sound_speed, &frame, (i, j), [dx, dy, r]);
        return jc.acceleration(p, &frame, k, j, i, normal);
    }
    let (gx, gy) = (f * dx, f * dy);
    // With the kernel correction the stress term goes through `corrected` below.
    let corrected = mode == PairMode::Full && !inputs.correction.is_empty();
    let mut t = if corrected {
        [0.0; 3]
    } else if mode == PairMode::Contact {
        let q = -(p.p[i].max(0.0) / (p.rho[i] * p.rho[i]) + p.p[j].max(0.0) / (p.rho[j] * p.rho[j]));
        [q, q, 0.0]
    } else {
        let (si, sj) = (inputs.s_over_rho2[i], inputs.s_over_rho2[j]);
        [si[0] + sj[0], si[1] + sj[1], si[2] + sj[2]]
    };
    if let (Some(a), PairMode::Full) = (&model.artificial_stress, mode) {
        let (ri, rj) = (inputs.art[i], inputs.art[j]);
        let fw = a.pair_weight(w);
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
    let [mut fx, mut fy] = momentum::pair_acceleration(p.mass[j], t, gx, gy);
    if corrected {
        let (si, sj) = (inputs.s_over_rho2[i], inputs.s_over_rho2[j]);
        let (ci, cj) = (&inputs.correction[i], &inputs.correction[j]);
        let [cx, cy] = momentum::corrected_stress_acceleration(p.mass[j], (si, ci), (sj, cj), gx, gy);
        fx += cx;
        fy += cy;
    }
    if let (Some(hg), PairMode::Full, Kind::Solid) = (&model.hourglass, mode, p.kind[j]) {
        let [hx, hy] = hourglass_acceleration(model, hg, &inputs.deformation, i, j);
        fx += hx;
        fy += hy;
    }
    let n = p.normal[j];
    if p.kind[j] == Kind::Wall && (n[0] != 0.0 || n[1] != 0.0) {
        let fnorm = fx * n[0] + fy * n[1];
        [fnorm * n[0], fnorm * n[1]]
    } else {
        [fx, fy]
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;
    use crate::study::schema::ArtificialViscosity;

    /// A small plate with the consistent kernel correction on, no viscosity, artificial
    /// stress or XSPH, the solid jittered off the lattice and given random velocities,
    /// stresses and densities (walls at rest, with their own random stress).
    fn corrected_plate() -> (Model, NeighbourList) {
        let mut study = crate::run::bench::plate_study(400);
        study.numerics.kernel_correction = true;
        study.numerics.artificial_stress = 0.0;
        study.numerics.xsph = 0.0;
        study.numerics.artificial_viscosity = ArtificialViscosity { alpha: 0.0, beta: 0.0 };
        let mut model = crate::scene::build(&study, 1).unwrap().model;
        let dx = model.dx;
        let mut s = 7u64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let p = &mut model.particles;
        for i in 0..p.len() {
            if p.kind[i] == Kind::Solid {
                p.x[i] += 0.2 * dx * rnd();
                p.y[i] += 0.2 * dx * rnd();
                p.vx[i] = rnd();
                p.vy[i] = rnd();
            }
            p.rho[i] *= 1.0 + 0.02 * rnd();
            p.p[i] = 1.0e4 * rnd();
            p.txx[i] = 1.0e4 * rnd();
            p.tyy[i] = 1.0e4 * rnd();
            p.txy[i] = 1.0e4 * rnd();
        }
        let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * dx);
        (model, nl)
    }

    /// The corrected pair force is antisymmetric: over a body without walls Σ m_i a_i = 0
    /// to round-off, although each particle's own correction matrix differs.
    #[test]
    fn corrected_momentum_conserves_linear_momentum() {
        let (mut model, _) = corrected_plate();
        let p = &mut model.particles;
        for i in 0..p.len() {
            p.kind[i] = Kind::Solid;
        }
        let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * model.dx);
        let inputs = pair_inputs(&model, &nl, &[]);
        let c = &inputs.correction;
        assert!(c.iter().any(|c| (c.xx - 1.0).abs() > 0.1), "free-surface particles are corrected");
        let sound = vec![1.0; model.particles.len()];
        let mut acc = vec![[0.0; 2]; model.particles.len()];
        accelerations(&model, &nl, &[], &inputs, &sound, &mut acc);
        let p = &model.particles;
        let (mut fx, mut fy, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            fx += p.mass[i] * acc[i][0];
            fy += p.mass[i] * acc[i][1];
            scale += p.mass[i] * (acc[i][0].abs() + acc[i][1].abs());
        }
        assert!(fx.abs() < 1e-12 * scale && fy.abs() < 1e-12 * scale, "Σ m a = ({fx}, {fy}) of {scale}");
    }

    /// Power balance of the corrected scheme: the stress forces do exactly the work of
    /// the corrected strain rate, Σ_i m_i a_i·v_i = −Σ_i V_i σ_i : L̃_i (V_i = m_i/ρ_i),
    /// over solid and fixed-wall particles (walls at rest), to round-off; and continuity
    /// is dρ/dt = −ρ tr L̃.
    #[test]
    fn corrected_scheme_balances_stress_power() {
        let (model, nl) = corrected_plate();
        let p = &model.particles;
        let inputs = pair_inputs(&model, &nl, &[]);
        let sound = vec![1.0; p.len()];
        let mut acc = vec![[0.0; 2]; p.len()];
        accelerations(&model, &nl, &[], &inputs, &sound, &mut acc);
        let vol = volumes(&model);
        let (mut kinetic, mut stress, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            assert!(p.kind[i] == Kind::Solid || is_fixed_wall(&model, i));
            kinetic += p.mass[i] * (acc[i][0] * p.vx[i] + acc[i][1] * p.vy[i]);
            let g = gather_rates(&model, &nl, &[], &vol, i, false);
            let l = g.grad;
            let s = p.stress(i);
            let work = p.mass[i] / p.rho[i] * (s[0] * l.xx + s[1] * l.yy + s[2] * (l.xy + l.yx));
            stress += work;
            scale += work.abs();
            assert!((g.drho + p.rho[i] * l.divergence()).abs() <= 1e-12 * g.drho.abs().max(1e-300));
        }
        assert!(scale > 0.0);
        assert!((kinetic + stress).abs() < 1e-10 * scale, "Σ m a·v = {kinetic}, Σ V σ:L̃ = {stress} (of {scale})");
    }

    /// The hourglass control in the assembled pass B: over a body without walls (the
    /// jittered plate, x ≠ X) Σ m_i a_i = 0 to round-off, and for a linear deformation
    /// x = A·X + c of the whole body it changes no acceleration.
    #[test]
    fn hourglass_conserves_momentum_and_vanishes_for_linear_fields() {
        let (mut model, _) = corrected_plate();
        model.kernel_correction = false;
        model.hourglass = Some(hourglass::HourglassControl { alpha: 5.0 });
        let p = &mut model.particles;
        for i in 0..p.len() {
            p.kind[i] = Kind::Solid;
        }
        let sound = vec![1.0; p.len()];
        let solve = |model: &Model| {
            let p = &model.particles;
            let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * model.dx);
            let inputs = pair_inputs(model, &nl, &[]);
            assert_eq!(inputs.deformation.len(), if model.hourglass.is_some() { p.len() } else { 0 });
            let mut acc = vec![[0.0; 2]; p.len()];
            accelerations(model, &nl, &[], &inputs, &sound, &mut acc);
            acc
        };
        let acc = solve(&model);
        let mut off = model.clone();
        off.hourglass = None;
        let acc_off = solve(&off);
        let p = &model.particles;
        let (mut fx, mut fy, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            let (hx, hy) = (acc[i][0] - acc_off[i][0], acc[i][1] - acc_off[i][1]);
            fx += p.mass[i] * acc[i][0];
            fy += p.mass[i] * acc[i][1];
            scale += p.mass[i] * (hx.abs() + hy.abs());
        }
        assert!(scale > 0.0, "the hourglass force acts on the jittered cloud");
        assert!(fx.abs() < 1e-12 * scale && fy.abs() < 1e-12 * scale, "Σ m a = ({fx}, {fy}) of {scale}");
        // Linear: stretch, shear and a rotation of the reference positions.
        let (c, s) = (0.2f64.cos(), 0.2f64.sin());
        let mut lin = model.clone();
        let q = &mut lin.particles;
        for i in 0..q.len() {
            let (u, v) = (1.03 * q.x_ref[i] + 0.05 * q.y_ref[i], -0.02 * q.x_ref[i] + 0.98 * q.y_ref[i]);
            q.x[i] = c * u - s * v + 0.01;
            q.y[i] = s * u + c * v;
        }
        let acc = solve(&lin);
        lin.hourglass = None;
        let acc_off = solve(&lin);
        for i in 0..acc.len() {
            let d = (acc[i][0] - acc_off[i][0]).abs() + (acc[i][1] - acc_off[i][1]).abs();
            assert!(d < 1e-9 * scale / p.mass[i], "particle {i}: hourglass acceleration {d}");
        }
    }

    /// Without the correction, the power does not balance to round-off on the jittered
    /// cloud (the test above would catch a correction that silently does nothing).
    #[test]
    fn uncorrected_scheme_does_not_balance_exactly() {
        let (mut model, nl) = corrected_plate();
        model.kernel_correction = false;
        let p = &model.particles;
        let inputs = pair_inputs(&model, &nl, &[]);
        assert!(inputs.correction.is_empty());
        let sound = vec![1.0; p.len()];
        let mut acc = vec![[0.0; 2]; p.len()];
        accelerations(&model, &nl, &[], &inputs, &sound, &mut acc);
        let vol = volumes(&model);
        let (mut kinetic, mut stress, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            kinetic += p.mass[i] * (acc[i][0] * p.vx[i] + acc[i][1] * p.vy[i]);
            let l = gather_rates(&model, &nl, &[], &vol, i, false).grad;
            let s = p.stress(i);
            let work = p.mass[i] / p.rho[i] * (s[0] * l.xx + s[1] * l.yy + s[2] * (l.xy + l.yx));
            stress += work;
            scale += work.abs();
        }
        assert!((kinetic + stress).abs() > 1e-6 * scale);
    }
}
