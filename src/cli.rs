//! Command line: LAMMPS's own options (`-in`, `-var`, `-log`, `-echo`, `-screen`, `-partition`, `-plog`,
//! `-pscreen`, with their abbreviations) for the run mode, and sablier's subcommands. LAMMPS-style single-dash options
//! are rewritten to long options before clap sees them (otherwise `-in` parses as `-i n`), and
//! `-var` is taken apart by hand because its first value is always taken, even when it starts
//! with `-`.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "sablier",
    version,
    about = "Runs LAMMPS granular decks unchanged on a native DEM engine",
    disable_help_subcommand = true,
    after_help = "LAMMPS's own options work as in lmp: -in FILE (-i), -var NAME VALUE... (-v), -log FILE|none (-l), \
                  -echo none|screen|log|both (-e), -screen FILE|none (-sc), -nocite (-nc), \
                  -partition NxM ... (-p: N copies of the deck at once, M threads each, see `world`, `universe` and `uloop` variables), \
                  -plog FILE|none (-pl: partition logs FILE.K instead of log.lammps.K), -pscreen FILE|none (-ps: partition screens FILE.K instead of screen.K)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Args, Debug, Default)]
pub struct RunArgs {
    /// Input deck (LAMMPS `-in`); standard input when absent.
    #[arg(long = "in")]
    pub input: Option<PathBuf>,
    /// Log file (LAMMPS `-log`); `none` for no log. Default log.lammps.
    #[arg(long)]
    pub log: Option<String>,
    /// Where input lines are echoed: none, screen, log (default) or both.
    #[arg(long)]
    pub echo: Option<String>,
    /// Screen output file, or `none`.
    #[arg(long)]
    pub screen: Option<String>,
    /// Replace the definition of a variable of any style: NAME=VALUE (repeatable).
    #[arg(long = "override", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
    /// Worker threads for the force loop and per-atom loops (default 1; results are identical for any count).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar even on a terminal.
    #[arg(long)]
    pub no_progress: bool,
    /// Partition log files FILE.K (LAMMPS `-plog`), or `none`.
    #[arg(long)]
    pub plog: Option<String>,
    /// Partition screen files FILE.K (LAMMPS `-pscreen`), or `none`.
    #[arg(long)]
    pub pscreen: Option<String>,
    /// Which partition this process runs (set by the launcher of a `-partition` run for its children).
    #[arg(long, hide = true)]
    pub partition_world: Option<usize>,
    /// Filled in from `-var NAME V1 V2 ...` by the pre-scan.
    #[arg(skip)]
    pub vars: Vec<(String, Vec<String>)>,
    /// Filled in from `-partition NxM ...` by the pre-scan: the partition strings as given.
    #[arg(skip)]
    pub partition: Option<Vec<String>>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parse and validate a deck without running it: every unsupported command at once, and the scene plan.
    Check(CheckArgs),
    /// Barycentre, Φ(z), bulk <Φ>, free surface (and Φ(r)) per dump snapshot.
    Analyze(crate::analysis::cli::AnalyzeArgs),
    /// Per-grain Voronoi / radical cells: volume, local Φ, faces.
    Voronoi(crate::analysis::cli::VoronoiArgs),
    /// Figures from the CSV files of analyze and voronoi.
    Plot(crate::analysis::cli::PlotArgs),
    /// Per-snapshot deviation between two dump series, or (--run DECK) sablier against lmp and lmp's own envelope.
    Compare(crate::compare::CompareArgs),
    /// The supported commands and styles, as markdown (docs/supported.md is this output).
    List,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    pub deck: PathBuf,
    /// Machine-readable report.
    #[arg(long)]
    pub json: bool,
    #[arg(long = "override", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
    /// `NAME=V1[,V2...]`: like `-var NAME V1 V2`.
    #[arg(long = "var", value_name = "NAME=VALUES")]
    pub vars: Vec<String>,
}

/// What the pre-scan takes out of LAMMPS-style arguments before clap sees them.
#[derive(Debug, Default)]
pub struct Prescanned {
    pub args: Vec<String>,
    pub vars: Vec<(String, Vec<String>)>,
    pub partition: Option<Vec<String>>,
}

/// Splits LAMMPS-style arguments: the rewritten argument list, the `-var` groups and the `-partition` strings.
pub fn prescan(args: Vec<String>) -> Result<Prescanned, String> {
    let mut out = Vec::with_capacity(args.len());
    let mut vars = Vec::new();
    let mut partition: Option<Vec<String>> = None;
    let mut it = args.into_iter().peekable();
    if let Some(prog) = it.next() {
        out.push(prog);
    }
    // `sablier help [SUBCOMMAND]` as `--help` (clap's own help subcommand is off: it would list itself as one).
    if it.peek().is_some_and(|a| a == "help") {
        it.next();
        out.extend(it.next());
        out.push("--help".into());
        return Ok(Prescanned { args: out, vars, partition });
    }
    while let Some(a) = it.next() {
        match a.as_str() {
            "-var" | "-v" | "--var" if out.len() == 1 || !out.iter().any(|s| s == "check" || s == "compare") => {
                let name = it.next().ok_or("-var needs a name and at least one value")?;
                // `Variable::set` checks the name first: `-var a=7,8 -log none` would make a variable named
                // `a=7,8` and swallow `-log none` as its values.
                if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    return Err(format!("Variable name '{name}' must have only alphanumeric characters or underscores (from -var {name})"));
                }
                let first = it.next().ok_or(format!("-var {} needs at least one value", name))?;
                let mut values = vec![first];
                while let Some(n) = it.peek() {
                    if n.starts_with('-') {
                        break;
                    }
                    values.push(it.next().unwrap_or_default());
                }
                vars.push((name, values));
            }
            // `LAMMPS::LAMMPS`: every following word up to the next one starting with `-` is a partition string.
            "-partition" | "-p" if out.len() == 1 || !out.iter().any(|s| s == "check" || s == "compare") => {
                let mut list = partition.take().unwrap_or_default();
                let before = list.len();
                while let Some(n) = it.peek() {
                    if n.starts_with('-') {
                        break;
                    }
                    list.push(it.next().unwrap_or_default());
                }
                if list.len() == before {
                    return Err("Invalid command-line argument: -partition needs at least one NxM".into());
                }
                partition = Some(list);
            }
            "-plog" | "-pl" => out.push("--plog".into()),
            "-pscreen" | "-ps" => out.push("--pscreen".into()),
            "-in" | "-i" => out.push("--in".into()),
            "-log" | "-l" => out.push("--log".into()),
            "-echo" | "-e" => out.push("--echo".into()),
            "-screen" | "-sc" => out.push("--screen".into()),
            "-nocite" | "-nc" => {}
            _ => out.push(a),
        }
    }
    Ok(Prescanned { args: out, vars, partition })
}

/// `Universe::add_world`: `NxM` is N partitions of M processors (threads here), `M` one partition of M.
/// Returns the thread count of each partition, in order.
pub fn parse_partitions(list: &[String]) -> Result<Vec<usize>, String> {
    let mut worlds = Vec::new();
    for p in list {
        let invalid = || format!("Invalid partition string '{p}'");
        if p.is_empty() || !p.chars().all(|c| c.is_ascii_digit() || c == 'x') || p.starts_with('x') || p.ends_with('x') {
            return Err(invalid());
        }
        // LAMMPS reads the numbers with atoi, which stops at a second `x`.
        let atoi = |s: &str| s.chars().take_while(|c| c.is_ascii_digit()).collect::<String>().parse::<usize>().unwrap_or(0);
        let (n, per) = match p.split_once('x') {
            None => (1, atoi(p)),
            Some((n, per)) => (atoi(n), atoi(per)),
        };
        if n < 1 || per < 1 {
            return Err(invalid());
        }
        if per > MAX_THREADS || n > MAX_THREADS {
            return Err(format!("{}: at most {MAX_THREADS} partitions of at most {MAX_THREADS} threads", invalid()));
        }
        worlds.extend(std::iter::repeat_n(per, n));
    }
    if worlds.len() > MAX_THREADS {
        return Err(format!("-partition: at most {MAX_THREADS} partitions"));
    }
    Ok(worlds)
}

/// Most threads `--threads` accepts: far beyond any machine this runs on, low enough that a typo (100000) is an
/// error instead of a pool whose start takes minutes and whose workers never get a core.
pub const MAX_THREADS: usize = 1024;

pub fn check_threads(n: usize) -> Result<(), String> {
    if n == 0 {
        return Err("--threads 0: at least one thread (the one that runs the deck)".into());
    }
    if n > MAX_THREADS {
        return Err(format!("--threads {n}: at most {MAX_THREADS}"));
    }
    Ok(())
}

pub fn parse_overrides(v: &[String]) -> Result<Vec<(String, String)>, String> {
    v.iter()
        .map(|s| s.split_once('=').map(|(a, b)| (a.to_string(), b.to_string())).ok_or_else(|| format!("--override expects NAME=VALUE, got `{}`", s)))
        .collect()
}
