//! The study file's typed schema.
//!
//! Every key is documented in README.md ("The study file"). Keys that hold a physical
//! parameter have no default: leaving one out is an error, never a silent value.
//! Numerical controls (`numerics`, `run`) have documented defaults.
//!
//! Validation of ranges lives in `validate.rs`; this file only says what the keys are.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::physics::damping::Damping;
pub use crate::physics::fracture::{Coupling, DamagedContact};
use crate::random::dist::describe_inner_path;
pub use crate::random::dist::{DIST_FORMS, Dist, RandomDist};
pub use crate::random::fissures::{FissureGenerator, Fissures};
pub use crate::random::heterogeneity::{Heterogeneity, HeterogeneousProperty, WeibullMeanIs};
pub use crate::sph::kernel::KernelKind;
pub use crate::stability::settings::{Analysis, AnalysisMethod, LevelStart};

/// One study: a scene, a material, the physics switches, and optionally a design that
/// expands it into many runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    pub name: String,
    pub seed: u64,
    pub scene: Scene,
    pub material: Material,
    /// Gravitational acceleration (m/s²), acting in −y.
    pub gravity: f64,
    #[serde(default)]
    pub numerics: Numerics,
    #[serde(default)]
    pub run: RunControl,
    /// Fracture coupling of the brittle material (issue: IKSPH fracture).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fracture: Option<Fracture>,
    /// Weibull heterogeneity, Eq. 14.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heterogeneity: Option<Heterogeneity>,
    /// Random pre-existing fissures, RFGM (Sec. 2.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fissures: Option<Fissures>,
    /// Stability analysis (Sec. 2.6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<Analysis>,
    /// Points whose displacement goes to history.parquet. Default per scene kind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monitors: Option<Vec<Monitor>>,
    /// Parameter grid × samples × replicates. Absent: a single run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<Design>,
}

// ---------------------------------------------------------------------------------
// Scene
// ---------------------------------------------------------------------------------

/// What is simulated. `kind` selects the geometry keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Scene {
    Column(ColumnScene),
    Plate(PlateScene),
    Specimen(SpecimenScene),
    Slope(SlopeScene),
}

/// Particle spacing and smoothing length, shared by every scene kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Resolution {
    /// Particle spacing dx (m).
    pub spacing: f64,
    /// h / dx.
    pub smoothing_ratio: f64,
}

/// A laterally confined column: fixed base, roller sides, free top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnScene {
    pub width: f64,
    pub height: f64,
    pub spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
}

/// Gray, Monaghan & Swift (2001) cantilever plate, clamped at its left end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateScene {
    /// Free length L (m).
    pub length: f64,
    /// Thickness H (m).
    pub thickness: f64,
    pub spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    /// Length of the clamped part (m), behind x = 0.
    pub clamp_length: f64,
    /// Tip velocity of the initial first-mode velocity field as a fraction of c0 (V_f).
    pub tip_velocity_ratio: f64,
}

/// A rectangular specimen between rigid platens (Sec. 3.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenScene {
    pub width: f64,
    pub height: f64,
    pub spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    /// Axial strain rate imposed by the platens (1/s, > 0; its sense is `load`).
    pub strain_rate: f64,
    /// Compression (platens approach, frictionless) or tension (platens move apart
    /// and pull the specimen through the wall stress).
    #[serde(default)]
    pub load: SpecimenLoad,
    /// Confining pressure on the sides (Pa, compression positive). 0 = uniaxial.
    #[serde(default)]
    pub confining_pressure: f64,
    /// Stop when the axial strain reaches this value.
    pub max_strain: f64,
    /// Stop earlier, once the axial stress has fallen below this fraction of its peak
    /// after the peak (the test is over: the specimen has failed); 0 runs to
    /// `max_strain`. The final state then shows the failure pattern rather than debris.
    #[serde(default = "default_stop_below")]
    pub stop_below: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SpecimenLoad {
    #[default]
    Compression,
    Tension,
}

fn default_stop_below() -> f64 {
    0.1
}

/// A slope section: parametric (height, angle, crest, toe, base) or a polygon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlopeScene {
    pub spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    /// Slope height (m). Parametric form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Slope angle β (degrees from horizontal), 90 = vertical cut.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// Flat length behind the crest edge (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crest: Option<f64>,
    /// Flat length in front of the toe (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub toe: Option<f64>,
    /// Depth of the foundation below the toe (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<f64>,
    /// Any section as a closed polygon [[x, y], ...] (counter-clockwise or not);
    /// excludes the parametric keys. Its lowest edge sits on the fixed base.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
}

pub fn default_smoothing_ratio() -> f64 {
    1.3
}

impl Scene {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Scene::Column(_) => "column",
            Scene::Plate(_) => "plate",
            Scene::Specimen(_) => "specimen",
            Scene::Slope(_) => "slope",
        }
    }

    /// The body's box [[x0, y0], [x1, y1]] as the study draws it, before the particle
    /// lattice is snapped to the spacing (every solid particle's centre lies in it): the
    /// same at every spacing, so the random fields and the default fissure region are
    /// anchored to it. A slope's is its outline's (`scene::slope::outline`), a plate's
    /// includes its clamped part.
    pub fn extent(&self) -> [[f64; 2]; 2] {
        match self {
            Scene::Column(s) => [[0.0, 0.0], [s.width, s.height]],
            Scene::Specimen(s) => [[0.0, 0.0], [s.width, s.height]],
            Scene::Plate(s) => [[-s.clamp_length, -0.5 * s.thickness], [s.length, 0.5 * s.thickness]],
            Scene::Slope(s) => match &s.polygon {
                Some(poly) => {
                    let range =
                        |k: usize| poly.iter().fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v[k]), a.1.max(v[k])));
                    let ((x0, x1), (y0, y1)) = (range(0), range(1));
                    [[x0, y0], [x1, y1]]
                }
                None => {
                    let (h, beta) = (s.height.unwrap_or(0.0), s.angle.unwrap_or(90.0));
                    let run = if beta >= 90.0 { 0.0 } else { h / beta.to_radians().tan() };
                    let x_end = s.toe.unwrap_or(0.0) + run + s.crest.unwrap_or(0.0);
                    [[0.0, 0.0], [x_end, s.base.unwrap_or(0.0) + h]]
                }
            },
        }
    }

    pub fn resolution(&self) -> Resolution {
        let (spacing, smoothing_ratio) = match self {
            Scene::Column(s) => (s.spacing, s.smoothing_ratio),
            Scene::Plate(s) => (s.spacing, s.smoothing_ratio),
            Scene::Specimen(s) => (s.spacing, s.smoothing_ratio),
            Scene::Slope(s) => (s.spacing, s.smoothing_ratio),
        };
        Resolution { spacing, smoothing_ratio }
    }
}

// ---------------------------------------------------------------------------------
// Material
// ---------------------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialModel {
    /// Linear elastic (Hooke with the Jaumann rate, Eq. 4 with 2G).
    Elastic,
    /// IKSPH brittle rock: elastic until the tensile or Mohr–Coulomb criterion, then ξ = 0.
    Brittle,
    /// Elastic–perfectly plastic Drucker–Prager matched to Mohr–Coulomb (plane strain).
    MohrCoulomb,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub model: MaterialModel,
    /// Reference density ρ0 (kg/m³).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, in (−1, 0.5).
    pub poisson_ratio: f64,
    #[serde(default)]
    pub eos: Eos,
    /// Tensile strength σt (Pa), brittle and (as cut-off) mohr_coulomb.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength: Option<f64>,
    /// Cohesion c (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion: Option<f64>,
    /// Friction angle φ (degrees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle: Option<f64>,
    /// Dilation angle ψ (degrees), mohr_coulomb only; default: 0 (no dilation) is not
    /// assumed: it must be given for mohr_coulomb.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dilation_angle: Option<f64>,
}

/// Equation of state: `linear` or `{mie_gruneisen: {gamma, b0, c0}}` (Eq. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Eos {
    #[default]
    Linear,
    MieGruneisen(MieGruneisen),
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MieGruneisen {
    /// Grüneisen parameter Γ.
    pub gamma: f64,
    /// Quadratic Hugoniot coefficient b0 (Pa).
    pub b0: f64,
    /// Cubic Hugoniot coefficient c0 (Pa).
    pub c0: f64,
}

// ---------------------------------------------------------------------------------
// Numerics and run control (numerical, so these have defaults)
// ---------------------------------------------------------------------------------

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    pub kernel: KernelKind,
    /// Courant number C in dt = C·h/(c_p + max|v|).
    pub cfl: f64,
    pub artificial_viscosity: ArtificialViscosity,
    /// Artificial stress ε (Gray et al. 2001); 0 switches it off.
    pub artificial_stress: f64,
    /// Exponent n of the artificial stress weight f_ij^n.
    pub artificial_stress_exponent: f64,
    /// XSPH position smoothing ε (Monaghan 1989): particles move with
    /// v + ε Σ_j m_j (v_j − v_i) W_ij / ρ̄_ij. It suppresses the zero-energy
    /// (alternating) displacement modes that otherwise creep during long relaxations.
    /// 0 switches it off.
    pub xsph: f64,
    /// Bonet–Lok kernel-gradient correction (exact for linear velocity fields, also at
    /// free surfaces), applied consistently to the velocity gradient, the continuity
    /// equation (dρ/dt = −ρ tr L̃) and the stress term of the momentum equation, so the
    /// stress does exactly the work of the corrected strain rate (solver::passes). Off
    /// by default (the other validated cases were calibrated without it).
    pub kernel_correction: bool,
    /// Hourglass control coefficient α (Ganzenmüller 2015, physics::hourglass): a pair
    /// spring against the part of the displacement that the particles' deformation
    /// gradients do not predict (zero-energy modes of particle integration). 0 (the
    /// default) switches it off.
    pub hourglass: f64,
    /// The viscous hourglass control's coefficient β (physics::hourglass): a pair
    /// dashpot against the part of the relative velocity that the particles' velocity
    /// gradients do not predict; zero at rest, so it carries no load. 0 (the default)
    /// switches it off.
    pub hourglass_viscosity: f64,
    pub damping: Damping,
    /// Equilibrium when the unbalanced-force ratio falls below this.
    pub equilibrium_tolerance: f64,
    /// Also require the forces *at rest* (every velocity set to zero, so without the
    /// artificial viscosity) to be balanced to the tolerance before a relaxation counts
    /// as converged. Off by default: a converged state's force at rest is 5-15 times the
    /// tolerance (README "What converged means"), and asking for it costs several times
    /// the steps.
    pub equilibrium_at_rest: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            kernel: KernelKind::CubicSpline,
            cfl: 0.25,
            artificial_viscosity: ArtificialViscosity::default(),
            artificial_stress: 0.3,
            artificial_stress_exponent: 4.0,
            xsph: 0.5,
            kernel_correction: false,
            hourglass: 0.0,
            hourglass_viscosity: 0.0,
            damping: Damping::Adaptive,
            equilibrium_tolerance: 1e-4,
            equilibrium_at_rest: false,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscosity {
    pub alpha: f64,
    pub beta: f64,
}

impl Default for ArtificialViscosity {
    fn default() -> Self {
        ArtificialViscosity { alpha: 1.0, beta: 1.0 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunControl {
    pub until: Until,
    /// A history row every this many steps.
    pub output_every: u64,
    /// A run (or one relaxation) that needs more steps than this ends `not_converged`.
    pub max_steps: u64,
}

impl Default for RunControl {
    fn default() -> Self {
        RunControl { until: Until::Equilibrium, output_every: 100, max_steps: 200_000 }
    }
}

/// `until: equilibrium` or `until: {end_time: 0.5}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Until {
    Equilibrium,
    EndTime(f64),
}

// ---------------------------------------------------------------------------------
// Fracture, heterogeneity, fissures
// ---------------------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fracture {
    pub coupling: Coupling,
    /// What a failed particle keeps: `contact` (pressure only, the paper's ξ = 0),
    /// `none`, or `residual` (ξ = 1 and a cohesionless Mohr–Coulomb strength φ_r).
    #[serde(default)]
    pub damaged: DamagedContact,
    /// Critical distance ℓ (m) of the nonlocal strength (`physics::nonlocal_strength`):
    /// judge Eq. 8–9 on the stress averaged over ~ℓ instead of the particle's own.
    /// Absent: the paper's local criterion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlocal_length: Option<f64>,
    /// Block size s (in particle spacings) of the coarse-grained nonlocal average: the
    /// stress of each s × s block of particles enters it as one sample at the block's
    /// centroid (`solver::nonlocal`). 1: every particle its own sample (exact). Absent:
    /// automatic, s = ⌊R/(6 dx)⌋ with R = 1.172 ℓ, i.e. exact up to ℓ ≈ 10 dx.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlocal_block: Option<u32>,
    /// Friction angle φ_r (degrees) of broken rock: its contacts (physics::joint_contact)
    /// or, under `residual`, its residual strength; default: the material's friction angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_friction_angle: Option<f64>,
}

// ---------------------------------------------------------------------------------
// Stability analysis and monitors
// ---------------------------------------------------------------------------------

/// `crest` (the slope's crest edge), `tip` (the plate's tip), `top` (a column's or a
/// specimen's top centre), or a named point.
///
/// Serialized untagged; deserialized by hand (below) for a message that lists the forms.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Monitor {
    Named(NamedMonitor),
    Point(PointMonitor),
}

/// The forms a `Monitor` accepts, quoted in its error messages.
pub const MONITOR_FORMS: &str = "crest, tip, top, or {name: .., at: [x, y]}";

impl<'de> Deserialize<'de> for Monitor {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        let result = match &value {
            serde_json::Value::String(_) => serde_path_to_error::deserialize(&value).map(Monitor::Named),
            serde_json::Value::Object(_) => serde_path_to_error::deserialize(&value).map(Monitor::Point),
            other => {
                return Err(D::Error::custom(format!("invalid monitor {other}; accepted: {MONITOR_FORMS}")));
            }
        };
        result.map_err(|e| {
            D::Error::custom(format!(
                "invalid monitor ({}{}); accepted: {MONITOR_FORMS}",
                describe_inner_path(e.path()),
                e.inner()
            ))
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NamedMonitor {
    Crest,
    Tip,
    Top,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMonitor {
    pub name: String,
    pub at: [f64; 2],
}

// ---------------------------------------------------------------------------------
// Design
// ---------------------------------------------------------------------------------

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Cartesian product over dotted keys.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub grid: BTreeMap<String, Vec<serde_json::Value>>,
    /// Keys varied together (equal-length lists).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub zip: BTreeMap<String, Vec<serde_json::Value>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample: Option<Sample>,
    /// New fissure and heterogeneity draws per replicate.
    #[serde(default = "default_replicates")]
    pub replicates: u64,
}

fn default_replicates() -> u64 {
    1
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    pub method: SampleMethod,
    pub n: u64,
    pub params: BTreeMap<String, RandomDist>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleMethod {
    MonteCarlo,
    LatinHypercube,
}
