//! Where a gravity level starts (issue 10 §2; physics-notes.md "Relaxation cost").
//!
//! Raising the factor at once from F_old to F_new hits the body with a load step: it
//! rings and must be damped back to rest over thousands of steps, and the overshoot can
//! fail a slope early. Instead the level starts from the last stable state with every
//! displacement and every stress scaled by r = F_new/F_old:
//!
//! * **Equilibrium** is linear: if div σ + ρ F_old g = 0 then div(rσ) + ρ F_new g = 0.
//!   The scaled state is in equilibrium under the new gravity *everywhere*, plastic and
//!   broken particles included (up to the geometric nonlinearity of the moved
//!   positions, which is of the order of the strain).
//! * **Compatibility**: displacements are scaled alike everywhere, so no particle tears
//!   away from its neighbours (scaling only the elastic ones would). What is scaled is
//!   the body's displacement, the kernel average of each particle's (Shepard, over its
//!   solid neighbours); the rest, the zero-energy (checkerboard) part that carries no
//!   stress, is kept as it is. Scaling that part too moved neighbours against each other
//!   by (r − 1) times it, and a pair force is its stress over dx, so that the
//!   out-of-balance force grew like (H/dx)·(r − 1) times the rough strain: condition A2
//!   replicate 0 at 6 m (2026-12-24, one thread, same SF 2.906) started its levels at an
//!   unbalanced-force ratio of 0.0039 and now 0.0022, its level steps 7,210 → 6,590
//!   (elastic levels 30–390 → 30–130), and a jump from F = 1 to 2.5
//!   (`analysis.elastic_levels`) 0.0217 → 0.0102, 1,570 → 210 steps.
//! * **Admissibility** is what scaling can break: an elastic particle's rσ is exactly
//!   its new state (linear elasticity under gravity), but a particle on the yield
//!   surface (or a brittle one close to its strength) is pushed outside it. We let the
//!   material decide: the first step's return mapping (plasticity) or fracture check
//!   (brittle) corrects such particles, and the relaxation redistributes the load they
//!   shed. That is the same correction the old sudden load step needed, without the
//!   dynamic overshoot on top.
//!
//! **The body's motion starts at zero, its zero-energy modes do not.** A converged
//! state still moves a little: the artificial viscosity, which the equilibrium test
//! counts, holds part of its load (README "What converged means"). Most of that motion
//! is the zero-energy (checkerboard) modes of particle integration, which carry no
//! load and creep at a speed the viscosity sets. Each solid velocity is split into its
//! kernel average over the solid neighbours (the body's motion: a mechanism's momentum)
//! and the rest (those modes). The average starts at zero, so the level starts from
//! the scaled *static* state of the body and its verdict does not carry the previous
//! level's motion; the rest is scaled by r like the forces that drive it, so that the
//! modes go on creeping as they were instead of being released to ring again and be
//! damped back over a thousand steps. Measured 2026-12-22 against zeroing every
//! velocity (one thread, the shipped studies, the geostatic step then adaptive, same SF
//! in all four): condition A2 replicate 0 at 6 m 15,420 → 7,340 level steps (elastic levels 1,000–2,800 → 80–400),
//! the paper's simple slope 75,050 → 40,190 (its levels near the SF no longer run into
//! `run.max_steps`), the vertical cut at 20 per height 33,750 → 32,110, the flat c–φ
//! slope 21,670 → 21,820. (Scaling the whole velocity instead halved the simple slope's
//! elastic levels too but moved the coarse flat c–φ slope's F_g by 5%, from 4.0 to 4.2:
//! it carried the mechanism's momentum into the next level.)
//!
//! The joint contact's shear springs (physics::joint_contact) are part of the stress
//! state and are scaled alike: left at F_old they would hold the scaled body back by
//! (1 − 1/r) of their shear, and a deep joint pair's shear is many times its particles'
//! weight (unscaled, a fissured slope's levels began with an unbalanced-force ratio of
//! about 1, i.e. RMS accelerations of g, and crept to `run.max_steps`).
//!
//! **Debris is not thrown.** A level can be stable while a few particles have come off
//! the face and fallen metres; scaling *their* displacement would throw them (r − 1)·u
//! further, into the ground or another particle (a fissured slope's level began with
//! an unbalanced-force ratio of 3.2 that way). So no particle is moved by more than
//! `MAX_SHIFT`·dx: the body's own displacements are orders of magnitude below that
//! (1.4 cm at dx = 10 m on a 486 m slope), so the cap only ever touches debris.
//!
//! The pressure is scaled (p → r·p) and so is the density's departure from ρ0; the
//! plastic pressure offset takes up the difference, so that p = EOS(ρ, e) + p_shift
//! still holds (exactly r·p_shift for the linear EOS). Strength reduction changes no
//! load: its levels start as they are.

use crate::solver::Solver;
use crate::sph::Kind;
use crate::sph::reduce::map_particles;
use crate::sph::shepard;

/// The scaled start moves no particle by more than this many spacings.
pub const MAX_SHIFT: f64 = 0.1;

/// Scales the solver's displacement (solids) and stress (solids and fixed walls, which
/// carry their own stress) by `r` about the reference positions; each solid velocity
/// becomes r times its departure from its kernel average ([`rough_velocity`]); the
/// joint shear history is scaled too. The caller then calls `Solver::state_changed`
/// (neighbour lists, forces, time step).
#[allow(clippy::needless_range_loop)] // i indexes a dozen per-particle fields
pub fn scale_state(solver: &mut Solver, r: f64) {
    let rough = rough_velocity(solver);
    let rough_u = rough_displacement(solver);
    let eos = solver.model.eos;
    let max_shift = MAX_SHIFT * solver.model.dx;
    let p = &mut solver.model.particles;
    for i in 0..p.len() {
        let solid = p.kind[i] == Kind::Solid;
        let fixed_wall = p.is_fixed_wall(i);
        if !solid && !fixed_wall {
            continue;
        }
        if solid {
            // The body's (smooth) displacement scales, its zero-energy part stays.
            let [rx, ry] = rough_u[i];
            let (ux, uy) = (p.x[i] - p.x_ref[i] - rx, p.y[i] - p.y_ref[i] - ry);
            let shift = (r - 1.0) * (ux * ux + uy * uy).sqrt();
            let s = if shift > max_shift { 1.0 + (r - 1.0) * max_shift / shift } else { r };
            p.x[i] = p.x_ref[i] + s * ux + rx;
            p.y[i] = p.y_ref[i] + s * uy + ry;
            p.vx[i] = r * rough[i][0];
            p.vy[i] = r * rough[i][1];
        }
        p.rho[i] = p.rho0[i] + r * (p.rho[i] - p.rho0[i]);
        p.txx[i] *= r;
        p.tyy[i] *= r;
        p.txy[i] *= r;
        p.p[i] *= r;
        p.p_shift[i] = p.p[i] - eos.pressure(p.bulk[i], p.rho[i], p.rho0[i], p.e[i]);
    }
    if let Some(jc) = solver.model.joints.as_mut() {
        jc.scale_history(r);
    }
}

/// Each solid particle's displacement less its Shepard average over the solid
/// neighbours it is intact with (as [`rough_velocity`], but not across a fissure or a
/// crack): the zero-energy part of the displacement. Over intact pairs only, because
/// slip on a fissure or across a crack is the body's displacement, not a zero-energy
/// mode, and must scale with the rest.
pub fn rough_displacement(solver: &Solver) -> Vec<[f64; 2]> {
    let p = &solver.model.particles;
    departure(solver, |k, i, j| solver.pair_is_intact(k, i, j), |j| [p.x[j] - p.x_ref[j], p.y[j] - p.y_ref[j]])
}

/// Each solid particle's velocity less its Shepard average over its solid neighbours
/// (itself included, weights m_j/ρ_j W_ij): the part of the motion that is not the
/// body's, the zero-energy modes. Zero for walls. Gathered per particle in list order.
pub fn rough_velocity(solver: &Solver) -> Vec<[f64; 2]> {
    let p = &solver.model.particles;
    departure(solver, |_, _, _| true, |j| [p.vx[j], p.vy[j]])
}

/// `field(i)` less its Shepard average over the solid neighbours j (the k-th stored
/// pairs) that `keep(k, i, j)` accepts, for every solid particle; zero for walls.
fn departure(
    solver: &Solver,
    keep: impl Fn(usize, usize, usize) -> bool + Sync,
    field: impl Fn(usize) -> [f64; 2] + Sync,
) -> Vec<[f64; 2]> {
    let p = &solver.model.particles;
    let (kernel, nl) = (&solver.model.kernel, &solver.nl);
    map_particles(p.len(), |i| {
        if p.kind[i] != Kind::Solid {
            return [0.0; 2];
        }
        let mean = shepard::solid_average_over(p, kernel, nl, i, |k, j| keep(k, i, j), &field);
        let own = field(i);
        [own[0] - mean[0], own[1] - mean[1]]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniform velocity (the body moving) starts the level at rest; a checkerboard
    /// (−1)^(i+j) on the lattice (a zero-energy mode) is kept, scaled by r, in the
    /// plate's interior (more than a kernel support from its edges, where the pattern is
    /// not balanced), to 1%. A uniform strain scales by r, a checkerboard displacement
    /// stays as it is.
    #[test]
    fn the_body_s_motion_starts_at_rest_and_a_checkerboard_goes_on() {
        let study = crate::run::bench::plate_study(4_000);
        let model = crate::scene::build(&study, 1).unwrap().model;
        let mut solver = Solver::new(model);
        let (dx, support) = (solver.model.dx, solver.model.kernel.support());
        let p = &solver.model.particles;
        let solid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
        let range = |v: &[f64]| solid.iter().fold((f64::MAX, f64::MIN), |(a, b), &i| (a.min(v[i]), b.max(v[i])));
        let ((x0, x1), (y0, y1)) = (range(&p.x_ref), range(&p.y_ref));
        let inner = |i: usize| {
            let (x, y) = (p.x_ref[i], p.y_ref[i]);
            x - x0 > support && x1 - x > support && y - y0 > support && y1 - y > support
        };
        let interior: Vec<usize> = solid.iter().copied().filter(|&i| inner(i)).collect();
        assert!(interior.len() > 500);
        let sign: Vec<f64> = (0..p.len())
            .map(|i| {
                let (a, b) = (((p.x_ref[i] - x0) / dx).round() as i64, ((p.y_ref[i] - y0) / dx).round() as i64);
                if (a + b).rem_euclid(2) == 0 { 1.0 } else { -1.0 }
            })
            .collect();
        for &i in &solid {
            solver.model.particles.vx[i] = 0.3 + 0.01 * sign[i];
            solver.model.particles.vy[i] = -0.2;
        }
        // The displacement alike: a uniform strain (the body's) and a checkerboard.
        let (strain, bump) = (1e-4, 1e-3 * dx);
        for &i in &solid {
            let q = &mut solver.model.particles;
            q.x[i] = q.x_ref[i] * (1.0 + strain) + bump * sign[i];
            q.y[i] = q.y_ref[i];
        }
        scale_state(&mut solver, 1.5);
        let p = &solver.model.particles;
        for &i in &interior {
            assert!((p.vx[i] - 1.5 * 0.01 * sign[i]).abs() < 1.5e-4, "vx {} at {i}", p.vx[i]);
            assert!(p.vy[i].abs() < 1e-12, "vy {} at {i}", p.vy[i]);
            // The strain scales by 1.5, the checkerboard stays (to 1% of it).
            let expected = p.x_ref[i] * (1.0 + 1.5 * strain) + bump * sign[i];
            assert!((p.x[i] - expected).abs() < 1e-2 * bump, "x off by {:e} at {i}", p.x[i] - expected);
        }
    }
}
