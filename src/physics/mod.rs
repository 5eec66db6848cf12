//! One file per physical effect. Each says what it prepares per particle and what it
//! adds per pair, as small `#[inline]` functions; `solver::effects` assembles the terms
//! a study asks for into one list per pass, and `solver::passes` runs the loops.
//!
//! Pass A (rates, needs velocities): `continuity`, `stress_rate` (velocity gradient and
//! the Jaumann Hooke rate), `kernel_correction`, `energy`, `xsph`.
//! Pass B (forces, needs stresses): `momentum`, `viscosity`, `artificial_stress`,
//! `kernel_correction`, `hourglass`, the broken-pair contact of `fracture`, `walls`
//! (their stress is extrapolated just before pass B), `joint_contact` (frictional
//! contact of fissure faces and broken rock in place of the broken-pair contact; its
//! shear history is updated once per step after the drift).
//! Per particle: `eos`, `plasticity`, `fracture` (criteria, the ξ pair mode), `damping`;
//! `nonlocal_strength` (the criteria on an averaged stress) with `failure_bound` (which
//! particles cannot fail, so need no average).

pub mod artificial_stress;
pub mod continuity;
pub mod damping;
pub mod energy;
pub mod eos;
pub mod failure_bound;
pub mod fracture;
pub mod hourglass;
pub mod joint_contact;
pub mod kernel_correction;
pub mod momentum;
pub mod nonlocal_strength;
pub mod plasticity;
pub mod stress_rate;
pub mod viscosity;
pub mod walls;
pub mod weak_plane;
pub mod xsph;
