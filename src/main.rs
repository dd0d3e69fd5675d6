//! The `sablier` binary: arguments, run, report, exit code. Everything else lives in the library.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use sablier::cli::{self, Cli, Command};
use sablier::interpreter::{Interpreter, Options};
use sablier::outputs::console::{Console, Echo};

/// Large blocks on huge pages (`engine::huge_pages`: fewer TLB misses on scenes of 10^6 atoms).
#[global_allocator]
static ALLOCATOR: sablier::engine::huge_pages::HugePages = sablier::engine::huge_pages::HugePages;

fn main() -> ExitCode {
    let raw: Vec<String> = std::env::args().collect();
    let scanned = match cli::prescan(raw.clone()) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {}", e);
            return ExitCode::from(1);
        }
    };
    let mut cli = match Cli::try_parse_from(scanned.args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { ExitCode::from(1) } else { ExitCode::SUCCESS };
        }
    };
    cli.run.vars = scanned.vars;
    cli.run.partition = scanned.partition;
    // A `-partition` run: this process launches one child per partition (`partition::launch`) and runs none.
    if cli.command.is_none() && cli.run.partition_world.is_none() {
        if let Some(list) = &cli.run.partition {
            return launch_partitions(&raw, list, &cli.run);
        }
    }
    // Formulas are parsed and evaluated recursively, as LAMMPS does (`Variable::evaluate`), and `lmp` evaluates
    // a thousand nested parentheses on its 8 MB stack; our frames are larger, so the deck runs on a thread with
    // room for `script::formula::DEEP` levels (address space only: the pages are touched as used).
    let worker = std::thread::Builder::new().name("sablier".into()).stack_size(STACK_BYTES).spawn(move || {
        sablier::script::formula::allow_deep_nesting();
        dispatch(cli)
    });
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => code,
        Ok(Err(_)) => ExitCode::from(101),
        Err(e) => {
            eprintln!("error: cannot start the interpreter thread: {e}");
            ExitCode::from(1)
        }
    }
}

/// The interpreter thread's stack (see `main`).
const STACK_BYTES: usize = 512 << 20;

fn dispatch(cli: Cli) -> ExitCode {
    match cli.command {
        Some(Command::Check(c)) => check(c),
        Some(Command::Analyze(a)) => analysis_result(sablier::analysis::cli::run_analyze(&a)),
        Some(Command::Voronoi(a)) => analysis_result(sablier::analysis::cli::run_voronoi(&a)),
        Some(Command::Plot(a)) => analysis_result(sablier::analysis::cli::run_plot(&a)),
        Some(Command::Compare(a)) => match sablier::compare::run(&a) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        },
        Some(Command::List) => {
            print!("{}", sablier::interpreter::commands::list::markdown());
            ExitCode::SUCCESS
        }
        None => run(cli.run),
    }
}

fn analysis_result(r: Result<(), sablier::analysis::AnalysisError>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

const BANNER: &str = "LAMMPS (29 Sep 2021 - Update 2)";

fn launch_partitions(raw: &[String], list: &[String], args: &cli::RunArgs) -> ExitCode {
    let worlds = match cli::parse_partitions(list) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return ExitCode::from(1);
        }
    };
    if args.input.is_none() {
        eprintln!("ERROR: Must use -in switch with multiple partitions");
        return ExitCode::from(1);
    }
    match sablier::partition::launch(raw, worlds.len(), &partition_names(args)) {
        Ok(0) => ExitCode::SUCCESS,
        Ok(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        Err(e) => {
            eprintln!("ERROR: {e}");
            ExitCode::from(1)
        }
    }
}

fn partition_names(args: &cli::RunArgs) -> sablier::partition::Names<'_> {
    sablier::partition::Names { screen: args.screen.as_deref(), log: args.log.as_deref(), pscreen: args.pscreen.as_deref(), plog: args.plog.as_deref() }
}

fn run(args: cli::RunArgs) -> ExitCode {
    // LAMMPS::LAMMPS: -pscreen and -plog only with -partition.
    if args.partition.is_none() {
        for (flag, given) in [("-pscreen", &args.pscreen), ("-plog", &args.plog)] {
            if given.is_some() {
                eprintln!("ERROR: Can only use {flag} with multiple partitions");
                return ExitCode::from(1);
            }
        }
    }
    // In a partition (a child of the launcher): its index, the thread count of its world, its files.
    let world = match (&args.partition, args.partition_world) {
        (Some(list), Some(k)) => match cli::parse_partitions(list) {
            Ok(w) if k < w.len() => Some((k, w.len(), w[k])),
            Ok(_) | Err(_) => {
                eprintln!("ERROR: --partition-world {k} is not one of -partition {}", list.join(" "));
                return ExitCode::from(1);
            }
        },
        _ => None,
    };
    let overrides = match cli::parse_overrides(&args.overrides) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {}", e);
            return ExitCode::from(1);
        }
    };
    // One thread unless asked: on the 2-vCPU machine we measure on, two threads gain 0-15 % in a tap and nothing
    // over a whole cycle (reference/bench.md); the bits are the same for any count.
    let n = args.threads.or(world.map(|(_, _, per)| per)).unwrap_or(1);
    if let Err(e) = cli::check_threads(n) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    if let Some(deck) = &args.input {
        match sablier::interpreter::override_names::check(deck, &overrides) {
            Ok(None) => {}
            Ok(Some(w)) => eprintln!("warning: {w}"),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        }
    }
    {
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build_global() {
            eprintln!("error: --threads {}: {}", n, e);
            return ExitCode::from(1);
        }
        // The step loop's own spinning pool (engine/pool.rs); rayon keeps the analysis commands.
        sablier::engine::pool::init(n);
    }
    let (world_screen, world_log) = match world {
        Some((k, _, _)) => {
            let (s, l) = partition_names(&args).world_files(k);
            let name = |p: Option<PathBuf>| Some(p.map(|p| p.display().to_string()).unwrap_or_else(|| "none".into()));
            (name(s), name(l))
        }
        None => (args.screen.clone(), args.log.clone()),
    };
    let screen: Option<Box<dyn Write>> = match world_screen.as_deref() {
        Some("none") => None,
        Some(f) => match std::fs::File::create(f) {
            Ok(fh) => Some(Box::new(std::io::BufWriter::new(fh))),
            Err(e) => {
                eprintln!("error: Cannot open screen file {}: {}", f, e);
                return ExitCode::from(1);
            }
        },
        None => Some(Box::new(LineStdout)),
    };
    let log: Option<PathBuf> = match world_log.as_deref() {
        Some("none") => None,
        Some(f) => Some(PathBuf::from(f)),
        None => Some(PathBuf::from("log.lammps")),
    };
    let mut console = match Console::new(screen, log.as_deref(), false) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: Cannot open logfile {}: {}", log.map(|p| p.display().to_string()).unwrap_or_default(), e);
            return ExitCode::from(1);
        }
    };
    console.echo = match args.echo.as_deref() {
        None | Some("log") => Echo::Log,
        Some("none") => Echo::None,
        Some("screen") => Echo::Screen,
        Some("both") => Echo::Both,
        Some(other) => {
            eprintln!("error: Invalid command-line argument: -echo {}", other);
            return ExitCode::from(1);
        }
    };
    let mut universe = sablier::interpreter::universe::Universe::default();
    match world {
        Some((k, worlds, _)) => {
            console.message(&format!("{}\nProcessor partition = {}\n  sablier {} native engine\n", sablier::partition::PARTITION_BANNER, k, env!("CARGO_PKG_VERSION")));
            universe = partition_names(&args).universe(worlds, k);
        }
        None => console.message(&format!("{}\n  sablier {} native engine\n", BANNER, env!("CARGO_PKG_VERSION"))),
    }
    // Partitions share the terminal: a progress bar from each would overwrite the others'.
    let progress = !args.no_progress && world.is_none();
    let opts = Options { vars: args.vars, overrides, check_only: false, progress, universe };
    let mut it = Interpreter::new(console, opts);
    sablier::interpreter::signals::install();
    let input = match &args.input {
        Some(p) => p.clone(),
        None => {
            // LAMMPS reads stdin when -in is absent; `jump SELF` then cannot rewind, as in LAMMPS.
            let mut text = Vec::new();
            if std::io::Read::read_to_end(&mut std::io::stdin(), &mut text).is_err() {
                eprintln!("error: cannot read the deck from standard input");
                return ExitCode::from(1);
            }
            let p = std::env::temp_dir().join(format!("sablier-stdin-{}.in", std::process::id()));
            if std::fs::write(&p, text).is_err() {
                eprintln!("error: cannot buffer standard input");
                return ExitCode::from(1);
            }
            p
        }
    };
    let result = it.run_file(&input);
    for name in it.unused_overrides() {
        it.advise(format!("--override {} matched no variable command in the deck", name));
    }
    // LAMMPS ends an errored run at the ERROR and `Last command:` lines (MPI_Abort): no wall time after them.
    let (code, errored) = match result {
        Ok(()) => (ExitCode::SUCCESS, false),
        // `quit N`: LAMMPS's Error::done closes the outputs and exits with N, without the wall-time line.
        Err(sablier::interpreter::error::DeckError { kind: sablier::interpreter::error::ErrorKind::Quit(status), .. }) => (ExitCode::from((status & 0xff) as u8), true),
        Err(e) if matches!(e.kind, sablier::interpreter::error::ErrorKind::Interrupted(_)) => {
            it.console.message(&format!("{}\n", e.kind));
            eprintln!("{}", e.kind);
            (ExitCode::from(sablier::interpreter::signals::EXIT_INTERRUPTED), false)
        }
        Err(e) => {
            it.console.message(&e.lammps_lines());
            it.flush_outputs();
            eprint!("{}", e.located_report());
            (ExitCode::from(1), true)
        }
    };
    if !errored {
        let secs = it.start_time.elapsed().as_secs();
        it.console.message(&format!("Total wall time: {}:{:02}:{:02}\n", secs / 3600, (secs / 60) % 60, secs % 60));
    }
    it.flush_outputs();
    it.console.flush();
    // A log cut short by a full disk: LAMMPS says nothing and exits 0; the run's record is incomplete, so say so.
    if let Some(why) = it.console.log_failure() {
        eprintln!("error: {why}");
        return ExitCode::from(1);
    }
    code
}

/// Stdout flushed at each newline, so screen output interleaves sensibly with stderr.
struct LineStdout;

impl Write for LineStdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut o = std::io::stdout().lock();
        o.write_all(buf)?;
        if buf.contains(&b'\n') {
            o.flush()?;
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        std::io::stdout().flush()
    }
}

fn check(c: cli::CheckArgs) -> ExitCode {
    let overrides = match cli::parse_overrides(&c.overrides) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {}", e);
            return ExitCode::from(1);
        }
    };
    let mut vars = Vec::new();
    for v in &c.vars {
        match v.split_once('=') {
            Some((n, vals)) => vars.push((n.to_string(), vals.split(',').map(|s| s.to_string()).collect())),
            None => {
                eprintln!("error: --var expects NAME=V1[,V2...], got `{}`", v);
                return ExitCode::from(1);
            }
        }
    }
    let opts = Options { vars, overrides, check_only: true, progress: false, universe: Default::default() };
    let mut it = Interpreter::new(Console::silent(), opts);
    let r = it.run_file(Path::new(&c.deck));
    if let Err(e) = r {
        sablier::interpreter::check::record(&mut it, e);
    }
    let report = sablier::interpreter::check::Report::from_interpreter(&it, &c.deck);
    if c.json {
        println!("{}", serde_json::to_string_pretty(&report).unwrap_or_else(|e| format!("{{\"error\": \"{}\"}}", e)));
    } else {
        print!("{}", report.text());
        for p in &it.problems {
            eprint!("{}", p.error.located_report());
            if let Some(line) = p.origin.and_then(|k| it.problems.get(k)).and_then(|o| o.error.location.as_ref()).map(|l| l.line) {
                eprintln!("  = note: follows from the problem at line {line}");
            }
        }
    }
    if it.problems.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
