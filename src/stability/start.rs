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
//!   away from its neighbours (scaling only the elastic ones would).
//! * **Admissibility** is what scaling can break: an elastic particle's rσ is exactly
//!   its new state (linear elasticity under gravity), but a particle on the yield
//!   surface (or a brittle one close to its strength) is pushed outside it. We let the
//!   material decide: the first step's return mapping (plasticity) or fracture check
//!   (brittle) corrects such particles, and the relaxation redistributes the load they
//!   shed. That is the same correction the old sudden load step needed, without the
//!   dynamic overshoot on top.
//!
//! Velocities start at zero: the level starts from the scaled *static* state, so that
//! its verdict does not carry the previous level's damping history. (A converged state
//! still has the small velocities at which the damping and the artificial viscosity
//! balance its last residual; scaling them instead of zeroing them halves the steps of
//! elastic levels, 7,910 against 15,310 on the paper's simple slope, but moved the
//! coarse flat c–φ slope's F_g by 5%, from 4.0 to 4.2.)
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

/// The scaled start moves no particle by more than this many spacings.
pub const MAX_SHIFT: f64 = 0.1;

/// Scales the solver's displacement (solids) and stress (solids and fixed walls, which
/// carry their own stress) by `r` about the reference positions; solid velocities are
/// zeroed; the joint shear history is scaled too. The caller then calls
/// `Solver::state_changed` (neighbour lists, forces, time step).
pub fn scale_state(solver: &mut Solver, r: f64) {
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
            let (ux, uy) = (p.x[i] - p.x_ref[i], p.y[i] - p.y_ref[i]);
            let shift = (r - 1.0) * (ux * ux + uy * uy).sqrt();
            let s = if shift > max_shift { 1.0 + (r - 1.0) * max_shift / shift } else { r };
            p.x[i] = p.x_ref[i] + s * ux;
            p.y[i] = p.y_ref[i] + s * uy;
            p.vx[i] = 0.0;
            p.vy[i] = 0.0;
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
