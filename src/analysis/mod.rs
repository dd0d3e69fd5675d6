//! Analysis of dump snapshots: volume-fraction profiles, barycentre, per-snapshot summaries, kinetic energy from
//! `fix print` files, and radical Voronoi cells. Works on plain [`crate::formats::dump_text::Snapshot`] data, so it
//! reads LAMMPS's dumps as well as ours. The thesis did this with its own Python scripts (chapter III).

pub mod barycentre;
pub mod checks;
pub mod cli;
pub mod profile;
pub mod summary;
pub mod voronoi;

use crate::formats::dump_text::DumpError;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Dump(#[from] DumpError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: {message}", file.display())]
    Input { file: PathBuf, message: String },
    /// Bad data on a known line of a dump (a NaN position, a negative radius, an inverted box).
    #[error("{}:{line}: {message}", file.display())]
    At { file: PathBuf, line: usize, message: String },
    #[error("{0}")]
    Usage(String),
    #[error("voronoi: {0}")]
    Voronoi(#[from] voronoi::VoronoiError),
    #[error("plot {}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
}
