//! Thin glue for the analysis subcommands; the main CLI (decks, runs) is wired elsewhere and merged later.

use clap::{Parser, Subcommand};
use sablier::analysis::cli::{run_analyze, run_plot, run_voronoi, AnalyzeArgs, PlotArgs, VoronoiArgs};

#[derive(Parser)]
#[command(name = "sablier", version, about = "Runs LAMMPS granular decks on a native DEM engine")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Barycentre, Φ(z), bulk <Φ>, free surface (and Φ(r)) per dump snapshot.
    Analyze(AnalyzeArgs),
    /// Per-grain Voronoi / radical cells: volume, local Φ, faces.
    Voronoi(VoronoiArgs),
    /// Figures from the CSV files of analyze and voronoi.
    Plot(PlotArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Analyze(a) => run_analyze(a),
        Command::Voronoi(a) => run_voronoi(a),
        Command::Plot(a) => run_plot(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
