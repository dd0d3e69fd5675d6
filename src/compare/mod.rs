//! `sablier compare`: differential testing as a user's tool. Two dump series (ours or `lmp`'s) are
//! compared snapshot by snapshot (`series`), or a deck is run by `lmp`, by sablier and by `lmp` with a
//! harmless change (another neighbor skin), and our deviation is set against LAMMPS's own (`run`).

pub mod run;
pub mod series;

use std::path::PathBuf;

use clap::Args;

pub use series::{CompareError, SnapshotDeviation};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Two dump series A and B: each a file (any number of snapshots) or a quoted pattern with one `*`.
    pub series: Vec<PathBuf>,
    /// Periodic axes for the minimum image, e.g. `x,y` (default: the dump's `pp` flags); `none` for none.
    #[arg(long)]
    pub periodic: Option<String>,
    /// Timesteps of A and B (`DT_A,DT_B`): match snapshots by simulated time instead of step.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub dt: Option<Vec<f64>>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Run DECK in lmp, in sablier and in lmp with another neighbor skin, then compare their dumps.
    #[arg(long, value_name = "DECK")]
    pub run: Option<PathBuf>,
    /// With --run: replace a variable's definition in all three runs (NAME=VALUE, repeatable).
    #[arg(long = "override", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
    /// With --run: `-var NAME V1[,V2...]` for all three runs.
    #[arg(long = "var", value_name = "NAME=VALUES")]
    pub vars: Vec<String>,
    /// With --run: the envelope run's neighbor skin (default 1.5 x the deck's).
    #[arg(long)]
    pub alt_skin: Option<f64>,
    /// With --run: the dump series to compare, relative to the run folder (default: the deck's first dump).
    #[arg(long)]
    pub dump: Option<String>,
    /// With --run: where the three runs happen (one folder each).
    #[arg(long, default_value = "compare-run")]
    pub out: PathBuf,
    /// With --run: sablier's --threads.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the subcommand, printing its report to stdout.
pub fn run(a: &CompareArgs) -> Result<(), CompareError> {
    if let Some(deck) = &a.run {
        if !a.series.is_empty() {
            return Err(CompareError::Input("give either two dump series or --run DECK, not both".into()));
        }
        let report = run::run_deck(deck, a)?;
        if a.json {
            println!("{}", serde_json::to_string_pretty(&report).map_err(|e| CompareError::Input(e.to_string()))?);
        } else {
            print!("{}", report.text());
        }
        return Ok(());
    }
    let [sa, sb] = a.series.as_slice() else {
        return Err(CompareError::Input("compare needs two dump series A B (or --run DECK)".into()));
    };
    let (da, db) = (series::read_series(sa)?, series::read_series(sb)?);
    let rows = compare_series(&da, &db, a.periodic.as_deref(), a.dt.as_deref())?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows).map_err(|e| CompareError::Input(e.to_string()))?);
    } else {
        print!("{}", series::table(&rows));
    }
    Ok(())
}

/// Matches and compares two loaded series.
pub fn compare_series(
    a: &[crate::formats::dump_text::Snapshot],
    b: &[crate::formats::dump_text::Snapshot],
    periodic: Option<&str>,
    dt: Option<&[f64]>,
) -> Result<Vec<SnapshotDeviation>, CompareError> {
    let first = a.first().ok_or_else(|| CompareError::Input("series A has no snapshot".into()))?;
    let axes = series::periodic_axes(periodic, first)?;
    let dt = match dt {
        None => (1.0, 1.0),
        // Times are step x dt: a zero, negative or non-finite dt would pair every snapshot with the first one.
        Some([x, y]) if !(*x > 0.0 && x.is_finite() && *y > 0.0 && y.is_finite()) => {
            return Err(CompareError::Input(format!("--dt {x},{y}: both timesteps must be positive and finite")))
        }
        Some([x, y]) => (*x, *y),
        Some(_) => return Err(CompareError::Input("--dt expects DT_A,DT_B".into())),
    };
    let pairs = series::match_snapshots(a, b, dt);
    if pairs.is_empty() {
        return Err(CompareError::Input("no snapshot of A has a counterpart in B (same step, or same time with --dt)".into()));
    }
    pairs.into_iter().map(|(x, y)| series::deviation(x, y, axes)).collect()
}
