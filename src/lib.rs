//! iksph: fissured rock slope stability by IKSPH — smoothed particle hydrodynamics with
//! a fracture mark ξ in the kernel gradient (Eq. 6), random pre-existing fissures
//! (RFGM), Weibull heterogeneity, and the gravity increase method.
//!
//! Data flows one way: study → design → run spec → scene → model → solver → stability
//! analysis → result → tables. Each stage is a module:
//!
//! * [`study`]: the YAML schema, validation, design expansion, seeds;
//! * [`scene`]: geometry → particles, materials, walls, monitors;
//! * [`random`]: generators, distributions, Weibull fields, fissures;
//! * [`sph`]: particles (struct of arrays), kernels, neighbour search;
//! * [`physics`]: one file per effect;
//! * [`solver`]: the lists of terms a model needs (assembled once), the passes that
//!   run them, time integration, time step, checks;
//! * [`run`]: one run from spec to result;
//! * [`output`]: Parquet tables, provenance, atomic files, merge;
//! * [`runner`]: sweeps of a design: parallel, resumable, sharded runs;
//! * [`analysis`]: summaries of a sweep's `runs.parquet` (polars).
//!
//! The lower layers (`sph`, `physics`, `random`, `solver`, `stability`) own their
//! types (kernel kind, coupling, damping, distributions, analysis settings) and never
//! import `study::schema`; the schema imports them.

pub mod analysis;
pub mod cli;
pub mod output;
pub mod physics;
pub mod random;
pub mod run;
pub mod runner;
pub mod scene;
pub mod solver;
pub mod sph;
pub mod stability;
pub mod study;
