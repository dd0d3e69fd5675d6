//! The DEM engine: atoms, box, neighbor lists, contact laws, fixes and the phases of one timestep.
//! It never sees script text: the interpreter hands it typed settings and drives the step phases
//! in LAMMPS's hook order (`src/verlet.cpp`).

pub mod alloc;
pub mod atoms;
pub mod compute;
pub mod comm;
pub mod comparison;
pub mod contact;
pub mod create_atoms;
pub mod domain;
pub mod fixes;
pub mod guard;
pub mod huge_pages;
pub mod lattice;
pub mod libm;
pub mod neighbor;
pub mod overlap;
pub mod parallel;
pub mod pool;
pub mod proximity;
pub mod random_park;
pub mod region;
pub mod replicate;
pub mod restart;
pub mod runs;
pub mod sort;
pub mod system;
pub mod timer;

/// One vector type for the whole engine. Kernels spell out component arithmetic where the
/// operation order must match LAMMPS bit for bit.
pub type Vec3 = nalgebra::Vector3<f64>;

// nalgebra's `Matrix` is `repr(C)` over a `repr(transparent)` array: a Vec3 is its three f64 in a row.
const _: () = assert!(std::mem::size_of::<Vec3>() == 3 * std::mem::size_of::<f64>() && std::mem::align_of::<Vec3>() == std::mem::align_of::<f64>());

/// A slice of vectors as its 3n components in a row (x0, y0, z0, x1, ...), for loops the compiler vectorises.
pub fn components(v: &[Vec3]) -> &[f64] {
    // SAFETY: a Vec3 is three f64 with f64's alignment (asserted above), so n of them are 3n f64 in a row.
    unsafe { std::slice::from_raw_parts(v.as_ptr() as *const f64, 3 * v.len()) }
}

/// `components` of a mutable slice.
pub fn components_mut(v: &mut [Vec3]) -> &mut [f64] {
    // SAFETY: as in `components`; the borrow of `v` is handed on whole.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr() as *mut f64, 3 * v.len()) }
}
