//! What a stability analysis is asked to do: the method, the bracketing search
//! controls and the failure verdict's thresholds (documented defaults, README "The
//! study file").

use crate::physics::damping::Damping;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    pub method: AnalysisMethod,
    /// First factor tried.
    #[serde(default = "default_start")]
    pub start: f64,
    /// Increment between levels before the first failure.
    #[serde(default = "default_step")]
    pub step: f64,
    /// Bisection ends when sf_high − sf_low ≤ tolerance.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Factor at which the search gives up with status `no_failure`.
    #[serde(default = "default_max_factor")]
    pub max_factor: f64,
    /// A level has collapsed when the crest's non-elastic displacement (measured from the
    /// elastic geostatic state scaled to the level's factor) exceeds this fraction of the
    /// slope height, converged or not (`stability::failure`).
    #[serde(default = "default_collapse_displacement")]
    pub collapse_displacement: f64,
    /// A level that did not converge within `run.max_steps` has also failed when its
    /// crest moved more than this fraction of the slope height in the last quarter of
    /// the relaxation and at least 0.9 times as much as in the quarter before.
    #[serde(default = "default_creep_displacement")]
    pub creep_displacement: f64,
    /// Simulated time (s) after which a level that has neither converged nor collapsed
    /// stops and is judged by the creep rule (`creep_displacement`) on what it did in
    /// that time; absent: it runs to `run.max_steps`, a number of steps whose physical
    /// time shrinks with the spacing (README "Known gaps").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub creep_window: Option<f64>,
    /// The mechanism measure (the inelastic displacement that 1% of the body's mass
    /// exceeds, `failure::mass_quantile`): `reported` in the history only (the default),
    /// or `judged`, when a level also fails as it passes `collapse_displacement`·H, so
    /// that a mechanism the crest does not show fails the level too.
    #[serde(default, skip_serializing_if = "Mechanism::is_reported")]
    pub mechanism: Mechanism,
    /// How a level starts: `scaled` (the last stable state with displacement and
    /// stress scaled by F_new/F_old, in equilibrium under the new gravity) or
    /// `previous` (the last stable state as it is, a sudden load step).
    #[serde(default)]
    pub level_start: LevelStart,
    /// Gravity levels that the last stable state reaches by scaling alone (nothing with
    /// a strength of its own gives way below them, `solver::reach`): `skipped`, recorded
    /// as stable without relaxing (`stop_reason` `elastic`), or `relaxed` like any other.
    #[serde(default)]
    pub elastic_levels: ElasticLevels,
    /// Damping of the elastic geostatic relaxation (the levels use `numerics.damping`):
    /// kinetic by default, the fastest for an elastic body (README "Cost of a safety
    /// factor").
    #[serde(default = "default_geostatic_damping")]
    pub geostatic_damping: Damping,
    /// Equilibrium tolerance of the elastic geostatic relaxation; absent: the levels'
    /// `numerics.equilibrium_tolerance`. Lets a study tighten the levels (near the SF the
    /// default 1e-4 stops levels that still creep) without the elastic step's slow tail
    /// (README, "What accuracy costs").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geostatic_tolerance: Option<f64>,
    /// Replaced by `collapse_displacement` (a fraction of the slope height, not of dx);
    /// accepted only to name the replacement in the error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_displacement: Option<f64>,
    /// Replaced by `creep_displacement`; accepted only to name the replacement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_creep: Option<f64>,
}

/// See [`Analysis::level_start`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LevelStart {
    #[default]
    Scaled,
    Previous,
}

/// See [`Analysis::mechanism`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mechanism {
    #[default]
    Reported,
    Judged,
}

impl Mechanism {
    fn is_reported(&self) -> bool {
        *self == Mechanism::Reported
    }
}

/// See [`Analysis::elastic_levels`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElasticLevels {
    #[default]
    Skipped,
    Relaxed,
}

fn default_start() -> f64 {
    1.0
}
fn default_step() -> f64 {
    0.5
}
fn default_tolerance() -> f64 {
    0.01
}
fn default_max_factor() -> f64 {
    100.0
}
fn default_geostatic_damping() -> Damping {
    Damping::Kinetic
}
fn default_collapse_displacement() -> f64 {
    0.02
}
fn default_creep_displacement() -> f64 {
    0.002
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisMethod {
    GravityIncrease,
    StrengthReduction,
    None,
}
