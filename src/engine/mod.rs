//! The DEM engine: atoms, box, neighbor lists, contact laws, fixes and the phases of one timestep.
//! It never sees script text: the interpreter hands it typed settings and drives the step phases
//! in LAMMPS's hook order (`src/verlet.cpp`).

pub mod atoms;
pub mod compute;
pub mod comm;
pub mod contact;
pub mod create_atoms;
pub mod domain;
pub mod fixes;
pub mod guard;
pub mod huge_pages;
pub mod lattice;
pub mod neighbor;
pub mod overlap;
pub mod parallel;
pub mod pool;
pub mod random_park;
pub mod region;
pub mod replicate;
pub mod restart;
pub mod sort;
pub mod system;
pub mod timer;

/// One vector type for the whole engine. Kernels spell out component arithmetic where the
/// operation order must match LAMMPS bit for bit.
pub type Vec3 = nalgebra::Vector3<f64>;
