//! `-partition NxM`: N copies of the deck at once, each a partition with its own screen and log (`LAMMPS::LAMMPS`
//! in `src/lammps.cpp`, `src/universe.cpp`). LAMMPS runs the partitions as groups of MPI ranks; here each is a
//! child process of the launcher, running the same command line with `--partition-world K` and M threads, so a
//! sweep over `universe` or `world` values uses every core. The launcher writes the universe screen and log
//! header, waits for its children and, as MPI_Abort does, stops the others when one fails.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

use crate::interpreter::universe::{Universe, UniverseOutputs, COUNTER};

/// The version line LAMMPS prints in a partitioned run: without the update string of the one-world banner.
pub const PARTITION_BANNER: &str = "LAMMPS (29 Sep 2021)";

/// `-screen`, `-log`, `-pscreen`, `-plog` as given (`None` when absent).
#[derive(Clone, Debug, Default)]
pub struct Names<'a> {
    pub screen: Option<&'a str>,
    pub log: Option<&'a str>,
    pub pscreen: Option<&'a str>,
    pub plog: Option<&'a str>,
}

impl Names<'_> {
    /// Partition K's screen and log files (`None`: not written): `-pscreen`/`-plog` FILE.K when given, else
    /// `-screen`/`-log` FILE.K, else screen.K and log.lammps.K; `none` in either place means none.
    pub fn world_files(&self, k: usize) -> (Option<PathBuf>, Option<PathBuf>) {
        let pick = |part: Option<&str>, whole: Option<&str>, default: &str| -> Option<PathBuf> {
            match part.or(whole) {
                Some("none") => None,
                Some(f) => Some(PathBuf::from(format!("{f}.{k}"))),
                None => Some(PathBuf::from(format!("{default}.{k}"))),
            }
        };
        (pick(self.pscreen, self.screen, "screen"), pick(self.plog, self.log, "log.lammps"))
    }

    /// The universe screen file and log (`None` for the screen: stdout; `Some(None)`: none at all).
    fn universe_screen(&self) -> Option<Option<PathBuf>> {
        match self.screen {
            None => None,
            Some("none") => Some(None),
            Some(f) => Some(Some(PathBuf::from(f))),
        }
    }

    fn universe_log(&self) -> Option<PathBuf> {
        match self.log {
            Some("none") => None,
            Some(f) => Some(PathBuf::from(f)),
            None => Some(PathBuf::from("log.lammps")),
        }
    }

    /// Partition K's view of the universe: every partition prints universe lines to stdout when no `-screen` was
    /// given; only partition 0 (LAMMPS's universe proc 0) writes the universe screen file and log.
    pub fn universe(&self, worlds: usize, k: usize) -> Universe {
        let screen = self.universe_screen();
        let outputs = UniverseOutputs {
            stdout: screen.is_none(),
            screen_file: if k == 0 { screen.flatten() } else { None },
            log_file: if k == 0 { self.universe_log() } else { None },
        };
        Universe { worlds, world: k, outputs: Some(outputs) }
    }
}

/// Starts one child per partition and waits for them all. Returns the exit status: 0 when every partition ended
/// well, else the first failure's.
pub fn launch(raw: &[String], worlds: usize, names: &Names<'_>) -> Result<i32, String> {
    let header = format!("{PARTITION_BANNER}\nRunning on {worlds} partitions of processors\n");
    match names.universe_screen() {
        None => {
            print!("{header}");
            let _ = std::io::stdout().flush();
        }
        Some(None) => {}
        Some(Some(f)) => std::fs::write(&f, &header).map_err(|e| format!("Cannot open universe screen file {}: {}", f.display(), e))?,
    }
    if let Some(f) = names.universe_log() {
        std::fs::write(&f, &header).map_err(|e| format!("Cannot open universe log file {}: {}", f.display(), e))?;
    }
    // A counter left by an earlier run would hand out its stale values before partition 0 rewrites it: remove
    // it, so a partition that asks first waits for the fresh one.
    let _ = std::fs::remove_file(COUNTER);
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the sablier executable: {e}"))?;
    let mut children: Vec<Option<Child>> = Vec::with_capacity(worlds);
    for k in 0..worlds {
        let mut cmd = Command::new(&exe);
        cmd.arg("--partition-world").arg(k.to_string()).args(raw.iter().skip(1)).stdin(Stdio::null());
        match cmd.spawn() {
            Ok(c) => children.push(Some(c)),
            Err(e) => {
                stop(&mut children);
                return Err(format!("cannot start partition {k}: {e}"));
            }
        }
    }
    let mut status = 0;
    while children.iter().any(Option::is_some) {
        for slot in children.iter_mut() {
            let Some(c) = slot else { continue };
            match c.try_wait() {
                Ok(None) => {}
                Ok(Some(s)) => {
                    *slot = None;
                    if !s.success() && status == 0 {
                        status = s.code().unwrap_or(1);
                    }
                }
                Err(_) => {
                    *slot = None;
                    status = status.max(1);
                }
            }
        }
        if status != 0 {
            stop(&mut children);
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    Ok(status)
}

/// Ends the partitions still running (each by its own handle), as MPI_Abort ends every rank.
fn stop(children: &mut [Option<Child>]) {
    for c in children.iter_mut().flatten() {
        let _ = c.kill();
        let _ = c.wait();
    }
}
