//! sablier: runs LAMMPS granular decks on a native DEM engine.
//!
//! Data flows one way: `script` (text) -> `interpreter` (typed commands) -> `engine` (DEM)
//! -> `outputs` (dumps, prints, log); `formats` and `analysis` work on plain snapshot data.

pub mod analysis;
pub mod cli;
pub mod compare;
pub mod engine;
pub mod formats;
pub mod interpreter;
pub mod outputs;
pub mod partition;
pub mod plotting;
pub mod script;
