//! sablier: runs LAMMPS granular decks on a native DEM engine.
//!
//! Data flows one way: `script` (text) -> `interpreter` (typed commands) -> `engine` (DEM)
//! -> `outputs` (dumps, prints, log); `formats` and `analysis` work on plain snapshot data.

pub mod analysis;
pub mod formats;
pub mod plotting;
pub mod script;
