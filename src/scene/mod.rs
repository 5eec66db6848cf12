//! Geometry → particles: each scene kind builds its solid and wall particles, its
//! monitors and the constants of a `Model`.

pub mod column;
pub mod lattice;
pub mod material;
pub mod monitors;
pub mod plate;
pub mod slope;
pub mod specimen;

use crate::physics::artificial_stress::ArtificialStress;
use crate::physics::eos::EquationOfState;
use crate::physics::fracture::FractureCoupling;
use crate::physics::hourglass::HourglassControl;
use crate::physics::joint_contact::{Coulomb, JointContact};
use crate::physics::viscosity::MonaghanViscosity;
use crate::random::fissures::FissureBand;
use crate::solver::Model;
use crate::solver::constitutive::Constitutive;
use crate::solver::model::MonitorPoint;
use crate::sph::{Kernel, Kind, Particles};
use crate::study::schema::{Coupling, DamagedContact, Eos, Fracture, MaterialModel, Scene, Study};

/// The ξ coupling used when the study has no `fracture` section (README, "Fracture
/// coupling": chosen on the specimen and slope comparisons).
pub const DEFAULT_COUPLING: Coupling = Coupling::Pairwise;

/// Where the body is: the bounding box of its particle lattice (snapped to the spacing)
/// and size, before any motion. The box as drawn, the same at every spacing, is
/// `Scene::extent`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Body {
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
}

/// Particles and monitors as a scene builds them, before the model's constants.
pub struct Geometry {
    pub particles: Particles,
    pub body: Body,
    pub monitors: Vec<MonitorPoint>,
    /// The length used for the lowest-frequency first guess.
    pub body_length: f64,
}

/// A model ready to run, with the body it was built from.
pub struct SceneModel {
    pub model: Model,
    pub body: Body,
}

/// Builds the scene of a validated study; `seed` is the run's seed (fissures and
/// heterogeneity draw from their own sub-streams of it).
pub fn build(study: &Study, seed: u64) -> anyhow::Result<SceneModel> {
    let res = study.scene.resolution();
    let dx = res.spacing;
    let h = res.smoothing_ratio * dx;
    let kernel = Kernel::new(study.numerics.kernel, h);
    let elastic = material::Elastic::from_material(&study.material);
    let geometry = match &study.scene {
        Scene::Column(s) => column::build(s, &elastic, kernel.support()),
        Scene::Plate(s) => plate::build(s, &elastic, kernel.support()),
        Scene::Slope(s) => slope::build(s, &elastic, kernel.support()),
        Scene::Specimen(s) => specimen::build(s, &elastic, kernel.support()),
    };
    let Geometry { mut particles, body, mut monitors, body_length } = geometry;
    if let Some(requested) = &study.monitors {
        monitors = monitors::resolve(requested, &particles, &body, &study.scene)?;
    }
    if let Scene::Plate(s) = &study.scene {
        plate::set_initial_velocity(s, &mut particles, &elastic);
    }
    material::assign_strength(&mut particles, &study.material);
    // The body as drawn, not as snapped to the lattice: the random fields and the
    // default fissure region must not move with the spacing.
    let extent = study.scene.extent();
    if let Some(het) = &study.heterogeneity {
        material::apply_heterogeneity(&mut particles, het, &study.material, extent, seed)?;
    }
    let fissures = match &study.fissures {
        Some(spec) => {
            let list =
                crate::random::fissures::generate(spec, extent, seed).map_err(|e| anyhow::anyhow!("fissures: {e}"))?;
            let xi = match spec.band {
                FissureBand::Joint => 1.0,
                FissureBand::Void => 0.0,
            };
            material::mark_fissures(&mut particles, &list, dx, xi);
            list
        }
        None => Vec::new(),
    };
    let constitutive = match study.material.model {
        MaterialModel::Elastic => Constitutive::Elastic,
        MaterialModel::Brittle => Constitutive::Brittle,
        MaterialModel::MohrCoulomb => Constitutive::MohrCoulomb,
    };
    let fracture_spec = study.fracture.unwrap_or(Fracture {
        coupling: DEFAULT_COUPLING,
        damaged: DamagedContact::Contact,
        nonlocal_length: None,
        nonlocal_block: None,
        residual_friction_angle: None,
    });
    let fracture = (constitutive == Constitutive::Brittle || !fissures.is_empty())
        .then_some(FractureCoupling { coupling: fracture_spec.coupling, damaged: fracture_spec.damaged });
    let joint = joint_strength(study)?;
    let joints = fracture.filter(FractureCoupling::keeps_contact).map(|_| joint_contact(study, joint, &fracture_spec));
    let fissure_band = study
        .fissures
        .as_ref()
        .filter(|f| f.band == FissureBand::Joint && !fissures.is_empty())
        .and(joint)
        .map(|(phi_j, c_j)| Coulomb::new(phi_j, c_j));
    let eos = match study.material.eos {
        Eos::Linear => EquationOfState::Linear,
        Eos::MieGruneisen(mg) => EquationOfState::MieGruneisen { gamma: mg.gamma, b0: mg.b0, c0: mg.c0 },
    };
    let av = study.numerics.artificial_viscosity;
    let viscosity = (av.alpha > 0.0 || av.beta > 0.0).then_some(MonaghanViscosity { alpha: av.alpha, beta: av.beta });
    let artificial_stress = (study.numerics.artificial_stress > 0.0).then(|| ArtificialStress {
        epsilon: study.numerics.artificial_stress,
        exponent: study.numerics.artificial_stress_exponent,
        w_dx: kernel.w(dx),
    });
    let wave_speed = (0..particles.len())
        .filter(|&i| particles.kind[i] == Kind::Solid)
        .map(|i| ((particles.bulk[i] + 4.0 * particles.shear[i] / 3.0) / particles.rho0[i]).sqrt())
        .fold(0.0, f64::max);
    let external = match &study.scene {
        Scene::Specimen(s) if s.confining_pressure > 0.0 => specimen::confining_accelerations(s, &particles),
        _ => Vec::new(),
    };
    let model = Model {
        particles,
        kernel,
        dx,
        gravity: study.gravity,
        gravity_factor: 1.0,
        eos,
        viscosity,
        artificial_stress,
        damping: study.numerics.damping,
        cfl: study.numerics.cfl,
        xsph: study.numerics.xsph,
        kernel_correction: study.numerics.kernel_correction,
        hourglass: (study.numerics.hourglass > 0.0 || study.numerics.hourglass_viscosity > 0.0).then_some(
            HourglassControl { alpha: study.numerics.hourglass, viscosity: study.numerics.hourglass_viscosity },
        ),
        equilibrium_tolerance: study.numerics.equilibrium_tolerance,
        equilibrium_at_rest: study.numerics.equilibrium_at_rest,
        monitors,
        constitutive,
        material_limits: true,
        strength_factor: 1.0,
        fracture,
        nonlocal_length: study.fracture.and_then(|f| f.nonlocal_length),
        nonlocal_block: study.fracture.and_then(|f| f.nonlocal_block),
        fissures,
        joints,
        fissure_band,
        heterogeneous: study.heterogeneity.is_some(),
        external,
        slip_velocity: Vec::new(),
        wave_speed,
        body_length,
    };
    Ok(SceneModel { model, body })
}

/// The fissures' strength (φ_j in degrees, c_j in Pa): `fissures.friction_angle` and
/// `fissures.cohesion`, both required (the study check refuses a block without them),
/// or `None` without fissures.
fn joint_strength(study: &Study) -> anyhow::Result<Option<(f64, f64)>> {
    let Some(f) = &study.fissures else { return Ok(None) };
    let need = |v: Option<f64>, key: &str| v.ok_or_else(|| anyhow::anyhow!("{key} is required with fissures"));
    Ok(Some((need(f.friction_angle, "fissures.friction_angle")?, need(f.cohesion, "fissures.cohesion")?)))
}

/// The frictional contact of fissure faces and broken rock (physics::joint_contact):
/// the joints' strength, and `fracture.residual_friction_angle` for broken rock, by
/// default the material's friction angle (the joints' for a material without one,
/// which has no broken rock). Without fissures no pair is a joint's, and the joint
/// strength given to the contact (frictionless) never acts.
fn joint_contact(study: &Study, joint: Option<(f64, f64)>, fracture: &Fracture) -> JointContact {
    let (phi_j, c_j) = joint.unwrap_or((0.0, 0.0));
    let phi_r = fracture.residual_friction_angle.or(study.material.friction_angle).unwrap_or(phi_j);
    JointContact::new(Coulomb::new(phi_j, c_j), Coulomb::new(phi_r, 0.0))
}

/// Wall layers so that a solid particle's support is always full: at least three,
/// and at least 2h thick.
pub fn wall_layers(spacing: f64, support: f64) -> usize {
    ((support / spacing).ceil() as usize).max(3)
}
