//! LAMMPS's own granular examples (Debian's `lammps-examples`, `/usr/share/lammps/examples`), run **unchanged**
//! but for their run lengths, against the real `lmp` (LAMMPS 29 Sep 2021 update 2). Each deck is read from the
//! installed examples; the test replaces every `run N` by `run M` and adds, before the first run, a dump of every
//! atom at `%.17g` sorted by id. Both programs run that same deck; the dumps must be **byte-identical**.
//!
//! - `granregion/in.granregion.box`: all five runs at full length (25000 steps): a block container turned about z
//!   and about (1, 1, 1), `region ... delete` between runs, `compute temp/sphere`, `dynamic/dof`.
//! - `granregion/in.granregion.funnel`: its three runs shortened to 3000 steps: `fix pour` into a union of an open
//!   cone and an open cylinder, `neighbor multi`, `balance`, `fix balance`, the plug removed by redefining regions.
//! - `granregion/in.granregion.mixer`: its two runs shortened to 3000 steps: two turning blades (`rotate`) in an
//!   intersection with a cylinder.
//! - `granular/in.pour.drum`: its first run shortened to 1200 steps (three pour waves): granular region walls,
//!   `change_box`, a dynamic group, `compute property/atom`, two pours, Hertz and JKR grains. The whole deck as
//!   shipped (2000 + 3000 steps, the drum turning in the second run) is byte-identical too at every 100th step,
//!   measured by hand; it takes minutes, too long for CI (~10 CPU seconds per 2000 steps for both programs).
//!
//! - `granular/in.pour.flatwall`: its run shortened to 1500 steps (of 5000): soft JKR and Hertz grains poured on a
//!   granular wall. They interpenetrate: from step 773 a contact overlaps by more than the smaller radius (2.6 R
//!   at step 1275, measured on lmp's dump every 5 steps), where sablier warns once and goes on as lmp does. The
//!   whole run as shipped is byte-identical too at every 100th step, measured by hand (a minute per program).
//!
//! - `multi/in.granular`: its run shortened to 400 steps (of 2000): 3290 grains of four sizes in a 2-d box with
//!   `neighbor multi`, compressed by `fix nph/sphere` and sheared by `fix deform`. The whole run as shipped is
//!   byte-identical too at every 250th step, measured by hand (~25 s per program).
//!
//! `pour/in.pour` (`tests/dynamic_atoms_lmp.rs`) and `pour/in.pour.2d` (`tests/two_d_lmp.rs`) have their own
//! tests. Without the examples installed the
//! tests are skipped with a note, unless SABLIER_REQUIRE_LMP is set (CI installs them).

mod common;

use common::differential::{run_both, Tolerance};
use std::path::Path;

const EXAMPLES: &str = "/usr/share/lammps/examples";

/// The example's deck with each `run N` made `run steps` and a comparison dump every `every` steps; with `runs`,
/// the deck stops after that many runs.
fn shortened(folder: &str, deck: &str, steps: u32, every: u32, keep: Option<usize>) -> Option<String> {
    let path = Path::new(EXAMPLES).join(folder).join(deck);
    let Ok(text) = std::fs::read_to_string(&path) else {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "{} is missing: install lammps-examples", path.display());
        eprintln!("note: {} is not installed, skipped", path.display());
        return None;
    };
    let mut out = String::new();
    let mut dumped = false;
    let mut runs = 0;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"run") && words.len() >= 2 {
            if !dumped {
                out.push_str(&format!("dump sabcmp all custom {every} dump.cmp id x y z vx vy vz omegax omegay omegaz fx fy fz\n"));
                out.push_str("dump_modify sabcmp format float %.17g sort id\n");
                dumped = true;
            }
            let rest = words[2..].join(" ");
            out.push_str(&format!("run {steps} {rest}\n"));
            runs += 1;
            if Some(runs) == keep {
                break;
            }
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(runs > 0, "{deck} has no run command");
    Some(out)
}

/// Runs the shortened deck in both programs; the dumps must be the same bytes. Returns sablier's screen text.
fn agree(folder: &str, deck: &str, steps: u32, every: u32, keep: Option<usize>) -> String {
    let Some(text) = shortened(folder, deck, steps, every, keep) else { return String::new() };
    let runs = run_both(&[], &text, &[]);
    let snaps = runs.agree("dump.cmp", Tolerance::Bytes);
    // Grains were there to compare (the pours inserted them), or the test says nothing.
    let atoms = snaps.last().map(|s| s.natoms()).unwrap_or(0);
    assert!(atoms > 50, "{deck}: only {atoms} atoms at the end");
    common::text(&runs.sablier_output)
}

#[test]
fn granregion_box_as_shipped() {
    agree("granregion", "in.granregion.box", 5000, 1000, None);
}

#[test]
fn granregion_funnel_shortened() {
    agree("granregion", "in.granregion.funnel", 3000, 500, None);
}

#[test]
fn granregion_mixer_shortened() {
    agree("granregion", "in.granregion.mixer", 3000, 500, None);
}

#[test]
fn multi_granular_shortened() {
    agree("multi", "in.granular", 400, 100, None);
}

#[test]
fn pour_drum_first_run_shortened() {
    agree("granular", "in.pour.drum", 1200, 200, Some(1));
}

#[test]
fn pour_flatwall_shortened_through_its_deep_overlaps() {
    let screen = agree("granular", "in.pour.flatwall", 1500, 250, None);
    if !screen.is_empty() {
        assert_eq!(screen.matches("overlap by").count(), 1, "one warning of the deep contacts: {screen}");
    }
}
