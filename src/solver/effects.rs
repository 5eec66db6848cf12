//! Which physics terms a model needs. The solver assembles exactly these, and
//! `summary.json` lists them by name, so a user can see what was simulated.

use super::Model;
use crate::study::schema::Damping;

#[derive(Debug, Clone, PartialEq)]
pub struct Effects {
    pub energy: bool,
    pub viscosity: bool,
    pub artificial_stress: bool,
    pub hourglass: bool,
    pub walls: bool,
    pub gravity: bool,
    pub damping: bool,
    pub constitutive: Option<&'static str>,
    pub fissures: bool,
    pub heterogeneity: bool,
}

impl Effects {
    pub fn of(model: &Model) -> Effects {
        Effects {
            energy: model.eos.needs_energy(),
            viscosity: model.viscosity.is_some(),
            artificial_stress: model.artificial_stress.is_some(),
            hourglass: model.hourglass.is_some(),
            walls: model.has_walls(),
            gravity: model.gravity > 0.0,
            damping: model.damping != Damping::None,
            constitutive: model.constitutive.name(),
            fissures: !model.fissures.is_empty(),
            heterogeneity: model.heterogeneous,
        }
    }

    /// Names of the active effects, in pipeline order.
    pub fn names(&self, model: &Model) -> Vec<String> {
        let mut names = vec!["continuity".to_string(), "stress_rate_jaumann".to_string()];
        names.push(match model.eos {
            crate::physics::eos::EquationOfState::Linear => "eos_linear".into(),
            crate::physics::eos::EquationOfState::MieGruneisen { .. } => "eos_mie_gruneisen".into(),
        });
        if self.energy {
            names.push("energy".into());
        }
        if let Some(c) = self.constitutive {
            names.push(c.into());
        }
        if let Some(f) = &model.fracture {
            names.push(format!(
                "xi_coupling_{}",
                match f.coupling {
                    crate::study::schema::Coupling::Paper => "paper",
                    crate::study::schema::Coupling::Pairwise => "pairwise",
                }
            ));
        }
        if self.fissures {
            names.push("fissures_rfgm".into());
        }
        if model.joints.is_some() {
            names.push("joint_contact_coulomb".into());
        }
        if self.heterogeneity {
            names.push("heterogeneity_weibull".into());
        }
        names.push("momentum".into());
        if self.gravity {
            names.push("gravity".into());
        }
        if self.viscosity {
            names.push("artificial_viscosity".into());
        }
        if self.artificial_stress {
            names.push("artificial_stress".into());
        }
        if model.kernel_correction {
            names.push("kernel_gradient_correction".into());
        }
        if self.hourglass {
            names.push("hourglass_control".into());
        }
        if model.xsph > 0.0 {
            names.push("xsph".into());
        }
        if self.walls {
            names.push("walls".into());
        }
        if self.damping {
            names.push(match model.damping {
                Damping::Adaptive => "damping_adaptive".into(),
                Damping::Kinetic => "damping_kinetic".into(),
                Damping::Viscous { .. } => "damping_viscous".into(),
                Damping::None => unreachable!(),
            });
        }
        names
    }
}
