//! The physics terms a run simulates, assembled once from the model when the solver is
//! built: one list per pass. `solver::passes` runs exactly these lists, and
//! `summary.json`'s `active_effects` is printed from them, so the two cannot drift.
//! An effect the study does not ask for is not in any list and costs nothing.
//!
//! Each variant delegates to its physics file (what it prepares per particle, what it
//! adds per pair). The hot loops run the lists compiled into fields (`compiled`), the
//! same terms in the same order, with no `dyn` and no per-pair walk over a list.

use super::Model;
use super::compiled::{PairSet, RateSet};
use super::constitutive::Constitutive;
use super::nonlocal_blocks;
use crate::physics::artificial_stress::ArtificialStress;
use crate::physics::damping::{self, Damping};
use crate::physics::eos::EquationOfState;
use crate::physics::fracture::Coupling;
use crate::physics::hourglass::HourglassControl;
use crate::physics::viscosity::MonaghanViscosity;
use crate::physics::xsph::Xsph;

/// Pass A (rates): what each neighbour adds to particle i's sums, and what the term
/// makes of them per particle (`passes::rates`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateTerm {
    /// Continuity, Eq. 1: dρ/dt = Σ m_j v_ij·∇W (physics::continuity).
    Continuity,
    /// The velocity gradient, Eq. 5, with the neighbour volume m_j/ρ_j.
    VelocityGradient,
    /// The Bonet–Lok corrected gradient L̃ and dρ/dt = −ρ tr L̃, replacing the two
    /// above (physics::kernel_correction).
    CorrectedKinematics,
    /// The Jaumann Hooke stress rate, Eq. 4 (physics::stress_rate).
    Jaumann,
    /// The energy equation (physics::energy), with the Mie–Grüneisen EOS.
    Energy,
    /// XSPH position smoothing (physics::xsph).
    Xsph(Xsph),
}

/// What pass B prepares per particle before its neighbour loop, in list order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prepared {
    /// Roller walls take the solid's extrapolated stress (physics::walls).
    WallStress,
    /// σ/ρ² (physics::momentum).
    StressOverRho2,
    /// The artificial stress tensor R (physics::artificial_stress).
    ArtificialStress(ArtificialStress),
    /// The correction matrices C = M⁻ᵀ (physics::kernel_correction).
    CorrectionMatrix,
    /// The hourglass control's deformation gradients F and rates Ḟ (physics::hourglass).
    DeformationGradient,
}

/// Pass B (forces): what each pair adds. `tensor` terms add to the symmetric pair
/// tensor T of Eq. 7 (which is then applied as m_j T·∇W), `force` terms add an
/// acceleration directly; a term acts on the pair modes it names
/// (`physics::fracture::PairMode`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairTerm {
    /// σ_i/ρ_i² + σ_j/ρ_j² on intact pairs (Eq. 7), through the corrected kernel
    /// gradient with the kernel correction.
    Stress {
        corrected: bool,
    },
    /// The compressive contact pressure of broken pairs (physics::fracture).
    DamagedContact,
    /// The Coulomb joint contact (physics::joint_contact) of broken pairs to solid
    /// neighbours (`fracture.damaged: contact`, `Model::joints`): on those pairs it
    /// replaces `DamagedContact` and `Viscosity` (its normal force has the compressive
    /// pressures and the viscosity on the normal relative velocity, the viscosity given
    /// here); pairs with walls keep `DamagedContact`.
    JointContact(Option<MonaghanViscosity>),
    ArtificialStress(ArtificialStress),
    Viscosity(MonaghanViscosity),
    Hourglass(HourglassControl),
}

/// Per-particle accelerations added after the pair sums of pass B.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyForce {
    /// Prescribed boundary tractions (e.g. a confining pressure).
    External,
    /// Gravity times the current factor (Eq. 13).
    Gravity,
}

/// What the state update does per particle after pass A (`integrator`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParticleUpdate {
    Eos(EquationOfState),
    /// The internal energy is integrated.
    Energy,
    /// Plastic return or fracture check.
    Material(Constitutive),
    /// The fracture check judged on the stress averaged over the critical distance ℓ
    /// (m) instead of the particle's own (physics::nonlocal_strength, solver::nonlocal).
    /// `block` > 1: averaged over s × s blocks of particles (coarse-grained).
    NonlocalStrength {
        length: f64,
        block: usize,
    },
    /// Velocities are damped (physics::damping).
    Damping(Damping),
    /// The viscous hourglass control (physics::hourglass, β = `viscosity`): a pair
    /// dashpot summed after pass B in its own loop and applied in the kick like the
    /// damping, not counted in the unbalanced force (`Solver::unbalanced_force_ratio`),
    /// so a mechanism creeping against it is not taken for equilibrium.
    HourglassDashpot(HourglassControl),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Effects {
    /// Pass A for intact particles (and fixed walls).
    pub rates: Vec<RateTerm>,
    /// Pass A for damaged particles that keep contact: continuity over all neighbours.
    pub damaged_rates: Vec<RateTerm>,
    pub prepared: Vec<Prepared>,
    pub pairs: Vec<PairTerm>,
    pub body: Vec<BodyForce>,
    pub updates: Vec<ParticleUpdate>,
    /// `rates`, `damaged_rates` and `pairs` compiled for the hot loops (`compiled`).
    pub rate_set: RateSet,
    pub damaged_rate_set: RateSet,
    pub pair_set: PairSet,
}

impl Effects {
    /// The lists for a model; the order within each list is the summation order.
    pub fn of(model: &Model) -> Effects {
        let correct = model.kernel_correction;
        let energy = model.eos.needs_energy();
        let xsph = (model.xsph > 0.0).then_some(RateTerm::Xsph(Xsph { epsilon: model.xsph }));
        let kinematics: &[RateTerm] = if correct {
            &[RateTerm::CorrectedKinematics]
        } else {
            &[RateTerm::Continuity, RateTerm::VelocityGradient]
        };
        let per_particle = [Some(RateTerm::Jaumann), energy.then_some(RateTerm::Energy)];
        let rates: Vec<RateTerm> =
            kinematics.iter().copied().chain(per_particle.into_iter().flatten()).chain(xsph).collect();
        let keeps_contact = model.fracture.is_some_and(|f| f.keeps_contact());
        let damaged_rates: Vec<RateTerm> = if keeps_contact {
            [Some(RateTerm::Continuity), Some(RateTerm::Jaumann), energy.then_some(RateTerm::Energy)]
                .into_iter()
                .flatten()
                .collect()
        } else {
            Vec::new()
        };
        let prepared = [
            model.has_walls().then_some(Prepared::WallStress),
            Some(Prepared::StressOverRho2),
            model.artificial_stress.map(Prepared::ArtificialStress),
            correct.then_some(Prepared::CorrectionMatrix),
            model.hourglass.is_some().then_some(Prepared::DeformationGradient),
        ];
        let pairs = [
            Some(PairTerm::Stress { corrected: correct }),
            keeps_contact.then_some(PairTerm::DamagedContact),
            model.joints.as_ref().map(|_| PairTerm::JointContact(model.viscosity)),
            model.artificial_stress.map(PairTerm::ArtificialStress),
            model.viscosity.map(PairTerm::Viscosity),
            model.hourglass.filter(|h| h.alpha > 0.0).map(PairTerm::Hourglass),
        ];
        let body = [(!model.external.is_empty()).then_some(BodyForce::External), Some(BodyForce::Gravity)];
        let updates = [
            Some(ParticleUpdate::Eos(model.eos)),
            energy.then_some(ParticleUpdate::Energy),
            model.constitutive.name().map(|_| ParticleUpdate::Material(model.constitutive)),
            model.nonlocal_length.filter(|_| model.constitutive == Constitutive::Brittle).map(|length| {
                ParticleUpdate::NonlocalStrength {
                    length,
                    block: nonlocal_blocks::block_size(model.nonlocal_block, length, model.dx),
                }
            }),
            (model.damping != Damping::None).then_some(ParticleUpdate::Damping(model.damping)),
            model.hourglass.filter(|h| h.viscosity > 0.0).map(ParticleUpdate::HourglassDashpot),
        ];
        let pairs: Vec<PairTerm> = pairs.into_iter().flatten().collect();
        Effects {
            rate_set: RateSet::from_list(&rates),
            damaged_rate_set: RateSet::from_list(&damaged_rates),
            pair_set: PairSet::from_list(&pairs),
            rates,
            damaged_rates,
            prepared: prepared.into_iter().flatten().collect(),
            pairs,
            body: body.into_iter().flatten().collect(),
            updates: updates.into_iter().flatten().collect(),
        }
    }

    /// The critical distance ℓ when the fracture check uses the nonlocal strength.
    pub fn nonlocal_length(&self) -> Option<f64> {
        self.updates.iter().find_map(|u| match u {
            ParticleUpdate::NonlocalStrength { length, .. } => Some(*length),
            _ => None,
        })
    }

    /// The block size of the nonlocal average (1: exact), when there is one.
    pub fn nonlocal_block(&self) -> Option<usize> {
        self.updates.iter().find_map(|u| match u {
            ParticleUpdate::NonlocalStrength { block, .. } => Some(*block),
            _ => None,
        })
    }

    /// Whether the viscous hourglass control's dashpot acts.
    pub fn hourglass_dashpot(&self) -> bool {
        self.updates.iter().any(|u| matches!(u, ParticleUpdate::HourglassDashpot(_)))
    }

    /// Whether the internal energy is integrated.
    pub fn energy(&self) -> bool {
        self.updates.contains(&ParticleUpdate::Energy)
    }

    /// Whether pass A needs the kernel value W besides its gradient.
    pub fn rates_need_w(&self) -> bool {
        self.rates.iter().any(|t| matches!(t, RateTerm::Xsph(_)))
    }

    /// Whether pass B needs the kernel value W besides its gradient.
    pub fn pairs_need_w(&self) -> bool {
        self.pairs.iter().any(|t| matches!(t, PairTerm::ArtificialStress(_)))
    }

    /// The active effects by name, pass by pass: `model` adds what is not a term of a
    /// pass but decides which pairs and particles there are (the ξ coupling, the
    /// fissures, the heterogeneity).
    pub fn names(&self, model: &Model) -> Vec<String> {
        let mut names: Vec<&str> = Vec::new();
        for t in &self.rates {
            names.push(match t {
                RateTerm::Continuity => "continuity",
                RateTerm::VelocityGradient => "velocity_gradient",
                RateTerm::CorrectedKinematics => "kernel_gradient_correction",
                RateTerm::Jaumann => "stress_rate_jaumann",
                RateTerm::Energy => "energy",
                RateTerm::Xsph(_) => "xsph",
            });
        }
        for u in &self.updates {
            names.extend(match u {
                ParticleUpdate::Eos(EquationOfState::Linear) => Some("eos_linear"),
                ParticleUpdate::Eos(EquationOfState::MieGruneisen { .. }) => Some("eos_mie_gruneisen"),
                ParticleUpdate::Energy => None, // named with its rate
                ParticleUpdate::Material(c) => c.name(),
                ParticleUpdate::NonlocalStrength { block: 1, .. } => Some("nonlocal_strength"),
                ParticleUpdate::NonlocalStrength { .. } => Some("nonlocal_strength_blocks"),
                ParticleUpdate::Damping(d) => damping::effect_name(*d),
                ParticleUpdate::HourglassDashpot(_) => Some("hourglass_viscosity"),
            });
        }
        if let Some(f) = &model.fracture {
            names.push(match f.coupling {
                Coupling::Paper => "xi_coupling_paper",
                Coupling::Pairwise => "xi_coupling_pairwise",
            });
            if f.keeps_residual_strength() {
                names.push("residual_strength_mohr_coulomb");
            }
        }
        if !model.fissures.is_empty() {
            names.push("fissures_rfgm");
        }
        if model.fissure_band.is_some() {
            names.push("fissure_band_joint_strength");
        }
        if model.heterogeneous {
            names.push("heterogeneity_weibull");
        }
        names.extend(self.prepared.iter().filter_map(|p| (*p == Prepared::WallStress).then_some("walls")));
        for t in &self.pairs {
            names.push(match t {
                PairTerm::Stress { .. } => "momentum",
                PairTerm::DamagedContact => "damaged_contact",
                PairTerm::JointContact(_) => "joint_contact_coulomb",
                PairTerm::ArtificialStress(_) => "artificial_stress",
                PairTerm::Viscosity(_) => "artificial_viscosity",
                PairTerm::Hourglass(_) => "hourglass_control",
            });
        }
        let gravity = model.gravity > 0.0 && self.body.contains(&BodyForce::Gravity);
        names.extend(gravity.then_some("gravity"));
        names.extend(self.body.contains(&BodyForce::External).then_some("external_traction"));
        names.into_iter().map(String::from).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plate with the default numerics has artificial stress, viscosity and XSPH in
    /// its lists; switched off in the model, each is absent from both the list that
    /// runs and the names, and the kernel correction swaps the rate kinematics.
    #[test]
    fn lists_hold_exactly_the_requested_terms() {
        let study = crate::run::bench::plate_study(400);
        let mut model = crate::scene::build(&study, 1).unwrap().model;
        let on = Effects::of(&model);
        assert!(on.pairs.iter().any(|t| matches!(t, PairTerm::ArtificialStress(_))));
        assert!(on.pairs.iter().any(|t| matches!(t, PairTerm::Viscosity(_))));
        assert!(on.rates.iter().any(|t| matches!(t, RateTerm::Xsph(_))));
        assert!(on.prepared.contains(&Prepared::WallStress) && on.names(&model).contains(&"walls".to_string()));
        model.artificial_stress = None;
        model.viscosity = None;
        model.xsph = 0.0;
        model.kernel_correction = true;
        let off = Effects::of(&model);
        assert_eq!(off.pairs, [PairTerm::Stress { corrected: true }]);
        assert_eq!(off.rates, [RateTerm::CorrectedKinematics, RateTerm::Jaumann]);
        assert!(off.prepared.contains(&Prepared::CorrectionMatrix));
        assert!(!off.prepared.iter().any(|p| matches!(p, Prepared::ArtificialStress(_))));
        let names = off.names(&model);
        for gone in ["artificial_stress", "artificial_viscosity", "xsph", "continuity"] {
            assert!(!names.contains(&gone.to_string()), "{gone} in {names:?}");
        }
        assert!(names.contains(&"kernel_gradient_correction".to_string()));
        assert!(!off.hourglass_dashpot() && !names.iter().any(|n| n.starts_with("hourglass")));
    }

    /// The hourglass spring is a pair term of pass B, the dashpot a damping after it
    /// (left out of the unbalanced force); each is listed and named only when its
    /// coefficient is > 0, and both need the deformation gradients.
    #[test]
    fn hourglass_spring_and_dashpot_are_separate_effects() {
        use crate::physics::hourglass::HourglassControl;
        let study = crate::run::bench::plate_study(400);
        let mut model = crate::scene::build(&study, 1).unwrap().model;
        for (alpha, viscosity) in [(1.25, 0.0), (0.0, 0.5), (1.25, 0.5)] {
            model.hourglass = Some(HourglassControl { alpha, viscosity });
            let fx = Effects::of(&model);
            let names = fx.names(&model);
            let spring = fx.pairs.iter().any(|t| matches!(t, PairTerm::Hourglass(_)));
            assert_eq!(spring, alpha > 0.0);
            assert_eq!(names.contains(&"hourglass_control".to_string()), alpha > 0.0, "{names:?}");
            assert_eq!(fx.hourglass_dashpot(), viscosity > 0.0);
            assert_eq!(names.contains(&"hourglass_viscosity".to_string()), viscosity > 0.0, "{names:?}");
            assert!(fx.prepared.contains(&Prepared::DeformationGradient));
        }
    }
}
