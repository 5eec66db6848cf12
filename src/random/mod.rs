//! Randomness of iksph: named deterministic streams, the paper's LCG (Eq. 10, 11),
//! distribution sampling, Weibull heterogeneity (Eq. 14) with an optional correlation
//! length (Gaussian random fields), and random fissures (RFGM, Sec. 2.5, Eq. 10–12).
//!
//! Everything here is a pure function of the run seed (and, for fields, the particle
//! order): no global state, no `thread_rng`, no `StdRng`. Each consumer draws from its
//! own ChaCha8 stream ([`streams::Stream`]), so changing how much one consumer draws
//! never shifts another.
//!
//! Errata applied (see `shared/reference/physics-notes.md`): Eq. 11 uses two uniforms
//! (Box–Muller), Eq. 12 uses sin θ for y, Eq. 14's exponential has exponent m (not
//! m − 1). Eq. 10's constants, absent from the paper, are MINSTD.

pub mod dist;
pub mod fissures;
pub mod gaussian_field;
pub mod heterogeneity;
pub mod lcg;
pub mod streams;
pub mod weibull;

pub use dist::{UniformSource, box_muller, sample, sample_positive};
pub use fissures::{Fissure, generate, mark, segment_crosses};
pub use lcg::Minstd;
pub use streams::{Stream, derive_seed, rng_for};
pub use weibull::{Positions, gamma, heterogeneous_fields, ln_gamma, weibull_field, weibull_scale};
