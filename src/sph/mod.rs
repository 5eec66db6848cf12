//! The SPH substrate: particles as a struct of arrays, kernels, neighbour lists.

pub mod kernel;
pub mod neighbours;
pub mod particles;
pub mod reduce;
pub mod shepard;

pub use kernel::Kernel;
pub use neighbours::NeighbourList;
pub use particles::{Kind, Particles, State, WallKind};
