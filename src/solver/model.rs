//! A model: particles plus every constant the solver needs, fixed for a run.

use super::constitutive::Constitutive;
use crate::physics::artificial_stress::ArtificialStress;
use crate::physics::damping::Damping;
use crate::physics::eos::EquationOfState;
use crate::physics::fracture::FractureCoupling;
use crate::physics::hourglass::HourglassControl;
use crate::physics::joint_contact::{Coulomb, JointContact};
use crate::physics::viscosity::MonaghanViscosity;
use crate::random::fissures::Fissure;
use crate::sph::{Kernel, Particles};

/// A point whose displacement is recorded: the particle nearest to it at the start.
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorPoint {
    pub name: String,
    pub particle: usize,
}

#[derive(Debug, Clone)]
pub struct Model {
    pub particles: Particles,
    pub kernel: Kernel,
    /// Initial particle spacing.
    pub dx: f64,
    /// Gravity magnitude g (m/s², acting in −y) before any factor.
    pub gravity: f64,
    /// Gravity factor of the gravity increase method (1 otherwise), Eq. 13.
    pub gravity_factor: f64,
    pub eos: EquationOfState,
    pub viscosity: Option<MonaghanViscosity>,
    pub artificial_stress: Option<ArtificialStress>,
    pub damping: Damping,
    pub cfl: f64,
    /// XSPH ε (0: off).
    pub xsph: f64,
    /// Bonet–Lok correction of the velocity gradient.
    pub kernel_correction: bool,
    /// Ganzenmüller hourglass control (`None`: off).
    pub hourglass: Option<HourglassControl>,
    pub equilibrium_tolerance: f64,
    /// Whether equilibrium also needs the forces at rest balanced
    /// (`Solver::unbalanced_force_ratio_at_rest`).
    pub equilibrium_at_rest: bool,
    pub monitors: Vec<MonitorPoint>,
    pub constitutive: Constitutive,
    /// Whether plasticity and fracture act (off during the elastic geostatic step).
    pub material_limits: bool,
    /// Strength-reduction factor F (c/F, tan φ/F, σt/F); 1 otherwise.
    pub strength_factor: f64,
    /// The ξ coupling; `None` when nothing can break (no brittle material, no fissures).
    pub fracture: Option<FractureCoupling>,
    /// Critical distance ℓ of the nonlocal strength (`physics::nonlocal_strength`);
    /// `None`: Eq. 8–9 on each particle's own stress.
    pub nonlocal_length: Option<f64>,
    /// Block size of the coarse-grained average (`solver::nonlocal`); `None`: automatic.
    pub nonlocal_block: Option<u32>,
    /// Pre-existing fissures: pairs whose reference positions lie on either side of one
    /// never interact (except by contact).
    pub fissures: Vec<Fissure>,
    /// Frictional contact of fissure faces and broken rock, with its per-pair shear
    /// history (`None` without `fracture.damaged: contact`).
    pub joints: Option<JointContact>,
    /// The joint strength c_j, φ_j a fissure band's particles hold on their fissure's
    /// plane (`fissures.band: joint`, ξ = 1, physics::weak_plane); `None` for `void`
    /// (ξ = 0) or without fissures.
    pub fissure_band: Option<Coulomb>,
    /// Roller walls: the solid's velocity extrapolated onto each wall particle (its
    /// tangential part is what the wall "moves" with for velocity gradients); empty
    /// until the first wall pass.
    pub slip_velocity: Vec<[f64; 2]>,
    /// Prescribed external accelerations per particle (boundary tractions such as a
    /// confining pressure); empty for none.
    pub external: Vec<[f64; 2]>,
    /// Whether material properties vary per particle (Weibull, Eq. 14).
    pub heterogeneous: bool,
    /// Largest longitudinal wave speed √((K + 4G/3)/ρ0) over the solid.
    pub wave_speed: f64,
    /// A length of the body (its height for a column or slope, its length for a plate),
    /// used for the first guess of the lowest frequency.
    pub body_length: f64,
}

impl Model {
    /// The gravity vector currently acting, (0, −g·factor).
    pub fn gravity_vector(&self) -> [f64; 2] {
        [0.0, -self.gravity * self.gravity_factor]
    }

    pub fn has_walls(&self) -> bool {
        self.particles.kind.contains(&crate::sph::Kind::Wall)
    }

    /// Reorders everything held per particle by `order` (order[k] = old index of the
    /// new k-th particle): the particles' arrays, the external accelerations and the
    /// monitors' indices. (Before 2026-12-18 the external accelerations kept the old
    /// order, so a confining traction pushed on whichever particles took the edge
    /// columns' indices.)
    pub fn permute(&mut self, order: &[usize]) {
        self.particles.permute(order);
        if !self.external.is_empty() {
            let old = std::mem::take(&mut self.external);
            self.external = order.iter().map(|&i| old[i]).collect();
        }
        for m in &mut self.monitors {
            m.particle = order.iter().position(|&o| o == m.particle).expect("monitor particle exists");
        }
    }
}
