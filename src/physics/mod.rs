//! One file per physical effect. Each exposes small `#[inline]` functions that the
//! solver's two neighbour passes call; which of them run is decided once per model by
//! `solver::effects::Effects`.
//!
//! Pass A (rates, needs velocities): `continuity`, `stress_rate` (velocity gradient and
//! the Jaumann Hooke rate), `energy`.
//! Pass B (forces, needs stresses): `momentum`, `viscosity`, `artificial_stress`,
//! `walls` (their stress is extrapolated just before pass B), `hourglass`,
//! `joint_contact` (frictional contact of fissure faces and broken rock; its shear
//! history is updated once per step after the drift).
//! Per particle: `eos`, `damping`.

pub mod artificial_stress;
pub mod continuity;
pub mod damping;
pub mod energy;
pub mod eos;
pub mod fracture;
pub mod hourglass;
pub mod joint_contact;
pub mod momentum;
pub mod plasticity;
pub mod stress_rate;
pub mod viscosity;
pub mod walls;
