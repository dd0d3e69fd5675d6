//! The universe a deck runs in (`src/universe.cpp`, the universe part of `Variable::set` and `Variable::next`):
//! how many partitions run the deck, which one this process is, where the universe's own screen and log lines
//! go, and the counter file `tmp.lammps.variable` through which partitions hand out universe/uloop values.

use std::io::Write;
use std::path::PathBuf;

/// LAMMPS's counter file, in the working folder, and the name it is renamed to while one partition holds it.
pub const COUNTER: &str = "tmp.lammps.variable";
const LOCKED: &str = "tmp.lammps.variable.lock";

/// Where a universe line (`Increment via next: ...`) is written in a partitioned run. Universe proc 0 (partition
/// 0) has the universe screen and log; the others print to stdout only when no `-screen` file was named
/// (`LAMMPS::LAMMPS`: `uscreen = stdout` for every proc but the first unless `-screen` is given).
#[derive(Clone, Debug, Default)]
pub struct UniverseOutputs {
    /// Print to this process's stdout (the universe screen).
    pub stdout: bool,
    /// Append to this universe screen file (`-screen FILE` on partition 0).
    pub screen_file: Option<PathBuf>,
    /// Append to the universe log (`log.lammps` or `-log FILE`, partition 0 only).
    pub log_file: Option<PathBuf>,
}

#[derive(Clone, Debug)]
pub struct Universe {
    /// Number of partitions (`-partition`), 1 without it.
    pub worlds: usize,
    /// This partition's index, from 0.
    pub world: usize,
    /// `Some` in a partitioned run; without `-partition` the universe screen and log are the world's own.
    pub outputs: Option<UniverseOutputs>,
}

impl Default for Universe {
    fn default() -> Universe {
        Universe { worlds: 1, world: 0, outputs: None }
    }
}

impl Universe {
    /// Universe proc 0 (re)writes the counter with the number of partitions each time a universe or uloop
    /// variable is defined: values 0..worlds-1 are taken at definition, the next free one is `worlds`.
    pub fn reset_counter(&self) -> Result<(), String> {
        if self.world != 0 {
            return Ok(());
        }
        std::fs::write(COUNTER, format!("{}\n", self.worlds)).map_err(|e| format!("Cannot open temporary file for world counter: {}", super::error::io_reason(&e)))
    }

    /// Takes the next value of the counter (`Variable::next`): rename the file to its lock name (whoever succeeds
    /// holds it), read the value, write value + 1, rename it back. LAMMPS sleeps a random fraction of a second
    /// before each try; a short fixed pause does the same job here. Which partition gets which value depends on
    /// timing, in LAMMPS as here; each value goes to exactly one partition.
    pub fn take_next(&self) -> Result<usize, String> {
        let mut waited = 0u32;
        loop {
            if std::fs::rename(COUNTER, LOCKED).is_ok() {
                break;
            }
            // Alone, nobody else can put the file back: LAMMPS would wait forever.
            if self.outputs.is_none() && !std::path::Path::new(LOCKED).exists() {
                return Err(format!("Cannot find {COUNTER} for the universe counter (was it removed?)"));
            }
            waited += 1;
            std::thread::sleep(std::time::Duration::from_millis(if waited < 100 { 1 } else { 10 }));
        }
        let text = std::fs::read_to_string(LOCKED).map_err(|e| format!("Cannot read {LOCKED}: {}", super::error::io_reason(&e)))?;
        let index = super::env::atof(&text).max(0.0) as usize;
        let put_back = std::fs::write(LOCKED, format!("{}\n", index + 1)).and_then(|()| std::fs::rename(LOCKED, COUNTER));
        put_back.map_err(|e| format!("Cannot update {COUNTER}: {}", super::error::io_reason(&e)))?;
        Ok(index)
    }

    /// Writes a universe line where LAMMPS's universe screen and log are; `None` when they are the world's own
    /// (no `-partition`), for the caller to print through its console.
    pub fn announce(&self, line: &str) -> Option<()> {
        let out = self.outputs.as_ref()?;
        if out.stdout {
            let mut o = std::io::stdout().lock();
            let _ = o.write_all(line.as_bytes());
            let _ = o.flush();
        }
        for path in out.screen_file.iter().chain(out.log_file.iter()) {
            // One write per line on a file opened for appending: lines of concurrent partitions do not interleave.
            if let Ok(mut f) = std::fs::OpenOptions::new().append(true).create(true).open(path) {
                let _ = f.write_all(line.as_bytes());
            }
        }
        Some(())
    }
}
