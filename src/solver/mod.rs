//! Time integration of a `Model`: the per-step pipeline, the time step, divergence
//! checks, and relaxation to equilibrium.

pub mod checks;
pub mod compiled;
pub mod constitutive;
pub mod cuts;
pub mod effects;
pub mod failure_screen;
pub mod history;
pub mod integrator;
pub mod model;
pub mod nonlocal;
pub mod nonlocal_blocks;
pub mod passes;
pub mod reach;
pub mod relax;
pub mod status;
pub mod terms;
pub mod timestep;

pub use effects::Effects;
pub use history::History;
pub use integrator::{AtRest, Solver};
pub use model::Model;
pub use relax::{RelaxOutcome, RunOutcome};
pub use status::RunStatus;
