//! SIGINT / SIGTERM during a run: sablier finishes the step, writes `interrupted.<step>.restart`,
//! flushes its outputs and exits with status 130; the restart then resumes the tap to the very bits
//! of the uninterrupted run (the scene is chaotic, so any lost state would show in the %.17g dump).

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{root, sablier, text};

/// One long tap (150,000 steps, about 2 s here) and a short relaxation, dumps every 5000 steps.
const SCENE: &[&str] = &["-var", "nCyc", "1", "-var", "tapSteps", "150000", "-var", "relaxSteps", "5000", "-var", "dumpEvery", "5000"];

fn deck_args(out: &str) -> Vec<String> {
    let deck = root().join("tests/decks/restart_taps.in");
    let data = root().join("reference/configs/smooth_cyl.data");
    let mut v: Vec<String> = ["-in", deck.to_str().unwrap(), "-log", "none", "-echo", "none", "-var", "data", data.to_str().unwrap(), "-var", "out", out].iter().map(|s| s.to_string()).collect();
    v.extend(SCENE.iter().map(|s| s.to_string()));
    v
}

/// Starts the deck and sends `signal` once the snapshot of step 5000 exists (the run is then well
/// inside the tap, which ends at step 150,000).
fn interrupt(dir: &Path, signal: &str) -> (std::process::Output, i64) {
    let child: Child = sablier().current_dir(dir).args(deck_args("cut")).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let t0 = Instant::now();
    while !dir.join("cut/dump.5000.txt").exists() {
        assert!(t0.elapsed() < Duration::from_secs(60), "the run never reached step 5000");
        std::thread::sleep(Duration::from_millis(2));
    }
    let st = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
    assert!(st.success());
    let out = child.wait_with_output().unwrap();
    let t = text(&out);
    assert_eq!(out.status.code(), Some(130), "{}", t);
    let tag = format!("Received {} at step ", if signal == "-INT" { "SIGINT" } else { "SIGTERM" });
    let k = t.find(&tag).unwrap_or_else(|| panic!("no `{}` in:\n{}", tag, t));
    let step: i64 = t[k + tag.len()..].split(':').next().unwrap().parse().unwrap();
    assert!(step > 5000 && step < 150_000, "the signal landed at step {}, outside the tap", step);
    assert!(dir.join(format!("interrupted.{}.restart", step)).exists(), "{}", t);
    (out, step)
}

#[test]
fn sigint_restart_resumes_to_the_uninterrupted_result() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let full = sablier().current_dir(dir).args(deck_args("full")).output().unwrap();
    assert!(full.status.success(), "{}", text(&full));
    let (_, step) = interrupt(dir, "-INT");
    // Every snapshot written before the signal is whole and equal to the uninterrupted run's (a dump is
    // only renamed into place once its last line is written), and none is left half-written.
    for s in (0..=step).step_by(5000) {
        let name = format!("dump.{}.txt", s);
        assert!(std::fs::read(dir.join("cut").join(&name)).unwrap() == std::fs::read(dir.join("full").join(&name)).unwrap(), "{} differs", name);
    }
    let partial = std::fs::read_dir(dir.join("cut")).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().contains(".partial")).count();
    assert_eq!(partial, 0);
    // Resume: the deck's phase 2 reads the latest interrupted.*.restart and finishes the tap of cycle 1
    // with `run 150000 upto start 0 stop 150000`, then relaxes.
    let mut args = deck_args("cut");
    args.extend(["-var", "phase", "2", "-var", "resume", "1", "-var", "restart", "interrupted.*.restart"].iter().map(|s| s.to_string()));
    let resumed = sablier().current_dir(dir).args(&args).output().unwrap();
    let t = text(&resumed);
    assert!(resumed.status.success(), "{}", t);
    assert!(t.contains(&format!("written during a run at step {}: continue it with `run 150000 upto start 0 stop 150000`", step)), "{}", t);
    assert!(t.contains("fix style: move, fix ID: shake"), "fix move did not take back its origin:\n{}", t);
    for s in [150_000, 155_000] {
        let name = format!("dump.{}.txt", s);
        let a = std::fs::read(dir.join("full").join(&name)).unwrap();
        let b = std::fs::read(dir.join("cut").join(&name)).unwrap();
        assert!(a == b, "{} differs between the uninterrupted run and the one resumed from step {}", name, step);
    }
}

#[test]
fn sigterm_also_stops_cleanly_with_a_readable_restart() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (_, step) = interrupt(dir, "-TERM");
    // The restart reads back (checksum and all) and a short run continues from it.
    std::fs::write(dir.join("in.cont"), format!("read_restart interrupted.{}.restart\nfix 2 libre nve/sphere\nrun 10\n", step)).unwrap();
    let o = sablier().current_dir(dir).args(["-in", "in.cont", "-log", "none", "-echo", "none"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("Unused restart file peratom fix info:\n  fix style: wall/gran/region, fix ID: 1\n  fix style: move, fix ID: shake"), "{}", text(&o));
}
