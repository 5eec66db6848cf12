//! What a stability analysis is asked to do: the method and the bracketing search
//! controls (documented defaults, README "The study file").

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
    /// A level fails when the crest moves more than this many particle spacings during
    /// it, converged or not (`stability::failure`).
    #[serde(default = "default_failure_displacement")]
    pub failure_displacement: f64,
    /// A non-converged level also fails when the crest moved more than this many
    /// spacings in the last quarter of the relaxation and at least 0.9 times as much as
    /// in the quarter before (still moving, not settling).
    #[serde(default = "default_failure_creep")]
    pub failure_creep: f64,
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
fn default_failure_displacement() -> f64 {
    0.2
}
fn default_failure_creep() -> f64 {
    0.05
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisMethod {
    GravityIncrease,
    StrengthReduction,
    None,
}
