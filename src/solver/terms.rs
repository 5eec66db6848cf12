//! The term interface: what a term of `effects` sees of a pair or a particle, and what
//! each variant does with it (one `match` arm per term, delegating to its physics
//! file). The loops that call these are in `passes`.

use super::effects::{PairTerm, RateTerm};
use crate::physics::fracture::{self, PairMode};
use crate::physics::hourglass::{Gradients, HourglassControl, PairCoefficients};
use crate::physics::joint_contact::JointContact;
use crate::physics::kernel_correction::CorrectedSums;
use crate::physics::stress_rate::{self, VelocityGradient};
use crate::physics::xsph::Xsph;
use crate::physics::{continuity, energy, momentum, walls};
use crate::random::fissures::Fissure;
use crate::sph::{Kernel, Kind, Particles};

/// One neighbour j of particle i in pass A, within the kernel support.
pub struct RatePair {
    pub i: usize,
    pub j: usize,
    /// x_i − x_j.
    pub dx: f64,
    pub dy: f64,
    /// W(r) (only when a term needs it, else 0) and ∇_i W_ij.
    pub w: f64,
    pub gx: f64,
    pub gy: f64,
    /// v_i − v_j as particle i sees it (`walls::relative_velocity`).
    pub vx: f64,
    pub vy: f64,
    /// 1/ρ_i.
    pub inv_rho_i: f64,
}

/// Particle i's pass-A sums.
#[derive(Debug, Clone, Copy, Default)]
pub struct RateSums {
    pub drho: f64,
    /// The velocity gradient (corrected, L̃, after `finish` with the kernel correction).
    pub grad: VelocityGradient,
    pub corrected: CorrectedSums,
    pub xsph: [f64; 2],
}

/// Per-particle rates from pass A.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Rate {
    pub density: f64,
    /// dτ/dt as (xx, yy, xy).
    pub stress: [f64; 3],
    pub energy: f64,
    /// The XSPH velocity correction added to the drift.
    pub shift: [f64; 2],
}

impl RateTerm {
    /// Neighbour j's contribution to particle i's sums; `vol` = m/ρ per particle.
    #[inline(always)]
    pub fn add(&self, p: &Particles, vol: &[f64], q: &RatePair, s: &mut RateSums) {
        match self {
            RateTerm::Continuity => s.drho += continuity::density_rate_term(p.mass[q.j], q.vx, q.vy, q.gx, q.gy),
            RateTerm::VelocityGradient => s.grad.add(vol[q.j], q.vx, q.vy, q.gx, q.gy),
            RateTerm::CorrectedKinematics => {
                s.corrected.add(p.mass[q.j] * q.inv_rho_i, (q.vx, q.vy), (q.dx, q.dy), (q.gx, q.gy))
            }
            RateTerm::Xsph(_) if p.kind[q.j] == Kind::Solid => {
                Xsph::add(&mut s.xsph, p.mass[q.j], q.w, p.rho[q.i], p.rho[q.j], q.vx, q.vy)
            }
            RateTerm::Xsph(_) | RateTerm::Jaumann | RateTerm::Energy => {}
        }
    }

    /// What the term makes of particle i's sums (in list order: the kinematics first).
    #[inline]
    pub fn finish(&self, p: &Particles, i: usize, s: &mut RateSums, out: &mut Rate) {
        match self {
            RateTerm::Continuity | RateTerm::VelocityGradient => {}
            RateTerm::CorrectedKinematics => (s.grad, s.drho) = s.corrected.finish(p.rho[i]),
            RateTerm::Jaumann => {
                out.stress = stress_rate::jaumann_rate(p.shear[i], &s.grad, p.txx[i], p.tyy[i], p.txy[i])
            }
            RateTerm::Energy => out.energy = energy::specific_energy_rate(p.stress(i), s.grad.strain_rate(), p.rho[i]),
            RateTerm::Xsph(x) => out.shift = x.correction(s.xsph),
        }
    }
}

/// Pass B's per-particle inputs, prepared before its neighbour loop (empty where the
/// term that reads them is off).
#[derive(Clone, Default)]
pub struct PairInputs {
    pub s_over_rho2: Vec<[f64; 3]>,
    /// The artificial stress tensors R.
    pub art: Vec<[f64; 3]>,
    /// The kernel-correction matrices C.
    pub correction: Vec<VelocityGradient>,
    /// The hourglass control's deformation gradients F and their rates Ḟ.
    pub deformation: Vec<Gradients>,
}

/// What every pair of pass B sees besides the pair itself.
pub struct ForceContext<'a> {
    pub p: &'a Particles,
    pub kernel: Kernel,
    /// Whether a term reads W (`ForcePair::w` is 0 otherwise).
    pub need_w: bool,
    pub inputs: &'a PairInputs,
    pub sound_speed: &'a [f64],
    /// The roller walls' slip velocities (`walls::relative_velocity`).
    pub slip: &'a [[f64; 2]],
    /// Fissure cut flags parallel to the neighbour list (empty without fissures).
    pub cuts: &'a [bool],
    /// The hourglass control's reference coefficients parallel to the neighbour list.
    pub hourglass: &'a [PairCoefficients],
    /// The current time step (0 before the first).
    pub dt: f64,
    /// The joint contact with its shear history (`None` when off) and the fissures whose
    /// normals its cut pairs use.
    pub joints: Option<&'a JointContact>,
    pub fissures: &'a [Fissure],
}

impl ForceContext<'_> {
    /// Whether the joint contact takes pair q (a broken pair to a solid neighbour), in
    /// place of `DamagedContact` and `Viscosity`.
    #[inline(always)]
    pub fn joint_pair(&self, q: &ForcePair) -> bool {
        self.joints.is_some() && q.mode == PairMode::Contact && self.p.kind[q.j] == Kind::Solid
    }
}

/// One stored pair (i, j), the k-th of the neighbour list, within the support.
pub struct ForcePair {
    pub i: usize,
    pub j: usize,
    pub k: usize,
    pub mode: PairMode,
    /// x_i − x_j, its squared length, W(r) (0 unless `ForceContext::need_w`), the
    /// gradient factor f (∇_i W_ij = f·x_ij) and ∇_i W_ij.
    pub dx: f64,
    pub dy: f64,
    pub r2: f64,
    pub w: f64,
    pub f: f64,
    pub gx: f64,
    pub gy: f64,
}

impl PairTerm {
    /// The term's part of the pair tensor T of Eq. 7.
    #[inline(always)]
    pub fn tensor(&self, c: &ForceContext, q: &ForcePair, t: &mut [f64; 3]) {
        let p = c.p;
        let (i, j) = (q.i, q.j);
        match (self, q.mode) {
            (PairTerm::Stress { corrected: false }, PairMode::Full) => {
                let (si, sj) = (c.inputs.s_over_rho2[i], c.inputs.s_over_rho2[j]);
                t[0] += si[0] + sj[0];
                t[1] += si[1] + sj[1];
                t[2] += si[2] + sj[2];
            }
            (PairTerm::DamagedContact, PairMode::Contact) if !c.joint_pair(q) => {
                let pc = fracture::contact_pressure(p.p[i], p.rho[i], p.p[j], p.rho[j]);
                t[0] += pc;
                t[1] += pc;
            }
            (PairTerm::ArtificialStress(a), PairMode::Full) => {
                let (ri, rj) = (c.inputs.art[i], c.inputs.art[j]);
                let fw = a.pair_weight(q.w);
                t[0] += fw * (ri[0] + rj[0]);
                t[1] += fw * (ri[1] + rj[1]);
                t[2] += fw * (ri[2] + rj[2]);
            }
            (PairTerm::Viscosity(v), _) if !c.joint_pair(q) => {
                let (vx, vy) = walls::relative_velocity(p, c.slip, i, j);
                let c_mean = 0.5 * (c.sound_speed[i] + c.sound_speed[j]);
                let pi = v.pi(c.kernel.h, vx * q.dx + vy * q.dy, q.r2, c_mean, 0.5 * (p.rho[i] + p.rho[j]));
                t[0] -= pi;
                t[1] -= pi;
            }
            _ => {}
        }
    }

    /// The term's direct acceleration of i.
    #[inline(always)]
    pub fn force(&self, c: &ForceContext, q: &ForcePair, f: &mut [f64; 2]) {
        let p = c.p;
        let (i, j) = (q.i, q.j);
        let add = match (self, q.mode) {
            (PairTerm::Stress { corrected: true }, PairMode::Full) => {
                let (si, sj) = (c.inputs.s_over_rho2[i], c.inputs.s_over_rho2[j]);
                let (ci, cj) = (&c.inputs.correction[i], &c.inputs.correction[j]);
                momentum::corrected_stress_acceleration(p.mass[j], (si, ci), (sj, cj), q.gx, q.gy)
            }
            (PairTerm::Hourglass(_), PairMode::Full) if p.kind[j] == Kind::Solid => {
                let spring = PairCoefficients { dashpot: 0.0, ..c.hourglass[q.k] };
                HourglassControl::pair_acceleration(p, &c.inputs.deformation, spring, i, j)
            }
            (PairTerm::JointContact(v), PairMode::Contact) if c.joint_pair(q) => {
                let Some(jc) = c.joints else { return };
                let rij = [q.dx, q.dy, q.r2.sqrt()];
                let frame = jc.frame(c.fissures, p, q.k, i, j, rij, q.f);
                let terms = JointContact::normal_terms(p, v.as_ref(), c.kernel.h, c.sound_speed, &frame, (i, j), rij);
                jc.acceleration(p, &frame, q.k, (i, j), terms)
            }
            _ => return,
        };
        f[0] += add[0];
        f[1] += add[1];
    }
}
