//! The heterogeneity a study asks for (Weibull, Eq. 14): which properties vary and how
//! the material value is read. Sampled in `weibull`.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Heterogeneity {
    /// Weibull shape (homogeneity index) m.
    pub weibull_m: f64,
    pub properties: Vec<HeterogeneousProperty>,
    /// Whether the material's value is the Weibull scale x0 or its mean.
    pub mean_is: WeibullMeanIs,
    /// Correlation length ℓ (m) of the field: > 0, a random field in space, the same at
    /// every spacing (`gaussian_field`); 0, one independent draw per particle (the
    /// paper's model, whose effect depends on the spacing). Required by the study
    /// validation (a physical property has no default); absent is read as 0 here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation_length: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeterogeneousProperty {
    YoungsModulus,
    Cohesion,
    TensileStrength,
    FrictionAngle,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeibullMeanIs {
    /// The material value is the scale x0 of Eq. 14 (the paper's wording).
    Scale,
    /// The material value is the mean; the scale is mean/Γ(1 + 1/m).
    Mean,
}
