//! Stability analysis: the gravity increase method (Sec. 2.6, Eq. 13) and strength
//! reduction, both as a bracketing search over a factor F with a relaxation to
//! equilibrium at every level.

pub mod diagnose;
pub mod failure;
pub mod progress;
pub mod search;
pub mod settings;
pub mod start;

pub use progress::{LevelObserver, SearchProgress, Watch};
pub use search::{FactorKind, Level, StabilityResult, relax_geostatic, search, search_observed};
