//! The integration tests, one module per subject, linked into one test binary.
//!
//! One binary rather than one per file: every test binary links the whole library
//! (polars included), about 750 MB and most of a minute of linking each, so twelve
//! of them filled the CI machine's disk. Run one subject with a filter, e.g.
//! `cargo test --release --test all slope::`.

mod common;

mod cli_errors;
mod crack_tip;
mod double_flaw;
mod elastic;
mod fracture;
mod fracture_coupling;
mod hard_cases;
mod heterogeneity;
mod joints;
mod paper_conditions;
mod queries;
mod quickstart;
mod runner;
mod slope;
mod slurm;
mod studies;
mod vtk;
mod wedge;
mod wing_cracks;
