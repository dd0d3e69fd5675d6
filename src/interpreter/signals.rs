//! SIGINT and SIGTERM: the handler only records the signal; the run loop notices it at the end of
//! the current step, writes a restart file (`SIGNAL_RESTART`), flushes every output and stops with
//! exit status 130. LAMMPS has no counterpart (it dies mid-step); this is sablier's own promise.
//! A second signal while the first is being handled ends the process at once.

use std::sync::atomic::{AtomicI32, Ordering};

/// The restart written on a signal, in the directory sablier runs in; `*` is the step, so
/// `read_restart interrupted.*.restart` picks the latest one.
pub const SIGNAL_RESTART: &str = "interrupted.*.restart";

/// Exit status after a signal (128 + SIGINT, what shells report for an interrupted program).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Seconds a signalled run has to reach the end of its step and write the restart.
const GRACE_SECONDS: libc::c_uint = 60;

static PENDING: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // Only async-signal-safe work here: an atomic swap, and `_exit` on a repeated signal.
    if PENDING.swap(sig, Ordering::SeqCst) != 0 {
        unsafe { libc::_exit(EXIT_INTERRUPTED as libc::c_int) };
    }
    // If no step end or command end comes within the grace time (a long read, a stuck loop), SIGALRM's
    // default action ends the process, so `timeout` and `kill` still work.
    unsafe { libc::alarm(GRACE_SECONDS) };
}

/// Installs the handlers (the run mode only: `check` and `analyze` keep the default behaviour).
pub fn install() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: `on_signal` is async-signal-safe (see above), and `signal` has no other precondition.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

/// The signal received since start, if any.
pub fn pending() -> Option<i32> {
    match PENDING.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

pub fn name(sig: i32) -> &'static str {
    match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// Called at the end of every step and after every command: on a pending signal, writes the
/// restart, flushes dumps and the log, and unwinds with `ErrorKind::Interrupted`.
pub fn stop_if_signalled(it: &mut super::Interpreter, in_run: Option<super::restart::InRun>) -> Result<(), super::error::DeckError> {
    let Some(sig) = pending() else { return Ok(()) };
    let mut msg = format!("Received {}", name(sig));
    if let Some(step) = it.sys.as_ref().map(|s| s.step) {
        let file = super::restart::file_for_step(SIGNAL_RESTART, step, false);
        match super::restart::write(it, std::path::Path::new(&file), in_run) {
            Ok(()) => {
                msg += &format!(" at step {}: wrote restart file {}", step, file);
                if let Some(r) = in_run {
                    msg += &format!("; continue with `read_restart {}`, the deck's fixes, then `run {} upto start {} stop {}`", file, r.laststep, r.beginstep, r.endstep);
                }
            }
            Err(e) => msg += &format!(" at step {}: {}", step, e),
        }
    }
    it.flush_outputs();
    Err(super::error::DeckError::new(super::error::ErrorKind::Interrupted(msg)))
}
